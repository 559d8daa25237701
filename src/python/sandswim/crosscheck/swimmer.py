"""Rung 5: the swimmer in a small bulk scene, DEM against EDMD, with error bars.

One hard-disk bed per seed, made by EDMD, is the initial state of every run of
that seed, in both engines.

* **The bed** (:func:`make_swimmer_bed`): rung 3's recipe (:func:`settled.make_hard_disk_bed`:
  ``edmd.lattice_bed`` of ``Profile.columns`` x ``Profile.layers`` sites,
  thermalised at T = 0.1, dropped under the paper's lid, TC t_c = 1e-3, settled
  until the chunk-mean lid height changes by < 1e-4 in 5 time units) with the
  profile's seed.  Then the swimmer is inserted in its start shape (posterior
  D+, anterior D- = D+/2 at L0- = 2.5 D- ahead of it, the paper's proportions
  from ``sandswim._model``; axis horizontal, swimming in +x, the bond midpoint
  at mid-width and mid-height between the floor and the lid) by **removing
  every grain that overlaps either swimmer disk or comes closer than
  ``GAP``**.  Nothing else moves, so the bed stays a valid hard-disk state (the
  worst overlap is computed by brute force and must be a gap); the lid stays
  at the settled bed's height, at rest.  Written with :mod:`sandswim.datafile`
  (grains type 1, the swimmer type 2, area densities 1 and 0.68) and a
  ``FILE.lmp`` with the bed's numbers that both engines read (``bed_info``).
* **The runs** (:func:`run_one`): one :class:`sandswim.scene.Scene` per run,
  from which the LAMMPS deck (``Scene.lammps_deck``, run in-process through
  ``sandswim.lammps()``) or the EDMD scene (``Scene.edmd_scene``, run
  in-process through ``sandswim.edmd.from_scene_file``) is generated, as the
  examples do.  Both engines run stroke by stroke; after each stroke the row
  of the stroke table, the lid height, the swimmer's midpoint height, the
  process CPU seconds of the stroke and (EDMD) the engine counters are
  recorded.  A setting is ``dem_PRESET`` (the preset's ``dt_preset``),
  ``dem_PRESET_dtK`` (K x dt_preset), ``edmd_tcX`` (TC t_c = X) or
  ``edmd_tau_PRESET`` (t_c = the preset's contact time ``tc_grain``, the
  pairing-law test).
* **One file per run** (engine, setting, F, seed) under
  ``OUT/runs/swimmer/``, written atomically when the run ends; a sweep
  skips runs whose file exists.  The per-stroke rows and the run's metadata
  (``# key value`` comments) are in it.
* **The tables** (:func:`gather`): ``OUT/swimmer.csv``, the mean +- SEM of
  every observable per setting and F, stroke 1 discarded (the swimmer's
  first inflation into the hole cut for it, and the DEM's lid settling from
  the hard-disk height); two SEMs, over the seeds' means and over the pooled
  strokes, and the error bar ``_err``, the larger of the two (see
  :func:`summarize`), and ``OUT/cost.csv``, CPU seconds per simulated time
  unit per setting.
* **The free surface**: a grid block with a fifth entry False runs the same
  bed with the lid left out.

Regenerate::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck swimmer \\
        --out results/crosscheck [--profile default|large] [--workers 2]
"""

import dataclasses
import math
import os
import pathlib
import shutil
import subprocess
import sys
import time

import numpy as np

from . import read_csv, write_csv, atomic_file
from . import settled
from .. import _model, presets
from ..stats import mean_sem

PAPER = _model.PAPER
GAP = 0.02                 # grains closer than this to a swimmer disk's surface are removed
SWIMMER_DENSITY = PAPER["SWIMMER_DENSITY"]
DISCARD = 1                # strokes discarded as the transient
OBS = ("dx", "dy", "W", "WA_A", "WA_B", "WA_C", "WA_D", "WP_A", "WP_B", "WP_C", "WP_D",
       "W_actuator")
ROW_COLUMNS = ("stroke", "time", "dx", "dy", "W", "V", "E", "WA_A", "WA_B", "WA_C", "WA_D",
               "WP_A", "WP_B", "WP_C", "WP_D", "W_actuator", "lid_height", "y_mid", "cpu",
               "events", "collisions", "tc_elastic", "max_contact_overlap")


# ---------------------------------------------------------------------------
# settings, profiles
# ---------------------------------------------------------------------------

def reference_setting(rows, frequency, preferred=None):
    """The EDMD reference at F among ``rows`` (dicts with setting, engine, frequency):
    ``preferred`` if given and run there, else the smallest t_c run at that F (W
    converges as t_c -> 0 where the sweep went far enough).  The rung's one rule, used
    by the cost map, the two limits and the precision table."""
    edmd = {r["setting"] for r in rows if r["engine"] == "edmd" and r["frequency"] == frequency
            and r["setting"].startswith("edmd_tc")}
    if preferred:
        return preferred if preferred in edmd else None
    return min(edmd, key=lambda s: setting_info(s)["tc"]) if edmd else None


def _positive(text, setting, what, form):
    """A setting's number part, which must be positive and finite."""
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if not (v > 0.0 and math.isfinite(v)):
        raise ValueError(f"swimmer: setting '{setting}': {what} must be a positive number "
                         f"({form})")
    return v


def setting_info(setting):
    """A setting's name -> dict(engine, preset, dt_factor, tc, timescale, kn).

    ``timescale`` is the one the setting is plotted against: EDMD's t_c, the
    DEM's contact time ``tc_grain`` of its preset (the lightest pair).

    Example:
        >>> setting_info("dem_medium_dt2")["dt_factor"]
        2
        >>> setting_info("edmd_tc0.001")["tc"]
        0.001
        >>> round(setting_info("edmd_tau_stiff")["tc"], 6)
        0.005326
    """
    parts = setting.split("_")
    if parts[0] == "dem" and len(parts) in (2, 3) and parts[1] in presets.ORDER:
        values = presets.read_preset(presets.preset_path(parts[1]))
        k = int(parts[2][2:]) if len(parts) == 3 and parts[2].startswith("dt") else 1
        if len(parts) == 3 and not parts[2].startswith("dt"):
            raise ValueError(f"swimmer: setting '{setting}': the DEM's third part is dtK")
        return dict(engine="dem", preset=parts[1], dt_factor=k, tc=0.0,
                    timescale=values["tc_grain"], kn=values["kn_grain"],
                    dt=k * values["dt_preset"])
    if parts[0] == "edmd" and len(parts) == 2 and parts[1].startswith("tc"):
        tc = _positive(parts[1][2:], setting, "t_c", "edmd_tcX, e.g. edmd_tc0.001")
        return dict(engine="edmd", preset="", dt_factor=0, tc=tc, timescale=tc,
                    kn=math.inf, dt=0.0)
    if parts[0] == "edmd" and len(parts) == 2 and parts[1].startswith("vc"):
        # issue 21's other cure of inelastic collapse: TC off, impacts slower than vc
        # elastic (the EDMD scene key elastic_below); no time scale (0: TC off)
        vc = _positive(parts[1][2:], setting, "the speed", "edmd_vcX, e.g. edmd_vc0.01")
        return dict(engine="edmd", preset="", dt_factor=0, tc=0.0, timescale=0.0,
                    kn=math.inf, dt=0.0, elastic_below=vc)
    if parts[0] == "edmd" and len(parts) == 3 and parts[1] == "tau" and parts[2] in presets.ORDER:
        tc = presets.read_preset(presets.preset_path(parts[2]))["tc_grain"]
        return dict(engine="edmd", preset=parts[2], dt_factor=0, tc=tc, timescale=tc,
                    kn=math.inf, dt=0.0)
    raise ValueError(f"swimmer: setting '{setting}' is dem_PRESET, dem_PRESET_dtK, edmd_tcX, "
                     f"edmd_vcX or edmd_tau_PRESET (PRESET: {', '.join(presets.ORDER)})")


@dataclasses.dataclass(frozen=True)
class Profile:
    """The scene and the grid of one profile.

    ``grid`` is a tuple of blocks, run in order; a run is one (setting, F, seed) of a
    block, ``strokes`` strokes long (stroke 1 discarded).  A block with a fifth entry
    False is in the free-surface scene: the same bed with a swimmer, the lid left out."""
    name: str
    columns: int = 40
    layers: int = 16
    dplus: float = 4.0
    grid: tuple = ()

    def jobs(self):
        """(setting, F, seed, strokes, lid) of every run, in the grid's order, no repeats.

        A block is (settings, frequencies, seeds, strokes) or, with a fifth entry False,
        the same in the free-surface scene (the bed's lid removed)."""
        out, seen = [], set()
        for block in self.grid:
            settings, freqs, seeds, strokes = block[:4]
            lid = block[4] if len(block) > 4 else True
            for s in settings:
                for f in freqs:
                    for seed in seeds:
                        key = (s, f, seed, lid)
                        if key not in seen:
                            seen.add(key)
                            out.append((s, f, seed, strokes, lid))
        return out


DEM_ALL = ("dem_soft", "dem_medium", "dem_stiff", "dem_hard")
DEM_STIFFER = ("dem_kn1e7", "dem_kn1e8")            # issue 21: past hard
DEM_DT = ("dem_medium_dt2", "dem_medium_dt4", "dem_stiff_dt2", "dem_stiff_dt4")
EDMD_TC = ("edmd_tc0.0001", "edmd_tc0.001", "edmd_tc0.01")
EDMD_TC_FINE = ("edmd_tc0.01", "edmd_tc0.003", "edmd_tc0.001", "edmd_tc0.0003", "edmd_tc0.0001")
EDMD_TAU = ("edmd_tau_soft", "edmd_tau_medium", "edmd_tau_stiff", "edmd_tau_hard")
FREQUENCIES = (0.05, 0.125, 0.5, 2.0)
SEEDS = (1, 2, 3)

PROFILES = {
    # sized from the cost probe (docs/accuracy_cost.md, "Rung 5"): about 60 min on 2 cores
    "default": Profile(
        name="default", columns=32, layers=14, dplus=4.0,
        # blocks in the order of their value per CPU second: a sweep stopped early has the
        # most useful part (rerunning the command finishes the rest)
        grid=(
            # 1. F = 0.5: every preset and DEM timestep, the whole t_c sweep, the pairing law
            (DEM_ALL + DEM_DT + EDMD_TC_FINE + ("edmd_tc3e-05",) + EDMD_TAU, (0.5,), SEEDS, 6),
            # 2. F = 2: every preset, EDMD at three t_c
            (DEM_ALL + EDMD_TC, (2.0,), SEEDS, 6),
            # 3. F = 0.125: the presets but hard, the t_c sweep, the pairing law
            (("dem_soft", "dem_medium", "dem_stiff") + EDMD_TC_FINE + EDMD_TAU, (0.125,),
             SEEDS, 6),
            # 3b. is EDMD converged as t_c -> 0? t_c = 1e-5 at F = 0.5, and the small t_c at F = 2
            (("edmd_tc1e-05",), (0.5,), SEEDS, 6),
            (("edmd_tc0.0003", "edmd_tc3e-05", "edmd_tc1e-05"), (2.0,), SEEDS, 6),
            # 4. the free surface at F = 0.125 (four strokes)
            (("dem_medium", "edmd_tc0.001"), (0.125,), SEEDS, 4, False),
            # 5. F = 0.05: medium and EDMD at the paper's t_c and at 1e-2
            (("dem_medium", "edmd_tc0.001", "edmd_tc0.01"), (0.05,), SEEDS, 6),
            # 6. F = 0.125: EDMD at 3e-5, hard, EDMD at 1e-5 (W still rises at 3e-5 here)
            (("edmd_tc3e-05", "dem_hard", "edmd_tc1e-05"), (0.125,), SEEDS, 6),
            # 7. F = 0.05: EDMD at t_c = 1e-4, soft
            (("edmd_tc0.0001", "dem_soft"), (0.05,), SEEDS, 6),
            # 8. F = 0.125: the timestep points (F = 0.5 showed dt does not matter)
            (DEM_DT, (0.125,), SEEDS, 6),
            # 9. issue 21: stiffer than hard (kn = 1e7, 1e8 at t_c/150), F = 0.5 first, then
            # 0.125 and 2: does the DEM's W reach EDMD's converged W as kn -> infinity?
            (DEM_STIFFER, (0.5,), SEEDS, 6),
            (DEM_STIFFER, (0.125, 2.0), SEEDS, 6),
        ),
    ),
    # the tests' (tests/python/test_crosscheck_swimmer.py): a 12 x 6 bed, D+ = 2, F = 2
    "test": Profile(
        name="test", columns=12, layers=6, dplus=2.0,
        grid=((("dem_medium", "edmd_tc0.001"), (2.0,), (1,), 3),
              (("dem_medium", "edmd_tc0.001"), (2.0,), (1,), 2, False)),
    ),
    # everything: every setting at every F, 5 seeds, 8 strokes (a machine with more cores)
    "large": Profile(
        name="large", columns=40, layers=16, dplus=4.0,
        grid=((DEM_ALL + DEM_DT + EDMD_TC_FINE + ("edmd_tc3e-05",) + EDMD_TAU, FREQUENCIES,
               (1, 2, 3, 4, 5), 8),
              (("dem_medium", "dem_stiff", "edmd_tc0.001", "edmd_tc0.01"), FREQUENCIES,
               (1, 2, 3, 4, 5), 6, False)),
    ),
}


def stroke_shape(dplus):
    """(D-, L0-, L0+) of the paper's stroke for this D+ (sandswim._model)."""
    p = _model.StrokeParams.paper(float(dplus), 1.0)
    return p.dminus, p.lminus, p.lplus


# ---------------------------------------------------------------------------
# the bed with a swimmer
# ---------------------------------------------------------------------------

def folder(out):
    return pathlib.Path(out) / "runs" / "swimmer"


def bed_paths(out, profile, seed):
    """(the settled bed, the bed with the swimmer) of a profile's seed."""
    tag = f"{profile.columns}x{profile.layers}_s{seed}"
    return (folder(out) / f"bed_{tag}.data",
            folder(out) / f"bed_{tag}_D{profile.dplus:g}.data")


def bed_spec(profile, seed):
    return settled.Spec(columns=profile.columns, layers=profile.layers, seed=seed)


def insert_swimmer(bed_file, out_file, dplus, depth_fraction=0.5):
    """Cut the swimmer into a settled hard-disk bed (see the module's text), its
    axis ``depth_fraction`` of the lid height below the lid (0.5: mid-height):
    the bed tool's own insertion (``beds.insert_swimmer``; an EDMD-made bed has
    no overlaps, so the grains within ``GAP`` of a disk are removed and nothing
    else moves).

    Returns the bed's info (``OUT_FILE.lmp``) with ``removed`` and ``worst``
    (the worst overlap, negative: a gap)."""
    from .. import beds
    if not beds.info_path(bed_file).exists():       # a rung 3 bed made before its info
        settled.write_info(bed_file)
    lid = beds.read_info(beds.info_path(bed_file))["bed_lid_height"]
    return beds.insert_swimmer(bed_file, out_file, dplus=dplus, depth=depth_fraction * lid,
                               gap=GAP)


def make_swimmer_bed(profile, seed, out):
    """The seed's bed with the swimmer (made when missing); returns its path."""
    bed, with_swimmer = bed_paths(out, profile, seed)
    bed.parent.mkdir(parents=True, exist_ok=True)
    if not bed.exists():
        rung3 = settled.bed_path(out)
        if bed_spec(profile, seed) == settled.DEFAULT and rung3.exists():
            shutil.copyfile(rung3, bed)          # rung 3's bed: the same recipe and seed
        else:
            settled.make_hard_disk_bed(bed_spec(profile, seed), bed)
    if not with_swimmer.exists():
        insert_swimmer(bed, with_swimmer, profile.dplus)
    return with_swimmer


# ---------------------------------------------------------------------------
# one run
# ---------------------------------------------------------------------------

def run_name(setting, frequency, seed, lid=True):
    return f"{setting}_F{frequency:g}_s{seed}" + ("" if lid else "_free")


def run_path(out, setting, frequency, seed, lid=True):
    return folder(out) / (run_name(setting, frequency, seed, lid) + ".csv")


def scene_for(bed, setting, frequency, strokes, workdir, lid=True):
    """The run's Scene (both engines' input comes from it)."""
    from ..scene import Scene
    info = setting_info(setting)
    keys = dict(data=os.path.relpath(bed, workdir), gravity=1, lid=lid, swimmer=True,
                frequency=frequency, run_strokes=strokes, frames=1, restart_every=0,
                dump="none", image=False, mass_rule="volume")
    if info["engine"] == "dem":
        keys.update(preset=info["preset"])
        if info["dt_factor"] != 1:
            keys.update(timestep=info["dt"])
    else:
        keys.update(tc=info["tc"], restitution_grain=PAPER["SAND_RESTITUTION"])
        if info.get("elastic_below"):
            keys.update(elastic_below=info["elastic_below"])
    if not lid:
        keys.pop("lid")
    return Scene(name="swim", base=workdir, **keys)


def _swimmer_mid(xy, ids, anterior, posterior):
    i = {int(k): j for j, k in enumerate(ids)}
    return 0.5 * (xy[i[anterior]][1] + xy[i[posterior]][1])


def _edmd_strokes(scene, strokes, tick):
    from .. import edmd
    path = scene.write_engine_file("edmd")
    sim = edmd.from_scene_file(path)
    ids = np.array(edmd.read_data_file(scene.path("data"))["ids"], int)
    anterior, posterior = int(scene.bed_info["swimmer_anterior"]), \
        int(scene.bed_info["swimmer_posterior"])
    period = scene.period
    rows = []
    y0 = _swimmer_mid(sim.positions(), ids, anterior, posterior)
    c0 = dict(sim.counters())
    for k in range(strokes):
        cpu = time.process_time()
        sim.run(4.0 * period)
        cpu = time.process_time() - cpu
        c = dict(sim.counters())
        y = _swimmer_mid(sim.positions(), ids, anterior, posterior)
        rows.append(dict(lid_height=sim.lid_height if scene.lid else math.nan, y_mid=y,
                         dy=y - y0, cpu=cpu,
                         events=c["events"] - c0["events"],
                         collisions=c["collisions"] - c0["collisions"],
                         tc_elastic=c["tc_elastic"] - c0["tc_elastic"],
                         max_contact_overlap=c["max_contact_overlap"]))
        y0, c0 = y, c
        tick()
    table = sim.strokes()
    energy = sim.energy()
    extra = dict(energy_residual=energy["residual"], energy_initial=energy["initial"],
                 work_inflation=energy["work_inflation"], work_bond=energy["work_bond"],
                 mass_change=energy["mass_change"], n_disks=len(ids))
    return table, rows, extra


def _dem_strokes(scene, strokes, tick):
    import sandswim
    deck = scene.lammps_deck()
    marker = "run             ${nrun} upto"
    head, found, _ = deck.partition(marker)
    if not found:
        raise RuntimeError("swimmer: the generated deck has no final 'run ${nrun} upto'")
    # the log stays in the run's scratch folder: a LAMMPS error ends the process, and the
    # sweep reports the log's ERROR line (the folder is removed when the run succeeds)
    lmp = sandswim.lammps(cmdargs=["-log", str(scene.base / "log.lammps"), "-screen", "none",
                                   "-nocite"])
    try:
        cwd = os.getcwd()
        os.chdir(scene.base)
        try:
            lmp.commands_string(head)
            steps = int(lmp.extract_variable("stroke_steps"))
            anterior = int(lmp.extract_variable("swimmer_anterior"))
            posterior = int(lmp.extract_variable("swimmer_posterior"))
            dt = float(lmp.extract_global("dt"))

            def mid():
                n = lmp.extract_global("nlocal")
                x = np.array(lmp.numpy.extract_atom("x", nelem=n, dim=3))
                ids = np.array(lmp.numpy.extract_atom("id", nelem=n))
                return _swimmer_mid(x, ids, anterior, posterior)

            rows, y0 = [], mid()
            for k in range(strokes):
                cpu = time.process_time()
                lmp.command(f"run {steps}")
                cpu = time.process_time() - cpu
                y = mid()
                rows.append(dict(lid_height=(lmp.extract_fix("lid", 0, 1, 0) if scene.lid
                                             else math.nan),
                                 y_mid=y, dy=y - y0, cpu=cpu, events=math.nan,
                                 collisions=math.nan, tc_elastic=math.nan,
                                 max_contact_overlap=math.nan))
                y0 = y
                tick()
            natoms = int(lmp.get_natoms())
        finally:
            os.chdir(cwd)
    finally:
        lmp.close()
    from ..strokes import read_strokes
    s = read_strokes(scene.path("strokes") if scene.has("strokes")
                     else scene.base / scene.output("strokes", "lammps"))
    table = s.as_dict()
    return table, rows, dict(dt=dt, stroke_steps=steps, n_disks=natoms)


def run_one(out, setting, frequency, seed, strokes, profile, lid=True, tick=None):
    """One run -> its result file (skipped when it exists); returns (path, ran)."""
    path = run_path(out, setting, frequency, seed, lid)
    if path.exists():
        return path, False
    bed = make_swimmer_bed(profile, seed, out)
    info = setting_info(setting)
    work = folder(out) / "work" / f"{path.stem}.{os.getpid()}"
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    scene = scene_for(bed.resolve(), setting, frequency, strokes, work.resolve(), lid)
    cpu0, wall0 = time.process_time(), time.time()
    runner = _dem_strokes if info["engine"] == "dem" else _edmd_strokes
    table, rows, extra = runner(scene, strokes, tick or (lambda: None))
    cpu = time.process_time() - cpu0
    if len(table["stroke"]) != strokes:
        raise RuntimeError(f"swimmer: {path.stem}: {len(table['stroke'])} stroke rows, "
                           f"expected {strokes}")
    out_rows = []
    for k in range(strokes):
        r = dict(rows[k])
        for c in ("stroke", "time", "dx", "W", "V", "E", "WA_A", "WA_B", "WA_C", "WA_D",
                  "WP_A", "WP_B", "WP_C", "WP_D", "W_actuator"):
            r[c] = float(table[c][k])
        out_rows.append([r[c] for c in ROW_COLUMNS])
    period = scene.period
    meta = dict(setting=setting, engine=info["engine"], preset=info["preset"] or "-",
                dt_factor=info["dt_factor"], tc=info["tc"], timescale=info["timescale"],
                kn=info["kn"], frequency=frequency, seed=seed, lid="on" if lid else "off",
                dplus=profile.dplus, period=period, strokes=strokes,
                bed=bed.name, columns=profile.columns, layers=profile.layers,
                sim_time=4.0 * period * strokes, cpu=cpu, wall=time.time() - wall0,
                host_cpus=os.cpu_count(), **extra)
    write_csv(path, ROW_COLUMNS, out_rows, [f"{k} {v!r}" if isinstance(v, float) else f"{k} {v}"
                                            for k, v in meta.items()] +
              ["rung 5: one row per stroke; dy: change of the swimmer midpoint's height over "
               "the stroke; cpu: process CPU seconds of the stroke; events, collisions, "
               "tc_elastic: EDMD engine counters over the stroke (NaN for the DEM)"])
    shutil.rmtree(work, ignore_errors=True)
    return path, True


def read_run(path):
    """A run file: (meta dict, columns dict of numpy arrays)."""
    meta = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("# "):
                break
            key, _, value = line[2:].rstrip("\n").partition(" ")
            if key and " " not in value.strip() or key in ("bed",):
                try:
                    meta[key] = float(value)
                except ValueError:
                    meta[key] = value
    rows = read_csv(path)
    cols = {k: np.array([r[k] for r in rows], float) for k in ROW_COLUMNS}
    return meta, cols


# ---------------------------------------------------------------------------
# the tables
# ---------------------------------------------------------------------------

TABLE_KEYS = ("setting", "engine", "preset", "dt_factor", "kn", "dt", "tc", "timescale",
              "frequency", "lid", "seeds", "strokes_used")


def gather_runs(out):
    """Every finished run: a list of (meta, columns)."""
    return [read_run(p) for p in sorted(folder(out).glob("*.csv"))]


def summarize(runs, discard=DISCARD):
    """Rows of swimmer.csv: mean +- SEM per (setting, F, lid).

    For each run the mean of each observable over its strokes after the first
    ``discard``; then the mean over the runs (seeds) and its SEM over the
    seeds' means (``_sem``: no assumption on the strokes, but 2 degrees of
    freedom with 3 seeds); ``_sem_strokes`` is the SEM over all the strokes
    pooled (right if the strokes are independent: measured lag-1
    autocorrelations are about -0.1 for W and 0 for dx, docs/accuracy_cost.md);
    ``_err``, the error bar used downstream, is the larger of the two."""
    groups = {}
    for meta, cols in runs:
        key = (meta["setting"], float(meta["frequency"]), meta["lid"])
        groups.setdefault(key, []).append((meta, cols))
    rows = []
    for key in sorted(groups, key=lambda k: (k[2] != "on", k[1], _order(k[0]))):
        group = sorted(groups[key], key=lambda mc: mc[0]["seed"])
        meta = group[0][0]
        info = setting_info(meta["setting"])
        row = dict(setting=meta["setting"], engine=info["engine"], preset=info["preset"] or "-",
                   dt_factor=info["dt_factor"], kn=info["kn"],
                   dt=group[0][0].get("dt", 0.0) if info["engine"] == "dem" else 0.0,
                   tc=info["tc"], timescale=info["timescale"], frequency=key[1], lid=key[2],
                   seeds=" ".join(str(int(m["seed"])) for m, _ in group),
                   strokes_used=sum(len(c["dx"][discard:]) for _, c in group))
        for o in OBS:
            per_seed = [float(np.mean(c[o][discard:])) for _, c in group]
            pooled = np.concatenate([c[o][discard:] for _, c in group])
            row[o], row[o + "_sem"] = mean_sem(per_seed)
            row[o + "_sem_strokes"] = mean_sem(pooled)[1]
            sems = [e for e in (row[o + "_sem"], row[o + "_sem_strokes"]) if not math.isnan(e)]
            row[o + "_err"] = max(sems) if sems else math.nan
            row[o + "_stroke1"] = float(np.mean([c[o][0] for _, c in group]))
        cpu = sum(float(np.sum(c["cpu"])) for _, c in group)
        sim = sum(float(m["sim_time"]) for m, _ in group)
        row["cpu_per_time"] = cpu / sim
        row["lid_height"] = float(np.mean([np.mean(c["lid_height"][discard:]) for _, c in group]))
        if info["engine"] == "edmd":
            ev = sum(float(np.sum(c["events"])) for _, c in group)
            col = sum(float(np.sum(c["collisions"])) for _, c in group)
            el = sum(float(np.sum(c["tc_elastic"])) for _, c in group)
            disks = float(meta["n_disks"])
            row["events_per_disk_time"] = ev / disks / sim
            # the slow-impact cure's own count is not in the run files: no TC fraction
            row["tc_elastic_fraction"] = (el / col if col and not info.get("elastic_below")
                                          else math.nan)
        else:
            row["events_per_disk_time"] = math.nan
            row["tc_elastic_fraction"] = math.nan
        rows.append(row)
    return rows


def stroke_statistics(runs, discard=DISCARD):
    """Are the strokes of one run independent?  Per observable (W, dx): the lag-1
    autocorrelation of the used strokes (pooled over runs, each run's mean removed), and
    the median over (setting, F) groups of var(seed means) / (mean within-run variance / n),
    which is 1 for independent strokes."""
    out = {}
    for o in ("W", "dx"):
        num = den = 0.0
        groups, n_runs = {}, 0
        for meta, cols in runs:
            x = cols[o][discard:]
            if len(x) < 3:
                continue
            n_runs += 1
            x = x - x.mean()
            num += float(np.sum(x[1:] * x[:-1]))
            den += float(np.sum(x * x))
            groups.setdefault((meta["setting"], meta["frequency"], meta["lid"]), []).append(
                cols[o][discard:])
        ratios = []
        for g in groups.values():
            if len(g) >= 3 and len({len(x) for x in g}) == 1:
                within = np.mean([x.var(ddof=1) for x in g]) / len(g[0])
                ratios.append(np.var([x.mean() for x in g], ddof=1) / within)
        out[o] = dict(lag1=num / den if den else math.nan, runs=n_runs,
                      variance_ratio=float(np.median(ratios)) if ratios else math.nan,
                      groups=len(ratios))
    return out


def _order(setting):
    info = setting_info(setting)
    return (info["engine"] != "edmd", -info["timescale"] if info["engine"] == "edmd" else
            info["timescale"], info["dt_factor"])


def table_columns():
    cols = list(TABLE_KEYS)
    for o in OBS:
        cols += [o, o + "_sem", o + "_sem_strokes", o + "_err", o + "_stroke1"]
    return cols + ["lid_height", "cpu_per_time", "events_per_disk_time", "tc_elastic_fraction"]


def gather(out, profile=None):
    """Write OUT/swimmer.csv and OUT/cost.csv from the run files; returns the table path."""
    out = pathlib.Path(out)
    runs = gather_runs(out)
    if not runs:
        return None
    rows = summarize(runs)
    done = len(runs)
    status = f"{done} runs"
    if profile:
        missing = [run_name(j[0], j[1], j[2], j[4]) for j in profile.jobs()
                   if not run_path(out, j[0], j[1], j[2], j[4]).exists()]
        status = (f"{done} runs of {len(profile.jobs())} planned ({profile.name} profile): "
                  + ("complete" if not missing else "PARTIAL, missing " + " ".join(missing)))
    cols = table_columns()
    write_csv(out / "swimmer.csv", cols, [[r[c] for c in cols] for r in rows], [
        "rung 5: the swimmer in the small bulk scene, DEM against EDMD; " + status,
        f"mean over the strokes after the first {DISCARD} of each run, then over the seeds; "
        "_sem: SEM over the seeds' means; _sem_strokes: SEM over the pooled strokes; "
        "_err: the larger of the two (the error bar); "
        "_stroke1: the discarded first stroke's mean over the seeds",
        "dx along the swimming direction, dy the change of the swimmer's height, W the net "
        "work, WA_X/WP_X the anterior's/posterior's work in phase X (the stroke file's)",
        "timescale: EDMD's t_c, the DEM preset's contact time tc_grain (lightest pair)",
        "cpu_per_time: process CPU seconds per simulated time unit (one core of a shared 2-core "
        "VM); events_per_disk_time and tc_elastic_fraction (collisions TC made elastic): EDMD",
        "regenerate: python -m sandswim.crosscheck swimmer --out results/crosscheck"])
    cost = {}
    for r in rows:
        cost.setdefault((r["setting"], r["lid"]), []).append(r)
    crow = []
    for (setting, lid), rs in cost.items():
        info = setting_info(setting)
        per_f = {f"cpu_per_time_F{r['frequency']:g}": r["cpu_per_time"] for r in rs}
        crow.append(dict(setting=setting, engine=info["engine"], lid=lid,
                         timescale=info["timescale"], kn=info["kn"],
                         dt=rs[0]["dt"], cpu_per_time=float(np.mean([r["cpu_per_time"]
                                                                     for r in rs])), **per_f))
    fcols = sorted({k for r in crow for k in r if k.startswith("cpu_per_time_F")},
                   key=lambda k: float(k.split("F")[-1]))
    ccols = ["setting", "engine", "lid", "timescale", "kn", "dt", "cpu_per_time"] + fcols
    write_csv(out / "cost.csv", ccols, [[r.get(c, math.nan) for c in ccols] for r in crow], [
        "rung 5 cost: process CPU seconds per simulated time unit of the swimmer scene, "
        "mean over the frequencies run (cpu_per_time) and per F; " + status,
        "one core of a shared 2-core VM (the sweep ran 2 workers at once)",
        "regenerate: python -m sandswim.crosscheck swimmer --out results/crosscheck"])
    return out / "swimmer.csv"


# ---------------------------------------------------------------------------
# the sweep: up to WORKERS runs at once, each in its own process
# ---------------------------------------------------------------------------

# rough CPU seconds per simulated time unit and disk (this VM), for ordering and the bar;
# replaced by the measured ones of finished runs of the same setting
def _estimate(setting, frequency, strokes, profile, measured):
    info = setting_info(setting)
    n = profile.columns * profile.layers
    if setting in measured:
        per = measured[setting]
    elif info["engine"] == "dem":   # the probe: 0.38 (medium), 0.91 (stiff), 1.97 (hard)
        per = 0.38 * n / 448 * (1.1e-4 / info["dt"]) ** 0.72
    else:   # the cost probe: 0.045 s per time unit at t_c = 1e-3, F = 0.5, 448 disks
        per = 0.045 * n / 448 * (1e-3 / info["tc"]) ** 0.55 * (0.5 / frequency) ** 0.5
    return per * 4.0 * profile.dplus / (4.0 * frequency) * strokes


def _measured(out):
    rates = {}
    for meta, cols in gather_runs(out):
        rates.setdefault(meta["setting"], []).append(float(np.sum(cols["cpu"])) /
                                                     float(meta["sim_time"]))
    return {k: float(np.mean(v)) for k, v in rates.items()}


def child_environment():
    """The environment of a run's process: this sandswim package first on PYTHONPATH
    (the child imports the same build), one OpenMP thread."""
    import sandswim
    here = str(pathlib.Path(sandswim.__file__).parent.parent)
    path = [here] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    return dict(os.environ, PYTHONPATH=os.pathsep.join(path), OMP_NUM_THREADS="1")


def _live_runs(out, mine=()):
    """Names of the runs whose scratch folder work/NAME.PID belongs to a live process
    other than ``mine``."""
    live = set()
    for d in (folder(out) / "work").glob("*.*"):
        name, _, pid = d.name.rpartition(".")
        if not d.is_dir() or not pid.isdigit() or int(pid) in mine:
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            continue
        except PermissionError:
            pass
        live.add(name)
    return live


def sweep(out, profile, workers=2, progress=True):
    """Every run of the profile not yet done, ``workers`` at a time, then the tables.

    Each run is a child process (``python -m sandswim.crosscheck swimmer-run``):
    a LAMMPS error ends only that run, which leaves no result file (the sweep
    reports it and goes on)."""
    out = pathlib.Path(out)
    jobs = profile.jobs()
    for seed in sorted({j[2] for j in jobs}):
        make_swimmer_bed(profile, seed, out)
    measured = _measured(out)
    todo = [j for j in jobs if not run_path(out, j[0], j[1], j[2], j[4]).exists()]
    est = {j: _estimate(j[0], j[1], j[3], profile, measured) for j in todo}
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=sum(est.values()), desc=f"swimmer ({profile.name})",
                       bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s of CPU (estimated) "
                       "[{elapsed}<{remaining}{postfix}]", file=sys.stderr)
        except ImportError:
            bar = None
    (folder(out) / "work").mkdir(parents=True, exist_ok=True)
    running, failed, queue = {}, [], list(todo)
    env = child_environment()
    while queue or running:
        # runs in progress in another process (a sweep stopped and restarted while its
        # runs went on) count against the workers, and are not started twice
        others = _live_runs(out, {p.pid for p, _ in running.values()})
        queue = [j for j in queue if run_name(j[0], j[1], j[2], j[4]) not in others]
        while queue and len(running) + len(others) < workers:
            job = queue.pop(0)
            s, f, seed, strokes, lid = job
            argv = [sys.executable, "-m", "sandswim.crosscheck", "swimmer-run", "--out", str(out),
                    "--profile", profile.name, "--setting", s, "--frequency", repr(f),
                    "--seed", str(seed), "--strokes", str(strokes)] + ([] if lid else ["--free"])
            errf = open(folder(out) / "work" / f"{run_name(s, f, seed, lid)}.err", "w")
            running[job] = (subprocess.Popen(argv, env=env, stdout=errf, stderr=errf), errf)
        time.sleep(1.0)
        for job in list(running):
            proc, errf = running[job]
            if proc.poll() is None:
                continue
            errf.close()
            del running[job]
            name = run_name(job[0], job[1], job[2], job[4])
            if proc.returncode != 0:
                failed.append(name)
                msg = f"{name}: FAILED (exit {proc.returncode}; see {errf.name})"
                for log in sorted((folder(out) / "work").glob(f"{name}.*/log.lammps")):
                    errors = [ln.strip() for ln in log.read_text(errors="replace").splitlines()
                              if ln.startswith("ERROR")]
                    if errors:
                        msg += f": {errors[-1]}"
            else:
                msg = f"{name}: done"
                pathlib.Path(errf.name).unlink(missing_ok=True)
            if bar is not None:
                bar.update(est[job])
                bar.set_postfix_str(name)
                bar.write(msg)
            elif progress:
                print(msg, flush=True)
            gather(out, profile)
    if bar is not None:
        bar.close()
    if failed:
        print(f"swimmer: {len(failed)} runs failed: {' '.join(failed)}", file=sys.stderr)
    return gather(out, profile)


def child_main(args):
    """``swimmer-run``: one run, in this process."""
    profile = PROFILES[args.profile]
    try:
        path, ran = run_one(args.out, args.setting, args.frequency, args.seed, args.strokes,
                            profile, lid=not args.free)
    except RuntimeError as e:
        from ..edmd import WatchdogError
        if not isinstance(e, WatchdogError):
            raise
        stem = run_path(args.out, args.setting, args.frequency, args.seed, not args.free).stem
        shutil.rmtree(folder(args.out) / "work" / f"{stem}.{os.getpid()}", ignore_errors=True)
        # the engine stopped the run (an inelastic collapse, a squeezed disk): one line
        # naming the run, no file written (the sweep's retry sees the run as not done)
        print(f"sandswim crosscheck swimmer-run: {args.setting}, F = {args.frequency:g}, seed "
              f"{args.seed}: the EDMD engine stopped the run, no run file written: {e}",
              file=sys.stderr)
        return 1
    print(f"{path}: {'written' if ran else 'exists, skipped'}")
    return 0
