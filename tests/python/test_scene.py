"""sandswim.scene: one scene description, the LAMMPS deck and the EDMD scene from it.

- The committed examples (examples/bulk/in.bulk, bulk.edmd,
  examples/free_surface/in.free_surface, free_surface.edmd) are the
  generator's output of bulk.scene and free_surface.scene, byte for byte.
  SANDSWIM_REGENERATE=1 rewrites them instead of failing.
- Bad scenes fail with a message naming file:line, the key and the value;
  EDMD keys are judged by the EDMD engine's own parser (sandswim._edmd).
- No number is copied: the EDMD scene names bed_info.
- One knob, restart_every (strokes), gives both engines their restart
  files: the deck's restart/resume lines and the EDMD checkpoint keys.
"""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE, env_with_python

pytest.importorskip("sandswim._edmd")
from sandswim import beds  # noqa: E402
from sandswim.scene import Scene, SceneError  # noqa: E402

EXAMPLES = SOURCE / "examples"
GENERATED = [("bulk", "in.bulk", "lammps"), ("bulk", "bulk.edmd", "edmd"),
             ("free_surface", "in.free_surface", "lammps"),
             ("free_surface", "free_surface.edmd", "edmd")]


def generate(folder, engine):
    s = Scene.from_file(EXAMPLES / folder / f"{folder}.scene")
    return s.lammps_deck() if engine == "lammps" else s.edmd_scene()


@pytest.mark.parametrize("folder,name,engine", GENERATED)
def test_committed_examples_are_the_generators_output(folder, name, engine):
    # reference: the generator's text; tolerance: none (byte for byte)
    text = generate(folder, engine)
    path = EXAMPLES / folder / name
    if os.environ.get("SANDSWIM_REGENERATE") == "1":
        path.write_text(text)
    assert path.read_text() == text, (
        f"{path} is not the output of {folder}.scene: regenerate with "
        f"SANDSWIM_REGENERATE=1 (or python -m sandswim.scene)")


def test_frequency_gives_the_period_from_the_beds_dplus():
    # reference: T = D+/(4F) with D+ = swimmer_dplus of data.bulk.lmp (6), F = 0.125
    s = Scene.from_file(EXAMPLES / "bulk" / "bulk.scene")
    info = beds.read_info(EXAMPLES / "bulk" / "data.bulk.lmp")
    assert s.dplus == info["swimmer_dplus"] == 6.0
    assert s.period == 12.0 and s.frequency == 0.125
    keys = s.edmd_keys()
    assert keys["period"] == "12" and keys["run_time"] == "144"     # 3 strokes of 4T


def test_edmd_scene_names_the_bed_info_and_copies_no_number():
    s = Scene.from_file(EXAMPLES / "bulk" / "bulk.scene")
    keys = s.edmd_keys()
    assert keys["bed_info"] == "data.bulk.lmp" and keys["data"] == "data.bulk"
    for key in ("anterior", "posterior", "lid_height", "lid_density", "dplus"):
        assert key not in keys, key
    # the files both engines write differ by extension only
    assert keys["strokes"] == "strokes.edmd" and "strokes strokes.txt" in s.lammps_deck()


def test_deck_and_edmd_scene_use_the_canonical_names():
    """fix keyword == scene key (the engines' aliases are tested with the engines)."""
    s = Scene.from_file(EXAMPLES / "bulk" / "bulk.scene")
    s.set("bond_k", 2.0e4).set("swimmer_density", 0.5).set("restitution_swimmer", 0.9)
    s.set("swimmer_mass", "fixed").set("lid_restitution", 0.8)
    deck = s.lammps_deck()
    fix = [ln for ln in deck.splitlines() if "anterior ${swimmer_anterior}" in ln][0]
    for word in ("bond_k 20000", "swimmer_density 0.5", "restitution_swimmer 0.9",
                 "swimmer_mass fixed", "strokes strokes.txt"):
        assert word in fix, (word, fix)
    assert "restitution 0.8" in [ln for ln in deck.splitlines() if "height " in ln][0]
    keys = s.edmd_keys()
    assert keys["lid_restitution"] == "0.8" and keys["bond_k"] == "20000"
    assert "restitution_lid" not in keys


def test_scene_values_become_the_decks_index_defaults():
    s = Scene.from_file(EXAMPLES / "free_surface" / "free_surface.scene")
    s.set("run_strokes", 5).set("frequency", 0.25).set("deflate", 0.5).set("preset", "stiff")
    s.set("timestep", 2e-5).set("frames", 2).set("image", "no")
    deck = s.lammps_deck()
    for line in ("variable        strokes index 5", "variable        frequency index 0.25",
                 "variable        deflate index 0.5", "variable        contacts index stiff",
                 "variable        timestep index 2e-05", "variable        frames index 2",
                 "variable        image index no"):
        assert line in deck, line
    assert "wall/lid" not in deck and "far_surface" in deck     # a free surface


def test_start_reaches_both_engines():
    s = Scene.from_file(EXAMPLES / "bulk" / "bulk.scene")
    s.set("start", 1.5)
    deck = s.lammps_deck()
    assert "start ${start}" in deck and "variable        start index 1.5" in deck
    keys = s.edmd_keys()
    assert keys["start"] == "1.5" and keys["run_time"] == "145.5"
    # the documented alias is read as the canonical name
    t = Scene.from_text("swimmer_start 2\nrestitution_lid 0.5\n")
    assert t.get("start") == "2" and t.get("lid_restitution") == "0.5"


def test_restart_every_gives_both_engines_their_restart_files():
    """restart_every N (strokes): the deck writes restart.bulk.<step> every N
    strokes and resumes from -var resume; the EDMD scene checkpoints every 4TN
    time units to restart.bulk.edmd; 0 turns both off."""
    s = Scene.from_file(EXAMPLES / "bulk" / "bulk.scene")
    assert s.restart_every == 1.0                     # the committed scene: once a stroke
    s.set("restart_every", 0.5)
    deck = s.lammps_deck()
    assert "variable        restart_every index 0.5" in deck
    assert "variable        resumed equal is_defined(variable,resume)" in deck
    assert 'if "${restart_steps} > 0" then "restart ${restart_steps} restart.bulk.*"' in deck
    assert 'if "${resumed}" then "read_restart ${resume}" else "read_data ${bed}"' in deck
    assert "dump.bulk.resumed-$(step).lammpstrj" in deck
    # the run in segments that end at the restart points, up to the same final step
    assert "run             $(v_segment_end) upto" in deck and "jump SELF segment" in deck
    keys = s.edmd_keys()
    assert keys["checkpoint_every"] == "24"           # half a stroke of 4T = 48
    assert keys["checkpoint"] == "restart.bulk.edmd"
    s.set("checkpoint", "state")
    assert s.edmd_keys()["checkpoint"] == "state.edmd" and '"restart ${restart_steps} state.*"' \
        in s.lammps_deck()
    s.set("restart_every", 0)
    deck = s.lammps_deck()
    assert "restart" not in deck.split("# ---- knobs")[1] and "segment" not in deck
    assert "run             ${nrun} upto" in deck
    assert "checkpoint" not in s.edmd_keys() and "checkpoint_every" not in s.edmd_keys()
    # the free surface's profile, like the dump, goes to a new file on resume
    f = Scene.from_file(EXAMPLES / "free_surface" / "free_surface.scene").lammps_deck()
    assert "surface.resumed-$(step).txt" in f and "file ${surface_file}" in f


def write_scene(tmp_path, text):
    p = tmp_path / "x.scene"
    p.write_text(text)
    return p


@pytest.mark.parametrize("text,message", [
    ("gravity 1\nbogus 3\n", "x.scene:2: unknown key 'bogus'"),
    ("gravity 1\n\ntc -1\n", "x.scene:3: key 'tc' must not be negative, got -1"),
    ("restitution_grain 1.5\n", "x.scene:1: key 'restitution_grain'"),
    ("preset rubber\n", "x.scene:1: key 'preset' is one of soft, medium, stiff, hard, kn1e7, "
                          "kn1e8, got 'rubber'"),
    ("timestep -1e-4\n", "x.scene:1: key 'timestep' must be 0 (the preset's) or positive, "
                         "got '-1e-4'"),
    ("frames 0\n", "x.scene:1: key 'frames' must be at least 1, got '0'"),
    ("run_strokes two\n", "x.scene:1: key 'run_strokes' needs a whole number, got 'two'"),
    ("image maybe\n", "x.scene:1: key 'image' is yes or no, got 'maybe'"),
    ("kn 0\n", "x.scene:1: key 'kn' must be positive, got '0'"),
    ("frequency 0.1\nperiod 2\n", "x.scene:1: key 'frequency' and key 'period' (at "),
    ("gravity 1\ngravity 2\n", "x.scene:2: key 'gravity' given twice (first at "),
    ("start 1\nswimmer_start 2\n", "x.scene:2: key 'start' given twice"),
    ("run_time 10\n", "x.scene:1: key 'run_time' is set by the scene from run_strokes"),
    ("checkpoint_every 10\n", "x.scene:1: key 'checkpoint_every' is set by the scene from "
                              "restart_every"),
    ("restart_every -1\n", "x.scene:1: key 'restart_every' must be 0 (no restart files) or a "
                           "positive number of strokes, got '-1'"),
    ("restart_every often\n", "x.scene:1: key 'restart_every' needs a number (strokes), "
                              "got 'often'"),
    ("dplus\n", "x.scene:1: key 'dplus' has no value"),
    ("dplus 6 8\n", "x.scene:1: key 'dplus' takes one value, got also '8'"),
])
def test_bad_scene_names_file_line_key_and_value(tmp_path, text, message):
    with pytest.raises(SceneError) as err:
        Scene.from_file(write_scene(tmp_path, text))
    assert message in str(err.value)


def test_deck_refuses_what_it_cannot_honour(tmp_path):
    base = (EXAMPLES / "bulk" / "bulk.scene").read_text()
    for extra, message in (("restitution_grain 0.5\n", "the DEM's preset medium gives 0.7"),
                           ("boundary_y periodic\n", "'boundary_y' periodic has no counterpart"),
                           ("mass_rule area\n", None)):
        text = base.replace("mass_rule volume", "") + extra if extra.startswith("mass_rule") \
            else base + extra
        s = Scene.from_text(text, base=EXAMPLES / "bulk", source="b.scene")
        with pytest.raises(SceneError) as err:
            s.lammps_deck()
        assert (message or "'mass_rule' area has no counterpart") in str(err.value)


def test_python_object_round_trips_through_a_file(tmp_path):
    s = Scene(data="data.bulk", gravity=1.0, lid=True, swimmer=True, frequency=0.125,
              run_strokes=2, bond_k=2e4, name="mine", base=EXAMPLES / "bulk")
    assert s.keys() == {"data": "data.bulk", "gravity": "1", "lid": "on", "swimmer": "on",
                        "frequency": "0.125", "run_strokes": "2", "bond_k": "20000"}
    s.to_file(tmp_path / "mine.scene")
    t = Scene.from_file(tmp_path / "mine.scene")
    assert t.keys() == s.keys() and t.name == "mine"
    with pytest.raises(SceneError, match=r"Scene\(\): key 'deflate' must be in \(0, 1\]"):
        s.set("deflate", 2)
    # one of period and frequency: unset the one to set the other
    with pytest.raises(SceneError, match="are one choice"):
        t.set("period", 12)
    assert t.unset("frequency").set("period", 12).period == 12.0
    t.unset("period").set("frequency", 0.125)
    # the same scene, from Python or from the file, gives the same EDMD keys
    t.base = s.base
    assert t.edmd_keys() == s.edmd_keys()


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "sandswim.scene", *args], cwd=cwd,
                          capture_output=True, text=True, env=env_with_python(), timeout=120)


def test_cli_writes_both_files_and_fails_cleanly(tmp_path):
    folder = EXAMPLES / "bulk"
    committed = (folder / "in.bulk").read_text()
    deck = run_cli("deck", "bulk.scene", cwd=folder)
    assert deck.returncode == 0, deck.stderr
    assert deck.stdout == Scene.from_file(folder / "bulk.scene").lammps_deck()
    edmd = run_cli("edmd", "bulk.scene", cwd=folder)
    assert edmd.returncode == 0 and edmd.stdout.startswith("# The paper's")
    bad = run_cli("deck", str(write_scene(tmp_path, "tc nope\n")))
    assert bad.returncode == 1
    assert "ERROR: " in bad.stderr and "x.scene:1: key 'tc' needs a number, got 'nope'" in \
        bad.stderr
    dry = run_cli("run", "--engine", "lammps", "--np", "2", "--dry-run",
                  str(folder / "bulk.scene"), "--", "-var", "strokes", "1")
    assert dry.returncode == 0, dry.stderr
    assert f"cd {folder}" in dry.stdout
    assert "mpirun -np 2" in dry.stdout and "lmp_sandswim -in in.bulk -var strokes 1" in dry.stdout
    # a dry run writes nothing (the committed deck stays as it is)
    assert (folder / "in.bulk").read_text() == committed


def test_generated_edmd_scene_loads_with_the_beds_numbers(tmp_path):
    """The EDMD engine reads the generated scene and takes the lid height and the
    swimmer's IDs from the bed (bed_info)."""
    from sandswim import edmd
    src = EXAMPLES / "bulk"
    for f in ("bulk.scene", "data.bulk", "data.bulk.lmp"):
        (tmp_path / f).write_bytes((src / f).read_bytes())
    s = Scene.from_file(tmp_path / "bulk.scene")
    path = s.write_engine_file("edmd")
    sim = edmd.from_scene_file(path)
    text = dict(ln.split(None, 1) for ln in sim.scene_text.splitlines() if ln.strip())
    info = beds.read_info(src / "data.bulk.lmp")
    assert int(text["anterior"]) == info["swimmer_anterior"]
    assert int(text["posterior"]) == info["swimmer_posterior"]
    assert float(text["period"]) == 12.0 and float(text["dplus"]) == 6.0
    # relax raises the lid from the bed's height (docs/edmd.md): not below it
    assert sim.lid_height >= info["bed_lid_height"]


@pytest.mark.parametrize("preset, warned", [("hard", True), ("medium", False)])
def test_deck_warns_when_the_bed_was_settled_with_another_preset(tmp_path, preset, warned):
    """The example bed is settled with the medium preset (its bed_info says so):
    a run with the hard preset is told, in its log, that the bed's overlaps are
    sized for medium and how to settle it with hard (reference: the quick
    sweep's hard runs on medium beds, which burst; docs/results.md)."""
    from conftest import LAUNCHER
    src = EXAMPLES / "bulk"
    for f in ("bulk.scene", "data.bulk", "data.bulk.lmp"):
        (tmp_path / f).write_bytes((src / f).read_bytes())
    assert beds.read_info(tmp_path / "data.bulk.lmp")["bed_preset"] == "medium"
    s = Scene.from_file(tmp_path / "bulk.scene")
    s.set("preset", preset)
    s.set("image", False)
    path = s.write_engine_file("lammps")
    proc = subprocess.run([str(LAUNCHER), "-in", path.name, "-var", "steps", "1",
                           "-var", "potentials", str(SOURCE / "potentials"), "-log", "none"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env=env_with_python())
    assert proc.returncode == 0, proc.stdout[-2000:]
    line = ("WARNING: the bed was settled with preset medium, this run uses hard: its "
            "overlaps are sized for medium")
    assert (line in proc.stdout) == warned, proc.stdout[-2000:]
    if warned:
        assert "(python3 -m sandswim.beds bed --preset hard)" in proc.stdout
        # not checked: a bed whose info does not name its preset (an older bed
        # tool's), and an EDMD-made bed (no overlaps; its info has only the
        # preset and the bed's numbers, not the settling's, as rung 5's beds)
        info = tmp_path / "data.bulk.lmp"
        text = info.read_text()
        for kept in ([ln for ln in text.splitlines(True) if "bed_preset" not in ln],
                     [ln.replace("string medium", "string edmd") for ln in
                      text.splitlines(True) if "bed_overlap" not in ln]):
            info.write_text("".join(kept))
            again = subprocess.run([str(LAUNCHER), "-in", path.name, "-var", "steps", "1",
                                    "-var", "potentials", str(SOURCE / "potentials"), "-log",
                                    "none"], cwd=tmp_path, capture_output=True, text=True,
                                   timeout=300, env=env_with_python())
            assert again.returncode == 0, again.stdout[-2000:]
            assert "WARNING: the bed was settled" not in again.stdout


@pytest.mark.parametrize("module", ["sandswim.scene", "sandswim.scene_deck"])
def test_module_doctest(module):
    import doctest
    import importlib
    failures, tried = doctest.testmod(importlib.import_module(module))
    assert failures == 0 and tried > 0


def bed_scene(tmp_path, **keys):
    """A scene on a copy of the bulk example's bed in tmp_path."""
    import shutil
    for f in ("data.bulk", "data.bulk.lmp"):
        shutil.copy(EXAMPLES / "bulk" / f, tmp_path / f)
    s = Scene(name="bed", base=tmp_path, data="data.bulk", mass_rule="volume",
              initial_overlap="relax", gravity=1, lid=True, **keys)
    s.description = ["the bulk bed, no swimmer"]
    return s


def test_a_scene_without_a_swimmer_runs_in_both_engines(tmp_path):
    """A scene is a scene without a swimmer too: both engines run the bed under the
    lid for its duration and dump its frames (reference: the scene's own keys,
    frames over the duration).  The bed's top: in the DEM within 1 % of the
    committed lid height (the bed was settled with this preset: at rest); in EDMD
    above it but within 5 % (``initial_overlap relax`` moves the DEM bed's
    overlapping grains apart, about 1 % of a diameter per contact over some 20
    layers, so hard disks take more room)."""
    from sandswim.dumps import read_dump
    s = bed_scene(tmp_path, swimmer=False, duration=0.2, frames=2, image=False)
    deck = s.lammps_deck()
    assert "fix             sw " not in deck and "strokes" not in deck.split("# ----")[1]
    assert s.edmd_keys()["run_time"] == "0.2" and s.edmd_keys()["dump_every"] == "0.1"
    lmp = s.run("lammps", args=["-log", "log.bed", "-screen", "none"], capture_output=True,
                text=True, timeout=600, env=env_with_python())
    assert lmp.returncode == 0, (tmp_path / "log.bed").read_text()[-2000:]
    ed = s.run("edmd", capture_output=True, text=True, timeout=600)
    assert ed.returncode == 0, ed.stderr
    lid = beds.read_info(tmp_path / "data.bulk.lmp")["bed_lid_height"]
    tops = {}
    for dump in ("dump.bed.lammpstrj", "dump.bed.edmd"):
        frames = read_dump(tmp_path / dump)
        assert len(frames) >= 2, dump
        tops[dump] = float(max(frames[-1]["y"] + frames[-1]["radius"]))
    assert tops["dump.bed.lammpstrj"] == pytest.approx(lid, rel=0.01)
    assert lid < tops["dump.bed.edmd"] < 1.05 * lid


def test_a_scene_without_a_swimmer_needs_its_duration(tmp_path):
    s = bed_scene(tmp_path, swimmer=False)
    with pytest.raises(SceneError, match="without a swimmer needs 'duration T'"):
        s.lammps_deck()
    with pytest.raises(SceneError, match="without a swimmer needs 'duration T'"):
        s.edmd_scene()
    with pytest.raises(SceneError, match="key 'duration' is the run of a scene without a swimmer"):
        bed_scene(tmp_path, swimmer=True, duration=1.0, frequency=0.125)
