"""Tests for :mod:`uwl.plant`: the plant base class, stepping and :func:`check_plant`."""

from __future__ import annotations

import math

import numpy as np
import pytest

from plants.social import SocialPositioning
from uwl import UwlInputError, check_plant
from uwl.plant import Plant


class Integrator(Plant):
    """x' = x + y on [-10, 10]^2 with K = 2 and reward (x0 + 10) / 20."""

    def __init__(self) -> None:
        super().__init__([-10.0, -10.0], [10.0, 10.0], [2.0, 2.0])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64)

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64)

    def reward(self, x: np.ndarray) -> float:
        return float((x[0] + 10.0) / 20.0)


class WrongInverse(Integrator):
    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return 2.0 * np.asarray(dx, dtype=np.float64)


class RewardTooHigh(Integrator):
    def reward(self, x: np.ndarray) -> float:
        return 1.5


class RewardNegative(Integrator):
    def reward(self, x: np.ndarray) -> float:
        return float(x[0] / 10.0)  # negative on half the box


class WrongShape(Integrator):
    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.zeros(3)


class Noisy(Integrator):
    def __init__(self) -> None:
        super().__init__()
        self.rng = np.random.default_rng(0)

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y) + self.rng.normal(0.0, 0.1, 2)

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64)


class Raising(Integrator):
    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        raise RuntimeError("motor on fire")


class Flat(Integrator):
    def reward(self, x: np.ndarray) -> float:
        return 0.0


class NoInverseDeclared(Plant):
    has_inverse = False

    def __init__(self) -> None:
        super().__init__([0.0], [1.0], [0.1])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64)

    def reward(self, x: np.ndarray) -> float:
        return float(x[0])


class NoInverseForgotten(Plant):
    def __init__(self) -> None:
        super().__init__([0.0], [1.0], [0.1])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64)

    def reward(self, x: np.ndarray) -> float:
        return float(x[0])


# -- check_plant ---------------------------------------------------------------------------
def test_check_plant_passes_on_social(social: SocialPositioning) -> None:
    report = check_plant(social)
    assert report.ok and report.problems == []
    assert report.plant == "SocialPositioning" and report.samples == 64
    assert report.max_inverse_error == 0.0


@pytest.mark.parametrize("name", ["one-peak", "corridor", "corridor-lower"])
def test_check_plant_passes_on_builtins(name: str) -> None:
    assert check_plant(SocialPositioning(name), seed=3).ok


def test_check_plant_passes_on_integrator() -> None:
    assert check_plant(Integrator()).ok


def test_check_plant_fails_when_h_does_not_invert_g() -> None:
    with pytest.raises(AssertionError, match="h does not invert g"):
        check_plant(WrongInverse())
    report = check_plant(WrongInverse(), strict=False)
    assert not report.ok
    # h(x, g(y, x)) = 2y, so the error is |y| / K, at most 1; over 64 samples well above 0.5
    assert 0.5 < report.max_inverse_error <= 1.0


@pytest.mark.parametrize("plant_cls", [RewardTooHigh, RewardNegative])
def test_check_plant_fails_on_rewards_outside_unit_interval(plant_cls: type) -> None:
    with pytest.raises(AssertionError, match=r"expected a value in \[0, 1\]"):
        check_plant(plant_cls())


@pytest.mark.parametrize("plant_cls,pattern", [
    (WrongShape, "shape"), (Noisy, "not deterministic"), (Raising, "motor on fire"),
])
def test_check_plant_reports_other_problems(plant_cls: type, pattern: str) -> None:
    with pytest.raises(AssertionError, match=pattern):
        check_plant(plant_cls())
    assert not check_plant(plant_cls(), strict=False).ok


def test_plant_without_h_must_declare_it() -> None:
    with pytest.raises(TypeError, match="NoInverseForgotten"):
        NoInverseForgotten()
    plant = NoInverseDeclared()
    report = check_plant(plant)
    assert report.ok and report.max_inverse_error is None


# -- the base class ------------------------------------------------------------------------
@pytest.mark.parametrize("low,high,limit,pattern", [
    ([0.0, 0.0], [1.0], [1.0], "shapes"),
    ([1.0], [0.0], [1.0], "low < high"),
    ([0.0], [math.nan], [1.0], "finite"),
    ([0.0], [math.inf], [1.0], "finite"),
    ([0.0], [1.0], [0.0], "positive"),
    ([0.0], [1.0], [-1.0], "positive"),
])
def test_bad_boxes_raise(low: list, high: list, limit: list, pattern: str) -> None:
    class P(Integrator):
        def __init__(self) -> None:
            Plant.__init__(self, low, high, limit)

    with pytest.raises(UwlInputError, match=pattern):
        P()


def test_sizes() -> None:
    p = Integrator()
    assert (p.n, p.m) == (2, 2)
    assert (NoInverseDeclared().n, NoInverseDeclared().m) == (1, 1)


def test_step_applies_g_and_clips_control() -> None:
    p = Integrator()
    x, wall = p.step([1.0, 1.0], [0.5, -1.5])
    assert np.array_equal(x, [1.5, -0.5]) and not wall
    # y = [5, -7] is clipped to K = 2: x = [1 + 2, 1 - 2]
    x, wall = p.step([1.0, 1.0], [5.0, -7.0])
    assert np.array_equal(x, [3.0, -1.0]) and not wall


def test_step_stops_at_the_wall() -> None:
    p = Integrator()
    x, wall = p.step([9.5, -9.0], [2.0, -2.0])
    assert np.array_equal(x, [10.0, -10.0]) and wall
    x, wall = p.step([10.0, 0.0], [0.0, 0.0])  # resting on the wall is not hitting it
    assert np.array_equal(x, [10.0, 0.0]) and not wall


def test_step_rejects_bad_vectors() -> None:
    p = Integrator()
    with pytest.raises(UwlInputError, match="state x"):
        p.step([1.0, 2.0, 3.0], [0.0, 0.0])
    with pytest.raises(UwlInputError, match="control y"):
        p.step([1.0, 2.0], [math.nan, 0.0])


def test_sample_start() -> None:
    p = Integrator()
    rng = np.random.default_rng(0)
    for _ in range(20):
        x = p.sample_start(rng, "any")
        assert np.all(x >= -10.0) and np.all(x <= 10.0)
        x = p.sample_start(rng, "slope")
        assert 0.0 < p.reward(x) < 1.0


def test_sample_start_on_a_flat_plant_raises() -> None:
    with pytest.raises(UwlInputError, match="slope"):
        Flat().sample_start(np.random.default_rng(0), "slope")


def test_a_step_starts_where_the_state_is_by_default() -> None:
    plant = Integrator()
    x = np.array([1.0, -2.0])
    origin = plant.step_origin(x)
    assert np.array_equal(origin, x)
    origin[0] = 9.0  # a copy: the caller's state is not changed through it
    assert x[0] == 1.0
