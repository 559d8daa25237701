"""The LAMMPS deck of a scene: moved to :mod:`sandswim.scene.lammps_writer`
(this name is kept for code that imports it).

Example:
    >>> from sandswim.scene_deck import Deck, knob
    >>> knob("strokes", 3)
    'variable        strokes index 3'
"""

from .scene.lammps_writer import *  # noqa: F401,F403
from .scene.lammps_writer import FREE_SURFACE, Deck, knob, resumed_name  # noqa: F401
