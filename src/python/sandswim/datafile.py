"""LAMMPS data files (``atom_style sphere``): the package's one reader and writer.

Reading goes through the EDMD engine's own parser (C++ ``DataFile::read`` in
``src/edmd/data_file.cpp``, bound as ``sandswim._edmd.read_data_file``), so
Python reads a file exactly as ``sandswim-edmd`` does, with the same checks and
the same ``file:line`` messages.  Writing uses the layout of the engine's
``DataFile::write`` plus header comments and a minimum type count (what the bed
tool needs); LAMMPS' ``read_data`` and the EDMD engine read the result.
:mod:`sandswim.beds`, :mod:`sandswim.edmd` and the tests use this module;
nothing else in the package parses or prints a data file.

A *system* is a dict of arrays:

    ``positions`` (N, 2), ``velocities`` (N, 2), ``diameters`` (N,),
    ``densities`` (N,): the density column, ``ids`` (N,), ``types`` (N,),
    ``box``: (xlo, xhi, ylo, yhi)

:func:`read_data_file` adds ``title`` (the first line) and ``comments`` (the
``# `` lines of the header, without the ``# ``).  The density column follows
LAMMPS' read_data rule m = density pi d^3 / 6 (``DataDensity.VOLUME``); a disk
of *area* density rho gets its area mass from the column 1.5 rho / d
(:func:`density_column`, the model's ``data_density_for_area``), and
:func:`area_densities` reads it back.

Example:
    >>> import os, tempfile
    >>> from sandswim import datafile
    >>> path = os.path.join(tempfile.mkdtemp(), "data.two")
    >>> d = [0.9, 1.1]
    >>> datafile.write_data_file(path, [[1.0, 1.0], [2.5, 1.0]], d,
    ...                          datafile.density_column(1.0, d), (0.0, 4.0, 0.0, 3.0),
    ...                          comments=["two grains"])
    >>> system = datafile.read_data_file(path)
    >>> system["comments"], list(system["ids"]), system["box"]
    (['two grains'], [1, 2], (0.0, 4.0, 0.0, 3.0))
    >>> [round(float(r), 12) for r in datafile.area_densities(system)]
    [1.0, 1.0]
"""

import os

import numpy as np

from . import _model


def _edmd():
    from . import _edmd as module  # the C++ reader and writer
    return module


def density_column(area_density, diameter):
    """Density column that gives a disk of area density rho its area mass.

    ``1.5 rho / d`` (model: ``data_density_for_area``), element-wise.

    Example:
        >>> m = float(density_column(1.0, 0.9)) * 3.141592653589793 * 0.9 ** 3 / 6.0
        >>> abs(m - 3.141592653589793 * 0.9 ** 2 / 4.0) < 1e-15
        True
    """
    f = np.vectorize(_model.data_density_for_area, otypes=[float])
    out = f(area_density, diameter)
    return out if out.ndim else float(out)


def area_densities(system):
    """Area density of each atom: its read_data (volume-rule) mass over its disk area."""
    d = np.asarray(system["diameters"], float)
    rho = np.asarray(system["densities"], float)
    volume = _model.DataDensity.VOLUME
    mass = np.array([_model.data_file_mass(volume, r, x) for r, x in zip(rho, d)])
    area = np.array([_model.disk_mass(1.0, x, 2) for x in d])
    return mass / area


def _header_comments(path):
    """Title and the ``# `` comment lines of a data file's header."""
    title, comments = "", []
    with open(path, "r", encoding="utf-8") as fh:
        for lineno, line in enumerate(fh):
            line = line.rstrip("\n")
            if lineno == 0:
                title = line
                continue
            s = line.strip()
            if s.startswith("#"):
                comments.append(s[2:] if s.startswith("# ") else s[1:])
            elif s:
                break
    return title, comments


def read_data_file(path):
    """A data file as a system dict (with ``title`` and ``comments``).

    Raises ``sandswim._edmd.InputError`` naming the file and line for a
    malformed file.
    """
    path = os.fspath(path)
    system = dict(_edmd().read_data_file(path))
    system["title"], system["comments"] = _header_comments(path)
    system["ids"] = np.asarray(system["ids"], dtype=int)
    system["types"] = np.asarray(system["types"], dtype=int)
    return system


def write_data_file(path, positions, diameters, densities, box, velocities=None, ids=None,
                    types=None, title="sandswim data file", comments=(), images=None,
                    atom_types=1):
    """Write disks as a data file (atom_style sphere) both engines read.

    The layout is that of the engine's C++ ``DataFile::write`` (``%.17g``
    numbers, image flags, a Velocities section), plus ``comments``.

    Args:
        positions: (N, 2); a third column (z) is dropped.
        diameters, densities: (N,) each; densities is the density column.
        box: (xlo, xhi, ylo, yhi); z spans -0.5 .. 0.5.
        velocities: (N, 2), (N, 3) or None (zeros).
        ids: default 1..N; types: default 1.
        title: the first line; comments: lines written as ``# ...`` after it.
        images: (N, 2) image flags, default 0.
        atom_types: the header's atom type count is at least this (and at
            least the largest type), so a deck can address a type no atom
            has yet (the bed tool: type 2 = the swimmer).
    """
    positions = np.asarray(positions, float)
    n = len(positions)
    if positions.ndim != 2 or positions.shape[1] not in (2, 3):
        raise ValueError("positions must have shape (N, 2)")
    diameters = np.asarray(diameters, float).reshape(-1)
    densities = np.broadcast_to(np.asarray(densities, float), (n,))
    box = [float(b) for b in box]
    if len(diameters) != n or len(box) != 4:
        raise ValueError("need N diameters, N densities and box (xlo, xhi, ylo, yhi)")
    v = np.zeros((n, 2)) if velocities is None else np.asarray(velocities, float)[:, :2]
    ids = np.arange(1, n + 1) if ids is None else np.asarray(ids, int).reshape(-1)
    types = np.ones(n, int) if types is None else np.asarray(types, int).reshape(-1)
    im = np.zeros((n, 2), int) if images is None else np.asarray(images, int)
    if v.shape != (n, 2) or len(ids) != n or len(types) != n or im.shape != (n, 2):
        raise ValueError("velocities, ids, types and images must have one entry per atom")
    head = [str(title)] + [f"# {c}" for c in comments]
    if any("\n" in line for line in head):
        raise ValueError("a data file's title and comments are one line each")
    ntypes = max([int(atom_types), 1] + ([int(types.max())] if n else []))
    g = "%.17g"
    out = head + ["", f"{n} atoms", f"{ntypes} atom types", "",
                  f"{g % box[0]} {g % box[1]} xlo xhi", f"{g % box[2]} {g % box[3]} ylo yhi",
                  f"{g % -0.5} {g % 0.5} zlo zhi", "", "Atoms # sphere", ""]
    for i in range(n):
        out.append(f"{ids[i]} {types[i]} {g % diameters[i]} {g % densities[i]} "
                   f"{g % positions[i, 0]} {g % positions[i, 1]} 0 {im[i, 0]} {im[i, 1]} 0")
    out += ["", "Velocities", ""]
    for i in range(n):
        out.append(f"{ids[i]} {g % v[i, 0]} {g % v[i, 1]} 0 0 0 0")
    with open(os.fspath(path), "w", encoding="utf-8") as fh:
        fh.write("\n".join(out) + "\n")


def write(path, system, title=None, comments=None, atom_types=1):
    """Write a system dict (as :func:`read_data_file` returns)."""
    write_data_file(path, system["positions"], system["diameters"], system["densities"],
                    system["box"], system.get("velocities"), system.get("ids"),
                    system.get("types"),
                    title if title is not None else system.get("title", "sandswim data file"),
                    comments if comments is not None else system.get("comments", ()),
                    atom_types=atom_types)
