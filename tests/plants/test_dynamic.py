"""Tests for :mod:`plants.dynamic`: second-order plants built as a user builds them."""

from __future__ import annotations

import numpy as np
import pytest

from lab.reproduce.tracking import advantage_config, competence
from plants.dynamic import LQR_R, SET_POINTS, TIME_STEP, dc_motor, mass_spring_damper
from uwl import Learner, RewardTeacher, WalkProtocol, check_plant, run_walks
from uwl.models.lqr import lqr_controller


@pytest.mark.parametrize("name", sorted(SET_POINTS))
def test_the_set_point_is_an_equilibrium_at_the_top(name: str) -> None:
    sp = SET_POINTS[name]()
    plant = sp.plant
    assert check_plant(plant).ok
    assert np.max(np.abs(plant.g(sp.hold, sp.goal))) < 1e-9  # the holding control holds
    assert plant.reward(sp.goal) == plant.reward_top == 1.0
    corner = plant.state_high if name != "dc-motor" else plant.state_low
    assert 0 <= plant.reward(corner) < 0.5


@pytest.mark.parametrize("name", sorted(SET_POINTS))
def test_lqr_reaches_and_holds_every_set_point(name: str) -> None:
    sp = SET_POINTS[name]()
    lqr = lqr_controller(sp.plant, sp.Q, [[LQR_R]], TIME_STEP, x0=sp.goal, y0=sp.hold)
    walks = run_walks(lqr, sp.plant, RewardTeacher(sp.plant.reward),
                      WalkProtocol(walks=3, steps=200, slope_starts=3, hold=20), seed=0)
    assert all(w.success for w in walks)


@pytest.mark.parametrize("build", [dc_motor, mass_spring_damper])
def test_the_advantage_rule_learns_to_hold_a_set_point(build) -> None:
    # measured on a coarse memory (20 cells per axis) and 10 walks of 200 steps: competent
    # (3 walks held in a row) on 6 and 4 of seeds 0-7; the set points page runs the full size
    competent = 0
    for seed in range(8):
        sp = build()
        learner = Learner(sp.plant, advantage_config(), seed=seed, resolution=20)
        walks = run_walks(learner, sp.plant, RewardTeacher(sp.plant.reward),
                          WalkProtocol(walks=10, steps=200, slope_starts=6, hold=20), seed=seed)
        competent += competence([w.success for w in walks]) is not None
    assert competent >= 4


def test_competence_by_hand() -> None:
    assert competence([False, True, True, False, True, True, True]) == 4
    assert competence([True, True, False, True]) is None
    assert competence([True, True], run=2) == 0
