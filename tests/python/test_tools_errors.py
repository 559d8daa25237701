"""The packing and bed tools' command lines (issue 19): a damaged input is one
line naming it, never a traceback; the bed tool's help says what each option
means and its default; a swimmer's depth can be given as a fraction of the
bed's depth (the sweep's ``swimmer_depth``).

Reference: the rules themselves (no tolerance); the committed bed
``examples/bulk/data.bulk`` (its ``bed_surface`` 21.952...).
"""

import re
import subprocess
import sys

import pytest

from conftest import SOURCE, env_with_python

pytest.importorskip("sandswim._field")

GRID = ["--nx", "24", "--ny", "24", "--sigma", "0.5", "--threshold", "0.7", "--radius", "1"]


def _dump_text(frames=2, n=30):
    lines = []
    for step in range(frames):
        lines += ["ITEM: TIMESTEP", str(10 * step), "ITEM: NUMBER OF ATOMS", str(n),
                  "ITEM: BOX BOUNDS pp fm pp", "0 12", "0 12", "-0.5 0.5",
                  "ITEM: ATOMS id type radius x y"]
        lines += [f"{k + 1} {2 if k in (7, 8) else 1} 0.5 {1 + 2 * (k // 5)} {1 + 2 * (k % 5)}"
                  for k in range(n)]
    return "\n".join(lines) + "\n"


def packing(tmp_path, dump, *extra, what="measure"):
    return subprocess.run([sys.executable, "-m", "sandswim.packing", what, str(dump), *GRID,
                           "--out", str(tmp_path / "out.csv"), *extra], capture_output=True,
                          text=True, env=env_with_python(), timeout=120)


def damaged(text):
    return {
        "truncated": (text[:len(text) // 2 + 7].encode(), "(truncated)"),
        "binary": (b"\x7fELF\0\1\2" * 40, "is a binary file, not a text dump"),
        "latin-1": (text.replace("ITEM: TIMESTEP", "ITEM: TIM\xc9STEP", 1).encode("latin-1"),
                    "is not a text dump"),
        "one atom more than said": (text.replace("ATOMS\n30", "ATOMS\n31", 1).encode(),
                                    "values for the 5 columns"),
        "one atom fewer than said": (text.replace("ATOMS\n30", "ATOMS\n29", 1).encode(),
                                     "expected an ITEM: line"),
        "a word for a number": (text.replace("\n5 1 0.5", "\n5 1 half", 1).encode(),
                                "not a number in the dump"),
        "empty": (b"", "no ITEM: BOX BOUNDS"),
        # a negative count stepped the reader back over the same lines: a hang
        "a negative atom count": (text.replace("ATOMS\n30", "ATOMS\n-1", 1).encode(),
                                  "ITEM: NUMBER OF ATOMS is -1, not a count"),
    }


@pytest.mark.parametrize("damage", list(damaged(_dump_text())))
def test_packing_measure_names_a_damaged_dump(tmp_path, damage):
    good = tmp_path / "good.dump"
    good.write_text(_dump_text())
    assert packing(tmp_path, good).returncode == 0
    data, message = damaged(_dump_text())[damage]
    bad = tmp_path / "bad.dump"
    bad.write_bytes(data)
    proc = packing(tmp_path, bad)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.startswith(f"python -m sandswim.packing measure: {bad}") or \
        proc.stderr.startswith("python -m sandswim.packing measure: "), proc.stderr
    assert message in proc.stderr, proc.stderr


@pytest.mark.parametrize("extra, message, code", [
    (["--nx", "0"], "--nx 0 must be at least 1", 2),
    (["--sigma", "nan"], "--sigma nan must be a positive number", 2),
    (["--threshold", "1.5"], "--threshold 1.5 must be a packing fraction in (0, 1)", 2),
    (["--frames", "7"], "has 2 frames, no frame 7", 2),
    (["--out", "/nonexistent-folder/x.csv"], "--out /nonexistent-folder/x.csv: cannot write it", 1),
])
def test_packing_measure_names_a_bad_option(tmp_path, extra, message, code):
    good = tmp_path / "good.dump"
    good.write_text(_dump_text())
    proc = packing(tmp_path, good, *extra)
    assert proc.returncode == code and message in proc.stderr and "Traceback" not in proc.stderr


def beds(*args):
    return subprocess.run([sys.executable, "-m", "sandswim.beds", *args], capture_output=True,
                          text=True, env=env_with_python(), timeout=120)


def test_bed_help_says_each_option_and_its_default():
    raw = beds("bed", "--help").stdout
    entries = {e.split()[0]: " ".join(e.split()) for e in re.split(r"\n  (?=-)", raw)[1:]}
    for option, default in (("--width", "40.0"), ("--depth", "20.0"), ("--preset", "medium"),
                            ("--seed", "1"), ("--lid-density", "100.0")):
        entry = entries[option]
        assert f"(default: {default})" in entry and len(entry) > 60, entry
    assert "before settling" in entries["--depth"] and "bed_surface" in entries["--depth"]
    text = " ".join(beds("swimmer", "--help").stdout.split())
    assert "--depth-fraction" in text and "swimmer_depth" in text


def test_swimmer_depth_fraction_is_of_the_settled_bed():
    from sandswim import beds as B
    bed = SOURCE / "examples/bulk/data.bulk"
    surface = B.read_info(B.info_path(bed))["bed_surface"]
    out = "/tmp/sandswim-test-depth-fraction.data"
    plan = B.swimmer._carve_plan(bed, out, 4.0, None, None, 0.0, 400.0, 0.5, True, False,
                                 depth_fraction=0.5)
    want = B.swimmer._carve_plan(bed, out, 4.0, 0.5 * surface, None, 0.0, 400.0, 0.5, True,
                                 False)
    assert plan["y"] == want["y"] == surface - 0.5 * surface
    assert plan["removed"] == want["removed"] and plan["x"] == want["x"]
    proc = beds("swimmer", "--bed", str(bed), "--dplus", "4", "--depth-fraction", "1.5",
                "--replace-swimmer", "--out", out)
    assert proc.returncode == 2 and "--depth-fraction 1.5 is the swimmer's depth as a " \
        "fraction" in proc.stderr
    proc = beds("swimmer", "--bed", str(bed), "--dplus", "4", "--depth", "3",
                "--depth-fraction", "0.5", "--out", out)
    assert proc.returncode == 2 and "not allowed with argument --depth" in proc.stderr
