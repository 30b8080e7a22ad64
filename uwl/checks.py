"""Checks at the library's boundary: shapes, finiteness, boxes and rewards."""

from __future__ import annotations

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
    if not np.all(np.isfinite(arr)):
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
    if not np.isfinite(d):
        raise UwlInputError(f"feedback dR must be finite, got {d}")
    if binary and d not in (-1.0, 0.0, 1.0):
        raise UwlInputError(f"binary feedback dR must be -1, 0 or 1, got {d}")
    if not binary and not -1.0 <= d <= 1.0:
        raise UwlInputError(f"feedback dR is a reward change and must be in [-1, 1], got {d}")
    return d
