"""The bed tool's mistakes (issue 9, "The bed tool"): nothing silent, nothing lost.

Each claim runs ``python -m sandswim.beds`` in a subprocess, as a user does,
and asserts a non-zero exit status and ONE line on stderr that starts with
``sandswim.beds:`` and names the option and its value, with no traceback;
and that nothing was written.  The classes:

1. LAMMPS used to run with ``-screen none -log none``: a bad value it refused
   ended the tool with exit 1 and no word.  Now every option is checked in
   Python before LAMMPS starts (exit 2), and when LAMMPS still stops, its
   ERROR line is printed (exit 1).
2. About ten mistakes ended in raw Python tracebacks (ZeroDivisionError,
   zero-size array, UnicodeDecodeError, ...): now a sentence and exit 2.
3. ``swimmer`` on a bed that holds a swimmer turned the old disks into
   "grains" of diameter 1.5 and 3: now refused, or replaced on request.
4. ``--out`` equal to ``--bed`` overwrote the input: now refused, unless
   ``--overwrite-bed``.
5. A file written partly must never look complete: both files are written in
   a hidden folder and renamed into place at the end, FILE.lmp last.

The beds here are tiny (10 x 5, soft preset, about 50 grains): a refusal
costs an interpreter start, a LAMMPS run a few seconds.
"""

import errno
import os
import pathlib
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import beds  # noqa: E402

from conftest import env_with_python  # noqa: E402

PREFIX = "sandswim.beds: "


def run_beds(args, cwd, timeout=300):
    return subprocess.run([sys.executable, "-m", "sandswim.beds", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout,
                          env=env_with_python())


def one_line(proc, status):
    """The single stderr line of a refused run (checked: status, one line, no traceback)."""
    lines = proc.stderr.splitlines()
    assert proc.returncode == status, (proc.returncode, proc.stderr)
    assert "Traceback" not in proc.stderr
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(PREFIX), lines[0]
    return lines[0]


def assert_nothing_written(folder, *names):
    for name in names:
        assert not (folder / name).exists(), name
        assert not (folder / (name + ".lmp")).exists(), name
    # no hidden work folder is left either
    assert [p.name for p in folder.iterdir() if p.name.startswith(".")] == []


@pytest.fixture(scope="module")
def small_bed(tmp_path_factory):
    """A settled free-surface bed, 10 x 5, soft preset (in-process, about 2 s)."""
    path = tmp_path_factory.mktemp("small") / "bed.data"
    info = beds.make_bed(beds.BedSpec(width=10.0, depth=5.0, lid=False, preset="soft", seed=3),
                         path)
    return path, info


@pytest.fixture(scope="module")
def bed_with_swimmer(small_bed, tmp_path_factory):
    """small_bed plus two type-2 disks (D- 1.5, D+ 3), as a swimmer bed holds them."""
    path = tmp_path_factory.mktemp("held") / "held.data"
    box, atoms, comments = beds.read_data(small_bed[0])
    n = len(atoms["id"])
    grown = {
        "id": np.concatenate([atoms["id"], [n + 1, n + 2]]),
        "type": np.concatenate([atoms["type"], [beds.SWIMMER_TYPE] * 2]),
        "diameter": np.concatenate([atoms["diameter"], [1.5, 3.0]]),
        "area_density": np.concatenate([atoms["area_density"], [beds.SWIMMER_DENSITY] * 2]),
        "x": np.vstack([atoms["x"], [[6.9, 2.5, 0.0], [3.1, 2.5, 0.0]]]),
        "v": np.vstack([atoms["v"], np.zeros((2, 3))]),
    }
    beds.write_data(path, box, grown, comments)
    beds.info_path(path).write_text(beds.info_path(small_bed[0]).read_text())
    return path, n + 1, n + 2


# ---------------------------------------------------------------------------
# 1. a value LAMMPS would refuse is refused first, by name; LAMMPS' own ERROR
#    line reaches the user when it still stops

LAMMPS_USED_TO_REFUSE = [
    (["bed", "--lid-density", "0"], "--lid-density 0 must be positive"),
    (["bed", "--lid-density", "-1"], "--lid-density -1 must be positive"),
    (["bed", "--lid-density", "nan"], "--lid-density nan must be a finite number"),
    (["bed", "--lid-density", "inf"], "--lid-density inf must be a finite number"),
    (["bed", "--free", "--lid-density", "0"], "--lid-density 0 must be positive"),
    (["swimmer", "--dplus", "-4", "--depth", "2"], "--dplus -4 must be positive"),
    (["swimmer", "--dplus", "0", "--depth", "2"], "--dplus 0 must be positive"),
    (["swimmer", "--dplus", "nan", "--depth", "2"], "--dplus nan must be a finite number"),
    (["swimmer", "--dplus", "2", "--depth", "nan"], "--depth nan must be a finite number"),
    (["swimmer", "--dplus", "2", "--depth", "2", "--x", "nan"], "--x nan must be a finite"),
    (["swimmer", "--dplus", "2", "--depth", "2", "--relax", "-5"], "--relax -5 must not be"),
]


@pytest.mark.parametrize("args,said", LAMMPS_USED_TO_REFUSE,
                         ids=[" ".join(a) for a, _ in LAMMPS_USED_TO_REFUSE])
def test_values_lammps_refused_silently_are_named_before_it_starts(args, said, small_bed,
                                                                   tmp_path):
    # before: exit 1 and an empty stderr (LAMMPS' ERROR went to -screen none)
    if args[0] == "swimmer":
        args = [*args, "--bed", str(small_bed[0])]
    line = one_line(run_beds([*args, "--out", "o.data"], tmp_path), 2)
    assert said in line
    assert_nothing_written(tmp_path, "o.data")


def test_lammps_error_line_reaches_the_user(small_bed, tmp_path):
    """D+ 0.001 passes the Python checks (a positive D+ that fits), but LAMMPS
    refuses it: its disks are so light that the preset's timestep is past the
    stability limit, of the floor contact (fix wall/disk checks its lightest
    atom at init, before fix swimmer; stock fix wall/gran checked nothing) or
    of the bond (fix swimmer).  The checks live in the fixes only; the tool
    prints LAMMPS' ERROR line."""
    proc = run_beds(["swimmer", "--bed", str(small_bed[0]), "--dplus", "0.001", "--depth", "2",
                     "--relax", "0", "--out", "o.data"], tmp_path)
    line = one_line(proc, 1)
    assert "LAMMPS stopped while relaxing the bed around the swimmer" in line
    assert re.search(r"ERROR: Fix (swimmer|wall/disk): timestep", line), line
    assert "stability limit" in line
    assert "MPI_ABORT" not in proc.stderr
    assert_nothing_written(tmp_path, "o.data")


# ---------------------------------------------------------------------------
# 2. the mistakes that ended in tracebacks: a sentence naming option and value

BED_TRACEBACKS = [
    # (args, what the line says) ; before: the exception in the comment
    (["--width", "0"], "--width 0 must be positive"),                  # ValueError (grains)
    (["--width", "nan"], "--width nan must be a finite number"),       # ValueError: NaN to int
    (["--width", "inf"], "--width inf must be a finite number"),       # OverflowError
    (["--width", "1"], "--width 1 holds fewer than 2 grains across"),  # ValueError traceback
    (["--width", "1e300"], "--width 1e+300 and --depth 20 make"),      # Maximum size exceeded
    (["--depth", "0"], "--depth 0 must be positive"),                  # zero-size array
    (["--depth", "-3"], "--depth -3 must be positive"),                # negative dimensions
    (["--depth", "0.01"], "--depth 0.01 holds no grain at --width 40"),  # zero-size array
    (["--depth", "inf"], "--depth inf must be a finite number"),       # OverflowError
    (["--seed", "-1"], "--seed -1 must not be negative"),              # numpy ValueError
    (["--width", "abc"], "argument --width: invalid float value: 'abc'"),  # usage + error
]


@pytest.mark.parametrize("args,said", BED_TRACEBACKS,
                         ids=[" ".join(a) for a, _ in BED_TRACEBACKS])
def test_bed_mistakes_are_sentences(args, said, tmp_path):
    line = one_line(run_beds(["bed", *args, "--out", "o.data"], tmp_path), 2)
    assert said in line
    assert_nothing_written(tmp_path, "o.data")


@pytest.mark.parametrize("out,said", [
    ("missing/o.data", "--out missing/o.data is in missing, which does not exist"),
    ("o.data/o.data", "--out o.data/o.data is in o.data, which is not a folder"),
    (".", "--out . is a folder"),                  # IsADirectoryError, after settling
    ("", "--out '' is not a file name"),           # ValueError: empty name
])
def test_bad_out_is_refused_before_settling(out, said, tmp_path):
    (tmp_path / "o.data").write_text("a file\n")
    line = one_line(run_beds(["bed", "--width", "8", "--depth", "3", "--out", out], tmp_path), 2)
    assert said in line


def write_bytes(path, data, info_from=None):
    path.write_bytes(data)
    if info_from is not None:
        beds.info_path(path).write_bytes(beds.info_path(info_from).read_bytes())
    return path


def bad_beds(folder, good):
    """name -> (path, what the line must say), one per kind of broken --bed."""
    text = good.read_bytes()
    head, rest = text.split(b"\n", 1)
    out = {
        "missing": (folder / "missing.data", "does not exist"),
        "folder": (folder, "is a folder, not a data file"),
        "empty": (write_bytes(folder / "empty.data", b"", good), "is empty"),
        "binary": (write_bytes(folder / "bin.data", b"\x7fELF\x02\x01\x00\x00" * 64, good),
                   "is a binary file"),
        # UnicodeDecodeError: a good file but for one byte in its title
        "latin1": (write_bytes(folder / "latin1.data", b"\xe9t\xe9 " + head + b"\n" + rest,
                               good), "is not a text file (byte 0xe9 at offset 0)"),
        "text": (write_bytes(folder / "text.data", b"hello\n", good),
                 "is not a data file the engines read"),
        "truncated": (write_bytes(folder / "cut.data", text[:len(text) // 3], good),
                      "the Atoms section has"),
        # FileNotFoundError: a data file without its FILE.lmp
        "no info": (write_bytes(folder / "noinfo.data", text), "has no info file noinfo.data.lmp"),
        # KeyError: an info file without the bed's numbers
        "info keys": (write_bytes(folder / "keys.data", text), "without bed_preset"),
        # UnicodeDecodeError in read_info
        "info binary": (write_bytes(folder / "ibin.data", text), "is not a text file"),
        "type 3": (write_bytes(folder / "type3.data", text.replace(b"\n5 1 ", b"\n5 3 ", 1),
                               good), "holds atoms of type 3 (atom IDs 5)"),
    }
    beds.info_path(folder / "keys.data").write_text("variable bed_lid equal 0.0\n")
    beds.info_path(folder / "ibin.data").write_bytes(b"\xff\xfe\x00variable")
    return out


SWIMMER_BEDS = ["missing", "folder", "empty", "binary", "latin1", "text", "truncated", "no info",
                "info keys", "info binary", "type 3"]


@pytest.mark.parametrize("kind", SWIMMER_BEDS)
def test_broken_bed_files_are_sentences(kind, small_bed, tmp_path):
    bed, said = bad_beds(tmp_path, small_bed[0])[kind]
    work = tmp_path / "out"
    work.mkdir()
    line = one_line(run_beds(["swimmer", "--bed", str(bed), "--dplus", "2", "--depth", "2",
                              "--out", "o.data"], work), 2)
    assert f"--bed {bed} " in line and said in line, line
    assert_nothing_written(work, "o.data")


SWIMMER_TRACEBACKS = [
    (["--dplus", "inf", "--depth", "2"], "--dplus inf must be a finite number"),
    (["--dplus", "1e308", "--depth", "2"], "--dplus 1e+308 gives a stroke the model refuses: "
     "lplus inf must be a finite number"),
    (["--dplus", "2", "--depth", "inf"], "--depth inf must be a finite number"),
    (["--dplus", "2", "--depth", "0"], "--depth 0 puts the swimmer of --dplus 2 outside the bed"),
    (["--dplus", "2", "--depth", "-4"], "--depth -4 puts the swimmer"),
    (["--dplus", "2", "--depth", "2", "--x", "inf"], "--x inf must be a finite number"),
    (["--dplus", "2", "--depth", "2", "--x", "-3"], "--x -3 is outside the bed's box"),
    (["--dplus", "2", "--depth", "2", "--relax", "nan"], "--relax nan must be a finite number"),
    (["--dplus", "2", "--depth", "2", "--relax", "inf"], "--relax inf must be a finite number"),
    # a bed too shallow, and one too narrow, for the swimmer
    (["--dplus", "40", "--depth", "2"], "--dplus 40 does not fit across the bed's width 10"),
    (["--dplus", "DEEP", "--depth", "2"], "--dplus DEEP is larger than the bed is deep"),
]


@pytest.mark.parametrize("args,said", SWIMMER_TRACEBACKS,
                         ids=[" ".join(a) for a, _ in SWIMMER_TRACEBACKS])
def test_swimmer_mistakes_are_sentences(args, said, small_bed, tmp_path):
    if "DEEP" in said:    # deeper than the bed, narrow enough for its width 10
        deep = f"{(small_bed[1]['bed_surface'] + 5.0) / 2.0:.6g}"
        assert small_bed[1]["bed_surface"] < float(deep) < 5.0
        args, said = [a.replace("DEEP", deep) for a in args], said.replace("DEEP", deep)
    line = one_line(run_beds(["swimmer", "--bed", str(small_bed[0]), *args, "--out", "o.data"],
                             tmp_path), 2)
    assert said in line
    assert_nothing_written(tmp_path, "o.data")


def test_library_raises_a_value_error_naming_the_argument(tmp_path):
    with pytest.raises(beds.BedInputError, match=r"^lid_density 0 must be positive$"):
        beds.make_bed(beds.BedSpec(lid_density=0.0), tmp_path / "o.data")
    with pytest.raises(ValueError, match=r"^preset squishy is not a preset"):
        beds.make_bed(beds.BedSpec(preset="squishy"), tmp_path / "o.data")
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------
# 3. a bed that already holds a swimmer

def test_swimmer_refuses_a_bed_that_holds_one(bed_with_swimmer, tmp_path):
    # before: the old disks stayed, retyped as grains of diameter 1.5 and 3
    bed, anterior, posterior = bed_with_swimmer
    line = one_line(run_beds(["swimmer", "--bed", str(bed), "--dplus", "2", "--depth", "2",
                              "--out", "o.data"], tmp_path), 2)
    assert f"--bed {bed} already holds a swimmer: atoms {anterior}, {posterior}" in line
    assert "--replace-swimmer" in line
    assert_nothing_written(tmp_path, "o.data")


def test_replace_swimmer_needs_a_swimmer(small_bed, tmp_path):
    line = one_line(run_beds(["swimmer", "--bed", str(small_bed[0]), "--dplus", "2", "--depth",
                              "2", "--replace-swimmer", "--out", "o.data"], tmp_path), 2)
    assert "holds no swimmer" in line and "--replace-swimmer" in line


def test_replace_swimmer_and_overwrite_bed_do_what_they_say(bed_with_swimmer, tmp_path):
    """--replace-swimmer: the old disks are gone, every grain is sand (0.85..1.15)
    and the two type-2 atoms are the new swimmer; --overwrite-bed: written over
    the input, both files."""
    bed = tmp_path / "bed.data"
    bed.write_bytes(bed_with_swimmer[0].read_bytes())
    beds.info_path(bed).write_bytes(beds.info_path(bed_with_swimmer[0]).read_bytes())
    proc = run_beds(["swimmer", "--bed", "bed.data", "--dplus", "2", "--depth", "2", "--relax",
                     "0", "--replace-swimmer", "--overwrite-bed", "--out", "bed.data"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    _, atoms, _ = beds.read_data(bed)
    sw = atoms["type"] == beds.SWIMMER_TYPE
    assert sorted(atoms["diameter"][sw]) == [1.0, 2.0]
    assert atoms["diameter"][~sw].min() >= beds.DMIN and atoms["diameter"][~sw].max() <= beds.DMAX
    info = beds.read_info(beds.info_path(bed))
    assert info["swimmer_dplus"] == 2.0
    assert sorted(atoms["id"][sw]) == [info["swimmer_anterior"], info["swimmer_posterior"]]


# ---------------------------------------------------------------------------
# 4. --out equal to --bed

@pytest.mark.parametrize("how", ["same", "dot", "absolute", "symlink", "info file"])
def test_out_equal_to_bed_is_refused(how, small_bed, tmp_path):
    bed = tmp_path / "bed.data"
    bed.write_bytes(small_bed[0].read_bytes())
    beds.info_path(bed).write_bytes(beds.info_path(small_bed[0]).read_bytes())
    before = bed.read_bytes(), beds.info_path(bed).read_bytes()
    out = {"same": "bed.data", "dot": "./bed.data", "absolute": str(bed), "symlink": "link.data",
           "info file": "bed.data.lmp"}[how]
    if how == "symlink":
        (tmp_path / "link.data").symlink_to(bed)
    line = one_line(run_beds(["swimmer", "--bed", "bed.data", "--dplus", "2", "--depth", "2",
                              "--out", out], tmp_path), 2)
    assert f"--out {out} would overwrite the input --bed bed.data" in line
    assert "--overwrite-bed allows it" in line
    assert (bed.read_bytes(), beds.info_path(bed).read_bytes()) == before


# ---------------------------------------------------------------------------
# 5. an output written partly never looks complete

def old_output(folder):
    """An existing bed at folder/bed.data: the output a failed run must leave alone."""
    out = folder / "bed.data"
    out.write_text("old data\n")
    beds.info_path(out).write_text("old info\n")
    return out


SPEC = beds.BedSpec(width=10.0, depth=5.0, lid=False, preset="soft", seed=3)


def test_a_failed_data_write_keeps_the_old_files(tmp_path, monkeypatch):
    """The disk fills while FILE is written: FILE and FILE.lmp stay as they were."""
    out = old_output(tmp_path)
    real = beds.write_data

    def half_then_full(path, *args, **kw):
        real(path, *args, **kw)
        if pathlib.Path(path).name == out.name:
            with open(path, "r+") as fh:
                fh.truncate(100)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    # (write_data is called by the settling module, sandswim.beds.settle)
    monkeypatch.setattr(beds.settle, "write_data", half_then_full)
    with pytest.raises(OSError, match="No space left"):
        beds.make_bed(SPEC, out)
    assert out.read_text() == "old data\n"
    assert beds.info_path(out).read_text() == "old info\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bed.data", "bed.data.lmp"]


def test_a_failed_info_write_keeps_the_old_data(tmp_path, monkeypatch):
    out = old_output(tmp_path)

    def full(*args, **kw):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(beds.settle, "_write_info", full)
    with pytest.raises(OSError):
        beds.make_bed(SPEC, out)
    assert out.read_text() == "old data\n"
    assert beds.info_path(out).read_text() == "old info\n"


def test_a_data_file_without_its_info_is_incomplete(tmp_path, monkeypatch):
    """Stopped between the two renames: the new FILE is there, FILE.lmp (renamed
    last, the old one removed first) is not, and swimmer refuses the bed."""
    out = old_output(tmp_path)
    real = os.replace

    def stop_before_info(src, dst):
        if str(dst).endswith(".lmp"):
            raise OSError(errno.EIO, "stopped")
        real(src, dst)

    monkeypatch.setattr(os, "replace", stop_before_info)
    with pytest.raises(OSError, match="stopped"):
        beds.make_bed(SPEC, out)
    monkeypatch.undo()
    assert out.read_text().startswith("sandswim bed")
    assert not beds.info_path(out).exists()
    line = one_line(run_beds(["swimmer", "--bed", "bed.data", "--dplus", "2", "--depth", "2",
                              "--out", "o.data"], tmp_path), 2)
    assert "has no info file bed.data.lmp" in line and "not complete" in line


def test_killed_run_leaves_no_output(tmp_path):
    """kill -9 of the whole tool while LAMMPS settles: no FILE, no FILE.lmp (only
    a hidden work folder, which looks like no bed)."""
    proc = subprocess.Popen([sys.executable, "-m", "sandswim.beds", "bed", "--width", "16",
                             "--depth", "8", "--out", "bed.data"], cwd=tmp_path,
                            env=env_with_python(), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        while not list(tmp_path.glob(".bed.data.*/log.lammps")):
            assert proc.poll() is None and time.time() < deadline
            time.sleep(0.05)
        time.sleep(0.5)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert not (tmp_path / "bed.data").exists()
    assert not (tmp_path / "bed.data.lmp").exists()
    assert all(p.name.startswith(".") for p in tmp_path.iterdir())
