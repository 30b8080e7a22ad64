"""Tests for the dead band (``LearnerConfig.still_band``).

Worked by hand on a plant whose state moves by the control (``g = y``, ``h(x, dx) = dx``),
K = 500 per axis, a box of ±1500 with 60 cells per axis (50-unit cells): a band of 0.1
is a move under 5 units on every axis. The band applies in cells that hold a target, so
each test first teaches the state's cell one (rule 8-6, a move that gained).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from movers import Mover

from uwl import Learner, LearnerConfig, UwlInputError
from uwl.plant import Plant


class Offset(Mover):
    """Keeping the state takes a control of (20, 0): ``g = y - (20, 0)``."""

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64) - np.array([20.0, 0.0])

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64) + np.array([20.0, 0.0])


def banded(band: float = 0.1, plant: Plant | None = None, taught: bool = True) -> Learner:
    learner = Learner(plant or Mover(), LearnerConfig(still_band=band), seed=0)
    if taught:  # the cell of the origin gets a target
        learner.observe(np.zeros(2), np.array([30.0, 0.0]), np.array([30.0, 0.0]), 0.1)
    return learner


def test_a_move_inside_the_band_is_applied_as_keeping_the_state() -> None:
    learner = banded()
    x = np.zeros(2)
    assert learner._banded(x, np.array([4.0, -3.0])).tolist() == [0.0, 0.0]
    # 6 units on one axis is outside the band: applied as it is
    assert learner._banded(x, np.array([6.0, 0.0])).tolist() == [6.0, 0.0]
    assert learner._banded(x, np.array([-4.9, 4.9])).tolist() == [0.0, 0.0]


def test_the_band_is_on_the_move_by_g_and_keeps_the_state_by_h() -> None:
    learner = banded(plant=Offset())
    x = np.zeros(2)
    # y = (23, 1) moves (3, 1) by g: inside the band, so h(x, 0) = (20, 0) is applied
    assert learner._banded(x, np.array([23.0, 1.0])).tolist() == [20.0, 0.0]
    # y = (4, 0) moves (-16, 0): outside it
    assert learner._banded(x, np.array([4.0, 0.0])).tolist() == [4.0, 0.0]


def test_no_band_at_zero_without_h_or_where_no_target_is_held() -> None:
    x, y = np.zeros(2), np.array([1.0, -1.0])
    assert banded(0.0)._banded(x, y).tolist() == [1.0, -1.0]
    with pytest.raises(UwlInputError, match=r"still band.*inverse model h"):
        banded(0.5, plant=Mover(inverse=False))
    assert banded(0.5, taught=False)._banded(x, y).tolist() == [1.0, -1.0]
    # a cell away from the taught one: its field is applied as it is
    assert banded(0.5)._banded(np.array([500.0, 0.0]), y).tolist() == [1.0, -1.0]


@settings(max_examples=30, deadline=None)
@given(st.floats(-1400, 1400), st.floats(-1400, 1400), st.floats(0.05, 0.9), st.booleans())
def test_act_gives_the_field_or_the_still_control(px: float, py: float, band: float,
                                                  teach: bool) -> None:
    learner = banded(band, taught=False)
    x = np.array([px, py])
    if teach:  # x's own cell gets a target
        learner.observe(x, np.array([30.0, 0.0]), x + np.array([30.0, 0.0]), 0.1)
    field = learner.output(x[None])[0]
    y = learner.act(x, explore=False)
    if teach and np.all(np.abs(field) < band * 50.0):
        assert y.tolist() == [0.0, 0.0]
    else:
        assert np.allclose(y, field)


def test_a_bad_band_is_refused() -> None:
    for bad in (-0.1, 1.0, 2.0):
        with pytest.raises(UwlInputError, match="still_band"):
            LearnerConfig(still_band=bad)
