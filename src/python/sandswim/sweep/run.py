"""One run of a sweep: its scene (the case's example scene on the run's bed and
stroke), the engine run and resumed from its restart files, its result.
"""

import os
import pathlib
import re
import resource
import subprocess
import sys
import time

from ..launch import engine_env
from .profile import NAME, SweepError, _case_scene, engine_ranks, parse_setting
from .results import _completed, _stroke_file, write_result


def run_scene(profile, point, run_dir, strokes, out="."):
    """The run's scene: the case's example scene on the run's bed and stroke.
    ``run_dir`` and the profile's bed paths are relative to the results folder
    ``out`` (the working directory of a Snakemake run)."""
    from ..scene import Scene
    run_dir = pathlib.Path(out) / run_dir
    base = _case_scene(profile, point.case)
    scene = Scene.from_text(base.to_text(), name=NAME, base=run_dir,
                            source=f"{base.source} (sweep)")
    bed = (pathlib.Path(out) / point.bed(profile)).resolve()
    engine, setting = parse_setting(point.engine)
    scene.set("data", os.path.relpath(bed, run_dir.resolve()))
    scene.set("bed_info", os.path.relpath(str(bed) + ".lmp", run_dir.resolve()))
    scene.unset("period")
    scene.set("frequency", point.frequency)
    scene.set("run_strokes", strokes)
    scene.set("image", False)
    scene.set("frames", profile.get("frames", 1))
    scene.set("strokes", "strokes.txt")
    scene.set("dump", "dump.run.lammpstrj")
    # a restart every stroke, or every few strokes where a long run would make more
    # restart files than the model's bound (src/model/output_bounds.h)
    from ..scene.bounds import BOUNDS
    scene.set("restart_every", max(1, -(-int(strokes) // int(BOUNDS["files"]))))
    scene.set("checkpoint", "restart")
    for key, value in profile["cases"][point.case].get("set", {}).items():
        scene.set(key, value)
    if engine == "edmd":
        scene.set("tc", setting["tc"])
    else:
        scene.set("preset", setting["preset"])
    if engine == "edmd" and traced_by_run(profile, point):
        # the trace from the run itself: its thermo rows carry each disk's work and x
        tr = profile["trace"]
        scene.set("thermo_every", scene.period / int(tr.get("samples", 20)))
        scene.set("thermo", "thermo.edmd")
    return scene


def traced_by_run(profile, point):
    """True for the profile's ``trace`` point when the trace comes from the run's
    own thermo file (``trace.from`` ``run``: EDMD), not from a separate run."""
    tr = profile.get("trace")
    return bool(tr) and tr.get("from") == "run" and (
        point.case, point.dplus, point.frequency, point.seed) == (
        tr["case"], float(tr["dplus"]), float(tr["frequency"]), int(tr["seed"]))


def _latest_restart(run_dir):
    """The LAMMPS restart file restart.<step> with the largest step, or None."""
    best = None
    for f in pathlib.Path(run_dir).glob("restart.*"):
        m = re.fullmatch(r"restart\.(\d+)", f.name)
        if m and (best is None or int(m.group(1)) > best[0]):
            best = (int(m.group(1)), f)
    return best[1] if best else None


def _edmd_end_time(scene):
    for line in scene.edmd_scene().splitlines():
        words = line.split("#")[0].split()
        if len(words) == 2 and words[0] == "run_time":
            return float(words[1])
    raise SweepError("the EDMD scene has no run_time")


def run_point(profile, point, out=".", ranks=None, progress=True, launcher="mpirun", upto=None):
    """Run one point (resuming it where it stopped) and write its result file.

    Returns the result's path.  Raises :class:`SweepError` when the engine
    fails (its log is named) or stops short of the strokes asked for.

    ``upto``: one link of a chain of jobs (a run longer than a cluster's
    time limit): run the engine until the run holds ``upto`` strokes, leave
    the marker ``strokes{upto}.done`` (and remove the links' markers before
    it) and return its path; the result is written by the link that reaches
    the profile's strokes.
    """
    out = pathlib.Path(out)
    run_dir = out / point.dir
    run_dir.mkdir(parents=True, exist_ok=True)
    _drop_stale_table(out, point)
    total = int(profile["strokes"])
    strokes = total if upto is None else min(int(upto), total)
    if strokes < 1:
        raise SweepError(f"--upto {upto!r} must be at least 1 stroke")
    engine, setting = parse_setting(point.engine)
    cwd = pathlib.Path.cwd()
    os.chdir(out)                       # bed paths are relative to the output folder
    try:
        scene = run_scene(profile, point, point.dir, strokes)
        scene.to_file(point.dir / f"{NAME}.scene")
    finally:
        os.chdir(cwd)
    scene.base = run_dir
    strokes_path = _stroke_file(run_dir, engine)
    if strokes < total and strokes_path.exists() and _completed(strokes_path) >= strokes:
        return _link_done(run_dir, strokes)          # a link already done by an earlier job
    if ranks is None:
        ranks = engine_ranks(profile, point.engine)
    args, session = [], time.strftime("%Y%m%d-%H%M%S")
    if engine == "lammps":
        restart = _latest_restart(run_dir)
        if restart is not None:
            args += ["-var", "resume", restart.name]
        args += ["-var", "strokes", str(strokes), "-log", f"log.{session}.lammps",
                 "-screen", "none"]
    else:
        ckpt = run_dir / "restart.edmd"
        if ckpt.exists():
            args += ["--resume", ckpt.name, "--run-time", repr(_edmd_end_time(scene))]
        args += ["--quiet"]
    argv, cwd = scene.command(engine, 1, args)
    if engine == "lammps" and ranks > 1:
        argv = [launcher, "-np", str(ranks), *argv]
    log = run_dir / f"engine.{session}.log"
    if os.environ.get("SLURM_JOB_ID"):      # the sweep's report names a run's SLURM jobs
        with open(run_dir / "slurm_jobs.txt", "a") as fh:
            fh.write(f"{session} {os.environ['SLURM_JOB_ID']} upto {strokes}\n")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    with open(log, "w") as fh:
        proc = subprocess.Popen(argv, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT,
                                env=engine_env())
        _watch(proc, strokes_path, strokes, f"{point.dir}", progress)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    wall = time.monotonic() - start
    if os.environ.get("SLURM_JOB_ID") and engine == "lammps" and ranks > 1:
        # under SLURM, mpirun has SLURM start the ranks: they are not this process's
        # children and their CPU time is not in RUSAGE_CHILDREN; count the
        # core-seconds the run held (its wall time times its ranks)
        cpu = max(cpu, wall * ranks)
    with open(run_dir / "cpu_seconds.txt", "a") as fh:
        fh.write(f"{session} {cpu!r} {wall!r} rc {proc.returncode}\n")
    if proc.returncode != 0:
        raise SweepError(f"{point.dir}: {engine} stopped with exit {proc.returncode}; "
                         f"see {log}")
    done = _completed(strokes_path)
    if done < strokes:
        raise SweepError(f"{point.dir}: {engine} finished with {done} of {strokes} strokes; "
                         f"see {log}")
    if strokes < total:
        return _link_done(run_dir, strokes)
    return write_result(profile, point, run_dir, strokes)


def _link_done(run_dir, strokes):
    """Leave the marker of a chain's link; a chain keeps only its latest marker."""
    marker = run_dir / f"strokes{strokes}.done"
    marker.write_text(f"the run holds {strokes} strokes\n")
    for f in run_dir.glob("strokes*.done"):
        if f != marker:
            f.unlink()
    return marker


def _drop_stale_table(out, point):
    """A table never outlives the results it was made from: a run that starts
    (its result gone or not yet there) removes its case's table, so the sweep
    gathers it again once the run is done (issue 19)."""
    table = pathlib.Path(out) / "tables" / f"{point.case}.csv"
    if table.exists():
        table.unlink()
        print(f"sandswim sweep: {table} removed: its run {point.dir} is running again",
              file=sys.stderr, flush=True)


def _watch(proc, strokes_path, total, label, progress):
    """Wait for the engine; a live line: stroke k of n and the time remaining."""
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=total, desc=label, unit="stroke", file=sys.stderr,
                       initial=min(_completed(strokes_path), total), mininterval=1.0)
        except ImportError:
            bar = None
    while proc.poll() is None:
        time.sleep(2.0)
        if bar is not None:
            k = min(_completed(strokes_path), total)
            if k > bar.n:
                bar.update(k - bar.n)
    if bar is not None:
        bar.close()
