"""``python -m sandswim.scene check`` (issue 19, classes 5 and 6): a message, never a
traceback, and the engines' own validation through the engines' parsers, so that
check and run cannot disagree.  Each case is the command line on a copy of the
bulk example with one thing broken.
"""

import os
import shutil
import subprocess

import pytest

from conftest import EDMD_CLI, LAUNCHER, SOURCE, env_with_python


@pytest.fixture
def bulk(tmp_path):
    for name in ("bulk.scene", "data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / name, tmp_path / name)
    return tmp_path


def check(folder, scene="bulk.scene"):
    return subprocess.run(["/usr/bin/python3", "-m", "sandswim.scene", "check", scene],
                          cwd=folder, capture_output=True, text=True, env=env_with_python(),
                          timeout=60)


def edit(folder, old, new, scene="bulk.scene"):
    p = folder / scene
    text = p.read_text()
    assert old in text
    p.write_text(text.replace(old, new))


def test_the_example_is_ok(bulk):
    proc = check(bulk)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("bulk.scene: ok")


def broken_data(folder, how):
    path = folder / "bad.data"
    if how == "missing":
        pass
    elif how == "folder":
        path.mkdir()
    elif how == "empty":
        path.write_text("")
    elif how == "truncated":
        path.write_bytes((folder / "data.bulk").read_bytes()[:2000])
    elif how == "binary":
        path.write_bytes(bytes(range(256)) * 8)
    shutil.copy(folder / "data.bulk.lmp", folder / "bad.data.lmp")
    edit(folder, "data data.bulk\nbed_info data.bulk.lmp", "data bad.data\nbed_info bad.data.lmp")


@pytest.mark.parametrize("how, message", [
    ("missing", "cannot open data file"),
    ("folder", "data file 'bad.data' is a folder, not a file"),
    ("empty", "data file 'bad.data' is empty"),
    ("truncated", "bad.data:18: the header says 1110 atoms but the Atoms section has"),
    ("binary", "data file 'bad.data' is not a text file (a NUL byte at offset 0)"),
])
def test_a_data_file_the_engines_refuse_is_refused(bulk, how, message):
    broken_data(bulk, how)
    proc = check(bulk)
    assert proc.returncode == 1, proc.stdout
    assert proc.stderr.startswith("ERROR: bulk.scene:10: data bad.data: "), proc.stderr
    assert message in proc.stderr and "Traceback" not in proc.stderr


def test_a_binary_scene_file_is_a_message(bulk):
    (bulk / "bin.scene").write_bytes(bytes(range(256)))
    proc = check(bulk, "bin.scene")
    assert proc.returncode == 1
    assert proc.stderr.startswith("ERROR: scene file 'bin.scene' is not a text file")


@pytest.mark.parametrize("line, message", [
    ("garbage line here\n", "expected 'variable NAME equal VALUE' or 'variable NAME string "
                            "VALUE', got 'garbage line here'"),
])
def test_a_bad_bed_info_line_is_refused(bulk, line, message):
    with open(bulk / "data.bulk.lmp", "a") as fh:
        fh.write(line)
    proc = check(bulk)
    assert proc.returncode == 1 and message in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_non_finite_bed_value_is_refused(bulk):
    p = bulk / "data.bulk.lmp"
    p.write_text(p.read_text().replace("swimmer_dplus equal 6.0", "swimmer_dplus equal nan"))
    proc = check(bulk)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "variable swimmer_dplus needs a number, got 'nan'" in proc.stderr


def test_a_missing_output_folder_is_refused(bulk):
    edit(bulk, "dump dump.bulk.lammpstrj", "dump nowhere/dump.bulk.lammpstrj")
    proc = check(bulk)
    assert proc.returncode == 1
    assert ("the lammps dump file nowhere/dump.bulk.lammpstrj: its folder "
            f"{os.path.join('.', 'nowhere')}") in proc.stderr or "its folder nowhere" in \
        proc.stderr, proc.stderr


# issue 19, class 6: values the EDMD engine refuses when it loads the scene
# (the bed info's ranges, the data against the box, the swimmer's IDs): check
# builds the EDMD system through sandswim._edmd up to the run, so it says what
# the engine says; the engine, run on the same scene, refuses with that message
@pytest.mark.parametrize("file, old, new, message", [
    ("data.bulk.lmp", "bed_lid_density equal 100.0", "bed_lid_density equal -100",
     "variable bed_lid_density: key 'lid_density' must be positive, got -100"),
    ("data.bulk.lmp", "bed_lid_height equal 21.952362228611122", "bed_lid_height equal 1e6",
     "lid_height 1000000 is above the data file's box"),
    ("data.bulk.lmp", "swimmer_anterior equal 1109.0", "swimmer_anterior equal 1110",
     "anterior and posterior must be different atoms, both are 1110"),
    ("data.bulk.lmp", "swimmer_anterior equal 1109.0", "swimmer_anterior equal 1109.5",
     "variable swimmer_anterior is an atom ID, got '1109.5'"),
    ("data.bulk", "\n1 1 1.07174962648 1.39958061374 0.289921251473 0.517615581121 ",
     "\n1 1 1.07174962648 1.39958061374 0.289921251473 500 ",
     "atom 1 at y = 500 is above the data file's box"),
], ids=["lid-density", "lid-height", "anterior-is-posterior", "anterior-not-whole",
        "atom-above-box"])
def test_what_the_edmd_engine_refuses_at_load_check_refuses(bulk, file, old, new, message):
    edit(bulk, old, new, scene=file)
    proc = check(bulk)
    assert proc.returncode != 0, proc.stdout
    assert "Traceback" not in proc.stderr
    assert "the EDMD engine refuses it at load" in proc.stderr and message in proc.stderr, \
        proc.stderr
    if "atom 1 at y" in message:    # and what LAMMPS says of it
        assert "LAMMPS stops on it with its generic 'Did not assign all atoms correctly'" in \
            proc.stderr, proc.stderr
    # the engine itself, on the scene check read, says the same
    scene = subprocess.run(["/usr/bin/python3", "-m", "sandswim.scene", "edmd", "bulk.scene"],
                           cwd=bulk, capture_output=True, text=True, env=env_with_python(),
                           timeout=60)
    assert scene.returncode == 0, scene.stderr
    (bulk / "bulk.edmd").write_text(scene.stdout)
    run = subprocess.run([str(EDMD_CLI), "bulk.edmd", "--run-time", "0"], cwd=bulk,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode != 0 and message in run.stderr, run.stderr


def test_an_anterior_equal_to_the_posterior_is_refused_by_the_deck_too(bulk):
    # LAMMPS ran the mirrored swimmer; the deck gives fix swimmer both IDs, and it
    # refuses them with EDMD's words (and check's)
    edit(bulk, "swimmer_anterior equal 1109.0", "swimmer_anterior equal 1110",
         scene="data.bulk.lmp")
    shutil.copy(SOURCE / "examples" / "bulk" / "in.bulk", bulk / "in.bulk")
    proc = subprocess.run([str(LAUNCHER), "-in", "in.bulk", "-log", "none", "-var", "potentials",
                           str(SOURCE / "potentials"), "-var", "image", "no"], cwd=bulk,
                          capture_output=True, text=True, env=env_with_python(), timeout=120)
    assert proc.returncode != 0
    assert ("ERROR: Fix swimmer: anterior and posterior must be different atoms, both are 1110"
            in proc.stdout + proc.stderr), (proc.stdout + proc.stderr)[-2000:]
