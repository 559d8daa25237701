"""fix swimmer and fix wall/lid: what they say about a start or a timestep that
used to pass in silence (issue 9, "Nothing is said in these cases", the
swimmer-grain kn and the zero timestep).  Each run is a subprocess (this
LAMMPS has no C++ exceptions: an ERROR ends it); warnings are matched on
LAMMPS' output.

The scene: two disks (atoms 1, 2) of a swimmer with dplus 4 (D- = 2, L0- = 5,
L0+ = 10) and one grain (atom 3, diameter 1, density 1: mass pi/6 = 0.5236).
"""

import math
import re

import pytest

from conftest import error_line, run_lammps

DECK = """units lj
dimension 2
atom_style sphere
boundary {boundary}
region box block 0 40 0 40 -0.5 0.5 units box
create_box 2 box
create_atoms 2 single {xa} {y} 0 units box
create_atoms 2 single 17.5 {y} 0 units box
create_atoms 1 single {grain} 0 units box
set type 1 diameter 1.0
set type 2 diameter {disk_diameter}
set type 2 density/disc 0.68
pair_style granular
pair_coeff * * hooke 1e4 0 tangential linear_nohistory 0 0
pair_coeff * 2 hooke 1e4 0 tangential linear_nohistory 0 0 cutoff 1.0
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
group sw id 1 2
fix nve all nve/sphere disc
fix twod all enforce2d
timestep {dt}
{fixes}
run 2
"""

SWIMMER = "fix s sw swimmer dplus {dplus} period 1 kn {kn}"


def deck(dt=1.0e-4, xa=22.5, y=20.0, grain="30 30", disk_diameter="2.0", boundary="p p p",
         dplus=4, kn="1e4", fixes=None):
    if fixes is None:
        fixes = SWIMMER.format(dplus=dplus, kn=kn)
    return DECK.format(dt=dt, xa=xa, y=y, grain=grain, disk_diameter=disk_diameter,
                       boundary=boundary, fixes=fixes)


def run(tmp_path, text):
    proc = run_lammps(text, tmp_path, check=False)
    warnings = [line for line in proc.stdout.splitlines() if line.startswith("WARNING: Fix")]
    return proc, error_line(proc), warnings


# ---- the bond's length at the start --------------------------------------------------


def test_disks_far_beyond_the_stroke_lengths_are_refused(tmp_path):
    # 20 apart, L0- = 5, L0+ = 10: outside [L0-/1.5, 1.5 L0+] = [3.33, 15]
    proc, line, _ = run(tmp_path, deck(xa=37.5))
    assert proc.returncode != 0
    assert re.search(r"Fix swimmer: disks 1 and 2 start 20(\.0)? apart, the bond's natural length "
                     r"is L0- 5(\.0)? at the start \(L0\+ 10(\.0)?\)", line), line


def test_disks_off_l0_warn_and_disks_at_l0_say_nothing(tmp_path):
    # 6 apart: 20 % off L0- = 5, within the stroke's lengths: a warning naming the tension
    proc, line, warnings = run(tmp_path, deck(xa=23.5))
    assert proc.returncode == 0, line
    assert any(re.search(r"Fix swimmer: disks 1 and 2 start 6(\.0)? apart, 20(\.0+\d*)?% off the "
                         r"bond's natural length 5(\.0)? at the start \(L0- 5(\.0)?\): the bond's "
                         r"tension K \(L - L0\) = 10000", w) for w in warnings), warnings
    # at L0-: no word about the start
    proc, line, warnings = run(tmp_path, deck())
    assert proc.returncode == 0, line
    assert not any("apart" in w for w in warnings), warnings


# ---- grains overlapping a disk at the start ---------------------------------------------


def test_a_grain_overlapping_a_disk_at_the_start_warns(tmp_path):
    # the anterior (atom 1, D- = 2) at x 22.5; the grain (r 0.5) 1.2 away: overlap 0.3
    proc, line, warnings = run(tmp_path, deck(grain="23.7 20"))
    assert proc.returncode == 0, line
    assert any(re.search(r"Fix swimmer: 1 grains overlap the disks at the start by more than 5% "
                         r"of their diameter \(elastic energy 450(\.0*\d*)?\); the deepest, atom "
                         r"3, overlaps the anterior disk 1 \(diameter 2(\.0)?\) by 0\.3\d*, "
                         r"30(\.0*\d*)?% of the grain's diameter", w) for w in warnings), warnings
    # a grain touching by 2 % of its diameter (a loaded contact) is no news
    proc, line, warnings = run(tmp_path, deck(grain="23.98 20"))
    assert proc.returncode == 0, line
    assert not any("overlap" in w for w in warnings), warnings


# ---- diameters that are not the stroke's start shape ---------------------------------------


def test_data_diameters_off_the_start_shape_warn(tmp_path):
    # both disks come with diameter 2: the anterior's D- (no word), not the posterior's D+ = 4
    proc, line, warnings = run(tmp_path, deck(disk_diameter="2.0"))
    assert proc.returncode == 0, line
    assert any(re.search(r"Fix swimmer: atom 2 \(posterior disk\) has diameter 2(\.0)?, the "
                         r"stroke starts it at D\+ 4(\.0)?; the fix sets 4(\.0)? at setup", w)
               for w in warnings), warnings
    assert not any("atom 1 (anterior disk)" in w for w in warnings), warnings


# ---- D+ against the gap between the floor and the lid --------------------------------------


def test_dplus_larger_than_the_gap_under_the_lid_is_refused(tmp_path):
    lid = "fix lid all wall/lid kn 1e4 mode fixed height 10\n"
    text = deck(y=5.0, grain="30 3", boundary="p f p", dplus=12,
                fixes=lid + SWIMMER.format(dplus=12, kn="1e4"))
    # dplus 12: the disks start 12.5 apart (L0- 15); the gap is checked first
    text = text.replace("create_atoms 2 single 17.5 5.0", "create_atoms 2 single 10.0 5.0")
    proc, line, _ = run(tmp_path, text)
    assert proc.returncode != 0
    assert re.search(r"Fix swimmer: dplus 12(\.0)? does not fit between the floor \(the box "
                     r"bottom, y 0(\.0)?\) and the lid of fix lid at y 10(\.0)?: the gap 10(\.0)? "
                     r"must exceed dplus", line), line
    # dplus 4 fits
    text = deck(y=5.0, grain="30 3", boundary="p f p",
                fixes=lid + SWIMMER.format(dplus=4, kn="1e4"))
    proc, line, _ = run(tmp_path, text)
    assert proc.returncode == 0, line


# ---- the swimmer-grain and lid contacts against the timestep -------------------------------

# the lightest disk: the anterior at D- = 2, m = 0.68 pi; the grain m = pi/6;
# meff = m_d m_g / (m_d + m_g)
M_DISK = 0.68 * math.pi
M_GRAIN = math.pi / 6.0
M_EFF = M_DISK * M_GRAIN / (M_DISK + M_GRAIN)


def test_a_swimmer_kn_past_the_contact_stability_limit_is_refused(tmp_path):
    # kn 1e7: 2/omega = 2 sqrt(meff/kn) = 4.1e-4 < dt 1e-3
    limit = 2.0 * math.sqrt(M_EFF / 1.0e7)
    proc, line, _ = run(tmp_path, deck(dt=1.0e-3, kn="1e7"))
    assert proc.returncode != 0
    m = re.search(r"Fix swimmer: timestep 0\.001 exceeds the stability limit (\S+) of the "
                  r"swimmer-grain contact .*kn = 10000000(\.0)?, meff = (\S+) of the lightest "
                  r"disk, mass \S+, and the lightest grain, mass (\S+)\): use a timestep of at "
                  r"most", line)
    assert m, line
    assert float(m.group(1)) == pytest.approx(limit, rel=1e-12)
    assert float(m.group(3)) == pytest.approx(M_EFF, rel=1e-12)
    assert float(m.group(4)) == pytest.approx(M_GRAIN, rel=1e-12)


def test_a_swimmer_kn_of_few_steps_per_contact_warns(tmp_path):
    # kn 1e6: contact time pi sqrt(meff/kn) = 2.04e-3, 2 steps of 1e-3 (limit 1.3e-3: runs)
    proc, line, warnings = run(tmp_path, deck(dt=1.0e-3, kn="1e6"))
    assert proc.returncode == 0, line
    tc = math.pi * math.sqrt(M_EFF / 1.0e6)
    hits = [re.search(r"Fix swimmer: timestep 0\.001 resolves the swimmer-grain contact time "
                      r"(\S+) in \S+ steps, fewer than 20", w) for w in warnings]
    hits = [h for h in hits if h]
    assert hits, warnings
    assert float(hits[0].group(1)) == pytest.approx(tc, rel=1e-12)
    # kn 1e4 at dt 1e-4: 204 steps per contact, no word
    proc, line, warnings = run(tmp_path, deck(dt=1.0e-4, kn="1e4"))
    assert proc.returncode == 0, line
    assert not any("contact time" in w for w in warnings), warnings


LID = "fix lid all wall/lid kn {kn} mode fixed height 39"


def test_a_lid_kn_past_the_contact_stability_limit_is_refused(tmp_path):
    # a fixed lid: meff = the lightest atom (the grain); kn 1e7: 2/omega = 4.6e-4 < 1e-3
    text = deck(dt=1.0e-3, boundary="p f p", fixes=LID.format(kn="1e7"))
    proc, line, _ = run(tmp_path, text)
    assert proc.returncode != 0
    m = re.search(r"Fix wall/lid: timestep 0\.001 exceeds the stability limit (\S+) of the lid "
                  r"contact .*kn = 10000000(\.0)?, meff = (\S+) of the lightest atom", line)
    assert m, line
    assert float(m.group(1)) == pytest.approx(2.0 * math.sqrt(M_GRAIN / 1.0e7), rel=1e-12)
    # kn 1e6: 2.3 steps per contact time: a warning; kn 1e4 at 1e-4: none
    proc, line, warnings = run(tmp_path, deck(dt=1.0e-3, boundary="p f p",
                                              fixes=LID.format(kn="1e6")))
    assert proc.returncode == 0, line
    assert any(re.search(r"Fix wall/lid: timestep 0\.001 resolves the lid contact time \S+ in "
                         r"\S+ steps, fewer than 20", w) for w in warnings), warnings
    proc, line, warnings = run(tmp_path, deck(dt=1.0e-4, boundary="p f p",
                                              fixes=LID.format(kn="1e4")))
    assert proc.returncode == 0, line
    assert not any("contact time" in w for w in warnings), warnings


@pytest.mark.parametrize("dt", ["0", "-1e-4"])
def test_a_timestep_that_is_not_positive_is_refused(tmp_path, dt):
    # this LAMMPS takes "timestep 0" and "timestep -1e-4" and runs them; both fixes refuse
    shown = "0" if dt == "0" else r"-0\.0001"
    proc, line, _ = run(tmp_path, deck(dt=dt))
    assert proc.returncode != 0
    assert re.search(rf"Fix swimmer: timestep {shown}(\.0)? must be positive", line), line
    proc, line, _ = run(tmp_path, deck(dt=dt, boundary="p f p", fixes=LID.format(kn="1e4")))
    assert proc.returncode != 0
    assert re.search(rf"Fix wall/lid: timestep {shown}(\.0)? must be positive", line), line
