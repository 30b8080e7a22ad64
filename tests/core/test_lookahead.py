"""Tests for acting on a plan of the learnt field (``LearnerConfig.lookahead``).

Worked by hand on a plant whose state moves by twice the control, ``g(y, x) = 2y`` and
``h(x, dx) = dx / 2``, in a box of ±1500 with K = 500 per axis, and a field that asks for a
quarter of the way to a goal, so that each step on the model goes half the way there.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import Learner, LearnerConfig, UwlInputError
from uwl.lookahead import Field, plan
from uwl.plant import Plant


class Doubler(Plant):
    """The state moves by twice the control."""

    def __init__(self) -> None:
        super().__init__([-1500.0, -1500.0], [1500.0, 1500.0], [500.0, 500.0])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return 2.0 * np.asarray(y, dtype=np.float64)

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64) / 2.0

    def reward(self, x: np.ndarray) -> float:
        return 0.0


class Blind(Doubler):
    """The same plant without an inverse model."""

    has_inverse = False


K = np.array([500.0, 500.0])


def towards(goal: np.ndarray) -> Field:
    def field(z: np.ndarray) -> np.ndarray:
        return np.asarray((goal - z) / 4.0, dtype=np.float64)
    return field


def test_three_steps_half_the_way_each() -> None:
    # 0 -> 400 -> 600 -> 700 on the model; h(0, 700) = 350
    goal = np.array([800.0, 0.0])
    x = np.zeros(2)
    got = plan(x, towards(goal)(x), towards(goal), Doubler(), 3, K)
    assert got == pytest.approx([350.0, 0.0])


def test_a_plan_over_the_limit_is_shortened_along_its_direction() -> None:
    # the plan is (350, 175); within (200, 500) it is (200, 100), not clipped to (200, 175)
    goal = np.array([800.0, 400.0])
    x = np.zeros(2)
    got = plan(x, towards(goal)(x), towards(goal), Doubler(), 3, np.array([200.0, 500.0]))
    assert got == pytest.approx([200.0, 100.0])


def test_the_plan_stays_in_the_box() -> None:
    # from 1000 a constant 500 moves 1000 a step: 1500 (the box's edge) on every step
    def field(z: np.ndarray) -> np.ndarray:
        return np.array([500.0, 0.0])
    x = np.array([1000.0, 0.0])
    assert plan(x, field(x), field, Doubler(), 3, K) == pytest.approx([250.0, 0.0])


def test_one_step_is_the_field_itself() -> None:
    x = np.array([100.0, -200.0])
    y = np.array([120.0, 30.0])
    assert plan(x, y, towards(np.zeros(2)), Doubler(), 1, K) == pytest.approx(y)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-1400, 1400), min_size=2, max_size=2),
       st.lists(st.floats(-1400, 1400), min_size=2, max_size=2),
       st.integers(1, 8), st.floats(10.0, 500.0))
def test_a_plan_is_within_its_limit_and_points_where_the_model_leads(
        start: list[float], goal: list[float], steps: int, limit: float) -> None:
    x, g = np.array(start), np.array(goal)
    got = plan(x, towards(g)(x), towards(g), Doubler(), steps, np.array([limit, limit]))
    assert np.all(np.abs(got) <= limit * (1 + 1e-9))
    # the field halves the way each step: the model ends at g - (g - x) / 2**steps
    whole = (g - x) * (1 - 0.5 ** steps) / 2.0
    assert abs(got[0] * whole[1] - got[1] * whole[0]) <= 1e-6 * (1 + np.abs(whole).max() ** 2)


def test_the_learner_acts_on_the_plan_and_stores_the_fields_control() -> None:
    plant = Doubler()
    learner = Learner(plant, LearnerConfig(lookahead=4, exploration=0.0), seed=3)
    x = np.array([100.0, -50.0])
    field = learner.output(x[None])[0]
    want = plan(x, field, lambda z: learner.output(z[None])[0], plant, 4, K)
    y = learner.act(x)
    assert y == pytest.approx(want, rel=1e-6, abs=1e-9)
    assert not np.allclose(y, field)
    learner.observe(x, y, x + 2.0 * y, 0.5)
    # rule 8-6 stores what the field asked for at x, not the plan applied
    assert learner.memory.target(learner.memory.cell(x)) == pytest.approx(field, rel=1e-6)


def test_a_control_that_is_not_the_plan_is_stored_as_applied() -> None:
    plant = Doubler()
    learner = Learner(plant, LearnerConfig(lookahead=4, exploration=0.0), seed=3)
    x = np.array([100.0, -50.0])
    learner.act(x)
    y = np.array([40.0, 10.0])
    learner.observe(x, y, x + 2.0 * y, 0.5)
    assert learner.memory.target(learner.memory.cell(x)) == pytest.approx(y)


def test_the_plan_is_the_limit_of_the_targets() -> None:
    learner = Learner(Doubler(), LearnerConfig(lookahead=6, target_limit=0.1,
                                               exploration=0.0), seed=1)
    for x in ([0.0, 0.0], [900.0, -700.0], [-1400.0, 1400.0]):
        assert np.all(np.abs(learner.act(np.array(x))) <= 50.0 + 1e-9)


def test_without_h_lookahead_is_refused() -> None:
    with pytest.raises(UwlInputError, match=r"lookahead \(lookahead=4\).*inverse model h"):
        Learner(Blind(), LearnerConfig(lookahead=4, exploration=0.0), seed=3)


@pytest.mark.parametrize("bad", [-1, 1.5, True, "3"])
def test_a_bad_lookahead_is_named(bad: object) -> None:
    with pytest.raises(UwlInputError, match="lookahead"):
        LearnerConfig(lookahead=bad)  # type: ignore[arg-type]


def test_shortened_keeps_the_direction_and_leaves_a_control_within_its_limit() -> None:
    from uwl.lookahead import shortened

    limit = np.array([200.0, 500.0])
    # over by 350 / 200 = 1.75 on the first axis: (350, 175) / 1.75
    assert shortened(np.array([350.0, 175.0]), limit) == pytest.approx([200.0, 100.0])
    within = np.array([-150.0, 400.0])
    assert np.array_equal(shortened(within, limit), within)
