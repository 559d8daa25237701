"""The sweep on Snakemake: the command line of a sweep and the call that runs it.
"""

import os
import pathlib
import subprocess
import sys

from .profile import CLUSTERS, HERE, SNAKEFILE, load_profile, point_cost, points, source_dir


def default_out(profile):
    return source_dir() / "results" / "sweep" / profile["name"]


def snakemake_command(profile, out, case=None, engines=None, cores=None, cluster=None,
                      dry_run=False, extra=()):
    """The snakemake command line of a sweep (argv list)."""
    config = [f"profile={profile['path']}", f"python={sys.executable}"]
    if case:
        config.append(f"case={case}")
    if engines:
        config.append(f"engines={','.join(engines)}")
    argv = ["snakemake", "--snakefile", str(SNAKEFILE), "--directory", str(out),
            "--config", *config, "--rerun-incomplete"]
    if cluster:
        path = CLUSTERS.get(cluster, pathlib.Path(cluster))
        argv += ["--profile", str(path)]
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


def sweep(profile="quick", case=None, engines=None, out=None, cores=None, cluster=None,
          dry_run=False, extra=(), in_cost_order=False):
    """Run a sweep with Snakemake; returns snakemake's exit status.

    ``in_cost_order``: ask Snakemake for the runs one by one, cheapest first
    (the sweep's cost model), then for the rest (tables, traces), so that a
    sweep stopped after a while leaves the most results; a failed run is
    reported and the next one goes on.

    Example (the plan only; runs nothing):
        ``sandswim.sweep.sweep("quick", case="bulk", dry_run=True)``
    """
    profile = load_profile(profile) if isinstance(profile, (str, os.PathLike)) else profile
    points(profile, case, engines)                      # check case and engines first
    out = pathlib.Path(out) if out else default_out(profile)
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(HERE.parents[1])] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    failed = []
    if in_cost_order and not dry_run:
        for p in cheapest_first(profile, case, engines, out):
            cost = point_cost(profile, p)
            print(f"sandswim sweep: {p.result} (about {cost:.0f} CPU s)" if cost is not None
                  else f"sandswim sweep: {p.result}", flush=True)
            argv = snakemake_command(profile, out, case, engines, cores, cluster, False,
                                     [*extra, p.result])
            if subprocess.run(argv, env=env).returncode != 0:
                failed.append(p.result)
                print(f"sandswim sweep: {p.result} failed (its log is in its run folder); "
                      "going on with the next", file=sys.stderr, flush=True)
    argv = snakemake_command(profile, out, case, engines, cores, cluster, dry_run, extra)
    rc = subprocess.run(argv, env=env).returncode
    if failed:
        print(f"sandswim sweep: {len(failed)} runs failed: {' '.join(failed)}", file=sys.stderr)
        return rc or 1
    return rc
