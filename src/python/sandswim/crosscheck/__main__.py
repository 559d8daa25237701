"""``python -m sandswim.crosscheck binary|cooling|settled --out results/crosscheck``."""

import argparse
import sys

from .. import presets


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m sandswim.crosscheck",
        description="The DEM/EDMD cross-check ladder, rungs 1 (binary), 2 (cooling) and 3 "
        "(settled: a settled bed under the lid). "
        "Each run writes one file under OUT/runs (skipped when it exists, renamed into "
        "place when whole); the rung's table OUT/binary.csv, OUT/cooling.csv or "
        "OUT/settled.csv (and OUT/settled_profile.csv) is gathered from them.")
    parser.add_argument("rung", choices=["binary", "cooling", "settled", "drag"])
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
    parser.add_argument("--figure", default=None,
                        help="also draw the rung's figure to this PNG (matplotlib, Agg)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.rung == "binary":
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
