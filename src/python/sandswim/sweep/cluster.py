"""A sweep on a SLURM cluster: what each job asks for, and the sweep's own jobs.

The jobs are submitted by Snakemake's own SLURM executor (``snakemake
--slurm``, Snakemake 7.21): it reads each rule's ``resources`` (``runtime``
in minutes, ``mem_mb``, ``tasks``, ``nodes``, ``cpus_per_task``,
``slurm_partition``, ``slurm_account``, ``slurm_extra``), submits one
``sbatch`` job per Snakemake job, follows its state through ``sacct`` (or
``scontrol`` where a cluster keeps no accounting) and reports a job that
fails, times out or is cancelled, with its SLURM log.  This module gives the
numbers those resources carry, from the sweep's cost model
(:func:`~sandswim.sweep.profile.point_cost`, the one ``sweep size`` uses):

* **runtime**: the run's CPU seconds over its ranks, times :data:`MARGIN`,
  plus :data:`OVERHEAD_MINUTES` (start, reading the bed, the result's
  measurements on the dumps); a run without a rate in the profile asks for
  :data:`UNRATED_MINUTES` (or the cap).
* **a chain**: a run whose runtime is above the cap (``--max-runtime``, the
  partition's limit) is a chain of jobs, each running some strokes and
  resuming the one before from its last restart (:func:`chain`).
* **mem_mb**: :data:`MEM_BASE_MB` plus :data:`MEM_PER_RANK_MB` a rank plus
  :data:`MEM_PER_GRAIN_KB` a grain (the bed's area in grain areas).
* **tasks, nodes**: a LAMMPS run asks for its ranks on as few nodes as they
  fit (the partition's CPUs per node, from ``sinfo``, or ``--node-cores``);
  each rank is one task with one CPU (``cpus_per_task``, the threads a rank
  runs: 1 unless ``--threads-per-rank``).

It also finds the sweep's own SLURM jobs (their ``--comment`` is the sweep's
tag, :func:`tag`), to cancel them when the sweep is interrupted and when a
sweep that died left them behind.
"""

import dataclasses
import getpass
import hashlib
import math
import os
import re
import subprocess

from .profile import SweepError, _text, engine_ranks, parse_setting, point_cost

MARGIN = 2.0                # a job asks for twice the cost model's time
OVERHEAD_MINUTES = 5        # and five minutes more (start, bed, the result's measurements)
UNRATED_MINUTES = 12 * 60   # a run the profile has no rate for (cpu_per_time)
BED_CPU_PER_GRAIN = 0.2     # CPU s a grain to settle a bed (issue 22: 730-2,376 s, 13,300 grains)
SMALL_JOB_MINUTES = 30      # a trace run
# memory: measured peaks are the EDMD engine 6 MB at 3,300 grains, the Python
# side of a run 40 MB; LAMMPS ~50 MB a rank at these sizes: the request is
# several times that
MEM_BASE_MB = 1024
MEM_PER_RANK_MB = 256
MEM_PER_GRAIN_KB = 20


def parse_minutes(text, option="--max-runtime"):
    """SLURM's time formats (``minutes``, ``minutes:seconds``, ``hours:minutes:seconds``,
    ``days-hours``, ``days-hours:minutes``, ``days-hours:minutes:seconds``) in whole
    minutes (seconds round up).

    Example:
        >>> parse_minutes("90"), parse_minutes("1-00:00:00"), parse_minutes("2:00:30")
        (90, 1440, 121)
    """
    m = re.fullmatch(r"(?:(\d+)-)?(\d+)(?::(\d+))?(?::(\d+))?", str(text).strip())
    if not m:
        raise SweepError(f"{option} {text!r} is not a SLURM time: minutes, H:MM:SS or "
                         "D-HH:MM:SS (e.g. 720, 12:00:00, 2-00:00:00)")
    days, a, b, c = m.groups()
    if days is not None:     # days-hours[:minutes[:seconds]]
        h, mi, s = int(a), int(b or 0), int(c or 0)
        seconds = ((int(days) * 24 + h) * 60 + mi) * 60 + s
    elif c is not None:      # hours:minutes:seconds
        seconds = (int(a) * 60 + int(b)) * 60 + int(c)
    elif b is not None:      # minutes:seconds
        seconds = int(a) * 60 + int(b)
    else:
        seconds = int(a) * 60
    minutes = math.ceil(seconds / 60)
    if minutes < 1:
        raise SweepError(f"{option} {text!r} must be at least a minute")
    return minutes


@dataclasses.dataclass(frozen=True)
class Link:
    """One job of a run: it runs the engine until the run holds ``upto`` strokes."""
    upto: int
    runtime: int             # minutes
    last: bool


def run_minutes_per_stroke(profile, point):
    """A stroke's wall minutes by the cost model, with the margin (None: no rate)."""
    cost = point_cost(profile, point)
    if cost is None:
        return None
    return cost / engine_ranks(profile, point.engine) * MARGIN / profile["strokes"] / 60.0


def chain(profile, point, cap=None):
    """The jobs of one run: a single job, or, when its runtime is above the cap
    (minutes), a chain of jobs of whole strokes, each within the cap.

    Example:
        >>> from sandswim.sweep import load_profile, points
        >>> p = load_profile("paper")
        >>> slow = max(points(p), key=lambda q: point_cost(p, q))
        >>> [(k.upto, k.runtime) for k in chain(p, slow, cap=24 * 60)][:2]
        [(1, 1440), (2, 1440)]
    """
    strokes = int(profile["strokes"])
    per = run_minutes_per_stroke(profile, point)
    if per is None:
        return [Link(strokes, min(UNRATED_MINUTES, cap or UNRATED_MINUTES), True)]
    total = math.ceil(per * strokes + OVERHEAD_MINUTES)
    if cap is None or total <= cap:
        return [Link(strokes, total, True)]
    each = max(1, int((cap - OVERHEAD_MINUTES) // per)) if per > 0 else strokes
    links, done = [], 0
    while done < strokes:
        k = min(strokes, done + each)
        links.append(Link(k, min(cap, math.ceil(per * (k - done) + OVERHEAD_MINUTES)),
                          k == strokes))
        done = k
    return links


def link_marker(point, upto):
    """The file a link of a chain leaves: ``runs/.../seed{S}/strokes{K}.done``."""
    return str(point.dir / f"strokes{upto}.done")


def grains(profile, case, dplus):
    """The bed's grains, about its area (grains of diameter ~1 at phi ~ 0.8)."""
    c = profile["cases"][profile["cases"][case].get("bed", case)]
    return c["width_per_dplus"] * c["depth_per_dplus"] * dplus * dplus


def mem_mb(profile, case, dplus, ranks=1):
    return int(MEM_BASE_MB + MEM_PER_RANK_MB * ranks
               + MEM_PER_GRAIN_KB * grains(profile, case, dplus) / 1024)


def bed_minutes(profile, case, dplus):
    """A bed's runtime: BED_CPU_PER_GRAIN a grain, with the margin and overhead."""
    return math.ceil(BED_CPU_PER_GRAIN * grains(profile, case, dplus) * MARGIN / 60
                     + OVERHEAD_MINUTES)


def nodes_for(tasks, node_cores):
    """As few nodes as hold ``tasks`` one-CPU tasks."""
    return max(1, math.ceil(tasks / node_cores)) if node_cores else 1


def job_name(point, upto=None):
    """A job's name in ``squeue``: the run it belongs to."""
    name = (f"sandswim.{point.case}.{point.engine}.D{_text(point.dplus)}."
            f"F{_text(point.frequency)}.s{point.seed}")
    return name + (f".to{upto}" if upto is not None else "")


def run_resources(profile, point, link, tag, node_cores=None, threads=1):
    """The Snakemake resources of one link of a run (``run`` and ``run_part`` rules)."""
    engine, _ = parse_setting(point.engine)
    ranks = engine_ranks(profile, point.engine)
    mpi = engine == "lammps" and ranks > 1
    mem = mem_mb(profile, point.case, point.dplus, ranks)
    return dict(runtime=link.runtime, mem_mb=mem,
                # --mem is per node: an MPI run over nodes asks per CPU
                mem_mb_per_cpu=math.ceil(mem / ranks) if mpi else 0,
                tasks=ranks, nodes=nodes_for(ranks, node_cores), cpus_per_task=threads,
                mpi=int(mpi), ranks=ranks,
                slurm_extra=f"--job-name={job_name(point, None if link.last else link.upto)} "
                            f"--comment={tag}")


def tag(out):
    """The sweep's tag: every job it submits carries it as ``--comment``."""
    digest = hashlib.sha1(str(os.path.abspath(out)).encode()).hexdigest()[:10]
    return f"sandswim-{digest}"


def _user():
    try:
        return getpass.getuser()
    except (KeyError, OSError):
        return str(os.getuid())


def own_jobs(tag_):
    """{job id: (state, name)} of the SLURM jobs with this tag still queued or running
    (``squeue``); {} when SLURM is not there."""
    try:
        out = subprocess.run(["squeue", "-h", "-u", _user(), "-o", "%i|%T|%j|%k"],
                             capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return {}
    if out.returncode != 0:
        return {}
    jobs = {}
    for line in out.stdout.splitlines():
        parts = line.strip().split("|")
        if len(parts) == 4 and parts[3] == tag_:
            jobs[parts[0]] = (parts[1], parts[2])
    return jobs


def cancel(job_ids):
    if job_ids:
        subprocess.run(["scancel", *job_ids], capture_output=True, text=True, timeout=120)


def job_state(job_id):
    """A job's state and its end (``sacct``, or ``scontrol`` where there is no
    accounting); None when SLURM no longer knows it."""
    try:
        out = subprocess.run(["sacct", "-X", "-P", "-n", "-j", str(job_id),
                              "--format=State,Elapsed,Timelimit"],
                             capture_output=True, text=True, timeout=60)
        if out.returncode == 0 and out.stdout.strip():
            state, elapsed, limit = out.stdout.strip().splitlines()[0].split("|")
            return dict(state=state.split()[0], elapsed=elapsed, limit=limit)
        out = subprocess.run(["scontrol", "show", "job", str(job_id)],
                             capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if out.returncode != 0:
        return None
    fields = dict(re.findall(r"(\w+)=(\S+)", out.stdout))
    return dict(state=fields.get("JobState", "?"), elapsed=fields.get("RunTime", "?"),
                limit=fields.get("TimeLimit", "?"))


def partition_info(partition=None):
    """(CPUs per node, time limit in minutes or None) of a partition (the default
    one without a name), from ``sinfo``; (None, None) when sinfo cannot say."""
    argv = ["sinfo", "-h", "-o", "%P|%c|%l"]
    try:
        out = subprocess.run(argv, capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None, None
    if out.returncode != 0:
        return None, None
    for line in out.stdout.splitlines():
        name, cpus, limit = (line.strip().split("|") + ["", "", ""])[:3]
        default = name.endswith("*")
        if (partition is None and default) or name.rstrip("*") == partition:
            cores = int(re.sub(r"\D.*", "", cpus) or 0) or None
            try:
                minutes = parse_minutes(limit) if limit not in ("infinite", "UNLIMITED") else None
            except SweepError:
                minutes = None
            return cores, minutes
    if partition is not None:
        raise SweepError(f"--partition {partition!r} is not a partition of this cluster "
                         f"(sinfo lists: {', '.join(sorted({ln.split('|')[0].rstrip('*') for ln in out.stdout.split()}))})")
    return None, None
