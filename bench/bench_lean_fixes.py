#!/usr/bin/python3
"""The whole DEM step of examples/bulk: the old deck's lines against the lean fixes'.

One run, the variants side by side, each examples/bulk/in.bulk itself (1,108
grains and the D+ = 6 swimmer under the lid, the medium preset) with some of
its lines replaced:

  old deck      pair granular, fix nve/sphere, fix enforce2d, fix gravity,
                fix wall/gran (the deck before granular/disk)
  in.bulk       pair granular/disk, fix nve, fix enforce2d, fix gravity,
                fix wall/gran (the deck as committed)
  + nve/disk    in.bulk with fix nve/disk ... gravity 1 in place of fix nve,
                fix enforce2d and fix gravity (the lid told gravity 1)
  + wall/disk   in.bulk with fix wall/disk in place of fix wall/gran
  lean          both: the deck lines of docs/fix_nve_disk.rst and
                docs/fix_wall_disk.rst

  instructions  valgrind --tool=callgrind (instruction counts: the machine is
                shared, so counts, not wall clock, are the measurement) on
                build/lmp_sandswim -in in.bulk -var steps N -var image no,
                the program's total, for N = --steps and N = 2 --steps: the
                difference is --steps whole steps (pair, neighbor lists,
                communication, every fix, dumps, thermo), setup and start-up
                cancel; divided by the steps and the 1,110 atoms;
  ns            CPU time of the same runs natively (LAMMPS' "Loop time",
                summed over the deck's run segments, of the 2 N run minus the
                N run), best of --rounds interleaved rounds: a cross-check.

Every variant's last dump frame is compared with in.bulk's: the lean lines
give the same trajectory bit for bit (pair granular gives it too).

Usage (about 4 minutes; instruction counts need valgrind):

    /usr/bin/python3 bench/bench_lean_fixes.py [--steps 3000] [--rounds 3]
"""

import argparse
import os
import pathlib
import re
import shutil
import subprocess
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = HERE.parent
BUILD = pathlib.Path(os.environ.get("SANDSWIM_BUILD", SOURCE / "build")).resolve()
LAUNCHER = BUILD / "lmp_sandswim"
BULK = SOURCE / "examples" / "bulk"
ATOMS = 1110

# in.bulk's lines and their replacements
NVE = "fix             integrate all nve\n"
ENFORCE2D = "fix             twod all enforce2d\n"
GRAVITY = "fix             gravity all gravity 1 vector 0 -1 0\n"
WALL_GRAN = ("fix             bottom all wall/gran granular hooke ${kn_wall} 0.0 damping velocity &\n"
             "                tangential linear_nohistory 0 0 yplane 0.0 NULL\n")
LID_END = "velocity ${bed_lid_velocity}\n"
NVE_DISK = "fix             integrate all nve/disk gravity 1\n"
WALL_DISK = "fix             bottom all wall/disk kn ${kn_wall} yplane 0.0 NULL\n"


def old_deck(text):
    return text.replace(NVE, "fix             integrate all nve/sphere\n")


def with_nve_disk(text):
    text = text.replace(NVE, NVE_DISK).replace(ENFORCE2D, "").replace(GRAVITY, "")
    # fix wall/lid's dynamic mode takes its gravity from a fix gravity, or from its keyword
    return text.replace(LID_END, "velocity ${bed_lid_velocity} gravity 1\n")


def with_wall_disk(text):
    return text.replace(WALL_GRAN, WALL_DISK)


VARIANTS = {
    "old deck (granular, nve/sphere)": (old_deck, ["-var", "pair", "granular"]),
    "in.bulk (granular/disk, nve)": (lambda t: t, []),
    "in.bulk + nve/disk": (with_nve_disk, []),
    "in.bulk + wall/disk": (with_wall_disk, []),
    "lean (nve/disk + wall/disk)": (lambda t: with_wall_disk(with_nve_disk(t)), []),
}


def write_variant(name, work):
    """The variant's deck in its own copy of examples/bulk; its directory."""
    edit, args = VARIANTS[name]
    text = (BULK / "in.bulk").read_text()
    for line in (NVE, ENFORCE2D, GRAVITY, WALL_GRAN, LID_END):
        assert line in text, f"in.bulk no longer holds {line!r}: update the bench"
    deck = edit(text)
    where = work / re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")
    where.mkdir()
    for f in ("data.bulk", "data.bulk.lmp"):
        shutil.copy(BULK / f, where / f)
    (where / "in.bulk").write_text(deck)
    return where, args


def command(steps, args):
    return [str(LAUNCHER), "-in", "in.bulk", "-var", "potentials", str(SOURCE / "potentials"),
            "-var", "steps", str(steps), "-var", "image", "no", "-var", "restart_every", "0",
            "-log", "log.lammps", "-screen", "none", *args]


def instructions(where, args, steps):
    """The program's instruction count (callgrind's total) for a run of steps."""
    out = where / f"callgrind.{steps}"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                    *command(steps, args)], cwd=where, check=True, capture_output=True)
    for line in out.read_text().splitlines():
        if line.startswith(("summary:", "totals:")):
            return int(line.split()[1])
    raise RuntimeError(f"no total in {out}")


def loop_seconds(where, args, steps):
    subprocess.run(command(steps, args), cwd=where, check=True, capture_output=True)
    log = (where / "log.lammps").read_text()
    return sum(float(t) for t in re.findall(r"^Loop time of (\S+)", log, re.M))


def last_frame(where):
    lines = (where / "dump.bulk.lammpstrj").read_text().splitlines()
    start = max(i for i, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP"))
    return lines[start:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=3000, help="steps measured (runs of N and 2N)")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved native timing rounds")
    args = ap.parse_args()
    n1, n2 = args.steps, 2 * args.steps

    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        dirs = {name: write_variant(name, work) for name in VARIANTS}
        ir = {}
        frames = {}
        for name, (where, extra) in dirs.items():
            ir[name] = (instructions(where, extra, n2) - instructions(where, extra, n1)) / (
                (n2 - n1) * ATOMS)
            frames[name] = last_frame(where)
        best = {name: float("inf") for name in VARIANTS}
        for _ in range(args.rounds):
            for name, (where, extra) in dirs.items():
                spent = loop_seconds(where, extra, n2) - loop_seconds(where, extra, n1)
                best[name] = min(best[name], spent)

    base = "in.bulk (granular/disk, nve)"
    old = "old deck (granular, nve/sphere)"
    print(f"examples/bulk/in.bulk, {ATOMS} atoms: steps {n1} to {n2} ({n2 - n1} whole steps), "
          f"instructions from valgrind --tool=callgrind, CPU from LAMMPS' loop time "
          f"(best of {args.rounds} interleaved rounds)")
    print()
    print(f"| {'variant':33} | instructions a grain-step | ns a grain-step | old deck / this "
          f"(instr.) | same trajectory as in.bulk |")
    print(f"|{'-' * 35}|{'-' * 27}|{'-' * 17}|{'-' * 26}|{'-' * 28}|")
    for name in VARIANTS:
        ns = 1e9 * best[name] / ((n2 - n1) * ATOMS)
        same = "bit for bit" if frames[name] == frames[base] else "NO"
        print(f"| {name:33} | {ir[name]:25.1f} | {ns:15.1f} | {ir[old] / ir[name]:24.2f} | "
              f"{same:26} |")
    lean = "lean (nve/disk + wall/disk)"
    print(f"\nlean against in.bulk: {ir[base] / ir[lean]:.2f}x fewer instructions a grain-step; "
          f"against the old deck {ir[old] / ir[lean]:.2f}x (target >= 3), "
          f"{1e9 * best[lean] / ((n2 - n1) * ATOMS):.1f} ns a grain-step (target <= 30)")


if __name__ == "__main__":
    main()
