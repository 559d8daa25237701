"""The one LAMMPS deck writer: the named pieces every sandswim deck is made of.

Every LAMMPS input the package writes (the scene's deck, the bed tool, the
cross-check rungs, the benches) takes its lines from here, so the contact
law, the walls, the lid and the integrator are each typed once:

* :func:`header`: units, dimension, atom style, boundary, communication;
* :func:`contact_law`: ``pair_style`` and the grains' ``pair_coeff`` (Hooke
  normal spring with Tsuji damping, frictionless: the presets' law,
  ``potentials/README.md``) in the plugin's kernel ``granular/disk``
  (``docs/pair_granular_disk.rst``) or stock ``granular``, its reference (the
  same words and, to round-off, the same forces), and :func:`elastic_pair`
  for the swimmer's type pair (undamped, optionally with its own small
  ``cutoff``);
* :func:`neighbor`: the neighbor settings fix swimmer keeps exact candidate
  lists under;
* :func:`integrator`: ``nve/disk`` (translation in the plane only: no torque
  and no z on frictionless disks; optionally the scene's gravity);
* :func:`gravity` (``fix gravity``, for decks that keep it apart),
  :func:`floor` (the specular bottom wall, ``fix wall/disk``) and
  :func:`lid` (the paper's heavy lid, ``fix wall/lid``);
* :func:`guard`: the DEM stability guard ``fix check/timestep/gran``.

A piece returns deck lines (a long command continued with ``&`` as a user
would type it).  :func:`deck` joins pieces into text for
``lmp.commands_string``; :func:`one_command` makes one command of a piece
for ``lmp.command``.  Values are given as LAMMPS text (``"${kn_grain}"``)
or numbers (written so that they read back the same).

Example:
    >>> from sandswim import lammps_deck as L
    >>> print(L.deck(L.contact_law(), L.elastic_pair("* 2", cutoff=0.5)))
    pair_style      granular/disk
    pair_coeff      * * hooke ${kn_grain} ${tsuji_grain} damping tsuji tangential linear_nohistory 0 0
    pair_coeff      * 2 hooke ${kn_swimmer} 0.0 damping velocity tangential linear_nohistory 0 0 cutoff 0.5
    <BLANKLINE>
    >>> L.one_command(L.floor(kn=1e4))
    'fix             bottom all wall/disk kn 10000.0 yplane 0.0 NULL'
"""

import os

__all__ = ["command", "deck", "one_command", "header", "contact_law", "elastic_pair",
           "neighbor", "integrator", "gravity", "floor", "lid", "guard", "value"]

COLUMN = 16        # a command's arguments start in this column (the decks' layout)
# the pair styles of the grains' law: the plugin's kernel for frictionless disks
# (docs/pair_granular_disk.rst) and stock pair granular, its reference; both
# read the same pair_coeff words and give the same forces to round-off
PAIR_STYLES = ("granular/disk", "granular")
PAIR_STYLE = "granular/disk"
# the frictionless, history-free tangential part of every granular line
NO_FRICTION = "tangential linear_nohistory 0 0"


def value(x):
    """LAMMPS text of a value: text as given, a number as its round trip.

    Example:
        >>> import pathlib
        >>> value("${kn_wall}"), value(0.5), value(10000.0), value(pathlib.Path("a/b.data"))
        ('${kn_wall}', '0.5', '10000.0', 'a/b.data')
    """
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    return x if isinstance(x, str) else repr(x)


def command(name, *args):
    """One deck line: the command, padded to the arguments' column, and its arguments."""
    return f"{name:<{COLUMN - 1}} {' '.join(value(a) for a in args)}".rstrip()


def deck(*pieces):
    """The text of pieces (lists of lines, or single lines), one line each."""
    lines = []
    for p in pieces:
        lines += [p] if isinstance(p, str) else list(p)
    return "\n".join(lines) + "\n"


def one_command(piece):
    """A piece of one command (maybe continued with ``&``) as a single line."""
    lines = [piece] if isinstance(piece, str) else list(piece)
    out = ""
    for ln in lines:
        ln = ln.strip()
        if ln.endswith("&"):
            out += ln[:-1].rstrip() + " "
        else:
            out += ln
    return out


def header(boundary="p fm p", atom_map=True, comm_vel=True):
    """units lj, 2D disks (atom_style sphere), the boundary; ``p fm p`` is the
    beds' (periodic x, a floor at y = 0 and the box grown upward)."""
    lines = [command("units", "lj"), command("dimension", "2"), command("atom_style", "sphere")]
    if atom_map:
        lines.append(command("atom_modify", "map array"))
    lines.append(command("boundary", boundary))
    if comm_vel:
        lines.append(command("comm_modify", "vel yes"))
    return lines


def contact_law(kn="${kn_grain}", damp="${tsuji_grain}", types="* *", style=None):
    """The grains' contact law: a Hooke normal spring ``kn`` and Tsuji damping
    (``damp``: Tsuji's input, ``presets``), frictionless and history-free (the
    presets' law; ``potentials/README.md``), in pair style ``style`` (default
    :data:`PAIR_STYLE`; one of :data:`PAIR_STYLES`, or a deck's ``${pair}`` knob)."""
    style = PAIR_STYLE if style is None else style
    if style not in PAIR_STYLES and not style.startswith("${"):
        raise ValueError(f"lammps_deck: pair style '{style}' is one of {', '.join(PAIR_STYLES)}")
    return [command("pair_style", style),
            command("pair_coeff", types, "hooke", kn, damp, "damping tsuji", NO_FRICTION)]


def elastic_pair(types, kn="${kn_swimmer}", cutoff=None):
    """An undamped Hooke contact for a type pair (the swimmer's, ``* 2``): fix
    swimmer excludes those pairs and owns their contacts; a small ``cutoff``
    keeps the big disks out of the neighbor bins."""
    args = [types, "hooke", kn, "0.0 damping velocity", NO_FRICTION]
    if cutoff is not None:
        args += ["cutoff", cutoff]
    return [command("pair_coeff", *args)]


def neighbor(skin=0.3):
    """``neighbor SKIN bin`` and a rebuild check every step (fix swimmer keeps
    exact candidate lists under ``every 1 delay 0 check yes``)."""
    return [command("neighbor", skin, "bin"), command("neigh_modify", "every 1 delay 0 check yes")]


def integrator(group="all", gravity=None, fix_id="integrate"):
    """Velocity Verlet of the disks' translation in the plane: ``fix nve/disk``
    (``docs/fix_nve_disk.rst``), with the scene's gravity g along -y if given.

    Frictionless disks feel no torque (every contact law here is normal only:
    the grains', the swimmer's, the walls'), and no force here has a z part, so
    neither rotation nor z is integrated and no ``fix enforce2d`` is needed:
    ``nve/disk gravity g`` moves the disks bit for bit as ``nve/sphere disc`` +
    ``enforce2d`` + ``fix gravity g`` at the same place did
    (tests/python/test_fix_nve_disk.py)."""
    return [command("fix", fix_id, group, "nve/disk",
                    *([] if gravity is None else ["gravity", gravity]))]


def gravity(g, group="all"):
    """Gravity g along -y."""
    return [command("fix", "gravity", group, "gravity", g, "vector 0 -1 0")]


def floor(group="all", kn="${kn_wall}", fix_id="bottom", top=None):
    """The specular bottom wall at y = 0: an elastic Hooke wall for frictionless
    disks (``fix wall/disk``, ``docs/fix_wall_disk.rst``: fix wall/gran's force
    for this law, bit for bit), and a second such wall at y = ``top`` if given."""
    return [command("fix", fix_id, group, "wall/disk kn", kn, "yplane 0.0",
                    "NULL" if top is None else value(top))]


def lid(group="all", kn="${kn_wall}", density="${bed_lid_density}", height=None,
        velocity=None, restitution=None, damp=None, fix_id="lid"):
    """The paper's heavy lid (``fix wall/lid``): line density, and optionally its
    start height and velocity, restitution and drag (``docs/fix_wall_lid.rst``)."""
    first = [command("fix", fix_id, group, "wall/lid kn", kn, "density", density)]
    rest = []
    if height is not None:
        rest += ["height", value(height)]
    if velocity is not None:
        rest += ["velocity", value(velocity)]
    if restitution is not None:
        rest += ["restitution", value(restitution)]
    if damp is not None:
        rest += ["damp", value(damp)]
    if not rest:
        return first
    return [first[0] + " &", f"{'':<{COLUMN}}{' '.join(rest)}"]


def guard(group="grains", every=1000):
    """The DEM stability guard (``docs/fix_check_timestep_gran.rst``)."""
    return [command("fix", "guard", group, "check/timestep/gran", every)]
