"""A run's result file (``result.csv``): its stroke rows, the dump measurements
and its metadata, written whole; read back with its columns checked; a
run's CPU seconds.
"""

import pathlib

from .profile import RESULT, SweepError, _text, parse_setting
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
    and the swimmer's vertical drift dy per stroke (from the dumps)."""
    from ..crosscheck import write_csv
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
    comments = [f"sandswim sweep result: profile {profile['name']}",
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
    write_csv(path, list(s.columns) + ["dy", "void", "top"], rows, comments)
    return path


def require_observables(path, rows, fix):
    """A result or table written by an older sandswim lacks a column: say which,
    and what remakes it (``fix``, after `sandswim sweep refresh`)."""
    lacking = [o for o in OBSERVABLES if rows and o not in rows[0]]
    if lacking:
        raise SweepError(f"{path} has no column {', '.join(lacking)}: it was written by an "
                         f"older sandswim; `sandswim sweep refresh` {fix}")


def read_result(path):
    """A result file: (metadata dict, rows as a list of dicts)."""
    from ..crosscheck import read_csv
    meta = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].strip().partition(" ")
            meta[key] = value
    return meta, read_csv(path)


OBSERVABLES = ("dx", "W", "V", "E", "WA_A", "WA_B", "WA_C", "WA_D",
               "WP_A", "WP_B", "WP_C", "WP_D", "dy", "void", "top")
