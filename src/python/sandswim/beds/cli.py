"""The bed tool's command line (``python -m sandswim.beds``): every argument checked
before LAMMPS starts, the LAMMPS part in a child process, one line per mistake.
"""

import argparse
import os
import pathlib
import shutil
import signal
import stat
import sys
import tempfile
import traceback

from .. import presets as _presets
from .files import BedInputError, LID_LINE_DENSITY, PROG, check_out
from .settle import BedSpec, _lattice, _settle_bed
from .swimmer import _carve_plan, _relax_swimmer


# the command line's spelling of each argument the checks name
OPTIONS = {"width": "--width", "depth": "--depth", "depth_fraction": "--depth-fraction",
           "lid_density": "--lid-density",
           "seed": "--seed", "preset": "--preset", "out": "--out", "bed": "--bed",
           "dplus": "--dplus", "x": "--x", "relax_time": "--relax",
           "replace_swimmer": "--replace-swimmer", "overwrite_bed": "--overwrite-bed"}


class _Parser(argparse.ArgumentParser):
    """argparse, with its mistakes said in one line (and exit status 2)."""

    def error(self, message):
        self.exit(2, f"{PROG}: {message} (see {self.prog} --help)\n")


class _Help(argparse.HelpFormatter):
    """Each option's help with its default, where it has one."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default not in (None, False, argparse.SUPPRESS) and "default" not in text:
            text += " (default: %(default)s)"
        return text


def _parser():
    parser = _Parser(prog="python -m sandswim.beds",
                     description="Prepare settled 2D beds (LAMMPS data files).",
                     epilog="Exit status: 0 done, 2 a bad option or input file (nothing "
                            "written), 1 a failure while making the bed (LAMMPS' ERROR line "
                            "is printed; nothing written).")
    sub = parser.add_subparsers(dest="action", required=True)
    b = sub.add_parser("bed", help="settle a new bed",
                       description="Settle a seeded polydisperse bed of frictionless disks "
                                   "(diameters 1 +- 0.15) under g = 1, under the heavy lid or "
                                   "with a free surface; writes OUT and its info file OUT.lmp.",
                       formatter_class=_Help)
    b.add_argument("--width", type=float, default=BedSpec.width,
                   help="the periodic box's length along x (grain diameters)")
    b.add_argument("--depth", type=float, default=BedSpec.depth,
                   help="the depth the bed's grain count is chosen for (a packing guess of "
                        "0.80): the lattice's depth before settling; the settled bed is "
                        "shallower (--depth 25 settles to about 23), and its real depth is "
                        "printed and written to OUT.lmp as bed_surface")
    b.add_argument("--free", action="store_true", help="free surface (no lid)")
    b.add_argument("--preset", default=BedSpec.preset, choices=_presets.ORDER,
                   help="the grains' contact preset (potentials/PRESET.lmp) the bed settles "
                        "with")
    b.add_argument("--seed", type=int, default=BedSpec.seed,
                   help="the seed of the diameters and the initial lattice (>= 0; the same "
                        "seed gives the same file)")
    b.add_argument("--lid-density", type=float, default=LID_LINE_DENSITY,
                   help="the lid's mass per unit length (the paper's heavy lid: 100)")
    b.add_argument("--out", required=True, help="the bed's data file (and OUT.lmp)")
    s = sub.add_parser("swimmer", help="carve a swimmer into a bed and relax around it",
                       description="Carve the paper's swimmer (D- = D+/2, L0- = 2.5 D-) into a "
                                   "settled bed, remove the grains it overlaps, and relax the "
                                   "bed around it (a hard-disk bed: cut in, nothing moved).",
                       formatter_class=_Help)
    s.add_argument("--bed", required=True, help="the settled bed (its BED.lmp beside it)")
    s.add_argument("--dplus", type=float, required=True, help="the swimmer's D+")
    where = s.add_mutually_exclusive_group(required=True)
    where.add_argument("--depth", type=float, default=None,
                       help="depth of the swimmer's axis below the surface (lid or free "
                            "surface), in grain diameters")
    where.add_argument("--depth-fraction", type=float, default=None,
                       help="the same as a fraction of the bed's depth (bed_surface in "
                            "BED.lmp): 0.5 puts the axis half way down, as the sweep's "
                            "swimmer_depth 0.5")
    s.add_argument("--x", type=float, default=None, help="bond midpoint x (default: mid-box)")
    s.add_argument("--relax", type=float, default=20.0, help="minimum relaxation time")
    s.add_argument("--replace-swimmer", action="store_true",
                   help="remove the bed's swimmer first (without it, a bed that holds a "
                        "swimmer is refused)")
    s.add_argument("--overwrite-bed", action="store_true",
                   help="allow --out to be --bed itself (without it, that is refused)")
    s.add_argument("--out", required=True, help="the bed with the swimmer (and OUT.lmp)")
    return parser


def _plan(args):
    """Check every option (no LAMMPS); returns (out, stage, job(work) -> info)."""
    if args.action == "bed":
        spec = BedSpec(width=args.width, depth=args.depth, lid=not args.free,
                       preset=args.preset, seed=args.seed, lid_density=args.lid_density)
        out = check_out(args.out)
        n, box, atoms = _lattice(spec)
        return out, "settling the bed", lambda work: _settle_bed(spec, out, n, box, atoms, work)
    plan = _carve_plan(args.bed, args.out, args.dplus, args.depth, args.x, args.relax,
                       max_time=400.0, damp=0.5, replace_swimmer=args.replace_swimmer,
                       overwrite_bed=args.overwrite_bed, depth_fraction=args.depth_fraction)
    return plan["out"], "relaxing the bed around the swimmer", \
        lambda work: _relax_swimmer(plan, work)


def _say(text):
    sys.stderr.write(f"{PROG}: {text}\n")
    sys.stderr.flush()


def _error_line(log):
    """LAMMPS' first ERROR line in its log, or ''."""
    try:
        with open(log, encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.startswith("ERROR"):
                    return line.strip()
    except OSError:
        pass
    return ""


def _child(job, work):
    """The LAMMPS part, in the child process: returns its exit status."""
    try:
        info = job(work)
    except BedInputError as e:
        _say(e.text(OPTIONS))
        return 2
    except (RuntimeError, OSError) as e:    # did not settle, a file not written
        _say(f"{e}; nothing written")
        return 1
    except KeyboardInterrupt:
        _say("interrupted; nothing written")
        return 1
    for k, v in info.items():
        print(f"{k} {v}")
    return 0


def _run_forked(out, stage, job):
    """Run job(work) in a child process and report how it ended.

    An ERROR in LAMMPS (no C++ exceptions in the pinned version) ends the
    process that runs it: the child, whose log this parent then reads.
    """
    work = pathlib.Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    err = work / "stderr.txt"
    try:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                fd = os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC,
                             stat.S_IRUSR | stat.S_IWUSR)
                os.dup2(fd, 2)
                os.close(fd)
                code = _child(job, work)
            except BaseException:
                traceback.print_exc()
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        while True:
            try:
                _, status = os.waitpid(pid, 0)
                break
            except KeyboardInterrupt:
                os.kill(pid, signal.SIGINT)
        code = os.waitstatus_to_exitcode(status)
        said = err.read_text(encoding="utf-8", errors="replace") if err.exists() else ""
        if code == 0:
            sys.stderr.write(said)
            return 0
        lammps_error = _error_line(work / "log.lammps")
        if lammps_error:
            _say(f"LAMMPS stopped while {stage}, nothing written: {lammps_error}")
            return 1
        if code < 0:
            _say(f"{stage} ended by signal {signal.Signals(-code).name}, nothing written")
            sys.stderr.write(said)
            return 1
        sys.stderr.write(said)
        return code
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        out, stage, job = _plan(args)
    except BedInputError as e:
        _say(e.text(OPTIONS))
        return 2
    try:
        return _run_forked(out, stage, job)
    except OSError as e:    # the work folder could not be made
        _say(f"{e}; nothing written")
        return 1
