"""dx to 5 %: enough seeds of rung 5's swimmer at one F to resolve dx (issue 21, item 2).

Rung 5 resolves W to 3-4 % with 3 seeds x 5 strokes, but dx only to 5-9 %
(DEM) and 17 % (EDMD at t_c = 1e-5): a stroke's displacement scatters far
more than its work.  This module pools many seeds of a few settings at one F
(``swimmer-run --seed S`` of the default profile's scene, each seed its own
EDMD-made bed) and says how far dx is resolved and what the DEM-to-EDMD
difference in dx is at that precision.

* :func:`collect`: the run files of ``settings`` at F of ``sources``
  (folders) into ``OUT/runs/precision/`` (an existing copy is kept), so the
  committed table can be gathered again from the repository;
* :func:`rows`: one row per setting, every seed of its run files pooled with
  :func:`sandswim.crosscheck.swimmer.summarize` (rung 5's statistics:
  strokes 2-6, the error bar the larger of the SEMs over seeds and over the
  pooled strokes), each DEM row against the EDMD reference (the smallest
  t_c among the settings), and the seeds that 5 % on dx would take at the
  measured scatter (the SEM falls as 1/sqrt(seeds));
* :func:`table`: ``OUT/precision_F{F}.csv``.

Regenerate (``docs/accuracy_cost.md``, "dx to 5 %")::

    for s in $(seq 1 36); do for set in edmd_tc1e-05 dem_hard dem_hard_dt2; do
      PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck swimmer-run \\
          --setting $set --frequency 0.5 --seed $s --strokes 6 --out /tmp/rung5 --quiet
    done; done
    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck precision \\
        --out results/crosscheck --frequency 0.5 --runs /tmp/rung5/runs/swimmer
"""

import math
import pathlib

from . import swimmer
from .limits import _of_the_scene, against_reference, copy_runs, write_rows

TARGET = 0.05                      # the issue's precision on dx: 5 % of dx
SETTINGS = ("edmd_tc1e-05", "dem_hard", "dem_hard_dt2")   # dt2: issue 18 (W at 2 dt_preset)
OBSERVABLES = ("dx", "W")
COLUMNS = (("setting", "engine", "preset", "timescale", "frequency", "seeds", "n_seeds",
            "strokes_used")
           + tuple(c for o in OBSERVABLES for c in (o, o + "_err", o + "_rel_err"))
           + ("dx_lag1", "seeds_for_target", "reference")
           + tuple(c for o in OBSERVABLES for c in (o + "_vs_ref", o + "_vs_ref_err"))
           + ("cpu_per_time",))


def runs_folder(out):
    return pathlib.Path(out) / "runs" / "precision"


def table_path(out, frequency):
    return pathlib.Path(out) / f"precision_F{frequency:g}.csv"


def collect(out, sources, frequency, settings=SETTINGS):
    """Copy the run files at F of ``settings`` in ``sources`` (rung 5's scene only) into
    OUT/runs/precision/ (:func:`sandswim.crosscheck.limits.copy_runs`); returns the paths
    copied."""
    return copy_runs(sources, runs_folder(out), frequency, lambda m: m["setting"] in settings)


def seeds_for(n_seeds, rel_err, target=TARGET):
    """Seeds that bring a relative error bar ``rel_err`` measured with ``n_seeds``
    to ``target`` (the SEM falls as 1/sqrt(n)), rounded up.

    Example:
        >>> seeds_for(3, 0.17), seeds_for(36, 0.04)
        (35, 24)
    """
    if not (rel_err > 0 and n_seeds > 0):
        return math.nan
    return math.ceil(n_seeds * (rel_err / target) ** 2)


def rows(out, frequency):
    """One row per setting of OUT/runs/precision/ at F (see the module doc)."""
    runs = [swimmer.read_run(p) for p in sorted(runs_folder(out).glob(f"*_F{frequency:g}_s*.csv"))]
    runs = [(m, c) for m, c in runs if _of_the_scene(m) and m["setting"] in SETTINGS]
    if not runs:
        raise ValueError(f"crosscheck precision: no run files at F = {frequency:g} in "
                         f"{runs_folder(out)} (give --runs FOLDER of swimmer-run files)")
    table = swimmer.summarize(runs)
    for r in table:
        r["n_seeds"] = len(r["seeds"].split())
        for o in OBSERVABLES:
            r[o + "_rel_err"] = abs(r[o + "_err"] / r[o]) if r[o] else math.nan
        mine = [(m, c) for m, c in runs if m["setting"] == r["setting"]]
        r["dx_lag1"] = swimmer.stroke_statistics(mine)["dx"]["lag1"]
        r["seeds_for_target"] = seeds_for(r["n_seeds"], r["dx_rel_err"])
    against_reference(table, frequency, OBSERVABLES, "_vs_ref")
    return table


def table(out, frequency):
    """Write OUT/precision_F{F}.csv; returns (its path, the rows)."""
    rs = rows(out, frequency)
    path = table_path(out, frequency)
    write_rows(path, COLUMNS, rs, [
        f"issue 21, item 2: dx to {100 * TARGET:g} %: rung 5's swimmer at F = {frequency:g}, "
        "many seeds (each its own EDMD-made bed), the run files of runs/precision",
        "rung 5's statistics (swimmer.summarize): strokes 2-6, mean over seeds; _err the larger "
        "of the SEMs over seeds and over pooled strokes; _rel_err = _err/value",
        "dx_lag1: lag-1 autocorrelation of dx over the used strokes (each run's mean removed); "
        f"seeds_for_target: seeds for dx_rel_err = {TARGET:g} at the measured scatter",
        "_vs_ref = (X - reference)/reference, reference the EDMD setting of smallest t_c here, "
        "_vs_ref_err both error bars in quadrature",
        f"regenerate: python -m sandswim.crosscheck precision --out results/crosscheck "
        f"--frequency {frequency:g}"])
    return path, rs


def markdown(rs):
    def pct(r, o):
        if r["setting"] == r["reference"]:
            return "ref"
        if math.isnan(r[o + "_vs_ref_err"]):
            return "–"
        return f"{100 * r[o + '_vs_ref']:+.1f} ± {100 * r[o + '_vs_ref_err']:.1f} %"
    lines = ["| setting | seeds | strokes | dx | dx error bar | dx vs ref | W | W error bar "
             "| W vs ref | dx lag-1 | seeds for 5 % | CPU s / time unit |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rs:
        lines.append(f"| {r['setting']} | {r['n_seeds']} | {r['strokes_used']} "
                     f"| {r['dx']:.3f} ± {r['dx_err']:.3f} | {100 * r['dx_rel_err']:.1f} % "
                     f"| {pct(r, 'dx')} | {r['W']:.0f} ± {r['W_err']:.0f} "
                     f"| {100 * r['W_rel_err']:.1f} % | {pct(r, 'W')} | {r['dx_lag1']:+.2f} "
                     f"| {r['seeds_for_target']} | {r['cpu_per_time']:.3g} |")
    return "\n".join(lines)


def main(out, frequency, sources=()):
    """collect, table; returns the text to print."""
    copied = collect(out, sources, frequency)
    path, rs = table(out, frequency)
    return "\n".join([f"copied: {p}" for p in copied] + [markdown(rs), str(path)])
