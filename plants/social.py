"""Social positioning: a robot that learns where a person wants to be followed (Ch. 3, 5, 6).

State
    ``x = p``, the robot's position in the human frame (mm): the person at the origin,
    facing +x, so +y is their left. The map is ``±1500 mm`` on both axes (3.1).
Control
    ``y``, the displacement asked for in one time step (mm), at most ``K`` per axis.
    ``K = 500 mm/s`` (5.3.2, "a safe robot speed") and the time step is ``dt = 1 s``, so the
    limit is 500 mm per step: the thesis gives no step, but calls a 5 mm oscillation "1% of
    the output limit", which fixes the limit at 500 mm per step.
Dynamics
    Ideal kinematics, ``p[k+1] = p[k] + y[k]`` (5-5): the robot does what it is told. At the
    edge of the allowed region the robot stops at the wall; at a wall inside the map (the
    corridor's midline) it stops ``WALL_CLEARANCE_MM`` short of it.
Reward
    A :class:`~plants.preference.Preference`, quantised into reward steps.
Inverse model
    ``h(x, dx) = dx`` (8.2.1): the control that moves the robot by ``dx`` is ``dx``.
Parameters
    ``preference``, ``limit_mm`` (K per step), ``map_mm`` (half-width of the map),
    ``dt`` (seconds per step, for converting speeds). Every peak's centre must lie on the
    map, and at least one inside the allowed region.
Source in the thesis
    Chapters 3.1 and 5.2; equations 5-5, 5-6, 5-7 and 8.2.1.
"""

from __future__ import annotations

import numpy as np

from plants.preference import Preference, load_preference
from uwl.checks import FloatArray
from uwl.errors import UwlInputError
from uwl.plant import Plant, StateMark

SPEED_LIMIT_MM_S = 500.0
TIME_STEP_S = 1.0
MAP_HALF_WIDTH_MM = 1500.0
MEMORY_RESOLUTION = 60  # 60 x 60 cells of 50 mm (5.2)
WALL_CLEARANCE_MM = 1.0
"""How far short of a wall inside the map the robot stops (not in the thesis)."""


class SocialPositioning(Plant):
    """The social positioning plant with ideal kinematics.

    Parameters
    ----------
    preference
        The person's reward surface, or the name or TOML path of one.
    limit_mm
        K, the most the robot moves along each axis in one step (mm).
    map_mm
        Half-width of the square map (mm).
    dt
        The time step (s); ``limit_mm / dt`` is the speed limit.

    Raises
    ------
    UwlInputError
        If a peak's centre lies off the map, the region leaves no room on it, or no peak's
        centre lies in the region; the message names the preference's file and the peak.
    """

    memory_resolution = MEMORY_RESOLUTION
    # the human frame: the person at the origin facing +x, so +y is their left (3.1)
    state_labels = ("ahead of the person (mm)", "left of the person (mm)")
    state_marks = (StateMark("person, facing +x", (0.0, 0.0), marker=">"),)
    control_unit = "mm"  # the displacement asked for in one step

    def __init__(self, preference: Preference | str = "one-peak",
                 limit_mm: float = SPEED_LIMIT_MM_S * TIME_STEP_S,
                 map_mm: float = MAP_HALF_WIDTH_MM, dt: float = TIME_STEP_S):
        pref = load_preference(preference) if isinstance(preference, str) else preference
        super().__init__([-map_mm, -map_mm], [map_mm, map_mm], [limit_mm, limit_mm])
        # a peak or region off the map would otherwise surface as a failed search for a
        # start on the reward slope, after seconds of sampling
        lo, hi = pref.check_map(self.state_low, self.state_high)
        self.preference = pref
        self.dt = float(dt)
        # A wall inside the map stops the robot just short of it, so that the robot at the
        # wall lies in a memory cell of its own region: on a wall along a cell edge (the
        # corridor's y = 0) it would otherwise share the other region's cell, and targets.
        inner_lo, inner_hi = lo > self.state_low, hi < self.state_high
        self._region = (np.where(inner_lo, lo + WALL_CLEARANCE_MM, lo),
                        np.where(inner_hi, hi - WALL_CLEARANCE_MM, hi))

    def g(self, y: FloatArray, x: FloatArray) -> FloatArray:
        """p[k+1] - p[k] = y (5-5).

        Parameters
        ----------
        y
            The control, the displacement asked for (mm).
        x
            The position (mm); ideal kinematics do not depend on it.

        Returns
        -------
        FloatArray
            The displacement, a copy of ``y``.
        """
        return np.asarray(y, dtype=np.float64).copy()

    def h(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        """h(p, dp) = dp (8.2.1).

        Parameters
        ----------
        x
            The position (mm).
        dx
            The wanted displacement (mm).

        Returns
        -------
        FloatArray
            The control that makes it, a copy of ``dx``.
        """
        return np.asarray(dx, dtype=np.float64).copy()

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

        Raises
        ------
        UwlInputError
            If ``x`` is not a position the preference can be evaluated at (so far off
            the map that its distances overflow, or not two numbers).
        """
        try:
            return float(self.preference.reward(x))
        except (OverflowError, TypeError, ValueError, IndexError) as exc:
            raise UwlInputError(f"no reward at position {x!r}: {exc}") from exc

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """The preference's region within the map."""
        return self._region

    def __repr__(self) -> str:
        return f"SocialPositioning(preference={self.preference.name!r})"
