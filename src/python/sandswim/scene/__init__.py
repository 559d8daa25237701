"""One scene, both engines: the LAMMPS deck and the EDMD scene from one description.

A scene is written once, as a file in the EDMD scene format (``key value``
lines, ``#`` comments; ``examples/bulk/bulk.scene``) or as a Python object,
and run with either engine::

    python -m sandswim.scene deck bulk.scene > in.bulk       # the LAMMPS deck
    python -m sandswim.scene edmd bulk.scene > bulk.edmd     # the EDMD scene
    python -m sandswim.scene run --engine lammps bulk.scene --np 2
    python -m sandswim.scene run --engine edmd bulk.scene
    python -m sandswim.scene check bulk.scene                # what the engines would refuse

``run`` takes its own ``--np``, ``--engine`` and ``--dry-run`` before or after
the scene file; every other word after it (and everything after ``--``) goes
to the engine.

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
* DEM-only keys: ``preset`` soft|medium|stiff|hard|kn1e7|kn1e8 (default medium: the
  ``potentials/`` include file), ``timestep`` (0, the default: the preset's
  dt_preset; either way rounded down so that a stroke is a whole number of
  steps), ``kn`` (swimmer-grain stiffness; default the preset's),
  ``image`` yes|no, ``paper_bed`` (the bed that ``-var scale paper`` reads),
  ``pair`` granular/disk|granular (the grains' pair style: the plugin's
  frictionless kernel, the default, or stock pair granular, its reference;
  the deck's ``-var pair`` knob);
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

The package's layers, each importing only those before it:

* :mod:`~sandswim.scene.model`: the keys, their checks, derived values
  (``SceneModel``);
* :mod:`~sandswim.scene.lammps_writer` (the deck, built from the one deck
  writer :mod:`sandswim.lammps_deck`) and :mod:`~sandswim.scene.edmd_writer`
  (the EDMD scene);
* :mod:`~sandswim.scene.bounds`: the scene's intervals against the model's
  bounds (``src/model/output_bounds.h``), and the deck's own checks of its
  ``-var`` knobs;
* :mod:`~sandswim.scene.check`: ``check``, what the engines check before
  they run, through their parsers (data file, bed info, output folders);
* :mod:`~sandswim.scene.runner`: :class:`Scene`, the model with its writers
  and the commands that run it;
* :mod:`~sandswim.scene.cli`: ``python -m sandswim.scene``.

A scene without a swimmer (``swimmer off``) is a scene too: a bed under
gravity, walls and maybe the lid, run for ``duration`` time units with
``frames`` dump frames over it, in either engine.

Example:
    >>> from sandswim.scene import Scene
    >>> s = Scene(data="data.bulk", gravity=1, lid=True, swimmer=True, frequency=0.125,
    ...           run_strokes=3, bed_info_values={"swimmer_dplus": 6.0})
    >>> s.period
    12.0
    >>> s.edmd_keys()["run_time"]
    '144'
    >>> Scene(preset="rubber")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
      ...
    sandswim.scene.SceneError: Scene(): key 'preset' is one of soft, medium, ..., got 'rubber'
"""

from .model import (ALIASES, DEM_KEYS, FIX_SWIMMER_OPTIONAL, FROM_BED_INFO, PRESETS,
                    SCENE_KEYS, SceneError, SceneModel)
from .runner import ENGINES, Scene
from .cli import main

__all__ = ["Scene", "SceneModel", "SceneError", "main", "PRESETS", "FROM_BED_INFO",
           "FIX_SWIMMER_OPTIONAL", "DEM_KEYS", "SCENE_KEYS", "ALIASES", "ENGINES"]
