"""Tests for the belief over the goal (``uwl.belief``, belief-1 to belief-3).

Worked by hand on a box of one axis, [-1, 1], with a grid of three goals -1, 0 and 1,
ε = 0.1 and s = 2. The move from 0.2 to 0.6 (L = 0.4) went straight away from -1 and 0
(u = -1) and straight at 1 (u = 1), so P(approve) is 0.1 + 0.8 σ(-2) = 0.195362 for the
first two and 0.1 + 0.8 σ(2) = 0.804638 for the third.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import UwlInputError
from uwl.belief import CONTENT_RADII, GoalBelief


def line(memory: float = math.inf) -> GoalBelief:
    """Progress alone (belief-2), the model the hand-worked numbers below work on."""
    return GoalBelief([-1.0], [1.0], cells=3, wrong=0.1, sharpness=2.0, memory=memory,
                      settled=())


def test_an_approval_weighs_each_goal_by_its_share_of_the_move() -> None:
    b = line()
    assert b.update([0.2], [0.6], 1.0)
    # 0.195362 / 1.195362 and 0.804638 / 1.195362
    assert b.posterior() == pytest.approx([0.163434, 0.163434, 0.673133], abs=1e-6)
    assert b.goal() == pytest.approx([0.509699], abs=1e-6)  # 0.673133 - 0.163434
    # sqrt(0.163434 (1.509699² + 0.509699²) + 0.673133 · 0.490301²)
    assert b.spread() == pytest.approx(0.759456, abs=1e-6)
    assert b.heard == 1


def test_a_disapproval_weighs_by_the_other_side() -> None:
    b = line()
    b.update([0.2], [0.6], -1.0)
    # 0.804638 / 1.804638 and 0.195362 / 1.804638
    assert b.posterior() == pytest.approx([0.445872, 0.445872, 0.108256], abs=1e-6)
    assert b.goal() == pytest.approx([-0.337616], abs=1e-6)


def test_memory_weighs_the_older_judgement_down() -> None:
    # M = 2: the first approval weighs 1/2 when the second comes, so each goal weighs q^1.5
    b = line(memory=2.0)
    b.update([0.2], [0.6], 1.0)
    b.update([0.2], [0.6], 1.0)
    # 0.195362^1.5 = 0.086350, 0.804638^1.5 = 0.721766
    assert b.posterior() == pytest.approx([0.096537, 0.096537, 0.806926], abs=1e-5)


@pytest.mark.parametrize(("x", "x_next", "feedback"), [
    ([0.2], [0.6], 0.0),    # nothing said
    ([0.3], [0.3], 1.0),    # no move
    ([1.0], [0.6], 1.0),    # starts on the boundary: clipped there
    ([0.2], [-1.0], -1.0),  # ends on it
])
def test_what_is_not_evidence_leaves_the_belief_flat(x: list[float], x_next: list[float],
                                                     feedback: float) -> None:
    b = line()
    assert not b.update(x, x_next, feedback)
    assert b.posterior() == pytest.approx([1 / 3] * 3)
    assert b.heard == 0


@pytest.mark.parametrize(("x", "x_next", "feedback", "named"), [
    ([math.nan], [0.6], 1.0, "state x"),
    ([0.2], [0.6, 0.1], 1.0, "state x_next"),
    ([0.2], [0.6], math.inf, "feedback"),
    ([0.2], [0.6], "yes", "feedback"),
])
def test_a_bad_value_is_named_and_changes_nothing(x: list[float], x_next: list[float],
                                                   feedback: object, named: str) -> None:
    b = line()
    b.update([0.2], [0.6], 1.0)
    before = b.posterior()
    with pytest.raises(UwlInputError, match=named):
        b.update(x, x_next, feedback)  # type: ignore[arg-type]
    assert np.array_equal(b.posterior(), before)
    assert b.heard == 1


@pytest.mark.parametrize(("kwargs", "named"), [
    ({"wrong": 0.5}, "wrong"), ({"wrong": -0.1}, "wrong"), ({"sharpness": 0.0}, "sharpness"),
    ({"memory": 0.5}, "memory"), ({"cells": 1}, "cells"), ({"cells": 2.5}, "cells"),
])
def test_bad_settings_are_named(kwargs: dict[str, float], named: str) -> None:
    with pytest.raises(UwlInputError, match=named):
        GoalBelief([-1.0], [1.0], **kwargs)  # type: ignore[arg-type]


def test_a_box_must_be_finite_and_open() -> None:
    with pytest.raises(UwlInputError, match="low < high"):
        GoalBelief([0.0, -1.0], [0.0, 1.0])
    with pytest.raises(UwlInputError, match="low < high"):
        GoalBelief([-math.inf], [1.0])


def test_a_box_of_many_axes_gets_a_coarser_grid() -> None:
    assert len(GoalBelief([-1.0] * 2, [1.0] * 2).points) == 61 ** 2
    assert len(GoalBelief([-1.0] * 4, [1.0] * 4).points) == 22 ** 4  # 250000 ** 0.25 = 22.4


def test_forget_makes_it_flat_again() -> None:
    b = line()
    b.update([0.2], [0.6], 1.0)
    b.forget()
    assert b.posterior() == pytest.approx([1 / 3] * 3)
    assert b.heard == 0


@settings(max_examples=200, deadline=None)
@given(x=st.tuples(st.floats(-1400, 1400), st.floats(-1400, 1400)),
       move=st.tuples(st.floats(-300, 300), st.floats(-300, 300)),
       approve=st.booleans())
def test_a_judgement_moves_mass_to_the_side_it_favours(x: tuple[float, float],
                                                       move: tuple[float, float],
                                                       approve: bool) -> None:
    a = np.array(x)
    b = a + np.array(move)
    belief = GoalBelief([-1500.0, -1500.0], [1500.0, 1500.0], cells=21)
    pts = belief.points
    ahead = np.linalg.norm(pts - b, axis=1) < np.linalg.norm(pts - a, axis=1)
    behind = np.linalg.norm(pts - b, axis=1) > np.linalg.norm(pts - a, axis=1)
    before = float(np.mean(ahead))
    took = belief.update(a, b, 1.0 if approve else -1.0)
    w = belief.posterior()
    assert w.sum() == pytest.approx(1.0)
    if not took or not ahead.any() or not behind.any():
        return
    share = float(w[ahead].sum())
    # an approval makes the goals the move came nearer to likelier, a disapproval less so
    assert share > before if approve else share < before


def test_noisy_judgements_of_random_moves_find_the_goal() -> None:
    rng = np.random.default_rng(3)
    goal = np.array([-700.0, 700.0])
    belief = GoalBelief([-1500.0, -1500.0], [1500.0, 1500.0], memory=math.inf)
    for _ in range(200):
        x = rng.uniform(-1400, 1400, 2)
        x_next = np.clip(x + rng.normal(0.0, 300.0, 2), -1400, 1400)
        nearer = np.linalg.norm(x_next - goal) < np.linalg.norm(x - goal)
        click = 1.0 if nearer else -1.0
        belief.update(x, x_next, -click if rng.random() < 0.1 else click)
    assert np.linalg.norm(belief.goal() - goal) < 150.0
    assert belief.spread() < 200.0


def test_a_teacher_content_where_the_move_ended_is_a_second_reading() -> None:
    # ρ = 1 grid step (1.0 here): the move ended 1.6, 0.6 and 0.4 from the goals, so
    # content is exp(-1.28), exp(-0.18), exp(-0.08) = 0.278037, 0.835270, 0.923116, each
    # above σ(s u); P(approve | G, 1) = 0.322430, 0.768216, 0.838493. With ρ = 0 the
    # first test's 0.195362, 0.195362, 0.804638; summed over ρ and normalised:
    b = GoalBelief([-1.0], [1.0], cells=3, wrong=0.1, sharpness=2.0, memory=math.inf,
                   settled=(0.0, 1.0))
    b.update([0.2], [0.6], 1.0)
    assert b.posterior() == pytest.approx([0.165720, 0.308394, 0.525886], abs=1e-6)


def test_a_negative_settled_radius_is_named() -> None:
    with pytest.raises(UwlInputError, match="settled radius"):
        GoalBelief([-1.0], [1.0], settled=(-1.0,))


def test_a_late_judgement_weighs_each_move_it_may_be_about() -> None:
    # heard on 0.2 -> 0.6 (chance 0.75), or about the move before, 0.6 -> 0.2 (0.25), which
    # went straight at -1 and 0 and away from 1: P(approve) = 0.75 q(heard) + 0.25 q(before)
    # = 0.347681, 0.347681, 0.652319 (belief-5)
    b = line()
    assert b.judge([([0.2], [0.6]), ([0.6], [0.2])], [0.75, 0.25], 1.0)
    assert b.posterior() == pytest.approx([0.257985, 0.257985, 0.484030], abs=1e-6)


def test_a_move_that_says_nothing_answers_either_way_by_chance() -> None:
    # the earlier move starts on the boundary: 0.75 q(heard) + 0.25 / 2
    b = line()
    assert b.judge([([0.2], [0.6]), ([1.0], [0.6])], [0.75, 0.25], 1.0)
    assert b.posterior() == pytest.approx([0.213541, 0.213541, 0.572918], abs=1e-6)
    assert not b.judge([([1.0], [0.6])], [1.0], 1.0)  # nothing at all: no evidence
    assert b.heard == 1


@pytest.mark.parametrize("chances", [[1.0], [0.5, -0.5], [0.0, 0.0], [math.nan, 1.0]])
def test_bad_chances_are_named_and_change_nothing(chances: list[float]) -> None:
    b = line()
    with pytest.raises(UwlInputError, match="chances"):
        b.judge([([0.2], [0.6]), ([0.6], [0.2])], chances, 1.0)
    assert b.heard == 0
    assert b.posterior() == pytest.approx([1 / 3] * 3)


def test_the_goal_is_given_as_a_copy_and_follows_new_evidence() -> None:
    b = line()
    b.update([0.2], [0.6], 1.0)
    g = b.goal()
    g[0] = 99.0  # the caller's copy
    assert b.goal() == pytest.approx([0.509699], abs=1e-6)
    b.update([0.2], [0.6], -1.0)  # an approval and a disapproval of one move cancel out
    assert b.goal() == pytest.approx([0.0], abs=1e-12)


def test_by_default_a_teacher_may_be_content_with_where_a_move_ended() -> None:
    b = GoalBelief([-1.0], [1.0])
    assert b.settled == CONTENT_RADII
    assert b.settings()["settled"] == list(CONTENT_RADII)
    assert GoalBelief([-1.0], [1.0], settled=()).settings()["settled"] == []
