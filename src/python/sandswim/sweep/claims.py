"""The paper's claims, each measured on a sweep's table (``docs/results.md``).

    python3 -m sandswim.sweep claims --profile quick [--out results/sweep/quick]

prints a Markdown table: the claim, our number with its error bar, the
verdict, which engine and setting produced it.  Each test is a small,
stated computation on ``tables/CASE.csv`` (mean +- SEM per engine, D+, F);
errors are propagated from the SEMs to first order, or bootstrapped where a
location (an arg max) is asked for.  A claim that the table cannot test
(a grid too coarse, a missing D+) says so instead of a verdict.
"""

import math
import pathlib

import numpy as np

from ..crosscheck import read_csv

# the fits (and the trace's claims) live in their own homes; their names stay here
from .fits import (BOOT, NO_SEM, RNG_SEED, _arrays, _boot, _fmt, _sem_known,  # noqa: F401
                   boot_argmax, curves, linear_fit, loglog_slope)
from .trace import INFLATING, trace_claims  # noqa: F401


def free_surface_claims(tables):
    """The fast-deflation stroke steers the swimmer down: dy(deflate) - dy(normal) per F.

    The paper (its section on the free surface) reports a downward shift of the
    fast-deflating swimmer against the normal stroke, so the test is the
    difference fast minus normal, F by F, against 2 of its standard errors (the
    two cases' SEMs in quadrature; the two cases share each seed's bed, so where
    that makes their dy move together the quadrature overstates the error).  A
    difference within 2 error bars of zero is "not resolved", not "differs",
    and says what downward shift its 2 error bars exclude, and at how many
    seeds a case the largest shift would stand at 2 error bars (each SEM falls
    as 1/sqrt(seeds)): a shift at exactly 2 error bars is resolved about half
    the time, so this is a floor, not a promise."""
    if "free_surface" not in tables or "free_surface_deflate" not in tables:
        return []
    normal = curves(read_csv(tables["free_surface"]))
    fast = curves(read_csv(tables["free_surface_deflate"]))
    out = []
    for key in sorted(set(normal) & set(fast)):
        engine, dplus = key
        fs = sorted(set(normal[key]) & set(fast[key]))
        src = f"free surface, {engine}, D+ = {dplus:g}"
        name = "Fast deflation steers the swimmer downward (free surface)"
        if not fs:
            out.append((name, "the two tables share no F", "not tested", src))
            continue
        pairs = [(normal[key][f], fast[key][f]) for f in fs]
        diffs = [(f, b["dy"] - a["dy"], math.hypot(b["dy_sem"], a["dy_sem"]))
                 for f, (a, b) in zip(fs, pairs)]
        down = [f for f, d, e in diffs if d < -2 * e]
        up = [f for f, d, e in diffs if d > 2 * e]
        text = "; ".join(f"F = {f:g}: {_fmt(d, e)}" for f, d, e in diffs)
        listed = lambda fl: ", ".join(f"{f:g}" for f in fl)     # noqa: E731
        if not _sem_known([e for _, _, e in diffs]):
            verdict = NO_SEM
        elif up:
            verdict = f"differs: steers up at F = {listed(up)}" + (
                f", down at F = {listed(down)}" if down else "")
        elif len(down) == len(diffs):
            verdict = "agrees"
        elif down:
            verdict = f"partly: down at F = {listed(down)}, not resolved at the others"
        else:
            verdict = "not resolved: within 2 error bars of no shift at every F" + \
                _unresolved(diffs, pairs)
        out.append((name, f"dy per stroke, fast minus normal deflation: {text}", verdict, src))
    return out


def _unresolved(diffs, pairs):
    """' (...)' after "not resolved": the downward shift each F's 2 error bars
    exclude (a shift of d - 2e or more, given as its size 2e - d), and the seeds a case at which the largest downward shift would
    stand at 2 error bars, N = 4 (e_n^2 s_n + e_f^2 s_f) / d^2 (SEM e from s
    seeds; left out where a table has no seeds column or one seed)."""
    bound = "; ".join(f"{2 * e - d:.2f} at F = {f:g}" for f, d, e in diffs)
    text = f" (2 error bars exclude a downward shift beyond {bound} a stroke"
    down = [(d, e, a, b) for (_, d, e), (a, b) in zip(diffs, pairs) if d < 0]
    seeds = [x.get("seeds") for pair in pairs for x in pair]
    if down and all(n is not None and n > 1 for n in seeds):
        d, e, a, b = min(down, key=lambda t: t[0] / t[1])       # the largest in error bars
        n = 4 * (a["dy_sem"] ** 2 * a["seeds"] + b["dy_sem"] ** 2 * b["seeds"]) / d ** 2
        ran = sorted({int(x) for x in seeds})
        text += (f"; the largest would stand at 2 error bars with about "
                 f"{math.ceil(round(n, 6))} seeds a case, {'–'.join(map(str, ran))} ran")
    return text + ")"


def claims(tables, low_f=0.1, traces=None):
    """[(claim, our number, verdict, source)] from {case: table path} and
    figure 4's {setting: trace path}.

    The sizes' scaling (dx ~ D+, W ~ S = D+^2) is the paper's estimate, not a
    law: the exponent of D+ (a weighted fit over every size, on the mean over
    the no-slip frequencies that all sizes ran) agrees within 2 standard
    errors or 10 % of the estimate's exponent."""
    out = []
    bulk = curves(read_csv(tables["bulk"])) if "bulk" in tables else {}
    for (engine, dplus), c in sorted(bulk.items()):
        src = f"bulk, {engine}, D+ = {dplus:g}"
        f, v, ve = _arrays(c, "V")
        if len(f) < 3:      # a maximum, a minimum or a slope needs three F at least
            out.append(("V, E and W against F (their maxima, minima and slopes)",
                        f"only {len(f)} F ({', '.join(f'{x:g}' for x in f)})", "not tested",
                        src))
            continue
        _, dx, dxe = _arrays(c, "dx")
        low = f <= low_f
        if low.sum() >= 3:
            s, se = loglog_slope(f[low], v[low], ve[low])
            verdict = ("agrees" if abs(s - 1.0) <= 2 * se else "differs") if _sem_known(
                ve[low]) else NO_SEM
            out.append(("V is linear in F at low F (slope of log V on log F is 1)",
                        f"slope {_fmt(s, se)} for F <= {low_f:g}", verdict, src))
            cv = float(np.std(dx[low], ddof=1) / np.mean(dx[low]))
            out.append(("... with a constant displacement per stroke",
                        f"dx {_fmt(np.mean(dx[low]))} (spread {cv:.0%} over {low.sum()} F)",
                        "agrees" if cv < 0.2 else "differs", src))
        else:
            out.append(("V is linear in F at low F", f"only {low.sum()} F <= {low_f:g}",
                        "not tested", src))
        fmax, wins = boot_argmax(f, v, ve)
        k = int(np.argmax(v))
        interior = 0 < k < len(f) - 1
        drop = (v[k] - v[-1]) / v[k]
        drop_e = math.hypot(ve[k], ve[-1]) / v[k]
        v_known = _sem_known(ve)
        out.append(("V has a maximum, then falls",
                    f"max at F = {fmax:g} ({_boot(wins[k], v_known)}); V falls "
                    f"{_fmt(100 * drop, 100 * drop_e, 2)} % by F = {f[-1]:g}",
                    ("not reached: V still rises at the largest F" if not interior else
                     NO_SEM if not v_known else "agrees" if drop > 2 * drop_e else "differs"),
                    src))
        _, vd, vde = _arrays(c, "void")
        if interior and np.all(np.isfinite(vd)):
            grow = vd[-1] - vd[k]
            grow_e = math.hypot(vde[k], vde[-1])
            out.append(("The void around the swimmer grows as V falls",
                        f"void area / S {_fmt(vd[k] / (math.pi * dplus ** 2 / 4), vde[k] / (math.pi * dplus ** 2 / 4))} "
                        f"at the V maximum (F = {fmax:g}), {_fmt(vd[-1] / (math.pi * dplus ** 2 / 4), vde[-1] / (math.pi * dplus ** 2 / 4))} "
                        f"at F = {f[-1]:g}",
                        ("agrees" if grow > 2 * grow_e else "differs") if _sem_known(
                            grow_e) else NO_SEM, src))
        _, eff, effe = _arrays(c, "E")
        fe, ewins = boot_argmax(f, eff, effe)
        ke = int(np.argmax(eff))
        below = f < fmax
        local = ""
        if fe >= fmax and below.sum() >= 2:
            kl = int(np.argmax(eff[below]))
            local = (f"; below the V maximum E peaks at F = {f[below][kl]:g} "
                     f"({_fmt(eff[below][kl], effe[below][kl])} against {_fmt(eff[ke], effe[ke])})")
        e_known = _sem_known(effe, ve)
        out.append(("E has its maximum at a lower F than V, in the no-slip regime",
                    f"E max at F = {fe:g} ({_boot(ewins[ke], e_known)}), V max at F = {fmax:g}"
                    + local,
                    ("agrees" if fe < fmax else "differs") if e_known else NO_SEM, src))
        _, w, we = _arrays(c, "W")
        s_area = math.pi * dplus * dplus / 4.0
        # the paper's minimum is on the slow side of the work's peak
        below_peak = slice(0, max(int(np.argmax(w)), 1))
        kmin = int(np.argmin(w[below_peak]))
        fmin, mwins = boot_argmax(f[below_peak], w[below_peak], we[below_peak], sign=-1.0)
        # the quasi-static end needs the grid to reach well below the no-slip F
        slow = f[0] <= low_f / 4
        untested = f"not tested: the grid starts at F = {f[0]:g}"
        out.append(("W has a finite quasi-static limit",
                    f"W/S at the lowest F = {f[0]:g}: {_fmt(w[0] / s_area, we[0] / s_area)}",
                    (("agrees" if w[0] > 3 * we[0] else "differs") if _sem_known(we[0]) else
                     NO_SEM) if slow else untested, src))
        w_known = _sem_known(we[below_peak])
        out.append(("W has a minimum at a low, non-zero F (below the work's peak)",
                    f"min W/S {_fmt(w[kmin] / s_area, we[kmin] / s_area)} at F = {fmin:g} "
                    f"({_boot(mwins[kmin], w_known)}); W/S at F = {f[0]:g}: "
                    f"{_fmt(w[0] / s_area)}",
                    (("agrees" if 0 < kmin and w[0] - w[kmin] > 2 * math.hypot(
                        we[0], we[kmin]) else "differs") if w_known else NO_SEM)
                    if slow else untested, src))
        kw = int(np.argmax(w))
        out.append(("W has a peak near the velocity maximum",
                    f"W max at F = {f[kw]:g}, V max at F = {fmax:g}",
                    ("agrees" if abs(math.log(f[kw] / fmax)) <= math.log(2.5) else "differs")
                    if _sem_known(we, ve) else NO_SEM, src))
        # the dragged disk (anterior in A, posterior in C) moves ~ the same distance
        # each stroke in the no-slip regime at a speed ~ F: a drag independent of
        # velocity gives a dragging work independent of F (log-log slope 0)
        _, wd, wde = _arrays(c, "WA_A")
        _, wc, wce = _arrays(c, "WP_C")
        if low.sum() >= 3:
            y, e = wd + wc, np.hypot(wde, wce)
            s, se = loglog_slope(f[low], y[low], e[low])
            out.append(("Drag does not depend on velocity (the dragged disks' work, A and C, "
                        "against F)",
                        f"slope of log W_drag on log F {_fmt(s, se)} for F <= {low_f:g} "
                        f"(W_drag/S {_fmt(y[low][0] / s_area, e[low][0] / s_area)} at F = "
                        f"{f[low][0]:g}, {_fmt(y[low][-1] / s_area, e[low][-1] / s_area)} at "
                        f"F = {f[low][-1]:g})",
                        ("agrees" if abs(s) <= max(2 * se, 0.05) else "differs") if _sem_known(
                            e[low]) else NO_SEM, src))
        for key, name in (("WP_A", "anchoring (posterior, A)"), ("WP_B", "deflating (posterior, B)")):
            _, y, ye = _arrays(c, key)
            near = (f >= 0.5 * low_f) & (f <= 2 * low_f)
            below = f < 0.5 * low_f
            if near.sum() and below.sum():
                a, b = np.mean(y[below]), np.mean(y[near])
                rel = (b - a) / abs(a) if a else float("nan")
                out.append((f"The {name} work approaches a static limit near F = 0.1",
                            f"{name}: {_fmt(a)} for F < {0.5 * low_f:g}, {_fmt(b)} near 0.1 "
                            f"({rel:+.0%})",
                            "agrees" if abs(rel) < 0.15 else "differs", src))
    # sizes: dx ~ D+, W ~ S: the exponent of D+, fitted over every size on the
    # frequencies that all sizes ran in the no-slip range
    by_engine = {}
    for (engine, dplus), c in bulk.items():
        by_engine.setdefault(engine, {})[dplus] = c
    for engine, sizes in sorted(by_engine.items()):
        if len(sizes) < 2:
            continue
        ds = sorted(sizes)
        common = sorted(set.intersection(*[set(sizes[d]) for d in ds]))
        low = [f for f in common if f <= low_f] or common
        src = (f"bulk, {engine}, D+ = {', '.join(f'{d:g}' for d in ds)}, "
               f"F = {', '.join(f'{f:g}' for f in low)}")
        for key, name, want in (("dx", "dx ∝ D+ across sizes", 1.0),
                                ("W", "W ∝ S across sizes", 2.0)):
            m = np.array([np.mean([sizes[d][f][key] for f in low]) for d in ds])
            e = np.array([math.sqrt(sum(sizes[d][f][key + "_sem"] ** 2 for f in low)) / len(low)
                          for d in ds])
            a, ae = loglog_slope(np.array(ds), m, e)
            out.append((name, f"{key} ~ D+^{_fmt(a, ae)} (the paper's estimate: {want:g}; "
                        f"{key} at D+ = {ds[0]:g}: {_fmt(m[0], e[0])}, at {ds[-1]:g}: "
                        f"{_fmt(m[-1], e[-1])})",
                        ("agrees" if abs(a - want) <= max(2 * ae, 0.1 * want) else "differs")
                        if _sem_known(e) else NO_SEM, src))
    out += free_surface_claims(tables)
    out += trace_claims(traces or {})
    return out


def inputs(profile, folder):
    """The tables ({case: path}, a complete table before a partial one) and the
    traces ({setting: path}) of a sweep's results folder."""
    from . import setting_name, trace
    from .tables import case_tables
    folder = pathlib.Path(folder)
    tables, partial = case_tables(profile, folder)
    traces = {}
    if "trace" in profile:
        for key in profile["engines"]:
            f = folder / trace.trace_file(profile, setting_name(profile, key))
            if f.exists():
                traces[setting_name(profile, key)] = f
    return tables, traces, partial


def measure(profile, folder):
    """(rows, partial cases) of the claims on a results folder; a profile's
    ``claims`` list keeps only the claims it was made for (the sizes profile:
    the two size claims); a profile that compares with others
    (``compare_with``: paper_subset) is measured by :mod:`.scale`."""
    return _measured(profile, folder, *inputs(profile, folder))


def _measured(profile, folder, tables, traces, partial):
    """:func:`measure` on the folder's inputs, read once (:func:`inputs`)."""
    if "compare_with" in profile:       # the paper's scale: sizes across profiles
        from .scale import scale_claims
        return scale_claims(profile, folder, tables, traces), partial
    rows = claims(tables, traces=traces)
    if "claims" in profile:
        rows = [r for r in rows if r[0] in profile["claims"]]
    return rows, partial


def markdown(rows, partial, command, cpu=None):
    """The claims block: the rows' table, what is partial, the CPU table
    ``cpu`` (Markdown lines) where given, and the command that regenerates it."""
    lines = ["| claim of the paper | our number | verdict | engine, setting |",
             "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    if partial:
        lines += ["", f"PARTIAL: the tables of {', '.join(partial)} miss runs."]
    if cpu:
        lines += ["", "CPU seconds a run (the engine's, over its ranks):", "", *cpu]
    lines += ["", f"Regenerate: `{command}`"]
    return "\n".join(lines)


def block(profile, folder, command):
    """The page's claims block of a profile's results folder (`sweep claims`):
    the claims, and for the paper's scale (``compare_with``) the CPU each run took."""
    found = inputs(profile, folder)
    rows, partial = _measured(profile, folder, *found)
    cpu = None
    if "compare_with" in profile:
        from .scale import cpu_table
        cpu = cpu_table(profile, folder, found[0])
    return markdown(rows, partial, command, cpu)


def write_page(page, name, text):
    """Put ``text`` between the page's ``<!-- claims: NAME -->`` and ``<!-- /claims -->``."""
    from . import SweepError
    page = pathlib.Path(page)
    src = page.read_text()
    start, end = f"<!-- claims: {name} -->", "<!-- /claims -->"
    i = src.find(start)
    j = src.find(end, i + 1)
    if i < 0 or j < 0:
        raise SweepError(f"--page {page}: no '{start}' ... '{end}' block to fill")
    new = src[:i + len(start)] + "\n" + text + "\n" + src[j:]
    tmp = page.with_name(page.name + ".tmp")
    tmp.write_text(new)
    tmp.replace(page)


def page_block(page, name):
    """The text of a page's claims block (what :func:`write_page` put there)."""
    src = pathlib.Path(page).read_text()
    start = f"<!-- claims: {name} -->"
    i = src.find(start)
    j = src.find("<!-- /claims -->", i + 1)
    return src[i + len(start):j].strip("\n") if i >= 0 and j >= 0 else None
