"""Contact presets: stock ``pair_style granular`` parameters for the bed, soft to kn1e8.

Each preset is a LAMMPS include file ``potentials/<name>.lmp`` that defines the
variables the decks use::

    include ${potentials}/medium.lmp
    pair_style granular
    pair_coeff * * hooke ${kn_grain} ${tsuji_grain} damping tsuji tangential linear_nohistory 0 0
    fix bottom all wall/gran granular hooke ${kn_wall} 0.0 damping velocity &
        tangential linear_nohistory 0 0 yplane 0 NULL
    fix lid all wall/lid kn ${kn_wall}
    fix sw swimmer swimmer dplus 8 period 16 kn ${kn_swimmer}
    timestep ${dt_preset}

Grain-grain contacts are Hooke springs with Tsuji's damping
eta sqrt(meff kn) vn, so the restitution (0.7, the paper's epsilon_sand) does
not depend on the two grains' masses; they are frictionless and keep no
history.  Swimmer-grain and wall-grain contacts are elastic (the paper's
swimmer and walls) with the same stiffness: the force a contact carries is
the local stress times a grain size wherever it sits, so equal stiffness
gives equal overlaps.

Every number comes from ``src/model/`` through :mod:`sandswim._model`: the
contact law (``contact.h``), the paper's constants (``paper.h``) and the
grain-pair formulas of ``presets.h``, so presets, ``fix swimmer`` and
``fix wall/lid`` can never disagree about the law.

Regenerate the files (they are committed) with::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.presets write

and check them with ``... -m sandswim.presets check`` (the tests do this).
"""

import argparse
import json
import math
import os
import pathlib
import sys

from . import _model
from .paths import potentials_dir, source_dir  # noqa: F401 (presets.source_dir: kept)

# name -> grain-grain normal stiffness kn (force per overlap, LJ units with
# grain diameter 1, area density 1, g = 1): five decades.  Past hard a preset
# is named by its stiffness (issue 21: is the DEM's kn -> infinity EDMD's
# t_c -> 0?); kn1e7 and kn1e8 keep the same law and the same steps per
# contact, so along the series only kn changes.
STIFFNESS = {"soft": 1.0e3, "medium": 1.0e4, "stiff": 1.0e5, "hard": 1.0e6,
             "kn1e7": 1.0e7, "kn1e8": 1.0e8}
ORDER = ("soft", "medium", "stiff", "hard", "kn1e7", "kn1e8")
# timestep = contact time of the lightest pair / STEPS_PER_CONTACT.  At 30
# steps per contact the measured restitution spreads over [0.695, 0.713]
# with the contact's phase against the step grid (the dashpot acts on a
# half-step velocity); at 100 its extremes reach 0.6952 and 0.7037, at 150
# it stays inside 0.70 +- 0.003 for every pair
# and impact speed (tests/python/test_presets.py, potentials/README.md).
STEPS_PER_CONTACT = 150
# the lightest pair: two grains of the smallest diameter, 1.0 - 0.15
SMALLEST_DIAMETER = _model.grain_diameter_min()
LARGEST_DIAMETER = _model.grain_diameter_max()


def preset_path(name):
    """Path of ``potentials/<name>.lmp``.

    Example:
        >>> preset_path("medium").name
        'medium.lmp'
    """
    if name not in STIFFNESS:
        raise KeyError(f"unknown preset {name!r}; one of {', '.join(ORDER)}")
    return potentials_dir() / f"{name}.lmp"


def contact_model(stiffnesses=None, diameter=SMALLEST_DIAMETER):
    """The contact-law numbers of src/model/ for the given stiffnesses.

    Returns a dict: the sand's restitution, its Hooke eta, the Tsuji input
    that gives it and the eta LAMMPS maps that input to, the restitution of
    that eta (a round trip), the paper's grain sizes, lid line density and
    gravity, the effective mass of a pair of grains of ``diameter``, and
    ``contact_time``: {kn: contact time of that pair} for each stiffness.

    Example:
        >>> m = contact_model([1.0e4])
        >>> m["restitution"], round(m["restitution_of_eta"], 12)
        (0.7, 0.7)
        >>> 0.016 < m["contact_time"][1.0e4] < 0.017
        True
    """
    if stiffnesses is None:
        stiffnesses = [STIFFNESS[n] for n in ORDER]
    paper = _model.PAPER
    e = paper["SAND_RESTITUTION"]
    eta = _model.hooke_eta_for_restitution(e)
    tsuji_input = _model.grain_tsuji_input()
    return {
        "restitution": e,
        "eta": eta,
        "tsuji_input": tsuji_input,
        "tsuji_eta": _model.tsuji_polynomial(tsuji_input),
        "restitution_of_eta": _model.hooke_restitution_for_eta(eta),
        "grain_diameter": paper["GRAIN_DIAMETER"],
        "polydispersity": paper["GRAIN_POLYDISPERSITY"],
        "lid_line_density": paper["LID_LINE_DENSITY"],
        "gravity": paper["GRAVITY"],
        "meff": _model.grain_pair_effective_mass(diameter),
        "contact_time": {float(kn): _model.grain_contact_time(float(kn), diameter)
                         for kn in stiffnesses},
    }


def _round_down(x, digits=2):
    """x rounded down to ``digits`` significant digits."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.floor(x / scale) * scale


def presets():
    """Every preset as a dict of the variables its include file defines."""
    model = contact_model()
    out = {}
    for name in ORDER:
        kn = STIFFNESS[name]
        tc = model["contact_time"][kn]
        out[name] = {
            "preset": name,
            "kn_grain": kn,
            "tsuji_grain": model["tsuji_input"],
            "restitution_grain": model["restitution"],
            "kn_swimmer": kn,
            "kn_wall": kn,
            "tc_grain": tc,
            "dt_preset": float(f"{_round_down(tc / STEPS_PER_CONTACT):.2g}"),
        }
    return out, model


def render(name, values, model):
    """Text of the include file of one preset."""
    v = values
    lines = [
        f"# sandswim contact preset '{name}': grain-grain kn = {v['kn_grain']:g}",
        "# Generated by `python -m sandswim.presets write` from src/model/contact.h;",
        "# do not edit by hand (tests/python/test_presets.py checks it).",
        "#",
        "# Grain-grain, stock pair_style granular, frictionless and history-free:",
        "#   pair_coeff * * hooke ${kn_grain} ${tsuji_grain} damping tsuji "
        "tangential linear_nohistory 0 0",
        "# F = kn delta + eta sqrt(meff kn) vn: the restitution does not depend on the",
        f"# masses.  LAMMPS maps tsuji_grain through Tsuji's polynomial to eta = "
        f"{model['tsuji_eta']:.6f},",
        f"# which gives e = {model['restitution']:g} for a Hooke spring "
        "(contact.h: tsuji_input_for_restitution).",
        "# Swimmer-grain (fix swimmer kn) and wall-grain (fix wall/gran, fix wall/lid kn):",
        "# elastic, same stiffness, so the same stress gives the same overlap everywhere.",
        f"# tc_grain: contact time of the lightest pair (d = {SMALLEST_DIAMETER}, "
        f"meff = {model['meff']:.6f});",
        f"# dt_preset <= tc_grain / {STEPS_PER_CONTACT} (restitution 0.70 +- 0.005 at this "
        "step, see potentials/README.md).",
        f"variable preset string {name}",
    ]
    for key in ("kn_grain", "tsuji_grain", "restitution_grain", "kn_swimmer", "kn_wall",
                "tc_grain", "dt_preset"):
        lines.append(f"variable {key} equal {v[key]!r}")
    return "\n".join(lines) + "\n"


def read_preset(path):
    """The ``variable NAME equal VALUE`` definitions of an include file, as floats."""
    out = {}
    for line in pathlib.Path(path).read_text().splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0] == "variable":
            if parts[2] == "equal":
                out[parts[1]] = float(parts[3])
            elif parts[2] == "string":
                out[parts[1]] = parts[3]
    return out


def write(directory=None):
    """Write every preset's include file; returns the paths."""
    directory = pathlib.Path(directory) if directory else potentials_dir()
    directory.mkdir(parents=True, exist_ok=True)
    values, model = presets()
    paths = []
    for name in ORDER:
        path = directory / f"{name}.lmp"
        path.write_text(render(name, values[name], model))
        paths.append(path)
    return paths


def check(directory=None):
    """Names of the committed presets that differ from what contact.h gives."""
    directory = pathlib.Path(directory) if directory else potentials_dir()
    values, model = presets()
    stale = []
    for name in ORDER:
        path = directory / f"{name}.lmp"
        if not path.exists() or path.read_text() != render(name, values[name], model):
            stale.append(name)
    return stale


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m sandswim.presets",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("action", choices=["write", "check", "show"])
    parser.add_argument("--dir", default=None, help="potentials directory (default: source tree)")
    args = parser.parse_args(argv)
    if args.action == "write":
        for p in write(args.dir):
            print(p)
        return 0
    if args.action == "check":
        stale = check(args.dir)
        if stale:
            print("stale presets: " + ", ".join(stale) + " (run: python -m sandswim.presets write)")
            return 1
        print("presets match src/model/contact.h")
        return 0
    values, _ = presets()
    print(json.dumps(values, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
