"""Tests for the output slope's floor (``LearnerConfig.slope_floor``) in the output delta (5-4).

Worked by hand on one axis, one hidden neuron and one input: with ``w1 = c1 = w2 = 0`` the
hidden output is tanh(0) = 0 and the output tanh(c2); at c2 = 20 it is 1.0 in float64, so
its slope ``1 - out²`` is 0.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import LearnerConfig, UwlInputError
from uwl.network import pattern_epoch


def saturated() -> tuple[np.ndarray, ...]:
    return (np.zeros((1, 1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), np.array([20.0]))


def test_a_saturated_output_does_not_learn_without_a_floor() -> None:
    w = saturated()
    pattern_epoch(w, np.zeros((1, 1)), np.array([[-0.5]]), np.ones(1), np.ones(1), 0.3)
    assert w[3].tolist() == [20.0]


def test_with_a_floor_it_learns_by_the_floor_times_the_error() -> None:
    # d2 = (T - out) * floor * w = (-0.5 - 1.0) * 0.1 * 1 = -0.15; c2 += lr * d2 = 19.85
    w = saturated()
    pattern_epoch(w, np.zeros((1, 1)), np.array([[-0.5]]), np.ones(1), np.ones(1), 0.3,
                  slope_floor=0.1)
    assert w[3][0] == pytest.approx(19.85, abs=1e-12)
    assert w[2].tolist() == [[0.0]]  # the hidden output is 0: W2 does not move


@settings(max_examples=50, deadline=None)
@given(st.floats(-3.0, 3.0), st.floats(-0.9, 0.9), st.floats(0.0, 0.5))
def test_a_floor_changes_nothing_where_the_slope_is_above_it(c2: float, target: float,
                                                            floor: float) -> None:
    slope = 1.0 - np.tanh(c2) ** 2
    a = (np.zeros((1, 1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), np.array([c2]))
    b = tuple(x.copy() for x in a)
    args = (np.zeros((1, 1)), np.array([[target]]), np.ones(1), np.full(1, 0.2), 0.3)
    pattern_epoch(a, *args)
    pattern_epoch(b, *args, slope_floor=floor)
    if slope >= floor:
        assert b[3][0] == a[3][0]
    else:  # the floor steps further towards the target than the slope would
        assert abs(b[3][0] - c2) >= abs(a[3][0] - c2)


def test_a_bad_floor_is_refused() -> None:
    for bad in (-0.1, 1.0, 2.0):
        with pytest.raises(UwlInputError, match="slope_floor"):
            LearnerConfig(slope_floor=bad)
