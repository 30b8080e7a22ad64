"""Shared fixtures for the uwl test suite.

Fixtures
--------
social
    The social positioning plant with the built-in ``one-peak`` preference.
assert_same_state
    A function that asserts two ``Learner.state_dict()`` results are identical.
drive
    A function that runs a learner on a plant with a teacher for a few steps and
    returns the controls, measurements and final state.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from plants.social import SocialPositioning
from uwl import Learner, StepMeasurement, Teacher
from uwl.plant import Plant

StateDict = tuple[dict[str, Any], dict[str, np.ndarray]]


@pytest.fixture
def social() -> SocialPositioning:
    """The one-peak social positioning plant (peak at [-900, 600] mm)."""
    return SocialPositioning("one-peak")


def _arrays_equal(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def _assert_same_state(a: StateDict, b: StateDict) -> None:
    meta_a, arrays_a = a
    meta_b, arrays_b = b
    assert meta_a == meta_b
    assert sorted(arrays_a) == sorted(arrays_b)
    for key in arrays_a:
        assert _arrays_equal(arrays_a[key], arrays_b[key]), f"array {key} differs"


@pytest.fixture
def assert_same_state() -> Callable[[StateDict, StateDict], None]:
    """Assert that two learner states (``state_dict()`` output) are identical."""
    return _assert_same_state


def _drive(learner: Learner, plant: Plant, teacher: Teacher, x0: Any, steps: int
           ) -> tuple[list[np.ndarray], list[StepMeasurement], np.ndarray]:
    x = np.asarray(x0, dtype=np.float64)
    controls: list[np.ndarray] = []
    measured: list[StepMeasurement] = []
    for _ in range(steps):
        y = learner.act(x)
        x_next, _ = plant.step(x, y)
        dR = teacher.feedback(x, x_next)
        measured.append(learner.observe(x, y, x_next, dR))
        controls.append(y)
        x = x_next
    return controls, measured, x


@pytest.fixture
def drive() -> Callable[..., tuple[list[np.ndarray], list[StepMeasurement], np.ndarray]]:
    """Run ``learner`` on ``plant`` with ``teacher`` for ``steps`` steps from ``x0``."""
    return _drive


def _assert_same_measurement(a: StepMeasurement, b: StepMeasurement) -> None:
    assert a.step == b.step
    assert np.array_equal(a.output, b.output)
    assert a.feedback == b.feedback
    assert a.updates == b.updates
    assert a.memory_size == b.memory_size
    for thread in ("adaptive", "reactive"):
        ta, tb = getattr(a, thread), getattr(b, thread)
        assert np.array_equal(ta.error, tb.error, equal_nan=True)
        assert np.array_equal(ta.rate, tb.rate, equal_nan=True)
        assert ta.patterns == tb.patterns


@pytest.fixture
def assert_same_measurement() -> Callable[[StepMeasurement, StepMeasurement], None]:
    """Assert that two step measurements are identical, field by field."""
    return _assert_same_measurement
