"""The emergency stop's distance: how far the gap closes while the robot brakes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from plants.pioneer.braking import closure_mm
from plants.pioneer.estimation import Estimate
from plants.pioneer.loop import Blackboard, EmergencyStop, approach_speeds
from uwl.errors import UwlInputError


def test_closure_towards_a_person_at_rest_by_hand() -> None:
    # 300 mm/s for 0.1 s, then 300² / (2 × 300) mm of braking: 30 + 150
    assert closure_mm(300.0, 0.0, 300.0, 2000.0, 0.1) == pytest.approx(180.0)
    assert closure_mm(500.0, 800.0, 500.0, math.inf, 0.0) == pytest.approx(250.0)


def test_closure_behind_a_person_who_keeps_their_pace_is_the_relative_speeds() -> None:
    assert closure_mm(919.0, 919.0, 600.0, 0.0, 0.1) == 0.0
    # c = 400: 400 × 0.1 + 400² / 1200
    assert closure_mm(1200.0, 800.0, 600.0, 0.0, 0.1) == pytest.approx(40.0 + 400.0 ** 2 / 1200)


def test_closure_behind_a_person_who_brakes_by_hand() -> None:
    # robot 1000 mm/s braking at 500: 1000 mm in 2 s; person 1000 mm/s braking at 1000:
    # 500 mm in 1 s; the robot is the faster throughout, so the closure is 1000 - 500
    assert closure_mm(1000.0, 1000.0, 500.0, 1000.0, 0.0) == pytest.approx(500.0)


def test_closure_is_largest_where_the_speeds_cross() -> None:
    # robot 1000 - 2000 t, person 500 - 500 t: equal at t = 1/3 s, where the robot has
    # gone 1000/3 - 1000/9 and the person 500/3 - 250/9 mm; at rest both have gone 250
    assert closure_mm(1000.0, 500.0, 2000.0, 500.0, 0.0) == pytest.approx(
        1000 / 3 - 1000 / 9 - (500 / 3 - 250 / 9))


def test_closure_with_a_person_walking_at_the_robot_by_hand() -> None:
    # the robot stops after 0.1 + 500/500 s, 50 + 250 mm on; the person comes 500 × 1.1
    assert closure_mm(500.0, -500.0, 500.0, 2000.0, 0.1) == pytest.approx(850.0)


def test_a_robot_not_moving_towards_the_person_closes_nothing() -> None:
    assert closure_mm(0.0, -900.0, 300.0, 0.0, 0.1) == 0.0
    assert closure_mm(-400.0, 0.0, 300.0, 0.0, 0.1) == 0.0


@pytest.mark.parametrize("args", [(math.nan, 0.0, 300.0, 0.0, 0.1),
                                  (100.0, math.inf, 300.0, 0.0, 0.1),
                                  (100.0, 0.0, 0.0, 0.0, 0.1),
                                  (100.0, 0.0, 300.0, -1.0, 0.1),
                                  (100.0, 0.0, 300.0, 0.0, -0.1)])
def test_closure_rejects_bad_input(args: tuple[float, ...]) -> None:
    with pytest.raises(UwlInputError):
        closure_mm(*args)


def _simulated(toward: float, away: float, decel: float, person_decel: float,
               lag_s: float) -> float:
    """The closure by small time steps, for comparison."""
    dt = 1e-4
    t = np.arange(0.0, lag_s + toward / decel + dt, dt)
    v_r = np.where(t <= lag_s, toward, np.maximum(toward - decel * (t - lag_s), 0.0))
    v_p = away if away <= 0 else np.maximum(away - person_decel * t, 0.0)
    gap = np.cumsum((v_r - v_p) * dt)
    return float(max(0.0, gap.max()))


speeds = st.floats(-1500.0, 1500.0)


@settings(max_examples=200, deadline=None)
@given(toward=st.floats(1.0, 1500.0), away=speeds, decel=st.floats(100.0, 3000.0),
       person_decel=st.floats(0.0, 5000.0), lag_s=st.floats(0.0, 0.3))
def test_closure_matches_small_steps(toward: float, away: float, decel: float,
                                     person_decel: float, lag_s: float) -> None:
    exact = closure_mm(toward, away, decel, person_decel, lag_s)
    assert exact == pytest.approx(_simulated(toward, away, decel, person_decel, lag_s),
                                  abs=1.0, rel=1e-3)


@settings(max_examples=300, deadline=None)
@given(toward=speeds, away=st.floats(0.0, 1500.0), decel=st.floats(100.0, 3000.0),
       lo=st.floats(0.0, 5000.0), hi=st.floats(0.0, 5000.0), lag_s=st.floats(0.0, 0.3))
def test_closure_grows_with_the_persons_braking(toward: float, away: float, decel: float,
                                                lo: float, hi: float, lag_s: float) -> None:
    lo, hi = sorted((lo, hi))
    # a person who keeps their pace, who brakes, who brakes harder, who is at rest
    keep = closure_mm(toward, away, decel, 0.0, lag_s)
    soft = closure_mm(toward, away, decel, lo, lag_s)
    hard = closure_mm(toward, away, decel, hi, lag_s)
    rest = closure_mm(toward, away, decel, math.inf, lag_s)
    assert keep <= soft + 1e-6 and soft <= hard + 1e-6 and hard <= rest + 1e-6
    braking = max(toward, 0.0) * lag_s + max(toward, 0.0) ** 2 / (2 * decel)
    assert rest == pytest.approx(braking)


def _walking_ahead(gap_mm: float, speed: float) -> Blackboard:
    """A board: the person straight ahead, ``gap_mm`` from the robot's body, walking
    away at ``speed``, the robot following at the same speed."""
    z = np.zeros(2)
    q = np.array([gap_mm + 450.0, 0.0])
    est = Estimate(q, z, np.array([speed * 0.5, 0.0]), 0.0, z, True, 0.5)
    board = Blackboard(estimate=est, proximity_mm=gap_mm)
    board.toward_mm_s, board.away_mm_s = approach_speeds(speed, est, float(q[0]))
    board.closing_mm_s = board.toward_mm_s - board.away_mm_s
    return board


def test_a_stop_that_takes_the_person_to_brake_stops_a_close_follower() -> None:
    board = _walking_ahead(500.0, 1200.0)
    assert (board.toward_mm_s, board.away_mm_s) == pytest.approx((1200.0, 1200.0))
    assert EmergencyStop(decel=300.0).run(board) is None  # the person keeps their pace
    # 150 + 120 + 1200² / 600 - 1200² / 4000 = 2310 mm in hand needed, 500 there
    braking = EmergencyStop(decel=300.0, person_decel=2000.0)
    assert braking.threshold_mm(1200.0, 1200.0) == pytest.approx(2310.0)
    stop = braking.run(board)
    assert stop is not None and stop.s_d is None and stop.override
    assert braking.guard(board, (1200.0, 0.0)) == (0.0, 0.0)
    assert EmergencyStop(decel=300.0).guard(board, (1200.0, 0.0)) == (1200.0, 0.0)


def test_the_stop_rejects_a_negative_person_decel() -> None:
    with pytest.raises(UwlInputError, match="person_decel"):
        EmergencyStop(person_decel=-1.0)


def test_a_stop_that_takes_the_person_to_brake_never_stops_a_robot_moving_away() -> None:
    stop = EmergencyStop(person_decel=2000.0)
    # backing away at 300 mm/s from a person who comes on at 800 mm/s
    assert stop.threshold_mm(-300.0, -800.0) == -math.inf
    # towards a person walking away faster: only the margin is kept
    assert stop.threshold_mm(300.0, 900.0) == pytest.approx(150.0)
