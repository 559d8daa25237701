"""Loading the sandswim styles into a LAMMPS instance from Python.

The plugin library (``libsandswim.so``) is not linked against liblammps: the
LAMMPS that loads it provides those symbols.  This module makes sure
liblammps is loaded into the global symbol namespace first, then hands the
instance's ``LAMMPS *`` to ``sandswim_register``.
"""

import ctypes
import os

_LIB = None


def library_path():
    """Path of the sandswim plugin library of this build.

    ``SANDSWIM_PLUGIN`` in the environment overrides it.
    """
    env = os.environ.get("SANDSWIM_PLUGIN")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    local = os.path.join(here, "libsandswim.so")
    if os.path.exists(local):
        return local
    try:
        from . import _paths
    except ImportError:  # pragma: no cover - only in a tree that was not built
        _paths = None
    if _paths is not None and _paths.PLUGIN_LIBRARY:
        return _paths.PLUGIN_LIBRARY
    raise FileNotFoundError(
        "sandswim: plugin library not found; build the project (cmake --build build) "
        "or set SANDSWIM_PLUGIN")


def _library():
    global _LIB
    if _LIB is None:
        import lammps as _lammps_pkg  # noqa: F401  (loads liblammps for us on first instance)
        # make liblammps' symbols global before the plugin resolves them
        for name in ("liblammps.so.0", "liblammps.so"):
            try:
                ctypes.CDLL(name, mode=ctypes.RTLD_GLOBAL)
                break
            except OSError:
                continue
        _LIB = ctypes.CDLL(library_path(), mode=ctypes.RTLD_GLOBAL)
        _LIB.sandswim_register.argtypes = [ctypes.c_void_p]
        _LIB.sandswim_register.restype = ctypes.c_int
        _LIB.sandswim_styles.argtypes = []
        _LIB.sandswim_styles.restype = ctypes.POINTER(ctypes.c_char)
    return _LIB


def _handle(lmp):
    """The ``LAMMPS *`` of a lammps.lammps, a PyLammps, a capsule or a raw pointer."""
    if isinstance(lmp, int):
        return ctypes.c_void_p(lmp)
    if isinstance(lmp, ctypes.c_void_p):
        return lmp
    inner = getattr(lmp, "lmp", None)
    if inner is not None and not isinstance(inner, ctypes.c_void_p):
        inner = getattr(inner, "lmp", inner)   # PyLammps wraps a lammps.lammps
    if isinstance(inner, ctypes.c_void_p):
        return inner
    if type(lmp).__name__ == "PyCapsule":
        from lammps import lammps as _lammps
        return _lammps(ptr=lmp).lmp
    raise TypeError(f"sandswim.register: cannot get a LAMMPS handle from {type(lmp).__name__}")


def register(lmp):
    """Register the sandswim styles into an existing LAMMPS instance.

    Args:
        lmp: a ``lammps.lammps``, a ``PyLammps``, the capsule LAMMPS' ``python``
            command passes for ``SELF``, or a raw ``LAMMPS *`` as an int.

    Returns:
        The same ``lmp``, for chaining.
    """
    rc = _library().sandswim_register(_handle(lmp))
    if rc != 0:
        raise RuntimeError("sandswim.register: registration failed (null LAMMPS handle)")
    return lmp


def lammps(*args, **kwargs):
    """A ``lammps.lammps`` instance with the sandswim styles registered.

    Takes the same arguments as ``lammps.lammps``.

    Example:
        >>> import sandswim
        >>> lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
        >>> "fix swimmer" in sandswim.styles()
        True
        >>> lmp.close()
    """
    from lammps import lammps as _lammps
    return register(_lammps(*args, **kwargs))


def styles():
    """The styles this library registers, as ["fix swimmer", ...]."""
    raw = _library().sandswim_styles()
    out, cur, i = [], b"", 0
    while True:
        c = raw[i]
        i += 1
        if c == b"\0":
            if not cur:
                return out
            out.append(cur.decode())
            cur = b""
        else:
            cur += c


def sandswim_load(ptr):
    """Entry point for the stock ``lmp``'s ``python`` command (see preamble())."""
    register(ptr)


def preamble():
    """The two input lines that load sandswim into the stock Debian ``lmp``.

    ``build/python`` must be on PYTHONPATH (or the package installed).
    """
    return ('python sandswim_load input 1 SELF format p here "from sandswim import sandswim_load"\n'
            "python sandswim_load invoke\n")
