"""The fits and error bars behind the claims (``claims``, ``scale``): curves
out of a sweep's table, weighted log-log slopes, straight lines, the
bootstrap of an arg max, and a number with its error bar as text.
"""

import math

import numpy as np

RNG_SEED = 12345        # the bootstrap's seed: the page is reproducible
BOOT = 2000


def curves(rows):
    """{(engine, dplus): {F: row}}."""
    out = {}
    for r in rows:
        out.setdefault((r["engine"], float(r["dplus"])), {})[float(r["F"])] = r
    return out


def _arrays(curve, key):
    fs = np.array(sorted(curve))
    return fs, np.array([curve[f][key] for f in fs]), np.array([curve[f][key + "_sem"]
                                                                for f in fs])


def loglog_slope(f, y, e):
    """Weighted least-squares slope of log y against log f, and its standard error.

    Example (an exact power law with 1 % SEMs: no scatter, so the error is the
    SEMs', 0.01 / sqrt(sum (log f - mean)^2) = 0.0102):
        >>> s, err = loglog_slope(np.array([1., 2., 4.]), np.array([3., 6., 12.]),
        ...                       np.array([.03, .06, .12]))
        >>> round(s, 9), round(err, 4)
        (1.0, 0.0102)
    """
    ok = (y > 0) & np.isfinite(e)
    if ok.sum() < 2:
        return math.nan, math.nan       # no line through fewer than two measured points
    x, ly = np.log(f[ok]), np.log(y[ok])
    w = 1.0 / np.maximum((e[ok] / y[ok]) ** 2, 1e-30)
    xm, ym = np.average(x, weights=w), np.average(ly, weights=w)
    sxx = np.sum(w * (x - xm) ** 2)
    slope = np.sum(w * (x - xm) * (ly - ym)) / sxx
    resid = ly - ym - slope * (x - xm)
    dof = max(len(x) - 2, 1)
    # the error from the SEMs, scaled up by the fit's own scatter when it is larger
    chi2 = float(np.sum(w * resid ** 2) / dof)
    return float(slope), float(math.sqrt(max(chi2, 1.0) / sxx))


def boot_argmax(f, y, e, sign=1.0, n=BOOT):
    """The F of the largest (sign=-1: smallest) y, and how often each F wins
    when every point is redrawn within its SEM (a normal bootstrap)."""
    rng = np.random.default_rng(RNG_SEED)
    draws = y[None, :] + rng.standard_normal((n, len(y))) * np.nan_to_num(e)[None, :]
    wins = np.bincount(np.argmax(sign * draws, axis=1), minlength=len(y)) / n
    return float(f[int(np.argmax(sign * y))]), wins


# the verdict of a claim whose error bars are not all known: a point of one seed
# with one kept stroke has no SEM (stats.mean_sem), and a test against 2 SEM, or a
# bootstrap within the SEMs, would then give a verdict from nothing
NO_SEM = "not enough seeds (no error bar)"


def _sem_known(*sems):
    """True when every SEM a claim rests on is a finite number.

    Example:
        >>> _sem_known(np.array([0.1, 0.2]), 0.3), _sem_known(np.array([0.1, np.nan]))
        (True, False)
    """
    return all(bool(np.all(np.isfinite(np.asarray(e, float)))) for e in sems)


def _boot(wins, known):
    """The bootstrap's share in a claim's text, or that it has no error bar to redraw in."""
    return f"bootstrap {wins:.0%}" if known else "no error bar"


def _fmt(x, e=None, digits=3):
    if e is None or not np.isfinite(e):
        return f"{x:.{digits}g}"
    return f"{x:.{digits}g} ± {e:.2g}"


def linear_fit(x, y):
    """Least-squares line y = a + b x: (a, b, the standard error of b).

    Example:
        >>> a, b, e = linear_fit(np.array([0., 1., 2.]), np.array([1., 3., 5.]))
        >>> round(a, 12), round(b, 12), e < 1e-12
        (1.0, 2.0, True)
    """
    xm, ym = np.mean(x), np.mean(y)
    sxx = float(np.sum((x - xm) ** 2))
    b = float(np.sum((x - xm) * (y - ym)) / sxx)
    a = float(ym - b * xm)
    resid = y - a - b * x
    return a, b, float(math.sqrt(np.sum(resid ** 2) / max(len(x) - 2, 1) / sxx))
