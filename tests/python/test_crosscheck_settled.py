"""The cross-check ladder, rung 3 (sandswim.crosscheck.settled): a settled bed under the lid.

Each test states its claim.  The references: the lid's momentum balance (a
conservation law: in a steady state the grains carry the lid's weight,
P_lid = rho_wall g, and the floor carries that plus the bed's weight per
width), the overlap scaling of a Hookean bed, delta ~ p d / kn (so the
DEM's lid sits lower than the hard-disk one by a drop that shrinks as
1/kn), and the committed tables of docs/accuracy_cost.md.
"""

import math
import pathlib

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import beds  # noqa: E402
from sandswim.crosscheck import read_csv, settled  # noqa: E402

RHO_G = settled.LID_DENSITY * settled.GRAVITY          # 100: the paper's lid weight per width
# a small bed and schedule: about 10 s for the three runs on this VM
SMALL = settled.Spec(columns=12, layers=6, settle_chunk=2.5, settle_min_time=5.0,
                     relax_time=5.0, window=4.0, blocks=4, snapshots=4)
RESULTS = pathlib.Path(__file__).resolve().parents[2] / "results" / "crosscheck"


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("settled")
    for engine in ("edmd", "dem_medium", "dem_stiff"):
        settled.run_one(out, engine, SMALL)
    settled.gather(out, ("medium", "stiff"), SMALL)
    return out


def _rows(out):
    return {r["engine"]: r for r in read_csv(pathlib.Path(out) / "settled.csv")}


def test_segment_areas_add_up_to_the_disks():
    """The profile's estimator: bins that cover every disk hold its whole area, and a
    disk cut at its centre line has half of it in each half-plane."""
    rng = np.random.default_rng(1)
    y, r = rng.uniform(1.0, 9.0, 50), rng.uniform(0.425, 0.575, 50)
    edges = np.arange(0.0, 11.0, 1.0)
    phi = settled.profile(y, r, 7.0, edges)
    assert float(np.sum(phi) * 7.0) == pytest.approx(float(np.sum(math.pi * r * r)), rel=1e-12)
    assert settled.area_in_slab(-1.0, 0.0, np.zeros(1), np.ones(1)) == pytest.approx(math.pi / 2)


def test_bed_is_a_hard_disk_bed_without_overlaps(small):
    """The shared initial state: written by EDMD, no two disks overlap and the lid is
    above every disk (checked brute force from the file)."""
    bed = settled.read_bed(settled.bed_path(small))
    x, d = bed["positions"], bed["diameters"]
    # the bed tool's brute-force measure (periodic x): grain-grain, floor, lid
    worst = beds.overlaps(x, 0.5 * d, bed["box"][1] - bed["box"][0], bed["lid_height"])
    assert max(worst) < 1e-9, worst


def test_edmd_lid_pressure_is_the_lids_momentum_balance(small):
    """EDMD's lid pressure over each block is exactly rho_wall (g + dv_lid/block) (the
    impulses the lid received), and its mean is the lid's weight per width, 100,
    within 4 SEM of the block means."""
    runs = settled.read_run(settled.run_path(small, "edmd"))
    span = runs["t_end"] - runs["t_start"]
    expected = RHO_G + settled.LID_DENSITY * (runs["lid_velocity_end"]
                                              - runs["lid_velocity_start"]) / span
    np.testing.assert_allclose(runs["lid_pressure"], expected, rtol=1e-9)
    mean, sem = settled.mean_sem(runs["lid_pressure"])
    assert abs(mean - RHO_G) <= 4.0 * sem


def test_edmd_floor_carries_the_lid_and_the_bed(small):
    """The EDMD floor pressure is the lid's weight plus the bed's weight per width
    (sum of pi d^2/4 g / width), within 4 SEM and 0.5 % (the bed's momentum change
    over a block)."""
    bed = settled.read_bed(settled.bed_path(small))
    width = bed["box"][1] - bed["box"][0]
    load = RHO_G + float(np.sum(math.pi * bed["diameters"] ** 2 / 4.0)) / width
    row = _rows(small)["edmd"]
    assert abs(row["floor_pressure"] - load) <= 4.0 * row["floor_pressure_sem"] + 0.005 * load


def test_dem_lid_pressure_follows_fix_wall_lid_momentum(small):
    """The DEM's f_lid[4], averaged over every step of a block, is rho_wall (g + dv/block)
    to 1e-3 (velocity Verlet's trapezoid against the step mean), and its mean is 100
    within 4 SEM + 0.1 %."""
    for name in ("dem_medium", "dem_stiff"):
        row = _rows(small)[name]
        assert row["momentum_check"] < 1e-3 * RHO_G
        assert abs(row["lid_pressure"] - RHO_G) <= 4.0 * row["lid_pressure_sem"] + 0.1


def test_dem_lid_is_lower_and_the_drop_shrinks_as_one_over_kn(small):
    """Soft contacts compact the bed: the DEM lid is below the EDMD lid, by a drop that
    shrinks with stiffness.  The overlap scaling delta ~ p d/kn predicts a ratio of 10
    between medium (kn 1e4) and stiff (1e5); measured 8.1 on this bed, accepted 5 to 15
    (a rearranging packing adds a little to the elastic drop, more when softer)."""
    rows = _rows(small)
    medium, stiff = rows["dem_medium"], rows["dem_stiff"]
    assert stiff["lid_drop"] > 10.0 * stiff["lid_drop_sem"] > 0.0
    assert medium["lid_drop"] > stiff["lid_drop"]
    assert 5.0 < medium["lid_drop"] / stiff["lid_drop"] < 15.0
    # the drop is a few times layers x p d/kn (force chains carry more than the mean)
    for row in (medium, stiff):
        assert 1.0 < row["lid_drop"] / row["layers_pd_over_kn"] < 6.0


def test_finished_run_is_skipped(small):
    """A sweep skips a run whose file exists (and leaves it as it was)."""
    path = settled.run_path(small, "edmd")
    before = path.read_bytes()
    again, ran = settled.run_one(small, "edmd", SMALL)
    assert again == path and not ran and path.read_bytes() == before


@pytest.mark.skipif(not (RESULTS / "settled.csv").exists(), reason="no committed table")
def test_committed_table_obeys_the_conservation_check():
    """The committed rung-3 table (docs/accuracy_cost.md): every engine's lid pressure is
    the lid weight 100 within 4 SEM + 0.1 %, every DEM lid is below EDMD's, and the drop
    falls as kn grows."""
    rows = read_csv(RESULTS / "settled.csv")
    for row in rows:
        assert abs(row["lid_pressure"] - RHO_G) <= 4.0 * row["lid_pressure_sem"] + 0.1, row
    dem = sorted((r for r in rows if r["engine"] != "edmd"), key=lambda r: r["kn"])
    drops = [r["lid_drop"] for r in dem]
    assert all(d > 0.0 for d in drops)
    assert all(a > b for a, b in zip(drops, drops[1:]))
