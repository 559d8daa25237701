"""Shared fixtures: where the build is, and how to run LAMMPS in a subprocess.

The pinned LAMMPS has no C++ exceptions: any ERROR ends the process, so bad
input is always tested by running LAMMPS in a subprocess and matching its
``ERROR:`` line.
"""

import os
import pathlib
import subprocess
import sys

import pytest

# absolute, and exported so: a test that changes directory (or a tool run in
# another one) still finds the tree when the variables were given relative
SOURCE = pathlib.Path(os.environ.get("SANDSWIM_SOURCE",
                                     pathlib.Path(__file__).resolve().parents[2])).resolve()
BUILD = pathlib.Path(os.environ.get("SANDSWIM_BUILD", SOURCE / "build")).resolve()
os.environ["SANDSWIM_SOURCE"] = str(SOURCE)
os.environ["SANDSWIM_BUILD"] = str(BUILD)
PYDIR = BUILD / "python"
if str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))

LAUNCHER = BUILD / "lmp_sandswim"
EDMD_CLI = BUILD / "sandswim-edmd"


def pytest_configure(config):
    config.addinivalue_line("markers", "validation: long physics validation, off by default "
                            "(SANDSWIM_VALIDATION=1 turns it on)")
    config.addinivalue_line("markers", "mpi: needs mpirun")


def pytest_collection_modifyitems(config, items):
    if os.environ.get("SANDSWIM_VALIDATION") == "1":
        return
    skip = pytest.mark.skip(reason="validation tier: set SANDSWIM_VALIDATION=1")
    for item in items:
        if "validation" in item.keywords:
            item.add_marker(skip)


def env_with_python():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(PYDIR) + os.pathsep + env.get("PYTHONPATH", "")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


def run_lammps(script, tmp_path, nprocs=1, launcher=None, args=(), timeout=600, check=True,
               name="in.test"):
    """Write ``script`` to tmp_path/name and run it; return the CompletedProcess.

    With nprocs > 1 it runs under mpirun.  With check=True a non-zero exit fails
    the test with LAMMPS' output shown.
    """
    path = pathlib.Path(tmp_path) / name
    path.write_text(script)
    exe = str(launcher or LAUNCHER)
    cmd = [exe, "-in", name, "-log", "log.lammps", *args]
    if nprocs > 1:
        cmd = ["mpirun", "-np", str(nprocs), "--oversubscribe", *cmd]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=timeout,
                          env=env_with_python())
    if check and proc.returncode != 0:
        raise AssertionError(f"LAMMPS failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n"
                             f"{proc.stderr[-4000:]}")
    return proc


def error_line(proc):
    """The first ``ERROR:`` line LAMMPS printed, or '' if none."""
    for line in (proc.stdout + "\n" + proc.stderr).splitlines():
        if "ERROR" in line:
            return line.strip()
    return ""


@pytest.fixture
def lmp_run(tmp_path):
    def _run(script, **kw):
        return run_lammps(script, tmp_path, **kw)
    return _run


def place_bed(out, seed=1):
    """The committed example bed stands in for a sweep's bed rule's output
    (``beds/bulk_D6_seed{seed}.data`` and its ``.lmp``: D+ = 6)."""
    import shutil
    beds = pathlib.Path(out) / "beds"
    beds.mkdir(parents=True, exist_ok=True)
    for ext in ("", ".lmp"):
        shutil.copy(SOURCE / "examples/bulk" / f"data.bulk{ext}",
                    beds / f"bulk_D6_seed{seed}.data{ext}")

