"""``python -m ansmc`` and the ``ansmc`` console script run the command-line interface.

The interrupt handlers are installed before the CLI and its libraries load (a second or so),
so a Ctrl-C or SIGTERM at start-up is one line and status 130/143 too. This module imports
nothing else at its top for that reason (the console script imports it, then calls :func:`run`).
"""

import gc
import sys
from typing import Callable

from ansmc.interrupts import Interrupted, install


def load_cli() -> Callable[..., int]:
    """Import the CLI and return :func:`ansmc.cli.main`: no garbage collection while its modules
    load, which are frozen after (:func:`run` installs the interrupt handlers first)."""
    # The imports make some 100,000 objects that live as long as the process and hold no cycles
    # to collect: no collections while they are made (0.05 of 0.55 CPU s), none of them scanned
    # by the collections after (frozen).
    gc.disable()
    try:
        from ansmc.cli import main  # after install(): the CLI's imports take most of the start-up
    finally:
        gc.freeze()
        gc.enable()
    return main


def run() -> int:
    """Install the interrupt handlers, load the CLI, run it; returns the exit status."""
    install()
    try:
        main = load_cli()
    except Interrupted as err:
        print(f"ansmc: interrupted ({err}) while starting", file=sys.stderr)
        return err.exit_code
    status = main()
    # What the command made lives until the exit: the interpreter's last collection need not scan
    # it (after ansmc generate, its SymPy expressions and CasADi graphs: 0.13 of the exit's 0.15 s).
    gc.freeze()
    return status


if __name__ == "__main__":
    raise SystemExit(run())
