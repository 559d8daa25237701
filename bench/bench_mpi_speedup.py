#!/usr/bin/python3
"""MPI speedup from 1 to 2 ranks: a ~20k-grain bed under the lid, with and without a swimmer.

One command, one CSV (``results/bench/mpi_speedup.csv``), a printed summary::

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_mpi_speedup.py            # the 20k bed
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_mpi_speedup.py --quick    # 1,108 grains, ~1 min

WALL-CLOCK benchmark: run it on an idle machine (nothing else on the cores);
the script prints the load average before and after and stores it in the CSV.

What runs.  ``build/lmp_sandswim`` under ``mpirun -np 1`` and ``-np 2``, one
deck in two variants on the same bed file (``bench_beds.py w240_d80_D20``:
~19,000 grains, 240 wide, the lid at ~74, a D+ = 20 swimmer at depth 40,
the medium preset):

  swimmer  the bulk scene's physics, line for line the lines of the scene
           deck (examples/bulk/in.bulk, through sandswim.lammps_deck: pair
           granular/disk with the preset, the small pair cutoff of the disk
           type, neigh every 1 check yes, fix swimmer at F = 0.125, fix
           nve/disk with gravity, the floor fix wall/disk, fix wall/lid),
           without output (no dump, no per-stroke print, thermo only at the
           ends of the runs);
  bare     the same deck with the swimmer's two atoms deleted after
           read_data and no fix swimmer: the same grains, lid and
           decomposition, so the two differ by the swimmer alone (its fix,
           its three MPI_Allreduce a step, its disks' place in one rank's
           domain, and what the stroke does to the bed).  A bed made
           without a swimmer would have ~400 more grains where the
           swimmer's cavity is and so would not be the same bed.

Each run: read the bed, ``run WARMUP`` (untimed), ``run STEPS``; the time is
LAMMPS' own "Loop time" of the second run (wall clock, setup excluded) and
its "MPI task timing breakdown" (Pair, Neigh, Comm, Output, Modify, Other).
Runs are interleaved, bare np1, bare np2, swimmer np1, swimmer np2, and
repeated, so drift of the machine hits both rank counts alike and shows as
the spread of the per-repeat speedups.  The speedup of a variant is the
median over repeats of t(np 1) / t(np 2) of adjacent runs; min and max are
in the CSV.  The target (issue 10): speedup_swimmer >= 0.95 speedup_bare.

Projection to 16 ranks (a model, not a measurement).  Per step, from the
1-rank breakdown: the work that divides among ranks, P = Pair + Neigh +
Modify + Other - S, where S is fix swimmer's own time (its ``f_sw[45]``
timer: the disks' contacts, the bond and the accounting, done by the rank(s)
that own the swimmer, however many ranks there are: Amdahl's serial part);
and communication C(p), the 2-rank Comm time scaled by the ghost atoms a
rank holds in LAMMPS' processor grid for p ranks (ghost area of a
subdomain: its two x-faces, and the y-faces it shares with a neighbour; y is
not periodic), plus the extra stages of the allreduces a step (log2 p - 1
more than on 2 ranks, ``--latency`` seconds each, 1 us by default:
shared memory inside a node), 2 a step for the bare bed (the reneighboring
decision, the lid's force) and 3 more with the swimmer::

    T(16) = P imb / 16 + S + C(16),    speedup_16 = T(1) / T(16)

with imb the 2-rank Pair max/avg (load imbalance).  It assumes 16 real cores
that do not slow each other (this VM's two vCPUs do: stock LAMMPS gets only
~1.47x on 2 ranks here, so the measured 2-rank compute is not used for the
projection), a bed uniform enough that every rank holds the same grains, and
the interconnect's cost per ghost atom of this VM's shared memory.  For
contrast the CSV also gives Amdahl's law with the serial fraction that the
measured 2-rank speedup implies (Karp-Flatt, f = 2/S2 - 1), which charges
the VM's shared-core slowdown to serial work and is therefore a floor.
"""

import argparse
import math
import os
import pathlib
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")
FREQUENCY = 0.125            # the paper's F = D+/4T
ALLREDUCE_BARE = 2           # a step: Neighbor::decide (check yes), fix wall/lid's force
ALLREDUCE_SWIMMER = 3        # a step more: fix swimmer's pre_force, post_force, end_of_step


# ---------------------------------------------------------------------------
# LAMMPS log: the timing block of a run
# ---------------------------------------------------------------------------

_LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_CPU = re.compile(r"^(\S+)% CPU use with (\d+) MPI tasks")
_ROW = re.compile(r"^(\w+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S*)\s*\|\s*(\S+)\s*$")


def parse_timing(text):
    """Every run's timing block in a LAMMPS log: a list of dicts, in order.

    Each dict: ``loop`` (s, wall), ``procs``, ``steps``, ``atoms``, ``cpu_pct``
    (None if absent) and ``sections``: name -> dict(min, avg, max, varavg,
    pct) for Pair, Neigh, Comm, Output, Modify, Other (as LAMMPS prints
    them; ``varavg`` None where LAMMPS leaves it blank, as for Other).

    Example:
        >>> log = '''Loop time of 2.5 on 2 procs for 100 steps with 10 atoms
        ...
        ... 99.1% CPU use with 2 MPI tasks x 1 OpenMP threads
        ...
        ... MPI task timing breakdown:
        ... Section |  min time  |  avg time  |  max time  |%varavg| %total
        ... ---------------------------------------------------------------
        ... Pair    | 1.0        | 1.5        | 2.0        |  33.3 | 60.00
        ... Other   |            | 1.0        |            |       | 40.00
        ... '''
        >>> b = parse_timing(log)[0]
        >>> b["loop"], b["procs"], b["cpu_pct"], b["sections"]["Pair"]["avg"]
        (2.5, 2, 99.1, 1.5)
        >>> b["sections"]["Other"]["min"] is None, b["sections"]["Other"]["pct"]
        (True, 40.0)
    """
    blocks = []
    cur = None
    for line in text.splitlines():
        m = _LOOP.match(line)
        if m:
            cur = {"loop": float(m[1]), "procs": int(m[2]), "steps": int(m[3]),
                   "atoms": int(m[4]), "cpu_pct": None, "sections": {}}
            blocks.append(cur)
            continue
        if cur is None:
            continue
        m = _CPU.match(line)
        if m:
            cur["cpu_pct"] = float(m[1])
            continue
        if "|" in line:
            cells = [c.strip() for c in line.split("|")]
            if len(cells) == 6 and cells[0] in SECTIONS:
                def num(s):
                    return float(s) if s else None
                cur["sections"][cells[0]] = {"min": num(cells[1]), "avg": num(cells[2]),
                                             "max": num(cells[3]), "varavg": num(cells[4]),
                                             "pct": num(cells[5])}
    return blocks


def parse_thermo_column(text, column):
    """The values of one thermo column in a log, every thermo row of every run."""
    out, names = [], None
    for line in text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            names = words
            continue
        if names and len(words) == len(names):
            try:
                vals = [float(w) for w in words]
            except ValueError:
                names = None
                continue
            out.append(vals[names.index(column)])
        elif names and line.startswith("Loop time"):
            names = None
    return out


# ---------------------------------------------------------------------------
# the deck
# ---------------------------------------------------------------------------

def deck(bed, variant, warmup, steps, potentials):
    """The deck of one variant (the lines of the scene deck, examples/bulk/in.bulk)."""
    from sandswim import lammps_deck as L
    swimmer = variant == "swimmer"
    lines = L.deck(
        f"# bench_mpi_speedup.py, variant {variant}", L.header(),
        L.command("read_data", bed), L.command("include", f"{bed}.lmp"),
        L.command("include", f"{potentials}/${{bed_preset}}.lmp"),
        L.command("group", "grains type 1"), L.command("group", "swimmer type 2"),
        "" if swimmer else L.command("delete_atoms", "group swimmer"),
        L.contact_law(), L.elastic_pair("* 2", cutoff=0.5), L.neighbor(),
        L.command("variable", f"period equal ${{swimmer_dplus}}/(4.0*{FREQUENCY})"),
        L.command("timestep", "${dt_preset}"))
    if swimmer:
        lines += ("fix             sw swimmer swimmer dplus ${swimmer_dplus} period ${period} "
                  "kn ${kn_swimmer} anterior ${swimmer_anterior}\n")
    lines += L.deck(L.integrator(), L.gravity(1), L.floor(),
                    L.lid(height="${bed_lid_height}", velocity="${bed_lid_velocity}"))
    cols = "step time f_lid[1] ke" + (" f_sw[45]" if swimmer else "")
    lines += f"""thermo_style    custom {cols}
thermo_modify   norm no
thermo          0
run             {warmup}
run             {steps}
"""
    return lines


def run_one(lmp, bed, variant, np_, warmup, steps, work, potentials, tag):
    """One run; returns the timing dict of the timed run (its log kept in work)."""
    infile = work / f"in.{variant}"
    infile.write_text(deck(bed, variant, warmup, steps, potentials))
    log = work / f"log.{variant}.np{np_}.{tag}"
    argv = [str(lmp), "-in", infile.name, "-log", log.name, "-screen", "none", "-nocite"]
    if shutil.which("mpirun"):
        argv = ["mpirun", "-np", str(np_), *argv]
        if os.geteuid() == 0:
            argv[1:1] = ["--allow-run-as-root"]
    elif np_ > 1:
        raise SystemExit("bench_mpi_speedup: mpirun not found")
    t0 = time.perf_counter()
    out = subprocess.run(argv, cwd=work, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    text = log.read_text() if log.exists() else ""
    if out.returncode != 0:
        err = [ln for ln in (text + out.stderr + out.stdout).splitlines() if "ERROR" in ln]
        raise SystemExit(f"bench_mpi_speedup: {variant} on {np_} rank(s) failed "
                         f"({out.returncode}): {err[:1] or out.stderr.strip()[-400:]} "
                         f"(log {log})")
    blocks = parse_timing(text)
    if len(blocks) != 2 or blocks[1]["steps"] != steps:
        raise SystemExit(f"bench_mpi_speedup: {log}: expected two timing blocks, the second "
                         f"of {steps} steps; found {[(b['steps']) for b in blocks]}")
    timed = blocks[1]
    timed["process_wall"] = wall
    timed["fix_swimmer_s"] = None
    if variant == "swimmer":
        own = parse_thermo_column(text, "f_sw[45]")
        if len(own) >= 2:
            timed["fix_swimmer_s"] = own[-1] - own[-2]
    return timed


# ---------------------------------------------------------------------------
# the 16-rank model
# ---------------------------------------------------------------------------

def proc_grid(p, lx, ly):
    """LAMMPS' 2D processor grid for p ranks on an lx x ly box: the factors
    px * py = p with the least subdomain surface (ProcMap::best_factors: the
    sum of the face lengths, 2D)."""
    best = None
    for px in range(1, p + 1):
        if p % px:
            continue
        py = p // px
        surf = (lx / px) + (ly / py)      # LAMMPS: area = boxx*boxy... in 2D the face lengths
        if best is None or surf < best[0] - 1e-12:
            best = (surf, px, py)
    return best[1], best[2]


def ghost_area(p, lx, ly, cut):
    """Mean ghost area of a rank's subdomain (periodic x, walls in y)."""
    px, py = proc_grid(p, lx, ly)
    sx, sy = lx / px, ly / py
    xfaces = 2 * sy * cut                         # periodic: always two (self-images at px = 1)
    # y-faces shared with a neighbour: (py - 1) interior cuts, 2 faces each, over py rows
    yfaces = (2 * (py - 1) / py) * sx * cut
    return xfaces + yfaces, (px, py)


def project(b1, b2, serial_s, steps, lx, ly, cut, n_allreduce, latency, p=16):
    """Per-step model time on p ranks and the projected speedup (see the module doc)."""
    s1 = {k: b1["sections"].get(k, {}).get("avg") or 0.0 for k in SECTIONS}
    s2 = {k: b2["sections"].get(k, {}) for k in SECTIONS}
    t1 = b1["loop"] / steps
    serial = (serial_s or 0.0) / steps
    par = (s1["Pair"] + s1["Neigh"] + s1["Modify"] + s1["Other"] + s1["Output"]) / steps - serial
    pair2 = s2["Pair"]
    imb = (pair2["max"] / pair2["avg"]) if pair2.get("avg") else 1.0
    g2, _ = ghost_area(2, lx, ly, cut)
    gp, grid = ghost_area(p, lx, ly, cut)
    comm2 = (s2["Comm"].get("avg") or 0.0) / steps
    comm = comm2 * gp / g2 + n_allreduce * latency * (math.log2(p) - 1.0)
    tp = par * imb / p + serial + comm
    return {"t1": t1, "tp": tp, "speedup": t1 / tp, "par": par, "serial": serial, "comm": comm,
            "imbalance": imb, "grid": grid}


def step_excess(b1, b2, steps):
    """Seconds a step by which a 2-rank run exceeds half its 1-rank run, by section
    (Pair: its max over ranks, the one the step waits for; the others their mean),
    and in total (Loop time); ``t2``: the 2-rank step.

    Example:
        >>> sec = lambda a, m: {"avg": a, "max": m}
        >>> b1 = {"loop": 10.0, "sections": {"Pair": sec(6.0, 6.0), "Comm": sec(0.2, 0.2)}}
        >>> b2 = {"loop": 6.0, "sections": {"Pair": sec(3.0, 3.2), "Comm": sec(1.1, 1.2)}}
        >>> e = step_excess(b1, b2, 10)
        >>> round(e["Pair"], 6), round(e["Comm"], 6), round(e["total"], 6), e["t2"]
        (0.02, 0.1, 0.1, 0.6)
        >>> round(e["imbalance"], 6)
        0.02
    """
    pair2 = b2["sections"].get("Pair", {})
    out = {"total": (b2["loop"] - b1["loop"] / 2) / steps, "t2": b2["loop"] / steps,
           "imbalance": ((pair2.get("max") or 0.0) - (pair2.get("avg") or 0.0)) / steps}
    for name in SECTIONS:
        s1 = b1["sections"].get(name, {})
        s2 = b2["sections"].get(name, {})
        two = (s2.get("max") if name == "Pair" else s2.get("avg")) or 0.0
        out[name] = (two - (s1.get("avg") or 0.0) / 2) / steps
    return out


def own_overhead(excess):
    """Fix swimmer's own parallel cost a 2-rank step, from the two decks' excesses:
    the Modify excess (its allreduces and the serial disk work of the rank that owns
    the swimmer) and the Pair imbalance (max - mean over ranks: the grains around
    its disks on one rank) beyond the bare deck's, floored at zero each.  Not the
    Pair excess itself: how far each deck's Pair scales past 2x is a property of
    its bed's state (the bare deck's collapsing cavity), not of the swimmer.

    Example:
        >>> own_overhead({"bare": {"Modify": 1e-6, "imbalance": 2e-6},
        ...               "swimmer": {"Modify": 7e-6, "imbalance": 1e-6}})
        6e-06
    """
    sw, bare = excess["swimmer"], excess["bare"]
    return sum(max(sw[k] - bare[k], 0.0) for k in ("Modify", "imbalance"))


def karp_flatt(s2, p=16):
    """Amdahl's speedup on p ranks with the serial fraction f = 2/S2 - 1 of a 2-rank speedup."""
    f = min(max(2.0 / s2 - 1.0, 0.0), 1.0)
    return 1.0 / (f + (1.0 - f) / p), f


# ---------------------------------------------------------------------------

def busy_fraction(seconds=2.0):
    """Fraction of all CPUs' time not idle over the next ``seconds`` (/proc/stat), or None."""
    def read():
        with open("/proc/stat") as fh:
            v = [float(x) for x in fh.readline().split()[1:]]
        return sum(v), v[3] + (v[4] if len(v) > 4 else 0.0)
    try:
        t0, i0 = read()
        time.sleep(seconds)
        t1, i1 = read()
    except OSError:
        return None
    return 1.0 - (i1 - i0) / (t1 - t0) if t1 > t0 else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", help="a bed with a swimmer (default: bench_beds.py w240_d80_D20; "
                                  "--quick: examples/bulk/data.bulk)")
    ap.add_argument("--steps", type=int, default=2000, help="timed steps a run (default 2000)")
    ap.add_argument("--warmup", type=int, default=300, help="untimed steps first (default 300)")
    ap.add_argument("--repeat", type=int, default=5, help="rounds of the 4 runs (default 5)")
    ap.add_argument("--quick", action="store_true",
                    help="examples/bulk/data.bulk (1,108 grains), 1000 steps, 2 rounds: "
                         "checks the script, not the target")
    ap.add_argument("--latency", type=float, default=1.0e-6,
                    help="seconds per allreduce stage in the 16-rank model (default 1e-6)")
    ap.add_argument("--build", default=os.environ.get("SANDSWIM_BUILD", str(ROOT / "build")))
    ap.add_argument("--out", default=None,
                    help="CSV (default results/bench/mpi_speedup.csv; --quick: "
                         "results/bench/mpi_speedup_quick.csv)")
    ap.add_argument("--keep", action="store_true", help="keep the work folder with the logs")
    a = ap.parse_args(argv)
    if a.quick:
        a.steps, a.repeat = min(a.steps, 1000), min(a.repeat, 2)
        a.warmup = min(a.warmup, 200)
        bed = pathlib.Path(a.bed or ROOT / "examples" / "bulk" / "data.bulk")
    else:
        import bench_beds
        bed = pathlib.Path(a.bed) if a.bed else bench_beds.path("w240_d80_D20")
    bed = bed.resolve()
    if not bed.exists() or not pathlib.Path(str(bed) + ".lmp").exists():
        raise SystemExit(f"bench_mpi_speedup: bed {bed} (and its .lmp) not found; make it once "
                         f"with: PYTHONPATH=build/python /usr/bin/python3 bench/bench_beds.py "
                         f"w240_d80_D20  (about 30 CPU minutes)")
    out = pathlib.Path(a.out or ROOT / "results" / "bench" /
                       ("mpi_speedup_quick.csv" if a.quick else "mpi_speedup.csv"))
    lmp = pathlib.Path(a.build) / "lmp_sandswim"
    potentials = ROOT / "potentials"
    from sandswim.beds import read_info
    info = read_info(str(bed) + ".lmp")
    lx = float(info["bed_width"])
    ly = float(info["bed_lid_height"])
    cut = 1.15 + 0.3                 # largest grain diameter + skin: the ghost cutoff

    busy = busy_fraction()
    if busy is not None and busy > 0.10:
        print(f"WARNING: the CPUs are {100 * busy:.0f}% busy before the runs (other "
              f"processes): the wall-clock speedups below are not meaningful; run this on an "
              f"idle machine", flush=True)
    work = pathlib.Path(tempfile.mkdtemp(prefix="bench_mpi_"))
    load0 = os.getloadavg()
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    print(f"# bench_mpi_speedup: {bed.name}, {a.steps} steps after {a.warmup}, "
          f"{a.repeat} rounds; load average {load0[0]:.2f} (wall clock: needs an idle machine)",
          flush=True)
    runs = []
    for r in range(a.repeat):
        for variant in ("bare", "swimmer"):
            for np_ in (1, 2):
                b = run_one(lmp, bed, variant, np_, a.warmup, a.steps, work, potentials, r)
                runs.append((variant, np_, r, b))
                print(f"  round {r + 1}: {variant:8s} np {np_}: {b['loop']:8.3f} s "
                      f"({1e3 * b['loop'] / a.steps:.3f} ms/step, {b['atoms']} atoms, "
                      f"CPU {b['cpu_pct']}%)", flush=True)
    load1 = os.getloadavg()

    header = ["kind", "variant", "np", "round", "atoms", "steps", "loop_s", "ms_per_step",
              "cpu_pct", *[f"{s.lower()}_pct" for s in SECTIONS], "fix_swimmer_s",
              "speedup", "speedup_min", "speedup_max", "note"]
    rows = []

    def blank(x):
        return "" if x is None else x
    for variant, np_, r, b in runs:
        sec = b["sections"]
        rows.append(["run", variant, np_, r + 1, b["atoms"], b["steps"], b["loop"],
                     1e3 * b["loop"] / b["steps"], b["cpu_pct"],
                     *[blank(sec.get(s, {}).get("pct")) for s in SECTIONS],
                     blank(b["fix_swimmer_s"]), "", "", "", ""])

    def pick(variant, np_):
        return [b for v, n, _, b in runs if v == variant and n == np_]

    speed = {}
    summary = {}
    for variant in ("bare", "swimmer"):
        s = [b1["loop"] / b2["loop"] for b1, b2 in zip(pick(variant, 1), pick(variant, 2))]
        speed[variant] = statistics.median(s)
        rows.append(["speedup_1_to_2", variant, 2, "", "", a.steps, "", "", "",
                     *[""] * len(SECTIONS), "", speed[variant], min(s), max(s),
                     f"median over {len(s)} rounds of t(np1)/t(np2), adjacent runs"])
        # model: the median-time runs of each rank count
        b1 = sorted(pick(variant, 1), key=lambda b: b["loop"])[len(pick(variant, 1)) // 2]
        b2 = sorted(pick(variant, 2), key=lambda b: b["loop"])[len(pick(variant, 2)) // 2]
        serial = None
        if variant == "swimmer":
            own = [b["fix_swimmer_s"] for b in pick(variant, 1) if b["fix_swimmer_s"]]
            serial = statistics.median(own) if own else 0.0
        n_ar = ALLREDUCE_BARE + (ALLREDUCE_SWIMMER if variant == "swimmer" else 0)
        m = project(b1, b2, serial, a.steps, lx, ly, cut, n_ar, a.latency)
        kf, f = karp_flatt(speed[variant])
        summary[variant] = (m, kf, f)
        rows.append(["projection_16", variant, 16, "", "", a.steps, "", 1e3 * m["tp"], "",
                     *[""] * len(SECTIONS), blank(serial), m["speedup"], "", "",
                     f"model: T16 = P*imb/16 + S + C(16); grid {m['grid'][0]}x{m['grid'][1]}, "
                     f"P {1e3 * m['par']:.4f} ms, S {1e3 * m['serial']:.5f} ms, "
                     f"C16 {1e3 * m['comm']:.5f} ms, imb {m['imbalance']:.3f}, "
                     f"latency {a.latency:g} s"])
        rows.append(["amdahl_16", variant, 16, "", "", a.steps, "", "", "",
                     *[""] * len(SECTIONS), "", kf, "", "",
                     f"Karp-Flatt serial fraction f = 2/S2 - 1 = {f:.3f} (a floor)"])
    # where the 2-rank step goes beyond half the 1-rank step, by section (median runs)
    excess = {v: step_excess(sorted(pick(v, 1), key=lambda b: b["loop"])[len(pick(v, 1)) // 2],
                             sorted(pick(v, 2), key=lambda b: b["loop"])[len(pick(v, 2)) // 2],
                             a.steps) for v in ("bare", "swimmer")}
    for variant in ("bare", "swimmer"):
        e = excess[variant]
        rows.append(["excess_2", variant, 2, "", "", a.steps, "", 1e3 * e["total"], "",
                     *[1e6 * e[s] for s in SECTIONS], "", "", "", "",
                     "us a step that the 2-rank step exceeds half the 1-rank step, by section "
                     "(in the *_pct columns; Pair: its max over ranks); ms_per_step: the total"])
    own = own_overhead(excess)
    t2_sw = excess["swimmer"]["t2"]
    rows.append(["swimmer_own_2", "swimmer", 2, "", "", a.steps, "", 1e3 * own, "",
                 *[""] * len(SECTIONS), "", speed["swimmer"] * t2_sw / (t2_sw - own), "", "",
                 "fix swimmer's own parallel cost a 2-rank step (ms_per_step): the swimmer "
                 "deck's Modify excess and Pair imbalance (max - mean) beyond the bare deck's; "
                 "speedup: the "
                 "swimmer deck's with that cost taken out of its 2-rank step (a "
                 "decomposition, not a side-by-side ratio)"])
    ratio = speed["swimmer"] / speed["bare"]
    ratio16 = summary["swimmer"][0]["speedup"] / summary["bare"][0]["speedup"]
    rows.append(["ratio", "swimmer/bare", 2, "", "", a.steps, "", "", "", *[""] * len(SECTIONS),
                 "", ratio, "", "", "target >= 0.95 (issue 10)"])
    rows.append(["ratio", "swimmer/bare", 16, "", "", a.steps, "", "", "",
                 *[""] * len(SECTIONS), "", ratio16, "", "", "the 16-rank model"])

    from sandswim.crosscheck import write_csv
    comments = [f"bench/bench_mpi_speedup.py {' '.join(argv if argv is not None else sys.argv[1:])}",
                f"{date}; bed {bed.name} ({lx:g} x {ly:.4g}); {a.steps} timed steps after "
                f"{a.warmup}; {a.repeat} rounds; load average {load0[0]:.2f} before, "
                f"{load1[0]:.2f} after; {os.cpu_count()} CPUs; CPUs busy before the runs: "
                f"{'unknown' if busy is None else f'{100 * busy:.0f}%'}",
                "loop_s: LAMMPS' Loop time (wall) of the timed run; *_pct: its MPI task timing "
                "breakdown; fix_swimmer_s: fix swimmer's own timer f_sw[45] over the run "
                "(rank 0)"]
    write_csv(out, header, rows, comments)

    print(f"# {date}, load average {load0[0]:.2f} -> {load1[0]:.2f}")
    for variant in ("bare", "swimmer"):
        t1 = statistics.median(b["loop"] for b in pick(variant, 1)) / a.steps
        t2 = statistics.median(b["loop"] for b in pick(variant, 2)) / a.steps
        b1 = pick(variant, 1)[0]["sections"]
        pct = "  ".join(f"{s} {b1.get(s, {}).get('pct', 0):.1f}%" for s in SECTIONS)
        m, kf, f = summary[variant]
        print(f"speedup_{variant:8s} {speed[variant]:.3f}  (np1 {1e3 * t1:.3f} ms/step, "
              f"np2 {1e3 * t2:.3f} ms/step; np1 breakdown {pct})")
        print(f"   16 ranks: model {m['speedup']:.2f}x (grid {m['grid'][0]}x{m['grid'][1]}), "
              f"Amdahl from S2 {kf:.2f}x (f = {f:.3f})")
    for variant in ("bare", "swimmer"):
        e = excess[variant]
        print(f"   {variant:8s} 2-rank excess over half the 1-rank step: "
              f"{1e6 * e['total']:.1f} us a step (" +
              ", ".join(f"{s} {1e6 * e[s]:+.1f}" for s in SECTIONS if s != "Output") +
              f"; Pair max - mean {1e6 * e['imbalance']:.1f})")
    print(f"fix swimmer's own 2-rank cost: {1e6 * own:.1f} us a step, {100 * own / t2_sw:.1f} % "
          f"of the swimmer's 2-rank step (a decomposition: without it the swimmer's "
          f"speedup would be {1 / (1 - own / t2_sw):.3f} x its measured one)")
    print(f"ratio swimmer/bare: {ratio:.3f} on 2 ranks (target >= 0.95: "
          f"{'met' if ratio >= 0.95 else 'NOT met'}), {ratio16:.3f} in the 16-rank model")
    print(f"wrote {out}")
    if a.keep:
        print(f"logs in {work}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
