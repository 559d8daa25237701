"""The sweep's figures from its tables (matplotlib, PNG and PDF).

    python3 -m sandswim.sweep figures --profile quick [--out results/sweep/quick] [--to docs/figures]

1. ``velocity``: V against F on log axes, the no-slip line V = 1.25 F
   (``sandswim._model.PAPER["NO_SLIP_VELOCITY_PER_F"]``), one curve per
   engine and D+, error bars (SEM, ``tables/CASE.csv``).
2. ``efficiency``: E = S dx / W against F.
3. ``work``: W/S against F (left), and in four panels beside it the
   posterior disk's per-phase works / S: anchoring (A), deflating (B),
   dragged (C), inflating (D), as in the paper's Fig. 5.
7. ``void``: V, the void area around the swimmer (``sandswim.packing``,
   the stroke's mean) and the bed's top (the lid's height: the bed's
   dilation) against F, one above the other (issue 12).
6. ``drift``: the swimmer's vertical drift per unit time dy/4T against F
   (it is buoyant where the bed is denser than about 0.68).
8. ``field`` (:func:`field`): the packing fraction around the swimmer at a
   slow and a fast stroke, both engines (issue 12).
5. ``snapshot`` (:func:`snapshot`): the free surface over the swimmer at one
   F and the midpoint's trajectory, beside the same with the fast-deflation
   stroke (cases ``free_surface`` and ``free_surface_deflate``).

Each figure is drawn from the gathered table only: no run is repeated.
All are drawn in :mod:`sandswim.plotstyle`'s style: reduced units on the
axes, settings in words, log-axis error bars that never reach zero.
"""

import math
import pathlib

import numpy as np

from .. import _model, plotstyle
from ..crosscheck import read_csv
from . import RunsMissing

NO_SLIP = _model.PAPER["NO_SLIP_VELOCITY_PER_F"]

F_LABEL = plotstyle.F_LABEL
POSTERIOR_PHASES = (("WP_A", "anchoring (A)"), ("WP_B", "deflating (B)"),
                    ("WP_C", "dragged (C)"), ("WP_D", "inflating (D)"))


def _curves(rows):
    """{(engine, dplus): rows sorted by F}, EDMD first (plotstyle.setting_order)."""
    out = {}
    for r in rows:
        out.setdefault((r["engine"], r["dplus"]), []).append(r)
    keys = sorted(out, key=lambda k: (plotstyle.setting_order(k[0]), k[1]))
    return {k: sorted(out[k], key=lambda r: r["F"]) for k in keys}


def _col(rows, key):
    return np.array([r[key] for r in rows], float)


def _area(dplus):
    return math.pi * dplus * dplus / 4.0


def _label(engine, dplus):
    """A curve's legend entry in words: 'EDMD, t_c = 10^-3, D+ = 4'."""
    return f"{plotstyle.setting_label(engine)}, $D^+ = {dplus:g}$"


@plotstyle.styled
def draw(table, to, case, formats=("png", "pdf")):
    """Draw the figures of one case's table (velocity, efficiency, work, drift,
    void); returns the files written."""
    plt = plotstyle.pyplot()
    from . import require_observables
    rows = read_csv(table)
    require_observables(table, rows, "then `gather` make it anew")
    curves = _curves(rows)
    to = pathlib.Path(to)
    written = []
    where = plotstyle.case_label(case)

    def save(fig, name, axes):
        plotstyle.figure_legend(fig, axes, ncol=3 if len(curves) > 4 else 2)
        written.extend(plotstyle.save(fig, to / f"sweep_{case}_{name}", formats))

    def lines(ax, key, scale=lambda dplus, rs: 1.0, marker=None, label=True):
        """One curve per engine setting and D+ of ``key`` / scale with its SEM
        (honest on a log axis: plotstyle.errorbar); each setting's style the
        same in every figure (plotstyle.setting_style), D+ = 6 with diamonds;
        on a log axis the bars that reach zero end at one floor for all."""
        floor = None
        if ax.get_yscale() == "log":
            floor = plotstyle.log_floor(
                [_col(rs, key) / scale(d, rs) for (_, d), rs in curves.items()],
                [_col(rs, f"{key}_sem") / scale(d, rs) for (_, d), rs in curves.items()])
        for i, ((engine, dplus), rs) in enumerate(curves.items()):
            sc = scale(dplus, rs)
            st = plotstyle.setting_style(engine, i)
            if dplus != min(d for _, d in curves):
                st.update(color="tab:orange", mfc="tab:orange", marker="D")
            plotstyle.errorbar(ax, _col(rs, "F"), _col(rs, key) / sc,
                               _col(rs, f"{key}_sem") / sc, floor, color=st["color"],
                               ls=st["ls"],
                               marker=marker or st["marker"], mfc=st["mfc"], ms=4.5,
                               label=_label(engine, dplus) if label else None)

    def finish(ax, ylabel, title=None, logy=False, zero=False):
        ax.set_xscale("log")
        if zero:
            ax.axhline(0.0, color="0.6", lw=0.6, zorder=0)
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(f"{title} ({where})")

    def velocity_axis(ax):
        ax.set_yscale("log")
        fs = _col(rows, "F")
        grid = np.geomspace(fs.min(), fs.max(), 50)
        ax.plot(grid, NO_SLIP * grid, "k:", lw=1, label=f"no slip, $V = {NO_SLIP:g}\\,F$")
        lines(ax, "V")

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    velocity_axis(ax)
    finish(ax, plotstyle.axis_label(r"swimming velocity $V = \Delta x/4T$", "velocity"),
           "swimming velocity")
    ax.set_xlabel(F_LABEL)
    save(fig, "velocity", [ax])

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    lines(ax, "E")
    finish(ax, plotstyle.axis_label(r"efficiency $E = S\,\Delta x / W$", "efficiency"),
           "efficiency")
    ax.set_xlabel(F_LABEL)
    save(fig, "efficiency", [ax])

    # the work: W/S large on the left, the posterior disk's four phases beside
    fig = plt.figure(figsize=(9.0, 4.8))
    grid = fig.add_gridspec(2, 3, width_ratios=(1.5, 1, 1), wspace=0.38, hspace=0.32)
    ax = fig.add_subplot(grid[:, 0])
    lines(ax, "W", scale=lambda dplus, rs: _area(dplus))
    finish(ax, plotstyle.axis_label("net work per stroke $W/S$", "energy_per_area"), zero=True)
    ax.set_title("both disks, the whole stroke")
    ax.set_xlabel(F_LABEL)
    phase_axes = []
    for k, (key, name) in enumerate(POSTERIOR_PHASES):
        bx = fig.add_subplot(grid[k // 2, 1 + k % 2], sharex=ax)
        lines(bx, key, scale=lambda dplus, rs: _area(dplus), label=False)
        finish(bx, plotstyle.axis_label(f"$W_{{P,{key[-1]}}}/S$", "energy_per_area")
               if k % 2 == 0 else "", zero=True)
        bx.set_title(f"posterior disk, {name}", fontsize=9)
        if k >= 2:
            bx.set_xlabel(r"$F$ [$\sqrt{g d}$]")
        phase_axes.append(bx)
    fig.suptitle(f"Work per stroke and the posterior disk's work in each phase ({where}); "
                 "S = π(D⁺)²/4", y=0.99)
    save(fig, "work", [ax])

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    lines(ax, "dy", scale=lambda dplus, rs: 4.0 * _col(rs, "period"))
    finish(ax, plotstyle.axis_label(r"vertical drift $\Delta y/4T$ (up > 0)", "velocity"),
           "the swimmer's vertical drift", zero=True)
    ax.set_xlabel(F_LABEL)
    save(fig, "drift", [ax])

    fig, (ax_v, ax_void, ax_top) = plt.subplots(3, 1, figsize=(6.0, 8.0), sharex=True)
    velocity_axis(ax_v)
    lines(ax_void, "void", scale=lambda dplus, rs: _area(dplus), label=False)
    lines(ax_top, "top", scale=lambda dplus, rs: dplus, label=False)
    finish(ax_v, plotstyle.axis_label(r"$V = \Delta x/4T$", "velocity"),
           "velocity, void and the bed's top")
    finish(ax_void, r"void around the swimmer / $S$")
    finish(ax_top, r"bed's top (lid height) / $D^+$")
    ax_top.set_xlabel(F_LABEL)
    save(fig, "void", [ax_v, ax_void, ax_top])
    return written


@plotstyle.styled
def snapshot(profile, out, to, frequency=None, seed=None, engine=None, formats=("png", "pdf"),
             name="sweep_free_surface_snapshot"):
    """Figure 5: the last frame and the trajectory of the swimmer, normal and fast deflation.

    ``frequency``: default the case's F closest to the paper's 0.125 (on a log
    scale); ``seed``: default the case's first.  A missing run is an error.
    Beds deeper than wide (``deep_surface``) stand side by side, wide ones one
    above the other.  ``name``: the file's name, without its suffix.
    """
    plt = plotstyle.pyplot()
    from matplotlib.collections import EllipseCollection
    from . import Point, _dump_files, parse_setting, run_frames, setting_name, swimmer_track
    out, to = pathlib.Path(out), pathlib.Path(to)
    cases = [c for c in ("free_surface", "free_surface_deflate") if c in profile["cases"]]
    engine = engine or profile.get("engines_default", ["edmd"])[0]
    tall = all(profile["cases"][c]["depth_per_dplus"] > profile["cases"][c]["width_per_dplus"]
               for c in cases)
    if tall:
        fig, axes = plt.subplots(1, len(cases), figsize=(4.0 * len(cases), 7.2), squeeze=False)
        axes = axes.T
    else:
        fig, axes = plt.subplots(len(cases), 1, figsize=(8, 3.2 * len(cases)), squeeze=False)
    for ax, case in zip(axes[:, 0], cases):
        from . import SweepError, grid_values
        dplus = grid_values(profile, case, engine, "dplus")[0]
        fs = grid_values(profile, case, engine, "frequencies")
        f = frequency if frequency is not None else min(fs, key=lambda v: abs(math.log(v / 0.125)))
        s = seed if seed is not None else grid_values(profile, case, engine, "seeds")[0]
        point = Point(case, setting_name(profile, engine), float(dplus), float(f), int(s))
        run_dir = out / point.dir
        files = [g for g in _dump_files(run_dir, parse_setting(point.engine)[0]) if g.exists()]
        meta = read_csv_meta(run_dir / "result.csv")
        if not files or not meta:
            raise RunsMissing(f"figure 5 needs the finished run {run_dir} (its dump and "
                              "result)")
        period = float(meta["period"])
        # the dumps read once: the last frame and the track
        _, ids, by_frame = run_frames(profile, point, run_dir, period)
        frame = by_frame[max(by_frame)]
        d = 2.0 * frame["radius"]
        swim = np.isin(frame["id"], ids)
        colors = np.where(swim, "tab:red", "tan")
        ax.add_collection(EllipseCollection(d, d, np.zeros_like(d), units="xy",
                                            offsets=np.column_stack([frame["x"], frame["y"]]),
                                            transOffset=ax.transData, facecolors=colors,
                                            edgecolors="0.4", linewidths=0.2,
                                            rasterized=True))
        track = swimmer_track(run_dir, parse_setting(point.engine)[0], ids, period,
                              int(profile.get("frames", 1)), by_frame)
        ks = sorted(track)
        xs = np.array([track[k][0] for k in ks])
        ys = np.array([track[k][1] for k in ks])
        width = frame["box"][0][1] - frame["box"][0][0]
        ax.plot(np.mod(xs, width), ys, "k.", ms=3, label="the swimmer's midpoint, every $T$")
        ax.set_xlim(*frame["box"][0])
        ax.set_ylim(0, max(frame["y"] + frame["radius"]) + 1)
        ax.set_aspect("equal")
        deflate = profile["cases"][case].get("set", {}).get("deflate", 1)
        stroke = ("normal stroke" if deflate == 1 else
                  f"fast deflation (deflating in {deflate:g} $T$)")
        ax.set_title(f"{plotstyle.case_label('free_surface')}, {stroke}\n"
                     f"{plotstyle.setting_label(point.engine)}, $F = {f:g}$, "
                     f"$D^+ = {dplus:g}$, seed {s}", fontsize=9)
        ax.set_xlabel(plotstyle.axis_label("$x$", "length"))
        ax.set_ylabel(plotstyle.axis_label("$y$", "length"))
        if tall:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), fontsize=7)
        else:
            ax.legend(loc="lower right")
    fig.suptitle("The last frame (grains tan, the swimmer red) and the swimmer's track")
    fig.tight_layout()
    return plotstyle.save(fig, to / name, formats, dpi=110)


def field(profile, out, to, case="bulk", dplus=None, frequencies=None, seed=None,
          engines=None, formats=("png", "pdf")):
    """Issue 12's picture: the smoothed packing fraction around the swimmer at a
    slow and a fast stroke, in each engine, measured with the sweep's void ruler
    (:func:`sandswim.sweep.measure_void`: its grid, smoothing and threshold).

    The frame is the end of phase B (the anterior disk inflated, the posterior
    deflated) of each run's last stroke.  ``frequencies``: default the case's F
    nearest the paper's 0.125 and its largest; ``dplus``: default the smallest D+
    that every engine ran; ``engines``: default the profile's first setting of
    each engine.  A run that is missing is an error.
    """
    from .. import packing
    from . import (Point, SweepError, _dump_files, engine_kind, grid_values, measure_void,
                   parse_setting, run_frames, setting_name)
    out, to = pathlib.Path(out), pathlib.Path(to)
    if engines is None:
        engines, kinds = [], set()
        for key in profile.get("engines_default") or profile["engines"]:
            if engine_kind(key) not in kinds:
                kinds.add(engine_kind(key))
                engines.append(key)
    if dplus is None:
        dplus = min(set.intersection(*[set(grid_values(profile, case, e, "dplus"))
                                       for e in engines]))
    if frequencies is None:
        fs = sorted(set.intersection(*[set(grid_values(profile, case, e, "frequencies"))
                                       for e in engines]))
        frequencies = [min(fs, key=lambda v: abs(math.log(v / 0.125))), fs[-1]]
    seed = seed if seed is not None else grid_values(profile, case, engines[0], "seeds")[0]
    frames = int(profile.get("frames", 1))
    measured, titles, strokes = [], [], set()
    for e in engines:
        for f in frequencies:
            point = Point(case, setting_name(profile, e), float(dplus), float(f), int(seed))
            run_dir = out / point.dir
            meta = read_csv_meta(run_dir / "result.csv")
            if not meta or not any(g.exists() for g in _dump_files(
                    run_dir, parse_setting(point.engine)[0])):
                raise RunsMissing(f"the field figure needs the finished run {run_dir} (its "
                                  "dump and result)")
            _, ids, by_frame = run_frames(profile, point, run_dir, float(meta["period"]))
            k = (int(meta["strokes"]) - 1) * 4 * frames + 2 * frames
            if k not in by_frame:
                raise SweepError(f"{run_dir}: no dumped frame at the end of phase B of the "
                                 f"last stroke (frame {k})")
            m = measure_void(_centred(by_frame[k], ids), ids, dplus, profile.get("void"))
            measured.append(m)
            strokes.add(meta["strokes"])
            titles.append(f"{plotstyle.setting_label(point.engine)}, $F = {f:g}$: void "
                          f"{m['void_area'] / _area(dplus):.2f} $S$")
    to.mkdir(parents=True, exist_ok=True)
    title = (f"Packing fraction around the swimmer at the end of phase B of stroke "
             f"{'/'.join(sorted(strokes))} ({plotstyle.case_label(case)}, $D^+ = {dplus:g}$, "
             f"seed {seed})")
    path = to / f"sweep_{case}_field.{formats[0]}"
    return packing.plot_frames(measured, path, titles=titles, window=(3.5 * dplus, 4.0 * dplus),
                               dpi=110, ncols=len(frequencies), title=title,
                               formats=formats[1:])


def _centred(frame, ids):
    """The frame shifted along the periodic x so that the swimmer's midpoint (the
    minimum image of its two disks) is at the box's centre; the field is
    translation invariant in x, so the picture shows the swimmer whole."""
    (xlo, xhi), width = frame["box"][0], frame["box"][0][1] - frame["box"][0][0]
    sel = [int(np.flatnonzero(frame["id"] == i)[0]) for i in ids]
    xa, xp = frame["x"][sel]
    d = (xp - xa) - width * round((xp - xa) / width)
    shift = 0.5 * (xlo + xhi) - (xa + 0.5 * d)
    out = dict(frame)
    out["x"] = np.mod(frame["x"] - xlo + shift, width) + xlo
    return out


def read_csv_meta(path):
    """A finished run's result metadata ({} when the run has no result); a result
    that :func:`~sandswim.sweep.results.read_result` refuses is an error."""
    from .results import read_result
    if not pathlib.Path(path).exists():
        return {}
    return read_result(path)[0]
