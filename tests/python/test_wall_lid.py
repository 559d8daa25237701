"""fix wall/lid: mass, modes, contacts at the current radius, restitution,
energy accounting, restart, MPI, and one ERROR line per mistake.

Integration tier: every test runs a tiny scene (a few atoms, <= a few
thousand steps) in seconds.  Physics is checked against closed forms
(free fall under velocity Verlet is exact for a constant force; a Hooke
contact's restitution is exp(-pi zeta / sqrt(1 - zeta^2))) or a
conservation law.
"""

import math
import re
import struct

import numpy as np
import pytest

from conftest import error_line, run_lammps

sandswim = pytest.importorskip("sandswim")

KN = 1.0e4


def new_lammps():
    return sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def scene_2d(lmp, width=10.0, top=20.0, atoms=(), pair_elastic=True, gravity=1.0,
             bottom=True, dynamic_radius=False):
    """A 2D box periodic in x with disks at (x, y, diameter); masses pi d^2/4."""
    lmp.commands_string(f"""
        dimension 2
        units lj
        atom_style sphere {1 if dynamic_radius else 0}
        boundary p f p
        region box block 0 {width} 0 {top} -0.5 0.5
        create_box 2 box
        comm_modify vel yes
    """)
    for (x, y, d) in atoms:
        lmp.command(f"create_atoms 1 single {x} {y} 0")
        n = lmp.get_natoms()
        # sphere density 1.5/d gives the disc mass pi d^2/4 at area density 1
        lmp.command(f"set atom {n} diameter {d} density {1.5 / d}")
    damp = "0.0 damping velocity" if pair_elastic else "0.635 damping tsuji"
    lmp.commands_string(f"""
        pair_style granular
        pair_coeff * * hooke {KN} {damp} tangential linear_nohistory 0 0
        fix 2d all enforce2d
    """)
    if gravity:
        lmp.command(f"fix g all gravity {gravity} vector 0 -1 0")
    if bottom:
        lmp.command(f"fix bot all wall/gran granular hooke {KN} 0.0 damping velocity "
                    "tangential linear_nohistory 0 0 yplane 0 NULL")


def lid_vector(lmp, n, fix="lid"):
    """f_lid[n] (1-based, as in thermo)."""
    return lmp.extract_fix(fix, 0, 1, n - 1)


# ---------------------------------------------------------------------------
# mass and free motion: velocity Verlet is exact for a constant force
# ---------------------------------------------------------------------------

def test_free_fall_under_fix_gravity_is_exact():
    lmp = new_lammps()
    scene_2d(lmp, width=8.0, atoms=[(4.0, 0.5, 1.0)])
    lmp.command("fix nve all nve/sphere")
    lmp.command("fix lid all wall/lid kn 1e4 density 100 height 15 velocity 0.5")
    lmp.command("timestep 0.01")
    lmp.command("run 200")
    t = 2.0
    # line density 100 x box width 8
    assert lid_vector(lmp, 11) == pytest.approx(800.0, rel=1e-14)
    assert lid_vector(lmp, 1) == pytest.approx(15.0 + 0.5 * t - 0.5 * t * t, rel=1e-12)
    assert lid_vector(lmp, 2) == pytest.approx(0.5 - t, rel=1e-12)
    assert lid_vector(lmp, 12) == pytest.approx(-800.0, rel=1e-14)
    lmp.close()


def test_fix_modify_energy_adds_only_the_potential_energy_to_pe():
    # a moving lid (kinetic energy > 0) touching a disk held in place (contact energy > 0)
    lmp = new_lammps()
    scene_2d(lmp, width=8.0, atoms=[(4.0, 0.5, 1.0)], bottom=False)
    lmp.command("fix lid all wall/lid kn 1e4 density 100 height 0.98 velocity -0.2")
    lmp.command("fix_modify lid energy yes")
    lmp.command("thermo_modify norm no")
    lmp.command("variable pe equal pe")
    lmp.command("timestep 0.001")
    lmp.command("run 20")
    kinetic, load, contact, total = (lid_vector(lmp, n) for n in (5, 6, 7, 9))
    assert kinetic > 1.0 and contact > 1e-3
    # thermo pe = the scalar = applied-load potential + contact energy (the
    # pair style and fix gravity add nothing here); the kinetic energy is not in it
    assert lmp.extract_variable("pe") == pytest.approx(load + contact, rel=1e-12)
    assert lmp.extract_fix("lid", 0, 0) == pytest.approx(load + contact, rel=1e-12)
    assert total == pytest.approx(kinetic + load + contact, rel=1e-12)
    lmp.close()


def test_fix_modify_virial_adds_the_lid_force_to_pressure_and_stress():
    # one disk at rest pressed into a fixed lid: contact force kn delta at
    # gap 0.45 from the lid; its virial fn * gap enters pyy = W / area and
    # the per-atom stress only with fix_modify virial yes
    fn, gap, area = KN * 0.05, 0.45, 8.0 * 20.0
    for virial, expected in (("no", 0.0), ("yes", fn * gap / area)):
        lmp = new_lammps()
        scene_2d(lmp, width=8.0, atoms=[(4.0, 10.25 - gap, 1.0)], gravity=0.0, bottom=False)
        lmp.command("fix nve all nve/sphere")
        lmp.command("fix lid all wall/lid kn 1e4 mode fixed height 10.25")
        lmp.command(f"fix_modify lid virial {virial}")
        lmp.command("compute s all stress/atom NULL")
        lmp.command("compute sy all reduce sum c_s[2]")
        lmp.command("thermo_style custom step pyy c_sy")
        lmp.command("run 0")
        assert lid_vector(lmp, 3) == pytest.approx(fn, rel=1e-12)
        pyy = lmp.extract_compute("thermo_press", 0, 1)[1]
        assert pyy == pytest.approx(expected, rel=1e-12, abs=1e-12)
        # stress/atom is minus the per-atom virial (pressure x volume units)
        assert lmp.extract_compute("sy", 0, 0) == pytest.approx(-expected * area, rel=1e-12,
                                                                abs=1e-9)
        lmp.close()


def test_gravity_keyword_needs_no_fix_gravity():
    lmp = new_lammps()
    scene_2d(lmp, atoms=[(4.0, 0.5, 1.0)], gravity=0.0)
    lmp.command("fix lid all wall/lid kn 1e4 height 15 gravity 2.5")
    lmp.command("timestep 0.01")
    lmp.command("run 100")
    assert lid_vector(lmp, 1) == pytest.approx(15.0 - 0.5 * 2.5 * 1.0, rel=1e-12)
    lmp.close()


def test_damp_gives_the_terminal_velocity_and_tallies_its_work():
    lmp = new_lammps()
    scene_2d(lmp, atoms=[(4.0, 0.5, 1.0)], gravity=0.0)
    lmp.command("fix lid all wall/lid kn 1e4 height 19 gravity 1 damp 2")
    lmp.command("timestep 0.001")
    lmp.command("run 10000")
    # m dv/dt = -m g - 2 m v: v -> -g/2, after 20 relaxation times
    assert lid_vector(lmp, 2) == pytest.approx(-0.5, rel=1e-6)
    # the drag took all the work gravity did beyond the kinetic energy
    assert lid_vector(lmp, 8) + lid_vector(lmp, 9) == pytest.approx(100 * 10 * 19.0, rel=1e-5)
    lmp.close()


def test_mass_is_area_density_times_area_in_3d():
    lmp = new_lammps()
    lmp.commands_string("""
        units lj
        atom_style sphere
        boundary p p f
        region box block 0 4 0 5 0 10
        create_box 1 box
        create_atoms 1 single 2 2 0.5
        set atom 1 diameter 1.0 density 1.0
        fix lid all wall/lid kn 1e4 density 3 height 8 gravity 1
        timestep 0.01
        run 100
    """)
    assert lid_vector(lmp, 11) == pytest.approx(60.0, rel=1e-14)
    assert lid_vector(lmp, 1) == pytest.approx(8.0 - 0.5, rel=1e-12)
    lmp.close()


def test_pressure_mode_constant_and_variable():
    lmp = new_lammps()
    scene_2d(lmp, width=5.0, atoms=[(2.0, 0.5, 1.0)], gravity=0.0)
    # P A / M = 40 * 5 / (100 * 5) = 0.4
    lmp.command("fix lid all wall/lid kn 1e4 mode pressure 40 height 10")
    lmp.command("timestep 0.01")
    lmp.command("run 100")
    assert lid_vector(lmp, 1) == pytest.approx(10.0 - 0.5 * 0.4, rel=1e-12)
    assert lid_vector(lmp, 12) == pytest.approx(-200.0, rel=1e-14)
    # P A h: the applied load's potential
    assert lid_vector(lmp, 6) == pytest.approx(200.0 * lid_vector(lmp, 1), rel=1e-12)
    lmp.command("unfix lid")
    # a ramped pressure through an equal-style variable: P = 100 t, so
    # F = -P A = -500 t on M = 2500: a = -0.2 t, h = 10 - t^3 / 30
    lmp.command("variable p equal 100*elapsed*dt")
    lmp.command("fix lid2 all wall/lid kn 1e4 mode pressure v_p height 10 density 500")
    lmp.command("run 100")
    h = lmp.extract_fix("lid2", 0, 1, 0)
    # Verlet's error for this force is O(dt^2) ~ 1e-5 at t = 1
    assert h == pytest.approx(10.0 - 1.0 / 30.0, abs=1e-4)
    lmp.close()


# ---------------------------------------------------------------------------
# contacts: the true overlap at the current radius, for the lid and for the
# stock bottom wall (fix wall/gran reads radius[i] in every post_force)
# ---------------------------------------------------------------------------

def test_contact_follows_a_growing_radius():
    lmp = new_lammps()
    # one disk held in place (no integrator), its diameter grown by fix adapt
    scene_2d(lmp, width=6.0, top=10.0, atoms=[(3.0, 1.0, 1.9)], gravity=0.0,
             dynamic_radius=True)
    lmp.command("variable d equal 1.9+0.001*step")
    lmp.command("fix grow all adapt 1 atom diameter v_d reset no")
    lmp.command("fix lid all wall/lid kn 1e4 mode fixed height 2.0")
    lmp.command("timestep 0.001")
    lmp.command("run 0")
    for step in range(1, 200):
        lmp.command("run 1 pre no post no")
        r = 0.5 * (1.9 + 0.001 * step)
        overlap = max(0.0, r - 1.0)
        assert lid_vector(lmp, 3) == pytest.approx(KN * overlap, rel=1e-9, abs=1e-9)
        assert lid_vector(lmp, 7) == pytest.approx(0.5 * KN * overlap ** 2, rel=1e-9, abs=1e-12)
        # the atom feels the lid (down) and the bottom wall (up) by the same overlap
        assert lmp.numpy.extract_atom("f")[0][1] == pytest.approx(0.0, abs=1e-9)
    assert lid_vector(lmp, 10) == 1.0
    lmp.command("unfix lid")
    lmp.command("run 1 post no")    # a changed fix list needs the setup ("pre yes")
    r = 0.5 * (1.9 + 0.001 * 200)
    # now only the bottom wall pushes: kn (r - y)
    assert lmp.numpy.extract_atom("f")[0][1] == pytest.approx(KN * (r - 1.0), rel=1e-9)
    lmp.close()


def test_point_atoms_are_ignored():
    lmp = new_lammps()
    scene_2d(lmp, width=6.0, top=10.0, atoms=[(3.0, 1.0, 1.0)], gravity=0.0, bottom=False)
    lmp.command("create_atoms 1 single 1 1.95 0")
    lmp.command("set atom 2 diameter 0.0 mass 1.0")
    lmp.command("fix lid all wall/lid kn 1e4 mode fixed height 1.2")
    lmp.command("run 0")
    assert lid_vector(lmp, 3) == pytest.approx(KN * 0.3, rel=1e-12)
    assert lid_vector(lmp, 10) == 1.0
    lmp.close()


def rebound(restitution, mode, speed, dt=1e-4):
    """One disk thrown at the lid without gravity; returns (v_in, v_out) of
    the approach rate atom-minus-lid."""
    lmp = new_lammps()
    scene_2d(lmp, width=4.0, top=10.0, atoms=[(2.0, 3.0, 1.0)], gravity=0.0, bottom=False)
    lmp.command("fix nve all nve/sphere")
    lmp.command(f"velocity all set 0 {speed} 0")
    # "free": a light lid (mass 2) under a negligible load
    extra = "mode fixed" if mode == "fixed" else "mode pressure 1e-12 density 0.5"
    lmp.command(f"fix lid all wall/lid kn 1e4 height 5 restitution {restitution} {extra}")
    lmp.command(f"timestep {dt}")
    # long enough to arrive, bounce and leave
    lmp.command(f"run {int(3.0 / speed / dt)}")
    v_out = lmp.numpy.extract_atom("v")[0][1] - lid_vector(lmp, 2)
    assert lid_vector(lmp, 10) == 0.0
    lmp.close()
    return speed, v_out


@pytest.mark.parametrize("mode", ["fixed", "free"])
def test_elastic_by_default_and_restitution_option(mode):
    v_in, v_out = rebound(1.0, mode, 1.0)
    # elastic: the rebound equals the approach, up to the step at which the
    # contact opens and closes mid-step: an energy error <= kn (v dt)^2 / 2 at
    # each end, i.e. dv/v <= kn dt^2 / m = 1.3e-4 here
    assert -v_out == pytest.approx(v_in, rel=1.3e-4)
    for e in (0.7, 0.3):
        # the dashpot sees the half-step velocity, as pair granular's does: a
        # bias of first order in zeta omega dt (omega dt = 0.011 at dt = 1e-4)
        errors = []
        for dt in (1e-4, 2.5e-5):
            v_in, v_out = rebound(e, mode, 1.0, dt)
            errors.append(abs(-v_out / v_in - e))
        # measured: 1.2 % and 0.3 % for e = 0.3 (the larger zeta)
        assert errors[0] < 0.02 * e
        assert errors[1] < 0.005 * e
        assert errors[1] < 0.5 * errors[0]


def test_light_lid_conserves_momentum():
    # a lid of mass 2 (line density 0.5 x width 4) hit by a disk of mass pi/4
    lmp = new_lammps()
    scene_2d(lmp, width=4.0, top=10.0, atoms=[(2.0, 3.0, 1.0)], gravity=0.0, bottom=False)
    lmp.command("fix nve all nve/sphere")
    lmp.command("velocity all set 0 1.0 0")
    lmp.command("fix lid all wall/lid kn 1e4 height 5 mode pressure 1e-12 density 0.5")
    lmp.command("timestep 1e-4")
    lmp.command("run 30000")
    m, big_m = math.pi / 4, 2.0
    p = m * lmp.numpy.extract_atom("v")[0][1] + big_m * lid_vector(lmp, 2)
    assert p == pytest.approx(m * 1.0, rel=1e-9)
    # elastic two-body collision: lid velocity 2 m v / (m + M), up to the
    # mid-step opening and closing of the contact (kn dt^2 / meff = 1.8e-4)
    assert lid_vector(lmp, 2) == pytest.approx(2 * m / (m + big_m), rel=1.8e-4)
    lmp.close()


# ---------------------------------------------------------------------------
# energy: a lid dropped onto a few disks; every contact elastic except,
# optionally, the lid's own dashpot, whose tally must close the balance
# ---------------------------------------------------------------------------

def system_energy(lmp, kn=KN):
    """Kinetic + gravitational + every contact energy, computed from the state
    (pair granular tallies no energy), plus the lid's own energy."""
    x = lmp.numpy.extract_atom("x")
    v = lmp.numpy.extract_atom("v")
    r = lmp.numpy.extract_atom("radius")
    m = lmp.numpy.extract_atom("rmass")
    n = lmp.extract_global("nlocal")
    x, v, r, m = x[:n], v[:n], r[:n], m[:n]
    width = lmp.extract_box()[1][0] - lmp.extract_box()[0][0]
    ke = 0.5 * np.sum(m * np.sum(v[:, :2] ** 2, axis=1))
    pe = np.sum(m * x[:, 1])
    bottom = np.clip(r - x[:, 1], 0, None)
    e_contact = 0.5 * kn * np.sum(bottom ** 2)
    for i in range(n):
        dx = x[i + 1:, 0] - x[i, 0]
        dx -= width * np.round(dx / width)
        dist = np.hypot(dx, x[i + 1:, 1] - x[i, 1])
        overlap = np.clip(r[i] + r[i + 1:] - dist, 0, None)
        e_contact += 0.5 * kn * np.sum(overlap ** 2)
    return ke + pe + e_contact + lid_vector(lmp, 9)


def dropped_lid(restitution, dt, duration=2.5, samples=40):
    steps = int(round(duration / dt))
    sample = steps // samples
    lmp = new_lammps()
    atoms = [(1.0 + 1.05 * i, 0.6 + 1.1 * j + 0.05 * (i % 2), 0.9 + 0.05 * ((i + j) % 4))
             for i in range(6) for j in range(3)]
    scene_2d(lmp, width=6.3, top=12.0, atoms=atoms)
    lmp.command("fix nve all nve/sphere")
    lmp.command(f"fix lid all wall/lid kn 1e4 height 4.0 density 2 restitution {restitution}")
    lmp.command(f"timestep {dt}")
    lmp.command("run 0")
    e0 = system_energy(lmp)
    worst = 0.0
    contacts = 0.0
    for _ in range(samples):
        lmp.command(f"run {sample} pre no post no")
        contacts = max(contacts, lid_vector(lmp, 10))
        worst = max(worst, abs(system_energy(lmp) + lid_vector(lmp, 8) - e0))
    dissipated = lid_vector(lmp, 8)
    lmp.close()
    return e0, worst, dissipated, contacts


def test_dropped_lid_energy_is_conserved_when_elastic():
    e0, worst, dissipated, contacts = dropped_lid(1.0, 2e-4)
    assert contacts >= 1    # the lid really landed
    assert dissipated == 0.0
    # velocity Verlet at dt / t_contact ~ 1/90: measured 3.3e-5 of e0
    assert worst < 1e-4 * abs(e0)
    # and second order: measured 7.8e-6 at dt / 2 (ratio 4.2)
    _, worst_half, _, _ = dropped_lid(1.0, 1e-4)
    assert worst_half < worst / 3.0


def test_dropped_lid_dissipation_closes_the_balance():
    e0, worst_fine, dissipated, contacts = dropped_lid(0.7, 1e-4)
    assert contacts >= 1
    assert dissipated > 0.05 * abs(e0)    # the dashpot took a real share (10 %)
    # measured 1.4e-4 of e0, against 0.1 e0 dissipated
    assert worst_fine < 5e-4 * abs(e0)
    # the tally uses half-step velocities: first order, measured 7.1e-4 at 4 dt
    _, worst_coarse, _, _ = dropped_lid(0.7, 4e-4)
    assert worst_fine < worst_coarse / 2.5


# ---------------------------------------------------------------------------
# restart and MPI
# ---------------------------------------------------------------------------

BED_DECK = """
dimension 2
units lj
atom_style sphere
boundary p f p
region box block 0 12 0 14 -0.5 0.5
create_box 1 box
lattice sq 0.6944 origin 0.5 0.5 0
region fill block 0 12 0 6 -0.5 0.5 units box
create_atoms 1 region fill
# diameters and offsets from the lattice site (the same on any number of
# ranks: random() in atom-style variables and create_atoms' IDs depend on it)
variable frac atom (x*0.6180339887+y*0.7548776662)-floor(x*0.6180339887+y*0.7548776662)
variable dx atom 0.02*sin(x*12.9898+y*4.1414)
variable dy atom 0.02*cos(x*78.233+y*1.732)
variable dd atom 0.85+0.3*v_frac
set group all diameter v_dd
displace_atoms all move v_dx v_dy 0 units box
set group all density/disc 1.0
comm_modify vel yes
pair_style granular
pair_coeff * * hooke 1e4 0.635 damping tsuji tangential linear_nohistory 0 0
fix nve all nve/sphere
fix 2d all enforce2d
fix g all gravity 1.0 vector 0 -1 0
fix bot all wall/gran granular hooke 1e4 0.0 damping velocity tangential linear_nohistory 0 0 yplane 0 NULL
fix lid all wall/lid kn 1e4 height 6.0 density 5
timestep 2e-4
thermo_style custom step f_lid[1] f_lid[2] f_lid[3]
thermo_modify norm no format float %.15g
"""


def lid_rows(proc_dir):
    """The rows fix ave/time wrote: step, height, velocity, force (and pyy)."""
    rows = []
    for line in (proc_dir / "lid.dat").read_text().splitlines():
        if line.startswith("#"):
            continue
        rows.append([float(v) for v in line.split()])
    return np.array(rows)


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi)])
def test_restart_continues_the_lid(tmp_path, nprocs):
    one = tmp_path / "one"
    one.mkdir()
    run_lammps(BED_DECK + "run 7000\nwrite_restart lid.restart\nrun 4000\n"
               "print \"FINAL $(f_lid[1]:%.15g) $(f_lid[2]:%.15g)\"\n", one, nprocs=nprocs)
    two = tmp_path / "two"
    two.mkdir()
    (two / "lid.restart").write_bytes((one / "lid.restart").read_bytes())
    proc = run_lammps("""
read_restart lid.restart
comm_modify vel yes
pair_style granular
pair_coeff * * hooke 1e4 0.635 damping tsuji tangential linear_nohistory 0 0
fix nve all nve/sphere
fix 2d all enforce2d
fix g all gravity 1.0 vector 0 -1 0
fix bot all wall/gran granular hooke 1e4 0.0 damping velocity tangential linear_nohistory 0 0 yplane 0 NULL
fix lid all wall/lid kn 1e4 height 13.0 density 5
timestep 2e-4
run 4000
print "FINAL $(f_lid[1]:%.15g) $(f_lid[2]:%.15g)"
""", two, nprocs=nprocs)
    # rank 0 restores and reports; every rank must hold the restored state, or
    # the lid's reductions and motion would diverge (checked by the match below)
    assert proc.stdout.count("restored height") == 1

    def final(d):
        log = (d / "log.lammps").read_text()
        return [float(v) for v in re.findall(r"^FINAL (\S+) (\S+)", log, re.M)[-1]]

    h1, v1 = final(one)
    h2, v2 = final(two)
    # the lid landed: the restart holds a contact state, not a free flight
    assert h1 < 5.0
    # same atoms, same lid state; only summation order may differ (on 2
    # ranks the restarted run also redistributes the atoms)
    assert h2 == pytest.approx(h1, rel=1e-9)
    assert v2 == pytest.approx(v1, rel=1e-6, abs=1e-9)


@pytest.mark.mpi
def test_same_lid_on_1_2_4_ranks(tmp_path):
    # with the lid's virial in the pressure (pyy, the last column)
    deck = BED_DECK + ("fix_modify lid virial yes\n"
                       "fix out all ave/time 100 1 100 f_lid[1] f_lid[2] f_lid[3] "
                       "c_thermo_press[2] file lid.dat format ' %.15g'\nrun 10000\n")
    results = []
    for n in (1, 2, 4):
        d = tmp_path / f"np{n}"
        d.mkdir()
        run_lammps(deck, d, nprocs=n)
        results.append(lid_rows(d))
    ref = results[0]
    # the lid has landed and is pushed by the grains by the end
    assert (ref[:, 3] > 0.0).sum() > 5 and ref[-1][1] < 5.0
    for other in results[1:]:
        assert other.shape == ref.shape
        np.testing.assert_allclose(other[:, 1], ref[:, 1], rtol=1e-9)
        np.testing.assert_allclose(other[:, 2], ref[:, 2], rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(other[:, 3], ref[:, 3], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(other[:, 4], ref[:, 4], rtol=1e-6, atol=1e-6)


# ---------------------------------------------------------------------------
# bad input: one specific ERROR line each
# ---------------------------------------------------------------------------

HEADER = """
dimension 2
units lj
atom_style sphere
boundary p f p
region box block 0 10 0 20 -0.5 0.5
create_box 1 box
create_atoms 1 single 5 5 0
set atom 1 diameter 1.0 density 1.5
fix nve all nve/sphere
"""

ERRORS = [
    ("fix lid all wall/lid kn 1e4 density 0\n", r"density 0 must be positive"),
    ("fix lid all wall/lid kn 1e4 density -100\n", r"density -100 must be positive"),
    ("fix lid all wall/lid kn 0\n", r"kn 0 must be positive"),
    ("fix lid all wall/lid density 100\n", r"keyword kn is required"),
    ("fix lid all wall/lid kn 1e4 restitution 1.2\n", r"restitution 1.2 must be in \(0, 1\]"),
    ("fix lid all wall/lid kn 1e4 mode bouncy\n", r"unknown mode bouncy"),
    ("fix lid all wall/lid kn 1e4 mode pressure -3\n", r"pressure -3 must be positive"),
    ("fix lid all wall/lid kn 1e4 colour red\n", r"unknown keyword colour"),
    ("fix lid all wall/lid kn\n", r"keyword kn needs a value"),
    ("fix lid all wall/lid kn 1e4 gravity -1\n", r"gravity -1 must be positive"),
    ("fix lid all wall/lid kn 1e4 damp -1\n", r"damp -1 must not be negative"),
    ("fix lid all wall/lid kn 1e4 height 4.0 gravity 1\nrun 1\n",
     r"lid at height 4 is below the grains: an atom centre is at y 5"),
    ("fix lid all wall/lid kn 1e4 height -1\n", r"height -1 is below the box bottom 0"),
    ("fix lid all wall/lid kn 1e4 height 8\nrun 1\n",
     r"mode dynamic needs gravity: define a fix gravity or give the keyword gravity G"),
    ("fix lid all wall/lid kn 1e4 height 8 gravity fix nog\nrun 1\n",
     r"gravity fix nog does not exist"),
    ("fix lid all wall/lid kn 1e4 height 8 gravity fix nve\nrun 1\n",
     r"fix nve is style nve/sphere, not gravity"),
    ("fix g1 all gravity 1 vector 0 -1 0\nfix g2 all gravity 1 vector 0 -1 0\n"
     "fix lid all wall/lid kn 1e4 height 8\nrun 1\n", r"2 fix gravity found"),
    ("fix lid all wall/lid kn 1e4 height 8 mode pressure v_nope\nrun 1\n",
     r"variable nope for the pressure does not exist"),
    # zero is accepted (no load); P = 1 - step turns negative on step 2
    ("variable p equal 1-step\nfix lid all wall/lid kn 1e4 height 8 mode pressure v_p\n"
     "run 5\n", r"variable p for the pressure is -1 on step 2; it must not be negative"),
    ("fix lid all wall/lid kn 1e4 mode fixed height 8 velocity 0.5\n",
     r"keyword velocity 0.5 cannot be used with mode fixed"),
    ("fix lid all wall/lid kn 1e4 velocity -2 height 8 mode fixed\n",
     r"keyword velocity -2 cannot be used with mode fixed"),
    ("velocity all set 0 50 0\nfix lid all wall/lid kn 10 height 5.6 mode fixed\n"
     "timestep 0.01\nrun 100\n", r"atoms at or above the lid at height 5.6"),
    # utils::numeric reads 1e400 as inf: every number must be finite
    ("fix lid all wall/lid kn 1e4 density 1e400\n", r"density 1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e400\n", r"kn 1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e4 height 1e400\n", r"height 1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e4 velocity -1e400\n", r"velocity -1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e4 damp 1e400\n", r"damp 1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e4 gravity 1e400\n", r"gravity 1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e4 mode pressure 1e400\n",
     r"Fix wall/lid: pressure 1e400 must be a finite number"),
    ("fix lid all wall/lid kn 1e4 restitution 0\n", r"restitution 0 must be in \(0, 1\]"),
    # a keyword once only
    ("fix lid all wall/lid kn 1e4 density 5 density 100\n",
     r"Fix wall/lid: keyword density given twice \(density 5 and density 100\)"),
]


@pytest.mark.parametrize("tail,pattern", ERRORS, ids=[p for _, p in ERRORS])
def test_error_lines(tmp_path, tail, pattern):
    proc = run_lammps(HEADER + tail, tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode != 0
    assert re.search(pattern, line), line


# ---------------------------------------------------------------------------
# the versioned restart: [version, field count, fields]; another count refused
# ---------------------------------------------------------------------------

LID_RESTART = HEADER + """fix lid all wall/lid kn 1e4 height 8 gravity 1
run 10
write_restart lid.restart
print "HEIGHT $(f_lid[1]:%.17g)"
"""

LID_READ = """read_restart lid.restart
thermo_style custom step
fix nve all nve/sphere
fix lid all wall/lid kn 1e4 gravity 1
run 0
print "HEIGHT $(f_lid[1]:%.17g)"
"""


def _lid_payload(data):
    """Offset of the lid's restart data (after the style name and the size)."""
    i = data.find(b"wall/lid\0")
    assert i > 0
    j = i + len(b"wall/lid\0")
    assert struct.unpack("i", data[j:j + 4])[0] == 6 * 8
    return j + 4


def test_restart_round_trip_of_the_lid(tmp_path):
    proc = run_lammps(LID_RESTART, tmp_path)
    h = re.findall(r"^HEIGHT (\S+)", proc.stdout, re.M)[-1]
    data = (tmp_path / "lid.restart").read_bytes()
    k = _lid_payload(data)
    version, count = struct.unpack("2d", data[k:k + 16])
    assert (version, count) == (1.0, 4.0)
    proc = run_lammps(LID_READ, tmp_path)
    assert re.findall(r"^HEIGHT (\S+)", proc.stdout, re.M)[-1] == h


@pytest.mark.parametrize("offset,value,pattern", [
    (8, 5.0, r"Fix wall/lid lid: restart data holds 5 fields, version 1 has 4 \(a corrupted "
             r"or foreign restart file\)"),
    (0, 7.0, r"Fix wall/lid lid: restart data of version 7 not understood \(this build reads "
             r"version 1\)"),
], ids=["size", "version"])
def test_restart_of_the_lid_with_a_corrupted_header_is_refused(tmp_path, offset, value, pattern):
    run_lammps(LID_RESTART, tmp_path)
    data = bytearray((tmp_path / "lid.restart").read_bytes())
    k = _lid_payload(data) + offset
    data[k:k + 8] = struct.pack("d", value)
    (tmp_path / "lid.restart").write_bytes(bytes(data))
    proc = run_lammps(LID_READ, tmp_path, check=False)
    assert proc.returncode != 0
    assert re.search(pattern, error_line(proc)), error_line(proc)


def test_error_periodic_vertical(tmp_path):
    proc = run_lammps(HEADER.replace("boundary p f p", "boundary p p p")
                      + "fix lid all wall/lid kn 1e4\n", tmp_path, check=False)
    assert re.search(r"the box is periodic along y", error_line(proc)), error_line(proc)


def test_error_needs_radius(tmp_path):
    proc = run_lammps("""
dimension 2
atom_style atomic
boundary p f p
region box block 0 10 0 20 -0.5 0.5
create_box 1 box
fix lid all wall/lid kn 1e4
""", tmp_path, check=False)
    assert re.search(r"requires atom attributes radius and rmass", error_line(proc))
