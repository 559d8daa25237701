"""python -m sandswim.scene: see sandswim.scene.cli."""

import sys

from .cli import main

sys.exit(main())
