"""The results page against its committed tables (issue 11).

* One point of the quick profile, rerun from its committed bed, lands inside
  the committed table's error bar.  Reference: the table itself (mean +- SEM
  over the two seeds of ``results/sweep/quick``).  The rerun is seed 1, and
  both engines are deterministic for a given build (EDMD by construction,
  serial LAMMPS by its fixed order of operations), so its mean is the
  committed seed 1's: with two seeds each seed's mean lies exactly one SEM
  from their mean.  The tolerance is 2 SEM, the page's error bar at 2 sigma:
  a change to the engines or the analysis that moves a point by more than
  its seed-to-seed scatter fails here.
* The claims blocks of ``docs/results.md`` (the quick, sizes and paper_subset profiles)
  are what ``sandswim sweep claims`` computes from the committed tables and
  traces now: the page cannot drift from its numbers.
"""

import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE, env_with_python

sweep = pytest.importorskip("sandswim.sweep")
pytest.importorskip("sandswim._edmd")

RESULTS = SOURCE / "results" / "sweep" / "quick"
PAGE = SOURCE / "docs" / "results.md"
# cheap points: a stroke is D+/F = 2 (EDMD) and 1 (LAMMPS) time units
POINTS = [("edmd_tc0.001", 4.0, 2.0), ("lammps_medium", 4.0, 4.0)]
CHECKED = ("dx", "W", "void", "top")


def _table_row(engine, dplus, freq):
    from sandswim.crosscheck import read_csv
    for r in read_csv(RESULTS / "tables" / "bulk.csv"):
        if r["engine"] == engine and r["dplus"] == dplus and r["F"] == freq:
            return r
    raise AssertionError(f"no row {engine} D+ {dplus} F {freq} in the committed table")


@pytest.mark.parametrize("engine, dplus, freq", POINTS)
def test_committed_point_reruns_inside_its_error_bar(tmp_path, engine, dplus, freq):
    profile = sweep.load_profile("quick")
    point = sweep.Point("bulk", engine, dplus, freq, 1)
    out = tmp_path / "out"
    bed = out / point.bed(profile)
    bed.parent.mkdir(parents=True)
    for ext in ("", ".lmp"):
        shutil.copy(RESULTS / (point.bed(profile) + ext), str(bed) + ext)
    proc = subprocess.run([sys.executable, "-m", "sandswim.sweep", "point", "--profile", "quick",
                           "--case", "bulk", "--engine-setting", engine, "--dplus", str(dplus),
                           "--frequency", str(freq), "--seed", "1", "--out", str(out),
                           "--quiet"], capture_output=True, text=True, env=env_with_python(),
                          timeout=900)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    meta, rows = sweep.read_result(out / point.result)
    rows = rows[int(profile["discard"]):]
    want = _table_row(engine, dplus, freq)
    assert want["seeds"] == 2 and want["sem_over"] == "seeds"
    for key in CHECKED:
        got = sum(r[key] for r in rows) / len(rows)
        bar = 2.0 * want[f"{key}_sem"]
        assert abs(got - want[key]) <= bar, (
            f"{engine} D+ {dplus:g} F {freq:g} {key}: rerun {got:.6g}, committed "
            f"{want[key]:.6g} +- {want[key + '_sem']:.3g} (2 SEM {bar:.3g})")


@pytest.mark.parametrize("name", ["quick", "sizes", "paper_subset", "deep_surface"])
def test_results_page_claims_are_the_committed_tables_claims(name):
    from sandswim.sweep import claims
    profile = sweep.load_profile(name)
    text = claims.block(profile, RESULTS.parent / name,
                        f"python3 -m sandswim sweep claims --profile {name} "
                        f"--out results/sweep/{name}")
    block = claims.page_block(PAGE, name)
    assert block is not None, f"{PAGE} has no claims block for the {name} profile"
    assert block == text, ("docs/results.md's claims differ from the committed tables': "
                           f"rerun `build/sandswim sweep claims --profile {name} --out "
                           f"results/sweep/{name} --page docs/results.md`")
