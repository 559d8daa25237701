"""The scene with its writers and its runner: :class:`Scene`.

:class:`Scene` is the model (:class:`sandswim.scene.model.SceneModel`) with
the engines' inputs (:meth:`Scene.lammps_deck`, :meth:`Scene.edmd_scene`,
from :mod:`~sandswim.scene.lammps_writer` and
:mod:`~sandswim.scene.edmd_writer`) and the commands that run it.  The
layers: model <- writers <- runner <- command line.
"""

import subprocess

from ..launch import engine_env
from ..paths import build_dir
from . import edmd_writer, lammps_writer  # the writer modules (no name from the package)
from .model import SceneError, SceneModel

__all__ = ["Scene", "ENGINES"]

ENGINES = ("lammps", "edmd")


class Scene(SceneModel):
    """One scene for both engines (``sandswim.scene``'s text lists the keys).

    Args:
        name: the scene's name (file names, labels); a file's stem by default.
        base: the folder relative paths are resolved in (the scene file's).
        bed_info_values: the bed_info variables, instead of reading the file
            (for scenes built in Python without a bed on disk).
        **keys: scene keys with Python values (True/False for on/off).
    """

    # ---- the engines' inputs ------------------------------------------------

    def lammps_deck(self):
        """The LAMMPS deck: plain input a user can read and edit."""
        return lammps_writer.lammps_deck(self)

    def edmd_keys(self):
        """The EDMD scene as an ordered dict key -> text (validated by sandswim._edmd)."""
        return edmd_writer.edmd_keys(self)

    def edmd_scene(self):
        """The EDMD scene file text (docs/edmd.md)."""
        return edmd_writer.edmd_scene(self)

    def engine_file(self, engine):
        """The engine's input file next to the scene: in.<name> or <name>.edmd."""
        if engine not in ENGINES:
            raise SceneError(f"engine '{engine}' is lammps or edmd")
        return self.base / (f"in.{self.name}" if engine == "lammps" else f"{self.name}.edmd")

    def write_engine_file(self, engine):
        """Write in.<name> or <name>.edmd into the scene's folder; returns its path."""
        path = self.engine_file(engine)
        path.write_text(self.lammps_deck() if engine == "lammps" else self.edmd_scene())
        return path

    # ---- running ----------------------------------------------------------------

    def command(self, engine, np=1, args=(), write=True):
        """(argv, cwd) that runs this scene in an engine; writes the engine's file
        (in.<name> or <name>.edmd, next to the scene) unless write=False."""
        build = build_dir()
        path = self.write_engine_file(engine) if write else self.engine_file(engine)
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
        """Run the scene in an engine (in the scene's folder); subprocess.run's result.

        The engine starts in :func:`sandswim.launch.engine_env`: one thread a
        rank, and under root what Open MPI needs to start."""
        argv, cwd = self.command(engine, np, args)
        kw["env"] = engine_env(kw.get("env"))
        return subprocess.run(argv, cwd=cwd, **kw)
