"""A scene's output intervals against the bounds of the model (``src/model/output_bounds.h``).

Both engines refuse a run that would write more outputs than the bound of
their kind (``sandswim._model.OUTPUT_BOUNDS``: dump frames and thermo lines
are *records*, restart files, checkpoints and pictures *files*); the scene
tool checks the scene's keys before it writes an engine's input, and the
LAMMPS deck checks them again after its ``-var`` knobs (:func:`deck_lines`),
so ``-var restart_every 0.001`` is refused by the deck as
``restart_every 0.001`` is by the scene.

Example:
    >>> from sandswim.scene import Scene
    >>> s = Scene(data="bed.data", swimmer=True, frequency=0.125, run_strokes=3,
    ...           restart_every=0.0001, bed_info_values={"swimmer_dplus": 6.0})
    >>> print(output_problems(s)[0])  # doctest: +ELLIPSIS
    Scene(): restart_every 0.0001 would write 30000 restart files over 3 strokes, ...
"""

from .. import _model
from .model import SceneError, _fmt, _number, _switch

__all__ = ["output_problems", "check_outputs", "deck_lines", "LAMMPS_MAX_STEPS", "BOUNDS"]

BOUNDS = _model.OUTPUT_BOUNDS
# LAMMPS counts the steps of dump, thermo and restart intervals in an int
LAMMPS_MAX_STEPS = 2147483647


def _count_problem(scene, key, count, kind, what, advice):
    """The message when ``count`` outputs of ``kind`` exceed the bound (None if fine)."""
    bound = BOUNDS[kind]
    if count <= bound:
        return None
    return (f"{scene.where(key)}: {key} {scene.get(key, '')} would write {_fmt(count)} {what}, "
            f"more than the bound of {_fmt(bound)} {kind} a run (src/model/output_bounds.h): "
            f"{advice}")


def output_problems(scene, engine=None):
    """The scene's intervals that break a bound, as messages naming the key (engine: None
    for both, or "lammps" / "edmd" for the outputs that engine writes)."""
    s = scene
    out = []
    strokes = s.run_strokes if s.swimmer else None
    span = f"{strokes} stroke{'s' if strokes != 1 else ''}" if s.swimmer else \
        f"the run's {_fmt(s.duration)} time units"
    if s.output("checkpoint", "lammps") and s.restart_every > 0.0:
        files = "restart files" if engine != "edmd" else "checkpoints"
        why = _model.output_interval_problem("restart_every", s.get("restart_every", "1"),
                                             s.restart_every, float(strokes), "files", files,
                                             span)
        if why:
            out.append(f"{s.where('restart_every')}: {why}")
    frames = 4 * s.frames * strokes if s.swimmer else s.frames
    if s.output("dump", "lammps"):
        most = int(BOUNDS['records'] // (frames / s.frames))
        p = _count_problem(s, "frames", frames, "records",
                           f"dump frames over {span}" if s.swimmer else "dump frames",
                           f"use frames of at most {most}" if most >= 1 else
                           "even frames 1 (a frame a phase) is too many: run fewer strokes "
                           "(run_strokes), or no dump")
        if p:
            out.append(p)
    if engine != "edmd" and _switch(s.get("image", "yes")):
        p = _count_problem(s, "frames", frames, "files", f"pictures (image yes) over {span}",
                           "image no, or fewer frames")
        if p:
            out.append(p)
    if s.has("thermo_every"):
        every = _number(s.get("thermo_every"))
        why = _model.output_interval_problem("thermo_every", s.get("thermo_every"), every,
                                             s.duration, "records", "thermo lines",
                                             f"the run's {_fmt(s.duration)} time units")
        if why:
            out.append(f"{s.where('thermo_every')}: {why}")
    return out


def check_outputs(scene, engine=None):
    """Raise SceneError with the first of :func:`output_problems`."""
    problems = output_problems(scene, engine)
    if problems:
        raise SceneError(problems[0])


def stop(condition, message):
    """A deck line: print ``ERROR: message`` and quit 1 when condition holds (the pinned
    LAMMPS has no error command; ``quit 1`` ends every rank with status 1)."""
    return f'if "{condition}" then "print \'ERROR: {message}\'" "quit 1"'


def deck_lines(deck, section):
    """The deck's own checks of its intervals, after its -var knobs (section: "timing"
    or "output"); the bounds are the model's."""
    s = deck.s
    records, files = _fmt(BOUNDS["records"]), _fmt(BOUNDS["files"])
    if section == "timing":
        if not deck.swimmer:
            return [stop(f"${{frame_steps}} > {LAMMPS_MAX_STEPS}",
                         f"-var duration ${{duration}} over ${{frames}} frames gives frames of "
                         "${frame_steps} steps, more than LAMMPS counts in an interval "
                         f"({LAMMPS_MAX_STEPS})")]
        return [
            "# the stroke in steps must fit LAMMPS' step counts (an int), the bounds of the",
            "# outputs are the model's (src/model/output_bounds.h)",
            stop(f"${{stroke_steps}} > {LAMMPS_MAX_STEPS}",
                 "-var frequency ${frequency} gives a stroke 4T of $(4*v_period:%.6g) time units, "
                 "${stroke_steps} steps of at most ${dt_max}: more than LAMMPS counts in an "
                 f"interval ({LAMMPS_MAX_STEPS}); use a higher frequency or a larger timestep")]
    lines = ["# the outputs' intervals against the bounds (src/model/output_bounds.h)"]
    if s.output("dump", "lammps"):
        lines.append(stop(f"$(floor(v_nrun/v_frame_steps)) > {records}",
                          "-var frames ${frames} would write $(floor(v_nrun/v_frame_steps)) dump "
                          f"frames, more than the bound of {records} records a run "
                          "(src/model/output_bounds.h): use fewer frames"))
    lines += ['if "${image} == yes" then "variable pictures equal floor(v_nrun/v_frame_steps)" &',
              '  else "variable pictures equal 0"',
              stop(f"${{pictures}} > {files}",
                   "-var frames ${frames} with -var image yes would write ${pictures} pictures, "
                   f"more than the bound of {files} files a run (src/model/output_bounds.h): "
                   "-var image no, or fewer frames")]
    lines += [
        stop("${thermo_every} < 1", "thermo_every is less than one step of ${dt}: "
             "give a longer interval (it is rounded to whole steps)"),
        stop(f"$(floor(v_nrun/(v_thermo_every+(v_thermo_every<1)))) > {records}",
             "thermo every ${thermo_every} steps would write $(floor(v_nrun/v_thermo_every)) "
             f"thermo lines, more than the bound of {records} records a run "
             "(src/model/output_bounds.h): give a longer thermo_every")]
    return lines


def restart_lines():
    """The deck's checks of -var restart_every (after restart_steps is known)."""
    files = _fmt(BOUNDS["files"])
    return [
        stop("${restart_every} > 0 && ${restart_steps} == 0",
             "-var restart_every ${restart_every} strokes is less than one step (a stroke is "
             "${stroke_steps} steps): give at least $(1/v_stroke_steps:%.3g), or 0 for no restart "
             "files"),
        stop(f"$((v_restart_steps>0)*floor(v_nrun/(v_restart_steps+(v_restart_steps<1)))) > {files}",
             "-var restart_every ${restart_every} would write "
             "$(floor(v_nrun/v_restart_steps)) restart files over ${strokes} strokes, more "
             f"than the bound of {files} files a run (src/model/output_bounds.h): use "
             f"restart_every of at least $(v_strokes/{files}:%.4g)")]
