"""The one reader of the per-stroke file both engines write (src/model/stroke_file.h).

``sandswim.edmd.read_strokes`` is this same function.  The columns must be
the model's ``STROKE_COLUMNS`` (``src/model/outputs.h``, through
:mod:`sandswim._model`), in that order.  A run continued from a restart
appends to the same file after a line ``# restart after stroke K``: rows of
strokes after K written before that line (by a run that went on past the
restart point) are superseded and dropped, so the rows read are those of one
continuous history.  To write a stroke file as the engines do, use
``sandswim._model.StrokeFileWriter``.

Example:
    >>> import io
    >>> from sandswim import _model
    >>> p = _model.StrokeParams.paper(8.0, 16.0)
    >>> r = _model.StrokeRecord(stroke=1, time=64.0, dx=2.5,
    ...                         work_disk=[[1, 2, 3, 4], [0, 0, 0, 0]])
    >>> text = (_model.stroke_file_header("edmd", p) + _model.stroke_file_row(p, r)
    ...         + "2 128 2.")
    >>> s = read_strokes(io.StringIO(text))
    >>> s.engine, s.params["dplus"], list(s["dx"]), list(s["W"]), s.partial
    ('edmd', 8.0, [2.5], [10.0], True)
"""

import io
import os

import numpy as np

from . import _model

MAGIC = _model.STROKE_FILE_MAGIC
COLUMNS = tuple(_model.STROKE_COLUMNS)


class Strokes:
    """Rows of a stroke file as named numpy columns.

    ``s["dx"]`` is a column; ``s["engine"]`` and ``s["params"]`` are the
    header's (so code written for the dict the old EDMD reader returned
    still works).

    Attributes:
        engine: "lammps" or "edmd".
        params: the stroke parameters of the header (dplus, dminus, lminus,
            lplus, period, deflate).
        columns: the column names, in file order (the model's STROKE_COLUMNS).
        partial: True when the file ended in an incomplete row (a killed
            run); that row is dropped.
    """

    def __init__(self, engine, params, columns, rows, partial):
        self.engine = engine
        self.params = params
        self.columns = columns
        self.partial = partial
        data = np.array(rows, dtype=float).reshape(-1, len(columns))
        self._data = {name: data[:, i] for i, name in enumerate(columns)}

    def __getitem__(self, name):
        if name == "engine":
            return self.engine
        if name == "params":
            return self.params
        return self._data[name]

    def __len__(self):
        return len(next(iter(self._data.values()))) if self._data else 0

    def __contains__(self, name):
        return name in self._data or name in ("engine", "params")

    def keys(self):
        return ["engine", "params", *self.columns]

    def as_dict(self):
        return dict(self._data)


def read_strokes(source):
    """Read a stroke file from a path or an open text stream.

    Raises:
        ValueError: the file is not a sandswim stroke file, its columns are
            not the model's STROKE_COLUMNS, or a complete row has the wrong
            number of fields.
    """
    if isinstance(source, (str, os.PathLike)):
        with open(source, "r", encoding="utf-8") as fh:
            text = fh.read()
        name = os.fspath(source)
    else:
        text = source.read()
        name = getattr(source, "name", "<stream>")
    lines = text.split("\n")
    # a last line without newline is an incomplete row of a killed run
    partial = bool(lines and lines[-1].strip())
    complete = lines[:-1]
    if not complete or complete[0].strip() != MAGIC:
        if partial and len(lines) == 1 and lines[0].strip() == MAGIC:
            complete, partial = lines, False
        else:
            raise ValueError(f"{name}: not a sandswim stroke file (first line must be '{MAGIC}')")
    engine, params, columns, rows = "", {}, None, []
    for lineno, line in enumerate(complete, start=1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            body = s[1:].strip()
            if body.startswith("engine "):
                engine = body.split()[1]
            elif body.startswith("columns:"):
                columns = body[len("columns:"):].split()
                if tuple(columns) != COLUMNS:
                    raise ValueError(f"{name}:{lineno}: columns {' '.join(columns)}; a stroke "
                                     f"file has the columns {' '.join(COLUMNS)}")
            elif body.startswith("dplus "):
                words = body.split()
                params = {k: float(v) for k, v in zip(words[::2], words[1::2])}
            elif body.startswith("restart after stroke "):
                last = int(body.split()[3])
                rows = [r for r in rows if r[0] <= last]
            continue
        if columns is None:
            raise ValueError(f"{name}:{lineno}: data row before the '# columns:' line")
        fields = s.split()
        if len(fields) != len(columns):
            raise ValueError(f"{name}:{lineno}: {len(fields)} fields, expected {len(columns)}")
        rows.append([float(f) for f in fields])
    if columns is None:
        raise ValueError(f"{name}: no '# columns:' line")
    return Strokes(engine, params, columns, rows, partial)


def read_strokes_text(text):
    """Read a stroke file held in a string."""
    return read_strokes(io.StringIO(text))
