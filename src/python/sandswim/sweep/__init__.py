"""The paper's frequency sweeps (issue 11), run by Snakemake.

A *profile* (``profiles/quick.json``, ``profiles/paper.json``, or a JSON file
of your own) is the grid: cases (bulk, free surface), swimmer sizes D+,
scaled frequencies F = D+/4T, seeds, strokes per run, and the engines with
their setting (EDMD: TC's ``tc``; LAMMPS: the contact ``preset`` and MPI
``ranks``).  The sweep is a Snakemake workflow (``Snakefile`` here, Debian's
``snakemake`` 7.x): one rule per run with its result file as the target,
one rule per bed, one gather rule per case.  Snakemake schedules the jobs on
the local cores, or on a SLURM cluster with ``--cluster slurm`` (Snakemake's
own SLURM executor, each job's resources from the cost model:
:mod:`~sandswim.sweep.cluster`); nothing here schedules anything.

Layout under the output folder (``results/sweep/PROFILE`` in the current
folder by default)::

    beds/CASE_D{dplus}_seed{seed}.data (+ .lmp)   the bed tool's bed with a swimmer
    runs/CASE/ENGINE/D{dplus}/F{F}/seed{seed}/    one run: scene, engine files,
        run.scene, in.run | run.edmd, strokes.txt | strokes.edmd, restart.*, logs
        result.csv                                the run's result (the target)
    tables/CASE.csv                               mean +- SEM per engine, D+, F

A result file appears only whole: it is written under a temporary name,
sealed with its row count and checksum as its last line, read back, and
renamed once the engine has finished every stroke; every reader goes
through :func:`~sandswim.sweep.results.read_result`, which refuses a cut,
damaged or non-finite one by name.  A killed run leaves its
restart files and a partial stroke file, never a ``result.csv``; the next
sweep resumes it from its last restart (LAMMPS) or checkpoint (EDMD).  A
run extended to more strokes (a larger ``strokes``) starts from its last
restart too: the strokes already done are kept, not recomputed (the stroke
file's resume rule, ``src/model/stroke_file.h``).

The package, one module per concept, each importing only those above it:

* :mod:`~sandswim.sweep.schema`: the profile's keys, types and ranges;
* :mod:`~sandswim.sweep.profile`: the profile, its grid and run folders, the
  cost model;
* :mod:`~sandswim.sweep.bed`: the beds (bed tool, or EDMD-made hard disks);
* :mod:`~sandswim.sweep.measure`: measurements on the runs' dumps;
* :mod:`~sandswim.sweep.results`: a run's result file, written and read;
* :mod:`~sandswim.sweep.run`: one run, resumed from its restarts;
* :mod:`~sandswim.sweep.tables`: the tables over the results;
* :mod:`~sandswim.sweep.cluster`: what a SLURM job asks for (the cost model's
  runtime with a margin, chains of jobs, memory, tasks on few nodes);
* :mod:`~sandswim.sweep.lock`: a running sweep told from a dead one's lock;
* :mod:`~sandswim.sweep.preflight`: the checks before a sweep (results folder,
  refused results set aside, the cost confirmed);
* :mod:`~sandswim.sweep.workflow`: Snakemake's command line, and what it
  leaves undone (stale locks and tables, cancelling, the report of failed runs);
* :mod:`~sandswim.sweep.figures`, :mod:`~sandswim.sweep.claims`,
  :mod:`~sandswim.sweep.trace`: the paper's figures and claims.

This package's namespace holds the names of all of them (the Snakefile and
older code use ``sandswim.sweep.NAME``).

Entry points: ``python3 -m sandswim sweep --profile quick --case bulk``
(``python3 -m sandswim.sweep`` is the same), or :func:`sweep` from Python.
"""

from .profile import (BED_ENGINES, COST_LIMIT_CORE_HOURS, ENGINES, GRID_KEYS, HERE, NAME,
                      PROFILES, RESULT, SNAKEFILE,
                      Point, RunsMissing, SweepError, _case_scene, _check_profile, _text,
                      bed_file, bed_preset, engine_key, engine_kind, engine_ranks,
                      estimate_cost, grid_values, load_profile, pair_allowed, parse_setting,
                      point_cost, points, rate_at, setting_name, size, source_dir)
from .bed import make_edmd_bed, make_point_bed
make_bed = make_point_bed     # the name before the split (sandswim.sweep.make_bed)
from .measure import (VOID_DEFAULTS, _dump_files, dump_frames, measure_void, read_dump_complete,
                      stroke_drift, stroke_void, swimmer_track)
from .results import (OBSERVABLES, BadResult, _completed, _stroke_file, cpu_seconds, read_result,
                      refused_results, require_observables, run_frames, seal, set_aside,
                      write_result)
from .run import _edmd_end_time, _latest_restart, _watch, run_point, run_scene
from .tables import gather, refresh
from .workflow import CLUSTERS, cheapest_first, default_out, snakemake_command, stale_tables, sweep
from .preflight import before_sweep, confirm_cost, size_warning

__all__ = ["load_profile", "Point", "points", "bed_file", "make_point_bed", "run_point",
           "gather", "refresh", "sweep", "snakemake_command", "SweepError"]
