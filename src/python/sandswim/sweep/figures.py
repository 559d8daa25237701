"""The sweep's figures from its tables (matplotlib, PNG and PDF).

    python3 -m sandswim.sweep figures --profile quick [--out results/sweep/quick] [--to docs/figures]

1. ``velocity``: V against F on log axes, the no-slip line V = 1.25 F
   (``sandswim._model.PAPER["NO_SLIP_VELOCITY_PER_F"]``), one curve per
   engine and D+, error bars (SEM, ``tables/CASE.csv``).
2. ``efficiency``: E = S dx / W against F.
3. ``work``: W/S against F (bold), with the posterior disk's per-phase
   works / S as thin lines: anchoring (A), deflating (B), dragged (C),
   inflating (D), as in the paper's Fig. 5.

Each figure is drawn from the gathered table only: no run is repeated.
"""

import math
import pathlib

import numpy as np

from .. import _model
from ..crosscheck import read_csv

NO_SLIP = _model.PAPER["NO_SLIP_VELOCITY_PER_F"]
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
    rows = read_csv(table)
    curves = _curves(rows)
    to = pathlib.Path(to)
    to.mkdir(parents=True, exist_ok=True)
    written = []

    def save(fig, name):
        for fmt in formats:
            path = to / f"sweep_{case}_{name}.{fmt}"
            fig.savefig(path, dpi=120, bbox_inches="tight")
            written.append(path)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    fs = _col(rows, "F")
    grid = np.geomspace(fs.min(), fs.max(), 50)
    ax.plot(grid, NO_SLIP * grid, "k--", lw=1, label=f"no slip, V = {NO_SLIP:g} F")
    for (engine, dplus), rs in curves.items():
        ax.errorbar(_col(rs, "F"), _col(rs, "V"), yerr=_col(rs, "V_sem"), marker="o",
                    ms=4, capsize=2, label=_label(engine, dplus))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("scaled frequency F = D+/4T")
    ax.set_ylabel("swimming velocity V = dx/4T")
    ax.set_title(f"{case}: velocity")
    ax.legend(fontsize=8)
    save(fig, "velocity")

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for (engine, dplus), rs in curves.items():
        ax.errorbar(_col(rs, "F"), _col(rs, "E"), yerr=_col(rs, "E_sem"), marker="o", ms=4,
                    capsize=2, label=_label(engine, dplus))
    ax.set_xscale("log")
    ax.set_xlabel("scaled frequency F = D+/4T")
    ax.set_ylabel("efficiency E = S dx / W")
    ax.set_title(f"{case}: efficiency")
    ax.legend(fontsize=8)
    save(fig, "efficiency")

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for i, ((engine, dplus), rs) in enumerate(curves.items()):
        s = _area(dplus)
        color = f"C{i}"
        ax.errorbar(_col(rs, "F"), _col(rs, "W") / s, yerr=_col(rs, "W_sem") / s, color=color,
                    marker="o", ms=4, lw=2.2, capsize=2, label=f"W/S, {_label(engine, dplus)}")
        for k, (key, name) in enumerate(POSTERIOR_PHASES):
            ax.plot(_col(rs, "F"), _col(rs, key) / s, color=color, lw=0.8,
                    ls=("-", "--", ":", "-.")[k], label=f"posterior {name}" if i == 0 else None)
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.set_xscale("log")
    ax.set_xlabel("scaled frequency F = D+/4T")
    ax.set_ylabel("work per stroke / S")
    ax.set_title(f"{case}: work (bold) and the posterior disk's phases (thin)")
    ax.legend(fontsize=7)
    save(fig, "work")
    return written
