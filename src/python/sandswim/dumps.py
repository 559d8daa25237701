"""LAMMPS-style text dumps, of either engine: the package's one dump reader.

``dump custom`` of the LAMMPS decks and the EDMD engine's dumps share the
format (``ITEM: TIMESTEP``, optionally ``ITEM: TIME``, ``ITEM: NUMBER OF
ATOMS``, ``ITEM: BOX BOUNDS``, ``ITEM: ATOMS`` and the columns), so one
reader serves both: :func:`read_dump` reads every frame and refuses a
truncated or malformed file with a message naming the file and the line;
:func:`read_dump_complete` keeps the whole frames of a dump that a killed
run left with a torn last frame.

Example:
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "d.txt"
    >>> _ = p.write_text("ITEM: TIMESTEP\\n5\\nITEM: NUMBER OF ATOMS\\n1\\n"
    ...                  "ITEM: BOX BOUNDS pp fm pp\\n0 4\\n0 4\\n-0.5 0.5\\n"
    ...                  "ITEM: ATOMS id x y\\n1 1.5 2.5\\n")
    >>> f = read_dump(p)[0]
    >>> f["step"], f["box"][0], list(f["x"])
    (5, (0.0, 4.0), [1.5])
    >>> _ = p.write_text(p.read_text() + "ITEM: TIMESTEP\\n6\\nITEM: NUMBER OF ATOMS\\n1\\n")
    >>> len(read_dump_complete(p))
    1
"""

import os

import numpy as np

__all__ = ["DumpError", "read_dump", "read_dump_complete"]


class DumpError(ValueError):
    """A dump that cannot be read: the message names the file and the line."""


def read_dump(path):
    """Read a LAMMPS-style text dump (either engine) as a list of frames.

    Each frame is a dict with ``time`` (None if absent), ``step``, ``box``
    ((xlo, xhi), (ylo, yhi), (zlo, zhi)) and one numpy array per column.
    Raises :class:`DumpError` for a file that is not a whole text dump.
    """
    return _frames(path, _lines(path))


def read_dump_complete(path):
    """The whole frames of a dump that a killed run left with a torn last frame
    (a dump whose frames are all whole is read as it is)."""
    lines = _lines(path)
    try:
        return _frames(path, lines)
    except DumpError:
        head = "ITEM: TIME" if "ITEM: TIME" in lines else "ITEM: TIMESTEP"
        starts = [i for i, ln in enumerate(lines) if ln == head]
        if not starts:
            raise
        return _frames(path, lines[:starts[-1]])


def _lines(path):
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as e:
        raise DumpError(f"{os.fspath(path)}: cannot read the dump ({e.strerror})") from None
    if b"\0" in data:
        raise DumpError(f"{os.fspath(path)}: is a binary file, not a text dump")
    try:
        return data.decode().splitlines()
    except UnicodeDecodeError as e:
        raise DumpError(f"{os.fspath(path)}: is not a text dump (byte {data[e.start]:#04x} at "
                        f"offset {e.start})") from None


def _frames(path, lines):
    where = os.fspath(path)
    frames, i, n = [], 0, None

    def need(k, what):
        if i + k >= len(lines):
            raise DumpError(f"{where}: line {i + 1}: the dump ends inside {what} (truncated)")

    try:
        while i < len(lines):
            if not lines[i].startswith("ITEM:"):
                raise DumpError(f"{where}: line {i + 1}: expected an ITEM: line, got "
                                f"{lines[i][:60]!r}")
            frame, first = {"time": None}, i
            while i < len(lines) and lines[i].startswith("ITEM:"):
                item = lines[i][5:].strip()
                if item == "TIME":
                    need(1, "ITEM: TIME")
                    frame["time"] = float(lines[i + 1])
                    i += 2
                elif item == "TIMESTEP":
                    need(1, "ITEM: TIMESTEP")
                    frame["step"] = int(lines[i + 1])
                    i += 2
                elif item == "NUMBER OF ATOMS":
                    need(1, "ITEM: NUMBER OF ATOMS")
                    n = int(lines[i + 1])
                    if n < 0:           # the reader would step back over the same lines
                        raise DumpError(f"{where}: line {i + 2}: ITEM: NUMBER OF ATOMS is "
                                        f"{n}, not a count (>= 0)")
                    i += 2
                elif item.startswith("BOX BOUNDS"):
                    need(3, "ITEM: BOX BOUNDS")
                    frame["box"] = tuple(tuple(float(v) for v in lines[i + 1 + k].split()[:2])
                                         for k in range(3))
                    i += 4
                elif item.startswith("ATOMS"):
                    if n is None:
                        raise DumpError(f"{where}: line {i + 1}: ITEM: ATOMS before "
                                        "ITEM: NUMBER OF ATOMS")
                    names = item.split()[1:]
                    need(n, f"the ITEM: ATOMS block of {n} atoms")
                    rows = [lines[i + 1 + k].split() for k in range(n)]
                    bad = [k for k, r in enumerate(rows) if len(r) != len(names)]
                    if bad:
                        raise DumpError(f"{where}: line {i + 2 + bad[0]}: {len(rows[bad[0]])} "
                                        f"values for the {len(names)} columns {' '.join(names)}")
                    block = np.array(rows, float).reshape(n, len(names))
                    for k, name in enumerate(names):
                        frame[name] = block[:, k]
                    i += 1 + n
                    break
                elif i == len(lines) - 1:
                    raise DumpError(f"{where}: line {i + 1}: the dump ends inside an ITEM: "
                                    f"line {lines[i][:40]!r} (truncated)")
                else:
                    raise DumpError(f"{where}: line {i + 1}: unknown dump item '{item}'")
            else:
                raise DumpError(f"{where}: line {first + 1}: the dump ends inside a frame "
                                "with no ITEM: ATOMS block (truncated)")
            frames.append(frame)
    except ValueError as e:
        if isinstance(e, DumpError):
            raise
        raise DumpError(f"{where}: line {i + 1}: not a number in the dump ({e})") from None
    return frames
