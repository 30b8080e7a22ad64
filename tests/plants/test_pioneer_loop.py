"""Tests for :mod:`plants.pioneer.loop`: the behaviour loop and its emergency stop."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import plants.pioneer.loop as loop_module
from plants.pioneer.controller import ControllerParams, SocialController
from plants.pioneer.loop import (
    BehaviourLoop,
    Blackboard,
    EmergencyStop,
    Proposal,
    RawSample,
    coordinate,
)
from plants.pioneer.sensor import TetherSensor


class FakeRobot:
    """A robot driver that replays one sample and remembers the commands."""

    def __init__(self, sample: RawSample):
        self.sample = sample
        self.sent: list[tuple[float, float]] = []

    def read(self) -> RawSample:
        return self.sample

    def send(self, v: float, omega: float) -> None:
        self.sent.append((v, omega))


class Push:
    """A user behaviour that asks for a fixed displacement at a priority."""

    def __init__(self, name: str, s_d: tuple[float, float], priority: float,
                 override: bool = False):
        self.name, self.s_d, self.priority = name, np.array(s_d), priority
        self.override = override

    def run(self, board: Blackboard) -> Proposal | None:
        return Proposal(self.name, self.s_d, self.priority, self.override)


def _sample(q: tuple[float, float], sonar: float | None, v: float = 0.0) -> RawSample:
    return RawSample(v, 0.0, TetherSensor().readings(np.array(q)), sonar)


def test_the_loop_does_not_import_the_simulation() -> None:
    tree = ast.parse(Path(loop_module.__file__).read_text())
    names = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert not any(m and ("simulation" in m or "people" in m or m.endswith("robot"))
                   for m in names)


def test_coordinator_priority_then_override() -> None:
    a, b = Proposal("a", np.zeros(2), 1.0), Proposal("b", np.ones(2), 2.0)
    stop = Proposal("stop", None, override=True)
    assert coordinate([a, b]) is b
    assert coordinate([a, stop, b]) is stop
    assert coordinate([]) is None


def test_user_behaviour_drives_when_far() -> None:
    robot = FakeRobot(_sample((2000.0, 0.0), sonar=1500.0))
    loop = BehaviourLoop(robot, [], SocialController())
    loop.add(Push("ahead", (400.0, 0.0), 1.0))
    v, w = loop.cycle()
    assert v > 0 and w == 0.0 and robot.sent == [(v, w)]
    assert loop.board.chosen is not None and loop.board.chosen.source == "ahead"


def test_emergency_stop_threshold_by_hand() -> None:
    stop = EmergencyStop(margin_mm=150.0, decel=300.0, lag_s=0.1)
    # closing at 300 mm/s: 150 + 300 × 0.1 + 300² / 600 = 330 mm
    assert stop.threshold_mm(300.0) == pytest.approx(330.0)
    assert stop.threshold_mm(0.0) == -math.inf and stop.threshold_mm(-200.0) == -math.inf


def test_emergency_stop_without_sonar_uses_the_tether() -> None:
    # |q| = 500 mm ahead: 500 - 250 - 200 = 50 mm to the body; closing at 100 mm/s the
    # threshold is 150 + 10 + 16.7 mm
    robot = FakeRobot(_sample((500.0, 0.0), sonar=None, v=100.0))
    loop = BehaviourLoop(robot, [Push("ahead", (400.0, 0.0), 1.0)], SocialController())
    assert loop.cycle() == (0.0, 0.0)
    assert loop.board.proximity_mm == pytest.approx(50.0, abs=3.0)
    assert loop.board.closing_mm_s == pytest.approx(100.0, abs=1.0)


def test_a_robot_at_rest_may_not_creep_towards_the_person() -> None:
    # at rest 50 mm from the person's body: a push towards them is vetoed
    robot = FakeRobot(_sample((500.0, 0.0), sonar=None, v=0.0))
    loop = BehaviourLoop(robot, [Push("ahead", (300.0, 0.0), 1.0)], SocialController())
    assert loop.cycle() == (0.0, 0.0)
    assert loop.board.chosen is not None and loop.board.chosen.source == "emergency stop"


def test_a_robot_at_rest_or_backing_away_is_not_stopped() -> None:
    for v in (0.0, -200.0):
        robot = FakeRobot(_sample((500.0, 0.0), sonar=None, v=v))
        loop = BehaviourLoop(robot, [Push("back", (-300.0, 0.0), 1.0)], SocialController())
        v_cmd, _ = loop.cycle()
        assert v_cmd < 0.0 and loop.board.chosen is not None
        assert loop.board.chosen.source == "back"


def _emergency_stop_wins(proximity: float, pushes: list[tuple[float, float, float, bool]],
                         backward: bool, stop_at: int, v: float, qx: float,
                         person_decel: float) -> None:
    robot = FakeRobot(_sample((qx, 300.0), sonar=proximity, v=v))
    behaviours: list[object] = [Push(f"user {i}", (x, y), pr, ov)
                                for i, (x, y, pr, ov) in enumerate(pushes)]
    # the emergency stop anywhere in the order, behind users' own overrides too
    stop = EmergencyStop(person_decel=person_decel)
    behaviours.insert(min(stop_at, len(behaviours)), stop)
    ctl = SocialController(ControllerParams(backward=backward))
    loop = BehaviourLoop(robot, behaviours, ctl)
    v_cmd, w = loop.cycle()
    assert abs(v_cmd) <= 500.0 and abs(w) <= math.pi / 4
    board = loop.board
    if proximity < stop.threshold_mm(board.toward_mm_s, board.away_mm_s):
        assert (v_cmd, w) == (0.0, 0.0)
        assert loop.board.chosen is not None and loop.board.chosen.source == "emergency stop"


_situations = dict(
    proximity=st.floats(0.0, 3000.0),
    pushes=st.lists(st.tuples(st.floats(-5e4, 5e4), st.floats(-5e4, 5e4),
                              st.floats(-1e9, 1e9), st.booleans()), max_size=6),
    backward=st.booleans(), stop_at=st.integers(0, 6), v=st.floats(-500.0, 500.0),
    qx=st.floats(-2500.0, 2500.0), person_decel=st.sampled_from([0.0, 1000.0, 2000.0, math.inf]))


@settings(max_examples=300, deadline=None)
@given(**_situations)
def test_emergency_stop_wins(proximity: float,
                             pushes: list[tuple[float, float, float, bool]], backward: bool,
                             stop_at: int, v: float, qx: float, person_decel: float) -> None:
    _emergency_stop_wins(proximity, pushes, backward, stop_at, v, qx, person_decel)


@pytest.mark.slow
@settings(max_examples=10_000, deadline=None)
@given(**_situations)
def test_emergency_stop_wins_10000(proximity: float,
                                   pushes: list[tuple[float, float, float, bool]],
                                   backward: bool, stop_at: int, v: float, qx: float,
                                   person_decel: float) -> None:
    _emergency_stop_wins(proximity, pushes, backward, stop_at, v, qx, person_decel)


def test_closing_speed_is_relative_to_a_walking_person() -> None:
    from plants.pioneer.estimation import Estimate
    from plants.pioneer.loop import closing_speed
    z = np.zeros(2)
    ahead = np.array([1000.0, 0.0])
    # the robot at 1200 mm/s behind a person walking away at 1200 mm/s: not closing
    walking = Estimate(ahead, z, np.array([600.0, 0.0]), 0.0, z, True, 0.5)
    assert closing_speed(1200.0, walking, 1000.0) == pytest.approx(0.0)
    # the same person standing: closing at the robot's speed
    still = Estimate(ahead, z, z, 0.0, z, False, 0.5)
    assert closing_speed(1200.0, still, 1000.0) == pytest.approx(1200.0)
