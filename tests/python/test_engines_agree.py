"""The two engines agree: fix swimmer (LAMMPS, DEM) and sandswim.edmd (EDMD).

Issue 8, item 4.  Each test names its reference and its tolerance, and
every assertion can fail:

(a) a swimmer alone in a periodic box, no grains, no gravity: L(t), D_A(t),
    D_P(t), the bond midpoint and the stroke rows agree to an O(dt^2) bound
    (the DEM's velocity Verlet step and the EDMD's drift-kick-drift bond,
    both second order, at the same step dt = bond_dt), with a stroke clock
    that starts at t > 0 and an axis that is not along x and rotates before
    the start (so the swimming direction must be taken at the clock's start
    in both engines);
(b) one grain at rest hit by the growing posterior disk (phase D): the
    grain's velocity after the contact and the work booked (WP_D) agree
    between the DEM with the hard preset (potentials/hard.lmp) and the EDMD
    (instantaneous hard-disk impulse), to a first-order bound in the DEM's
    contact time t_c;
(c) a run interrupted and resumed writes the same stroke file as an
    uninterrupted one, marker aside, in each engine, and
    sandswim.strokes.read_strokes reads both.

The LAMMPS side runs on 1 and 2 MPI ranks (conftest.run_lammps).  Keyword
spellings are the design's canonical ones (fix swimmer ``strokes FILE``; EDMD
``start``).
"""

import math

import numpy as np
import pytest

from conftest import EDMD_CLI, run_lammps, SOURCE

pytest.importorskip("sandswim._edmd")
from sandswim import _edmd, edmd  # noqa: E402
from sandswim.presets import read_preset  # noqa: E402
from sandswim.strokes import read_strokes  # noqa: E402

DPLUS, DMINUS, LMINUS, PERIOD = 4.0, 2.0, 5.0, 0.5      # the paper's proportions, T = 0.5
BOX = [0.0, 100.0, 0.0, 100.0]
CENTRE = np.array([50.0, 50.0])


def swimmer_disks(theta=0.0, spin=0.0):
    """Anterior (D-) and posterior (D+) at L0- along (cos theta, sin theta), spinning
    with the tangential speed ``spin`` (anterior +, posterior -)."""
    e = np.array([math.cos(theta), math.sin(theta)])
    n = np.array([-e[1], e[0]])
    pos = np.array([CENTRE + 0.5 * LMINUS * e, CENTRE - 0.5 * LMINUS * e])
    vel = np.array([spin * n, -spin * n])
    return pos, vel


def write_data(path, pos, vel, diameters, types):
    # densities: the column 1.5/d is area density 1 in LAMMPS' sphere rule (docs/edmd.md);
    # the swimmer disks' masses follow swimmer_density in both engines (swimmer_mass area)
    _edmd.write_data_file(str(path), pos, list(diameters), [1.5 / d for d in diameters], BOX,
                          velocities=vel, ids=list(range(1, len(pos) + 1)), types=list(types),
                          title="engines agree")


DECK = """units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
read_data {data}
group swimmer type 2
{pair}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix sw swimmer swimmer dplus {dplus} period {period} kn {kn} anterior 1 {extra} strokes {strokes}
fix nve all nve/sphere disc
fix twod all enforce2d
timestep {dt}
thermo 0
"""
PAIR_NONE = "pair_style zero 1.0\npair_coeff * *"
PAIR_HARD = ("include {pot}/hard.lmp\npair_style granular\n"
             "pair_coeff * * hooke ${{kn_grain}} ${{tsuji_grain}} damping tsuji tangential "
             "linear_nohistory 0 0\n"
             "pair_coeff * 2 hooke ${{kn_swimmer}} 0.0 damping velocity tangential "
             "linear_nohistory 0 0 cutoff 0.5").format(pot=SOURCE / "potentials")


def deck(data, dt, strokes="strokes.txt", kn=1.0e4, extra="", pair=PAIR_NONE):
    return DECK.format(data=data, pair=pair, dplus=DPLUS, period=PERIOD, kn=kn, extra=extra,
                       strokes=strokes, dt=dt)


def stroke_table(path):
    s = read_strokes(path)
    assert not s.partial
    return s


# ---------------------------------------------------------------------------
# (a) a swimmer in an empty box
# ---------------------------------------------------------------------------

THETA, SPIN, STROKES_A = 0.6, 0.4, 2
SAMPLE = 0.05          # sampling interval of the time series


def dem_series(tmp_path, dt, start, nprocs):
    """fix swimmer: (t, L, D_A, D_P, mid_x, mid_y) every SAMPLE, and the stroke file."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    pos, vel = swimmer_disks(THETA, SPIN)
    write_data(tmp_path / "swim.data", pos, vel, [DMINUS, DPLUS], [2, 2])
    every = int(round(SAMPLE / dt))
    # two steps past the last stroke's end: the fix's clock (step x dt) may fall
    # short of it by round-off at the very step
    nrun = int(round((start + STROKES_A * 4 * PERIOD) / dt)) + 2
    script = deck("swim.data", dt, extra=f"start {start}") + f"""
variable t equal time
variable L equal f_sw[3]
variable DA equal f_sw[5]
variable DP equal f_sw[6]
variable mx equal 0.5*(x[1]+x[2])
variable my equal 0.5*(y[1]+y[2])
fix out all print {every} "$t $L ${{DA}} ${{DP}} ${{mx}} ${{my}}" file series.txt screen no
run {nrun}
"""
    run_lammps(script, tmp_path, nprocs=nprocs, timeout=300)
    return np.loadtxt(tmp_path / "series.txt", comments="#"), stroke_table(
        tmp_path / "strokes.txt")


def edmd_series(tmp_path, dt, start, times):
    tmp_path.mkdir(parents=True, exist_ok=True)
    pos, vel = swimmer_disks(THETA, SPIN)
    write_data(tmp_path / "swim.data", pos, vel, [DMINUS, DPLUS], [2, 2])
    sim = edmd.from_data_file(tmp_path / "swim.data", boundary_y="periodic", swimmer=True,
                              anterior=1, posterior=2, dplus=DPLUS, period=PERIOD,
                              bond_dt=dt, strokes=str(tmp_path / "strokes.edmd"),
                              start=start)
    rows = []
    ids = list(sim.ids())
    for t in times:
        sim.run_until(t)
        s, u = sim.swimmer(), sim.unwrapped()
        mid = 0.5 * (u[ids.index(1)] + u[ids.index(2)])
        rows.append([sim.time, s["L"], s["D_A"], s["D_P"], mid[0], mid[1]])
    sim.run_until(start + STROKES_A * 4 * PERIOD + 0.5 * dt)
    del sim                          # closes the stroke file
    return np.array(rows), stroke_table(tmp_path / "strokes.edmd")


DT_A = 1.0e-4
# Bounds at DT_A (reference: the other engine; both integrate the same ODE with
# second-order steps, so the difference is O(dt^2)): measured (start 0) at dt = 1e-4
# |dL| 4.1e-6, |d mid| 1.7e-5, |d dx| 1.9e-5 (stroke 2; 2.7e-6 in stroke 1),
# |d W_actuator| / W_actuator 1.5e-5, and 4.0 times these at 2 dt.  The bounds are
# about 4 times the measured values (dx: 3.6 times).
BOUND_L, BOUND_MID, BOUND_DX, RTOL_WACT = 2.0e-5, 7.0e-5, 7.0e-5, 6.0e-5


@pytest.mark.mpi
@pytest.mark.parametrize("start", [0.0, 0.3])
def test_free_swimmer_agrees_to_dt_squared(tmp_path, start):
    series = {}
    for nprocs in (1, 2):
        series[nprocs] = dem_series(tmp_path / f"dem{nprocs}", DT_A, start, nprocs)
    dem, dem_rows = series[1]
    # 1 and 2 ranks: the same arithmetic on two disks, to round-off
    np.testing.assert_allclose(series[2][0], dem, rtol=0, atol=1e-9)
    ed, ed_rows = edmd_series(tmp_path / "edmd", DT_A, start, dem[:, 0])

    # the shape is Eq. 1 at the same clock in both: round-off
    np.testing.assert_allclose(ed[:, 2:4], dem[:, 2:4], rtol=0, atol=1e-12)
    dl = np.abs(ed[:, 1] - dem[:, 1]).max()
    dmid = np.abs(ed[:, 4:6] - dem[:, 4:6]).max()
    print(f"start {start}: max |dL| {dl:.3g}, max |d mid| {dmid:.3g}")
    assert dl < BOUND_L
    assert dmid < BOUND_MID
    # the swimmer moved and turned: the test is not about a resting pair
    assert np.abs(dem[-1, 4:6] - dem[0, 4:6]).max() > 1.0

    # the stroke rows: same strokes, same simulation time at each stroke's end
    # (start + 4T k), dx along the axis taken at the clock's start (the axis
    # turns before it when start > 0), no work on surroundings in an empty box
    assert list(dem_rows["stroke"]) == list(ed_rows["stroke"]) == [1.0, 2.0]
    expected_t = start + 4 * PERIOD * np.array([1.0, 2.0])
    np.testing.assert_allclose(dem_rows["time"], expected_t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ed_rows["time"], expected_t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ed_rows["dx"], dem_rows["dx"], rtol=0, atol=BOUND_DX)
    np.testing.assert_allclose(ed_rows["W_actuator"], dem_rows["W_actuator"], rtol=RTOL_WACT)
    assert np.all(dem_rows["W"] == 0.0) and np.all(ed_rows["W"] == 0.0)
    np.testing.assert_allclose(ed_rows["F"], dem_rows["F"], rtol=1e-15)


def test_free_swimmer_difference_is_second_order(tmp_path):
    """Reference: the difference at dt; it must shrink 4x when dt halves (O(dt^2));
    measured 4.00 (dL at 2e-4: 1.64e-5, at 1e-4: 4.09e-6).  Tolerance: [3.5, 4.5]."""
    diffs = []
    for dt in (2 * DT_A, DT_A):
        dem, _ = dem_series(tmp_path / f"dem{dt}", dt, 0.3, 1)
        ed, _ = edmd_series(tmp_path / f"edmd{dt}", dt, 0.3, dem[:, 0])
        diffs.append(np.abs(ed[:, 1] - dem[:, 1]).max())
    ratio = diffs[0] / diffs[1]
    print("dL at 2dt, dt:", diffs, "ratio", ratio)
    assert 3.5 < ratio < 4.5


# ---------------------------------------------------------------------------
# (b) a grain hit by a growing disk
# ---------------------------------------------------------------------------

T_B = 1.0              # phase time: D+ - D- = 2 in T, the surface speed dR/dt = 1
GRAIN_D = 1.0


def grain_scene(tmp_path):
    """The swimmer along x with one grain at rest beside the posterior, touched
    0.3 T into phase D (when the posterior inflates); positions from an EDMD run
    of the swimmer alone up to phase D (no contact before: hard disks)."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    pos, vel = swimmer_disks()
    write_data(tmp_path / "pair.data", pos, vel, [DMINUS, DPLUS], [2, 2])
    sim = edmd.from_data_file(tmp_path / "pair.data", boundary_y="periodic", swimmer=True,
                              anterior=1, posterior=2, dplus=DPLUS, period=T_B, bond_dt=1e-4)
    sim.run_until(3 * T_B)
    u, ids = sim.unwrapped(), list(sim.ids())
    a, p = u[ids.index(1)], u[ids.index(2)]
    axis = (a - p) / np.linalg.norm(a - p)
    normal = np.array([-axis[1], axis[0]])
    rdot = (DPLUS - DMINUS) / (2 * T_B)
    grain = p + normal * (0.5 * DMINUS + 0.5 * GRAIN_D + rdot * 0.3 * T_B)
    write_data(tmp_path / "grain.data", np.vstack([pos, grain]),
               np.vstack([vel, [0.0, 0.0]]), [DMINUS, DPLUS, GRAIN_D], [2, 2, 1])
    return tmp_path / "grain.data"


def dem_grain(tmp_path, data, nprocs, kn, dt):
    nrun = int(math.ceil(4 * T_B / dt)) + 10
    script = deck(str(data), dt, kn=kn, pair=PAIR_HARD).replace(
        f"period {PERIOD}", f"period {T_B}") + f"""
run {nrun}
variable vx equal vx[3]
variable vy equal vy[3]
print "GRAIN ${{vx}} ${{vy}}"
"""
    proc = run_lammps(script, tmp_path, nprocs=nprocs, timeout=600)
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith("GRAIN")][0]
    return np.array(line.split()[1:], float), stroke_table(tmp_path / "strokes.txt"), nrun * dt


@pytest.mark.mpi
def test_grain_kicked_by_a_growing_disk(tmp_path):
    hard = read_preset(SOURCE / "potentials" / "hard.lmp")
    stiff = read_preset(SOURCE / "potentials" / "stiff.lmp")
    data = grain_scene(tmp_path / "scene")
    v_dem, rows_dem, t_end = {}, {}, None
    for nprocs in (1, 2):
        d = tmp_path / f"hard{nprocs}"
        d.mkdir()
        v_dem[nprocs], rows_dem[nprocs], t_end = dem_grain(d, data, nprocs, hard["kn_swimmer"],
                                                         hard["dt_preset"])
    # 1 and 2 ranks: round-off (the contact is one pair, summed alike)
    np.testing.assert_allclose(v_dem[2], v_dem[1], rtol=0, atol=1e-9)

    sim = edmd.from_data_file(data, boundary_y="periodic", swimmer=True, anterior=1,
                              posterior=2, dplus=DPLUS, period=T_B, bond_dt=1e-4,
                              strokes=str(tmp_path / "strokes.edmd"))
    sim.run_until(t_end)
    v_ed = sim.velocities()[list(sim.ids()).index(3)]
    del sim
    rows_ed = stroke_table(tmp_path / "strokes.edmd")

    # the kick: about 2 (dR/dt) M/(M + m) along the normal (docs/edmd.md), here 1.63
    speed = float(np.linalg.norm(v_ed))
    assert 1.0 < speed < 2.0
    # Bound (reference: the EDMD's instantaneous impulse).  The DEM contact lasts
    # t_c = pi sqrt(m_eff/kn) (m_eff of the grain and the posterior at contact,
    # D_P = 2.6, M = 3.61, m = pi/4: 2.5e-3 at the hard kn = 1e6); during it the disk
    # keeps growing, gains mass (area rule) and moves on its bond, so the DEM's kick
    # differs from the instantaneous one at first order in t_c, by
    # O(t_c x those rates (~1 here)) |v|.  Measured: 1.25e-3 = 0.31 t_c |v| (hard),
    # 3.85e-3 with kn = 1e5 (ratio 3.1 = sqrt(10): it is the contact time).  The
    # bound is 1.0 t_c |v| (3x the measured); the work, a square of v, 2 t_c W.
    m = math.pi / 4 * GRAIN_D ** 2
    meff = m * (0.68 * math.pi * 2.6 ** 2 / 4) / (m + 0.68 * math.pi * 2.6 ** 2 / 4)
    tc = math.pi * math.sqrt(meff / hard["kn_swimmer"])
    dv = float(np.linalg.norm(v_dem[1] - v_ed))
    print(f"grain: DEM {v_dem[1]}, EDMD {v_ed}, |dv| {dv:.3g} = {dv / (tc * speed):.3g} t_c|v|")
    assert dv < 1.0 * tc * speed

    # the work booked: all of it by the posterior in phase D, and it is the grain's
    # kinetic energy (elastic contact; reference: 1/2 m v^2 of each engine's grain;
    # tolerance: EDMD round-off 1e-12, DEM 1e-4 (its O(dt^2) integration, measured 1e-5))
    for rows, v, tol in ((rows_ed, v_ed, 1e-12), (rows_dem[1], v_dem[1], 1e-4)):
        assert list(rows["stroke"]) == [1.0]
        for col in ("WA_A", "WA_B", "WA_C", "WA_D", "WP_A", "WP_B", "WP_C"):
            assert rows[col][0] == 0.0, col
        assert rows["WP_D"][0] == pytest.approx(0.5 * m * float(v @ v), rel=tol)
        assert rows["W"][0] == rows["WP_D"][0]
    w_ed, w_dem = rows_ed["W"][0], rows_dem[1]["W"][0]
    assert abs(w_dem - w_ed) < 2.0 * tc * w_ed
    assert rows_dem[2]["W"][0] == pytest.approx(w_dem, rel=1e-9)

    # the justification: the difference is the DEM's contact time.  A 10x softer
    # contact (the stiff preset's kn = 1e5) must differ sqrt(10) times more
    # (measured 3.08; tolerance [2.5, 4])
    d = tmp_path / "stiff"
    d.mkdir()
    v_stiff, _, _ = dem_grain(d, data, 1, stiff["kn_swimmer"], stiff["dt_preset"])
    ratio = float(np.linalg.norm(v_stiff - v_ed)) / dv
    print("stiff/hard difference ratio", ratio)
    assert 2.5 < ratio < 4.0


# ---------------------------------------------------------------------------
# (c) interrupted and resumed runs write the stroke file of an uninterrupted one
# ---------------------------------------------------------------------------

STROKES_C = 3
DT_C = 2.0e-4


def rows_and_markers(path):
    """The data rows (as text) and the '# restart after stroke K' lines of a stroke file."""
    lines = path.read_text().splitlines()
    rows = [ln for ln in lines if ln.strip() and not ln.startswith("#")]
    markers = [ln for ln in lines if ln.startswith("# restart after stroke")]
    header = [ln for ln in lines if ln.startswith("#") and ln not in markers]
    return header, rows, markers


def assert_same_rows(resumed, whole, rtol):
    h1, r1, m1 = rows_and_markers(resumed)
    h0, r0, m0 = rows_and_markers(whole)
    assert h1 == h0 and m0 == []
    assert m1 == ["# restart after stroke 1"], m1
    # no row repeated: the resume cut the rows of strokes after the checkpoint's
    assert len(r1) == len(r0) == STROKES_C, r1
    np.testing.assert_allclose(np.array([r.split() for r in r1], float),
                               np.array([r.split() for r in r0], float), rtol=rtol, atol=1e-12)
    # and the one reader reads both alike
    a, b = read_strokes(resumed), read_strokes(whole)
    assert not a.partial and not b.partial and a.columns == b.columns
    for c in a.columns:
        np.testing.assert_allclose(a[c], b[c], rtol=rtol, atol=1e-12)


@pytest.mark.mpi
@pytest.mark.parametrize("nprocs", [1, 2])
def test_lammps_resumed_run_writes_the_same_stroke_file(tmp_path, nprocs):
    """Reference: the uninterrupted run's file; tolerance 1e-9 relative (a restart
    rebuilds the neighbour lists; two disks and no pairs: round-off).  The first
    run writes a restart file 1.5 strokes in, runs on to 2.5 strokes (stroke 2's
    row written) and stops; the second reads the restart and runs to 3 strokes:
    the file gets the marker, stroke 2's row once, then stroke 3's."""
    pos, vel = swimmer_disks(THETA, SPIN)
    write_data(tmp_path / "swim.data", pos, vel, [DMINUS, DPLUS], [2, 2])
    stroke_steps = int(round(4 * PERIOD / DT_C))
    whole = tmp_path / "whole"
    whole.mkdir()
    run_lammps(deck(tmp_path / "swim.data", DT_C) + f"run {STROKES_C * stroke_steps + 2}\n", whole,
               nprocs=nprocs)
    cut = tmp_path / "cut"
    cut.mkdir()
    n1 = int(1.5 * stroke_steps)
    run_lammps(deck(tmp_path / "swim.data", DT_C) +
               f"run {n1}\nwrite_restart state.restart\nrun {stroke_steps}\n", cut,
               nprocs=nprocs)
    redeclare = "\n".join(ln for ln in deck("x", DT_C).splitlines()
                          if ln.split()[:1] in (["pair_style"], ["pair_coeff"], ["neighbor"],
                                                ["neigh_modify"], ["comm_modify"], ["fix"],
                                                ["timestep"], ["thermo"]))
    run_lammps("read_restart state.restart\n" + redeclare +
               f"\nrun {STROKES_C * stroke_steps + 2 - n1}\n", cut, nprocs=nprocs, name="in.resume")
    assert_same_rows(cut / "strokes.txt", whole / "strokes.txt", rtol=1e-9)


EDMD_SCENE = """data swim.data
boundary_y periodic
swimmer on
anterior 1
posterior 2
dplus {dplus}
period {period}
bond_dt {dt}
strokes strokes.edmd
run_time {run_time}
checkpoint_every {every}
checkpoint state.edmd
"""


def test_edmd_resumed_run_writes_the_same_stroke_file(tmp_path):
    """Reference: the uninterrupted run's file; tolerance: none beyond 1e-15 (a
    checkpoint holds the whole state: the resumed run takes the same events).
    Checkpoint 1.5 strokes in, the first run goes on to 2.5 strokes and stops; the
    CLI resumes from the checkpoint to 3 strokes."""
    import subprocess
    pos, vel = swimmer_disks(THETA, SPIN)
    text = EDMD_SCENE.format(dplus=DPLUS, period=PERIOD, dt=DT_C,
                             run_time=STROKES_C * 4 * PERIOD, every=1.5 * 4 * PERIOD)
    for d in ("whole", "cut"):
        (tmp_path / d).mkdir()
        write_data(tmp_path / d / "swim.data", pos, vel, [DMINUS, DPLUS], [2, 2])
        (tmp_path / d / "s.edmd").write_text(text)

    def cli(d, *args):
        proc = subprocess.run([str(EDMD_CLI), *args, "--quiet"], cwd=tmp_path / d,
                              capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, proc.stdout + proc.stderr

    cli("whole", "s.edmd")
    cli("cut", "s.edmd", "--run-time", str(2.5 * 4 * PERIOD))
    cli("cut", "s.edmd", "--resume", "state.edmd")
    assert_same_rows(tmp_path / "cut" / "strokes.edmd", tmp_path / "whole" / "strokes.edmd",
                     rtol=1e-15)
