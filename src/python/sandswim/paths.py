"""Where this build's parts are: the source tree, the build folder, the engines.

The one home of these look-ups (the scene writers, the presets, the sweep
and the cross-check read them from here).  ``SANDSWIM_SOURCE`` names another
source tree (its ``potentials/`` and ``examples/``); otherwise the tree this
build was made from (``_paths.py``, written by CMake), and without a build
the tree this file sits in.

Example:
    >>> from sandswim import paths
    >>> (paths.source_dir() / "potentials" / "medium.lmp").exists()
    True
"""

import os
import pathlib

__all__ = ["source_dir", "build_dir", "potentials_dir", "relative_to"]


def source_dir():
    """The sandswim source tree (src/model, potentials/, examples/)."""
    env = os.environ.get("SANDSWIM_SOURCE")
    if env:
        return pathlib.Path(env)
    try:
        from . import _paths
        return pathlib.Path(_paths.SOURCE_DIR)
    except ImportError:  # running from src/python without a build
        return pathlib.Path(__file__).resolve().parents[3]


def build_dir():
    """The build folder (lmp_sandswim, sandswim-edmd): this build's, else
    ``<source>/build``."""
    try:
        from . import _paths
        return pathlib.Path(_paths.BUILD_DIR)
    except ImportError:
        return source_dir() / "build"


def potentials_dir():
    """Where the preset include files live: ``<source>/potentials``."""
    return source_dir() / "potentials"


def relative_to(base, path):
    """``path`` relative to ``base`` when both are in one tree (below /), else absolute.

    Example:
        >>> relative_to("/a/b", "/a/c/d")
        '../c/d'
    """
    path, base = pathlib.Path(path).resolve(), pathlib.Path(base).resolve()
    if os.path.commonpath([path, base]) == os.sep:
        return str(path)
    return os.path.relpath(path, base)
