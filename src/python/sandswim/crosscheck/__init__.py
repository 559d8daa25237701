"""The DEM/EDMD cross-check ladder (issue 10): rungs 1 to 3 and 5, and the cost map.

Each rung is a sweep of small runs; every run writes one result file, a
sweep skips the runs whose file exists, and a file appears only whole (it is
written to a temporary name and renamed), so a killed sweep leaves no half
result that could be taken for a whole one.  The rung's table is then
gathered from the run files.

* :mod:`sandswim.crosscheck.binary`: rung 1, the DEM restitution of head-on
  binary collisions against e = 0.7 for every preset and five steps, with
  and without a damping calibrated for the step.
* :mod:`sandswim.crosscheck.cooling`: rung 2, homogeneous cooling at
  e = 0.9 without TC, DEM against EDMD against Haff's law.
* :mod:`sandswim.crosscheck.settled`: rung 3, one EDMD-made bed settled under
  the lid, EDMD against every DEM preset: lid height, lid pressure, phi(y).
* :mod:`sandswim.crosscheck.swimmer`: rung 5, the swimmer in a small bulk
  scene from one EDMD-made hard-disk bed per seed, every DEM preset and
  timestep against EDMD at t_c = 1e-5 .. 5e-2: dx, dy, W and the per-phase
  works per stroke, the CPU cost, TC's elastic fraction.  Each run is its own
  process (``swimmer-run``), up to ``--workers`` at once.
* :mod:`sandswim.crosscheck.costmap`: the accuracy-cost map and its figures
  from the gathered tables, and the recommendation.

Regenerate (``docs/accuracy_cost.md``)::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck binary --out results/crosscheck
    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck cooling --out results/crosscheck
    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck settled --out results/crosscheck
    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck swimmer --out results/crosscheck
    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck costmap --out results/crosscheck \
        --figure docs
"""

import contextlib
import csv
import os
import pathlib

__all__ = ["atomic_file", "write_csv", "read_csv", "save_figure"]


@contextlib.contextmanager
def atomic_file(path):
    """Open ``path`` for writing so that it appears only complete.

    The text goes to ``PATH.tmp.PID``; on a clean exit the file is renamed
    to ``path`` (atomic on one file system), on an exception it is removed.
    A process killed outright may leave the ``.tmp.PID`` file, never a
    partial ``path``.

    Example:
        >>> import tempfile
        >>> p = pathlib.Path(tempfile.mkdtemp()) / "x.csv"
        >>> with atomic_file(p) as fh:
        ...     _ = fh.write("a\\n")
        >>> p.read_text()
        'a\\n'
    """
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_csv(path, header, rows, comments=()):
    """Write a CSV table (``# `` comment lines first) atomically."""
    with atomic_file(path) as fh:
        for c in comments:
            fh.write(f"# {c}\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([_text(x) for x in r])


def read_csv(path):
    """A CSV table written by :func:`write_csv`: a list of dicts (numbers as floats)."""
    with open(path, encoding="utf-8") as fh:
        lines = [line for line in fh if not line.startswith("#")]
    out = []
    for row in csv.DictReader(lines):
        out.append({k: _number(v) for k, v in row.items()})
    return out


def save_figure(fig, path, title, axes=()):
    """A rung's figure: each of ``axes`` gets its legend, the figure its title;
    laid out, written to ``path`` (PNG) and beside it as PDF
    (:func:`sandswim.plotstyle.save`), closed.  Returns ``path``."""
    from .. import plotstyle
    for ax in axes:
        plotstyle.legend(ax)
    fig.suptitle(title)
    fig.tight_layout()
    return plotstyle.save(fig, path)[0]


def _text(x):
    if isinstance(x, float):
        return repr(x)
    return str(x)


def _number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v
