"""The example decks: examples/bulk/in.bulk and examples/free_surface/in.free_surface.

Both decks and both EDMD scenes are generated from examples/*/*.scene
(sandswim.scene; tests/python/test_scene.py checks the committed files are
current); these tests run the committed files.

- Shortened (-var strokes 1 -var frequency 1), each deck runs to completion on 1 and 2 MPI ranks
  with its committed bed, and writes its dump, its per-stroke file and a PNG
  in which the swimmer is coloured apart.
- Physics (Shimada et al., Fig. 4): a swimmer in a stiff bulk bed (medium
  preset: overlaps ~1 % of a grain under the lid) at the slow stroke
  F = 0.125 moves forward, with V below the no-slip line V = 1.25 F.
"""


import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import LAUNCHER, SOURCE, env_with_python, run_lammps

sandswim = pytest.importorskip("sandswim")
from sandswim import beds  # noqa: E402
from sandswim.strokes import read_strokes  # noqa: E402

DECKS = {"bulk": ("in.bulk", "data.bulk"), "free_surface": ("in.free_surface", "data.free_surface")}


def deck_text(name):
    """The committed deck."""
    return (SOURCE / "examples" / name / DECKS[name][0]).read_text()


def deck_args(name, bed=None, **var):
    deck, data = DECKS[name]
    src = SOURCE / "examples" / name
    args = ["-var", "potentials", str(SOURCE / "potentials"),
            "-var", "bed", str(bed or src / data)]
    for k, v in var.items():
        args += ["-var", k, str(v)]
    return deck_text(name), args


RANK_RTOL_W, RANK_RTOL_DX, RANK_ATOL = 0.05, 0.30, 1e-3
CI_FREQUENCY = 1.0     # F = D+/4T: one stroke of the D+ = 6 swimmer in 4T = 6 (54,548 steps)
ROW = re.compile(r"^stroke +(\d+) +dx +(\S+) +W +(\S+) +V +(\S+) +E +(\S+)", re.M)


def run_ci_deck(tmp_path, name, nprocs):
    """The deck's CI variant: one fast stroke; returns the log and its stroke rows."""
    script, args = deck_args(name, strokes=1, frequency=CI_FREQUENCY,
                             image="yes" if nprocs == 1 else "no")
    proc = run_lammps(script, tmp_path, nprocs=nprocs, args=args, name=DECKS[name][0])
    log = (tmp_path / "log.lammps").read_text()
    return proc, log, [[float(v) for v in m.groups()] for m in ROW.finditer(log)]


@pytest.mark.mpi
@pytest.mark.parametrize("name", sorted(DECKS))
def test_deck_completes_a_stroke_on_1_and_2_ranks(tmp_path, name):
    rows = {}
    for nprocs in (1, 2):
        d = tmp_path / f"np{nprocs}"
        d.mkdir()
        proc, log, rows[nprocs] = run_ci_deck(d, name, nprocs)
        assert "done after 1 strokes" in log
        # the printed row: stroke 1 with dx, W, V = dx/4T, E
        assert len(rows[nprocs]) == 1, log[-2000:]
        stroke, dx, work, v, e = rows[nprocs][0]
        assert stroke == 1 and work > 0.0
        assert v == pytest.approx(dx / (6.0 / CI_FREQUENCY), rel=1e-3, abs=1e-5)
        frames = (d / f"dump.{name}.lammpstrj").read_text().count("ITEM: TIMESTEP")
        assert frames == 5    # t = 0 and each phase end: frames fall on phase ends
        header = (d / "strokes.txt").read_text()
        assert header.startswith("#")
        if nprocs == 1:
            png = sorted(d.glob(f"{name}.*.png"))
            assert len(png) == 5, proc.stdout[-2000:]
            import matplotlib.image as mpimg
            img = mpimg.imread(png[0])[:, :, :3]
            red = (img[:, :, 0] > 0.6) & (img[:, :, 1] < 0.25) & (img[:, :, 2] < 0.25)
            tan = (img[:, :, 0] > 0.5) & (img[:, :, 1] > 0.4) & (img[:, :, 2] > 0.3) & \
                (img[:, :, 0] - img[:, :, 2] > 0.1)
            # the swimmer (red) apart from the grains (tan)
            assert red.sum() > 1000 and tan.sum() > red.sum()
    # 1 and 2 ranks differ only in the order of force sums (round-off), which
    # the bed's chaos amplifies over the 54,548 steps of the stroke: measured
    # bulk dx 4.30 vs 4.08 (5.6 %), W 17521 vs 17297 (1.3 %); free surface
    # dx 2.32 vs 1.89 (22 %), W 3218 vs 3344 (3.8 %).  The work,
    # a sum over the whole stroke, agrees to RANK_RTOL_W; dx, V, E to RANK_RTOL_DX.
    one, two = np.array(rows[1][0]), np.array(rows[2][0])
    print(name, "1 rank", one, "2 ranks", two)
    assert two[2] == pytest.approx(one[2], rel=RANK_RTOL_W)
    for k in (1, 3, 4):
        assert two[k] == pytest.approx(one[k], rel=RANK_RTOL_DX, abs=RANK_ATOL)


@pytest.fixture(scope="module")
def small_bulk(tmp_path_factory):
    """A bulk bed 20 x 10 (medium preset) with a swimmer of D+ = 4 at mid-depth."""
    d = tmp_path_factory.mktemp("smallbulk")
    beds.make_bed(beds.BedSpec(width=20.0, depth=10.0, lid=True, preset="medium", seed=11),
                  d / "bed.data")
    beds.insert_swimmer(d / "bed.data", d / "swim.data", dplus=4.0, depth=5.0, relax_time=5.0)
    return d / "swim.data"


def stroke_rows(path):
    """fix swimmer's per-stroke file, through the one reader both engines share."""
    strokes = read_strokes(path)
    assert not strokes.partial
    rows = np.column_stack([strokes[name] for name in strokes.columns])
    return strokes.columns, rows


def test_bulk_swimmer_moves_forward_below_no_slip(tmp_path, small_bulk):
    frequency = 0.125
    script, args = deck_args("bulk", bed=small_bulk, strokes=2, frequency=frequency, image="no")
    run_lammps(script, tmp_path, args=args, name="in.bulk", timeout=900)
    names, rows = stroke_rows(tmp_path / "strokes.txt")
    assert rows.shape[0] == 2, rows
    col = {n: i for i, n in enumerate(names)}
    dx = rows[:, col["dx"]]
    v = rows[:, col["V"]]
    # forward every stroke, and slower than the no-slip line (paper, Fig. 4)
    assert np.all(dx > 0.0), dx
    assert np.all(v < 1.25 * frequency), v
    np.testing.assert_allclose(v, dx / (4 * 4.0 / (4 * frequency)), rtol=1e-9)


@pytest.mark.validation
def test_stiff_preset_swimmer_moves_forward_below_no_slip(tmp_path):
    """The same claim in the stiff preset (kn = 1e5, overlaps ~0.1 % of a grain)."""
    beds.make_bed(beds.BedSpec(width=24.0, depth=12.0, lid=True, preset="stiff", seed=12),
                  tmp_path / "bed.data")
    beds.insert_swimmer(tmp_path / "bed.data", tmp_path / "swim.data", dplus=4.0, depth=6.0,
                        relax_time=5.0)
    frequency = 0.125
    script, args = deck_args("bulk", bed=tmp_path / "swim.data", strokes=2,
                             frequency=frequency, image="no")
    run = tmp_path / "run"
    run.mkdir()
    run_lammps(script, run, args=args, name="in.bulk", timeout=3000)
    names, rows = stroke_rows(run / "strokes.txt")
    col = {n: i for i, n in enumerate(names)}
    assert np.all(rows[:, col["dx"]] > 0.0)
    assert np.all(rows[:, col["V"]] < 1.25 * frequency)


EDMD_SCENES = {"bulk": ("bulk.edmd", "data.bulk", "data.bulk.lmp"),
               "free_surface": ("free_surface.edmd", "data.free_surface",
                                "data.free_surface.lmp")}


@pytest.mark.parametrize("name", sorted(EDMD_SCENES))
def test_scene_runs_in_the_edmd_engine(tmp_path, name):
    """examples/*/*.edmd: the same bed, swimmer, gravity (and lid) for the
    event-driven engine, one fast stroke (F = 1, as the CI deck runs): the
    DEM bed's overlaps relaxed away with the grain sizes kept, one stroke
    row in the shared format, the energy balance closed.  The engine reads
    the swimmer's IDs and the lid from the bed's info file (bed_info)."""
    from conftest import EDMD_CLI

    src = SOURCE / "examples" / name
    for f in EDMD_SCENES[name]:
        shutil.copy(src / f, tmp_path / f)
    proc = subprocess.run([str(EDMD_CLI), EDMD_SCENES[name][0], "--set", "period=1.5",
                           "--set", "dump_every=0", "--run-time", "6"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    # the engine's log (stderr): the relaxation left no overlap
    assert "initial_overlap relax: " in proc.stderr and "-> none" in proc.stderr, proc.stderr
    assert "1 strokes completed" in proc.stdout, proc.stdout
    rows = read_strokes(tmp_path / "strokes.edmd")
    assert rows.engine == "edmd" and list(rows["stroke"]) == [1.0]
    assert rows.params["dplus"] == 6.0
    assert rows["F"][0] == pytest.approx(1.0)
    assert rows["V"][0] == pytest.approx(rows["dx"][0] / 6.0)
    residual, total = map(float, re.search(r"energy residual (\S+) of (\S+)", proc.stdout).groups())
    assert abs(residual) < 1e-12 * total, proc.stdout


@pytest.mark.parametrize("engine", ["edmd", "lammps"])
def test_the_scene_runs_in_both_engines_from_the_cli(tmp_path, engine):
    """python -m sandswim.scene run --engine E bulk.scene: the README's lines; one
    stroke at F = 1 (T = 1.5) in each engine, one row each, read by the one reader."""
    from conftest import env_with_python

    src = SOURCE / "examples" / "bulk"
    for f in ("bulk.scene", "data.bulk", "data.bulk.lmp"):
        shutil.copy(src / f, tmp_path / f)
    extra = (["--", "--set", "period=1.5", "--run-time", "6", "--set", "dump_every=0"]
             if engine == "edmd" else
             ["--", "-var", "strokes", "1", "-var", "frequency", "1", "-var", "image", "no",
              "-var", "potentials", str(SOURCE / "potentials"), "-log", "log.lammps"])
    proc = subprocess.run([sys.executable, "-m", "sandswim.scene", "run", "--engine", engine,
                           "bulk.scene", *extra], cwd=tmp_path, capture_output=True,
                          text=True, timeout=900, env=env_with_python())
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    rows = read_strokes(tmp_path / ("strokes.edmd" if engine == "edmd" else "strokes.txt"))
    assert rows.engine == engine and list(rows["stroke"]) == [1.0]
    assert rows.params["dplus"] == 6.0 and rows.params["period"] == 1.5
    assert rows["W"][0] > 0.0


def dump_frames(path):
    """A LAMMPS text dump as {step: frame text} (the deck sorts each frame by atom id)."""
    frames = {}
    for block in path.read_text().split("ITEM: TIMESTEP\n")[1:]:
        frames[int(block.split("\n", 1)[0])] = block
    return frames


@pytest.mark.parametrize("bed,nprocs", [("damped", 1), ("elastic", 1),
                                        pytest.param("damped", 2, marks=pytest.mark.mpi)])
def test_killed_deck_resumes_from_its_restart_file(tmp_path, bed, nprocs):
    """The deck's restart files and -var resume (issue 9: the shipped decks wrote
    none).  One fast stroke (F = 1, N steps) with a restart file every half
    stroke; the killed run stops at 3N/4 (past the restart point at N/2, its
    dump holding a frame after it), and -var resume restart.bulk.<N/2> runs up
    to step N.  Reference: the uninterrupted run.  Tolerance: none (byte for
    byte): the deck runs in segments that end at the restart points, so the
    uninterrupted run goes through the same setup (sorted atoms, new neighbour
    lists, forces from full-step velocities) that a resumed run starts with.
    That holds for the damped bed (grain restitution 0.7) as for an elastic
    variant (grain-grain damping 0), on 1 rank as on 2 (all three runs on 2).
    Checked as well: the killed run's dump and restart file are left as they
    were; the resumed dump is a new file whose frames continue the killed
    one's to the uninterrupted run's dump."""
    script, args = deck_args("bulk", strokes=1, frequency=CI_FREQUENCY, image="no",
                             restart_every=0.5)
    if bed == "elastic":
        assert script.count("${tsuji_grain} damping tsuji") == 1
        script = script.replace("${tsuji_grain} damping tsuji", "0.0 damping velocity")
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    whole.mkdir()
    cut.mkdir()
    run_lammps(script, whole, args=args, name="in.bulk", nprocs=nprocs)
    first, last = map(int, re.search(r"steps (\d+) to (\d+)",
                                     (whole / "log.lammps").read_text()).groups())
    assert first == 0 and last % 4 == 0
    half = last // 2
    assert sorted(p.name for p in whole.glob("restart.bulk.*")) == \
        sorted([f"restart.bulk.{half}", f"restart.bulk.{last}"])

    # the killed run: stops a phase past the restart point
    run_lammps(script, cut, args=args + ["-var", "steps", str(3 * last // 4)], name="in.bulk",
               nprocs=nprocs)
    assert [p.name for p in cut.glob("restart.bulk.*")] == [f"restart.bulk.{half}"]
    killed_dump = (cut / "dump.bulk.lammpstrj").read_bytes()
    killed_restart = (cut / f"restart.bulk.{half}").read_bytes()
    assert sorted(dump_frames(cut / "dump.bulk.lammpstrj")) == [0, half // 2, half, 3 * half // 2]

    resume_and_compare(script, args, whole, cut, half, last, nprocs, killed_dump,
                       killed_restart)


def resume_and_compare(script, args, whole, cut, half, last, nprocs, killed_dump,
                       killed_restart):
    """Resume the killed run in `cut` from restart.bulk.<half> up to step `last`;
    its outputs must read as the uninterrupted run's in `whole`."""
    proc = run_lammps(script, cut, args=args + ["-var", "resume", f"restart.bulk.{half}"],
                      name="in.bulk", nprocs=nprocs)
    # the resume itself warns of nothing; the stability guard's physics warnings
    # (fix check/timestep/gran: the elastic bed at F = 1 overlaps by 0.22 of a
    # radius, past its 0.2) are the uninterrupted run's too, and not the resume's
    resume_warnings = [ln for ln in proc.stdout.splitlines()
                       if "WARNING" in ln and "check/timestep/gran" not in ln]
    assert not resume_warnings, proc.stdout[-3000:]
    log = (cut / "log.lammps").read_text()
    assert f"steps {half} to {last}" in log and "done after 1 strokes" in log

    # the stroke file: the marker, then the uninterrupted run's row, byte for byte
    resumed_lines = (cut / "strokes.txt").read_text().splitlines()
    assert "# restart after stroke 0" in resumed_lines
    assert [ln for ln in resumed_lines if ln != "# restart after stroke 0"] == \
        (whole / "strokes.txt").read_text().splitlines()
    assert list(read_strokes(cut / "strokes.txt")["stroke"]) == [1.0]      # the one reader

    # nothing of the killed run overwritten; the resumed dump continues it
    assert (cut / "dump.bulk.lammpstrj").read_bytes() == killed_dump
    assert (cut / f"restart.bulk.{half}").read_bytes() == killed_restart
    assert (cut / f"restart.bulk.{last}").exists()
    killed = dump_frames(cut / "dump.bulk.lammpstrj")
    resumed = dump_frames(cut / f"dump.bulk.resumed-{half}.lammpstrj")
    assert sorted(resumed) == [half, 3 * half // 2, last]
    assert resumed[half] == killed[half]              # the join: the restart point's frame
    history = {**{s: f for s, f in killed.items() if s <= half}, **resumed}
    assert history == dump_frames(whole / "dump.bulk.lammpstrj")


def test_deck_killed_by_sigkill_resumes_from_its_restart_file(tmp_path):
    """As above, but the run is really killed (kill -9), at a step past the
    half-stroke restart point (the log's thermo line of step 3N/4, once the
    restart file is complete): buffers are lost and the dump's last frame may be
    torn.  Reference and tolerance: the uninterrupted run, byte for byte."""
    script, args = deck_args("bulk", strokes=1, frequency=CI_FREQUENCY, image="no",
                             restart_every=0.5)
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    whole.mkdir()
    cut.mkdir()
    run_lammps(script, whole, args=args, name="in.bulk")
    first, last = map(int, re.search(r"steps (\d+) to (\d+)",
                                     (whole / "log.lammps").read_text()).groups())
    half = last // 2
    (cut / "in.bulk").write_text(script)
    proc = subprocess.Popen([str(LAUNCHER), "-in", "in.bulk", "-log", "log.lammps", *args],
                            cwd=cut, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env=env_with_python())
    mark = re.compile(rf"^\s*{3 * last // 4}\s", re.M)
    deadline = time.time() + 600
    while proc.poll() is None and time.time() < deadline:
        log = cut / "log.lammps"
        if log.exists() and mark.search(log.read_text()):
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert [p.name for p in cut.glob("restart.bulk.*")] == [f"restart.bulk.{half}"]
    killed_dump = (cut / "dump.bulk.lammpstrj").read_bytes()
    killed_restart = (cut / f"restart.bulk.{half}").read_bytes()
    resume_and_compare(script, args, whole, cut, half, last, 1, killed_dump, killed_restart)


def test_edmd_scene_resumes_from_its_checkpoint(tmp_path):
    """The same knob in the EDMD engine: bulk.edmd checkpoints to restart.bulk.edmd
    (checkpoint_every = restart_every strokes of 4T, here set to half a stroke of
    the fast stroke, T = 1.5).  A run stopped at 3/4 of the stroke and resumed with
    --resume writes the uninterrupted run's stroke file, marker aside, byte for
    byte (a checkpoint holds the whole state: docs/edmd.md)."""
    from conftest import EDMD_CLI

    src = SOURCE / "examples" / "bulk"
    fast = ["--set", "period=1.5", "--set", "dump_every=0", "--set", "checkpoint_every=3"]
    assert "checkpoint restart.bulk.edmd" in (src / "bulk.edmd").read_text()

    def cli(d, *args):
        proc = subprocess.run([str(EDMD_CLI), *args], cwd=d, capture_output=True, text=True,
                              timeout=600)
        assert proc.returncode == 0, proc.stdout + proc.stderr

    for d in ("whole", "cut"):
        (tmp_path / d).mkdir()
        for f in ("bulk.edmd", "data.bulk", "data.bulk.lmp"):
            shutil.copy(src / f, tmp_path / d / f)
    cli(tmp_path / "whole", "bulk.edmd", *fast, "--run-time", "6")
    cli(tmp_path / "cut", "bulk.edmd", *fast, "--run-time", "4.5")
    # a scene file given with --resume must be the checkpoint's (its --set included)
    cli(tmp_path / "cut", "bulk.edmd", *fast, "--resume", "restart.bulk.edmd", "--run-time", "6")
    resumed = (tmp_path / "cut" / "strokes.edmd").read_text().splitlines()
    assert "# restart after stroke 0" in resumed
    assert [ln for ln in resumed if ln != "# restart after stroke 0"] == \
        (tmp_path / "whole" / "strokes.edmd").read_text().splitlines()
    assert list(read_strokes(tmp_path / "cut" / "strokes.edmd")["stroke"]) == [1.0]


def readme_own_deck():
    """The README's "A swimmer in your own deck" block."""
    text = (SOURCE / "README.md").read_text()
    section = text[text.index("## A swimmer in your own deck"):]
    return section[section.index("```\n") + 4:section.index("\n```", section.index("```\n"))] + "\n"


def test_readme_own_deck_runs_beside_data_bulk(tmp_path):
    """The README's own-deck block, pasted into a fresh file beside data.bulk, runs
    (reference: it must, the README says so), strokes the swimmer (the disks'
    diameters f_sw[5], f_sw[6] start at the bed's D-, D+) and writes no warning."""
    here = tmp_path / "examples" / "bulk"
    here.mkdir(parents=True)
    (tmp_path / "potentials").symlink_to(SOURCE / "potentials")
    for f in ("data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / f, here / f)
    (here / "in.own").write_text(readme_own_deck())
    proc = subprocess.run([str(LAUNCHER), "-in", "in.own", "-log", "log.own"], cwd=here,
                          capture_output=True, text=True, timeout=600, env=env_with_python())
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "WARNING" not in proc.stdout, proc.stdout[-3000:]
    assert "Loop time" in proc.stdout


def test_readme_own_deck_has_the_writers_contact_law():
    """Its pair, wall and lid lines are the one deck writer's (sandswim.lammps_deck),
    so the README cannot drift from what the generated decks run."""
    from sandswim import lammps_deck as L
    block = readme_own_deck()
    joined = " ".join(block.replace("&\n", " ").split("\n"))
    norm = lambda s: " ".join(s.split())    # noqa: E731
    lines = [norm(ln.split("#")[0]) for ln in block.replace("&\n", " ").splitlines()]
    for piece in (L.contact_law(), L.elastic_pair("* 2", cutoff=0.5), L.neighbor(),
                  L.integrator(gravity=1), L.guard(), L.floor(),
                  L.lid(height="${bed_lid_height}", velocity="${bed_lid_velocity}")):
        for command in ([L.one_command(piece)] if any(p.endswith("&") for p in piece)
                        else piece):
            assert norm(command) in lines, (command, joined[:200])
