"""Granular beds for the swimmer: seeded, settled in LAMMPS, written as data files.

A bed is the paper's 2D sand: frictionless disks with diameters uniform on
1.0 +- 0.15 and area density 1, periodic in x, on a specular (frictionless,
elastic) bottom wall at y = 0, settled under g = 1 either below the heavy lid
(the "bulk" case, fix wall/lid with line density 100) or with a free surface.
The contact law is one of the presets in ``potentials/``.

Command line (``PYTHONPATH=build/python /usr/bin/python3 -m sandswim.beds ...``)::

    # a bulk bed 40 wide, about 20 deep, settled under the lid
    python -m sandswim.beds bed --width 40 --depth 20 --preset medium --seed 1 --out bed.data
    # the same without the lid
    python -m sandswim.beds bed --free --width 40 --depth 20 --out free.data
    # carve a swimmer of D+ = 8 with its axis 10 below the surface, relax around it
    python -m sandswim.beds swimmer --bed bed.data --dplus 8 --depth 10 --out swim.data

From Python::

    from sandswim import beds
    info = beds.make_bed(beds.BedSpec(width=40, depth=20, lid=True), "bed.data")
    beds.insert_swimmer("bed.data", "swim.data", dplus=8, depth=10)

Output: ``FILE`` is a LAMMPS data file for ``atom_style sphere``
(``atom-ID type diameter density x y z``).  Its density column is the
*sphere* density that makes LAMMPS' read_data, which sets
mass = density * (4/3) pi r^3 even in 2D, give the disk mass
rho_area * pi d^2 / 4: density = 1.5 rho_area / d.  No ``set`` command is
needed after read_data, and the EDMD engine reads the same file with the
same convention.  Type 1 = grains, type 2 = the swimmer's disks (anterior
first, then posterior).  ``FILE.lmp`` is a LAMMPS include file with the
bed's numbers as variables (``bed_lid_height``, ``bed_surface``, ...); both
files start with comments stating the seed, the preset and the measured
packing fraction and overlaps.

Nothing silent, nothing half-written:

- Every argument is checked in Python before LAMMPS starts; a bad one raises
  :class:`BedInputError` (a ``ValueError``) naming the argument and its value,
  and the command line prints it as one line naming the option
  (``sandswim.beds: --lid-density 0 must be positive``) and exits 2.
- ``swimmer`` refuses a bed that already holds a swimmer (``--replace-swimmer``
  removes the old disks first) and an ``--out`` that is the ``--bed`` itself
  (``--overwrite-bed`` allows it).
- The pinned LAMMPS has no C++ exceptions: an ERROR ends the process.  The
  command line therefore runs the LAMMPS part in a child process with a log
  file, and when LAMMPS stops it prints LAMMPS' ERROR line and exits 1.
- Both files are written in a hidden folder next to FILE and renamed into
  place at the end, FILE first and FILE.lmp last (any old FILE.lmp is removed
  before): a FILE without its FILE.lmp is incomplete, and ``swimmer`` refuses it.
"""

import argparse
import contextlib
import dataclasses
import math
import os
import pathlib
import re
import shutil
import signal
import stat
import sys
import tempfile
import traceback

import numpy as np

from . import _model
from . import datafile as _datafile
from . import lammps_deck as L
from . import presets as _presets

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


# ---------------------------------------------------------------------------
# bad arguments: one message that names the argument and its value
# ---------------------------------------------------------------------------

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


@dataclasses.dataclass
class BedSpec:
    """What to build.

    Attributes:
        width: periodic box length along x.
        depth: target depth of the settled bed (sets the grain count through
            a packing guess of 0.80; the real depth is measured and recorded).
        lid: settle under the heavy lid (bulk) or with a free surface.
        preset: contact preset name in potentials/.
        seed: seed of the diameters and initial positions.
        lid_density: line density of the lid.
        damp: drag rate (1/time) on grains (fix viscous) and lid while settling.
        max_time: give up settling after this much simulated time.
    """
    width: float = 40.0
    depth: float = 20.0
    lid: bool = True
    preset: str = "medium"
    seed: int = 1
    lid_density: float = LID_LINE_DENSITY
    damp: float = 0.5
    max_time: float = 400.0


def check_spec(spec):
    """Refuse a BedSpec that cannot make a bed (raises :class:`BedInputError`)."""
    for name in ("width", "depth", "lid_density", "damp", "max_time"):
        _number(name, getattr(spec, name), positive=True)
    if spec.preset not in _presets.ORDER:
        raise BedInputError([("preset", spec.preset)],
                            f"is not a preset: one of {', '.join(_presets.ORDER)}")
    if isinstance(spec.seed, bool) or not isinstance(spec.seed, (int, np.integer)):
        raise BedInputError([("seed", spec.seed)], "must be an integer")
    if spec.seed < 0:
        raise BedInputError([("seed", spec.seed)], "must not be negative")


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


def _lammps(log=None):
    """A LAMMPS instance with the sandswim styles, quiet, logging to ``log``."""
    from . import _lammps as loader
    return loader.lammps(cmdargs=["-log", os.fspath(log) if log else "none", "-screen", "none",
                                  "-nocite"])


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


# ---------------------------------------------------------------------------
# data files: read and written by sandswim.datafile (the engines' own code)
# ---------------------------------------------------------------------------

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
    """The variables of a bed's include file FILE.lmp, as floats (strings kept)."""
    out = {}
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise BedInputError([("info", path)], f"is not a text file (byte "
                            f"{e.object[e.start]:#04x} at offset {e.start})") from None
    for ln in text.splitlines():
        parts = ln.split()
        if len(parts) == 4 and parts[0] == "variable":
            try:
                out[parts[1]] = float(parts[3])
            except ValueError:
                out[parts[1]] = parts[3]
    return out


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


# ---------------------------------------------------------------------------
# measurements on a state
# ---------------------------------------------------------------------------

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


def _state(lmp):
    n = lmp.extract_global("nlocal")
    tag = np.array(lmp.numpy.extract_atom("id", nelem=n))
    order = np.argsort(tag)
    x = np.array(lmp.numpy.extract_atom("x", nelem=n, dim=3))[order].copy()
    v = np.array(lmp.numpy.extract_atom("v", nelem=n, dim=3))[order].copy()
    r = np.array(lmp.numpy.extract_atom("radius", nelem=n))[order].copy()
    m = np.array(lmp.numpy.extract_atom("rmass", nelem=n))[order].copy()
    typ = np.array(lmp.numpy.extract_atom("type", nelem=n))[order].copy()
    return tag[order].copy(), typ, x, v, r, m


# ---------------------------------------------------------------------------
# LAMMPS scene
# ---------------------------------------------------------------------------

def _scene(lmp, data, preset_file, lid, lid_density, lid_height=None, lid_velocity=0.0,
           grains="all"):
    """read_data, the preset's contacts, gravity and walls (and the lid)."""
    lmp.commands_string(L.deck(
        L.header(),
        L.command("read_data", str(data)),
        L.command("include", str(preset_file)),
        L.command("group", "grains type", str(GRAIN_TYPE)),
        L.command("group", "swimmer type", str(SWIMMER_TYPE)),
        L.command("compute", "bedke grains ke"),
        L.contact_law(),
        L.elastic_pair(f"* {SWIMMER_TYPE}"),
        L.neighbor(),
        L.integrator(grains),
        L.gravity(GRAVITY),
        L.floor(),
        L.command("timestep", "${dt_preset}")))
    if lid:
        h = {} if lid_height is None else dict(height=lid_height, velocity=lid_velocity)
        lmp.commands_string(L.deck(L.lid(density=lid_density, **h)))


def _settle(lmp, ngrains, max_time, lid, chunk=1.0, quiet_chunks=2):
    """Run in chunks until the grains (and the lid) are at rest."""
    dt = lmp.extract_global("dt")
    steps = max(1, int(round(chunk / dt)))
    quiet = 0
    t = 0.0
    # m g d of a mean grain
    d = _PAPER["GRAIN_DIAMETER"]
    ke_scale = ngrains * _model.disk_mass(SAND_DENSITY, d, 2) * GRAVITY * d
    while t < max_time:
        lmp.command(f"run {steps} pre no post no" if t > 0 else f"run {steps} post no")
        t += steps * dt
        ke = lmp.extract_compute("bedke", 0, 0)
        still = ke / ke_scale < SETTLED_KE
        if lid:
            still = still and abs(lmp.extract_fix("lid", 0, 1, 1)) < 1.0e-4
        quiet = quiet + 1 if still else 0
        if quiet >= quiet_chunks:
            return t
    lid_v = abs(lmp.extract_fix("lid", 0, 1, 1)) if lid else 0.0
    raise RuntimeError(f"bed did not settle within {max_time} time units: kinetic energy per "
                       f"grain {ke / ke_scale:.3g} m g d (limit {SETTLED_KE}), "
                       f"lid speed {lid_v:.3g}")


def mean_grain_area():
    """pi/4 <d^2>, d uniform on [DMIN, DMAX]."""
    return math.pi / 4.0 * (_PAPER["GRAIN_DIAMETER"] ** 2 + (DMAX - DMIN) ** 2 / 12.0)


def grain_count(width, depth):
    """The grains of a bed of this width and target depth: the packing guess
    over the mean disk area pi/4 <d^2>, d uniform on [DMIN, DMAX].

    Example:
        >>> grain_count(160, 82)
        13264
    """
    return int(round(PACKING_GUESS * width * depth / mean_grain_area()))


def _lattice(spec):
    """The seeded initial lattice of a bed: (n, box, atoms); checks the spec."""
    check_spec(spec)
    rng = np.random.default_rng(spec.seed)
    n = grain_count(spec.width, spec.depth)
    ncol = int(spec.width // SPACING)
    if ncol < 2:
        raise BedInputError([("width", spec.width)], f"holds fewer than 2 grains across "
                            f"(the initial lattice needs at least {2 * SPACING:g})")
    if n > MAX_GRAINS:
        raise BedInputError([("width", spec.width), ("depth", spec.depth)],
                            f"make {n:.3g} grains, more than the tool's limit {MAX_GRAINS}")
    if n < 1:
        raise BedInputError([("depth", spec.depth)], f"holds no grain at {{width}} "
                            f"{spec.width:g} (one grain per {mean_grain_area() / PACKING_GUESS:.3g} "
                            "of area)")
    nrow = int(math.ceil(n / ncol))
    dx = spec.width / ncol
    ix, iy = np.meshgrid(np.arange(ncol), np.arange(nrow))
    pos = np.stack([(ix.ravel() + 0.5) * dx, 0.6 + iy.ravel() * SPACING], axis=1)[:n]
    pos += rng.uniform(-0.5, 0.5, size=pos.shape) * (SPACING - DMAX) * np.array([1.0, 0.5])
    diam = rng.uniform(DMIN, DMAX, size=n)
    top = float(pos[:, 1].max()) + 2.0
    box = [[0.0, 0.0], [spec.width, top]]
    atoms = {"id": np.arange(1, n + 1), "type": np.full(n, GRAIN_TYPE), "diameter": diam,
             "area_density": np.full(n, SAND_DENSITY), "x": np.column_stack([pos, np.zeros(n)]),
             "v": None}
    return n, box, atoms


def make_bed(spec, out, workdir=None):
    """Prepare, settle and write a bed; returns the info dict written to OUT.lmp.

    Raises :class:`BedInputError` for a bad spec or OUT before LAMMPS starts.
    The intermediate files and LAMMPS' log (``log.lammps``) live in
    ``workdir``, by default a hidden folder next to OUT that is removed at
    the end; OUT and OUT.lmp are renamed into place when both are complete.
    """
    out = check_out(out)
    n, box, atoms = _lattice(spec)
    with _work_folder(out, workdir) as work:
        return _settle_bed(spec, out, n, box, atoms, work)


def _settle_bed(spec, out, n, box, atoms, work):
    """Settle a lattice in LAMMPS and write the bed (make_bed's LAMMPS part)."""
    initial = work / "initial.data"
    write_data(initial, box, atoms, title="sandswim bed, initial lattice")
    preset_file = _presets.preset_path(spec.preset)

    lmp = _lammps(work / "log.lammps")
    _scene(lmp, initial, preset_file, lid=False, lid_density=spec.lid_density)
    lmp.command(f"fix drag grains viscous {spec.damp}")
    t_settle = _settle(lmp, n, spec.max_time, lid=False)
    if spec.lid:
        # lower the lid onto the settled grains, then let it compress the bed
        lmp.commands_string(L.deck(L.lid(density=spec.lid_density, damp=spec.damp)))
        t_settle += _settle(lmp, n, spec.max_time, lid=True)
        lid_height = lmp.extract_fix("lid", 0, 1, 0)
        lmp.command("unfix lid")
        lmp.commands_string(L.deck(L.lid(density=spec.lid_density, height=lid_height)))
    # the last stretch with the true dynamics only: no drag anywhere
    lmp.command("unfix drag")
    t_settle += _settle(lmp, n, spec.max_time, lid=spec.lid)
    tag, typ, x, v, r, m = _state(lmp)
    lid_height = lmp.extract_fix("lid", 0, 1, 0) if spec.lid else None
    lid_velocity = lmp.extract_fix("lid", 0, 1, 1) if spec.lid else 0.0
    lmp.close()

    return _finish(out, work, spec.preset, spec.seed, spec.width, tag, typ, x, v, r, lid_height,
                   lid_velocity, spec.lid_density, t_settle, swimmer=None)


def _finish(out, work, preset, seed, width, tag, typ, x, v, r, lid_height, lid_velocity,
            lid_density, t_settle, swimmer):
    """Measure the state, write OUT and OUT.lmp in ``work``, then rename them into place."""
    grains = typ == GRAIN_TYPE
    gg, bottom, lid_ov = overlaps(x[grains], r[grains], width, lid_height)
    surface = lid_height if lid_height is not None else surface_height(x[grains], r[grains],
                                                                       width)
    # the bed's own packing: grains only (a swimmer's disks are not sand)
    phi = float(np.sum(math.pi * r[grains] ** 2)) / (width * surface)
    ytop = max(float(np.max(x[:, 1] + r)), surface) + (2.0 if lid_height is not None else 10.0)
    box = [[0.0, 0.0], [width, ytop]]
    area_density = np.where(grains, SAND_DENSITY, SWIMMER_DENSITY)
    atoms = {"id": tag, "type": typ, "diameter": 2 * r, "area_density": area_density, "x": x,
             "v": v}
    kind = "bulk (settled under the lid)" if lid_height is not None else "free surface"
    comments = [
        f"{kind}: {int(grains.sum())} grains, width {width:g}, preset {preset}, seed {seed}",
        f"packing fraction {phi:.4f} below height {surface:.6g}; "
        f"settled for {t_settle:g} time units",
        f"max overlap: grain-grain {gg:.3g}, bottom wall {bottom:.3g}"
        + (f", lid {lid_ov:.3g}" if lid_ov is not None else ""),
        "made by python -m sandswim.beds (src/python/sandswim/beds.py)",
    ]
    if swimmer:
        comments.append(
            f"swimmer: anterior {swimmer['anterior']} (D- {swimmer['dminus']:g}) and posterior "
            f"{swimmer['posterior']} (D+ {swimmer['dplus']:g}), axis at y {swimmer['y']:.6g}, "
            f"relaxed for {swimmer['relax']:g}")
    work_data = work / out.name
    work_info = work / info_path(out).name
    write_data(work_data, box, atoms, comments, title="sandswim bed")
    info = {
        "bed_preset": preset,
        "bed_seed": float(seed),
        "bed_width": width,
        "bed_ngrains": float(grains.sum()),
        "bed_surface": surface,
        "bed_phi": phi,
        "bed_lid": 1.0 if lid_height is not None else 0.0,
        "bed_lid_height": lid_height if lid_height is not None else 0.0,
        "bed_lid_velocity": lid_velocity,
        "bed_lid_density": lid_density,
        "bed_overlap_grain": gg,
        "bed_overlap_bottom": bottom,
        "bed_overlap_lid": lid_ov if lid_ov is not None else 0.0,
    }
    if swimmer:
        info.update({
            "swimmer_anterior": float(swimmer["anterior"]),
            "swimmer_posterior": float(swimmer["posterior"]),
            "swimmer_dplus": swimmer["dplus"],
            "swimmer_x": swimmer["x"],
            "swimmer_y": swimmer["y"],
            "swimmer_depth": swimmer["depth"],
        })
    _write_info(out, info, comments[:1], path=work_info)
    _commit(work_data, work_info, out)
    return info


# ---------------------------------------------------------------------------
# a swimmer in a bed
# ---------------------------------------------------------------------------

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


def _carve_plan(bed, out, dplus, depth, x, relax_time, max_time, damp, replace_swimmer,
                overwrite_bed, gap=0.0):
    """Check every argument of insert_swimmer and carve the swimmer in (no LAMMPS)."""
    dplus = _number("dplus", dplus)
    shape = _model.StrokeParams.paper(dplus, 1.0)    # D- and L0- from D+ (stroke.h)
    why = shape.problem()
    if why.startswith("dplus "):    # "dplus -4 must be positive": names D+ and its value
        raise BedInputError([], "{dplus}" + why[len("dplus"):])
    if why:    # a shape derived from D+ (D- = D+/2, L0- = 2.5 D-, L0+ = 2 L0-)
        raise BedInputError([("dplus", dplus)], f"gives a stroke the model refuses: {why}")
    depth = _number("depth", depth)
    if x is not None:
        x = _number("x", x)
    relax_time = _number("relax_time", relax_time, nonnegative=True)
    max_time = _number("max_time", max_time, positive=True)
    damp = _number("damp", damp, positive=True)
    out = check_out(out, bed=bed, overwrite_bed=overwrite_bed)
    box, atoms, info = load_bed(bed)
    where = os.fspath(bed)

    # an existing swimmer: refuse, or remove its disks first
    old = atoms["type"] == SWIMMER_TYPE
    if old.any() and not replace_swimmer:
        raise BedInputError([("bed", where)], f"already holds a swimmer: atoms "
                            f"{_atom_list(atoms['id'][old])} (type {SWIMMER_TYPE}, diameters "
                            f"{', '.join(f'{d:g}' for d in atoms['diameter'][old][:6])}); "
                            "{replace_swimmer} removes it first")
    if replace_swimmer and not old.any():
        raise BedInputError([("bed", where)], f"holds no swimmer (no atom of type "
                            f"{SWIMMER_TYPE}) for {{replace_swimmer}} to replace")
    if old.any():
        atoms = {k: (v[~old] if v is not None else None) for k, v in atoms.items()}

    width = box[1][0] - box[0][0]
    lid = info["bed_lid"] > 0.5
    if x is None:
        x = 0.5 * width
    elif not box[0][0] <= x <= box[1][0]:
        raise BedInputError([("x", x)], f"is outside the bed's box, x from "
                            f"{box[0][0]:g} to {box[1][0]:g}")
    dminus, lminus = shape.dminus, shape.lminus
    span = lminus + 0.5 * (dminus + dplus)
    if not span < width:
        raise BedInputError([("dplus", dplus)], f"does not fit across the bed's width "
                            f"{width:g}: the swimmer spans L0- + (D- + D+)/2 = {span:g}")
    surface = info["bed_surface"]
    y = surface - depth
    if y - 0.5 * dplus < 0.0 or y + 0.5 * dplus > surface:
        if dplus > surface:
            raise BedInputError([("dplus", dplus)], f"is larger than the bed is deep (surface "
                                f"{surface:.6g}): no {{depth}} fits the swimmer")
        raise BedInputError([("depth", depth)], f"puts the swimmer of {{dplus}} {dplus:g} "
                            f"outside the bed: the depth of its axis must be between "
                            f"{0.5 * dplus:g} and {surface - 0.5 * dplus:.6g} (surface "
                            f"{surface:.6g})")
    xa = np.array([x + 0.5 * lminus, y, 0.0])
    xp = np.array([x - 0.5 * lminus, y, 0.0])

    # carve: drop every grain that overlaps a disk (periodic in x)
    keep = np.ones(len(atoms["id"]), dtype=bool)
    for centre, d in ((xa, dminus), (xp, dplus)):
        dx = atoms["x"][:, 0] - centre[0]
        dx -= width * np.round(dx / width)
        dist = np.hypot(dx, atoms["x"][:, 1] - centre[1])
        keep &= dist >= 0.5 * d + 0.5 * atoms["diameter"] + gap
    ngrain = int(keep.sum())
    if ngrain == 0:
        raise BedInputError([("dplus", dplus)], "leaves no grain in the bed")
    grains = {k: (v[keep] if v is not None else None) for k, v in atoms.items()}
    grains["id"] = np.arange(1, ngrain + 1)
    anterior, posterior = ngrain + 1, ngrain + 2
    new = {
        "id": np.concatenate([grains["id"], [anterior, posterior]]),
        "type": np.concatenate([np.full(ngrain, GRAIN_TYPE), [SWIMMER_TYPE, SWIMMER_TYPE]]),
        "diameter": np.concatenate([grains["diameter"], [dminus, dplus]]),
        "area_density": np.concatenate([grains["area_density"], [SWIMMER_DENSITY] * 2]),
        "x": np.vstack([grains["x"], xa, xp]),
        "v": np.vstack([grains["v"], np.zeros((2, 3))]),
    }
    return {"out": out, "box": box, "atoms": new, "info": info, "width": width, "lid": lid,
            "dplus": dplus, "dminus": dminus, "ngrain": ngrain, "anterior": anterior,
            "posterior": posterior, "relax_time": relax_time, "max_time": max_time,
            "damp": damp, "removed": int((~keep).sum()), "gap": gap, "x": x, "y": y}


def insert_swimmer(bed, out, dplus, depth, x=None, relax_time=20.0, max_time=400.0, damp=0.5,
                   replace_swimmer=False, overwrite_bed=False, workdir=None, gap=0.0):
    """Carve a swimmer into a settled bed and relax the bed around it.

    The swimmer takes the paper's initial shape (L0-, D-, D+) = (2.5 D-, D+/2,
    D+) along +x: the posterior disk (D+) behind, the anterior disk (D-) ahead,
    their bond midpoint at (x, surface - depth).  Grains overlapping either disk
    are removed.  The bed then settles around the disks, first with the disks
    held in place (not integrated; they touch the bed through the pair style
    with the elastic Hooke law and stiffness kn_swimmer), with a drag ``damp``
    on grains and lid, for at least ``relax_time`` and until at rest; then
    with the disks free under ``fix swimmer`` whose stroke clock never starts
    (so the shape stays (L0-, D-, D+) and the bond holds them), until bed and
    swimmer are at rest together; last without any drag.  The swimmer's axis
    may turn slightly while free; fix swimmer takes the swimming direction
    from the disks' positions when its clock starts.

    A hard-disk bed (``bed_preset edmd``, made by EDMD:
    ``sandswim.crosscheck.settled``) holds no overlaps and has no contact
    preset to relax with: the swimmer is cut in, every grain closer than
    ``gap`` to either disk removed and nothing else moved, so the bed stays
    a valid hard-disk state (checked: no overlap anywhere) with the lid at
    its height, at rest.

    Every argument is checked first (:class:`BedInputError`): a bed that
    already holds a swimmer is refused unless ``replace_swimmer`` (its disks
    are removed first), and OUT may be BED only with ``overwrite_bed``.
    Either way OUT is written first and OUT.lmp last, its completion mark.
    """
    plan = _carve_plan(bed, out, dplus, depth, x, relax_time, max_time, damp, replace_swimmer,
                       overwrite_bed, gap=_number("gap", gap, nonnegative=True))
    with _work_folder(plan["out"], workdir) as work:
        if plan["info"]["bed_preset"] == HARD_DISKS:
            return _cut_swimmer(plan, work)
        return _relax_swimmer(plan, work)


def _cut_swimmer(plan, work):
    """Write a hard-disk bed with the swimmer cut in (insert_swimmer's EDMD-bed part)."""
    info, atoms, lid = plan["info"], plan["atoms"], plan["lid"]
    r = 0.5 * atoms["diameter"]
    worst = max(v for v in overlaps(atoms["x"][:, :2], r, plan["width"],
                                    info["bed_lid_height"] if lid else None) if v is not None)
    if worst > 0.0:
        raise RuntimeError(f"the hard-disk bed {plan['out'].name} with the swimmer cut in overlaps "
                       f"by {worst:.3g}: not a hard-disk state")
    surface = info["bed_lid_height"] if lid else info["bed_surface"]
    swimmer = {"anterior": plan["anterior"], "posterior": plan["posterior"],
               "dplus": plan["dplus"], "dminus": plan["dminus"], "x": plan["x"],
               "y": plan["y"], "depth": surface - plan["y"], "relax": 0.0}
    out = _finish(plan["out"], work, HARD_DISKS, int(info["bed_seed"]), plan["width"],
                  atoms["id"], atoms["type"], atoms["x"], atoms["v"], r,
                  info["bed_lid_height"] if lid else None, 0.0, info["bed_lid_density"], 0.0,
                  swimmer)
    return dict(out, removed=plan["removed"], worst=-worst)


def _relax_swimmer(plan, work):
    """Relax a carved bed in LAMMPS and write it (insert_swimmer's LAMMPS part)."""
    out, info, width, lid = plan["out"], plan["info"], plan["width"], plan["lid"]
    dplus, ngrain, anterior = plan["dplus"], plan["ngrain"], plan["anterior"]
    posterior, relax_time, max_time = plan["posterior"], plan["relax_time"], plan["max_time"]
    damp = plan["damp"]
    carved = work / "carved.data"
    write_data(carved, plan["box"], plan["atoms"], title="sandswim bed, carved")
    preset = info["bed_preset"]
    lmp = _lammps(work / "log.lammps")
    _scene(lmp, carved, _presets.preset_path(preset), lid=lid,
           lid_density=info["bed_lid_density"],
           lid_height=info["bed_lid_height"] if lid else None,
           lid_velocity=info["bed_lid_velocity"] if lid else 0.0, grains="grains")
    dt = lmp.extract_global("dt")
    # relax with a drag on grains and lid, then settle with the true dynamics
    lmp.command(f"fix drag grains viscous {damp}")
    if lid:
        lmp.command("unfix lid")
        lmp.commands_string(L.deck(L.lid(density=info["bed_lid_density"],
                                         height=info["bed_lid_height"], damp=damp)))
    lmp.command(f"run {int(round(relax_time / dt))} post no")
    t = relax_time + _settle(lmp, ngrain, max_time, lid=lid)
    # release the disks: fix swimmer holds the initial shape (its stroke clock
    # never starts) while bed and swimmer find their common force balance
    lmp.command("unfix integrate")
    lmp.commands_string(L.deck(L.elastic_pair(f"* {SWIMMER_TYPE}", cutoff=0.5)))
    lmp.command(f"fix hold swimmer swimmer dplus {dplus!r} period 1.0 kn ${{kn_swimmer}} "
                f"anterior {anterior} start 1.0e30")
    lmp.command(L.integrator()[0])
    t += _settle(lmp, ngrain + 2, max_time, lid=lid)
    lmp.command("unfix drag")
    if lid:
        height = lmp.extract_fix("lid", 0, 1, 0)
        lmp.command("unfix lid")
        lmp.commands_string(L.deck(L.lid(density=info["bed_lid_density"], height=height)))
    t += _settle(lmp, ngrain, max_time, lid=lid)
    tag, typ, xs, v, r, m = _state(lmp)
    lid_height = lmp.extract_fix("lid", 0, 1, 0) if lid else None
    lid_velocity = lmp.extract_fix("lid", 0, 1, 1) if lid else 0.0
    lmp.close()
    # where the relaxed swimmer sits: its bond midpoint (minimum image in x)
    xa, xp = xs[tag == anterior][0], xs[tag == posterior][0]
    gap = xa[0] - xp[0] - width * round((xa[0] - xp[0]) / width)
    mid_x = (xp[0] + 0.5 * gap) % width
    mid_y = 0.5 * (xa[1] + xp[1])
    # depth below the surface as it is now: the lid, or the free surface
    # re-measured after carving and relaxing (grains only)
    grains = typ == GRAIN_TYPE
    surface = lid_height if lid else surface_height(xs[grains], r[grains], width)
    swimmer = {"anterior": anterior, "posterior": posterior, "dplus": dplus,
               "dminus": plan["dminus"], "x": mid_x, "y": mid_y, "depth": surface - mid_y,
               "relax": t}
    return _finish(out, work, preset, int(info["bed_seed"]), width, tag, typ, xs, v, r,
                   lid_height, lid_velocity, info["bed_lid_density"], t, swimmer)


# ---------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------

# the command line's spelling of each argument the checks name
OPTIONS = {"width": "--width", "depth": "--depth", "lid_density": "--lid-density",
           "seed": "--seed", "preset": "--preset", "out": "--out", "bed": "--bed",
           "dplus": "--dplus", "x": "--x", "relax_time": "--relax",
           "replace_swimmer": "--replace-swimmer", "overwrite_bed": "--overwrite-bed"}


class _Parser(argparse.ArgumentParser):
    """argparse, with its mistakes said in one line (and exit status 2)."""

    def error(self, message):
        self.exit(2, f"{PROG}: {message} (see {self.prog} --help)\n")


def _parser():
    parser = _Parser(prog="python -m sandswim.beds",
                     description="Prepare settled 2D beds (LAMMPS data files).",
                     epilog="Exit status: 0 done, 2 a bad option or input file (nothing "
                            "written), 1 a failure while making the bed (LAMMPS' ERROR line "
                            "is printed; nothing written).")
    sub = parser.add_subparsers(dest="action", required=True)
    b = sub.add_parser("bed", help="settle a new bed")
    b.add_argument("--width", type=float, default=BedSpec.width)
    b.add_argument("--depth", type=float, default=BedSpec.depth)
    b.add_argument("--free", action="store_true", help="free surface (no lid)")
    b.add_argument("--preset", default=BedSpec.preset, choices=_presets.ORDER)
    b.add_argument("--seed", type=int, default=BedSpec.seed)
    b.add_argument("--lid-density", type=float, default=LID_LINE_DENSITY)
    b.add_argument("--out", required=True)
    s = sub.add_parser("swimmer", help="carve a swimmer into a bed and relax around it")
    s.add_argument("--bed", required=True)
    s.add_argument("--dplus", type=float, required=True)
    s.add_argument("--depth", type=float, required=True,
                   help="depth of the swimmer's axis below the surface (lid or free surface)")
    s.add_argument("--x", type=float, default=None, help="bond midpoint x (default: mid-box)")
    s.add_argument("--relax", type=float, default=20.0, help="minimum relaxation time")
    s.add_argument("--replace-swimmer", action="store_true",
                   help="remove the bed's swimmer first (without it, a bed that holds a "
                        "swimmer is refused)")
    s.add_argument("--overwrite-bed", action="store_true",
                   help="allow --out to be --bed itself (without it, that is refused)")
    s.add_argument("--out", required=True)
    return parser


def _plan(args):
    """Check every option (no LAMMPS); returns (out, stage, job(work) -> info)."""
    if args.action == "bed":
        spec = BedSpec(width=args.width, depth=args.depth, lid=not args.free,
                       preset=args.preset, seed=args.seed, lid_density=args.lid_density)
        out = check_out(args.out)
        n, box, atoms = _lattice(spec)
        return out, "settling the bed", lambda work: _settle_bed(spec, out, n, box, atoms, work)
    plan = _carve_plan(args.bed, args.out, args.dplus, args.depth, args.x, args.relax,
                       max_time=400.0, damp=0.5, replace_swimmer=args.replace_swimmer,
                       overwrite_bed=args.overwrite_bed)
    return plan["out"], "relaxing the bed around the swimmer", \
        lambda work: _relax_swimmer(plan, work)


def _say(text):
    sys.stderr.write(f"{PROG}: {text}\n")
    sys.stderr.flush()


def _error_line(log):
    """LAMMPS' first ERROR line in its log, or ''."""
    try:
        with open(log, encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.startswith("ERROR"):
                    return line.strip()
    except OSError:
        pass
    return ""


def _child(job, work):
    """The LAMMPS part, in the child process: returns its exit status."""
    try:
        info = job(work)
    except BedInputError as e:
        _say(e.text(OPTIONS))
        return 2
    except (RuntimeError, OSError) as e:    # did not settle, a file not written
        _say(f"{e}; nothing written")
        return 1
    except KeyboardInterrupt:
        _say("interrupted; nothing written")
        return 1
    for k, v in info.items():
        print(f"{k} {v}")
    return 0


def _run_forked(out, stage, job):
    """Run job(work) in a child process and report how it ended.

    An ERROR in LAMMPS (no C++ exceptions in the pinned version) ends the
    process that runs it: the child, whose log this parent then reads.
    """
    work = pathlib.Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    err = work / "stderr.txt"
    try:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                fd = os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC,
                             stat.S_IRUSR | stat.S_IWUSR)
                os.dup2(fd, 2)
                os.close(fd)
                code = _child(job, work)
            except BaseException:
                traceback.print_exc()
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        while True:
            try:
                _, status = os.waitpid(pid, 0)
                break
            except KeyboardInterrupt:
                os.kill(pid, signal.SIGINT)
        code = os.waitstatus_to_exitcode(status)
        said = err.read_text(encoding="utf-8", errors="replace") if err.exists() else ""
        if code == 0:
            sys.stderr.write(said)
            return 0
        lammps_error = _error_line(work / "log.lammps")
        if lammps_error:
            _say(f"LAMMPS stopped while {stage}, nothing written: {lammps_error}")
            return 1
        if code < 0:
            _say(f"{stage} ended by signal {signal.Signals(-code).name}, nothing written")
            sys.stderr.write(said)
            return 1
        sys.stderr.write(said)
        return code
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        out, stage, job = _plan(args)
    except BedInputError as e:
        _say(e.text(OPTIONS))
        return 2
    try:
        return _run_forked(out, stage, job)
    except OSError as e:    # the work folder could not be made
        _say(f"{e}; nothing written")
        return 1


if __name__ == "__main__":
    sys.exit(main())
