"""A safety filter below the behaviour loop's emergency stop: the robot keeps a margin from
the person within the unicycle's limits.

Not in the thesis. The emergency stop (:class:`~plants.pioneer.loop.EmergencyStop`) acts
late and all at once: a robot closing on a person is driven at the asked speed until the
gap is its braking distance, then stopped. This filter acts on every command, as a
control-barrier filter with a backup controller does (Gurriet et al. 2018, *Towards a
framework for realizable safety critical control through active set invariance*; Ames
et al. 2019, *Control barrier functions: theory and applications*):

- the barrier is ``b(x) = min_t gap(t) - margin_mm`` over the **backup** from ``x``: the
  robot commanded ``(0, 0)`` from now, its lag and acceleration limits as they are
  (:class:`~plants.pioneer.robot.RobotParams`), until it is at rest; the person, in
  each of three hypotheses, moving on at their estimated velocity and braking at
  ``person_decel`` along it (a walker who stops), or first walking a corner either way
  at ``turn_rate`` for ``turn_s`` (the smallest gap of the three counts); ``gap`` is the
  distance between the bodies (the robot's swing radius and the person's);
- a command ``(v, ω)`` is **admissible** when ``b`` stays ``>= 0`` after one tick of it:
  the backup from there still keeps the margin;
- the filter sends the admissible command nearest the asked one: ``(s v, ω)`` for the
  largest ``s`` of :attr:`SafetyParams.scales`, then ``(0, ω)``, then ``(0, 0)``. Where
  ``b >= 0`` now, ``(0, 0)`` is admissible (its next tick is the backup's own), so the
  safe set is invariant: from a state with the person outside the margin whose backup
  keeps it, the filtered commands never bring the robot inside it, whatever is asked.
- where no command is admissible (a person who walks at the robot, a noisy estimate that
  jumps), it sends the one whose backup keeps the largest gap, backing away at up to
  ``v_max`` among them: the robot makes way rather than stopping in the person's path.

The rollouts are in the robot's frame of the tick, from the estimate (``q``, the
person's filtered velocity ``v_h`` while they move) and the robot's reported speeds; the
commands still in the lag are the filter's own record of what was sent
(:meth:`SafetyFilter.record`).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from plants.pioneer.estimation import Estimate
from plants.pioneer.robot import RobotParams
from plants.pioneer.spec import PERSON_RADIUS_MM
from uwl.errors import UwlInputError

DISCOMFORT_MM = 200.0
"""CrowdNav's discomfort distance (0.2 m between the bodies): the filter's default margin."""


@dataclass(frozen=True)
class SafetyParams:
    """The safety filter's constants."""

    margin_mm: float = DISCOMFORT_MM
    """The gap between the bodies the robot keeps (mm): CrowdNav's discomfort distance."""
    person_decel: float = 2000.0
    """How hard the person may brake along their velocity in the backup (mm/s²): twice
    the corridor walker's 1 m/s² (:class:`~plants.pioneer.people.WalkerParams`), as the
    reacting walker's pull may slow them at up to 2 m/s²
    (:class:`~plants.pioneer.people.SocialForceParams`); 0 takes them to keep their
    velocity, ``inf`` to stop at once."""
    scales: tuple[float, ...] = (1.0, 0.8, 0.6, 0.4, 0.2, 0.1)
    """The shares of the asked ``v`` tried, largest first, before ``v = 0``."""
    person_radius_mm: float = PERSON_RADIUS_MM
    """The person's body radius (mm)."""
    turn_rate: float = math.pi / 2
    """The person may also walk a corner, either way, at this rate (rad/s) for
    ``turn_s`` before braking: the corridor walker's π/2 rad/s; 0: no corners."""
    turn_s: float = 1.0
    """How long the corner lasts (s): the walker's 90° at π/2 rad/s."""
    horizon_s: float = 6.0
    """The longest backup rolled out (s); a robot at the fast limits is at rest in 3 s."""

    def __post_init__(self) -> None:
        if not (self.margin_mm >= 0 and self.person_decel >= 0 and self.horizon_s > 0
                and self.person_radius_mm >= 0):
            raise UwlInputError("SafetyParams needs margin_mm >= 0, person_decel >= 0, "
                                "person_radius_mm >= 0 and horizon_s > 0")
        if not self.scales or any(not 0 < s <= 1 for s in self.scales):
            raise UwlInputError(f"SafetyParams.scales must be shares in (0, 1], got "
                                f"{self.scales!r}")


def _toward(current: float, target: float, most: float) -> float:
    return current + max(-most, min(most, target - current))


class SafetyFilter:
    """Keeps the robot's commands admissible: the backup from one tick ahead keeps the margin.

    Parameters
    ----------
    robot
        The robot's limits, lag and acceleration (the rollouts' model).
    params
        The margin, the person's braking and the scales tried.
    """

    name = "safety filter"

    def __init__(self, robot: RobotParams | None = None, params: SafetyParams | None = None):
        self.robot = robot or RobotParams()
        self.params = params or SafetyParams()
        self._sent: deque[tuple[float, float]] = deque(
            [(0.0, 0.0)] * self.robot.lag_ticks, maxlen=max(self.robot.lag_ticks, 1))
        self.active = False
        """Whether the last :meth:`filter` changed the command."""
        self.barrier_mm = math.inf
        """The last tick's barrier ``b`` (mm): the backup's smallest gap less the margin."""

    def reset(self, speed: float = 0.0) -> None:
        """Forget what was sent: the lag holds ``(speed, 0)``.

        Parameters
        ----------
        speed
            The speed the robot was placed at (mm/s).
        """
        self._sent = deque([(float(speed), 0.0)] * self.robot.lag_ticks,
                           maxlen=max(self.robot.lag_ticks, 1))

    def record(self, command: tuple[float, float]) -> None:
        """The command that was sent this tick (after the emergency stop's word).

        Parameters
        ----------
        command
            ``(v, ω)``.
        """
        if self.robot.lag_ticks > 0:
            self._sent.append((float(command[0]), float(command[1])))

    def smallest_gap(self, q: np.ndarray, person_v: np.ndarray, v: float, omega: float,
                     first: tuple[float, float] | None) -> float:
        """The smallest gap between the bodies over one tick of ``first`` then the backup.

        Parameters
        ----------
        q
            The person's position in the robot's frame (mm).
        person_v
            The person's velocity in the robot's frame (mm/s).
        v, omega
            The robot's speeds now (mm/s, rad/s).
        first
            The command tried this tick; ``None``: the backup from now.

        Returns
        -------
        float
            ``min_t gap(t)`` (mm), ``t`` from now to the robot's rest (or the horizon).
        """
        rp, sp = self.robot, self.params
        dt = rp.tick
        queue = deque(list(self._sent)[-rp.lag_ticks:] if rp.lag_ticks else [])
        radii = rp.radius + sp.person_radius_mm
        x = y = th = 0.0
        speed0 = float(np.hypot(*person_v))
        heading0 = math.atan2(float(person_v[1]), float(person_v[0])) if speed0 > 0 else 0.0
        # the person's hypotheses: (x, y, heading, speed, turn rate); each brakes at
        # person_decel once its turn (if any) is walked
        people = [[float(q[0]), float(q[1]), heading0, speed0, 0.0]]
        if speed0 > 0 and sp.turn_rate > 0:
            people += [[float(q[0]), float(q[1]), heading0, speed0, sign * sp.turn_rate]
                       for sign in (1.0, -1.0)]
        best = math.hypot(float(q[0]), float(q[1])) - radii
        ticks = math.ceil(sp.horizon_s / dt)
        turn_ticks = round(sp.turn_s / dt)
        dv, dw = rp.accel * dt, rp.rot_accel * dt
        brake = math.inf if math.isinf(sp.person_decel) else sp.person_decel * dt
        for i in range(ticks):
            cmd = first if (i == 0 and first is not None) else (0.0, 0.0)
            cv = max(-rp.v_max, min(rp.v_max, cmd[0]))
            cw = max(-rp.omega_max, min(rp.omega_max, cmd[1]))
            if rp.lag_ticks:
                queue.append((cv, cw))
                tv, tw = queue.popleft()
            else:
                tv, tw = cv, cw
            v1, w1 = _toward(v, tv, dv), _toward(omega, tw, dw)
            vm, wm = (v + v1) / 2, (omega + w1) / 2
            if abs(wm * dt) < 1e-9:
                x += vm * dt * math.cos(th)
                y += vm * dt * math.sin(th)
            else:
                r = vm / wm
                th1 = th + wm * dt
                x += r * (math.sin(th1) - math.sin(th))
                y -= r * (math.cos(th1) - math.cos(th))
            th += wm * dt
            v, omega = v1, w1
            moving = False
            for h in people:
                if h[3] > 0:
                    if i < turn_ticks and h[4] != 0.0:
                        h[2] += h[4] * dt  # walking a corner at their pace
                        new = h[3]
                    else:
                        new = max(0.0, h[3] - brake)
                    mean = (h[3] + new) / 2
                    h[0] += math.cos(h[2]) * mean * dt
                    h[1] += math.sin(h[2]) * mean * dt
                    h[3] = new
                    moving = moving or new > 0
                best = min(best, math.hypot(h[0] - x, h[1] - y) - radii)
            if i > 0 and v == 0.0 and not moving and all(c[0] == 0.0 for c in queue):
                break
        return best

    def filter(self, estimate: Estimate | None, v_now: float, omega_now: float,
               command: tuple[float, float]) -> tuple[float, float]:
        """The admissible command nearest ``command`` (see the module).

        Parameters
        ----------
        estimate
            The estimate (``q``, ``s_h``, ``moving``); ``None`` passes the command through.
        v_now, omega_now
            The robot's reported speeds (mm/s, rad/s).
        command
            The controller's ``(v, ω)``.

        Returns
        -------
        tuple of float
            The command to send on (to the emergency stop).
        """
        self.active = False
        if estimate is None:
            return command
        q = np.asarray(estimate.q, dtype=np.float64)
        person_v = np.zeros(2)
        if estimate.moving:
            person_v = np.asarray(estimate.v_h, dtype=np.float64)
        margin = self.params.margin_mm
        rp = self.robot
        # far enough that nothing can close the gap within the horizon: no rollout
        pending = max((abs(c[0]) for c in self._sent), default=0.0)
        reach = max(abs(v_now), abs(command[0]), pending)
        horizon = (rp.lag_ticks + 1) * rp.tick + reach / rp.accel + rp.tick
        gap = float(np.hypot(*q)) - rp.radius - self.params.person_radius_mm
        person_reach = float(np.hypot(*person_v)) * (horizon + self.params.turn_s)
        if gap - margin > reach * horizon + person_reach + 1.0:
            self.barrier_mm = gap - margin
            return command
        v, w = float(command[0]), float(command[1])
        tried: list[tuple[float, tuple[float, float]]] = []
        for cand in [(s * v, w) for s in self.params.scales] + [(0.0, w), (0.0, 0.0)]:
            low = self.smallest_gap(q, person_v, v_now, omega_now, cand) - margin
            if low >= 0:
                self.barrier_mm = low
                self.active = cand != (v, w)
                return cand
            tried.append((low, cand))
            if cand[0] == 0.0 and v == 0.0:
                break
        # nothing keeps the margin: make way, the command whose backup keeps the most
        for s in (0.25, 0.5, 1.0):
            for sign in (-1.0, 1.0):
                cand = (sign * s * rp.v_max, 0.0)
                tried.append((self.smallest_gap(q, person_v, v_now, omega_now, cand)
                              - margin, cand))
        low, best = max(tried, key=lambda t: t[0])
        self.barrier_mm = low
        self.active = best != (v, w)
        return best
