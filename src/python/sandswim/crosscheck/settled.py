"""Rung 3: a settled bed under the lid, DEM against EDMD.

One hard-disk bed, made by EDMD, is the initial state of every run.

* **The bed** (:func:`make_hard_disk_bed`): ``edmd.lattice_bed`` (``Spec.columns`` x
  ``Spec.layers`` sites, spacing 1.2, diameters uniform on 1 +- 0.15, periodic x, a floor
  at y = 0), thermalised at T = 0.1 and dropped under the paper's lid
  (line density 100, g = 1, grain restitution 0.7, TC t_c = 1e-3; floor
  and lid elastic).  It settles in chunks of ``settle_chunk`` time units,
  the lid height sampled ``settle_samples`` times a chunk; the bed counts
  as settled when the chunk-mean lid height changed by less than
  ``settle_tol`` (in grain diameters) from the chunk before, after at
  least ``settle_min_time``.  ``settle_tol`` = 1e-4 is a tenth of the hard preset's
  expected compaction (layers x p d/kn = 1.4e-3), so the EDMD's own creep
  cannot be taken for a DEM effect.  The state is written with
  :mod:`sandswim.datafile` (positions and velocities at %.17g, the lid
  height and the settling history in the header comments): hard disks,
  no overlaps (checked).
* **The runs** (:func:`run_one`), each from that file with the lid at the
  file's lid height and velocity 0: EDMD continues with the same scene;
  the DEM (LAMMPS, the preset's kn, Tsuji damping for e = 0.7, elastic
  floor ``fix wall/gran`` and ``fix wall/lid``, at ``dt_preset``) as in
  ``examples/bulk/in.bulk``.  Both relax for ``relax_time`` and are then
  averaged over ``window`` (``blocks`` blocks).  The DEM's lid relaxes with the
  drag ``damp`` = DAMP_PER_SQRT_KN sqrt(kn) of fix wall/lid (near critical
  for this bed's lid-on-bed mode, omega ~ 0.02 sqrt(kn); without it the
  heavy lid rings on the bed, medium: period 3.1, amplitude 0.18, hardly
  damped over 10 time units), then the fix is replaced
  by one without drag at the lid's height and velocity; the EDMD's lid
  needs none.
* **Measured** per block: the lid height (time mean: EDMD at ``snapshots``
  instants, DEM every step through ``fix ave/time``), the lid pressure
  (EDMD: ``pressures()["lid"]``, the lid's momentum transfer over the
  block; DEM: the mean of ``f_lid[4]`` over every step), the lid's
  velocity at the block's ends, and phi(y) in bins of one mean diameter
  from the floor: the area of the disks cut by each bin (exact circular
  segments; in the DEM an overlap is counted twice) over the bin's area,
  averaged over ``snapshots`` instants.  phi_bulk is the same estimate over
  the slab 2 d above the floor to 2 d below the lid.  Mean +- SEM over the
  blocks.

A conservation check: the lid's momentum over a block gives
P_lid = rho_wall (g + (v_end - v_start)/block) exactly (EDMD) and to the
order of the step (DEM), so in a steady state P_lid = rho_wall g = 100;
the EDMD floor carries that plus the bed's weight per width.

Regenerate ``results/crosscheck/settled.csv`` and ``settled_profile.csv``::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck settled --out results/crosscheck
"""

import dataclasses
import math
import pathlib
import time

import numpy as np

from . import read_csv, save_figure, write_csv
from .. import plotstyle
from .. import _model, presets
from .. import lammps_deck as L
from ..stats import mean_sem  # noqa: F401 (settled.mean_sem)

PAPER = _model.PAPER
LID_DENSITY = PAPER["LID_LINE_DENSITY"]
GRAVITY = PAPER["GRAVITY"]
RESTITUTION = PAPER["SAND_RESTITUTION"]
TC = PAPER["TC"]
DEM_PRESETS = ("soft", "medium", "stiff", "hard")
DAMP_PER_SQRT_KN = 0.04
WALL_MARGIN = 2.0            # the bulk: this many diameters away from the floor and the lid
BIN = 1.0                    # profile bin height (the mean diameter)


@dataclasses.dataclass(frozen=True)
class Spec:
    """The bed and the schedule of rung 3 (the default is the committed one)."""
    columns: int = 32
    layers: int = 14
    seed: int = 1
    spacing: float = 1.2               # the lattice's site spacing (edmd.lattice_bed)
    temperature: float = 0.1           # the lattice's initial velocities
    settle_chunk: float = 5.0
    settle_samples: int = 50
    settle_tol: float = 1e-4
    settle_min_time: float = 10.0
    settle_max_time: float = 100.0
    relax_time: float = 15.0
    window: float = 10.0
    blocks: int = 10
    snapshots: int = 10                # per block

    @property
    def block(self):
        return self.window / self.blocks


DEFAULT = Spec()


def segment_area_below(y, yc, r):
    """Area of the disks (centres yc, radii r) below the line y (element-wise).

    Example:
        >>> round(float(segment_area_below(0.0, 0.0, 1.0)), 12) == round(math.pi / 2, 12)
        True
    """
    u = np.clip((np.asarray(y, float) - yc) / r, -1.0, 1.0)
    return r * r * (u * np.sqrt(1.0 - u * u) + np.arcsin(u) + 0.5 * math.pi)


def area_in_slab(lo, hi, y, r):
    """Total area of the disks (heights y, radii r) between the lines lo and hi."""
    return float(np.sum(segment_area_below(hi, y, r) - segment_area_below(lo, y, r)))


def profile(y, r, width, edges):
    """phi in each bin [edges[k], edges[k+1]): disk area cut by the bin / bin area."""
    return np.array([area_in_slab(a, b, y, r) / (width * (b - a))
                     for a, b in zip(edges[:-1], edges[1:])])


def bulk_phi(y, r, width, lid_height, margin=WALL_MARGIN):
    """phi over the slab [margin, lid_height - margin]."""
    lo, hi = margin, lid_height - margin
    return area_in_slab(lo, hi, y, r) / (width * (hi - lo))


def bin_edges(lid_height):
    """Bins of one diameter from the floor to the first edge above the lid.

    Example:
        >>> list(bin_edges(2.5))
        [0.0, 1.0, 2.0, 3.0]
    """
    return np.arange(0.0, math.ceil(lid_height / BIN) * BIN + 0.5 * BIN, BIN)


def bed_path(out):
    return pathlib.Path(out) / "runs" / "settled_bed.data"


def read_bed(path):
    """The bed file as a system dict plus its ``lid_height`` and ``settled_at``."""
    from .. import datafile
    system = datafile.read_data_file(path)
    for c in system["comments"]:
        key, _, value = c.partition(" ")
        if key in ("lid_height", "lid_velocity", "settled_at"):
            system[key] = float(value)
    return system


def _edmd_scene(**extra):
    return dict(gravity=GRAVITY, lid=True, lid_density=LID_DENSITY,
                restitution_grain=RESTITUTION, tc=TC, **extra)


def make_hard_disk_bed(spec, path, progress=None):
    """Settle the EDMD bed and write it to ``path`` (see the module's text).

    ``progress``, if given, is called with one line of text per settling
    chunk (time, mean lid height, its change, CPU seconds so far)."""
    from .. import datafile, edmd
    lattice = edmd.lattice_bed(columns=spec.columns, layers=spec.layers, spacing=spec.spacing,
                               seed=spec.seed)
    sim = edmd.from_arrays(lattice, temperature=spec.temperature, seed=spec.seed,
                           **_edmd_scene())
    history, previous, cpu0 = [], None, time.process_time()
    while True:
        heights = []
        for _ in range(spec.settle_samples):
            sim.run(spec.settle_chunk / spec.settle_samples)
            heights.append(sim.lid_height)
        mean = float(np.mean(heights))
        change = abs(mean - previous) if previous is not None else float("inf")
        history.append((sim.time, mean, change))
        previous = mean
        if progress is not None:
            progress(f"settling: t {sim.time:.4g}, mean lid height {mean:.6f}, change "
                     f"{change:.3g} (tolerance {spec.settle_tol:g}), CPU "
                     f"{time.process_time() - cpu0:.1f} s")
        if sim.time >= spec.settle_min_time - 1e-9 and change < spec.settle_tol:
            break
        if sim.time >= spec.settle_max_time - 1e-9:
            raise RuntimeError(f"settled: the lid height still changed by {change:.3g} per "
                               f"{spec.settle_chunk} time units at t = {sim.time}")
    worst = sim.check_overlaps()["worst"]
    if worst > 1e-9:
        raise RuntimeError(f"settled: EDMD bed overlaps by {worst}")
    x, v, d = sim.positions(), sim.velocities(), 2.0 * sim.radii()
    box = list(lattice["box"])
    box[3] = max(box[3], sim.lid_height + 1.0)
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    datafile.write_data_file(
        tmp, x, d, datafile.density_column(1.0, d), box, velocities=v,
        title="sandswim crosscheck rung 3: a settled hard-disk bed under the lid",
        comments=[f"lid_height {sim.lid_height!r}", f"lid_velocity {sim.lid_velocity!r}",
                  f"settled_at {sim.time!r}",
                  f"made by EDMD: lattice_bed columns {spec.columns} layers {spec.layers} "
                  + (f"spacing {spec.spacing!r} " if spec.spacing != DEFAULT.spacing else "")
                  + f"seed {spec.seed}, temperature {spec.temperature}, gravity {GRAVITY}, "
                  f"lid_density {LID_DENSITY}, restitution_grain {RESTITUTION}, tc {TC}",
                  f"settled: chunk-mean lid height changed by < {spec.settle_tol} over "
                  f"{spec.settle_chunk} time units (after t >= {spec.settle_min_time})",
                  "settling (t, mean lid height, change): " + "; ".join(
                      f"{t:.4g} {h:.8f} {c:.2e}" for t, h, c in history),
                  f"worst overlap {worst!r}"])
    tmp.replace(path)
    write_info(path)          # last: the bed tool's completion mark (beds.load_bed)
    return path


def write_info(path):
    """The bed tool's info file ``PATH.lmp`` of an EDMD-made bed (``bed_preset
    edmd``: a hard-disk bed, which ``beds.insert_swimmer`` cuts a swimmer into),
    from the bed's own comments; written whole, after the bed."""
    from .. import beds
    bed = read_bed(path)
    x, d = np.array(bed["positions"], float), np.array(bed["diameters"], float)
    box = list(bed["box"])
    width, lid = box[1] - box[0], bed["lid_height"]
    seed = 0.0
    for c in bed["comments"]:
        words = c.split()
        if "seed" in words[:-1]:
            seed = float(words[words.index("seed") + 1].rstrip(","))
    worst = beds.overlaps(x, 0.5 * d, width, lid)
    values = {"bed_preset": beds.HARD_DISKS, "bed_seed": seed, "bed_width": width,
              "bed_ngrains": float(len(d)), "bed_surface": lid,
              "bed_phi": float(np.sum(math.pi * d ** 2 / 4.0)) / (width * lid),
              "bed_lid": 1.0, "bed_lid_height": lid,
              "bed_lid_velocity": float(bed.get("lid_velocity", 0.0)),
              "bed_lid_density": LID_DENSITY, "bed_overlap_grain": worst[0],
              "bed_overlap_bottom": worst[1], "bed_overlap_lid": worst[2]}
    final = beds.info_path(path)
    tmp = final.with_name(final.name + ".tmp")
    beds._write_info(path, values, [f"a hard-disk bed settled by EDMD under the lid "
                                    f"(sandswim.crosscheck.settled), {len(d)} grains"], path=tmp)
    tmp.replace(final)
    return final


def _edmd_blocks(bed, spec):
    """EDMD from the bed file: relax, then the window's blocks."""
    from .. import edmd
    sim = edmd.from_data_file(bed["path"], lid_height=bed["lid_height"], lid_velocity=0.0,
                              **_edmd_scene())
    width, edges = sim.box_width, bin_edges(bed["lid_height"])
    sim.run(spec.relax_time)
    yield "relaxed", None
    for _ in range(spec.blocks):
        cpu0, t0, v0 = time.process_time(), sim.time, sim.lid_velocity
        sim.reset_virial()
        heights, phis, bulks = [], [], []
        for _ in range(spec.snapshots):
            sim.run(spec.block / spec.snapshots)
            y, r = sim.positions()[:, 1], sim.radii()
            heights.append(sim.lid_height)
            phis.append(profile(y, r, width, edges))
            bulks.append(bulk_phi(y, r, width, sim.lid_height))
        p = sim.pressures()
        yield "block", dict(t_start=t0, t_end=sim.time, lid_height=float(np.mean(heights)),
                            lid_pressure=p["lid"], floor_pressure=p["floor"],
                            lid_velocity_start=v0, lid_velocity_end=sim.lid_velocity,
                            phi_bulk=float(np.mean(bulks)), cpu=time.process_time() - cpu0,
                            phi=np.mean(phis, axis=0))


def _dem_deck(bed, values, damp, grains="all", groups=(), pair_extra=(), fixes_extra=()):
    """The DEM deck of a settled bed under the lid (rungs 3 and 4): the preset's
    pair law, the floor and the lid (damped by ``damp``) on the atoms ``grains``;
    ``groups``, ``pair_extra`` and ``fixes_extra`` are a rung's own lines
    (built from :mod:`sandswim.lammps_deck`, as every deck of the package)."""
    return L.deck(
        L.header(),
        L.command("read_data", str(bed["path"])),
        list(groups),
        L.contact_law(values["kn_grain"], values["tsuji_grain"]),
        list(pair_extra),
        L.neighbor(),
        L.integrator(grains),
        L.gravity(GRAVITY, grains),
        L.floor(grains, values["kn_wall"]),
        L.lid(grains, values["kn_wall"], LID_DENSITY, height=bed["lid_height"], velocity=0.0,
              damp=damp),
        list(fixes_extra),
        L.command("timestep", values["dt_preset"]),
        L.command("thermo", "0"),
        L.command("run", "0"))


def _dem_blocks(bed, spec, preset):
    """LAMMPS from the bed file at the preset's dt_preset: relax, then the blocks."""
    import sandswim
    values = presets.read_preset(presets.preset_path(preset))
    dt, kn = values["dt_preset"], values["kn_grain"]
    edges = bin_edges(bed["lid_height"])
    width = bed["box"][1] - bed["box"][0]
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        lmp.commands_string(_dem_deck(bed, values, DAMP_PER_SQRT_KN * math.sqrt(kn)))
        lmp.command(f"run {int(round(spec.relax_time / dt))} pre no post no")
        h, v = lmp.extract_fix("lid", 0, 1, 0), lmp.extract_fix("lid", 0, 1, 1)
        lmp.commands_string(L.deck("unfix lid", L.lid("all", values["kn_wall"], LID_DENSITY,
                                                     height=h, velocity=v),
                                   "reset_timestep 0"))
        yield "relaxed", None
        every = max(1, int(round(spec.block / spec.snapshots / dt)))
        lmp.command(f"fix avg all ave/time 1 {every} {every} f_lid[1] f_lid[4]")
        lmp.command("run 0")
        t = spec.relax_time
        for _ in range(spec.blocks):
            cpu0, t0, v0 = time.process_time(), t, lmp.extract_fix("lid", 0, 1, 1)
            heights, pressures, phis, bulks = [], [], [], []
            for _ in range(spec.snapshots):
                lmp.command(f"run {every} pre no post no")
                t += every * dt
                n = lmp.extract_global("nlocal")
                y = np.array(lmp.numpy.extract_atom("x", nelem=n, dim=3))[:, 1]
                r = np.array(lmp.numpy.extract_atom("radius", nelem=n))
                heights.append(lmp.extract_fix("avg", 0, 1, 0))
                pressures.append(lmp.extract_fix("avg", 0, 1, 1))
                phis.append(profile(y, r, width, edges))
                bulks.append(bulk_phi(y, r, width, lmp.extract_fix("lid", 0, 1, 0)))
            yield "block", dict(t_start=t0, t_end=t,
                                lid_height=float(np.mean(heights)),
                                lid_pressure=float(np.mean(pressures)),
                                floor_pressure=float("nan"), lid_velocity_start=v0,
                                lid_velocity_end=lmp.extract_fix("lid", 0, 1, 1),
                                phi_bulk=float(np.mean(bulks)), cpu=time.process_time() - cpu0,
                                phi=np.mean(phis, axis=0))
    finally:
        lmp.close()


BLOCK_COLUMNS = ("block", "t_start", "t_end", "lid_height", "lid_pressure", "floor_pressure",
                 "lid_velocity_start", "lid_velocity_end", "phi_bulk", "cpu")


def run_path(out, engine):
    return pathlib.Path(out) / "runs" / f"settled_{engine}.csv"


def engines(dem_presets=DEM_PRESETS):
    return ["edmd"] + [f"dem_{p}" for p in dem_presets]


def run_one(out, engine, spec=DEFAULT, tick=None):
    """One engine ("edmd" or "dem_PRESET") -> its block file (skipped when it exists).

    ``tick(fraction)`` is called as the run advances (for a progress bar)."""
    path = run_path(out, engine)
    if path.exists():
        return path, False
    bed_file = bed_path(out)
    if not bed_file.exists():
        make_hard_disk_bed(spec, bed_file)
    bed = read_bed(bed_file)
    bed["path"] = str(bed_file)
    edges = bin_edges(bed["lid_height"])
    if engine == "edmd":
        blocks = _edmd_blocks(bed, spec)
        note = f"EDMD: restitution_grain {RESTITUTION}, tc {TC}, lid and floor elastic"
    else:
        preset = engine.split("_", 1)[1]
        blocks = _dem_blocks(bed, spec, preset)
        v = presets.read_preset(presets.preset_path(preset))
        note = (f"DEM {preset}: kn {v['kn_grain']!r}, dt {v['dt_preset']!r}, relaxed with lid "
                f"damp {DAMP_PER_SQRT_KN * math.sqrt(v['kn_grain'])!r}, then none")
    rows, frac = [], 1.0 / (spec.blocks + spec.relax_time / spec.block)
    for kind, b in blocks:
        if tick:
            tick(frac * (spec.relax_time / spec.block if kind == "relaxed" else 1.0))
        if kind == "block":
            rows.append([len(rows) + 1] + [b[k] for k in BLOCK_COLUMNS[1:]] + list(b["phi"]))
    header = list(BLOCK_COLUMNS) + [f"phi_{a:g}_{b:g}" for a, b in zip(edges[:-1], edges[1:])]
    write_csv(path, header, rows, [
        f"engine {engine}", note, f"bed {bed_file.name}: lid_height {bed['lid_height']!r}",
        f"relax {spec.relax_time}, window {spec.window} in {spec.blocks} blocks, "
        f"{spec.snapshots} snapshots a block",
        "phi_A_B: disk area cut by the bin [A, B) / bin area (overlaps counted twice); "
        f"phi_bulk: the slab [{WALL_MARGIN}, lid - {WALL_MARGIN}]"])
    return path, True


def read_run(path):
    rows = read_csv(path)
    cols = {k: np.array([r[k] for r in rows], float) for k in rows[0]}
    return cols


TABLE_COLUMNS = ("engine", "preset", "kn", "dt", "lid_height", "lid_height_sem",
                 "lid_drop", "lid_drop_sem", "layers_pd_over_kn", "lid_pressure",
                 "lid_pressure_sem", "momentum_check", "floor_pressure", "floor_pressure_sem",
                 "phi_bulk", "phi_bulk_sem", "cpu_per_time")


def gather(out, dem_presets=DEM_PRESETS, spec=DEFAULT):
    """Write ``settled.csv`` and ``settled_profile.csv`` from the run files."""
    out = pathlib.Path(out)
    runs = {e: read_run(run_path(out, e)) for e in engines(dem_presets)
            if run_path(out, e).exists()}
    if "edmd" not in runs:
        return None
    bed = read_bed(bed_path(out))
    width = bed["box"][1] - bed["box"][0]
    weight = float(np.sum(np.pi * bed["diameters"] ** 2 / 4.0)) * GRAVITY / width
    h_edmd = mean_sem(runs["edmd"]["lid_height"])
    rows = []
    for engine, c in runs.items():
        preset = engine.split("_", 1)[1] if engine != "edmd" else "-"
        values = presets.read_preset(presets.preset_path(preset)) if preset != "-" else {}
        kn = values.get("kn_grain", float("inf"))
        span = c["t_end"] - c["t_start"]
        # the lid's momentum balance: P = rho (g + dv/dt), each block
        expected = LID_DENSITY * (GRAVITY + (c["lid_velocity_end"] - c["lid_velocity_start"])
                                  / span)
        check = float(np.max(np.abs(c["lid_pressure"] - expected)))
        h, h_sem = mean_sem(c["lid_height"])
        drop = (h_edmd[0] - h, math.hypot(h_edmd[1], h_sem))
        rows.append((engine, preset, kn, values.get("dt_preset", 0.0),
                     h, h_sem, *drop,
                     spec.layers * (LID_DENSITY * GRAVITY) * 1.0 / kn,
                     *mean_sem(c["lid_pressure"]), check,
                     *mean_sem(c["floor_pressure"]), *mean_sem(c["phi_bulk"]),
                     float(np.sum(c["cpu"]) / np.sum(span))))
    table = out / "settled.csv"
    write_csv(table, TABLE_COLUMNS, rows, [
        f"rung 3: a settled bed under the lid; {len(bed['diameters'])} grains (1 +- 0.15), "
        f"width {width:g}, lid line density {LID_DENSITY:g}, g {GRAVITY:g}; "
        f"one EDMD-made hard-disk bed ({bed_path(out).name}, lid at {bed['lid_height']:.6f})",
        f"mean +- SEM over {spec.blocks} blocks of {spec.block:g} after {spec.relax_time:g} of "
        "relaxation; lid_drop = EDMD lid height - this one (SEMs in quadrature)",
        "layers_pd_over_kn: layers x p d/kn with p = rho_wall g (the overlap scaling); "
        "momentum_check: max over blocks |P_lid - rho_wall (g + dv_lid/block)|",
        f"floor_pressure (EDMD): expected rho_wall g + bed weight/width = "
        f"{LID_DENSITY * GRAVITY + weight!r}; phi_bulk: slab {WALL_MARGIN} d from each wall",
        "cpu_per_time: CPU seconds per simulated time unit over the window (one core)",
        "regenerate: python -m sandswim.crosscheck settled --out results/crosscheck"])
    edges = bin_edges(bed["lid_height"])
    names = [k for k in next(iter(runs.values())) if k.startswith("phi_") and k != "phi_bulk"]
    header, cols = ["y_lo", "y_hi", "y"], [edges[:-1], edges[1:], 0.5 * (edges[:-1] + edges[1:])]
    for engine, c in runs.items():
        stats = [mean_sem(c[k]) for k in names]
        header += [f"phi_{engine}", f"phi_{engine}_sem"]
        cols += [np.array([s[0] for s in stats]), np.array([s[1] for s in stats])]
    write_csv(out / "settled_profile.csv", header,
              [[float(col[i]) for col in cols] for i in range(len(names))], [
                  "rung 3: phi(y), bins of one mean diameter from the floor; disk area cut by "
                  "the bin / bin area (exact segments; DEM overlaps counted twice); "
                  f"mean +- SEM over {spec.blocks} blocks, {spec.snapshots} snapshots a block",
                  "regenerate: python -m sandswim.crosscheck settled --out results/crosscheck"])
    return table


# rough CPU seconds per simulated time unit and grain (this VM), for the progress bar
def _cost(engine, spec):
    grains = spec.columns * spec.layers
    if engine == "edmd":
        per_time = 2.2e-3 * grains
    else:
        dt = presets.read_preset(presets.preset_path(engine.split("_", 1)[1]))["dt_preset"]
        per_time = 1.1e-7 * grains / dt
    return per_time * (spec.relax_time + spec.window)


def sweep(out, dem_presets=DEM_PRESETS, spec=DEFAULT, progress=True):
    """The bed (if missing), EDMD and every DEM preset not yet done, then the tables."""
    jobs = engines(dem_presets)
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            todo = [e for e in jobs if not run_path(out, e).exists()]
            bar = tqdm(total=sum(_cost(e, spec) for e in todo), desc="settled",
                       bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s of CPU (estimated) "
                       "[{elapsed}<{remaining}{postfix}]")
        except ImportError:
            bar = None
    for engine in jobs:
        cost = _cost(engine, spec)
        if bar is not None:
            bar.set_postfix_str(engine)
        path, ran = run_one(out, engine, spec,
                            tick=(lambda f, c=cost: bar.update(f * c)) if bar else None)
        if bar is None and progress:
            print(f"{path}: {'written' if ran else 'exists, skipped'}", flush=True)
    if bar is not None:
        bar.close()
    return gather(out, dem_presets, spec)


@plotstyle.styled
def plot(out, path):
    """Figure: phi(y) of every run, and the DEM's lid drop against kn.
    Writes PNG and PDF; returns ``path``."""
    plt = plotstyle.pyplot()
    out = pathlib.Path(out)
    prof = read_csv(out / "settled_profile.csv")
    table = read_csv(out / "settled.csv")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
    y = np.array([r["y"] for r in prof])
    for row in table:
        key = f"phi_{row['engine']}"
        style = "-o" if row["engine"] == "edmd" else "--o"
        name = ("EDMD, $t_c = 10^{-3}$" if row["engine"] == "edmd"
                else plotstyle.setting_label(row["engine"]))
        ax.plot([r[key] for r in prof], y, style, ms=3,
                color=plotstyle.PRESET_COLOURS.get(row["preset"], "k"),
                label=f"{name} (lid at {row['lid_height']:.3f})")
    ax.set_xlabel("packing fraction φ (disk area in the bin / bin area)")
    ax.set_ylabel(plotstyle.axis_label("height $y$ (bin centre)", "length"))
    plotstyle.legend(ax)
    dem = [r for r in table if r["engine"] != "edmd"]
    kn = np.array([r["kn"] for r in dem])
    bx.set_xscale("log")
    bx.set_yscale("log")
    plotstyle.errorbar(bx, kn, [r["lid_drop"] for r in dem], [r["lid_drop_sem"] for r in dem],
                       fmt="o", label="DEM: the lid's drop below EDMD's")
    bx.plot(kn, [r["layers_pd_over_kn"] for r in dem], "k:", label="layers × p d / k_n")
    bx.set_xlabel(plotstyle.axis_label("grain stiffness $k_n$", r"$\rho g d$"))
    bx.set_ylabel(plotstyle.axis_label("lid drop", "length"))
    return save_figure(fig, path, "Rung 3: a settled bed under the lid, one EDMD-made bed, "
                       "both engines", (bx,))
