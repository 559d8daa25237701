"""The sweep's figures from its tables (matplotlib, PNG and PDF).

    python3 -m sandswim.sweep figures --profile quick [--out results/sweep/quick] [--to docs/figures]

1. ``velocity``: V against F on log axes, the no-slip line V = 1.25 F
   (``sandswim._model.PAPER["NO_SLIP_VELOCITY_PER_F"]``), one curve per
   engine and D+, error bars (SEM, ``tables/CASE.csv``).
2. ``efficiency``: E = S dx / W against F.
3. ``work``: W/S against F (bold), with the posterior disk's per-phase
   works / S as thin lines: anchoring (A), deflating (B), dragged (C),
   inflating (D), as in the paper's Fig. 5.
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
"""

import math
import pathlib

import numpy as np

from .. import _model
from ..crosscheck import read_csv
from . import RunsMissing

NO_SLIP = _model.PAPER["NO_SLIP_VELOCITY_PER_F"]

F_LABEL = "scaled frequency F = D+/4T"
POSTERIOR_PHASES = (("WP_A", "anchoring (A)"), ("WP_B", "deflating (B)"),
                    ("WP_C", "dragged (C)"), ("WP_D", "inflating (D)"))


def _curves(rows):
    """{(engine, dplus): rows sorted by F}."""
    out = {}
    for r in rows:
        out.setdefault((r["engine"], r["dplus"]), []).append(r)
    return {k: sorted(v, key=lambda r: r["F"]) for k, v in sorted(out.items())}


def _col(rows, key):
    return np.array([r[key] for r in rows], float)


def _area(dplus):
    return math.pi * dplus * dplus / 4.0


def _label(engine, dplus):
    return f"{engine.replace('_', ' ')}, D+ = {dplus:g}"


def draw(table, to, case, formats=("png", "pdf")):
    """Draw the three figures of one case's table; returns the files written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from . import require_observables
    rows = read_csv(table)
    require_observables(table, rows, "then `gather` make it anew")
    curves = _curves(rows)
    to = pathlib.Path(to)
    to.mkdir(parents=True, exist_ok=True)
    written = []

    def save(fig, name):
        for fmt in formats:
            path = to / f"sweep_{case}_{name}.{fmt}"
            fig.savefig(path, dpi=100, bbox_inches="tight")
            written.append(path)
        plt.close(fig)

    def lines(ax, key, scale=lambda dplus, rs: 1.0, marker="o"):
        """One curve per engine setting and D+ of ``key`` / scale, with its SEM;
        the DEM's dashed, each curve's colour the same in every figure."""
        for i, ((engine, dplus), rs) in enumerate(curves.items()):
            sc = scale(dplus, rs)
            ax.errorbar(_col(rs, "F"), _col(rs, key) / sc, yerr=_col(rs, f"{key}_sem") / sc,
                        color=f"C{i}", ls="--" if engine.startswith("lammps") else "-",
                        marker=marker, ms=4, capsize=2, label=_label(engine, dplus))

    def finish(ax, ylabel, title=None, logy=False, zero=False, fontsize=8):
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        if zero:
            ax.axhline(0.0, color="0.6", lw=0.5)
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(f"{case}: {title}")
            ax.legend(fontsize=fontsize)

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    fs = _col(rows, "F")
    grid = np.geomspace(fs.min(), fs.max(), 50)
    ax.plot(grid, NO_SLIP * grid, "k:", lw=1, label=f"no slip, V = {NO_SLIP:g} F")
    lines(ax, "V")
    finish(ax, "swimming velocity V = dx/4T", "velocity", logy=True)
    ax.set_xlabel(F_LABEL)
    save(fig, "velocity")

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    lines(ax, "E")
    finish(ax, "efficiency E = S dx / W", "efficiency")
    ax.set_xlabel(F_LABEL)
    save(fig, "efficiency")

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    lines(ax, "W", scale=lambda dplus, rs: _area(dplus))
    for i, ((engine, dplus), rs) in enumerate(curves.items()):
        for k, (key, name) in enumerate(POSTERIOR_PHASES):
            ax.plot(_col(rs, "F"), _col(rs, key) / _area(dplus), color=f"C{i}", lw=0.7,
                    ls=("-", "--", ":", "-.")[k], label=f"posterior {name}" if i == 0 else None)
    finish(ax, "work per stroke / S", "work W/S (markers) and the posterior disk's phases "
           "(thin)", zero=True, fontsize=6)
    ax.set_xlabel(F_LABEL)
    save(fig, "work")

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    lines(ax, "dy", scale=lambda dplus, rs: 4.0 * _col(rs, "period"))
    finish(ax, "vertical drift dy/4T (up > 0)", "the swimmer's vertical drift", zero=True)
    ax.set_xlabel(F_LABEL)
    save(fig, "drift")

    fig, (ax_v, ax_void, ax_top) = plt.subplots(3, 1, figsize=(5.5, 8.0), sharex=True)
    lines(ax_v, "V")
    lines(ax_void, "void", scale=lambda dplus, rs: _area(dplus), marker="s")
    lines(ax_top, "top", scale=lambda dplus, rs: dplus, marker="^")
    finish(ax_v, "V = dx/4T", "velocity, the void around the swimmer, the bed's top",
           logy=True)
    finish(ax_void, "void area / S")
    finish(ax_top, "bed's top (lid) / D+")
    ax_top.set_xlabel(F_LABEL)
    save(fig, "void")
    return written


def snapshot(profile, out, to, frequency=None, seed=None, engine=None, formats=("png", "pdf")):
    """Figure 5: the last frame and the trajectory of the swimmer, normal and fast deflation.

    ``frequency``: default the case's F closest to the paper's 0.125 (on a log
    scale); ``seed``: default the case's first.  A missing run is an error.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    from . import Point, _dump_files, parse_setting, run_frames, setting_name, swimmer_track
    out, to = pathlib.Path(out), pathlib.Path(to)
    cases = [c for c in ("free_surface", "free_surface_deflate") if c in profile["cases"]]
    engine = engine or profile.get("engines_default", ["edmd"])[0]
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
                                            edgecolors="0.4", linewidths=0.2))
        track = swimmer_track(run_dir, parse_setting(point.engine)[0], ids, period,
                              int(profile.get("frames", 1)), by_frame)
        ks = sorted(track)
        xs = np.array([track[k][0] for k in ks])
        ys = np.array([track[k][1] for k in ks])
        width = frame["box"][0][1] - frame["box"][0][0]
        ax.plot(np.mod(xs, width), ys, "k.", ms=2, label="swimmer midpoint, every T")
        ax.set_xlim(*frame["box"][0])
        ax.set_ylim(0, max(frame["y"] + frame["radius"]) + 1)
        ax.set_aspect("equal")
        deflate = profile["cases"][case].get("set", {}).get("deflate", 1)
        ax.set_title(f"{case}: F = {f:g}, D+ = {dplus:g}, deflate {deflate:g} T, "
                     f"{engine}, seed {s}", fontsize=9)
        ax.legend(fontsize=7, loc="lower right")
    written = []
    to.mkdir(parents=True, exist_ok=True)
    for fmt in formats:
        path = to / f"sweep_free_surface_snapshot.{fmt}"
        fig.savefig(path, dpi=90, bbox_inches="tight")
        written.append(path)
    plt.close(fig)
    return written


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
    measured, titles = [], []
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
            titles.append(f"{point.engine}, F = {f:g}, D+ = {dplus:g}, seed {seed}: end of "
                          f"phase B, stroke {meta['strokes']}; void {m['void_area']:.3g} "
                          f"= {m['void_area'] / _area(dplus):.2f} S")
    to.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in formats:
        path = to / f"sweep_{case}_field.{fmt}"
        packing.plot_frames(measured, path, titles=titles, window=(3.5 * dplus, 4.0 * dplus),
                            dpi=80)
        written.append(path)
    return written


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
