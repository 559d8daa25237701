"""A sweep's tables: mean +- SEM per engine setting, D+ and F over the runs'
results (``gather``), and results derived again from their run folders
(``refresh``).
"""

import pathlib

from .results import OBSERVABLES, BadResult, read_result, write_result
from .profile import SweepError, points
from ..stats import seed_mean_sem


def refresh(profile, out=".", case=None, engines=None):
    """Derive every finished run's result file again from its run folder (the
    stroke file and the dumps), running no engine: after the analysis changed
    (the void's ruler, the drift).  The strokes kept are the result's own, so a
    refreshed result holds the same stroke rows.  Returns the files rewritten.
    A result that :func:`read_result` refuses is an error (its strokes are not
    known): ``sandswim sweep`` sets it aside and runs it again."""
    out = pathlib.Path(out)
    done = []
    for p in points(profile, case, engines):
        f = out / p.result
        if f.exists():
            try:
                meta, _ = read_result(f, p)
            except BadResult as e:
                raise SweepError(f"refused {e}; `sandswim sweep` sets it aside and runs it "
                                 "again") from None
            done.append(write_result(profile, p, out / p.dir, int(meta["strokes"])))
    return done


def gather(profile, out=".", case=None, engines=None, allow_missing=False):
    """The case's table (``tables/CASE.csv``): mean +- SEM per engine, D+ and F.

    The first ``discard`` strokes of each run are dropped (the transient).
    Missing runs are an error unless ``allow_missing`` (then the table says
    which are missing and is named ``CASE.partial.csv``).  Every result is
    read by :func:`read_result`: one it refuses (cut, damaged, not finite,
    another run's) or one of another number of strokes than the profile's
    is an error that names it, or with ``allow_missing`` a missing run that
    the partial table names with the reason.
    """
    from ..crosscheck import write_csv
    out = pathlib.Path(out)
    discard = int(profile.get("discard", 0))
    paths = {}
    for c in ([case] if case else list(profile["cases"])):
        groups, missing, refused = {}, [], []
        for p in points(profile, c, engines):
            f = out / p.result
            if not f.exists():
                missing.append(p.result)
                continue
            try:
                meta, rows = read_result(f, p, name=p.result)
                why = None
            except BadResult as e:
                why = (f"refused {e}; `sandswim sweep` sets a damaged result aside and "
                       "runs it again")
            if why is None and int(meta["strokes"]) != int(profile["strokes"]):
                why = (f"{p.result} holds {meta['strokes']} strokes, the profile asks for "
                       f"{profile['strokes']}: `sandswim sweep` runs it to the profile's strokes")
            if why is not None:
                if not allow_missing:
                    raise SweepError(why)
                missing.append(p.result)
                refused.append(why)
                continue
            key = (p.engine, p.dplus, p.frequency)
            groups.setdefault(key, []).append((p.seed, meta, rows[discard:]))
        if missing and not allow_missing:
            raise SweepError(f"{len(missing)} runs of case {c} have no result yet, e.g. "
                             f"{missing[0]}")
        header = ["engine", "dplus", "F", "period", "seeds", "strokes", "sem_over",
                  "cpu_seconds", "cpu_lost_sessions"]
        for o in OBSERVABLES:
            header += [o, f"{o}_sem"]
        table = []
        for (engine, dplus, f), runs in sorted(groups.items()):
            meta = runs[0][1]
            row = [engine, dplus, f, float(meta["period"]), len(runs),
                   sum(len(r) for _, _, r in runs), None,
                   sum(float(m["cpu_seconds"]) for _, m, _ in runs),
                   sum(int(m.get("cpu_lost_sessions", 0)) for _, m, _ in runs)]
            for o in OBSERVABLES:
                m, e, over = seed_mean_sem([[r[o] for r in rows] for _, _, rows in runs])
                row[6] = over
                row += [m, e]
            table.append(row)
        name = f"{c}.partial.csv" if missing else f"{c}.csv"
        comments = [f"sandswim sweep table: profile {profile['name']}, case {c}",
                    f"mean +- SEM over strokes {discard + 1}..{profile['strokes']} of each run; "
                    "sem_over: seeds (SEM of the seeds' means) or strokes (one seed)",
                    "V = dx / (4T), E = S dx / W (S = the swimmer's largest area), F = D+/4T",
                    "cpu_seconds: the runs' engine CPU, a lower bound where cpu_lost_sessions "
                    "> 0 (sessions killed before they recorded theirs)"]
        if missing:
            comments.append(f"PARTIAL: {len(missing)} runs missing: " + " ".join(missing))
        for why in refused:
            comments.append(f"counted missing: {why}")
        target = out / "tables" / name
        write_csv(target, header, table, comments)
        # the other table of the case is stale.  A complete table, when runs are
        # missing now (the profile grew, or results were lost), would be read
        # before this partial one: it is set aside as CASE.csv.stale, as the
        # sweep sets aside a table made from a refused result.  A partial table,
        # once every run is in, is removed.
        stale = out / "tables" / (f"{c}.csv" if missing else f"{c}.partial.csv")
        if stale.exists():
            if missing:
                stale.replace(stale.with_name(stale.name + ".stale"))
            else:
                stale.unlink()
        paths[c] = target
    return paths


def case_tables(profile, folder):
    """({case: table path}, [cases whose table is partial]) of a results folder:
    a complete table before a partial one; an error if there is none."""
    folder = pathlib.Path(folder)
    tables, partial = {}, []
    for case in profile["cases"]:
        for name in (f"{case}.csv", f"{case}.partial.csv"):
            if (folder / "tables" / name).exists():
                tables[case] = folder / "tables" / name
                if name.endswith(".partial.csv"):
                    partial.append(case)
                break
    if not tables:
        raise SweepError(f"no table under {folder / 'tables'}: run the sweep first")
    for case, table in tables.items():
        _check_fresh(profile, folder, case, table)
    return tables, partial


def _check_fresh(profile, folder, case, table):
    """A table must not outlive the results it was gathered from: where the
    folder holds the case's runs (a committed folder of tables alone does
    not), every result the table counted must still be there.  A complete
    table counted every run; a partial one every run its PARTIAL line does
    not name."""
    if not (folder / "runs" / case).is_dir():
        return
    said = set()
    for line in table.read_text().splitlines():
        if not line.startswith("#"):
            break
        if line.startswith("# PARTIAL:"):
            said = set(line.split(":", 2)[2].split())
    gone = [p.result for p in points(profile, case)
            if p.result not in said and not (folder / p.result).exists()]
    if gone and not _lost_runs(profile, folder, case, table):
        # every point still has the runs the table counted: the profile grew
        # (more seeds or F) after the table was gathered, no result was lost
        raise SweepError(f"{table}: the table is older than the profile: the profile holds "
                         f"{len(gone)} run(s) more than the table counted, with no result "
                         f"yet, e.g. {gone[0]}; run the sweep, or gather a partial table "
                         "(`sandswim sweep gather --allow-missing`)")
    if gone:
        raise SweepError(f"{table}: the table outlived its results: {len(gone)} run(s) it "
                         f"was gathered from have no result now, e.g. {gone[0]} (removed or "
                         "set aside since); gather it again (`sandswim sweep gather "
                         "--allow-missing`) or run the sweep")


def _lost_runs(profile, folder, case, table):
    """The points of a table ((engine, D+, F)) for which fewer results are there
    now than the seeds its row counted."""
    from ..crosscheck import read_csv
    present = {}
    for p in points(profile, case, list(profile["engines"])):   # a table may hold any engine
        if (folder / p.result).exists():
            key = (p.engine, float(p.dplus), float(p.frequency))
            present[key] = present.get(key, 0) + 1
    lost = []
    for r in read_csv(table):
        key = (r["engine"], float(r["dplus"]), float(r["F"]))
        if present.get(key, 0) < int(r["seeds"]):
            lost.append(key)
    return lost
