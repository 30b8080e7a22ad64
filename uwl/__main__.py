"""``python -m uwl``: the same as the ``uwl`` command."""

import sys

from uwl.cli import main

sys.exit(main())
