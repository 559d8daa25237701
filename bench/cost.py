"""CPU cost of one swimmer scene in both engines (bench_dem_vs_edmd.py, bench_cost_size.py).

A scene is the examples' bulk scene (``examples/bulk/bulk.scene``, through
``sandswim.scene``) on a given bed: the same bed file, swimmer (the bed's
D+), stroke (F = 0.125), lid and gravity for both engines, with the outputs
that cost time switched off (no pictures, no dump, no restart files).  Both
engines run the same window of the first stroke, from the stroke's start
(t = 0) for ``fraction`` of a stroke (0.5: phases A and B).

* DEM: ``build/lmp_sandswim -in in.NAME -var steps N`` (N = the fraction of
  the deck's whole number of steps a stroke), in a child process.  Cost: the
  CPU time of LAMMPS' timed loop (its "Loop time" x its "% CPU use", which
  LAMMPS measures as process CPU over the loop; setup excluded), and the
  child's whole CPU time (``getrusage(RUSAGE_CHILDREN)``, setup included).
* EDMD: the engine through ``sandswim.edmd`` in a child process (the scene
  file the scene writes; ``tc`` as given): the CPU time (``time.process_time``)
  of ``run(window)`` (setup, including the relaxation of the DEM bed's
  overlaps, excluded and reported apart), the events and the child's whole
  CPU time.

CPU time, not wall time: the figures stay meaningful on a loaded machine
(they still vary by ~10% with the load, through caches and frequency).
"""

import json
import math
import os
import pathlib
import resource
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
BUILD = pathlib.Path(os.environ.get("SANDSWIM_BUILD", str(ROOT / "build")))
FREQUENCY = 0.125
TC = 1.0e-3


def scene(bed, work, name="bench", preset="medium", tc=TC, frequency=FREQUENCY, pair=None):
    """The bulk scene on ``bed`` (absolute paths), written for running in ``work``
    (``pair``: the grains' pair style, the scene key; default the decks')."""
    from sandswim.scene import Scene
    bed = pathlib.Path(bed).resolve()
    src = Scene.from_file(ROOT / "examples" / "bulk" / "bulk.scene")
    text = src.to_text()
    text = text.replace("data data.bulk", f"data {bed}", 1)
    text = text.replace("bed_info data.bulk.lmp", f"bed_info {bed}.lmp", 1)
    if f"data {bed}" not in text or f"bed_info {bed}.lmp" not in text:
        raise SystemExit("bench/cost.py: examples/bulk/bulk.scene no longer has the lines "
                         "'data data.bulk' and 'bed_info data.bulk.lmp'")
    s = Scene.from_text(text, name=name, base=str(work), source=f"{name}.scene")
    for key, value in (("image", "no"), ("dump", "none"), ("restart_every", 0),
                       ("run_strokes", 1), ("preset", preset), ("timestep", 0),
                       ("tc", tc), ("frequency", frequency)):
        s.set(key, value)
    if pair is not None:
        s.set("pair", pair)
    return s


def stroke_steps(s):
    """The deck's whole number of steps a stroke (scene_deck's rule, frames = 1)."""
    from sandswim.presets import preset_path, read_preset
    dt_max = float(read_preset(preset_path(s.get("preset")))["dt_preset"])
    return int(math.ceil(4.0 * s.period / dt_max / 4.0)) * 4


def _children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def dem(bed, work, preset="medium", fraction=0.5, name=None, pair=None, frequency=FREQUENCY):
    """DEM cost of ``fraction`` of the first stroke; a dict (see the module doc)."""
    from bench_mpi_speedup import parse_timing
    work = pathlib.Path(work)
    work.mkdir(parents=True, exist_ok=True)
    name = name or f"dem_{preset}" + (f"_{pair.replace('/', '_')}" if pair else "")
    s = scene(bed, work, name=name, preset=preset, pair=pair, frequency=frequency)
    deck = work / f"in.{name}"
    deck.write_text(s.lammps_deck())
    nsteps = stroke_steps(s)
    steps = int(round(fraction * nsteps))
    dt = 4.0 * s.period / nsteps
    log = work / f"log.{name}"
    argv = [str(BUILD / "lmp_sandswim"), "-in", deck.name, "-var", "steps", str(steps),
            "-log", log.name, "-screen", "none", "-nocite"]
    c0, t0 = _children_cpu(), time.perf_counter()
    out = subprocess.run(argv, cwd=work, capture_output=True, text=True)
    cpu_total, wall = _children_cpu() - c0, time.perf_counter() - t0
    text = log.read_text() if log.exists() else ""
    if out.returncode != 0:
        err = [ln for ln in (text + out.stderr).splitlines() if "ERROR" in ln]
        raise SystemExit(f"bench: DEM {preset} on {bed} failed: {err[:1]} (log {log})")
    blocks = parse_timing(text)
    loop = sum(b["loop"] for b in blocks)
    cpu_loop = sum(b["loop"] * (b["cpu_pct"] or 100.0) / 100.0 for b in blocks)
    sim_time = steps * dt
    builds = [int(ln.split("=")[1]) for ln in text.splitlines()
              if ln.startswith("Neighbor list builds =")]
    pair_share = [b["sections"]["Pair"]["pct"] for b in blocks
                  if "Pair" in b.get("sections", {})]
    return {"engine": "dem", "preset": preset, "atoms": blocks[-1]["atoms"], "steps": steps,
            "pair": s.get("pair", "default"),
            "pair_pct": pair_share[-1] if pair_share else float("nan"),
            "ns_per_grain_step": cpu_loop / (steps * blocks[-1]["atoms"]) * 1e9,
            "dt": dt, "sim_time": sim_time, "cpu_loop": cpu_loop, "cpu_total": cpu_total,
            "wall_loop": loop, "wall_total": wall, "period": s.period, "dplus": s.dplus,
            "cpu_per_time": cpu_loop / sim_time, "neighbor_builds": sum(builds),
            "cpu_per_stroke": cpu_loop / sim_time * 4.0 * s.period}


_EDMD_CHILD = r"""
import json, sys, time
from sandswim import edmd
scene, window = sys.argv[1], float(sys.argv[2])
c0 = time.process_time()
sim = edmd.from_scene_file(scene)
c1 = time.process_time()
e0 = sim.counters()
sim.run(window)
c2 = time.process_time()
e1 = sim.counters()
print(json.dumps({"setup_cpu": c1 - c0, "cpu": c2 - c1, "size": sim.size,
                  "events": e1["events"] - e0["events"],
                  "collisions": e1["collisions"] - e0["collisions"], "time": sim.time}))
"""


def edmd(bed, work, tc=TC, fraction=0.5, name=None, frequency=FREQUENCY):
    """EDMD cost of ``fraction`` of the first stroke; a dict (see the module doc)."""
    work = pathlib.Path(work)
    work.mkdir(parents=True, exist_ok=True)
    name = name or f"edmd_tc{tc:g}"
    s = scene(bed, work, name=name, tc=tc, frequency=frequency)
    path = work / f"{name}.edmd"
    path.write_text(s.edmd_scene())
    window = fraction * 4.0 * s.period
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(BUILD / "python"),
                                                    env.get("PYTHONPATH")) if p)
    c0, t0 = _children_cpu(), time.perf_counter()
    out = subprocess.run([sys.executable, "-c", _EDMD_CHILD, path.name, repr(window)],
                         cwd=work, capture_output=True, text=True, env=env)
    cpu_total, wall = _children_cpu() - c0, time.perf_counter() - t0
    if out.returncode != 0:
        raise SystemExit(f"bench: EDMD on {bed} failed: {out.stderr.strip()[-500:]}")
    r = json.loads(out.stdout.strip().splitlines()[-1])
    return {"engine": "edmd", "preset": f"tc {tc:g}", "atoms": r["size"], "steps": "",
            "dt": "", "sim_time": window, "cpu_loop": r["cpu"], "cpu_total": cpu_total,
            "wall_loop": "", "wall_total": wall, "period": s.period, "dplus": s.dplus,
            "setup_cpu": r["setup_cpu"], "events": r["events"], "collisions": r["collisions"],
            "events_per_disk_time": r["events"] / r["size"] / window,
            "cpu_per_time": r["cpu"] / window, "cpu_per_stroke": r["cpu"] / window * 4.0 * s.period}
