"""Social positioning on the Pioneer: the same plant as :mod:`plants.social`, realised by a
robot, a tether sensor and App. VI's estimation (Ch. 7).

State
    ``x = p``, the robot's position in the person's frame (mm), as the robot *estimates*
    it from the tether sensor (VI-9); the map and the region are the ideal plant's.
Control
    ``y``, the displacement asked for over one step of 1 s in the person's frame (mm), at
    most ``K = 500`` per axis, as on the ideal plant.
Dynamics
    One step is ``ticks_per_step = 10`` cycles of the behaviour loop (7.3) at 10 Hz: the
    social positioning behaviour holds ``y`` as ``μ̃``, the controller (VI-11, VI-12, 7-1)
    drives the simulated robot, the person stands or walks, and the new state is the
    estimate at the step's end (clipped to the region, which then counts as a wall).
Model
    :meth:`g` and :meth:`h` are the ideal plant's, ``g(y, x) = y`` (5-5) and
    ``h(x, dx) = dx`` (8.2.1): the model the learner's secondary rule uses. The robot only
    approximates it; :meth:`step` is the robot.
Reward
    The same :class:`~plants.preference.Preference`, on the estimated ``p``; the world's
    true ``p`` is :attr:`PioneerSocialPositioning.true_p`.
Walks
    A state the plant did not produce itself (a walk's start, or any other ``x``) places
    the robot at ``p = x`` beside the person, facing their way, at rest, with the estimator's
    history cleared; the person and the noise of that placement are seeded by the plant's
    seed and ``x``, so that ``step(x, y)`` from such a state is deterministic. A step from
    the state the last step returned goes on from where the world is.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from plants.pioneer.controller import ControllerParams, SocialController
from plants.pioneer.estimation import Estimate, WindowEstimator
from plants.pioneer.loop import (
    PERSON_DECEL_MM_S2,
    BehaviourLoop,
    EmergencyStop,
    SocialPositioningBehaviour,
)
from plants.pioneer.people import (
    COMPANION,
    SLOW_COMPANION,
    CorridorWalker,
    Person,
    ReactingWalker,
    StandingPerson,
)
from plants.pioneer.robot import Pose, RobotParams
from plants.pioneer.safety import SafetyFilter, SafetyParams
from plants.pioneer.sensor import TetherSensor
from plants.pioneer.simulation import World, place_beside
from plants.preference import Preference
from plants.social import SocialPositioning
from uwl.checks import FloatArray
from uwl.errors import UwlInputError

SAFETY = SafetyParams()
"""The plant's default safety filter: CrowdNav's 0.2 m, a person who may stop or turn."""

PersonFactory = Callable[[int], Person]
"""Makes the person of a placement from a seed."""


def standing(seed: int) -> Person:
    """A person standing at the origin, facing +x (7.4's experiments).

    Parameters
    ----------
    seed
        Unused: a standing person has nothing to draw.

    Returns
    -------
    Person
        The person.
    """
    return StandingPerson(Pose(0.0, 0.0, 0.0))


def walking(seed: int) -> Person:
    """A person who walks a corridor, drawn from ``seed``.

    Parameters
    ----------
    seed
        Fixes the walk.

    Returns
    -------
    Person
        The walker.
    """
    return CorridorWalker(seed=seed)


def walking_on(seed: int) -> Person:
    """A corridor walker already under way at the first leg's pace, drawn from ``seed``.

    Parameters
    ----------
    seed
        Fixes the walk.

    Returns
    -------
    Person
        The walker.
    """
    return CorridorWalker(seed=seed, walking=True)


def reacting_on(seed: int) -> Person:
    """A reacting walker already under way, drawn from ``seed``.

    Parameters
    ----------
    seed
        Fixes the walk.

    Returns
    -------
    Person
        The walker, :class:`~plants.pioneer.people.ReactingWalker`.
    """
    return ReactingWalker(seed=seed, walking=True)


def companion_on(seed: int) -> Person:
    """A reacting walker at a companion's pace, already under way, drawn from ``seed``.

    Parameters
    ----------
    seed
        Fixes the walk.

    Returns
    -------
    Person
        :class:`~plants.pioneer.people.ReactingWalker` with
        :data:`~plants.pioneer.people.COMPANION`'s ranges.
    """
    return ReactingWalker(seed=seed, params=COMPANION, walking=True)


def slow_companion_on(seed: int) -> Person:
    """A reacting walker slow enough for the thesis's limits, already under way.

    Parameters
    ----------
    seed
        Fixes the walk.

    Returns
    -------
    Person
        :class:`~plants.pioneer.people.ReactingWalker` with
        :data:`~plants.pioneer.people.SLOW_COMPANION`'s ranges.
    """
    return ReactingWalker(seed=seed, params=SLOW_COMPANION, walking=True)


def reacting(seed: int) -> Person:
    """A corridor walker who reacts to the robot (a social force), drawn from ``seed``.

    Parameters
    ----------
    seed
        Fixes the walk.

    Returns
    -------
    Person
        The walker, :class:`~plants.pioneer.people.ReactingWalker`.
    """
    return ReactingWalker(seed=seed)


@dataclass
class TickTrace:
    """What happened at every tick of the steps taken since :meth:`clear`."""

    time_s: list[float] = field(default_factory=list)
    """The world's clock (s)."""
    robot: list[tuple[float, float, float]] = field(default_factory=list)
    """The robot's global pose (mm, mm, rad)."""
    person: list[tuple[float, float, float]] = field(default_factory=list)
    """The person's global pose."""
    p_true: list[tuple[float, float]] = field(default_factory=list)
    """The robot's true position in the person's frame (mm)."""
    p_hat: list[tuple[float, float]] = field(default_factory=list)
    """Its estimate (mm)."""
    command: list[tuple[float, float]] = field(default_factory=list)
    """The command sent ``(v, ω)``."""
    stopped: list[bool] = field(default_factory=list)
    """Whether the emergency stop won the tick."""
    filtered: list[bool] = field(default_factory=list)
    """Whether the safety filter changed the controller's command."""
    target: list[tuple[float, float]] = field(default_factory=list)
    """The step's ``y``, the displacement asked for (mm, person frame)."""

    def clear(self) -> None:
        """Forget every tick."""
        for value in vars(self).values():
            value.clear()


class PioneerSocialPositioning(SocialPositioning):
    """Social positioning on a simulated Pioneer 2DX following a person (Ch. 7).

    Parameters
    ----------
    preference
        The person's reward surface, or its name or TOML path (as on the ideal plant).
    person
        Makes the person of each placement from a seed: :func:`standing` or
        :func:`walking`, or one's own.
    seed
        Seeds every placement's person and noise.
    robot
        The robot's limits and motor controller.
    controller
        The controller's constants (backward driving, feed-forward).
    sensor
        The tether sensor's model and noise.
    estimator
        Makes the estimator; App. VI's window of 5 by default.
    ticks_per_step
        Loop cycles per learning step (10: 1 s at 10 Hz).
    trace
        Whether to record every tick in :attr:`trace`.
    walls
        Whether the region's edge is a wall for the robot too: the social positioning
        behaviour does not ask to leave it (its ``bounds``), as the ideal plant stops at
        it. Off by default (the thesis's robot had none).
    servo_gain
        With a gain (1/s), each step is a place to reach, ``p + y`` (inside the region
        with ``walls``), held by the behaviour's position servo
        (:class:`~plants.pioneer.loop.SocialPositioningBehaviour`); ``None`` holds ``y`` as
        a rate for the step (the thesis's behaviour).
    hold_place
        With the servo, whether a step starts from the place the last step was to reach
        (kept within ``K`` per axis of the estimate) rather than from the estimate: the
        robot holds where it was told to be, so that what the person's motion moved it
        by is taken back over the next steps too, as on the ideal plant, where nothing
        moves the robot but ``y``.
    hold_credit
        With ``hold_place``, whether :meth:`loop_move` reports the way back to the held
        place as the loop's own, so that a learner crediting the realised move
        (``credit_move="realised"``) takes it off the move; ``False`` (the default)
        reports nothing, and the whole move made is credited.
    odometry
        ``(scale, noise)`` of the reported speeds (:class:`~plants.pioneer.simulation.World`);
        ``(0, 0)`` reports the true speeds.
    person_decel
        The deceleration the emergency stop takes the person to brake with (mm/s²,
        :class:`~plants.pioneer.loop.EmergencyStop`); 0 takes them to keep their pace.
    safety
        The safety filter's constants (:class:`~plants.pioneer.safety.SafetyFilter`,
        below the emergency stop: the robot keeps CrowdNav's 0.2 m from the person);
        ``None``: no filter, the emergency stop alone (the thesis's loop).

    Raises
    ------
    UwlInputError
        As the ideal plant, or if ``ticks_per_step`` is below 1.
    """

    def __init__(self, preference: Preference | str = "one-peak",
                 person: PersonFactory = standing, seed: int = 0,
                 robot: RobotParams | None = None, controller: ControllerParams | None = None,
                 sensor: TetherSensor | None = None,
                 estimator: Callable[[], WindowEstimator] = WindowEstimator,
                 ticks_per_step: int = 10, trace: bool = False, walls: bool = False,
                 odometry: tuple[float, float] = (0.0, 0.0),
                 servo_gain: float | None = None, hold_place: bool = False,
                 hold_credit: bool = False, person_decel: float = PERSON_DECEL_MM_S2,
                 safety: SafetyParams | None = SAFETY):
        super().__init__(preference)
        if not isinstance(ticks_per_step, int) or ticks_per_step < 1:
            raise UwlInputError(f"ticks_per_step must be an integer >= 1, got {ticks_per_step!r}")
        self.person_factory, self.seed = person, int(seed)
        self.robot_params = robot or RobotParams()
        self.controller = SocialController(controller)
        self.sensor = sensor or TetherSensor()
        self.make_estimator = estimator
        self.ticks_per_step = ticks_per_step
        self.walls = bool(walls)
        self.odometry = (float(odometry[0]), float(odometry[1]))
        self.servo_gain = servo_gain
        self.hold_place = bool(hold_place)
        self.hold_credit = bool(hold_credit)
        self.person_decel = float(person_decel)
        self.safety = safety
        self.trace: TickTrace | None = TickTrace() if trace else None
        self.world: World | None = None
        self.loop: BehaviourLoop | None = None
        self._social: SocialPositioningBehaviour | None = None
        self._last: FloatArray | None = None
        self._ref: FloatArray | None = None  # the place the last step was to reach
        # the last step's (x, x_next, what the servo added on its own), for loop_move
        self._added: tuple[FloatArray, FloatArray, FloatArray] | None = None
        self.true_p_start: FloatArray = np.full(2, np.nan)
        """The robot's true position in the person's frame when the last step began (mm)."""

    def _placement_seed(self, x: FloatArray) -> int:
        digest = hashlib.blake2b(np.asarray(x, dtype=np.float64).tobytes(),
                                 key=self.seed.to_bytes(8, "little", signed=True),
                                 digest_size=8).digest()
        return int.from_bytes(digest, "little")

    def place(self, x: FloatArray) -> None:
        """Put the robot at ``p = x`` beside a new person, at rest, facing their way.

        Parameters
        ----------
        x
            The robot's position in the person's frame (mm).
        """
        s = self._placement_seed(x)
        person = self.person_factory(s)
        self.world = World(person, place_beside(person.pose, x), seed=s,
                           robot_params=self.robot_params, sensor=self.sensor,
                           odometry_scale=self.odometry[0], odometry_noise=self.odometry[1])
        est = self.make_estimator()
        speed = float(getattr(person, "speed", 0.0))
        v_h = None
        if speed > 0:  # a walk under way: the robot walks with the person, both at pace
            self.world.robot.set_speed(speed)
            v_h = np.array([speed, 0.0])  # facing their way: along the robot's heading
        est.reset(beta=self.world.true_beta(), v_h=v_h)
        self._social = SocialPositioningBehaviour(
            self.controller, bounds=self.bounds() if self.walls else None,
            servo_gain=self.servo_gain)
        # the stop brakes as hard as this robot can and allows for its lag
        rp = self.robot_params
        stop = EmergencyStop(decel=rp.accel, lag_s=rp.lag_ticks * rp.tick,
                             person_decel=self.person_decel)
        guard = None
        if self.safety is not None:
            guard = SafetyFilter(rp, self.safety)
            guard.reset(self.world.robot.v)
        self.loop = BehaviourLoop(self.world, [stop, self._social], self.controller,
                                  self.sensor, est, rp.tick, safety=guard)
        self._last = np.asarray(x, dtype=np.float64).copy()
        self._ref = None
        self._added = None

    @property
    def true_p(self) -> FloatArray:
        """The robot's true position in the person's frame now (mm)."""
        if self.world is None:
            raise UwlInputError("the robot has not been placed yet: call step or place first")
        return self.world.true_p()

    @property
    def estimate(self) -> Estimate | None:
        """The loop's last estimate, ``None`` before the first tick."""
        return None if self.loop is None else self.loop.board.estimate

    def step(self, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, bool]:
        """One step of 1 s on the robot: hold ``y``, run the loop, return the estimate.

        Parameters
        ----------
        x
            The state; unless it is the one the last step returned, the robot is placed
            at it first (see the module).
        y
            The displacement asked for (mm, person frame); clipped to ``[-K, K]``.

        Returns
        -------
        x_next : numpy.ndarray
            The estimated ``p`` at the step's end, inside the region.
        hit_wall : bool
            Whether the region's edge clipped it.
        """
        xv = np.asarray(x, dtype=np.float64)
        yv = np.clip(np.asarray(y, dtype=np.float64), -self.control_limit, self.control_limit)
        if xv.shape != (2,) or yv.shape != (2,) or not (np.all(np.isfinite(xv))
                                                     and np.all(np.isfinite(yv))):
            raise UwlInputError(f"state and control must be finite 2-vectors, got {x!r}, {y!r}")
        if self._last is None or not np.array_equal(xv, self._last):
            self.place(xv)
        assert self.loop is not None and self._social is not None and self.world is not None
        # the place the robot was told to be, kept within one step's K of where it is
        anchor = self.step_origin(xv)
        self._social.hold(anchor, yv)
        self._ref = None if self._social.goal is None else self._social.goal.copy()
        self.true_p_start = self.world.true_p()
        for _ in range(self.ticks_per_step):
            self.loop.cycle()
            if self.trace is not None:
                self._record(yv)
        est = self.loop.board.estimate
        assert est is not None
        low, high = self.bounds()
        x_next = np.clip(est.p, low, high)
        self._last = x_next.copy()
        self._added = (xv.copy(), x_next.copy(), anchor - xv)
        return x_next, bool(np.any(x_next != est.p))

    def step_origin(self, x: FloatArray) -> FloatArray:
        """Where a step from ``x`` starts: with the servo and ``hold_place``, the place the
        last step was to reach, kept within ``K`` per axis of ``x``, as :meth:`step` takes
        it (:meth:`uwl.plant.Plant.step_origin`); else ``x``.

        Parameters
        ----------
        x
            The estimated ``p`` (mm); only the state the last step ended at holds a place.

        Returns
        -------
        numpy.ndarray
            The origin (mm), shape ``(2,)``.
        """
        xv = np.array(x, dtype=np.float64)
        if (self.servo_gain is None or not self.hold_place or self._ref is None
                or self._last is None or not np.array_equal(xv, self._last)):
            return xv
        return np.asarray(xv + np.clip(self._ref - xv, -self.control_limit, self.control_limit))

    def loop_move(self, x: FloatArray, y: FloatArray, x_next: FloatArray) -> FloatArray:
        """What the servo added to the last step on its own: with ``hold_place`` and
        ``hold_credit``, the way from the estimate ``x`` to the place the step before was
        to reach, which the step took back whatever ``y`` asked
        (:meth:`uwl.plant.Plant.loop_move`).

        Parameters
        ----------
        x, y, x_next
            The move; only the last step :meth:`step` took is known.

        Returns
        -------
        FloatArray
            ``anchor - x`` for the last step (zeros without ``hold_place`` or
            ``hold_credit``), zeros for any other move.
        """
        added = self._added
        if not self.hold_credit or added is None:
            return np.zeros(2)
        if not (np.array_equal(added[0], x) and np.array_equal(added[1], x_next)):
            return np.zeros(2)  # not the step it took last: nothing known of it
        return added[2].copy()

    def _record(self, y: FloatArray) -> None:
        assert self.trace is not None and self.world is not None and self.loop is not None
        t, w, b = self.trace, self.world, self.loop.board
        r, h = w.robot.pose, w.person.pose
        t.time_s.append(w.time_s)
        t.robot.append((r.x, r.y, r.theta))
        t.person.append((h.x, h.y, h.theta))
        pt, ph = w.true_p(), b.estimate.p if b.estimate is not None else np.full(2, np.nan)
        t.p_true.append((float(pt[0]), float(pt[1])))
        t.p_hat.append((float(ph[0]), float(ph[1])))
        t.command.append(b.command)
        t.stopped.append(b.chosen is not None and b.chosen.override)
        t.filtered.append(b.filtered)
        t.target.append((float(y[0]), float(y[1])))

    def __repr__(self) -> str:
        return (f"PioneerSocialPositioning(preference={self.preference.name!r}, "
                f"person={getattr(self.person_factory, '__name__', 'custom')}, seed={self.seed})")
