"""The cross-check ladder, rung 4 (sandswim.crosscheck.drag): drag on a disk pulled
through the bed under the lid.

Each test states its claim.  The references: the hard-disk bed's geometry (no
overlaps, checked brute force), the drive's energy balance (its power is the drag
times the speed, a conservation law), and the other engine (the drag of the DEM and
of EDMD on the same bed are of the same order, within the scatter measured below).
"""

import math
import pathlib

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import beds  # noqa: E402
from sandswim.crosscheck import drag, read_csv, settled  # noqa: E402

# a small bed (12 x 8 sites, a disk of diameter 2.5) and schedule: about 4 s of CPU for
# the bed and the three runs on this VM
SMALL = drag.Spec(bed=settled.Spec(columns=12, layers=8, settle_chunk=2.5, settle_min_time=5.0),
                  diameter=2.5, resettle=2.0, relax=2.0, transient=0.5, window=3.0, blocks=6,
                  speeds=(0.5,))
ENGINES = ("edmd_tc0.001", "dem_medium", "dem_stiff")
RESULTS = pathlib.Path(__file__).resolve().parents[2] / "results" / "crosscheck"


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("drag")
    for engine in ENGINES:
        path, ran = drag.run_one(out, engine, 0.5, SMALL)
        assert ran and path.exists()
    drag.gather(out, ENGINES, SMALL)
    return out


def _rows(out):
    return {r["engine"]: r for r in read_csv(pathlib.Path(out) / "drag.csv")}


def test_bed_has_the_disk_and_no_overlaps(small):
    """The shared initial state: written by EDMD after settling around the held disk;
    no two disks overlap, every disk is between the floor and the lid (brute force),
    and the disk is the last atom, of the asked diameter, at rest."""
    bed = drag.read_bed(drag.bed_path(small))
    x, d = bed["positions"], bed["diameters"]
    # the bed tool's brute-force measure (periodic x): grain-grain, floor, lid
    worst = beds.overlaps(x, 0.5 * d, bed["box"][1] - bed["box"][0], bed["lid_height"])
    assert max(worst) < 1e-9, worst
    assert bed["ids"][-1] == bed["disk_id"] and bed["types"][-1] == 2
    assert d[-1] == SMALL.diameter and np.all(bed["velocities"][-1] == 0.0)
    assert int(np.sum(bed["types"] == 2)) == 1


def test_every_run_file_and_the_table_have_every_column(small):
    """One result file per run with every block column and one row per block; the
    gathered table has every column, one row per run, and the run's CPU seconds."""
    for engine in ENGINES:
        rows = read_csv(drag.run_path(small, engine, 0.5))
        assert len(rows) == SMALL.blocks
        assert list(rows[0]) == list(drag.BLOCK_COLUMNS)
        assert all(np.isfinite(r["force_x"]) and r["cpu"] > 0.0 for r in rows)
    table = read_csv(pathlib.Path(small) / "drag.csv")
    assert list(table[0]) == list(drag.TABLE_COLUMNS)
    assert sorted(r["engine"] for r in table) == sorted(ENGINES)
    assert all(r["cpu_run"] > 0.0 and r["cpu_per_time"] > 0.0 for r in table)


def test_the_disk_moves_at_its_speed(small):
    """Each block covers block/V in time and the disk moves V x that (EDMD: its
    unwrapped position from driven(), to 1e-9)."""
    for engine in ENGINES:
        c = drag.read_run(drag.run_path(small, engine, 0.5))
        span = c["t_end"] - c["t_start"]
        np.testing.assert_allclose(span, SMALL.block / 0.5, rtol=1e-3)
        np.testing.assert_allclose(c["x_end"] - c["x_start"], 0.5 * span, rtol=1e-9)


def test_edmd_power_is_the_drag_times_the_speed(small):
    """EDMD's drive does work -J.V on the grains (J: the disk's impulse): per block the
    power equals drag x V to round-off (the drive's energy balance)."""
    c = drag.read_run(drag.run_path(small, "edmd_tc0.001", 0.5))
    np.testing.assert_allclose(c["power"], -c["force_x"] * 0.5, rtol=1e-9)
    assert np.all(c["collisions"] > 0)


def test_drag_is_positive_and_of_the_same_order_in_both_engines(small):
    """The grains resist the disk in both engines (drag > 0 by more than 2 SEM), and
    the DEM's drag is EDMD's within a factor 2 (the other engine as reference).  The
    scatter measured on this bed, 3 d of travel in 6 blocks: EDMD 375 +- 75, medium
    340 +- 48, stiff 357 +- 150 (SEM 13 % to 42 %), DEM/EDMD 0.91 and 0.95, so a
    factor 2 is two to three combined SEMs."""
    rows = _rows(small)
    for r in rows.values():
        assert r["drag"] > 2.0 * r["drag_sem"] > 0.0
    ref = rows["edmd_tc0.001"]["drag"]
    for engine in ("dem_medium", "dem_stiff"):
        assert 0.5 < rows[engine]["drag"] / ref < 2.0


def test_finished_run_is_skipped(small):
    """A run whose file exists is not run again (the sweep's rule)."""
    path, ran = drag.run_one(small, "dem_medium", 0.5, SMALL)
    assert not ran and path == drag.run_path(small, "dem_medium", 0.5)


def test_committed_table_has_the_rung(small):
    """The committed table (docs/accuracy_cost.md, rung 4) has every engine at every
    speed of the default schedule, positive drags, and the CPU of the whole rung under
    15 minutes."""
    table = read_csv(RESULTS / "drag.csv")
    have = {(r["engine"], r["speed"]) for r in table}
    assert have == {(e, v) for e in drag.engines() for v in drag.SPEEDS}
    assert all(r["drag"] > 0.0 for r in table)
    assert sum(r["cpu_run"] for r in table) < 15 * 60
    assert math.isfinite(sum(r["drag_sem"] for r in table))
