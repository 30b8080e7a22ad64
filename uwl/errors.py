"""The one exception uwl raises for bad input."""

from __future__ import annotations


class UwlInputError(ValueError):
    """Bad input: a NaN, a wrong shape, an out-of-range reward, a state outside the box.

    Raised before anything is changed, so the object that raised it is left as it was.
    The message is one line that names the value and what was expected.
    """
