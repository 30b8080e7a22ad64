"""The Pioneer 2DX: a differential drive moved as a unicycle ``(v, ω)`` at 10 Hz (7.1, 7.3).

State
    The pose ``(x, y, θ)`` in a global frame (mm, rad) and the wheels' actual speeds
    ``(v, ω)`` (mm/s, rad/s), which the robot reports (App. VI: "the variables that are
    available directly from the robot system are ... v and ... ω").
Command
    The desired speeds ``(v_d, ω_d)`` the controller sends each tick.
Dynamics
    The onboard motor controller (App. IV) follows the command through a transport lag of
    ``lag_ticks`` ticks and acceleration limits; the wheels ramp linearly within a tick,
    and the robot moves along the exact arc of a unicycle at the tick's mean ``(v, ω)``.
Limits
    ``|v| <= 500 mm/s`` and ``|ω| <= π/4 rad/s`` (VI-11 and the text after it: "the rotational
    velocity is no larger than π/4 rad/s", and K = 500 mm/s, 5.3.2); the 10 Hz clock (7.3).
Choices (the thesis is silent)
    The acceleration limits are the Pioneer's ARIA defaults as we take them,
    300 mm/s² translational and 100 °/s² rotational; the motor controller's lag is one tick
    (0.1 s). Both are parameters of :class:`RobotParams`.
Body
    The Pioneer 2DX's published dimensions: swing radius 250 mm, width 425 mm, length 511 mm.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from plants.pioneer.spec import (
    BODY_RADIUS_MM,
    OMEGA_MAX_RAD_S,
    TICK_S,
    V_MAX_MM_S,
    wrap_angle,
)
from uwl.errors import UwlInputError

__all__ = ["PioneerRobot", "Pose", "RobotParams", "arc_step", "wrap_angle"]

@dataclass(frozen=True)
class RobotParams:
    """The robot's limits and the motor controller's behaviour; every one a parameter."""

    v_max: float = V_MAX_MM_S
    """The largest ``|v|`` (mm/s)."""
    omega_max: float = OMEGA_MAX_RAD_S
    """The largest ``|ω|`` (rad/s)."""
    accel: float = 300.0
    """The translational acceleration limit (mm/s²); an assumption (ARIA's default)."""
    rot_accel: float = math.radians(100.0)
    """The rotational acceleration limit (rad/s²); an assumption (ARIA's default)."""
    lag_ticks: int = 1
    """Ticks between a command and the motor controller acting on it; an assumption."""
    tick: float = TICK_S
    """The control period (s)."""
    radius: float = BODY_RADIUS_MM
    """The body's swing radius (mm), for collisions and zones."""

    def __post_init__(self) -> None:
        for name in ("v_max", "omega_max", "accel", "rot_accel", "tick", "radius"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise UwlInputError(f"RobotParams.{name} must be a positive number, got {value!r}")
        if not isinstance(self.lag_ticks, int) or self.lag_ticks < 0:
            raise UwlInputError(f"RobotParams.lag_ticks must be an integer >= 0, "
                                f"got {self.lag_ticks!r}")


@dataclass(frozen=True)
class Pose:
    """A planar pose: position (mm) and heading (rad) in the global frame."""

    x: float
    """Position along the global x axis (mm)."""
    y: float
    """Position along the global y axis (mm)."""
    theta: float
    """Heading from the global x axis (rad), counter-clockwise."""


def arc_step(pose: Pose, v: float, omega: float, dt: float) -> Pose:
    """Move a unicycle along the exact arc of constant ``(v, ω)`` for ``dt`` seconds.

    Parameters
    ----------
    pose
        The start pose.
    v
        Translational speed (mm/s), negative backwards.
    omega
        Rotational speed (rad/s), positive counter-clockwise.
    dt
        The duration (s).

    Returns
    -------
    Pose
        The pose after ``dt``; its heading is wrapped to ``(-π, π]``.
    """
    dtheta = omega * dt
    theta1 = pose.theta + dtheta
    if abs(dtheta) < 1e-9:  # straight: the arc formula divides by ω
        dx = v * dt * math.cos(pose.theta + dtheta / 2)
        dy = v * dt * math.sin(pose.theta + dtheta / 2)
    else:
        r = v / omega
        dx = r * (math.sin(theta1) - math.sin(pose.theta))
        dy = -r * (math.cos(theta1) - math.cos(pose.theta))
    return Pose(pose.x + dx, pose.y + dy, wrap_angle(theta1))


def _toward(current: float, target: float, most: float) -> float:
    return current + max(-most, min(most, target - current))


class PioneerRobot:
    """A simulated Pioneer 2DX: commands in, pose and reported speeds out, one tick a call.

    Parameters
    ----------
    pose
        The start pose.
    params
        Limits and the motor controller's behaviour.
    """

    def __init__(self, pose: Pose, params: RobotParams | None = None):
        self.params = params or RobotParams()
        self.pose = pose
        self.v = 0.0
        """The actual translational speed (mm/s)."""
        self.omega = 0.0
        """The actual rotational speed (rad/s)."""
        self._pending: deque[tuple[float, float]] = deque(
            [(0.0, 0.0)] * self.params.lag_ticks)

    def set_speed(self, v: float) -> None:
        """Start moving at ``v`` (mm/s), straight: the wheels and the commands in the lag.

        Parameters
        ----------
        v
            The speed (mm/s), within the limits.
        """
        v, _ = self.clip_command(v, 0.0)
        self.v, self.omega = v, 0.0
        self._pending = deque([(v, 0.0)] * self.params.lag_ticks)

    def clip_command(self, v: float, omega: float) -> tuple[float, float]:
        """A command brought within the speed limits.

        Parameters
        ----------
        v, omega
            The desired speeds (mm/s, rad/s).

        Returns
        -------
        tuple of float
            ``v`` in ``[-v_max, v_max]`` and ``ω`` in ``[-ω_max, ω_max]``.
        """
        p = self.params
        if not (math.isfinite(v) and math.isfinite(omega)):
            raise UwlInputError(f"a command must be finite, got v={v!r}, omega={omega!r}")
        return max(-p.v_max, min(p.v_max, v)), max(-p.omega_max, min(p.omega_max, omega))

    def tick(self, v_cmd: float, omega_cmd: float) -> Pose:
        """Take a command and move for one tick.

        The command waits ``lag_ticks`` ticks, then the wheels approach it at most at the
        acceleration limits, then the robot moves along the arc of the
        tick's mean speeds.

        Parameters
        ----------
        v_cmd, omega_cmd
            The command (mm/s, rad/s); clipped to the limits.

        Returns
        -------
        Pose
            The pose after the tick.
        """
        p = self.params
        self._pending.append(self.clip_command(v_cmd, omega_cmd))
        v_target, omega_target = self._pending.popleft()
        v0, w0 = self.v, self.omega
        self.v = _toward(self.v, v_target, p.accel * p.tick)
        self.omega = _toward(self.omega, omega_target, p.rot_accel * p.tick)
        # the wheels ramp within the tick: its motion is the arc of the mean speeds
        self.pose = arc_step(self.pose, (v0 + self.v) / 2, (w0 + self.omega) / 2, p.tick)
        return self.pose
