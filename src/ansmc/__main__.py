"""``python -m ansmc`` runs the command-line interface.

The interrupt handlers are installed before the CLI and its libraries load (a second or so),
so a Ctrl-C or SIGTERM at start-up is one line and status 130/143 too.
"""

from ansmc.interrupts import Interrupted, install

install()
try:
    from ansmc.cli import main
except Interrupted as err:
    print(f"ansmc: interrupted ({err}) while starting", file=__import__("sys").stderr)
    raise SystemExit(err.exit_code) from None

raise SystemExit(main())
