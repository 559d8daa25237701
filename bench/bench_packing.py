#!/usr/bin/python3
"""Cost of the packing-fraction field (compute packing/grid) against the DEM, side by side.

One process, one 2D bed of ~10,000 grains (a square lattice of spacing 1,
140 x 70, diameters 0.9..1.0, thermal velocities, walls at y = 0 and 70,
periodic in x) with a D+ = 10 swimmer (fix swimmer), the bed's contacts of
the medium preset (potentials/medium.lmp: pair granular hooke kn 1e4, Tsuji
damping, dt_preset), and a 512 x 256 grid (cells 0.27 x 0.27, sigma 0.5,
walls: the mirrored FFT is 512 x 512).  Measured, in CPU seconds of this
process (time.process_time; wall clock is meaningless on a loaded machine):

  dem       one DEM timestep: run N with no output asking for the compute
  compute   one evaluation of compute packing/grid inside LAMMPS: run N with
            fix ave/time asking for c_pg every step (N + 1 evaluations),
            minus the dem run, / (N + 1)
  offline   one frame of sandswim.packing (the same C++ code) on the same
            positions, and its parts: deposit, smooth (2 FFTs), measure

The variants alternate (dem, compute, dem, compute, ...) and the best of
--repeat timings of each is kept, so load from other jobs hits them alike.
The ratios frame / DEM step are the result.  Usage (one command, writes a CSV):

    SANDSWIM_BUILD=build /usr/bin/python3 bench/bench_packing.py [--steps N] [--repeat R] \\
        [--csv results/bench/packing.csv]
"""

import argparse
import csv
import os
import sys
import time

BUILD = os.environ.get("SANDSWIM_BUILD",
                       os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build"))
SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(BUILD, "python"))

import numpy as np  # noqa: E402

import sandswim  # noqa: E402
from sandswim import lammps_deck as L  # noqa: E402
from sandswim import packing  # noqa: E402

LX, LY = 140.0, 70.0
NX, NY, SIGMA = 512, 256, 0.5
DPLUS, PERIOD = 10.0, 20.0
GRID = f"{NX} {NY} sigma {SIGMA} swimmer sw threshold 0.7 radius 3.0 shells 3 profile 64"


def deck():
    dminus, lminus = DPLUS / 2, 1.25 * DPLUS
    xa, xp, yc = LX / 2 + lminus / 2, LX / 2 - lminus / 2, LY / 2
    return f"""units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p f p
comm_modify vel yes
region box block 0 {LX} 0 {LY} -0.5 0.5 units box
create_box 2 box
lattice sq 1.0 origin 0.5 0.5 0.0
create_atoms 1 box
variable hash atom abs(sin(12.9898*x+78.233*y+12345.0)*43758.5453)
variable dgrain atom 0.9+0.1*(v_hash-floor(v_hash))
set type 1 diameter v_dgrain
set type 1 density/disc 1.0
region ha cylinder z {xa} {yc} {dminus / 2 + 0.5} -0.5 0.5 units box
region hp cylinder z {xp} {yc} {DPLUS / 2 + 0.5} -0.5 0.5 units box
delete_atoms region ha
delete_atoms region hp
create_atoms 2 single {xa} {yc} 0 units box
create_atoms 2 single {xp} {yc} 0 units box
group swimmer type 2
set type 2 diameter {dminus}
set type 2 density/disc 0.68
group grains type 1
velocity grains create 0.05 4928459 loop geom
include {SOURCE}/potentials/medium.lmp
{L.deck(L.contact_law(), L.elastic_pair("* 2", cutoff=0.5), L.neighbor())}timestep ${{dt_preset}}
fix sw swimmer swimmer dplus {DPLUS} period {PERIOD} kn ${{kn_swimmer}}
{L.deck(L.integrator(), L.floor(fix_id="walls", top=LY))}compute pg all packing/grid {GRID}
thermo 1000000
run 0
"""


def cpu(fn):
    t0 = time.process_time()
    fn()
    return time.process_time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=100, help="DEM steps per timed run")
    ap.add_argument("--frames", type=int, default=20, help="offline frames per timing")
    ap.add_argument("--repeat", type=int, default=3, help="alternating repeats (best kept)")
    ap.add_argument("--csv", default=None, help="write the results here (temp file + rename)")
    args = ap.parse_args()

    screen = os.environ.get("BENCH_SCREEN", "none")    # a file, to see LAMMPS' errors
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", screen])
    lmp.commands_string(deck())
    natoms = int(lmp.get_natoms())
    n = args.steps
    best = {"dem": np.inf, "with_compute": np.inf, "deposit": np.inf, "smooth": np.inf,
            "measure": np.inf, "offline": np.inf}
    field = packing.PackingField(NX, NY, SIGMA)
    for _ in range(args.repeat):
        # whole runs (setup included alike): the compute variant evaluates
        # n + 1 times (fix ave/time's setup at the first step, then every step)
        best["dem"] = min(best["dem"], cpu(lambda: lmp.command(f"run {n} post no")))
        lmp.command("fix av all ave/time 1 1 1 c_pg mode vector")
        best["with_compute"] = min(best["with_compute"],
                                   cpu(lambda: lmp.command(f"run {n} post no")))
        lmp.command("unfix av")
        # the same positions offline, frame by frame (the same C++ code)
        x = lmp.numpy.extract_atom("x")[:natoms]
        r = np.array(lmp.numpy.extract_atom("radius")[:natoms])
        xs, ys = np.array(x[:, 0]), np.array(x[:, 1])
        typ = np.array(lmp.numpy.extract_atom("type")[:natoms])
        ids = np.array(lmp.numpy.extract_atom("id")[:natoms])
        sw = [(xs[k], ys[k], r[k]) for k in sorted(np.flatnonzero(typ == 2), key=lambda k: ids[k])]
        field.set_box(0.0, LX, 0.0, LY)
        dep = sm = me = 0.0
        for _f in range(args.frames):
            dep += cpu(lambda: (field.clear(), field.deposit(xs, ys, r)))
            sm += cpu(field.smooth)
            me += cpu(lambda: field.measure(sw, 0.7, 3.0, 3, 64))
        f = args.frames
        best["deposit"] = min(best["deposit"], dep / f)
        best["smooth"] = min(best["smooth"], sm / f)
        best["measure"] = min(best["measure"], me / f)
        best["offline"] = min(best["offline"], (dep + sm + me) / f)
    # per DEM step: the plain run's time over its steps (its one setup is
    # part of it, < 1/n); per evaluation: the difference over n + 1
    best["compute"] = (best["with_compute"] - best["dem"]) / (n + 1)
    best["dem"] /= n
    load = os.getloadavg()
    rows = [
        ("dem_step", best["dem"], 1.0),
        ("compute_in_lammps", best["compute"], best["compute"] / best["dem"]),
        ("offline_frame", best["offline"], best["offline"] / best["dem"]),
        ("offline_deposit", best["deposit"], best["deposit"] / best["dem"]),
        ("offline_smooth", best["smooth"], best["smooth"] / best["dem"]),
        ("offline_measure", best["measure"], best["measure"] / best["dem"]),
    ]
    comments = [
        f"bench/bench_packing.py: {natoms} disks (a D+ = {DPLUS:g} swimmer), box {LX:g} x {LY:g}, "
        f"walls in y; grid {NX} x {NY}, sigma {SIGMA:g}, mirrored FFT {NX} x {2 * NY}; "
        f"DEM: medium preset, 1 MPI rank",
        f"CPU seconds (time.process_time), best of {args.repeat} alternating repeats; "
        f"{n} steps a DEM timing, {args.frames} frames an offline timing",
        f"load average at the end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on "
        f"{os.cpu_count()} cores (a loaded machine inflates CPU time through shared caches)",
    ]
    for c in comments:
        print("#", c)
    print(f"{'what':20s} {'cpu_s':>12s} {'per_dem_step':>13s}")
    for name, s, ratio in rows:
        print(f"{name:20s} {s:12.4e} {ratio:13.3f}")
    if args.csv:
        tmp = f"{args.csv}.tmp.{os.getpid()}"
        os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
        with open(tmp, "w", newline="") as fh:
            for c in comments:
                fh.write(f"# {c}\n")
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(["what", "cpu_seconds", "per_dem_step"])
            for name, s, ratio in rows:
                w.writerow([name, repr(float(s)), repr(float(ratio))])
        os.replace(tmp, args.csv)


if __name__ == "__main__":
    main()
