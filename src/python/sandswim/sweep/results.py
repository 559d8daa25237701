"""A run's result file (``result.csv``): its stroke rows, the dump measurements
and its metadata, written whole; read back with its columns checked; a
run's CPU seconds.
"""

import csv
import hashlib
import io
import math
import os
import pathlib
import re

from .. import _model
from .profile import RESULT, SweepError, _text, parse_setting, points
from .measure import VOID_DEFAULTS, dump_frames, stroke_drift, stroke_void, swimmer_track


def _stroke_file(run_dir, engine):
    return pathlib.Path(run_dir) / ("strokes.edmd" if engine == "edmd" else "strokes.txt")


def _completed(path):
    from ..strokes import read_strokes
    try:
        return len(read_strokes(path)["stroke"])
    except (OSError, ValueError):
        return 0


def cpu_seconds(run_dir):
    """CPU seconds of the sessions of a run that finished (exit 0), and the
    number of its sessions that did not record theirs: each session opens an
    ``engine.SESSION.log`` and, when the engine exits, writes a line to
    ``cpu_seconds.txt``; a session killed with its engine leaves the log and
    no line, so the total is then a lower bound (and says so)."""
    total, recorded = 0.0, set()
    run_dir = pathlib.Path(run_dir)
    path = run_dir / "cpu_seconds.txt"
    if path.exists():
        for line in path.read_text().splitlines():
            words = line.split()
            if len(words) >= 5:
                recorded.add(words[0])
                if words[4] == "0":
                    total += float(words[1])
    sessions = {f.name[len("engine."):-len(".log")] for f in run_dir.glob("engine.*.log")}
    return total, len(sessions - recorded)


def run_frames(profile, point, run_dir, period):
    """A run's bed info, swimmer IDs and dumped frames ({frame number: frame},
    :func:`dump_frames`)."""
    from .. import beds
    engine, _ = parse_setting(point.engine)
    bed = pathlib.Path(run_dir).resolve().parents[5] / point.bed(profile)
    info = beds.read_info(beds.info_path(bed))
    ids = [int(info["swimmer_anterior"]), int(info["swimmer_posterior"])]
    return info, ids, dump_frames(run_dir, engine, period, int(profile.get("frames", 1)))


def write_result(profile, point, run_dir, strokes):
    """The result file: the first ``strokes`` rows of the stroke file, with metadata,
    and the swimmer's vertical drift dy per stroke (from the dumps).

    The file is written under a temporary name, sealed with its last line
    (:data:`SEAL`: its row count and the SHA-256 of the text above), read
    back by :func:`read_result` and only then renamed: a result that exists
    is whole, and one that the reader would refuse is never written."""
    from ..strokes import read_strokes
    engine, setting = parse_setting(point.engine)
    s = read_strokes(_stroke_file(run_dir, engine))
    frames = int(profile.get("frames", 1))
    info, ids, by_frame = run_frames(profile, point, run_dir, s.params["period"])
    track = swimmer_track(run_dir, engine, ids, s.params["period"], frames, by_frame)
    dy = stroke_drift(track, strokes, frames, start_y=info.get("swimmer_y"))
    void, top = stroke_void(by_frame, ids, strokes, frames, point.dplus, profile.get("void"))
    rows = [[s[c][i] for c in s.columns] + [dy[i], void[i], top[i]] for i in range(strokes)]
    path = pathlib.Path(run_dir) / RESULT
    cpu, lost = cpu_seconds(run_dir)
    comments = [f"{MAGIC} profile {profile['name']}",
                f"case {point.case}", f"engine {engine}", f"setting {point.engine}",
                f"dplus {_text(point.dplus)}", f"frequency {_text(point.frequency)}",
                f"seed {point.seed}", f"strokes {strokes}",
                f"period {_text(s.params['period'])}",
                f"cpu_seconds {cpu!r}", f"cpu_lost_sessions {lost}"]
    comments.append("dy: the swimmer midpoint's vertical drift over the stroke (dumps)")
    comments.append("void: the void area around the swimmer, mean over the stroke's frames "
                    f"(sandswim.packing; {dict(VOID_DEFAULTS, **profile.get('void', {}))})")
    comments.append("top: the bed's top (the highest grain's), mean over the stroke's frames; "
                    "under the lid, the lid's height")
    text = seal(_csv_text(list(s.columns) + ["dy", "void", "top"], rows, comments))
    tmp = path.with_name(f"{RESULT}.tmp.{os.getpid()}")
    try:
        tmp.write_text(text, encoding="utf-8")
        try:
            read_result(tmp, point, name=path)
        except BadResult as e:
            raise SweepError(f"{point.dir}: {engine}'s strokes make no valid result, none "
                             f"written: {e.why}") from None
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def _csv_text(header, rows, comments):
    """A CSV table as text: ``# `` comment lines, the header, the rows (floats
    as their shortest round trip, as :func:`sandswim.crosscheck.write_csv`)."""
    buf = io.StringIO()
    for c in comments:
        buf.write(f"# {c}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([repr(float(x)) if isinstance(x, float) else str(x) for x in r])
    return buf.getvalue()


def seal(text):
    """``text`` with its seal as the last line: ``# complete: N rows, sha256 HEX``
    (N data rows, HEX the SHA-256 of ``text``).

    Example:
        >>> seal("# x\\na\\n1\\n").splitlines()[-1][:27]
        '# complete: 1 rows, sha256 '
    """
    rows = sum(1 for line in text.splitlines() if line and not line.startswith("#")) - 1
    return text + f"{SEAL} {rows} rows, sha256 {hashlib.sha256(text.encode()).hexdigest()}\n"


def require_observables(path, rows, fix):
    """A result or table written by an older sandswim lacks a column: say which,
    and what remakes it (``fix``, after `sandswim sweep refresh`)."""
    lacking = [o for o in OBSERVABLES if rows and o not in rows[0]]
    if lacking:
        raise SweepError(f"{path} has no column {', '.join(lacking)}: it was written by an "
                         f"older sandswim; `sandswim sweep refresh` {fix}")


class BadResult(SweepError):
    """A result file that :func:`read_result` refuses: ``path`` and ``why``."""

    def __init__(self, path, why):
        self.path, self.why = pathlib.Path(path), why
        super().__init__(f"{path}: {why}")


MAGIC = "sandswim sweep result:"           # the first line's words, after '# '
SEAL = "# complete:"                       # the last line's, written last (seal)
# the metadata every result carries, and those of them that are numbers
META = ("case", "engine", "setting", "dplus", "frequency", "seed", "strokes", "period",
        "cpu_seconds")
META_NUMBERS = ("dplus", "frequency", "seed", "strokes", "period", "cpu_seconds")
# columns measured on the dumps: NaN for a stroke with a dumped frame missing
# (stroke_void, stroke_drift); every stroke-file column must be finite
MAY_BE_NAN = ("dy", "void", "top")


def read_result(path, point=None, name=None):
    """A run's result file, proved whole and finite: (metadata dict, rows as dicts).

    The one reader of ``result.csv`` (gather, refresh, figures, the check
    before a sweep).  Refused, with :class:`BadResult` naming the file and
    what is wrong: a file that cannot be read, is binary or empty, does not
    start with the result's ``# sandswim sweep result:`` line or lacks a
    metadata line; whose seal (the last line, :func:`seal`) does not match
    its text; whose last line is cut; whose rows are not the strokes
    1..``strokes`` of its metadata, each with every column; or whose stroke
    columns (dx, W, V, E, the works) hold a value that is not a finite number.
    With ``point`` (a :class:`~sandswim.sweep.profile.Point`), also a result
    of another run (its case, setting, D+, F or seed differ).

    A result written before the seal (sandswim before issue 19, such as the
    committed ``results/sweep/paper_subset/runs``) has none: it passes on the
    checks above, which find a cut row (the row count or the cut line) but
    not a changed digit.  ``sandswim sweep refresh`` writes it again sealed.
    ``name``: the path to name in messages (the file's own by default).
    """
    path = pathlib.Path(path)
    name = pathlib.Path(name) if name is not None else path

    def bad(why):
        raise BadResult(name, why)
    if path.exists() and not path.is_file():
        bad("is not a regular file")          # a folder, a device: nothing to read
    try:
        data = path.read_bytes()
    except OSError as e:
        bad(f"cannot be read ({e.strerror})")
    if not data:
        bad("is empty")
    if b"\0" in data:
        bad("is a binary file, not a sweep result")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        bad(f"is not text (byte {data[e.start]:#04x} at offset {e.start})")
    lines = text.split("\n")
    if not lines[0].startswith(f"# {MAGIC}"):
        bad(f"is not a sweep result (its first line is not '# {MAGIC} ...')")
    if lines[-1]:
        bad("ends inside a line (cut short: no newline at its end)")
    lines.pop()
    sealed = None
    if lines[-1].startswith(SEAL):
        m = re.fullmatch(re.escape(SEAL) + r" (\d+) rows, sha256 ([0-9a-f]{64})", lines[-1])
        body = text[:len(text) - len(lines[-1]) - 1]
        if m is None:
            bad(f"has a damaged seal line {lines[-1][:80]!r}")
        if hashlib.sha256(body.encode()).hexdigest() != m.group(2):
            bad("does not match its seal (changed or damaged after it was written)")
        sealed = int(m.group(1))
        lines.pop()
    meta, k = {}, 0
    while k < len(lines) and lines[k].startswith("#"):
        key, _, value = lines[k][1:].strip().partition(" ")
        meta.setdefault(key, value)
        k += 1
    for key in META:
        if key not in meta:
            bad(f"has no '# {key}' line (not a whole sweep result)")
    for key in META_NUMBERS:
        try:
            v = float(meta[key])
        except ValueError:
            v = math.nan
        if not math.isfinite(v):
            bad(f"'# {key} {meta[key]}' is not a finite number")
    strokes = float(meta["strokes"])
    if strokes != int(strokes) or strokes < 1:
        bad(f"'# strokes {meta['strokes']}' is not a whole number of strokes >= 1")
    strokes = int(strokes)
    table = list(csv.reader(lines[k:]))
    if not table:
        bad("has no header line (cut short)")
    header, body_rows = table[0], table[1:]
    lacking = [o for o in OBSERVABLES if o not in header]
    if any(o not in MAY_BE_NAN for o in lacking) or not set(_model.STROKE_COLUMNS) <= set(header):
        bad(f"has no column {', '.join(lacking or _model.STROKE_COLUMNS)} in its header "
            f"{','.join(header)[:80]!r}")
    if lacking:
        bad(f"has no column {', '.join(lacking)}: it was written by an older sandswim; "
            "`sandswim sweep refresh` derives it again from its run folder")
    if sealed is not None and sealed != len(body_rows):
        bad(f"holds {len(body_rows)} rows, its seal says {sealed}")
    if len(body_rows) != strokes:
        bad(f"holds {len(body_rows)} stroke rows where its '# strokes' line says {strokes} "
            "(cut short or damaged)")
    rows = []
    for i, r in enumerate(body_rows, start=1):
        if len(r) != len(header):
            bad(f"row {i} has {len(r)} values for the {len(header)} columns (cut or damaged)")
        row = {}
        for col, v in zip(header, r):
            try:
                x = float(v)
            except ValueError:
                bad(f"row {i}, column {col}: {v[:40]!r} is not a number")
            if col not in MAY_BE_NAN and not math.isfinite(x):
                bad(f"row {i}, column {col} is {v}: a stroke's value must be finite")
            row[col] = x
        if row["stroke"] != i:
            bad(f"row {i} is stroke {row['stroke']:g} (the rows are strokes 1..{strokes})")
        rows.append(row)
    if point is not None:
        want = {"case": point.case, "setting": point.engine, "dplus": _text(point.dplus),
                "frequency": _text(point.frequency), "seed": str(point.seed)}
        for key, value in want.items():
            have = meta[key] if key in ("case", "setting") else _text(float(meta[key]))
            if key == "seed":
                have = str(int(float(meta[key])))
            if have != value:
                bad(f"is the result of another run: '# {key} {meta[key]}', this run's "
                    f"{key} is {value}")
    return meta, rows


def refused_results(profile, out=".", case=None, engines=None):
    """[(point, BadResult)] for every result file of the grid that exists and
    :func:`read_result` refuses."""
    out = pathlib.Path(out)
    found = []
    for p in points(profile, case, engines):
        f = out / p.result
        if os.path.lexists(f):
            try:
                read_result(f, p, name=p.result)
            except BadResult as e:
                found.append((p, e))
    return found


def set_aside(path):
    """Rename a refused result to ``result.csv.refused`` (``.refused.2``, ... if
    taken), so that its run is done again and nothing is lost; returns the name."""
    path = pathlib.Path(path)
    target, k = path.with_name(path.name + ".refused"), 1
    while os.path.lexists(target):
        k += 1
        target = path.with_name(f"{path.name}.refused.{k}")
    os.replace(path, target)
    return target


OBSERVABLES = ("dx", "W", "V", "E", "WA_A", "WA_B", "WA_C", "WA_D",
               "WP_A", "WP_B", "WP_C", "WP_D", "dy", "void", "top")


def progress(profile, out, case=None, engines=None):
    """How far a profile's sweep is under the results folder ``out``, beside
    its cost model (`sweep size --out`): {(case, engine): {"runs", "done",
    "cpu_hours", "lower_bound", "model_done", "model_left"}}.

    ``cpu_hours`` is the finished runs' own CPU (each result's ``cpu_seconds``;
    ``lower_bound`` when a session of one was killed before it recorded its
    CPU), ``model_done`` the model's hours for the same runs, so that their
    ratio says how far the model is off; ``model_left`` the model's hours for
    the runs without a result.  A result that cannot be read, or of fewer
    strokes than the profile's, counts as not done (as in ``gather``).
    """
    from .profile import run_cost
    rows = {}
    for p in points(profile, case, engines):
        r = rows.setdefault((p.case, p.engine), {"runs": 0, "done": 0, "cpu_hours": 0.0,
                                                 "lower_bound": False, "model_done": 0.0,
                                                 "model_left": 0.0})
        model = run_cost(profile, p)[0] / 3600.0
        r["runs"] += 1
        path = pathlib.Path(out) / p.result
        try:
            meta = read_result(path, p)[0] if path.exists() else None
        except BadResult:
            meta = None
        if meta is not None and int(float(meta["strokes"])) != int(profile["strokes"]):
            meta = None                 # run to the profile's strokes again, as gather says
        if meta is None:
            r["model_left"] += model
            continue
        r["done"] += 1
        r["model_done"] += model
        r["cpu_hours"] += float(meta.get("cpu_seconds", "nan")) / 3600.0
        r["lower_bound"] |= float(meta.get("cpu_lost_sessions", 0)) > 0
    return rows
