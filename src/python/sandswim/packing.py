"""The packing-fraction field and the void around the swimmer, offline.

One ruler for both engines: the LAMMPS compute ``packing/grid`` and this
module call the same C++ code (``src/field``, bound as ``sandswim._field``):
the exact deposit of each disk's area on the grid's cells, the Gaussian
smoothing by FFT (FFTW, mirrored at walls) and the void measures.  This
module reads the dumps of both engines (LAMMPS ``dump custom`` with the
columns ``id type radius x y``; the EDMD engine's dumps) with the one dump
reader :func:`sandswim.dumps.read_dump`.  See docs/packing.md.

    >>> import numpy as np
    >>> from sandswim import packing
    >>> frame = {"box": ((0.0, 8.0), (0.0, 4.0), (-0.5, 0.5)),
    ...          "id": np.array([1.0, 2.0, 3.0]), "type": np.array([1.0, 2.0, 2.0]),
    ...          "radius": np.array([0.5, 1.0, 0.5]),
    ...          "x": np.array([1.0, 4.0, 6.0]), "y": np.array([2.0, 2.0, 2.0])}
    >>> m = packing.measure_frame(frame, nx=64, ny=32, sigma=0.25, threshold=0.5, radius=1.0)
    >>> m["phi"].shape
    (32, 64)
    >>> round(m["deposited"] + m["outside"], 12) == round(np.pi * 1.5, 12)
    True

The swimmer's disks are, unless given by ``swimmer_ids=(anterior,
posterior)``, the two atoms of type 2 (the bed tool's swimmer type), the
lower ID first as the anterior (``data.bulk``: 1109 anterior, 1110
posterior), as compute packing/grid does with a group.
"""

import pathlib
import sys

import numpy as np

__all__ = ["PackingField", "new_field", "field_of_frame", "swimmer_disks", "measure_frame",
           "measure_dump", "read_field_file", "box_flags", "vector_names", "plot_frames"]


def _module():
    from . import _field
    return _field


def PackingField(nx, ny, sigma, max_bytes=None, yperiodic=False):
    """The C++ field object (``sandswim._field.PackingField``)."""
    f = _module()
    if max_bytes is None:
        max_bytes = f.DEFAULT_MAX_BYTES
    return f.PackingField(int(nx), int(ny), float(sigma), float(max_bytes), bool(yperiodic))


new_field = PackingField


def box_flags(path):
    """The boundary flags of a dump's first ``ITEM: BOX BOUNDS`` line, e.g. ("pp", "fm", "pp")."""
    with open(path) as fh:
        for line in fh:
            if line.startswith("ITEM: BOX BOUNDS"):
                flags = tuple(line.split()[3:6])
                return flags if len(flags) == 3 else ("pp", "ff", "pp")
    raise ValueError(f"{path}: no ITEM: BOX BOUNDS line (not a LAMMPS-style dump)")


def _group(frame, group):
    n = len(frame["x"])
    if group is None:
        return np.ones(n, bool)
    if callable(group):
        return np.asarray(group(frame), bool)
    return np.asarray(group, bool)


def field_of_frame(frame, field, group=None, ybounds=None):
    """Deposit a frame's disks onto ``field`` (cleared first) and smooth it.

    ``frame``: a dict of :func:`sandswim.dumps.read_dump` (``box``, ``x``,
    ``y``, ``radius``).  ``group``: a boolean mask (or a function of the
    frame giving one) of the atoms to deposit (default: all, as ``compute
    packing/grid`` with group ``all``).  ``ybounds``: (lo, hi) of the grid in
    y instead of the box's (the compute's ``ybounds`` keyword): give it to
    compare dumps whose boxes differ (the EDMD engine's box ends at the lid,
    LAMMPS' at its shrink-wrapped top).
    """
    (xlo, xhi), (ylo, yhi) = frame["box"][0], frame["box"][1]
    if "z" in frame and len(frame["z"]) and np.ptp(frame["z"]) > 0:
        raise ValueError("the packing field is 2d only: this frame's atoms spread in z "
                         f"over {np.ptp(frame['z']):g} (a 3d run)")
    if ybounds is not None:
        lo, hi = map(float, ybounds)
        if lo < ylo or hi > yhi:
            raise ValueError(f"ybounds {lo:g} {hi:g} do not fit the box's y range {ylo:g} {yhi:g}")
        ylo, yhi = lo, hi
    field.set_box(xlo, xhi, ylo, yhi)
    mask = _group(frame, group)
    field.clear()
    field.deposit(np.asarray(frame["x"], float)[mask], np.asarray(frame["y"], float)[mask],
                  np.asarray(frame["radius"], float)[mask])
    field.smooth()
    return field


def swimmer_disks(frame, swimmer_ids=None, swimmer_type=2):
    """[(x, y, r) anterior, (x, y, r) posterior] of a frame.

    ``swimmer_ids``: (anterior ID, posterior ID); default the two atoms of
    ``swimmer_type``, the lower ID the anterior.
    """
    ids = np.asarray(frame["id"]).astype(np.int64)
    if swimmer_ids is None:
        sel = np.flatnonzero(np.asarray(frame["type"]).astype(int) == swimmer_type)
        if len(sel) != 2:
            raise ValueError(f"frame has {len(sel)} atoms of type {swimmer_type}, needs exactly 2 "
                             "(the swimmer's disks); give swimmer_ids=(anterior, posterior)")
        order = sel[np.argsort(ids[sel])]
    else:
        order = []
        for t in swimmer_ids:
            k = np.flatnonzero(ids == int(t))
            if len(k) != 1:
                raise ValueError(f"swimmer atom {t} is not in the frame")
            order.append(k[0])
    return [(float(frame["x"][k]), float(frame["y"][k]), float(frame["radius"][k]))
            for k in order]


def vector_names(nshell, nprofile):
    """The names of compute packing/grid's vector elements c_ID[1..] (0-based here)."""
    names = ["void_area", "region_area", "void_fraction", "deposited", "outside",
             "profile_start", "profile_step"]
    names += [f"shell_{d}_{k}" for d in ("anterior", "posterior") for k in range(nshell)]
    names += [f"profile_{k}" for k in range(nprofile)]
    return names


def measure_frame(frame, nx, ny, sigma, threshold, radius, nshell=1, nprofile=64, group=None,
                  ybounds=None, swimmer_ids=None, field=None, max_bytes=None, yperiodic=False):
    """The field and the void measures of one frame, as a dict.

    Keys: ``phi`` (smoothed, shape (ny, nx), row j = y), ``raw_phi``, the
    vector of compute packing/grid (``vector``, in its order, see
    :func:`vector_names`) and its named elements, ``x`` and ``y`` (cell
    centres), ``swimmer``.  Pass ``field`` (from :func:`PackingField`) to reuse
    its FFT plans over many frames.  ``yperiodic``: the box is periodic in y
    (default: walls, as the decks' ``boundary p fm p``).
    """
    if field is None:
        field = PackingField(nx, ny, sigma, max_bytes, yperiodic=yperiodic)
    if (field.nx, field.ny, field.sigma) != (int(nx), int(ny), float(sigma)):
        raise ValueError("measure_frame: field is not nx x ny with this sigma")
    field_of_frame(frame, field, group=group, ybounds=ybounds)
    disks = swimmer_disks(frame, swimmer_ids)
    m = field.measure(disks, float(threshold), float(radius), int(nshell), int(nprofile))
    deposited, outside = field.deposited, field.outside
    void_fraction = m["void_area"] / m["region_area"] if m["region_area"] > 0 else 0.0
    vector = [m["void_area"], m["region_area"], void_fraction, deposited, outside,
              m["profile_start"], m["profile_step"], *m["shells"], *m["profile"]]
    out = dict(zip(vector_names(nshell, nprofile), vector))
    out.update(vector=np.array(vector), phi=field.phi, raw_phi=field.raw_phi, swimmer=disks,
               x=field.xlo + (np.arange(field.nx) + 0.5) * field.hx,
               y=field.ylo + (np.arange(field.ny) + 0.5) * field.hy,
               step=frame.get("step"), time=frame.get("time"))
    return out


def measure_dump(path, nx, ny, sigma, threshold, radius, nshell=1, nprofile=64, group=None,
                 ybounds=None, swimmer_ids=None, frames=None, max_bytes=None):
    """:func:`measure_frame` for every frame of a dump (either engine): a list of dicts.

    One field object (one pair of FFT plans) serves all frames.  The y
    boundary (walls or periodic) is the dump's BOX BOUNDS flag.
    ``frames``: a slice or list of frame indices (default all).
    """
    from .dumps import read_dump
    all_frames = read_dump(path)           # a damaged dump: DumpError, naming file and line
    flags = box_flags(path)
    if frames is not None and not isinstance(frames, slice):
        for k in frames:
            if not -len(all_frames) <= k < len(all_frames):
                raise ValueError(f"{path}: has {len(all_frames)} frames, no frame {k}")
    if frames is not None:
        all_frames = (all_frames[frames] if isinstance(frames, slice)
                      else [all_frames[k] for k in frames])
    field = PackingField(nx, ny, sigma, max_bytes, yperiodic=flags[1] == "pp")
    out = []
    for fr in all_frames:
        m = measure_frame(fr, nx, ny, sigma, threshold, radius, nshell, nprofile, group, ybounds,
                          swimmer_ids, field)
        out.append(m)
    return out


def read_field_file(path):
    """The frames of a ``compute packing/grid ... file NAME`` output: a list of dicts.

    Each: ``step``, ``time``, ``nx``, ``ny``, ``xlo`` ... ``sigma``,
    ``void_area`` and ``phi`` (shape (ny, nx), row j = y).  A torn last frame
    (a run killed while writing) is left out.
    """
    frames = []
    head, rows = None, []

    def close():
        if head is not None and len(rows) == int(head["ny"]):
            head["phi"] = np.array(rows, float)
            frames.append(head)

    for line in pathlib.Path(path).read_text().splitlines():
        if line.startswith("# step "):
            close()
            w = line[2:].split()
            head = {w[k]: float(w[k + 1]) for k in range(0, len(w) - 1, 2)}
            for key in ("step", "nx", "ny"):
                head[key] = int(head[key])
            rows = []
        elif line.startswith("#") or not line.strip():
            continue
        elif head is not None:
            vals = line.split()
            if len(vals) == head["nx"]:
                rows.append([float(v) for v in vals])
    close()
    return frames


SWIMMER_CONVENTION = ("the swimmer's disks drawn white (anterior red edge, posterior orange), "
                      "whether or not the field holds their area")


def plot_frames(measured, path, titles=None, window=None, vrange=(0.5, 1.0), dpi=110, ncols=1,
                title=None, formats=None):
    """A figure of the smoothed field of each measured frame, in equal panels
    (``ncols`` a row, filled row by row) with one colour bar.

    One convention for the swimmer in every field plot
    (:data:`SWIMMER_CONVENTION`): its disks are drawn white over the field,
    the anterior edged red, the posterior orange, whether the field holds
    their area (``docs/packing_bulk.png``) or not (the sweep's void ruler);
    the region's outer edge dashed white, the void (phi < threshold)
    outlined white.  Axes in grain diameters d.

    ``measured``: dicts of :func:`measure_frame` (with ``threshold`` and
    ``radius`` added to draw those); ``window``: (half width, half height) of
    the view around the swimmer's midpoint, the same for every panel, at most
    (and by default) the largest field's half extents; beyond a field its panel
    is grey;
    ``vrange``: the colour scale's phi range; ``formats``: also write these
    (e.g. ``("pdf",)``) beside ``path``.  Returns the paths written.
    """
    from matplotlib.patches import Circle
    from . import plotstyle

    with plotstyle.style():
        plt = plotstyle.pyplot()
        n = len(measured)
        ncols = max(1, min(ncols, n))
        nrows = -(-n // ncols)
        extents = []
        for m in measured:
            hx, hy = m["x"][1] - m["x"][0], m["y"][1] - m["y"][0]
            extents.append((m["x"][0] - hx / 2, m["x"][-1] + hx / 2, m["y"][0] - hy / 2,
                            m["y"][-1] + hy / 2))
        # one window for every panel, no larger than the largest field
        largest = (max(e[1] - e[0] for e in extents) / 2, max(e[3] - e[2] for e in extents) / 2)
        window = largest if window is None else (min(window[0], largest[0]),
                                                 min(window[1], largest[1]))
        panel_w = 3.6 if ncols > 1 else 6.0
        panel_h = panel_w * window[1] / window[0]
        fig, axes = plt.subplots(nrows, ncols, figsize=(panel_w * ncols + 0.9,
                                                        panel_h * nrows + 0.9),
                                 squeeze=False, sharex=False, sharey=False)
        im = None
        for k, ax in enumerate(axes.flat):
            if k >= n:
                ax.set_visible(False)
                continue
            m, ext = measured[k], extents[k]
            ax.set_facecolor("0.85")
            im = ax.imshow(m["phi"], origin="lower", extent=ext, cmap="viridis",
                           vmin=vrange[0], vmax=vrange[1], interpolation="nearest")
            void = m["phi"] < m.get("threshold", -1.0)
            if void.any() and not void.all():
                ax.contour(m["x"], m["y"], void.astype(float), levels=[0.5], colors="w",
                           linewidths=0.6)
            for (x, y, r), colour in zip(m["swimmer"], ("tab:red", "tab:orange")):
                ax.add_patch(Circle((x, y), r, facecolor="white", edgecolor=colour, lw=1.5,
                                    zorder=3))
                if "radius" in m:
                    ax.add_patch(Circle((x, y), r + m["radius"], fill=False, color="w",
                                        lw=0.8, ls="--", zorder=3))
            cx = 0.5 * (m["swimmer"][0][0] + m["swimmer"][1][0])
            cy = 0.5 * (m["swimmer"][0][1] + m["swimmer"][1][1])
            if window[1] >= (ext[3] - ext[2]) / 2:      # the whole depth: keep the floor at 0
                cy = ext[2] + window[1]
            ax.set_xlim(cx - window[0], cx + window[0])
            ax.set_ylim(cy - window[1], cy + window[1])
            ax.set_aspect("equal")
            ax.set_title(titles[k] if titles else f"step {m.get('step')}", fontsize=9)
            row, col = divmod(k, ncols)
            if row == nrows - 1 or k + ncols >= n:
                ax.set_xlabel(plotstyle.axis_label("$x$", "length"))
            if col == 0:
                ax.set_ylabel(plotstyle.axis_label("$y$", "length"))
        fig.subplots_adjust(left=0.08, right=0.86, bottom=0.1, top=0.9, wspace=0.15,
                            hspace=0.3)
        fig.colorbar(im, ax=list(axes.flat[:n]), label="packing fraction φ (smoothed)",
                     shrink=0.85, fraction=0.04, pad=0.02)
        if title:
            fig.suptitle(title)
        fig.text(0.47, 0.0, SWIMMER_CONVENTION + ";\ndashed: the region around them; white "
                 "lines: the void (φ below the threshold)", ha="center", va="top", fontsize=8)
        path = pathlib.Path(path)
        fmts = [path.suffix.lstrip(".") or "png"] + [f for f in (formats or ())
                                                    if f != path.suffix.lstrip(".")]
        return plotstyle.save(fig, path, fmts, dpi=dpi)


def main(argv=None):
    """``python -m sandswim.packing measure|plot DUMP ...`` (see --help)."""
    import argparse
    import csv
    import math
    import os
    ap = argparse.ArgumentParser(prog="python -m sandswim.packing",
                                 description="the packing field of a dump (either engine)")
    ap.add_argument("what", choices=["measure", "plot"])
    ap.add_argument("dump")
    ap.add_argument("--nx", type=int, required=True)
    ap.add_argument("--ny", type=int, required=True)
    ap.add_argument("--sigma", type=float, required=True)
    ap.add_argument("--threshold", type=float, required=True)
    ap.add_argument("--radius", type=float, required=True)
    ap.add_argument("--shells", type=int, default=1)
    ap.add_argument("--profile", type=int, default=64)
    ap.add_argument("--ybounds", type=float, nargs=2, default=None)
    ap.add_argument("--frames", type=int, nargs="*", default=None,
                    help="frame indices (default all; plot: the last)")
    ap.add_argument("--window", type=float, nargs=2, default=None)
    ap.add_argument("--out", required=True, help="CSV (measure) or PNG (plot)")
    a = ap.parse_args(argv)
    prog = f"python -m sandswim.packing {a.what}"
    for name, value, ok, what in (
            ("--nx", a.nx, a.nx >= 1, "at least 1"), ("--ny", a.ny, a.ny >= 1, "at least 1"),
            ("--sigma", a.sigma, a.sigma > 0 and math.isfinite(a.sigma), "a positive number"),
            ("--threshold", a.threshold, 0 < a.threshold < 1, "a packing fraction in (0, 1)"),
            ("--radius", a.radius, a.radius > 0 and math.isfinite(a.radius), "a positive number"),
            ("--shells", a.shells, a.shells >= 1, "at least 1"),
            ("--profile", a.profile, a.profile >= 2, "at least 2")):
        if not ok:
            print(f"{prog}: {name} {value} must be {what}", file=sys.stderr)
            return 2
    frames = a.frames if a.frames else (None if a.what == "measure" else [-1])
    try:
        ms = measure_dump(a.dump, a.nx, a.ny, a.sigma, a.threshold, a.radius, a.shells,
                          a.profile, ybounds=a.ybounds, frames=frames)
    except (ValueError, RuntimeError) as e:     # DumpError: the file and the line
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    try:
        if a.what == "plot":
            for m in ms:
                m.update(threshold=a.threshold, radius=a.radius)
            plot_frames(ms, a.out, window=a.window)
            return 0
        names = vector_names(a.shells, a.profile)
        tmp = f"{a.out}.tmp.{os.getpid()}"
        try:
            with open(tmp, "w", newline="") as fh:
                fh.write(f"# sandswim.packing measure {a.dump}: nx {a.nx} ny {a.ny} sigma "
                         f"{a.sigma!r} threshold {a.threshold!r} radius {a.radius!r}\n")
                w = csv.writer(fh, lineterminator="\n")
                w.writerow(["step", "time", *names])
                for m in ms:
                    w.writerow([m["step"], m["time"], *[repr(float(v)) for v in m["vector"]]])
            os.replace(tmp, a.out)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    except OSError as e:
        print(f"{prog}: --out {a.out}: cannot write it ({e.strerror})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
