#!/usr/bin/python3
"""Cost of fix swimmer on a bed of ~10,000 grains: wall-clock ratio, side by side.

One process, three variants of the same 2D bed (100 x 100, square lattice of
spacing 1, grain diameters 0.9..1.0, thermal velocities, pair granular hooke
with Tsuji damping, frictionless):

  bare      the bed alone (the swimmer's two atoms deleted, no fix)
  swimmer   the bed with a D+ = 10 swimmer (fix swimmer, work accounting on),
            its disks in their own atom type with pair_coeff ... cutoff 1.0
  no-cutoff the same, but without the cutoff keyword: pair granular then sizes
            the neighbor bins from the disks' radius (what the fix warns about)

The swimmer strokes at the paper's F = D+/4T = 0.125 (T = 20), so over the
timed window it barely changes the bed's own activity and the ratio is the
fix's cost (its contact search, bond, accounting, three small reductions, and
the neighbor exclusion).  The variants alternate (bare, swimmer, [no-cutoff],
bare, ...) and the best of --repeat timings of each is compared, so load from
other jobs on a shared machine hits them alike; wall and CPU time are both
reported.  The fix also times its own per-step methods in the same run
(f_sw[45]); that share of the run's wall time does not depend on the load
from other jobs the way a side-by-side ratio does.  Usage:

    SANDSWIM_BUILD=build /usr/bin/python3 bench/bench_swimmer_overhead.py [--steps N]
"""

import argparse
import os
import sys
import time

BUILD = os.environ.get("SANDSWIM_BUILD",
                       os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build"))
sys.path.insert(0, os.path.join(BUILD, "python"))

import sandswim  # noqa: E402
from sandswim import lammps_deck as L  # noqa: E402

BOX = 100.0
DPLUS = 10.0
PERIOD = 20.0    # F = D+/4T = 0.125, the paper's moderate frequency (Fig. 3)
DT = 2.0e-4


def deck(variant):
    dminus, lminus = DPLUS / 2, 1.25 * DPLUS
    c = BOX / 2
    xa, xp = c + lminus / 2, c - lminus / 2
    lines = f"""units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
region box block 0 {BOX} 0 {BOX} -0.5 0.5 units box
create_box 2 box
lattice sq 1.0
create_atoms 1 box
variable hash atom abs(sin(12.9898*x+78.233*y+12345.0)*43758.5453)
variable dgrain atom 0.9+0.1*(v_hash-floor(v_hash))
set type 1 diameter v_dgrain
set type 1 density/disc 1.0
region ha cylinder z {xa} {c} {dminus / 2 + 0.5} -0.5 0.5 units box
region hp cylinder z {xp} {c} {DPLUS / 2 + 0.5} -0.5 0.5 units box
delete_atoms region ha
delete_atoms region hp
create_atoms 2 single {xa} {c} 0 units box
create_atoms 2 single {xp} {c} 0 units box
group swim type 2
set type 2 diameter {dminus}
set type 2 density/disc 0.68
group grains type 1
velocity grains create 0.5 4928459 loop geom
"""
    lines += L.deck(L.contact_law(1.0e5, 0.5))
    if variant == "swimmer":
        # (fix swimmer excludes these pairs: only the small cutoff matters)
        lines += L.deck(L.elastic_pair("* 2", 1.0e5, cutoff=1.0))
    if variant == "bare":
        lines += "delete_atoms group swim\n"
    else:
        lines += f"fix sw swim swimmer dplus {DPLUS} period {PERIOD} kn 1.0e5\n"
    lines += f"""neighbor 0.2 bin
neigh_modify every 1 delay 0 check yes
{L.deck(L.integrator())}timestep {DT}
thermo 0
run 200
"""
    return lines


def timed(variant, steps):
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_string(deck(variant))
    natoms = lmp.get_natoms()
    own0 = fix_time(lmp, variant)
    t0, c0 = time.perf_counter(), time.process_time()
    lmp.command(f"run {steps} pre no post no")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    own = fix_time(lmp, variant) - own0
    lmp.close()
    return wall, cpu, natoms, own


def fix_time(lmp, variant):
    """Wall time fix swimmer spent in its per-step methods so far (its last vector
    element, f_sw[45]; 0 for the bare bed)."""
    if variant == "bare":
        return 0.0
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    return lmp.extract_fix("sw", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 44)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-cutoff", action="store_true", help="also time the no-cutoff variant")
    args = ap.parse_args()
    variants = ["bare", "swimmer"] + (["no-cutoff"] if args.no_cutoff else [])
    best = {v: float("inf") for v in variants}
    best_cpu = {v: float("inf") for v in variants}
    share = {v: float("inf") for v in variants}
    natoms = {}
    for _ in range(args.repeat):
        for v in variants:
            wall, cpu, natoms[v], own = timed(v, args.steps)
            best[v] = min(best[v], wall)
            best_cpu[v] = min(best_cpu[v], cpu)
            share[v] = min(share[v], own / wall)
    print(f"# fix swimmer overhead: {args.steps} steps, best of {args.repeat}, "
          f"D+ = {DPLUS}, T = {PERIOD}, dt = {DT}")
    for v in variants:
        print(f"{v:10s} atoms {natoms[v]:6d}  wall {best[v]:7.3f} s "
              f"({1.0e3 * best[v] / args.steps:6.3f} ms/step)  wall ratio "
              f"{best[v] / best['bare']:.4f}  cpu ratio {best_cpu[v] / best_cpu['bare']:.4f}  "
              f"fix's own share {100.0 * share[v]:.2f}%")


if __name__ == "__main__":
    main()
