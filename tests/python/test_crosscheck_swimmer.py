"""The cross-check ladder, rung 5 (sandswim.crosscheck.swimmer): the swimmer, DEM and EDMD.

Each test states its claim.  The references: hard-disk validity of the shared
initial state (brute force from the file), the EDMD energy balance (the
actuators' work booked per stroke by the stroke ledger must be the work the
engine's energy accounting booked: two independent sums of the same impulses),
the stroke row's own definition (W is the sum of the eight per-phase works),
and a hand computation of the gathered mean and SEM.  The sweep machinery
(one file per run, skip when it exists, nothing whole-looking after a kill)
is tested on the ``test`` profile: a 12 x 6 bed, D+ = 2, F = 2, three strokes
in both engines (about 10 s in all on this VM).
"""

import math
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import _model  # noqa: E402
from sandswim.crosscheck import read_csv, swimmer, write_csv  # noqa: E402

TEST = swimmer.PROFILES["test"]


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("swimmer")
    swimmer.sweep(out, TEST, workers=2, progress=False)
    return out


def test_swimmer_is_cut_into_a_hard_disk_bed(swept):
    """The shared initial state: no two disks overlap (brute force, periodic x), every disk
    is between the floor and the lid, the swimmer disks have the paper's D- = D+/2 and sit
    L0- = 2.5 D- apart, and the info file names them."""
    from sandswim import beds, datafile
    _, path = swimmer.bed_paths(swept, TEST, 1)
    system = datafile.read_data_file(path)
    info = beds.read_info(beds.info_path(path))
    lid = info["bed_lid_height"]
    x, d = np.asarray(system["positions"]), np.asarray(system["diameters"])
    width = system["box"][1] - system["box"][0]
    dx = x[:, None, :] - x[None, :, :]
    dx[..., 0] -= width * np.round(dx[..., 0] / width)
    gap = np.sqrt(np.sum(dx * dx, axis=-1)) - 0.5 * (d[:, None] + d[None, :])
    np.fill_diagonal(gap, np.inf)
    assert gap.min() > 0.0
    assert np.all(x[:, 1] - 0.5 * d > 0.0) and np.all(x[:, 1] + 0.5 * d < lid)
    ids = list(np.asarray(system["ids"], int))
    a, p = ids.index(int(info["swimmer_anterior"])), ids.index(int(info["swimmer_posterior"]))
    dminus, lminus, _ = swimmer.stroke_shape(TEST.dplus)
    assert d[p] == TEST.dplus and d[a] == pytest.approx(dminus) == 0.5 * TEST.dplus
    assert math.dist(x[a], x[p]) == pytest.approx(lminus) == pytest.approx(2.5 * dminus)
    assert list(np.asarray(system["types"])[[a, p]]) == [2, 2]


def test_both_engines_write_every_column(swept):
    """One runner, both engines: each run file holds one row per stroke with every column,
    finite dx, W and per-phase works, positive CPU, and the metadata of the run."""
    for setting in ("dem_medium", "edmd_tc0.001"):
        meta, cols = swimmer.read_run(swimmer.run_path(swept, setting, 2.0, 1))
        assert set(swimmer.ROW_COLUMNS) <= set(cols)
        assert list(cols["stroke"]) == [1.0, 2.0, 3.0]
        for c in ("dx", "dy", "W", "WA_A", "WP_D", "W_actuator", "lid_height", "cpu"):
            assert np.all(np.isfinite(cols[c])), c
        assert np.all(cols["cpu"] > 0.0)
        assert meta["setting"] == setting and meta["frequency"] == 2.0 and meta["seed"] == 1
        assert meta["sim_time"] == pytest.approx(3 * 4 * meta["period"])
        assert meta["period"] == pytest.approx(TEST.dplus / (4 * 2.0))
        if setting.startswith("edmd"):
            assert np.all(cols["events"] > 0)
            assert np.all((cols["tc_elastic"] >= 0) & (cols["tc_elastic"] <= cols["collisions"]))
        else:
            assert meta["dt"] <= 1.1e-4 and np.all(np.isnan(cols["events"]))


def test_w_is_the_sum_of_the_per_phase_works(swept):
    """The stroke row's definition (docs/fix_swimmer.rst): W = WA_A + .. + WP_D, in both
    engines, to round-off of the printed digits (the stroke file's %.10g: 1e-8 relative)."""
    for setting in ("dem_medium", "edmd_tc0.001"):
        _, cols = swimmer.read_run(swimmer.run_path(swept, setting, 2.0, 1))
        phases = sum(cols[f"W{d}_{p}"] for d in "AP" for p in "ABCD")
        np.testing.assert_allclose(cols["W"], phases, rtol=1e-8, atol=1e-6)


def test_edmd_strokes_book_the_work_of_the_energy_balance(swept):
    """Energy conservation: the sum over strokes of W_actuator (the stroke ledger) is the
    actuators' work of the engine's energy accounting, work_inflation + work_bond, booked
    impulse by impulse (the clock starts at t = 0 and the run ends on a stroke's end), to
    1e-9 relative; and the energy balance closes to 1e-9 of the initial energy."""
    meta, cols = swimmer.read_run(swimmer.run_path(swept, "edmd_tc0.001", 2.0, 1))
    booked = meta["work_inflation"] + meta["work_bond"]
    assert float(np.sum(cols["W_actuator"])) == pytest.approx(booked, rel=1e-9)
    assert abs(meta["energy_residual"]) <= 1e-9 * abs(meta["energy_initial"])


def test_a_finished_run_is_skipped(swept):
    """A sweep skips runs whose file exists: the files stay untouched, run_one reports
    ran=False."""
    paths = sorted(swimmer.folder(swept).glob("*.csv"))
    assert len(paths) == len(TEST.jobs())
    before = {p: p.stat().st_mtime_ns for p in paths}
    swimmer.sweep(swept, TEST, workers=2, progress=False)
    assert {p: p.stat().st_mtime_ns for p in paths} == before
    assert swimmer.run_one(swept, "dem_medium", 2.0, 1, 3, TEST) == (
        swimmer.run_path(swept, "dem_medium", 2.0, 1), False)


def test_a_killed_run_leaves_no_result_file(swept):
    """A run killed before its end leaves no file that the gather or a later sweep would
    take for a whole one (only its scratch folder under work/)."""
    name = swimmer.run_path(swept, "dem_medium", 0.125, 1)
    argv = [sys.executable, "-m", "sandswim.crosscheck", "swimmer-run", "--out", str(swept),
            "--profile", "test", "--setting", "dem_medium", "--frequency", "0.125",
            "--seed", "1", "--strokes", "2"]
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env=swimmer.child_environment())
    work = swimmer.folder(swept) / "work"
    deadline = time.time() + 30.0
    while time.time() < deadline and not any(work.glob("dem_medium_F0.125_s1.*")):
        time.sleep(0.05)
    time.sleep(0.5)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not name.exists()
    assert not [p for p in swimmer.folder(swept).glob("*F0.125*") if p.is_file()]
    assert all(m["frequency"] == 2.0 for m, _ in swimmer.gather_runs(swept))


def _fake_run(folder, seed, dx, w):
    rows = []
    for k, (a, b) in enumerate(zip(dx, w), start=1):
        r = dict.fromkeys(swimmer.ROW_COLUMNS, 0.0)
        r.update(stroke=k, dx=a, W=b, WA_A=b, cpu=1.0)
        rows.append([r[c] for c in swimmer.ROW_COLUMNS])
    meta = [f"setting dem_medium", "engine dem", f"frequency 0.5", f"seed {seed}", "lid on",
            "sim_time 10.0", "dt 0.0001", "n_disks 100"]
    write_csv(pathlib.Path(folder) / f"dem_medium_F0.5_s{seed}.csv", swimmer.ROW_COLUMNS,
              rows, meta)


def test_gather_mean_and_sem_by_hand(tmp_path):
    """The gathered mean +- SEM: stroke 1 dropped, each seed's mean over its strokes, then
    mean and SEM (std ddof 1 / sqrt n) over the seeds: here seeds' dx means 2, 3, 7 (mean 4,
    SEM sqrt(7)/sqrt(3)... = sqrt(((2-4)^2 + (3-4)^2 + (7-4)^2)/2/3) = sqrt(7/3))."""
    f = swimmer.folder(tmp_path)
    f.mkdir(parents=True)
    _fake_run(f, 1, [100.0, 1.0, 3.0], [9.0, 10.0, 20.0])
    _fake_run(f, 2, [-50.0, 3.0, 3.0], [9.0, 30.0, 30.0])
    _fake_run(f, 3, [0.0, 6.0, 8.0], [9.0, 50.0, 40.0])
    swimmer.gather(tmp_path)
    (row,) = read_csv(tmp_path / "swimmer.csv")
    assert row["dx"] == pytest.approx(4.0) and row["dx_sem"] == pytest.approx(math.sqrt(7 / 3))
    assert row["W"] == pytest.approx(30.0)
    assert row["W_sem"] == pytest.approx(math.sqrt(((15 - 30) ** 2 + 0 + 15 ** 2) / 2 / 3))
    pooled = np.array([1.0, 3.0, 3.0, 3.0, 6.0, 8.0])
    assert row["dx_sem_strokes"] == pytest.approx(pooled.std(ddof=1) / math.sqrt(6))
    assert row["dx_err"] == max(row["dx_sem"], row["dx_sem_strokes"])
    assert row["dx_stroke1"] == pytest.approx(50.0 / 3)
    assert row["strokes_used"] == 6 and row["seeds"] == "1 2 3"
    assert row["cpu_per_time"] == pytest.approx(9.0 / 30.0)
    (cost,) = read_csv(tmp_path / "cost.csv")
    assert cost["setting"] == "dem_medium" and cost["cpu_per_time"] == pytest.approx(0.3)


def test_bad_setting_is_refused_by_name():
    """Bad input: the error names the setting and the forms it can take."""
    with pytest.raises(ValueError, match="setting 'dem_rubber'.*dem_PRESET"):
        swimmer.setting_info("dem_rubber")
    with pytest.raises(ValueError, match="setting 'edmd_tcx'"):
        swimmer.setting_info("edmd_tcx")


def test_runs_in_progress_elsewhere_are_seen(tmp_path):
    """A restarted sweep does not start a run twice: a scratch folder NAME.PID of a live
    process (here this one) marks NAME as in progress; one of a dead process (a finished
    child's pid) does not."""
    work = swimmer.folder(tmp_path) / "work"
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (work / f"dem_medium_F2_s1.{os.getpid()}").mkdir(parents=True)
    (work / f"dem_medium_F2_s2.{dead.pid}").mkdir()
    (work / "dem_medium_F2_s3.err").write_text("")
    assert swimmer._live_runs(tmp_path) == {"dem_medium_F2_s1"}
    assert swimmer._live_runs(tmp_path, mine={os.getpid()}) == set()


def test_costmap_reference_errors_and_recommendation(tmp_path):
    """The cost map's arithmetic on a hand-made table: the reference at each F is the
    EDMD run with the smallest t_c there, rel_err = DEM/EDMD - 1 with the two error bars
    in quadrature, and the recommendation is the cheapest DEM setting within 5 % for dx
    and W at every F (here stiff: within 4 %, cheaper than hard; medium is 20 % off)."""
    from sandswim.crosscheck import costmap
    cols = swimmer.table_columns()

    def row(setting, f, dx, w, cpu):
        info = swimmer.setting_info(setting)
        r = dict.fromkeys(cols, 1.0)
        r.update(setting=setting, engine=info["engine"], preset=info["preset"] or "-",
                 dt_factor=info["dt_factor"], kn=info["kn"], dt=info["dt"], tc=info["tc"],
                 timescale=info["timescale"], frequency=f, lid="on", seeds="1 2 3",
                 dx=dx, W=w, cpu_per_time=cpu, tc_elastic_fraction=0.5,
                 events_per_disk_time=100.0)
        return [r[c] for c in cols]

    rows = []
    for f in (0.5, 2.0):
        rows += [row("edmd_tc0.001", f, 1.0, 90.0, 0.01), row("edmd_tc0.0001", f, 2.0, 100.0, 0.1),
                 row("dem_medium", f, 2.0, 80.0, 0.4), row("dem_stiff", f, 2.06, 96.0, 0.9),
                 row("dem_hard", f, 2.0, 99.0, 2.0)]
    write_csv(tmp_path / "swimmer.csv", cols, rows)
    write_csv(tmp_path / "cost.csv", ["setting", "lid", "cpu_per_time"], [])
    errs = {(e["setting"], e["frequency"], e["observable"]): e for e in costmap.errors(tmp_path)}
    e = errs[("dem_stiff", 0.5, "W")]
    assert e["reference"] == "edmd_tc0.0001" and e["rel_err"] == pytest.approx(-0.04)
    assert e["rel_err_sigma"] == pytest.approx(math.hypot(1.0 / 100, 96.0 / 100 ** 2))
    assert errs[("dem_medium", 2.0, "W")]["rel_err"] == pytest.approx(-0.2)
    best, info = costmap.recommend(list(errs.values()))
    assert best == "dem_stiff" and info["ratio"] == pytest.approx(9.0)
    # a setting must have been run at every F asked for: here only at 0.5 and 2
    assert costmap.recommend(list(errs.values()), frequencies=(0.125, 0.5, 2.0))[0] is None
    assert not info["kernel"]                     # no cost with the decks' kernel: stock costs
    # the decks' kernel's costs, where cost_granular_disk.csv has the setting at every F
    write_csv(tmp_path / costmap.NEW_COSTS, ["setting", "frequency", "cpu_per_time",
                                             "ref_cpu_per_time", "source"],
              [["dem_stiff", f, 0.3, 0.1, "x"] for f in (0.5, 2.0)]
              + [["dem_hard", 0.5, 0.05, 0.1, "x"]])
    kernel = costmap.errors(tmp_path)
    best, info = costmap.recommend(kernel)
    assert best == "dem_stiff" and info["kernel"] and info["ratio"] == pytest.approx(3.0)
    # and a setting run only beside the sweep (runs/limits) joins the map with its run's cost
    from sandswim.crosscheck import limits
    from test_crosscheck_limits import fake_run
    limits.runs_folder(tmp_path).mkdir(parents=True)
    for s in (1, 2, 3):
        fake_run(limits.runs_folder(tmp_path), "dem_kn1e7", s, 99.0 + 0.01 * s)
    got = {(e["setting"], e["observable"]): e for e in costmap.errors(tmp_path)
           if e["frequency"] == 0.5}
    assert got[("dem_kn1e7", "W")]["rel_err"] == pytest.approx((99.0 + 0.02 + 3) / 100 - 1)
    assert got[("dem_kn1e7", "W")]["cpu_kernel"] == pytest.approx(6.0 / 48.0)
