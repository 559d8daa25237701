"""The launchers' environment (issue 20): one thread a rank, Open MPI under root.

Claims: ``sandswim.launch.engine_env`` sets ``OMP_NUM_THREADS`` to the threads
a rank runs (1, or ``SANDSWIM_THREADS_PER_RANK``), whatever Snakemake put
there (it sets a job's threads, an MPI run's ranks); under root it adds what
Open MPI's ``mpirun`` needs to start, keeping a value the user gave; a bad
thread count is refused with the variable and the value.
"""

import pytest

launch = pytest.importorskip("sandswim.launch")


def test_one_thread_a_rank_unless_asked():
    assert launch.engine_env({"OMP_NUM_THREADS": "16"})["OMP_NUM_THREADS"] == "1"
    env = {"OMP_NUM_THREADS": "16", "SANDSWIM_THREADS_PER_RANK": "3"}
    assert launch.engine_env(env)["OMP_NUM_THREADS"] == "3"
    with pytest.raises(ValueError, match="SANDSWIM_THREADS_PER_RANK='0' must be a whole number"):
        launch.engine_env({"SANDSWIM_THREADS_PER_RANK": "0"})


def test_open_mpi_may_run_as_root(monkeypatch):
    monkeypatch.setattr(launch.os, "geteuid", lambda: 0)
    env = launch.engine_env({})
    assert env["OMPI_ALLOW_RUN_AS_ROOT"] == "1" and env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] == "1"
    assert launch.engine_env({"OMPI_ALLOW_RUN_AS_ROOT": "0"})["OMPI_ALLOW_RUN_AS_ROOT"] == "0"
    monkeypatch.setattr(launch.os, "geteuid", lambda: 1000)
    assert "OMPI_ALLOW_RUN_AS_ROOT" not in launch.engine_env({})
