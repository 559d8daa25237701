"""What a sweep checks before Snakemake starts: the output folder can be
written, every existing result is whole (a refused one is set aside, so
that Snakemake runs it again), and a sweep above the cost limit is
confirmed.

``python3 -m sandswim sweep`` (the run verb) calls :func:`before_sweep`;
the profile itself is checked when it is loaded
(:func:`~sandswim.sweep.profile.load_profile`, every verb).
"""

import os
import pathlib
import sys

from .profile import COST_LIMIT_CORE_HOURS, SweepError, estimate_cost, points
from .results import refused_results, set_aside


def check_out(out, create=True):
    """The output folder exists (made if need be) and can be written, or a
    :class:`SweepError` naming it.  ``create`` False (a dry run, which creates
    nothing): a missing folder is checked by its nearest existing parent."""
    out = pathlib.Path(out)
    if not create and not out.exists():
        parent = next((p for p in out.absolute().parents if p.exists()), None)
        if parent is None or not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
            raise SweepError(f"--out {out}: cannot make the results folder (its parent "
                             f"{parent} cannot be written)")
        return out
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise SweepError(f"--out {out}: cannot make the results folder ({e.strerror})") from None
    if not out.is_dir():
        raise SweepError(f"--out {out}: is not a folder")
    if not os.access(out, os.W_OK | os.X_OK):
        raise SweepError(f"--out {out}: the results folder cannot be written (permission "
                         "denied); give another with --out")
    return out


def set_aside_refused(profile, out, case=None, engines=None, dry_run=False, say=None):
    """Set aside every result of the grid that :func:`read_result` refuses
    (renamed ``result.csv.refused``, nothing deleted), so that the sweep runs
    it again; each is said on stderr with the reason.  The table of its case
    is set aside with it (``tables/CASE.csv.stale``): a table made from a
    refused result must not outlive it, and Snakemake would not remake a table
    that exists.  In a dry run they are only said.  Returns [(point, reason)]."""
    say = say or (lambda text: print(f"sandswim sweep: {text}", file=sys.stderr, flush=True))
    out = pathlib.Path(out)
    found = refused_results(profile, out, case, engines)
    for point, e in found:
        if dry_run:
            say(f"refused {e}; a sweep would set it aside and run it again")
        else:
            target = set_aside(out / point.result)
            say(f"refused {e}; set aside as {target.name}, its run is done again")
    for c in sorted({p.case for p, _ in found}):
        for name in (f"{c}.csv", f"{c}.partial.csv"):
            table = out / "tables" / name
            if table.exists():
                if dry_run:
                    say(f"tables/{name} was made from a refused result: a sweep would set it "
                        "aside and gather it again")
                else:
                    os.replace(table, table.with_name(name + ".stale"))
                    say(f"tables/{name} was made from a refused result: set aside as "
                        f"{name}.stale, gathered again")
    return [(p, e.why) for p, e in found]


def confirm_cost(profile, case=None, engines=None, out=".", yes=False, dry_run=False,
                 ask=None, interactive=None):
    """A sweep whose estimate (:func:`estimate_cost`, the runs still to do) is
    above :data:`COST_LIMIT_CORE_HOURS` runs only when confirmed: ``yes``
    (``--yes``), or a "y" at the prompt on a terminal.  Without a terminal it
    is refused with a message that says how to override; a dry run only warns.
    Returns the estimate in core-hours."""
    hours, unrated, todo = estimate_cost(profile, case, engines, out)
    if hours <= COST_LIMIT_CORE_HOURS:
        return hours
    guess = f"; {unrated} of them without a measured rate, guessed" if unrated else ""
    what = (f"the sweep's {todo} runs to do are about {hours:,.0f} core-hours (the profile's "
            f"cpu_per_time{guess}), above the limit of {COST_LIMIT_CORE_HOURS:g} core-hours")
    if yes:
        print(f"sandswim sweep: {what}; --yes: running it", file=sys.stderr, flush=True)
        return hours
    if dry_run:
        print(f"sandswim sweep: warning: {what}; a sweep asks to confirm it (or --yes)",
              file=sys.stderr, flush=True)
        return hours
    if interactive is None:
        interactive = sys.stdin.isatty()
    if not interactive:
        raise SweepError(f"{what}: nothing run; confirm with --yes (`sandswim sweep ... --yes`), "
                         "or check the profile's strokes, seeds and grid with `sandswim sweep "
                         "size`")
    ask = ask or input
    print(f"sandswim sweep: {what}.", file=sys.stderr, flush=True)
    answer = ask("Run it? [y/N] ").strip().lower()
    if answer not in ("y", "yes"):
        raise SweepError(f"not confirmed ({answer or 'no answer'!r}): nothing run")
    return hours


def check_outputs(profile, case=None, engines=None, out="."):
    """Every run's scene within the model's output bounds (``scene.bounds``,
    ``src/model/output_bounds.h``), before anything runs: a profile whose
    ``strokes`` or ``frames`` would make one run write more checkpoints or
    frames than the bound is refused here, naming the profile's key, instead
    of each run dying later.  One scene per engine setting, D+ and F (the
    seeds share their outputs)."""
    from ..scene import SceneError
    from ..scene.bounds import output_problems
    from .profile import parse_setting
    from .run import run_scene
    seen = set()
    for p in points(profile, case, engines):
        key = (p.case, p.engine, p.dplus, p.frequency)
        if key in seen:
            continue
        seen.add(key)
        try:
            scene = run_scene(profile, p, p.dir, int(profile["strokes"]), out=out)
            problems = output_problems(scene, parse_setting(p.engine)[0])
        except SceneError as e:
            problems = [str(e)]
        if problems:
            raise SweepError(f"profile '{profile['name']}': the run {p.dir} would not start "
                             f"(strokes {profile['strokes']}, frames {profile.get('frames', 1)}): "
                             f"{problems[0]}")


def before_sweep(profile, case=None, engines=None, out=None, dry_run=False, yes=False):
    """The run verb's checks, in order: the results folder, the results in it,
    the cost.  Returns the output folder."""
    from .workflow import default_out
    out = check_out(pathlib.Path(out) if out else default_out(profile), create=not dry_run)
    set_aside_refused(profile, out, case, engines, dry_run)
    confirm_cost(profile, case, engines, out, yes, dry_run)
    check_outputs(profile, case, engines, out)
    return out


def size_warning(total):
    """`sweep size`'s warning for a total above :data:`COST_LIMIT_CORE_HOURS`, or None."""
    if total <= COST_LIMIT_CORE_HOURS:
        return None
    return (f"sandswim sweep size: warning: {total:,.0f} core-hours is above the limit of "
            f"{COST_LIMIT_CORE_HOURS:g} core-hours; `sandswim sweep` asks to confirm it "
            "(--yes confirms it without asking)")
