"""Runs that never progress or fill the disk (issue 19, class 1): every output and event
interval of both engines is counted over its run against the model's bound
(``src/model/output_bounds.h``, ``sandswim._model.OUTPUT_BOUNDS``) and refused past
it, with the count, the bound and the least interval it allows.  Each case stops
before the run's first event; a LAMMPS deck stops after read_data.
"""

import re
import shutil
import subprocess

import pytest

from conftest import BUILD, EDMD_CLI, SOURCE, env_with_python, error_line
from test_edmd import write_scene

_model = pytest.importorskip("sandswim._model")
Scene = pytest.importorskip("sandswim.scene").Scene
SceneError = pytest.importorskip("sandswim.scene").SceneError


def test_the_bounds_are_one_table_of_the_model():
    assert _model.OUTPUT_BOUNDS == {"records": 1e5, "files": 1e3, "events": 1e9}
    assert _model.output_interval_problem("k", "1", 1.0, 1e5, "records", "x", "y") == ""
    why = _model.output_interval_problem("dump_every", "1e-07", 1e-7, 1.0, "records",
                                         "dump frames", "the run")
    assert why == ("dump_every 1e-07 would write 10000000 dump frames over the run, more "
                   "than the bound of 100000 records a run (src/model/output_bounds.h): use "
                   "dump_every of at least 1e-05")


EDMD_CASES = [
    ("dump_every=1e-7", r"dump_every 1e-07 would write 40000000 dump frames over the run from "
                        r"t = 0 to t = 4, more than the bound of 100000 records a run"),
    ("thermo_every=1e-300", r"thermo_every 1e-300 would write 4e\+300 thermo lines"),
    ("checkpoint_every=0.001", r"checkpoint_every 0.001 would write 4000 checkpoints"),
    ("bond_dt=1e-300", r"bond_dt 1e-300 would make 4e\+300 bond kicks .* bound of 1e\+09 events"),
    ("shell=1e-300", r"shell 1e-300 is below 1e-6 of the mean grain diameter"),
]


@pytest.mark.skipif(not EDMD_CLI.exists(), reason="sandswim-edmd not built")
@pytest.mark.parametrize("setting, pattern", EDMD_CASES, ids=[c[0] for c in EDMD_CASES])
def test_edmd_refuses_an_interval_past_its_bound(tmp_path, setting, pattern):
    scene = write_scene(tmp_path)
    proc = subprocess.run([str(EDMD_CLI), str(scene), "--set", setting], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 1, proc.stderr
    assert re.search("ERROR: " + pattern, proc.stderr), proc.stderr
    # refused before the first frame: the dump holds nothing
    dump = tmp_path / "dump.edmd"
    assert not dump.exists() or dump.stat().st_size == 0


def test_edmd_binding_counts_the_driven_disks_momentum_removals():
    edmd = pytest.importorskip("sandswim.edmd")
    gas = edmd.hex_lattice(8, 8, 0.4, seed=3)
    sim = edmd.from_arrays(gas, boundary_y="periodic", temperature=1.0, driven=1, driven_vx=0.1,
                           momentum_every=1e-300)
    with pytest.raises(ValueError, match=r"momentum_every 1e-300 would make 1e\+300 momentum "
                                         r"removals .* bound of 1e\+09 events"):
        sim.run(1.0)


def bulk_scene(tmp_path, **keys):
    for name in ("bulk.scene", "data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / name, tmp_path / name)
    s = Scene.from_file(tmp_path / "bulk.scene")
    for k, v in keys.items():
        s.unset("period") if k == "frequency" else None
        s.set(k, v)
    return s


@pytest.mark.parametrize("keys, pattern", [
    ({"restart_every": 0.0001}, r"restart_every 0.0001 would write 30000 restart files over 3 "
                                r"strokes, more than the bound of 1000 files"),
    ({"thermo_every": 1e-9}, r"thermo_every 1e-09 would write 144000000000 thermo lines"),
    ({"frames": 100000}, r"frames 100000 would write 1200000 dump frames over 3 strokes"),
    ({"frames": 300}, r"frames 300 would write 3600 pictures \(image yes\)"),
    ({"frequency": 1e-300}, r"key 'frequency' 1e-300 gives a stroke 4T of 6e\+300 time units, "
                            r"\S+ steps of 0.00011: more than LAMMPS counts in an interval"),
])
def test_the_scene_tool_refuses_what_either_engine_would(tmp_path, keys, pattern):
    s = bulk_scene(tmp_path, **keys)
    with pytest.raises(SceneError, match=pattern):
        s.lammps_deck()


def run_deck(tmp_path, *var):
    for name in ("in.bulk", "data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / name, tmp_path / name)
    args = [str(BUILD / "lmp_sandswim"), "-in", "in.bulk", "-log", "none",
            "-var", "potentials", str(SOURCE / "potentials")]
    for v in var:
        args += ["-var", *v.split()]
    return subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=120,
                          env=env_with_python())


@pytest.mark.parametrize("var, pattern", [
    ("restart_every 0.001", r"ERROR: -var restart_every 0.001 would write 3002 restart files "
                            r"over 3 strokes, more than the bound of 1000 files a run "
                            r"\(src/model/output_bounds.h\): use restart_every of at least "
                            r"0.003"),
    ("restart_every 1e-300", r"ERROR: -var restart_every 1e-300 strokes is less than one step"),
    ("frequency 1e-300", r"ERROR: -var frequency 1e-300 gives a stroke 4T of 6e\+300 time "
                         r"units, \S+ steps of at most 0.00011: more than LAMMPS counts"),
    ("frames 300", r"ERROR: -var frames 300 with -var image yes would write 3600 pictures"),
])
def test_the_deck_refuses_its_own_var_knobs(tmp_path, var, pattern):
    proc = run_deck(tmp_path, var)
    assert proc.returncode == 1, proc.stdout[-2000:]
    assert re.search(pattern, error_line(proc)), error_line(proc)
    assert not list(tmp_path.glob("restart.bulk.*"))
