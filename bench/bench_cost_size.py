#!/usr/bin/python3
"""Cost against bed size: CPU seconds per stroke of the DEM and of EDMD for bulk beds of 2-4 sizes.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_beds.py w96_d24_D6 w48_d48_D6 w96_d48_D6
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_cost_size.py [--fraction 0.5] [--paper 0.025]

One CSV (``results/bench/cost_size.csv``) and a printed summary.  The
scene is the examples' bulk scene (``bench/cost.py``: the bed's D+ = 6
swimmer at F = 0.125, T = 12, the lid, gravity), on beds of one recipe
(``bench/bench_beds.py``: the bed tool, medium preset, seed 1, swimmer at
mid-depth; the wide beds are the narrow ones tiled in x):

  48 x 22  examples/bulk/data.bulk (1,108 grains; D+ 6 at depth 12)
  96 x 24  twice as wide          (w96_d24_D6, ~2,300 grains; depth 12)
  48 x 80  the paper's depth      (w48_d80_D6, ~3,800 grains; depth 40; the 20k bed's tile)
  48 x 47, 96 x 47 (w48_d48_D6, w96_d48_D6; not in the default run: their beds cost
           CPU that this session did not have)

Each engine runs the first ``--fraction`` of stroke 1 from t = 0 (default
0.25: phase A; 0.5, phases A and B, is a better sample, since C and D mirror
A and B, but costs twice the CPU); the cost per stroke is the CPU seconds of
that window scaled to 4T (stated in the CSV: measured over part of a stroke
and scaled).  bench_dem_vs_edmd.py measures the small bed over half a
stroke: the ratio of the two on that bed says how far phase A alone is from
the stroke's mean.  Every run writes its own result file
(``results/bench/cost_size_runs/SIZE_ENGINE_fFRACTION.json``) and a run whose
file exists is not run again, so the sizes can be run at different times
(``--sizes``) and the CSV gathers all that exist for the chosen sizes.  DEM: medium preset at its timestep 1.1e-4; EDMD:
t_c = 1e-3.  ``--paper F`` adds the ~20k-grain bed of the MPI bench
(w240_d80_D20: 240 x 80, D+ = 20, T = 40) for the fraction F of its stroke.

The summary fits, per engine, cost per grain and time unit = k depth^b
(the DEM's should not depend on depth; EDMD's rises with the pressure) and
cost per time unit = c N^a, and extrapolates both to the paper's bed
(160 x 80, 12,767 grains).
"""

import argparse
import json
import math
import os
import pathlib
import statistics
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import bench_beds  # noqa: E402
import cost  # noqa: E402

SIZES = [("48x22", None), ("96x24", "w96_d24_D6"), ("48x80", "w48_d80_D6"),
         ("48x47", "w48_d48_D6"), ("96x47", "w96_d48_D6")]
DEFAULT_SIZES = "48x22,96x24,48x80"
PAPER_BED = (160.0, 80.0, 12767)       # the paper's bed (issue 10): width, depth, grains

HEADER = ["size", "bed", "width", "depth", "grains", "dplus", "period", "engine", "setting",
          "fraction", "sim_time", "cpu_loop_s", "cpu_total_s", "cpu_per_time", "cpu_per_stroke",
          "us_per_grain_time", "events_per_disk_time", "dem_over_edmd"]


def bed_path(name):
    return ROOT / "examples" / "bulk" / "data.bulk" if name is None else bench_beds.path(name)


def fit_power(x, y, span=1.5):
    """y = c x^a by least squares in logs: (c, a); None unless max(x)/min(x) >= span
    (two depths of 22 and 24 say nothing about a power of the depth)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 2 or x.max() / x.min() < span:
        return None
    x, y = np.log(x), np.log(y)
    a, lc = np.polyfit(x, y, 1)
    return math.exp(lc), a


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fraction", type=float, default=0.25,
                    help="fraction of stroke 1 measured (default 0.25: phase A)")
    ap.add_argument("--sizes", default=DEFAULT_SIZES,
                    help=f"sizes to run (default {DEFAULT_SIZES}; also 48x47, 96x47)")
    ap.add_argument("--paper", type=float, default=0.0,
                    help="also the ~20k bed w240_d80_D20 for this fraction of its stroke")
    ap.add_argument("--out", default=str(ROOT / "results" / "bench" / "cost_size.csv"))
    ap.add_argument("--runs", default=str(ROOT / "results" / "bench" / "cost_size_runs"),
                    help="one JSON file per (size, engine, fraction) run; existing ones are "
                         "reused, not run again (delete them to measure again)")
    a = ap.parse_args(argv)
    chosen = [s for s in SIZES if s[0] in a.sizes.split(",")]
    if a.paper > 0:
        chosen.append(("240x80 D20", "w240_d80_D20"))
    missing = [n for _, n in chosen if n and not bench_beds.ready(n)]
    if missing:
        raise SystemExit(f"bench_cost_size: beds not made yet: {', '.join(missing)}; make them "
                         f"once with PYTHONPATH=build/python /usr/bin/python3 "
                         f"bench/bench_beds.py {' '.join(missing)}")
    from sandswim.beds import read_info
    work = pathlib.Path(tempfile.mkdtemp(prefix="bench_cost_size_"))
    runs_dir = pathlib.Path(a.runs)
    runs_dir.mkdir(parents=True, exist_ok=True)
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    load0 = os.getloadavg()[0]
    rows, res = [], []
    for label, name in chosen:
        bed = bed_path(name)
        info = read_info(str(bed) + ".lmp")
        frac = a.paper if name == "w240_d80_D20" else a.fraction
        pair = {}
        for engine in ("dem", "edmd"):
            sub = work / label.replace(" ", "_")
            # one result file per run; a run whose file exists is not run again
            run_file = runs_dir / f"{label.replace(' ', '_')}_{engine}_f{frac:g}.json"
            if run_file.exists():
                r = json.loads(run_file.read_text())
                r["reused"] = True
            else:
                r = cost.dem(bed, sub, "medium", frac) if engine == "dem" else \
                    cost.edmd(bed, sub, cost.TC, frac)
                r["date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
                r["load"] = os.getloadavg()[0]
                from sandswim.crosscheck import atomic_file
                with atomic_file(run_file) as fh:
                    json.dump(r, fh, indent=1)
            pair[engine] = r
            grains = int(info["bed_ngrains"])
            print(f"  {label:10s} {engine:4s} {grains:6d} grains: "
                  f"{'(reused) ' if r.get('reused') else ''}{r['cpu_loop']:7.2f} s CPU for "
                  f"{r['sim_time']:g} time units, {r['cpu_per_stroke']:8.1f} s per stroke"
                  + (f" ({r['events_per_disk_time']:.0f} events/disk/time)"
                     if engine == "edmd" else ""), flush=True)
        for engine, r in pair.items():
            grains = int(info["bed_ngrains"])
            rows.append([label, bed.name, info["bed_width"], info["bed_lid_height"], grains,
                         r["dplus"], r["period"], engine, r["preset"], frac, r["sim_time"],
                         r["cpu_loop"], r["cpu_total"], r["cpu_per_time"], r["cpu_per_stroke"],
                         1e6 * r["cpu_per_time"] / grains, r.get("events_per_disk_time", ""),
                         pair["dem"]["cpu_per_time"] / pair["edmd"]["cpu_per_time"]])
            res.append({"size": label, "name": name, "engine": engine, "grains": grains,
                        "width": info["bed_width"], "depth": info["bed_lid_height"], **r})
    load1 = os.getloadavg()[0]

    # fits over the D+ = 6 sizes
    fits = {}
    lines = []
    for engine in ("dem", "edmd"):
        pts = [r for r in res if r["engine"] == engine and r["name"] != "w240_d80_D20"]
        fd = fit_power([r["depth"] for r in pts],
                       [r["cpu_per_time"] / r["grains"] for r in pts])
        fn = fit_power([r["grains"] for r in pts], [r["cpu_per_time"] for r in pts])
        fits[engine] = (fd, fn)
        w, h, n = PAPER_BED
        if fn:
            lines.append(f"{engine}: cost per time unit ~ N^{fn[1]:.2f} over "
                         f"{', '.join(r['size'] for r in pts)}")
        if fd:
            per_time = fd[0] * h ** fd[1] * n
            lines.append(f"{engine}: cost per grain-time ~ depth^{fd[1]:.2f}; paper bed (160 x 80, "
                         f"{n} grains), D+ 6 at F 0.125: {per_time:.2f} s per time unit "
                         f"(from the depth fit)")
            rows.append(["paper 160x80 (extrapolated)", "", w, h, n, "", "", engine,
                         "fit k depth^b x N", "", "", "", "", per_time, "", 1e6 * per_time / n,
                         "", ""])
    if all(fits[e][0] for e in fits):
        d = fits["dem"][0][0] * PAPER_BED[1] ** fits["dem"][0][1]
        e = fits["edmd"][0][0] * PAPER_BED[1] ** fits["edmd"][0][1]
        lines.append(f"paper bed: DEM (medium) / EDMD (t_c 1e-3) = {d / e:.2f} (extrapolated)")

    from sandswim.crosscheck import write_csv
    comments = [
        f"bench/bench_cost_size.py {' '.join(argv if argv is not None else sys.argv[1:])}",
        f"{date}; the bulk scene (F {cost.FREQUENCY}) on each bed; the first fraction of stroke "
        f"1 from t = 0 measured, cpu_per_stroke = cpu_per_time x 4T (scaled, not run); DEM "
        f"medium preset, EDMD t_c {cost.TC:g}; load average {load0:.2f} before, {load1:.2f} "
        f"after; {os.cpu_count()} CPUs",
        "cpu_loop_s: the engine loop's CPU seconds (bench/cost.py); us_per_grain_time: "
        "microseconds of CPU per grain per time unit; dem_over_edmd: the DEM's cpu_per_time "
        "over EDMD's on the same bed", *lines]
    write_csv(a.out, HEADER, rows, comments)
    print(f"# {date}, load {load0:.2f}->{load1:.2f}; {a.fraction:g} of a stroke, scaled to 4T")
    print(f"{'size':10s} {'grains':>6s} {'DEM s/stroke':>13s} {'EDMD s/stroke':>14s} "
          f"{'DEM/EDMD':>9s} {'EDMD ev/disk/t':>15s}")
    for label, _ in chosen:
        d = next(r for r in res if r["size"] == label and r["engine"] == "dem")
        e = next(r for r in res if r["size"] == label and r["engine"] == "edmd")
        print(f"{label:10s} {d['grains']:6d} {d['cpu_per_stroke']:13.1f} "
              f"{e['cpu_per_stroke']:14.1f} {d['cpu_per_time'] / e['cpu_per_time']:9.2f} "
              f"{e['events_per_disk_time']:15.0f}")
    for ln in lines:
        print(ln)
    print(f"wrote {a.out}")
    import shutil
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
