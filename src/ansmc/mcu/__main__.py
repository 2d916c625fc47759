"""``python -m ansmc.mcu``: the ``ansmc mcu`` subcommand."""

import sys

from ansmc.mcu.cli import main

sys.exit(main())
