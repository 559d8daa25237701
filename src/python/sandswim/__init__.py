"""sandswim: swimmers in granular media, in LAMMPS and in a native EDMD engine.

The LAMMPS side::

    import sandswim
    lmp = sandswim.lammps(cmdargs=["-log", "none"])   # a lammps.lammps with our styles
    lmp.command("fix sw swimmer swimmer dplus 8 period 16")

or, for an instance made elsewhere::

    from lammps import lammps
    lmp = lammps()
    sandswim.register(lmp)
"""

import importlib

from ._lammps import lammps, library_path, preamble, register, sandswim_load, styles

# submodules load on first use, so "import sandswim" stays cheap and needs
# neither numpy nor the compiled EDMD module
_SUBMODULES = ("beds", "datafile", "edmd", "packing", "presets", "strokes")

__all__ = ["lammps", "library_path", "preamble", "register", "sandswim_load", "styles",
           *_SUBMODULES]
__version__ = "0.1.0"


def __getattr__(name):
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'sandswim' has no attribute {name!r}")
