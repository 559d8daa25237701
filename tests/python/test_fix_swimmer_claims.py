"""fix swimmer's documented claims, attacked (the review of issue 2).

Each test states the claim it checks.  Four of them (candidate lists built
between reneighborings, ``run ... pre no``, ``neigh_modify once``/``include``,
the stroke file across a restart) found defects that are now fixed; they and
the checks of claims that held up all guard against regressions.
"""

import math

import numpy as np
import pytest

from conftest import run_lammps
from sandswim.strokes import read_strokes
from test_fix_swimmer_support import (V, atoms, bed_script, fix_vector, make_lammps, phase_a_held,
                                      run_quiet)

KN = 1.0e4


# ---------------------------------------------------------------------------
# contacts: "every grain that geometrically overlaps a disk is in the contact set"
# ---------------------------------------------------------------------------

def _one_grain_scene(tmp_path, neigh, moves, start, nsteps, skin=0.1, d0=1.22, dplus=2.0,
                     dt=1.0e-4, run_commands=None):
    """A swimmer (D+ = 2: the anterior has radius 0.5 .. 1.0) and one grain of
    diameter 1, d0 from the anterior's centre along +x; the stroke clock is
    at -``start`` (>= 0) when the moves and the record begin.  ``moves`` are extra
    commands (fix move ...) that drive the atoms; nothing is integrated by
    nve, so the scene is fully prescribed.  Returns the per-step rows
    (step, fix contact count, x_anterior, x_grain, D_A) and the brute-force
    overlap of grain and anterior per row."""
    deck = bed_script(grains=False, box=40.0, dplus=dplus, period=1.0, kn=KN, dt=dt,
                      swimmer="mass fixed", separation=2.5 * dplus)
    deck = deck.replace("neighbor 0.3 bin", f"neighbor {skin} bin")
    deck = deck.replace("neigh_modify every 1 delay 0 check yes", neigh)
    deck = deck.replace("fix nve all nve/sphere disc\n", "")
    xa = 20.0 + 1.25 * dplus
    deck += (f"create_atoms 1 single {xa + d0} 20.0 0.0 units box\n"
             "set atom 3 diameter 1.0\nset atom 3 density/disc 1.0\n"
             "group grain id 3\ngroup ant id 1\n"
             # the clock at -start when the moves begin (a start before the
             # first run is refused): phase A first, nothing moving
             f"{phase_a_held(int(round(-start / dt))) if start < 0 else ''}"
             f"{moves}\n"
             'fix pr all print 1 "$(step) $(f_sw[32]) $(x[1]:%.17g) $(x[3]:%.17g) '
             '$(f_sw[5]:%.17g)" file contacts.txt screen no\n'
             f"{run_commands or f'run {nsteps}'}\n")
    run_lammps(deck, tmp_path)
    rows = np.loadtxt(tmp_path / "contacts.txt", comments="#")
    overlap = 0.5 * rows[:, 4] + 0.5 - np.abs(rows[:, 3] - rows[:, 2])
    return rows, overlap


def test_growth_rebuild_between_reneighborings_keeps_every_contact(tmp_path):
    """Regression (was a defect): a candidate list rebuilt because the disk grew
    (not on a reneighboring) is centred on positions that are already up to
    skin/2 from the last reneighboring's.  Until the next reneighboring a grain
    and the disk can each move a further skin (from +skin/2 to -skin/2 about
    their xhold), so they can approach by 2 skin; such a list must reach
    R + grow + 2 skin + r_j (it reached R + 2 skin + r_j, which allows only skin
    of approach plus skin of growth).

    Here skin = 0.1; grain and anterior oscillate in antiphase with amplitude
    0.049 < skin/2 (so LAMMPS never reneighbors after setup); the anterior
    inflates in phase B (clock T at the start); its growth past R = 0.6 triggers a rebuild
    at t = 0.2 exactly when the two are farthest apart (outside the old reach
    by 0.018); half a wiggle later they overlap by up to 0.019 (a force of 190
    on the grain), which the old list missed for ~300 steps."""
    moves = ("fix mg grain move wiggle 0.049 0 0 0.16\n"
             "fix ma ant move wiggle -0.049 0 0 0.16")
    rows, overlap = _one_grain_scene(tmp_path, "neigh_modify every 1 delay 0 check yes",
                                     moves, start=-1.0, nsteps=3500)
    # the scene is what it claims: the pair does overlap, and by a real amount
    assert (overlap > 0.0).sum() > 100 and overlap.max() > 0.015
    counted = rows[:, 1] > 0
    missed = (overlap > 0.0) & ~counted
    assert missed.sum() == 0, (
        f"{int(missed.sum())} steps with the grain overlapping the anterior by up to "
        f"{overlap[missed].max():.4f} but no contact in the fix "
        f"(first at step {int(rows[missed][0, 0])})")


def test_run_pre_no_setup_build_keeps_every_contact(tmp_path):
    """Regression (was a defect), same cause, another trigger: ``run N pre no``
    (the usual way to drive LAMMPS in chunks from Python) does not reneighbor
    at setup, yet setup() rebuilds the candidate lists around the current
    positions, which are up to skin/2 from the last reneighboring's.  The first
    run stops at t = 0.2 with the pair farthest apart and R = 0.6; the second
    run's setup list must hold the grain that overlaps the disk soon after."""
    moves = ("fix mg grain move wiggle 0.049 0 0 0.16\n"
             "fix ma ant move wiggle -0.049 0 0 0.16")
    rows, overlap = _one_grain_scene(tmp_path, "neigh_modify every 1 delay 0 check yes",
                                     moves, start=-1.0, nsteps=3500,
                                     run_commands="run 1999\nrun 1501 pre no")
    assert (overlap > 0.0).sum() > 100 and overlap.max() > 0.015
    missed = (overlap > 0.0) & (rows[:, 1] == 0)
    assert missed.sum() == 0, (f"{int(missed.sum())} steps with an overlap up to "
                               f"{overlap[missed].max():.4f} and no contact")


def test_control_same_oscillation_without_growth_rebuild_is_exact(tmp_path):
    """Control for the test above: with reneighboring every step (check no) the
    fix searches every grain, and the contact count equals the brute force."""
    moves = ("fix mg grain move wiggle 0.049 0 0 0.16\n"
             "fix ma ant move wiggle -0.049 0 0 0.16")
    rows, overlap = _one_grain_scene(tmp_path, "neigh_modify every 1 delay 0 check no",
                                     moves, start=-1.0, nsteps=3500)
    assert (overlap > 0.0).sum() > 100
    assert np.all((rows[:, 1] > 0) == (overlap > 0.0))


@pytest.mark.parametrize("neigh", [
    "neigh_modify every 1 delay 0 check yes once yes",
    # only the include group's displacements are checked (Neighbor::check_distance)
    "atom_modify first g_sw\nneigh_modify every 1 delay 0 check yes include g_sw",
], ids=["once", "include"])
def test_unchecked_displacements_search_every_grain(tmp_path, neigh):
    """Regression (was a defect): ``neigh_modify once yes`` keeps
    every/delay/check at 1/0/yes, but LAMMPS then never calls check_distance and
    never reneighbors; with ``neigh_modify include`` it checks only the include
    group (here the disks).  Either way nothing bounds a grain's displacement,
    so the fix must search every grain every step (and warn): a grain
    approaching a disk of constant size (phase A) from outside the setup
    candidate list is in contact on every step it overlaps the disk."""
    moves = "fix mg grain move linear -1.0 0 0"
    rows, overlap = _one_grain_scene(tmp_path, neigh, moves, start=0.0, nsteps=1500, skin=0.3,
                                     d0=2.0, dt=1.0e-3)
    assert (overlap > 0.0).sum() > 100
    missed = (overlap > 0.0) & (rows[:, 1] == 0)
    assert missed.sum() == 0, (f"{int(missed.sum())} steps with an overlap up to "
                               f"{overlap[missed].max():.3f} and no contact")
    assert np.all((rows[:, 1] > 0) == (overlap > 0.0))
    said = "once yes include all" if "once" in neigh else "once no include g_sw"
    assert (f"WARNING: Fix swimmer: neigh_modify every 1 delay 0 check yes {said} bounds no "
            "atom's displacement") in (tmp_path / "log.lammps").read_text()


def test_fast_grain_against_growing_disk_bed_steps(tmp_path):
    """Regression (claim held): a grain moving 0.02 per step (a skin every 5
    steps) into an inflating disk; every reneighboring rebuilds the lists, so
    every overlap is found (the fix's cheap path, skin 0.1)."""
    moves = "fix mg grain move linear -20.0 0 0"
    rows, overlap = _one_grain_scene(tmp_path, "neigh_modify every 1 delay 0 check yes",
                                     moves, start=-1.0, nsteps=150, skin=0.1, d0=3.5,
                                     dt=1.0e-3)
    assert (overlap > 0.0).sum() > 20
    assert np.all((rows[:, 1] > 0) == (overlap > 0.0))


# ---------------------------------------------------------------------------
# restart and the per-stroke file
# ---------------------------------------------------------------------------

def _empty_swimmer(path):
    return bed_script(grains=False, box=40.0, dplus=4.0, period=0.05, dt=1.0e-3,
                      swimmer=f"file {path}")


REDECLARE = """comm_modify vel yes
pair_style granular
pair_coeff * * hooke 10000.0 0.0 tangential linear_nohistory 0 0
pair_coeff * 2 hooke 10000.0 0.0 tangential linear_nohistory 0 0 cutoff 1.0
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix sw g_sw swimmer dplus 4.0 period 0.05 kn 10000.0 file {path}
fix nve all nve/sphere disc
fix twod all enforce2d
timestep 0.001
"""


def _run_with_restart(tmp_path, path, before, past=0, damage=""):
    """``before`` steps, write_restart, ``past`` more steps (a run that went on
    past the restart point), ``damage`` appended to the file (a killed run's
    incomplete row); then a new LAMMPS continues from the restart file with
    the same ``file`` path for 800 - ``before`` steps."""
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(path))
    lmp.command(f"run {before}")
    lmp.command(f"write_restart {tmp_path / 'r.restart'}")
    if past:
        lmp.command(f"run {past}")
    lmp.close()
    if damage:
        with open(path, "a") as fh:
            fh.write(damage)
    lmp = make_lammps()
    lmp.command(f"read_restart {tmp_path / 'r.restart'}")
    lmp.commands_string(REDECLARE.format(path=path))
    lmp.command(f"run {800 - before}")
    lmp.close()
    return read_strokes(path)


def _reference_strokes(tmp_path):
    """2N steps in one run: 4 strokes of 200 steps."""
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(tmp_path / "ref.txt"))
    lmp.command("run 800")
    lmp.close()
    ref = read_strokes(tmp_path / "ref.txt")
    assert list(ref["stroke"]) == [1, 2, 3, 4]
    return ref


def _same_rows(got, ref):
    assert got.columns == ref.columns and not got.partial
    assert list(got["stroke"]) == [1, 2, 3, 4], list(got["stroke"])
    for name in ref.columns:
        # an empty scene: the continued run repeats the single run's arithmetic
        assert np.array_equal(got[name], ref[name]), (name, got[name], ref[name])


def test_restart_with_the_same_file_keeps_the_earlier_strokes(tmp_path):
    """Regression (was a defect: the constructor opened the file with "w",
    before restart() had restored the state, and truncated the rows of the
    strokes before the restart).  A run continued from a restart file with the
    same ``file`` path appends after a "# restart after stroke K" line: 2N
    steps and N + restart + N steps give the same rows 1..4."""
    ref = _reference_strokes(tmp_path)
    path = tmp_path / "strokes.txt"
    got = _run_with_restart(tmp_path, path, 400)
    _same_rows(got, ref)
    text = path.read_text()
    assert text.count("# sandswim strokes v1") == 1
    assert text.count("# restart after stroke 2\n") == 1


def test_restart_supersedes_rows_written_past_the_restart_point(tmp_path):
    """A run that went on past its restart point (rows 3 and part of a row 4, as
    a killed run leaves them) and is then continued from the restart file: the
    resume (StrokeFileWriter::resume) cuts the torn line and the stale row 3,
    then writes the marker "after stroke 2", so the file holds no row twice and
    its rows equal the single run's, even for a reader that ignores the marker."""
    ref = _reference_strokes(tmp_path)
    path = tmp_path / "strokes.txt"
    got = _run_with_restart(tmp_path, path, 400, past=250, damage="4 3.9 0.01")
    _same_rows(got, ref)
    lines = path.read_text().splitlines()
    assert lines.count("# restart after stroke 2") == 1
    assert not any(l.startswith("4 3.9 0.01") for l in lines)
    rows = [int(l.split()[0]) for l in lines if l and not l.startswith("#")]
    assert rows == [1, 2, 3, 4], rows    # no row repeated, none torn
    assert path.read_text().endswith("\n")


def test_restart_with_a_new_file_writes_the_header(tmp_path):
    """A run continued from a restart file with a ``file`` path that does not
    exist yet starts it with the header (no marker): rows 3..4 only."""
    ref = _reference_strokes(tmp_path)
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(tmp_path / "first.txt"))
    lmp.command("run 400")
    lmp.command(f"write_restart {tmp_path / 'r.restart'}")
    lmp.close()
    lmp = make_lammps()
    lmp.command(f"read_restart {tmp_path / 'r.restart'}")
    lmp.commands_string(REDECLARE.format(path=tmp_path / "second.txt"))
    lmp.command("run 400")
    lmp.close()
    text = (tmp_path / "second.txt").read_text()
    assert text.startswith("# sandswim strokes v1\n") and "# restart" not in text
    got = read_strokes(tmp_path / "second.txt")
    assert list(got["stroke"]) == [3, 4]
    for name in ref.columns:
        assert np.array_equal(got[name], ref[name][2:]), name


def test_restart_keeps_the_clock_when_the_timestep_changes(tmp_path):
    """Regression (claim held): a restart followed by a new timestep continues the
    stroke clock from the restart point (2N at dt equals N at dt + restart + 2N
    at dt/2 in stroke time)."""
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(tmp_path / "a.txt"))
    lmp.command("run 130")
    lmp.command(f"write_restart {tmp_path / 'r.restart'}")
    lmp.close()
    lmp = make_lammps()
    lmp.command(f"read_restart {tmp_path / 'r.restart'}")
    lmp.commands_string(REDECLARE.format(path=tmp_path / "b.txt").replace(
        "timestep 0.001", "timestep 0.0005"))
    lmp.command("run 100")    # clock 0.130 + 0.050 = 0.180: phase D (0.15..0.2), 0.03 in
    v = fix_vector(lmp)
    lmp.close()
    assert v[V["phase"]] == 4 and v[V["stroke"]] == 0
    assert v[V["D_A"]] == pytest.approx(4.0 - 2.0 * 0.03 / 0.05, abs=1e-9)
    assert v[V["D_P"]] == pytest.approx(2.0 + 2.0 * 0.03 / 0.05, abs=1e-9)


# ---------------------------------------------------------------------------
# work accounting
# ---------------------------------------------------------------------------

def _single_grain_balance(dt, restitution=1.0):
    """A free grain pressed by the inflating anterior (phase B), then released
    as the posterior grows (phase D): W_actuator = dE - E_mass at the end of
    one stroke.  Returns the residual and the work."""
    lmp = make_lammps()
    deck = bed_script(grains=False, box=40.0, dplus=4.0, period=0.25, kn=KN, dt=dt,
                      swimmer=f"restitution {restitution}", separation=10.0)
    # phase A with the disks held, then phase B first: a grain 0.1 ahead of the
    # anterior (R = 1, inflating to 2) and one 0.1 behind the posterior (R = 2,
    # deflating, re-inflating in D)
    deck += phase_a_held(int(round(0.25 / dt)))
    deck += ("create_atoms 1 single 26.6 20.3 0.0 units box\n"
             "create_atoms 1 single 12.4 19.7 0.0 units box\n"
             "set type 1 diameter 1.0\nset type 1 density/disc 1.0\n")
    lmp.commands_string(deck)
    lmp.command("run 0 post no")

    def energy():
        a = atoms(lmp)
        v = fix_vector(lmp)
        ke = 0.5 * float((a["rmass"][:, None] * a["v"] ** 2).sum())
        return ke + v[V["E_contact"]] + v[V["E_bond"]] - v[V["E_mass"]], v[V["W_actuator_total"]], v

    e0, w0, _ = energy()
    worst = 0.0
    nstep = int(round(0.05 / dt))
    for _ in range(20):
        run_quiet(lmp, nstep)
        e1, w1, v = energy()
        worst = max(worst, abs((w1 - w0) - (e1 - e0)))
    lmp.close()
    return worst, v


def test_energy_balance_one_grain_dt2():
    """Regression (claim held): with a few isolated contacts the residual of
    W_actuator = d(KE + contact + bond) - E_mass shrinks 4x per halving of dt
    (one stroke; two grains hit by the inflating disks, with mass area)."""
    out = [_single_grain_balance(dt) for dt in (4.0e-4, 2.0e-4, 1.0e-4)]
    res = [o[0] for o in out]
    assert out[-1][1][V["W_inflate"]] != 0.0 and abs(out[-1][1][V["E_mass"]]) > 0.0
    for a, b in zip(res, res[1:]):
        assert 3.0 < a / b < 5.5, res


def test_per_disk_work_is_the_bed_energy_change():
    """Regression (claim held): the disks' work (translation + inflation, summed
    over disks and phases) equals the energy the grains gained, to O(dt^2)."""
    for dt in (2.0e-4,):
        lmp = make_lammps()
        deck = bed_script(grains=False, box=40.0, dplus=4.0, period=0.25, kn=KN, dt=dt,
                          swimmer="mass fixed", separation=5.0)
        deck += ("create_atoms 1 single 25.2 20.3 0.0 units box\n"
                 "set type 1 diameter 1.0\nset type 1 density/disc 1.0\n"
                 "group grain type 1\n")
        lmp.commands_string(deck)
        lmp.command("run 0 post no")
        run_quiet(lmp, int(round(1.0 / dt)))
        a = atoms(lmp)
        v = fix_vector(lmp)
        lmp.close()
        g = a["type"] == 1
        ke = 0.5 * float((a["rmass"][g][:, None] * a["v"][g] ** 2).sum())
        wdisk = sum(v[V[n]] for n in ("WA_A", "WA_B", "WA_C", "WA_D",
                                      "WP_A", "WP_B", "WP_C", "WP_D"))
        assert ke > 1.0
        # the grain is free again after the stroke: no contact energy left
        assert v[V["contacts"]] == 0
        assert wdisk == pytest.approx(ke, rel=1e-4)
