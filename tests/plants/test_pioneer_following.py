"""Tests for the following side of :mod:`plants.pioneer`: the person's filtered motion, the
following law, the behaviour's wall and servo, the walker's stops, the reacting walker and
odometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from plants.pioneer.controller import ControllerParams, SocialController, SpeedProfile
from plants.pioneer.estimation import Estimate, WindowEstimator
from plants.pioneer.loop import Blackboard, SocialPositioningBehaviour
from plants.pioneer.people import (
    CorridorWalker,
    ReactingWalker,
    SocialForceParams,
    WalkerParams,
)
from plants.pioneer.plant import PioneerSocialPositioning, reacting
from plants.pioneer.robot import Pose
from plants.pioneer.sensor import TetherSensor
from plants.pioneer.simulation import World
from uwl import UwlInputError

FAST = ControllerParams(tracking=True, v_max=1500.0, omega_max=math.pi / 2)


def _estimate(v_h: tuple[float, float] = (0.0, 0.0), p: tuple[float, float] = (0.0, 0.0),
              beta: float = 0.0, omega_h: float = 0.0) -> Estimate:
    z = np.zeros(2)
    return Estimate(z, z, z, beta, np.array(p), False, 0.5, np.array(v_h), omega_h)


# -- the person's motion ----------------------------------------------------------------------
def test_filtered_velocity_converges_to_the_walk() -> None:
    # a person walking along +x at 1 m/s past a robot at rest, no noise: s_h / 0.5 s is
    # exact once the window is full, and the filter (gain 0.1 / 0.5 = 0.2) converges to it
    est = WindowEstimator()
    est.reset(0.0)
    for k in range(40):
        e = est.update(0.0, 0.0, np.array([1000.0 + 100.0 * k, 500.0]))
    assert e.v_h == pytest.approx([1000.0, 0.0], abs=1.0)
    assert e.omega_h == pytest.approx(0.0, abs=1e-9)


def test_standing_person_has_no_motion() -> None:
    est = WindowEstimator()
    est.reset(0.0)
    for _ in range(20):
        e = est.update(0.0, 0.0, np.array([1000.0, 0.0]))
    assert e.v_h == pytest.approx([0.0, 0.0]) and e.omega_h == 0.0


def test_the_estimate_of_a_turning_walker_sees_the_turn() -> None:
    # the corridor walker's corners: ω_h's sign follows the person's turn
    walker = CorridorWalker(seed=3, params=WalkerParams(corner_share=1.0, stop_share=0.0))
    world = World(walker, Pose(-800.0, 0.0, 0.0), sensor=TetherSensor(noise_mm=0.0))
    est = WindowEstimator()
    est.reset(world.true_beta())
    turns = []
    for _ in range(60):
        before = walker.pose.theta
        world.send(0.0, 0.0)
        e = est.update(0.0, 0.0, world.true_q())
        turns.append((walker.pose.theta - before, e.omega_h))
    first = next(i for i, (d, _) in enumerate(turns[10:], 10) if abs(d) > 0)
    assert math.copysign(1, turns[first][0]) == math.copysign(1, sum(w for _, w in turns))


def test_bad_motion_filter() -> None:
    with pytest.raises(UwlInputError, match="motion_tau_s"):
        WindowEstimator(motion_tau_s=0.0)


# -- the following law ------------------------------------------------------------------------
def test_following_law_adds_the_person_velocity() -> None:
    ctl = SocialController(FAST)
    # a person at 1 m/s straight ahead of the robot's heading, the behaviour asks for
    # 500 mm left over 1 s: the profile gives 500³/(500² + 100²) = 480.77 mm
    s_d = ctl.target(_estimate((1000.0, 0.0)), np.array([0.0, 500.0]))
    assert s_d == pytest.approx([1000.0, 500.0 ** 3 / (500.0 ** 2 + 100.0 ** 2)])
    v, w = ctl.command(s_d)
    assert v == pytest.approx(1000.0)  # the projection on the heading
    assert w == pytest.approx(2.0 * math.atan2(s_d[1], 1000.0))  # k_θ α


def test_following_law_shares_a_slow_person() -> None:
    # 300 mm/s lies between 200 and 400: half of it is followed
    s_d = SocialController(FAST).target(_estimate((300.0, 0.0)), np.zeros(2))
    assert s_d == pytest.approx([150.0, 0.0])
    assert SocialController(FAST).target(_estimate((150.0, 0.0)), np.zeros(2)) == \
        pytest.approx([0.0, 0.0])


def test_following_law_turns_with_the_person() -> None:
    # the person turns at 0.5 rad/s; the robot at p = (-700, 700) must move by
    # ω_h J p = 0.5 (-700, -700) to keep its place in their frame
    s_d = SocialController(FAST).target(_estimate(p=(-700.0, 700.0), omega_h=0.5),
                                        np.zeros(2))
    assert s_d == pytest.approx([-350.0, -350.0])


def test_following_law_backwards_and_forwards_only() -> None:
    back = SocialController(FAST)
    assert back.command(np.array([-300.0, 0.0])) == pytest.approx((-300.0, 0.0))
    # faster than backward_max it turns rather than reverses
    v, w = back.command(np.array([-900.0, 10.0]))
    assert v == 0.0 and w == pytest.approx(math.pi / 2)
    fwd = SocialController(ControllerParams(tracking=True, backward=False))
    v, w = fwd.command(np.array([-300.0, -1.0]))
    assert v == 0.0 and w == pytest.approx(-math.pi / 4)  # turns on the spot, at the limit


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e5, 1e5), st.floats(-1e5, 1e5), st.booleans())
def test_following_commands_never_exceed_the_limits(sx: float, sy: float,
                                                    backward: bool) -> None:
    v, w = SocialController(ControllerParams(tracking=True, backward=backward)).command(
        np.array([sx, sy]))
    assert abs(v) <= 500.0 and abs(w) <= math.pi / 4


def test_bad_following_params() -> None:
    with pytest.raises(UwlInputError, match="follow_high_mm_s"):
        ControllerParams(follow_low_mm_s=400.0, follow_high_mm_s=300.0)
    with pytest.raises(UwlInputError, match="turn_gain"):
        ControllerParams(turn_gain=0.0)


# -- the behaviour's wall and servo -----------------------------------------------------------
def _board(p: tuple[float, float]) -> Blackboard:
    board = Blackboard(tick=0)
    board.estimate = _estimate(p=p)
    return board


def test_the_wall_keeps_the_behaviour_in_the_region() -> None:
    ctl = SocialController(ControllerParams(tracking=True, profile=SpeedProfile(0.0, 1e-9)))
    bounds = (np.array([-1500.0, -1500.0]), np.array([1500.0, 1500.0]))
    beh = SocialPositioningBehaviour(ctl, bounds=bounds)
    beh.hold(np.array([1400.0, 0.0]), np.array([400.0, 300.0]))
    prop = beh.run(_board((1400.0, 0.0)))
    assert prop is not None and prop.s_d == pytest.approx([100.0, 300.0])  # to the wall
    prop = beh.run(_board((1600.0, 0.0)))  # beyond it: asked back in
    assert prop is not None and prop.s_d == pytest.approx([-100.0, 300.0])


def test_the_servo_goes_to_the_place() -> None:
    ctl = SocialController(ControllerParams(tracking=True, profile=SpeedProfile(0.0, 1e-9)))
    beh = SocialPositioningBehaviour(ctl, servo_gain=2.0, servo_max=1000.0)
    beh.hold(np.array([-700.0, 700.0]), np.array([100.0, -200.0]))
    assert beh.goal == pytest.approx([-600.0, 500.0])
    prop = beh.run(_board((-700.0, 700.0)))  # 2 (goal - p), within 1000 per axis
    assert prop is not None and prop.s_d == pytest.approx([200.0, -400.0])
    prop = beh.run(_board((-1700.0, 700.0)))
    assert prop is not None and prop.s_d == pytest.approx([1000.0, -400.0])
    with pytest.raises(UwlInputError, match="servo_gain"):
        SocialPositioningBehaviour(ctl, servo_gain=-1.0)


# -- people -----------------------------------------------------------------------------------
def test_the_walker_slows_into_a_stop() -> None:
    walker = CorridorWalker(seed=1, params=WalkerParams(stop_share=1.0))
    speeds = [walker.speed]
    for _ in range(400):
        walker.advance(0.1)
        speeds.append(walker.speed)
    drops = np.diff(speeds)
    assert 0.0 in speeds[50:]  # it stopped
    assert drops.min() >= -(1000.0 * 0.1 + 100.0 + 1e-9)  # never faster than accel


def test_social_force_by_hand() -> None:
    walker = ReactingWalker(seed=0)  # at the origin, facing +x
    assert walker.social_force() == pytest.approx([0.0, 0.0])  # no robot seen yet
    walker.see(Pose(-1000.0, 0.0, 0.0))  # 1 m behind: out of view, weight 0.5
    push = 0.5 * 2.1e6 / 300.0 * math.exp(-1000.0 / 300.0)
    assert walker.social_force() == pytest.approx([push, 0.0])
    walker.see(Pose(-2000.0, 0.0, 0.0))  # 2 m behind: pulled back by 2 x 500 mm/s²
    push = 0.5 * 2.1e6 / 300.0 * math.exp(-2000.0 / 300.0)
    assert walker.social_force() == pytest.approx([push - 1000.0, 0.0])
    walker.see(Pose(500.0, 0.0, 0.0))  # ahead, in view: full weight, pushed back
    assert walker.social_force()[0] == pytest.approx(-2.1e6 / 300.0 * math.exp(-500 / 300))


def test_a_reacting_walker_waits_for_a_robot_left_behind() -> None:
    free = CorridorWalker(seed=2, params=WalkerParams(stop_share=0.0))
    waits = ReactingWalker(seed=2, params=WalkerParams(stop_share=0.0))
    for _ in range(100):
        free.advance(0.1)
        waits.see(Pose(0.0, 0.0, 0.0))  # a robot that never moves
        waits.advance(0.1)
    gone = math.hypot(free.pose.x, free.pose.y)
    near = math.hypot(waits.pose.x, waits.pose.y)
    assert near < 2500.0 < gone


def test_bad_force() -> None:
    with pytest.raises(UwlInputError, match="range_mm"):
        SocialForceParams(range_mm=0.0)


# -- odometry and the plant --------------------------------------------------------------------
def test_odometry_errors_are_seeded_and_off_by_default() -> None:
    def reported(scale: float, noise: float, seed: int) -> tuple[float, float]:
        w = World(CorridorWalker(seed=0), Pose(-900.0, 0.0, 0.0), seed=seed,
                  odometry_scale=scale, odometry_noise=noise)
        for _ in range(5):
            w.send(300.0, 0.2)
        raw = w.read()
        return raw.v, raw.omega

    w = World(CorridorWalker(seed=0), Pose(-900.0, 0.0, 0.0))
    for _ in range(5):
        w.send(300.0, 0.2)
    assert reported(0.0, 0.0, 1) == (w.robot.v, w.robot.omega)
    assert reported(0.02, 0.01, 1) == reported(0.02, 0.01, 1)
    assert reported(0.02, 0.01, 1) != reported(0.02, 0.01, 2)
    with pytest.raises(UwlInputError, match="odometry"):
        World(CorridorWalker(seed=0), Pose(0.0, 0.0, 0.0), odometry_scale=-1.0)


def test_the_plant_brakes_as_its_robot_and_keeps_to_the_region() -> None:
    from plants.pioneer.loop import EmergencyStop
    from plants.pioneer.robot import RobotParams

    plant = PioneerSocialPositioning("one-peak", person=reacting, seed=0, walls=True,
                                     robot=RobotParams(accel=600.0), servo_gain=1.0,
                                     controller=FAST, odometry=(0.02, 0.01))
    plant.step(np.array([-700.0, 700.0]), np.zeros(2))
    assert plant.loop is not None
    stop = next(b for b in plant.loop.behaviours if isinstance(b, EmergencyStop))
    assert stop.decel == 600.0 and stop.lag_s == pytest.approx(0.1)
    social = plant.loop.behaviours[1]
    assert isinstance(social, SocialPositioningBehaviour) and social.bounds is not None
    assert social.servo_gain == 1.0


def test_holding_the_place_starts_from_the_last_goal() -> None:
    from plants.pioneer.plant import standing

    def goals(hold: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        plant = PioneerSocialPositioning("one-peak", person=standing, seed=0, walls=True,
                                         controller=FAST, servo_gain=1.0, hold_place=hold)
        x1, _ = plant.step(np.array([-700.0, 700.0]), np.array([300.0, 0.0]))
        assert plant.loop is not None
        social = plant.loop.behaviours[1]
        assert isinstance(social, SocialPositioningBehaviour)
        plant.step(x1, np.array([0.0, 100.0]))
        assert social.goal is not None
        return x1, social.goal, np.array([-400.0, 700.0])

    x1, goal, first = goals(hold=True)
    # the anchor is the first step's goal, (-400, 700), kept within K = 500 of x1
    assert goal == pytest.approx(x1 + np.clip(first - x1, -500, 500) + np.array([0.0, 100.0]))
    x1, goal, _ = goals(hold=False)
    assert goal == pytest.approx(x1 + np.array([0.0, 100.0]))  # from the estimate


def test_a_held_step_starts_at_the_place_the_last_step_was_to_reach() -> None:
    from plants.pioneer.plant import standing

    x0 = np.array([-700.0, 700.0])
    for hold in (True, False):
        plant = PioneerSocialPositioning("one-peak", person=standing, seed=0, walls=True,
                                         controller=FAST, servo_gain=1.0, hold_place=hold)
        assert np.array_equal(plant.step_origin(x0), x0)  # nothing held yet
        x1, _ = plant.step(x0, np.array([300.0, 0.0]))
        # held: the first step's place, (-400, 700), kept within K = 500 of x1
        held = x1 + np.clip(np.array([-400.0, 700.0]) - x1, -500, 500)
        assert plant.step_origin(x1) == pytest.approx(held if hold else x1)
        assert np.array_equal(plant.step_origin(x0), x0)  # not where the last step ended


def test_the_loop_move_is_what_holding_the_place_added() -> None:
    from plants.pioneer.plant import standing

    plant = PioneerSocialPositioning("one-peak", person=standing, seed=0, walls=True,
                                     controller=FAST, servo_gain=1.0, hold_place=True,
                                     hold_credit=True)
    x0 = np.array([-700.0, 700.0])
    x1, _ = plant.step(x0, np.array([300.0, 0.0]))
    assert np.array_equal(plant.loop_move(x0, np.array([300.0, 0.0]), x1), np.zeros(2))
    y = np.array([0.0, 100.0])
    x2, _ = plant.step(x1, y)
    # the step was anchored at the first step's place, (-400, 700), within K of x1
    added = np.clip(np.array([-400.0, 700.0]) - x1, -500, 500)
    assert plant.loop_move(x1, y, x2) == pytest.approx(added)
    assert np.array_equal(plant.loop_move(x0, y, x2), np.zeros(2))  # not a step it took
    for hold, credit in ((False, True), (True, False)):  # nothing held, or not reported
        free = PioneerSocialPositioning("one-peak", person=standing, seed=0, walls=True,
                                        controller=FAST, servo_gain=1.0, hold_place=hold,
                                        hold_credit=credit)
        z1, _ = free.step(x0, np.array([300.0, 0.0]))
        z2, _ = free.step(z1, y)
        assert np.array_equal(free.loop_move(z1, y, z2), np.zeros(2))
