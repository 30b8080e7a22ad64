"""State axes that wrap around their box: an angle (Plant.wraps)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import uwl
from uwl import Learner, UwlInputError, check_controller, check_plant


class Dial(uwl.Plant):
    """An angle in [-π, π) turned by up to 0.5 rad a step; the reward peaks at 3.0 rad."""

    wraps = (0,)

    def __init__(self) -> None:
        super().__init__([-math.pi], [math.pi], [0.5])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.array([y[0]])

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.array([dx[0]])

    def reward(self, x: np.ndarray) -> float:
        off = abs(float(self.difference(np.array([3.0]), x)[0]))
        return float(np.ceil(10 * max(0.0, 1.0 - off / 2.0)) / 10)


def test_a_step_past_one_end_comes_in_at_the_other() -> None:
    dial = Dial()
    x_next, hit = dial.step([3.0], [0.5])
    assert x_next[0] == pytest.approx(3.5 - 2 * math.pi) and not hit
    assert dial.step([-3.0], [-0.5])[0][0] == pytest.approx(-3.5 + 2 * math.pi)
    assert check_plant(dial).ok


def test_a_difference_goes_the_short_way_round() -> None:
    dial = Dial()
    # from 3.0 to -3.0 is 0.283 rad forwards across the wrap, not 6 back
    assert dial.difference(np.array([3.0]), np.array([-3.0]))[0] == pytest.approx(
        2 * math.pi - 6.0)
    assert dial.difference(np.array([-3.0]), np.array([3.0]))[0] == pytest.approx(
        6.0 - 2 * math.pi)
    assert dial.difference(np.array([0.5]), np.array([1.0]))[0] == 0.5  # no wrap, as it is


def test_the_undo_of_a_move_across_the_wrap_is_the_short_way_back() -> None:
    learner = Learner(Dial(), "without_hindsight", seed=0)
    x, y = np.array([3.0]), np.array([0.4])
    x_next = Dial().step(x, y)[0]  # 3.4 - 2π = -2.883
    m = learner.observe(x, y, x_next, -0.1)
    (undo,) = [u for u in m.updates if u.rule == "8-7"]
    assert undo.new_target[0] == pytest.approx(-0.4)  # back across the wrap, not +6.28


def test_a_dial_passes_the_controller_check_and_learns_across_the_wrap() -> None:
    dial = Dial()
    report = check_controller(lambda s: Learner(dial, seed=s), dial, steps=10, samples=8)
    assert report.ok and report.saved
    learner = Learner(dial, seed=0)
    walks = uwl.run_walks(learner, dial, uwl.RewardTeacher(dial.reward),
                          uwl.WalkProtocol(walks=10, steps=60), seed=0)
    assert uwl.success_rate(walks[1:]) >= 0.7


def test_wraps_must_name_state_axes() -> None:
    class Bad(Dial):
        wraps = (1,)

    with pytest.raises(UwlInputError, match=r"wraps must name state axes 0..0, got \(1,\)"):
        Bad()
