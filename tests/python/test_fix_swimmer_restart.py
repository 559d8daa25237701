"""fix swimmer: 2N steps equal N steps + write_restart + read_restart + N steps.

The bed is elastic (no damping anywhere), so the forces at the second run's
setup equal those of the last step and the two histories agree to round-off.
The window crosses a stroke end, so the stroke bookkeeping is exercised too.
The restarted setup builds its neighbor lists afresh, which reorders LAMMPS'
force sums; in a dense bed chaos amplifies that round-off to ~1e-9 within a
thousand steps even without a swimmer, so this bed is loose (spacing 1.1, a
measured deviation of 4e-11 against the 1e-9 tolerance).
"""

import re
import struct

import numpy as np
import pytest

from conftest import error_line, run_lammps
from sandswim.strokes import read_strokes
from test_fix_swimmer_support import PHYSICS, V, atoms, bed_script, fix_vector, make_lammps, run_quiet

N = 1100    # steps per half; period 0.25 at dt 5e-4 -> a stroke is 2000 steps
SCENE = dict(dplus=4.0, period=0.25, dt=5.0e-4, spacing=1.1, dmin=0.9, dmax=1.0, hole=0.5,
             box=24.0, kn=1.0e4, swimmer="file {path}", commands="atom_modify sort 0 0.0")

# what the restarted input declares again (groups, pair style, box and atoms are in the file);
# no spatial sorting, which read_restart's first setup would do out of turn and so
# change the order of force sums (round-off that the dense bed then amplifies).
# pair granular is declared again: this LAMMPS does not restore its history
# flags from a restart file (uninitialised; it crashed in FixNeighHistory here)
REDECLARE = """atom_modify sort 0 0.0
pair_style granular
pair_coeff * * hooke 10000.0 0.0 tangential linear_nohistory 0 0
pair_coeff * 2 hooke 10000.0 0.0 tangential linear_nohistory 0 0 cutoff 1.0
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
fix sw g_sw swimmer dplus 4.0 period 0.25 kn 10000.0 file {path}
fix nve all nve/sphere disc
fix twod all enforce2d
timestep 0.0005
"""


def deck(path):
    scene = dict(SCENE)
    scene["swimmer"] = scene["swimmer"].format(path=path)
    return bed_script(**scene)


def test_restart_continues_exactly(tmp_path):
    # one run of 2N steps
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "ref.txt"))
    lmp.command(f"run {2 * N}")
    ref_v, ref_a = fix_vector(lmp), atoms(lmp)
    lmp.close()

    # N steps, write_restart
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "first.txt"))
    lmp.command(f"run {N}")
    mid_v = fix_vector(lmp)
    lmp.command(f"write_restart {tmp_path / 'swim.restart'}")
    lmp.close()

    # a new LAMMPS: read_restart, declare the fix again, N more steps
    lmp = make_lammps()
    lmp.command(f"read_restart {tmp_path / 'swim.restart'}")
    lmp.commands_string(REDECLARE.format(path=tmp_path / "second.txt"))
    lmp.command(f"run {N}")
    new_v, new_a = fix_vector(lmp), atoms(lmp)
    lmp.close()

    # the window crosses the end of stroke 1 (t = 1.0 at step 2000): a stroke
    # record made after the restart, with accumulators from before it; its row
    # is the same as the single run's
    assert mid_v[V["stroke"]] == 0 and ref_v[V["stroke"]] == 1
    assert ref_v[V["W"]] != 0.0
    ref_row = (tmp_path / "ref.txt").read_text().splitlines()[-1].split()
    new_row = (tmp_path / "second.txt").read_text().splitlines()[-1].split()
    assert ref_row[0] == new_row[0] == "1"
    assert np.allclose(np.array(new_row, float), np.array(ref_row, float), rtol=1e-9, atol=1e-9)
    assert np.all(ref_a["id"] == new_a["id"])
    scale = np.maximum(np.abs(ref_v), 1.0)
    bad = [i for i in PHYSICS if abs(new_v[i] - ref_v[i]) > 1.0e-9 * scale[i]]
    names = {i: n for n, i in V.items()}
    assert len(bad) == 0, [(names[i], ref_v[i], new_v[i]) for i in bad]
    assert np.abs(new_a["x"] - ref_a["x"]).max() < 1.0e-9
    assert np.abs(new_a["v"] - ref_a["v"]).max() < 1.0e-9 * max(1.0, np.abs(ref_a["v"]).max())
    assert np.abs(new_a["radius"] - ref_a["radius"]).max() < 1.0e-12


# ---------------------------------------------------------------------------
# the restart table: simulation time across a restart, a corrupted header
# ---------------------------------------------------------------------------

EMPTY_REDECLARE = """comm_modify vel yes
pair_style granular
pair_coeff * * hooke 10000.0 0.0 tangential linear_nohistory 0 0
pair_coeff * 2 hooke 10000.0 0.0 tangential linear_nohistory 0 0 cutoff 1.0
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix sw g_sw swimmer dplus 4.0 period 0.05 kn 10000.0 strokes {path} start 0.03
fix nve all nve/sphere disc
fix twod all enforce2d
timestep 0.001
"""


def _empty_swimmer(path):
    return bed_script(grains=False, box=40.0, dplus=4.0, period=0.05, dt=1.0e-3,
                      swimmer=f"strokes {path} start 0.03")


def test_stroke_time_is_simulation_time_across_a_restart(tmp_path):
    """The record's time is clock origin + stroke clock, both in the restart
    file: this LAMMPS restarts update->atime at read_restart, yet N + restart
    + N writes the single run's times (start 0.03: strokes end at 0.23, 0.43,
    0.63, 0.83)."""
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(tmp_path / "ref.txt"))
    lmp.command("run 900")
    lmp.close()
    ref = read_strokes(tmp_path / "ref.txt")

    path = tmp_path / "strokes.txt"
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(path))
    lmp.command("run 500")
    lmp.command(f"write_restart {tmp_path / 'r.restart'}")
    lmp.close()
    lmp = make_lammps()
    lmp.command(f"read_restart {tmp_path / 'r.restart'}")
    lmp.commands_string(EMPTY_REDECLARE.format(path=path))
    lmp.command("run 400")
    lmp.close()
    got = read_strokes(path)
    assert list(ref["stroke"]) == list(got["stroke"]) == [1, 2, 3, 4]
    assert np.allclose(ref["time"], [0.23, 0.43, 0.63, 0.83], rtol=0, atol=1e-12)
    for name in ref.columns:
        assert np.array_equal(got[name], ref[name]), name


def _swimmer_payload(data):
    """Offset of fix swimmer's restart data: after its style name and size."""
    i = data.find(b"swimmer\0")
    assert i > 0
    j = i + len(b"swimmer\0")
    return j + 4


@pytest.mark.parametrize("offset,value,pattern", [
    (8, 12.0, r"Fix swimmer sw: restart data holds 12 fields, version 2 has \d+ \(a corrupted "
              r"or foreign restart file\)"),
    (0, 1.0, r"Fix swimmer sw: restart data of version 1 not understood \(this build reads "
             r"version 2\)"),
], ids=["size", "version"])
def test_a_corrupted_restart_header_is_refused(tmp_path, offset, value, pattern):
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(tmp_path / "a.txt"))
    lmp.command("run 10")
    lmp.command(f"write_restart {tmp_path / 'r.restart'}")
    lmp.close()
    data = bytearray((tmp_path / "r.restart").read_bytes())
    k = _swimmer_payload(data)
    nbytes = struct.unpack("i", data[k - 4:k])[0]
    assert struct.unpack("2d", data[k:k + 16]) == (2.0, nbytes / 8 - 2)
    data[k + offset:k + offset + 8] = struct.pack("d", value)
    (tmp_path / "r.restart").write_bytes(bytes(data))
    deck = f"read_restart {tmp_path / 'r.restart'}\n" + EMPTY_REDECLARE.format(
        path=tmp_path / "b.txt") + "run 1\n"
    proc = run_lammps(deck, tmp_path, check=False)
    assert proc.returncode != 0
    assert re.search(pattern, error_line(proc)), error_line(proc)


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi)])
def test_restart_table_and_resume_on_ranks(tmp_path, nprocs):
    """The restart table is read on every rank (rank 0 reads the file, LAMMPS
    broadcasts the fix's data) and the stroke file is resumed by rank 0: on 1
    and 2 ranks, 500 steps + restart + 400 steps give the rows of one run of
    900, times included, after a killed run went past the restart point
    (rows 3 and 4 written, a torn line left): no row twice."""
    ref_dir, cut_dir = tmp_path / "ref", tmp_path / "cut"
    ref_dir.mkdir()
    cut_dir.mkdir()
    deck = _empty_swimmer("strokes.txt").replace("create_box 2 box",
                                                  "processors * 1 1\ncreate_box 2 box")
    run_lammps(deck + "run 900\n", ref_dir, nprocs=nprocs)
    run_lammps(deck + "run 500\nwrite_restart r.restart\nrun 400\n", cut_dir, nprocs=nprocs)
    with open(cut_dir / "strokes.txt", "a") as fh:
        fh.write("5 1.03 0.0")    # a torn row, as kill -9 leaves it
    run_lammps("read_restart r.restart\n" + EMPTY_REDECLARE.format(path="strokes.txt")
               + "run 400\n", cut_dir, nprocs=nprocs, name="in.resume")
    ref = read_strokes(ref_dir / "strokes.txt")
    got = read_strokes(cut_dir / "strokes.txt")
    text = (cut_dir / "strokes.txt").read_text()
    rows = [int(l.split()[0]) for l in text.splitlines() if l and not l.startswith("#")]
    assert rows == [1, 2, 3, 4]
    assert text.count("# restart after stroke 2\n") == 1 and text.endswith("\n")
    assert list(ref["stroke"]) == [1, 2, 3, 4]
    for name in ref.columns:
        assert np.array_equal(got[name], ref[name]), name
