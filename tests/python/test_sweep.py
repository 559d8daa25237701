"""The sweep on Snakemake (issue 11): plan, resume, extension, skip, gather.

References: the stroke file's resume rule (``src/model/stroke_file.h``: a
resumed run neither repeats nor drops a stroke) and determinism of the EDMD
engine (a run extended from its checkpoint equals, in its first strokes, the
run that stopped there: the same stroke rows byte for byte).  The runs are
EDMD runs of the committed bulk bed (``examples/bulk/data.bulk``, D+ = 6)
at F = 2 (a stroke is 3 time units, about a second of CPU each).
"""

import json
import math
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

import pytest

from conftest import BUILD, SOURCE, env_with_python, place_bed

sweep = pytest.importorskip("sandswim.sweep")
pytest.importorskip("sandswim._edmd")

if shutil.which("snakemake") is None:
    pytest.skip("snakemake (Debian package) is not installed", allow_module_level=True)


def profile_file(tmp_path, strokes=2, frequencies=(2.0,), seeds=(1,), engines=None):
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p.update(name="tiny", dplus=[6], frequencies=list(frequencies), strokes=strokes,
             discard=0, seeds=list(seeds))
    p.pop("trace")
    p["cases"] = {"bulk": dict(p["cases"]["bulk"])}
    p["engines"] = {"edmd": {"tc": 0.001}, "lammps": {"preset": "medium"}}
    p["engines_default"] = engines or ["edmd"]
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(p))
    return path



def run_cli(args, **kw):
    return subprocess.run([sys.executable, "-m", "sandswim", "sweep", *args],
                          capture_output=True, text=True, env=env_with_python(), **kw)


def test_profiles_load_and_plan():
    for name in ("quick", "paper", "sizes"):
        p = sweep.load_profile(name)
        pts = sweep.points(p)
        # one run per case x engine x D+ x F x seed (each list narrowed by the
        # case's and the engine's own), each its own result file
        n = sum(len(sweep.grid_values(p, c, e, "dplus")) * len(sweep.grid_values(p, c, e, "seeds"))
                * len(sweep.grid_values(p, c, e, "frequencies"))
                for c in p["cases"] for e in p["engines_default"]
                if e in p["cases"][c].get("engines", p["engines"]))
        assert len(pts) == n == len({q.result for q in pts})
    quick = sweep.load_profile("quick")
    lammps = {(q.dplus, q.frequency) for q in sweep.points(quick, "bulk", ["lammps"])}
    assert lammps == {(4.0, f) for f in quick["engines"]["lammps"]["frequencies"]}
    # a second setting of one engine has its own folders; a case runs only its engines
    hard = sweep.points(quick, "bulk", ["lammps_hard"])
    assert {q.engine for q in hard} == {"lammps_hard"} and len(hard) == 2 * len(
        quick["engines"]["lammps_hard"]["frequencies"])
    assert not sweep.points(quick, "free_surface", ["edmd_converged"])
    assert sweep.engine_ranks(sweep.load_profile("paper"), "lammps_hard") == 16
    # the fast-deflation case shares the free surface's beds
    deflate = sweep.points(quick, "free_surface_deflate")[0]
    assert deflate.bed(quick).startswith("beds/free_surface_D4_seed")


@pytest.mark.parametrize("key, value, message", [
    ("strokes", 0, "strokes 0 must exceed discard"),
    ("frequencies", [0.1, -1], "frequencies -1 must be a finite number > 0"),
    ("engines", {"edmd": {"tc": 0.001}, "gromacs": {}}, "engines 'gromacs' is not an engine"),
    ("engines", {"lammps": {"preset": "jelly"}}, "engines.lammps.preset 'jelly' is not a preset"),
    ("engines", {"lammps": {"preset": "medium", "frequencies": [0.3]}},
     "engines.lammps.frequencies 0.3 is not in the profile's frequencies"),
    ("engines", {"edmd": {"tc": 0.001}, "edmd_again": {"tc": 1e-3}},
     "engines.edmd_again {'tc': 0.001} runs the same setting (edmd_tc0.001) as engines.edmd"),
    ("engines", {"lammps_": {"preset": "hard"}}, "engines 'lammps_' is not an engine"),
    ("engines_default", ["edmd", "lammps_soft"],
     "engines_default 'lammps_soft' is not an engine of the profile"),
    ("bed_engine", "edmdd", "bed_engine 'edmdd' is lammps (the bed tool settles"),
    ("frequencies_by_dplus", {"4": [0.3]},
     "frequencies_by_dplus.4 0.3 is not in the profile's frequencies"),
    ("trace", {"case": "bulk", "dplus": 4, "frequency": 0.125, "seed": 1, "from": "runs"},
     "trace.from 'runs' is 'run'"),
])
def test_bad_profile_names_key_and_value(tmp_path, key, value, message):
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p[key] = value
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(p))
    with pytest.raises(sweep.SweepError, match=re.escape(f"profile '{path}': {message}")):
        sweep.load_profile(path)
    proc = run_cli(["--profile", str(path), "--dry-run"])
    assert proc.returncode == 2 and message in proc.stderr


def test_unknown_profile_case_and_engine_are_refused():
    proc = run_cli(["--profile", "huge", "--dry-run"])
    assert proc.returncode == 2 and "profile 'huge'" in proc.stderr and "quick" in proc.stderr
    proc = run_cli(["--profile", "quick", "--case", "moon", "--dry-run"])
    assert proc.returncode == 2 and "--case 'moon'" in proc.stderr


def test_snakemake_runs_skips_and_extends(tmp_path):
    out = tmp_path / "out"
    place_bed(out)
    prof = profile_file(tmp_path, strokes=2)
    proc = run_cli(["--profile", str(prof), "--case", "bulk", "--out", str(out), "--cores", "1",
                    "--", "--quiet"], timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    point = sweep.points(sweep.load_profile(prof))[0]
    result = out / point.result
    meta, rows = sweep.read_result(result, point)
    assert [r["stroke"] for r in rows] == [1.0, 2.0]
    assert result.read_text().splitlines()[-1].startswith("# complete: 2 rows, sha256 ")
    assert meta["engine"] == "edmd" and float(meta["cpu_seconds"]) > 0
    # the void area (sandswim.packing on the dumps) is a finite area, below the
    # region it is counted in (an annulus of D+/2 around each disk: 2 x 3 pi (D+/2)^2)
    assert all(0.0 <= r["void"] < 6 * math.pi * 9 for r in rows)
    # the bed's top: the lid starts on the bed's surface (bed info) and a stroke at
    # F = 2 lifts it a few per cent (the quick sweep: under 6 % at D+ = 4 and 6)
    from sandswim import beds
    surface = beds.read_info(beds.info_path(out / "beds/bulk_D6_seed1.data"))["bed_surface"]
    assert all(abs(r["top"] - surface) < 0.1 * surface for r in rows)
    from sandswim.crosscheck import read_csv
    table = read_csv(out / "tables/bulk.csv")          # a table (read_result reads results)
    assert len(table) == 1 and table[0]["strokes"] == 2.0
    # the gathered mean is the mean of the result rows (strokes 1..2, discard 0)
    assert table[0]["W"] == pytest.approx(sum(r["W"] for r in rows) / 2, rel=1e-12)

    # refresh derives the result again from the run folder: the same file
    before = result.read_text()
    assert sweep.refresh(sweep.load_profile(prof), out) == [result]
    assert result.read_text() == before

    # a second sweep does nothing: every target exists
    mtime = result.stat().st_mtime_ns
    proc = run_cli(["--profile", str(prof), "--case", "bulk", "--out", str(out), "--cores", "1"],
                   timeout=600)
    assert proc.returncode == 0 and result.stat().st_mtime_ns == mtime
    assert "Nothing to be done" in proc.stdout + proc.stderr

    # extended to 3 strokes: resumed from the checkpoint, strokes 1 and 2 kept (not rerun)
    prof3 = profile_file(tmp_path, strokes=3)
    proc = run_cli(["--profile", str(prof3), "--case", "bulk", "--out", str(out), "--cores", "1"],
                   timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    meta3, rows3 = sweep.read_result(result)
    assert [r["stroke"] for r in rows3] == [1.0, 2.0, 3.0]
    assert rows3[:2] == rows               # the same strokes, bit for bit (%.17g text)
    text = (out / point.dir / "strokes.edmd").read_text()
    assert "# restart after stroke 2" in text

    # the figures come from the gathered table alone
    proc = run_cli(["figures", "--profile", str(prof3), "--out", str(out),
                    "--to", str(tmp_path / "figs")], timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    for name in ("velocity", "efficiency", "work", "drift", "void"):
        for fmt in ("png", "pdf"):
            assert (tmp_path / "figs" / f"sweep_bulk_{name}.{fmt}").stat().st_size > 1000


def test_killed_run_leaves_no_result_and_resumes(tmp_path):
    out = tmp_path / "out"
    place_bed(out)
    prof = profile_file(tmp_path, strokes=4)
    profile = sweep.load_profile(prof)
    point = sweep.points(profile)[0]
    argv = [sys.executable, "-m", "sandswim.sweep", "point", "--profile", str(prof),
            "--case", "bulk", "--engine-setting", point.engine, "--dplus", "6",
            "--frequency", "2", "--seed", "1", "--out", str(out), "--quiet"]
    child = subprocess.Popen(argv, env=env_with_python(), start_new_session=True)
    strokes_file = out / point.dir / "strokes.edmd"
    deadline = time.time() + 300
    while time.time() < deadline:          # kill after the first stroke's checkpoint
        if strokes_file.exists() and sweep._completed(strokes_file) >= 1 \
                and (out / point.dir / "restart.edmd").exists():
            break
        time.sleep(0.2)
    os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    assert not (out / point.result).exists()     # nothing that could be taken for whole
    assert not list((out / point.dir).glob("result.csv*"))
    proc = subprocess.run(argv, env=env_with_python(), capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    meta, rows = sweep.read_result(out / point.result)
    assert [r["stroke"] for r in rows] == [1.0, 2.0, 3.0, 4.0]   # none repeated, none dropped


def test_gather_marks_missing_runs_partial(tmp_path):
    prof = profile_file(tmp_path, strokes=2, frequencies=(2.0, 1.0))
    profile = sweep.load_profile(prof)
    with pytest.raises(sweep.SweepError, match="2 runs of case bulk have no result yet"):
        sweep.gather(profile, tmp_path)
    paths = sweep.gather(profile, tmp_path, allow_missing=True)
    assert paths["bulk"].name == "bulk.partial.csv"
    assert "PARTIAL: 2 runs missing" in paths["bulk"].read_text()


def test_launcher_script_runs_the_package():
    launcher = BUILD / "sandswim"
    if not launcher.exists():
        pytest.skip("build/sandswim is made by CMake")
    proc = subprocess.run([str(launcher), "sweep", "--profile", "quick", "--case", "bulk",
                           "--dry-run", "--out", "/tmp/sandswim-dry-run-test"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "result.csv" in proc.stdout


def test_free_surface_snapshot_and_drift(tmp_path):
    """Figure 5 from a free-surface run and its fast-deflation twin (sharing one bed)."""
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p.update(name="tiny_free", dplus=[6], frequencies=[2.0], strokes=1, discard=0, seeds=[1])
    p.pop("trace")
    for c in ("free_surface", "free_surface_deflate"):
        p["cases"][c].update(dplus=[6], frequencies=[2.0], engines=["edmd"])
    del p["cases"]["bulk"]
    p["engines"] = {"edmd": {"tc": 0.001}}
    p["engines_default"] = ["edmd"]
    prof = tmp_path / "free.json"
    prof.write_text(json.dumps(p))
    out = tmp_path / "out"
    (out / "beds").mkdir(parents=True)
    for ext in ("", ".lmp"):
        shutil.copy(SOURCE / "examples/free_surface" / f"data.free_surface{ext}",
                    out / "beds" / f"free_surface_D6_seed1.data{ext}")
    proc = run_cli(["--profile", str(prof), "--out", str(out), "--cores", "2", "--", "--quiet"],
                   timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    profile = sweep.load_profile(prof)
    normal, fast = (sweep.read_result(out / q.result)[1][0] for q in sweep.points(profile))
    # the fast-deflation run is another stroke (deflate 0.25 T), from the same bed
    assert normal["W"] != fast["W"]
    assert all(math.isfinite(r["dy"]) for r in (normal, fast))
    proc = run_cli(["figures", "--profile", str(prof), "--out", str(out),
                    "--to", str(tmp_path / "figs")], timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "figs" / "sweep_free_surface_snapshot.png").stat().st_size > 5000


@pytest.mark.parametrize("engine", ["edmd_tc0.001", "lammps_medium"])
def test_power_trace_adds_up_to_the_stroke_work(tmp_path, engine):
    """Figure 4's windows: their work sums to the stroke file's per-disk work of
    the same stroke (reference: the engine's one work tally; the windows only
    cut it in time, so the sums agree to rounding, 1e-9 relative)."""
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p.update(name="tiny_trace", dplus=[6], frequencies=[2.0], seeds=[1])
    p["cases"] = {"bulk": dict(p["cases"]["bulk"])}
    p["engines"] = {"edmd": {"tc": 0.001}, "lammps": {"preset": "medium"}}
    p["engines_default"] = ["edmd", "lammps"]
    p["trace"] = {"case": "bulk", "dplus": 6, "frequency": 2.0, "seed": 1, "warm": 1,
                  "samples": 5}
    prof = tmp_path / "trace.json"
    prof.write_text(json.dumps(p))
    out = tmp_path / "out"
    place_bed(out)
    proc = run_cli(["trace", "--profile", str(prof), "--engine-setting", engine,
                    "--out", str(out)], timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    from sandswim.crosscheck import read_csv
    from sandswim.strokes import read_strokes
    from sandswim.sweep import trace
    path = out / trace.trace_file(sweep.load_profile(prof), engine)
    rows = read_csv(path)
    assert len(rows) == 20 and [r["phase"] for r in rows[::5]] == [1, 2, 3, 4]
    folder = path.with_suffix("")
    s = read_strokes(folder / ("strokes.edmd" if engine.startswith("edmd") else "strokes.txt"))
    k = list(s["stroke"]).index(2)
    for disk, key in (("A", "P_A"), ("P", "P_P")):
        want = sum(s[f"W{disk}_{ph}"][k] for ph in "ABCD")
        got = sum(r[key] * (r["t1"] - r["t0"]) for r in rows)
        assert got == pytest.approx(want, rel=1e-9, abs=1e-9 * abs(s["W"][k]))
    written = trace.plot({engine: path}, tmp_path / "figs")
    assert written[0].stat().st_size > 5000


def test_claims_on_a_table_with_known_answers(tmp_path):
    """The claims' tests on a table made from a formula whose answers are known:
    dx = 0.5 D+/(1 + (F/2)^2) (so V = dx F/D+ is linear at low F, peaks at F = 2),
    W = S (1 + 0.02/F + 0.3 F) (a minimum at F = sqrt(0.02/0.3) = 0.26, a finite
    limit), SEM 1 % (reference: the formula)."""
    from sandswim.crosscheck import write_csv
    from sandswim.sweep import claims
    fs = [0.0125, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0]
    header = ["engine", "dplus", "F", "period"]
    for o in sweep.OBSERVABLES:
        header += [o, f"{o}_sem"]
    rows = []
    for d in (4.0, 6.0):
        s = math.pi * d * d / 4
        for f in fs:
            dx = 0.5 * d / (1 + (f / 2) ** 2)
            w = s * (1 + 0.02 / f + 0.3 * f)
            v = dx * f / d
            vals = {"dx": dx, "W": w, "V": v, "E": s * dx / w, "WP_A": 0.1 * s, "WP_B": -0.05 * s,
                    "dy": 0.0, "void": s * 0.1 * f * f}
            row = ["edmd_tc0.001", d, f, d / (4 * f)]
            for o in sweep.OBSERVABLES:
                x = vals.get(o, 1.0)
                row += [x, abs(x) * 0.01]
            rows.append(row)
    path = tmp_path / "bulk.csv"
    write_csv(path, header, rows)
    got = {(c, src.split("D+ = ")[1][:1]): (num, verdict) for c, num, verdict, src in
           claims.claims({"bulk": path})}
    assert got[("V is linear in F at low F (slope of log V on log F is 1)", "4")][1] == "agrees"
    assert got[("V has a maximum, then falls", "4")][1] == "agrees"
    assert "F = 2 " in got[("V has a maximum, then falls", "4")][0]
    assert got[("W has a minimum at a low, non-zero F (below the work's peak)", "4")][1] == "agrees"
    assert "F = 0.25" in got[("W has a minimum at a low, non-zero F (below the work's peak)", "4")][0]
    assert got[("E has its maximum at a lower F than V, in the no-slip regime", "6")][1] == "agrees"
    assert got[("The void around the swimmer grows as V falls", "4")][1] == "agrees"
    assert got[("dx ∝ D+ across sizes", "4")][1] == "agrees"
    assert got[("W ∝ S across sizes", "4")][1] == "agrees"
    # a curve without a maximum is not taken for one
    flat = [r[:] for r in rows]
    for r in flat:
        r[header.index("V")] = r[header.index("F")]      # V = F: no maximum
    write_csv(path, header, flat)
    got = {c: verdict for c, num, verdict, src in claims.claims({"bulk": path})}
    assert got["V has a maximum, then falls"].startswith("not reached")
    # a grid that starts at F = 0.1 cannot show the quasi-static end: not tested
    write_csv(path, header, [r for r in rows if r[header.index("F")] >= 0.1])
    got = {c: verdict for c, num, verdict, src in claims.claims({"bulk": path})}
    assert got["W has a finite quasi-static limit"].startswith("not tested")
    assert got["W has a minimum at a low, non-zero F (below the work's peak)"].startswith(
        "not tested")


def _table(path, fs, d, values, engine="edmd_tc0.001", sem=0.01, seeds=None):
    """A sweep table with the observables from ``values(f)`` and a SEM of
    ``sem`` of each value (1 %); ``seeds``: a seeds column."""
    from sandswim.crosscheck import write_csv
    header = ["engine", "dplus", "F", "period"] + (["seeds"] if seeds else [])
    for o in sweep.OBSERVABLES:
        header += [o, f"{o}_sem"]
    rows = []
    for f in fs:
        vals = values(f)
        row = [engine, d, f, d / (4 * f)] + ([seeds] if seeds else [])
        for o in sweep.OBSERVABLES:
            x = vals.get(o, 1.0)
            row += [x, abs(x) * sem]
        rows.append(row)
    write_csv(path, header, rows)
    return path


def test_drag_claim_tells_a_constant_drag_from_a_velocity_dependent_one(tmp_path):
    """Reference: the no-slip argument of claims.py. The dragged disk moves about
    the same distance each stroke at a speed ~ F, so a drag independent of velocity
    gives dragging works independent of F (slope 0), and a drag ~ v^0.3 a slope 0.3."""
    from sandswim.sweep import claims
    fs = [0.0125, 0.025, 0.05, 0.1, 0.5, 2.0]
    name = "Drag does not depend on velocity (the dragged disks' work, A and C, against F)"

    def verdict(law):
        path = _table(tmp_path / "bulk.csv", fs, 4.0,
                      lambda f: {"V": f / (1 + f * f), "dx": 2.0, "W": 10.0 + f,
                                 "WA_A": law(f), "WP_C": law(f)})
        got = {c: (num, v) for c, num, v, src in claims.claims({"bulk": path})}
        return got[name]

    def slope(num):
        return float(re.search(r"slope of log W_drag on log F (\S+) ± ", num).group(1))

    num, v = verdict(lambda f: 50.0)
    assert v == "agrees" and abs(slope(num)) < 1e-9
    num, v = verdict(lambda f: 50.0 * f ** 0.3)
    assert v == "differs" and slope(num) == pytest.approx(0.3, rel=1e-3)


def test_trace_claim_measures_the_inflating_power_ramp(tmp_path):
    """Reference: a disk inflating at a constant rate against a constant pressure
    spends p (pi/2) D dD/dt, a line from D- to D+ (end/start = D+/D- = 2);
    a rectangular profile (constant power) has no slope."""
    from sandswim.crosscheck import write_csv
    from sandswim.sweep import claims, trace
    n, period = 20, 1.0

    def write(power):
        rows = []
        for k in range(4 * n):
            t0, t1 = k * period / n, (k + 1) * period / n
            phase = k // n + 1
            tau = (0.5 * (t0 + t1)) / period - (phase - 1)
            pa = power(tau) if phase == 2 else 1.0
            pp = power(tau) if phase == 4 else 1.0
            rows.append([t0, t1, phase, pa, pp, 0.0, 0.0])
        path = tmp_path / "bulk_edmd_tc0.001_D4_F0.125_seed1.csv"
        write_csv(path, trace.COLUMNS, rows)
        return {c + " " + src: (num, v) for c, num, v, src in
                claims.trace_claims({"edmd_tc0.001": path})}

    got = write(lambda tau: 10.0 * (1.0 + tau))
    assert len(got) == 2
    for num, v in got.values():
        assert v == "agrees" and "end/start 2 " in num
    rng = __import__("numpy").random.default_rng(1)
    got = write(lambda tau: 10.0 + rng.normal(0.0, 0.5))
    assert all(v == "differs" for num, v in got.values())


def test_free_surface_claim_and_page_block(tmp_path):
    """The fast-deflation claim compares dy of the two free-surface tables F by F;
    the page's claims block is rewritten in place, the rest of the page kept."""
    from sandswim.sweep import claims
    fs = [0.05, 0.125]
    normal = _table(tmp_path / "free_surface.csv", fs, 4.0, lambda f: {"dy": 0.0})
    down = _table(tmp_path / "free_surface_deflate.csv", fs, 4.0, lambda f: {"dy": -1.0})
    rows = claims.free_surface_claims({"free_surface": normal, "free_surface_deflate": down})
    assert [r[2] for r in rows] == ["agrees"] and "F = 0.125: -1 ± " in rows[0][1]
    # no shift is "not resolved", not "differs"; a shift up is "differs"
    # (the paper's claim is a downward shift, fast against normal)
    rising = _table(tmp_path / "rising.csv", fs, 4.0, lambda f: {"dy": 0.5})
    same = claims.free_surface_claims({"free_surface": rising, "free_surface_deflate": rising})
    assert same[0][2].startswith("not resolved: within 2 error bars")
    up = _table(tmp_path / "up.csv", fs, 4.0, lambda f: {"dy": 1.5})
    assert claims.free_surface_claims({"free_surface": rising, "free_surface_deflate": up}
                                      )[0][2] == "differs: steers up at F = 0.05, 0.125"
    half = _table(tmp_path / "half.csv", fs, 4.0, lambda f: {"dy": 0.5 - (f > 0.1)})
    assert claims.free_surface_claims({"free_surface": rising, "free_surface_deflate": half}
                                      )[0][2].startswith("partly: down at F = 0.125")
    # -0.5 +- 0.5 from 3 seeds: 2 error bars at 4 times the seeds, (2 * 0.5 / 0.5)^2 * 3
    a = _table(tmp_path / "a.csv", fs, 4.0, lambda f: {"dy": 1.0}, sem=0.4, seeds=3)
    b = _table(tmp_path / "b.csv", fs, 4.0, lambda f: {"dy": 0.5}, sem=0.6, seeds=3)
    assert claims.free_surface_claims({"free_surface": a, "free_surface_deflate": b})[0][2] \
        == "not resolved: within 2 error bars of no shift at every F (2 error bars exclude " \
        "a downward shift beyond 1.50 at F = 0.05; 1.50 at F = 0.125 a stroke; the largest would " \
        "stand at 2 error bars with about 12 seeds a case, 3 ran)"
    # one F down, one up: both named; no F in common: not tested
    mixed = _table(tmp_path / "mixed.csv", fs, 4.0,
                   lambda f: {"dy": 0.5 + (1 if f > 0.1 else -1)})
    assert claims.free_surface_claims({"free_surface": rising, "free_surface_deflate": mixed}
                                      )[0][2] == "differs: steers up at F = 0.125, down at F = 0.05"
    other = _table(tmp_path / "other.csv", [0.5], 4.0, lambda f: {"dy": 0.5})
    assert claims.free_surface_claims({"free_surface": rising, "free_surface_deflate": other}
                                      )[0][1:3] == ("the two tables share no F", "not tested")
    page = tmp_path / "results.md"
    page.write_text("# head\n<!-- claims: quick -->\nold\n<!-- /claims -->\ntail\n")
    text = claims.markdown(rows, [], "cmd")
    claims.write_page(page, "quick", text)
    assert claims.page_block(page, "quick") == text
    assert page.read_text().startswith("# head\n") and page.read_text().endswith("tail\n")
    with pytest.raises(sweep.SweepError, match="no '<!-- claims: paper -->'"):
        claims.write_page(page, "paper", text)


def test_cpu_of_a_killed_session_is_counted_as_lost(tmp_path):
    """A session killed with its engine leaves its engine log and no CPU line:
    the run's CPU is then a lower bound and the result says how many are lost."""
    (tmp_path / "engine.20261221-150000.log").write_text("")
    (tmp_path / "engine.20261221-160000.log").write_text("")
    (tmp_path / "cpu_seconds.txt").write_text("20261221-160000 12.5 13.0 rc 0\n")
    assert sweep.cpu_seconds(tmp_path) == (12.5, 1)
    (tmp_path / "cpu_seconds.txt").write_text("20261221-150000 2.0 2.1 rc 1\n"
                                              "20261221-160000 12.5 13.0 rc 0\n")
    assert sweep.cpu_seconds(tmp_path) == (12.5, 0)     # a failed session is not work done


def test_the_trace_from_a_runs_thermo_sums_to_its_strokes_work(tmp_path, monkeypatch):
    """Figure 3 from the run's own thermo rows (trace ``"from": "run"``): the
    windows' power times their length sums, over the kept strokes, to the
    stroke file's W (reference: the ledger's identity, W = both disks' work over
    the stroke; tolerance 1e-9 relative, the round-off of differences of
    cumulative works), one row per window, SEMs over the kept strokes."""
    import numpy as np
    from sandswim import edmd
    from sandswim.strokes import read_strokes
    from sandswim.sweep import trace
    monkeypatch.chdir(tmp_path)
    bed = edmd.lattice_bed(columns=24, layers=10, swimmer=True, dplus=4.0, seed=5)
    period, samples = 2.0, 5
    sim = edmd.from_arrays(bed, gravity=1.0, lid=True, swimmer=True, anterior=1, posterior=2,
                           dplus=4.0, period=period, temperature=0.1, seed=5,
                           thermo="thermo.edmd", thermo_every=period / samples,
                           strokes="strokes.edmd")
    sim.run(3 * 4 * period)
    del sim
    w = read_strokes(tmp_path / "strokes.edmd")["W"]
    dt = period / samples
    rows, n = trace.from_thermo(tmp_path / "thermo.edmd", period, samples, discard=1)
    assert n == 2 and len(rows) == 4 * samples
    assert [r[2] for r in rows] == [1] * samples + [2] * samples + [3] * samples + [4] * samples
    assert sum((r[3] + r[4]) * dt for r in rows) == pytest.approx(np.mean(w[1:3]), rel=1e-9)
    assert all(r[-1] == 2 and np.isfinite(r[7]) for r in rows)
    last, n = trace.from_thermo(tmp_path / "thermo.edmd", period, samples, discard=2)
    assert n == 1 and sum((r[3] + r[4]) * dt for r in last) == pytest.approx(w[2], rel=1e-9)
    with pytest.raises(ValueError, match="no whole stroke after the first 3"):
        trace.from_thermo(tmp_path / "thermo.edmd", period, samples, discard=3)
