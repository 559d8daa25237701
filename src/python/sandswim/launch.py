"""How the project's launchers start an engine: its environment.

The one home of it (``Scene.run``, ``scene run`` and the sweep's runs use it):

* **one thread a rank**: ``OMP_NUM_THREADS`` is the threads a rank runs,
  1 unless asked otherwise (``SANDSWIM_THREADS_PER_RANK``, which ``sweep
  --threads-per-rank`` sets).  Snakemake sets ``OMP_NUM_THREADS`` to a job's
  threads, which for an MPI run is its ranks, so it is not taken from there.
* **root**: Open MPI's ``mpirun`` refuses to start as root unless
  ``OMPI_ALLOW_RUN_AS_ROOT=1`` and ``OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1`` are
  set; the README's set-up runs as root, so under root the launchers set
  both (a value the user gave is kept).

Example:
    >>> env = engine_env({"PATH": "/usr/bin"}, threads=1)
    >>> env["OMP_NUM_THREADS"]
    '1'
"""

import os

__all__ = ["engine_env", "threads_per_rank"]

THREADS_VARIABLE = "SANDSWIM_THREADS_PER_RANK"


def threads_per_rank(environ=None):
    """The threads a rank runs: ``SANDSWIM_THREADS_PER_RANK``, else 1."""
    environ = os.environ if environ is None else environ
    text = environ.get(THREADS_VARIABLE, "1")
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"{THREADS_VARIABLE}={text!r} must be a whole number >= 1")
    return n


def engine_env(environ=None, threads=None):
    """A copy of the environment to start an engine in (see the module's text)."""
    env = dict(os.environ if environ is None else environ)
    env["OMP_NUM_THREADS"] = str(threads if threads is not None else threads_per_rank(env))
    if os.geteuid() == 0:
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env
