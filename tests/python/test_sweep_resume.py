"""A killed sweep resumes, and nothing stale survives it (issues 19 and 20).

Claims, each a case that went wrong before:

1. A sweep killed with ``kill -9`` leaves Snakemake's lock; the next sweep
   tells it from a running sweep: it refuses while the killed sweep's runs
   still work in the folder (naming them), and once they are gone it says
   the lock is stale, removes it and resumes the run from its last restart
   (every stroke once).  A second sweep started while one runs is refused.
2. A table never outlives its results: with a run's result gone, the next
   sweep removes the table and gathers it again (not "Nothing to be done"),
   a dry run plans that and changes nothing, and a run that starts removes
   its case's table.
3. A bed being made shows its progress (its log's latest line).
4. A dry run creates nothing; ``--profile tiny.json`` in the current folder
   works inside Snakemake; ``sweep --help`` shows every verb; the claims'
   "Regenerate" line names its ``--out``.

The runs are EDMD runs of the committed bulk bed (D+ = 6) at F = 2 (a stroke
is about a second of CPU).
"""

import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import pytest

from conftest import SOURCE, env_with_python, place_bed

sweep = pytest.importorskip("sandswim.sweep")
pytest.importorskip("sandswim._edmd")
if shutil.which("snakemake") is None:
    pytest.skip("snakemake (Debian package) is not installed", allow_module_level=True)


def profile_file(folder, strokes):
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p.update(name="tiny", dplus=[6], frequencies=[2.0], strokes=strokes, discard=0, seeds=[1])
    p.pop("trace")
    p["cases"] = {"bulk": dict(p["cases"]["bulk"])}
    p["engines"] = {"edmd": {"tc": 0.001}}
    p["engines_default"] = ["edmd"]
    path = folder / "tiny.json"
    path.write_text(json.dumps(p))
    return path



def cli(args, cwd=None, timeout=600):
    proc = subprocess.run([sys.executable, "-m", "sandswim", "sweep", *args], cwd=cwd,
                          env=env_with_python(), capture_output=True, text=True,
                          timeout=timeout)
    return proc, proc.stdout + proc.stderr


def wait_for(check, what, timeout=300):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if check():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_killed_sweep_resumes_and_a_running_one_is_not_disturbed(tmp_path):
    out = tmp_path / "out"
    place_bed(out)
    prof = profile_file(tmp_path, strokes=6)
    point = sweep.points(sweep.load_profile(prof))[0]
    strokes = out / point.dir / "strokes.edmd"
    argv = [sys.executable, "-m", "sandswim", "sweep", "--profile", str(prof), "--out",
            str(out), "--cores", "1", "--", "--quiet"]
    first = subprocess.Popen(argv, env=env_with_python(), start_new_session=True,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(lambda: strokes.exists() and sweep._completed(strokes) >= 1
                 and (out / point.dir / "restart.edmd").exists(), "the first stroke")
        # freeze the sweep, its Snakemake, the run and the engine where they are: the run
        # must not finish while the test looks (a loaded machine's CLI calls take seconds)
        os.killpg(first.pid, signal.SIGSTOP)
        # a second sweep in the same folder is refused while the first runs
        proc, text = cli(["--profile", str(prof), "--out", str(out), "--cores", "1"])
        assert proc.returncode == 2 and "that is still running (pid" in text, text[-2000:]
        # kill -9 the sweep and its Snakemake: the run and its engine go on, orphaned
        record = json.loads((out / ".snakemake/sandswim-sweep.json").read_text())
        for pid in (record["pid"], record["snakemake"]):
            os.kill(pid, signal.SIGKILL)
        first.wait()
        proc, text = cli(["--profile", str(prof), "--out", str(out), "--cores", "1"])
        assert proc.returncode == 2 and "processes are still working in it" in text \
            and "sandswim" in text, text[-2000:]
    finally:
        os.killpg(first.pid, signal.SIGKILL)        # the orphaned run and engine
    wait_for(lambda: not sweep.lock.processes_in(out), "the orphans to end", 30)
    assert not (out / point.result).exists()
    assert sweep.lock.locks(out)                    # the dead sweep's lock is still there
    proc, text = cli(["--profile", str(prof), "--out", str(out), "--cores", "1", "--",
                      "--quiet"])
    assert proc.returncode == 0, text[-3000:]
    assert "is locked by a sweep that is no longer running" in text
    assert "LockException" not in text
    meta, rows = sweep.read_result(out / point.result)
    assert [r["stroke"] for r in rows] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert "# restart after stroke" in strokes.read_text()
    assert not sweep.lock.locks(out)


def test_a_table_never_outlives_its_results(tmp_path):
    out = tmp_path / "out"
    place_bed(out)
    prof = profile_file(tmp_path, strokes=2)
    point = sweep.points(sweep.load_profile(prof))[0]
    table = out / "tables/bulk.csv"
    proc, text = cli(["--profile", str(prof), "--out", str(out), "--cores", "1", "--",
                      "--quiet"])
    assert proc.returncode == 0 and table.exists(), text[-3000:]
    # a rerun that failed leaves no result (Snakemake removes it first): here, by hand
    (out / point.result).unlink()
    before = table.read_text()
    proc, text = cli(["--profile", str(prof), "--out", str(out), "--cores", "1", "--dry-run"])
    assert proc.returncode == 0, text[-3000:]
    assert "is older than its results" in text and "the sweep would gather it again" in text
    assert "rule run:" in text and "rule gather:" in text, text[-3000:]
    assert table.read_text() == before            # a dry run changes nothing
    proc, text = cli(["--profile", str(prof), "--out", str(out), "--cores", "1", "--",
                      "--quiet"])
    assert proc.returncode == 0, text[-3000:]
    assert "removed, the sweep gathers it again" in text and "Nothing to be done" not in text
    assert (out / point.result).exists() and table.exists()
    # a run that starts removes its case's table (here the job verb by itself)
    (out / point.result).unlink()
    proc = subprocess.run([sys.executable, "-m", "sandswim.sweep", "point", "--profile",
                           str(prof), "--case", "bulk", "--engine-setting", point.engine,
                           "--dplus", "6", "--frequency", "2", "--seed", "1", "--out", str(out),
                           "--quiet"], env=env_with_python(), capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert not table.exists() and "tables/bulk.csv removed" in proc.stderr


def test_dry_run_relative_profile_and_help(tmp_path):
    prof = profile_file(tmp_path, strokes=2)
    # the profile named relative to the current folder, the default output folder
    proc, text = cli(["--profile", prof.name, "--dry-run"], cwd=tmp_path)
    assert proc.returncode == 0, text[-3000:]
    assert "rule run:" in text and "rule bed:" in text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tiny.json"]   # nothing created
    proc, text = cli(["--profile", prof.name, "--out", "a/b/c", "--dry-run"], cwd=tmp_path)
    assert proc.returncode == 0 and not (tmp_path / "a").exists(), text[-3000:]
    proc, text = cli(["--help"])
    assert proc.returncode == 0
    for verb in ("run", "point", "bed", "gather", "refresh", "figures", "trace", "claims",
                 "size"):
        assert f"=== sweep {verb} ===" in text, verb
    for option in ("--cluster", "--partition", "--account", "--max-runtime", "--upto",
                   "--page", "--allow-missing"):
        assert option in text, option
    # the claims' "Regenerate" line names the folder it read
    folder = SOURCE / "results/sweep/quick"
    proc, text = cli(["claims", "--profile", "quick", "--out", str(folder)])
    assert proc.returncode == 0, text[-3000:]
    assert f"Regenerate: `python3 -m sandswim sweep claims --profile quick --out {folder}`" \
        in text
    # the cluster's options without a cluster, a bad time: refused with the option named
    proc, text = cli(["--profile", prof.name, "--partition", "x", "--dry-run"], cwd=tmp_path)
    assert proc.returncode == 2 and "add --cluster slurm" in text
    proc, text = cli(["--profile", prof.name, "--cluster", "slurm", "--max-runtime", "1h",
                      "--dry-run"], cwd=tmp_path)
    assert proc.returncode == 2 and "--max-runtime '1h' is not a SLURM time" in text


def test_a_bed_being_made_shows_its_progress(tmp_path):
    import threading
    beds = tmp_path / "beds"
    beds.mkdir()
    (beds / "bulk_D6_seed1.log").write_text("bulk_D6_seed1.data: settling: t 5, CPU 1.0 s\n")
    (beds / "bulk_D4_seed1.log").write_text("done\n")
    (beds / "bulk_D4_seed1.data").write_text("")          # made: not shown
    said, stop = [], threading.Event()
    watcher = threading.Thread(target=sweep.workflow.bed_progress,
                               args=(tmp_path, stop, said.append, 0.05))
    watcher.start()
    time.sleep(0.3)
    stop.set()
    watcher.join()
    assert said == ["sandswim sweep: bed bulk_D6_seed1.data: settling: t 5, CPU 1.0 s"]


@pytest.mark.parametrize("how", ["SIGTERM", "Ctrl-C"])
def test_a_stopped_cheapest_first_sweep_starts_no_further_run(tmp_path, how):
    """``--cheapest-first`` asks Snakemake for one run at a time.  A SIGTERM to the
    sweep (``kill``), or Ctrl-C (SIGINT to its process group, as a terminal sends
    it), while a run works used to end that run only: the sweep said "failed ...
    going on with the next" and started the next run (found stopping the
    paper_subset sweep).  Now it stops, says so, names the unfinished run, and the
    next run never starts.  The run that was working stops too, with its engine:
    a SIGTERM used to reach Snakemake alone, whose local executor then waited
    for the run to finish (found when a paused paper_subset run went on after
    the sweep was told to stop).  The run is 40 strokes of a third of a second,
    so that it cannot finish while the sweep stops."""
    out = tmp_path / "out"
    place_bed(out)
    p = json.loads(profile_file(tmp_path, strokes=40).read_text())
    p.update(frequencies=[2.0, 1.0])
    prof = tmp_path / "two.json"
    prof.write_text(json.dumps(p))
    profile = sweep.load_profile(prof)
    first, second = sorted(sweep.points(profile), key=lambda q: -q.frequency)  # F = 2 cheaper
    strokes = out / first.dir / "strokes.edmd"
    child = subprocess.Popen([sys.executable, "-m", "sandswim", "sweep", "--profile", str(prof),
                              "--out", str(out), "--cores", "1", "--cheapest-first", "--",
                              "--quiet"], env=env_with_python(), start_new_session=True,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        wait_for(lambda: strokes.exists() and sweep._completed(strokes) >= 1, "the first stroke")
        if how == "SIGTERM":
            child.send_signal(signal.SIGTERM)
        else:
            os.killpg(child.pid, signal.SIGINT)
        text = child.communicate(timeout=120)[0]
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
    assert child.returncode != 0, text[-3000:]
    assert f"stopped by {how}; no further run starts" in text, text[-3000:]
    assert "going on with the next" not in text, text[-3000:]
    assert not (out / second.dir).exists(), "the next run started after the stop"
    # the run that was working stopped with the sweep, is named as unfinished, and
    # no engine works in the folder once the sweep has returned
    assert not (out / first.result).exists(), "the working run went on to its end"
    assert str(first.dir) in text and "sweep again to resume" in text, text[-3000:]
    assert sweep._completed(strokes) < 40
    wait_for(lambda: not sweep.lock.processes_in(out), "the run's engine to end", 5)


def test_descendants_are_the_whole_tree_below_a_process():
    """A SIGTERM to the sweep stops Snakemake and everything below it (lock.descendants):
    a shell's two children, one of them a grandchild through a second shell."""
    proc = subprocess.Popen(["sh", "-c", "sleep 30 & sh -c 'sleep 31; true' & wait"])
    try:
        wait_for(lambda: len(sweep.lock.descendants(proc.pid)) == 3, "the tree", 10)
        cmds = sorted(pathlib.Path(f"/proc/{p}/cmdline").read_bytes().replace(b"\0", b" ")
                      .decode().strip() for p in sweep.lock.descendants(proc.pid))
        assert cmds == ["sh -c sleep 31; true", "sleep 30", "sleep 31"], cmds
    finally:
        for p in [*sweep.lock.descendants(proc.pid), proc.pid]:
            os.kill(p, signal.SIGKILL)
        proc.wait()
