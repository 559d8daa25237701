"""The EDMD engine from Python (sandswim._edmd via sandswim.edmd) and its CLI.

Integration tier: each test runs in seconds.  The physics references are
the C++ tests (tests/cpp/test_edmd_*.cpp); here the binding and the CLI
are checked for what they return and how they fail.
"""

import doctest
import os
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import BUILD, EDMD_CLI

edmd = pytest.importorskip("sandswim.edmd")
# the one reader of the stroke file (it honours a resume's restart marker)
read_strokes = pytest.importorskip("sandswim.strokes").read_strokes


def swimmer_bed(**extra):
    bed = edmd.lattice_bed(columns=24, layers=12, swimmer=True, dplus=4.0, seed=7)
    keys = dict(gravity=1.0, lid=True, swimmer=True, anterior=1, posterior=2, dplus=4.0,
                period=1.0, temperature=0.2)
    keys.update(extra)
    return bed, keys


def test_arrays_in_and_out():
    gas = edmd.hex_lattice(12, 12, 0.4, polydispersity=0.1, seed=2)
    sim = edmd.from_arrays(gas, boundary_y="periodic", temperature=1.0, restitution_grain=1.0)
    assert sim.size == 144
    sim.run(2.0)
    assert sim.time == pytest.approx(2.0)
    x, v, r, m = sim.positions(), sim.velocities(), sim.radii(), sim.masses()
    assert x.shape == (144, 2) and v.shape == (144, 2)
    assert np.allclose(r, 0.5 * gas["diameters"])
    assert np.allclose(m, np.pi * gas["diameters"] ** 2 / 4)    # area density 1 (columns 1.5/d, volume rule)
    xlo, xhi, ylo, yhi = gas["box"]
    assert np.all((x[:, 0] >= xlo) & (x[:, 0] < xhi))
    c = sim.counters()
    assert c["collisions"] > 300 and c["events"] >= c["collisions"]
    e = sim.energy()
    assert abs(e["total"] - e["initial"]) < 1e-11 * e["initial"]
    assert sim.check_overlaps()["worst"] < 1e-12
    assert sim.check_invariants() == ""
    # compressibility from the collision virial is near the hard-disk value (Z ~ 2.8)
    assert 2.0 < sim.compressibility() < 3.6


def test_swimmer_rows_and_energy_terms():
    bed, keys = swimmer_bed()
    sim = edmd.from_arrays(bed, **keys)
    sim.run(8.0)
    rows = sim.strokes()
    assert list(rows["stroke"]) == [1.0, 2.0]
    w = sum(rows[k] for k in ["WA_A", "WA_B", "WA_C", "WA_D", "WP_A", "WP_B", "WP_C", "WP_D"])
    assert np.allclose(rows["W"], w, rtol=1e-12)
    assert np.allclose(rows["V"], rows["dx"] / 4.0)
    assert np.allclose(rows["F"], 4.0 / 4.0)
    e = sim.energy()
    scale = abs(e["initial"]) + e["dissipated"] + abs(e["swimmer_work"])
    assert abs(e["residual"]) < 1e-11 * scale
    s = sim.swimmer()
    # fix swimmer's names and phase numbers (outputs.h): phase 1 = A of stroke 3
    assert s["on"] and s["stroke"] == 2 and s["phase"] == 1
    assert s["D_A"] == pytest.approx(2.0) and s["D_P"] == pytest.approx(4.0)
    assert s["dx"] == rows["dx"][-1] and s["W_actuator"] == rows["W_actuator"][-1]
    assert sim.lid_height > 0


def test_kernel_follows_the_scene_and_the_general_one_agrees():
    gas = edmd.hex_lattice(12, 12, 0.4, seed=2)
    flat = edmd.from_arrays(gas, boundary_y="periodic", temperature=1.0, restitution_grain=1.0)
    assert flat.kernel == "flat"
    bed, keys = swimmer_bed()
    assert edmd.from_arrays(bed, **keys).kernel == "gravity walls swimmer dissipation"
    keys["restitution_grain"] = 1.0
    a = edmd.from_arrays(bed, **keys)
    b = edmd.from_arrays(bed, **keys)
    assert a.kernel == "gravity walls swimmer"
    b.use_general_kernel(True)
    assert b.kernel == "gravity walls swimmer dissipation"
    # the general kernel takes the same trajectory, bit for bit
    a.run(2.0)
    b.run(2.0)
    assert a.counters()["collisions"] > 1000
    assert np.array_equal(a.positions(), b.positions())
    assert np.array_equal(a.velocities(), b.velocities())
    assert a.counters() == b.counters()


def test_checkpoint_resume_equals_straight(tmp_path):
    bed, keys = swimmer_bed()
    straight = edmd.from_arrays(bed, **keys)
    straight.run(3.0)
    half = edmd.from_arrays(bed, **keys)
    half.run(1.3)
    half.save_checkpoint(str(tmp_path / "ck.bin"))
    resumed = edmd.load_checkpoint(tmp_path / "ck.bin")
    resumed.run(3.0 - resumed.time)
    assert resumed.counters()["events"] == straight.counters()["events"]
    assert np.array_equal(resumed.positions(), straight.positions())
    assert np.array_equal(resumed.velocities(), straight.velocities())


def test_bad_input_raises_input_error():
    gas = edmd.hex_lattice(6, 6, 0.3, seed=1)
    with pytest.raises(edmd.InputError, match="unknown key 'gravty'"):
        edmd.from_arrays(gas, gravty=1.0)
    with pytest.raises(edmd.InputError, match="needs boundary_y wall"):
        edmd.from_arrays(gas, boundary_y="periodic", gravity=1.0)
    x = gas["positions"].copy()
    x[1] = x[0] + [0.5, 0.0]
    with pytest.raises(edmd.InputError, match="initial overlap: atoms"):
        edmd.from_arrays(gas, positions=x, boundary_y="periodic")


def test_watchdog_raises():
    bed = edmd.lattice_bed(columns=16, layers=8, seed=3)
    sim = edmd.from_arrays(bed, gravity=1.0, restitution_grain=0.5, restitution_wall=0.5, tc=0.0,
                           temperature=0.5)
    with pytest.raises(edmd.WatchdogError, match="collapse watchdog: atom"):
        sim.run(200.0)


def test_data_file_round_trip(tmp_path):
    bed, _ = swimmer_bed()
    path = tmp_path / "data.bed"
    edmd.write_data_file(str(path), bed["positions"], list(bed["diameters"]),
                         list(bed["densities"]), list(bed["box"]), ids=list(bed["ids"]),
                         types=list(bed["types"]))
    back = edmd.read_data_file(str(path))
    assert np.array_equal(back["positions"], bed["positions"])
    assert list(back["ids"]) == list(bed["ids"])


def test_docstring_examples_run():
    failures, _ = doctest.testmod(edmd, verbose=False)
    assert failures == 0


# ----------------------------------------------------------------------
# the CLI: a scene file that names a data file; dumps, strokes, checkpoints


def write_scene(tmp_path, **extra):
    bed, keys = swimmer_bed()
    edmd.write_data_file(str(tmp_path / "data.bed"), bed["positions"], list(bed["diameters"]),
                         list(bed["densities"]), list(bed["box"]), ids=list(bed["ids"]),
                         types=list(bed["types"]))
    keys.update(dict(data="data.bed", run_time=4.0, dump_every=1.0, dump="dump.edmd",
                     strokes="strokes.txt", checkpoint_every=2.0, checkpoint="ck.bin"))
    keys.update(extra)
    text = "# test scene\n" + "".join(
        f"{k} {('on' if v else 'off') if isinstance(v, bool) else v}\n" for k, v in keys.items())
    (tmp_path / "scene.txt").write_text(text)
    return tmp_path / "scene.txt"


@pytest.mark.skipif(not EDMD_CLI.exists(), reason="sandswim-edmd not built")
def test_cli_runs_scene_and_writes_files(tmp_path):
    scene = write_scene(tmp_path)
    proc = subprocess.run([str(EDMD_CLI), str(scene)], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "sandswim-edmd: t = 4" in proc.stdout
    frames = edmd.read_dump(tmp_path / "dump.edmd")
    assert [f["time"] for f in frames] == [1.0, 2.0, 3.0, 4.0]
    bed, _ = swimmer_bed()
    assert len(frames[0]["id"]) == len(bed["ids"])
    assert set(["id", "type", "radius", "x", "y", "z", "vx", "vy", "vz"]) <= set(frames[0])
    rows = read_strokes(tmp_path / "strokes.txt")
    assert rows.engine == "edmd"
    assert rows.params["dplus"] == 4.0
    assert list(rows["stroke"]) == [1.0]
    assert (tmp_path / "ck.bin").exists()
    # resuming the checkpoint (written at t = 4) to t = 8 equals a straight run to 8
    resumed = subprocess.run([str(EDMD_CLI), "--resume", str(tmp_path / "ck.bin"),
                              "--run-time", "8"], capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    rows = read_strokes(tmp_path / "strokes.txt")
    assert list(rows["stroke"]) == [1.0, 2.0]
    # the resume continues the file after its marker, no row written twice
    text = (tmp_path / "strokes.txt").read_text()
    assert text.count("\n# restart after stroke 1\n") == 1
    assert [ln.split()[0] for ln in text.splitlines() if not ln.startswith("#")] == ["1", "2"]
    straight_dir = tmp_path / "straight"
    straight_dir.mkdir()
    scene2 = write_scene(straight_dir, run_time=8.0)
    proc2 = subprocess.run([str(EDMD_CLI), str(scene2)], capture_output=True, text=True,
                           timeout=300)
    assert proc2.returncode == 0, proc2.stderr
    a = read_strokes(tmp_path / "strokes.txt")
    b = read_strokes(straight_dir / "strokes.txt")
    for col in ["dx", "W", "W_actuator"]:
        assert np.array_equal(a[col], b[col]), col
    assert (tmp_path / "dump.edmd").read_text() == (straight_dir / "dump.edmd").read_text()


@pytest.mark.skipif(not EDMD_CLI.exists(), reason="sandswim-edmd not built")
def test_cli_errors(tmp_path):
    scene = write_scene(tmp_path, gravity=-1)
    proc = subprocess.run([str(EDMD_CLI), str(scene)], capture_output=True, text=True)
    assert proc.returncode == 1
    assert "ERROR: " in proc.stderr and "key 'gravity' must not be negative, got -1" in proc.stderr
    scene = write_scene(tmp_path)
    (tmp_path / "data.bed").write_text("title\n\n1 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nAtoms\n\n1 1 1 1 x 2 0\n")
    proc = subprocess.run([str(EDMD_CLI), str(scene)], capture_output=True, text=True)
    assert proc.returncode == 1
    assert "data.bed:9: expected a number, got 'x'" in proc.stderr
    proc = subprocess.run([str(EDMD_CLI), str(tmp_path / "missing.txt")], capture_output=True,
                          text=True)
    assert proc.returncode == 1 and "cannot open scene file" in proc.stderr


def test_floor_and_lid_pressures():
    # an elastic gas between the floor and a (practically immovable) lid at g = 0:
    # floor, lid and normal virial pressure agree (C++ FloorAndLidPressuresMatchVirial
    # holds them to 1% over 400 time units; here 100, 2%)
    gas = edmd.hex_lattice(16, 16, 0.4, seed=3)
    sim = edmd.from_arrays(gas, lid=True, lid_density=1e9, lid_height=gas["box"][3],
                           temperature=1.0, restitution_grain=1.0, seed=5)
    sim.run(10.0)
    sim.reset_virial()
    sim.run(100.0)
    p = sim.pressures()
    assert p["window"] == pytest.approx(100.0)
    assert p["floor"] == pytest.approx(p["virial"], rel=0.02)
    assert p["lid"] == pytest.approx(p["virial"], rel=0.02)
    periodic = edmd.from_arrays(gas, boundary_y="periodic", temperature=1.0)
    periodic.run(1.0)
    q = periodic.pressures()
    assert np.isnan(q["floor"]) and np.isnan(q["lid"]) and q["virial"] > 0


def test_relax_edge_cases():
    """initial_overlap relax (review cases): a grain moved across the periodic
    boundary keeps its unwrapped position; concentric grains are pushed
    apart; a scene without overlaps logs zero; a swimmer disk above the lid
    is still refused (relax raises the lid over grains only)."""
    ones = np.ones(3)
    sim = edmd.from_arrays(positions=[[0.05, 5.0], [0.6, 5.0], [5.0, 5.0]], diameters=ones,
                           box=(0.0, 10.0, 0.0, 10.0), initial_overlap="relax",
                           boundary_y="periodic")
    assert sim.check_overlaps()["pairs"] == 0
    x, u = sim.positions(), sim.unwrapped()
    assert u[0, 0] < 0.0 and u[0, 0] == pytest.approx(x[0, 0] - 10.0)    # moved left across 0
    assert 1.0 <= u[1, 0] - u[0, 0] < 1.2    # apart from grain 2 (FIRE overshoots a little)

    same = edmd.from_arrays(positions=[[5.0, 5.0], [5.0, 5.0], [2.0, 2.0]], diameters=ones,
                            box=(0.0, 10.0, 0.0, 10.0), initial_overlap="relax",
                            boundary_y="periodic")
    assert same.check_overlaps()["pairs"] == 0
    assert same.radii()[0] == 0.5 and "-> none" in same.log

    apart = edmd.from_arrays(positions=[[2.0, 2.0], [5.0, 5.0]], diameters=np.ones(2),
                             box=(0.0, 10.0, 0.0, 10.0), initial_overlap="relax",
                             boundary_y="periodic")
    assert "worst overlap 0 " in apart.log and "-> none" in apart.log, apart.log

    # a swimmer (D+ = 4 posterior, top at y = 5) above a lid at 4.5 that
    # clears the one grain: relax does not raise the lid over swimmer disks
    scene = dict(gravity=1.0, lid=True, lid_height=4.5, swimmer=True, anterior=1, posterior=2,
                 dplus=4.0, period=1.0, initial_overlap="relax")
    with pytest.raises(edmd.InputError, match="atom 2 .* reaches above the lid at y = 4.5"):
        edmd.from_arrays(positions=[[15.0, 3.0], [10.0, 3.0], [3.0, 1.0]],
                         diameters=[2.0, 4.0, 1.0], box=(0.0, 30.0, 0.0, 20.0), **scene)
