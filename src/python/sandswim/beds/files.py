"""A bed's files: the data file and its info file ``FILE.lmp``, written whole (data
first, info last: the completion mark) and read back checked (``load_bed``);
the bed's numbers (types, diameters, densities) and its overlap measures.
"""

import contextlib
import math
import os
import pathlib
import re
import shutil
import tempfile

import numpy as np

from .. import _model
from .. import datafile as _datafile
from .. import presets as _presets


GRAIN_TYPE = 1


SWIMMER_TYPE = 2


# the paper's numbers, from src/model (paper.h, presets.h) through sandswim._model
_PAPER = _model.PAPER


DMIN = _model.grain_diameter_min()             # diameters uniform on 1.0 +- 0.15


DMAX = _model.grain_diameter_max()


SAND_DENSITY = _PAPER["SAND_DENSITY"]          # rho_sand = 1 (area density in 2D)


SWIMMER_DENSITY = _PAPER["SWIMMER_DENSITY"]    # rho_swimmer = 0.68


LID_LINE_DENSITY = _PAPER["LID_LINE_DENSITY"]  # rho_wall = 100


GRAVITY = _PAPER["GRAVITY"]


PACKING_GUESS = 0.80             # to size the grain count from the target depth


SPACING = 1.25                   # initial lattice spacing (> DMAX): no overlaps


SETTLED_KE = 1.0e-6              # settled: kinetic energy per grain / (m g d) below this


MAX_GRAINS = 1_000_000           # a bed larger than this is a typo, not a plan


PROG = "sandswim.beds"           # the prefix of the command line's messages


def _value_text(value):
    """A value as a message shows it: numbers as their shortest round-trip text."""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return _model.number_text(value)
    text = os.fspath(value) if isinstance(value, os.PathLike) else str(value)
    return text if text else "''"


class BedInputError(ValueError):
    """A bad argument of the bed tool, named with its value.

    ``named`` is a list of (argument, value); ``reason`` may refer to other
    arguments as ``{name}``.  ``text(spelling)`` spells the arguments as the
    command line does (``--lid-density``); ``str()`` uses the Python names.

    Example:
        >>> e = BedInputError([("lid_density", 0.0)], "must be positive")
        >>> str(e), e.text({"lid_density": "--lid-density"})
        ('lid_density 0 must be positive', '--lid-density 0 must be positive')
    """

    def __init__(self, named, reason):
        self.named = list(named)
        self.reason = reason
        super().__init__(self.text())

    def text(self, spelling=None):
        spell = (lambda n: spelling.get(n, n)) if spelling else (lambda n: n)
        head = " and ".join(f"{spell(n)} {_value_text(v)}" for n, v in self.named)
        reason = re.sub(r"\{(\w+)\}", lambda m: spell(m.group(1)), self.reason)
        return f"{head} {reason}" if head else reason


def _number(name, value, positive=False, nonnegative=False):
    """value as a float: finite, and positive or non-negative if asked."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise BedInputError([(name, value)], "must be a number") from None
    if not math.isfinite(v):
        raise BedInputError([(name, v)], "must be a finite number")
    if positive and not v > 0.0:
        raise BedInputError([(name, v)], "must be positive")
    if nonnegative and not v >= 0.0:
        raise BedInputError([(name, v)], "must not be negative")
    return v


def check_out(out, bed=None, overwrite_bed=False):
    """Refuse an output path that cannot be written, or that is the input bed.

    OUT and OUT.lmp may not be the bed or its BED.lmp (resolved paths) unless
    ``overwrite_bed``.  Returns OUT as a path.
    """
    text = os.fspath(out)
    if not text or text.endswith(os.sep):
        raise BedInputError([("out", text)], "is not a file name")
    out = pathlib.Path(text)
    if out.is_dir():
        raise BedInputError([("out", text)], "is a folder, not a file name")
    folder = out.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise BedInputError([("out", text)], f"is in {folder}, which {what}")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise BedInputError([("out", text)], f"is in {folder}, which this user cannot write")
    if bed is not None and not overwrite_bed:
        mine = {out.resolve(), info_path(out).resolve()}
        theirs = {pathlib.Path(bed).resolve(), info_path(bed).resolve()}
        if mine & theirs:
            raise BedInputError([("out", text)], f"would overwrite the input {{bed}} {bed} "
                                "({overwrite_bed} allows it)")
    return out


def sphere_density(area_density, diameter):
    """Density column value so that read_data's sphere formula gives the disk mass.

    The model's ``data_density_for_area`` (1.5 rho / d), through
    :func:`sandswim.datafile.density_column`.

    Example:
        >>> m = sphere_density(1.0, 0.9) * 4.0 / 3.0 * math.pi * 0.45 ** 3
        >>> abs(m - math.pi * 0.9 ** 2 / 4.0) < 1e-15
        True
    """
    return _datafile.density_column(area_density, diameter)


@contextlib.contextmanager
def _work_folder(out, workdir=None):
    """The folder of a run's intermediate files: ``workdir``, or a fresh hidden
    folder next to OUT (same file system, so the results rename into place),
    removed at the end."""
    if workdir is not None:
        yield pathlib.Path(workdir)
        return
    folder = pathlib.Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp",
                                           dir=out.parent))
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _fsync(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _commit(work_data, work_info, out):
    """Rename a finished bed into place: FILE, then FILE.lmp (the completion mark).

    An old FILE.lmp goes first, so that no moment shows a new FILE with an
    old FILE.lmp.
    """
    for path in (work_data, work_info):
        _fsync(path)
    final_info = info_path(out)
    with contextlib.suppress(FileNotFoundError):
        final_info.unlink()
    os.replace(work_data, out)
    os.replace(work_info, final_info)
    with contextlib.suppress(OSError):
        _fsync(out.parent)


DENSITY_NOTE = (
    "The density column is the sphere density 1.5 rho/d, so that read_data's",
    "mass = density * 4/3 pi r^3 gives the disk mass rho pi d^2 / 4 (rho = area",
    "density: 1 for grains, 0.68 for swimmer disks); no set command is needed.",
)


def write_data(path, box, atoms, comments=(), title="sandswim bed"):
    """Write a bed as a LAMMPS data file (atom_style sphere) with commented header.

    box: ((xlo, ylo), (xhi, yhi)); atoms: dict of numpy arrays id, type,
    diameter, area_density, x (N x 3), v (N x 3, optional).  Written by
    :func:`sandswim.datafile.write_data_file`.
    """
    d = np.asarray(atoms["diameter"], float)
    _datafile.write_data_file(
        path, np.asarray(atoms["x"], float)[:, :2], d, sphere_density(atoms["area_density"], d),
        (box[0][0], box[1][0], box[0][1], box[1][1]), velocities=atoms.get("v"),
        ids=atoms["id"], types=atoms["type"],
        title=f"{title} (LAMMPS data file, atom_style sphere)",
        comments=[*comments, *DENSITY_NOTE], atom_types=SWIMMER_TYPE)


def read_data(path):
    """Read a bed data file: (box, atoms, comments), as :func:`write_data` takes them.

    Read by :func:`sandswim.datafile.read_data_file`; area_density is each
    atom's read_data mass over its disk area.
    """
    system = _datafile.read_data_file(path)
    xlo, xhi, ylo, yhi = system["box"]
    box = [[xlo, ylo], [xhi, yhi]]
    n = len(system["ids"])
    pos = np.asarray(system["positions"], float).reshape(n, 2)
    vel = np.asarray(system["velocities"], float).reshape(n, 2)
    atoms = {
        "id": np.asarray(system["ids"], int),
        "type": np.asarray(system["types"], int),
        "diameter": np.asarray(system["diameters"], float),
        "area_density": _datafile.area_densities(system),
        "x": np.column_stack([pos, np.zeros(n)]),
        "v": np.column_stack([vel, np.zeros(n)]),
    }
    comments = [c for c in system["comments"] if c not in DENSITY_NOTE]
    return box, atoms, comments


def read_info(path):
    """The variables of a bed's include file FILE.lmp: numbers as floats, strings
    (``bed_preset``) as str.  Read by the model's one reader
    (``src/model/bed_info.h``, ``sandswim._model.read_bed_info``), the EDMD
    engine's too, so both refuse the same bad file with the same message: a
    malformed line, a value that is not a finite number, a name given twice
    (:class:`BedInputError`, naming file:line, the variable and the value)."""
    try:
        pathlib.Path(path).read_bytes().decode("utf-8")
    except UnicodeDecodeError as e:
        raise BedInputError([("info", path)], f"is not a text file (byte "
                            f"{e.object[e.start]:#04x} at offset {e.start})") from None
    try:
        return {**_model.read_bed_info_strings(path), **_model.read_bed_info(path)}
    except ValueError as e:
        raise BedInputError([], str(e)) from None


def info_path(data_path):
    return pathlib.Path(str(data_path) + ".lmp")


def _write_info(data_path, values, comments, path=None):
    """Write FILE.lmp of the bed DATA_PATH (to ``path`` if given)."""
    lines = [f"# {c}" for c in comments]
    lines.append(f"# the numbers of bed {pathlib.Path(data_path).name}: include after read_data")
    for k, v in values.items():
        style = "string" if isinstance(v, str) else "equal"
        lines.append(f"variable {k} {style} {v if isinstance(v, str) else repr(float(v))}")
    pathlib.Path(path or info_path(data_path)).write_text("\n".join(lines) + "\n")


def overlaps(x, r, width, lid_height=None):
    """Largest grain-grain, bottom-wall and lid overlaps (brute force, periodic x)."""
    n = len(r)
    order = np.argsort(x[:, 0])
    xs, rs = x[order], r[order]
    rmax = float(np.max(r)) if n else 0.0
    worst = 0.0
    for i in range(n):
        dx = xs[:, 0] - xs[i, 0]
        dx -= width * np.round(dx / width)
        near = np.abs(dx) < rs[i] + rmax   # any pair that can touch (swimmer disks too)
        near[i] = False
        dist = np.hypot(dx[near], xs[near, 1] - xs[i, 1])
        ov = rs[i] + rs[near] - dist
        if ov.size:
            worst = max(worst, float(ov.max()))
    bottom = float(np.max(r - x[:, 1]))
    lid = float(np.max(x[:, 1] + r - lid_height)) if lid_height is not None else None
    return worst, bottom, lid


def surface_height(x, r, width, bin_width=2.0):
    """Free-surface height: the mean over x bins of the highest grain top."""
    nb = max(1, int(width // bin_width))
    tops = np.full(nb, -np.inf)
    b = np.minimum((x[:, 0] % width) / width * nb, nb - 1).astype(int)
    np.maximum.at(tops, b, x[:, 1] + r)
    return float(np.mean(tops[np.isfinite(tops)]))


# what swimmer needs from a bed's FILE.lmp (numbers unless said)
# the bed_preset of a hard-disk bed made by EDMD (sandswim.crosscheck.settled): no
# overlaps, so a swimmer is cut in without relaxing the bed (insert_swimmer)
HARD_DISKS = "edmd"


BED_INFO_KEYS = ("bed_preset", "bed_seed", "bed_lid", "bed_surface", "bed_lid_height",
                 "bed_lid_velocity", "bed_lid_density")


def _atom_list(ids, limit=6):
    ids = [int(i) for i in ids]
    text = ", ".join(str(i) for i in ids[:limit])
    return text + (f" ... ({len(ids)} atoms)" if len(ids) > limit else "")


def load_bed(bed):
    """A bed made by this tool, checked: (box, atoms, info).

    Raises :class:`BedInputError` naming ``bed`` for a missing, empty, binary
    or malformed file, a missing or incomplete BED.lmp, or atoms of a type
    other than grains (1) and swimmer disks (2).
    """
    where = os.fspath(bed)
    bed = pathlib.Path(where)

    def refuse(reason):
        return BedInputError([("bed", where)], reason)

    if not bed.exists():
        raise refuse("does not exist")
    if bed.is_dir():
        raise refuse("is a folder, not a data file")
    try:
        with open(bed, "rb") as fh:
            head = fh.read(4096)
    except OSError as e:
        raise refuse(f"cannot be read ({e.strerror})") from None
    if not head:
        raise refuse("is empty")
    if b"\0" in head:
        raise refuse("is a binary file, not a LAMMPS data file")
    try:
        box, atoms, _ = read_data(bed)
    except UnicodeDecodeError as e:
        raise refuse(f"is not a text file (byte {e.object[e.start]:#04x} at offset "
                     f"{e.start})") from None
    except ValueError as e:    # the engines' reader: sandswim._edmd.InputError
        raise refuse(f"is not a data file the engines read ({e})") from None
    if not len(atoms["id"]):
        raise refuse("holds no atoms")
    other = ~np.isin(atoms["type"], (GRAIN_TYPE, SWIMMER_TYPE))
    if other.any():
        raise refuse(f"holds atoms of type {int(atoms['type'][other][0])} "
                     f"(atom IDs {_atom_list(atoms['id'][other])}): a bed holds grains (type "
                     f"{GRAIN_TYPE}) and a swimmer's disks (type {SWIMMER_TYPE})")
    ipath = info_path(bed)
    if not ipath.is_file():
        raise refuse(f"has no info file {ipath.name} next to it (the bed tool writes it last; "
                     "without it the bed is not complete)")
    try:
        info = read_info(ipath)
    except BedInputError as e:
        raise refuse(f"has an info file {ipath.name} that {e.reason}") from None
    missing = [k for k in BED_INFO_KEYS if k not in info]
    if missing:
        raise refuse(f"has an info file {ipath.name} without {', '.join(missing)}")
    for k in BED_INFO_KEYS[1:]:
        if not isinstance(info[k], float) or not math.isfinite(info[k]):
            raise refuse(f"has an info file {ipath.name} with {k} {_value_text(info[k])}, "
                         "not a finite number")
    if info["bed_preset"] not in _presets.ORDER + (HARD_DISKS,):
        raise refuse(f"has an info file {ipath.name} with bed_preset "
                     f"{_value_text(info['bed_preset'])}, not one of "
                     f"{', '.join(_presets.ORDER + (HARD_DISKS,))}")
    if not info["bed_surface"] > 0.0:
        raise refuse(f"has an info file {ipath.name} with bed_surface "
                     f"{_value_text(info['bed_surface'])}, not positive")
    if info["bed_lid"] > 0.5 and not info["bed_lid_density"] > 0.0:
        raise refuse(f"has an info file {ipath.name} with bed_lid_density "
                     f"{_value_text(info['bed_lid_density'])}, not positive")
    return box, atoms, info
