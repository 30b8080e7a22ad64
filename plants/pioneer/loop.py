"""The behaviour loop (7.3): clock, sampler, data formatter, behaviours, coordinator and
controller, sharing one blackboard, run in sequence once per tick.

This is the piece that runs on a robot, real or simulated: it talks to the robot only
through :class:`RobotIO` (read a sample, send a command) and does not import the
simulation. Each :meth:`BehaviourLoop.cycle` is one tick of Fig. 7-1:

1. the clock advances the tick;
2. the sampler reads the robot (speeds, the tether's raw readings, the nearest sonar range);
3. the data formatter models the raw data (App. V) and estimates (App. VI);
4. every behaviour reads the blackboard and may post a :class:`Proposal`;
5. the coordinator picks one: an overriding proposal (the emergency stop) beats all others,
   else the highest priority wins;
6. the controller turns it into ``(v, ω)`` within the limits; the emergency stop checks
   that command (:meth:`EmergencyStop.guard`), and it is sent.

Behaviours are pluggable: anything with a ``name`` and ``run(board) -> Proposal | None``.

Choices (the thesis is silent)
    The proximity is the sonar's range to the nearest body; without a sonar, the tether's
    ``|q|`` less the robot's and a person's body radii (250 and 200 mm). The emergency stop
    fires when the robot, closing on the person, could not stop ``margin_mm = 150`` mm
    short of them: its braking distance at 300 mm/s² and one tick of lag count (a fixed
    threshold of 150 mm let a robot reversing at 400 mm/s into the person hit them before
    it stopped, and then held it there). It also vetoes a command that would close on
    the person inside that distance, so that a robot stopped beside a person may move
    away but not creep into them. It stops the robot: ``(0, 0)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from plants.pioneer.controller import SocialController
from plants.pioneer.estimation import Estimate, WindowEstimator
from plants.pioneer.sensor import Readings, TetherSensor
from plants.pioneer.spec import BODY_RADIUS_MM, PERSON_RADIUS_MM, TICK_S
from uwl.errors import UwlInputError


@dataclass(frozen=True)
class RawSample:
    """What the sampler reads from the robot in one tick."""

    v: float
    """The reported translational speed (mm/s)."""
    omega: float
    """The reported rotational speed (rad/s)."""
    readings: Readings
    """The tether sensor's raw 10-bit readings."""
    sonar_mm: float | None = None
    """The nearest sonar range from the robot's body (mm); ``None`` without sonars."""


class RobotIO(Protocol):
    """The robot as the loop sees it: a real robot's driver or a simulation."""

    def read(self) -> RawSample:
        """The current sample."""
        ...

    def send(self, v: float, omega: float) -> None:
        """Command the speeds (mm/s, rad/s) for the next tick."""
        ...


@dataclass(frozen=True)
class Proposal:
    """A behaviour's wish: a displacement over one step, or a stop."""

    source: str
    """The behaviour that posted it."""
    s_d: np.ndarray | None = None
    """The displacement to make over one step, robot frame (mm); ``None`` for a stop."""
    priority: float = 0.0
    """Among proposals that do not override, the highest priority wins."""
    override: bool = False
    """An overriding proposal (the emergency stop) beats every other."""


@dataclass
class Blackboard:
    """The public data array of Fig. 7-1: every stage reads and writes here."""

    tick: int = -1
    """The clock's tick, from 0."""
    time_s: float = 0.0
    """The clock's time (s)."""
    raw: RawSample | None = None
    """The last sample."""
    estimate: Estimate | None = None
    """The last estimate (App. VI)."""
    proximity_mm: float = float("inf")
    """The nearest obstacle's distance from the robot's body (mm)."""
    closing_mm_s: float = 0.0
    """How fast the robot closes on the person (mm/s), :func:`closing_speed`; negative
    when the gap grows."""
    proposals: list[Proposal] = field(default_factory=list)
    """This tick's proposals."""
    chosen: Proposal | None = None
    """The coordinator's pick."""
    command: tuple[float, float] = (0.0, 0.0)
    """The command sent, ``(v, ω)``."""
    data: dict[str, Any] = field(default_factory=dict)
    """Room for user behaviours' own data."""


class Behaviour(Protocol):
    """A behaviour: reads the blackboard, may post a proposal."""

    name: str
    """Its name, for proposals and logs."""

    def run(self, board: Blackboard) -> Proposal | None:
        """This tick's proposal, or ``None``."""
        ...


class SocialPositioningBehaviour:
    """Social positioning: the displacement the learner asks for, turned into the robot's
    frame (VI-12).

    ``mu`` is the desired displacement over one step in the person's frame; set it from the
    learner (the plant does), or give a ``policy`` that maps the estimated ``p`` to it and
    is asked every ``period`` ticks.

    Parameters
    ----------
    controller
        Turns ``μ̃`` into the robot's frame (and adds the feed-forward).
    policy
        ``p -> μ̃(p)`` (mm); ``None``: use :attr:`mu` as set.
    period
        Ticks between questions to ``policy`` (10: one learning step of 1 s).
    bounds
        ``(low, high)``, the region of ``p`` (mm): with it the behaviour never asks to
        leave the region, as the ideal plant's wall stops the robot at its edge (5-5):
        each tick ``μ̃`` is clipped to ``[low - p, high - p]`` on each axis, so that a
        robot outside the region (the estimate's noise, the person's turn) is asked back
        in. ``None``: no wall.
    servo_gain
        With a gain (1/s), :meth:`hold` sets a place ``p_goal`` in the person's frame,
        and each tick the behaviour asks for ``μ̃ = servo_gain · step_s · (p_goal - p)``
        (at most ``servo_max`` per axis): a position servo in the person's frame, which
        takes back within the step what the person's motion, a stop or a turn moved the
        robot by. ``None``: ``μ̃`` is held as set (the thesis's behaviour).
    servo_max
        The largest ``|μ̃|`` per axis the servo asks for (mm per step).
    """

    name = "social positioning"

    def __init__(self, controller: SocialController,
                 policy: Callable[[np.ndarray], np.ndarray] | None = None, period: int = 10,
                 bounds: tuple[np.ndarray, np.ndarray] | None = None,
                 servo_gain: float | None = None, servo_max: float = 1000.0):
        if period < 1:
            raise UwlInputError(f"period must be at least 1 tick, got {period}")
        if servo_gain is not None and not (math.isfinite(servo_gain) and servo_gain > 0):
            raise UwlInputError(f"servo_gain must be a positive number or None, got "
                                f"{servo_gain!r}")
        if not servo_max > 0:
            raise UwlInputError(f"servo_max must be positive, got {servo_max!r}")
        self.servo_gain, self.servo_max = servo_gain, float(servo_max)
        self.goal: np.ndarray | None = None
        self.controller, self.policy, self.period = controller, policy, period
        self.bounds = None if bounds is None else (np.asarray(bounds[0], dtype=np.float64),
                                                   np.asarray(bounds[1], dtype=np.float64))
        self.mu = np.zeros(2)

    def hold(self, p: np.ndarray, mu: np.ndarray) -> None:
        """A new step from ``p``: hold ``μ̃ = mu``, or with the servo go to ``p + mu``
        (inside the bounds, if any).

        Parameters
        ----------
        p
            The robot's position at the step's start, person frame (mm).
        mu
            The displacement asked for over the step (mm).
        """
        self.mu = np.asarray(mu, dtype=np.float64)
        goal = np.asarray(p, dtype=np.float64) + self.mu
        if self.bounds is not None:
            goal = np.clip(goal, self.bounds[0], self.bounds[1])
        self.goal = goal

    def run(self, board: Blackboard) -> Proposal | None:
        """Propose ``s_d = T(β) μ̃(p)``.

        Parameters
        ----------
        board
            The blackboard; needs an estimate.

        Returns
        -------
        Proposal or None
            The proposal, or ``None`` before the first estimate.
        """
        est = board.estimate
        if est is None:
            return None
        if self.policy is not None and board.tick % self.period == 0:
            self.mu = np.asarray(self.policy(est.p), dtype=np.float64)
        mu = self.mu
        if self.servo_gain is not None and self.goal is not None:
            step_s = self.controller.params.step_s
            mu = np.clip(self.servo_gain * step_s * (self.goal - est.p), -self.servo_max,
                         self.servo_max)
        if self.bounds is not None:
            mu = np.clip(mu, self.bounds[0] - est.p, self.bounds[1] - est.p)
        return Proposal(self.name, self.controller.target(est, mu))


class EmergencyStop:
    """Stops the robot when it could not otherwise stop ``margin_mm`` short of the person.

    It fires when the robot closes on the person (``c > 0``, :func:`closing_speed`: the
    robot's velocity less the person's, along the line to them) and the proximity is under
    the margin plus the distance the robot needs to stop: ``c · lag_s + c² / (2 decel)``.
    A robot at rest, or moving away, is never stopped, so that a stop does not hold it
    beside the person for ever.

    Parameters
    ----------
    margin_mm
        The gap to keep between the bodies (mm).
    decel
        The deceleration the robot brakes with (mm/s²).
    lag_s
        The time before a command acts (s).
    """

    name = "emergency stop"

    def __init__(self, margin_mm: float = 150.0, decel: float = 300.0, lag_s: float = 0.1):
        if not (margin_mm >= 0 and decel > 0 and lag_s >= 0):
            raise UwlInputError(f"margin_mm >= 0, decel > 0 and lag_s >= 0 are needed, got "
                                f"{margin_mm!r}, {decel!r}, {lag_s!r}")
        self.margin_mm, self.decel, self.lag_s = float(margin_mm), float(decel), float(lag_s)

    def threshold_mm(self, closing: float) -> float:
        """The proximity under which a robot closing at ``closing`` mm/s is stopped.

        Parameters
        ----------
        closing
            The robot's speed towards the person (mm/s).

        Returns
        -------
        float
            ``margin + c lag + c² / (2 decel)`` for ``c > 0``; ``-inf`` otherwise.
        """
        if closing <= 0:
            return -math.inf
        return self.margin_mm + closing * self.lag_s + closing ** 2 / (2 * self.decel)

    def guard(self, board: Blackboard, command: tuple[float, float]) -> tuple[float, float]:
        """The last word on the command: a command that would close on the person inside
        the margin plus its braking distance becomes a stop.

        :meth:`run` judges the robot's motion; this judges the motion asked for, so that a
        robot at rest beside the person cannot creep into them a tick at a time.

        Parameters
        ----------
        board
            The blackboard; ``chosen`` becomes this stop when it fires.
        command
            The command ``(v, ω)`` about to be sent.

        Returns
        -------
        tuple of float
            ``command``, or ``(0, 0)``.
        """
        est = board.estimate
        if est is None or command == (0.0, 0.0):
            return command
        dist = float(np.hypot(*est.q))
        asked = closing_speed(command[0], est, dist)
        now = board.closing_mm_s
        # the speed the command reaches by the time it acts, at most one lag of braking
        # acceleration beyond the present speed
        soon = min(asked, now + self.decel * self.lag_s) if asked > now else now
        if board.proximity_mm < self.threshold_mm(soon):
            board.chosen = Proposal(self.name, None, priority=float("inf"), override=True)
            return 0.0, 0.0
        return command

    def run(self, board: Blackboard) -> Proposal | None:
        """An overriding stop when the robot closes on the person too fast for the gap.

        Parameters
        ----------
        board
            The blackboard's ``proximity_mm``, ``closing_mm_s``.

        Returns
        -------
        Proposal or None
            A stop that overrides everything, or ``None``.
        """
        if board.proximity_mm < self.threshold_mm(board.closing_mm_s):
            return Proposal(self.name, None, priority=float("inf"), override=True)
        return None


def closing_speed(v: float, estimate: Estimate, dist: float) -> float:
    """How fast the robot closes on the person (mm/s): the robot's velocity less the
    person's, along the line from the robot to them; negative when the gap grows.

    The person's velocity is App. VI's ``s_h`` over the window while they move, else 0.

    Parameters
    ----------
    v
        The robot's speed along its heading (mm/s).
    estimate
        The estimate (``q``, ``s_h``, ``moving``).
    dist
        ``|q|`` (mm).

    Returns
    -------
    float
        The closing speed (mm/s).
    """
    if dist <= 0:
        return abs(v)
    rel = np.array([v, 0.0])
    if estimate.moving and estimate.window_s > 0:
        rel = rel - estimate.s_h / estimate.window_s
    return float(rel @ estimate.q) / dist


def coordinate(proposals: list[Proposal]) -> Proposal | None:
    """The coordinator (7.3): a stop that overrides wins, then any overriding proposal,
    else the highest priority.

    Parameters
    ----------
    proposals
        This tick's proposals, in the order the behaviours ran.

    Returns
    -------
    Proposal or None
        The first overriding stop; else the first overriding proposal; else the first of
        the highest priority; ``None`` when there is none.
    """
    for prop in proposals:  # the emergency stop beats even a user's override
        if prop.override and prop.s_d is None:
            return prop
    for prop in proposals:
        if prop.override:
            return prop
    best: Proposal | None = None
    for prop in proposals:
        if best is None or prop.priority > best.priority:
            best = prop
    return best


class BehaviourLoop:
    """Fig. 7-1's control system, one :meth:`cycle` per tick.

    Parameters
    ----------
    io
        The robot.
    behaviours
        Run in order each tick; :class:`EmergencyStop` is added first unless one is given.
    controller
        The controller (VI-11, 7-1).
    sensor
        The tether sensor's model (App. V).
    estimator
        The estimator (App. VI).
    tick_s
        The clock's period (s).
    """

    def __init__(self, io: RobotIO, behaviours: list[Any], controller: SocialController,
                 sensor: TetherSensor | None = None, estimator: WindowEstimator | None = None,
                 tick_s: float = TICK_S):
        self.io, self.controller = io, controller
        self.sensor = sensor or TetherSensor()
        self.estimator = estimator or WindowEstimator(tick=tick_s)
        if not any(isinstance(b, EmergencyStop) for b in behaviours):
            behaviours = [EmergencyStop(), *behaviours]
        self.behaviours = list(behaviours)
        self.tick_s = float(tick_s)
        self.board = Blackboard()

    def add(self, behaviour: Any) -> None:
        """Plug in a behaviour; it runs after the others.

        Parameters
        ----------
        behaviour
            Anything with ``name`` and ``run(board)``.
        """
        if not callable(getattr(behaviour, "run", None)):
            raise UwlInputError(f"a behaviour needs a run(board) method, got {behaviour!r}")
        self.behaviours.append(behaviour)

    def format(self, raw: RawSample) -> None:
        """The data formatter: raw readings to ``q`` (App. V), the estimate (App. VI) and
        the proximity, onto the blackboard.

        Parameters
        ----------
        raw
            The sample.
        """
        b = self.board
        b.raw = raw
        q = self.sensor.position(raw.readings)
        b.estimate = self.estimator.update(raw.v, raw.omega, q)
        dist = float(np.hypot(*q))
        b.proximity_mm = (raw.sonar_mm if raw.sonar_mm is not None
                          else dist - BODY_RADIUS_MM - PERSON_RADIUS_MM)
        b.closing_mm_s = closing_speed(raw.v, b.estimate, dist)

    def cycle(self) -> tuple[float, float]:
        """One tick: clock, sampler, formatter, behaviours, coordinator, controller.

        Returns
        -------
        tuple of float
            The command sent, ``(v, ω)``.
        """
        b = self.board
        b.tick += 1
        b.time_s = b.tick * self.tick_s
        self.format(self.io.read())
        b.proposals = [p for p in (beh.run(b) for beh in self.behaviours) if p is not None]
        b.chosen = coordinate(b.proposals)
        if b.chosen is None or b.chosen.s_d is None:
            b.command = (0.0, 0.0)
        else:
            b.command = self.controller.command(b.chosen.s_d)
        for beh in self.behaviours:  # the emergency stop has the last word
            if isinstance(beh, EmergencyStop):
                b.command = beh.guard(b, b.command)
        self.io.send(*b.command)
        return b.command
