"""bench/bench_mpi_speedup.py reads LAMMPS' timing output correctly.

Reference: the committed log bench/testdata/log.swimmer_np2.lammps (a real
run of the bench's swimmer deck on 2 ranks, LAMMPS 29 Sep 2021): the numbers
below are copied from its text by eye, so a parser that drops a run, takes
the wrong column or the wrong run fails.  Exact comparisons: the parser
only converts the printed decimals.  No timing is checked.
"""

import importlib.util
import os
import pathlib

import pytest

from conftest import run_lammps

SOURCE = pathlib.Path(os.environ.get("SANDSWIM_SOURCE",
                                     pathlib.Path(__file__).resolve().parents[2]))
LOG = SOURCE / "bench" / "testdata" / "log.swimmer_np2.lammps"


def _bench():
    spec = importlib.util.spec_from_file_location("bench_mpi_speedup",
                                                  SOURCE / "bench" / "bench_mpi_speedup.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_timing_blocks_of_both_runs():
    b = _bench().parse_timing(LOG.read_text())
    assert [(x["procs"], x["steps"], x["atoms"]) for x in b] == [(2, 200, 1110), (2, 1000, 1110)]
    warm, timed = b
    assert warm["loop"] == 0.477853 and warm["cpu_pct"] == 22.3
    assert timed["loop"] == 1.54477 and timed["cpu_pct"] == 23.1
    s = timed["sections"]
    assert list(s) == ["Pair", "Neigh", "Comm", "Output", "Modify", "Other"]
    assert (s["Pair"]["min"], s["Pair"]["avg"], s["Pair"]["max"], s["Pair"]["varavg"],
            s["Pair"]["pct"]) == (0.20034, 0.20708, 0.21382, 1.5, 13.41)
    assert (s["Comm"]["avg"], s["Comm"]["pct"]) == (0.7931, 51.34)
    assert (s["Output"]["min"], s["Output"]["pct"]) == (3.4536e-05, 0.0)
    assert (s["Modify"]["avg"], s["Modify"]["pct"]) == (0.41281, 26.72)
    # Other has only an average and a share
    assert s["Other"] == {"min": None, "avg": 0.1317, "max": None, "varavg": None, "pct": 8.53}
    # the shares add up to 100% within LAMMPS' two printed decimals
    assert abs(sum(v["pct"] for v in s.values()) - 100.0) < 0.05


def test_fix_swimmer_timer_column():
    # thermo 0: the first and last step of each run; the timed run's two rows are last
    own = _bench().parse_thermo_column(LOG.read_text(), "f_sw[45]")
    assert own == [2.756e-06, 0.053435113, 0.053437638, 0.34055432]


@pytest.mark.mpi
@pytest.mark.parametrize("lx, ly", [(240.0, 80.0), (60.0, 80.0)])
def test_processor_grid_is_lammps_choice(lx, ly, tmp_path):
    """The 16-rank model's processor grid is the one LAMMPS picks (16 ranks, oversubscribed)."""
    out = run_lammps(f"""units lj
dimension 2
atom_style sphere
boundary p fm p
region box block 0 {lx} 0 {ly} -0.5 0.5
create_box 1 box
""", tmp_path, nprocs=16)
    px, py = _bench().proc_grid(16, lx, ly)
    assert f"{px} by {py} by 1 MPI processor grid" in out.stdout
