"""The one reader of the per-stroke file (sandswim.strokes.read_strokes), for
both engines: sandswim.edmd.read_strokes is the same function; the columns
are the model's STROKE_COLUMNS; files written by the engines' own writer
(sandswim._model.StrokeFileWriter, src/model/stroke_file.h), fresh and
resumed, read as one history."""

import pytest

from sandswim import _model, edmd, strokes
from sandswim.strokes import read_strokes, read_strokes_text

COLUMNS = " ".join(_model.STROKE_COLUMNS)
HEAD = ("# sandswim strokes v1\n# engine lammps\n"
        "# dplus 8 dminus 4 lminus 10 lplus 20 period 16 deflate 1\n"
        f"# columns: {COLUMNS}\n")
ZEROS = " 0" * 9    # WA_A .. WP_D, W_actuator


def row(stroke, time, dx, w=10.0):
    return f"{stroke} {time} {dx} {w} {dx / 64} {50.27 * dx / w} 0.125{ZEROS}\n"


def test_edmd_reader_is_the_strokes_reader():
    # issue 8 drift list: two readers, one of which failed on the restart marker
    assert edmd.read_strokes is strokes.read_strokes


def test_complete_file(tmp_path):
    p = tmp_path / "s.txt"
    p.write_text(HEAD + row(1, 64, 2.0) + row(2, 128, 3.0))
    s = read_strokes(p)
    assert s.engine == "lammps" and not s.partial and len(s) == 2
    assert s.params == {"dplus": 8, "dminus": 4, "lminus": 10, "lplus": 20, "period": 16,
                        "deflate": 1}
    assert list(s["dx"]) == [2.0, 3.0]
    assert s.columns == list(_model.STROKE_COLUMNS)
    # the header through the mapping interface the old EDMD reader offered
    assert s["engine"] == "lammps" and s["params"]["dplus"] == 8


def test_killed_run_drops_the_incomplete_row():
    s = read_strokes_text(HEAD + row(1, 64, 2.0) + "2 128 3")
    assert s.partial and len(s) == 1


def test_rejects_other_files():
    with pytest.raises(ValueError, match="not a sandswim stroke file"):
        read_strokes_text("step temp\n1 2\n")
    with pytest.raises(ValueError, match="3 fields, expected 16"):
        read_strokes_text(HEAD + "1 2 3\n")


def test_columns_must_be_the_models():
    text = HEAD.replace(COLUMNS, "stroke time dx W V E F") + "1 64 2 10 0.03 10 0.125\n"
    with pytest.raises(ValueError, match="a stroke file has the columns stroke time dx W"):
        read_strokes_text(text)


def test_restart_marker_supersedes_rows_past_the_restart_point():
    # strokes 1-3 written, run killed; restarted from a file written after stroke 2
    text = (HEAD + row(1, 64, 2.0) + row(2, 128, 3.0) + row(3, 192, 9.0)
            + "# restart after stroke 2\n" + row(3, 192, 4.0))
    s = read_strokes_text(text)
    assert list(s["stroke"]) == [1, 2, 3] and list(s["dx"]) == [2, 3, 4]


def record(k):
    return _model.StrokeRecord(stroke=k, time=64.0 * k, dx=0.5 * k,
                               work_disk=[[k, 1, 2, 3], [4, 5, 6, 7]], work_actuator=30.0 + k)


def test_reads_what_the_engines_writer_writes_fresh_and_resumed(tmp_path):
    p = _model.StrokeParams.derive(8.0, 16.0, deflate=0.5)
    straight, resumed = tmp_path / "straight.txt", tmp_path / "resumed.txt"
    with _model.StrokeFileWriter() as w:
        w.open(str(straight), "edmd", p)
        for k in (1, 2, 3, 4):
            w.write(record(k))
    # a run that went on to stroke 3 (and was killed mid-row), resumed after 2
    w = _model.StrokeFileWriter()
    w.open(str(resumed), "edmd", p)
    for k in (1, 2, 3):
        w.write(record(k))
    w.close()
    with open(resumed, "a") as fh:
        fh.write("4 256 0.1")
    w.resume(str(resumed), "edmd", p, 2)
    w.write(record(3))
    w.write(record(4))
    w.close()
    a, b = read_strokes(straight), read_strokes(resumed)
    assert "# restart after stroke 2\n" in resumed.read_text()
    assert not b.partial and b.params["deflate"] == 0.5
    for name in _model.STROKE_COLUMNS:
        assert list(a[name]) == list(b[name]), name
    # the row's derived columns: W = sum of the eight, V = dx / 4T, E = S dx / W
    assert list(a["W"]) == [float(k + 1 + 2 + 3 + 4 + 5 + 6 + 7) for k in (1, 2, 3, 4)]
    assert a["V"][1] == pytest.approx(1.0 / 64.0, rel=1e-15)
