"""Checks at the library's boundary: shapes, finiteness, boxes and rewards."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uwl.errors import UwlInputError

FloatArray = NDArray[np.float64]


def as_vector(name: str, value: ArrayLike, size: int) -> FloatArray:
    """Return ``value`` as a finite float vector of length ``size``.

    Raises
    ------
    UwlInputError
        If the value is not numeric, has another shape, or holds NaN or inf.
    """
    try:
        arr = np.array(value, dtype=np.float64)  # a copy: callers may reuse their array
    except (TypeError, ValueError) as exc:
        raise UwlInputError(
            f"{name} must be a numeric vector of length {size}, got {value!r}"
        ) from exc
    if arr.shape != (size,):
        raise UwlInputError(f"{name} must have shape ({size},), got shape {arr.shape}")
    if not np.isfinite(arr).all():  # the method: np.all's dispatch costs more than the test
        raise UwlInputError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def in_box(name: str, x: FloatArray, low: FloatArray, high: FloatArray, tol: float = 1e-9) -> None:
    """Raise if ``x`` lies outside the box ``[low, high]`` (with a small tolerance)."""
    span = np.maximum(high - low, 1.0)
    outside = (x < low - tol * span) | (x > high + tol * span)
    if np.any(outside):
        raise UwlInputError(
            f"{name} {x.tolist()} lies outside the state box "
            f"[{low.tolist()}, {high.tolist()}]"
        )


def as_reward(name: str, value: object) -> float:
    """Return ``value`` as a reward in [0, 1], or raise."""
    try:
        r = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise UwlInputError(f"{name} must be a number in [0, 1], got {value!r}") from exc
    if not np.isfinite(r) or r < 0.0 or r > 1.0:
        raise UwlInputError(f"{name} must be in [0, 1], got {r}")
    return r


def as_feedback(value: object, binary: bool) -> float:
    """Return ``value`` as a feedback signal ΔR, or raise.

    Graded feedback is a reward change, so it lies in [-1, 1]; binary feedback
    (clicks, Section 6.5) is one of -1, 0 and 1.
    """
    try:
        d = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise UwlInputError(f"feedback dR must be a number, got {value!r}") from exc
    if not math.isfinite(d):
        raise UwlInputError(f"feedback dR must be finite, got {d}")
    if binary and d not in (-1.0, 0.0, 1.0):
        raise UwlInputError(f"binary feedback dR must be -1, 0 or 1, got {d}")
    if not binary and not -1.0 <= d <= 1.0:
        raise UwlInputError(f"feedback dR is a reward change and must be in [-1, 1], got {d}")
    return d


def _within(arr: FloatArray, low: list[float], high: list[float]) -> bool:
    # element by element in Python: for the few axes of a state or a control this is
    # several times faster than numpy's comparisons and reductions; NaN fails both tests
    for v, lo, hi in zip(arr.tolist(), low, high, strict=True):
        if not lo <= v <= hi:
            return False
    return True


def _as_array(value: ArrayLike, size: int) -> FloatArray | None:
    try:
        arr = np.array(value, dtype=np.float64)  # a copy: callers may reuse their array
    except (TypeError, ValueError):
        return None
    return arr if arr.shape == (size,) else None


class StateCheck:
    """:func:`as_vector` then :func:`in_box` for one box, with the box's bounds and
    tolerance worked out once: the check a learner makes of every state it is given.

    Parameters
    ----------
    low, high
        The state box.
    tol
        The tolerance of :func:`in_box`.
    """

    def __init__(self, low: FloatArray, high: FloatArray, tol: float = 1e-9):
        self.low, self.high, self.tol = low, high, tol
        span = np.maximum(high - low, 1.0)
        # the same bounds in_box compares with, as Python floats
        self._low: list[float] = (low - tol * span).tolist()
        self._high: list[float] = (high + tol * span).tolist()
        self.size = int(low.size)

    def __call__(self, name: str, value: ArrayLike) -> FloatArray:
        """``value`` as a finite float vector (a copy) inside the box.

        Raises
        ------
        UwlInputError
            As :func:`as_vector` and :func:`in_box` do, with their messages.
        """
        arr = _as_array(value, self.size)
        if arr is not None and _within(arr, self._low, self._high):
            return arr
        dtype = getattr(value, "dtype", None)
        if arr is not None and isinstance(dtype, np.dtype) and dtype.kind == "f" \
                and dtype.itemsize < 8:
            # a float32 state at the box's edge (a gymnasium env's -1.2) lies just outside
            # the float64 box: the box as that precision holds it is the bound, then clipped
            low = self.low.astype(dtype).astype(np.float64)
            high = self.high.astype(dtype).astype(np.float64)
            span = np.maximum(high - low, 1.0)
            if np.all(np.isfinite(arr)) and _within(arr, (low - self.tol * span).tolist(),
                                                    (high + self.tol * span).tolist()):
                clipped: FloatArray = np.clip(arr, self.low, self.high)
                return clipped
        # something is wrong: the full checks say what
        xv = as_vector(name, value, self.size)
        in_box(name, xv, self.low, self.high, self.tol)
        return xv


class ControlCheck:
    """:func:`as_vector` and ``|y - c| <= K`` (with a relative tolerance of 1e-9) for one
    set of control limits ``K`` about their centres ``c``.

    Parameters
    ----------
    limit
        K per control axis.
    centre
        The centre of each axis's range; ``None`` or zeros for ``[-K, K]``.
    """

    def __init__(self, limit: FloatArray, centre: FloatArray | None = None):
        self.limit = limit
        self._bound = limit * (1 + 1e-9)
        self.centre = None if centre is None or not np.any(centre) else centre
        if self.centre is None:
            self._high: list[float] = self._bound.tolist()
            self._low: list[float] = [-b for b in self._high]
        else:
            self._high = (self.centre + self._bound).tolist()
            self._low = (self.centre - self._bound).tolist()
        self.size = int(limit.size)

    def __call__(self, name: str, value: ArrayLike) -> FloatArray:
        """``value`` as a finite float vector (a copy) within the limits.

        Raises
        ------
        UwlInputError
            If it is not a finite vector of the limits' length, or exceeds a limit.
        """
        arr = _as_array(value, self.size)
        if arr is not None and _within(arr, self._low, self._high):
            return arr
        yv = as_vector(name, value, self.size)
        if self.centre is None and np.any(np.abs(yv) > self._bound):
            raise UwlInputError(f"{name} {yv.tolist()} exceeds the control limits "
                                f"±{self.limit.tolist()}")
        if self.centre is not None and not _within(yv, self._low, self._high):
            raise UwlInputError(f"{name} {yv.tolist()} lies outside the control range "
                                f"[{(self.centre - self.limit).tolist()}, "
                                f"{(self.centre + self.limit).tolist()}]")
        return yv


def as_whole(name: str, value: object, low: int = 0) -> int:
    """Return ``value`` as a whole number ``>= low``, or raise.

    A float with no fractional part counts as whole; a bool does not.

    Raises
    ------
    UwlInputError
        Naming ``name``, if ``value`` is not a whole number of at least ``low``.
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.integer
                                                             | np.floating):
        raise UwlInputError(f"{name} must be a whole number >= {low}, got {value!r}")
    if not math.isfinite(value) or value != int(value) or value < low:
        raise UwlInputError(f"{name} must be a whole number >= {low}, got {value!r}")
    return int(value)


def as_number(name: str, value: object, low: float = -math.inf, high: float = math.inf,
              low_open: bool = False) -> float:
    """Return ``value`` as a finite float in ``[low, high]`` (``(low, high]`` with
    ``low_open``), or raise.

    Raises
    ------
    UwlInputError
        Naming ``name``, if ``value`` is not such a number.
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.integer
                                                             | np.floating):
        raise UwlInputError(f"{name} must be a number, got {value!r}")
    v = float(value)
    inside = (low < v if low_open else low <= v) and v <= high
    if not math.isfinite(v) or not inside:
        bracket = "(" if low_open else "["
        raise UwlInputError(f"{name} must be a finite number in {bracket}{low}, {high}], "
                            f"got {value!r}")
    return v


def as_seed(name: str, value: object) -> int:
    """Return ``value`` as a seed for numpy's generators: a whole number ``>= 0``.

    Raises
    ------
    UwlInputError
        If it is not one.
    """
    return as_whole(name, value, 0)
