"""fix swimmer: every bad input ends LAMMPS with a specific ERROR line naming the
argument and its value (run in a subprocess: this LAMMPS has no C++ exceptions)."""

import re

import pytest

from conftest import error_line, run_lammps

# two disks of type 2 (atoms 1, 2) and a grain (atom 3) in an empty periodic box
BASE = """units lj
dimension 2
atom_style sphere
boundary p p p
region box block 0 40 0 40 -0.5 0.5 units box
create_box 2 box
create_atoms 2 single 22.5 20 0 units box
create_atoms 2 single 17.5 20 0 units box
create_atoms 1 single 30 30 0 units box
set type 1 diameter 1.0
set type 2 diameter 2.0
set type 2 density/disc 0.68
pair_style granular
pair_coeff * * hooke 1e4 0 tangential linear_nohistory 0 0
comm_modify vel yes
group sw id 1 2
group three id 1 2 3
group one id 1
fix nve all nve/sphere disc
fix twod all enforce2d
timestep {dt}
{pre}
fix s {group} swimmer {args}
run 2
"""


def run_bad(tmp_path, args, group="sw", pre="", dt=1.0e-4, base=BASE):
    proc = run_lammps(base.format(args=args, group=group, pre=pre, dt=dt), tmp_path,
                      check=False)
    return proc, error_line(proc)


CASES = [
    # (fix arguments, group, extra commands before the fix, expected ERROR text regex)
    ("dplus 4 period 1", "three", "", r"Fix swimmer: group three holds 3 atoms, needs exactly 2"),
    ("dplus 4 period 1", "one", "", r"Fix swimmer: group one holds 1 atoms, needs exactly 2"),
    ("dplus 4 period 1", "sw", "set atom 2 diameter 0.0",
     r"Fix swimmer: atom 2 in group sw is a point particle \(radius 0\)"),
    ("dplus 4 period 1 dminus 5", "sw", "",
     r"Fix swimmer: dminus 5(\.0)? must be smaller than dplus 4(\.0)?"),
    ("dplus 4 period 1 dminus 4", "sw", "",
     r"Fix swimmer: dminus 4(\.0)? must be smaller than dplus 4(\.0)?"),
    ("dplus 4 period 0", "sw", "", r"Fix swimmer: period 0(\.0)? must be positive"),
    ("dplus 4 period -2.5", "sw", "", r"Fix swimmer: period -2\.5 must be positive"),
    ("dplus -4 period 1", "sw", "", r"Fix swimmer: dplus -4(\.0)? must be positive"),
    ("dplus 4 period 1 K 0", "sw", "", r"Fix swimmer: K 0(\.0)? must be positive"),
    ("dplus 4 period 1 K -1e4", "sw", "", r"Fix swimmer: K -10000(\.0)? must be positive"),
    ("dplus 4 period 1 density 0", "sw", "", r"Fix swimmer: density 0(\.0)? must be positive"),
    ("dplus 4 period 1 kn -5", "sw", "", r"Fix swimmer: kn -5(\.0)? must be positive"),
    ("dplus 4 period 1 kn 0", "sw", "", r"Fix swimmer: kn 0(\.0)? must be positive"),
    ("dplus 4 period 1 wiggle 3", "sw", "", r"Fix swimmer: unknown keyword wiggle"),
    ("dplus 4 period 1 K", "sw", "", r"Fix swimmer: keyword K needs a value"),
    ("period 1", "sw", "", r"Fix swimmer: dplus is required"),
    ("dplus 4", "sw", "", r"Fix swimmer: period is required"),
    ("dplus 4 period 1 deflate 0", "sw", "", r"Fix swimmer: deflate 0(\.0)? must be in \(0, 1\]"),
    ("dplus 4 period 1 deflate 1.5", "sw", "",
     r"Fix swimmer: deflate 1\.5 must be in \(0, 1\]"),
    ("dplus 4 period 1 restitution 0", "sw", "",
     r"Fix swimmer: restitution 0(\.0)? must be in \(0, 1\]"),
    ("dplus 4 period 1 mass heavy", "sw", "", r"Fix swimmer: mass heavy must be area or fixed"),
    ("dplus 4 period 1 anterior 3", "sw", "",
     r"Fix swimmer: anterior 3 is not an atom of group sw \(atoms 1 and 2\)"),
    # the bed info's swimmer_anterior equal to its swimmer_posterior (issue 19, class 6):
    # the deck gives both; EDMD refuses the same (anterior and posterior must differ)
    ("dplus 4 period 1 anterior 2 posterior 2", "sw", "",
     r"Fix swimmer: anterior and posterior must be different atoms, both are 2"),
    ("dplus 4 period 1 posterior 3", "sw", "",
     r"Fix swimmer: posterior 3 is not an atom of group sw \(atoms 1 and 2\)"),
    ("dplus 4 period 1 posterior 0", "sw", "", r"Fix swimmer: posterior 0 must be a positive atom ID"),
    ("dplus 4 period 1 lminus 6 lplus 5", "sw", "",
     r"Fix swimmer: lplus 5(\.0)? must not be smaller than lminus 6(\.0)?"),
    ("dplus 4 period 1 K abc", "sw", "", r"Expected floating point parameter instead of 'abc'"),
    ("dplus 45 period 1", "sw", "",
     r"Fix swimmer: periodic box length 40(\.0)? along x must exceed 46(\.0)?"),
]


@pytest.mark.parametrize("args,group,pre,expected", CASES,
                         ids=[re.sub(r"\W+", "_", c[3])[13:60] for c in CASES])
def test_bad_input_is_a_specific_error(tmp_path, args, group, pre, expected):
    proc, line = run_bad(tmp_path, args, group=group, pre=pre)
    assert proc.returncode != 0 or line, "LAMMPS accepted bad input"
    assert line.startswith("ERROR"), line
    assert re.search(expected, line), line


def test_point_particle_style_is_refused(tmp_path):
    base = BASE.replace("atom_style sphere", "atom_style atomic").replace(
        "set type 1 diameter 1.0\nset type 2 diameter 2.0\nset type 2 density/disc 0.68\n",
        "mass * 1.0\n").replace("pair_style granular\npair_coeff * * hooke 1e4 0 "
                                "tangential linear_nohistory 0 0\n",
                                "pair_style zero 1.0\npair_coeff * *\n").replace(
        "fix nve all nve/sphere disc", "fix nve all nve")
    proc, line = run_bad(tmp_path, "dplus 4 period 1", base=base)
    assert re.search(r"Fix swimmer requires atom_style sphere", line), line


# bond stability: mass area, mu = m(D-)/2 = 0.68 pi (D-)^2/8 with D- = 2:
# omega = sqrt(1e4/mu) = 96.76, 2/omega = 0.02067
def test_timestep_past_the_bond_stability_limit_is_an_error(tmp_path):
    proc, line = run_bad(tmp_path, "dplus 4 period 1", dt=0.03)
    assert re.search(r"Fix swimmer: timestep 0\.03 exceeds the bond's stability limit "
                     r"0\.0206", line), line


def test_timestep_near_the_bond_limit_is_a_warning(tmp_path):
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre="", dt=0.005),
                      tmp_path)
    warnings = [l for l in proc.stdout.splitlines() if l.startswith("WARNING: Fix swimmer")]
    assert any(re.search(r"timestep 0\.005 is more than 10% of the bond's stability limit "
                         r"0\.0206", w) for w in warnings), proc.stdout[-2000:]
    # a small timestep gives no such warning
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre="", dt=1e-3),
                      tmp_path)
    assert "stability limit" not in proc.stdout


def test_disks_in_a_shared_type_warn_about_neighbor_bins(tmp_path):
    pre = "set atom 3 type 2"    # a grain of the disks' type
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre=pre, dt=1e-4),
                      tmp_path)
    assert "WARNING: Fix swimmer: disk atom type 2 is shared with atoms that are not swimmer " \
           "disks" in proc.stdout


def test_large_disk_pair_cutoff_warns(tmp_path):
    # the default pair cutoff of type 2 follows the disks' radius: the fix says so
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre="", dt=1e-4),
                      tmp_path)
    assert re.search(r"WARNING: Fix swimmer: pair cutoff \S+ of disk atom type 2 exceeds the "
                     r"bed's largest cutoff", proc.stdout), proc.stdout[-2000:]
    pre = "pair_coeff * 2 hooke 1e4 0 tangential linear_nohistory 0 0 cutoff 1.0"
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre=pre, dt=1e-4),
                      tmp_path)
    assert "pair cutoff" not in proc.stdout


def test_neighbor_settings_without_a_displacement_bound_warn(tmp_path):
    # this LAMMPS' default is delay 10: the fix searches every grain every step
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre="", dt=1e-4),
                      tmp_path)
    assert "WARNING: Fix swimmer: neigh_modify every 1 delay 10 check yes once no include all " \
           "bounds no atom's displacement" in proc.stdout
    pre = "neigh_modify every 1 delay 0 check yes"
    proc = run_lammps(BASE.format(args="dplus 4 period 1", group="sw", pre=pre, dt=1e-4),
                      tmp_path)
    assert "bounds no atom's displacement" not in proc.stdout


def test_two_swimmers_sharing_a_disk_is_an_error(tmp_path):
    # atoms 1, 2 and 1, 3: atom 1 would be driven by both fixes
    pre = "group other id 1 3\nfix s2 other swimmer dplus 4 period 1"
    proc, line = run_bad(tmp_path, "dplus 4 period 1", pre=pre)
    assert proc.returncode != 0
    assert re.search(r"Fix swimmer: atom 1 is a disk of fix s\d? and of fix s\d?", line), line


def test_a_period_of_a_few_timesteps_is_an_error(tmp_path):
    # period 1e-300 once overflowed the stroke counter; a phase needs 4 steps at least
    for period, shown in (("1e-300", "1e-300"), ("3e-4", "0.0003")):
        proc, line = run_bad(tmp_path, f"dplus 4 period {period}")
        assert proc.returncode != 0
        assert re.search(rf"Fix swimmer: period {shown} is shorter than 4 timesteps of 0\.0001: "
                         r"each phase of the stroke needs several steps", line), line
    # exactly 4 steps a phase passes the step rule; at this dt no bond of this mass can
    # follow so short a stroke, which the bond rule (stroke.h, bond_follow) says instead
    proc, line = run_bad(tmp_path, "dplus 4 period 4e-4")
    assert "shorter than" not in line, line
    assert re.search(r"Fix swimmer: the bond's half period \S+ .* is longer than a phase "
                     r"T = 0\.0004: the disks cannot follow the stroke", line), line
