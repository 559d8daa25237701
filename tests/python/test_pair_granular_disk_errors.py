"""pair granular/disk refuses what it does not implement, naming the keyword and value.

It takes pair granular's pair_coeff words so that a preset switches style by
changing only ``pair_style``; every model pair granular has and this style
has not (friction, rolling, twisting, other normal or damping models, rigid
bodies, 3d) ends the run with one ``ERROR: Pair granular/disk: ...`` line.
LAMMPS has no C++ exceptions here, so each case runs in a subprocess.
"""

import pytest

from conftest import error_line, run_lammps

GRAIN = "hooke 1e4 0.6352235565347779 damping tsuji tangential linear_nohistory 0 0"


def deck(coeff=f"* * {GRAIN}", style="granular/disk", dim=2, extra=""):
    return "\n".join([
        "units lj", f"dimension {dim}", "atom_style sphere", "boundary p p p",
        "comm_modify vel yes",
        f"region box block 0 4 0 4 {'-0.5 0.5' if dim == 2 else '0 4'}",
        "create_box 2 box",
        "create_atoms 1 single 1.0 1.0 0.0",
        "create_atoms 2 single 1.9 1.0 0.0",
        "set type * diameter 1.0",
        f"pair_style {style}",
        f"pair_coeff {coeff}",
        extra,
        "run 0", ""])


def error_of(tmp_path, script):
    proc = run_lammps(script, tmp_path, check=False)
    assert proc.returncode != 0, proc.stdout[-2000:]
    return error_line(proc)


def test_the_valid_deck_runs(tmp_path):
    """Control: the preset's lines (and the swimmer's) run."""
    proc = run_lammps(deck(extra="pair_coeff * 2 hooke 1e4 0.0 damping velocity tangential "
                                 "linear_nohistory 0 0 cutoff 1.0 rolling none twisting none"),
                      tmp_path)
    assert proc.returncode == 0


@pytest.mark.parametrize("coeff, message", [
    (f"* * {GRAIN.replace('0 0', '0.5 0')}",
     "tangential linear_nohistory 0.5 0: the disks are frictionless, both coefficients must be 0"),
    (f"* * {GRAIN.replace('0 0', '0 0.3')}",
     "tangential linear_nohistory 0 0.3: the disks are frictionless"),
    (f"* * {GRAIN.replace('linear_nohistory 0 0', 'linear_history 1e3 0 0.5')}",
     "tangential linear_history is not implemented"),
    (f"* * {GRAIN.replace('linear_nohistory 0 0', 'mindlin NULL 0 0.5')}",
     "tangential mindlin is not implemented"),
    (f"* * {GRAIN} rolling sds 1 0 0.1", "rolling sds is not implemented"),
    (f"* * {GRAIN} twisting marshall", "twisting marshall is not implemented"),
    ("* * hertz 1e4 0.5 damping tsuji tangential linear_nohistory 0 0",
     "normal model hertz is not implemented"),
    ("* * jkr 1e4 0.5 0.3 0.1 damping tsuji tangential linear_nohistory 0 0",
     "normal model jkr is not implemented"),
    ("* * hooke 1e4 0.5 damping mass_velocity", "damping mass_velocity is not implemented"),
    ("* * hooke 1e4 0.5 damping viscoelastic", "damping viscoelastic is not implemented"),
    ("* * hooke 1e4 0.5 damping bouncy", "unknown damping model bouncy"),
    ("* * hooke 1e4 0.5 tangential linear_nohistory 0 0",
     "pair_coeff * * has no damping keyword: pair granular then damps viscoelastic"),
    ("* * damping tsuji", "pair_coeff * * needs the normal model: hooke kn damp"),
    ("* * hooke 1e4", "pair_coeff * *: hooke damp needs a value"),
    ("* * hooke -1e4 0.5 damping tsuji", "hooke kn -10000 must be positive"),
    ("* * hooke 1e4 1.5 damping tsuji", "damping tsuji takes a value in (0, 1]"),
    ("* * hooke 1e4 -2 damping velocity", "damping velocity coefficient -2 must be >= 0"),
    (f"* * {GRAIN} cutoff 0", "pair_coeff * *: cutoff 0 must be positive"),
    (f"* * {GRAIN} stiffness 3", "unknown pair_coeff keyword stiffness"),
])
def test_pair_coeff_refuses(tmp_path, coeff, message):
    assert f"ERROR: Pair granular/disk: {message}" in error_of(tmp_path, deck(coeff))


def test_pair_style_cutoff_must_be_positive(tmp_path):
    assert "ERROR: Pair granular/disk: cutoff -1 must be positive" in error_of(
        tmp_path, deck(style="granular/disk -1"))


def test_pair_style_takes_one_value(tmp_path):
    assert "pair_style takes at most one value (a cutoff), got 2" in error_of(
        tmp_path, deck(style="granular/disk 1 2"))


def test_3d_is_refused(tmp_path):
    assert "ERROR: Pair granular/disk: is for 2d disks (dimension 2), this run is dimension 3" \
        in error_of(tmp_path, deck(dim=3))


def test_ghost_velocities_are_needed(tmp_path):
    script = deck().replace("comm_modify vel yes", "comm_modify vel no")
    assert "needs ghost atoms with velocities (comm_modify vel yes)" in error_of(tmp_path, script)


def test_mixing_needs_one_damping_model(tmp_path):
    script = deck("1 1 " + GRAIN, extra="pair_coeff 2 2 hooke 1e4 0.0 damping velocity")
    assert ("ERROR: Pair granular/disk: types 1 and 2 have different damping (tsuji and "
            "velocity): set pair_coeff 1 2 explicitly") in error_of(tmp_path, script)


def test_sixthpower_mixing_is_refused(tmp_path):
    script = deck("1 1 " + GRAIN, extra=f"pair_coeff 2 2 {GRAIN}\npair_modify mix sixthpower")
    assert "pair_modify mix sixthpower is not implemented (types 1 and 2)" in error_of(
        tmp_path, script)


def test_rigid_bodies_are_refused(tmp_path):
    script = deck(extra="fix rigid all rigid single")
    assert ("ERROR: Pair granular/disk: fix rigid (rigid) is a rigid-body fix, whose body "
            "masses this pair style does not use") in error_of(tmp_path, script)
