"""The one reader of the per-stroke file, for both engines."""

import pytest

from sandswim.strokes import read_strokes, read_strokes_text

HEAD = ("# sandswim strokes v1\n# engine lammps\n"
        "# dplus 8 dminus 4 lminus 10 lplus 20 period 16 deflate 1\n"
        "# columns: stroke time dx W V E F\n")


def test_complete_file(tmp_path):
    p = tmp_path / "s.txt"
    p.write_text(HEAD + "1 64 2 10 0.03125 10.05 0.125\n2 128 3 11 0.046875 13.7 0.125\n")
    s = read_strokes(p)
    assert s.engine == "lammps" and not s.partial and len(s) == 2
    assert s.params == {"dplus": 8, "dminus": 4, "lminus": 10, "lplus": 20, "period": 16,
                        "deflate": 1}
    assert list(s["dx"]) == [2.0, 3.0]


def test_killed_run_drops_the_incomplete_row():
    s = read_strokes_text(HEAD + "1 64 2 10 0.03125 10.05 0.125\n2 128 3")
    assert s.partial and len(s) == 1


def test_rejects_other_files():
    with pytest.raises(ValueError, match="not a sandswim stroke file"):
        read_strokes_text("step temp\n1 2\n")
    with pytest.raises(ValueError, match="3 fields, expected 7"):
        read_strokes_text(HEAD + "1 2 3\n")


def test_restart_marker_supersedes_rows_past_the_restart_point():
    # strokes 1-3 written, run killed; restarted from a file written after stroke 2
    text = (HEAD + "1 64 2 10 0.03125 10.05 0.125\n2 128 3 11 0.046875 13.7 0.125\n"
            "3 192 9 9 9 9 9\n# restart after stroke 2\n3 192 4 12 0.0625 16.7 0.125\n")
    s = read_strokes_text(text)
    assert list(s["stroke"]) == [1, 2, 3] and list(s["dx"]) == [2, 3, 4]
