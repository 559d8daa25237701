"""The sweep on a real SLURM (issue 20): a one-node cluster started on this host.

The test starts munge, slurmctld and slurmd itself, in a temporary folder
(``slurm_cluster.py``: its own key, ``slurm.conf``, ports and logs), runs
sweeps through it with ``--cluster slurm`` (Snakemake's own SLURM
executor) and stops the daemons at the end.  Its claims:

1. A tiny sweep (an EDMD run and a 2-rank LAMMPS run of the committed bulk
   bed, D+ = 6, F = 2), each a chain of two jobs under a 10-minute cap, gives
   byte for byte the results of the same sweep on the local cores, apart from
   ``cpu_seconds`` (the runs resume from their restarts: the stroke file's
   resume rule, ``src/model/stroke_file.h``, and the engines' deterministic
   restarts).  The LAMMPS jobs ask for 2 tasks of one CPU, the cap's time
   and a name that says which run they are; each rank runs one thread.
2. A job that runs past its time limit (``--set-resources run:runtime=1``,
   one minute, for a run of about 100 CPU seconds) is reported as TIMEOUT
   with the run's folder and its logs, the sweep goes on with the other run,
   and the next sweep resumes it from its last restart: every stroke once.
   Before that, Ctrl-C on a sweep cancels its SLURM jobs (none is left queued
   or running).

If SLURM cannot start here, the test says why; it fails (not skips) where
SLURM is installed or in CI (``CI`` or ``SANDSWIM_REQUIRE_SLURM`` set:
``tools/test.sh`` sets the latter).  Wall time: about 3 to 4 minutes on two
busy cores.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from conftest import env_with_python, place_bed
from slurm_cluster import OneNodeSlurm, SlurmUnavailable, missing_programs

sweep = pytest.importorskip("sandswim.sweep")
pytest.importorskip("sandswim._edmd")
if shutil.which("snakemake") is None:
    pytest.skip("snakemake (Debian package) is not installed", allow_module_level=True)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    required = bool(os.environ.get("CI") or os.environ.get("SANDSWIM_REQUIRE_SLURM"))
    slurm = OneNodeSlurm(tmp_path_factory.mktemp("slurm"))
    try:
        slurm.start()
    except SlurmUnavailable as e:
        slurm.stop()
        if required or not missing_programs():
            pytest.fail(f"SLURM could not start on this host: {e}")
        pytest.skip(f"SLURM is not installed here: {e}")
    yield slurm
    slurm.stop()


def tiny_profile(tmp_path, name, strokes, frequencies, engines, cpu_per_time):
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p.update(name=name, dplus=[6], frequencies=list(frequencies), strokes=strokes, discard=0,
             seeds=[1])
    p.pop("trace")
    p["cases"] = {"bulk": dict(p["cases"]["bulk"])}
    p["engines"] = {"edmd": {"tc": 0.001}, "lammps": {"preset": "medium", "ranks": 2}}
    p["engines_default"] = list(engines)
    p["cpu_per_time"] = cpu_per_time
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(p))
    return path



def run_sweep(args, env, timeout=900):
    proc = subprocess.run([sys.executable, "-m", "sandswim", "sweep", *args], env=env,
                          capture_output=True, text=True, timeout=timeout)
    return proc, proc.stdout + proc.stderr


def without_cpu_seconds(path):
    """A result's lines but its CPU (the one thing a cluster changes) and the seal,
    whose digest covers the CPU line (``results.seal``)."""
    return [ln for ln in path.read_text().splitlines()
            if not ln.startswith(("# cpu_", "# complete:"))]


def scontrol_job(cluster, job_id):
    out = subprocess.run(["scontrol", "show", "job", job_id], capture_output=True, text=True,
                         env=cluster.env())
    return out.stdout


def test_slurm_sweep_equals_the_local_run(cluster, tmp_path):
    # a rate that makes each run's estimate far above the cap: a chain of 1-stroke jobs
    prof = tiny_profile(tmp_path, "tiny", 2, [2.0], ["edmd", "lammps"],
                        {"edmd": {"6": 1000.0}, "lammps": {"6": 1000.0}})
    local, remote = tmp_path / "local", tmp_path / "slurm"
    place_bed(local)
    place_bed(remote)
    proc, text = run_sweep(["--profile", str(prof), "--out", str(local), "--cores", "2",
                            "--", "--quiet"], env_with_python())
    assert proc.returncode == 0, text[-3000:]
    env = cluster.env(env_with_python())
    proc, text = run_sweep(["--profile", str(prof), "--out", str(remote), "--cluster", "slurm",
                            "--max-runtime", "10"], env)
    assert proc.returncode == 0, text[-5000:]
    profile = sweep.load_profile(prof)
    for point in sweep.points(profile):
        a, b = local / point.result, remote / point.result
        assert without_cpu_seconds(a) == without_cpu_seconds(b), point.result
        # the chain: a first job to stroke 1, then the run's own job; the
        # first link's marker gave way to the last one's
        assert sorted(p.name for p in (remote / point.dir).glob("strokes*.done")) == \
            ["strokes1.done"]
        jobs = (remote / point.dir / "slurm_jobs.txt").read_text().split("\n")
        assert [ln.split()[2:] for ln in jobs if ln] == [["upto", "1"], ["upto", "2"]]
    assert without_cpu_seconds(local / "tables/bulk.csv") != []
    # what the LAMMPS jobs asked for: its ranks as tasks of one CPU, the cap, its name
    lammps = [p for p in sweep.points(profile) if p.engine.startswith("lammps")][0]
    first = (remote / lammps.dir / "slurm_jobs.txt").read_text().split()[1]
    job = scontrol_job(cluster, first)
    assert "NumTasks=2" in job and "CPUs/Task=1" in job and "TimeLimit=00:10:00" in job, job
    assert "JobName=sandswim.bulk.lammps_medium.D6.F2.s1.to1" in job, job
    # each rank runs one thread (Snakemake sets OMP_NUM_THREADS to a job's threads)
    logs = sorted((remote / lammps.dir).glob("log.*.lammps"))
    assert logs and all("2 MPI tasks x 1 OpenMP threads" in f.read_text() for f in logs)
    # a second sweep submits nothing; nor does a local one (the chain's marker stays
    # the run's input, so Snakemake sees no change)
    proc, text = run_sweep(["--profile", str(prof), "--out", str(remote), "--cluster", "slurm"],
                           env)
    assert proc.returncode == 0 and "Nothing to be done" in text, text[-3000:]
    proc, text = run_sweep(["--profile", str(prof), "--out", str(remote), "--dry-run"], env)
    assert proc.returncode == 0 and "Nothing to be done" in text, text[-3000:]


def test_slurm_timeout_is_reported_and_resumed(cluster, tmp_path):
    # F = 0.1: a stroke of 60 time units, about 14 CPU s; 7 strokes (about 100 s)
    # outlast SLURM's check of the limit (every 30 s after the minute), the first
    # stroke's restart comes well before it
    prof = tiny_profile(tmp_path, "slow", 7, [2.0, 0.1], ["edmd"], {"edmd": {"6": 0.01}})
    out = tmp_path / "out"
    place_bed(out)
    env = cluster.env(env_with_python())
    profile = sweep.load_profile(prof)
    fast, slow = sorted(sweep.points(profile), key=lambda p: -p.frequency)
    # Ctrl-C (SIGINT to the sweep's process group, as a terminal sends it)
    # cancels the sweep's SLURM jobs
    child = subprocess.Popen([sys.executable, "-m", "sandswim", "sweep", "--profile", str(prof),
                              "--out", str(out), "--cluster", "slurm"], env=env,
                             start_new_session=True, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not any(
                state == "RUNNING" and name.startswith("sandswim.bulk")
                for _, state, name in cluster.jobs()):
            time.sleep(0.5)
        assert cluster.jobs(), "no job ran"
        os.killpg(child.pid, signal.SIGINT)
        text = child.communicate(timeout=180)[0]
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
    assert child.returncode != 0 and "interrupted" in text, text[-3000:]
    deadline = time.time() + 30
    while cluster.jobs() and time.time() < deadline:
        time.sleep(0.5)
    assert cluster.jobs() == [], cluster.jobs()
    # a job past its time limit
    proc, text = run_sweep(["--profile", str(prof), "--out", str(out), "--cluster", "slurm",
                            "--", "--set-resources", "run:runtime=1"], env)
    assert proc.returncode != 0, text[-5000:]
    # Snakemake's report: the run's output, the SLURM state and the SLURM log
    assert "SLURM status is: 'TIMEOUT'" in text and slow.result in text, text[-5000:]
    # the sweep's own: the run's folder, how far it got, its job, its logs, what to do
    line = next(ln for ln in text.splitlines() if ln.strip().startswith(str(slow.dir)))
    assert "of 7 strokes; SLURM job" in line and "TIMEOUT" in line and "engine's log" in line
    assert "sweep again to resume" in text
    log = line.split("its SLURM log ")[1].split(";")[0]
    assert os.path.exists(log), line
    assert (out / fast.result).exists()          # the sweep went on with the other run
    assert not (out / slow.result).exists()
    # the next sweep (the model's runtime) resumes it from its last restart
    proc, text = run_sweep(["--profile", str(prof), "--out", str(out), "--cluster", "slurm"],
                           env)
    assert proc.returncode == 0, text[-5000:]
    meta, rows = sweep.read_result(out / slow.result)
    assert [r["stroke"] for r in rows] == [float(k) for k in range(1, 8)]
    assert "# restart after stroke" in (out / slow.dir / "strokes.edmd").read_text()
    assert (out / "tables/bulk.csv").exists()
