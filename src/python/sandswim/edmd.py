"""sandswim.edmd: the event-driven hard-disk engine, from Python.

The C++ core lives in :mod:`sandswim._edmd` (pybind11); this module adds
keyword-style constructors and readers for the files both engines write.
Data files are read and written by :mod:`sandswim.datafile` and stroke files
read by :func:`sandswim.strokes.read_strokes` (the same functions are
re-exported here).
``docs/edmd.md`` is the reference for the physics, the scene keys and the
file formats.

Example::

    >>> from sandswim import edmd
    >>> bed = edmd.lattice_bed(columns=20, layers=8, swimmer=True, dplus=4.0, seed=3)
    >>> sim = edmd.from_arrays(bed, gravity=1.0, lid=True, swimmer=True, anterior=1,
    ...                        posterior=2, dplus=4.0, period=1.0, temperature=0.2)
    >>> sim.run(4.0)                    # one stroke of four phases
    >>> rows = sim.strokes()            # columns named as in the stroke file
    >>> int(rows["stroke"][0])
    1
    >>> abs(sim.energy()["residual"]) < 1e-9 * sim.energy()["initial"]
    True
"""

import os
import subprocess

import numpy as np

from . import _edmd
from .datafile import density_column, read_data_file, write_data_file
from .strokes import read_strokes
from .dumps import read_dump  # noqa: F401 (its home is sandswim.dumps)

Engine = _edmd.Engine
InputError = _edmd.InputError
WatchdogError = _edmd.WatchdogError
hex_lattice = _edmd.hex_lattice
lattice_bed = _edmd.lattice_bed
scene_keys = _edmd.scene_keys

__all__ = ["Engine", "InputError", "WatchdogError", "from_arrays", "from_data_file",
           "from_scene_file", "load_checkpoint", "hex_lattice", "lattice_bed", "read_data_file",
           "write_data_file", "read_strokes", "read_dump", "run_cli", "scene_keys"]


def from_arrays(system=None, *, positions=None, diameters=None, densities=None, box=None,
                velocities=None, ids=None, types=None, **scene):
    """Build an engine from arrays, with scene keys as keyword arguments.

    Args:
        system: optional dict as returned by :func:`lattice_bed`, :func:`hex_lattice`
            or :func:`read_data_file` (keys positions, diameters, densities, box,
            velocities, ids, types); explicit keyword arrays override it.
        positions: (N, 2) array of disk centres.
        diameters: (N,) array.
        densities: (N,) array or a scalar: the data file's density column. With the
            default ``mass_rule volume`` it is LAMMPS' sphere density (m = rho pi d^3/6;
            the column 1.5 rho_a/d gives area density rho_a, as the bed tool writes),
            with ``mass_rule="area"`` an area density (m = rho pi d^2/4).
            Default: the system's, else area density 1 in either rule.
        box: (xlo, xhi, ylo, yhi).
        velocities: (N, 2) array or None (zeros, or ``temperature=``).
        **scene: scene keys (``docs/edmd.md``), e.g. ``gravity=1.0, lid=True``.

    Returns:
        Engine

    Example:
        >>> from sandswim import edmd
        >>> gas = edmd.hex_lattice(10, 10, 0.3, seed=1)
        >>> sim = edmd.from_arrays(gas, boundary_y="periodic", temperature=1.0,
        ...                        restitution_grain=1.0)
        >>> sim.run(1.0)
        >>> sim.counters()["collisions"] > 0
        True
    """
    system = dict(system or {})
    positions = np.asarray(positions if positions is not None else system["positions"], float)
    n = len(positions)
    diameters = np.asarray(diameters if diameters is not None else system["diameters"], float)
    if densities is None:
        densities = system.get("densities")
    if densities is None:
        # area density 1 under either rule (the volume rule: the model's 1.5 rho/d)
        densities = (1.0 if scene.get("mass_rule", "volume") == "area"
                     else density_column(1.0, diameters))
    densities = np.broadcast_to(np.asarray(densities, float), (n,)).copy()
    box = tuple(box if box is not None else system["box"])
    if velocities is None and "velocities" in system and np.any(system["velocities"]):
        velocities = system["velocities"]
    ids = ids if ids is not None else system.get("ids")
    types = types if types is not None else system.get("types")
    return Engine.from_arrays(positions, diameters, densities, list(box),
                              None if velocities is None else np.asarray(velocities, float),
                              None if ids is None else [int(i) for i in ids],
                              None if types is None else [int(t) for t in types],
                              _scene(scene))


def from_data_file(path, **scene):
    """An engine from a LAMMPS data file (atom_style sphere) and scene keys."""
    return Engine.from_data_file(os.fspath(path), _scene(scene))


def from_scene_file(path, **overrides):
    """An engine from a scene file (which names its data file), keys overridden."""
    return Engine.from_scene_file(os.fspath(path), _scene(overrides))


def load_checkpoint(path):
    """Resume an engine from a checkpoint written by ``save_checkpoint`` or the CLI."""
    return Engine.load_checkpoint(os.fspath(path))


def _scene(keys):
    out = {}
    for key, value in keys.items():
        if isinstance(value, bool):
            value = "on" if value else "off"
        elif isinstance(value, float):
            value = repr(value)
        out[key] = str(value)
    return out


def run_cli(scene_path, *args, check=True, timeout=600):
    """Run ``build/sandswim-edmd SCENE ARGS``; returns the CompletedProcess."""
    from . import _paths
    proc = subprocess.run([_paths.EDMD_CLI, os.fspath(scene_path), *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise RuntimeError(f"sandswim-edmd failed ({proc.returncode}): {proc.stderr}")
    return proc
