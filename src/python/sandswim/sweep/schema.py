"""The profile's schema: one table of its keys, their types and ranges.

:data:`PROFILE` is the table; :func:`check` walks a profile through it and
raises :class:`~sandswim.sweep.profile.SweepError` at the first key that
does not fit, naming the key (its dotted path: ``cases.bulk.width_per_dplus``)
and the value.  Checks that need more than one key (a case's grid inside the
profile's, the scene's ``set`` keys through the scene's own parser) are
:func:`sandswim.sweep.profile._check_profile`'s, after this one.

A key the table does not know is refused (a misspelt ``discrad`` would
otherwise be ignored); a key starting with ``_`` is a comment and skipped.

Example:
    >>> def bad(key, value, what):
    ...     raise ValueError(f"{key} {value!r} {what}")
    >>> try:
    ...     CASE.check({"scene": "s", "width_per_dplus": -8, "depth_per_dplus": 4,
    ...                 "swimmer_depth": 0.5}, "cases.bulk", bad)
    ... except ValueError as e:
    ...     print(e)
    cases.bulk.width_per_dplus -8 must be a finite number > 0
"""

import math


class Num:
    """A finite number (not a bool) with optional bounds: ``gt``/``ge``/``lt``/``le``."""

    def __init__(self, gt=None, ge=None, lt=None, le=None, whole=False):
        self.gt, self.ge, self.lt, self.le, self.whole = gt, ge, lt, le, whole

    def describe(self):
        kind = "a whole number" if self.whole else "a finite number"
        bounds = [f"{op} {v:g}" for op, v in ((">", self.gt), (">=", self.ge), ("<", self.lt),
                                              ("<=", self.le)) if v is not None]
        return kind + (f" {' and '.join(bounds)}" if bounds else "")

    def check(self, value, key, bad):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if ok and self.whole:
            ok = isinstance(value, int)
        if ok:
            ok = math.isfinite(value) and all((
                self.gt is None or value > self.gt, self.ge is None or value >= self.ge,
                self.lt is None or value < self.lt, self.le is None or value <= self.le))
        if not ok:
            bad(key, value, f"must be {self.describe()}")


def Int(ge=None, gt=None):
    return Num(ge=ge, gt=gt, whole=True)


class Str:
    """A string; with ``choices``, one of them (``what`` names them: "a preset")."""

    def __init__(self, choices=None, what=None):
        self.choices, self.what = choices, what

    def check(self, value, key, bad):
        if not isinstance(value, str) or not value:
            bad(key, value, "must be a non-empty string")
        choices = self.choices() if callable(self.choices) else self.choices
        if choices is not None and value not in choices:
            bad(key, value, f"is not {self.what or 'one'}: one of {', '.join(choices)}")


class Scalar:
    """A scene value: a number, a string or true/false (a scene key's value)."""

    def check(self, value, key, bad):
        if isinstance(value, float) and not math.isfinite(value):
            bad(key, value, "must be a finite number")
        if not isinstance(value, (int, float, str, bool)):
            bad(key, value, "must be a number, a string or true/false (a scene value)")


class List:
    """A list of ``item``; at least ``least`` long, no value twice unless ``repeats``."""

    def __init__(self, item, least=1, repeats=False):
        self.item, self.least, self.repeats = item, least, repeats

    def check(self, value, key, bad):
        if not isinstance(value, list):
            bad(key, value, "must be a list")
        if len(value) < self.least:
            bad(key, value, f"must hold at least {'one value' if self.least == 1 else self.least}")
        for v in value:
            self.item.check(v, key, bad)
        if not self.repeats:
            seen = set()
            for v in value:
                if v in seen:
                    bad(key, v, f"is given twice in {value}")
                seen.add(v)


class Map:
    """A dict from names to ``value`` (a schema, or a function of the name giving one)."""

    def __init__(self, value, least=0, name=None):
        self.value, self.least, self.name = value, least, name

    def check(self, value, key, bad):
        if not isinstance(value, dict):
            bad(key, value, "must be a JSON object {name: value}")
        if len(value) < self.least:
            bad(key, value, "must hold at least one entry")
        for k, v in value.items():
            if self.name is not None:
                self.name.check(k, f"{key} name", bad)
            schema = self.value(k) if callable(self.value) and not hasattr(
                self.value, "check") else self.value
            schema.check(v, f"{key}.{k}", bad)


class Number_text(Str):
    """A dict key that is a number's text (``"0.125"``, a D+ or an F)."""

    def check(self, value, key, bad):
        try:
            ok = math.isfinite(float(value)) and float(value) > 0
        except ValueError:
            ok = False
        if not ok:
            bad(key, value, "must be a positive number's text (a D+ or an F, e.g. \"0.125\")")


class OneOf:
    def __init__(self, *schemas, what):
        self.schemas, self.what = schemas, what

    def check(self, value, key, bad):
        for s in self.schemas:
            try:
                s.check(value, key, _raise)
                return
            except _Mismatch:
                continue
        bad(key, value, f"must be {self.what}")


class _Mismatch(Exception):
    pass


def _raise(key, value, what):
    raise _Mismatch()


class Text:
    """Free text (``about``, ``choice``, sources): any string."""

    def check(self, value, key, bad):
        if not isinstance(value, str):
            bad(key, value, "must be a string")


class Dict:
    """A JSON object with known ``keys`` (name: schema), of which ``required``
    must be there; ``what`` names it in the message for an unknown key."""

    def __init__(self, keys, required=(), what="the profile"):
        self.keys, self.required, self.what = keys, required, what

    def check(self, value, key, bad):
        where = f"{key}." if key else ""
        if not isinstance(value, dict):
            json_type = {"list": "array", "str": "string", "int": "number", "float": "number",
                         "bool": "boolean", "NoneType": "null"}.get(type(value).__name__, "value")
            bad(key or "its top level", f"a JSON {json_type}",
                "must be a JSON object {key: value}" + ("" if key else
                                                       " (see profiles/quick.json)"))
        for k in self.required:
            if k not in value:
                bad(f"{where}{k}", None, "is missing")
        for k, v in value.items():
            if not isinstance(k, str) or k.startswith("_"):
                continue
            if k not in self.keys:
                bad(f"{where}{k}", v, f"is not a key of {self.what} (its keys: "
                    f"{', '.join(sorted(self.keys))}; a key starting with _ is a comment)")
            self.keys[k].check(v, f"{where}{k}", bad)


def _presets():
    from .. import presets
    return presets.ORDER


POSITIVE = Num(gt=0)
GRID = {
    "dplus": List(POSITIVE),
    "frequencies": List(POSITIVE),
    "seeds": List(Int(ge=0)),
    "frequencies_by_dplus": Map(List(POSITIVE), name=Number_text()),
}
CASE = Dict(dict(GRID, **{
    "scene": Str(),
    "width_per_dplus": POSITIVE,
    "depth_per_dplus": POSITIVE,
    "swimmer_depth": Num(gt=0, lt=1),
    "set": Map(Scalar()),
    "bed": Str(),
    "engines": List(Str()),
}), required=("scene", "width_per_dplus", "depth_per_dplus", "swimmer_depth"), what="a case")
EDMD_ENGINE = Dict(dict(GRID, tc=Num(ge=0)), required=("tc",), what="an EDMD engine")
LAMMPS_ENGINE = Dict(dict(GRID, preset=Str(_presets, "a preset"), ranks=Int(ge=1)), required=("preset",),
                     what="a LAMMPS engine")


def _engine(name):
    kind = name.partition("_")[0]
    if name.endswith("_") or kind not in ("edmd", "lammps"):
        return _NotAnEngine()
    return EDMD_ENGINE if kind == "edmd" else LAMMPS_ENGINE


class _NotAnEngine:
    def check(self, value, key, bad):
        bad("engines", key.rpartition(".")[2], "is not an engine: edmd or lammps, or one of "
            "them with a _NAME (edmd_converged, lammps_hard)")


RATE = OneOf(POSITIVE, Map(POSITIVE, least=1, name=Number_text()),
             what="a positive number (CPU s per time unit) or {F: rate}")
PROFILE = Dict(dict(GRID, **{
    "name": Str(),
    "path": Str(),
    "about": Text(),
    "choice": Text(),
    "cpu_per_time_source": Text(),
    "cases": Map(CASE, least=1),
    "strokes": Int(ge=0),           # > discard: _check_profile
    "discard": Int(ge=0),
    "engines": Map(_engine, least=1),
    "engines_default": List(Str()),
    "bed_preset": Str(_presets, "a preset"),
    "bed_engine": Str(),            # its choices: _check_profile
    "frames": Int(ge=1),
    "trace": Dict({"case": Str(), "dplus": POSITIVE, "frequency": POSITIVE, "seed": Int(ge=0),
                   "warm": Int(ge=0), "samples": Int(ge=1), "from": Str()},
                  required=("case", "dplus", "frequency", "seed"), what="the trace"),
    "cpu_per_time": Map(Map(RATE, name=Number_text())),
    "void": Dict({"cell": POSITIVE, "sigma": POSITIVE, "threshold": Num(gt=0, lt=1),
                  "radius_per_dplus": POSITIVE}, what="void"),
    "claims": List(Str()),
    "compare_with": List(Str()),    # profiles whose results sit beside: _check_profile
}), required=("cases", "dplus", "frequencies", "strokes", "seeds", "engines"))


def check(profile, bad):
    """Walk ``profile`` through :data:`PROFILE`; ``bad(key, value, what)`` raises."""
    PROFILE.check(profile, "", bad)
