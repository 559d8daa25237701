"""fix swimmer: the work accounting closes the energy balance, with an O(dt^2) residual.

Balance (docs/fix_swimmer.rst):
    W_actuator = d(KE of all atoms + grain-grain + swimmer contact + bond energy) - E_mass
in a fully elastic, gravity-free scene.  The residual of velocity Verlet with a
time-centred work sum must shrink ~4x per halving of dt.
"""

import math

import numpy as np
import pytest

from test_fix_swimmer_support import (V, atoms, bed_script, box_lengths, fix_vector,
                                      grain_pair_energy, kinetic_energy, make_lammps, run_quiet)

KN = 1.0e4


def balance_residuals(dt, tend, nsample, dim=2, **scene):
    """max |W_actuator - (dE - dE_mass)| over nsample equally spaced checks, W_actuator,
    the last fix vector, and max |E_mass| seen."""
    lmp = make_lammps()
    lmp.commands_string(bed_script(dim=dim, dt=dt, kn=KN, **scene))
    lmp.command("run 0 post no")
    prd = box_lengths(lmp)
    grains = scene.get("grains", True)

    def energy():
        a = atoms(lmp)
        v = fix_vector(lmp)
        e = kinetic_energy(a) + v[V["E_contact"]] + v[V["E_bond"]] - v[V["E_mass"]]
        if grains:
            e += grain_pair_energy(a, prd, dim, KN)
        return e, v[V["W_actuator_total"]], v

    e0, w0, _ = energy()
    nstep = int(round(tend / dt / nsample))
    res, emass = [], []
    for _ in range(nsample):
        run_quiet(lmp, nstep)
        e1, w1, v1 = energy()
        res.append((w1 - w0) - (e1 - e0))
        emass.append(abs(v1[V["E_mass"]]))
    lmp.close()
    return float(np.max(np.abs(res))), w1 - w0, v1, max(emass)


def test_energy_balance_bed_converges_like_dt2():
    # 2D beds of ~500 grains (0.9..1.0) around a D+ = 4 swimmer over phases A and
    # half of B (the bond extends, then the anterior inflates and the posterior
    # deflates against the grains).  dt = 2e-4 resolves the contact time
    # pi sqrt(meff/kn) ~ 0.02 with 100 steps.
    # Every contact that opens or closes inside a step adds a Verlet energy error
    # c dt^2 whose coefficient c depends on where in the step it happens, so one
    # bed's residual ratio scatters (measured 1.3 .. 14 per halving); the mean over
    # four beds (seeds 1-4) gives 4.1 and 4.4.
    dts = (2.0e-4, 1.0e-4, 5.0e-5)
    total = np.zeros(len(dts))
    for seed in (1, 2, 3, 4):
        scene = dict(spacing=1.0, dmin=0.9, dmax=1.0, hole=0.5, box=24.0, dplus=4.0,
                     period=0.5, seed=seed)
        out = [balance_residuals(dt, 0.75, 15, **scene) for dt in dts]
        total += [o[0] for o in out]
        work = out[-1][1]
        # the swimmer did real work on the bed, and the balance closes to < 1e-5
        assert abs(out[-1][2][V["W_inflate"]]) > 10.0
        assert out[-1][0] < 1.0e-5 * abs(work), (out[-1][0], work)
    ratios = total[:-1] / total[1:]
    order = math.log2(total[0] / total[-1]) / 2.0
    assert 1.6 < order < 2.5, (total, order)
    assert np.all(ratios > 2.8), ratios


@pytest.mark.parametrize("mass", ["area", "fixed"])
def test_energy_balance_empty_space_is_clean_dt2(mass):
    # no grains: the only error is Verlet's, sum_n dt^2/8 (F^2/m) telescoping,
    # so the ratio is 4 to within a few percent.  K = 100 keeps the bond soft
    # enough that the disks' kinetic energy and the mass-change term are large.
    # the swimmer drifts at speed 3 along y, so each mass change moves kinetic energy
    scene = dict(grains=False, box=40.0, dplus=4.0, period=0.5, swimmer=f"K 100 mass {mass}",
                 commands="velocity g_sw set 0.0 3.0 0.0 units box")
    out = [balance_residuals(dt, 2.0, 20, **scene) for dt in (4.0e-3, 2.0e-3, 1.0e-3)]
    res = [o[0] for o in out]
    for a, b in zip(res, res[1:]):
        assert 3.6 < a / b < 4.4, res
    if mass == "area":
        # the mass term is exercised: far above the residual it would otherwise hide in
        # (over a whole stroke it nearly cancels: the largest value on the way counts)
        assert out[-1][3] > 50.0 * res[-1], (out[-1][3], res)
    else:
        assert out[-1][3] == 0.0


def test_energy_balance_3d_bed():
    # spheres in a 3D bed (~1400 grains): the same balance, second order between
    # two dts (mean over three beds, as in 2D)
    dts = (2.0e-4, 1.0e-4)
    total = np.zeros(len(dts))
    for seed in (1, 2, 3):
        scene = dict(spacing=1.05, dmin=0.9, dmax=1.0, hole=0.5, box=12.0, dplus=3.0,
                     period=0.5, seed=seed)
        out = [balance_residuals(dt, 0.75, 6, dim=3, **scene) for dt in dts]
        total += [o[0] for o in out]
        assert abs(out[-1][2][V["W_inflate"]]) > 10.0
        assert out[-1][0] < 1.0e-5 * abs(out[-1][1]), (out[-1][0], out[-1][1])
    assert total[0] / total[1] > 2.8, total
