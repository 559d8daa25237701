"""Granular beds for the swimmer: seeded, settled in LAMMPS, written as data files.

A bed is the paper's 2D sand: frictionless disks with diameters uniform on
1.0 +- 0.15 and area density 1, periodic in x, on a specular (frictionless,
elastic) bottom wall at y = 0, settled under g = 1 either below the heavy lid
(the "bulk" case, fix wall/lid with line density 100) or with a free surface.
The contact law is one of the presets in ``potentials/``.

Command line (``PYTHONPATH=build/python /usr/bin/python3 -m sandswim.beds ...``)::

    # a bulk bed 40 wide, about 20 deep, settled under the lid
    python -m sandswim.beds bed --width 40 --depth 20 --preset medium --seed 1 --out bed.data
    # the same without the lid
    python -m sandswim.beds bed --free --width 40 --depth 20 --out free.data
    # carve a swimmer of D+ = 8 with its axis 10 below the surface, relax around it
    python -m sandswim.beds swimmer --bed bed.data --dplus 8 --depth 10 --out swim.data

From Python::

    from sandswim import beds
    info = beds.make_bed(beds.BedSpec(width=40, depth=20, lid=True), "bed.data")
    beds.insert_swimmer("bed.data", "swim.data", dplus=8, depth=10)

Output: ``FILE`` is a LAMMPS data file for ``atom_style sphere``
(``atom-ID type diameter density x y z``).  Its density column is the
*sphere* density that makes LAMMPS' read_data, which sets
mass = density * (4/3) pi r^3 even in 2D, give the disk mass
rho_area * pi d^2 / 4: density = 1.5 rho_area / d.  No ``set`` command is
needed after read_data, and the EDMD engine reads the same file with the
same convention.  Type 1 = grains, type 2 = the swimmer's disks (anterior
first, then posterior).  ``FILE.lmp`` is a LAMMPS include file with the
bed's numbers as variables (``bed_lid_height``, ``bed_surface``, ...); both
files start with comments stating the seed, the preset and the measured
packing fraction and overlaps.

The package, one module per concept, each importing only those before it:
:mod:`~sandswim.beds.files` (the data and info files, the completion rule,
``load_bed``), :mod:`~sandswim.beds.settle` (settling in LAMMPS,
``make_bed``), :mod:`~sandswim.beds.swimmer` (``insert_swimmer``) and
:mod:`~sandswim.beds.cli` (the command line).  This namespace holds the
names of all of them.

Nothing silent, nothing half-written:

- Every argument is checked in Python before LAMMPS starts; a bad one raises
  :class:`BedInputError` (a ``ValueError``) naming the argument and its value,
  and the command line prints it as one line naming the option
  (``sandswim.beds: --lid-density 0 must be positive``) and exits 2.
- ``swimmer`` refuses a bed that already holds a swimmer (``--replace-swimmer``
  removes the old disks first) and an ``--out`` that is the ``--bed`` itself
  (``--overwrite-bed`` allows it).
- The pinned LAMMPS has no C++ exceptions: an ERROR ends the process.  The
  command line therefore runs the LAMMPS part in a child process with a log
  file, and when LAMMPS stops it prints LAMMPS' ERROR line and exits 1.
- Both files are written in a hidden folder next to FILE and renamed into
  place at the end, FILE first and FILE.lmp last (any old FILE.lmp is removed
  before): a FILE without its FILE.lmp is incomplete, and ``swimmer`` refuses it.
"""

from .files import (BED_INFO_KEYS, DENSITY_NOTE, DMAX, DMIN, GRAIN_TYPE, GRAVITY, HARD_DISKS,
                    LID_LINE_DENSITY, MAX_GRAINS, PACKING_GUESS, PROG, SAND_DENSITY, SETTLED_KE,
                    SPACING, SWIMMER_DENSITY, SWIMMER_TYPE, BedInputError, _atom_list, _commit,
                    _fsync, _number, _value_text, _work_folder, _write_info, check_out,
                    info_path, load_bed, overlaps, read_data, read_info, sphere_density,
                    surface_height, write_data)
from .settle import (BedSpec, _finish, _lammps, _lattice, _scene, _settle, _settle_bed, _state,
                     check_spec, grain_count, make_bed, mean_grain_area)
from .swimmer import _carve_plan, _cut_swimmer, _relax_swimmer, insert_swimmer
from .cli import OPTIONS, main

__all__ = ["BedSpec", "BedInputError", "make_bed", "insert_swimmer", "load_bed", "read_data",
           "write_data", "read_info", "info_path", "overlaps", "surface_height", "grain_count",
           "main"]
