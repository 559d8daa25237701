"""``python -m sandswim.crosscheck RUNG --out results/crosscheck``.

RUNG: binary, cooling, settled, drag, swimmer (and swimmer-run, one of its runs), costmap,
limits (issue 21: both engines' limits at one F), precision (issue 21: dx to 5 % at one F).
"""

import argparse
import sys

from .. import presets


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m sandswim.crosscheck",
        description="The DEM/EDMD cross-check ladder, rungs 1 (binary), 2 (cooling), 3 "
        "(settled: a settled bed under the lid), 4 (drag) and 5 (swimmer), the cost map (costmap) "
        "and the two limits (limits). "
        "Each run writes one file under OUT/runs (skipped when it exists, renamed into "
        "place when whole); the rung's table OUT/binary.csv, OUT/cooling.csv or "
        "OUT/settled.csv (and OUT/settled_profile.csv) is gathered from them.")
    parser.add_argument("rung", choices=["binary", "cooling", "settled", "drag", "swimmer",
                                         "costmap", "swimmer-run", "limits", "precision"],
                        help="drag: rung 4 (a disk pulled through the bed); swimmer: rung 5 "
                        "(the swimmer, DEM against EDMD); costmap: the accuracy-cost figures "
                        "from OUT/swimmer.csv and OUT/cost.csv; swimmer-run: one run of rung 5 "
                        "(what the swimmer sweep starts); limits: DEM kn -> infinity against "
                        "EDMD t_c -> 0 at --frequency, from OUT/swimmer.csv and the run files "
                        "of --runs; precision: dx to 5 %%, many seeds of EDMD t_c = 1e-5 and "
                        "the hard DEM at --frequency, from the run files of --runs")
    parser.add_argument("--out", default="results/crosscheck", help="results folder")
    parser.add_argument("--presets", nargs="+", default=None, choices=presets.ORDER,
                        help="binary: presets (default all); cooling: DEM presets "
                        "(default medium stiff hard); settled: DEM presets (default all)")
    parser.add_argument("--steps", nargs="+", type=int, default=None,
                        help="binary: steps per contact time (default 20 30 50 100 150)")
    parser.add_argument("--calibrations", nargs="+", default=None,
                        help="binary: none verlet phase_mean (default all)")
    parser.add_argument("--seeds", nargs="+", type=int, default=None,
                        help="cooling: EDMD seeds (default 1 2 3 4 5; DEM: the first)")
    parser.add_argument("--bed-seed", type=int, default=None,
                        help="settled: seed of the EDMD-made bed (default 1; use another OUT)")
    parser.add_argument("--profile", default="default", choices=["default", "large", "test"],
                        help="swimmer: the grid (docs/accuracy_cost.md, rung 5)")
    parser.add_argument("--workers", type=int, default=2,
                        help="swimmer: runs at once, each its own process (default 2)")
    parser.add_argument("--setting",
                        help="swimmer-run: dem_PRESET[_dtK], edmd_tcX, edmd_tau_PRESET")
    parser.add_argument("--frequency", type=float, help="swimmer-run, limits, precision: F")
    parser.add_argument("--runs", nargs="+", default=(),
                        help="limits: folders of rung-5 run files to collect into "
                        "OUT/runs/limits (settings not in OUT/swimmer.csv); precision: into "
                        "OUT/runs/precision")
    parser.add_argument("--seed", type=int, help="swimmer-run: the bed's seed")
    parser.add_argument("--strokes", type=int, help="swimmer-run: strokes")
    parser.add_argument("--free", action="store_true", help="swimmer-run: the free surface")
    parser.add_argument("--gather", action="store_true",
                        help="swimmer: only gather the tables from the finished runs")
    parser.add_argument("--figure", default=None,
                        help="also draw the rung's figure to this PNG, and its PDF beside it "
                        "(matplotlib, Agg; sandswim.plotstyle; limits: a folder, or a PNG)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.rung == "swimmer-run":
        from . import swimmer
        return swimmer.child_main(args)
    if args.rung == "limits":
        from . import limits
        if args.frequency is None:
            parser.error("limits needs --frequency")
        print(limits.main(args.out, args.frequency, args.runs, args.figure))
        return 0
    if args.rung == "precision":
        from . import precision
        if args.frequency is None:
            parser.error("precision needs --frequency")
        try:
            print(precision.main(args.out, args.frequency, args.runs))
        except ValueError as e:
            print(f"sandswim {e}", file=sys.stderr)
            return 2
        return 0
    if args.rung == "swimmer":
        from . import swimmer
        profile = swimmer.PROFILES[args.profile]
        table = (swimmer.gather(args.out, profile) if args.gather else
                 swimmer.sweep(args.out, profile, args.workers, progress=not args.quiet))
        if args.figure:
            from . import costmap
            print(costmap.plot_all(args.out, args.figure))
    elif args.rung == "costmap":
        from . import costmap
        table = costmap.plot_all(args.out, args.figure or "docs")
    elif args.rung == "binary":
        from . import binary
        table = binary.sweep(args.out, args.presets or presets.ORDER,
                             args.steps or binary.STEPS_PER_CONTACT,
                             args.calibrations or binary.CALIBRATIONS, progress=not args.quiet)
        if args.figure:
            print(binary.plot(args.out, args.figure))
    elif args.rung == "drag":
        from . import drag    # rung 4 (drag.py: its options are its Spec)
        table = drag.sweep(args.out, progress=not args.quiet)
        if args.figure:
            print(drag.plot(args.out, args.figure))
    elif args.rung == "settled":
        from . import settled
        spec = settled.Spec(seed=args.bed_seed) if args.bed_seed else settled.DEFAULT
        table = settled.sweep(args.out, args.presets or settled.DEM_PRESETS, spec,
                              progress=not args.quiet)
        if args.figure:
            print(settled.plot(args.out, args.figure))
    else:
        from . import cooling
        table = cooling.sweep(args.out, args.presets or cooling.DEM_PRESETS,
                              tuple(args.seeds or cooling.SEEDS), progress=not args.quiet)
        if args.figure:
            print(cooling.plot(args.out, args.figure))
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
