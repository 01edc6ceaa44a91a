"""``python -m swarmsearch``: the same as the ``swarmsearch`` command."""

from .cli import main

raise SystemExit(main())
