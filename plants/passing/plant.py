"""Passing a person in a corridor on ideal kinematics (8.2.2.1).

State
    ``x = p``, the robot's position in the person's frame (mm): the person at the origin
    facing +x, walking towards the robot, which starts 8 to 10 m ahead of them near their
    line; +y is the person's left. The map is ``x`` in ``[-3000, 7000]`` mm and ``y`` within
    the corridor's walls, ``±2000`` mm beside the person's line (a 4 m corridor).
Control
    ``y``, the robot's own displacement over one step of ``dt = 0.5`` s, in the person's
    frame (mm), at most ``K = 250`` per axis: the thesis's 500 mm/s (5.3.2).
Dynamics
    ``p[k+1] = p[k] + y[k] - (v_h dt, 0)`` (5-5 with the person's walk): the person walks
    at ``v_h`` (mm/s) along +x, so the robot drifts towards -x in their frame whatever it
    does. The walls and the map's ends stop it (the region's edge).
Reward
    A :class:`~plants.passing.preference.PassingPreference`.
Inverse model
    ``h(p, dp) = dp + (v_h dt, 0)``: the control that moves the robot by ``dp`` in the
    person's frame.
Success
    The robot reaches the *far side*, ``x <= far_mm = -1500`` (1.5 m behind the person),
    within the walk's steps, and never enters the intimate zone on the way
    (:mod:`plants.passing.metrics` checks the path between steps too).
"""

from __future__ import annotations

import numpy as np

from plants.passing.preference import PassingPreference, load_passing
from uwl.checks import FloatArray
from uwl.errors import UwlInputError
from uwl.plant import Plant, StateMark

TIME_STEP_S = 0.5
"""The passing step: half the social positioning step, since the person walks at it."""
LIMIT_MM = 250.0
"""K: 500 mm/s (5.3.2) over one step."""
AHEAD_MM = 11000.0
"""The map's end ahead of the person (mm)."""
BEHIND_MM = 3000.0
"""The map's end behind them (mm)."""
CORRIDOR_HALF_MM = 2000.0
"""The walls' distance from the person's line (mm): a 4 m corridor."""
FAR_MM = -1500.0
"""The far side: the robot has passed when ``x <= FAR_MM``."""
WALKING_SPEED_MM_S = 1300.0
"""A comfortable walking pace (Bohannon 1997: 1.3 to 1.5 m/s for adults), the default."""
RESOLUTION = (140, 40)
"""The learner's memory cells per axis: 100 mm on both."""


class PassingPlant(Plant):
    """Passing a walking person on ideal kinematics (see the module).

    Parameters
    ----------
    preference
        The person's passing preference, or the name or TOML path of one.
    person_speed_mm_s
        ``v_h``, how fast the person walks towards the robot (mm/s, >= 0).
    dt
        The step (s).
    limit_mm
        K per step (mm).
    corridor_mm
        The walls' distance from the person's line (mm).

    Raises
    ------
    UwlInputError
        If a speed, step or size is not positive, or the goal's first peak lies off the map.
    """

    memory_resolution = RESOLUTION
    state_labels = ("ahead of the person (mm)", "left of the person (mm)")
    state_marks = (StateMark("person, walking to +x", (0.0, 0.0), marker=">"),)
    control_unit = "mm"  # the displacement over one step

    def __init__(self, preference: PassingPreference | str = "passing",
                 person_speed_mm_s: float = WALKING_SPEED_MM_S, dt: float = TIME_STEP_S,
                 limit_mm: float = LIMIT_MM, corridor_mm: float = CORRIDOR_HALF_MM):
        pref = load_passing(preference) if isinstance(preference, str) else preference
        for name, v in (("dt", dt), ("limit_mm", limit_mm), ("corridor_mm", corridor_mm)):
            if not np.isfinite(v) or v <= 0:
                raise UwlInputError(f"{name} must be positive, got {v!r}")
        super().__init__([-BEHIND_MM, -corridor_mm], [AHEAD_MM, corridor_mm],
                         [limit_mm, limit_mm])
        self.dt = float(dt)
        self.far_mm = FAR_MM
        self.preference = pref
        self.person_speed_mm_s = WALKING_SPEED_MM_S
        self.meet(pref, person_speed_mm_s)

    def meet(self, preference: PassingPreference, person_speed_mm_s: float) -> None:
        """Meet another person: their preference and their walking speed.

        Parameters
        ----------
        preference
            Their passing preference.
        person_speed_mm_s
            Their pace (mm/s, >= 0).

        Raises
        ------
        UwlInputError
            If the pace is negative or the goal's first peak lies off the map; the plant is
            left as it was.
        """
        if not np.isfinite(person_speed_mm_s) or person_speed_mm_s < 0:
            raise UwlInputError(f"person_speed_mm_s must be >= 0, got {person_speed_mm_s!r}")
        preference.goal.check_map(self.state_low, self.state_high)
        self.preference = preference
        self.person_speed_mm_s = float(person_speed_mm_s)

    @property
    def drift(self) -> FloatArray:
        """The person's walk over one step, seen in their frame: ``(-v_h dt, 0)`` (mm)."""
        return np.array([-self.person_speed_mm_s * self.dt, 0.0])

    def g(self, y: FloatArray, x: FloatArray) -> FloatArray:
        """``p[k+1] - p[k] = y - (v_h dt, 0)``.

        Parameters
        ----------
        y
            The robot's own displacement (mm).
        x
            The position (mm); unused.

        Returns
        -------
        FloatArray
            The change of ``p``.
        """
        return np.asarray(y, dtype=np.float64) + self.drift

    def h(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        """``h(p, dp) = dp + (v_h dt, 0)``.

        Parameters
        ----------
        x
            The position (mm).
        dx
            The wanted change of ``p`` (mm).

        Returns
        -------
        FloatArray
            The robot's own displacement that makes it.
        """
        return np.asarray(dx, dtype=np.float64) - self.drift

    def reward(self, x: FloatArray) -> float:
        """The preference's reward at ``x``.

        Parameters
        ----------
        x
            The position (mm).

        Returns
        -------
        float
            The reward in [0, 1].
        """
        return float(self.preference.reward(np.asarray(x, dtype=np.float64)))

    def passed(self, x: FloatArray) -> bool:
        """Whether ``x`` is on the far side, ``x <= far_mm``.

        Parameters
        ----------
        x
            The position (mm).

        Returns
        -------
        bool
            Whether the robot has passed the person.
        """
        return bool(x[0] <= self.far_mm)

    def sample_meeting(self, rng: np.random.Generator) -> FloatArray:
        """Where the robot meets a person: 8 to 10 m ahead, within 0.5 m of their line.

        Parameters
        ----------
        rng
            The generator.

        Returns
        -------
        FloatArray
            The start (mm).
        """
        return np.array([rng.uniform(8000.0, 10000.0), rng.uniform(-500.0, 500.0)])

    def __repr__(self) -> str:
        return (f"PassingPlant(preference={self.preference.name!r}, "
                f"person_speed_mm_s={self.person_speed_mm_s:g})")
