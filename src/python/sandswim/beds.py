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
"""

import argparse
import dataclasses
import math
import pathlib
import sys

import numpy as np

from . import _model
from . import datafile as _datafile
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


def _lammps():
    from . import _lammps as loader
    return loader.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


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
    for ln in pathlib.Path(path).read_text().splitlines():
        parts = ln.split()
        if len(parts) == 4 and parts[0] == "variable":
            try:
                out[parts[1]] = float(parts[3])
            except ValueError:
                out[parts[1]] = parts[3]
    return out


def info_path(data_path):
    return pathlib.Path(str(data_path) + ".lmp")


def _write_info(data_path, values, comments):
    lines = [f"# {c}" for c in comments]
    lines.append(f"# the numbers of bed {pathlib.Path(data_path).name}: include after read_data")
    for k, v in values.items():
        style = "string" if isinstance(v, str) else "equal"
        lines.append(f"variable {k} {style} {v if isinstance(v, str) else repr(float(v))}")
    info_path(data_path).write_text("\n".join(lines) + "\n")


# ---------------------------------------------------------------------------
# measurements on a state
# ---------------------------------------------------------------------------

def overlaps(x, r, width, lid_height=None):
    """Largest grain-grain, bottom-wall and lid overlaps (brute force, periodic x)."""
    n = len(r)
    order = np.argsort(x[:, 0])
    xs, rs = x[order], r[order]
    worst = 0.0
    for i in range(n):
        dx = xs[:, 0] - xs[i, 0]
        dx -= width * np.round(dx / width)
        near = np.abs(dx) < 2 * DMAX + 10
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
    lmp.commands_string(f"""
        dimension 2
        units lj
        atom_style sphere
        atom_modify map array
        boundary p fm p
        comm_modify vel yes
        read_data {data}
        include {preset_file}
        group grains type {GRAIN_TYPE}
        group swimmer type {SWIMMER_TYPE}
        compute bedke grains ke
        pair_style granular
        pair_coeff * * hooke ${{kn_grain}} ${{tsuji_grain}} damping tsuji tangential linear_nohistory 0 0
        pair_coeff * {SWIMMER_TYPE} hooke ${{kn_swimmer}} 0.0 damping velocity tangential linear_nohistory 0 0
        neighbor 0.3 bin
        neigh_modify every 1 delay 0 check yes
        fix integrate {grains} nve/sphere disc
        fix twod all enforce2d
        fix gravity all gravity {GRAVITY} vector 0 -1 0
        fix bottom all wall/gran granular hooke ${{kn_wall}} 0.0 damping velocity tangential linear_nohistory 0 0 yplane 0.0 NULL
        timestep ${{dt_preset}}
    """)
    if lid:
        h = f" height {lid_height!r} velocity {lid_velocity!r}" if lid_height is not None else ""
        lmp.command(f"fix lid all wall/lid kn ${{kn_wall}} density {lid_density}{h}")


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


def make_bed(spec, out):
    """Prepare, settle and write a bed; returns the info dict written to OUT.lmp."""
    out = pathlib.Path(out)
    rng = np.random.default_rng(spec.seed)
    # mean disk area: pi/4 <d^2>, d uniform on [DMIN, DMAX]
    area_per_grain = math.pi / 4.0 * (_PAPER["GRAIN_DIAMETER"] ** 2 + (DMAX - DMIN) ** 2 / 12.0)
    n = int(round(PACKING_GUESS * spec.width * spec.depth / area_per_grain))
    ncol = int(spec.width // SPACING)
    if ncol < 2:
        raise ValueError(f"width {spec.width} holds fewer than 2 grains across")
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
    work = out.with_suffix(out.suffix + ".initial")
    write_data(work, box, atoms, title="sandswim bed, initial lattice")
    preset_file = _presets.preset_path(spec.preset)

    lmp = _lammps()
    _scene(lmp, work, preset_file, lid=False, lid_density=spec.lid_density)
    lmp.command(f"fix drag grains viscous {spec.damp}")
    t_settle = _settle(lmp, n, spec.max_time, lid=False)
    if spec.lid:
        # lower the lid onto the settled grains, then let it compress the bed
        lmp.command(f"fix lid all wall/lid kn ${{kn_wall}} density {spec.lid_density} "
                    f"damp {spec.damp}")
        t_settle += _settle(lmp, n, spec.max_time, lid=True)
        lid_height = lmp.extract_fix("lid", 0, 1, 0)
        lmp.command("unfix lid")
        lmp.command(f"fix lid all wall/lid kn ${{kn_wall}} density {spec.lid_density} "
                    f"height {lid_height!r}")
    # the last stretch with the true dynamics only: no drag anywhere
    lmp.command("unfix drag")
    t_settle += _settle(lmp, n, spec.max_time, lid=spec.lid)
    tag, typ, x, v, r, m = _state(lmp)
    lid_height = lmp.extract_fix("lid", 0, 1, 0) if spec.lid else None
    lid_velocity = lmp.extract_fix("lid", 0, 1, 1) if spec.lid else 0.0
    lmp.close()
    work.unlink()

    return _finish(out, spec.preset, spec.seed, spec.width, tag, typ, x, v, r, lid_height,
                   lid_velocity, spec.lid_density, t_settle, swimmer=None)


def _finish(out, preset, seed, width, tag, typ, x, v, r, lid_height, lid_velocity, lid_density,
            t_settle, swimmer):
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
    write_data(out, box, atoms, comments, title="sandswim bed")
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
    _write_info(out, info, comments[:1])
    return info


def insert_swimmer(bed, out, dplus, depth, x=None, relax_time=20.0, max_time=400.0, damp=0.5):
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
    """
    bed = pathlib.Path(bed)
    out = pathlib.Path(out)
    box, atoms, _ = read_data(bed)
    info = read_info(info_path(bed))
    width = box[1][0] - box[0][0]
    lid = info["bed_lid"] > 0.5
    if x is None:
        x = 0.5 * width
    shape = _model.StrokeParams.paper(dplus, 1.0)    # D- and L0- from D+ (stroke.h)
    dminus, lminus = shape.dminus, shape.lminus
    y = info["bed_surface"] - depth
    if y - 0.5 * dplus < 0.0 or y + 0.5 * dplus > info["bed_surface"]:
        raise ValueError(f"swimmer of D+ {dplus} at depth {depth} does not fit in the bed "
                         f"(surface {info['bed_surface']:.3f})")
    xa = np.array([x + 0.5 * lminus, y, 0.0])
    xp = np.array([x - 0.5 * lminus, y, 0.0])

    # carve: drop every grain that overlaps a disk (periodic in x)
    keep = np.ones(len(atoms["id"]), dtype=bool)
    for centre, d in ((xa, dminus), (xp, dplus)):
        dx = atoms["x"][:, 0] - centre[0]
        dx -= width * np.round(dx / width)
        dist = np.hypot(dx, atoms["x"][:, 1] - centre[1])
        keep &= dist >= 0.5 * d + 0.5 * atoms["diameter"]
    ngrain = int(keep.sum())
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
    work = out.with_suffix(out.suffix + ".carved")
    write_data(work, box, new, title="sandswim bed, carved")
    preset = info["bed_preset"]
    lmp = _lammps()
    _scene(lmp, work, _presets.preset_path(preset), lid=lid, lid_density=info["bed_lid_density"],
           lid_height=info["bed_lid_height"] if lid else None,
           lid_velocity=info["bed_lid_velocity"] if lid else 0.0, grains="grains")
    dt = lmp.extract_global("dt")
    # relax with a drag on grains and lid, then settle with the true dynamics
    lmp.command(f"fix drag grains viscous {damp}")
    if lid:
        lmp.command("unfix lid")
        lmp.command(f"fix lid all wall/lid kn ${{kn_wall}} density {info['bed_lid_density']} "
                    f"height {info['bed_lid_height']!r} damp {damp}")
    lmp.command(f"run {int(round(relax_time / dt))} post no")
    t = relax_time + _settle(lmp, ngrain, max_time, lid=lid)
    # release the disks: fix swimmer holds the initial shape (its stroke clock
    # never starts) while bed and swimmer find their common force balance
    lmp.command("unfix integrate")
    lmp.command("pair_coeff * 2 hooke ${kn_swimmer} 0.0 damping velocity "
                "tangential linear_nohistory 0 0 cutoff 0.5")
    lmp.command(f"fix hold swimmer swimmer dplus {dplus!r} period 1.0 kn ${{kn_swimmer}} "
                f"anterior {anterior} start 1.0e30")
    lmp.command("fix integrate all nve/sphere disc")
    t += _settle(lmp, ngrain + 2, max_time, lid=lid)
    lmp.command("unfix drag")
    if lid:
        height = lmp.extract_fix("lid", 0, 1, 0)
        lmp.command("unfix lid")
        lmp.command(f"fix lid all wall/lid kn ${{kn_wall}} density {info['bed_lid_density']} "
                    f"height {height!r}")
    t += _settle(lmp, ngrain, max_time, lid=lid)
    tag, typ, xs, v, r, m = _state(lmp)
    lid_height = lmp.extract_fix("lid", 0, 1, 0) if lid else None
    lid_velocity = lmp.extract_fix("lid", 0, 1, 1) if lid else 0.0
    lmp.close()
    work.unlink()
    # where the relaxed swimmer sits: its bond midpoint (minimum image in x)
    xa, xp = xs[tag == anterior][0], xs[tag == posterior][0]
    gap = xa[0] - xp[0] - width * round((xa[0] - xp[0]) / width)
    mid_x = (xp[0] + 0.5 * gap) % width
    mid_y = 0.5 * (xa[1] + xp[1])
    # depth below the surface as it is now: the lid, or the free surface
    # re-measured after carving and relaxing (grains only)
    grains = typ == GRAIN_TYPE
    surface = lid_height if lid else surface_height(xs[grains], r[grains], width)
    swimmer = {"anterior": anterior, "posterior": posterior, "dplus": dplus, "dminus": dminus,
               "x": mid_x, "y": mid_y, "depth": surface - mid_y, "relax": t}
    return _finish(out, preset, int(info["bed_seed"]), width, tag, typ, xs, v, r, lid_height,
                   lid_velocity, info["bed_lid_density"], t, swimmer)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m sandswim.beds",
                                     description="Prepare settled 2D beds (LAMMPS data files).")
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
    s.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    if args.action == "bed":
        info = make_bed(BedSpec(width=args.width, depth=args.depth, lid=not args.free,
                                preset=args.preset, seed=args.seed,
                                lid_density=args.lid_density), args.out)
    else:
        info = insert_swimmer(args.bed, args.out, args.dplus, args.depth, x=args.x,
                              relax_time=args.relax)
    for k, v in info.items():
        print(f"{k} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
