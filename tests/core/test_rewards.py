"""Tests for :mod:`uwl.rewards`: the goal region, quantisation and the Lyapunov reward."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import GoalReward, UwlInputError, lyapunov_reward, quantise
from uwl.models.linear import LinearPlant

GOLDEN = (1 + math.sqrt(5)) / 2


def test_quantise_by_hand() -> None:
    # q = 10: ceil(9.5) / 10 = 1.0, 9 / 10 stays, 0 stays 0, ceil(9.1) / 10 = 1.0
    assert quantise(0.95, 10) == 1.0
    assert quantise(0.9, 10) == pytest.approx(0.9)
    assert quantise(0.0, 10) == 0.0
    assert quantise(0.91, 10) == 1.0
    assert quantise(0.42, None) == 0.42


def test_goal_region_and_levels_by_hand() -> None:
    # w = (1, 1), x* = 0, x = (0.3, 0.4): d = sqrt((0.09 + 0.16) / 2) = 0.353553, r = 0.646447
    x = np.array([0.3, 0.4])
    assert GoalReward(2, None, None)(x) == pytest.approx(1 - math.sqrt(0.125))
    assert GoalReward(2, None, None, goal_radius=0.4)(x) == 1.0  # d <= 0.4: the goal
    assert GoalReward(2, None, None, goal_radius=0.3)(x) == pytest.approx(1 - math.sqrt(0.125))
    # 4 levels: ceil(4 * 0.646447) / 4 = 3 / 4
    assert GoalReward(2, None, None, levels=4)(x) == 0.75


def test_goal_region_on_a_linear_plant() -> None:
    sys = control.ss([[0.0, 1.0], [-4.0, -0.4]], [[0.0], [1.0]], np.eye(2), np.zeros((2, 1)))
    plant = LinearPlant(sys, 0.05, [-1, -2], [1, 2], [10], goal=[0.5, 0.0], goal_radius=0.05,
                        reward_levels=20)
    assert plant.reward(np.array([0.52, 0.03])) == plant.reward_top  # d = 0.0255: inside
    # d = sqrt((0.2² + 0²) / 2) = 0.141421, r = 0.858579, 20 steps: ceil(17.17) / 20 = 0.9
    assert plant.reward(np.array([0.3, 0.0])) == pytest.approx(0.9)


def test_lyapunov_reward_scalar_by_hand() -> None:
    # x+ = x + u, Q = R = 1: the Riccati equation P = P - P² / (1 + P) + 1 gives
    # P² - P - 1 = 0, P = (1 + √5) / 2 (the golden ratio)
    r = lyapunov_reward((np.array([[1.0]]), np.array([[1.0]])), [[1.0]], [[1.0]], 1.0)
    assert r.P[0, 0] == pytest.approx(GOLDEN, rel=1e-9)
    assert r(np.array([1.0])) == pytest.approx(math.exp(-GOLDEN), rel=1e-9)  # 0.198288
    assert r(np.array([0.0])) == 1.0
    # s = 2, x = 2: V = 4 P = 6.472136, r = exp(-3.236068) = 0.039305; 10 levels: 0.1
    r2 = lyapunov_reward((np.array([[1.0]]), np.array([[1.0]])), [[1.0]], [[1.0]], 2.0,
                         levels=10, goal=[0.0])
    assert r2.value(np.array([2.0])) == pytest.approx(4 * GOLDEN)
    assert r2(np.array([2.0])) == pytest.approx(0.1)
    # a goal region of radius 0.5 in P's norm: V(0.3) = 0.09 P = 0.1456 <= 0.25 gives 1,
    # V(0.5) = 0.25 P = 0.4045 > 0.25 gives exp(-0.4045) = 0.667271
    r3 = lyapunov_reward((np.array([[1.0]]), np.array([[1.0]])), [[1.0]], [[1.0]], 1.0,
                         goal_radius=0.5)
    assert r3(np.array([0.3])) == 1.0
    assert r3(np.array([0.5])) == pytest.approx(math.exp(-0.25 * GOLDEN))


def test_lyapunov_reward_from_a_linear_plant() -> None:
    sys = control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.eye(2), np.zeros((2, 1)))
    plant = LinearPlant(sys, 0.1, [-1, -1], [1, 1], [2.0])
    r = lyapunov_reward(plant, np.eye(2), [[0.1]], 1.0)
    P, _, _ = control.dare(plant.A_d, plant.B_d, np.eye(2), [[0.1]])
    assert r.P == pytest.approx(P)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-2, 2), min_size=4, max_size=4),
       st.lists(st.floats(-1, 1), min_size=2, max_size=2))
def test_one_step_greedy_on_the_lyapunov_reward_stabilises(a: list[float], b: list[float]
                                                           ) -> None:
    # the design rule: the control maximising r(x+) (minimising V(x+)) is
    # u = -(BᵀPB)⁻¹ BᵀPA x, and its closed loop is stable for any stabilisable model
    A = np.array(a).reshape(2, 2)
    B = np.array(b).reshape(2, 1)
    ctrb = np.hstack([B, A @ B])
    # the 2 x 2 determinant written out: LU's det warns on an exactly singular draw
    if abs(ctrb[0, 0] * ctrb[1, 1] - ctrb[0, 1] * ctrb[1, 0]) < 1e-2:
        return  # not controllable enough to pose the question
    r = lyapunov_reward((A, B), np.eye(2), [[1.0]], 1.0)
    gain = np.linalg.solve(B.T @ r.P @ B, B.T @ r.P @ A)
    assert np.max(np.abs(np.linalg.eigvals(A - B @ gain))) < 1.0


@pytest.mark.parametrize("kwargs", [{"scale": 0.0}, {"scale": math.nan}, {"levels": 0},
                                    {"Q": np.eye(3)}, {"goal": [1.0, 2.0, 3.0]},
                                    {"goal_radius": -1.0}])
def test_lyapunov_reward_refuses_bad_input(kwargs: dict[str, object]) -> None:
    args: dict[str, object] = {"Q": np.eye(2), "R": [[1.0]], "scale": 1.0}
    args.update(kwargs)
    with pytest.raises(UwlInputError):
        lyapunov_reward((np.eye(2), np.ones((2, 1))), **args)  # type: ignore[arg-type]


def test_lyapunov_reward_refuses_a_model_without_matrices() -> None:
    with pytest.raises(UwlInputError, match="A_d and B_d"):
        lyapunov_reward(object(), np.eye(2), [[1.0]], 1.0)
    with pytest.raises(UwlInputError, match="Riccati"):
        lyapunov_reward((np.array([[2.0]]), np.array([[0.0]])), [[1.0]], [[1.0]], 1.0)


def test_goal_reward_refuses_bad_region() -> None:
    with pytest.raises(UwlInputError, match="goal_radius"):
        GoalReward(2, None, None, goal_radius=-0.1)
    with pytest.raises(UwlInputError, match="levels"):
        GoalReward(2, None, None, levels=2.5)  # type: ignore[arg-type]
