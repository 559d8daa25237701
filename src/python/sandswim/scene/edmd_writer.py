"""The EDMD scene of a scene (``docs/edmd.md``): the writer of ``NAME.edmd``.

:func:`edmd_items` is the scene's EDMD keys in order, each with its comment:
the scene's own EDMD keys, then the ones derived from the scene's other keys
(the period from F, the run's length, the stroke, thermo, dump and checkpoint
files and their intervals), checked together by the EDMD engine's own parser.
A scene without a swimmer runs for its ``duration`` and dumps ``frames``
frames over it.  :func:`edmd_scene` is the file's text.
"""

from . import bounds
from .model import DEM_KEYS, SCENE_KEYS, SceneError, _edmd, _fmt

__all__ = ["edmd_items", "edmd_keys", "edmd_scene"]

# the scene's output keys, which the writer turns into the engine's file names
OUTPUT_KEYS = ("strokes", "dump", "thermo", "checkpoint")


def edmd_items(scene):
    """[(key, (text, comment))] of the scene's EDMD scene, validated."""
    s = scene
    bounds.check_outputs(s, "edmd")
    items = []
    for key, (text, _, comment) in s._keys.items():
        if key in DEM_KEYS or key in SCENE_KEYS or key in OUTPUT_KEYS:
            continue
        items.append((key, (text, comment)))
        if key == "data" and not s.has("bed_info"):
            items.append(("bed_info", (s.bed_info_file,
                                       "the bed's numbers: lid, swimmer IDs and D+")))
    if s.swimmer and not s.has("period"):
        src = "dplus" if s.has("dplus") else f"bed_info swimmer_dplus {_fmt(s.dplus)}"
        items.append(("period", (_fmt(s.period), f"T = D+/(4F): {src}, F {s.get('frequency')}")))
    if s.swimmer:
        items.append(("run_time", (_fmt(s.duration),
                                   f"{s.run_strokes} strokes of 4T" +
                                   (f" after the start {s.get('start')}" if s.start else ""))))
        items.append(("strokes", (s.output("strokes", "edmd"), "one row per stroke")))
    else:
        items.append(("run_time", (_fmt(s.duration), "the scene's duration (no swimmer)")))
    if s.get("thermo_every") is None:
        if s.swimmer:
            items.append(("thermo_every", (_fmt(s.period), "once a phase")))
        else:
            items.append(("thermo_every", (_fmt(s.frame_time), "once a frame")))
    if s.output("thermo", "edmd"):
        items.append(("thermo", (s.output("thermo", "edmd"), "")))
    dump = s.output("dump", "edmd")
    if dump:
        items.append(("dump_every", (_fmt(s.frame_time),
                                     f"{s.frames} frame(s) a phase" if s.swimmer else
                                     f"{s.frames} frame(s) over the run")))
        items.append(("dump", (dump, "LAMMPS text dump")))
    checkpoint = s.output("checkpoint", "edmd")
    if checkpoint:
        every = s.restart_every
        items.append(("checkpoint_every", (_fmt(every * 4.0 * s.period),
                                           f"restart_every {_fmt(every)} stroke(s) of 4T")))
        items.append(("checkpoint", (checkpoint, "resume: --resume " + checkpoint)))
    # the one parser: every key, together
    mod = _edmd()
    try:
        mod.scene_text({k: v[0] for k, v in items})
    except mod.InputError as e:
        raise SceneError(f"{s.source}: the EDMD scene: {e}") from None
    return items


def edmd_keys(scene):
    """The EDMD scene as an ordered dict key -> text (validated by sandswim._edmd)."""
    return {k: v[0] for k, v in edmd_items(scene)}


def edmd_scene(scene):
    """The EDMD scene file text (docs/edmd.md)."""
    s = scene
    edmd_file = f"{s.name}.edmd"
    what = f"{s.run_strokes} strokes" if s.swimmer else f"{_fmt(s.duration)} time units"
    out = s.written_by("EDMD scene", "edmd", edmd_file, lambda src: [
        f"# (edit {src} and regenerate; tests/python/test_scene.py checks that the",
        "# committed one is current)."])
    out += [
        f"#   {s._bin('sandswim-edmd')} {edmd_file}"
        f"{' ' * max(1, 27 - len(edmd_file))}# {what}"]
    if s.swimmer:
        out.append(f"#   {s._bin('sandswim-edmd')} {edmd_file} --set period=6")
    out.append("")
    for key, (text, comment) in edmd_items(s):
        line = f"{key} {text}"
        if comment:
            line = f"{line:<27} # {comment}"
        out.append(line)
    return "\n".join(out) + "\n"
