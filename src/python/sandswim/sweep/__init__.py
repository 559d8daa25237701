"""The paper's frequency sweeps (issue 11), run by Snakemake.

A *profile* (``profiles/quick.json``, ``profiles/paper.json``, or a JSON file
of your own) is the grid: cases (bulk, free surface), swimmer sizes D+,
scaled frequencies F = D+/4T, seeds, strokes per run, and the engines with
their setting (EDMD: TC's ``tc``; LAMMPS: the contact ``preset`` and MPI
``ranks``).  The sweep is a Snakemake workflow (``Snakefile`` here, Debian's
``snakemake`` 7.x): one rule per run with its result file as the target,
one rule per bed, one gather rule per case.  Snakemake schedules the jobs on
the local cores, or on a SLURM cluster with ``--cluster slurm``
(``slurm/config.yaml``); nothing here schedules anything.

Layout under the output folder (``results/sweep/PROFILE`` by default)::

    beds/CASE_D{dplus}_seed{seed}.data (+ .lmp)   the bed tool's bed with a swimmer
    runs/CASE/ENGINE/D{dplus}/F{F}/seed{seed}/    one run: scene, engine files,
        run.scene, in.run | run.edmd, strokes.txt | strokes.edmd, restart.*, logs
        result.csv                                the run's result (the target)
    tables/CASE.csv                               mean +- SEM per engine, D+, F

A result file appears only whole: it is written under a temporary name and
renamed once the engine has finished every stroke.  A killed run leaves its
restart files and a partial stroke file, never a ``result.csv``; the next
sweep resumes it from its last restart (LAMMPS) or checkpoint (EDMD).  A
run extended to more strokes (a larger ``strokes``) starts from its last
restart too: the strokes already done are kept, not recomputed (the stroke
file's resume rule, ``src/model/stroke_file.h``).

Entry points: ``python3 -m sandswim sweep --profile quick --case bulk``
(``python3 -m sandswim.sweep`` is the same), or :func:`sweep` from Python.
"""

import dataclasses
import json
import math
import os
import pathlib
import re
import resource
import subprocess
import sys
import time

import numpy as np

from .. import _model

__all__ = ["load_profile", "Point", "points", "bed_file", "make_bed", "run_point",
           "gather", "refresh", "sweep", "snakemake_command", "SweepError"]

HERE = pathlib.Path(__file__).resolve().parent
PROFILES = HERE / "profiles"
SNAKEFILE = HERE / "Snakefile"
CLUSTERS = {"slurm": HERE / "slurm"}
ENGINES = ("edmd", "lammps")
NAME = "run"                     # the scene's name in each run folder
RESULT = "result.csv"


class SweepError(ValueError):
    """A bad profile or request; the message names the key and the value."""


class RunsMissing(SweepError):
    """A figure drawn from the runs' dumps, whose run folder is not there (the
    raw runs stay out of git; the tables and traces are committed)."""


def _text(x):
    """A number's text in paths and tables: the shortest round trip.

    Example:
        >>> _text(0.125), _text(4.0), _text(1e-3)
        ('0.125', '4', '0.001')
    """
    return _model.number_text(float(x))


def source_dir():
    """The source tree (examples/ lives there)."""
    try:
        from .. import _paths
        return pathlib.Path(_paths.SOURCE_DIR)
    except ImportError:
        return HERE.parents[3]


# ---- the profile --------------------------------------------------------------

def load_profile(profile):
    """A profile by name (``quick``, ``paper``) or JSON path, checked.

    Example:
        >>> p = load_profile("quick")
        >>> p["name"], sorted(p["cases"]), p["strokes"] > p["discard"]
        ('quick', ['bulk', 'free_surface', 'free_surface_deflate'], True)
    """
    path = pathlib.Path(profile)
    if not path.suffix:
        path = PROFILES / f"{profile}.json"
    try:
        data = json.loads(path.read_text())
    except OSError as e:
        known = ", ".join(sorted(p.stem for p in PROFILES.glob("*.json")))
        raise SweepError(f"profile '{profile}': cannot read {path} ({e.strerror}); "
                         f"the profiles here: {known}") from None
    except json.JSONDecodeError as e:
        raise SweepError(f"profile '{profile}': {path} is not JSON: {e}") from None
    data.setdefault("name", path.stem)
    data["path"] = str(path)
    _check_profile(data, profile)
    return data


def _check_profile(p, name):
    def bad(key, value, what):
        raise SweepError(f"profile '{name}': {key} {value!r} {what}")
    for key in ("cases", "dplus", "frequencies", "strokes", "seeds", "engines"):
        if key not in p:
            bad(key, None, "is missing")
    for key in ("dplus", "frequencies"):
        for v in p[key]:
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                bad(key, v, "must hold positive finite numbers")
    for key in ("strokes", "discard"):
        v = p.get(key, 0)
        if not (isinstance(v, int) and v >= 0):
            bad(key, v, "must be a whole number >= 0")
    if p["strokes"] <= p.get("discard", 0):
        bad("strokes", p["strokes"], f"must exceed discard ({p.get('discard', 0)})")
    for v in p["seeds"]:
        if not (isinstance(v, int) and v >= 0):
            bad("seeds", v, "must hold whole numbers >= 0")
    names = {}
    for key, setting in p["engines"].items():
        try:
            engine = engine_kind(key)
        except SweepError:
            bad("engines", key, f"is not an engine: {' or '.join(ENGINES)}, or one of them "
                "with a _NAME (edmd_converged, lammps_hard)")
        if engine == "edmd" and not (float(setting.get("tc", -1)) >= 0):
            bad(f"engines.{key}.tc", setting.get("tc"), "must be >= 0")
        if engine == "lammps":
            from .. import presets
            if setting.get("preset") not in presets.ORDER:
                bad(f"engines.{key}.preset", setting.get("preset"),
                    f"is not a preset: one of {', '.join(presets.ORDER)}")
            if not (isinstance(setting.get("ranks", 1), int) and setting.get("ranks", 1) >= 1):
                bad(f"engines.{key}.ranks", setting.get("ranks"), "must be a whole number >= 1")
        folder = setting_name(p, key)
        if folder in names:
            bad(f"engines.{key}", setting, f"runs the same setting ({folder}) as engines."
                f"{names[folder]}: their runs would share one folder")
        names[folder] = key
    scopes = [(f"cases.{k}", v) for k, v in p["cases"].items()]
    scopes += [(f"engines.{k}", v) for k, v in p["engines"].items()]
    for where, scope in scopes:
        for key in GRID_KEYS:
            for v in scope.get(key, []):
                if v not in p[key]:
                    bad(f"{where}.{key}", v, f"is not in the profile's {key} {p[key]}")
    for where, scope in [("", p)] + [(w + ".", v) for w, v in scopes]:
        for d, fs in scope.get("frequencies_by_dplus", {}).items():
            key = f"{where}frequencies_by_dplus.{d}"
            if not any(_text(v) == d for v in p["dplus"]):
                bad(key, fs, f"names a D+ not in the profile's dplus {p['dplus']}")
            for v in fs:
                if v not in p["frequencies"]:
                    bad(key, v, f"is not in the profile's frequencies {p['frequencies']}")
    if "trace" in p:
        tr = p["trace"]
        if tr.get("case") not in p["cases"]:
            bad("trace.case", tr.get("case"), "is not a case of the profile")
        if tr.get("dplus") not in p["dplus"]:
            bad("trace.dplus", tr.get("dplus"), f"is not in the profile's dplus {p['dplus']}")
        if not (isinstance(tr.get("frequency"), (int, float)) and tr["frequency"] > 0):
            bad("trace.frequency", tr.get("frequency"), "must be a positive number")
    for case, c in p["cases"].items():
        for key in c.get("engines", []):
            if key not in p["engines"]:
                bad(f"cases.{case}.engines", key, f"is not an engine of the profile: "
                    f"{', '.join(p['engines'])}")
        if "bed" in c and c["bed"] not in p["cases"]:
            bad(f"cases.{case}.bed", c["bed"], "is not a case of the profile")
        for key in ("scene", "width_per_dplus", "depth_per_dplus", "swimmer_depth"):
            if key not in c:
                bad(f"cases.{case}.{key}", None, "is missing")
        if not 0 < c["swimmer_depth"] < 1:
            bad(f"cases.{case}.swimmer_depth", c["swimmer_depth"],
                "is the swimmer's depth as a fraction of the bed's, in (0, 1)")
    for key in p.get("engines_default", []):
        if key not in p["engines"]:
            bad("engines_default", key, f"is not an engine of the profile: "
                f"{', '.join(p['engines'])}")


def engine_kind(key):
    """The engine of a profile's engine key: ``edmd``, ``lammps``, or one of them
    with a name (``edmd_converged`` -> ``edmd``), so a profile can run one engine
    at two settings.

    Example:
        >>> engine_kind("lammps_hard"), engine_kind("edmd")
        ('lammps', 'edmd')
    """
    kind = key.partition("_")[0]
    if kind not in ENGINES or key.endswith("_"):
        raise SweepError(f"engine {key!r} is not {' or '.join(ENGINES)} (or one of them "
                         "with a _NAME)")
    return kind


def setting_name(profile, engine):
    """The folder name of a profile's engine key: ``edmd_tc0.001`` or ``lammps_medium``."""
    s = profile["engines"][engine]
    if engine_kind(engine) == "edmd":
        return f"edmd_tc{_text(s['tc'])}"
    return f"lammps_{s['preset']}"


def engine_key(profile, name):
    """The profile's engine key whose setting is the folder ``name`` (None if none)."""
    for key in profile["engines"]:
        if setting_name(profile, key) == name:
            return key
    return None


def engine_ranks(profile, name):
    """The MPI ranks of a run folder's setting: the engine key's ``ranks`` (LAMMPS), else 1."""
    key = engine_key(profile, name)
    if key is None or engine_kind(key) != "lammps":
        return 1
    return int(profile["engines"][key].get("ranks", 1))


def parse_setting(name):
    """``edmd_tc0.001`` -> ('edmd', {'tc': 0.001}); ``lammps_medium`` -> ('lammps', ...)."""
    engine, _, rest = name.partition("_")
    if engine == "edmd" and rest.startswith("tc"):
        return engine, {"tc": float(rest[2:])}
    if engine == "lammps" and rest:
        return engine, {"preset": rest}
    raise SweepError(f"engine folder '{name}' is edmd_tcT or lammps_PRESET")


# ---- the grid -----------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Point:
    """One run of the grid."""
    case: str
    engine: str          # the setting's folder name, e.g. edmd_tc0.001
    dplus: float
    frequency: float
    seed: int

    @property
    def dir(self):
        return (pathlib.Path("runs") / self.case / self.engine / f"D{_text(self.dplus)}"
                / f"F{_text(self.frequency)}" / f"seed{self.seed}")

    @property
    def result(self):
        return str(self.dir / RESULT)

    def bed(self, profile):
        """The bed file (a case may share another case's beds: ``cases.X.bed``).

        A DEM run starts from a bed settled with its own contact preset: a bed
        settled with a softer one holds overlaps that the stiffer contacts turn
        into a burst (the hard preset on a medium bed stores 100 times the
        elastic energy the bed was settled with, and at F >= 1 the lid was
        thrown to twice its height before the run ended).  EDMD runs, and DEM
        runs at the profile's ``bed_preset``, share the default bed.
        """
        return bed_file(profile["cases"][self.case].get("bed", self.case), self.dplus, self.seed,
                        bed_preset(profile, self.engine))


def bed_preset(profile, setting):
    """The preset a run folder's bed is settled with, when it is not the profile's
    ``bed_preset`` (None then): a DEM setting's own preset."""
    engine, values = parse_setting(setting)
    if engine == "lammps" and values["preset"] != profile.get("bed_preset", "medium"):
        return values["preset"]
    return None


def bed_file(case, dplus, seed, preset=None):
    """``beds/CASE_D{D+}_seed{S}.data``, or ``..._seed{S}_{PRESET}.data`` for a bed
    settled with another preset than the profile's ``bed_preset``."""
    suffix = f"_{preset}" if preset else ""
    return f"beds/{case}_D{_text(dplus)}_seed{seed}{suffix}.data"


def points(profile, case=None, engines=None):
    """Every run of the profile (optionally one case, some engine keys).

    Example:
        >>> ps = points(load_profile("quick"), case="bulk")
        >>> ps[0].result
        'runs/bulk/edmd_tc0.001/D4/F0.0125/seed1/result.csv'
    """
    cases = [case] if case else list(profile["cases"])
    for c in cases:
        if c not in profile["cases"]:
            raise SweepError(f"--case {c!r} is not a case of profile '{profile['name']}': "
                             f"{', '.join(profile['cases'])}")
    engines = engines or profile.get("engines_default") or list(profile["engines"])
    for e in engines:
        if e not in profile["engines"]:
            raise SweepError(f"--engine {e!r} is not an engine of profile "
                             f"'{profile['name']}': {', '.join(profile['engines'])}")
    out = []
    for c in cases:
        only = profile["cases"][c].get("engines")
        for e in engines:
            if only is not None and e not in only:
                continue
            grid = {key: grid_values(profile, c, e, key) for key in GRID_KEYS}
            out += [Point(c, setting_name(profile, e), float(d), float(f), int(s))
                    for d in grid["dplus"] for f in grid["frequencies"] for s in grid["seeds"]
                    if pair_allowed(profile, c, e, d, f)]
    return out


def pair_allowed(profile, case, engine, dplus, frequency):
    """False where a ``frequencies_by_dplus`` list (the profile's, the case's or
    the engine's: ``{"20": [0.125, 0.25]}``) leaves this F out at this D+, so a
    large swimmer can skip the slow, costly end of the grid.

    Example:
        >>> p = load_profile("paper_subset")
        >>> pair_allowed(p, "bulk", "edmd", 20, 0.05), pair_allowed(p, "bulk", "edmd", 10, 0.05)
        (False, True)
    """
    for scope in (profile, profile["cases"][case], profile["engines"][engine]):
        allowed = scope.get("frequencies_by_dplus", {}).get(_text(dplus))
        if allowed is not None and frequency not in allowed:
            return False
    return True


GRID_KEYS = ("dplus", "frequencies", "seeds")


def grid_values(profile, case, engine, key):
    """The values of a grid key for one case and engine.

    An engine's own list (``engines.lammps.frequencies``) wins over the case's
    (``cases.bulk.dplus``), which wins over the profile's; the lists of one
    run's case and engine are intersected, so a cheap grid can be given to a
    costly engine only.

    Example:
        >>> p = load_profile("quick")
        >>> grid_values(p, "bulk", "lammps", "frequencies")[0] >= 0.1
        True
    """
    values = list(profile[key])
    for scope in (profile["cases"][case], profile["engines"][engine]):
        if key in scope:
            values = [v for v in values if v in scope[key]]
    return values


# ---- beds ---------------------------------------------------------------------

BED_ENGINES = ("lammps", "edmd")


def make_bed(profile, case, dplus, seed, out, preset=None):
    """The bed with a swimmer of the case at D+ (bed tool, ``docs/beds.md``),
    settled with ``preset`` (default: the profile's ``bed_preset``).

    A profile with ``"bed_engine": "edmd"`` settles its default beds (not a
    DEM setting's own-preset bed) as hard disks instead: :func:`make_edmd_bed`.
    """
    from .. import beds
    c = profile["cases"][case]
    if preset is None and profile.get("bed_engine", "lammps") == "edmd":
        return make_edmd_bed(profile, case, dplus, seed, out)
    lid = _case_scene(profile, case).lid
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plain = out.with_name(out.stem + "_plain.data")
    depth = c["depth_per_dplus"] * dplus
    spec = beds.BedSpec(width=c["width_per_dplus"] * dplus, depth=depth, lid=lid,
                        preset=preset or profile.get("bed_preset", "medium"), seed=int(seed))
    if not plain.exists() or not pathlib.Path(beds.info_path(plain)).exists():
        beds.make_bed(spec, plain)
    info = beds.read_info(beds.info_path(plain))
    surface = info["bed_surface"]
    return beds.insert_swimmer(plain, out, dplus=dplus, depth=c["swimmer_depth"] * surface)


def make_edmd_bed(profile, case, dplus, seed, out, progress=None):
    """A hard-disk bed with a swimmer of the case at D+, made by EDMD.

    The cross-check's recipe (``sandswim.crosscheck.settled.make_bed``): a
    seeded lattice of the bed tool's grain count for the case's width and
    depth (packing guess ``beds.PACKING_GUESS``), dropped under the paper's
    lid with TC t_c = 1e-3 and settled until the lid's chunk-mean height
    changes by < 1e-4; then the swimmer is cut in at the case's
    ``swimmer_depth`` below the lid by removing the grains that overlap it
    (``sandswim.crosscheck.swimmer.insert_swimmer``).  No overlap anywhere,
    so neither engine starts from stored elastic energy.  The case must
    have a lid.
    """
    from .. import beds
    from ..crosscheck import settled, swimmer
    c = profile["cases"][case]
    if not _case_scene(profile, case).lid:
        raise SweepError(f"profile '{profile['name']}': bed_engine 'edmd' makes beds under "
                         f"the lid; case {case!r} has a free surface")
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plain = out.with_name(out.stem + "_plain.data")
    width, depth = c["width_per_dplus"] * dplus, c["depth_per_dplus"] * dplus
    n = beds.grain_count(width, depth)
    columns = int(width // settled.DEFAULT.spacing)
    spec = settled.Spec(columns=columns, layers=max(1, int(round(n / columns))), seed=int(seed),
                        spacing=width / columns,
                        settle_max_time=max(settled.DEFAULT.settle_max_time, 4.0 * depth))
    if progress is None:
        progress = lambda line: print(f"{out.name}: {line}", file=sys.stderr, flush=True)
    if not plain.exists():
        cpu = time.process_time()
        settled.make_bed(plain, spec, progress=progress)
        progress(f"settled {spec.columns * spec.layers} grains in "
                 f"{time.process_time() - cpu:.1f} CPU s")
    cpu = time.process_time()
    info = swimmer.insert_swimmer(plain, out, dplus, depth_fraction=c["swimmer_depth"])
    # (beds.insert_swimmer: the bed tool's one insertion, which cuts into a hard-disk bed)
    progress(f"swimmer cut in ({info['removed']} grains removed) in "
             f"{time.process_time() - cpu:.1f} CPU s")
    return info


# ---- one run ------------------------------------------------------------------

def _case_scene(profile, case):
    from ..scene import Scene
    path = pathlib.Path(profile["cases"][case]["scene"])
    if not path.is_absolute():
        path = source_dir() / path
    return Scene.from_file(path)


def run_scene(profile, point, run_dir, strokes):
    """The run's scene: the case's example scene on the run's bed and stroke."""
    from ..scene import Scene
    run_dir = pathlib.Path(run_dir)
    base = _case_scene(profile, point.case)
    scene = Scene.from_text(base.to_text(), name=NAME, base=run_dir,
                            source=f"{base.source} (sweep)")
    bed = pathlib.Path(point.bed(profile)).resolve()
    engine, setting = parse_setting(point.engine)
    scene.set("data", os.path.relpath(bed, run_dir.resolve()))
    scene.set("bed_info", os.path.relpath(str(bed) + ".lmp", run_dir.resolve()))
    scene.unset("period")
    scene.set("frequency", point.frequency)
    scene.set("run_strokes", strokes)
    scene.set("image", False)
    scene.set("frames", profile.get("frames", 1))
    scene.set("strokes", "strokes.txt")
    scene.set("dump", "dump.run.lammpstrj")
    scene.set("restart_every", 1)
    scene.set("checkpoint", "restart")
    for key, value in profile["cases"][point.case].get("set", {}).items():
        scene.set(key, value)
    if engine == "edmd":
        scene.set("tc", setting["tc"])
    else:
        scene.set("preset", setting["preset"])
    return scene


def _stroke_file(run_dir, engine):
    return pathlib.Path(run_dir) / ("strokes.edmd" if engine == "edmd" else "strokes.txt")


def _completed(path):
    from ..strokes import read_strokes
    try:
        return len(read_strokes(path)["stroke"])
    except (OSError, ValueError):
        return 0


def _latest_restart(run_dir):
    """The LAMMPS restart file restart.<step> with the largest step, or None."""
    best = None
    for f in pathlib.Path(run_dir).glob("restart.*"):
        m = re.fullmatch(r"restart\.(\d+)", f.name)
        if m and (best is None or int(m.group(1)) > best[0]):
            best = (int(m.group(1)), f)
    return best[1] if best else None


def _edmd_end_time(scene):
    for line in scene.edmd_scene().splitlines():
        words = line.split("#")[0].split()
        if len(words) == 2 and words[0] == "run_time":
            return float(words[1])
    raise SweepError("the EDMD scene has no run_time")


def run_point(profile, point, out=".", ranks=None, progress=True, launcher="mpirun"):
    """Run one point (resuming it where it stopped) and write its result file.

    Returns the result's path.  Raises :class:`SweepError` when the engine
    fails (its log is named) or stops short of the strokes asked for.
    """
    out = pathlib.Path(out)
    run_dir = out / point.dir
    run_dir.mkdir(parents=True, exist_ok=True)
    strokes = int(profile["strokes"])
    engine, setting = parse_setting(point.engine)
    cwd = pathlib.Path.cwd()
    os.chdir(out)                       # bed paths are relative to the output folder
    try:
        scene = run_scene(profile, point, point.dir, strokes)
        scene.to_file(point.dir / f"{NAME}.scene")
    finally:
        os.chdir(cwd)
    scene.base = run_dir
    strokes_path = _stroke_file(run_dir, engine)
    if ranks is None:
        ranks = engine_ranks(profile, point.engine)
    args, session = [], time.strftime("%Y%m%d-%H%M%S")
    if engine == "lammps":
        restart = _latest_restart(run_dir)
        if restart is not None:
            args += ["-var", "resume", restart.name]
        args += ["-var", "strokes", str(strokes), "-log", f"log.{session}.lammps",
                 "-screen", "none"]
    else:
        ckpt = run_dir / "restart.edmd"
        if ckpt.exists():
            args += ["--resume", ckpt.name, "--run-time", repr(_edmd_end_time(scene))]
        args += ["--quiet"]
    argv, cwd = scene.command(engine, 1, args)
    if engine == "lammps" and ranks > 1:
        argv = [launcher, "-np", str(ranks), *argv]
    log = run_dir / f"engine.{session}.log"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    with open(log, "w") as fh:
        proc = subprocess.Popen(argv, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT)
        _watch(proc, strokes_path, strokes, f"{point.dir}", progress)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(run_dir / "cpu_seconds.txt", "a") as fh:
        fh.write(f"{session} {cpu!r} {time.monotonic() - start!r} rc {proc.returncode}\n")
    if proc.returncode != 0:
        raise SweepError(f"{point.dir}: {engine} stopped with exit {proc.returncode}; "
                         f"see {log}")
    done = _completed(strokes_path)
    if done < strokes:
        raise SweepError(f"{point.dir}: {engine} finished with {done} of {strokes} strokes; "
                         f"see {log}")
    return write_result(profile, point, run_dir, strokes)


def _watch(proc, strokes_path, total, label, progress):
    """Wait for the engine; a live line: stroke k of n and the time remaining."""
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=total, desc=label, unit="stroke", file=sys.stderr,
                       initial=min(_completed(strokes_path), total), mininterval=1.0)
        except ImportError:
            bar = None
    while proc.poll() is None:
        time.sleep(2.0)
        if bar is not None:
            k = min(_completed(strokes_path), total)
            if k > bar.n:
                bar.update(k - bar.n)
    if bar is not None:
        bar.close()


def cpu_seconds(run_dir):
    """CPU seconds of the sessions of a run that finished (exit 0), and the
    number of its sessions that did not record theirs: each session opens an
    ``engine.SESSION.log`` and, when the engine exits, writes a line to
    ``cpu_seconds.txt``; a session killed with its engine leaves the log and
    no line, so the total is then a lower bound (and says so)."""
    total, recorded = 0.0, set()
    run_dir = pathlib.Path(run_dir)
    path = run_dir / "cpu_seconds.txt"
    if path.exists():
        for line in path.read_text().splitlines():
            words = line.split()
            if len(words) >= 5:
                recorded.add(words[0])
                if words[4] == "0":
                    total += float(words[1])
    sessions = {f.name[len("engine."):-len(".log")] for f in run_dir.glob("engine.*.log")}
    return total, len(sessions - recorded)


def _dump_files(run_dir, engine):
    run_dir = pathlib.Path(run_dir)
    if engine == "edmd":
        return [run_dir / "dump.run.edmd"]
    resumed = sorted(run_dir.glob("dump.run.resumed-*.lammpstrj"),
                     key=lambda f: int(re.search(r"resumed-(\d+)", f.name).group(1)))
    return [run_dir / "dump.run.lammpstrj", *resumed]


def dump_frames(run_dir, engine, phase_time, frames):
    """{frame number: frame} of the run's dumps (:func:`sandswim.edmd.read_dump` frames).

    Frame k is at time k T/frames (the decks and EDMD dump once every
    T/frames; LAMMPS' steps are turned into frame numbers by the frame
    spacing, EDMD's times by T/frames).  A resumed LAMMPS run's dump is a
    file of its own; a frame written twice (the restart step) is one frame.
    """
    from ..edmd import read_dump
    out, spacing = {}, None
    for path in _dump_files(run_dir, engine):
        if not path.exists():
            continue
        try:
            dumps = read_dump(path)
        except (ValueError, IndexError):
            dumps = read_dump_complete(path)
        for f in dumps:
            if "id" not in f:
                continue
            if f.get("time") is not None:
                k = round(f["time"] / (phase_time / frames))
            else:
                steps = [g["step"] for g in dumps]
                if spacing is None and len(steps) > 1:
                    spacing = steps[1] - steps[0]
                if not spacing:
                    continue
                k = round(f["step"] / spacing)
            out[k] = f
    return out


def swimmer_track(run_dir, engine, ids, phase_time, frames, by_frame=None):
    """{frame number: (x, y) of the swimmer's midpoint} from the run's dumps
    (:func:`dump_frames`); the midpoint is unwrapped in x by the minimum image
    of the two disks."""
    if by_frame is None:
        by_frame = dump_frames(run_dir, engine, phase_time, frames)
    out = {}
    for k, f in by_frame.items():
        sel = [int(np.flatnonzero(f["id"] == i)[0]) for i in ids]
        (xa, xp), (ya, yp) = f["x"][sel], f["y"][sel]
        width = f["box"][0][1] - f["box"][0][0]
        d = xp - xa
        d -= width * round(d / width)
        out[k] = (xa + 0.5 * d, 0.5 * (ya + yp))
    return out


VOID_DEFAULTS = {"cell": 0.25, "sigma": 0.5, "threshold": 0.7, "radius_per_dplus": 0.5}


def measure_void(frame, ids, dplus, settings=None, fields=None):
    """The void measures of one frame (:func:`sandswim.packing.measure_frame`'s dict).

    The ruler is :mod:`sandswim.packing` (``src/field``, the same C++ code as
    ``compute packing/grid``): the packing fraction on cells of about ``cell``
    smoothed with a Gaussian of width ``sigma``; the void is the area of the
    cells below ``threshold`` within ``radius_per_dplus`` D+ of either disk's
    surface (``docs/packing.md``).  The swimmer's own disks are left out of the
    field (the bed's void).  The grid spans the box in x and, in y, the floor
    to the bed's top in this frame (the highest grain's top): the bed under a
    lid that a fast stroke lifts is measured whole, the empty box above it is
    not taken for void, and both engines get one ruler although their dump
    boxes end differently (EDMD's at the lid, LAMMPS' above it).  The top is a
    wall of the field (mirrored, ``docs/packing.md``).  ``fields``: a dict that
    keeps one :func:`sandswim.packing.PackingField` per grid size (its FFT plans
    reused over the frames).
    """
    from .. import packing
    s = dict(VOID_DEFAULTS, **(settings or {}))
    grains = ~np.isin(frame["id"], ids)
    top = float(np.max(frame["y"][grains] + frame["radius"][grains]))
    top = min(top, frame["box"][1][1])
    width = frame["box"][0][1] - frame["box"][0][0]
    nx, ny = max(int(round(width / s["cell"])), 8), max(int(round(top / s["cell"])), 8)
    fields = {} if fields is None else fields
    if (nx, ny) not in fields:
        fields[(nx, ny)] = packing.PackingField(nx, ny, s["sigma"])
    m = packing.measure_frame(frame, nx, ny, s["sigma"], s["threshold"],
                              s["radius_per_dplus"] * dplus, group=grains,
                              ybounds=(0.0, top), swimmer_ids=tuple(ids),
                              field=fields[(nx, ny)])
    m.update(threshold=s["threshold"], radius=s["radius_per_dplus"] * dplus, top=top)
    return m


def stroke_void(by_frame, ids, strokes, frames, dplus, settings=None):
    """The void area around the swimmer and the bed's top (:func:`measure_void`),
    each the mean over each stroke's frames (the 4 x frames dumped in it after
    its start): two lists, NaN for a stroke with a frame missing."""
    fields = {}
    per = 4 * frames
    void, top = [], []
    for k in range(1, strokes + 1):
        ms = [measure_void(by_frame[j], ids, dplus, settings, fields)
              for j in range((k - 1) * per + 1, k * per + 1) if j in by_frame]
        whole = len(ms) == per
        void.append(float(np.mean([m["void_area"] for m in ms])) if whole else float("nan"))
        top.append(float(np.mean([m["top"] for m in ms])) if whole else float("nan"))
    return void, top


def read_dump_complete(path):
    """The whole frames of a dump that a killed run left with a torn last frame."""
    from ..edmd import read_dump
    text = pathlib.Path(path).read_text()
    cut = text.rfind("ITEM: TIMESTEP") if "ITEM: TIME\n" not in text else text.rfind("ITEM: TIME\n")
    tmp = pathlib.Path(path).with_name(pathlib.Path(path).name + ".whole")
    tmp.write_text(text[:cut])
    try:
        return read_dump(tmp)
    finally:
        tmp.unlink()


def stroke_drift(track, strokes, frames, start_y=None):
    """dy of each stroke: the midpoint's height at its end minus at its start.

    ``start_y``: the height at t = 0 when the dump has no frame there (EDMD
    writes its first frame after one frame interval; the bed file has it).
    """
    per = 4 * frames
    out = []
    for k in range(1, strokes + 1):
        a, b = track.get((k - 1) * per), track.get(k * per)
        ya = a[1] if a is not None else (start_y if k == 1 else None)
        out.append(b[1] - ya if (b is not None and ya is not None) else float("nan"))
    return out


def run_frames(profile, point, run_dir, period):
    """A run's bed info, swimmer IDs and dumped frames ({frame number: frame},
    :func:`dump_frames`)."""
    from .. import beds
    engine, _ = parse_setting(point.engine)
    bed = pathlib.Path(run_dir).resolve().parents[5] / point.bed(profile)
    info = beds.read_info(beds.info_path(bed))
    ids = [int(info["swimmer_anterior"]), int(info["swimmer_posterior"])]
    return info, ids, dump_frames(run_dir, engine, period, int(profile.get("frames", 1)))


def write_result(profile, point, run_dir, strokes):
    """The result file: the first ``strokes`` rows of the stroke file, with metadata,
    and the swimmer's vertical drift dy per stroke (from the dumps)."""
    from ..crosscheck import write_csv
    from ..strokes import read_strokes
    engine, setting = parse_setting(point.engine)
    s = read_strokes(_stroke_file(run_dir, engine))
    frames = int(profile.get("frames", 1))
    info, ids, by_frame = run_frames(profile, point, run_dir, s.params["period"])
    track = swimmer_track(run_dir, engine, ids, s.params["period"], frames, by_frame)
    dy = stroke_drift(track, strokes, frames, start_y=info.get("swimmer_y"))
    void, top = stroke_void(by_frame, ids, strokes, frames, point.dplus, profile.get("void"))
    rows = [[s[c][i] for c in s.columns] + [dy[i], void[i], top[i]] for i in range(strokes)]
    path = pathlib.Path(run_dir) / RESULT
    cpu, lost = cpu_seconds(run_dir)
    comments = [f"sandswim sweep result: profile {profile['name']}",
                f"case {point.case}", f"engine {engine}", f"setting {point.engine}",
                f"dplus {_text(point.dplus)}", f"frequency {_text(point.frequency)}",
                f"seed {point.seed}", f"strokes {strokes}",
                f"period {_text(s.params['period'])}",
                f"cpu_seconds {cpu!r}", f"cpu_lost_sessions {lost}"]
    comments.append("dy: the swimmer midpoint's vertical drift over the stroke (dumps)")
    comments.append("void: the void area around the swimmer, mean over the stroke's frames "
                    f"(sandswim.packing; {dict(VOID_DEFAULTS, **profile.get('void', {}))})")
    comments.append("top: the bed's top (the highest grain's), mean over the stroke's frames; "
                    "under the lid, the lid's height")
    write_csv(path, list(s.columns) + ["dy", "void", "top"], rows, comments)
    return path


def refresh(profile, out=".", case=None, engines=None):
    """Derive every finished run's result file again from its run folder (the
    stroke file and the dumps), running no engine: after the analysis changed
    (the void's ruler, the drift).  The strokes kept are the result's own, so a
    refreshed result holds the same stroke rows.  Returns the files rewritten."""
    out = pathlib.Path(out)
    done = []
    for p in points(profile, case, engines):
        f = out / p.result
        if f.exists():
            meta, _ = read_result(f)
            done.append(write_result(profile, p, out / p.dir, int(meta["strokes"])))
    return done


def require_observables(path, rows, fix):
    """A result or table written by an older sandswim lacks a column: say which,
    and what remakes it (``fix``, after `sandswim sweep refresh`)."""
    lacking = [o for o in OBSERVABLES if rows and o not in rows[0]]
    if lacking:
        raise SweepError(f"{path} has no column {', '.join(lacking)}: it was written by an "
                         f"older sandswim; `sandswim sweep refresh` {fix}")


def read_result(path):
    """A result file: (metadata dict, rows as a list of dicts)."""
    from ..crosscheck import read_csv
    meta = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].strip().partition(" ")
            meta[key] = value
    return meta, read_csv(path)


# ---- gathering ----------------------------------------------------------------

OBSERVABLES = ("dx", "W", "V", "E", "WA_A", "WA_B", "WA_C", "WA_D",
               "WP_A", "WP_B", "WP_C", "WP_D", "dy", "void", "top")


def mean_sem(per_seed):
    """Mean and SEM of a quantity from its per-seed stroke lists.

    Strokes of one run are correlated (the bed carries over), so with two or
    more seeds the SEM is that of the seeds' means; with one seed it is the
    strokes' (stated in the table's ``sem_over`` column).

    Example:
        >>> mean_sem([[1.0, 3.0], [3.0, 5.0]])
        (3.0, 1.0, 'seeds')
        >>> m, e, over = mean_sem([[1.0, 2.0, 3.0]]); (m, round(e, 6), over)
        (2.0, 0.57735, 'strokes')
    """
    seeds = [np.asarray(v, float) for v in per_seed if len(v)]
    allv = np.concatenate(seeds)
    if len(seeds) >= 2:
        means = np.array([v.mean() for v in seeds])
        return float(allv.mean()), float(means.std(ddof=1) / math.sqrt(len(means))), "seeds"
    sem = float(allv.std(ddof=1) / math.sqrt(len(allv))) if len(allv) > 1 else float("nan")
    return float(allv.mean()), sem, "strokes"


def gather(profile, out=".", case=None, engines=None, allow_missing=False):
    """The case's table (``tables/CASE.csv``): mean +- SEM per engine, D+ and F.

    The first ``discard`` strokes of each run are dropped (the transient).
    Missing runs are an error unless ``allow_missing`` (then the table says
    which are missing and is named ``CASE.partial.csv``).
    """
    from ..crosscheck import write_csv
    out = pathlib.Path(out)
    discard = int(profile.get("discard", 0))
    paths = {}
    for c in ([case] if case else list(profile["cases"])):
        groups, missing = {}, []
        for p in points(profile, c, engines):
            f = out / p.result
            if not f.exists():
                missing.append(p.result)
                continue
            meta, rows = read_result(f)
            require_observables(f, rows, "derives it again from its run folder")
            key = (p.engine, p.dplus, p.frequency)
            groups.setdefault(key, []).append((p.seed, meta, rows[discard:]))
        if missing and not allow_missing:
            raise SweepError(f"{len(missing)} runs of case {c} have no result yet, e.g. "
                             f"{missing[0]}")
        header = ["engine", "dplus", "F", "period", "seeds", "strokes", "sem_over",
                  "cpu_seconds", "cpu_lost_sessions"]
        for o in OBSERVABLES:
            header += [o, f"{o}_sem"]
        table = []
        for (engine, dplus, f), runs in sorted(groups.items()):
            meta = runs[0][1]
            row = [engine, dplus, f, float(meta["period"]), len(runs),
                   sum(len(r) for _, _, r in runs), None,
                   sum(float(m["cpu_seconds"]) for _, m, _ in runs),
                   sum(int(m.get("cpu_lost_sessions", 0)) for _, m, _ in runs)]
            for o in OBSERVABLES:
                m, e, over = mean_sem([[r[o] for r in rows] for _, _, rows in runs])
                row[6] = over
                row += [m, e]
            table.append(row)
        name = f"{c}.partial.csv" if missing else f"{c}.csv"
        comments = [f"sandswim sweep table: profile {profile['name']}, case {c}",
                    f"mean +- SEM over strokes {discard + 1}..{profile['strokes']} of each run; "
                    "sem_over: seeds (SEM of the seeds' means) or strokes (one seed)",
                    "V = dx / (4T), E = S dx / W (S = the swimmer's largest area), F = D+/4T",
                    "cpu_seconds: the runs' engine CPU, a lower bound where cpu_lost_sessions "
                    "> 0 (sessions killed before they recorded theirs)"]
        if missing:
            comments.append(f"PARTIAL: {len(missing)} runs missing: " + " ".join(missing))
        target = out / "tables" / name
        write_csv(target, header, table, comments)
        if not missing:
            stale = out / "tables" / f"{c}.partial.csv"
            if stale.exists():
                stale.unlink()
        paths[c] = target
    return paths


# ---- the size of a profile ------------------------------------------------------

def size(profile, case=None, engines=None):
    """Core-hours of a profile from its measured ``cpu_per_time`` (CPU s per time unit
    by engine and D+): {(case, engine): core-hours} and the total.

    A run of S strokes at F costs S 4T = S D+/F time units.  The free-surface
    cases are counted at the bulk's rate (an upper bound: no lid, fewer events).

    Example:
        >>> hours, total = size(load_profile("quick"))
        >>> 1 < total < 4          # measured: 1.73 core-hours, some sessions lost
        True
    """
    costs = profile.get("cpu_per_time", {})
    out = {}
    for p in points(profile, case, engines):
        engine = engine_key(profile, p.engine)
        c = costs.get(engine, {}).get(_text(p.dplus))
        if c is None:
            raise SweepError(f"profile '{profile['name']}': cpu_per_time.{engine}.{_text(p.dplus)} "
                             "is missing: measure it (docs/sweep.md) before sizing the profile")
        t = profile["strokes"] * p.dplus / p.frequency
        out[(p.case, p.engine)] = (out.get((p.case, p.engine), 0.0)
                                   + rate_at(c, p.frequency) * t / 3600.0)
    return out, sum(out.values())


def rate_at(rate, frequency):
    """A ``cpu_per_time`` entry at F: a number, or {F: rate} interpolated
    linearly in log F and log rate, held at the end values outside (the cost of
    a time unit grows as F falls: the bed has time to form more contacts).

    Example:
        >>> round(rate_at({"0.1": 1.0, "1": 0.1}, 0.316), 2), rate_at({"0.1": 1.0}, 4.0)
        (0.32, 1.0)
    """
    if not isinstance(rate, dict):
        return float(rate)
    pts = sorted((float(f), float(r)) for f, r in rate.items())
    fs = np.log([f for f, _ in pts])
    rs = np.log([r for _, r in pts])
    return float(np.exp(np.interp(math.log(frequency), fs, rs)))


# ---- the sweep ----------------------------------------------------------------

def default_out(profile):
    return source_dir() / "results" / "sweep" / profile["name"]


def snakemake_command(profile, out, case=None, engines=None, cores=None, cluster=None,
                      dry_run=False, extra=()):
    """The snakemake command line of a sweep (argv list)."""
    config = [f"profile={profile['path']}", f"python={sys.executable}"]
    if case:
        config.append(f"case={case}")
    if engines:
        config.append(f"engines={','.join(engines)}")
    argv = ["snakemake", "--snakefile", str(SNAKEFILE), "--directory", str(out),
            "--config", *config, "--rerun-incomplete"]
    if cluster:
        path = CLUSTERS.get(cluster, pathlib.Path(cluster))
        argv += ["--profile", str(path)]
    else:
        argv += ["--cores", str(cores or os.cpu_count() or 1)]
    if dry_run:
        argv.append("--dry-run")
    return argv + list(extra)


def sweep(profile="quick", case=None, engines=None, out=None, cores=None, cluster=None,
          dry_run=False, extra=()):
    """Run a sweep with Snakemake; returns snakemake's exit status.

    Example (the plan only; runs nothing):
        ``sandswim.sweep.sweep("quick", case="bulk", dry_run=True)``
    """
    profile = load_profile(profile) if isinstance(profile, (str, os.PathLike)) else profile
    points(profile, case, engines)                      # check case and engines first
    out = pathlib.Path(out) if out else default_out(profile)
    out.mkdir(parents=True, exist_ok=True)
    argv = snakemake_command(profile, out, case, engines, cores, cluster, dry_run, extra)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(HERE.parents[1])] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    return subprocess.run(argv, env=env).returncode
