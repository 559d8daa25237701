"""Several fix swimmer instances: independent strokes, and disk-disk contacts
between two swimmers handled exactly once for each side.

Rule (docs/fix_swimmer.rst): each fix applies a swimmer-swimmer contact to its
own disks only, with the contact law of the fix defined first; each reports
half of that contact's energy.
"""

import math

import numpy as np
import pytest

from test_fix_swimmer_support import V, atoms, bed_script, fix_vector, make_lammps, run_quiet


def two_swimmers(dt, kn2=2.0e4, grains=False, period2=0.5):
    # swimmer a: extends its anterior (D- = 2, +x) into swimmer b's posterior
    # (D+ = 4), whose surface is 1 unit beyond the reach of phase A
    swimmers = [("a", [10.0, 20.0, 0.0], 0, "mass fixed"),
                ("b", [22.0, 20.0, 0.0], 0, f"mass fixed kn {kn2} period {period2}")]
    deck = bed_script(dim=2, box=40.0, dplus=4.0, period=0.5, dt=dt, kn=1.0e4,
                      swimmers=swimmers, grains=grains, spacing=1.1, hole=0.5)
    # b's own kn and period replace the scene's (bed_script)
    lmp = make_lammps()
    lmp.commands_string(deck)
    lmp.command("run 0 post no")
    return lmp


def test_two_swimmers_collide_momentum_and_energy():
    results = []
    for dt in (2.0e-4, 1.0e-4):
        lmp = two_swimmers(dt)
        a0 = atoms(lmp)
        p0 = (a0["rmass"][:, None] * a0["v"]).sum(axis=0)

        def energy():
            a = atoms(lmp)
            va, vb = fix_vector(lmp, "a"), fix_vector(lmp, "b")
            ke = 0.5 * float((a["rmass"][:, None] * a["v"] ** 2).sum())
            e = ke + sum(v[V["E_bond"]] + v[V["E_contact"]] for v in (va, vb))
            return e, va[V["W_actuator_total"]] + vb[V["W_actuator_total"]], va, vb, a

        e0, w0, _, _, _ = energy()
        touched, worst = 0, 0.0
        for _ in range(25):
            run_quiet(lmp, int(round(0.02 / dt)))
            e1, w1, va, vb, a = energy()
            worst = max(worst, abs((w1 - w0) - (e1 - e0)))
            # momentum of the four disks is conserved: the contact acts on each
            # side exactly once, equal and opposite
            p = (a["rmass"][:, None] * a["v"]).sum(axis=0)
            assert np.abs(p - p0).max() < 1.0e-9 * max(1.0, np.abs(a["rmass"][:, None] *
                                                                 a["v"]).max())
            if va[V["contacts"]] > 0:
                touched += 1
                # one law (the first fix's kn = 1e4), energy reported half by each
                assert vb[V["contacts"]] == va[V["contacts"]]
                assert va[V["E_contact"]] == pytest.approx(vb[V["E_contact"]], rel=1e-12)
        lmp.close()
        assert touched >= 3
        results.append(worst)
    # the two-swimmer energy balance closes, second order in dt
    assert results[0] / results[1] > 3.0, results
    assert results[1] < 1.0e-6 * 1.0e4, results


def test_contact_law_of_the_first_fix():
    # b's kn does not matter for the a-b contact: same trajectory with kn2 = 5e4
    out = []
    for kn2 in (2.0e4, 5.0e4):
        lmp = two_swimmers(2.0e-4, kn2=kn2)
        run_quiet(lmp, 2000)
        out.append(atoms(lmp)["x"].copy())
        lmp.close()
    assert np.abs(out[0] - out[1]).max() < 1.0e-12


def test_two_swimmers_in_a_bed_keep_their_own_strokes():
    lmp = two_swimmers(2.0e-4, grains=True, period2=0.3)
    run_quiet(lmp, 1750)    # t = 0.35: a in phase A, b in phase B
    va, vb = fix_vector(lmp, "a"), fix_vector(lmp, "b")
    lmp.close()
    assert va[V["phase"]] == 1 and va[V["L0"]] == pytest.approx(5.0 + 5.0 * 0.35 / 0.5)
    assert vb[V["phase"]] == 2 and vb[V["D_A"]] == pytest.approx(2.0 + 2.0 * 0.05 / 0.3)
    assert vb[V["F"]] == pytest.approx(4.0 / (4 * 0.3))
    assert va[V["F"]] == pytest.approx(4.0 / (4 * 0.5))
