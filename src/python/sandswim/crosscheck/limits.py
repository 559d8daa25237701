"""Do the two limits meet?  The DEM as kn -> infinity against EDMD as t_c -> 0 (issue 21).

Rung 5's swimmer at one stroke frequency F, every DEM preset at its
``dt_preset`` (soft ... kn1e8) and every EDMD t_c, against each engine's
time scale: the preset's contact time tau (``tc_grain``, the lightest pair)
for the DEM, t_c for EDMD.  Both limits are to the left.

* :func:`collect`: run files of rung 5 (:mod:`sandswim.crosscheck.swimmer`)
  made elsewhere (``swimmer-run --out DIR``) are copied into
  ``OUT/runs/limits/`` when their setting is not in ``OUT/swimmer.csv`` at that
  F, so the committed table can be gathered again from the repository.  Only
  the limits' settings are taken (``dem_PRESET`` at dt_preset, ``edmd_tcX``,
  ``edmd_tau_PRESET``) and only runs of the rung-5 scene (the default profile's
  bed and swimmer).
* :func:`table`: ``OUT/limits_F{F}.csv``, one row per setting: the settings of
  ``OUT/swimmer.csv`` (the committed rung-5 table, not rerun) and those of
  ``OUT/runs/limits/`` (gathered with :func:`swimmer.summarize`, the same
  statistics: strokes 2 to 6, mean over seeds, the error bar the larger of the
  SEMs over seeds and over pooled strokes).  Columns: W, the drag phases' works
  WA_A (the anterior in phase A) and WP_C (the posterior in phase C),
  W_drag = WA_A + WP_C (error bars in quadrature: the two phases' works are
  taken as independent), dx, each with its error bar, and each relative to the
  EDMD reference (the smallest t_c run at F) with its error bar.
* :func:`plot`: W, W_drag and dx against the time scale, both engines on one
  axis, and the DEM's shortfall against the reference.

Regenerate (``docs/accuracy_cost.md``, "Stiffer than hard")::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck limits \\
        --out results/crosscheck --frequency 0.5 --runs /tmp/rung5/runs/swimmer --figure docs

(``--runs``: folders of run files to collect from; the runs themselves are
``swimmer-run`` of the default profile's grid, block 9.)
"""

import math
import pathlib
import shutil

import numpy as np

from . import read_csv, save_figure, write_csv
from . import swimmer

PROFILE = swimmer.PROFILES["default"]
OBSERVABLES = ("W", "W_drag", "WA_A", "WP_C", "dx")
LABELS = {"W": "W per stroke", "W_drag": "W_drag = WA_A + WP_C (the drag phases)",
          "WA_A": "anterior's work in phase A", "WP_C": "posterior's work in phase C",
          "dx": "dx per stroke"}
AXIS = "contact time τ (DEM) or t_c (EDMD)"
COLUMNS = (("setting", "engine", "preset", "kn", "dt", "timescale", "frequency", "seeds",
            "strokes_used", "source")
           + tuple(c for o in OBSERVABLES for c in (o, o + "_err"))
           + ("reference",)
           + tuple(c for o in OBSERVABLES for c in (o + "_rel", o + "_rel_err"))
           + ("W_edmd_at_tau", "W_edmd_at_tau_err", "W_vs_edmd_at_tau",
              "W_vs_edmd_at_tau_err", "lid_height", "cpu_per_time", "tc_elastic_fraction"))


def runs_folder(out):
    return pathlib.Path(out) / "runs" / "limits"


def table_path(out, frequency):
    return pathlib.Path(out) / f"limits_F{frequency:g}.csv"


def is_limit_setting(setting):
    """A point of the two limits: a DEM preset at its dt_preset, or EDMD at some t_c.

    Example:
        >>> is_limit_setting("dem_kn1e8"), is_limit_setting("dem_hard_dt2")
        (True, False)
        >>> is_limit_setting("edmd_tau_hard"), is_limit_setting("edmd_tc1e-05")
        (True, True)
        >>> is_limit_setting("edmd_vc0.01")      # the other cure of collapse (item 3)
        True
    """
    try:
        info = swimmer.setting_info(setting)
    except ValueError:
        return False
    return info["engine"] == "edmd" or info["dt_factor"] == 1


def _of_the_scene(meta, profile=PROFILE):
    """Is a run file's run one of the profile's scene (bed, swimmer, lid)?"""
    return (int(meta["columns"]) == profile.columns and int(meta["layers"]) == profile.layers
            and float(meta["dplus"]) == profile.dplus and meta["lid"] == "on")


def _committed(out, frequency):
    """The rows of OUT/swimmer.csv at F (the lid's scene)."""
    return [r for r in read_csv(pathlib.Path(out) / "swimmer.csv")
            if r["lid"] == "on" and r["frequency"] == frequency]


def copy_runs(sources, dest, frequency, keep):
    """Copy the rung-5 run files at F of ``sources`` (folders) whose run is of the scene
    and whose meta ``keep(meta)`` accepts into ``dest`` (an existing copy is kept), so a
    committed table can be gathered again from the repository.  Returns the paths copied."""
    dest = pathlib.Path(dest)
    copied = []
    for src in sources:
        for path in sorted(pathlib.Path(src).glob(f"*_F{frequency:g}_s*.csv")):
            meta, _ = swimmer.read_run(path)
            if float(meta["frequency"]) != frequency or not _of_the_scene(meta) or not keep(meta):
                continue
            target = dest / path.name
            if not target.exists():
                dest.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, target)
                copied.append(target)
    return copied


def write_rows(path, columns, rows_, comments):
    """A table of dict rows (a missing column NaN) with its comment lines."""
    write_csv(path, columns, [[r.get(c, math.nan) for c in columns] for r in rows_], comments)


def collect(out, sources, frequency):
    """Copy the run files at F of ``sources`` (folders) that are limit settings of the
    rung-5 scene and not in OUT/swimmer.csv into OUT/runs/limits/ (:func:`copy_runs`).
    Returns the paths copied."""
    known = {r["setting"] for r in _committed(out, frequency)}
    return copy_runs(sources, runs_folder(out), frequency,
                     lambda m: m["setting"] not in known and is_limit_setting(m["setting"]))


def _relative(v, sv, w, sw):
    """(v - w)/w and its error bar from the two error bars in quadrature (costmap's rule)."""
    if not w:
        return math.nan, math.nan
    return (v - w) / w, math.hypot(sv / w, v * sw / w ** 2)


def edmd_at(table_rows, timescale, o="W"):
    """EDMD's observable o at t_c = ``timescale``, interpolated linearly in log t_c between
    the two EDMD points around it (the error bar interpolated the same way); NaNs outside
    EDMD's range.  The pairing law's comparison for a DEM preset with no EDMD run at its
    contact time.

    Example:
        >>> pts = [dict(engine="edmd", timescale=1e-4, W=2.0, W_err=0.2),
        ...        dict(engine="edmd", timescale=1e-2, W=1.0, W_err=0.1)]
        >>> edmd_at(pts, 1e-3)
        (1.5, 0.15000000000000002)
    """
    pts = sorted((r["timescale"], r[o], r[o + "_err"]) for r in table_rows
                 if r["engine"] == "edmd" and r["timescale"] > 0)
    for (t0, v0, e0), (t1, v1, e1) in zip(pts, pts[1:]):
        if t0 <= timescale <= t1:
            f = math.log(timescale / t0) / math.log(t1 / t0) if t1 > t0 else 0.0
            return v0 + f * (v1 - v0), e0 + f * (e1 - e0)
    return math.nan, math.nan


def against_reference(table, frequency, observables, suffix, at_ref=(math.nan, math.nan)):
    """Each row's ``reference`` (the rung's EDMD reference at F,
    :func:`sandswim.crosscheck.swimmer.reference_setting`) and, for each observable o,
    o+suffix and o+suffix+"_err": (X - reference)/reference with both error bars in
    quadrature (:func:`_relative`); ``at_ref`` on the reference's own row.  Returns the
    reference row (None if there is none: every relative value NaN)."""
    name = swimmer.reference_setting(table, frequency)
    ref = next((r for r in table if r["setting"] == name), None)
    for r in table:
        r["reference"] = name or "-"
        for o in observables:
            r[o + suffix], r[o + suffix + "_err"] = (
                at_ref if r is ref else (math.nan, math.nan) if ref is None else
                _relative(r[o], r[o + "_err"], ref[o], ref[o + "_err"]))
    return ref


def _with_drag(row):
    row = dict(row, strokes_used=int(row["strokes_used"]))
    row["W_drag"] = row["WA_A"] + row["WP_C"]
    row["W_drag_err"] = math.hypot(row["WA_A_err"], row["WP_C_err"])
    return row


def rows(out, frequency):
    """The table's rows at F: OUT/swimmer.csv's limit settings, then OUT/runs/limits/'s."""
    committed = [dict(r, source="swimmer.csv") for r in _committed(out, frequency)
                 if is_limit_setting(r["setting"])]
    known = {r["setting"] for r in committed}
    new_runs = [swimmer.read_run(p) for p in sorted(runs_folder(out).glob(
        f"*_F{frequency:g}_s*.csv"))]
    new_runs = [(m, c) for m, c in new_runs if m["setting"] not in known and _of_the_scene(m)]
    new = [dict(r, source="runs/limits") for r in swimmer.summarize(new_runs)]
    table = [_with_drag(r) for r in committed + new]
    against_reference(table, frequency, OBSERVABLES, "_rel", at_ref=(0.0, math.nan))
    for r in table:
        w, e = edmd_at(table, r["timescale"]) if r["engine"] == "dem" else (math.nan, math.nan)
        r["W_edmd_at_tau"], r["W_edmd_at_tau_err"] = w, e
        r["W_vs_edmd_at_tau"], r["W_vs_edmd_at_tau_err"] = (
            _relative(r["W"], r["W_err"], w, e) if math.isfinite(w) else (math.nan, math.nan))
    table.sort(key=lambda r: (r["engine"] != "dem", -r["timescale"]))
    return table


def table(out, frequency):
    """Write OUT/limits_F{F}.csv; returns (its path, the rows)."""
    rs = rows(out, frequency)
    path = table_path(out, frequency)
    write_rows(path, COLUMNS, rs, [
        f"issue 21: do the two limits meet?  rung 5's swimmer at F = {frequency:g}, every DEM "
        "preset at dt_preset and every EDMD t_c, against the time scale (timescale: the "
        "preset's contact time tc_grain of the lightest pair for the DEM, t_c for EDMD)",
        "source swimmer.csv: the committed rung-5 table; runs/limits: run files of this "
        "folder gathered the same way (strokes 2-6, mean over seeds; _err the larger of the "
        "SEMs over seeds and over pooled strokes)",
        "W_drag = WA_A + WP_C (anterior in phase A + posterior in phase C), its _err the two "
        "in quadrature; _rel = (X - reference)/reference, reference the smallest EDMD t_c at "
        "this F, _rel_err both error bars in quadrature",
        "W_edmd_at_tau (DEM rows): EDMD's W at t_c = the preset's contact time, interpolated "
        "linearly in log t_c between the EDMD points around it (the pairing law); "
        "W_vs_edmd_at_tau = W/W_edmd_at_tau - 1",
        "cpu_per_time: process CPU s per simulated time unit as each run measured it (the "
        "default sweep's swimmer.csv rows ran stock pair granular; runs since the frictionless "
        "kernel the decks' granular/disk and lean fixes, 3-3.6x cheaper: "
        "cost_granular_disk.csv): compare costs within one source only",
        f"regenerate: python -m sandswim.crosscheck limits --out results/crosscheck "
        f"--frequency {frequency:g}"])
    return path, rs


def plot(rs, path, frequency):
    """W, W_drag, dx and the DEM's shortfall against the time scale; returns ``path``
    (PNG, and its PDF beside it: :mod:`sandswim.plotstyle`)."""
    from .. import plotstyle
    with plotstyle.style():
        return _plot(rs, path, frequency, plotstyle)


UNITS = {"W": "energy", "W_drag": "energy", "dx": "length"}
CURE_STYLES = ("-.", ":", (0, (5, 2, 1, 2)))


def cure_rows(rs):
    """The rows of EDMD with the slow-impact cure (``edmd_vcX``: TC off, impacts slower
    than X elastic), by rising X."""
    return sorted((r for r in rs if swimmer.setting_info(r["setting"]).get("elastic_below")),
                  key=lambda r: swimmer.setting_info(r["setting"])["elastic_below"])


def tc_rows(rs):
    """The rows of EDMD with the TC model (the t_c -> 0 series)."""
    return [r for r in rs if r["engine"] == "edmd" and r["timescale"] > 0]


def draw_cures(ax, rs, o):
    """Each slow-impact cure's value of o as a horizontal line with its error band: it
    has no t_c (TC off), so it is drawn across the time-scale axis."""
    for r, ls in zip(cure_rows(rs), CURE_STYLES * 3):
        vc = swimmer.setting_info(r["setting"])["elastic_below"]
        ax.axhline(r[o], color="tab:green", ls=ls, lw=1.2,
                   label=f"EDMD, TC off, impacts < {vc:g} elastic")
        ax.axhspan(r[o] - r[o + "_err"], r[o] + r[o + "_err"], color="tab:green", alpha=0.08)


def _plot(rs, path, frequency, plotstyle):
    plt = plotstyle.pyplot()
    ref = next(r for r in rs if r["setting"] == rs[0]["reference"])
    edmd = sorted(tc_rows(rs), key=lambda r: r["timescale"])
    dem = sorted((r for r in rs if r["engine"] == "dem"), key=lambda r: r["timescale"])
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for ax, o in zip(axes.flat, ("W", "W_drag", "dx")):
        draw_cures(ax, rs, o)
        for sel, style, colour, label in ((edmd, "-o", "tab:blue", "EDMD, t_c"),
                                          (dem, "--s", "tab:red", "DEM, contact time τ")):
            ax.errorbar([r["timescale"] for r in sel], [r[o] for r in sel],
                        yerr=[r[o + "_err"] for r in sel], fmt=style, color=colour, ms=5,
                        capsize=2, mfc=colour if sel is edmd else "none", label=label)
        ax.axhspan(ref[o] - ref[o + "_err"], ref[o] + ref[o + "_err"], color="tab:blue",
                   alpha=0.12, label=f"EDMD reference (t_c = {ref['timescale']:g})")
        for r in dem:
            ax.annotate(r["preset"], (r["timescale"], r[o]), textcoords="offset points",
                        xytext=(4, -12), fontsize=7, color="tab:red")
        ax.set_xscale("log")
        ax.set_xlabel(plotstyle.axis_label(AXIS, "time"))
        ax.set_ylabel(plotstyle.axis_label(o.replace("_", " "), UNITS[o]))
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_title(LABELS[o], fontsize=9)
    ax = axes[1][1]
    for o, colour in (("W", "tab:red"), ("W_drag", "tab:orange"), ("dx", "0.5")):
        ax.errorbar([r["timescale"] for r in dem], [100.0 * r[o + "_rel"] for r in dem],
                    yerr=[100.0 * r[o + "_rel_err"] for r in dem], fmt="--s", color=colour,
                    mfc="none", ms=5, capsize=2, label=o)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.axhspan(-5.0, 5.0, color="0.9", zorder=0)
    ax.set_xscale("log")
    ax.set_xlabel(plotstyle.axis_label(AXIS, "time"))
    ax.set_ylabel("(DEM − EDMD)/EDMD [%]")
    ax.set_title(f"DEM against EDMD at t_c = {ref['timescale']:g}: (DEM - EDMD)/EDMD",
                 fontsize=9)
    return save_figure(fig, path, f"Do the two limits meet? Rung 5's swimmer at F = "
                       f"{frequency:g}: DEM kn -> infinity and EDMD t_c -> 0 are both to the "
                       "left", list(axes.flat))


def plot_frequencies(tables, path):
    """The two limits at every F on one figure: a row per F ({F: rows of
    :func:`rows`}), columns W, W_drag and dx against the time scale (both
    engines, error bars) and the DEM's difference from the EDMD reference in
    per cent; returns ``path`` (PNG, and its PDF beside it)."""
    from .. import plotstyle
    with plotstyle.style():
        plt = plotstyle.pyplot()
        fs = sorted(tables)
        fig, axes = plt.subplots(len(fs), 4, figsize=(15, 3.3 * len(fs) + 0.8), sharex=True,
                                 squeeze=False)
        for f, row in zip(fs, axes):
            rs = tables[f]
            ref = next(r for r in rs if r["setting"] == rs[0]["reference"])
            edmd = sorted(tc_rows(rs), key=lambda r: r["timescale"])
            dem = sorted((r for r in rs if r["engine"] == "dem"), key=lambda r: r["timescale"])
            for ax, o in zip(row, ("W", "W_drag", "dx")):
                draw_cures(ax, rs, o)
                for sel, style, colour, label in ((edmd, "-o", "tab:blue", "EDMD, t_c"),
                                                  (dem, "--s", "tab:red", "DEM, contact time τ")):
                    ax.errorbar([r["timescale"] for r in sel], [r[o] for r in sel],
                                yerr=[r[o + "_err"] for r in sel], fmt=style, color=colour,
                                ms=4, capsize=2, mfc=colour if sel is edmd else "none",
                                label=label)
                ax.axhspan(ref[o] - ref[o + "_err"], ref[o] + ref[o + "_err"],
                           color="tab:blue", alpha=0.12,
                           label=f"EDMD reference (t_c = {ref['timescale']:g})")
                ax.set_xscale("log")
                ax.set_ylabel(plotstyle.axis_label(o.replace("_", " "), UNITS[o]))
                ax.set_title(f"F = {f:g}: {LABELS[o]}", fontsize=9)
            ax = row[3]
            for o, colour in (("W", "tab:red"), ("W_drag", "tab:orange"), ("dx", "0.5")):
                ax.errorbar([r["timescale"] for r in dem], [100.0 * r[o + "_rel"] for r in dem],
                            yerr=[100.0 * r[o + "_rel_err"] for r in dem], fmt="--s",
                            color=colour, mfc="none", ms=4, capsize=2, label=o)
            ax.axhline(0.0, color="k", lw=0.8)
            ax.axhspan(-5.0, 5.0, color="0.9", zorder=0)
            ax.set_xscale("log")
            ax.set_ylabel("(DEM − EDMD)/EDMD [%]")
            ax.set_title(f"F = {f:g}: DEM against EDMD at t_c = {ref['timescale']:g}",
                         fontsize=9)
        for ax in axes[-1]:
            ax.set_xlabel(plotstyle.axis_label(AXIS, "time"))
        return save_figure(fig, path, "Do the two limits meet? Rung 5's swimmer: DEM kn -> "
                           "infinity and EDMD t_c -> 0 (both to the left), at each stroke "
                           "frequency", [axes[0][0], axes[0][3]])


def markdown(rs):
    """The doc's table of W, W_drag and dx against the time scale."""
    def pm(r, o, digits=0):
        return f"{r[o]:.{digits}f} ± {r[o + '_err']:.{digits}f}"

    def pct(r, o):
        if r["setting"] == r["reference"]:
            return "ref"
        return f"{100 * r[o + '_rel']:+.1f} ± {100 * r[o + '_rel_err']:.1f} %"

    def paired(r):
        if not math.isfinite(r["W_vs_edmd_at_tau"]):
            return "–"
        return (f"{100 * r['W_vs_edmd_at_tau']:+.1f} ± "
                f"{100 * r['W_vs_edmd_at_tau_err']:.1f} %")
    lines = ["| setting | kn | time scale | W | W vs ref | W_drag | W_drag vs ref | WA_A | WP_C "
             "| dx | dx vs ref | W vs EDMD at t_c = τ | CPU s / time unit |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rs:
        vc = swimmer.setting_info(r["setting"]).get("elastic_below")
        name = (f"DEM {r['preset']}" if r["engine"] == "dem" else
                f"EDMD, TC off, impacts < {vc:g} elastic" if vc else
                f"EDMD t_c = {r['timescale']:.3g}")
        kn = f"{r['kn']:.0e}".replace("e+0", "e") if r["engine"] == "dem" else "∞"
        lines.append(f"| {name} | {kn} | {r['timescale']:.3g} | {pm(r, 'W')} | {pct(r, 'W')} "
                     f"| {pm(r, 'W_drag')} | {pct(r, 'W_drag')} | {pm(r, 'WA_A')} "
                     f"| {pm(r, 'WP_C')} | {pm(r, 'dx', 3)} | {pct(r, 'dx')} "
                     f"| {paired(r)} | {r['cpu_per_time']:.3g} |")
    return "\n".join(lines)


def main(out, frequency, sources=(), figure=None):
    """collect, table, figure; returns the text to print.  With ``figure`` a folder,
    also the figure of every F that has a table in OUT (``limits_F*.csv``, the
    others gathered again from their run files): ``accuracy_cost_limits.png``."""
    copied = collect(out, sources, frequency)
    path, rs = table(out, frequency)
    text = [f"copied: {p}" for p in copied] + [markdown(rs), str(path)]
    if figure:
        folder = pathlib.Path(figure)
        target = (folder / f"accuracy_cost_limits_F{frequency:g}.png" if folder.is_dir()
                  else folder)
        text.append(str(plot(rs, target, frequency)))
        if folder.is_dir():
            tables = {frequency: rs}
            for other in sorted(pathlib.Path(out).glob("limits_F*.csv")):
                f = float(other.stem.split("_F")[1])
                if f not in tables:
                    tables[f] = rows(out, f)
            text.append(str(plot_frequencies(tables, folder / "accuracy_cost_limits.png")))
    return "\n".join(text)


def stroke_correlation(out, frequency, a="WA_A", b="WP_C"):
    """Correlation of two per-stroke observables over the used strokes of the run files in
    OUT/runs/limits at F (each run's mean removed): is the quadrature of W_drag's error
    bar fair?"""
    xs, ys = [], []
    for p in sorted(runs_folder(out).glob(f"*_F{frequency:g}_s*.csv")):
        _, c = swimmer.read_run(p)
        x, y = c[a][swimmer.DISCARD:], c[b][swimmer.DISCARD:]
        xs.append(x - x.mean())
        ys.append(y - y.mean())
    if not xs:
        return math.nan
    x, y = np.concatenate(xs), np.concatenate(ys)
    return float(np.sum(x * y) / math.sqrt(np.sum(x * x) * np.sum(y * y)))
