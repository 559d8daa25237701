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
from .swimmer import setting_info

PAPER_TC = "edmd_tc0.001"
TOLERANCE = 0.05
FLOOR = 1e-3                # |relative error| below this is drawn at it (figure 1)
OBSERVABLES = ("dx", "W")


def _err(row, o):
    """The error bar of observable o: the larger of the two SEMs (swimmer.summarize)."""
    e = row.get(o + "_err")
    if isinstance(e, float) and not math.isnan(e):
        return e
    return float(np.nanmax([row[o + "_sem"], row.get(o + "_sem_strokes", math.nan)]))


def _rows(out):
    out = pathlib.Path(out)
    return [r for r in read_csv(out / "swimmer.csv") if r["lid"] == "on"]


def _cost(out):
    return {(r["setting"], r["lid"]): r for r in read_csv(pathlib.Path(out) / "cost.csv")}


def reference_setting(rows, frequency, preferred=None):
    """The EDMD reference at F: ``preferred`` if given and run there, else the smallest
    t_c run at that F (W converges as t_c -> 0 where the sweep went far enough)."""
    edmd = {r["setting"] for r in rows if r["engine"] == "edmd" and r["frequency"] == frequency
            and r["setting"].startswith("edmd_tc")}
    if preferred:
        return preferred if preferred in edmd else None
    return min(edmd, key=lambda s: setting_info(s)["tc"]) if edmd else None


def errors(out, reference=None, pairing=False):
    """Rows (setting, F, observable, value, ref, rel_err, rel_err_sigma, cpu_per_time)."""
    rows = _rows(out)
    by = {(r["setting"], r["frequency"]): r for r in rows}
    cost = _cost(out)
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
                                   "cpu_per_time", math.nan)))
    return result


def recommend(errs, tolerance=TOLERANCE):
    """The cheapest DEM setting within tolerance for dx and W at every F it shares
    with the reference: (setting, cost ratio to the reference) or (None, reason)."""
    by_setting = {}
    for e in errs:
        by_setting.setdefault(e["setting"], []).append(e)
    ok = []
    for s, es in by_setting.items():
        if all(abs(e["rel_err"]) <= tolerance for e in es):
            cpu = np.mean([e["cpu_per_time"] for e in es])
            ref = np.mean([e["ref_cpu_per_time"] for e in es])
            ok.append((cpu, s, cpu / ref, sorted({e["frequency"] for e in es})))
    if not ok:
        worst = {s: max(abs(e["rel_err"]) for e in es) for s, es in by_setting.items()}
        return None, worst
    cpu, s, ratio, freqs = min(ok)
    return s, dict(cpu_per_time=cpu, ratio=ratio, frequencies=freqs)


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
    best, info = recommend(errors(out, reference))
    write_csv(out / "cost_map.csv", COLUMNS, [[e[c] for c in COLUMNS] for e in errs], [
        "the accuracy-cost map: DEM dx and W against EDMD at the smallest t_c run at each F ("
        + ", ".join(f"F {f:g}: {r}" for f, r in refs.items()) + "), against EDMD at the "
        "paper's t_c = 1e-3, and against EDMD at t_c = the preset's contact time "
        "(edmd_tau_PRESET)",
        "rel_err = (DEM - EDMD)/EDMD; rel_err_sigma from the SEMs over seeds in quadrature; "
        "cpu_per_time: CPU s per simulated time unit at this F",
        f"recommendation (|rel_err| <= {TOLERANCE} for dx and W at every F run): "
        + (f"{best}, {info['ratio']:.3g} x the reference's CPU per time unit"
           if best else "none: worst |rel_err| per setting " +
           ", ".join(f"{k} {v:.3g}" for k, v in sorted(info.items()))),
        "regenerate: python -m sandswim.crosscheck costmap --out results/crosscheck"])
    return out / "cost_map.csv", best, info


def _mpl():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


PRESET_COLOURS = {"soft": "tab:green", "medium": "tab:blue", "stiff": "tab:orange",
                  "hard": "tab:red"}
DT_MARKERS = {1: "o", 2: "s", 4: "^"}


NEW_COSTS = "cost_granular_disk.csv"     # the DEM settings re-measured with the decks' kernel


def new_costs(out):
    """{(setting, F): row} of ``OUT/cost_granular_disk.csv`` ({} if absent): the
    rung-5 DEM settings' CPU per time unit with pair granular/disk, fix nve/disk
    and fix wall/disk (the same trajectories, so the same errors)."""
    path = pathlib.Path(out) / NEW_COSTS
    if not path.exists():
        return {}
    return {(r["setting"], r["frequency"]): r for r in read_csv(path)}


def plot_map(out, path, reference=None):
    """Figure 1: |relative error| against CPU per time unit (see the module's text);
    where ``cost_granular_disk.csv`` has a setting's new cost, a star at it and a
    line from the old cost (the same error)."""
    plt = _mpl()
    out = pathlib.Path(out)
    moved = new_costs(out)
    rows = _rows(out)
    errs = errors(out, reference)
    freqs = sorted({e["frequency"] for e in errs})
    refs = {f: reference_setting(rows, f, reference) for f in freqs}
    settled_csv = out / "settled.csv"
    ncol = len(freqs) + (1 if settled_csv.exists() else 0)
    fig, axes = plt.subplots(2, ncol, figsize=(3.6 * ncol, 6.6), squeeze=False)
    refcost = {r["frequency"]: r["cpu_per_time"] for r in rows
               if r["setting"] == refs.get(r["frequency"])}
    edmd_rows = [r for r in rows if r["engine"] == "edmd" and r["setting"].startswith("edmd_tc")]
    for j, f in enumerate(freqs):
        ref = refs[f]
        for i, o in enumerate(OBSERVABLES):
            ax = axes[i][j]
            for e in errs:
                if e["frequency"] != f or e["observable"] != o:
                    continue
                y = max(abs(e["rel_err"]), FLOOR)
                sig = 0.0 if math.isnan(e["rel_err_sigma"]) else e["rel_err_sigma"]
                ax.errorbar(e["cpu_per_time"], y, yerr=[[min(sig, 0.999 * y)], [sig]],
                            fmt=DT_MARKERS.get(int(e["dt_factor"]), "o"),
                            color=PRESET_COLOURS.get(e["preset"], "k"), ms=6, capsize=2,
                            label=f"{e['preset']}" + (f" {int(e['dt_factor'])}dt"
                                                       if int(e["dt_factor"]) != 1 else ""))
                now = moved.get((e["setting"], f))
                if now is not None:
                    colour = PRESET_COLOURS.get(e["preset"], "k")
                    ax.plot([e["cpu_per_time"], now["cpu_per_time"]], [y, y], color=colour,
                            lw=0.8, ls=":")
                    ax.plot(now["cpu_per_time"], y, "*", color=colour, ms=10,
                            label="granular/disk (new cost)")
                    if (f, "ref") not in moved:
                        moved[(f, "ref")] = now["ref_cpu_per_time"]
                        ax.axvline(now["ref_cpu_per_time"], color="k", ls="-.", lw=0.8)
            # EDMD's other t_c against the reference: its own accuracy knob
            for r in edmd_rows:
                if r["frequency"] != f or r["setting"] == ref:
                    continue
                w = next((q for q in rows if q["setting"] == ref and q["frequency"] == f), None)
                if w is None or not w[o]:
                    continue
                ax.plot(r["cpu_per_time"], max(abs((r[o] - w[o]) / w[o]), FLOOR), "kx", ms=7)
                ax.annotate(f"t_c={r['tc']:g}", (r["cpu_per_time"],
                                                 max(abs((r[o] - w[o]) / w[o]), FLOOR)),
                            fontsize=6, xytext=(3, 3), textcoords="offset points")
            if f in refcost:
                ax.axvline(refcost[f], color="k", ls=":", lw=1)
                ax.text(refcost[f], 1.2, f"EDMD t_c={setting_info(ref)['tc']:g} ", fontsize=7,
                        ha="right", va="top")
            ax.axhline(0.05, color="gray", ls="--", lw=0.8)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_ylim(FLOOR * 0.8, 1.5)
            ax.set_xlim(4e-3, 6.0)
            ax.set_title(f"{o}, F = {f:g}", fontsize=9)
            if j == 0:
                ax.set_ylabel(f"|{o}(DEM) / {o}(EDMD) - 1|")
            if i == 1:
                ax.set_xlabel("CPU s per simulated time unit")
    if settled_csv.exists():
        st = read_csv(settled_csv)
        e0 = next(r for r in st if r["engine"] == "edmd")
        for i, (key, label) in enumerate((("lid_height", "lid height"), ("phi_bulk", "phi_bulk"))):
            ax = axes[i][-1]
            for r in st:
                if r["engine"] == "edmd":
                    continue
                ax.plot(r["cpu_per_time"], abs(r[key] / e0[key] - 1), "o",
                        color=PRESET_COLOURS.get(r["preset"], "k"), label=r["preset"])
            ax.axvline(e0["cpu_per_time"], color="k", ls=":", lw=1)
            ax.text(e0["cpu_per_time"], 1.2, "EDMD t_c=1e-3 ", fontsize=7, ha="right",
                    va="top")
            ax.set_ylim(1e-4, 1.5)
            ax.axhline(0.05, color="gray", ls="--", lw=0.8)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_title(f"rung 3: {label} (settled bed)", fontsize=9)
            if i == 1:
                ax.set_xlabel("CPU s per simulated time unit")
    seen = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    order = [f"{p}{d}" for p in ("soft", "medium", "stiff", "hard") for d in ("", " 2dt", " 4dt")]
    order.append("granular/disk (new cost)")
    seen = {k: seen[k] for k in order if k in seen}
    fig.legend(list(seen.values()), list(seen.keys()), loc="lower center", ncol=8, fontsize=8)
    fig.suptitle("accuracy against cost: DEM settings against EDMD at the smallest t_c run "
                 "(dotted: its cost); dashed: 5 %; x: EDMD at other t_c"
                 + ("; stars: the DEM with pair granular/disk (dash-dot: EDMD t_c = 1e-5 "
                    "in the same run)" if moved else ""), fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_timescale(out, path):
    """Figure 2: both engines' answers and costs against their time scale."""
    plt = _mpl()
    rows = _rows(out)
    freqs = sorted({r["frequency"] for r in rows})
    panels = (("W", "W per stroke"), ("dx", "dx per stroke"),
              ("WA_A", "anterior's work in phase A"), ("WP_C", "posterior's work in phase C"),
              ("cpu_per_time", "CPU s per time unit"), ("tc_elastic_fraction",
                                                        "EDMD: fraction of collisions TC made "
                                                        "elastic"))
    fig, axes = plt.subplots(2, 3, figsize=(14, 8))
    colours = dict(zip(freqs, ("tab:purple", "tab:blue", "tab:orange", "tab:red", "k")))
    for ax, (key, label) in zip(axes.flat, panels):
        for f in freqs:
            for engine, style in (("edmd", "-o"), ("dem", "--s")):
                sel = [r for r in rows if r["frequency"] == f and r["engine"] == engine and
                       (engine == "edmd" or int(r["dt_factor"]) == 1)]
                if engine == "edmd" and key != "tc_elastic_fraction":
                    pass
                if engine == "dem" and key == "tc_elastic_fraction":
                    continue
                sel.sort(key=lambda r: r["timescale"])
                if not sel:
                    continue
                x = [r["timescale"] for r in sel]
                y = [r[key] for r in sel]
                err = ([_err(r, key) for r in sel] if key + "_sem" in sel[0] else None)
                err = None if err is None else [0.0 if math.isnan(e) else e for e in err]
                ax.errorbar(x, y, yerr=err, fmt=style, color=colours[f], ms=4, capsize=2,
                            mfc="none" if engine == "dem" else colours[f],
                            label=f"{'EDMD t_c' if engine == 'edmd' else 'DEM contact time'}, "
                            f"F = {f:g}")
        ax.set_xscale("log")
        if key in ("cpu_per_time",):
            ax.set_yscale("log")
        ax.set_xlabel("EDMD t_c (filled) | DEM contact time (open)", fontsize=8)
        ax.set_title(label, fontsize=9)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("rung 5: both engines against their time scale (t_c -> 0 and kn -> infinity "
                 "are both to the left)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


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
    best, info = recommend(errs)
    text += ["", "recommendation: " + (f"{best}, {info['ratio']:.3g} x the reference's CPU "
                                       f"per time unit (F = {info['frequencies']})" if best else
                                       f"none within {TOLERANCE:.0%}: worst |error| " +
                                       ", ".join(f"{k} {v:.3g}" for k, v in sorted(info.items())))]
    return "\n".join(text) + "\n"
