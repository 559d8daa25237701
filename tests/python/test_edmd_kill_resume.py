"""A real kill -9 of ``sandswim-edmd``, then ``--resume``: every output reads as one history.

Issue 9 ("nothing lost"): the stroke, thermo and dump files of a run killed
at an arbitrary instant after a checkpoint and resumed from that checkpoint
must equal those of the uninterrupted run (the stroke file's
``# restart after stroke K`` marker aside), with no row, line or frame
repeated or torn.  Reference: the uninterrupted run of the same scene; the
engine is deterministic, so the comparison is exact (byte for byte).
The kill instants are seeded, so the test is repeatable.
"""

import os
import random
import signal
import subprocess
import time

import pytest

from conftest import EDMD_CLI

edmd = pytest.importorskip("sandswim.edmd")
datafile = pytest.importorskip("sandswim.datafile")
strokes = pytest.importorskip("sandswim.strokes")
read_strokes, read_strokes_text = strokes.read_strokes, strokes.read_strokes_text

RUN_TIME = 40.0           # ten strokes of T = 1
CHECKPOINT_EVERY = 3.0    # not a stroke multiple: the kill lands inside strokes


def write_scene(folder):
    bed = edmd.lattice_bed(columns=30, layers=14, swimmer=True, dplus=4.0, seed=11)
    datafile.write_data_file(folder / "bed.data", bed["positions"], bed["diameters"],
                             bed["densities"], bed["box"], ids=bed["ids"], types=bed["types"])
    (folder / "scene.edmd").write_text(f"""\
data bed.data
gravity 1
lid on
swimmer on
anterior 1
posterior 2
dplus 4
period 1
temperature 0.2
run_time {RUN_TIME}
strokes strokes.txt
thermo_every 0.25
thermo thermo.txt
dump_every 2
dump dump.txt
checkpoint_every {CHECKPOINT_EVERY}
checkpoint run.ckpt
""")


def outputs(folder):
    return {name: (folder / name).read_text() for name in ("strokes.txt", "thermo.txt",
                                                           "dump.txt")}


def without_marker(text):
    return "".join(l for l in text.splitlines(keepends=True)
                   if not l.startswith("# restart after stroke"))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reference")
    write_scene(folder)
    start = time.time()
    proc = subprocess.run([EDMD_CLI, "scene.edmd", "--quiet"], cwd=folder, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return outputs(folder), time.time() - start


def test_killed_and_resumed_runs_equal_the_uninterrupted_one(tmp_path, reference):
    ref, wall = reference
    cut = 0    # kills after which the files held more than the checkpoint covers
    for seed in (1, 2, 3):
        cut += kill_and_resume(tmp_path / f"seed{seed}", ref, wall, seed)
    # at least one kill left rows, lines or frames past its checkpoint for the
    # resume to cut (else the test would not exercise the cutting at all)
    assert cut >= 1


def kill_and_resume(tmp_path, reference, wall, seed):
    tmp_path.mkdir()
    write_scene(tmp_path)
    ckpt = tmp_path / "run.ckpt"
    proc = subprocess.Popen([EDMD_CLI, "scene.edmd", "--quiet"], cwd=tmp_path,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    # wait for the first checkpoint, then kill at a seeded instant after it
    deadline = time.time() + 300
    while not ckpt.exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.005)
    # the first checkpoint comes after 3 of 40 time units: kill within the rest
    time.sleep(random.Random(seed).uniform(0.1, 0.7) * wall)
    if proc.poll() is not None:
        pytest.fail(f"the run ended before it could be killed (rc {proc.returncode}); "
                    "make RUN_TIME longer")
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    at_checkpoint = edmd.load_checkpoint(str(ckpt)).time
    killed_lines = (tmp_path / "thermo.txt").read_text().count("\n")
    ckpt_lines = sum(1 for l in reference["thermo.txt"].splitlines()
                     if l and not l.startswith("#") and float(l.split()[0]) <= at_checkpoint)

    resumed = subprocess.run([EDMD_CLI, "scene.edmd", "--resume", "run.ckpt", "--quiet"],
                             cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    got = outputs(tmp_path)
    # the stroke file: the resume's one marker (every kill lands after the
    # first checkpoint), otherwise the uninterrupted file
    assert got["strokes.txt"].count("# restart after stroke") == 1
    assert without_marker(got["strokes.txt"]) == reference["strokes.txt"]
    assert got["thermo.txt"] == reference["thermo.txt"]
    assert got["dump.txt"] == reference["dump.txt"]
    # and the one reader reads both as the same history
    a, b = read_strokes(tmp_path / "strokes.txt"), read_strokes_text(reference["strokes.txt"])
    assert list(a["stroke"]) == list(b["stroke"]) == [float(k) for k in range(1, 11)]
    assert not a.partial
    return killed_lines > ckpt_lines + 1
