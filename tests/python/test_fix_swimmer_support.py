"""Shared scenes and brute-force checks for the fix swimmer tests.

No tests here: the test_fix_swimmer_*.py modules import these helpers.
Every scene is built in the input itself (lattice + random diameters with a
fixed seed), small enough to run in seconds.
"""

import math

import numpy as np

import conftest
from sandswim import _model

# fix swimmer's global vector: f_ID[n] is SWIMMER_OUTPUTS[n - 1], the model's one
# table of output names (src/model/outputs.h)
V = {name: i for i, name in enumerate(_model.SWIMMER_OUTPUTS)}
SIZE_VECTOR = len(V)
# outputs that are physics (the last element, the fix's wall time, is a diagnostic)
PHYSICS = [i for name, i in V.items() if name != "time_spent"]


def bed_script(dim=2, box=24.0, spacing=1.0, dmin=0.9, dmax=1.0, seed=12345, dplus=4.0,
               period=0.5, swimmer="", kn=1.0e4, grain_damp=0.0, dt=1.0e-3, centre=None,
               axis=0, fixid="sw", swimmers=None, hole=0.6, grains=True, commands="",
               separation=None):
    """LAMMPS input for a periodic bed of grains around one (or more) swimmers.

    The grains sit on a square (2D) or simple cubic (3D) lattice of the given
    spacing with diameters on [dmin, dmax] from a seeded hash of the position; grains within
    ``hole`` of a disk's initial surface are removed.  Swimmer disks are atom
    type 2, excluded from the bed's pair style by the fix; their pair cutoff
    is set small so the bins stay the bed's.  Grain-grain: pair granular hooke,
    frictionless, ``grain_damp`` = 0 is elastic.

    ``swimmers`` is a list of (fixid, centre, axis, extra keywords); by default
    one swimmer ``fixid`` at ``centre`` along ``axis``.  ``commands`` are
    appended last (e.g. a velocity command).  The disks start ``separation``
    apart (default L0- = 2.5 D-), the anterior towards +axis.
    """
    if centre is None:
        centre = [0.5 * box] * 3
    if swimmers is None:
        swimmers = [(fixid, centre, axis, swimmer)]
    dminus = dplus / 2.0
    lminus = 2.5 * dminus if separation is None else separation
    zlo, zhi = (-0.5, 0.5) if dim == 2 else (0.0, box)
    lines = [
        "units lj",
        f"dimension {dim}",
        "atom_style sphere",
        "atom_modify map array",
        "boundary p p p",
        "comm_modify vel yes",
        f"region box block 0 {box} 0 {box} {zlo} {zhi} units box",
        "create_box 2 box",
    ]
    if grains:
        # commensurate with the periodic box, so no grain overlaps its neighbour's image
        spacing = box / round(box / spacing)
        if dim == 2:
            lines.append(f"lattice sq {1.0 / spacing ** 2:.17g}")
        else:
            lines.append(f"lattice sc {1.0 / spacing ** 3:.17g}")
        lines += [
            "create_atoms 1 box",
            # a hash of the lattice position (not random(), whose stream depends on the
            # rank count, nor the atom ID, which create_atoms assigns by rank): the same
            # bed on 1, 2 or 4 ranks; the fractional part of sin(.)*43758.5 is a
            # deterministic, close to uniform number in [0, 1)
            f"variable hash atom abs(sin(12.9898*x+78.233*y+37.719*z+{seed}.0)*43758.5453)",
            f"variable dgrain atom {dmin}+{dmax - dmin}*(v_hash-floor(v_hash))",
            "set type 1 diameter v_dgrain",
            "set type 1 density/disc 1.0" if dim == 2 else "set type 1 density 1.0",
        ]
    lines.append("variable ngrain equal $(count(all))")
    if grains:
        lines.append("group grains type 1")
    holes = []
    for k, (fid, c, ax, extra) in enumerate(swimmers):
        e = [0.0, 0.0, 0.0]
        e[ax] = 1.0
        xa = [c[i] + 0.5 * lminus * e[i] for i in range(3)]
        xp = [c[i] - 0.5 * lminus * e[i] for i in range(3)]
        if dim == 2:
            xa[2] = xp[2] = 0.0
        lines.append(f"create_atoms 2 single {xa[0]} {xa[1]} {xa[2]} units box remap yes")
        lines.append(f"create_atoms 2 single {xp[0]} {xp[1]} {xp[2]} units box remap yes")
        lines.append(f"group g_{fid} id $(v_ngrain+{2 * k + 1}) $(v_ngrain+{2 * k + 2})")
        holes += [(xa, dminus), (xp, dplus)]
    if grains:
        # every periodic image of a hole that reaches into the box
        n = 0
        shifts = [-box, 0.0, box]
        for pos, d in holes:
            rh = 0.5 * d + hole
            for sx in shifts:
                for sy in shifts:
                    for sz in (shifts if dim == 3 else [0.0]):
                        c = [pos[0] + sx, pos[1] + sy, pos[2] + sz]
                        if any(c[k] + rh < 0.0 or c[k] - rh > box for k in range(dim)):
                            continue
                        if dim == 2:
                            lines.append(f"region hole{n} cylinder z {c[0]} {c[1]} {rh} "
                                         f"{zlo} {zhi} units box")
                        else:
                            lines.append(f"region hole{n} sphere {c[0]} {c[1]} {c[2]} {rh} "
                                         "units box")
                        lines += [f"group inhole region hole{n}",
                                  "group delg intersect inhole grains",
                                  "delete_atoms group delg", "group inhole delete",
                                  "group delg delete"]
                        n += 1
    lines += [
        "set type 2 diameter 1.0",
        "set type 2 density/disc 0.68" if dim == 2 else "set type 2 density 0.68",
        "pair_style granular",
        f"pair_coeff * * hooke {kn} {grain_damp} tangential linear_nohistory 0 0",
        f"pair_coeff * 2 hooke {kn} {grain_damp} tangential linear_nohistory 0 0 "
        f"cutoff {dmax}",
        "neighbor 0.3 bin",
        "neigh_modify every 1 delay 0 check yes",
    ]
    for k, (fid, c, ax, extra) in enumerate(swimmers):
        # the scene's dplus, period and kn unless the extra keywords give their
        # own (a keyword given twice is an error)
        given = extra.split()[::2]
        base = " ".join(f"{k} {v}" for k, v in (("dplus", dplus), ("period", period), ("kn", kn))
                        if k not in given)
        lines.append(f"fix {fid} g_{fid} swimmer {base} {extra}")
    lines += [
        "fix nve all nve/sphere" + (" disc" if dim == 2 else ""),
    ]
    if dim == 2:
        lines.append("fix twod all enforce2d")
    lines += [f"timestep {dt}", "thermo 0", commands]
    return "\n".join(lines) + "\n"


def phase_a_held(steps, group="g_sw"):
    """Commands that run phase A of the first stroke (``steps`` steps of T) with
    the disks held at rest, so that the next run starts at phase B with the
    disks where they stand: what ``start -T`` did before a start before the
    first run was refused.  Grains created after these commands never see
    phase A; the bond's natural length reaches L0+ at the end of phase A, so
    with the disks L0+ apart it then pulls with no tension."""
    return (f"fix hold_phase_a {group} setforce 0.0 0.0 0.0\n"
            f"velocity {group} set 0.0 0.0 0.0\n"
            f"run {steps} post no\n"
            "unfix hold_phase_a\n")


def make_lammps():
    """An in-process LAMMPS with the sandswim styles, quiet."""
    import sandswim
    return sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def fix_vector(lmp, fixid="sw"):
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    return np.array([lmp.extract_fix(fixid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, i)
                     for i in range(SIZE_VECTOR)])


def atoms(lmp):
    """Copies of the per-atom arrays of a single-rank run, sorted by ID."""
    n = lmp.extract_global("nlocal")
    tag = np.array(lmp.numpy.extract_atom("id", nelem=n)).copy()
    order = np.argsort(tag)
    out = {"id": tag[order]}
    for name in ("x", "v"):
        out[name] = np.array(lmp.numpy.extract_atom(name, nelem=n, dim=3))[order].copy()
    for name in ("radius", "rmass", "type"):
        out[name] = np.array(lmp.numpy.extract_atom(name, nelem=n))[order].copy()
    return out


def box_lengths(lmp):
    boxlo, boxhi = lmp.extract_box()[:2]
    return np.array(boxhi) - np.array(boxlo)


def min_image(d, prd, dim):
    d = d.copy()
    for k in range(dim):
        d[..., k] -= prd[k] * np.round(d[..., k] / prd[k])
    if dim == 2:
        d[..., 2] = 0.0
    return d


def grain_pair_energy(a, prd, dim, kn, skip_types=(2,)):
    """Elastic Hooke energy 0.5 kn delta^2 of every overlapping grain pair (brute force)."""
    mask = ~np.isin(a["type"], skip_types)
    x = a["x"][mask]
    r = a["radius"][mask]
    energy = 0.0
    for i in range(len(x) - 1):
        d = min_image(x[i + 1:] - x[i], prd, dim)
        dist = np.sqrt((d * d).sum(axis=1))
        delta = r[i] + r[i + 1:] - dist
        delta = delta[delta > 0.0]
        energy += 0.5 * kn * float((delta * delta).sum())
    return energy


def disk_contacts(a, disk_ids, prd, dim, kn, exclude_ids=()):
    """Brute-force contacts of the given disks with every finite-size atom outside
    ``exclude_ids``: (count, 0.5 kn sum delta^2)."""
    ids = a["id"]
    other = ~np.isin(ids, list(exclude_ids) + list(disk_ids)) & (a["radius"] > 0.0)
    count, energy = 0, 0.0
    for tid in disk_ids:
        i = int(np.nonzero(ids == tid)[0][0])
        d = min_image(a["x"][other] - a["x"][i], prd, dim)
        dist = np.sqrt((d * d).sum(axis=1))
        delta = a["radius"][i] + a["radius"][other] - dist
        delta = delta[delta > 0.0]
        count += len(delta)
        energy += 0.5 * kn * float((delta * delta).sum())
    return count, energy


def kinetic_energy(a):
    return 0.5 * float((a["rmass"][:, None] * a["v"] ** 2).sum())


def run_quiet(lmp, nsteps):
    lmp.command(f"run {nsteps} pre no post no")


def piecewise_linear_response(t, jumps, omega):
    """Deviation L - L0 of an undamped spring driven by a piecewise-linear L0(t):
    e'' + omega^2 e = -L0'' with e(0) = e'(0) = 0; ``jumps`` is a list of
    (time, rate change) of dL0/dt."""
    e = 0.0
    for tk, du in jumps:
        if t > tk:
            e -= du / omega * math.sin(omega * (t - tk))
    return e


__all__ = ["V", "SIZE_VECTOR", "PHYSICS", "bed_script", "make_lammps", "fix_vector", "atoms",
           "box_lengths", "min_image", "grain_pair_energy", "disk_contacts", "kinetic_energy",
           "run_quiet", "piecewise_linear_response", "conftest"]
