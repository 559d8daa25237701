"""Contact presets (potentials/*.lmp): current with src/model/contact.h, and
calibrated: a head-on binary collision in LAMMPS, with each preset's own
pair_coeff line and timestep, gives the paper's grain restitution
e = 0.70 +- 0.005 (Shimada et al.: epsilon_sand = 0.7) for the smallest and
largest grain pairs and a mixed pair, impact speeds 0.1 to 10, and eight
phases of the contact's start against the step grid.
"""

import math

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import presets  # noqa: E402
from sandswim.crosscheck import binary  # noqa: E402

TOLERANCE = 0.005        # the calibration band
SPEEDS = (0.1, 0.3, 1.0, 3.0, 10.0)
PAIRS = ((0.85, 0.85), (1.15, 1.15), (0.85, 1.15))
NPHASE = 8


def test_committed_presets_match_the_contact_model():
    assert presets.check() == [], "run: python -m sandswim.presets write"


def test_presets_compile_no_probe():
    """issue 8: presets.py compiled a C++ probe at run time; now every number
    comes through sandswim._model (and the committed files did not change)."""
    import ast
    from sandswim import _model
    with open(presets.__file__) as fh:
        tree = ast.parse(fh.read())
    imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    assert not imported & {"subprocess", "hashlib"}
    m = presets.contact_model([1.0e4])
    assert m["tsuji_input"] == _model.tsuji_input_for_restitution(0.7)
    # two grains of d = 0.85, area density 1: meff = m / 2 (closed form, contact.h)
    meff = math.pi * 0.85 ** 2 / 8.0
    assert m["meff"] == pytest.approx(meff, rel=1e-15)
    assert m["contact_time"][1.0e4] == pytest.approx(
        _model.HookeContact.with_restitution(1.0e4, 0.7).contact_time(meff), rel=1e-15)


def test_presets_span_three_decades_and_resolve_the_contact():
    values = [presets.read_preset(presets.preset_path(n)) for n in presets.ORDER]
    kn = [v["kn_grain"] for v in values]
    assert kn == sorted(kn)
    assert kn[-1] / kn[0] >= 1.0e3
    for v in values:
        assert v["kn_swimmer"] == v["kn_grain"] and v["kn_wall"] == v["kn_grain"]
        # the analytic contact time of the lightest pair, and >= 150 steps in it
        meff = math.pi * 0.85 ** 2 / 8.0
        zeta = -math.log(0.7) / math.sqrt(math.pi ** 2 + math.log(0.7) ** 2)
        tc = math.pi / math.sqrt(v["kn_grain"] / meff * (1.0 - zeta ** 2))
        assert v["tc_grain"] == pytest.approx(tc, rel=1e-12)
        assert v["tc_grain"] / v["dt_preset"] >= 150.0


def measure_restitution(name):
    """Restitution of every (pair, speed, phase) collision at the preset's own
    dt and Tsuji input, in one LAMMPS run (the cross-check's rung 1 code)."""
    values = presets.read_preset(presets.preset_path(name))
    return binary.measure(name, values["dt_preset"], values["tsuji_grain"], pairs=PAIRS,
                          speeds=SPEEDS, nphase=NPHASE)


@pytest.mark.parametrize("name", presets.ORDER)
def test_binary_collision_restitution(name):
    cases, e = measure_restitution(name)
    worst = int(np.argmax(np.abs(e - 0.7)))
    assert np.all(np.abs(e - 0.7) <= TOLERANCE), \
        f"{name}: e = {e[worst]:.5f} for (d1, d2, v, phase) = {cases[worst]}"
    # the same for light and heavy pairs: Tsuji's damping is mass-independent
    by_pair = [e[[i for i, c in enumerate(cases) if (c[0], c[1]) == p]] for p in PAIRS]
    means = [float(np.mean(x)) for x in by_pair]
    assert max(means) - min(means) < 0.002, means


def test_presets_past_hard_are_named_by_their_stiffness():
    """issue 21: kn1e7 and kn1e8 continue the series with only kn changed: the name is
    the stiffness, the Tsuji input and the steps per contact are hard's, so along
    soft ... kn1e8 the contact time falls as kn^-1/2 and nothing else moves."""
    hard = presets.read_preset(presets.preset_path("hard"))
    for name in ("kn1e7", "kn1e8"):
        assert name in presets.ORDER
        v = presets.read_preset(presets.preset_path(name))
        assert v["preset"] == name and v["kn_grain"] == float(name[2:])
        assert v["tsuji_grain"] == hard["tsuji_grain"]
        assert v["tc_grain"] == pytest.approx(
            hard["tc_grain"] * math.sqrt(hard["kn_grain"] / v["kn_grain"]), rel=1e-12)
        # dt_preset is t_c/150 rounded down to two digits: 150 to 153 steps per contact
        assert 150.0 <= v["tc_grain"] / v["dt_preset"] < 154.0


@pytest.mark.parametrize("name", presets.ORDER)
def test_preset_file_loads_in_lammps(name):
    """The include file is what LAMMPS reads (not only what read_preset parses): LAMMPS
    includes it, takes its pair_coeff line with the decks' pair style and its timestep,
    and its variables are the file's numbers exactly."""
    from sandswim import lammps_deck as L
    values = presets.read_preset(presets.preset_path(name))
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        lmp.commands_string(L.deck(
            L.header(boundary="p p p", comm_vel=True),
            L.command("region", "box block 0 4 0 4 -0.5 0.5"), "create_box 1 box",
            "create_atoms 1 single 1.0 2.0 0 units box",
            "create_atoms 1 single 2.05 2.0 0 units box",
            "set type 1 diameter 1.0 density/disc 1.0",
            L.command("include", presets.preset_path(name)),
            L.contact_law("${kn_grain}", "${tsuji_grain}"), L.neighbor(skin=0.3),
            L.integrator(), "timestep ${dt_preset}", "run 10"))
        for key in ("kn_grain", "tsuji_grain", "kn_swimmer", "kn_wall", "tc_grain",
                    "dt_preset"):
            assert lmp.extract_variable(key) == values[key], key
        assert lmp.extract_global("dt") == values["dt_preset"]
    finally:
        lmp.close()
