"""The figures' one style: units, setting names, honest log-axis error bars, saving.

Every figure of the package (the sweep's, the cross-check ladder's, the
packing field's) is drawn through this module, so that each reads alone, as
a journal figure does:

* :data:`UNITS` and :func:`axis_label`: axis labels in the paper's reduced
  units (:data:`REDUCED_UNITS`: lengths in grain diameters d, g = 1, time in
  sqrt(d/g), masses in rho d^2 with rho = 1 the grains' area density);
* :func:`setting_label`: an engine setting in words from its folder name
  (``edmd_tc0.001`` -> "EDMD, t_c = 10^-3", ``lammps_hard`` -> "DEM, hard
  preset"), :func:`setting_style` its line, colour and marker, the same in
  every figure;
* :func:`log_errorbar`: error bars on a log axis that never reach zero: a
  bar whose lower end is at or below zero (or below a stated floor) is
  drawn to the floor and ends in a downward caret, "one-sided", with one
  legend entry saying so;
* :func:`styled` (the rc settings of every figure: text sizes that stay
  legible in print) and :func:`save` (PNG for the docs and PDF for print,
  then the figure is closed).

Example:
    >>> setting_label("edmd_tc0.001"), setting_label("lammps_hard")
    ('EDMD, $t_c = 10^{-3}$', 'DEM, hard preset')
    >>> setting_label("dem_medium_dt2"), power_of_ten(3e-05)
    ('DEM, medium preset, 2 Δt', '3\\\\times10^{-5}')
    >>> axis_label("swimming velocity $V = \\\\Delta x/4T$", "velocity")
    'swimming velocity $V = \\\\Delta x/4T$ [$\\\\sqrt{g d}$]'
"""

import contextlib
import functools
import math
import pathlib
import re

import numpy as np

REDUCED_UNITS = ("reduced units: lengths in grain diameters d, g = 1, time in √(d/g), "
                 "masses in ρd² (ρ = 1, the grains' area density)")

# unit of each kind of quantity, in the paper's reduced units (mathtext)
UNITS = {
    "length": r"$d$",
    "time": r"$\sqrt{d/g}$",
    "velocity": r"$\sqrt{g d}$",
    "energy": r"$\rho g d^3$",
    "energy_per_area": r"$\rho g d$",
    "power": r"$\rho g^{3/2} d^{5/2}$",
    "force": r"$\rho g d^2$",
    "efficiency": r"$1/(\rho g)$",
    "cpu_per_time": r"CPU s per $\sqrt{d/g}$",
    "cpu_per_length": r"CPU s per $d$",
}

F_LABEL = r"scaled frequency $F = D^+/4T$ [$\sqrt{g d}$]"

CASE_LABELS = {"bulk": "bulk, under the heavy lid", "free_surface": "free surface",
               "free_surface_deflate": "free surface, fast deflation"}

from .presets import ORDER as PRESETS  # noqa: E402  (one home of the presets' names)

# one colour per setting the docs show, the same in every figure; others cycle
_COLOURS = {"edmd_tc0.001": "tab:blue", "edmd_tc3e-05": "tab:green",
            "lammps_medium": "tab:purple", "lammps_hard": "tab:red",
            "dem_soft": "tab:green", "dem_medium": "tab:blue", "dem_stiff": "tab:orange",
            "dem_hard": "tab:red", "dem_kn1e7": "tab:brown", "dem_kn1e8": "tab:pink"}
PRESET_COLOURS = {p: _COLOURS[f"dem_{p}"] for p in PRESETS}

ONE_SIDED = "lower error bar reaches ≤ 0 (one-sided)"

RC = {
    "font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10, "xtick.labelsize": 9,
    "ytick.labelsize": 9, "legend.fontsize": 8.5, "legend.framealpha": 0.9,
    "figure.titlesize": 11, "lines.linewidth": 1.5, "lines.markersize": 5,
    "errorbar.capsize": 2.5, "savefig.bbox": "tight", "savefig.pad_inches": 0.05,
    "pdf.fonttype": 42, "svg.fonttype": "none",
}
MIN_FONT_SIZE = 7.0     # no text of a figure is smaller (tests/python/test_figures.py)


def power_of_ten(x):
    """A number for a label in mathtext: 10^-3, 3 x 10^-5, 1.25 x 10^-2 (three
    digits at most) below 0.1 or from 10^4 up, else plain (0.125, 4, 1000)."""
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    e = math.floor(math.log10(abs(x)) + 1e-9)
    if -1 <= e <= 3:
        return f"{x:g}"
    m = float(f"{x / 10.0 ** e:.3g}")
    return f"10^{{{e}}}" if m == 1 else f"{m:g}\\times10^{{{e}}}"


def setting_label(name):
    """An engine setting in words, from its folder or setting name.

    ``edmd_tcX`` (sweep and rung 5), ``edmd_tau_PRESET`` (rung 5: t_c at the
    preset's contact time), ``lammps_PRESET`` (sweep) and ``dem_PRESET[_dtK]``
    (rungs 4 and 5).  Raises ValueError for a name that is none of them.
    """
    m = re.fullmatch(r"edmd_tc([0-9.eE+-]+)", name)
    if m:
        return f"EDMD, $t_c = {power_of_ten(float(m.group(1)))}$"
    m = re.fullmatch(r"edmd_tau_(\w+)", name)
    if m and m.group(1) in PRESETS:
        return f"EDMD, $t_c$ = the {m.group(1)} preset's contact time"
    m = re.fullmatch(r"(?:lammps|dem)_([a-z0-9]+?)(?:_dt(\d+))?", name)
    if m and m.group(1) in PRESETS:
        k = int(m.group(2) or 1)
        return f"DEM, {m.group(1)} preset" + (f", {k} Δt" if k != 1 else "")
    raise ValueError(f"setting '{name}' is none of edmd_tcX, edmd_tau_PRESET, lammps_PRESET, "
                     "dem_PRESET[_dtK]")


def is_dem(name):
    return name.startswith(("lammps", "dem"))


def setting_order(name):
    """Sort key: EDMD before DEM, EDMD by falling t_c, DEM by rising stiffness."""
    m = re.fullmatch(r"edmd_tc([0-9.eE+-]+)", name)
    if m:
        return (0, -float(m.group(1)), name)
    m = re.fullmatch(r"(?:lammps|dem)_([a-z0-9]+?)(?:_dt\d+)?", name)
    if m and m.group(1) in PRESETS:
        return (1, PRESETS.index(m.group(1)), name)
    return (2, 0, name)


def setting_style(name, index=0):
    """dict(color, ls, marker, mfc) for a setting: EDMD solid with filled markers,
    the DEM dashed with open ones; colours fixed for the settings the docs show."""
    colour = _COLOURS.get(name, f"C{index % 10}")
    dem = is_dem(name)
    return dict(color=colour, ls="--" if dem else "-", marker="s" if dem else "o",
                mfc="white" if dem else colour)


def case_label(case):
    return CASE_LABELS.get(case, case.replace("_", " "))


def axis_label(quantity, unit=None):
    """``quantity [unit]``: ``unit`` a key of :data:`UNITS` (or the unit's text);
    None for a dimensionless quantity."""
    if unit is None:
        return quantity
    return f"{quantity} [{UNITS.get(unit, unit)}]"


def _arrays(*xs):
    return [np.atleast_1d(np.asarray(x, float)) for x in xs]


def log_floor(values, errors, factor=2.0):
    """A floor for :func:`log_errorbar` shared by several curves: the smallest
    positive value or positive lower end (value - error) over them, / ``factor``."""
    v = np.concatenate([np.ravel(np.asarray(x, float)) for x in values])
    e = np.concatenate([np.ravel(np.asarray(x, float)) for x in errors])
    lower = v - np.where(np.isfinite(e), e, 0.0)
    positive = np.concatenate([v[v > 0], lower[lower > 0]])
    return float(positive.min()) / factor if len(positive) else None


def log_errorbar(ax, x, y, err, floor=None, **kw):
    """``ax.errorbar`` on a log y axis, honest where a bar reaches zero.

    ``err``: symmetric (one array) or (lower, upper).  Points whose value is not
    positive cannot be drawn on a log axis and are left out.  A lower end at or
    below zero, or below ``floor``, is drawn to the floor (default: a third of
    the smallest positive value or lower end) and marked with a downward caret
    whose legend entry is :data:`ONE_SIDED`.  Returns (container, floor).
    """
    x, y = _arrays(x, y)
    if isinstance(err, (tuple, list)) and len(err) == 2 and np.ndim(err[0]) > 0:
        lo_err, hi_err = _arrays(*err)
    else:
        lo_err = hi_err = _arrays(err)[0]
    lo_err = np.where(np.isfinite(lo_err), lo_err, 0.0)
    hi_err = np.where(np.isfinite(hi_err), hi_err, 0.0)
    keep = np.isfinite(x) & np.isfinite(y) & (y > 0)
    x, y, lo_err, hi_err = x[keep], y[keep], lo_err[keep], hi_err[keep]
    lower = y - lo_err
    if floor is None:
        floor = log_floor([y], [lo_err], 3.0) or 1e-3
    cut = lower < floor
    lower = np.where(cut, np.minimum(floor, y), lower)
    c = ax.errorbar(x, y, yerr=[y - lower, hi_err], **kw)
    if cut.any():
        colour = kw.get("color", kw.get("c", "k"))
        ax.plot(x[cut], np.minimum(floor, y[cut]), ls="none", marker="v", ms=5, color=colour,
                label=ONE_SIDED)
    return c, floor


def errorbar(ax, x, y, err, floor=None, **kw):
    """:func:`log_errorbar` if ``ax``'s y axis is logarithmic, else ``ax.errorbar``."""
    if ax.get_yscale() == "log":
        return log_errorbar(ax, x, y, err, floor, **kw)[0]
    x, y, err = _arrays(x, y, err)
    return ax.errorbar(x, y, yerr=np.where(np.isfinite(err), err, 0.0), **kw)


def handles(*axes):
    """The legend handles of ``axes``, one per label (first seen), the one-sided
    caret last, drawn black (it stands for every colour)."""
    seen = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab and not lab.startswith("_"):
                seen.setdefault(lab, h)
    if ONE_SIDED in seen:
        from matplotlib.lines import Line2D
        seen.pop(ONE_SIDED)
        seen[ONE_SIDED] = Line2D([], [], ls="none", marker="v", ms=5, color="k")
    return list(seen.values()), list(seen.keys())


def legend(ax, *axes, **kw):
    """A legend on ``ax`` of the handles of ``ax`` and ``axes``, one per label."""
    h, lab = handles(ax, *axes)
    return ax.legend(h, lab, **kw) if h else None


def figure_legend(fig, axes, ncol=3, **kw):
    """One legend for the figure, below its axes (so it never covers data)."""
    h, lab = handles(*axes)
    kw.setdefault("loc", "upper center")
    kw.setdefault("bbox_to_anchor", (0.5, 0.0))
    return fig.legend(h, lab, ncol=min(ncol, max(1, len(h))), frameon=False, **kw)


def phase_marks(ax, period=1.0, letters=True):
    """The four phases A-D of the stroke: grey lines between them, letters above."""
    for k in range(1, 4):
        ax.axvline(k * period, color="0.75", lw=0.6, zorder=0)
    if letters:
        for k, name in enumerate("ABCD"):
            ax.text((k + 0.5) * period, 1.02, name, transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=9)


@contextlib.contextmanager
def style():
    """The figures' rc settings (Agg), for the ``with`` block."""
    import matplotlib
    matplotlib.use("Agg")
    with matplotlib.rc_context(RC):
        yield


def styled(function):
    """Decorator: draw the whole figure function under :func:`style`."""
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with style():
            return function(*args, **kwargs)
    return wrapper


def pyplot():
    """matplotlib.pyplot on the Agg backend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


FORMATS = ("png", "pdf")
_METADATA = {"pdf": {"CreationDate": None}, "svg": {"Date": None}}   # the same file each time
SUFFIXES = tuple(f".{f}" for f in ("png", "pdf", "svg"))


def save(fig, path, formats=FORMATS, dpi=150):
    """Write ``fig`` as ``path`` in each of ``formats`` (PNG for the docs, PDF or
    SVG for print; ``path``'s own suffix, if it is one of them, is replaced),
    close it and return the paths written (the first is the first format's)."""
    path = pathlib.Path(path)
    stem = path.parent / path.stem if path.suffix in SUFFIXES else path
    written = []
    for fmt in formats:
        target = stem.parent / f"{stem.name}.{fmt}"
        target.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(target, dpi=dpi, bbox_inches="tight", pad_inches=0.05,
                    metadata=_METADATA.get(fmt))
        written.append(target)
    pyplot().close(fig)
    return written
