"""``python3 -m sandswim COMMAND ...``: the package's commands.

    sweep      the paper's frequency sweeps on Snakemake (sandswim.sweep)
    scene      one scene, both engines (sandswim.scene)
    beds       beds with a swimmer (sandswim.beds)
    crosscheck the DEM/EDMD cross-check ladder (sandswim.crosscheck)
"""

import importlib
import sys

COMMANDS = {"sweep": "sandswim.sweep.__main__", "scene": "sandswim.scene",
            "beds": "sandswim.beds", "crosscheck": "sandswim.crosscheck.__main__"}


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in COMMANDS:
        print(__doc__.strip(), file=sys.stderr)
        if argv and argv[0] not in ("-h", "--help"):
            print(f"sandswim: unknown command {argv[0]!r}", file=sys.stderr)
            return 2
        return 0
    module = importlib.import_module(COMMANDS[argv[0]])
    sys.argv = [f"sandswim {argv[0]}", *argv[1:]]
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
