"""Progress bars for long work: shown on a terminal, silent in tests and pipes."""

from __future__ import annotations

import sys
from typing import Any

from tqdm import tqdm


def progress(total: int, desc: str, enabled: bool | None = None) -> tqdm[Any]:
    """A tqdm bar over ``total`` items, disabled unless stderr is a terminal."""
    show = sys.stderr.isatty() if enabled is None else enabled
    return tqdm(total=total, desc=desc, disable=not show, leave=False, file=sys.stderr)
