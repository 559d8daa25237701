#!/usr/bin/python3
"""The beds of the benchmarks: made once with the bed tool, cached, never committed.

Every bed is made by ``python -m sandswim.beds`` (``docs/beds.md``) into
``~/.cache/sandswim/beds/`` (``SANDSWIM_BED_CACHE`` overrides it), except
the wide ones, which are copies of a narrower bed side by side in x
(:func:`tile`): the beds are periodic in x, so a settled bed of width w
repeated k times is a settled bed of width k w, force for force the same
state (every grain near a seam sees the same neighbours as across the
periodic boundary of the tile), and costs no CPU to settle.  The swimmer is
then carved into the wide bed by the bed tool (``swimmer``), which relaxes
the whole bed around it.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_beds.py [NAME ...]   # make what is missing
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_beds.py --list

Beds (NAME: recipe):
  w24_d80_bed   bed 24 x 80, medium preset, seed 1, FIXED settling (below)   (1,941 grains)
  w48_d80_bed   w24_d80_bed tiled twice                            (3,882 grains)
  w48_d80_D6    swimmer D+ = 6 at depth 40 in w48_d80_bed, FIXED relaxation (bench_cost_size: deep)
  w240_d80_bed  w24_d80_bed tiled 10 times in x                    (19,410 grains)
  w240_d80_D20  swimmer D+ = 20 at depth 40 in w240_d80_bed, FIXED relaxation
                                                                   (the MPI bench's ~20k bed)
  w48_d24_bed   bed 48 x 24, medium, seed 1 (examples/bulk's recipe; 1,165 grains)
  w96_d24_bed   w48_d24_bed tiled twice;      w96_d24_D6   D+ = 6 at depth 12 (wide)
  w48_d48_bed   bed 48 x 48, medium, seed 1;  w48_d48_D6   D+ = 6 at depth 24
  w96_d48_bed   w48_d48_bed tiled twice;      w96_d48_D6   D+ = 6 at depth 24
The examples' own bed (examples/bulk/data.bulk: 48 wide, 1,108 grains, D+ = 6
at depth 12) is the smallest size of bench_cost_size.py.

FIXED settling (w24_d80_bed): the bed tool's lattice and its three settling
steps (fall with drag, the lid with drag, no drag), each a fixed
FIXED_SETTLE run instead of until at rest (the bed tool's 48 x 80 bed had
not come to rest after 63 time units, 35 minutes on the loaded machine).
The FIXED relaxation (w240_d80_D20, w48_d80_D6): the bed tool carves the swimmer in
and relaxes the bed around it with its own steps (disks held, drag; disks
released under fix swimmer with its clock stopped, drag; no drag), but each
step runs a fixed FIXED_RELAX time units instead of until the bed is at
rest: the bed tool's run to rest costs about 20 CPU minutes at 20k grains
(about 100 time units), more than a timing bed needs.  The bed is dense and
near rest (its remaining kinetic energy is in the .lmp's comment); the MPI
bench needs the grains' contacts, not a force balance to 1e-6.
"""

import argparse
import os
import pathlib
import subprocess
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
CACHE = pathlib.Path(os.environ.get("SANDSWIM_BED_CACHE",
                                    os.path.expanduser("~/.cache/sandswim/beds")))
PREFIX = "bench_"

# name -> ("bed" | "bed_fixed", width, depth, seed) | ("tile", source, copies)
#         | ("swimmer" | "swimmer_fixed", bed, dplus, depth)
RECIPES = {
    "w24_d80_bed": ("bed_fixed", 24, 80, 1),
    "w48_d80_bed": ("tile", "w24_d80_bed", 2),
    "w48_d80_D6": ("swimmer_fixed", "w48_d80_bed", 6, 40),
    "w240_d80_bed": ("tile", "w24_d80_bed", 10),
    "w240_d80_D20": ("swimmer_fixed", "w240_d80_bed", 20, 40),
    "w48_d24_bed": ("bed", 48, 24, 1),
    "w96_d24_bed": ("tile", "w48_d24_bed", 2),
    "w96_d24_D6": ("swimmer", "w96_d24_bed", 6, 12),
    "w48_d48_bed": ("bed", 48, 48, 1),
    "w48_d48_D6": ("swimmer", "w48_d48_bed", 6, 24),
    "w96_d48_bed": ("tile", "w48_d48_bed", 2),
    "w96_d48_D6": ("swimmer", "w96_d48_bed", 6, 24),
}
# the swimmer's relaxation (the bed tool's --relax, its minimum; it runs on until at rest)
RELAX = 10.0
# swimmer_fixed: time units of each of the bed tool's three relaxation steps
FIXED_RELAX = 2.0
# bed_fixed: time units of the bed tool's three settling steps (fall with drag,
# the lid with drag, no drag)
FIXED_SETTLE = (40.0, 10.0, 5.0)


def path(name):
    """The cached data file of a bed (its numbers are PATH.lmp)."""
    return CACHE / f"{PREFIX}{name}.data"


def ready(name):
    """A bed is complete when its data file and its .lmp (written last) both exist."""
    p = path(name)
    return p.exists() and pathlib.Path(str(p) + ".lmp").exists()


def tile(src, out, copies):
    """Write the bed ``src`` repeated ``copies`` times along x (periodic) to ``out``.

    IDs are renumbered tile by tile; the lid keeps its height, velocity and
    line density (its mass grows with the width).  Refuses a bed with a
    swimmer (it would be copied too).
    """
    from sandswim import beds
    box, atoms, comments = beds.read_data(src)
    info = beds.read_info(beds.info_path(src))
    if np.any(atoms["type"] != beds.GRAIN_TYPE):
        raise SystemExit(f"bench_beds: tile: {src} holds a swimmer; tile a bed of grains only")
    (xlo, ylo), (xhi, yhi) = box
    width = xhi - xlo
    n = len(atoms["id"])
    shift = np.repeat(np.arange(copies) * width, n)
    x = np.tile(atoms["x"], (copies, 1))
    x[:, 0] += shift
    tiled = {"id": np.arange(1, copies * n + 1), "type": np.tile(atoms["type"], copies),
             "diameter": np.tile(atoms["diameter"], copies),
             "area_density": np.tile(atoms["area_density"], copies), "x": x,
             "v": np.tile(atoms["v"], (copies, 1))}
    new_box = [[xlo, ylo], [xlo + copies * width, yhi]]
    note = (f"bench_beds.py: {pathlib.Path(src).name} ({n} grains, width {width:g}) tiled "
            f"{copies} times in x: {copies * n} grains, width {copies * width:g}")
    tmp = pathlib.Path(str(out) + ".tmp")
    beds.write_data(tmp, new_box, tiled, [note, *comments])
    info["bed_width"] = copies * width
    info["bed_ngrains"] = float(copies * n)
    tmp_info = pathlib.Path(str(out) + ".lmp.tmp")
    beds._write_info(out, info, [note], path=tmp_info)
    os.replace(tmp, out)
    os.replace(tmp_info, str(out) + ".lmp")
    return copies * n


def make(name, nice=10):
    """Make bed ``name`` (and what it is made from) unless it is cached."""
    if ready(name):
        return path(name)
    recipe = RECIPES[name]
    CACHE.mkdir(parents=True, exist_ok=True)
    py = [sys.executable, "-m", "sandswim.beds"]
    if recipe[0] == "bed":
        _, width, depth, seed = recipe
        cmd = py + ["bed", "--width", str(width), "--depth", str(depth), "--preset", "medium",
                    "--seed", str(seed), "--out", str(path(name))]
    elif recipe[0] == "tile":
        _, src, copies = recipe
        make(src, nice)
        n = tile(path(src), path(name), copies)
        print(f"bench_beds: {name}: {n} grains (tiled)", flush=True)
        return path(name)
    elif recipe[0] == "bed_fixed":
        _, width, depth, seed = recipe
        cmd = [sys.executable, str(pathlib.Path(__file__).resolve()), "--fixed-settle",
               str(width), str(depth), str(seed), str(path(name))]
    elif recipe[0] == "swimmer_fixed":
        _, bed, dplus, depth = recipe
        make(bed, nice)
        cmd = [sys.executable, str(pathlib.Path(__file__).resolve()), "--fixed-relax",
               str(path(bed)), str(path(name)), str(dplus), str(depth)]
    else:
        _, bed, dplus, depth = recipe
        make(bed, nice)
        cmd = py + ["swimmer", "--bed", str(path(bed)), "--dplus", str(dplus), "--depth",
                    str(depth), "--relax", str(RELAX), "--out", str(path(name))]
    print(f"bench_beds: {name}: {' '.join(cmd[1:])}", flush=True)
    env = dict(os.environ)
    env.setdefault("PYTHONPATH", str(ROOT / "build" / "python"))
    # to niceness ``nice`` (not more when this process is already niced)
    more = max(0, nice - os.nice(0))
    out = subprocess.run(["nice", "-n", str(more), *cmd], env=env, capture_output=True,
                         text=True)
    if out.returncode != 0:
        raise SystemExit(f"bench_beds: {name}: the bed tool failed ({out.returncode}): "
                         f"{out.stderr.strip()}")
    print(out.stdout.strip(), flush=True)
    return path(name)


def fixed_settle(width, depth, seed, out):
    """The bed tool's bed (lattice, fall, lid, no drag) with each step a fixed FIXED_SETTLE run."""
    from sandswim import beds
    ke, times = [], list(FIXED_SETTLE)

    def settle_fixed(lmp, ngrains, max_time, lid, chunk=1.0, quiet_chunks=2):
        dt = lmp.extract_global("dt")
        t = times.pop(0)
        lmp.command(f"run {int(round(t / dt))} post no")
        ke.append(lmp.extract_compute("bedke", 0, 0) / ngrains)
        return t

    beds.settle._settle = settle_fixed       # (the settling module's own reference)
    spec = beds.BedSpec(width=width, depth=depth, lid=True, preset="medium", seed=seed)
    out = beds.check_out(out)
    n, box, atoms = beds._lattice(spec)
    with beds._work_folder(out, None) as work:
        info = beds._settle_bed(spec, out, n, box, atoms, work)
    wrap_x(out)
    _note(out, f"each settling step fixed, {', '.join(f'{t:g}' for t in FIXED_SETTLE)} time "
               "units (not to rest)", ke)
    print(f"bench_beds: {out}: {int(info['bed_ngrains'])} grains, lid {info['bed_lid_height']:.5g}, "
          f"phi {info['bed_phi']:.4f}; kinetic energy per grain {', '.join(f'{k:.3g}' for k in ke)}")
    return 0


def wrap_x(path):
    """Put every atom's x back into the periodic box [xlo, xhi) (rewrites the data file).

    LAMMPS wraps atoms only when it reneighbors, so a bed taken from a run
    that still moves (the FIXED steps) can hold an atom just past xhi, which
    the EDMD engine's reader refuses.  Returns how many atoms moved."""
    from sandswim import beds
    box, atoms, comments = beds.read_data(path)
    xlo, xhi = box[0][0], box[1][0]
    w = xhi - xlo
    x = atoms["x"][:, 0]
    wrapped = xlo + np.mod(x - xlo, w)
    wrapped = np.where(wrapped >= xhi, wrapped - w, wrapped)
    moved = int(np.count_nonzero(wrapped != x))
    if moved:
        atoms["x"][:, 0] = wrapped
        tmp = pathlib.Path(str(path) + ".wrap.tmp")
        beds.write_data(tmp, box, atoms, comments)
        os.replace(tmp, path)
    return moved


def _note(out, what, ke):
    """Put a line on how the bed was made at the top of its .lmp (atomically)."""
    from sandswim import beds
    ipath = beds.info_path(out)
    tmp = pathlib.Path(str(ipath) + ".tmp")
    tmp.write_text(f"# bench_beds.py: {what}; kinetic energy per grain after each: "
                   f"{', '.join(f'{k:.3g}' for k in ke)}\n" + ipath.read_text())
    os.replace(tmp, ipath)


def fixed_relax(bed, out, dplus, depth):
    """The bed tool's swimmer insertion with each settling step a fixed FIXED_RELAX run."""
    from sandswim import beds
    ke = []

    def settle_fixed(lmp, ngrains, max_time, lid, chunk=1.0, quiet_chunks=2):
        dt = lmp.extract_global("dt")
        lmp.command(f"run {int(round(FIXED_RELAX / dt))} post no")
        ke.append(lmp.extract_compute("bedke", 0, 0) / ngrains)
        return FIXED_RELAX

    beds.swimmer._settle = settle_fixed      # (the insertion module's own reference)
    plan = beds._carve_plan(bed, out, dplus, depth, None, 0.0, max_time=400.0, damp=0.5,
                            replace_swimmer=False, overwrite_bed=False)
    with beds._work_folder(plan["out"], None) as work:
        info = beds._relax_swimmer(plan, work)
    wrap_x(out)
    _note(out, f"each relaxation step around the swimmer fixed, {FIXED_RELAX:g} time units "
               "(not to rest)", ke)
    print(f"bench_beds: {out}: {int(info['bed_ngrains'])} grains, swimmer "
          f"{int(info['swimmer_anterior'])}/{int(info['swimmer_posterior'])}, depth "
          f"{info['swimmer_depth']:.4g}; kinetic energy per grain {', '.join(f'{k:.3g}' for k in ke)}")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="beds to make (default: all)")
    ap.add_argument("--list", action="store_true", help="list the beds and whether cached")
    ap.add_argument("--nice", type=int, default=10)
    ap.add_argument("--fixed-settle", nargs=4, metavar=("WIDTH", "DEPTH", "SEED", "OUT"),
                    help=argparse.SUPPRESS)
    ap.add_argument("--fixed-relax", nargs=4, metavar=("BED", "OUT", "DPLUS", "DEPTH"),
                    help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.fixed_settle:
        width, depth, seed, out = a.fixed_settle
        return fixed_settle(float(width), float(depth), int(seed), out)
    if a.fixed_relax:
        bed, out, dplus, depth = a.fixed_relax
        return fixed_relax(bed, out, float(dplus), float(depth))
    if a.list:
        for name, recipe in RECIPES.items():
            print(f"{name:14s} {'ready' if ready(name) else 'missing':8s} {path(name)}  {recipe}")
        return 0
    for name in a.names or RECIPES:
        if name not in RECIPES:
            raise SystemExit(f"bench_beds: unknown bed '{name}' (known: {', '.join(RECIPES)})")
        make(name, a.nice)
    return 0


if __name__ == "__main__":
    sys.exit(main())
