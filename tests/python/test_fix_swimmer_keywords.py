"""fix swimmer's keywords: one name per concept in both engines (the canonical
names are the EDMD scene keys), the documented aliases give the same run, a
keyword is given once only, every number is finite, the stroke clock does not
start in the past, and the stroke file's time column is simulation time."""

import re

import numpy as np
import pytest

from conftest import error_line, run_lammps
from sandswim.strokes import read_strokes
from test_fix_swimmer_errors import run_bad
from test_fix_swimmer_support import PHYSICS, bed_script, fix_vector, make_lammps

# (alias, canonical, value): the aliases documented before the names were unified
ALIASES = [
    ("K", "bond_k", "2e4"),
    ("density", "swimmer_density", "0.8"),
    ("mass", "swimmer_mass", "fixed"),
    ("restitution", "restitution_swimmer", "0.7"),
    ("file", "strokes", None),    # the value is the stroke file's path
]


def _run_with(tmp_path, keyword, value, tag):
    """500 steps of a swimmer in a damped bed (one stroke of 400 steps and a
    bit): the fix's vector and the stroke file's rows."""
    path = tmp_path / f"strokes.{tag}.txt"
    if value is None:
        extra = f"{keyword} {path}"
    else:
        extra = f"{keyword} {value} strokes {path}"
    deck = bed_script(box=24.0, dplus=4.0, period=0.05, dt=5.0e-4, grain_damp=0.2,
                      swimmer=extra, hole=0.3)
    lmp = make_lammps()
    lmp.commands_string(deck)
    lmp.command("run 500")
    v = fix_vector(lmp)
    lmp.close()
    rows = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    return v, rows


@pytest.mark.parametrize("alias,canonical,value", ALIASES, ids=[a[0] for a in ALIASES])
def test_an_alias_gives_the_same_run_as_its_canonical_name(tmp_path, alias, canonical, value):
    va, rows_a = _run_with(tmp_path, alias, value, "alias")
    vc, rows_c = _run_with(tmp_path, canonical, value, "canonical")
    assert len(rows_c) == 1 and rows_a == rows_c
    assert np.array_equal(va[PHYSICS], vc[PHYSICS])
    # and the keyword did something: the run differs from the default's
    if value is not None:
        vd, rows_d = _run_with(tmp_path, "dminus", "2", "default")    # dminus 2 is the default
        assert rows_d != rows_c


DUPLICATES = [
    ("dplus 4 period 1 K 1e4 K 2e4",
     r"Fix swimmer: keyword K given twice \(K 1e4 and K 2e4\)"),
    ("dplus 4 period 1 K 1e4 bond_k 2e4",
     r"Fix swimmer: keyword bond_k given twice \(K 1e4 and bond_k 2e4; K is an alias of bond_k\)"),
    ("dplus 4 period 1 swimmer_density 0.7 density 0.6",
     r"Fix swimmer: keyword swimmer_density given twice \(swimmer_density 0.7 and density 0.6; "
     r"density is an alias of swimmer_density\)"),
    ("dplus 4 period 1 file a.txt strokes b.txt",
     r"Fix swimmer: keyword strokes given twice \(file a.txt and strokes b.txt"),
    ("dplus 4 period 1 mass area swimmer_mass fixed",
     r"Fix swimmer: keyword swimmer_mass given twice"),
    ("dplus 4 period 1 restitution 1 restitution_swimmer 0.5",
     r"Fix swimmer: keyword restitution_swimmer given twice"),
    ("dplus 4 period 1 dplus 5", r"Fix swimmer: keyword dplus given twice \(dplus 4 and dplus 5\)"),
    ("dplus 4 period 1 start 0 start 1", r"Fix swimmer: keyword start given twice"),
]


@pytest.mark.parametrize("args,expected", DUPLICATES, ids=[d[0][17:] for d in DUPLICATES])
def test_a_keyword_given_twice_is_an_error(tmp_path, args, expected):
    proc, line = run_bad(tmp_path, args)
    assert proc.returncode != 0
    assert re.search(expected, line), line


# utils::numeric reads 1e400 as inf: each number is refused by its name
NON_FINITE = [
    ("dplus 1e400 period 1", r"Fix swimmer: dplus 1e400 must be a finite number"),
    ("dplus 4 period 1e400", r"Fix swimmer: period 1e400 must be a finite number"),
    ("dplus 4 period 1 density 1e400", r"Fix swimmer: density 1e400 must be a finite number"),
    ("dplus 4 period 1 swimmer_density -1e400",
     r"Fix swimmer: swimmer_density -1e400 must be a finite number"),
    ("dplus 4 period 1 kn 1e400", r"Fix swimmer: kn 1e400 must be a finite number"),
    ("dplus 4 period 1 K 1e400", r"Fix swimmer: K 1e400 must be a finite number"),
    ("dplus 4 period 1 dminus 1e400", r"Fix swimmer: dminus 1e400 must be a finite number"),
    ("dplus 4 period 1 lplus 1e400", r"Fix swimmer: lplus 1e400 must be a finite number"),
    ("dplus 4 period 1 start 1e400", r"Fix swimmer: start 1e400 must be a finite number"),
    ("dplus 4 period 1 deflate 1e400", r"Fix swimmer: deflate 1e400 must be a finite number"),
    ("dplus 4 period 1 restitution_swimmer 1e400",
     r"Fix swimmer: restitution_swimmer inf must be in \(0, 1\]"),
]


@pytest.mark.parametrize("args,expected", NON_FINITE, ids=[n[0][-20:] for n in NON_FINITE])
def test_non_finite_numbers_are_refused(tmp_path, args, expected):
    proc, line = run_bad(tmp_path, args)
    assert proc.returncode != 0
    assert re.search(expected, line), line


# ---------------------------------------------------------------------------
# the start rule (stroke_start_problem): not before the first run's time
# ---------------------------------------------------------------------------

def test_start_before_the_first_run_is_an_error(tmp_path):
    proc, line = run_bad(tmp_path, "dplus 4 period 1 start -5")
    assert proc.returncode != 0
    assert "Fix swimmer: start -5 is before the current time 0: the stroke clock cannot " \
           "start in the past" in line, line


def test_start_before_a_later_first_run_is_an_error(tmp_path):
    # the fix is defined after 1000 steps of 1e-4: its first run starts at t = 0.1
    proc, line = run_bad(tmp_path, "dplus 4 period 1 start 0.05", pre="run 1000")
    assert proc.returncode != 0
    assert re.search(r"Fix swimmer: start 0\.05 is before the current time 0\.1\d*: the stroke "
                     r"clock cannot start in the past", line), line


def test_start_at_the_first_run_is_accepted(tmp_path):
    # 1000 steps of 1e-4 is 0.1 only to round-off: the start may equal it
    proc, line = run_bad(tmp_path, "dplus 4 period 1 start 0.1", pre="run 1000")
    assert proc.returncode == 0 and not line, line


def _empty_swimmer(path, start):
    return bed_script(grains=False, box=40.0, dplus=4.0, period=0.05, dt=1.0e-3,
                      swimmer=f"strokes {path} start {start}")


def test_the_stroke_time_is_simulation_time_when_start_is_later(tmp_path):
    """The record's time is the simulation time at the stroke's end (as in the
    EDMD), not the stroke clock: with start 0.03 and 4T = 0.2 the strokes end
    at t = 0.23, 0.43."""
    path = tmp_path / "strokes.txt"
    lmp = make_lammps()
    lmp.commands_string(_empty_swimmer(path, 0.03))
    lmp.command("run 20")
    before = fix_vector(lmp)
    lmp.command("run 430")
    lmp.close()
    assert before[1] == 0    # phase 0 before the clock starts
    s = read_strokes(path)
    assert list(s["stroke"]) == [1, 2]
    assert np.allclose(s["time"], [0.23, 0.43], rtol=0, atol=1e-12), s["time"]


def test_run_error_names_the_unwritable_stroke_file(tmp_path):
    proc = run_lammps(_empty_swimmer(tmp_path / "no" / "such" / "dir.txt", 0) + "run 1\n",
                      tmp_path, check=False)
    assert proc.returncode != 0
    line = error_line(proc)
    assert re.search(r"Fix swimmer: cannot open stroke file \S*no/such/dir\.txt: ", line), line
