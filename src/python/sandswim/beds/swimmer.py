"""A swimmer inserted into a bed (``insert_swimmer``): carved into a DEM bed and
relaxed in LAMMPS, or cut into a hard-disk bed made by EDMD.
"""

import math
import os

import numpy as np

from .. import _model
from .. import lammps_deck as L
from .. import presets as _presets
from .files import (BedInputError, GRAIN_TYPE, HARD_DISKS, SWIMMER_DENSITY, SWIMMER_TYPE,
                    _atom_list, _number, _work_folder, check_out, load_bed, surface_height,
                    write_data)
from .settle import _finish, _lammps, _scene, _settle, _state


def _carve_plan(bed, out, dplus, depth, x, relax_time, max_time, damp, replace_swimmer,
                overwrite_bed, gap=0.0, depth_fraction=None):
    """Check every argument of insert_swimmer and carve the swimmer in (no LAMMPS)."""
    dplus = _number("dplus", dplus)
    shape = _model.StrokeParams.paper(dplus, 1.0)    # D- and L0- from D+ (stroke.h)
    why = shape.problem()
    if why.startswith("dplus "):    # "dplus -4 must be positive": names D+ and its value
        raise BedInputError([], "{dplus}" + why[len("dplus"):])
    if why:    # a shape derived from D+ (D- = D+/2, L0- = 2.5 D-, L0+ = 2 L0-)
        raise BedInputError([("dplus", dplus)], f"gives a stroke the model refuses: {why}")
    if (depth is None) == (depth_fraction is None):
        raise BedInputError([], "give the swimmer's depth as one of {depth} (below the "
                            "surface) or {depth_fraction} (of the bed's depth)" +
                            (", not both" if depth is not None else ""))
    if depth_fraction is not None:
        depth_fraction = _number("depth_fraction", depth_fraction)
        if not 0.0 < depth_fraction < 1.0:
            raise BedInputError([("depth_fraction", depth_fraction)], "is the swimmer's "
                                "depth as a fraction of the bed's depth below its surface, "
                                "in (0, 1)")
    else:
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
    named = [("depth", depth)]
    if depth_fraction is not None:      # the sweep's swimmer_depth: a fraction of the surface
        depth = depth_fraction * surface
        named = [("depth_fraction", depth_fraction)]
    y = surface - depth
    if y - 0.5 * dplus < 0.0 or y + 0.5 * dplus > surface:
        if dplus > surface:
            raise BedInputError([("dplus", dplus)], f"is larger than the bed is deep (surface "
                                f"{surface:.6g}): no {{depth}} fits the swimmer")
        raise BedInputError(named, f"puts the swimmer of {{dplus}} {dplus:g} "
                            f"outside the bed (its axis {depth:.6g} below the surface): "
                            f"the depth of its axis must be between "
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


def insert_swimmer(bed, out, dplus, depth=None, x=None, relax_time=20.0, max_time=400.0,
                   damp=0.5, replace_swimmer=False, overwrite_bed=False, workdir=None, gap=0.0,
                   depth_fraction=None):
    """Carve a swimmer into a settled bed and relax the bed around it.

    The swimmer takes the paper's initial shape (L0-, D-, D+) = (2.5 D-, D+/2,
    D+) along +x: the posterior disk (D+) behind, the anterior disk (D-) ahead,
    their bond midpoint at (x, surface - depth); ``depth_fraction`` instead of
    ``depth`` puts it at that fraction of the bed's depth (``bed_surface``, the
    surface's height above the floor) below the surface, as the sweep's
    ``swimmer_depth`` does.  Grains overlapping either disk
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
    a valid hard-disk state (checked: the disks overlap nothing; the grains'
    overlaps are measured into OUT.lmp as for every bed) with the lid at its
    height, at rest.

    Every argument is checked first (:class:`BedInputError`): a bed that
    already holds a swimmer is refused unless ``replace_swimmer`` (its disks
    are removed first), and OUT may be BED only with ``overwrite_bed``.
    Either way OUT is written first and OUT.lmp last, its completion mark.
    """
    plan = _carve_plan(bed, out, dplus, depth, x, relax_time, max_time, damp, replace_swimmer,
                       overwrite_bed, gap=_number("gap", gap, nonnegative=True),
                       depth_fraction=depth_fraction)
    with _work_folder(plan["out"], workdir) as work:
        if plan["info"]["bed_preset"] == HARD_DISKS:
            return _cut_swimmer(plan, work)
        return _relax_swimmer(plan, work)


def _cut_swimmer(plan, work):
    """Write a hard-disk bed with the swimmer cut in (insert_swimmer's EDMD-bed part)."""
    info, atoms, lid = plan["info"], plan["atoms"], plan["lid"]
    r = 0.5 * atoms["diameter"]
    # the grains were a hard-disk state and only lost grains: what can overlap
    # now are the two disks (with a grain, each other, the floor or the lid)
    x, width = atoms["x"][:, :2], plan["width"]
    worst = -math.inf
    for i in np.flatnonzero(atoms["type"] == SWIMMER_TYPE):
        others = np.arange(len(r)) != i
        dx = x[others, 0] - x[i, 0]
        dx -= width * np.round(dx / width)
        worst = max(worst, float(np.max(r[others] + r[i] - np.hypot(dx, x[others, 1] - x[i, 1]))),
                    r[i] - x[i, 1])
        if lid:
            worst = max(worst, x[i, 1] + r[i] - info["bed_lid_height"])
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
