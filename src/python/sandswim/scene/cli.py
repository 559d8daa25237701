"""The command line of sandswim.scene: deck, edmd, check, run."""

import argparse
import shlex
import sys

from .model import SceneError
from .runner import Scene

__all__ = ["main"]


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="python -m sandswim.scene",
        description="One scene, both engines: write the LAMMPS deck or the EDMD scene of a "
                    "scene file, or run it (in the scene's folder).")
    sub = ap.add_subparsers(dest="cmd", required=True)
    for cmd, what in (("deck", "the LAMMPS deck"), ("edmd", "the EDMD scene file"),
                      ("check", "only check the scene")):
        p = sub.add_parser(cmd, help=f"print {what}")
        p.add_argument("scene")
    p = sub.add_parser("run", help="write the engine's file next to the scene and run it")
    p.add_argument("--engine", choices=("lammps", "edmd"), required=True)
    p.add_argument("--np", type=int, default=1, help="MPI ranks (LAMMPS)")
    p.add_argument("--dry-run", action="store_true",
                   help="print the command only (writes nothing)")
    p.add_argument("scene")
    p.add_argument("args", nargs=argparse.REMAINDER,
                   help="passed to the engine (e.g. -var strokes 1, --run-time 6); this "
                        "command's own --np, --engine and --dry-run are taken wherever they "
                        "stand, and everything after -- goes to the engine as it is")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        try:
            a.args = _own_options(a, a.args)
            if a.np < 1:
                raise SceneError(f"--np {a.np} must be at least 1 (MPI ranks)")
        except SceneError as e:
            print(f"ERROR: {e}", file=sys.stderr)
            return 2
    try:
        scene = Scene.from_file(a.scene)
        if a.cmd == "deck":
            sys.stdout.write(scene.lammps_deck())
        elif a.cmd == "edmd":
            sys.stdout.write(scene.edmd_scene())
        elif a.cmd == "check":
            from .check import check_scene
            check_scene(scene)
            print(f"{a.scene}: ok (both engines' inputs, the data file, the bed info, the "
                  "EDMD engine's whole load and the output folders)")
        else:
            args = a.args
            if a.dry_run:
                argv, cwd = scene.command(a.engine, a.np, args, write=False)
                print(f"cd {shlex.quote(str(cwd))} && {shlex.join(argv)}")
                return 0
            return scene.run(a.engine, a.np, args).returncode
    except SceneError as e:
        print(f"ERROR: {e}", file=sys.stderr)
        return 1
    return 0




OWN = {"--np": "np", "--engine": "engine"}


def _own_options(a, args):
    """The engine's arguments of ``run``, with this command's own options taken out of
    them: argparse hands everything after the scene file to the engine, so the README's
    ``run --engine lammps bulk.scene --np 2`` would pass ``--np 2`` to LAMMPS.  Neither
    engine has an option of these names; after ``--`` every word is the engine's."""
    out = []
    words = list(args)
    while words:
        w = words.pop(0)
        if w == "--":
            return out + words
        name, eq, value = w.partition("=")
        if name in OWN:
            if not eq:
                if not words:
                    raise SceneError(f"{name} needs a value")
                value = words.pop(0)
            if name == "--np":
                try:
                    value = int(value)
                except ValueError:
                    raise SceneError(f"--np needs a whole number of MPI ranks, got "
                                     f"'{value}'") from None
            elif value not in ("lammps", "edmd"):
                raise SceneError(f"--engine is lammps or edmd, got '{value}'")
            setattr(a, OWN[name], value)
        elif w == "--dry-run":
            a.dry_run = True
        else:
            out.append(w)
    return out
