"""Measurements on a run's dumps (either engine): the swimmer's track and vertical
drift, the void around it, frame by frame and stroke by stroke.
"""

import pathlib
import re

import numpy as np

from ..dumps import read_dump, read_dump_complete



def _dump_files(run_dir, engine):
    run_dir = pathlib.Path(run_dir)
    if engine == "edmd":
        return [run_dir / "dump.run.edmd"]
    resumed = sorted(run_dir.glob("dump.run.resumed-*.lammpstrj"),
                     key=lambda f: int(re.search(r"resumed-(\d+)", f.name).group(1)))
    return [run_dir / "dump.run.lammpstrj", *resumed]


def dump_frames(run_dir, engine, phase_time, frames):
    """{frame number: frame} of the run's dumps (:func:`sandswim.dumps.read_dump` frames).

    Frame k is at time k T/frames (the decks and EDMD dump once every
    T/frames; LAMMPS' steps are turned into frame numbers by the frame
    spacing, EDMD's times by T/frames).  A resumed LAMMPS run's dump is a
    file of its own; a frame written twice (the restart step) is one frame.
    """
    out, spacing = {}, None
    for path in _dump_files(run_dir, engine):
        if not path.exists():
            continue
        try:
            dumps = read_dump(path)
        except (ValueError, IndexError):
            dumps = read_dump_complete(path)
        for f in dumps:
            if "id" not in f:
                continue
            if f.get("time") is not None:
                k = round(f["time"] / (phase_time / frames))
            else:
                steps = [g["step"] for g in dumps]
                if spacing is None and len(steps) > 1:
                    spacing = steps[1] - steps[0]
                if not spacing:
                    continue
                k = round(f["step"] / spacing)
            out[k] = f
    return out


def swimmer_track(run_dir, engine, ids, phase_time, frames, by_frame=None):
    """{frame number: (x, y) of the swimmer's midpoint} from the run's dumps
    (:func:`dump_frames`); the midpoint is unwrapped in x by the minimum image
    of the two disks."""
    if by_frame is None:
        by_frame = dump_frames(run_dir, engine, phase_time, frames)
    out = {}
    for k, f in by_frame.items():
        sel = [int(np.flatnonzero(f["id"] == i)[0]) for i in ids]
        (xa, xp), (ya, yp) = f["x"][sel], f["y"][sel]
        width = f["box"][0][1] - f["box"][0][0]
        d = xp - xa
        d -= width * round(d / width)
        out[k] = (xa + 0.5 * d, 0.5 * (ya + yp))
    return out


VOID_DEFAULTS = {"cell": 0.25, "sigma": 0.5, "threshold": 0.7, "radius_per_dplus": 0.5}


def measure_void(frame, ids, dplus, settings=None, fields=None):
    """The void measures of one frame (:func:`sandswim.packing.measure_frame`'s dict).

    The ruler is :mod:`sandswim.packing` (``src/field``, the same C++ code as
    ``compute packing/grid``): the packing fraction on cells of about ``cell``
    smoothed with a Gaussian of width ``sigma``; the void is the area of the
    cells below ``threshold`` within ``radius_per_dplus`` D+ of either disk's
    surface (``docs/packing.md``).  The swimmer's own disks are left out of the
    field (the bed's void).  The grid spans the box in x and, in y, the floor
    to the bed's top in this frame (the highest grain's top): the bed under a
    lid that a fast stroke lifts is measured whole, the empty box above it is
    not taken for void, and both engines get one ruler although their dump
    boxes end differently (EDMD's at the lid, LAMMPS' above it).  The top is a
    wall of the field (mirrored, ``docs/packing.md``).  ``fields``: a dict that
    keeps one :func:`sandswim.packing.PackingField` per grid size (its FFT plans
    reused over the frames).
    """
    from .. import packing
    s = dict(VOID_DEFAULTS, **(settings or {}))
    grains = ~np.isin(frame["id"], ids)
    top = float(np.max(frame["y"][grains] + frame["radius"][grains]))
    top = min(top, frame["box"][1][1])
    width = frame["box"][0][1] - frame["box"][0][0]
    nx, ny = max(int(round(width / s["cell"])), 8), max(int(round(top / s["cell"])), 8)
    fields = {} if fields is None else fields
    if (nx, ny) not in fields:
        fields[(nx, ny)] = packing.PackingField(nx, ny, s["sigma"])
    m = packing.measure_frame(frame, nx, ny, s["sigma"], s["threshold"],
                              s["radius_per_dplus"] * dplus, group=grains,
                              ybounds=(0.0, top), swimmer_ids=tuple(ids),
                              field=fields[(nx, ny)])
    m.update(threshold=s["threshold"], radius=s["radius_per_dplus"] * dplus, top=top)
    return m


def stroke_void(by_frame, ids, strokes, frames, dplus, settings=None):
    """The void area around the swimmer and the bed's top (:func:`measure_void`),
    each the mean over each stroke's frames (the 4 x frames dumped in it after
    its start): two lists, NaN for a stroke with a frame missing."""
    fields = {}
    per = 4 * frames
    void, top = [], []
    for k in range(1, strokes + 1):
        ms = [measure_void(by_frame[j], ids, dplus, settings, fields)
              for j in range((k - 1) * per + 1, k * per + 1) if j in by_frame]
        whole = len(ms) == per
        void.append(float(np.mean([m["void_area"] for m in ms])) if whole else float("nan"))
        top.append(float(np.mean([m["top"] for m in ms])) if whole else float("nan"))
    return void, top


def stroke_drift(track, strokes, frames, start_y=None):
    """dy of each stroke: the midpoint's height at its end minus at its start.

    ``start_y``: the height at t = 0 when the dump has no frame there (EDMD
    writes its first frame after one frame interval; the bed file has it).
    """
    per = 4 * frames
    out = []
    for k in range(1, strokes + 1):
        a, b = track.get((k - 1) * per), track.get(k * per)
        ya = a[1] if a is not None else (start_y if k == 1 else None)
        out.append(b[1] - ya if (b is not None and ya is not None) else float("nan"))
    return out
