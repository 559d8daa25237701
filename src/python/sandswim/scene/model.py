"""The scene model: one description of a scene for both engines.

:class:`SceneModel` holds the scene's keys (text, where each was set, its
comment), checks each key as it is set (the EDMD keys through the EDMD
engine's own parser, ``sandswim._edmd.scene_text``) and derives the values
both engines need (D+, T and F, the lid, the output file names).  It writes
nothing but its own scene file: the engines' inputs are the writers'
(:mod:`sandswim.scene.lammps_writer`, :mod:`sandswim.scene.edmd_writer`),
which import this module and never the reverse; :class:`sandswim.scene.Scene`
is this model with the writers and the runner.
"""

import math
import os
import pathlib

from .. import _model
from ..paths import relative_to, source_dir
from ..presets import ORDER as PRESETS

__all__ = ["SceneModel", "SceneError", "PRESETS", "FROM_BED_INFO", "FIX_SWIMMER_OPTIONAL"]

# keys only this module knows (the EDMD engine never sees them)
DEM_KEYS = ("preset", "timestep", "kn", "image", "paper_bed", "pair")
SCENE_KEYS = ("frequency", "run_strokes", "frames", "restart_every", "duration")
ALIASES = {"swimmer_start": "start", "restitution_lid": "lid_restitution"}
# EDMD keys this module sets itself from the scene's other keys
DERIVED_EDMD = {"run_time": "run_strokes (whole strokes, in both engines)",
                "dump_every": "frames (dump frames per phase, in both engines)",
                "checkpoint_every": "restart_every (strokes between restart files, in both "
                                    "engines)"}
# optional swimmer keys passed to fix swimmer when the scene sets them
FIX_SWIMMER_OPTIONAL = ("dminus", "lminus", "lplus", "bond_k", "swimmer_density",
                        "swimmer_mass", "restitution_swimmer")
# EDMD keys whose value the deck cannot represent other than by the default
DECK_DEFAULT_ONLY = {"boundary_y": "wall", "mass_rule": "volume", "restitution_wall": "1",
                     "wall_bottom": None, "temperature": None}
# bed_info variables each engine takes when the scene does not set the key: the
# model's one map (src/model/bed_info.h), scene key -> bed variable
FROM_BED_INFO = {key: var for var, key in _model.BED_INFO_SCENE_KEYS.items()}


class SceneError(ValueError):
    """A bad scene: the message names file:line (or ``Scene()``), the key and the value."""


SceneError.__module__ = "sandswim.scene"      # its public home


def _edmd():
    from .. import _edmd as mod
    return mod


def _text(value):
    """A Python value as scene text (the rule of sandswim._edmd: on/off, round-trip floats)."""
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        return repr(value) if value != int(value) or abs(value) >= 1e16 else str(int(value))
    return str(value)


def _number(text):
    return float(text)


def _fmt(x):
    """A number as the shortest text that reads back the same (12.0 -> 12)."""
    return _text(float(x))


def _switch(text):
    return text in ("on", "yes", "true", "1")


class SceneModel:
    """One scene for both engines: its keys, their checks and derived values.

    Args:
        name: the scene's name (file names, labels); a file's stem by default.
        base: the folder relative paths are resolved in (the scene file's).
        bed_info_values: the bed_info variables, instead of reading the file
            (for scenes built in Python without a bed on disk).
        **keys: scene keys with Python values (True/False for on/off).
    """

    def __init__(self, name="scene", base=".", bed_info_values=None, **keys):
        self.name = name
        self.base = pathlib.Path(base)
        self.source = "Scene()"
        self.description = []          # the scene file's leading comment lines
        self._keys = {}                # key -> [text, where, comment]
        self._bed_info = dict(bed_info_values) if bed_info_values is not None else None
        self._bed_info_given = bed_info_values is not None
        for key, value in keys.items():
            self.set(key, value)
        self.check()

    # ---- input ------------------------------------------------------------

    @classmethod
    def from_file(cls, path):
        """Read a scene file; errors name the file and line."""
        path = pathlib.Path(path)
        try:
            text = path.read_bytes().decode("utf-8")
        except OSError as e:
            raise SceneError(f"cannot open scene file '{path}': {e.strerror}") from None
        except UnicodeDecodeError as e:
            raise SceneError(f"scene file '{path}' is not a text file (byte "
                             f"{e.object[e.start]:#04x} at offset {e.start})") from None
        if "\0" in text:
            raise SceneError(f"scene file '{path}' is not a text file (a NUL byte at offset "
                             f"{text.index(chr(0))})")
        return cls.from_text(text, name=path.stem, base=path.parent, source=str(path))

    @classmethod
    def from_text(cls, text, name="scene", base=".", source="scene"):
        s = cls.__new__(cls)
        s.name, s.base, s.source = name, pathlib.Path(base), source
        s.description, s._keys, s._bed_info, s._bed_info_given = [], {}, None, False
        leading = True
        for lineno, line in enumerate(text.splitlines(), start=1):
            body, _, comment = line.partition("#")
            words = body.split()
            if not words:
                if leading and line.strip().startswith("#"):
                    s.description.append(line.strip()[1:].strip())
                elif leading and s.description and not line.strip():
                    leading = False
                continue
            leading = False
            where = f"{source}:{lineno}"
            if len(words) == 1:
                raise SceneError(f"{where}: key '{words[0]}' has no value")
            if len(words) > 2:
                raise SceneError(f"{where}: key '{words[0]}' takes one value, "
                                 f"got also '{words[2]}'")
            s._set(words[0], words[1], where, comment.strip())
        s.check()
        return s

    def set(self, key, value, comment=""):
        """Set one key (a Python value or its text); checked at once."""
        self._set(key, _text(value), f"{self.source} (set)" if self.source != "Scene()"
                  else "Scene()", comment, replace=True)
        return self.check()

    def _set(self, key, text, where, comment="", replace=False):
        key = ALIASES.get(key, key)
        if key in self._keys and not replace:
            raise SceneError(f"{where}: key '{key}' given twice (first at "
                             f"{self._keys[key][1]})")
        self._check_key(key, text, where)
        self._keys[key] = [text, where, comment]
        if key in ("data", "bed_info") and not self._bed_info_given:
            self._bed_info = None          # read again from the new file

    def unset(self, key):
        """Remove a key (its default applies again); e.g. period before frequency."""
        self._keys.pop(ALIASES.get(key, key), None)
        if key in ("data", "bed_info") and not self._bed_info_given:
            self._bed_info = None
        return self

    def _check_key(self, key, text, where):
        def bad(msg):
            raise SceneError(f"{where}: key '{key}' {msg}, got '{text}'")
        if key in DERIVED_EDMD:
            raise SceneError(f"{where}: key '{key}' is set by the scene from "
                             f"{DERIVED_EDMD[key]}; remove it")
        if key == "preset":
            if text not in PRESETS:
                bad("is one of " + ", ".join(PRESETS))
        elif key in ("timestep",):
            try:
                v = _number(text)
            except ValueError:
                bad("needs a number")
            if not (v >= 0.0 and math.isfinite(v)):
                bad("must be 0 (the preset's) or positive")
        elif key == "restart_every":
            try:
                v = _number(text)
            except ValueError:
                bad("needs a number (strokes)")
            if not (v >= 0.0 and math.isfinite(v)):
                bad("must be 0 (no restart files) or a positive number of strokes")
        elif key in ("kn", "frequency", "duration"):
            try:
                v = _number(text)
            except ValueError:
                bad("needs a number")
            if not (v > 0.0 and math.isfinite(v)):
                bad("must be positive")
        elif key in ("frames", "run_strokes"):
            try:
                v = int(text)
            except ValueError:
                bad("needs a whole number")
            if v < 1:
                bad("must be at least 1")
        elif key == "image":
            if text not in ("yes", "no", "on", "off"):
                bad("is yes or no")
        elif key == "paper_bed":
            pass
        elif key == "pair":
            from ..lammps_deck import PAIR_STYLES
            if text not in PAIR_STYLES:
                bad("is the grains' pair style: " + " or ".join(PAIR_STYLES))
        else:
            # every other key is the EDMD engine's: its own parser decides
            mod = _edmd()
            if key not in mod.scene_keys():
                raise SceneError(f"{where}: unknown key '{key}' (scene keys: docs/edmd.md "
                                 f"and sandswim.scene)")
            try:
                mod.scene_text({key: text})
            except mod.InputError as e:
                raise SceneError(f"{where}: {e}") from None

    def check(self):
        """Checks that need more than one key."""
        if self.has("period") and self.has("frequency"):
            raise SceneError(f"{self.where('frequency')}: key 'frequency' and key 'period' "
                             f"(at {self.where('period')}) are one choice: give one of the two")
        if self.swimmer and self.has("duration"):
            raise SceneError(f"{self.where('duration')}: key 'duration' is the run of a scene "
                             "without a swimmer; a swimmer runs 'run_strokes' strokes")
        return self

    # ---- access -------------------------------------------------------------

    def has(self, key):
        return key in self._keys

    def get(self, key, default=None):
        """The key's text, or default."""
        return self._keys[key][0] if key in self._keys else default

    def where(self, key):
        return self._keys[key][1] if key in self._keys else self.source

    def keys(self):
        return dict((k, v[0]) for k, v in self._keys.items())

    def path(self, key):
        """A file key resolved in the scene's folder."""
        return self._resolve(self.get(key))

    def _resolve(self, name):
        """A file name resolved in the scene's folder, lexically: a sweep checks a
        run's scene before its folder exists, and ``../`` through a folder not yet
        made would not resolve in the file system."""
        p = pathlib.Path(os.path.expanduser(name))
        return p if p.is_absolute() else pathlib.Path(os.path.normpath(self.base / p))

    @property
    def bed_info_file(self):
        if self.has("bed_info"):
            return self.get("bed_info")
        from ..beds import info_path
        return str(info_path(self.get("data"))) if self.has("data") else None

    @property
    def bed_info(self):
        """The bed_info variables (read once)."""
        if self._bed_info is None:
            f = self.bed_info_file
            if f is None:
                self._bed_info = {}
            else:
                p = self._resolve(f)
                if not p.exists():
                    raise SceneError(f"{self.where('bed_info')}: bed_info '{f}' not found "
                                     f"(looked for {p})")
                from ..beds import read_info
                try:
                    self._bed_info = read_info(p)
                except (ValueError, OSError) as e:
                    raise SceneError(f"{self.where('bed_info')}: bed_info '{f}': {e}") from None
        return self._bed_info

    def _from_bed(self, key):
        """The scene's value of key, else the bed's (bed_info), else None."""
        if self.has(key):
            return _number(self.get(key))
        var = FROM_BED_INFO[key]
        v = self.bed_info.get(var)
        if v is None:
            return None
        try:
            v = float(v)
        except (TypeError, ValueError):
            v = math.nan
        if not math.isfinite(v):
            raise SceneError(f"{self.where('bed_info')}: bed_info {self.bed_info_file}: variable "
                             f"{var} needs a finite number, got '{self.bed_info.get(var)}'")
        return v

    @property
    def dplus(self):
        d = self._from_bed("dplus")
        if d is None:
            raise SceneError(f"{self.source}: no dplus: set 'dplus D' or a bed_info with "
                             f"swimmer_dplus")
        return d

    @property
    def period(self):
        """T: the scene's period, or D+/(4F) from its frequency."""
        if self.has("period"):
            return _number(self.get("period"))
        if self.has("frequency"):
            return self.dplus / (4.0 * _number(self.get("frequency")))
        raise SceneError(f"{self.source}: the swimmer needs 'period T' or 'frequency F'")

    @property
    def frequency(self):
        if self.has("frequency"):
            return _number(self.get("frequency"))
        return self.dplus / (4.0 * self.period)

    @property
    def duration(self):
        """The run's length in time units: ``run_strokes`` strokes of 4T with a
        swimmer (after its ``start``), the ``duration`` key without one."""
        if self.swimmer:
            return self.start + 4.0 * self.period * self.run_strokes
        if not self.has("duration"):
            raise SceneError(f"{self.source}: a scene without a swimmer needs 'duration T' "
                             "(its run, in time units)")
        return _number(self.get("duration"))

    @property
    def frame_time(self):
        """Time between dump frames: a phase T over ``frames`` with a swimmer, the
        ``duration`` over ``frames`` without one."""
        return (self.period if self.swimmer else self.duration) / self.frames

    @property
    def run_strokes(self):
        return int(self.get("run_strokes", "1"))

    @property
    def frames(self):
        return int(self.get("frames", "1"))

    @property
    def restart_every(self):
        """Strokes between restart files (LAMMPS) and checkpoints (EDMD); 0: none."""
        return _number(self.get("restart_every", "1"))

    @property
    def lid(self):
        return _switch(self.get("lid", "off"))

    @property
    def swimmer(self):
        return _switch(self.get("swimmer", "off"))

    @property
    def start(self):
        return _number(self.get("start", "0"))

    def output(self, key, engine):
        """The file an engine writes for an output key (None: off).

        ``checkpoint`` is a stem: LAMMPS writes ``STEM.*`` (one restart file per
        restart point, ``*`` the step: none is overwritten), the EDMD engine
        ``STEM.edmd`` (one checkpoint, replaced whole each time)."""
        defaults = {"strokes": "strokes.txt", "dump": f"dump.{self.name}.lammpstrj",
                    "thermo": "thermo.edmd", "checkpoint": f"restart.{self.name}"}
        name = self.get(key, defaults.get(key))
        if name is None or name == "none":
            return None
        if key == "checkpoint":
            if not self.swimmer or self.restart_every == 0.0:
                return None
            return name + (".edmd" if engine == "edmd" else ".*")
        if engine == "edmd" and key != "thermo":
            stem, ext = os.path.splitext(name)
            return stem + ".edmd"
        return name

    # ---- output -------------------------------------------------------------

    def to_text(self):
        """The scene file text (description, keys in order, their comments)."""
        lines = [f"# {d}".rstrip() for d in self.description]
        if lines:
            lines.append("")
        for key, (text, _, comment) in self._keys.items():
            line = f"{key} {text}"
            if comment:
                line = f"{line:<27} # {comment}"
            lines.append(line)
        return "\n".join(lines) + "\n"

    def to_file(self, path):
        pathlib.Path(path).write_text(self.to_text())

    def _src_name(self):
        return pathlib.Path(self.source).name if self.source != "Scene()" else \
            f"{self.name}.scene"

    def written_by(self, what, verb, file, note):
        """The head of a file written from this scene: its description, then what
        wrote it and how to write it again (``note``: the line after the command)."""
        src = self._src_name()
        return [f"# {d}".rstrip() for d in self.description] + [
            "#",
            f"# The {what} of {src}, written by",
            f"#   python -m sandswim.scene {verb} {src} > {file}",
            *note(src),
            "#"]

    def _bin(self, exe):
        """An engine's path as the writers' usage lines show it (the source tree's build/)."""
        return os.path.join(relative_to(self.base, source_dir() / "build"), exe)

