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
                   help="passed to the engine (e.g. -var strokes 1, --run-time 6)")
    a = ap.parse_args(argv)
    try:
        scene = Scene.from_file(a.scene)
        if a.cmd == "deck":
            sys.stdout.write(scene.lammps_deck())
        elif a.cmd == "edmd":
            sys.stdout.write(scene.edmd_scene())
        elif a.cmd == "check":
            scene.lammps_deck()
            scene.edmd_scene()
            print(f"{a.scene}: ok")
        else:
            args = a.args[1:] if a.args[:1] == ["--"] else a.args
            if a.dry_run:
                argv, cwd = scene.command(a.engine, a.np, args, write=False)
                print(f"cd {shlex.quote(str(cwd))} && {shlex.join(argv)}")
                return 0
            return scene.run(a.engine, a.np, args).returncode
    except SceneError as e:
        print(f"ERROR: {e}", file=sys.stderr)
        return 1
    return 0


