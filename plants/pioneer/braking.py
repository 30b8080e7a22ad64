"""How far the gap to a person can close while the robot brakes: the emergency stop's
distance.

Not in the thesis. A robot that follows a walking person closes on them at nearly their
own pace; if the person stops, or turns towards the robot, the gap closes at the robot's
whole speed, and a robot that judged the gap by the relative speed alone (the person
keeps their pace) brakes too late. The distance here is that of a following vehicle's
safe gap (Shalev-Shwartz et al., 2017, *On a formal model of safe and scalable
self-driving cars*, the longitudinal safe distance): the robot keeps its speed for the
lag, then brakes at ``decel``; the person, moving away along the line between them,
brakes at ``person_decel``; the largest closure of the gap over time is what the stop
must have in hand. Along the line, a person's speed away falls as fast by a turn as by a
stop: at 1.3 m/s, a corner turned at π/2 rad/s takes up to 2 m/s² off it.
"""

from __future__ import annotations

import itertools
import math

from uwl.errors import UwlInputError


def _robot_travel(t: float, toward: float, decel: float, lag_s: float) -> float:
    """The robot's travel towards the person by time ``t`` (mm)."""
    if t <= lag_s:
        return toward * t
    stop = toward / decel
    b = min(t - lag_s, stop)
    return toward * lag_s + toward * b - 0.5 * decel * b * b


def _person_travel(t: float, away: float, person_decel: float) -> float:
    """The person's travel away from the robot by time ``t`` (mm)."""
    if away <= 0 or person_decel == 0:
        return away * t  # a person walking at the robot is taken to keep coming
    if math.isinf(person_decel):
        return 0.0
    b = min(t, away / person_decel)
    return away * b - 0.5 * person_decel * b * b


def closure_mm(toward: float, away: float, decel: float, person_decel: float,
               lag_s: float) -> float:
    """The most the gap closes before the robot, braking now, is at rest (mm).

    The robot keeps ``toward`` for ``lag_s``, then brakes at ``decel`` to rest; the
    person, moving away at ``away``, brakes at ``person_decel`` to rest (``0``: keeps
    their pace; ``inf``: is at rest at once). A person walking at the robot
    (``away < 0``) is taken to keep coming until the robot is at rest; a stop cannot keep
    a gap that they close after it.

    Parameters
    ----------
    toward
        The robot's speed towards the person, along the line between them (mm/s); at
        most 0 the robot is not closing and the closure is 0.
    away
        The person's speed away from the robot along that line (mm/s); negative when
        they come towards it.
    decel
        The robot's braking deceleration (mm/s²), > 0.
    person_decel
        The deceleration the person may brake with along the line (mm/s²), >= 0 or inf.
    lag_s
        The time before the robot's brake acts (s), >= 0.

    Returns
    -------
    float
        ``max_t [robot's travel(t) - person's travel(t)]`` over the robot's braking, at
        least 0. With ``person_decel = 0`` and ``c = toward - away > 0`` it is
        ``c lag_s + c² / (2 decel)``, the relative speed's braking distance.

    Raises
    ------
    UwlInputError
        If a speed is not finite or a deceleration or the lag is out of range.
    """
    if not (math.isfinite(toward) and math.isfinite(away)):
        raise UwlInputError(f"toward and away must be finite speeds, got {toward!r}, {away!r}")
    if not (decel > 0 and math.isfinite(decel) and person_decel >= 0 and lag_s >= 0):
        raise UwlInputError(f"decel > 0, person_decel >= 0 and lag_s >= 0 are needed, got "
                            f"{decel!r}, {person_decel!r}, {lag_s!r}")
    if toward <= 0:
        return 0.0
    end = lag_s + toward / decel
    # both speeds are linear between these times, so the closure's largest value is at one
    # of them or where the two speeds cross
    times = {0.0, lag_s, end}
    if away > 0 and 0 < person_decel < math.inf:
        times.add(min(away / person_decel, end))
    cuts = sorted(times)
    for a, b in itertools.pairwise(cuts):
        ga = _speed_gap(a, toward, away, decel, person_decel, lag_s)
        gb = _speed_gap(b, toward, away, decel, person_decel, lag_s)
        if ga > 0 > gb:
            times.add(a + ga / (ga - gb) * (b - a))
    return max(0.0, max(_robot_travel(t, toward, decel, lag_s)
                        - _person_travel(t, away, person_decel) for t in times))


def _speed_gap(t: float, toward: float, away: float, decel: float, person_decel: float,
               lag_s: float) -> float:
    """The robot's speed towards the person less the person's away, at time ``t``."""
    v_r = toward if t <= lag_s else max(toward - decel * (t - lag_s), 0.0)
    if away <= 0 or person_decel == 0:
        v_p = away
    elif math.isinf(person_decel):
        v_p = 0.0
    else:
        v_p = max(away - person_decel * t, 0.0)
    return v_r - v_p
