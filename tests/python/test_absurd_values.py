"""Absurd physical values and lost atoms (issue 19, classes 9 and 10): where a value
cannot be right the styles refuse it, where it is legal but surely a mistake they
warn with the reason, and the stability guard watches the walls and the lid as
well as the grain pairs.  Each case runs a few atoms for a few steps in a
subprocess (this LAMMPS has no C++ exceptions) and matches the ERROR or WARNING.
"""

import re

import pytest

from conftest import error_line, run_lammps

# two grains (atoms 1, 2) and, for the swimmer, two disks of type 2 (atoms 3, 4)
BASE = """units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p {yb} p
region box block 0 40 0 {top} -0.5 0.5 units box
create_box 2 box
create_atoms 1 single 5 {y1} 0 units box
create_atoms 1 single 10 0.5 0 units box
set type 1 diameter 1.0 density 1.5
{swimmer_atoms}
pair_style granular/disk
pair_coeff * * hooke 1e4 0.0 damping velocity tangential linear_nohistory 0 0
comm_modify vel yes
timestep 1e-3
{fixes}
run {steps}
"""

SWIMMER_ATOMS = """create_atoms 2 single 22.5 20 0 units box
create_atoms 2 single 17.5 20 0 units box
set type 2 diameter 2.0 density 1.02
group sw type 2"""


def deck(fixes, yb="f", top=40, y1=0.5, steps=2, swimmer=False):
    return BASE.format(yb=yb, top=top, y1=y1, fixes=fixes, steps=steps,
                       swimmer_atoms=SWIMMER_ATOMS if swimmer else "")


def run(tmp_path, text):
    proc = run_lammps(text, tmp_path, check=False)
    return proc, proc.stdout + proc.stderr


SWIMMER = "fix s sw swimmer dplus 4 period 1 {args}\nfix n all nve/disk"

ERRORS = [
    # the bond cannot follow the stroke: K far too soft, or the disks far too heavy
    (deck(SWIMMER.format(args="K 1e-300"), swimmer=True),
     r"Fix swimmer: the bond's half period \S+ \(pi/omega, omega = sqrt\(K/mu\), K = 1e-300, "
     r"mu = \S+\) is longer than a phase T = 1: the disks cannot follow the stroke"),
    (deck(SWIMMER.format(args="density 1e300"), swimmer=True),
     r"Fix swimmer: the bond's half period .* is longer than a phase T = 1"),
    # a contact that outlasts a phase pushes nothing
    (deck(SWIMMER.format(args="kn 1e-300"), swimmer=True),
     r"Fix swimmer: the swimmer-grain contact time \S+ \(kn = 1e-300, .*\) is longer than a "
     r"phase T = 1: the disks cannot push the grains within a phase; use kn of at least"),
    # the lid's gravity must point down
    (deck("fix g all gravity 1 vector 0 1 0\nfix lid all wall/lid kn 1e4 height 5"),
     r"Fix wall/lid: the gravity \(0, 1, 0\) points up along y: the lid needs gravity pointing "
     r"down \(-y\)"),
    (deck("fix g all gravity 1 vector 1 0 0\nfix lid all wall/lid kn 1e4 height 5"),
     r"Fix wall/lid: the gravity \(1, 0, 0\) points sideways, with no part along y"),
    # two lids on one atom
    (deck("fix lid all wall/lid kn 1e4 height 5 gravity 1\n"
          "group one id 1\nfix lid2 one wall/lid kn 1e4 height 6 gravity 1"),
     r"Fix wall/lid: fix lid \(group all\) and fix lid2 \(group one\) are two lids on the same "
     r"1 atoms"),
    # a lid above a fixed box top: atoms leave the box first
    (deck("fix lid all wall/lid kn 1e4 height 500 gravity 1"),
     r"Fix wall/lid: height 500 is above the box top 40 of a fixed boundary \('f' along y\)"),
    # a void threshold is a packing fraction
    (deck("fix s all nve/disk\ngroup two id 1 2\n"
          "compute pg all packing/grid 40 40 sigma 2 swimmer two threshold -1 radius 1"),
     r"Compute packing/grid: threshold -1 must be in \(0, 1\] \(a packing fraction"),
]


@pytest.mark.parametrize("text, pattern", ERRORS,
                         ids=["K", "density", "kn", "lid gravity up", "lid gravity sideways",
                              "two lids", "lid above box", "packing threshold"])
def test_a_value_that_cannot_be_right_is_refused(tmp_path, text, pattern):
    proc, out = run(tmp_path, text)
    assert proc.returncode != 0, out[-2000:]
    assert re.search(pattern, error_line(proc)), error_line(proc) or out[-2000:]


WARNINGS = [
    # legal, but the stroke is breathing alone
    (deck(SWIMMER.format(args="lminus 5 lplus 5"), swimmer=True),
     r"WARNING: Fix swimmer: lplus 5 equals lminus: the bond never changes its length"),
    # bounds that lift the guard's checks
    (deck("fix n all nve/disk\nfix g all check/timestep/gran 1 overlap 5"),
     r"WARNING: Fix check/timestep/gran: overlap 5 is relative to the smaller radius: .* lifts "
     r"the overlap check"),
    (deck("fix n all nve/disk\nfix g all check/timestep/gran 1 travel 2"),
     r"WARNING: Fix check/timestep/gran: travel 2 is relative to the smallest radius"),
    # a lid typed for another bed: it falls a long way before it loads this one
    (deck("fix n all nve/disk gravity 1\nfix lid all wall/lid kn 1e4 height 300", yb="fm"),
     r"WARNING: Fix wall/lid: the lid at height 300 starts \S+ above the highest atom centre"),
]


@pytest.mark.parametrize("text, pattern", WARNINGS,
                         ids=["lplus == lminus", "guard overlap 5", "guard travel 2",
                              "lid far above"])
def test_a_value_that_is_surely_a_mistake_warns(tmp_path, text, pattern):
    proc, out = run(tmp_path, text)
    assert proc.returncode == 0, out[-3000:]
    assert re.search(pattern, out), out[-3000:]


def test_the_guard_measures_the_floor_and_names_the_atom(tmp_path):
    # atom 1 starts 0.15 into the floor (radius 0.5: 0.3 of it), at rest, no gravity:
    # the setup's check measures exactly that and warns above the 0.2 bound
    text = deck("fix n all nve/disk\nfix bottom all wall/disk kn 1e4 yplane 0.0 NULL\n"
                "fix g all check/timestep/gran 1\n"
                "thermo_style custom step f_g[11] f_g[12]\nthermo_modify format float %.12g",
                y1=0.35, steps=0)
    proc, out = run(tmp_path, text)
    assert proc.returncode == 0, out[-3000:]
    assert re.search(r"WARNING: Fix check/timestep/gran g: step 0: atom 1 overlaps the wall of "
                     r"fix bottom \(wall/disk\) by 0\.15\d*, 0\.3\d* of its radius 0\.5, more "
                     r"than 0\.2: .*kn of at least 15000", out), out[-3000:]
    rows = [ln.split() for ln in out.splitlines() if re.match(r"\s*0\s+\S+\s+1\s*$", ln)]
    assert rows and float(rows[0][1]) == pytest.approx(0.3, rel=1e-9), out[-2000:]


def test_a_soft_lid_that_lets_an_atom_through_is_named_by_the_guard(tmp_path):
    # the paper's heavy lid (100 per unit width, 40 wide) on two grains with a lid
    # contact 1000 times too soft: the guard names the atom sinking through the lid
    # before the lid itself stops the run (it used to say nothing)
    text = deck("fix n all nve/disk gravity 1\nfix bottom all wall/disk kn 1e4 yplane 0.0 NULL\n"
                "fix lid all wall/lid kn 10 height 1.1 density 100\n"
                "fix g all check/timestep/gran 10", steps=2000)
    proc, out = run(tmp_path, text)
    assert re.search(r"Fix check/timestep/gran g: step \d+: atom [12] overlaps the lid of fix "
                     r"lid \(wall/lid\) by \S+, \S+ of its radius 0\.5, more than 0\.2: the wall "
                     r"contact is too soft", out), out[-3000:]


def test_edmd_refuses_an_atom_above_the_box(tmp_path):
    edmd = pytest.importorskip("sandswim.edmd")
    edmd.write_data_file(str(tmp_path / "data.up"), [[1.0, 1.0], [3.0, 12.0]], [1.0, 1.0],
                         [1.5, 1.5], [0.0, 10.0, 0.0, 10.0])
    with pytest.raises(ValueError, match=r"atom 2 at y = 12 is above the data file's box "
                                         r"\(ylo yhi 0 10\): raise yhi in the data file"):
        edmd.from_data_file(str(tmp_path / "data.up"), gravity=1.0)
