"""The ``uwl`` command: the verbs a user needs (``run``, ``teach``, ``bench``, ``sweep``) and,
from a checkout, the lab's (``reproduce``, ``compare``, ``pass``).

It sits above the concrete plants, since ``uwl run`` and ``uwl teach`` drive the built-in
social scenario; nothing in the core, the integrations or the plants imports it.
"""

from uwl.cli.commands import main

__all__ = ["main"]
