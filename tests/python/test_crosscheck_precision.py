"""Issue 21, item 2: dx to 5 % (sandswim.crosscheck.precision), many seeds at one F.

No engine runs: run files written here by hand, whose means and scatter are
known, are the input (under a second).  References: the means are the hand
means; the error bar is rung 5's rule (the larger of the SEMs over seeds and
over pooled strokes, swimmer.summarize), so the seeds' SEM of hand-chosen seed
means is exact; the seeds needed for 5 % follow from SEM ~ 1/sqrt(seeds).
"""

import math

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim.crosscheck import precision, read_csv  # noqa: E402

from test_crosscheck_limits import fake_run  # noqa: E402


def dx_run(folder, setting, seed, dx, columns=32):
    """fake_run's file with every used stroke's dx set to ``dx``."""
    path = fake_run(folder, setting, seed, 9000.0 + 10 * seed, columns=columns)
    lines = path.read_text().splitlines()
    head = [ln for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if not ln.startswith("#")]
    cols = body[0].split(",")
    i = cols.index("dx")
    rows = []
    for ln in body[1:]:
        v = ln.split(",")
        v[i] = repr(dx)
        rows.append(",".join(v))
    path.write_text("\n".join(head + [body[0]] + rows) + "\n")
    return path


@pytest.fixture()
def out(tmp_path):
    src = tmp_path / "runs"
    src.mkdir()
    edmd = [2.0, 2.2, 2.4, 2.6]          # mean 2.3, SEM over seeds 0.1291
    dem = [2.5, 2.6, 2.7, 2.8]           # mean 2.65, SEM 0.06455
    for s, (a, b) in enumerate(zip(edmd, dem), start=1):
        dx_run(src, "edmd_tc1e-05", s, a)
        dx_run(src, "dem_hard", s, b)
    dx_run(src, "dem_hard", 9, 99.0, columns=12)       # another scene: not taken
    dx_run(src, "dem_kn1e7", 1, 99.0)                  # not one of the settings
    o = tmp_path / "out"
    o.mkdir()
    return o, src, edmd, dem


def test_the_pooled_seeds_by_hand(out):
    o, src, edmd, dem = out
    copied = precision.collect(o, [src], 0.5)
    assert sorted(p.name for p in copied) == sorted(
        [f"edmd_tc1e-05_F0.5_s{s}.csv" for s in range(1, 5)]
        + [f"dem_hard_F0.5_s{s}.csv" for s in range(1, 5)])
    assert precision.collect(o, [src], 0.5) == []            # an existing copy is kept
    path, rows = precision.table(o, 0.5)
    by = {r["setting"]: r for r in rows}
    sem = lambda x: float(np.std(x, ddof=1) / math.sqrt(len(x)))   # noqa: E731
    e, d = by["edmd_tc1e-05"], by["dem_hard"]
    assert e["n_seeds"] == 4 and e["strokes_used"] == 20
    assert e["dx"] == pytest.approx(np.mean(edmd)) and e["dx_err"] == pytest.approx(sem(edmd))
    assert d["dx"] == pytest.approx(np.mean(dem)) and d["dx_err"] == pytest.approx(sem(dem))
    assert e["dx_rel_err"] == pytest.approx(sem(edmd) / np.mean(edmd))
    # the DEM against the EDMD reference, both error bars in quadrature
    assert d["reference"] == "edmd_tc1e-05" and math.isnan(e["dx_vs_ref"])
    assert d["dx_vs_ref"] == pytest.approx(np.mean(dem) / np.mean(edmd) - 1.0)
    assert d["dx_vs_ref_err"] == pytest.approx(math.hypot(
        sem(dem) / np.mean(edmd), np.mean(dem) * sem(edmd) / np.mean(edmd) ** 2))
    # 5 % of dx at the measured scatter: 4 (rel / 0.05)^2 seeds, rounded up
    assert e["seeds_for_target"] == math.ceil(4 * (sem(edmd) / np.mean(edmd) / 0.05) ** 2)
    assert len(read_csv(path)) == 2
    text = precision.markdown(rows)
    assert "| edmd_tc1e-05 | 4 | 20 |" in text and "ref" in text


def test_no_run_files_is_one_clear_error(tmp_path):
    with pytest.raises(ValueError, match="no run files at F = 0.5"):
        precision.rows(tmp_path, 0.5)
