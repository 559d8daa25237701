"""A sweep's profile: its grid of runs (cases, D+, F, seeds, engine settings), the
run folders' names, the cost model (``size``), and the case's scene.
"""

import dataclasses
import json
import math
import pathlib

import numpy as np

from .. import _model
from ..paths import source_dir


HERE = pathlib.Path(__file__).resolve().parent
PROFILES = HERE / "profiles"
SNAKEFILE = HERE / "Snakefile"
ENGINES = ("edmd", "lammps")
# who settles a profile's beds (bed_engine): the bed tool (with bed_preset), or EDMD
BED_ENGINES = ("lammps", "edmd")
NAME = "run"                     # the scene's name in each run folder
RESULT = "result.csv"
# a sweep estimated above this many core-hours (its runs still to do, by the profile's
# cpu_per_time) runs only when confirmed (`sweep --yes`, or at the prompt); `sweep size`
# warns above it.  The quick profile is 2.3, paper_subset 12, paper 1,237 (its default engines).
COST_LIMIT_CORE_HOURS = 100.0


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
    def no_twice(pairs):       # JSON keeps the last of a key given twice, in silence
        seen = {}
        for key, value in pairs:
            if key in seen:
                raise SweepError(f"profile '{profile}': {path}: key {key!r} is given twice "
                                 f"({seen[key]!r}, then {value!r})")
            seen[key] = value
        return seen
    try:
        data = json.loads(path.read_text(), object_pairs_hook=no_twice)
    except OSError as e:
        known = ", ".join(sorted(p.stem for p in PROFILES.glob("*.json")))
        raise SweepError(f"profile '{profile}': cannot read {path} ({e.strerror}); "
                         f"the profiles here: {known}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise SweepError(f"profile '{profile}': {path} is not JSON: {e}") from None
    if not isinstance(data, dict):
        kind = {list: "an array", str: "a string", type(None): "null"}.get(type(data), "a number")
        raise SweepError(f"profile '{profile}': {path} holds {kind}, not a JSON object "
                         "{key: value} at its top level (see profiles/quick.json)")
    data.setdefault("name", path.stem)
    data["path"] = str(path)
    _check_profile(data, profile)
    return data


def _check_profile(p, name):
    """The profile against its schema (:mod:`~sandswim.sweep.schema`: every key's type
    and range), then the checks across keys: the grid's lists inside the
    profile's, the engines' folders, the cases' scenes and their ``set`` keys
    (through the scene's own parser), a grid with at least one run."""
    from . import schema

    def bad(key, value, what):
        raise SweepError(f"profile '{name}': {key} {value!r} {what}")
    schema.check(p, bad)
    if p["strokes"] <= p.get("discard", 0):
        bad("strokes", p["strokes"], f"must exceed discard ({p.get('discard', 0)})")
    names = {}
    for key, setting in p["engines"].items():
        try:
            engine = engine_kind(key)
        except SweepError:
            bad("engines", key, f"is not an engine: {' or '.join(ENGINES)}, or one of them "
                "with a _NAME (edmd_converged, lammps_hard)")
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
    for v in p.get("compare_with", []):
        if not (isinstance(v, str) and (PROFILES / f"{v}.json").exists()):
            bad("compare_with", v, "names a profile whose results folder sits beside this "
                f"one's: one of {', '.join(sorted(q.stem for q in PROFILES.glob('*.json')))}")
    if "trace" in p:
        tr = p["trace"]
        if tr.get("case") not in p["cases"]:
            bad("trace.case", tr.get("case"), "is not a case of the profile")
        if tr.get("dplus") not in p["dplus"]:
            bad("trace.dplus", tr.get("dplus"), f"is not in the profile's dplus {p['dplus']}")
        if tr.get("from", "separate") not in ("separate", "run"):
            bad("trace.from", tr.get("from"), "is 'run' (the trace from the point's own EDMD "
                "run) or 'separate' (a run of its own, the default)")
    for case, c in p["cases"].items():
        for key in c.get("engines", []):
            if key not in p["engines"]:
                bad(f"cases.{case}.engines", key, f"is not an engine of the profile: "
                    f"{', '.join(p['engines'])}")
        if "bed" in c and c["bed"] not in p["cases"]:
            bad(f"cases.{case}.bed", c["bed"], "is not a case of the profile")
        _check_case_scene(p, case, bad)
        _check_case_beds(p, case, bad)
    if p.get("bed_engine", BED_ENGINES[0]) not in BED_ENGINES:
        bad("bed_engine", p.get("bed_engine"), "is lammps (the bed tool settles the beds with "
            "bed_preset) or edmd (hard-disk beds settled by EDMD, under a lid)")
    for key in p.get("engines_default", []):
        if key not in p["engines"]:
            bad("engines_default", key, f"is not an engine of the profile: "
                f"{', '.join(p['engines'])}")
    if not points(p):
        bad("the grid", None, "plans no run: the cases' and engines' lists (dplus, frequencies, "
            "seeds, frequencies_by_dplus, cases.NAME.engines, engines_default) leave nothing")


# scene keys each run sets itself from the profile and the run's point (run.run_scene):
# a case's ``set`` may not change them (the run would not be the point it is filed as)
RUN_KEYS = ("data", "bed_info", "period", "frequency", "run_strokes", "image", "frames",
            "strokes", "dump", "restart_every", "checkpoint", "tc", "preset", "thermo",
            "thermo_every", "dplus")


def _check_case_beds(p, case, bad):
    """Each D+ of the case makes a bed the bed tool can make (its own check:
    ``beds.settle.check_size``): at least two grains across, at most its grain
    limit; and the swimmer fits in it (D+ below the bed's depth)."""
    from ..beds import BedInputError, BedSpec
    from ..beds.settle import check_size
    c = p["cases"][case]
    for d in p["cases"][case].get("dplus", p["dplus"]):
        width, depth = c["width_per_dplus"] * d, c["depth_per_dplus"] * d
        try:
            check_size(BedSpec(width=width, depth=depth, preset=p.get("bed_preset", "medium")))
        except BedInputError as e:
            bad(f"cases.{case}.width_per_dplus and depth_per_dplus",
                [c["width_per_dplus"], c["depth_per_dplus"]],
                f"at D+ = {_text(d)} make a bed {_text(width)} x {_text(depth)} the bed tool "
                f"refuses: {e}")
        if not c["depth_per_dplus"] > 1.0:
            bad(f"cases.{case}.depth_per_dplus", c["depth_per_dplus"], "must exceed 1: the "
                "swimmer (D+ across) must fit in the bed's depth")


def _check_case_scene(p, case, bad):
    """A case's scene file exists and is a scene, and its ``set`` keys are scene keys
    with values the scene's parser takes (:class:`sandswim.scene.Scene`)."""
    from ..scene import SceneError
    c = p["cases"][case]
    path = _scene_path(c["scene"])
    if not path.is_file():
        bad(f"cases.{case}.scene", c["scene"], f"is not a scene file ({path}: "
            f"{'a folder' if path.is_dir() else 'no such file'})")
    try:
        scene = _case_scene(p, case)
    except (SceneError, ValueError, UnicodeDecodeError) as e:
        bad(f"cases.{case}.scene", c["scene"], f"is not a scene the sweep can run: {e}")
    for key, value in c.get("set", {}).items():
        if key in RUN_KEYS:
            bad(f"cases.{case}.set.{key}", value, "is set by each run from the profile's "
                "grid and engines; change the profile's own key instead")
        try:
            scene.set(key, value)
        except SceneError as e:
            bad(f"cases.{case}.set.{key}", value, f"is refused by the scene: "
                f"{str(e).partition(': ')[2] or e}")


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
    ``bed_preset`` (None then): a DEM setting's own preset.  A profile whose beds
    EDMD makes (``bed_engine: edmd``) has one bed for every engine: hard disks
    with no overlap are every preset's bed in the limit kn -> infinity, and a
    DEM preset settles them by its own overlap under the load, a lid that sinks
    by O(1/kn) (rung 3 of docs/accuracy_cost.md), at no cost of a bed of its own."""
    engine, values = parse_setting(setting)
    if profile.get("bed_engine", BED_ENGINES[0]) == "edmd":
        return None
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


def _scene_path(scene):
    """A case's scene file: absolute, or relative to the source tree."""
    path = pathlib.Path(scene)
    return path if path.is_absolute() else source_dir() / path


def _case_scene(profile, case):
    from ..scene import Scene
    return Scene.from_file(_scene_path(profile["cases"][case]["scene"]))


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
    out = {}
    for p in points(profile, case, engines):
        seconds = point_cost(profile, p)
        if seconds is None:
            raise SweepError(f"profile '{profile['name']}': cpu_per_time."
                             f"{engine_key(profile, p.engine)}.{_text(p.dplus)} is missing: "
                             "measure it (docs/sweep.md) before sizing the profile")
        out[(p.case, p.engine)] = out.get((p.case, p.engine), 0.0) + seconds / 3600.0
    return out, sum(out.values())


def point_cost(profile, point):
    """A point's CPU seconds by the profile's ``cpu_per_time`` (``size``'s model),
    or None where the profile has no rate for it."""
    c = profile.get("cpu_per_time", {}).get(engine_key(profile, point.engine) or "", {}).get(
        _text(point.dplus))
    if c is None:
        return None
    return rate_at(c, point.frequency) * profile["strokes"] * point.dplus / point.frequency


def estimate_cost(profile, case=None, engines=None, out=None):
    """(core-hours, runs guessed, runs) of the runs still to do (those with no
    result under ``out``; all of them without ``out``), by :func:`point_cost`.

    A run whose engine key and D+ have no ``cpu_per_time`` rate is guessed
    (:func:`guess_cost`) rather than left out, so that a profile without rates
    cannot hide its cost.
    """
    hours, guessed, todo = 0.0, 0, 0
    for p in points(profile, case, engines):
        if out is not None and (pathlib.Path(out) / p.result).exists():
            continue
        todo += 1
        seconds, guess = run_cost(profile, p)
        guessed += guess
        hours += seconds / 3600.0
    return hours, guessed, todo


def run_cost(profile, point):
    """(CPU seconds, guessed): the point's cost by the profile's rates
    (:func:`point_cost`), or where it has none the guess of :func:`guess_cost`."""
    seconds = point_cost(profile, point)
    return (seconds, False) if seconds is not None else (guess_cost(profile, point), True)


def guess_cost(profile, point):
    """A rough CPU seconds of a point without a rate: the rate of the nearest D+
    measured for its engine key (else any key of its engine in the profile,
    else the quick profile's), times (D+/D+_rate)^2 (the grains of a bed of
    fixed width and depth per D+)."""
    key = engine_key(profile, point.engine)
    kind = engine_kind(key)
    tables = profile.get("cpu_per_time", {})
    candidates = [tables.get(key, {})] + [t for k, t in tables.items() if engine_kind(k) == kind]
    quick = json.loads((PROFILES / "quick.json").read_text()).get("cpu_per_time", {})
    candidates += [t for k, t in quick.items() if engine_kind(k) == kind]
    for table in candidates:
        if table:
            d = min(table, key=lambda t: abs(math.log(float(t) / point.dplus)))
            rate = rate_at(table[d], point.frequency) * (point.dplus / float(d)) ** 2
            return rate * profile["strokes"] * point.dplus / point.frequency
    return 0.0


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
