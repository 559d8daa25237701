"""``python3 -m sandswim.sweep`` (also ``python3 -m sandswim sweep``): the paper's sweeps.

    python3 -m sandswim sweep --profile quick --case bulk            # Snakemake, local cores
    python3 -m sandswim sweep --profile paper --cluster slurm \
        --partition compute --account myproj --max-runtime 1-00:00:00 # Snakemake's SLURM executor
    python3 -m sandswim sweep --profile quick --dry-run              # the plan only
    python3 -m sandswim sweep size --profile paper                   # its cost in core-hours
    python3 -m sandswim sweep figures --profile quick                # the figures from the tables
    python3 -m sandswim.sweep point|bed|gather|trace ...             # one job (the Snakefile's)

Every verb reads and writes results/sweep/PROFILE in the current folder
unless --out names another.  `run` is the default verb; docs/sweep.md has
the whole story (resuming a killed sweep, the cluster, the files).
"""

VERBS = ("run", "point", "bed", "gather", "refresh", "figures", "trace", "claims", "size")

import argparse
import sys

from . import (SweepError, Point, bed_file, gather, load_profile, make_point_bed, run_point, sweep,
               parse_setting, before_sweep, size_warning)


def _run_parser(p):
    p.add_argument("--profile", default="quick", help="quick, paper or a JSON file")
    p.add_argument("--case", default=None, help="one case (default: every case of the profile)")
    p.add_argument("--engines", nargs="+", default=None, metavar="KEY",
                   help="engine keys of the profile (edmd, edmd_converged, lammps, "
                        "lammps_hard, ...; default: the profile's engines_default)")
    p.add_argument("--out", default=None,
                   help="results folder (default: results/sweep/PROFILE in the current folder)")


def _progress_text(r):
    """`sweep size`'s line for one (case, engine) under a results folder."""
    text = f"; {r['done']} of {r['runs']} runs done"
    if r["done"]:
        text += (f", {r['cpu_hours']:.2f} core-hours measured"
                 f"{' (a lower bound: sessions lost)' if r['lower_bound'] else ''}")
        if r["model_done"] > 0:
            text += f", {r['cpu_hours'] / r['model_done']:.2f} x the model's {r['model_done']:.2f}"
    if r["runs"] > r["done"]:
        text += f"; {r['model_left']:.2f} core-hours left by the model"
    return text


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    whole_help = argv in (["-h"], ["--help"])
    if not argv or argv[0] not in VERBS and not whole_help:
        argv = ["run", *argv]
    ap = argparse.ArgumentParser(prog="python3 -m sandswim sweep", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("run", help="run the sweep with Snakemake (the default)")
    _run_parser(p)
    p.add_argument("--cores", type=int, default=None, help="local cores (default: all)")
    p.add_argument("--cluster", default=None, choices=["slurm"],
                   help="submit the jobs to SLURM through Snakemake's SLURM executor")
    p.add_argument("--partition", default=None,
                   help="SLURM partition (default: the cluster's default partition)")
    p.add_argument("--account", default=None, help="SLURM account (default: none given)")
    p.add_argument("--max-runtime", default=None, metavar="TIME",
                   help="the longest job, in SLURM's format (720, 12:00:00, 2-00:00:00; "
                        "default: the partition's limit): a longer run is a chain of jobs, "
                        "each resuming the last")
    p.add_argument("--node-cores", type=int, default=None,
                   help="CPUs per node (default: the partition's, from sinfo): a LAMMPS run "
                        "asks for its ranks on as few nodes as hold them")
    p.add_argument("--threads-per-rank", type=int, default=None,
                   help="OpenMP threads each rank runs (default 1)")
    p.add_argument("--jobs", type=int, default=None,
                   help="SLURM jobs queued at once (default 200)")
    p.add_argument("--dry-run", action="store_true", help="print the plan, run nothing")
    p.add_argument("--yes", action="store_true",
                   help="run a sweep above the cost limit without asking (sweep size says its "
                        "cost)")
    p.add_argument("--cheapest-first", action="store_true",
                   help="ask Snakemake for the runs one by one, cheapest first (the profile's "
                        "cost model), so a sweep stopped early leaves the most results")
    p.add_argument("snakemake_args", nargs=argparse.REMAINDER,
                   help="after --: passed to snakemake")
    p = sub.add_parser("point", help="one run (a Snakemake job)")
    _run_parser(p)
    p.add_argument("--engine-setting", required=True, help="e.g. edmd_tc0.001, lammps_medium")
    p.add_argument("--dplus", type=float, required=True)
    p.add_argument("--frequency", type=float, required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--ranks", type=int, default=None)
    p.add_argument("--upto", type=int, default=None,
                   help="one job of a chain: run the engine until the run holds this many "
                        "strokes (no result yet unless it is the profile's strokes)")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p = sub.add_parser("bed", help="one bed with a swimmer (a Snakemake job)")
    _run_parser(p)
    p.add_argument("--dplus", type=float, required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--preset", default=None,
                   help="settle with this contact preset (default: the profile's bed_preset)")
    p = sub.add_parser("gather", help="the case's table from the result files")
    _run_parser(p)
    p.add_argument("--allow-missing", action="store_true",
                   help="write CASE.partial.csv when runs are missing")
    p = sub.add_parser("refresh", help="derive the finished runs' result files again from "
                       "their run folders (no engine runs)")
    _run_parser(p)
    p = sub.add_parser("trace", help="the profile's power/velocity trace in one engine (a job)")
    _run_parser(p)
    p.add_argument("--engine-setting", required=True, help="e.g. edmd_tc0.001, lammps_medium")
    p = sub.add_parser("size", help="the profile's size in core-hours (its cpu_per_time)")
    _run_parser(p)
    p = sub.add_parser("claims", help="the paper's claims measured on the tables (Markdown)")
    _run_parser(p)
    p.add_argument("--page", default=None,
                   help="write the table into this Markdown page, between its "
                        "'<!-- claims: PROFILE -->' and '<!-- /claims -->' lines")
    p = sub.add_parser("figures", help="the figures from the tables (PNG and PDF)")
    _run_parser(p)
    p.add_argument("--to", default=None,
                   help="folder for the figures (default: OUT/figures)")
    if whole_help:
        print(ap.format_help())
        for verb, sp in sub.choices.items():
            print(f"\n=== sweep {verb} ===\n{sp.format_help()}")
        return 0
    a = ap.parse_args(argv)
    try:
        profile = load_profile(a.profile)
        if a.cmd == "run":
            from .cluster import parse_minutes
            extra = a.snakemake_args[1:] if a.snakemake_args[:1] == ["--"] else a.snakemake_args
            for opt in ("cores", "node_cores", "threads_per_rank", "jobs"):
                if getattr(a, opt) is not None and getattr(a, opt) < 1:
                    raise SweepError(f"--{opt.replace('_', '-')} {getattr(a, opt)} must be "
                                     "a whole number >= 1")
            slurm = dict(partition=a.partition, account=a.account, node_cores=a.node_cores,
                         threads_per_rank=a.threads_per_rank, jobs=a.jobs,
                         max_runtime=parse_minutes(a.max_runtime) if a.max_runtime else None)
            if not a.cluster and any(slurm[k] for k in ("partition", "account", "max_runtime",
                                                        "node_cores", "jobs")):
                raise SweepError("--partition, --account, --max-runtime, --node-cores and "
                                 "--jobs are for a cluster: add --cluster slurm")
            before_sweep(profile, a.case, a.engines, a.out, a.dry_run, a.yes)
            return sweep(profile, a.case, a.engines, a.out, a.cores, a.cluster, a.dry_run, extra,
                         in_cost_order=a.cheapest_first, slurm=slurm)
        from . import default_out
        out = a.out or str(default_out(profile))
        if a.cmd == "size":
            from . import size
            from .results import progress
            import pathlib
            parts, total = size(profile, a.case, a.engines)
            done = progress(profile, out, a.case, a.engines) if pathlib.Path(out).is_dir() \
                else {}
            for (case, engine), hours in sorted(parts.items()):
                print(f"{case:22s} {engine:16s} {hours:10.2f} core-hours"
                      + (_progress_text(done[(case, engine)]) if done else ""))
            print(f"{'total':39s} {total:10.2f} core-hours "
                  f"({profile.get('cpu_per_time_source', '')})")
            if done:
                left = sum(r["model_left"] for r in done.values())
                print(f"under {out}: {sum(r['done'] for r in done.values())} of "
                      f"{sum(r['runs'] for r in done.values())} runs done; the rest is about "
                      f"{left:.2f} core-hours by the model")
            if size_warning(total):
                print(size_warning(total), file=sys.stderr)
            return 0
        if a.cmd == "claims":
            from . import claims, default_out
            import pathlib
            folder = pathlib.Path(a.out) if a.out else default_out(profile)
            # the line names the folder it read, so it regenerates the same table
            command = f"python3 -m sandswim sweep claims --profile {a.profile} --out {folder}"
            text = claims.block(profile, folder, command)
            if a.page:
                claims.write_page(a.page, profile["name"], text)
                print(a.page)
            else:
                print(text)
            return 0
        if a.cmd == "refresh":
            from . import default_out, refresh
            for path in refresh(profile, a.out or default_out(profile), a.case, a.engines):
                print(path)
            return 0
        if a.cmd == "trace":
            from . import trace
            parse_setting(a.engine_setting)
            print(trace.run_trace(profile, a.engine_setting, out))
            return 0
        if a.cmd == "figures":
            from . import default_out, figures
            import pathlib
            folder = pathlib.Path(a.out) if a.out else default_out(profile)
            to = a.to or str(folder / "figures")
            from .tables import case_tables
            found, _ = case_tables(profile, folder)      # a stale table is refused there
            for case in ([a.case] if a.case else list(profile["cases"])):
                table = found.get(case)
                if table is None:
                    raise SweepError(f"no table {folder / 'tables' / (case + '.csv')}: run the "
                                     "sweep (or gather) first")
                for path in figures.draw(table, to, case):
                    print(path)
            # figures 5 and 8 draw frames of the runs' dumps, which stay out of
            # git: from a folder without its runs they are skipped, and said so
            drawn = []
            if "free_surface" in profile["cases"]:
                drawn.append(("5 (the free surface)", figures.snapshot))
            if "bulk" in profile["cases"] and (a.case in (None, "bulk")):
                drawn.append(("8 (the packing field)", figures.field))
            for name, draw in drawn:
                try:
                    for path in draw(profile, folder, to):
                        print(path)
                except figures.RunsMissing as e:
                    print(f"sandswim sweep figures: figure {name} skipped: {e}",
                          file=sys.stderr)
            files = {}
            if "trace" in profile:
                from . import setting_name, trace
                keys = a.engines or profile.get("engines_default") or profile["engines"]
                wanted = {setting_name(profile, e): folder / trace.trace_file(
                    profile, setting_name(profile, e)) for e in keys}
                if profile["trace"].get("from") == "run":
                    # the trace is its run's: only settings whose grid holds that run
                    made = set(trace.trace_files(profile, engines=keys))
                    wanted = {k: f for k, f in wanted.items()
                              if trace.trace_file(profile, k) in made}
                files = {k: f for k, f in wanted.items() if f.exists()}
                for k, f in wanted.items():
                    if k not in files and profile["trace"].get("from") != "run":
                        raise SweepError(f"figure 4 needs the trace {f}: run the sweep first")
                    if k not in files:
                        print(f"sandswim sweep figures: figure 4 ({k}) skipped: its run has "
                              f"not finished, no trace {f}", file=sys.stderr)
                if files:
                    for path in trace.plot(files, to):
                        print(path)
            if profile.get("compare_with"):
                # the paper's-scale figures: this profile beside the ones it compares with
                from . import scale
                for path in scale.plot(profile, folder, to):
                    print(path)
                for path in scale.plot_traces(profile, folder, to, files):
                    print(path)
            return 0
        if a.cmd == "point":
            parse_setting(a.engine_setting)
            point = Point(a.case, a.engine_setting, a.dplus, a.frequency, a.seed)
            print(run_point(profile, point, out, a.ranks, progress=not a.quiet, upto=a.upto))
        elif a.cmd == "bed":
            from .. import presets
            if a.preset is not None and a.preset not in presets.ORDER:
                raise SweepError(f"--preset {a.preset!r} is not a preset: one of "
                                 f"{', '.join(presets.ORDER)}")
            preset = a.preset if a.preset != profile.get("bed_preset", "medium") else None
            info = make_point_bed(profile, a.case, a.dplus, a.seed,
                            f"{out}/{bed_file(a.case, a.dplus, a.seed, preset)}", preset)
            print(info)
        else:
            for path in gather(profile, out, a.case, a.engines, a.allow_missing).values():
                print(path)
    except SweepError as e:
        print(f"sandswim sweep: {e}", file=sys.stderr)
        return 2
    except ValueError as e:       # a scene the run's settings make invalid (SceneError)
        from ..scene import SceneError
        if not isinstance(e, SceneError):
            raise
        print(f"sandswim sweep {a.cmd}: {e}", file=sys.stderr)
        return 2
    except OSError as e:          # a results folder that cannot be written, a full disk
        print(f"sandswim sweep {a.cmd}: {e.strerror}: {e.filename}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
