"""One scene, both engines: the LAMMPS deck and the EDMD scene from one description.

A scene is written once, as a file in the EDMD scene format (``key value``
lines, ``#`` comments; ``examples/bulk/bulk.scene``) or as a Python object,
and run with either engine::

    python -m sandswim.scene deck bulk.scene > in.bulk       # the LAMMPS deck
    python -m sandswim.scene edmd bulk.scene > bulk.edmd     # the EDMD scene
    python -m sandswim.scene run --engine lammps bulk.scene --np 2
    python -m sandswim.scene run --engine edmd bulk.scene

What a scene holds (``docs/edmd.md`` lists the EDMD keys; every EDMD key is
a scene key and is checked by the EDMD engine's own parser,
``sandswim._edmd.scene_text``):

* the bed: ``data FILE`` (a LAMMPS data file, atom_style sphere, grains type 1,
  swimmer disks type 2) and ``bed_info FILE`` (the bed tool's ``FILE.lmp``;
  default ``<data>.lmp``), from which both engines take the lid height and
  density, the swimmer's atom IDs and its D+ unless the scene sets them;
* the swimmer: ``swimmer on``, ``dplus`` (default: the bed's), ``period`` T or
  ``frequency`` F = D+/4T (one of the two), ``deflate``, ``dminus``, ``lminus``,
  ``lplus``, ``bond_k``, ``swimmer_density``, ``swimmer_mass``,
  ``restitution_swimmer``, ``start``, ``anterior``/``posterior`` (default: the
  bed's);
* the lid (``lid on``, ``lid_density``, ``lid_height``, ``lid_velocity``,
  ``lid_restitution``) or, with ``lid off``, a free surface;
* ``gravity``, the restitutions and ``tc`` (the TC model is the EDMD's; the
  DEM's grain restitution is its preset's, 0.7);
* DEM-only keys: ``preset`` soft|medium|stiff|hard (default medium: the
  ``potentials/`` include file), ``timestep`` (0, the default: the preset's
  dt_preset; either way rounded down so that a stroke is a whole number of
  steps), ``kn`` (swimmer-grain stiffness; default the preset's),
  ``image`` yes|no, ``paper_bed`` (the bed that ``-var scale paper`` reads);
* the run and what to record: ``run_strokes`` N (default 1), ``frames`` per
  phase (dump frames and pictures, default 1), ``strokes FILE`` (default
  strokes.txt), ``dump FILE`` (default ``dump.<name>.lammpstrj``; ``none``:
  no dump), ``thermo_every`` (time; default one phase), ``thermo FILE``
  (EDMD's; the DEM's thermo goes to log.lammps), ``restart_every`` N
  (strokes, may be a fraction; default 1; 0: none) and ``checkpoint STEM``
  (default ``restart.<name>``): the DEM writes a LAMMPS restart file
  ``STEM.<step>`` every N strokes (none is overwritten; the deck's
  ``-var resume FILE`` continues from one), the EDMD engine a checkpoint
  ``STEM.edmd`` every 4TN time units (``checkpoint_every``, set from
  ``restart_every``; ``sandswim-edmd --resume STEM.edmd``).
  Where both engines write a file the DEM takes the name as given and the
  EDMD engine the same name with the extension ``.edmd`` (strokes.txt and
  strokes.edmd), so both can run in one folder.

Names are the canonical ones of both engines (fix keyword == scene key;
``docs/fix_swimmer.rst``); the documented aliases ``swimmer_start`` and
``restitution_lid`` are read as ``start`` and ``lid_restitution``.

Example:
    >>> from sandswim.scene import Scene
    >>> s = Scene(data="data.bulk", gravity=1, lid=True, swimmer=True, frequency=0.125,
    ...           run_strokes=3, bed_info_values={"swimmer_dplus": 6.0})
    >>> s.period
    12.0
    >>> s.edmd_keys()["run_time"]
    '144'
    >>> Scene(preset="rubber")
    Traceback (most recent call last):
      ...
    sandswim.scene.SceneError: Scene(): key 'preset' is soft, medium, stiff or hard, got 'rubber'
"""

import argparse
import math
import os
import pathlib
import shlex
import subprocess
import sys

__all__ = ["Scene", "SceneError", "main"]

PRESETS = ("soft", "medium", "stiff", "hard")

# keys only this module knows (the EDMD engine never sees them)
DEM_KEYS = ("preset", "timestep", "kn", "image", "paper_bed")
SCENE_KEYS = ("frequency", "run_strokes", "frames", "restart_every")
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
# bed_info variables each engine takes when the scene does not set the key
FROM_BED_INFO = {"anterior": "swimmer_anterior", "posterior": "swimmer_posterior",
                 "dplus": "swimmer_dplus", "lid_height": "bed_lid_height",
                 "lid_density": "bed_lid_density"}


class SceneError(ValueError):
    """A bad scene: the message names file:line (or ``Scene()``), the key and the value."""


def _edmd():
    from . import _edmd as mod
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


def _source_dir():
    """The source tree of this build (potentials/, build/), absolute."""
    try:
        from . import _paths
        return pathlib.Path(_paths.SOURCE_DIR).resolve()
    except ImportError:       # running from src/python without a build
        from . import presets
        return pathlib.Path(presets.source_dir()).resolve()


def _rel_to(base, path):
    """path relative to base when both are in one tree (below /), else absolute."""
    path, base = pathlib.Path(path).resolve(), pathlib.Path(base).resolve()
    if os.path.commonpath([path, base]) == os.sep:
        return str(path)
    return os.path.relpath(path, base)


class Scene:
    """One scene for both engines.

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
            text = path.read_text()
        except OSError as e:
            raise SceneError(f"cannot open scene file '{path}': {e.strerror}") from None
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
                bad("is soft, medium, stiff or hard")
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
        elif key in ("kn", "frequency"):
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
        p = pathlib.Path(os.path.expanduser(self.get(key)))
        return p if p.is_absolute() else self.base / p

    @property
    def bed_info_file(self):
        if self.has("bed_info"):
            return self.get("bed_info")
        from .beds import info_path
        return str(info_path(self.get("data"))) if self.has("data") else None

    @property
    def bed_info(self):
        """The bed_info variables (read once)."""
        if self._bed_info is None:
            f = self.bed_info_file
            if f is None:
                self._bed_info = {}
            else:
                p = pathlib.Path(f) if pathlib.Path(f).is_absolute() else self.base / f
                if not p.exists():
                    raise SceneError(f"{self.where('bed_info')}: bed_info '{f}' not found "
                                     f"(looked for {p})")
                from .beds import read_info
                self._bed_info = read_info(p)
        return self._bed_info

    def _from_bed(self, key):
        """The scene's value of key, else the bed's (bed_info), else None."""
        if self.has(key):
            return _number(self.get(key))
        var = FROM_BED_INFO[key]
        v = self.bed_info.get(var)
        return None if v is None else float(v)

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

    def edmd_keys(self):
        """The EDMD scene as an ordered dict key -> text (validated by sandswim._edmd)."""
        return {k: v[0] for k, v in self._edmd_items()}

    def _edmd_items(self):
        items = []
        for key, (text, _, comment) in self._keys.items():
            if key in DEM_KEYS or key in SCENE_KEYS or key in ("strokes", "dump", "thermo",
                                                               "checkpoint"):
                continue
            items.append((key, (text, comment)))
            if key == "data" and not self.has("bed_info"):
                items.append(("bed_info", (self.bed_info_file,
                                           "the bed's numbers: lid, swimmer IDs and D+")))
        if self.swimmer and not self.has("period"):
            src = "dplus" if self.has("dplus") else \
                f"bed_info swimmer_dplus {_fmt(self.dplus)}"
            items.append(("period", (_fmt(self.period),
                                     f"T = D+/(4F): {src}, F {self.get('frequency')}")))
        if self.swimmer:
            items.append(("run_time", (_fmt(self.start + 4.0 * self.period * self.run_strokes),
                                       f"{self.run_strokes} strokes of 4T" +
                                       (f" after the start {self.get('start')}"
                                        if self.start else ""))))
            items.append(("strokes", (self.output("strokes", "edmd"), "one row per stroke")))
        thermo_every = self.get("thermo_every")
        if thermo_every is None and self.swimmer:
            items.append(("thermo_every", (_fmt(self.period), "once a phase")))
        if self.output("thermo", "edmd"):
            items.append(("thermo", (self.output("thermo", "edmd"), "")))
        dump = self.output("dump", "edmd")
        if dump and self.swimmer:
            items.append(("dump_every", (_fmt(self.period / self.frames),
                                         f"{self.frames} frame(s) a phase")))
            items.append(("dump", (dump, "LAMMPS text dump")))
        checkpoint = self.output("checkpoint", "edmd")
        if checkpoint:
            every = self.restart_every
            items.append(("checkpoint_every", (_fmt(every * 4.0 * self.period),
                                               f"restart_every {_fmt(every)} stroke(s) of 4T")))
            items.append(("checkpoint", (checkpoint, "resume: --resume " + checkpoint)))
        # the one parser: every key, together
        mod = _edmd()
        try:
            mod.scene_text({k: v[0] for k, v in items})
        except mod.InputError as e:
            raise SceneError(f"{self.source}: the EDMD scene: {e}") from None
        return items

    def edmd_scene(self):
        """The EDMD scene file text (docs/edmd.md)."""
        src = self._src_name()
        edmd_file = f"{self.name}.edmd"
        out = [f"# {d}".rstrip() for d in self.description]
        out += [
            "#",
            f"# The EDMD scene of {src}, written by",
            f"#   python -m sandswim.scene edmd {src} > {edmd_file}",
            f"# (edit {src} and regenerate; tests/python/test_scene.py checks that the",
            "# committed one is current).",
            "#",
            f"#   {self._bin('sandswim-edmd')} {edmd_file}"
            f"{' ' * max(1, 27 - len(edmd_file))}# {self.run_strokes} strokes",
            f"#   {self._bin('sandswim-edmd')} {edmd_file} --set period=6",
            "",
        ]
        for key, (text, comment) in self._edmd_items():
            line = f"{key} {text}"
            if comment:
                line = f"{line:<27} # {comment}"
            out.append(line)
        return "\n".join(out) + "\n"

    def _src_name(self):
        return pathlib.Path(self.source).name if self.source != "Scene()" else \
            f"{self.name}.scene"

    def _bin(self, exe):
        return os.path.join(_rel_to(self.base, _source_dir() / "build"), exe)

    def _preset_values(self):
        from .presets import preset_path, read_preset
        p = preset_path(self.get("preset", "medium"))
        return read_preset(p) if p.exists() else {}

    def _deck_checks(self):
        """Keys the deck cannot honour: an error rather than a silent difference."""
        for key, default in DECK_DEFAULT_ONLY.items():
            if self.has(key) and (default is None or self.get(key) != default):
                raise SceneError(f"{self.where(key)}: key '{key}' {self.get(key)} has no "
                                 f"counterpart in the LAMMPS deck (only its default there)")
        if self.has("restitution_grain"):
            e = _number(self.get("restitution_grain"))
            from . import _model
            want = self._preset_values().get("restitution_grain",
                                             _model.PAPER["SAND_RESTITUTION"])
            if e != want:
                raise SceneError(
                    f"{self.where('restitution_grain')}: key 'restitution_grain' "
                    f"{self.get('restitution_grain')}: the DEM's preset "
                    f"{self.get('preset', 'medium')} gives {_fmt(want)} (potentials/)")
        if not self.swimmer:
            raise SceneError(f"{self.source}: the deck drives a swimmer: set 'swimmer on'")
        if not self.has("data"):
            raise SceneError(f"{self.source}: no data file: set 'data FILE'")

    def lammps_deck(self):
        """The LAMMPS deck: plain input a user can read and edit (sandswim.scene_deck)."""
        from .scene_deck import Deck
        self._deck_checks()
        return Deck(self).text()

    # ---- running --------------------------------------------------------------

    def write_engine_file(self, engine):
        """Write in.<name> or <name>.edmd into the scene's folder; returns its path."""
        if engine == "lammps":
            path = self.base / f"in.{self.name}"
            path.write_text(self.lammps_deck())
        elif engine == "edmd":
            path = self.base / f"{self.name}.edmd"
            path.write_text(self.edmd_scene())
        else:
            raise SceneError(f"engine '{engine}' is lammps or edmd")
        return path

    def command(self, engine, np=1, args=(), write=True):
        """(argv, cwd) that runs this scene in an engine; writes the engine's file
        (in.<name> or <name>.edmd, next to the scene) unless write=False."""
        build = _source_dir() / "build"
        try:
            from . import _paths
            build = pathlib.Path(_paths.BUILD_DIR)
        except ImportError:
            pass
        if engine not in ("lammps", "edmd"):
            raise SceneError(f"engine '{engine}' is lammps or edmd")
        path = self.write_engine_file(engine) if write else \
            self.base / (f"in.{self.name}" if engine == "lammps" else f"{self.name}.edmd")
        if engine == "lammps":
            argv = [str(build / "lmp_sandswim"), "-in", path.name, *args]
            if np > 1:
                argv = ["mpirun", "-np", str(np), *argv]
        else:
            if np > 1:
                raise SceneError("the EDMD engine runs on one core: no --np")
            argv = [str(build / "sandswim-edmd"), path.name, *args]
        return argv, self.base

    def run(self, engine, np=1, args=(), **kw):
        argv, cwd = self.command(engine, np, args)
        return subprocess.run(argv, cwd=cwd, **kw)


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="python -m sandswim.scene",
        description="One scene, both engines: write the LAMMPS deck or the EDMD scene of a "
                    "scene file, or run it (in the scene's folder).")
    sub = ap.add_subparsers(dest="cmd", required=True)
    for cmd, what in (("deck", "the LAMMPS deck"), ("edmd", "the EDMD scene file"),
                      ("check", "only check the scene")):
        p = sub.add_parser(cmd, help=f"print {what}")
        p.add_argument("scene")
    p = sub.add_parser("run", help="write the engine's file next to the scene and run it")
    p.add_argument("--engine", choices=("lammps", "edmd"), required=True)
    p.add_argument("--np", type=int, default=1, help="MPI ranks (LAMMPS)")
    p.add_argument("--dry-run", action="store_true",
                   help="print the command only (writes nothing)")
    p.add_argument("scene")
    p.add_argument("args", nargs=argparse.REMAINDER,
                   help="passed to the engine (e.g. -var strokes 1, --run-time 6)")
    a = ap.parse_args(argv)
    try:
        scene = Scene.from_file(a.scene)
        if a.cmd == "deck":
            sys.stdout.write(scene.lammps_deck())
        elif a.cmd == "edmd":
            sys.stdout.write(scene.edmd_scene())
        elif a.cmd == "check":
            scene.lammps_deck()
            scene.edmd_scene()
            print(f"{a.scene}: ok")
        else:
            args = a.args[1:] if a.args[:1] == ["--"] else a.args
            if a.dry_run:
                argv, cwd = scene.command(a.engine, a.np, args, write=False)
                print(f"cd {shlex.quote(str(cwd))} && {shlex.join(argv)}")
                return 0
            return scene.run(a.engine, a.np, args).returncode
    except SceneError as e:
        print(f"ERROR: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
