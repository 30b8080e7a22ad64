"""A simulated world for the behaviour loop: the robot, a person and the tether between.

:class:`World` is a :class:`~plants.pioneer.loop.RobotIO`: :meth:`World.read` gives the
robot's reported speeds and the tether's noisy raw readings of the true geometry (the
sensor's inverse model, App. V); :meth:`World.send` moves the robot one tick under the
command and the person one tick along their walk. The world also knows the truth the robot
does not: where the robot is in the person's frame. A person with a ``see`` method (one
who reacts to the robot) is shown the robot's pose before each of their ticks.

Odometry (an assumption; the thesis reports none): the robot's reported speeds are its
true ones times a scale error drawn once per world, ``N(1, odometry_scale)`` for ``v``
and for ``ω`` apart (a wheel's diameter, the wheel base, 2% by default), and tick noise
of ``odometry_noise`` (1% of ``v``, and 0.01 rad/s on ``ω`` plus 1% of it); 0 reports the
true speeds. App. VI's estimate uses only a window of 0.5 s of them, so the dead
reckoning's drift over a walk does not enter ``p``.
"""

from __future__ import annotations

import numpy as np

from plants.pioneer.estimation import rotation
from plants.pioneer.loop import RawSample
from plants.pioneer.people import Person
from plants.pioneer.robot import PioneerRobot, Pose, RobotParams
from plants.pioneer.sensor import TetherSensor
from plants.pioneer.spec import BODY_RADIUS_MM, PERSON_RADIUS_MM, wrap_angle
from uwl.errors import UwlInputError


def place_beside(person: Pose, p: np.ndarray) -> Pose:
    """The robot's pose at ``p`` in the person's frame, facing the way the person faces.

    Parameters
    ----------
    person
        The person's pose.
    p
        The robot's position in the person's frame (mm).

    Returns
    -------
    Pose
        The robot's pose in the global frame.
    """
    g = rotation(person.theta) @ np.asarray(p, dtype=np.float64)
    return Pose(person.x + float(g[0]), person.y + float(g[1]), person.theta)


class World:
    """The robot and a person, one tick per :meth:`send`.

    Parameters
    ----------
    person
        The person (standing or walking).
    robot_pose
        The robot's start pose.
    seed
        Seeds the sensor's noise.
    robot_params
        The robot's limits and motor controller.
    sensor
        The tether sensor's model and noise.
    sonar
        Whether the robot reports a sonar range to the person's body.
    odometry_scale
        The standard deviation of the speeds' scale errors, drawn once (a share).
    odometry_noise
        The standard deviation of the speeds' tick noise (a share; plus 10 times this in
        rad/s on ``ω``).
    """

    def __init__(self, person: Person, robot_pose: Pose, seed: int = 0,
                 robot_params: RobotParams | None = None, sensor: TetherSensor | None = None,
                 sonar: bool = True, odometry_scale: float = 0.0,
                 odometry_noise: float = 0.0):
        if not (odometry_scale >= 0 and odometry_noise >= 0):
            raise UwlInputError(f"odometry_scale and odometry_noise must be >= 0, got "
                                f"{odometry_scale!r}, {odometry_noise!r}")
        self.person = person
        self.robot = PioneerRobot(robot_pose, robot_params)
        self.sensor = sensor or TetherSensor()
        self.rng = np.random.default_rng(seed)
        self.sonar = sonar
        self.time_s = 0.0
        self.odometry_noise = float(odometry_noise)
        # its own generator, so that odometry does not change the sensor's noise
        self._odo = np.random.default_rng([int(seed) % 2 ** 63, 1])
        self.odometry_scales = ((1.0 + odometry_scale * self._odo.standard_normal(2))
                                if odometry_scale > 0 else np.ones(2))

    def true_q(self) -> np.ndarray:
        """The person's true position in the robot's frame (mm)."""
        r, h = self.robot.pose, self.person.pose
        q: np.ndarray = rotation(-r.theta) @ np.array([h.x - r.x, h.y - r.y])
        return q

    def true_p(self) -> np.ndarray:
        """The robot's true position in the person's frame (mm)."""
        r, h = self.robot.pose, self.person.pose
        p: np.ndarray = rotation(-h.theta) @ np.array([r.x - h.x, r.y - h.y])
        return p

    def true_beta(self) -> float:
        """The person's true heading from the robot's (rad)."""
        return wrap_angle(self.person.pose.theta - self.robot.pose.theta)

    def gap_mm(self) -> float:
        """The distance between the robot's and the person's bodies (mm); < 0 overlaps."""
        return float(np.hypot(*self.true_q())) - BODY_RADIUS_MM - PERSON_RADIUS_MM

    def read(self) -> RawSample:
        """The robot's sample: reported speeds, noisy raw readings, the sonar's range.

        Returns
        -------
        RawSample
            This tick's sample.
        """
        readings = self.sensor.sample(self.true_q(), self.rng)
        sonar = max(self.gap_mm(), 0.0) if self.sonar else None
        v = self.robot.v * float(self.odometry_scales[0])
        omega = self.robot.omega * float(self.odometry_scales[1])
        if self.odometry_noise > 0:
            e = self._odo.standard_normal(3) * self.odometry_noise
            v += abs(self.robot.v) * e[0]
            omega += abs(self.robot.omega) * e[1] + 10.0 * e[2]
        return RawSample(v, omega, readings, sonar)

    def send(self, v: float, omega: float) -> None:
        """Take the command and move robot and person by one tick.

        Parameters
        ----------
        v, omega
            The command (mm/s, rad/s).
        """
        self.robot.tick(v, omega)
        see = getattr(self.person, "see", None)
        if see is not None:  # a person who reacts to the robot
            see(self.robot.pose)
        self.person.advance(self.robot.params.tick)
        self.time_s += self.robot.params.tick
