"""Issue 21's table of the two limits (sandswim.crosscheck.limits): DEM kn -> infinity
against EDMD t_c -> 0 at one F.

Each test states its claim.  No engine runs: the committed rung-5 table
(results/crosscheck/swimmer.csv) and run files written here by hand, whose means
are known, are the input (well under a second).
"""

import math
import pathlib

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim.crosscheck import limits, read_csv, swimmer, write_csv  # noqa: E402
from sandswim.paths import source_dir  # noqa: E402

COMMITTED = source_dir() / "results" / "crosscheck" / "swimmer.csv"


def fake_run(folder, setting, seed, w, columns=32, frequency=0.5):
    """A rung-5 run file of 6 strokes whose used strokes (2 to 6) have W = w + k and
    WA_A = 1, WP_C = 2 (so W_drag = 3), dx = 0.5."""
    info = swimmer.setting_info(setting)
    rows = []
    for k in range(6):
        r = {c: 0.0 for c in swimmer.ROW_COLUMNS}
        r.update(stroke=k + 1, W=(1e6 if k == 0 else w + k), WA_A=1.0, WP_C=2.0, dx=0.5,
                 cpu=1.0, lid_height=10.9, events=math.nan, collisions=math.nan,
                 tc_elastic=math.nan)
        rows.append([r[c] for c in swimmer.ROW_COLUMNS])
    meta = dict(setting=setting, engine=info["engine"], preset=info["preset"],
                dt_factor=info["dt_factor"], frequency=frequency, seed=seed, lid="on",
                dplus=4.0, columns=columns, layers=14, sim_time=48.0, dt=info["dt"], n_disks=421)
    path = pathlib.Path(folder) / (swimmer.run_name(setting, frequency, seed) + ".csv")
    write_csv(path, swimmer.ROW_COLUMNS, rows,
              [f"{k} {v!r}" if isinstance(v, float) else f"{k} {v}" for k, v in meta.items()])
    return path


@pytest.fixture()
def out(tmp_path):
    o = tmp_path / "out"
    o.mkdir()
    (o / "swimmer.csv").write_text(COMMITTED.read_text())
    src = tmp_path / "elsewhere"
    src.mkdir()
    fake_run(src, "dem_kn1e7", 1, 9000.0)
    fake_run(src, "dem_kn1e7", 2, 9100.0)
    fake_run(src, "dem_hard_dt2", 1, 1.0)              # a timestep point: not a limit
    fake_run(src, "dem_kn1e8", 1, 1.0, columns=12)     # another scene
    fake_run(src, "dem_hard", 1, 1.0)                  # in swimmer.csv already
    return o, src


def test_collect_takes_only_new_limit_points_of_the_scene(out):
    o, src = out
    copied = limits.collect(o, [src], 0.5)
    assert [p.name for p in copied] == ["dem_kn1e7_F0.5_s1.csv", "dem_kn1e7_F0.5_s2.csv"]
    assert limits.collect(o, [src], 0.5) == []          # an existing copy is kept


def test_table_rows_by_hand(out):
    """The new setting's numbers are the hand means (strokes 2 to 6: w + 3 per seed), the
    committed settings' are swimmer.csv's, W_drag = WA_A + WP_C with the error bars in
    quadrature, and each relative error is against the smallest EDMD t_c."""
    o, src = out
    limits.collect(o, [src], 0.5)
    path, rows = limits.table(o, 0.5)
    by = {r["setting"]: r for r in rows}
    new = by["dem_kn1e7"]
    assert new["W"] == pytest.approx(0.5 * (9003.0 + 9103.0))
    assert new["W_drag"] == pytest.approx(3.0) and new["source"] == "runs/limits"
    committed = {r["setting"]: r for r in read_csv(COMMITTED)
                 if r["frequency"] == 0.5 and r["lid"] == "on"}
    hard = by["dem_hard"]
    assert hard["W"] == committed["dem_hard"]["W"]
    assert hard["W_drag"] == pytest.approx(committed["dem_hard"]["WA_A"] +
                                           committed["dem_hard"]["WP_C"])
    assert hard["W_drag_err"] == pytest.approx(math.hypot(committed["dem_hard"]["WA_A_err"],
                                                          committed["dem_hard"]["WP_C_err"]))
    assert "dem_hard_dt2" not in by and "dem_medium_dt2" not in by
    ref = by["edmd_tc1e-05"]
    assert hard["reference"] == "edmd_tc1e-05" and ref["W_rel"] == 0.0
    assert hard["W_rel"] == pytest.approx(hard["W"] / ref["W"] - 1.0)
    assert math.isnan(ref["W_rel_err"]) and hard["W_rel_err"] > 0.0
    # DEM first, stiffest last; the written table has every row
    dem = [r["timescale"] for r in rows if r["engine"] == "dem"]
    assert dem == sorted(dem, reverse=True)
    assert len(read_csv(path)) == len(rows)


def test_the_default_profile_ends_with_the_stiffer_presets():
    """A rerun of rung 5's sweep runs kn1e7 and kn1e8: F = 0.5 first, then 0.125 and 2."""
    grid = swimmer.PROFILES["default"].grid
    assert grid[-2][:2] == (("dem_kn1e7", "dem_kn1e8"), (0.5,))
    assert grid[-1][:2] == (("dem_kn1e7", "dem_kn1e8"), (0.125, 2.0))
    assert tuple(grid[-2][2]) == swimmer.SEEDS and grid[-2][3] == 6


def test_figure(out, tmp_path):
    pytest.importorskip("matplotlib")
    o, src = out
    limits.collect(o, [src], 0.5)
    _, rows = limits.table(o, 0.5)
    path = limits.plot(rows, tmp_path / "f.png", 0.5)
    assert path.stat().st_size > 10000
    assert np.isfinite([r["W_drag"] for r in rows]).all()


def test_the_figure_of_every_frequency_has_a_row_per_table(out, tmp_path):
    """With --figure a folder, main also draws every F with a table in OUT on one
    figure (a row of four panels per F)."""
    pytest.importorskip("matplotlib")
    o, src = out
    fake_run(src, "dem_kn1e7", 1, 15000.0, frequency=2.0)
    figs = tmp_path / "figs"
    figs.mkdir()
    limits.main(o, 0.5, [src])
    text = limits.main(o, 2.0, [src], figs)
    assert (figs / "accuracy_cost_limits.png").stat().st_size > 10000, text
    assert (figs / "accuracy_cost_limits.pdf").exists()
    from matplotlib import pyplot as plt
    tables = {f: limits.rows(o, f) for f in (0.5, 2.0)}
    before = set(plt.get_fignums())
    limits.plot_frequencies(tables, tmp_path / "again.png")
    assert set(plt.get_fignums()) == before          # closed after saving


def test_the_slow_impact_cure_is_a_setting_of_its_own():
    """edmd_vcX (issue 21, item 3): EDMD with the TC model off and impacts slower than X
    elastic.  Its scene carries the EDMD key elastic_below and tc 0; it has no time
    scale, so the t_c series (tc_rows) and EDMD's interpolation leave it out, and the
    table names it."""
    info = swimmer.setting_info("edmd_vc0.01")
    assert info["elastic_below"] == 0.01 and info["tc"] == 0.0 and info["engine"] == "edmd"
    with pytest.raises(ValueError, match="edmd_vcX"):
        swimmer.setting_info("edmd_vc-1")
    scene = swimmer.scene_for(source_dir() / "examples" / "bulk" / "data.bulk", "edmd_vc0.01",
                              0.125, 2, source_dir() / "examples" / "bulk")
    text = scene.to_text()
    assert "elastic_below 0.01" in text and "\ntc 0" in "\n" + text
    rows = [dict(setting="edmd_tc1e-05", engine="edmd", timescale=1e-5, W=2.0, W_err=0.1),
            dict(setting="edmd_tc0.001", engine="edmd", timescale=1e-3, W=1.0, W_err=0.1),
            dict(setting="edmd_vc0.01", engine="edmd", timescale=0.0, W=9.0, W_err=0.1)]
    assert [r["setting"] for r in limits.tc_rows(rows)] == ["edmd_tc1e-05", "edmd_tc0.001"]
    assert [r["setting"] for r in limits.cure_rows(rows)] == ["edmd_vc0.01"]
    assert limits.edmd_at(rows, 1e-4)[0] == pytest.approx(1.5)


def test_a_run_the_engine_stops_is_one_line_and_no_file(tmp_path):
    """The slow-impact cure can fail (edmd_vc0.01 collapsed in one of three runs at
    F = 2); with no cure to speak of (1e-12) the engine's collapse watchdog stops the run
    within 0.01 time units.  swimmer-run says so in one line naming the run, writes no
    run file, and exits 1 (it printed a traceback before)."""
    import subprocess
    import sys
    from conftest import env_with_python
    proc = subprocess.run([sys.executable, "-m", "sandswim.crosscheck", "swimmer-run",
                           "--profile", "test", "--setting", "edmd_vc1e-12", "--frequency", "2",
                           "--seed", "1", "--strokes", "2", "--out", str(tmp_path), "--quiet"],
                          capture_output=True, text=True, env=env_with_python(), timeout=600)
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    assert ("swimmer-run: edmd_vc1e-12, F = 2, seed 1: the EDMD engine stopped the run, no "
            "run file written: collapse watchdog" in proc.stderr), proc.stderr
    assert not list(swimmer.folder(tmp_path).glob("edmd_vc1e-12_*.csv"))
