#!/usr/bin/python3
"""pair granular/disk against pair granular on the bulk bed: instructions and time a pair.

One run, both styles side by side, on examples/bulk/data.bulk (1,108 grains
settled under the lid with the medium preset; the swimmer's two disks
deleted), with in.bulk's pair lines, gravity, the floor (fix wall/gran) and
fix nve/sphere, --steps steps of dt_preset = 1.1e-4 from rest:

  instructions  valgrind --tool=cachegrind --cache-sim=no on build/lmp_sandswim
                running the deck; the instructions of the pair style's own
                functions (cg_annotate: PairGranular::* against
                PairGranularDisk::*), divided by the listed pairs and by the
                contacts of all force evaluations of the run (the setup's and
                one a step);
  listed pairs, the same run in Python, one step at a time: the pair style's
  contacts       neighbor list after each force evaluation, and the listed
                pairs with r < ri + rj (both styles use the same list);
  ns a pair      CPU time of the run with the style minus the same run with
                pair_modify compute no (neighbor lists still built), in
                --rounds interleaved rounds (best of each), divided by the
                listed pairs: the machine is shared, so the instruction counts
                are the measurement, the times a cross-check.

Usage (about 2 minutes; instruction counts need valgrind):

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_pair_granular_disk.py [--steps 200]
"""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = HERE.parent
BUILD = pathlib.Path(os.environ.get("SANDSWIM_BUILD", SOURCE / "build")).resolve()
sys.path.insert(0, str(BUILD / "python"))

import sandswim  # noqa: E402
from sandswim import lammps_deck as L  # noqa: E402

STYLES = ("granular", "granular/disk")
# the functions of each style in cg_annotate's list (PairGranular:: is not a
# substring of PairGranularDisk::)
FUNCTIONS = {"granular": "PairGranular::", "granular/disk": "PairGranularDisk::"}


def deck(style, steps, compute=True):
    data = SOURCE / "examples" / "bulk" / "data.bulk"
    preset = SOURCE / "potentials" / "medium.lmp"
    # the pair lines are the deck writer's (its style switched); the rest of the
    # step as in the stock deck (nve/sphere, gravity, wall/gran, enforce2d): the
    # pair's share is what this bench measures
    pair = L.deck(L.contact_law(style=style), L.elastic_pair("* 2", cutoff=0.5))
    return (L.deck(L.header(), L.command("read_data", data), L.command("include", preset),
                   "group swimmer type 2", "delete_atoms group swimmer")
            + pair + ("" if compute else "pair_modify compute no\n")
            + L.deck(L.neighbor(), "fix integrate all nve/sphere",
                     "fix gravity all gravity 1.0 vector 0 -1 0",
                     "fix floor all wall/gran granular hooke ${kn_wall} 0.0 damping velocity "
                     "tangential linear_nohistory 0 0 yplane 0.0 NULL",
                     "fix 2d all enforce2d", "timestep ${dt_preset}", "thermo_style custom step",
                     "thermo 0", f"run {steps}"))


def count_pairs(steps):
    """Listed pairs and contacts summed over the force evaluations of the run
    (setup and every step), from the pair style's own neighbor list."""
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
    lines = deck("granular/disk", 0).splitlines()
    lmp.commands_list(lines)
    idx = lmp.find_pair_neighlist("granular/disk", True, 0, 0)
    listed = contacts = 0
    for step in range(steps + 1):
        if step:
            lmp.command("run 1 pre no post no")
        nall = lmp.extract_global("nlocal") + lmp.extract_global("nghost")
        x = lmp.numpy.extract_atom("x", nelem=nall, dim=3)[:, :2]
        radius = lmp.numpy.extract_atom("radius", nelem=nall)
        neigh = lmp.numpy.get_neighlist(idx)
        for k in range(len(neigh)):
            i, js = neigh.get(k)
            listed += len(js)
            d = x[js] - x[i]
            contacts += int(((d * d).sum(axis=1) < (radius[js] + radius[i]) ** 2).sum())
    lmp.close()
    return listed, contacts


def instructions(style, steps, work):
    """Instructions in the style's own functions over the run (cachegrind)."""
    (work / "in.bench").write_text(deck(style, steps))
    out = work / f"cachegrind.{style.replace('/', '_')}"
    subprocess.run(["valgrind", "--tool=cachegrind", "--cache-sim=no",
                    f"--cachegrind-out-file={out}", str(BUILD / "lmp_sandswim"), "-in",
                    "in.bench", "-log", "none", "-screen", "none"], cwd=work, check=True,
                   capture_output=True)
    report = subprocess.run(["cg_annotate", "--auto=no", str(out)], check=True,
                            capture_output=True, text=True).stdout
    total = 0
    for line in report.splitlines():
        fields = line.split()
        if fields and FUNCTIONS[style] in line and fields[0].replace(",", "").isdigit():
            total += int(fields[0].replace(",", ""))
    return total


def cpu_seconds(style, steps, compute, work):
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
    os.chdir(work)
    lines = deck(style, steps, compute).splitlines()
    lmp.commands_list(lines[:-1])
    lmp.command("run 0 post no")
    start = time.process_time()
    lmp.command(f"run {steps} pre no post no")
    spent = time.process_time() - start
    lmp.close()
    return spent


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=200, help="steps of the measured run")
    ap.add_argument("--time-steps", type=int, default=2000, help="steps of each timed run")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved timing rounds")
    args = ap.parse_args()

    listed, contacts = count_pairs(args.steps)
    evaluations = args.steps + 1
    print(f"bed: examples/bulk/data.bulk, {args.steps} steps ({evaluations} force evaluations): "
          f"{listed / evaluations:.1f} listed pairs and {contacts / evaluations:.1f} contacts an "
          f"evaluation ({contacts / listed:.1%} of the listed pairs touch)")

    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        ir = {style: instructions(style, args.steps, work) for style in STYLES}
        best = {(s, c): float("inf") for s in STYLES for c in (True, False)}
        for _ in range(args.rounds):
            for style in STYLES:
                for compute in (True, False):
                    best[style, compute] = min(best[style, compute],
                                               cpu_seconds(style, args.time_steps, compute, work))
    # the timed runs are longer than the counted one: they are taken to list
    # as many pairs a step (a bed near rest)
    per_step = listed / evaluations
    print()
    print(f"| {'style':14} | instructions a listed pair | instructions a contact | "
          f"ns a listed pair (CPU) |")
    print(f"|{'-' * 16}|{'-' * 28}|{'-' * 24}|{'-' * 24}|")
    for style in STYLES:
        ns = 1e9 * (best[style, True] - best[style, False]) / (per_step * args.time_steps)
        print(f"| {style:14} | {ir[style] / listed:26.1f} | {ir[style] / contacts:22.1f} | "
              f"{ns:22.2f} |")
    ratio = ir["granular"] / ir["granular/disk"]
    tratio = ((best["granular", True] - best["granular", False]) /
              (best["granular/disk", True] - best["granular/disk", False]))
    print(f"\npair granular / granular/disk: {ratio:.2f}x the instructions (target >= 4), "
          f"{tratio:.2f}x the CPU time (best of {args.rounds} interleaved rounds of "
          f"{args.time_steps} steps)")


if __name__ == "__main__":
    main()
