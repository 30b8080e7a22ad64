"""People for the robot to follow: one who stands, one who walks a corridor (seeded).

A person is a pose that moves on :meth:`Person.advance`. The walker keeps to a corridor
that turns: legs of 3 to 10 m at 0.8 to 1.4 m/s (a walking pace), joined by turns of 90°
(one leg in three) or small bends of up to 30°, and after a leg, one time in four, a stop of
1 to 4 s. A turn is walked as an arc at ``turn_rate = π/2`` rad/s; the pace changes at
``accel = 1 m/s²`` at most (from a stop to 1.2 m/s in 1.2 s), into a stop too (the walker
slows down over the leg's last ``v²/(2 accel)``, 0.7 m at 1.2 m/s, rather than stopping dead
within a tick), and every walk starts from a stop. Every number is drawn from
the walker's own generator, so a seed fixes the whole walk. The parameters are our choice:
the thesis's experiments had a standing person only (7.4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from plants.pioneer.robot import Pose, arc_step
from uwl.errors import UwlInputError


class Person(Protocol):
    """What the simulation needs of a person."""

    pose: Pose
    """Where the person is and faces (mm, rad)."""
    speed: float
    """How fast the person walks now (mm/s)."""

    def advance(self, dt: float) -> Pose:
        """Move for ``dt`` seconds and return the new pose."""
        ...


class StandingPerson:
    """A person who stands still (7.4's experiments).

    Parameters
    ----------
    pose
        Where they stand and face.
    """

    def __init__(self, pose: Pose | None = None):
        self.pose = pose or Pose(0.0, 0.0, 0.0)
        self.speed = 0.0

    def advance(self, dt: float) -> Pose:
        """Stand for ``dt`` seconds.

        Parameters
        ----------
        dt
            The time (s).

        Returns
        -------
        Pose
            The unchanged pose.
        """
        return self.pose


@dataclass(frozen=True)
class WalkerParams:
    """The corridor walker's ranges."""

    speed_range: tuple[float, float] = (800.0, 1400.0)
    """Walking speeds (mm/s), one drawn per leg."""
    leg_range: tuple[float, float] = (3000.0, 10000.0)
    """Leg lengths (mm)."""
    corner_share: float = 1 / 3
    """The share of turns that are corners of 90°; the rest bend by up to ``bend_deg``."""
    bend_deg: float = 30.0
    """The largest bend that is not a corner (°)."""
    stop_share: float = 0.25
    """The share of legs followed by a stop."""
    stop_range: tuple[float, float] = (1.0, 4.0)
    """Stop lengths (s)."""
    turn_rate: float = math.pi / 2
    """How fast a turn is walked (rad/s)."""
    accel: float = 1000.0
    """How fast the pace changes (mm/s²), from a stop or between legs."""

    def __post_init__(self) -> None:
        for name in ("speed_range", "leg_range", "stop_range"):
            lo, hi = getattr(self, name)
            if not 0 <= lo <= hi:
                raise UwlInputError(f"WalkerParams.{name} must be (low, high) with "
                                    f"0 <= low <= high, got {(lo, hi)}")
        if not 0 <= self.corner_share <= 1 or not 0 <= self.stop_share <= 1:
            raise UwlInputError("corner_share and stop_share must lie in [0, 1]")
        if self.turn_rate <= 0 or self.accel <= 0:
            raise UwlInputError(f"turn_rate and accel must be positive, got {self.turn_rate}, "
                                f"{self.accel}")


COMPANION = WalkerParams(speed_range=(600.0, 1000.0), turn_rate=math.pi / 4)
"""A person walking with a robot (our choice, new): 0.6-1.0 m/s, corners at π/4 rad/s.
A place 1 m beside a walker who turns at π/2 rad/s moves at 1.5 m/s on top of their pace,
the fast robot's whole limit; at π/4 it moves at 0.8 m/s. Chosen on seeds 100-101 among
the corridor walker's 0.8-1.4 m/s at π/2, 0.8-1.2 at π/4 and 0.6-1.0 at π/4 with 0.5 m/s²
(``docs/following.md``)."""
SLOW_COMPANION = WalkerParams(speed_range=(300.0, 450.0), turn_rate=math.pi / 8,
                              accel=500.0)
"""A person slow enough for the thesis's limits (500 mm/s, π/4 rad/s): 0.3-0.45 m/s,
corners at π/8 rad/s, so that a place 1 m beside them moves at under 0.45 + 0.4 m/s."""


class CorridorWalker:
    """A person who walks a turning corridor with stops; seeded.

    Parameters
    ----------
    seed
        Fixes every leg, turn and stop.
    pose
        The start pose.
    params
        The ranges the walk is drawn from.
    walking
        Whether the walk starts at the first leg's pace, straight ahead (a walk already
        under way), rather than from a stop.
    """

    def __init__(self, seed: int = 0, pose: Pose | None = None,
                 params: WalkerParams | None = None, walking: bool = False):
        self.params = params or WalkerParams()
        self.rng = np.random.default_rng(seed)
        self.pose = pose or Pose(0.0, 0.0, 0.0)
        self.speed = 0.0
        self._left_mm = 0.0  # of the current leg
        self._turn_left = 0.0  # rad of the current turn still to walk
        self._stop_left = 0.0  # s of the current stop
        self._leg_speed = 0.0
        self._stop_after = False  # whether the current leg ends in a stop
        self._new_leg()
        if walking:  # under way: at the leg's pace, its turn already walked
            self.speed, self._turn_left = self._leg_speed, 0.0

    def _new_leg(self) -> None:
        p, rng = self.params, self.rng
        self._leg_speed = float(rng.uniform(*p.speed_range))
        self._left_mm = float(rng.uniform(*p.leg_range))
        if rng.random() < p.corner_share:
            self._turn_left = math.copysign(math.pi / 2, rng.random() - 0.5)
        else:
            self._turn_left = math.radians(float(rng.uniform(-p.bend_deg, p.bend_deg)))
        self._stop_after = bool(rng.random() < p.stop_share)

    def _pace(self, want: float, dt: float) -> float:
        """The pace after ``dt`` seconds of changing towards ``want`` at ``accel``."""
        step = self.params.accel * dt
        return self.speed + max(-step, min(step, want - self.speed))

    def advance(self, dt: float) -> Pose:
        """Walk for ``dt`` seconds.

        Parameters
        ----------
        dt
            The time (s).

        Returns
        -------
        Pose
            The new pose.
        """
        p = self.params
        if self._stop_left > 0:
            self._stop_left -= dt
            self.speed = 0.0
            if self._stop_left <= 0:
                self._new_leg()
            return self.pose
        # a person changes pace at most at ``accel``: starts from a stop take a second or
        # so, and a stop is walked into over the braking distance (at least 100 mm/s until
        # the leg's end, so that the leg ends)
        want = self._leg_speed
        if self._stop_after:
            # a tick's worth of braking early, so that the pace keeps to the profile
            brake = math.sqrt(2 * p.accel * max(self._left_mm, 0.0)) - p.accel * dt
            want = min(want, max(100.0, brake))
        self.speed = self._pace(want, dt)
        omega = 0.0
        if self._turn_left != 0.0:
            turn = math.copysign(min(abs(self._turn_left), p.turn_rate * dt), self._turn_left)
            self._turn_left -= turn
            omega = turn / dt
        self.pose = arc_step(self.pose, self.speed, omega, dt)
        self._left_mm -= self.speed * dt
        if self._left_mm <= 0 and self._turn_left == 0.0:
            if self._stop_after:
                self._stop_left = float(self.rng.uniform(*p.stop_range))
            else:
                self._new_leg()
        return self.pose


@dataclass(frozen=True)
class SocialForceParams:
    """The reacting walker's social force (see :class:`ReactingWalker`)."""

    strength: float = 2100.0 * 1000.0
    """``V⁰``, the repulsive potential's strength (mm²/s²): 2.1 m²/s² (Helbing & Molnár
    1995)."""
    range_mm: float = 300.0
    """``σ``, the potential's range (mm): 0.3 m (Helbing & Molnár 1995)."""
    relax_s: float = 0.5
    """``τ``, the time a walker takes to return to their wanted velocity (s): 0.5 s
    (Helbing & Molnár 1995)."""
    behind_weight: float = 0.5
    """``c``, the weight of a robot outside the field of view, behind the walker
    (Helbing & Molnár 1995's ``c = 0.5``)."""
    view_deg: float = 100.0
    """Half the field of view (°): ``2φ = 200°`` (Helbing & Molnár 1995)."""
    wait_mm: float = 1500.0
    """A companion further than this pulls the walker back (mm): our choice."""
    pull_per_s2: float = 2.0
    """The pull per mm beyond ``wait_mm`` (1/s²), at most ``pull_max`` (our choice)."""
    pull_max: float = 2000.0
    """The largest pull (mm/s²): above ``accel`` a walker left far enough behind by the
    robot slows down to a stop and waits."""

    def __post_init__(self) -> None:
        for name in ("strength", "range_mm", "relax_s", "view_deg", "pull_max"):
            if not getattr(self, name) > 0:
                raise UwlInputError(f"SocialForceParams.{name} must be positive, "
                                    f"got {getattr(self, name)!r}")
        if not (0 <= self.behind_weight <= 1 and self.wait_mm >= 0
                and self.pull_per_s2 >= 0):
            raise UwlInputError("behind_weight must lie in [0, 1], wait_mm and pull_per_s2 "
                                "must be >= 0")


class ReactingWalker(CorridorWalker):
    """A corridor walker who reacts to the robot through a social force.

    The walker wants to walk the corridor at the leg's pace, as :class:`CorridorWalker`;
    the robot acts on them with two forces (per unit mass, mm/s²):

    - **Repulsion** (Helbing & Molnár 1995, the circular specification): the gradient of
      ``V(d) = V⁰ exp(-d / σ)``, ``d`` the distance between the centres, so
      ``f = (V⁰ / σ) exp(-d / σ)`` away from the robot, weighted by ``c = 0.5`` when the
      robot is outside the field of view of 200°;
    - **Cohesion** (our choice, after the group attraction of Moussaïd et al. 2010,
      "The walking behaviour of pedestrian social groups", PLoS ONE 5(4): e10047): a
      robot the walker is walking with, further than ``wait_mm``, pulls them towards it
      by ``pull_per_s2`` per mm beyond, at most ``pull_max``: a person slows down for a
      robot that falls behind, as for a companion.

    Along the walker's heading the pace relaxes towards the leg's with ``τ = 0.5 s``
    (Helbing & Molnár 1995; at most ``accel``), plus the force's component (never below 0,
    never above 1.3 times the leg's pace): a robot lagging ``Δ`` mm beyond ``wait_mm``
    holds the walker ``τ · pull_per_s2 · Δ`` mm/s below their pace, so a walker wanting
    1.1 m/s beside a robot at 0.5 m/s walks with it about 2.1 m apart, and one whose robot
    lags more than 2 m (a pull above ``accel``) slows down and waits. Across the heading
    the force drives a sideways velocity that relaxes back to 0 with ``τ``, so that the
    walker steps aside but keeps to the corridor's line. A stopped walker waits where they
    are. The robot is seen through :meth:`see`, which the simulation calls
    every tick before :meth:`advance`.

    Parameters
    ----------
    seed
        Fixes every leg, turn and stop.
    pose
        The start pose.
    params
        The corridor's ranges.
    force
        The social force's constants.
    walking
        Whether the walk starts under way (see :class:`CorridorWalker`).
    """

    def __init__(self, seed: int = 0, pose: Pose | None = None,
                 params: WalkerParams | None = None, force: SocialForceParams | None = None,
                 walking: bool = False):
        super().__init__(seed, pose, params, walking)
        self.force_params = force or SocialForceParams()
        self._robot: tuple[float, float] | None = None
        self._side_speed = 0.0
        self._force = np.zeros(2)

    def see(self, robot: Pose) -> None:
        """Where the robot is now.

        Parameters
        ----------
        robot
            The robot's pose.
        """
        self._robot = (robot.x, robot.y)

    def social_force(self) -> np.ndarray:
        """The robot's force on the walker (mm/s², global frame); 0 before :meth:`see`.

        Returns
        -------
        numpy.ndarray
            Repulsion plus cohesion.
        """
        if self._robot is None:
            return np.zeros(2)
        f = self.force_params
        away = np.array([self.pose.x - self._robot[0], self.pose.y - self._robot[1]])
        d = float(np.hypot(*away))
        if d == 0.0:
            return np.zeros(2)
        n = away / d
        heading = np.array([math.cos(self.pose.theta), math.sin(self.pose.theta)])
        seen = float(-n @ heading) >= math.cos(math.radians(f.view_deg))
        weight = 1.0 if seen else f.behind_weight
        push = weight * f.strength / f.range_mm * math.exp(-d / f.range_mm)
        pull = min(f.pull_max, f.pull_per_s2 * max(0.0, d - f.wait_mm))
        out: np.ndarray = (push - pull) * n
        return out

    def _pace(self, want: float, dt: float) -> float:
        """The pace relaxing towards ``want`` with ``τ`` (at most ``accel``), pushed and
        pulled by the force along the heading."""
        f, p = self.force_params, self.params
        heading = np.array([math.cos(self.pose.theta), math.sin(self.pose.theta)])
        relax = max(-p.accel, min(p.accel, (want - self.speed) / f.relax_s))
        along = float(self._force @ heading)
        return max(0.0, min(1.3 * self._leg_speed, self.speed + (relax + along) * dt))

    def advance(self, dt: float) -> Pose:
        """Walk for ``dt`` seconds under the robot's force.

        Parameters
        ----------
        dt
            The time (s).

        Returns
        -------
        Pose
            The new pose.
        """
        self._force = self.social_force()
        heading = np.array([math.cos(self.pose.theta), math.sin(self.pose.theta)])
        side = np.array([-heading[1], heading[0]])
        pose = super().advance(dt)
        if self._stop_left > 0:  # standing: they wait where they are
            self._side_speed = 0.0
            return pose
        tau = self.force_params.relax_s
        self._side_speed += (float(self._force @ side) - self._side_speed / tau) * dt
        shift = self._side_speed * dt * side
        self.pose = Pose(pose.x + float(shift[0]), pose.y + float(shift[1]), pose.theta)
        return self.pose
