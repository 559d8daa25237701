"""The paper's scale (issue 22): the swimmer's size from D+ = 4 to the paper's 20.

A profile with ``compare_with`` (``paper_subset``) is measured here instead of
curve by curve: its table holds every size on one bed recipe (EDMD-made
hard-disk beds 8 D+ wide and 4.1 D+ deep), the small swimmers at low F and
D+ = 10 and 20 over the whole frequency grid; the profiles it names (their
results folders beside its own: ``results/sweep/quick``) give the small
swimmers' whole curves.  The rows, each a stated computation with its
error bar, in the order of ``docs/results.md`` ("The paper's scale"):

* the slip at low F, Delta x / Delta L0 against D+ (Delta L0 = L0+ - L0-, the
  no-slip step of ``src/model/stroke.h``), and the exponent of the slip;
* W / S against D+ (does it settle from D+ = 10 to 20), and the exponents of
  Delta x and W over every size at each F that all sizes ran;
* where the maxima and minima of V, W and E sit at each size;
* the t_c bias of W, W(t_c = 3e-5) / W(t_c = 1e-3), at D+ = 10 against D+ = 4;
* the paper's readings of its Fig. 3 (the anchoring disk, the inflating
  disk's power, the work the deflating disk gets back), from the traces and
  the per-phase works;
* the bed recipe: the small swimmers on this profile's beds against the
  quick sweep's own beds at the same F.

A row whose runs have not finished says "not tested" with the runs missing
and their cost by the profile's cost model.
"""

import math
import pathlib

import numpy as np

from .. import _model
from .. import plotstyle as _ps
from ..crosscheck import read_csv
from . import fits as _claims
from .trace import trace_claims
from .profile import point_cost, points

# the paper's t_c and the converged one (docs/accuracy_cost.md, rung 5)
PAPER_TC = "edmd_tc0.001"
CONVERGED_TC = "edmd_tc3e-05"
LOW_F = (0.125, 0.25)       # the low frequencies every size runs (the no-slip range)
TC_F = (0.125, 0.5)         # where the converged t_c runs
# a curve over at least this many F is measured for its maxima and minima
CURVE_POINTS = 5
# "anchored": the large disk moves less than this fraction of Delta L0 during
# its anchoring phase (our reading of the paper's word; the paper gives no
# number: its Fig. 3 shows the large disk's velocity near zero in A and C)
ANCHOR_FRACTION = 0.25


def noslip_step(dplus):
    """Delta L0 = L0+ - L0-: the distance a swimmer that does not slip moves a
    stroke (the paper's proportions, ``StrokeParams::derive``).

    Example (L0- = 2.5 D-, L0+ = 2 L0-, D- = D+/2: Delta L0 = 1.25 D+):
        >>> noslip_step(20.0)
        25.0
    """
    p = _model.StrokeParams.derive(float(dplus), 1.0)
    return p.lplus - p.lminus


def _area(dplus):
    """S, the swimmer's largest area (the model's, ``StrokeParams::max_area``)."""
    return _model.StrokeParams.derive(float(dplus), 1.0).max_area()


def _ratio(a, ae, b, be):
    """a / b and its first-order error."""
    r = a / b
    return r, abs(r) * math.hypot(ae / a if a else 0.0, be / b if b else 0.0)


def _sizes(curves, engine, f):
    """{D+: row} of the table's rows at engine setting and F."""
    return {d: c[f] for (e, d), c in curves.items() if e == engine and f in c}


def _list(values, fmt):
    return ", ".join(f"{fmt(v)} ({d:g})" for d, v in values)


def _src(engine, ds, fs, where="bulk"):
    return (f"{where}, {engine}, D+ = {', '.join(f'{d:g}' for d in ds)}, "
            f"F = {', '.join(f'{f:g}' for f in fs)}")


class Missing:
    """The runs of a profile that have no result yet, and what they cost."""

    def __init__(self, profile, folder):
        folder = pathlib.Path(folder)
        self.points = [p for p in points(profile) if not (folder / p.result).exists()]
        self.profile = profile

    def at(self, engine=None, dplus=None, frequency=None):
        return [p for p in self.points
                if (engine is None or p.engine == engine)
                and (dplus is None or p.dplus == dplus)
                and (frequency is None or p.frequency == frequency)]

    def text(self, pts, lead="not tested"):
        """'not tested: ...' (or ``lead``: ...) for the missing points ``pts``."""
        hours = sum(point_cost(self.profile, p) for p in pts) / 3600.0
        names = ", ".join(sorted({f"D+ = {p.dplus:g}, F = {p.frequency:g}, {p.engine}"
                                  for p in pts}))
        return (f"{lead}: {len(pts)} run(s) not finished ({names}); about "
                f"{hours:.2g} core-hours to finish by the profile's cost model")


def slip_rows(curves, missing, fs=LOW_F, engine=PAPER_TC):
    """Delta x / Delta L0 against D+ at each low F, and the slip's exponent."""
    out = []
    claim = "At low F the swimmer moves its no-slip step ΔL0 a stroke (does the slip close with size?)"
    for f in fs:
        rows = _sizes(curves, engine, f)
        ds = sorted(rows)
        gone = missing.at(engine, frequency=f)
        if len(ds) < 3:
            out.append((claim, f"{len(ds)} size(s) at F = {f:g}",
                        missing.text(gone) if gone else "not tested: fewer than 3 sizes", _src(engine, ds, [f])))
            continue
        r = np.array([rows[d]["dx"] / noslip_step(d) for d in ds])
        re = np.array([rows[d]["dx_sem"] / noslip_step(d) for d in ds])
        slip, slip_e = 1.0 - r, re
        a, ae = _claims.loglog_slope(np.array(ds), slip, slip_e)
        text = (f"Δx/ΔL0 = {_list(zip(ds, zip(r, re)), lambda v: _claims._fmt(*v, digits=2))}; "
                f"the slip 1 - Δx/ΔL0 ~ D+^{_claims._fmt(a, ae, 2)}")
        if slip[-1] <= 2 * slip_e[-1]:
            verdict = f"agrees: closed at D+ = {ds[-1]:g}"
        elif a < -2 * ae:
            verdict = (f"partly: the slip shrinks with size but is {100 * slip[-1]:.0f} ± "
                       f"{100 * slip_e[-1]:.0f} % at D+ = {ds[-1]:g}")
        else:
            verdict = f"differs: the slip does not shrink ({100 * slip[-1]:.0f} % at D+ = {ds[-1]:g})"
        if gone:
            verdict += f" ({missing.text(gone, 'so far')})"
        out.append((claim, text, verdict, _src(engine, ds, [f])))
    return out


def exponent_rows(curves, missing, fs=LOW_F, engine=PAPER_TC):
    """W/S against D+ (does it settle from D+ = 10 to 20) and the exponents of
    dx and W over every size, at each low F (the sizes claims' rule: within 2
    standard errors or 10 % of the paper's estimate)."""
    out = []
    for f in fs:
        rows = _sizes(curves, engine, f)
        ds = sorted(rows)
        gone = missing.at(engine, frequency=f)
        if len(ds) < 3:
            for claim in ("W ∝ S at the paper's scale (W/S settles with size)",
                          "dx ∝ D+ over every size", "W ∝ S over every size"):
                out.append((claim, f"{len(ds)} size(s) at F = {f:g}",
                            missing.text(gone) if gone else "not tested: fewer than 3 sizes",
                            _src(engine, ds, [f])))
            continue
        ws = [(d, (rows[d]["W"] / _area(d), rows[d]["W_sem"] / _area(d))) for d in ds]
        big = [d for d in ds if d >= 10]
        if len(big) >= 2:
            (w1, e1), (w2, e2) = ws[ds.index(big[-2])][1], ws[ds.index(big[-1])][1]
            rel, rel_e = (w2 - w1) / w1, math.hypot(e2, e1 * w2 / w1) / w1
            change = f"; from D+ = {big[-2]:g} to {big[-1]:g}: {100 * rel:+.1f} ± {100 * rel_e:.1f} %"
            verdict = ("agrees: settled" if abs(rel) <= max(2 * rel_e, 0.05) else
                       f"differs: W/S still {'falls' if rel < 0 else 'rises'}")
        else:
            change, verdict = "", missing.text(gone) if gone else "not tested: one size ≥ 10"
        out.append(("W ∝ S at the paper's scale (W/S settles with size)",
                    f"W/S = {_list(ws, lambda v: _claims._fmt(*v))}" + change, verdict,
                    _src(engine, ds, [f])))
        for key, name, want in (("dx", "dx ∝ D+ over every size", 1.0),
                                ("W", "W ∝ S over every size", 2.0)):
            y = np.array([rows[d][key] for d in ds])
            e = np.array([rows[d][key + "_sem"] for d in ds])
            a, ae = _claims.loglog_slope(np.array(ds, float), y, e)
            verdict = "agrees" if abs(a - want) <= max(2 * ae, 0.1 * want) else "differs"
            if gone:
                verdict += f" ({missing.text(gone, 'so far')})"
            out.append((name, f"{key} ~ D+^{_claims._fmt(a, ae)} (the paper's estimate: {want:g})",
                        verdict, _src(engine, ds, [f])))
    return out


def _extremum(c, key, sign=1.0, below=None, upto=None):
    """(F, bootstrap share of that F, at the grid's edge) of a curve's max
    (sign -1: min), over F < ``below`` and F <= ``upto`` where given; None
    when no F is left."""
    fs, y, e = _claims._arrays(c, key)
    keep = np.ones(len(fs), bool)
    if below is not None:
        keep &= fs < below
    if upto is not None:
        keep &= fs <= upto
    fs, y, e = fs[keep], y[keep], e[keep]
    if len(fs) == 0:
        return None
    f, wins = _claims.boot_argmax(fs, y, e, sign=sign)
    k = int(np.argmax(sign * y))
    return f, float(wins[k]), k in (0, len(fs) - 1)


def _past(c, f):
    """The first F of the curve's grid above ``f`` (``f`` at the grid's end)."""
    above = [g for g in sorted(c) if g > f]
    return above[0] if above else f


def extrema_rows(curves_by_source, engine=PAPER_TC):
    """Where the maxima and minima sit at each size with a whole curve, as the
    paper reads them: V's maximum over the whole grid; the work's peak "near
    the point at which the peak of the swimming velocity appears, after which
    the stroke starts slipping", sought up to the first F past V's maximum
    (a W that rises again far past the V collapse is another regime, its own
    row); E's maximum below V's; W's minimum below its peak.  The same grid F
    at every size, or where they move."""
    sized = sorted((d, c, src) for src, curves in curves_by_source
                   for (e, d), c in curves.items() if e == engine and len(c) >= CURVE_POINTS)
    if not sized:
        return []
    source = "; ".join(f"D+ = {d:g}: {src}" for d, _, src in sized)
    found = {}
    for d, c, _ in sized:
        v = _extremum(c, "V")
        w = _extremum(c, "W", upto=_past(c, v[0]))
        found[d] = {"V": v, "W": w, "E": _extremum(c, "E", below=v[0]),
                    "Wmin": _extremum(c, "W", sign=-1.0, below=w[0])}
    out = []
    for claim, key in (("The V maximum sits at the same F at every size", "V"),
                       ("The work's peak sits near the V maximum, at the same F at every size "
                        "(sought up to the first F past V's maximum)", "W"),
                       ("E's maximum sits below the V maximum at every size", "E"),
                       ("W's minimum (below the work's peak) sits at the same F at every size",
                        "Wmin")):
        per = [(d, found[d][key]) for d, _, _ in sized]
        text = "; ".join(f"D+ = {d:g}: " + ("none below the V maximum" if x is None else
                         f"F = {x[0]:g} ({x[1]:.0%})" + (" at the grid's edge" if x[2] else ""))
                         for d, x in per)
        locs = [x for _, x in per if x is not None]
        edge = [d for d, x in per if x is None or x[2]]
        if key == "E":
            verdict = ("agrees" if len(locs) == len(per) else
                       "differs: at some size E peaks at or above the V maximum")
        elif len({x[0] for x in locs}) == 1:
            verdict = "agrees" if not edge else (
                f"partly: at D+ = {', '.join(f'{d:g}' for d in edge)} at the grid's edge")
        else:
            spread = max(x[0] for x in locs) / min(x[0] for x in locs)
            verdict = (f"moves: over a factor {spread:g} in F" +
                       (f" (at the grid's edge at D+ = {', '.join(f'{d:g}' for d in edge)})"
                        if edge else ""))
        out.append((claim, text + " (bootstrap share)", verdict, f"bulk, {engine}; {source}"))
    # past the V collapse: where the grid reaches twice past V's maximum
    for d, c, src in sized:
        fv = found[d]["V"][0]
        far = [f for f in sorted(c) if f > _past(c, fv)]
        if not far:
            continue
        f = far[-1]
        s = _area(d)
        r, rv = c[f], c[_past(c, fv)]
        out.append(("(our finding) Far past the V collapse the work rises again",
                    f"D+ = {d:g}: W/S {_claims._fmt(rv['W'] / s, rv['W_sem'] / s)} at F = "
                    f"{_past(c, fv):g}, {_claims._fmt(r['W'] / s, r['W_sem'] / s)} at F = {f:g}; "
                    f"dx {_claims._fmt(r['dx'], r['dx_sem'])} at F = {f:g}",
                    "a regime the paper does not reach" if r["W"] - rv["W"] > 2 * math.hypot(
                        r["W_sem"], rv["W_sem"]) else "not seen",
                    f"bulk, {engine}, D+ = {d:g}: {src}"))
    return out


def tc_bias_rows(curves, small_curves, missing, fs=TC_F, small=4.0, large=10.0):
    """W(t_c = 3e-5) / W(t_c = 1e-3) at D+ = ``large`` (this profile) against
    D+ = ``small`` (the quick sweep's), at each F both ran."""
    out = []
    claim = f"The t_c bias of W carries from D+ = {small:g} to D+ = {large:g}"
    for f in fs:
        pts = {}
        for d, cs in ((small, small_curves), (large, curves)):
            a = cs.get((CONVERGED_TC, d), {}).get(f)
            b = cs.get((PAPER_TC, d), {}).get(f)
            if a and b:
                pts[d] = _ratio(a["W"], a["W_sem"], b["W"], b["W_sem"])
        gone = missing.at(frequency=f, dplus=large)
        src = f"bulk, {CONVERGED_TC} against {PAPER_TC}, F = {f:g}"
        if len(pts) < 2:
            out.append((claim, "W(3e-5)/W(1e-3): " + (_list(sorted(pts.items()), lambda v: _claims._fmt(*v))
                                                      or "none"),
                        missing.text(gone) if gone else "not tested: a size lacks a t_c", src))
            continue
        (rs, rse), (rl, rle) = pts[small], pts[large]
        diff, diff_e = rl - rs, math.hypot(rle, rse)
        verdict = ("agrees: the same within the error bars" if abs(diff) <= 2 * diff_e else
                   f"differs: the bias is {'smaller' if diff < 0 else 'larger'} at D+ = {large:g}")
        out.append((claim, f"W(3e-5)/W(1e-3) = {_claims._fmt(rs, rse)} at D+ = {small:g}, "
                    f"{_claims._fmt(rl, rle)} at D+ = {large:g}", verdict, src))
    return out


# the anchoring disk of each phase: (phase, the large disk's velocity, the moving disk's)
ANCHORS = ((1, "vP_x", "vA_x", "posterior, A"), (3, "vA_x", "vP_x", "anterior, C"))


def anchor_rows(traces):
    """The large disk is anchored in A and C: its displacement over the phase,
    from the trace's window velocities, as a fraction of Delta L0."""
    out = []
    for label, (dplus, path) in sorted(traces.items()):
        rows = read_csv(path)
        step = noslip_step(dplus)
        parts, ok = [], True
        for phase, anchor, mover, name in ANCHORS:
            sel = [r for r in rows if int(r["phase"]) == phase]
            dt = np.array([r["t1"] - r["t0"] for r in sel])
            moved = float(np.sum(dt * np.array([r[anchor] for r in sel])))
            other = float(np.sum(dt * np.array([r[mover] for r in sel])))
            parts.append(f"{name}: the large disk moves {moved / step:+.2f} ΔL0, the small "
                         f"{other / step:+.2f} ΔL0")
            ok &= abs(moved) < ANCHOR_FRACTION * step
        out.append(("The large disk is anchored in A and C (the paper's Fig. 3)", "; ".join(parts),
                    "agrees" if ok else "differs",
                    f"trace {label} (anchored: under {ANCHOR_FRACTION:g} ΔL0 in the phase)"))
    return out


# the disk that deflates in each phase, and the phase it inflated in before
DEFLATING = (("WP_B", "WP_D", "posterior: deflates in B, inflated in D"),
             ("WA_D", "WA_B", "anterior: deflates in D, inflated in B"))


def work_back_rows(curves, fs=(0.125,), engine=PAPER_TC):
    """The deflating disk does not get its work back: the work it takes back
    from the bed while deflating (minus its phase's work) over the work it
    spent inflating, per size, at the paper's Fig. 3 F."""
    out = []
    for f in fs:
        rows = _sizes(curves, engine, f)
        if not rows:
            continue
        for back, spent, name in DEFLATING:
            vals = [(d, _ratio(-r[back], r[back + "_sem"], r[spent], r[spent + "_sem"]))
                    for d, r in sorted(rows.items())]
            ok = all(v + 2 * e < 1.0 for _, (v, e) in vals)
            out.append(("The deflating disk does not get its work back (the paper's Fig. 3)",
                        f"{name}: work taken back / work spent = "
                        f"{_list(vals, lambda v: _claims._fmt(*v, digits=2))}",
                        "agrees" if ok else "differs", _src(engine, sorted(rows), [f])))
    return out


def recipe_rows(curves, small_curves, fs=LOW_F, engine=PAPER_TC):
    """The bed recipe: this profile's EDMD-made beds (4.1 D+ deep) against the
    quick sweep's DEM-settled beds (4 D+ deep), same swimmer and F: dx and W
    within 2 standard errors, or how far apart."""
    out = []
    for (e, d), c in sorted(curves.items()):
        other = small_curves.get((e, d))
        if e != engine or not other:
            continue
        parts, ok = [], True
        for f in fs:
            if f in c and f in other:
                for key in ("dx", "W"):
                    a, b = c[f][key], other[f][key]
                    err = math.hypot(c[f][key + "_sem"], other[f][key + "_sem"])
                    parts.append(f"{key} at F = {f:g}: {a / b - 1:+.0%} ({(a - b) / err:+.1f} σ)"
                                 if err > 0 else f"{key} at F = {f:g}: {a / b - 1:+.0%}")
                    ok &= abs(a - b) <= 2 * err
        if parts:
            out.append(("(our check) The bed's recipe does not change dx or W",
                        f"EDMD-made against DEM-settled beds: {'; '.join(parts)}",
                        "agrees" if ok else "differs", f"bulk, {engine}, D+ = {d:g}"))
    return out


def cpu_a_run(row):
    """(mean CPU seconds a run, lower bound) of a table row: its cpu_seconds over
    its seeds, a lower bound where a session was killed before it recorded its CPU."""
    return row["cpu_seconds"] / row["seeds"], row.get("cpu_lost_sessions", 0) > 0


def dem_rows(curves, missing, engine="lammps_hard", reference=PAPER_TC):
    """The DEM at the paper's scale: each (D+, F) the DEM ran against EDMD at
    the paper's t_c on the same beds: dx and W (the difference over its
    first-order error) and the CPU of the runs (issue 22, item 4; the small
    scene's numbers are docs/accuracy_cost.md's rung 5)."""
    out = []
    for (e, d), c in sorted(curves.items()):
        if e != engine:
            continue
        ref = curves.get((reference, d), {})
        for f in sorted(c):
            r, q = c[f], ref.get(f)
            src = f"bulk, {engine} against {reference}, D+ = {d:g}, F = {f:g}"
            if q is None:
                out.append(("(our check) The DEM's hard preset at the paper's scale", "no EDMD point",
                            "not tested", src))
                continue
            rels = {key: _ratio(r[key], r[key + "_sem"], q[key], q[key + "_sem"])
                    for key in ("dx", "W")}
            parts = [f"{key} {100 * (v - 1):+.1f} ± {100 * e:.1f} %"
                     for key, (v, e) in rels.items()]
            known = _claims._sem_known([e for _, e in rels.values()])
            ok = all(abs(v - 1) <= 2 * e for v, e in rels.values())
            (cpu_r, low_r), (cpu_q, low_q) = cpu_a_run(r), cpu_a_run(q)
            cost = cpu_r / cpu_q
            ratio = (f"≥ {cost:.0f}x" if low_r and not low_q else
                     f"about {cost:.0f}x (both lower bounds)" if low_r else
                     f"≤ {cost:.0f}x" if low_q else f"{cost:.0f}x")
            lost = (f", a lower bound: {int(r['cpu_lost_sessions'])} session(s) killed before "
                    "they recorded their CPU" if low_r else "")
            out.append(("(our check) The DEM's hard preset at the paper's scale",
                        f"against EDMD at t_c = 1e-3: {'; '.join(parts)}; CPU a run "
                        f"{'≥ ' if low_r else ''}{cpu_r:.0f} s "
                        f"({int(r['seeds'])} seed, {engine}{lost}) against "
                        f"{'≥ ' if low_q else ''}{cpu_q:.0f} s: {ratio}",
                        (_claims.NO_SEM if not known else
                         "agrees within 2 error bars" if ok else "differs"), src))
    for p in missing.at(engine=engine):
        out.append(("(our check) The DEM's hard preset at the paper's scale",
                    f"D+ = {p.dplus:g}, F = {p.frequency:g}", missing.text([p]),
                    f"bulk, {engine}"))
    return out


def compared(profile, folder):
    """[(profile name, {case: table path})] of the profiles ``compare_with``
    names: their results folders beside ``folder``."""
    out = []
    for name in profile.get("compare_with", []):
        tables = pathlib.Path(folder).parent / name / "tables"
        found = {}
        for f in sorted(tables.glob("*.csv")):
            case = f.name.split(".")[0]
            found.setdefault(case, f)
        out.append((name, found))
    return out


def size_traces(profile, folder, traces):
    """The Fig. 3 traces of every size: {label: (D+, path)}, this profile's
    ``traces`` ({setting: path}) and the compared profiles' traces at the
    paper's t_c (their results folders beside ``folder``)."""
    from .trace import trace_point
    out = {}
    for label, path in traces.items():
        out[label] = (trace_point(profile, label).dplus, path)
    for name, _ in compared(profile, folder):
        for f in sorted((pathlib.Path(folder).parent / name / "traces").glob(f"*{PAPER_TC}_*.csv")):
            dplus = float(f.stem.split("_D")[1].split("_")[0])
            out[f"{name}: {f.stem}"] = (dplus, f)
    return out


def scale_claims(profile, folder, tables, traces):
    """Every row of the paper's-scale section, from this profile's tables and
    traces and the tables of the profiles it compares with."""
    curves = _claims.curves(read_csv(tables["bulk"])) if "bulk" in tables else {}
    small = {}
    sources = [(f"{profile['name']} (this profile's beds)", curves)]
    others = compared(profile, folder)
    for name, found in others:
        if "bulk" in found:
            c = _claims.curves(read_csv(found["bulk"]))
            sources.append((f"{name} (its beds)", c))
            for key, v in c.items():
                small.setdefault(key, v)
    missing = Missing(profile, folder)
    out = slip_rows(curves, missing) + exponent_rows(curves, missing)
    out += extrema_rows(sources)
    out += tc_bias_rows(curves, small, missing)
    # the paper's Fig. 3: this profile's trace (D+ = 20) beside the quick sweep's (D+ = 4)
    dtraces = size_traces(profile, folder, traces)
    out += anchor_rows(dtraces)
    out += trace_claims({k: p for k, (_, p) in dtraces.items()})
    if "trace" in profile and not traces:
        tr = profile["trace"]
        gone = missing.at(dplus=tr["dplus"], frequency=tr["frequency"])
        out.append(("The paper's Fig. 3 at its own parameters",
                    f"D+ = {tr['dplus']:g}, F = {tr['frequency']:g}: no trace yet",
                    missing.text(gone) if gone else "not tested: the trace is not written",
                    f"bulk, {PAPER_TC}"))
    out += work_back_rows(curves)
    out += recipe_rows(curves, small)
    out += dem_rows(curves, missing)
    return out


def cpu_table(profile, folder, tables):
    """The CPU each run took (Markdown lines): per setting and D+, by F, the mean
    CPU seconds of a finished run (the table's cpu_seconds over its seeds; "≥"
    where a killed session did not record its CPU), and for a point whose table
    row counts fewer runs than the profile's seeds, how many it counts and, in
    parentheses, the cost model's seconds of a run."""
    rows = read_csv(tables["bulk"]) if "bulk" in tables else []
    done = {(r["engine"], r["dplus"], r["F"]): r for r in rows}
    pts = [p for p in points(profile) if p.case == "bulk"]
    fs = sorted({p.frequency for p in pts})
    lines = ["| setting | D+ | " + " | ".join(f"F = {f:g}" for f in fs) + " |",
             "|---|---|" + "---|" * len(fs)]
    for engine, dplus in sorted({(p.engine, p.dplus) for p in pts},
                                key=lambda k: (k[0], k[1])):
        cells = []
        for f in fs:
            want = [p for p in pts if (p.engine, p.dplus, p.frequency) == (engine, dplus, f)]
            if not want:
                cells.append("")
                continue
            r = done.get((engine, dplus, f))
            text, counted = "", 0
            if r is not None:           # the runs the table counted, not the files now
                counted = int(r["seeds"])
                cpu, low = cpu_a_run(r)
                text = f"{'≥ ' if low else ''}{cpu:,.0f}"
            if counted < len(want):
                model = f"~{point_cost(profile, want[0]):,.0f} a run by the model"
                text += (f" ({counted} of {len(want)} done; {model})" if text
                         else f"not finished ({model})")
            cells.append(text.strip())
        lines.append(f"| {engine} | {dplus:g} | " + " | ".join(cells) + " |")
    return lines


@_ps.styled
def plot(profile, folder, to, formats=_ps.FORMATS):
    """The paper's-scale figure: (a) Delta x / Delta L0 and (b) W/S against D+
    at the low F, (c) V and (d) W/S against F at every size with a whole
    curve.  Filled markers: this profile's beds; open: the compared
    profiles' (the quick sweep's beds).  Returns the files written."""
    plt = _ps.pyplot()
    from .figures import NO_SLIP
    from .tables import case_tables
    tables, partial = case_tables(profile, folder)
    own = _claims.curves(read_csv(tables["bulk"]))
    others = [(n, _claims.curves(read_csv(f["bulk"]))) for n, f in compared(profile, folder)
              if "bulk" in f]
    fig, ((ax_s, ax_w), (ax_v, ax_f)) = plt.subplots(2, 2, figsize=(10, 8))
    colors = {0.125: "tab:blue", 0.25: "tab:orange"}
    for f in LOW_F:
        for curves, fill, name in [(own, True, profile["name"])] + [(c, False, n) for n, c in others]:
            rows = _sizes(curves, PAPER_TC, f)
            ds = np.array(sorted(rows))
            if not len(ds):
                continue
            kw = dict(color=colors[f], marker="o", ls="-" if fill else "none", capsize=3,
                      mfc=colors[f] if fill else "white")
            lab = f"F = {f:g}, {'EDMD-made beds, 4.1 D+ deep' if fill else name + ' sweep: DEM-settled beds, 4 D+ deep'}"
            ax_s.errorbar(ds, [rows[d]["dx"] / noslip_step(d) for d in ds],
                          [rows[d]["dx_sem"] / noslip_step(d) for d in ds], label=lab, **kw)
            ax_w.errorbar(ds, [rows[d]["W"] / _area(d) for d in ds],
                          [rows[d]["W_sem"] / _area(d) for d in ds], label=lab, **kw)
    ax_s.axhline(1.0, color="0.5", ls="--", lw=0.8)
    ax_s.text(4.2, 0.98, "no slip", va="top", color="0.4")
    for ax, ylabel in ((ax_s, _ps.axis_label(r"$\Delta x/\Delta L_0$ (a stroke's displacement "
                                            "/ the no-slip step)")),
                       (ax_w, _ps.axis_label("$W/S$ (work a stroke / largest disk area)",
                                             "energy_per_area"))):
        ax.set_xscale("log")
        ax.set_xticks([4, 6, 8, 10, 20])
        ax.set_xticklabels(["4", "6", "8", "10", "20"])
        ax.minorticks_off()
        ax.set_xlabel(_ps.axis_label("swimmer size $D^+$", "length"))
        ax.set_ylabel(ylabel)
    _ps.legend(ax_s, fontsize=7, loc="lower right")
    cmap = plt.get_cmap("viridis")
    whole = sorted({(d, n) for n, c in [(profile["name"], own)] + others
                    for (e, d), v in c.items() if e == PAPER_TC and len(v) >= CURVE_POINTS})
    for i, (d, n) in enumerate(whole):
        c = (own if n == profile["name"] else dict(others)[n])[(PAPER_TC, d)]
        fs, v, ve = _claims._arrays(c, "V")
        _, w, we = _claims._arrays(c, "W")
        col = cmap(0.9 * i / max(len(whole) - 1, 1))
        neg = [f"{x:g}" for x, y in zip(fs, v) if y <= 0]
        label = f"D+ = {d:g} ({n})" + (f"; V < 0 at F = {', '.join(neg)}" if neg else "")
        _ps.log_errorbar(ax_v, fs, v, ve, color=col, marker="o", ms=4, capsize=2, label=label)
        _ps.log_errorbar(ax_f, fs, w / _area(d), we / _area(d), color=col, marker="o", ms=4,
                         capsize=2, label=f"D+ = {d:g} ({n})")
    fgrid = np.array([0.01, 20.0])
    ax_v.plot(fgrid, NO_SLIP * fgrid, color="0.5", ls="--", lw=0.8,
              label=f"no slip, V = {NO_SLIP:g} F")
    for ax, ylabel in ((ax_v, _ps.axis_label(r"swimming velocity $V = \Delta x/4T$", "velocity")),
                       (ax_f, _ps.axis_label("$W/S$", "energy_per_area"))):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(_ps.F_LABEL)
        ax.set_ylabel(ylabel)
        ax.set_xlim(0.01, 20)
    _ps.legend(ax_v, fontsize=7)
    for ax, letter in zip((ax_s, ax_w, ax_v, ax_f), "abcd"):
        ax.set_title(f"({letter})", loc="left")
    fig.suptitle("The swimmer's size from D+ = 4 to the paper's 20: bulk, under the heavy lid; "
                 "EDMD, $t_c = 10^{-3}$; SEM over 2 seeds"
                 + ("\n(PARTIAL: runs missing)" if partial else ""))
    fig.tight_layout()
    return _ps.save(fig, pathlib.Path(to) / "scale_sizes", formats)


@_ps.styled
def plot_traces(profile, folder, to, traces, formats=_ps.FORMATS):
    """The paper's Fig. 3 at every size: one row per trace of ``size_traces`` (the
    small swimmer's first), the power of both disks over the stroke (left) in
    units of the stroke's mean power W/4T, and their velocity along x (right)
    in units of the no-slip speed Delta L0 / T, so that sizes whose work
    differs 20-fold share the axes.  Returns the files written, or [] when no
    trace exists."""
    # the paper's t_c and the profile's trace F only (the compared profiles' traces of
    # other settings or F are not this figure's)
    f_trace = float(profile.get("trace", {}).get("frequency", 0.125))
    items = sorted(((k, v) for k, v in size_traces(profile, folder, traces).items()
                    if PAPER_TC in str(v[1]) and f"_F{f_trace:g}_" in pathlib.Path(v[1]).name),
                   key=lambda kv: kv[1][0])
    if not items:
        return []
    plt = _ps.pyplot()
    fig, axes = plt.subplots(len(items), 2, figsize=(9.0, 2.2 * len(items) + 1.0), sharex=True,
                             sharey="col", squeeze=False)
    for (label, (dplus, path)), (ax_p, ax_v) in zip(items, axes):
        rows = read_csv(path)
        t0 = rows[0]["t0"]
        period = (rows[-1]["t1"] - t0) / 4.0
        dt = np.array([r["t1"] - r["t0"] for r in rows])
        tm = np.array([0.5 * (r["t0"] + r["t1"]) - t0 for r in rows]) / period
        mean_power = float(np.sum(dt * np.array([r["P_A"] + r["P_P"] for r in rows]))) / (
            4.0 * period)
        speed = noslip_step(dplus) / period
        for ax, keys, unit in ((ax_p, ("P_A", "P_P"), mean_power),
                               (ax_v, ("vA_x", "vP_x"), speed)):
            for key, color, disk in zip(keys, ("tab:red", "tab:orange"),
                                        ("anterior disk", "posterior disk")):
                y = np.array([r[key] for r in rows]) / unit
                ax.plot(tm, y, color=color, lw=1.1, label=disk)
                if f"{key}_sem" in rows[0]:
                    e = np.array([r[f"{key}_sem"] for r in rows]) / abs(unit)
                    ax.fill_between(tm, y - e, y + e, color=color, alpha=0.2, lw=0)
            _ps.phase_marks(ax, letters=ax in axes[0])
            ax.axhline(0.0, color="0.7", lw=0.5, zorder=0)
        strokes = int(rows[0].get("strokes", 1) or 1)
        source = label.split(":")[0] if ":" in label else profile["name"]
        kept = "one stroke" if strokes == 1 else f"mean of {strokes} strokes"
        ax_p.text(0.01, 0.97, f"$D^+ = {dplus:g}$, $T = {period:g}$ ({source} sweep, {kept})",
                  transform=ax_p.transAxes, ha="left", va="top", fontsize=8,
                  bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.8", alpha=0.9))
        ax_p.set_ylabel(r"$P / (W/4T)$")
        ax_v.set_ylabel(r"$v_x / (\Delta L_0/T)$")
    for ax in axes[-1]:
        ax.set_xlabel("time in the stroke / $T$")
    sizes = " and ".join(f"{d:g}" for d in sorted({d for _, (d, _) in items}))
    tr = profile.get("trace", {})
    fig.suptitle(f"The paper's Fig. 3 at D+ = {sizes}: power and velocity of both disks over "
                 f"a stroke\n{_ps.case_label(tr.get('case', 'bulk'))}, "
                 f"F = {float(tr.get('frequency', 0.125)):g}, EDMD $t_c = 10^{{-3}}$; bands: "
                 "SEM over the kept strokes")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _ps.figure_legend(fig, [axes[0][0]], ncol=2)
    return _ps.save(fig, pathlib.Path(to) / "scale_power_profile", formats)
