"""The sweep on Snakemake: the command line of a sweep and the call that runs it.

Locally Snakemake runs the jobs on the local cores; with ``cluster="slurm"``
it submits them through its own SLURM executor (``snakemake --slurm``), each
job asking for what :mod:`~sandswim.sweep.cluster` derives from the cost
model.  Around Snakemake this module does only what Snakemake does not:

* a lock left by a sweep that died is told from a running sweep
  (:mod:`~sandswim.sweep.lock`), and removed with a word;
* a table whose results are gone is removed before Snakemake plans, so it is
  gathered again (Snakemake does not rerun a job whose output exists because
  one of its inputs was deleted);
* an interrupted sweep (Ctrl-C, SIGTERM) lets Snakemake cancel its SLURM jobs,
  then cancels those it missed (every job carries the sweep's tag);
* at the end, the runs that did not finish are named, with their SLURM job's
  state and logs and how far they got;
* a bed being made shows its progress: its log's latest line, every half
  minute (the bed rule writes its output to ``beds/NAME.log``);
* a dry run leaves nothing behind.
"""

import os
import pathlib
import shutil
import signal
import subprocess
import sys
import threading

from . import cluster as CL
from . import lock
from .profile import HERE, SNAKEFILE, SweepError, load_profile, point_cost, points
from .results import _completed, _stroke_file

CLUSTERS = ("slurm",)
JOBS = 200                      # SLURM jobs queued at once
STATUS_CHECKS_PER_SECOND = 1    # sacct calls a second (Snakemake asks per job)


def default_out(profile):
    """Every verb's default output folder: ``results/sweep/PROFILE`` in the current
    folder (``--out`` names another)."""
    return pathlib.Path("results") / "sweep" / profile["name"]


def snakemake_command(profile, out, case=None, engines=None, cores=None, cluster=None,
                      dry_run=False, extra=(), slurm=None):
    """The snakemake command line of a sweep (argv list).

    ``slurm``: a dict of the SLURM options (``partition``, ``account``,
    ``max_runtime`` in minutes, ``node_cores``, ``threads_per_rank``, ``jobs``).
    """
    slurm = dict(slurm or {})
    config = [f"profile={os.path.abspath(profile['path'])}", f"python={sys.executable}",
              f"tag={CL.tag(out)}"]
    if case:
        config.append(f"case={case}")
    if engines:
        config.append(f"engines={','.join(engines)}")
    for key in ("max_runtime", "node_cores", "threads_per_rank"):
        if slurm.get(key):
            config.append(f"{key}={slurm[key]}")
    argv = ["snakemake", "--snakefile", str(SNAKEFILE), "--directory", str(out),
            "--config", *config, "--rerun-incomplete"]
    if cluster:
        if cluster not in CLUSTERS:
            raise SweepError(f"--cluster {cluster!r} is not a cluster this sweep knows: "
                             f"{', '.join(CLUSTERS)} (another Snakemake profile: pass "
                             "'-- --profile PATH' after the options)")
        argv += ["--slurm", "--jobs", str(slurm.get("jobs") or JOBS), "--keep-going",
                 "--latency-wait", "60",
                 "--max-status-checks-per-second", str(STATUS_CHECKS_PER_SECOND)]
        defaults = [f"slurm_{key}={slurm[key]}" for key in ("partition", "account")
                    if slurm.get(key)]
        if defaults:
            argv += ["--default-resources", *defaults]
    else:
        argv += ["--cores", str(cores or os.cpu_count() or 1)]
    if dry_run:
        argv.append("--dry-run")
    return argv + list(extra)


def cheapest_first(profile, case=None, engines=None, out="."):
    """The points without a result, cheapest first by the profile's cost model
    (those without a rate last), the seeds of one cost side by side."""
    todo = [p for p in points(profile, case, engines)
            if not (pathlib.Path(out) / p.result).exists()]
    cost = {p: point_cost(profile, p) for p in todo}
    return sorted(todo, key=lambda p: (cost[p] is None, cost[p] or 0.0, p.seed))


def stale_tables(profile, out, case=None, engines=None):
    """{table: [missing results]} for the tables whose runs lack a result."""
    stale = {}
    for c in sorted({p.case for p in points(profile, case, engines)}):
        table = pathlib.Path(out) / "tables" / f"{c}.csv"
        if table.exists():
            missing = [p.result for p in points(profile, c, engines)
                       if not (pathlib.Path(out) / p.result).exists()]
            if missing:
                stale[table] = missing
    return stale


def unfinished(profile, out, case=None, engines=None):
    """Lines naming each run without a result that has started: its progress, its
    last SLURM job's state and its logs."""
    out = pathlib.Path(out)
    lines = []
    for p in points(profile, case, engines):
        run_dir = out / p.dir
        if (out / p.result).exists() or not run_dir.exists():
            continue
        engine = p.engine.partition("_")[0]
        done = _completed(_stroke_file(run_dir, engine)) \
            if _stroke_file(run_dir, engine).exists() else 0
        logs = sorted(run_dir.glob("engine.*.log"))
        text = f"  {p.dir}: {done} of {profile['strokes']} strokes"
        jobs = run_dir / "slurm_jobs.txt"
        if jobs.exists():
            last = jobs.read_text().split()
            job_id = last[-3] if len(last) >= 3 else None
            state = CL.job_state(job_id) if job_id else None
            if state:
                text += (f"; SLURM job {job_id} {state['state']} (ran {state['elapsed']} of "
                         f"{state['limit']})")
            for log in sorted((out / ".snakemake" / "slurm_logs").glob(f"*/{job_id}.log")):
                text += f"; its SLURM log {log}"
        if logs:
            text += f"; the engine's log {logs[-1]}"
        lines.append(text)
    return lines


BED_PROGRESS_SECONDS = 30


def bed_progress(out, stop, say, every=BED_PROGRESS_SECONDS):
    """Until ``stop`` is set: every ``every`` seconds, the latest line of each bed
    log whose bed is not made yet, when it changed."""
    shown = {}
    while not stop.wait(every):
        for log in sorted((pathlib.Path(out) / "beds").glob("*.log")):
            if log.with_suffix(".data").exists():
                continue
            try:
                lines = [ln for ln in log.read_text(errors="replace").splitlines() if ln.strip()]
            except OSError:
                continue
            if lines and shown.get(log) != lines[-1]:
                shown[log] = lines[-1]
                name = log.with_suffix(".data").name
                line = lines[-1].removeprefix(f"{name}: ")
                say(f"sandswim sweep: bed {name}: {line[:200]}")


class Interrupted(Exception):
    """The sweep was stopped (Ctrl-C or SIGTERM) while Snakemake ran: its jobs are
    cancelled, and no further run starts (``--cheapest-first`` asks Snakemake for
    one run at a time: before, a stop only ended the current run and the sweep
    went on with the next)."""

    def __init__(self, rc, how):
        super().__init__(how)
        self.rc, self.how = rc, how


def _run(argv, env, out, tag, say):
    """Run Snakemake; on Ctrl-C or SIGTERM stop it and the runs it works on, then
    cancel the sweep's jobs it left (by tag) and raise :class:`Interrupted`.
    Returns its exit status.

    A SIGTERM sends Snakemake and every process below it (its local jobs: the
    runs and their engines) SIGINT, as a terminal's Ctrl-C does to the whole
    foreground group: Snakemake cancels, and each running engine ends at once
    (a run resumes from its last restart).  SIGINT to Snakemake alone is not
    enough: its local executor then waits for the running jobs to finish, so a
    SIGTERM to the sweep used to let the current run go on for as long as it
    took.  Snakemake stays in the sweep's process group, so that a terminal's
    Ctrl-Z, Ctrl-C and hangup reach it and its runs as they reach the sweep."""
    proc = subprocess.Popen(argv, env=env)
    lock.write_record(out, proc.pid, tag)
    stop = threading.Event()
    threading.Thread(target=bed_progress, args=(out, stop, say), daemon=True).start()
    terminated = []

    def on_term(*_):
        terminated.append(True)
        for pid in [proc.pid, *lock.descendants(proc.pid)]:
            try:
                os.kill(pid, signal.SIGINT)
            except ProcessLookupError:        # ended meanwhile
                pass
    old = signal.signal(signal.SIGTERM, on_term)
    interrupted = False
    try:
        while True:
            try:
                rc = proc.wait()
                break
            except KeyboardInterrupt:         # Snakemake and its runs have the SIGINT too
                interrupted = True
                say("sandswim sweep: interrupted: Snakemake cancels the jobs it submitted "
                    "and the runs working stop (Ctrl-C again only repeats the request)")
    finally:
        stop.set()
        signal.signal(signal.SIGTERM, old)
        lock.clear_record(out)
    if interrupted or rc < 0:
        left = CL.own_jobs(tag)
        if left:
            say(f"sandswim sweep: cancelling the sweep's {len(left)} SLURM jobs still queued "
                f"or running: {' '.join(sorted(left))}")
            CL.cancel(sorted(left))
    if interrupted or terminated:
        raise Interrupted(rc if rc else 130, "SIGTERM" if terminated else "Ctrl-C")
    return rc


def sweep(profile="quick", case=None, engines=None, out=None, cores=None, cluster=None,
          dry_run=False, extra=(), in_cost_order=False, slurm=None):
    """Run a sweep with Snakemake; returns snakemake's exit status.

    ``in_cost_order``: ask Snakemake for the runs one by one, cheapest first
    (the sweep's cost model), then for the rest (tables, traces), so that a
    sweep stopped after a while leaves the most results; a failed run is
    reported and the next one goes on.

    ``cluster="slurm"``: submit the jobs to SLURM (``slurm``: the options of
    :func:`snakemake_command`; without ``max_runtime`` the partition's time
    limit caps a job, without ``node_cores`` its CPUs per node set the nodes).

    Example (the plan only; runs nothing, creates nothing):
        ``sandswim.sweep.sweep("quick", case="bulk", dry_run=True)``
    """
    def say(text):
        print(text, file=sys.stderr, flush=True)

    profile = load_profile(profile) if isinstance(profile, (str, os.PathLike)) else profile
    points(profile, case, engines)                      # check case and engines first
    if in_cost_order and cluster:
        raise SweepError("--cheapest-first orders the runs on local cores; on a cluster "
                         "every job is queued at once (leave out one of the two)")
    out = pathlib.Path(out) if out else default_out(profile)
    slurm = dict(slurm or {})
    if cluster == "slurm":
        cores_per_node, limit = CL.partition_info(slurm.get("partition"))
        if not slurm.get("node_cores"):
            slurm["node_cores"] = cores_per_node
        if not slurm.get("max_runtime"):
            slurm["max_runtime"] = limit
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(HERE.parents[1])] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.setdefault("USER", CL._user())       # Snakemake's SLURM executor reads $USER
    if slurm.get("threads_per_rank"):
        env["SANDSWIM_THREADS_PER_RANK"] = str(slurm["threads_per_rank"])
    tag = CL.tag(out)

    made = [p for p in (*reversed(out.absolute().parents), out.absolute(),
                        out.absolute() / ".snakemake") if not p.exists()]
    out.mkdir(parents=True, exist_ok=True)
    forced = []
    try:
        try:
            stale = lock.check(out, say)
        except SweepError as e:             # a dry run only reads: it may look at a busy folder
            if not dry_run:
                raise
            say(f"sandswim sweep: (dry run) {e}")
            stale = None
        if stale is not None and not dry_run:
            left = CL.own_jobs(stale.get("tag") or tag)
            if left:
                say(f"sandswim sweep: the dead sweep's {len(left)} SLURM jobs still queued or "
                    f"running are cancelled ({' '.join(sorted(left))}); their runs resume "
                    "from their last restart")
                CL.cancel(sorted(left))
            subprocess.run(snakemake_command(profile, out, case, engines, cores, cluster,
                                             False, ["--unlock"], slurm),
                           env=env, capture_output=True)
        for table, missing in stale_tables(profile, out, case, engines).items():
            say(f"sandswim sweep: {table} is older than its results: {len(missing)} of its "
                f"runs have no result ({missing[0]}{', ...' if len(missing) > 1 else ''}); "
                + ("the sweep would gather it again" if dry_run else
                   "removed, the sweep gathers it again"))
            if dry_run:
                forced.append(str(table.relative_to(out)))
            else:
                table.unlink()
        dry = ["--forcerun", *forced] if forced else []
        failed = []
        if in_cost_order and not dry_run:
            # a stop between two runs (Ctrl-C, SIGTERM) stops the sweep as one during a run
            def between(*_):
                raise Interrupted(143, "SIGTERM")
            before = signal.signal(signal.SIGTERM, between)
            try:
                for p in list(cheapest_first(profile, case, engines, out)):
                    cost = point_cost(profile, p)
                    print(f"sandswim sweep: {p.result} (about {cost:.0f} CPU s)"
                          if cost is not None else f"sandswim sweep: {p.result}", flush=True)
                    # the run's target first: after the options passed through, an option
                    # of Snakemake that takes values (--quiet [...], --set-resources ...)
                    # would take it for one of them (every run "failed" with -- --quiet)
                    argv = snakemake_command(profile, out, case, engines, cores, cluster,
                                             False, [p.result, *extra], slurm)
                    if _run(argv, env, out, tag, say) != 0:
                        failed.append(p.result)
                        say(f"sandswim sweep: {p.result} failed (its log is in its run "
                            "folder); going on with the next")
            except KeyboardInterrupt:
                raise Interrupted(130, "Ctrl-C") from None
            finally:
                signal.signal(signal.SIGTERM, before)
        argv = snakemake_command(profile, out, case, engines, cores, cluster, dry_run,
                                 [*extra, *dry], slurm)
        rc = _run(argv, env, out, tag, say) if not dry_run else \
            subprocess.run(argv, env=env).returncode
    except Interrupted as e:
        lines = unfinished(profile, out, case, engines)
        say(f"sandswim sweep: stopped by {e.how}; no further run starts"
            + (f"; {len(lines)} run{'s' if len(lines) != 1 else ''} did not finish (sweep "
               "again to resume each from its last restart):\n" + "\n".join(lines)
               if lines else ""))
        return e.rc if e.rc > 0 else 130
    finally:
        if dry_run and made:
            shutil.rmtree(made[0], ignore_errors=True)
    if not dry_run and (rc != 0 or failed):
        lines = unfinished(profile, out, case, engines)
        if lines:
            say(f"sandswim sweep: {len(lines)} run{'s' if len(lines) > 1 else ''} did not "
                "finish (sweep again to resume each from its last restart):\n"
                + "\n".join(lines))
        return rc or 1
    return rc
