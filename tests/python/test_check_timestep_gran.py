"""fix check/timestep/gran: the DEM stability guard (issue 10, "Hard cases stay
numerically stable", last bullet; docs/fix_check_timestep_gran.rst).

A timestep too large for the stiffness used to give nonsense in silence.  The
guard names the step, the atoms and the number, and says what to change.
Each LAMMPS run is a subprocess (this LAMMPS has no C++ exceptions: an ERROR
ends the process); messages are matched on its output.

References:
- the steps per contact: t_c / dt with t_c = HookeContact::contact_time of
  src/model/contact.h (through sandswim._model), the eta of each damping
  model as pair granular applies it; the same formula, so 1e-12 relative;
- the overlap: the two atoms' positions (LAMMPS variables, numpy), 1e-12;
- the speed: the velocity the atom was given (free flight), 1e-12;
- MPI: the same vector on 1, 2 and 4 ranks.
"""

import math
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import LAUNCHER, env_with_python, error_line, run_lammps
from sandswim import _model, datafile, presets

HARD = presets.read_preset(presets.preset_path("hard"))
POTENTIALS = presets.potentials_dir()
D_SMALL, D_LARGE = 0.85, 1.15        # the two grain types of the decks
M_SMALL = math.pi * D_SMALL ** 2 / 4  # area mass (the data file's density column)
NAME = re.escape("Fix check/timestep/gran g")
TEN_DT = float(f"{10 * HARD['dt_preset']:.12g}")    # 1.1e-4, ten times the hard preset's step


def gas_data(path, n_side=16, spacing=1.3, speed=1.0, seed=7):
    """A granular gas on a square lattice, types 1 (d 1.15) and 2 (d 0.85) mixed,
    random velocities: IDs, positions and velocities do not depend on the ranks."""
    rng = np.random.default_rng(seed)
    ij = np.array([(i, j) for j in range(n_side) for i in range(n_side)], float)
    positions = (ij + 0.5) * spacing
    types = rng.integers(1, 3, len(ij))
    diameters = np.where(types == 1, D_LARGE, D_SMALL)
    velocities = rng.normal(0.0, speed, (len(ij), 2))
    box = (0.0, n_side * spacing, 0.0, n_side * spacing)
    datafile.write_data_file(path, positions, diameters, datafile.density_column(1.0, diameters),
                             box, velocities=velocities, types=types, atom_types=2)
    return types


# the decks' shared parts (format templates: {{ }} are LAMMPS' own braces)
HEAD = """units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
"""
HARD_PAIR = """include {potentials}/hard.lmp
pair_style granular
pair_coeff * * hooke ${{kn_grain}} ${{tsuji_grain}} damping tsuji tangential linear_nohistory 0 0
"""
INTEGRATE = """fix nve all nve/sphere disc
fix twod all enforce2d
"""


DECK = HEAD + """read_data {data}
""" + HARD_PAIR + """neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
""" + INTEGRATE + """timestep {dt}
fix g all check/timestep/gran {n} {keywords}
{extra}
thermo_style custom step {columns}
thermo_modify format float %.17g
thermo {thermo}
run {steps}
"""

COLUMNS = " ".join(f"f_g[{k}]" for k in range(1, 11))


def gas_deck(tmp_path, dt, n=100, keywords="", steps=500, thermo=100, extra="",
             columns=COLUMNS):
    data = tmp_path / "data.gas"
    if not data.exists():
        gas_data(data)
    return DECK.format(data=data.name, potentials=POTENTIALS, dt=dt, n=n, keywords=keywords,
                       steps=steps, thermo=thermo, extra=extra, columns=columns)


def thermo_rows(text, ncols):
    """The numeric thermo rows (step first) of a LAMMPS output."""
    rows = []
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == ncols + 1 and parts[0].isdigit():
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                pass
    return rows


def guard_lines(proc, kind):
    return [line for line in (proc.stdout + proc.stderr).splitlines()
            if line.startswith(f"{kind}: Fix check/timestep/gran")]


def hooke_tc(kn, eta, meff):
    return _model.HookeContact(kn, eta).contact_time(meff)


# ---- (a) the hard preset at 10x its dt_preset --------------------------------------------------


def test_the_hard_preset_at_ten_times_its_timestep_is_named(tmp_path):
    dt = TEN_DT
    tc = hooke_tc(HARD["kn_grain"], _model.tsuji_polynomial(HARD["tsuji_grain"]),
                  M_SMALL / 2)   # the type 2-2 pair: two grains of d 0.85
    pattern = (NAME + r": step 0: timestep 0\.00011 resolves the type 2-2 contact time (\S+) in "
               r"(\S+) steps, fewer than 20(\.0)? \(kn = 1000000(\.0)?, meff = (\S+) of two of "
               r"the lightest atoms of type 2 \(atom (\d+), mass (\S+)\)\): use a timestep of "
               r"at most (\S+) or a smaller kn")
    types = gas_data(tmp_path / "data.gas")
    first_small = int(np.flatnonzero(types == 2)[0]) + 1

    # action warn (default): one warning at setup, the run goes on; not repeated
    proc = run_lammps(gas_deck(tmp_path, dt), tmp_path)
    warnings = guard_lines(proc, "WARNING")
    assert len(warnings) == 1, warnings
    m = re.search(pattern, warnings[0])
    assert m, warnings[0]
    assert float(m.group(1)) == pytest.approx(tc, rel=1e-12)
    assert float(m.group(2)) == pytest.approx(tc / dt, rel=1e-12)    # 15.3
    assert float(m.group(5)) == pytest.approx(M_SMALL / 2, rel=1e-12)
    assert int(m.group(6)) == first_small             # the lightest atom: smallest ID of its type
    assert float(m.group(8)) == pytest.approx(tc / 20, rel=1e-12)
    rows = thermo_rows(proc.stdout, 10)
    assert [r[0] for r in rows] == [0, 100, 200, 300, 400, 500]

    # action error: the same text ends the run with a nonzero exit
    proc = run_lammps(gas_deck(tmp_path, dt, keywords="action error"), tmp_path, check=False)
    assert proc.returncode != 0
    line = error_line(proc)
    assert line.startswith("ERROR: Fix check/timestep/gran g: step 0:"), line
    assert re.search(pattern, line), line

    # at dt_preset (153 steps per contact): not a word, and the vector says why
    proc = run_lammps(gas_deck(tmp_path, HARD["dt_preset"], keywords="action error"), tmp_path)
    assert not [ln for ln in proc.stdout.splitlines() if "check/timestep/gran" in ln
                and ("WARNING" in ln or "ERROR" in ln)]
    rows = thermo_rows(proc.stdout, 10)
    assert len(rows) == 6
    for row in rows:
        assert row[1] == pytest.approx(tc / HARD["dt_preset"], rel=1e-12)
        assert row[2] < 0.2 and row[3] < 0.1        # overlaps and travel within the bounds


def test_a_timestep_past_the_stability_limit_is_an_error_even_with_action_warn(tmp_path):
    limit = 2.0 * math.sqrt((M_SMALL / 2) / HARD["kn_grain"])    # 2/omega = 1.07e-3
    proc = run_lammps(gas_deck(tmp_path, 1.2 * limit, keywords="action warn"), tmp_path,
                      check=False)
    assert proc.returncode != 0
    line = error_line(proc)
    m = re.search(NAME + r": step 0: timestep \S+ exceeds the stability limit (\S+) of the type "
                  r"2-2 contact \(2/omega, .*\): use a timestep of at most (\S+)", line)
    assert m, line
    assert float(m.group(1)) == pytest.approx(limit, rel=1e-12)


# ---- (b) an overlap too deep: the step, the atoms, the overlap ------------------------------------

COLLISION = HEAD + """region box block 0 20 0 20 -0.5 0.5 units box
create_box 2 box
create_atoms 2 single 9.5 10 0 units box
create_atoms 2 single 10.5 10 0 units box
create_atoms 1 single 3 3 0 units box
set type 1 diameter 1.15
set type 2 diameter 0.85
set group all density/disc 1.0
""" + HARD_PAIR + """neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
group a id 1
group b id 2
velocity a set {v} 0 0
velocity b set -{v} 0 0
""" + INTEGRATE + """timestep ${{dt_preset}}
fix g all check/timestep/gran 1 {keywords}
variable overlap equal 0.85-(x[2]-x[1])
thermo_style custom step f_g[2] f_g[5] v_overlap f_g[6] f_g[7]
thermo_modify format float %.17g
thermo 1
run 300
"""

OVERLAP_MSG = (NAME + r": step (\d+): atoms 1 and 2 \(types 2 and 2\) overlap by (\S+), (\S+) of "
               r"the smaller radius 0\.425, more than 0\.2: the contact is too soft for its load "
               r"or impact, or the timestep too large for it: use a stiffer contact, kn of at "
               r"least (\S+) for this pair instead of 1000000 .* with a timestep of at most (\S+) ")


def test_an_impact_too_fast_for_the_preset_names_the_step_the_atoms_and_the_overlap(tmp_path):
    # two grains of d 0.85 head-on at 2 x 110: the hard preset's contact reaches
    # about 0.23 of the radius, past the bound 0.2 at one step of the contact
    text = COLLISION.format(potentials=POTENTIALS, v=110, keywords="")
    proc = run_lammps(text, tmp_path)
    warnings = guard_lines(proc, "WARNING")
    assert len(warnings) == 1, warnings
    m = re.search(OVERLAP_MSG, warnings[0])
    assert m, warnings[0]
    step, overlap, ratio = int(m.group(1)), float(m.group(2)), float(m.group(3))
    rows = {int(r[0]): r for r in thermo_rows(proc.stdout, 5)}
    # the first step past the bound, by the fix's own per-step vector ...
    assert step == min(s for s, r in rows.items() if r[1] > 0.2)
    # ... and the overlap of the positions at that step
    assert overlap == pytest.approx(rows[step][3], rel=1e-12)
    assert ratio == pytest.approx(overlap / 0.425, rel=1e-12)
    assert (rows[step][4], rows[step][5]) == (1, 2)
    kn_new = float(m.group(4))
    assert kn_new == pytest.approx(1.0e6 * ratio / 0.2, rel=1e-12)
    assert float(m.group(5)) == pytest.approx(HARD["dt_preset"] * math.sqrt(1.0e6 / kn_new),
                                              rel=1e-12)

    # action error: the run ends at that step with that message
    proc = run_lammps(COLLISION.format(potentials=POTENTIALS, v=110, keywords="action error"),
                      tmp_path, check=False)
    assert proc.returncode != 0
    e = re.search(OVERLAP_MSG, error_line(proc))
    assert e, error_line(proc)
    assert int(e.group(1)) == step and float(e.group(2)) == overlap

    # an overlap 5 times the bound (the radius) is an error with action warn too
    proc = run_lammps(COLLISION.format(potentials=POTENTIALS, v=700, keywords=""), tmp_path,
                      check=False)
    assert proc.returncode != 0
    e = re.search(NAME + r": step (\d+): atoms 1 and 2 \(types 2 and 2\) overlap by \S+, (\S+) of",
                  error_line(proc))
    assert e, error_line(proc)
    assert float(e.group(2)) >= 1.0
    assert guard_lines(proc, "WARNING"), "the warning at 0.2 comes first"


# ---- (c) an atom too fast for the step -------------------------------------------------------------

FAST = HEAD + """region box block 0 40 0 40 -0.5 0.5 units box
create_box 2 box
create_atoms 1 single 5 5 0 units box
create_atoms 1 single 5 20 0 units box
create_atoms 2 single 30 30 0 units box
set type 1 diameter 1.15
set type 2 diameter 0.85
set group all density/disc 1.0
""" + HARD_PAIR + """group fast id 2
velocity fast set {v} 0 0
""" + INTEGRATE + """timestep ${{dt_preset}}
fix g all check/timestep/gran 5 {keywords}
thermo_style custom step f_g[3] f_g[8] f_g[9]
thermo_modify format float %.17g
thermo 5
run 10
"""


def test_an_atom_too_fast_for_the_timestep_is_named_with_its_speed(tmp_path):
    v, dt, r = 5000.0, HARD["dt_preset"], D_SMALL / 2
    proc = run_lammps(FAST.format(potentials=POTENTIALS, v=v, keywords=""), tmp_path)
    warnings = guard_lines(proc, "WARNING")
    assert len(warnings) == 1, warnings
    m = re.search(NAME + r": step 0: atom 2 moves at speed 5000(\.0)?: (\S+) per step, (\S+) of "
                  r"the smallest radius 0\.425, more than 0\.1 .*: reduce the timestep to at most "
                  r"(\S+)$", warnings[0].split(" (src/")[0])
    assert m, warnings[0]
    assert float(m.group(2)) == pytest.approx(v * dt, rel=1e-12)
    assert float(m.group(3)) == pytest.approx(v * dt / r, rel=1e-12)    # 0.129
    assert float(m.group(4)) == pytest.approx(0.1 * r / v, rel=1e-12)
    for row in thermo_rows(proc.stdout, 3):
        assert row[1] == pytest.approx(v * dt / r, rel=1e-12)
        assert (row[2], row[3]) == (pytest.approx(v, rel=1e-12), 2)
    # 4 times faster: past 5 x the bound, an error with action warn
    proc = run_lammps(FAST.format(potentials=POTENTIALS, v=4 * v, keywords=""), tmp_path,
                      check=False)
    assert proc.returncode != 0
    assert re.search(NAME + r": step 0: atom 2 moves at speed 20000", error_line(proc))
    # a bound of 0.2: silent
    proc = run_lammps(FAST.format(potentials=POTENTIALS, v=v, keywords="travel 0.2"), tmp_path)
    assert not guard_lines(proc, "WARNING")


# ---- the steps per contact of every type pair: the Hooke law of contact.h ----------------------------

# two atoms of each type; the lightest of type 1 has d 1.0, of type 2 d 0.85
PAIRS = HEAD + """region box block 0 20 0 20 -0.5 0.5 units box
create_box 2 box
create_atoms 1 single 2 2 0 units box
create_atoms 1 single 6 2 0 units box
create_atoms 2 single 2 6 0 units box
create_atoms 2 single 6 6 0 units box
set atom 1 diameter 1.15
set atom 2 diameter 1.0
set atom 3 diameter 0.9
set atom 4 diameter 0.85
set group all density/disc 1.0
{pair}
""" + INTEGRATE + """timestep {dt}
fix g all check/timestep/gran 10 {keywords}
thermo_style custom step f_g[1] f_g[4]
thermo_modify format float %.17g
run 0
"""

M1, M2 = math.pi * 1.0 ** 2 / 4, math.pi * 0.85 ** 2 / 4    # the lightest of each type
MEFF = {(1, 1): M1 / 2, (1, 2): M1 * M2 / (M1 + M2), (2, 2): M2 / 2}
TSUJI = HARD["tsuji_grain"]


LAWS = {
    # name: (pair commands, fix keywords, {type pair: (kn, eta)} for the expected minimum)
    "tsuji": (f"pair_style granular\npair_coeff * * hooke 1e6 {TSUJI} damping tsuji "
              "tangential linear_nohistory 0 0", "",
              {p: (1e6, _model.tsuji_polynomial(TSUJI)) for p in MEFF}),
    "velocity": ("pair_style granular\npair_coeff * * hooke 1e5 30 damping velocity "
                 "tangential linear_nohistory 0 0", "",
                 {p: (1e5, 30 / math.sqrt(m * 1e5)) for p, m in MEFF.items()}),
    "mass_velocity": ("pair_style granular\npair_coeff * * hooke 1e5 100 damping mass_velocity "
                      "tangential linear_nohistory 0 0", "",
                      {p: (1e5, 100 * m / math.sqrt(m * 1e5)) for p, m in MEFF.items()}),
    # per-type stiffness; the 1-2 pair mixed geometrically by pair granular
    "mixed": ("pair_style granular\n"
              f"pair_coeff 1 1 hooke 4e6 {TSUJI} damping tsuji tangential linear_nohistory 0 0\n"
              f"pair_coeff 2 2 hooke 1e5 {TSUJI} damping tsuji tangential linear_nohistory 0 0",
              "", {(1, 1): (4e6, _model.tsuji_polynomial(TSUJI)),
                   (1, 2): (math.sqrt(4e6 * 1e5), _model.tsuji_polynomial(TSUJI)),
                   (2, 2): (1e5, _model.tsuji_polynomial(TSUJI))}),
    # the preset's numbers given to the fix: they replace the pair style's
    "keywords": ("pair_style granular\npair_coeff * * hooke 1e3 0 damping velocity "
                 "tangential linear_nohistory 0 0", "kn 1e6 restitution 0.5",
                 {p: (1e6, _model.hooke_eta_for_restitution(0.5)) for p in MEFF}),
    # the plugin's kernel, pair granular/disk: the same law through its extract()
    # (src/lammps/contact_law.h), the same expected numbers as pair granular's
    "disk tsuji": (f"pair_style granular/disk\npair_coeff * * hooke 1e6 {TSUJI} damping tsuji "
                   "tangential linear_nohistory 0 0", "",
                   {p: (1e6, _model.tsuji_polynomial(TSUJI)) for p in MEFF}),
    "disk velocity": ("pair_style granular/disk\npair_coeff * * hooke 1e5 30 damping velocity "
                      "tangential linear_nohistory 0 0", "",
                      {p: (1e5, 30 / math.sqrt(m * 1e5)) for p, m in MEFF.items()}),
    "disk mixed": ("pair_style granular/disk\n"
                   f"pair_coeff 1 1 hooke 4e6 {TSUJI} damping tsuji tangential linear_nohistory 0 0\n"
                   f"pair_coeff 2 2 hooke 1e5 {TSUJI} damping tsuji tangential linear_nohistory 0 0",
                   "", {(1, 1): (4e6, _model.tsuji_polynomial(TSUJI)),
                        (1, 2): (math.sqrt(4e6 * 1e5), _model.tsuji_polynomial(TSUJI)),
                        (2, 2): (1e5, _model.tsuji_polynomial(TSUJI))}),
    # a pair style that is not granular: only with kn and restitution
    "gran/hooke": ("pair_style gran/hooke 1e6 NULL 0 NULL 0 0\npair_coeff * *",
                   "kn 1e6 restitution 0.7",
                   {p: (1e6, _model.hooke_eta_for_restitution(0.7)) for p in MEFF}),
}


@pytest.mark.parametrize("law", sorted(LAWS))
def test_steps_per_contact_is_the_hooke_contact_time_over_dt(tmp_path, law):
    pair, keywords, expected = LAWS[law]
    dt = 1.0e-5
    proc = run_lammps(PAIRS.format(pair=pair, dt=dt, keywords=keywords), tmp_path)
    (row,) = thermo_rows(proc.stdout, 2)
    tc = min(hooke_tc(kn, eta, MEFF[p]) for p, (kn, eta) in expected.items())
    assert row[1] == pytest.approx(tc / dt, rel=1e-12)
    assert row[2] == pytest.approx(tc / 20, rel=1e-12)
    assert not guard_lines(proc, "WARNING")


def test_a_pair_style_that_is_not_granular_is_said_and_gives_zero(tmp_path):
    pair = "pair_style gran/hooke 1e6 NULL 0 NULL 0 0\npair_coeff * *"
    proc = run_lammps(PAIRS.format(pair=pair, dt=1e-5, keywords=""), tmp_path)
    (row,) = thermo_rows(proc.stdout, 2)
    assert row[1:] == [0.0, 0.0]
    assert any(re.search(NAME + r": pair style gran/hooke is not granular: the contact times "
                         r"are not checked; give kn and restitution", w)
               for w in guard_lines(proc, "WARNING"))
    # a pair style without a list of finite-size atoms: the overlaps are off, and said
    proc = run_lammps(PAIRS.format(pair="pair_style zero 2.0\npair_coeff * *", dt=1e-5,
                                   keywords=""), tmp_path)
    assert any(re.search(NAME + r": pair style zero has no neighbor list of finite-size atoms "
                         r"\(a granular pair style\): the overlaps are not checked", w)
               for w in guard_lines(proc, "WARNING"))


# ---- outputs: every N steps, fix ave/time, Python, and the atom arrays -------------------------------

EXTRACT = r"""
import json, sys
import numpy as np
import sandswim
lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
lmp.file(sys.argv[1])
vec = [lmp.extract_fix("g", 0, 1, i) for i in range(10)]
x = lmp.numpy.extract_atom("x")[: lmp.get_natoms(), :2].copy()
v = lmp.numpy.extract_atom("v")[: lmp.get_natoms(), :2].copy()
r = lmp.numpy.extract_atom("radius")[: lmp.get_natoms()].copy()
ids = lmp.numpy.extract_atom("id")[: lmp.get_natoms()].copy()
box = lmp.extract_box()
ave = lmp.extract_fix("ave", 0, 0)
print(json.dumps({"vec": vec, "x": x.tolist(), "v": v.tolist(), "r": r.tolist(),
                  "ids": ids.tolist(), "L": box[1][0] - box[0][0], "ave": ave,
                  "dt": lmp.extract_global("dt")}))
lmp.close()
"""


def test_outputs_every_n_steps_in_ave_time_and_python_match_the_atoms(tmp_path):
    import json
    # the hard preset at 10x dt_preset, a hotter gas: overlaps and speeds to report;
    # bounds lifted so that the run stays silent
    dt = TEN_DT
    gas_data(tmp_path / "data.gas", spacing=1.17, speed=4.0)    # dense: contacts at each check
    text = gas_deck(tmp_path, dt, n=25, keywords="steps 1 overlap 10 travel 10", steps=100,
                    thermo=25, extra="fix ave all ave/time 25 4 100 f_g[2]")
    # the vector is computed on the steps of the checks (global_freq N): thermo and
    # fix ave/time sample it there; f_g[10] is the check's step
    proc = run_lammps(text, tmp_path)
    rows = thermo_rows(proc.stdout, 10)
    assert [r[0] for r in rows] == [0, 25, 50, 75, 100]
    assert [r[10] for r in rows] == [0, 25, 50, 75, 100]
    assert all(r[2] > 0.0 for r in rows[1:])
    ave = np.mean([r[2] for r in rows[1:]])
    (tmp_path / "in.extract").write_text(text)
    out = subprocess.run([sys.executable, "-c", EXTRACT, "in.extract"], cwd=tmp_path,
                         capture_output=True, text=True, env=env_with_python(), timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    d = json.loads(out.stdout.strip().splitlines()[-1])
    vec, x, v, r, ids, L = (d["vec"], np.array(d["x"]), np.array(d["v"]), np.array(d["r"]),
                            np.array(d["ids"]), d["L"])
    assert vec[9] == 100                               # checked at the run's last step
    assert d["ave"] == pytest.approx(ave, rel=1e-12)   # fix ave/time: steps 25, 50, 75, 100
    assert vec[1] == rows[-1][2]                      # the same run in Python
    # the deepest overlap, from all pairs (minimum image) of the atom arrays
    dx = x[:, None, :] - x[None, :, :]
    dx -= L * np.round(dx / L)
    dist = np.sqrt((dx ** 2).sum(-1))
    delta = r[:, None] + r[None, :] - dist
    np.fill_diagonal(delta, -1.0)
    ratio = delta / np.minimum(r[:, None], r[None, :])
    i, j = np.unravel_index(np.argmax(ratio), ratio.shape)
    assert ratio[i, j] > 0.0
    assert vec[1] == pytest.approx(ratio[i, j], rel=1e-12)
    assert vec[4] == pytest.approx(delta[i, j], rel=1e-12)
    assert (vec[5], vec[6]) == tuple(sorted((float(ids[i]), float(ids[j]))))
    # the fastest atom and its travel per step over the smallest radius
    speed = np.sqrt((v ** 2).sum(-1))
    k = int(np.argmax(speed))
    assert vec[7] == pytest.approx(speed[k], rel=1e-12)
    assert vec[8] == ids[k]
    assert vec[2] == pytest.approx(speed[k] * d["dt"] / r.min(), rel=1e-12)


# ---- MPI: the same vector on 1, 2 and 4 ranks --------------------------------------------------------

@pytest.mark.mpi
def test_the_same_vector_on_1_2_and_4_ranks(tmp_path):
    dt = TEN_DT
    gas_data(tmp_path / "data.gas", speed=4.0)
    text = gas_deck(tmp_path, dt, n=50, keywords="steps 1 overlap 10 travel 10", steps=300,
                    thermo=50)
    results = {}
    for nprocs in (1, 2, 4):
        proc = run_lammps(text, tmp_path, nprocs=nprocs)
        results[nprocs] = thermo_rows(proc.stdout, 10)
    one = results[1]
    assert len(one) == 7 and one[-1][2] > 0.0 and one[-1][8] > 0.0
    for nprocs in (2, 4):
        rows = results[nprocs]
        assert len(rows) == len(one)
        # the setup's check: bit for bit (the same positions, ties broken by atom ID)
        assert rows[0] == one[0]
        # later checks: measured bit for bit too over these 300 steps; another
        # decomposition may reorder the force sums, and collisions amplify such
        # round-off, so 1e-9 relative is allowed; the atoms named are the same
        for a, b in zip(rows[1:], one[1:]):
            assert a[6:8] == b[6:8] and a[9] == b[9] and a[10] == b[10]
            assert a[1:6] == pytest.approx(b[1:6], rel=1e-9)
            assert a[8] == pytest.approx(b[8], rel=1e-9)


# ---- bad arguments ---------------------------------------------------------------------------------

BAD = """units lj
dimension 2
atom_style {style}
region box block 0 10 0 10 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 5 5 0 units box
{pair}
fix g all check/timestep/gran {args}
run 0
"""
GRANULAR = "pair_style granular\npair_coeff * * hooke 1e4 0 tangential linear_nohistory 0 0"

BAD_CASES = [
    ("", r"Fix check/timestep/gran: needs N, the number of steps between checks"),
    ("0", r"Fix check/timestep/gran: N 0 must be a positive integer"),
    ("-5", r"Fix check/timestep/gran: N -5 must be a positive integer"),
    ("abc", r"Fix check/timestep/gran: N abc must be a positive integer"),
    ("2.5", r"Fix check/timestep/gran: N 2\.5 must be a positive integer"),
    ("10 steps 0", r"Fix check/timestep/gran: steps 0 must be positive"),
    ("10 steps -3", r"Fix check/timestep/gran: steps -3 must be positive"),
    ("10 steps abc", r"Fix check/timestep/gran: steps abc must be a number"),
    ("10 steps 1e400", r"Fix check/timestep/gran: steps 1e400 must be a finite number"),
    ("10 overlap 0", r"Fix check/timestep/gran: overlap 0 must be positive"),
    ("10 travel -0.1", r"Fix check/timestep/gran: travel -0\.1 must be positive"),
    ("10 action stop", r"Fix check/timestep/gran: action stop must be warn or error"),
    ("10 kn 0 restitution 0.7", r"Fix check/timestep/gran: kn 0 must be positive"),
    ("10 kn 1e5 restitution 1.5",
     r"Fix check/timestep/gran: restitution 1\.5 must be in \(0, 1\]"),
    ("10 kn 1e5 restitution 0", r"Fix check/timestep/gran: restitution 0 must be in \(0, 1\]"),
    ("10 kn 1e5", r"Fix check/timestep/gran: keyword kn needs restitution too"),
    ("10 restitution 0.7", r"Fix check/timestep/gran: keyword restitution needs kn too"),
    ("10 steps", r"Fix check/timestep/gran: keyword steps needs a value"),
    ("10 steps 20 steps 30",
     r"Fix check/timestep/gran: keyword steps given twice \(steps 20 and steps 30\)"),
    ("10 wiggle 3", r"Fix check/timestep/gran: unknown keyword wiggle"),
]


@pytest.mark.parametrize("args,expected", BAD_CASES, ids=[c[0] or "none" for c in BAD_CASES])
def test_bad_arguments_are_named(tmp_path, args, expected):
    proc = run_lammps(BAD.format(style="sphere", pair=GRANULAR, args=args), tmp_path,
                      check=False)
    assert proc.returncode != 0
    assert re.search(expected, error_line(proc)), error_line(proc)


def test_point_particles_are_refused(tmp_path):
    proc = run_lammps(BAD.format(style="atomic", pair="mass 1 1.0\npair_style zero 1.0\npair_coeff * *",
                                 args="10"), tmp_path, check=False)
    assert proc.returncode != 0
    assert re.search(r"Fix check/timestep/gran: needs per-atom radii \(atom_style sphere\)",
                     error_line(proc)), error_line(proc)
