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
6. the controller turns it into ``(v, ω)`` within the limits; the safety filter, where
   there is one, makes it admissible (:mod:`plants.pioneer.safety`: it keeps a margin
   from the person); the emergency stop checks that command (:meth:`EmergencyStop.guard`),
   the last resort, and it is sent.

Behaviours are pluggable: anything with a ``name`` and ``run(board) -> Proposal | None``.

Choices (the thesis is silent)
    The proximity is the sonar's range to the nearest body; without a sonar, the tether's
    ``|q|`` less the robot's and a person's body radii (250 and 200 mm). The emergency stop
    fires when the robot, braking now, could not stop ``margin_mm = 150`` mm short of the
    person: its braking distance at 300 mm/s² and one tick of lag count, less what the
    person covers meanwhile, taken by default to keep their pace (a fixed threshold of
    150 mm let a robot reversing at 400 mm/s into the person hit them before it stopped,
    and then held it there). ``person_decel`` instead takes them to brake, as a walker
    who stops or turns a corner does (:mod:`plants.pioneer.braking`). It also
    vetoes a command that would close on the person inside that distance, so that a
    robot stopped beside a person may move away but not creep into them. It stops the
    robot: ``(0, 0)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from plants.pioneer.braking import closure_mm
from plants.pioneer.controller import SocialController
from plants.pioneer.estimation import Estimate, WindowEstimator
from plants.pioneer.safety import SafetyFilter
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


PERSON_DECEL_MM_S2 = 0.0
"""The emergency stop's default ``person_decel``: the person keeps their velocity, so that
the stop judges the gap by the closing speed alone. A positive value keeps more in hand
for a person who stops or turns a corner, at a cost in how closely the robot follows
(``docs/choices.md``)."""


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
    toward_mm_s: float = 0.0
    """The robot's own speed towards the person (mm/s), :func:`approach_speeds`."""
    away_mm_s: float = 0.0
    """The person's speed away from the robot (mm/s), :func:`approach_speeds`."""
    proposals: list[Proposal] = field(default_factory=list)
    """This tick's proposals."""
    chosen: Proposal | None = None
    """The coordinator's pick."""
    command: tuple[float, float] = (0.0, 0.0)
    """The command sent, ``(v, ω)``."""
    filtered: bool = False
    """Whether the safety filter changed the controller's command this tick."""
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

    It fires when the robot closes on the person and the proximity is under the margin
    plus the most the gap can close while it brakes. With ``person_decel = 0`` (the
    default) the person keeps their velocity: the robot closes at ``c``, its velocity
    less the person's along the line to them (:func:`closing_speed`), and the gap closes
    by ``c · lag_s + c² / (2 decel)``. With ``person_decel > 0`` the person may brake: the
    robot moves towards them at ``toward`` and they away at ``away``
    (:func:`approach_speeds`), and the gap closes by
    :func:`~plants.pioneer.braking.closure_mm`, the robot braking at ``decel`` after
    ``lag_s`` and the person at ``person_decel``; a robot moving away is not stopped. A
    robot at rest is never stopped, so that a stop does not hold it beside the person for
    ever.

    Parameters
    ----------
    margin_mm
        The gap to keep between the bodies (mm).
    decel
        The deceleration the robot brakes with (mm/s²).
    lag_s
        The time before a command acts (s).
    person_decel
        The deceleration the person may brake with along the line to the robot (mm/s²);
        0 (:data:`PERSON_DECEL_MM_S2`) takes them to keep their velocity, ``inf`` to be
        at rest already; 2000 covers a walker at 1.3 m/s who stops, or whose corner at
        π/2 rad/s takes their pace off the line to the robot.
    """

    name = "emergency stop"

    def __init__(self, margin_mm: float = 150.0, decel: float = 300.0, lag_s: float = 0.1,
                 person_decel: float = PERSON_DECEL_MM_S2):
        if not (margin_mm >= 0 and 0 < decel < math.inf and lag_s >= 0
                and person_decel >= 0):
            raise UwlInputError(f"margin_mm >= 0, finite decel > 0, lag_s >= 0 and "
                                f"person_decel >= 0 are needed, got {margin_mm!r}, "
                                f"{decel!r}, {lag_s!r}, {person_decel!r}")
        self.margin_mm, self.decel, self.lag_s = float(margin_mm), float(decel), float(lag_s)
        self.person_decel = float(person_decel)

    def threshold_mm(self, toward: float, away: float = 0.0) -> float:
        """The proximity under which a robot moving towards the person is stopped.

        Parameters
        ----------
        toward
            The robot's speed towards the person (mm/s).
        away
            The person's speed away from the robot (mm/s); negative when they come
            towards it.

        Returns
        -------
        float
            With ``person_decel = 0``: ``margin + c lag + c² / (2 decel)`` for
            ``c = toward - away > 0``, else ``-inf``. Otherwise
            ``margin + closure_mm(toward, away, ...)`` for ``toward > 0``, else ``-inf``.
            With the person at rest both are ``margin + c lag + c² / (2 decel)``.
        """
        if self.person_decel == 0:
            closing = toward - away
            if closing <= 0:
                return -math.inf
            return self.margin_mm + closing * self.lag_s + closing ** 2 / (2 * self.decel)
        if toward <= 0:
            return -math.inf
        return self.margin_mm + closure_mm(toward, away, self.decel, self.person_decel,
                                           self.lag_s)

    def _speeds(self, board: Blackboard) -> tuple[float, float]:
        """The board's ``(toward, away)`` as :meth:`threshold_mm` takes them: with
        ``person_decel = 0`` the closing speed alone, as ``(closing, 0)``."""
        if self.person_decel == 0:
            return board.closing_mm_s, 0.0
        return board.toward_mm_s, board.away_mm_s

    def guard(self, board: Blackboard, command: tuple[float, float]) -> tuple[float, float]:
        """The last word on the command: a command that would move towards the person
        inside the margin plus the gap's closure becomes a stop.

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
        now, away = self._speeds(board)
        asked = (closing_speed(command[0], est, dist) if self.person_decel == 0
                 else approach_speeds(command[0], est, dist)[0])
        # the speed the command reaches by the time it acts, at most one lag of braking
        # acceleration beyond the present speed
        soon = min(asked, now + self.decel * self.lag_s) if asked > now else now
        if board.proximity_mm < self.threshold_mm(soon, away):
            board.chosen = Proposal(self.name, None, priority=float("inf"), override=True)
            return 0.0, 0.0
        return command

    def run(self, board: Blackboard) -> Proposal | None:
        """An overriding stop when the robot moves towards the person too fast for the gap.

        Parameters
        ----------
        board
            The blackboard's ``proximity_mm`` and speeds (``closing_mm_s``, or
            ``toward_mm_s`` and ``away_mm_s``).

        Returns
        -------
        Proposal or None
            A stop that overrides everything, or ``None``.
        """
        if board.proximity_mm < self.threshold_mm(*self._speeds(board)):
            return Proposal(self.name, None, priority=float("inf"), override=True)
        return None


def approach_speeds(v: float, estimate: Estimate, dist: float) -> tuple[float, float]:
    """The robot's speed towards the person and the person's away from the robot (mm/s),
    along the line from the robot to them.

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
    toward, away : float
        The robot's velocity and the person's along the line; at ``dist <= 0``,
        ``(|v|, 0)``.
    """
    if dist <= 0:
        return abs(v), 0.0
    line = np.asarray(estimate.q, dtype=np.float64) / dist
    toward = float(v * line[0])
    away = 0.0
    if estimate.moving and estimate.window_s > 0:
        away = float((estimate.s_h / estimate.window_s) @ line)
    return toward, away


def closing_speed(v: float, estimate: Estimate, dist: float) -> float:
    """How fast the robot closes on the person (mm/s): the robot's velocity less the
    person's, along the line from the robot to them; negative when the gap grows.

    Parameters
    ----------
    v, estimate, dist
        As :func:`approach_speeds`.

    Returns
    -------
    float
        The closing speed (mm/s), ``toward - away`` of :func:`approach_speeds`; at
        ``dist <= 0``, ``|v|``.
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
    safety
        The safety filter between the controller and the emergency stop
        (:class:`~plants.pioneer.safety.SafetyFilter`): the controller's command is made
        admissible before the stop has its word; ``None``: none (the thesis's loop).
    """

    def __init__(self, io: RobotIO, behaviours: list[Any], controller: SocialController,
                 sensor: TetherSensor | None = None, estimator: WindowEstimator | None = None,
                 tick_s: float = TICK_S, safety: SafetyFilter | None = None):
        self.io, self.controller = io, controller
        self.safety = safety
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
        b.toward_mm_s, b.away_mm_s = approach_speeds(raw.v, b.estimate, dist)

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
            if self.safety is not None:  # below the stop: keep the margin
                assert b.raw is not None
                b.command = self.safety.filter(b.estimate, b.raw.v, b.raw.omega, b.command)
        b.filtered = self.safety is not None and self.safety.active
        for beh in self.behaviours:  # the emergency stop has the last word
            if isinstance(beh, EmergencyStop):
                b.command = beh.guard(b, b.command)
        if self.safety is not None:
            self.safety.record(b.command)
        self.io.send(*b.command)
        return b.command
