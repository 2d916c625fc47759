"""``python -m ansmc`` runs the command-line interface."""

from ansmc.cli import main

raise SystemExit(main())
