"""``python -m robodyn``: the ``robodyn`` command (see :mod:`robodyn.cli`)."""

from .cli import main

raise SystemExit(main())
