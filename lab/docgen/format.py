"""The result pages' formatters: every number on a page under ``docs/`` is written by one of
these, and every missing one reads :data:`NONE`.

They are registered as Jinja2 filters by :func:`lab.docgen.pages.environment` under their own
names (``{{ value | fixed(2) }}``) and are called directly by the generators whose page text
is still Python.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

NONE = "—"
"""The mark for a value that does not exist (never reached, not run, not measured)."""


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and not math.isfinite(v))


def fixed(v: float | None, digits: int = 2) -> str:
    """``v`` with ``digits`` decimals: ``fixed(0.456) == "0.46"``."""
    return NONE if v is None else f"{v:.{digits}f}"


def grouped(v: float | None, digits: int = 0) -> str:
    """``v`` with ``digits`` decimals and thousands separated: ``grouped(24202) == "24,202"``."""
    return NONE if v is None else f"{v:,.{digits}f}"


def general(v: float | None) -> str:
    """``v`` in Python's ``g`` format: ``general(3.0) == "3"``, ``general(2.5) == "2.5"``."""
    return NONE if v is None else f"{v:g}"


def sig(v: float | None, figures: int = 3) -> str:
    """``v`` to ``figures`` significant figures: ``sig(0.012345) == "0.0123"``."""
    return NONE if v is None else f"{v:.{figures}g}"


def trimmed(v: float | None, digits: int = 2) -> str:
    """``v`` with at most ``digits`` decimals, trailing zeros dropped: ``trimmed(0.50) ==
    "0.5"``, ``trimmed(2.0) == "2"``; ``digits=0`` rounds: ``trimmed(2.5, 0) == "2"``."""
    if v is None:
        return NONE
    return f"{v:.{digits}f}".rstrip("0").rstrip(".") if digits else f"{v:.0f}"


def auto(v: Any) -> str:
    """Any value of a summary: a bool as yes/no, an int as is, a float to three significant
    figures (in ``e`` notation below 0.01 or from 10,000), a list item by item, a missing or
    non-finite value as :data:`NONE`."""
    if _missing(v):
        return NONE
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if v != 0 and (abs(v) < 1e-2 or abs(v) >= 1e4):
            return f"{v:.2e}"
        return f"{v:.3g}"
    if isinstance(v, list):
        return "[" + ", ".join(auto(x) for x in v) + "]"
    return str(v)


def percent(v: float | None, digits: int = 0) -> str:
    """A fraction as a percentage: ``percent(0.125) == "12%"``, ``percent(0.125, 1) ==
    "12.5%"``."""
    return NONE if v is None else f"{100 * v:.{digits}f}%"


def share(rate: float | None, n: int) -> str:
    """A rate over ``n`` as a count: ``share(0.25, 20) == "5 of 20"``."""
    return NONE if rate is None else f"{round(rate * n)} of {n}"


def plural(n: int, noun: str) -> str:
    """``plural(1, "seed") == "1 seed"``, ``plural(3, "seed") == "3 seeds"``."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def meets(value: float | None, bound: float, at_least: bool) -> bool:
    """Whether ``value`` is at least (or at most) ``bound``; a missing value (never got
    there) meets no bound."""
    return value is not None and (value >= bound if at_least else value <= bound)


def verdict(met: bool) -> str:
    """A target's verdict: ``"met"`` or ``"missed"``."""
    return "met" if met else "missed"


NUMBERS: dict[str, Callable[..., str]] = {"fixed": fixed, "grouped": grouped,
                                          "trimmed": trimmed, "auto": auto}
"""The number formats a :func:`spread` can write its values in, by name."""


@dataclass(frozen=True)
class Spread:
    """One measurement over seeds: the shape every protocol's summary gives its spreads in
    (:func:`lab.reproduce.common.spread` writes it; a protocol that keeps no quartiles leaves
    them ``None``)."""

    median: float | None
    """The median over seeds; ``None`` where no seed gave a value."""
    q25: float | None = None
    """The lower quartile."""
    q75: float | None = None
    """The upper quartile."""
    min: float | None = None
    """The least value."""
    max: float | None = None
    """The greatest value."""
    n: int | None = None
    """How many seeds gave a value."""

    @classmethod
    def of(cls, stats: Mapping[str, Any] | Spread | None) -> Spread | None:
        """The spread a summary's dict holds; ``None`` where it holds no median."""
        if isinstance(stats, Spread):
            return stats if stats.median is not None else None
        if not stats or stats.get("median") is None:
            return None
        return cls(**{k: stats.get(k) for k in ("median", "q25", "q75", "min", "max", "n")})


IQR = "{median}{unit} ({q25}-{q75})"
"""A spread as its median and quartiles: ``12 (10-15)``."""
IQR_N = IQR + ", n = {n}"
"""The quartiles and the count: ``12 (10-15), n = 8``."""
RANGE = "{median} [{min}, {max}]"
"""The median and the extremes: ``12 [3, 40]``."""
QUARTILES = "{median} [{q25}, {q75}]"
"""The median and the quartiles in brackets: ``12 [10, 15]``."""
FULL = "**{median}** (IQR {q25} to {q75}; range {min} to {max}; n = {n})"
"""Everything: ``**12** (IQR 10 to 15; range 3 to 40; n = 8)``."""


def spread(stats: Mapping[str, Any] | Spread | None, shape: str = IQR, digits: int = 0,
           number: str = "fixed", unit: str = "") -> str:
    """A :class:`Spread` (or the dict it is read from) written in ``shape``, each value in the
    format ``number`` (a key of :data:`NUMBERS`; ``auto`` takes no digits) and ``unit`` where
    the shape names it; :data:`NONE` where there is no median.

    ``spread({"median": 12, "q25": 10, "q75": 15.5}) == "12 (10-16)"``.
    """
    s = Spread.of(stats)
    if s is None:
        return NONE
    fmt = NUMBERS[number]

    def num(v: float | None) -> str:
        return fmt(v) if number == "auto" else fmt(v, digits)

    return shape.format(median=num(s.median), q25=num(s.q25), q75=num(s.q75),
                        min=num(s.min), max=num(s.max), n=s.n, unit=unit)


FILTERS: dict[str, Callable[..., object]] = {
    "fixed": fixed, "grouped": grouped, "general": general, "sig": sig, "trimmed": trimmed,
    "auto": auto, "percent": percent, "share": share, "plural": plural, "spread": spread,
    "meets": meets, "verdict": verdict}
"""Every formatter, under the name the templates call it by."""
