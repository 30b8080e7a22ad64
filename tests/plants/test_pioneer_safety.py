"""Tests for the layer below the emergency stop: the safety filter
(:mod:`plants.pioneer.safety`), the following law's barrier and its turn before driving,
and the measures that say who closed the gap."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from plants.pioneer.controller import ControllerParams, SocialController
from plants.pioneer.estimation import Estimate
from plants.pioneer.metrics import measure
from plants.pioneer.robot import PioneerRobot, Pose, RobotParams
from plants.pioneer.safety import SafetyFilter, SafetyParams
from plants.pioneer.spec import BODY_RADIUS_MM, PERSON_RADIUS_MM
from uwl import UwlInputError

FAST_ROBOT = RobotParams(v_max=1500.0, omega_max=math.pi / 2, accel=600.0,
                         rot_accel=math.pi / 2)
RADII = BODY_RADIUS_MM + PERSON_RADIUS_MM


def _seen(robot: PioneerRobot, person: tuple[float, float]) -> Estimate:
    """The exact estimate of a standing person from the robot's pose."""
    r = robot.pose
    c, s = math.cos(r.theta), math.sin(r.theta)
    dx, dy = person[0] - r.x, person[1] - r.y
    q = np.array([c * dx + s * dy, -s * dx + c * dy])
    z = np.zeros(2)
    return Estimate(q, z, z, 0.0, -q, False, 0.5)


def _gap(robot: PioneerRobot, person: tuple[float, float]) -> float:
    return math.hypot(person[0] - robot.pose.x, person[1] - robot.pose.y) - RADII


@settings(max_examples=60, deadline=None)
@given(st.floats(-4000, 4000), st.floats(-4000, 4000), st.floats(-math.pi, math.pi),
       st.floats(-1.0, 1.0), st.sampled_from([RobotParams(), FAST_ROBOT]),
       st.lists(st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)), min_size=40,
                max_size=40))
def test_the_filtered_command_never_brings_the_robot_inside_the_margin(
        px: float, py: float, theta: float, speed: float, params: RobotParams,
        asked: list[tuple[float, float]]) -> None:
    person = (px, py)
    robot = PioneerRobot(Pose(0.0, 0.0, theta), params)
    robot.set_speed(speed * params.v_max)
    guard = SafetyFilter(params)
    guard.reset(robot.v)
    margin = guard.params.margin_mm
    # a state in the safe set: the person outside the margin, and braking from here keeps it
    start = guard.smallest_gap(_seen(robot, person).q, np.zeros(2), robot.v, robot.omega,
                               None)
    if start < margin:
        return
    for a, b in asked:
        est = _seen(robot, person)
        command = guard.filter(est, robot.v, robot.omega,
                               (a * params.v_max, b * params.omega_max))
        guard.record(command)
        robot.tick(*command)
        assert _gap(robot, person) >= margin - 1e-6


def test_the_filter_passes_a_command_far_from_the_person() -> None:
    guard = SafetyFilter(FAST_ROBOT)
    robot = PioneerRobot(Pose(0.0, 0.0, 0.0), FAST_ROBOT)
    assert guard.filter(_seen(robot, (20000.0, 0.0)), 0.0, 0.0, (1500.0, 0.3)) == (1500.0, 0.3)
    assert not guard.active


def test_the_filter_slows_a_robot_closing_on_a_standing_person() -> None:
    guard = SafetyFilter(FAST_ROBOT)
    robot = PioneerRobot(Pose(0.0, 0.0, 0.0), FAST_ROBOT)
    robot.set_speed(1000.0)
    guard.reset(1000.0)
    v, _ = guard.filter(_seen(robot, (1700.0, 0.0)), robot.v, 0.0, (1500.0, 0.0))
    assert v < 1000.0 and guard.active


def test_the_filter_makes_way_for_a_person_walking_at_the_robot() -> None:
    guard = SafetyFilter(FAST_ROBOT)
    z = np.zeros(2)
    # the person 800 mm ahead, walking at the robot at 1 m/s: backing away keeps most
    est = Estimate(np.array([800.0, 0.0]), z, np.array([-500.0, 0.0]), math.pi,
                   np.array([-800.0, 0.0]), True, 0.5, np.array([-1000.0, 0.0]))
    v, _ = guard.filter(est, 0.0, 0.0, (0.0, 0.0))
    assert v < 0


def test_bad_safety_params() -> None:
    with pytest.raises(UwlInputError):
        SafetyParams(margin_mm=-1.0)
    with pytest.raises(UwlInputError):
        SafetyParams(scales=(1.5,))


# -- the following law ------------------------------------------------------------------------
def _at(q: tuple[float, float]) -> Estimate:
    z = np.zeros(2)
    return Estimate(np.array(q), z, z, 0.0, -np.array(q), False, 0.5)


@settings(max_examples=200, deadline=None)
@given(st.floats(-math.pi, math.pi), st.floats(100.0, 1500.0))
def test_the_law_turns_before_it_drives(angle: float, speed: float) -> None:
    params = ControllerParams(tracking=True, backward=False, keep_out_mm=None)
    v, omega = SocialController(params).command(
        np.array([speed * math.cos(angle), speed * math.sin(angle)]))
    if abs(angle) > params.turn_first_rad:
        assert v == 0.0  # far off the heading: it turns on the spot
    if abs(angle) > 1e-6:
        assert omega * angle > 0  # it turns towards the velocity
    assert v >= 0.0


def test_the_law_reduces_the_heading_error_before_the_distance() -> None:
    # a place 2 m to the robot's left, nobody near: it turns on the spot, then drives
    params = ControllerParams(tracking=True, backward=False, keep_out_mm=None)
    ctl = SocialController(params)
    robot = PioneerRobot(Pose(0.0, 0.0, 0.0))
    goal = np.array([0.0, 2000.0])
    errors, distances = [], []
    for _ in range(80):
        r = robot.pose
        d = goal - np.array([r.x, r.y])
        c, s = math.cos(r.theta), math.sin(r.theta)
        local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
        errors.append(abs(math.atan2(local[1], local[0])))
        distances.append(float(np.hypot(*d)))
        robot.tick(*ctl.command(np.clip(local, -500.0, 500.0)))
    first_drive = next(i for i, e in enumerate(errors) if e <= params.turn_first_rad)
    assert errors[first_drive] < errors[0]
    assert distances[first_drive] > distances[0] - 50.0  # it has not driven off yet
    assert distances[-1] < 0.5 * distances[0]


def test_the_barrier_steers_round_the_person() -> None:
    ctl = SocialController(ControllerParams(tracking=True))
    # the person 1 m straight ahead; asked to drive through them at 500 mm/s
    est = _at((1000.0, 0.0))
    u = ctl.keep_out(np.array([500.0, 0.0]), est)
    assert math.isclose(float(np.hypot(*u)), 500.0)  # the speed is kept
    gap = 1000.0 - RADII
    assert -u[0] >= -(gap - 450.0) - 1e-9  # the gap closes at most γ (gap - keep_out)
    assert abs(u[1]) > 0  # it goes round


def test_no_barrier_leaves_the_velocity() -> None:
    ctl = SocialController(ControllerParams(tracking=True))
    u = ctl.keep_out(np.array([-500.0, 0.0]), _at((1000.0, 0.0)))  # moving away
    assert np.array_equal(u, [-500.0, 0.0])
    with pytest.raises(UwlInputError):
        ControllerParams(keep_out_mm=-1.0)


# -- who closed the gap -------------------------------------------------------------------------
def test_contacts_are_split_by_who_closed_the_gap() -> None:
    n = 20
    # the robot drives into a standing person: the robot's contact
    robot = np.array([[i * 100.0, 0.0, 0.0] for i in range(n)])
    person = np.tile([1200.0, 0.0, 0.0], (n, 1))
    p_true = robot[:, :2] - person[:, :2]
    m = measure(robot, p_true, (-700.0, 700.0), person=person)
    assert m.collisions == 1 and m.robot_contacts == 1 and m.person_contacts == 0
    assert m.entries is not None and m.entries["intimate"]["robot"] == 1
    # the person walks into a robot at rest: theirs
    robot2 = np.zeros((n, 3))
    person2 = np.array([[1200.0 - i * 100.0, 0.0, math.pi] for i in range(n)])
    m2 = measure(robot2, robot2[:, :2] - person2[:, :2], (-700.0, 700.0), person=person2)
    assert m2.robot_contacts == 0 and m2.person_contacts == 1
    assert math.isclose(m2.preferred_distance_mm, math.hypot(700.0, 700.0))
    with pytest.raises(UwlInputError):
        measure(robot, p_true, (0.0, 0.0), person=person[:3])
