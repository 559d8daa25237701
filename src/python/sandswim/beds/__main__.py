"""python -m sandswim.beds: see sandswim.beds.cli."""

import sys

from .cli import main

sys.exit(main())
