"""Arguments silently ignored and misleading resume messages (issue 19, classes 7 and 8):
a checkpoint or restart file carries what it belongs to, and a resume says plainly
what differs; every argument given is used or refused.
"""

import re
import shutil
import subprocess

import pytest

from conftest import BUILD, EDMD_CLI, SOURCE, env_with_python, error_line
from test_edmd import write_scene

cli = pytest.mark.skipif(not EDMD_CLI.exists(), reason="sandswim-edmd not built")


def edmd(*args, cwd):
    return subprocess.run([str(EDMD_CLI), *args], capture_output=True, text=True, timeout=120,
                          cwd=cwd)


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """A run to t = 4 with a checkpoint there (ck.bin) and its scene (scene.txt)."""
    d = tmp_path_factory.mktemp("ck")
    scene = write_scene(d)
    proc = edmd(str(scene), "--quiet", cwd=d)
    assert proc.returncode == 0, proc.stderr
    return d


def fresh(checkpoint, tmp_path):
    for f in checkpoint.iterdir():
        shutil.copy(f, tmp_path / f.name)
    return tmp_path


@cli
def test_a_scene_file_given_with_resume_must_be_the_checkpoints(checkpoint, tmp_path):
    d = fresh(checkpoint, tmp_path)
    (d / "other.txt").write_text((d / "scene.txt").read_text().replace("period 1.0",
                                                                        "period 2.0"))
    proc = edmd("other.txt", "--resume", "ck.bin", cwd=d)
    assert proc.returncode == 1
    assert ("ERROR: --resume ck.bin: other.txt differs from the scene the checkpoint was "
            "written by: period 2 (checkpoint: 1)") in proc.stderr
    proc = edmd("scene.txt", "--resume", "ck.bin", "--set", "dump_every=0.5", cwd=d)
    assert proc.returncode == 1
    assert "scene.txt with --set differs from the scene the checkpoint was written by: " \
           "dump_every 0.5 (checkpoint: 1)" in proc.stderr


@cli
def test_a_scene_files_run_time_extends_the_resumed_run(checkpoint, tmp_path):
    d = fresh(checkpoint, tmp_path)
    proc = edmd("scene.txt", "--resume", "ck.bin", "--set", "run_time=5", cwd=d)
    assert proc.returncode == 0, proc.stderr
    assert "sandswim-edmd: t = 5," in proc.stdout


@cli
def test_a_run_end_before_the_checkpoint_is_refused(checkpoint, tmp_path):
    d = fresh(checkpoint, tmp_path)
    proc = edmd("--resume", "ck.bin", "--run-time", "2", cwd=d)
    assert proc.returncode == 1
    assert ("ERROR: --resume ck.bin: the checkpoint is at t = 4, past the run's end t = 2 "
            "(--run-time): nothing to run; give a later --run-time") in proc.stderr
    proc = edmd("--resume", "ck.bin", cwd=d)        # at the run's end already: said
    assert proc.returncode == 0
    assert "note: the checkpoint is at t = 4, the run's end: nothing to run" in proc.stderr


def scene_cli(*args, cwd):
    return subprocess.run(["/usr/bin/python3", "-m", "sandswim.scene", *args], cwd=cwd,
                          capture_output=True, text=True, env=env_with_python(), timeout=60)


@cli
def test_a_key_set_twice_is_refused(tmp_path):
    """--set k=a --set k=b: the last would win without a word (the adversarial check)."""
    shutil.copy(SOURCE / "examples/bulk/bulk.edmd", tmp_path)
    proc = edmd("bulk.edmd", "--set", "tc=1e-3", "--set", "tc=1e-4", "--run-time", "0.1",
                cwd=tmp_path)
    assert proc.returncode == 1 and \
        "--set tc given twice ('1e-3', then '1e-4'): give it once" in proc.stderr, proc.stderr


def test_scene_run_takes_its_own_options_after_the_scene_file(tmp_path):
    for name in ("bulk.scene", "data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / name, tmp_path / name)
    # the README's own command: --np is this command's, not LAMMPS'
    proc = scene_cli("run", "--engine", "lammps", "bulk.scene", "--np", "2", "--dry-run",
                     "-var", "strokes", "1", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    line = proc.stdout.strip().splitlines()[-1]
    assert line.endswith("mpirun -np 2 " + str(BUILD / "lmp_sandswim") +
                         " -in in.bulk -var strokes 1"), line
    # after -- every word is the engine's
    proc = scene_cli("run", "--engine", "edmd", "bulk.scene", "--dry-run", "--", "--np", "2",
                     cwd=tmp_path)
    assert proc.stdout.strip().endswith("bulk.edmd --np 2"), proc.stdout
    proc = scene_cli("run", "--engine", "lammps", "bulk.scene", "--np", "0", cwd=tmp_path)
    assert proc.returncode == 2 and "ERROR: --np 0 must be at least 1" in proc.stderr


HEAD = """units lj
dimension 2
atom_style sphere
atom_modify map array
"""
# the swimmer's lines after the bed or its restart, one text for both decks
SWIMMER = """pair_style granular/disk
pair_coeff * * hooke 1e4 0.0 damping velocity tangential linear_nohistory 0 0
comm_modify vel yes
timestep 1e-3
fix s sw swimmer dplus 4 period {period}
fix n all nve/disk
run 10
"""
LAMMPS_BED = HEAD + """boundary p f p
region box block 0 40 0 40 -0.5 0.5 units box
create_box 2 box
create_atoms 2 single 22.5 20 0 units box
create_atoms 2 single 17.5 20 0 units box
set type 2 diameter 2.0 density 1.02
group sw type 2
""" + SWIMMER + "write_restart restart.sw\n"

RESUMED = HEAD + "read_restart restart.sw\n" + SWIMMER


def test_a_restart_of_another_stroke_is_refused_by_name(tmp_path):
    from conftest import run_lammps
    run_lammps(LAMMPS_BED.format(period=1), tmp_path)
    proc = run_lammps(RESUMED.format(period=0.5), tmp_path, check=False, name="in.resumed")
    assert proc.returncode != 0
    assert re.search(r"Fix swimmer s: the restart file was written by another swimmer: period "
                     r"0.5 \(the restart file's: 1\); its frequency F = D\+/4T was 1, this "
                     r"fix's is 2", error_line(proc)), error_line(proc)
    assert run_lammps(RESUMED.format(period=1), tmp_path, check=False,
                      name="in.resumed").returncode == 0


def test_the_deck_refuses_a_restart_of_another_bed(tmp_path):
    # a restart file of the free-surface deck (1112 atoms) given to the bulk deck (1110)
    for name in ("in.bulk", "data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / name, tmp_path / name)
    shutil.copy(SOURCE / "examples" / "free_surface" / "data.free_surface", tmp_path)
    (tmp_path / "in.make").write_text(
        "atom_style sphere\ndimension 2\nboundary p fm p\nread_data data.free_surface\n"
        "write_restart restart.other\n")
    subprocess.run([str(BUILD / "lmp_sandswim"), "-in", "in.make", "-log", "none"],
                   cwd=tmp_path, check=True, capture_output=True, env=env_with_python())
    proc = subprocess.run([str(BUILD / "lmp_sandswim"), "-in", "in.bulk", "-log", "none",
                           "-var", "potentials", str(SOURCE / "potentials"), "-var", "resume",
                           "restart.other"], cwd=tmp_path, capture_output=True, text=True,
                          env=env_with_python(), timeout=120)
    assert proc.returncode == 1
    assert ("ERROR: -var resume restart.other holds 1112 atoms, the bed data.bulk of this deck "
            "1110 (its grains and the swimmer): it is a restart file of another deck or bed"
            ) in error_line(proc), error_line(proc)


def bulk_deck(tmp_path, *args):
    return subprocess.run([str(BUILD / "lmp_sandswim"), "-in", "in.bulk", "-log", "none",
                           "-var", "potentials", str(SOURCE / "potentials"), "-var", "frequency",
                           "4", "-var", "image", "no", *args], cwd=tmp_path, capture_output=True,
                          text=True, env=env_with_python(), timeout=300)


@pytest.fixture(scope="module")
def bulk_restart(tmp_path_factory):
    """The bulk deck, one fast stroke with a restart file every half stroke."""
    d = tmp_path_factory.mktemp("bulk")
    for name in ("in.bulk", "data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / name, d / name)
    proc = bulk_deck(d, "-var", "strokes", "1", "-var", "restart_every", "0.5")
    assert proc.returncode == 0, error_line(proc)
    restarts = sorted(d.glob("restart.bulk.*"), key=lambda p: int(p.suffix[1:]))
    assert len(restarts) == 2
    return d, restarts[0].name


# issue 19, class 7: a resume with other physics than the restart's (preset, timestep,
# pair style) ran without a word; the restart carries them (fix resume/knobs) and
# the resume names the knob, the restart's value and this run's
@pytest.mark.parametrize("knob, value, restarts", [
    ("contacts", "hard", "medium"), ("timestep", "5e-5", "0"),
    ("pair", "granular", "granular/disk")])
def test_the_deck_refuses_a_resume_with_other_physics(bulk_restart, knob, value, restarts):
    folder, restart = bulk_restart
    proc = bulk_deck(folder, "-var", "resume", restart, "-var", knob, value)
    assert proc.returncode == 1, proc.stdout[-2000:]
    assert (f"ERROR: -var {knob}: the restart file was written with {knob} {restarts}, this "
            f"run has {knob} {value}: the resumed run would continue with other physics; "
            f"resume with -var {knob} {restarts}") in error_line(proc), error_line(proc)


def test_the_deck_resumes_with_the_same_physics(bulk_restart):
    folder, restart = bulk_restart
    # the same value written otherwise is the same knob (0 = 0.0)
    proc = bulk_deck(folder, "-var", "resume", restart, "-var", "timestep", "0.0")
    assert proc.returncode == 0, error_line(proc)
    assert "the restart's knobs agree" in proc.stdout


@cli
def test_a_checkpoint_that_does_not_fit_leaves_no_partial_file(tmp_path):
    # a file-size limit (as a full disk) makes the checkpoint's write fail: the error
    # names it and the partial restart file is removed, not left as ck.bin.tmp
    scene = write_scene(tmp_path, dump_every=0, dump="")
    text = "".join(ln + "\n" for ln in scene.read_text().splitlines() if not ln.startswith("dump"))
    scene.write_text(text)
    proc = subprocess.run(["bash", "-c", f"trap '' XFSZ; ulimit -f 20; exec {EDMD_CLI} "
                           f"{scene.name}"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 1, proc.stderr
    assert "ERROR: writing checkpoint './ck.bin' failed: File too large" in proc.stderr
    assert not (tmp_path / "ck.bin.tmp").exists()
