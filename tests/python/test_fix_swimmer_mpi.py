"""fix swimmer: 1, 2 and 4 MPI ranks give the same outputs, to 1e-9 relative.

Every element of the fix's vector is written by fix ave/time every 20 steps
for 400 steps and compared between rank counts.  The swimmer sits across the
subdomain boundaries of the 2- and 4-rank runs.  The ranks sum forces in a
different order, so the runs differ by round-off amplified by the bed's chaos:
the bed is loose (spacing 1.1): measured 1e-16 (2 ranks) and 8e-15 (4 ranks).
"""

import numpy as np
import pytest

from conftest import run_lammps
from test_fix_swimmer_support import PHYSICS, SIZE_VECTOR, V, bed_script

NSTEP = 400


def deck():
    d = bed_script(dim=2, box=24.0, spacing=1.1, dmin=0.9, dmax=1.0, hole=0.5, dplus=4.0,
                   period=0.05, dt=5.0e-4, kn=1.0e4, centre=[12.0, 12.0, 0.0],
                   swimmer="file strokes.txt", grain_damp=0.2)
    d += ("atom_modify sort 0 0.0\n"
          "fix av all ave/time 20 1 20 f_sw[*] file vector.txt format ' %.17g'\n"
          f"run {NSTEP}\n")
    return d


def outputs(tmp_path, nprocs):
    work = tmp_path / f"np{nprocs}"
    work.mkdir()
    run_lammps(deck(), work, nprocs=nprocs)
    rows = [list(map(float, l.split())) for l in (work / "vector.txt").read_text().splitlines()
            if l.strip() and not l.startswith("#")]
    strokes = [l for l in (work / "strokes.txt").read_text().splitlines()
               if not l.startswith("#")]
    return np.array(rows), strokes


@pytest.mark.mpi
def test_one_two_four_ranks_agree(tmp_path):
    ref, ref_strokes = outputs(tmp_path, 1)
    assert ref.shape == (NSTEP // 20 + 1, 1 + SIZE_VECTOR)    # steps 0, 20, ..., 400
    # the run did something: strokes completed (period 0.05: a stroke is 400 steps)
    # and the swimmer touched the bed
    assert len(ref_strokes) == 1
    assert np.abs(ref[:, 1 + V["contacts"]]).max() > 0
    scale = np.maximum(np.abs(ref).max(axis=0), 1.0e-30)
    for nprocs in (2, 4):
        out, strokes = outputs(tmp_path, nprocs)
        assert out.shape == ref.shape
        cols = [0] + [1 + i for i in PHYSICS]    # step and every physics output
        dev = np.abs(out - ref)[:, cols] / scale[cols]
        worst = np.unravel_index(np.argmax(dev), dev.shape)
        assert dev.max() < 1.0e-9, (nprocs, worst, dev.max())
        a = np.array(strokes[0].split(), float)
        b = np.array(ref_strokes[0].split(), float)
        assert np.allclose(a, b, rtol=1.0e-9, atol=1.0e-12), (nprocs, a, b)
