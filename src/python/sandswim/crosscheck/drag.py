"""Rung 4: drag on a slowly moving large disk, DEM against EDMD.

One EDMD-made bed is the initial state of every run (:func:`make_drag_bed`):

* **The bed**: rung 3's recipe (:func:`sandswim.crosscheck.settled.make_hard_disk_bed`
  with ``Spec.bed``: ``edmd.lattice_bed`` of 20 x 14 sites, diameters
  1 +- 0.15, settled under the paper's lid, g = 1, restitution 0.7, TC
  t_c = 1e-3).  A disk of diameter ``Spec.diameter`` (area density 1, type 2,
  the last atom) is put at ``Spec.depth`` of the lid height, a quarter of
  the box from its left edge; the grains it would overlap (gap
  ``Spec.clearance``) are removed.  EDMD settles the bed again around the
  disk, held at rest as a driven disk of velocity 0, for ``Spec.resettle``
  time units; that state (positions, velocities, the lid height) is the
  file every run starts from: hard disks, no overlaps (checked).
* **The drive**: the disk moves at a constant speed V along +x, whatever
  hits it (EDMD: the driven disk, infinitely massive in its collisions,
  elastic like a swimmer disk, no gravity; DEM: ``fix move linear V 0 0``,
  its contacts through ``pair granular`` with the preset's elastic
  swimmer stiffness ``kn_swimmer``).  The floor and lid are frictionless and
  the box periodic in x, so nothing but the disk acts on the bed along x:
  left alone the bed would be dragged along (its mass is about 200, the
  drag a few hundred).  Both engines hold it as a container's walls would,
  by removing the grains' mean x velocity every ``Spec.momentum_every``
  (EDMD: scene key ``momentum_every``; DEM: ``fix momentum N linear 1 0 0``
  on the grains); between two removals the bed picks up a few per cent of
  the slowest V.
* **The speeds**, ``Spec.speeds`` = 0.1, 0.3 and 1 grain diameters per
  time unit, a decade: in the paper's strokes the disk that is dragged
  (the anterior one in phase A) moves by Delta L0 = 1.25 D+ in
  T = D+/(4F), at 5F, so these are the drag phases of F = 0.02, 0.06 and
  0.2, the slow half of the paper's range, up to sqrt(g d) = 1.
* **The runs**: EDMD at t_c = 1e-3 (the paper's) and 1e-2; the DEM at the
  medium and stiff presets' dt_preset (its lid damped while it relaxes for
  ``Spec.relax`` with the disk held, as in rung 3).  The disk first moves
  ``Spec.transient`` (the start-up transient, discarded), then
  ``Spec.window`` in ``Spec.blocks`` blocks of equal distance.
* **Measured** per block: the mean force on the disk, F_x and F_y (EDMD:
  the change of ``driven()["impulse"]`` over the block's time; DEM: the
  mean over every step of ``compute reduce sum fx fy`` of the disk, taken
  at the end of the step, after the step's forces); the drag is -F_x; the
  mean lid height; the drive's power (EDMD: ``driven()["work"]`` per time);
  CPU seconds of the process.  Mean +- SEM over the blocks.

Regenerate ``results/crosscheck/drag.csv``::

    PYTHONPATH=build/python nice -n 5 /usr/bin/python3 -m sandswim.crosscheck drag \\
        --out results/crosscheck --figure docs/accuracy_cost_drag.png
"""

import dataclasses
import math
import pathlib
import time

import numpy as np

from . import read_csv, write_csv
from . import settled
from .runs import run_all
from .. import plotstyle, presets
from .. import lammps_deck as L

GRAVITY = settled.GRAVITY
LID_DENSITY = settled.LID_DENSITY
SPEEDS = (0.1, 0.3, 1.0)
EDMD_TCS = (1e-3, 1e-2)
DEM_PRESETS = ("medium", "stiff")


@dataclasses.dataclass(frozen=True)
class Spec:
    """The bed, the disk and the schedule of rung 4 (the default is the committed one)."""
    bed: settled.Spec = settled.Spec(columns=20, layers=14, seed=1)
    diameter: float = 4.0
    depth: float = 0.5                 # the disk's height / the lid's
    clearance: float = 0.05            # grains closer than this to the disk are removed
    resettle: float = 5.0              # EDMD, the disk held, after the insertion
    relax: float = 5.0                 # DEM only: the disk held, the lid damped
    transient: float = 1.0             # distance discarded
    window: float = 4.0                # distance measured (one disk diameter)
    blocks: int = 4
    momentum_every: float = 0.002
    speeds: tuple = SPEEDS

    @property
    def block(self):
        return self.window / self.blocks


DEFAULT = Spec()


def bed_path(out):
    return pathlib.Path(out) / "runs" / "drag_bed.data"


def _settled_bed_path(out):
    return pathlib.Path(out) / "runs" / "drag_settled_bed.data"


def make_drag_bed(spec, out):
    """The settled bed (rung 3's recipe), the disk put in, settled again; its path."""
    from .. import datafile, edmd
    base = _settled_bed_path(out)
    if not base.exists():
        settled.make_hard_disk_bed(spec.bed, base)
    bed = settled.read_bed(base)
    x, d = np.asarray(bed["positions"], float), np.asarray(bed["diameters"], float)
    box = list(bed["box"])
    width = box[1] - box[0]
    cx, cy = box[0] + 0.25 * width, box[2] + spec.depth * (bed["lid_height"] - box[2])
    dx = x[:, 0] - cx
    dx -= width * np.round(dx / width)
    keep = np.hypot(dx, x[:, 1] - cy) >= 0.5 * (spec.diameter + d) + spec.clearance
    ids = [int(i) for i in np.asarray(bed["ids"])[keep]]
    disk_id = int(max(bed["ids"])) + 1
    pos = np.vstack([x[keep], [[cx, cy]]])
    dia = np.append(d[keep], spec.diameter)
    vel = np.vstack([np.asarray(bed["velocities"], float)[keep], [[0.0, 0.0]]])
    types = [1] * len(ids) + [2]
    sim = edmd.from_arrays(positions=pos, diameters=dia,
                           densities=datafile.density_column(1.0, dia), box=box,
                           velocities=vel, ids=ids + [disk_id], types=types,
                           **settled._edmd_scene(lid_height=bed["lid_height"], lid_velocity=0.0,
                                                 driven=disk_id, driven_vx=0.0,
                                                 driven_vy=0.0))
    sim.run(spec.resettle)
    worst = sim.check_overlaps()["worst"]
    if worst > 1e-9:
        raise RuntimeError(f"drag: EDMD bed overlaps by {worst}")
    path = bed_path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    v = sim.velocities()
    v[-1] = 0.0
    datafile.write_data_file(
        tmp, sim.positions(), 2.0 * sim.radii(), datafile.density_column(1.0, 2.0 * sim.radii()),
        box, velocities=v, ids=sim.ids(), types=sim.types(),
        title="sandswim crosscheck rung 4: a settled bed under the lid around a large disk",
        comments=[f"lid_height {sim.lid_height!r}", f"lid_velocity {sim.lid_velocity!r}",
                  f"disk_id {disk_id}", f"disk_diameter {spec.diameter!r}",
                  f"disk_x {cx!r}", f"disk_y {cy!r}",
                  f"from {base.name} (rung 3's recipe: columns {spec.bed.columns} layers "
                  f"{spec.bed.layers} seed {spec.bed.seed}): the disk put at depth "
                  f"{spec.depth} of the lid height, {int(np.sum(~keep))} grains within "
                  f"{spec.clearance} of it removed, settled again by EDMD with the disk held "
                  f"for {spec.resettle} time units",
                  f"worst overlap {worst!r}"])
    tmp.replace(path)
    return path


def read_bed(path):
    """The drag bed as a system dict with its lid height and disk (id, diameter, x, y)."""
    from .. import datafile
    system = datafile.read_data_file(path)
    for c in system["comments"]:
        key, _, value = c.partition(" ")
        if key in ("lid_height", "disk_diameter", "disk_x", "disk_y"):
            system[key] = float(value)
        elif key == "disk_id":
            system[key] = int(value)
    return system


def _blocks_edmd(bed, spec, speed, tc):
    from .. import edmd
    sim = edmd.from_data_file(
        bed["path"], **settled._edmd_scene(lid_height=bed["lid_height"], lid_velocity=0.0,
                                           driven=bed["disk_id"], driven_vx=float(speed),
                                           driven_vy=0.0, momentum_every=spec.momentum_every)
        | {"tc": tc})
    sim.run(spec.transient / speed)
    yield "transient", None
    snaps = 5
    for _ in range(spec.blocks):
        cpu0, d0, t0 = time.process_time(), sim.driven(), sim.time
        heights = []
        for _ in range(snaps):
            sim.run(spec.block / speed / snaps)
            heights.append(sim.lid_height)
        d1 = sim.driven()
        span = sim.time - t0
        yield "block", dict(t_start=t0, t_end=sim.time, x_start=d0["unwrapped"][0],
                            x_end=d1["unwrapped"][0],
                            force_x=(d1["impulse"][0] - d0["impulse"][0]) / span,
                            force_y=(d1["impulse"][1] - d0["impulse"][1]) / span,
                            power=(d1["work"] - d0["work"]) / span,
                            lid_height=float(np.mean(heights)),
                            collisions=d1["collisions"] - d0["collisions"],
                            cpu=time.process_time() - cpu0)


def _dem_deck(bed, values, damp, hold_steps):
    """Rung 3's deck (``settled._dem_deck``) with the disk: its group, its elastic
    contact with the grains, the bed held in x, the disk moved, its force."""
    return settled._dem_deck(
        bed, values, damp, grains="grains",
        groups=[L.command("group", "grains type 1"), L.command("group", "disk type 2")],
        pair_extra=L.elastic_pair("1 2", values["kn_swimmer"]),
        fixes_extra=[L.command("fix", "hold grains momentum", hold_steps, "linear 1 0 0"),
                     L.command("fix", "move disk move linear 0.0 0.0 0.0"),
                     L.command("compute", "drag disk reduce sum fx fy"),
                     L.command("compute", "xu disk property/atom xu"),
                     L.command("compute", "disk_x disk reduce sum c_xu")])


def _blocks_dem(bed, spec, speed, preset, log="none"):
    import sandswim
    values = presets.read_preset(presets.preset_path(preset))
    dt = values["dt_preset"]
    hold = max(1, int(round(spec.momentum_every / dt)))
    lmp = sandswim.lammps(cmdargs=["-log", str(log), "-screen", "none", "-nocite"])
    try:
        lmp.commands_string(_dem_deck(bed, values,
                                      settled.DAMP_PER_SQRT_KN * math.sqrt(values["kn_grain"]),
                                      hold))
        lmp.command(f"run {int(round(spec.relax / dt))} pre no post no")
        h, v = lmp.extract_fix("lid", 0, 1, 0), lmp.extract_fix("lid", 0, 1, 1)
        lmp.commands_string(L.deck(
            "unfix lid", L.lid("grains", values["kn_wall"], LID_DENSITY, height=h, velocity=v),
            "unfix move", "reset_timestep 0",
            L.command("fix", "move disk move linear", float(speed), "0.0 0.0")))
        # (fix move after reset_timestep: it counts its time from its creation step)
        # (a full setup: the fixes and the timestep changed)
        lmp.command(f"run {int(round(spec.transient / speed / dt))} post no")
        yield "transient", None
        steps = int(round(spec.block / speed / dt))
        lmp.command(f"fix avg all ave/time 1 {steps} {steps} c_drag[1] c_drag[2] f_lid[1]")
        lmp.command("run 0 post no")
        t = spec.transient / speed
        for k in range(spec.blocks):
            cpu0, x0 = time.process_time(), lmp.extract_compute("disk_x", 0, 0)
            lmp.command(f"run {steps} pre no post no")
            fx, fy = lmp.extract_fix("avg", 0, 1, 0), lmp.extract_fix("avg", 0, 1, 1)
            yield "block", dict(t_start=t, t_end=t + steps * dt, x_start=x0,
                                x_end=lmp.extract_compute("disk_x", 0, 0),
                                force_x=fx, force_y=fy, power=-fx * speed,
                                lid_height=lmp.extract_fix("avg", 0, 1, 2),
                                collisions=float("nan"), cpu=time.process_time() - cpu0)
            t += steps * dt
    finally:
        lmp.close()


BLOCK_COLUMNS = ("block", "t_start", "t_end", "x_start", "x_end", "force_x", "force_y",
                 "power", "lid_height", "collisions", "cpu")


def engines(tcs=EDMD_TCS, dem_presets=DEM_PRESETS):
    return [f"edmd_tc{tc:g}" for tc in tcs] + [f"dem_{p}" for p in dem_presets]


def run_path(out, engine, speed):
    return pathlib.Path(out) / "runs" / f"drag_{engine}_v{speed:g}.csv"


def run_one(out, engine, speed, spec=DEFAULT):
    """One engine ("edmd_tcX" or "dem_PRESET") at one speed -> its block file (skipped when it
    exists).  A DEM run goes in a forked child: a LAMMPS ERROR ends its process (the pinned
    LAMMPS has no C++ exceptions), so the child's log gives the error to a RuntimeError here
    and the sweep's process survives."""
    path = run_path(out, engine, speed)
    if path.exists():
        return path, False
    if engine.startswith("dem_"):
        import multiprocessing
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            log = pathlib.Path(tmp) / "log.lammps"
            child = multiprocessing.get_context("fork").Process(
                target=_run_one, args=(out, engine, speed, spec, str(log)))
            child.start()
            child.join()
            if child.exitcode != 0:
                errors = [line.strip() for line in log.read_text(errors="replace").splitlines()
                          if line.startswith("ERROR")] if log.exists() else []
                raise RuntimeError(f"drag: {engine} at speed {speed:g} stopped (exit "
                                   f"{child.exitcode}): {errors[-1] if errors else 'no log'}")
        return path, True
    return _run_one(out, engine, speed, spec)


def _run_one(out, engine, speed, spec, log="none"):
    path = run_path(out, engine, speed)
    bed_file = bed_path(out)
    if not bed_file.exists():
        make_drag_bed(spec, out)
    bed = read_bed(bed_file)
    bed["path"] = str(bed_file)
    cpu0 = time.process_time()
    if engine.startswith("edmd_tc"):
        tc = float(engine[len("edmd_tc"):])
        blocks = _blocks_edmd(bed, spec, speed, tc)
        note = (f"EDMD: driven disk, restitution_grain {settled.RESTITUTION}, tc {tc!r}, "
                "disk contacts elastic, lid and floor elastic")
    else:
        preset = engine.split("_", 1)[1]
        v = presets.read_preset(presets.preset_path(preset))
        blocks = _blocks_dem(bed, spec, speed, preset, log)
        note = (f"DEM {preset}: kn {v['kn_grain']!r}, disk contacts kn_swimmer "
                f"{v['kn_swimmer']!r} elastic, dt {v['dt_preset']!r}; relaxed {spec.relax} with "
                f"the disk held and lid damp "
                f"{settled.DAMP_PER_SQRT_KN * math.sqrt(v['kn_grain'])!r}, then none")
    rows = []
    for kind, b in blocks:
        if kind == "block":
            rows.append([len(rows) + 1] + [b[k] for k in BLOCK_COLUMNS[1:]])
    total = time.process_time() - cpu0
    write_csv(path, BLOCK_COLUMNS, rows, [
        f"engine {engine}", f"speed {speed!r}", note,
        f"bed {bed_file.name}: lid_height {bed['lid_height']!r}, disk {bed['disk_id']} of "
        f"diameter {bed['disk_diameter']!r}",
        f"transient {spec.transient} then window {spec.window} in {spec.blocks} blocks "
        f"(distances); grains' mean x velocity removed every {spec.momentum_every}",
        f"cpu_total {total!r}",
        "force_x, force_y: mean force of the grains on the disk over the block; drag = -force_x"])
    return path, True


def read_run(path):
    rows = read_csv(path)
    cols = {k: np.array([r[k] for r in rows], float) for k in rows[0]}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if line.startswith("# cpu_total "):
                cols["cpu_total"] = float(line.split()[-1])
    return cols


TABLE_COLUMNS = ("engine", "setting", "speed", "drag", "drag_sem", "force_y", "force_y_sem",
                 "lid_height", "lid_height_sem", "blocks", "cpu_run", "cpu_per_time",
                 "cpu_per_distance")


def _setting(engine):
    if engine.startswith("edmd_tc"):
        return "EDMD", f"t_c = {engine[len('edmd_tc'):]}"
    preset = engine.split("_", 1)[1]
    v = presets.read_preset(presets.preset_path(preset))
    return "DEM", f"{preset} (kn {v['kn_grain']:g}, dt {v['dt_preset']:g})"


def gather(out, engine_list=None, spec=DEFAULT):
    """Write ``drag.csv`` (one row per engine and speed) from the run files; its path."""
    out = pathlib.Path(out)
    rows = []
    for engine in engine_list or engines():
        for speed in spec.speeds:
            path = run_path(out, engine, speed)
            if not path.exists():
                continue
            c = read_run(path)
            kind, setting = _setting(engine)
            span = float(np.sum(c["t_end"] - c["t_start"]))
            rows.append((engine, setting, speed, *settled.mean_sem(-c["force_x"]),
                         *settled.mean_sem(c["force_y"]), *settled.mean_sem(c["lid_height"]),
                         len(c["force_x"]), c.get("cpu_total", float(np.sum(c["cpu"]))),
                         float(np.sum(c["cpu"]) / span),
                         float(np.sum(c["cpu"]) / (spec.window))))
    table = out / "drag.csv"
    write_csv(table, TABLE_COLUMNS, rows, [
        "rung 4: drag on a large disk (diameter "
        f"{spec.diameter:g}) pulled at constant speed along +x through a settled bed under "
        f"the lid ({bed_path(out).name}); the bed held by removing its mean x velocity every "
        f"{spec.momentum_every:g}",
        f"drag = -mean F_x of the grains on the disk; mean +- SEM over {spec.blocks} blocks of "
        f"{spec.block:g} in distance after a transient of {spec.transient:g}",
        "cpu_run: CPU seconds of the whole run (bed read, transient, window; DEM: its "
        "relaxation too); cpu_per_time: CPU s per simulated time unit over the window; "
        "cpu_per_distance: CPU s per unit distance of the disk over the window",
        "regenerate: python -m sandswim.crosscheck drag --out results/crosscheck"])
    return table


def fits(out):
    """Per engine: F = F0 + c v (weighted least squares) and F = A v^b (on log F), with errors."""
    table = read_csv(pathlib.Path(out) / "drag.csv")
    result = {}
    for engine in dict.fromkeys(r["engine"] for r in table):
        rs = [r for r in table if r["engine"] == engine]
        if len(rs) < 3:
            continue
        v = np.array([r["speed"] for r in rs])
        f = np.array([r["drag"] for r in rs])
        s = np.array([max(r["drag_sem"], 1e-12) for r in rs])
        result[engine] = dict(linear=_wls(v, f, s), power=_wls(np.log(v), np.log(f), s / f),
                              slow=_wls(v[:-1], f[:-1], s[:-1]) if len(rs) > 3 else None,
                              slow_power=(_wls(np.log(v[:-1]), np.log(f[:-1]), s[:-1] / f[:-1])
                                          if len(rs) > 3 else None))
    return result


def _wls(x, y, s):
    """y = a + b x, weights 1/s^2: (a, sigma_a, b, sigma_b, chi2/dof); errors scaled by
    sqrt(chi2/dof) when it exceeds 1."""
    w = 1.0 / s ** 2
    A = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    a, b = cov @ (A.T @ (w * y))
    dof = max(len(x) - 2, 1)
    chi2 = float(np.sum(w * (y - a - b * x) ** 2)) / dof
    scale = math.sqrt(max(chi2, 1.0))
    return (float(a), float(math.sqrt(cov[0, 0]) * scale), float(b),
            float(math.sqrt(cov[1, 1]) * scale), chi2)


def sweep(out, engine_list=None, spec=DEFAULT, progress=True):
    """The bed (if missing) and every engine and speed not yet done, then the table."""
    engine_list = engine_list or engines()
    if not bed_path(out).exists():
        make_drag_bed(spec, out)
    # slowest speed last: the bar moves early and the costly runs come at the end
    jobs = [(out, e, v, spec) for v in sorted(spec.speeds, reverse=True) for e in engine_list]
    run_all(jobs, run_one, lambda o, e, v, s: f"{e} v {v:g}", "drag", progress=progress)
    return gather(out, engine_list, spec)


@plotstyle.styled
def plot(out, path):
    """Figure: the drag against the speed, both engines, and their cost.
    Writes PNG and PDF; returns ``path``."""
    plt = plotstyle.pyplot()
    table = read_csv(pathlib.Path(out) / "drag.csv")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.5, 4.2))
    styles = {"edmd_tc0.001": "k-o", "edmd_tc0.01": "k--s", "dem_medium": "C0-^",
              "dem_stiff": "C1-v"}
    for engine in dict.fromkeys(r["engine"] for r in table):
        rs = [r for r in table if r["engine"] == engine]
        v = [r["speed"] for r in rs]
        label = plotstyle.setting_label(engine)
        if engine.startswith("dem_"):
            values = presets.read_preset(presets.preset_path(engine.split("_", 1)[1]))
            dt = plotstyle.power_of_ten(float(f"{values['dt_preset']:.2g}"))
            label += (f" ($k_n = {plotstyle.power_of_ten(values['kn_grain'])}$, "
                      f"$\\Delta t = {dt}$)")
        ax.errorbar(v, [r["drag"] for r in rs], yerr=[r["drag_sem"] for r in rs],
                    fmt=styles.get(engine, "-o"), ms=4, capsize=3, label=label)
        bx.loglog(v, [r["cpu_per_distance"] for r in rs], styles.get(engine, "-o"), ms=4,
                  label=label)
    ax.set_xscale("log")
    ax.set_xlabel(plotstyle.axis_label("pulling speed $V$", "velocity"))
    ax.set_ylabel(plotstyle.axis_label(r"drag $-\langle F_x \rangle$", "force"))
    ax.axvline(1.0, color="grey", lw=0.5)
    ax.text(1.0, 0.02, r"$\sqrt{g d}$ ", color="grey", fontsize=8, ha="right",
            transform=ax.get_xaxis_transform())
    ax.set_title("drag (mean ± SEM over blocks)")
    bx.set_xlabel(plotstyle.axis_label("pulling speed $V$", "velocity"))
    bx.set_ylabel(plotstyle.axis_label("cost", "cpu_per_length"))
    bx.set_title("cost per unit distance pulled")
    fig.suptitle("Rung 4: the drag on a disk (diameter 4 d) pulled through the bed under the "
                 "lid")
    fig.tight_layout()
    plotstyle.figure_legend(fig, [ax], ncol=2)
    return plotstyle.save(fig, path)[0]
