"""Nothing silent, nothing lost in the sweep (issue 19): each class of mistake
has its test here, and none runs an engine.

* Class 2, a corrupted result becomes a published number: every reader of
  ``result.csv`` goes through ``read_result``, which refuses a result that is
  cut, empty, binary, not a result, not finite, changed after it was sealed,
  or another run's, by name; ``gather`` refuses it (or counts it missing and
  says why); the sweep sets it aside so that Snakemake runs it again.  The
  committed results (written before the seal) still pass.
* Class 4, a hostile or mistaken profile planned without a word: the
  profile's schema refuses each example of the issue, in every verb, naming
  the key and the value; a sweep above the cost limit is refused without a
  terminal unless ``--yes``, and ``sweep size`` warns.
* Class 5, tracebacks: a profile whose top level is a list, a results folder
  that cannot be written, each one line and no traceback.
* The claims table: a point without an error bar (one seed, one kept stroke)
  gives "not enough seeds", not a verdict.

Reference: the rules themselves (no tolerance); the committed results under
``results/sweep/paper_subset`` as the whole results.
"""

import copy
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE, env_with_python

sweep = pytest.importorskip("sandswim.sweep")
pytest.importorskip("sandswim._edmd")

COMMITTED = SOURCE / "results" / "sweep" / "paper_subset"
POINTS = [sweep.Point("bulk", "edmd_tc0.001", 20.0, 4.0, s) for s in (1, 2)]


def run_cli(args, **kw):
    return subprocess.run([sys.executable, "-m", "sandswim", "sweep", *args],
                          capture_output=True, text=True, env=env_with_python(), timeout=300,
                          **kw)


def small_profile(tmp_path, **changes):
    """paper_subset narrowed to the two committed runs D+ = 20, F = 4 (seeds 1, 2)."""
    p = json.loads((sweep.PROFILES / "paper_subset.json").read_text())
    p.update(name="two", dplus=[20], frequencies=[4.0], engines={"edmd": {"tc": 0.001}},
             engines_default=["edmd"])
    for key in ("frequencies_by_dplus", "trace"):
        p.pop(key)
    p.update(changes)
    path = tmp_path / "two.json"
    path.write_text(json.dumps(p))
    return path


def place_results(out):
    for point in POINTS:
        target = out / point.result
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(COMMITTED / point.result, target)
    return [out / p.result for p in POINTS]


# ---- class 2: one reader, a whole and finite result ----------------------------------

def test_every_committed_result_passes_the_reader():
    """The results written before the seal are whole: they pass unchanged."""
    found = list(COMMITTED.glob("runs/*/*/D*/F*/seed*/result.csv"))
    assert found, "no committed results under results/sweep/paper_subset"
    for f in found:
        case, setting, d, fq, seed = f.relative_to(COMMITTED).parts[1:6]
        point = sweep.Point(case, setting, float(d[1:]), float(fq[1:]), int(seed[4:]))
        meta, rows = sweep.read_result(f, point)
        assert len(rows) == int(meta["strokes"]) and meta["setting"] == setting


def _damaged(text):
    lines = text.splitlines(True)
    sealed = sweep.seal(text)
    row = next(i for i, ln in enumerate(lines) if not ln.startswith("#")) + 1
    w = lines[row].split(",")[3]
    return {
        "last row cut at its newline": ("".join(lines[:-1]), "holds 4 stroke rows where its "
                                        "'# strokes' line says 5"),
        "last row cut inside": (text[:-60], "ends inside a line (cut short"),
        "empty": ("", "is empty"),
        "garbage": ("stroke,dx\n1,2\n", "is not a sweep result"),
        "binary": ("\0\1\2\3", "is a binary file"),
        "rows but no strokes line": (text.replace("# strokes 5\n", ""),
                                     "has no '# strokes' line"),
        "no period": (text.replace("# period 1.25\n", ""), "has no '# period' line"),
        "a NaN work": (text.replace(f",{w},", ",nan,", 1), "row 1, column W is nan"),
        "a middle row dropped": ("".join(lines[:row + 1] + lines[row + 2:]),
                                 "holds 4 stroke rows"),
        "two rows swapped": ("".join(lines[:row + 1] + [lines[row + 2], lines[row + 1]]
                                     + lines[row + 3:]), "row 2 is stroke 3"),
        "a sealed digit changed": (sealed.replace(w, w[:-1] + str((int(w[-1]) + 1) % 10), 1),
                                   "does not match its seal"),
        "another run's": (text.replace("# seed 1\n", "# seed 2\n"),
                          "is the result of another run: '# seed 2'"),
    }


DAMAGES = ["last row cut at its newline", "last row cut inside", "empty", "garbage", "binary",
           "rows but no strokes line", "no period", "a NaN work", "a middle row dropped",
           "two rows swapped", "a sealed digit changed", "another run's"]


@pytest.mark.parametrize("damage", DAMAGES)
def test_a_damaged_result_is_refused_by_name(tmp_path, damage):
    (f,) = place_results(tmp_path)[:1]
    text, message = _damaged(f.read_text())[damage]
    assert sweep.read_result(f, POINTS[0])          # whole as committed
    f.write_text(text)
    with pytest.raises(sweep.BadResult, match=re.escape(message)) as e:
        sweep.read_result(f, POINTS[0])
    assert str(e.value).startswith(str(f))


def test_a_written_result_is_sealed_and_its_seal_checked(tmp_path):
    (f,) = place_results(tmp_path)[:1]
    f.write_text(sweep.seal(f.read_text()))
    meta, rows = sweep.read_result(f, POINTS[0])
    last = f.read_text().splitlines()[-1]
    assert re.fullmatch(r"# complete: 5 rows, sha256 [0-9a-f]{64}", last) and len(rows) == 5
    f.write_text(f.read_text().replace("# cpu_lost_sessions 0", "# cpu_lost_sessions 1"))
    with pytest.raises(sweep.BadResult, match="does not match its seal"):
        sweep.read_result(f)
    f.unlink()
    f.mkdir()
    with pytest.raises(sweep.BadResult, match="is not a regular file"):
        sweep.read_result(f)


def test_gather_refuses_a_cut_result_and_the_sweep_sets_it_aside(tmp_path):
    """The issue's example: the last row cut, then gather and sweep exited 0 with
    W, V, E = nan in the table."""
    prof = small_profile(tmp_path)
    profile = sweep.load_profile(prof)
    out = tmp_path / "out"
    files = place_results(out)
    table = sweep.gather(profile, out)["bulk"]
    assert "nan" not in table.read_text()
    files[1].write_text("".join(files[1].read_text().splitlines(True)[:-1]))
    proc = run_cli(["gather", "--profile", str(prof), "--out", str(out)])
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert (f"refused {POINTS[1].result}: holds 4 stroke rows where its '# strokes' line says 5"
            in proc.stderr), proc.stderr
    # with --allow-missing: a partial table that names it and why, and no NaN in it
    partial = sweep.gather(profile, out, allow_missing=True)["bulk"]
    text = partial.read_text()
    assert partial.name == "bulk.partial.csv" and "counted missing: refused" in text
    assert "nan" not in text.lower()
    # the sweep's preflight says so in a dry run and leaves it; a sweep sets it aside
    proc = run_cli(["--profile", str(prof), "--out", str(out), "--dry-run"])
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "a sweep would set it aside and run it again" in proc.stderr and files[1].exists()
    said = []
    found = sweep.preflight.set_aside_refused(profile, out, say=said.append)
    assert [p for p, _ in found] == [POINTS[1]] and not files[1].exists()
    assert files[1].with_name("result.csv.refused").exists() and "set aside as" in said[0]
    # the tables made from it do not outlive it (Snakemake would not remake them)
    assert not (out / "tables/bulk.csv").exists() and (out / "tables/bulk.csv.stale").exists()
    proc = run_cli(["--profile", str(prof), "--out", str(out), "--dry-run"])
    assert proc.returncode == 0 and POINTS[1].result in proc.stdout   # planned again


def test_gather_refuses_a_result_of_other_strokes(tmp_path):
    profile = sweep.load_profile(small_profile(tmp_path, strokes=6))
    place_results(tmp_path)
    with pytest.raises(sweep.SweepError, match="holds 5 strokes, the profile asks for 6"):
        sweep.gather(profile, tmp_path)


# ---- class 4: the profile's schema, in every verb ----------------------------------------

def _set(key, value):
    def change(p):
        p[key] = value
    return change


def _case(key, value):
    def change(p):
        p["cases"]["bulk"][key] = value
    return change


BAD = [
    ("empty dplus", _set("dplus", []), "dplus [] must hold at least one value"),
    ("empty frequencies", _set("frequencies", []), "frequencies [] must hold at least one value"),
    ("empty seeds", _set("seeds", []), "seeds [] must hold at least one value"),
    ("duplicated frequencies", _set("frequencies", [0.1, 0.5, 0.1]),
     "frequencies 0.1 is given twice in [0.1, 0.5, 0.1]"),
    ("negative width", _case("width_per_dplus", -8.0),
     "cases.bulk.width_per_dplus -8.0 must be a finite number > 0"),
    ("NaN width", _case("width_per_dplus", float("nan")),
     "cases.bulk.width_per_dplus nan must be a finite number > 0"),
    ("missing scene", _case("scene", "examples/bulk/nope.scene"),
     "cases.bulk.scene 'examples/bulk/nope.scene' is not a scene file"),
    ("set an unknown key", _case("set", {"deflat": 0.25}),
     "cases.bulk.set.deflat 0.25 is refused by the scene: unknown key 'deflat'"),
    ("set a word for a number", _case("set", {"deflate": "fast"}),
     "cases.bulk.set.deflate 'fast' is refused by the scene: key 'deflate' needs a number"),
    ("set a key each run sets", _case("set", {"run_strokes": 2}),
     "cases.bulk.set.run_strokes 2 is set by each run"),
    ("a misspelt key", _set("discrad", 1), "discrad 1 is not a key of the profile"),
    ("strokes as text", _set("strokes", "5"), "strokes '5' must be a whole number"),
    ("a seed true", _set("seeds", [True]), "seeds True must be a whole number >= 0"),
    ("a case key of an engine", lambda p: p["engines"]["edmd"].update(preset="hard"),
     "engines.edmd.preset 'hard' is not a key of an EDMD engine"),
    ("void threshold 2", _set("void", {"threshold": 2}),
     "void.threshold 2 must be a finite number > 0 and < 1"),
    ("a D+ too small for a bed", _set("dplus", [4, 6, 1e-9]),
     "cases.bulk.width_per_dplus and depth_per_dplus [8.0, 4.0] at D+ = 1e-09 make a bed "
     "8e-09 x 4e-09 the bed tool refuses: width 8e-09 holds fewer than 2 grains across"),
    ("a bed shallower than the swimmer", _case("depth_per_dplus", 0.5),
     "cases.bulk.depth_per_dplus 0.5 must exceed 1"),
]


def test_a_key_given_twice_is_refused(tmp_path):
    path = tmp_path / "twice.json"
    path.write_text(json.dumps(json.loads((sweep.PROFILES / "quick.json").read_text()))
                    .replace('"strokes": 5', '"strokes": 5, "strokes": 500'))
    with pytest.raises(sweep.SweepError, match="key 'strokes' is given twice \\(5, then 500\\)"):
        sweep.load_profile(path)


@pytest.mark.parametrize("name, change, message", BAD, ids=[b[0] for b in BAD])
def test_a_bad_profile_is_refused_naming_key_and_value(tmp_path, name, change, message):
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    change(p)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(p))
    with pytest.raises(sweep.SweepError, match=re.escape(f"profile '{path}': {message}")):
        sweep.load_profile(path)


@pytest.mark.parametrize("verb", [["--dry-run"], ["size"], ["gather"], ["claims"]])
def test_every_verb_checks_the_profile(tmp_path, verb):
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p["frequencies"] = [0.1, 0.1]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(p))
    args = verb if verb[0] == "--dry-run" else [verb[0]]
    proc = run_cli([*args, "--profile", str(path), "--out", str(tmp_path / "out")])
    assert proc.returncode == 2 and "frequencies 0.1 is given twice" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_sweep_above_the_cost_limit_asks_first(tmp_path):
    """The issue's 10^6 strokes x 50 seeds: a word on its cost in size and in a dry
    run, a refusal without a terminal that says how to override, --yes to run."""
    p = json.loads((sweep.PROFILES / "quick.json").read_text())
    p.update(strokes=1000000, seeds=list(range(50)))
    path = tmp_path / "huge.json"
    path.write_text(json.dumps(p))
    proc = run_cli(["size", "--profile", str(path)])
    assert proc.returncode == 0 and "is above the limit of 100 core-hours" in proc.stderr
    profile = sweep.load_profile(path)
    with pytest.raises(sweep.SweepError, match=r"above the limit of 100 core-hours: nothing "
                       r"run; confirm with --yes"):
        sweep.confirm_cost(profile, interactive=False)
    assert sweep.confirm_cost(profile, yes=True) > 1e6
    assert sweep.confirm_cost(profile, dry_run=True) > 1e6
    assert sweep.confirm_cost(profile, interactive=True, ask=lambda q: "y") > 1e6
    with pytest.raises(sweep.SweepError, match="not confirmed"):
        sweep.confirm_cost(profile, interactive=True, ask=lambda q: "")
    proc = run_cli(["--profile", str(path), "--out", str(tmp_path / "out")], stdin=subprocess.DEVNULL)
    assert proc.returncode == 2 and "confirm with --yes" in proc.stderr
    assert not (tmp_path / "out" / ".snakemake").exists()        # Snakemake never started
    # the quick profile is well below it, and a profile without rates is still counted
    assert sweep.confirm_cost(sweep.load_profile("quick"), interactive=False) < 5
    p.pop("cpu_per_time")
    path.write_text(json.dumps(p))
    hours, guessed, runs = sweep.estimate_cost(sweep.load_profile(path))
    assert guessed == runs > 0 and hours > sweep.COST_LIMIT_CORE_HOURS


# ---- class 5: messages, not tracebacks ----------------------------------------------------

def test_a_profile_that_is_a_list_is_named(tmp_path):
    path = tmp_path / "list.json"
    path.write_text("[1, 2]")
    proc = run_cli(["--profile", str(path), "--dry-run"])
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert f"{path} holds an array, not a JSON object" in proc.stderr


def test_a_results_folder_that_cannot_be_written_is_one_line(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = run_cli(["--profile", "quick", "--out", str(blocker / "out"), "--dry-run"])
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert f"--out {blocker / 'out'}: cannot make the results folder" in proc.stderr
    # gather into a folder whose tables/ cannot be made
    prof = small_profile(tmp_path)
    out = tmp_path / "out"
    place_results(out)
    (out / "tables").write_text("")
    proc = run_cli(["gather", "--profile", str(prof), "--out", str(out)])
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("sandswim sweep gather: ")
    # a folder without write permission (root ignores the mode: os.access stands in)
    monkeypatch.setattr(os, "access", lambda path, mode: False)
    with pytest.raises(sweep.SweepError, match="the results folder cannot be written"):
        sweep.preflight.check_out(tmp_path)


# ---- the claims table: no verdict without an error bar ------------------------------------

def test_claims_without_error_bars_say_not_enough_seeds(tmp_path):
    """One seed of one kept stroke: every SEM is NaN (stats.mean_sem); the claims
    that test against their error bars say so instead of a verdict."""
    from sandswim.crosscheck import write_csv
    from sandswim.sweep import claims
    header = ["engine", "dplus", "F", "period"]
    for o in sweep.OBSERVABLES:
        header += [o, f"{o}_sem"]
    rows = []
    for d in (4.0, 6.0):
        for f in (0.0125, 0.025, 0.05, 0.1, 0.5, 2.0, 4.0):
            dx = 0.5 * d / (1 + (f / 2) ** 2)
            vals = {"dx": dx, "V": dx * f / d, "W": d * d * (1 + 0.02 / f + 0.3 * f),
                    "void": f * f}
            vals["E"] = dx / vals["W"]
            row = ["edmd_tc0.001", d, f, d / (4 * f)]
            for o in sweep.OBSERVABLES:
                row += [vals.get(o, 1.0), math.nan]
            rows.append(row)
    path = tmp_path / "bulk.csv"
    write_csv(path, header, rows)
    got = claims.claims({"bulk": path})
    tested = [r for r in got if r[2] not in ("not tested",) and "displacement" not in r[0]
              and "static limit near" not in r[0]]
    assert tested and all(r[2] == claims.NO_SEM for r in tested), [r[:3] for r in tested]
    assert not any("bootstrap" in r[1] for r in got)


# ---- found by the adversarial check after the merges ---------------------------------

def test_a_profile_whose_runs_break_the_output_bounds_is_refused_before_it_runs(tmp_path):
    """frames a phase x 4 x strokes above the model's bound of records a run: the
    dry run and the sweep refuse, naming the run and the scene's key (each run
    died of a traceback before); a long run's restarts come every few strokes,
    within the bound of files (src/model/output_bounds.h)."""
    prof = small_profile(tmp_path, strokes=5000, frames=100)
    proc = run_cli(["--profile", str(prof), "--out", str(tmp_path / "o"), "--dry-run"])
    assert proc.returncode == 2 and "would not start (strokes 5000, frames 100)" in proc.stderr \
        and "dump frames" in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    from sandswim.sweep.run import run_scene
    profile = sweep.load_profile(small_profile(tmp_path, strokes=5000))
    scene = run_scene(profile, sweep.points(profile)[0], tmp_path / "r", 5000)
    assert float(scene.get("restart_every")) == 5


def test_figures_and_claims_refuse_a_table_that_outlived_its_results(tmp_path):
    out = tmp_path / "out"
    place_results(out)
    prof = small_profile(tmp_path)
    assert run_cli(["gather", "--profile", str(prof), "--out", str(out)]).returncode == 0
    assert run_cli(["claims", "--profile", str(prof), "--out", str(out)]).returncode == 0
    # a profile grown after the gather (a seed more) lost nothing: it is told apart
    (tmp_path / "grown").mkdir()
    grown = small_profile(tmp_path / "grown", seeds=[1, 2, 3])
    proc = run_cli(["claims", "--profile", str(grown), "--out", str(out)])
    assert proc.returncode == 2 and "the table is older than the profile: the profile holds " \
        "1 run(s) more than the table counted" in proc.stderr and "seed3" in proc.stderr, \
        proc.stderr
    # as the message says, a partial table gathered then is read (it replaces the
    # complete one, which would be read first)
    assert run_cli(["gather", "--profile", str(grown), "--out", str(out),
                    "--allow-missing"]).returncode == 0
    assert not (out / "tables" / "bulk.csv").exists() and (out / "tables/bulk.csv.stale").exists()
    proc = run_cli(["claims", "--profile", str(grown), "--out", str(out)])
    assert proc.returncode == 0 and "PARTIAL: the tables of bulk miss runs." in proc.stdout, \
        proc.stderr
    assert run_cli(["gather", "--profile", str(prof), "--out", str(out)]).returncode == 0
    assert not (out / "tables" / "bulk.partial.csv").exists()
    (out / POINTS[1].result).unlink()
    for verb in ("claims", "figures"):
        proc = run_cli([verb, "--profile", str(prof), "--out", str(out)])
        assert proc.returncode == 2 and "the table outlived its results" in proc.stderr \
            and POINTS[1].result in proc.stderr, (verb, proc.stderr)


def test_a_lock_record_that_is_not_an_object_counts_as_none(tmp_path):
    record = tmp_path / sweep.lock.RECORD
    record.parent.mkdir(parents=True)
    record.write_text("[1, 2]")
    assert sweep.lock.read_record(tmp_path) is None


@pytest.mark.parametrize("cores", ["0", "-3"])
def test_cores_must_be_at_least_one(tmp_path, cores):
    proc = run_cli(["--profile", str(small_profile(tmp_path)), "--out", str(tmp_path / "o"),
                    "--cores", cores, "--dry-run"])
    assert proc.returncode == 2 and f"--cores {cores} must be a whole number >= 1" in \
        proc.stderr, proc.stderr


def test_a_run_scene_is_checked_before_its_folder_exists(tmp_path, monkeypatch):
    """The sweep checks each run's scene before the run makes its folder, and from
    any working directory: the bed's ``../`` path resolves in the scene's folder
    lexically (the paper_subset sweep started from the checkout with an absolute
    ``--out`` refused its own pending runs: 'bed_info ... not found')."""
    out = tmp_path / "out"
    (out / "beds").mkdir(parents=True)
    bed = out / POINTS[0].bed(sweep.load_profile(small_profile(tmp_path)))
    shutil.copy(SOURCE / "examples" / "bulk" / "data.bulk", bed)
    shutil.copy(SOURCE / "examples" / "bulk" / "data.bulk.lmp", str(bed) + ".lmp")
    monkeypatch.chdir(tmp_path)
    from sandswim.sweep.run import run_scene
    scene = run_scene(sweep.load_profile(small_profile(tmp_path)), POINTS[0], POINTS[0].dir,
                      5, out=out)
    assert not scene.base.exists() and scene.bed_info["swimmer_anterior"], scene.bed_info
    from sandswim.sweep.preflight import check_outputs
    check_outputs(sweep.load_profile(small_profile(tmp_path)), out=out)


def test_size_against_a_results_folder_says_what_is_done_and_left(tmp_path):
    """`sweep size --out`: the finished runs' own CPU (their results' cpu_seconds)
    beside the model's hours for them, and the model's hours for the rest; a
    result the reader refuses is not done.  Reference: the committed result's
    metadata and the profile's point_cost, summed by hand."""
    from sandswim.sweep.results import progress
    profile = sweep.load_profile(small_profile(tmp_path))
    out = tmp_path / "out"
    (f, g) = place_results(out)
    g.write_text(g.read_text()[:-60])                     # seed 2 cut: not done
    meta = sweep.read_result(f)[0]
    model = [sweep.point_cost(profile, p) / 3600.0 for p in POINTS]
    (row,) = progress(profile, out).values()
    assert (row["runs"], row["done"]) == (2, 1) and not row["lower_bound"]
    assert math.isclose(row["cpu_hours"], float(meta["cpu_seconds"]) / 3600.0)
    assert math.isclose(row["model_done"], model[0]) and math.isclose(row["model_left"], model[1])
    proc = run_cli(["size", "--profile", str(small_profile(tmp_path)), "--out", str(out)])
    assert proc.returncode == 0, proc.stderr
    assert "; 1 of 2 runs done, " in proc.stdout
    assert f"{model[1]:.2f} core-hours left" in proc.stdout
    assert f"under {out}: 1 of 2 runs done" in proc.stdout


def test_the_cpu_table_gives_each_point_its_runs_cpu(tmp_path):
    """The paper's-scale block's CPU table: a point's mean CPU a run over the
    seeds its table counted, and for a point with a run left, how many are done
    and the model's seconds.  Reference: the two committed results' metadata."""
    from sandswim.sweep.scale import cpu_table
    out = tmp_path / "out"
    files = place_results(out)
    prof = small_profile(tmp_path)
    profile = sweep.load_profile(prof)
    cpu = [float(sweep.read_result(f)[0]["cpu_seconds"]) for f in files]
    assert run_cli(["gather", "--profile", str(prof), "--out", str(out)]).returncode == 0
    table = {"bulk": out / "tables" / "bulk.csv"}
    assert cpu_table(profile, out, table)[2] == f"| edmd_tc0.001 | 20 | {sum(cpu) / 2:,.0f} |"
    files[1].unlink()
    assert run_cli(["gather", "--profile", str(prof), "--out", str(out),
                    "--allow-missing"]).returncode == 0
    table = {"bulk": out / "tables" / "bulk.partial.csv"}
    model = sweep.point_cost(profile, POINTS[1])
    assert cpu_table(profile, out, table)[2] == (
        f"| edmd_tc0.001 | 20 | {cpu[0]:,.0f} (1 of 2 done; ~{model:,.0f} a run by the model) |")
