"""``python -m sandswim.scene check``: what the engines check before they run, by their parsers.

:func:`check_scene` writes both engines' inputs (each writer validates its
keys: the EDMD keys by the EDMD engine's own parser, the deck's by
:func:`~sandswim.scene.lammps_writer.deck_checks`, the intervals by
:mod:`~sandswim.scene.bounds`), then reads the scene's inputs as the
engines read them and looks where they will write:

* the data file through the engines' parser (the EDMD engine's C++ reader,
  :func:`sandswim.datafile.read_data_file`): a missing, empty, truncated,
  binary or folder data file is refused with the engine's message;
* the bed's info file through the model's one reader (``src/model/bed_info.h``,
  already read to derive the scene's values);
* the folder of every output file of both engines exists and is a folder;
* the EDMD engine's whole load (``sandswim._edmd.check_scene``: the
  constructor's steps but opening the outputs): the bed info's values and
  their ranges (lid density, lid height, the swimmer's atom IDs, whole and
  different), the data against the scene (atoms inside the box, the
  swimmer's disks), by the engine's own code.  LAMMPS reads the same data
  and bed info: what EDMD refuses there LAMMPS refuses too, or runs
  something else than the scene says.

So ``check`` and ``run`` cannot disagree on these: a scene ``check`` passes
reaches the engine's first step.
"""

import os
import pathlib

from .model import SceneError

__all__ = ["check_scene", "OUTPUT_KEYS"]

OUTPUT_KEYS = ("strokes", "dump", "thermo", "checkpoint")


def check_scene(scene):
    """Raise SceneError with the first problem either engine would stop on."""
    s = scene
    s.lammps_deck()
    s.edmd_scene()
    _check_data(s)
    _check_edmd_load(s)
    for engine in ("lammps", "edmd"):
        for key in OUTPUT_KEYS:
            name = s.output(key, engine)
            if not name:
                continue
            path = pathlib.Path(os.path.expanduser(name))
            folder = (path if path.is_absolute() else s.base / path).parent
            if not folder.is_dir():
                what = "does not exist" if not folder.exists() else "is not a folder"
                raise SceneError(f"{s.where(key)}: the {engine} {key} file {name}: its folder "
                                 f"{folder} {what}")
    return s


def _check_edmd_load(s):
    from .. import _edmd
    try:
        _edmd.check_scene(s.edmd_keys(), str(s.base))
    except _edmd.InputError as e:
        lammps = ""
        if str(e).startswith("atom ") and "the data file's box" in str(e):
            # LAMMPS' read_data drops the atom and stops with its generic words
            lammps = ("; LAMMPS stops on it with its generic 'Did not assign all atoms "
                      "correctly'")
        raise SceneError(f"{s.source}: the EDMD engine refuses it at load: {e}{lammps}") from None


def _check_data(s):
    from .. import _edmd
    from ..datafile import read_data_file
    path = s.path("data")
    try:
        system = read_data_file(path)
    except (_edmd.InputError, ValueError, OSError) as e:
        raise SceneError(f"{s.where('data')}: data {s.get('data')}: {e}") from None
    ids = set(int(i) for i in system["ids"])
    for key in ("anterior", "posterior"):
        if s.swimmer and (s.has(key) or f"swimmer_{key}" in s.bed_info):
            atom = int(float(s.get(key))) if s.has(key) else int(s.bed_info[f"swimmer_{key}"])
            if atom not in ids:
                raise SceneError(f"{s.where(key)}: {key} {atom} is not an atom of the data file "
                                 f"{s.get('data')}")
