"""The learner says when walk after walk ends no better than it began (uwl.stall)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import uwl
from plants.social import SocialPositioning
from uwl.stall import LearningStalled, StallWatch


class Flat(uwl.Plant):
    """A plant whose reward never changes: nothing a move does can be learnt from."""

    def __init__(self) -> None:
        super().__init__([0.0], [10.0], [1.0])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.array([y[0]])

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.array([dx[0]])

    def reward(self, x: np.ndarray) -> float:
        return 0.5


def test_five_flat_walks_in_a_row_warn_once_with_what_to_check() -> None:
    watch = StallWatch("Flat")
    for _ in range(4):
        watch.observe(0.0)
        watch.end_walk()
    assert watch.flat == 4 and not watch.warned
    watch.observe(0.2)  # a walk that gained: the count starts again
    watch.end_walk()
    assert watch.flat == 0
    with pytest.warns(LearningStalled, match=r"5 walks in a row on Flat .*check_plant"):
        for _ in range(5):
            watch.observe(-0.1)
            watch.end_walk()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        watch.observe(0.0)
        watch.end_walk()  # once only
    watch.end_walk()  # a walk of no steps is not counted
    assert watch.flat == 6


def test_a_learner_on_a_flat_reward_warns_and_one_that_learns_does_not() -> None:
    flat = Flat()
    with pytest.warns(LearningStalled):
        uwl.run_walks(uwl.Learner(flat), flat, uwl.RewardTeacher(flat.reward),
                      uwl.WalkProtocol(walks=6, steps=10, hold=5), seed=0)
    social = SocialPositioning("one-peak")
    with warnings.catch_warnings():
        warnings.simplefilter("error", LearningStalled)
        uwl.run_walks(uwl.Learner(social), social, uwl.RewardTeacher(social.reward),
                      uwl.WalkProtocol(walks=8, steps=200), seed=0)
    clicks = uwl.Learner(flat, teacher=uwl.ClickTeacher(flat.reward))
    assert clicks.stall is None  # a click's sum says nothing of where a walk ended
