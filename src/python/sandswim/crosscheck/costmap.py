"""The accuracy-cost map of issue 10, from the gathered tables of rungs 3 and 5.

* :func:`errors`: the relative error of every DEM setting's dx and W (rung 5,
  ``swimmer.csv``) against an EDMD reference, per F, with its uncertainty
  from the two SEMs (over seeds) in quadrature, and the DEM's CPU seconds per
  simulated time unit (``cost.csv``).  Written to ``OUT/cost_map.csv``.
* :func:`recommend`: the cheapest DEM setting whose dx and W are both within
  5 % of the reference at every F where both were run.
* :func:`plot_map` (figure 1, ``docs/accuracy_cost_map.png``): |relative
  error| against CPU seconds per time unit, one point per preset and
  timestep, per F; EDMD's own cost marked; rung 3's lid height added.
* :func:`plot_timescale` (figure 2, ``docs/accuracy_cost_timescale.png``):
  both engines' W, dx, per-phase drag works and cost against their time scale
  (EDMD's t_c, the DEM's contact time), the two limits side by side.

The reference is EDMD at the smallest t_c run at each F (W converges as
t_c -> 0 where the sweep went far enough, docs/accuracy_cost.md), or a named
EDMD setting, or with ``pairing=True`` for each DEM preset the EDMD run at
t_c = that preset's contact time.

Regenerate (after the swimmer sweep)::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck costmap \\
        --out results/crosscheck --figure docs
"""

import math
import pathlib

import numpy as np

from . import read_csv, write_csv
from .. import plotstyle
from .swimmer import reference_setting, setting_info  # noqa: F401 (costmap.reference_setting)

PAPER_TC = "edmd_tc0.001"
TOLERANCE = 0.05
# the F at which rung 5 asks the hard-disk question: a recommended setting was run at each
FREQUENCIES = (0.125, 0.5, 2.0)
# the fast strokes, where the two limits meet (issue 21: docs/accuracy_cost.md, "The two
# limits at three frequencies"); at F = 0.125 the DEM's kn -> infinity limit is its own
FAST_FREQUENCIES = (0.5, 2.0)
FLOOR = 1e-3                # |relative error| below this is drawn at it (figure 1)
OBSERVABLES = ("dx", "W")


def _err(row, o):
    """The error bar of observable o: the larger of the two SEMs (swimmer.summarize)."""
    e = row.get(o + "_err")
    if isinstance(e, float) and not math.isnan(e):
        return e
    return float(np.nanmax([row[o + "_sem"], row.get(o + "_sem_strokes", math.nan)]))


def _rows(out):
    """Rung 5's rows under the lid: ``OUT/swimmer.csv``'s, then those of the settings
    issue 21 ran beside it (``OUT/runs/limits/``: kn1e7, kn1e8, EDMD below t_c =
    1e-5), summarized the same way (their ``cost_source`` "run": their costs were
    measured with the decks' kernel)."""
    out = pathlib.Path(out)
    rows = [r for r in read_csv(out / "swimmer.csv") if r["lid"] == "on"]
    return rows + _limit_rows(out, rows)


def _limit_rows(out, rows):
    from .limits import _of_the_scene, runs_folder
    from .swimmer import read_run, summarize
    known = {(r["setting"], r["frequency"]) for r in rows}
    runs = [read_run(p) for p in sorted(runs_folder(out).glob("*.csv"))]
    runs = [(m, c) for m, c in runs if _of_the_scene(m)
            and (m["setting"], float(m["frequency"])) not in known
            and not setting_info(m["setting"]).get("elastic_below")]    # no t_c: not on the map
    return [dict(r, cost_source="run") for r in summarize(runs)] if runs else []


def _cost(out):
    return {(r["setting"], r["lid"]): r for r in read_csv(pathlib.Path(out) / "cost.csv")}


def errors(out, reference=None, pairing=False):
    """Rows (setting, F, observable, value, ref, rel_err, rel_err_sigma, cpu_per_time)."""
    rows = _rows(out)
    by = {(r["setting"], r["frequency"]): r for r in rows}
    cost = _cost(out)
    moved = new_costs(out)
    result = []
    for r in rows:
        if r["engine"] != "dem":
            continue
        ref_name = (f"edmd_tau_{r['preset']}" if pairing else
                    reference_setting(rows, r["frequency"], reference))
        ref = by.get((ref_name, r["frequency"]))
        if ref is None:
            continue
        for o in OBSERVABLES:
            v, sv, w, sw = r[o], _err(r, o), ref[o], _err(ref, o)
            rel = (v - w) / w if w else math.nan
            sig = (math.hypot(sv / w, v * sw / w ** 2) if w else math.nan)
            result.append(dict(setting=r["setting"], preset=r["preset"],
                               dt_factor=r["dt_factor"], frequency=r["frequency"],
                               observable=o, value=v, value_sem=sv, reference=ref_name,
                               ref_value=w, ref_sem=sw, rel_err=rel, rel_err_sigma=sig,
                               cpu_per_time=r["cpu_per_time"],
                               ref_cpu_per_time=ref["cpu_per_time"],
                               cost_all_f=cost.get((r["setting"], "on"), {}).get(
                                   "cpu_per_time", math.nan),
                               **_kernel_cost(r, ref, moved)))
    return result


def _kernel_cost(row, ref, moved):
    """The DEM row's CPU per time unit with the decks' kernel and fixes, and the
    reference's beside it: ``cost_granular_disk.csv``'s side-by-side pair where it
    has the setting, the run's own (and the reference row's) for a row whose runs
    used the kernel (``cost_source`` "run"), else NaN (the row has only the stock
    lines' cost, 3-3.6 times the kernel's)."""
    m = moved.get((row["setting"], row["frequency"]))
    if m is not None:
        # the bench ran EDMD at t_c = 1e-5 beside it: that pair when it is the reference,
        # else the reference row's own cost (EDMD's code, and so its cost, did not change)
        return dict(cpu_kernel=m["cpu_per_time"],
                    ref_cpu_kernel=(m["ref_cpu_per_time"] if ref["setting"] == BENCH_REFERENCE
                                    else ref["cpu_per_time"]))
    if row.get("cost_source") == "run":
        return dict(cpu_kernel=row["cpu_per_time"], ref_cpu_kernel=ref["cpu_per_time"])
    return dict(cpu_kernel=math.nan, ref_cpu_kernel=math.nan)


def _costs(es):
    """A setting's CPU per time unit over its rows, and its reference's: the decks'
    kernel's where every row has it (``kernel`` True), else the stock lines'."""
    kernel = all(math.isfinite(e.get("cpu_kernel", math.nan)) for e in es)
    cpu, ref = ("cpu_kernel", "ref_cpu_kernel") if kernel else ("cpu_per_time",
                                                                "ref_cpu_per_time")
    return float(np.mean([e[cpu] for e in es])), float(np.mean([e[ref] for e in es])), kernel


def recommend(errs, tolerance=TOLERANCE, observables=OBSERVABLES, frequencies=None):
    """The cheapest DEM setting within tolerance for ``observables`` (dx and W) at
    every F it shares with the reference (``frequencies``: it must have been run at
    each of them): (setting, dict(cpu_per_time, ratio to the reference's, frequencies,
    kernel: the costs are the decks' kernel's)) or (None, {setting: worst |error|}).
    Costs: the decks' kernel's where the setting has them at every F, else the stock
    lines' (:func:`_costs`)."""
    by_setting = {}
    for e in errs:
        if e["observable"] in observables and (frequencies is None
                                               or e["frequency"] in frequencies):
            by_setting.setdefault(e["setting"], []).append(e)
    ok = []
    for s, es in by_setting.items():
        fs = sorted({e["frequency"] for e in es})
        if frequencies is not None and not set(frequencies) <= set(fs):
            continue
        if all(abs(e["rel_err"]) <= tolerance for e in es):
            cpu, ref, kernel = _costs(es)
            ok.append((cpu / ref, cpu, s, fs, kernel))
    if not ok:
        worst = {s: max(abs(e["rel_err"]) for e in es) for s, es in by_setting.items()}
        return None, worst
    # ranked by the ratio to the reference's cost, each measured the same way as its
    # setting's (a stock-lines cost is 3-3.6 times a kernel cost: not comparable as is)
    ratio, cpu, s, freqs, kernel = min(ok)
    return s, dict(cpu_per_time=cpu, ratio=ratio, frequencies=freqs, kernel=kernel)


COLUMNS = ("setting", "preset", "dt_factor", "frequency", "observable", "value", "value_sem",
           "reference", "ref_value", "ref_sem", "rel_err", "rel_err_sigma", "cpu_per_time",
           "ref_cpu_per_time")


def write_table(out, reference=None):
    """OUT/cost_map.csv: the errors against the reference and against the pairing law."""
    out = pathlib.Path(out)
    rows = _rows(out)
    refs = {f: reference_setting(rows, f, reference) for f in sorted({r["frequency"]
                                                                       for r in rows})}
    errs = (errors(out, reference) + errors(out, PAPER_TC) + errors(out, pairing=True))
    ref_errs = errors(out, reference)
    best, info = recommend(ref_errs, frequencies=FREQUENCIES)
    lines = [recommendation_text(ref_errs, fs, label) for fs, label in (
        (FREQUENCIES, "every F"), (FAST_FREQUENCIES, "the fast strokes only"))]
    write_csv(out / "cost_map.csv", COLUMNS, [[e[c] for c in COLUMNS] for e in errs], [
        "the accuracy-cost map: DEM dx and W against EDMD at the smallest t_c run at each F ("
        + ", ".join(f"F {f:g}: {r}" for f, r in refs.items()) + "), against EDMD at the "
        "paper's t_c = 1e-3, and against EDMD at t_c = the preset's contact time "
        "(edmd_tau_PRESET)",
        "rel_err = (DEM - EDMD)/EDMD; rel_err_sigma from the SEMs over seeds in quadrature; "
        "cpu_per_time: CPU s per simulated time unit at this F",
        *lines,
        "regenerate: python -m sandswim.crosscheck costmap --out results/crosscheck"])
    return out / "cost_map.csv", best, info


def recommendation_text(errs, frequencies, label):
    """One line: the recommendation over ``frequencies``, with the chosen setting's
    errors and their error bars (a point estimate within 5 % is not a resolved one)."""
    best, info = recommend(errs, frequencies=frequencies)
    head = (f"recommendation, {label} (|rel_err| <= {TOLERANCE} for dx and W at each F of "
            f"{', '.join(f'{f:g}' for f in frequencies)}, every one run): ")
    if not best:
        return head + "none: worst |rel_err| per setting " + ", ".join(
            f"{k} {v:.3g}" for k, v in sorted(info.items()))
    mine = sorted((e for e in errs if e["setting"] == best and e["frequency"] in frequencies),
                  key=lambda e: (e["frequency"], e["observable"]))
    return head + (f"{best}, {info['ratio']:.3g} x the reference's CPU per time unit ("
                   f"{'the decks' + chr(39) + ' kernel' if info['kernel'] else 'stock lines'}); "
                   + "; ".join(f"F {e['frequency']:g} {e['observable']} {100 * e['rel_err']:+.1f}"
                               f" +- {100 * e['rel_err_sigma']:.1f} %" for e in mine))


PRESET_COLOURS = plotstyle.PRESET_COLOURS
DT_MARKERS = {1: "o", 2: "s", 4: "^"}
OBSERVABLE_SYMBOLS = {"dx": r"\Delta x", "W": "W"}


NEW_COSTS = "cost_granular_disk.csv"     # the DEM settings re-measured with the decks' kernel
BENCH_REFERENCE = "edmd_tc1e-05"         # the EDMD run beside them there (ref_cpu_per_time)


def new_costs(out):
    """{(setting, F): row} of ``OUT/cost_granular_disk.csv`` ({} if absent): the
    rung-5 DEM settings' CPU per time unit with pair granular/disk, fix nve/disk
    and fix wall/disk (the same trajectories, so the same errors)."""
    path = pathlib.Path(out) / NEW_COSTS
    if not path.exists():
        return {}
    return {(r["setting"], r["frequency"]): r for r in read_csv(path)}


def _tc_colour(tc, tcs):
    """EDMD's t_c as a grey, darker for smaller t_c (the converged end)."""
    order = sorted(tcs)
    return str(round(0.05 + 0.65 * order.index(tc) / max(1, len(order) - 1), 3))


TIMESCALE_LABEL = ("time scale [$\\sqrt{d/g}$]\n"
                   "EDMD: $t_c$ · DEM: contact time")
COST_LABEL = plotstyle.axis_label("cost", "cpu_per_time")
FLOOR_LABEL = f"floor ${plotstyle.power_of_ten(FLOOR)}$ (smaller errors are drawn on it)"


@plotstyle.styled
def plot_map(out, path, reference=None, formats=plotstyle.FORMATS):
    """Figure 1: |relative error| against CPU per time unit (see the module's text);
    where ``cost_granular_disk.csv`` has a setting's new cost, a star at it and a
    line from the old cost (the same error).  One row of panels per F (dx and
    W), then rung 3's settled bed; one legend below.  Writes ``path`` (PNG)
    and its PDF; returns ``path``."""
    plt = plotstyle.pyplot()
    out = pathlib.Path(out)
    moved = new_costs(out)
    rows = _rows(out)
    errs = errors(out, reference)
    freqs = sorted({e["frequency"] for e in errs})
    refs = {f: reference_setting(rows, f, reference) for f in freqs}
    settled_csv = out / "settled.csv"
    nrow = len(freqs) + (1 if settled_csv.exists() else 0)
    fig, axes = plt.subplots(nrow, 2, figsize=(8.0, 2.75 * nrow + 0.6), squeeze=False)
    refcost = {r["frequency"]: r["cpu_per_time"] for r in rows
               if r["setting"] == refs.get(r["frequency"])}
    edmd_rows = [r for r in rows if r["engine"] == "edmd" and r["setting"].startswith("edmd_tc")]
    tcs = sorted({r["tc"] for r in edmd_rows})
    for i, f in enumerate(freqs):
        ref = refs[f]
        for j, o in enumerate(OBSERVABLES):
            ax = axes[i][j]
            ax.set_xscale("log")
            ax.set_yscale("log")
            for e in errs:
                if e["frequency"] != f or e["observable"] != o:
                    continue
                y = max(abs(e["rel_err"]), FLOOR)
                sig = 0.0 if math.isnan(e["rel_err_sigma"]) else e["rel_err_sigma"]
                k = int(e["dt_factor"])
                colour = PRESET_COLOURS.get(e["preset"], "k")
                plotstyle.log_errorbar(ax, [e["cpu_per_time"]], [y], [sig], FLOOR,
                                       fmt=DT_MARKERS.get(k, "o"), color=colour, ms=6,
                                       label=plotstyle.setting_label(e["setting"]))
                now = moved.get((e["setting"], f))
                if now is not None:
                    ax.plot([e["cpu_per_time"], now["cpu_per_time"]], [y, y], color=colour,
                            lw=0.8, ls=":")
                    ax.plot(now["cpu_per_time"], y, "*", color=colour, ms=10,
                            label="the same DEM setting at its cost with pair granular/disk")
                    ax.axvline(now["ref_cpu_per_time"], color="k", ls="-.", lw=0.8,
                               label=f"the reference's cost, measured beside granular/disk")
            # EDMD's other t_c against the reference: its own accuracy knob
            w = next((q for q in rows if q["setting"] == ref and q["frequency"] == f), None)
            pts = sorted((r["tc"], r["cpu_per_time"], max(abs((r[o] - w[o]) / w[o]), FLOOR))
                         for r in edmd_rows
                         if w is not None and w[o] and r["frequency"] == f and r["setting"] != ref)
            if pts:
                ax.plot([q[1] for q in pts], [q[2] for q in pts], "-", color="0.75", lw=0.8,
                        zorder=1)
            for tc, cost, err in pts:
                ax.plot(cost, err, "X", color=_tc_colour(tc, tcs), ms=7, mec="none",
                        label=f"EDMD, $t_c = {plotstyle.power_of_ten(tc)}$", zorder=2)
            if f in refcost:
                ax.axvline(refcost[f], color="k", ls=":", lw=1,
                           label="the reference's cost (EDMD at the smallest $t_c$ run)")
            ax.axhline(TOLERANCE, color="gray", ls="--", lw=0.8, label="5 %")
            ax.axhline(FLOOR, color="0.6", lw=0.6, label=FLOOR_LABEL)
            ax.set_ylim(FLOOR * 0.7, 1.5)
            ax.set_xlim(4e-3, 20.0)          # kn1e8 costs ~8.5 CPU s a time unit
            sym = OBSERVABLE_SYMBOLS[o]
            ax.set_title(f"${sym}$, $F = {f:g}$ (reference: EDMD, "
                         f"$t_c = {plotstyle.power_of_ten(setting_info(ref)['tc'])}$)",
                         fontsize=9)
            ax.set_ylabel(f"$|{sym}_{{DEM}}/{sym}_{{EDMD}} - 1|$")
            if i == nrow - 1:
                ax.set_xlabel(COST_LABEL)
    if settled_csv.exists():
        st = read_csv(settled_csv)
        e0 = next(r for r in st if r["engine"] == "edmd")
        for j, (key, label, sym) in enumerate((("lid_height", "lid height", "h"),
                                               ("phi_bulk", "bulk packing fraction", r"\phi"))):
            ax = axes[-1][j]
            for r in st:
                if r["engine"] == "edmd":
                    continue
                ax.plot(r["cpu_per_time"], abs(r[key] / e0[key] - 1), "o",
                        color=PRESET_COLOURS.get(r["preset"], "k"),
                        label=plotstyle.setting_label(r["engine"]))
            ax.axvline(e0["cpu_per_time"], color="k", ls=":", lw=1)
            ax.set_ylim(1e-4, 1.5)
            ax.axhline(TOLERANCE, color="gray", ls="--", lw=0.8)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_title(f"rung 3, a settled bed: {label}", fontsize=9)
            ax.set_ylabel(f"$|{sym}_{{DEM}}/{sym}_{{EDMD}} - 1|$ ($t_c = 10^{{-3}}$)")
            ax.set_xlabel(COST_LABEL)
    h, lab = plotstyle.handles(*axes.flat)
    tc_of = {f"EDMD, $t_c = {plotstyle.power_of_ten(tc)}$": tc for tc in tcs}
    order = sorted(range(len(lab)), key=lambda k: _legend_rank(lab[k], tc_of))
    fig.suptitle("Accuracy against cost: rung 5's swimmer, each DEM setting against EDMD "
                 "(cost: CPU seconds per unit of simulated time)")
    fig.tight_layout(rect=(0, 0.0, 1, 0.985))
    fig.legend([h[k] for k in order], [lab[k] for k in order], loc="upper center",
               bbox_to_anchor=(0.5, 0.0), ncol=2, frameon=False)
    return plotstyle.save(fig, path, formats)[0]


def _legend_rank(label, tc_of):
    """DEM settings by preset and timestep, then EDMD by falling t_c, then the lines."""
    for k, p in enumerate(plotstyle.PRESETS):
        if label.startswith(f"DEM, {p} preset"):
            return (0, k, label)
    if label in tc_of:
        return (1, -tc_of[label], label)
    return (2, 0, label)


@plotstyle.styled
def plot_timescale(out, path, formats=plotstyle.FORMATS):
    """Figure 2: both engines' answers and costs against their time scale: EDMD
    against its t_c, the DEM against its presets' contact time (the lightest
    pair's), on one axis of time in sqrt(d/g).  Returns ``path``."""
    plt = plotstyle.pyplot()
    from matplotlib.lines import Line2D
    rows = _rows(out)
    freqs = sorted({r["frequency"] for r in rows})
    panels = (("W", "net work per stroke", plotstyle.axis_label("$W$", "energy")),
              ("dx", "displacement per stroke", plotstyle.axis_label(r"$\Delta x$", "length")),
              ("WA_A", "anterior disk's work in phase A",
               plotstyle.axis_label("$W_{A,A}$", "energy")),
              ("WP_C", "posterior disk's work in phase C",
               plotstyle.axis_label("$W_{P,C}$", "energy")),
              ("cpu_per_time", "cost", COST_LABEL),
              ("tc_elastic_fraction", "EDMD: collisions the TC rule made elastic",
               "fraction of collisions"))
    fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.8))
    colours = dict(zip(freqs, ("tab:purple", "tab:blue", "tab:orange", "tab:red", "k")))
    for ax, (key, title, ylabel) in zip(axes.flat, panels):
        if key == "cpu_per_time":
            ax.set_yscale("log")
        for f in freqs:
            for engine, style in (("edmd", "-o"), ("dem", "--s")):
                if engine == "dem" and key == "tc_elastic_fraction":
                    continue
                sel = sorted((r for r in rows if r["frequency"] == f and r["engine"] == engine
                              and (engine == "edmd" or int(r["dt_factor"]) == 1)),
                             key=lambda r: r["timescale"])
                if not sel:
                    continue
                x = [r["timescale"] for r in sel]
                y = [r[key] for r in sel]
                err = [_err(r, key) for r in sel] if key + "_sem" in sel[0] else [0.0] * len(sel)
                plotstyle.errorbar(ax, x, y, err, fmt=style, color=colours[f], ms=4,
                                   mfc="white" if engine == "dem" else colours[f])
        ax.set_xscale("log")
        ax.set_xlabel(TIMESCALE_LABEL)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
    by_f = [Line2D([], [], color=colours[f], marker="o", ls="-", label=f"$F = {f:g}$")
            for f in freqs]
    by_engine = [Line2D([], [], color="0.3", marker="o", ls="-",
                        label="EDMD against its $t_c$ (filled, solid)"),
                 Line2D([], [], color="0.3", marker="s", mfc="white", ls="--",
                        label="DEM against its preset's contact time (open, dashed)")]
    fig.suptitle("Rung 5, the swimmer: both engines against their time scale "
                 "($t_c \\to 0$ and $k_n \\to \\infty$, the hard-disk limit, are both to the left)")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.legend(handles=by_f + by_engine, loc="upper center", bbox_to_anchor=(0.5, 0.0),
               ncol=len(by_f) + 2, frameon=False)
    return plotstyle.save(fig, path, formats)[0]


def plot_all(out, folder="docs"):
    """Write cost_map.csv and the two figures into ``folder``; returns their paths."""
    folder = pathlib.Path(folder)
    table, best, info = write_table(out)
    a = plot_map(out, folder / "accuracy_cost_map.png")
    b = plot_timescale(out, folder / "accuracy_cost_timescale.png")
    return f"{markdown(out)}\n{table}\n{a}\n{b}\nrecommendation: {best} {info}"


# ---------------------------------------------------------------------------
# the doc's tables (printed by the costmap command; docs/accuracy_cost.md)
# ---------------------------------------------------------------------------

def _pm(v, s, digits=0):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(s, float) and math.isnan(s):
        return f"{v:.{digits}f}"
    return f"{v:.{digits}f} ± {s:.{digits}f}"


def _label(r):
    if r["engine"] == "edmd":
        tag = f" (= {r['preset']}'s contact time)" if r["preset"] not in ("-", "") else ""
        return f"EDMD t_c = {r['tc']:.3g}{tag}"
    k = int(r["dt_factor"])
    return f"DEM {r['preset']}" + (f", {k} dt" if k != 1 else "")


def markdown(out, reference=None):
    """The rung-5 tables of docs/accuracy_cost.md, as markdown text."""
    out = pathlib.Path(out)
    allrows = read_csv(out / "swimmer.csv")
    text = []
    for lid in ("on", "off"):
        rows = [r for r in allrows if r["lid"] == lid]
        for f in sorted({r["frequency"] for r in rows}):
            sel = [r for r in rows if r["frequency"] == f]
            text += [f"**F = {f:g}{'' if lid == 'on' else ', free surface'}** "
                     "(mean ± error bar, the larger of the SEM over seeds and over strokes; "
                     "strokes used: "
                     f"{'/'.join(sorted({str(int(r['strokes_used'])) for r in sel}))})", "",
                     "| setting | time scale | dx | dy | W | WA_A | WP_C | W, stroke 1 | "
                     + ("lid height | " if lid == "on" else "") +
                     "CPU s / time unit | TC-elastic fraction | events / disk / time unit |",
                     "|---|---|---|---|---|---|---|---|" + ("---|" if lid == "on" else "")
                     + "---|---|---|"]
            for r in sel:
                cells = [_label(r), f"{r['timescale']:.3g}", _pm(r["dx"], _err(r, "dx"), 3),
                         _pm(r["dy"], _err(r, "dy"), 3), _pm(r["W"], _err(r, "W")),
                         _pm(r["WA_A"], _err(r, "WA_A")), _pm(r["WP_C"], _err(r, "WP_C")),
                         f"{r['W_stroke1']:.0f}"]
                if lid == "on":
                    cells.append(f"{r['lid_height']:.3f}")
                cells += [f"{r['cpu_per_time']:.3g}",
                          "–" if math.isnan(r["tc_elastic_fraction"]) else
                          f"{r['tc_elastic_fraction']:.3f}",
                          "–" if math.isnan(r["events_per_disk_time"]) else
                          f"{r['events_per_disk_time']:.0f}"]
                text.append("| " + " | ".join(cells) + " |")
            text.append("")
    # the per-phase works
    rows = [r for r in allrows if r["lid"] == "on"]
    phases = [f"W{d}_{p}" for d in "AP" for p in "ABCD"]
    for f in sorted({r["frequency"] for r in rows}):
        sel = [r for r in rows if r["frequency"] == f]
        text += [f"**Per-phase works, F = {f:g}** (mean ± error bar)", "",
                 "| setting | " + " | ".join(phases) + " |",
                 "|---|" + "---|" * len(phases)]
        for r in sel:
            text.append("| " + " | ".join([_label(r)] + [_pm(r[p], _err(r, p))
                                                        for p in phases]) + " |")
        text.append("")
    # errors and cost
    errs = errors(out, reference)
    paper = {(e["setting"], e["frequency"], e["observable"]): e
             for e in errors(out, PAPER_TC)}
    pair = {(e["setting"], e["frequency"], e["observable"]): e for e in errors(out, pairing=True)}
    text += ["**Relative error of the DEM against EDMD**: at the smallest t_c run at that F "
             "(the reference, its t_c in the column \"ref\"), at the paper's t_c = 1e-3, and at "
             "t_c = the preset's contact time (the pairing law); ± from the two error bars in "
             "quadrature", "",
             "| DEM setting | F | ref | dx vs ref | W vs ref | dx vs 1e-3 | W vs 1e-3 | "
             "dx, paired | W, paired | CPU s / time unit | cost / ref's |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    by = {}
    for e in errs:
        by.setdefault((e["setting"], e["frequency"]), {})[e["observable"]] = e

    def pct(e):
        return f"{100 * e['rel_err']:+.1f} ± {100 * e['rel_err_sigma']:.1f} %" if e else "–"

    for (s, f), d in sorted(by.items(), key=lambda kv: (kv[0][1], kv[1]["W"]["cpu_per_time"]
                                                         if "W" in kv[1] else 0)):
        if "dx" not in d or "W" not in d:
            continue
        text.append("| " + " | ".join(
            [s, f"{f:g}", f"{setting_info(d['W']['reference'])['tc']:g}", pct(d["dx"]),
             pct(d["W"]), pct(paper.get((s, f, "dx"))),
             pct(paper.get((s, f, "W"))), pct(pair.get((s, f, "dx"))),
             pct(pair.get((s, f, "W"))), f"{d['W']['cpu_per_time']:.3g}",
             f"{d['W']['cpu_per_time'] / d['W']['ref_cpu_per_time']:.3g}"]) + " |")
    from .swimmer import gather_runs, stroke_statistics
    st = stroke_statistics(gather_runs(out))
    text += ["", "stroke statistics: " + "; ".join(
        f"{o}: lag-1 autocorrelation {v['lag1']:+.2f} over {v['runs']} runs (the estimate's "
        f"bias for 5 strokes is about -0.2), median var(seed means)/(within-run var/n) "
        f"{v['variance_ratio']:.2f} over {v['groups']} groups (1 for independent strokes)"
        for o, v in st.items())]
    text += [""] + [recommendation_text(errs, fs, label) for fs, label in (
        (FREQUENCIES, "every F"), (FAST_FREQUENCIES, "the fast strokes only"))]
    return "\n".join(text) + "\n"
