"""The sweep on Snakemake: the command line of a sweep and the call that runs it.
"""

import os
import pathlib
import subprocess
import sys

from .profile import CLUSTERS, HERE, SNAKEFILE, load_profile, points, source_dir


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


def sweep(profile="quick", case=None, engines=None, out=None, cores=None, cluster=None,
          dry_run=False, extra=()):
    """Run a sweep with Snakemake; returns snakemake's exit status.

    Example (the plan only; runs nothing):
        ``sandswim.sweep.sweep("quick", case="bulk", dry_run=True)``
    """
    profile = load_profile(profile) if isinstance(profile, (str, os.PathLike)) else profile
    points(profile, case, engines)                      # check case and engines first
    out = pathlib.Path(out) if out else default_out(profile)
    out.mkdir(parents=True, exist_ok=True)
    argv = snakemake_command(profile, out, case, engines, cores, cluster, dry_run, extra)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(HERE.parents[1])] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    return subprocess.run(argv, env=env).returncode
