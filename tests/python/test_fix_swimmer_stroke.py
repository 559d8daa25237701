"""fix swimmer: the stroke it drives, the roles of the disks, its outputs.

Eq. 1 of Shimada et al. is written out again here (not imported) so the fix
is checked against the paper, not against itself.
"""

import math

import numpy as np
import pytest

from test_fix_swimmer_support import (V, atoms, bed_script, fix_vector, make_lammps, phase_a_held,
                                      piecewise_linear_response, run_quiet)


def eq1(t, dplus, period, dminus=None, lminus=None, lplus=None, deflate=1.0):
    """(phase 0..3, stroke, L0, D_A, D_P) of Eq. 1 at stroke-clock time t."""
    dminus = dplus / 2 if dminus is None else dminus
    lminus = 2.5 * dminus if lminus is None else lminus
    lplus = 2.0 * lminus if lplus is None else lplus
    T = period
    k = math.floor(t / T)
    s = t - k * T
    phase, stroke = k % 4, k // 4
    dd, dl = dplus - dminus, lplus - lminus
    shrink = dplus - dd * min(s / (deflate * T), 1.0)
    if phase == 0:
        return phase, stroke, lminus + dl * s / T, dminus, dplus
    if phase == 1:
        return phase, stroke, lplus, dminus + dd * s / T, shrink
    if phase == 2:
        return phase, stroke, lplus - dl * s / T, dplus, dminus
    return phase, stroke, lminus, shrink, dminus + dd * s / T


def disk_rows(a, dminus):
    """Indices (anterior, posterior) of the disks in an atoms() dict taken at t = 0,
    when the anterior has D- and the posterior D+."""
    rows = np.nonzero(a["type"] == 2)[0]
    return tuple(rows[np.argsort(a["radius"][rows])]) if a["radius"][rows[0]] != \
        a["radius"][rows[1]] else tuple(rows)


@pytest.mark.parametrize("dim", [2, 3])
def test_shape_and_mass_follow_eq1(dim):
    # in a bed, sampled off the phase boundaries over 1.25 strokes; the box is
    # more than twice L0+ so the wrapped distance is the bond length
    dplus, period, dt = (4.0, 0.2, 1.0e-3) if dim == 2 else (2.0, 0.2, 1.0e-3)
    box = 24.0 if dim == 2 else 12.0
    lmp = make_lammps()
    lmp.commands_string(bed_script(dim=dim, box=box, dplus=dplus, period=period, dt=dt,
                                   spacing=1.1 if dim == 2 else 1.2, hole=0.5))
    lmp.command("run 0 post no")
    ant, post = disk_rows(atoms(lmp), dplus / 2)
    for n in range(1, 21):
        run_quiet(lmp, 50 if n > 1 else 37)
        t = (37 + 50 * (n - 1)) * dt
        v = fix_vector(lmp)
        phase, stroke, l0, da, dp = eq1(t, dplus, period)
        assert v[V["phase"]] == phase + 1 and v[V["stroke"]] == stroke, t
        assert v[V["L0"]] == pytest.approx(l0, abs=1e-12)
        assert v[V["D_A"]] == pytest.approx(da, abs=1e-12)
        assert v[V["D_P"]] == pytest.approx(dp, abs=1e-12)
        a = atoms(lmp)
        area = (lambda d: math.pi * d * d / 4.0) if dim == 2 else (lambda d: math.pi * d ** 3 / 6)
        assert a["radius"][ant] == pytest.approx(da / 2, abs=1e-12)
        assert a["radius"][post] == pytest.approx(dp / 2, abs=1e-12)
        assert a["rmass"][ant] == pytest.approx(0.68 * area(da), rel=1e-12)
        assert a["rmass"][post] == pytest.approx(0.68 * area(dp), rel=1e-12)
        # the reported bond length is the disks' distance
        d = a["x"][ant] - a["x"][post]
        assert v[V["L"]] == pytest.approx(float(np.sqrt(d @ d)), rel=1e-12)
        assert v[V["F"]] == pytest.approx(dplus / (4 * period), rel=1e-15)
    lmp.close()


def test_fast_deflation_keyword():
    dplus, period, dt = 4.0, 0.2, 1.0e-3
    lmp = make_lammps()
    lmp.commands_string(bed_script(dplus=dplus, period=period, dt=dt, grains=False, box=40.0,
                                   swimmer="deflate 0.25"))
    lmp.command("run 0 post no")
    for steps in (210, 240, 300, 390, 610, 640, 700, 790):
        run_quiet(lmp, steps - lmp.extract_global("ntimestep"))
        t = steps * dt
        v = fix_vector(lmp)
        _, _, l0, da, dp = eq1(t, dplus, period, deflate=0.25)
        assert v[V["D_A"]] == pytest.approx(da, abs=1e-12), t
        assert v[V["D_P"]] == pytest.approx(dp, abs=1e-12), t
    lmp.close()


def test_empty_space_mass_fixed_com_at_rest_and_bond_follows_k():
    # no grains, constant masses: momentum is conserved, so the centre of mass
    # stays put; L - L0 is the undamped response of the reduced mass mu on K to
    # the kinks of L0(t) (rate jumps +u, -u, -u, +u at 0, T, 2T, 3T; u = dL0/T)
    dplus, period, dt, K = 4.0, 0.5, 5.0e-4, 1.0e4
    lmp = make_lammps()
    lmp.commands_string(bed_script(dplus=dplus, period=period, dt=dt, grains=False, box=40.0,
                                   swimmer=f"mass fixed K {K}"))
    lmp.command("run 0 post no")
    a = atoms(lmp)
    m = a["rmass"]
    assert m[0] == pytest.approx(0.68 * math.pi * 2.0 ** 2 / 4)    # D- anterior
    assert m[1] == pytest.approx(0.68 * math.pi * 4.0 ** 2 / 4)    # D+ posterior
    com0 = (m[:, None] * a["x"]).sum(axis=0) / m.sum()
    mu = m[0] * m[1] / m.sum()
    omega = math.sqrt(K / mu)
    # velocity Verlet's own frequency for this oscillator
    omega_num = 2.0 / dt * math.asin(omega * dt / 2.0)
    u = 5.0 / period
    jumps = [(k * period, du) for k, du in enumerate([u, -u, -u, u, u, -u, -u, u])]
    worst, amplitude = 0.0, u / omega
    for n in range(1, 161):
        run_quiet(lmp, 50)
        t = n * 50 * dt
        a = atoms(lmp)
        com = (m[:, None] * a["x"]).sum(axis=0) / m.sum()
        assert np.abs(com - com0).max() < 1e-10, t
        assert np.abs((m[:, None] * a["v"]).sum(axis=0)).max() < 1e-9, t
        v = fix_vector(lmp)
        e = v[V["L"]] - v[V["L0"]]
        pred = piecewise_linear_response(t, jumps, omega_num)
        worst = max(worst, abs(e - pred))
        # "within what K predicts": never more than the four kicks of a stroke add up to
        assert abs(e) <= 4.0 * amplitude
    lmp.close()
    # the discrete response matches the analytic one to 1% of u/omega
    assert worst < 0.01 * amplitude, (worst, amplitude)


def test_anterior_default_is_further_along_x_and_keyword_swaps():
    # along y (equal x): the tie goes to y; bed_script puts atom 1 at +y
    for extra, atom1_anterior in (("", True), ("anterior 2", False)):
        lmp = make_lammps()
        lmp.commands_string(bed_script(grains=False, box=40.0, dplus=4.0, period=1.0, axis=1,
                                       swimmer=extra))
        lmp.command("run 0 post no")
        a = atoms(lmp)
        lmp.close()
        assert a["id"][0] == 1 and a["x"][0][1] > a["x"][1][1] and a["x"][0][0] == a["x"][1][0]
        # at t = 0 the anterior has D- = 2, the posterior D+ = 4
        assert a["radius"][0] == pytest.approx(1.0 if atom1_anterior else 2.0)
        assert a["radius"][1] == pytest.approx(2.0 if atom1_anterior else 1.0)


def test_start_keyword_holds_the_initial_shape():
    dplus, period, dt = 4.0, 0.2, 1.0e-3
    lmp = make_lammps()
    lmp.commands_string(bed_script(dplus=dplus, period=period, dt=dt, grains=False, box=40.0,
                                   swimmer="start 0.3"))
    lmp.command("run 0 post no")
    run_quiet(lmp, 250)
    v = fix_vector(lmp)
    assert v[V["phase"]] == 0 and v[V["L0"]] == 5.0 and v[V["D_A"]] == 2.0
    run_quiet(lmp, 150)    # t = 0.4: clock 0.1, half way through phase A
    v = fix_vector(lmp)
    _, _, l0, da, dp = eq1(0.1, dplus, period)
    assert v[V["phase"]] == 1 and v[V["L0"]] == pytest.approx(l0, abs=1e-12)
    lmp.close()


def test_stroke_file_rows_and_observables(tmp_path):
    # two strokes in a loose bed; rows appear as strokes complete (flushed)
    dplus, period, dt = 4.0, 0.25, 5.0e-4
    path = tmp_path / "strokes.txt"
    lmp = make_lammps()
    lmp.commands_string(bed_script(dplus=dplus, period=period, dt=dt, spacing=1.1, hole=0.5,
                                   swimmer=f"file {path}"))
    lmp.command("run 0 post no")
    lines = path.read_text().splitlines()
    assert lines[0] == "# sandswim strokes v1"
    assert lines[1] == "# engine lammps"
    assert lines[2].split()[1:] == ["dplus", "4", "dminus", "2", "lminus", "5", "lplus", "10",
                                    "period", "0.25", "deflate", "1"]
    cols = lines[3].split()[2:]
    assert cols == ("stroke time dx W V E F WA_A WA_B WA_C WA_D WP_A WP_B WP_C WP_D "
                    "W_actuator").split()
    nstroke = int(round(4 * period / dt))
    run_quiet(lmp, nstroke + 3)
    rows = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    assert len(rows) == 1    # written while the run is still going
    run_quiet(lmp, nstroke - 3)
    v = fix_vector(lmp)
    lmp.close()
    rows = [dict(zip(cols, map(float, l.split())))
            for l in path.read_text().splitlines() if not l.startswith("#")]
    assert [r["stroke"] for r in rows] == [1, 2]
    assert [r["time"] for r in rows] == pytest.approx([1.0, 2.0], abs=1e-9)
    S = math.pi * dplus ** 2 / 4
    phases = ["WA_A", "WA_B", "WA_C", "WA_D", "WP_A", "WP_B", "WP_C", "WP_D"]
    for r in rows:
        assert r["W"] == pytest.approx(sum(r[c] for c in phases), rel=1e-12)
        assert r["V"] == pytest.approx(r["dx"] / (4 * period), rel=1e-12)
        assert r["E"] == pytest.approx(S * r["dx"] / r["W"], rel=1e-12)
        assert r["F"] == pytest.approx(dplus / (4 * period), rel=1e-12)
    last = rows[-1]
    # the vector's last-stroke entries are the file's last row
    for name, col in (("dx", "dx"), ("W", "W"), ("V", "V"), ("E", "E"), ("F", "F"),
                      ("W_actuator", "W_actuator")):
        assert v[V[name]] == pytest.approx(last[col], rel=1e-12), name
    for k, c in enumerate(phases):
        assert v[V[c]] == pytest.approx(last[c], rel=1e-12, abs=1e-12)
        # cumulative per-phase work = sum over the strokes (the run ends on a stroke end)
        assert v[V[c + "_total"]] == pytest.approx(sum(r[c] for r in rows), rel=1e-9, abs=1e-9)
    # totals: the disks' work splits into translation and inflation
    total = sum(v[V[c + "_total"]] for c in phases)
    assert total == pytest.approx(v[V["W_translate"]] + v[V["W_inflate"]], rel=1e-9)
    assert v[V["W_actuator_total"]] == pytest.approx(sum(r["W_actuator"] for r in rows), rel=1e-9)
    # the swimmer touched the bed in every phase
    assert all(abs(last[c]) > 0 for c in ("WA_B", "WP_D"))


def test_power_is_force_times_velocity_plus_inflation():
    # a single grain resting against the inflating anterior (phase B)
    lmp = make_lammps()
    deck = bed_script(grains=False, box=40.0, dplus=4.0, period=1.0, kn=1.0e4,
                      swimmer="mass fixed", separation=10.0)
    deck += phase_a_held(1000)    # T = 1 at dt 1e-3: the next run starts phase B
    deck += ("create_atoms 1 single 26.4 20.0 0.0 units box\n"
             "set atom 3 diameter 1.0\nset atom 3 density/disc 1.0\n")
    lmp.commands_string(deck)
    lmp.command("run 0 post no")
    ant = disk_rows(atoms(lmp), 2.0)[0]
    run_quiet(lmp, 5)
    v = fix_vector(lmp)
    a = atoms(lmp)
    lmp.close()
    grain = int(np.nonzero(a["id"] == 3)[0][0])
    d = a["x"][grain] - a["x"][ant]
    r = float(np.sqrt(d @ d))
    n = d / r
    delta = a["radius"][ant] + a["radius"][grain] - r
    assert v[V["contacts"]] == 1.0 and delta > 0
    fn = 1.0e4 * delta
    # P_A = F.v_A + Fn dR/dt, dR/dt = (D+ - D-)/(2T) = 1
    expect = fn * float(n @ a["v"][ant]) + fn * 1.0
    assert v[V["P_A"]] == pytest.approx(expect, rel=1e-9)
    assert v[V["vA_x"]] == pytest.approx(a["v"][ant][0], rel=1e-12, abs=1e-15)


def test_virial_of_bond_and_contacts():
    # a stretched bond (L = 5.5, L0 = 5: tension 5000) and one grain at overlap 0.1
    # against the anterior: trace of the virial = fn r - T L (pair style: none left)
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    deck = bed_script(grains=False, box=40.0, dplus=4.0, period=1.0, kn=1.0e4,
                      swimmer="mass fixed", separation=5.5)
    deck += ("create_atoms 1 single 24.15 20.0 0.0 units box\n"
             "set atom 3 diameter 1.0\nset atom 3 density/disc 1.0\n"
             "compute pv all pressure NULL virial\n"
             "thermo_style custom step c_pv[1] c_pv[2]\nthermo 1\n"
             "run 0 post no\n")
    lmp = make_lammps()
    lmp.commands_string(deck)
    ptr = lmp.extract_compute("pv", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
    p = [ptr[0], ptr[1]]
    v = fix_vector(lmp)
    lmp.close()
    area = 40.0 * 40.0
    r = 24.15 - 22.75
    fn = 1.0e4 * (1.5 - r)
    assert v[V["tension"]] == pytest.approx(5000.0, rel=1e-12)
    assert (p[0] + p[1]) * area == pytest.approx(fn * r - 5000.0 * 5.5, rel=1e-9)
    assert p[1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("e", [1.0, 0.7])
def test_restitution_of_a_grain_disk_collision(e):
    # a grain hits the resting anterior head-on at speed 1; the bond is made
    # negligible (K = 1e-6) and the stroke frozen (period 1e6), so the pair
    # collides freely.  Hooke with eta from contact.h gives e for any masses;
    # the contact time pi sqrt(meff/kn) = 0.024 is resolved by 240 steps.
    deck = bed_script(grains=False, box=40.0, dplus=4.0, period=1.0e6, kn=1.0e4, dt=1.0e-4,
                      swimmer=f"mass fixed K 1e-6 restitution {e}")
    deck += ("create_atoms 1 single 24.0 20.0 0.0 units box\n"
             "set atom 3 diameter 1.0\nset atom 3 density/disc 1.0\n"
             "velocity all set 0 0 0\n"
             "group grain id 3\nvelocity grain set -1.0 0 0\n")
    lmp = make_lammps()
    lmp.commands_string(deck)
    lmp.command("run 0 post no")
    run_quiet(lmp, 3000)    # the grain starts at contact distance; 0.024 in contact, then apart
    a = atoms(lmp)
    v = fix_vector(lmp)
    lmp.close()
    grain = int(np.nonzero(a["id"] == 3)[0][0])
    ant = int(np.nonzero(a["id"] == 1)[0][0])
    assert v[V["contacts"]] == 0
    vrel = a["v"][grain][0] - a["v"][ant][0]
    assert vrel == pytest.approx(e, abs=0.005)
