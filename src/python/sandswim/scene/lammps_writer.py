"""The LAMMPS deck of a scene (sandswim.scene): plain input a user can read and edit.

``Deck(scene).text()`` writes the deck section by section, each a
method: the header and its usage lines, the knobs (``variable ... index``,
the scene's values as defaults), the bed (or a killed run's restart file) and
its contact preset, the stroke timing (a whole number of steps a stroke), the
fixes (swimmer, integrator, gravity, floor, lid), the free surface's
measurements (a scene without lid), the output (restart files included) and
the run.  The model deck is examples/bulk/in.bulk.  The contact law, the
walls, the lid and the integrator are the deck writer's pieces
(:mod:`sandswim.lammps_deck`), as in every other deck of the package.

A scene without a swimmer (``swimmer off``) is a bed under gravity, walls
and maybe the lid, run for its ``duration``: no fix swimmer, no stroke file,
``frames`` dump frames over the run.

Resuming (``-var resume FILE``): the deck reads the restart file instead of
the bed, declares the pair style and every fix again with the same IDs (fix
swimmer and fix wall/lid take their state from the file; the stroke file
continues after a ``# restart after stroke K`` marker) and runs up to the
same final step as the killed run (``run N upto``).  The dump (and the free
surface's profile) go to new files, ``dump.NAME.resumed-STEP.lammpstrj``:
appending to the killed run's dump would repeat the frames it wrote past the
restart point and continue after a frame torn by the kill, so the killed
run's dump is left as it was and the two files together are the history.

Example:
    >>> from sandswim.scene import Scene
    >>> s = Scene(data="bed.data", swimmer=True, gravity=1, lid=True, frequency=0.125,
    ...           bed_info_values={"swimmer_dplus": 6.0})
    >>> deck = s.lammps_deck()
    >>> [ln for ln in deck.splitlines() if ln.startswith("variable        frequency")]
    ['variable        frequency index 0.125          # F = D+/4T']
"""

from .. import _model
from .. import lammps_deck as L
from . import bounds
from ..beds import info_path
from ..paths import relative_to, source_dir
from .model import (DECK_DEFAULT_ONLY, FIX_SWIMMER_OPTIONAL, PRESETS, SceneError, _fmt,
                    _number, _switch)

__all__ = ["Deck", "deck_checks", "lammps_deck"]


def f_sw(name):
    """fix swimmer's global output ``f_sw[n]`` of a name (``_model.SWIMMER_OUTPUTS``).

    Example:
        >>> f_sw("dx"), f_sw("F")
        ('f_sw[23]', 'f_sw[27]')
    """
    return f"f_sw[{_model.SWIMMER_OUTPUTS.index(name) + 1}]"


def preset_values(scene):
    """The numbers of the scene's contact preset (potentials/), {} if it is missing."""
    from ..presets import preset_path, read_preset
    p = preset_path(scene.get("preset", "medium"))
    return read_preset(p) if p.exists() else {}


def deck_checks(scene):
    """Keys the deck cannot honour: an error rather than a silent difference."""
    s = scene
    for key, default in DECK_DEFAULT_ONLY.items():
        if s.has(key) and (default is None or s.get(key) != default):
            raise SceneError(f"{s.where(key)}: key '{key}' {s.get(key)} has no "
                             f"counterpart in the LAMMPS deck (only its default there)")
    if s.has("restitution_grain"):
        e = _number(s.get("restitution_grain"))
        want = preset_values(s).get("restitution_grain", _model.PAPER["SAND_RESTITUTION"])
        if e != want:
            raise SceneError(
                f"{s.where('restitution_grain')}: key 'restitution_grain' "
                f"{s.get('restitution_grain')}: the DEM's preset "
                f"{s.get('preset', 'medium')} gives {_fmt(want)} (potentials/)")
    if not s.has("data"):
        raise SceneError(f"{s.source}: no data file: set 'data FILE'")
    s.duration                      # a scene without a swimmer needs its duration
    bounds.check_outputs(s, "lammps")
    if s.swimmer:
        # the stroke in whole steps must fit LAMMPS' step counts (an int)
        dt = _number(s.get("timestep", "0")) or preset_values(s).get("dt_preset")
        if dt:
            steps = 4.0 * s.period / dt
            if steps > bounds.LAMMPS_MAX_STEPS:
                key = "frequency" if s.has("frequency") else "period"
                raise SceneError(
                    f"{s.where(key)}: key '{key}' {s.get(key)} gives a stroke 4T of "
                    f"{_fmt(4.0 * s.period)} time units, {steps:.3g} steps of {_fmt(dt)}: "
                    f"more than LAMMPS counts in an interval ({bounds.LAMMPS_MAX_STEPS}); "
                    "use a higher frequency (a shorter period) or a larger timestep")


def lammps_deck(scene):
    """The scene's LAMMPS deck text (checked first: :func:`deck_checks`)."""
    deck_checks(scene)
    return Deck(scene).text()


def knob(name, value, comment=""):
    """A ``-var`` knob: ``variable NAME index VALUE   # comment`` (the comment in
    column 48, or two spaces after a long value: never glued to it).

    Example:
        >>> knob("bed", "../../beds/bed_medium_s101.data", "a bed")
        'variable        bed index ../../beds/bed_medium_s101.data  # a bed'
    """
    line = L.command("variable", name, "index", value)
    if not comment:
        return line
    return f"{line:<47}# {comment}" if len(line) < 47 else f"{line}  # {comment}"


class Deck:
    """The deck of one scene."""

    def __init__(self, scene):
        self.s = scene
        self.name = scene.name
        self.label = scene.name.replace("_", " ")
        self.file = f"in.{scene.name}"
        self.lmp = scene._bin("lmp_sandswim")
        self.data = scene.get("data")
        self.lid = scene.lid
        self.swimmer = scene.swimmer
        self.start = scene.start if self.swimmer else 0.0
        self.paper = scene.get("paper_bed")
        self.own_info = scene.bed_info_file != str(info_path(self.data))
        self.anterior = scene.get("anterior", "${swimmer_anterior}")
        self.posterior = scene.get("posterior", "${swimmer_posterior}")
        # the stroke number from the step count, after the start's steps
        step = "(step-v_start_steps)" if self.start else "step"
        self.stroke_no = f"floor({step}/v_stroke_steps)"

    def text(self):
        lines = []
        for section in (self.header, self.setup, self.knobs, self.bed, self.timing, self.fixes,
                        self.free_surface, self.output, self.run):
            lines += section()
        return "\n".join(lines) + "\n"

    # ---- sections -------------------------------------------------------------

    def header(self):
        s, f, lmp = self.s, self.file, self.lmp
        lines = s.written_by("LAMMPS deck", "deck", f, lambda src: [
            f"# (edit {src} and regenerate, or edit this deck; tests/python/test_scene.py",
            "# checks that the committed one is current)."])
        if not self.swimmer:
            return lines + [
                f"#   {lmp} -in {f}{' ' * max(1, 28 - len(f))}# {_fmt(s.duration)} time units "
                "(no swimmer)",
                f"#   {lmp} -in {f} -var duration 1 -var image no   # a short run",
                "#", ""]
        lines += [
            f"#   {lmp} -in {f}{' ' * max(1, 28 - len(f))}# D+ = {_fmt(s.dplus)}, "
            f"{s.run_strokes} strokes at F = {_fmt(s.frequency)}",
            f"#   {lmp} -in {f} -var deflate 0.25  # fast deflation (direction trick)"
            if s.has("deflate") else f"#   {lmp} -in {f} -var strokes 6 -var frequency 0.25"]
        if self.paper:
            lines.append(f"#   mpirun -np 8 {lmp} -in {f} -var scale paper   # D+ = 20 "
                         "(see README.md)")
        lines += [
            f"#   {lmp} -in {f} -var strokes 1 -var frequency 1 -var image no"
            "   # CI: one fast stroke"]
        restart = s.output("checkpoint", "lammps")
        if restart:
            stem = restart[:-2]
            lines += [
                f"#   {lmp} -in {f} -var resume {stem}.<step> -log log.resumed.lammps",
                f"#       # continue a killed run from its last {stem}.<step> (same -var knobs)"]
        lines += [
            "#",
            f"# One row per stroke on screen and in {s.output('strokes', 'lammps')}: dx, W, "
            "V = dx/4T, E = S dx/W.",
            ""]
        return lines

    def setup(self):
        return L.header() + [""]

    def knobs(self):
        s = self.s
        lines = ["# ---- knobs (override with -var NAME VALUE) ---------------------------------",
                 L.command("variable", "potentials index",
                           relative_to(s.base, source_dir() / "potentials"))]
        if self.paper:
            home = self.paper.startswith("~/")
            path = "${home}/" + self.paper[2:] if home else self.paper
            lines += [f"variable        scale index small              # small: {self.data} "
                      f"(D+ = {_fmt(s.dplus)}); paper: D+ = 20",
                      "variable        home getenv HOME",
                      f"variable        paper_bed index {path}"]
        lines.append(knob("bed", self.data, "a bed with a swimmer (python -m sandswim.beds)"
                          if self.swimmer else "a bed (python -m sandswim.beds)"))
        if self.own_info:
            lines.append(knob("bed_info", s.bed_info_file,
                              "its numbers (the bed tool's FILE.lmp)"))
        lines.append(knob("contacts", s.get("preset", "medium"),
                          f"contact preset: {'|'.join(PRESETS)} (potentials/)"))
        lines.append(knob("pair", s.get("pair", L.PAIR_STYLE),
                          "granular/disk (the plugin's kernel); granular: stock, the reference"))
        if self.swimmer:
            lines += [
                knob("strokes", s.run_strokes),
                knob("frequency", _fmt(s.frequency), "F = D+/4T"),
                knob("deflate", s.get("deflate", "1"),
                     "deflation time / T; < 1 is the fast-deflation stroke"),
                knob("steps", 0, "> 0: run to this step instead of the strokes' end")]
        else:
            lines += [knob("duration", _fmt(s.duration), "the run, in time units"),
                      knob("steps", 0, "> 0: run to this step instead of the duration's end")]
        lines += [
            knob("timestep", s.get("timestep", "0"),
                 "0: the preset's dt_preset; rounded to whole steps a stroke"
                 if self.swimmer else "0: the preset's dt_preset"),
            knob("image", "yes" if _switch(s.get("image", "yes")) else "no",
                 "PNG pictures from dump image"),
            knob("frames", s.frames, "dump/image frames per phase T" if self.swimmer
                 else "dump/image frames over the run")]
        restart = s.output("checkpoint", "lammps")
        if restart:
            lines += [
                knob("restart_every", _fmt(s.restart_every),
                     f"strokes between restart files {restart[:-2]}.<step>; 0: none"),
                "# -var resume FILE (no default): a restart file of a killed run; continue",
                "# that run to its final step (give it the killed run's other -var knobs)",
                "variable        resumed equal is_defined(variable,resume)"]
        if self.start:
            lines.append(knob("start", s.get("start"), "the stroke clock starts at this time"))
        if self.paper:
            lines.append('if "${scale} == paper" then "variable bed delete" '
                         '"variable bed index ${paper_bed}"')
        return lines + [""]

    def bed(self):
        lines = ["# ---- the bed, its numbers, and its contact preset --------------------------"]
        if self.s.output("checkpoint", "lammps"):
            lines += [
                "# -var resume FILE: the killed run's restart file instead of the bed (atoms,",
                "# box, groups, the stroke clock and ledger of fix swimmer" +
                (", the lid's state);" if self.lid else ");"),
                "# the pair style and the fixes are declared again below, with the same IDs",
                'if "${resumed}" then "read_restart ${resume}" else "read_data ${bed}"']
        else:
            lines.append("read_data       ${bed}")
        lines += [
            "include         ${bed_info}" if self.own_info else "include         ${bed}.lmp",
            "include         ${potentials}/${contacts}.lmp",
            *self.resume_check(),
            *self.bed_preset_check(),
            "group           grains type 1"]
        if self.swimmer:
            lines.append("group           swimmer type 2")
        lines += ["", *L.contact_law(style="${pair}")]
        if self.swimmer:
            lines += ["# swimmer pairs are excluded by fix swimmer, which owns those contacts; the",
                      "# small cutoff keeps the neighbor bins the bed's",
                      *L.elastic_pair("* 2", cutoff=0.5)]
        return lines + [*L.neighbor(), ""]

    def resume_check(self):
        """A restart file of another deck or bed is refused by name before anything
        else reads it (its atom types would fail the pair_coeff lines with LAMMPS'
        "Numeric index 2 is out of bounds"): it must hold this bed's atoms, the
        grains and the swimmer's two disks (fix swimmer then checks the stroke it
        was written with against this deck's)."""
        if not self.s.output("checkpoint", "lammps"):
            return []
        disks = 2 if self.swimmer else 0
        return [
            "# a restart file of this deck holds the bed's grains and the swimmer's disks",
            'if "${resumed} && $(is_defined(variable,bed_ngrains))" then &',
            f'  """if "$(count(all)) != $(v_bed_ngrains+{disks})" then "print \'ERROR: -var '
            f'resume ${{resume}} holds $(count(all)) atoms, the bed ${{bed}} of this deck '
            f'$(v_bed_ngrains+{disks}) (its grains and the swimmer): it is a restart file of '
            'another deck or bed; resume from a restart file of this deck and bed\'" "quit 1" """',
            "# the physics knobs go into the restart files: a resume with other ones is",
            "# refused, naming the knob (fix swimmer checks the stroke)",
            "fix             knobs all resume/knobs contacts ${contacts} pair ${pair} "
            "timestep ${timestep}"]

    def bed_preset_check(self):
        """A warning in the log when the bed was settled with another preset than
        the run's: its overlaps were sized for that preset's stiffness, so a
        stiffer preset bursts them (the quick sweep's hard runs on medium beds
        threw the lid to twice its height at F >= 1) and a softer one lets the
        bed sink.  Only for a bed whose info names its preset."""
        if "bed_preset" not in (self.s.bed_info or {}):
            return []
        return [
            "# a bed settled with another contact preset holds overlaps sized for that",
            "# preset: settle it with this one (python3 -m sandswim.beds ... --preset)",
            "# (a bed given with -var bed whose info does not name its preset is not checked;",
            "# an EDMD-made bed, bed_preset edmd, has no overlaps to burst)",
            'if "$(is_defined(variable,bed_preset))" then &',
            '  """if "${bed_preset} != ${contacts} && ${bed_preset} != edmd" then "print '
            '\'WARNING: the bed was settled with preset ${bed_preset}, this run uses '
            '${contacts}: its overlaps are sized for ${bed_preset}; a stiffer preset bursts '
            'them, a softer one lets the bed sink. Settle the bed with ${contacts} (python3 -m '
            'sandswim.beds bed --preset ${contacts})\'" """']

    def timing(self):
        s = self.s
        if not self.swimmer:
            return [
                "# ---- timing: the duration in whole steps, frames on whole steps -----------",
                'if "${timestep} == 0" then "variable dt equal ${dt_preset}" &',
                '  else "variable dt equal ${timestep}"',
                "timestep        ${dt}",
                "variable        frame_steps equal ceil(${duration}/${dt}/${frames})",
                'if "${steps} == 0" then "variable nrun equal ${frame_steps}*${frames}" &',
                '  else "variable nrun equal ${steps}"',
                *bounds.deck_lines(self, "timing"),
                ""]
        lines = [
            "# ---- stroke timing: a whole number of steps per stroke ---------------------",
            "variable        dplus equal " + s.get("dplus", "${swimmer_dplus}"),
            "variable        period equal v_dplus/(4.0*${frequency})",
            'if "${timestep} == 0" then "variable dt_max equal ${dt_preset}" &',
            '  else "variable dt_max equal ${timestep}"',
            "# a multiple of 4 x frames, so that every dump frame falls on a phase end",
            "# or a whole fraction of a phase, and the last frame is the final state",
            "variable        stroke_steps equal "
            "ceil(4.0*v_period/${dt_max}/(4.0*${frames}))*4*${frames}",
            "variable        phase_steps equal v_stroke_steps/4",
            "variable        dt equal 4.0*v_period/v_stroke_steps",
            "timestep        ${dt}"]
        if self.start:
            lines += ["# the clock starts after start_steps steps (start rounded to whole steps)",
                      "variable        start_steps equal round(${start}/v_dt)",
                      'if "${steps} == 0" then "variable nrun equal '
                      '${start_steps}+${strokes}*${stroke_steps}" &']
        else:
            lines.append('if "${steps} == 0" then "variable nrun equal '
                         '${strokes}*${stroke_steps}" &')
        return lines + ['  else "variable nrun equal ${steps}"',
                        "variable        frame_steps equal v_phase_steps/${frames}",
                        *bounds.deck_lines(self, "timing"),
                        ""]

    def fixes(self):
        s = self.s
        lines = ["# ---- the scene: swimmer, integrator, gravity, walls -------------------------"
                 if self.swimmer else
                 "# ---- the scene: integrator, gravity, walls ----------------------------------"]
        if self.swimmer:
            extra = [f"{key} {s.get(key)}" for key in FIX_SWIMMER_OPTIONAL if s.has(key)]
            if self.start:
                extra.append("start ${start}")
            extra.append(f"strokes {s.output('strokes', 'lammps')}")
            lines += [
                "fix             sw swimmer swimmer dplus ${dplus} period ${period} "
                f"kn {s.get('kn', '${kn_swimmer}')} &",
                f"                anterior {self.anterior} posterior {self.posterior} "
                "deflate ${deflate} " +
                " ".join(extra)]
        gravity = s.get("gravity") if _number(s.get("gravity", "0")) > 0.0 else None
        lines += [
            "# the disks' translation in the plane (frictionless disks never spin) and gravity",
            *L.integrator(gravity=gravity),
            "# the DEM stability guard (docs/fix_check_timestep_gran.rst): every 1000 steps the",
            "# timestep against each grain pair's contact time, the deepest overlap and the",
            "# travel per step; a warning (an error past the hard limits) names what to change",
            *L.guard(),
            *L.floor()]
        if self.lid:
            # lid_X of the scene is fix wall/lid's keyword X
            lines += L.lid(density=s.get("lid_density", "${bed_lid_density}"),
                           height=s.get("lid_height", "${bed_lid_height}"),
                           velocity=s.get("lid_velocity", "${bed_lid_velocity}"),
                           restitution=s.get("lid_restitution"))
        if s.has("tc"):
            lines.append(f"# tc {s.get('tc')}: the TC model is the EDMD engine's; the DEM has "
                         "no counterpart")
        if s.has("elastic_below"):
            lines.append(f"# elastic_below {s.get('elastic_below')}: the slow-impact rule is the "
                         "EDMD engine's (another cure of inelastic collapse); the DEM has no "
                         "counterpart")
        return lines

    def free_surface(self):
        if self.lid or not self.swimmer:
            return []
        lines = [ln.replace("${swimmer_anterior}", self.anterior)
                 .replace("${swimmer_posterior}", self.posterior) for ln in FREE_SURFACE]
        if self.s.output("checkpoint", "lammps"):
            # a resumed run's profile is a new file, as its dump (fix ave/time truncates)
            assert lines[-1].endswith("file surface.txt")
            lines[-1] = lines[-1].replace("surface.txt", "${surface_file}")
            lines[-2:-2] = ['if "${resumed}" then "variable surface_file string '
                            f'{resumed_name("surface.txt")}" &',
                            '  else "variable surface_file string surface.txt"']
        return lines

    def output(self):
        s = self.s
        lines = ["",
                 "# ---- output -----------------------------------------------------------------"]
        if self.swimmer:
            names = [(n, f_sw(n)[5:-1]) for n in ("stroke", "phase", "L", "D_A", "D_P", "dx", "W",
                                                   "V", "E", "F")]
            idx = dict(names)
            lines.append(f"# f_sw: [{idx['stroke']}] stroke [{idx['phase']}] phase [{idx['L']}] L "
                         f"[{idx['D_A']}] D_A [{idx['D_P']}] D_P; last stroke [{idx['dx']}] dx "
                         f"[{idx['W']}] W [{idx['V']}] V [{idx['E']}] E [{idx['F']}] F")
        if self.lid:
            lines.append("# f_lid: [1] height [2] velocity [4] pressure")
        if self.swimmer:
            lines += self.stroke_report()
        else:
            columns = "f_lid[1] f_lid[4] ke" if self.lid else "ke"
            lines += [f"thermo_style    custom step time {columns}",
                      "thermo_modify   norm no flush yes"]
        if s.has("thermo_every"):
            lines.append(f"variable        thermo_every equal round({s.get('thermo_every')}/v_dt)")
        elif self.swimmer:
            lines.append("variable        thermo_every index ${phase_steps}")
        else:
            lines.append("variable        thermo_every index ${frame_steps}")
        lines += bounds.deck_lines(self, "output")
        lines.append("thermo          ${thermo_every}")
        dump = s.output("dump", "lammps")
        restart = s.output("checkpoint", "lammps")
        if dump and restart:
            lines += ["# a resumed run's dump is a new file, named after its first step: the",
                      "# killed run's (frames past the restart point, maybe a torn last one) stays",
                      'if "${resumed}" then '
                      f'"variable dump_file string {resumed_name(dump)}" &',
                      f'  else "variable dump_file string {dump}"']
            dump = "${dump_file}"
        if dump:
            lines += [f"dump            traj all custom ${{frame_steps}} {dump} id type radius "
                      "x y vx vy",
                      "dump_modify     traj sort id"]
        lines += [
            "# the picture: disks at their real diameters, the swimmer red, framed on the box"
            if self.swimmer else "# the picture: disks at their real diameters, framed on the box",
            "variable        img_h equal 2*ceil(600*ly/lx)",
            "variable        img_zoom equal 1150*sqrt(lx*lx+ly*ly+lz*lz)/(0.63*lx*v_img_h)",
            'if "${image} == yes" then &',
            f'  "dump img all image ${{frame_steps}} {self.name}.*.png type diameter size 1200 '
            '${img_h} zoom ${img_zoom} box no 0.0" &',
            '  "dump_modify img acolor 1 tan acolor 2 red backcolor white pad 6"']
        if restart:
            lines += ["# a restart file every restart_every strokes, named after its step (none is",
                      "# overwritten); -var resume FILE continues from one",
                      "variable        restart_steps equal round(${restart_every}*${stroke_steps})",
                      *bounds.restart_lines(),
                      f'if "${{restart_steps}} > 0" then "restart ${{restart_steps}} {restart}"']
        return lines

    def stroke_report(self):
        """The stroke's row on screen (fix print at each stroke's end) and the thermo."""
        lines = ["# the stroke number from the step count (fix swimmer's f_sw[1] may still read",
                 "# the last stroke at its final step: its clock step*dt can fall short by "
                 "round-off)"]
        if self.start:
            lines.append("variable        next_stroke equal ${start_steps}+"
                         "(floor((step-${start_steps})/${stroke_steps})+1)*${stroke_steps}")
        else:
            lines.append("variable        next_stroke equal (floor(step/${stroke_steps})+1)*"
                         "${stroke_steps}")
        row = (f'"stroke $({self.stroke_no}:%3.0f)  dx $({f_sw("dx")}:%9.5f)  '
               f'W $({f_sw("W")}:%11.4f)  V $({f_sw("V")}:%9.6f)  E $({f_sw("E")}:%9.5f)  ')
        if self.lid:
            row += f'(F $({f_sw("F")}:%.4f))"'
            columns = "f_lid[1] f_lid[4] ke"
        else:
            row += 'y $(v_swimmer_height:%.3f)  burial $(v_burial:%6.3f)  dip $(v_dip:%6.3f)"'
            columns = "v_swimmer_height v_burial v_dip ke"
        shape = " ".join(f_sw(n) for n in ("stroke", "phase", "L", "D_A", "D_P"))
        return lines + ["fix             report all print v_next_stroke &",
                        f"  {row} &",
                        "  screen yes",
                        f"thermo_style    custom step time {shape} {columns}",
                        "thermo_modify   norm no flush yes"]

    def run(self):
        label, n = self.label, self.stroke_no
        if not self.swimmer:
            return ["",
                    f'print           "{label}: {_fmt(self.s.duration)} time units, dt ${{dt}}, '
                    'steps $(step) to ${nrun}, preset ${preset}"',
                    "run             ${nrun} upto",
                    f'print           "{label}: done at t = $(time)"']
        lines = ["",
                 f'print           "{label}: D+ ${{dplus}}, T ${{period}}, F ${{frequency}}, '
                 'dt ${dt}, steps $(step) to ${nrun}, preset ${preset}, phi ${bed_phi}, '
                 'deflate ${deflate}"',
                 "# up to the final step: a resumed run ends where the killed one would have"]
        if self.s.output("checkpoint", "lammps"):
            lines += [
                "# in segments that end at the restart points: each segment starts with the",
                "# setup (sorted atoms, new neighbor lists, forces from full-step velocities)",
                "# that a run resumed there starts with, so a resume repeats the run exactly",
                "# (the loop jumps back in this file: run the deck with -in, not from stdin)",
                'if "${restart_steps} == 0" then "variable restart_steps delete" &',
                '  "variable restart_steps equal ${nrun}"',
                "variable        next_restart equal (floor(step/${restart_steps})+1)*"
                "${restart_steps}",
                "variable        segment_end equal "
                "0.5*(${nrun}+v_next_restart-abs(${nrun}-v_next_restart))",
                "label           segment",
                "run             $(v_segment_end) upto",
                'if "$(step) < ${nrun}" then "jump SELF segment"']
        else:
            lines.append("run             ${nrun} upto")
        if self.lid:
            k = _fmt(_model.PAPER["NO_SLIP_VELOCITY_PER_F"])
            lines.append(f'print           "{label}: done after $({n}:%.0f) strokes; '
                         f'no-slip line V = {k} F = $({k}*v_frequency:%.5f)"')
        else:
            lines.append(f'print           "{label}: done after $({n}:%.0f) strokes; '
                         'swimmer height $(v_swimmer_height:%.3f), burial $(v_burial:%.3f), '
                         'surface dip $(v_dip:%.3f)"')
        return lines


def resumed_name(name):
    """The name of a resumed run's copy of an output file: dump.x.lammpstrj ->
    dump.x.resumed-$(step).lammpstrj (the step at which the run resumed)."""
    stem, dot, ext = name.rpartition(".")
    return f"{stem}.resumed-$(step).{ext}" if dot and stem else f"{name}.resumed-$(step)"


# the free surface: h(x) and its dip over the swimmer (the deck of a scene without lid)
FREE_SURFACE = [
    "",
    "# ---- the free surface and its dip over the swimmer ---------------------------",
    "# h(x): the top of the highest grain in each column 2 wide",
    "compute         radius grains property/atom radius",
    "variable        top atom y+c_radius",
    "# stored each step by a fix, so that no atom-style variable runs inside the",
    "# vector-style formulas below (this LAMMPS then refuses global vectors)",
    "fix             top grains ave/atom 1 1 1 v_top",
    "compute         columns grains chunk/atom bin/1d x lower 2.0 units box",
    "compute         surface grains reduce/chunk columns max f_top",
    "# column centres, from the leftmost grain centre of each column (each holds some)",
    "compute         grain_x grains property/atom x",
    "compute         column_min_x grains reduce/chunk columns min c_grain_x",
    "# the swimmer: bond midpoint (minimum image in x), horizontal reach, highest top",
    "variable        gap equal x[${swimmer_anterior}]-x[${swimmer_posterior}]",
    "variable        mid_x equal x[${swimmer_posterior}]+0.5*(v_gap-lx*round(v_gap/lx))",
    "variable        reach equal 0.5*abs(v_gap-lx*round(v_gap/lx))+0.25*(f_sw[5]+f_sw[6]+"
    "abs(f_sw[5]-f_sw[6]))+2.0",
    "variable        top_a equal y[${swimmer_anterior}]+0.5*f_sw[5]",
    "variable        top_p equal y[${swimmer_posterior}]+0.5*f_sw[6]",
    "variable        swimmer_top equal 0.5*(v_top_a+v_top_p+abs(v_top_a-v_top_p))",
    "variable        swimmer_height equal (xcm(swimmer,y))",
    "# columns over the swimmer (its reach, padded by one column) and the far field",
    "variable        column_x vector 0*c_column_min_x[1]+2.0*floor(c_column_min_x/2.0)+1.0",
    "variable        column_dx vector v_column_x-v_mid_x-lx*round((v_column_x-v_mid_x)/lx)",
    "variable        near vector abs(v_column_dx)<=v_reach",
    "# (an indexed reference first invokes a chunk compute whose length is not known before)",
    "variable        h_near vector 0*c_surface[1]+c_surface+1.0e6*(1-v_near)",
    "variable        h_far vector (1-v_near)*c_surface",
    "variable        far vector 1-v_near",
    "variable        far_surface equal sum(v_h_far)/sum(v_far)",
    "# burial: how far the swimmer's top lies below the far-field surface; the dip",
    "# (far-field mean minus the lowest column over the swimmer) is reported only",
    "# while the swimmer is buried by at least one grain diameter, -1 otherwise:",
    "# a disk sticking out leaves missing grains, not a dip made by voids",
    "variable        burial equal v_far_surface-v_swimmer_top",
    "variable        buried equal v_burial>=1.0",
    "variable        dip equal v_buried*(v_far_surface-min(v_h_near))-(1-v_buried)",
    "fix             profile grains ave/time ${phase_steps} 1 ${phase_steps} c_surface "
    "mode vector &",
    "                file surface.txt",
]


