#!/usr/bin/python3
"""DEM against EDMD: CPU seconds per simulated time unit for the same swimmer scene and stroke.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_dem_vs_edmd.py [--fraction 0.5] [--rounds 1]

One CSV (``results/bench/dem_vs_edmd.csv``) and a printed summary.  The scene
is the examples' bulk scene (``examples/bulk/bulk.scene`` through
``sandswim.scene``, on its bed ``examples/bulk/data.bulk``: 1,108 grains
under the lid, D+ = 6, F = 0.125, T = 12), run for ``--fraction`` of the
first stroke from its start (default 0.5: phases A and B, 24 time units;
phases C and D mirror them, so twice that is a stroke) by

  * the DEM with the medium preset (kn 1e4, the preset's timestep 1.1e-4),
  * the DEM with the stiff preset (its timestep; it starts from the medium
    preset's bed, whose overlaps relax under the stiffer springs, as in
    the issue's probe),
  * EDMD with the TC model at t_c = 1e-3 (the paper's value).

Cost = CPU seconds of the engine's own loop (``bench/cost.py``: LAMMPS' loop
CPU, the EDMD ``run`` call's process CPU), per simulated time unit and scaled
to a stroke (4T = 48); the ratio DEM / EDMD; the whole child's CPU time
(setup included) is in the CSV too.  ``--rounds R`` repeats the three runs
interleaved (medium, stiff, EDMD, medium, ...) and reports the median.
"""

import argparse
import pathlib
import statistics
import sys
import tempfile
import time
import os

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import cost  # noqa: E402

HEADER = ["engine", "setting", "pair", "round", "atoms", "sim_time", "steps", "dt",
          "cpu_loop_s", "cpu_total_s", "cpu_per_time", "cpu_per_stroke", "ns_per_grain_step",
          "pair_pct", "events_per_disk_time", "ratio_to_edmd"]


def row(r, rnd, ratio=""):
    return [r["engine"], r["preset"], r.get("pair", ""), rnd, r["atoms"], r["sim_time"],
            r["steps"], r["dt"], r["cpu_loop"], r["cpu_total"], r["cpu_per_time"],
            r["cpu_per_stroke"], r.get("ns_per_grain_step", ""), r.get("pair_pct", ""),
            r.get("events_per_disk_time", ""), ratio]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", default=str(ROOT / "examples" / "bulk" / "data.bulk"))
    ap.add_argument("--fraction", type=float, default=0.5,
                    help="fraction of the first stroke to run (default 0.5)")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--presets", default="medium,stiff")
    ap.add_argument("--pairs", default="granular/disk,granular",
                    help="the grains' pair styles to run each preset with, side by side "
                         "(the plugin's granular/disk and stock granular)")
    ap.add_argument("--tc", type=float, default=cost.TC)
    ap.add_argument("--tc-ref", type=float, default=None,
                    help="also EDMD at this t_c (the converged reference, e.g. 1e-5)")
    ap.add_argument("--frequency", type=float, default=cost.FREQUENCY,
                    help="F = D+/4T of the stroke (default 0.125)")
    ap.add_argument("--out", default=str(ROOT / "results" / "bench" / "dem_vs_edmd.csv"))
    a = ap.parse_args(argv)
    pairs = [p for p in a.pairs.split(",") if p]
    presets = [f"{p}|{q}" for p in a.presets.split(",") if p for q in pairs]
    work = pathlib.Path(tempfile.mkdtemp(prefix="bench_dem_edmd_"))
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    load0 = os.getloadavg()[0]
    results = {p: [] for p in presets}
    results["edmd"] = []
    for rnd in range(a.rounds):
        for key in presets:
            p, q = key.split("|")
            r = cost.dem(a.bed, work / f"r{rnd}", preset=p, fraction=a.fraction, pair=q,
                         frequency=a.frequency)
            results[key].append(r)
            print(f"  DEM {p:7s} {q:14s}: {r['cpu_loop']:7.2f} s CPU for {r['sim_time']:g} time "
                  f"units ({r['steps']} steps of {r['dt']:.4g}): {r['cpu_per_time']:.3f} s per "
                  f"time unit, {r['ns_per_grain_step']:.1f} ns per grain-step, pair "
                  f"{r['pair_pct']:.0f} %", flush=True)
        for key, tc in (("edmd", a.tc), ("edmd_ref", a.tc_ref)):
            if tc is None:
                continue
            r = cost.edmd(a.bed, work / f"r{rnd}", tc=tc, fraction=a.fraction,
                          frequency=a.frequency)
            results.setdefault(key, []).append(r)
            print(f"  EDMD tc {tc:g}: {r['cpu_loop']:7.2f} s CPU for {r['sim_time']:g} time "
                  f"units ({r['events_per_disk_time']:.0f} events per disk per time unit): "
                  f"{r['cpu_per_time']:.3f} s per time unit", flush=True)
    load1 = os.getloadavg()[0]
    med = {k: statistics.median(r["cpu_per_time"] for r in v) for k, v in results.items()}
    rows = []
    for k, v in results.items():
        for rnd, r in enumerate(v):
            rows.append(row(r, rnd + 1, r["cpu_per_time"] / med["edmd"]))
    from sandswim.crosscheck import write_csv
    first = results["edmd"][0]
    comments = [
        f"bench/bench_dem_vs_edmd.py {' '.join(argv if argv is not None else sys.argv[1:])}",
        f"{date}; bed {pathlib.Path(a.bed).name}; D+ {first['dplus']:g}, T {first['period']:g} "
        f"(F {a.frequency:g}); the first {a.fraction:g} of stroke 1 from t = 0; load average "
        f"{load0:.2f} before, {load1:.2f} after; {os.cpu_count()} CPUs",
        "cpu_loop_s: the engine loop's CPU seconds (DEM: LAMMPS Loop time x CPU use; EDMD: "
        "process CPU of run()); cpu_total_s: the child process (setup included); "
        "cpu_per_stroke = cpu_per_time x 4T; ratio_to_edmd: cpu_per_time / EDMD's (median)"]
    write_csv(a.out, HEADER, rows, comments)
    print(f"# {date}, {a.rounds} round(s), {a.fraction:g} of a stroke, load {load0:.2f}->{load1:.2f}")
    for k in [*presets, "edmd", *(["edmd_ref"] if a.tc_ref else [])]:
        label = (f"DEM {k.replace('|', ' ')}" if not k.startswith("edmd") else
                 f"EDMD t_c = {a.tc if k == 'edmd' else a.tc_ref:g}")
        print(f"{label:28s} {med[k]:7.3f} CPU s per time unit, {med[k] * 4 * first['period']:7.1f}"
              f" s per stroke, ratio to EDMD {med[k] / med['edmd']:.2f}")
    for p in a.presets.split(","):
        keys = [f"{p}|{q}" for q in pairs]
        if len(keys) == 2:
            print(f"DEM {p}: {pairs[1]} / {pairs[0]} = {med[keys[1]] / med[keys[0]]:.2f} "
                  "(the whole step, side by side in this run)")
    print(f"wrote {a.out}")
    import shutil
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
