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

from ._lammps import lammps, library_path, preamble, register, sandswim_load, styles

__all__ = ["lammps", "library_path", "preamble", "register", "sandswim_load", "styles"]
__version__ = "0.1.0"
