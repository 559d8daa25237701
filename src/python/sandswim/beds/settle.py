"""Settling a bed in LAMMPS: the seeded lattice, the preset's contact law, gravity,
the floor and the lid (the one deck writer's pieces), settled until at rest,
and the bed written (``make_bed``).
"""

import dataclasses
import math
import os

import numpy as np

from .. import _model
from .. import lammps_deck as L
from .. import presets as _presets
from .files import (BedInputError, DMAX, DMIN, GRAIN_TYPE, GRAVITY, LID_LINE_DENSITY, MAX_GRAINS,
                    PACKING_GUESS, SAND_DENSITY, SETTLED_KE, SPACING, SWIMMER_DENSITY, SWIMMER_TYPE,
                    _PAPER, _commit, _number, _work_folder, _write_info, check_out, info_path,
                    overlaps, surface_height, write_data)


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


def _lammps(log=None):
    """A LAMMPS instance with the sandswim styles, quiet, logging to ``log``."""
    from .. import _lammps as loader
    return loader.lammps(cmdargs=["-log", os.fspath(log) if log else "none", "-screen", "none",
                                  "-nocite"])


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


def check_size(spec):
    """Refuse a BedSpec that cannot make a bed, its size included (at least 2
    grains across, 1 to MAX_GRAINS grains); returns (grains, lattice columns).
    The sweep checks each case's beds with it when it loads a profile."""
    check_spec(spec)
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
    return n, ncol


def _lattice(spec):
    """The seeded initial lattice of a bed: (n, box, atoms); checks the spec."""
    n, ncol = check_size(spec)
    rng = np.random.default_rng(spec.seed)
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
        "made by python -m sandswim.beds (src/python/sandswim/beds/)",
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
