"""Social-navigation measures of a robot run, from its tick trace and the taught position.

As the social-navigation benchmarks define them (HuNavSim, SEAN, Follow-Bench), on the
*true* positions:

- distance error: ``|p_true - p*|`` (mm) per tick, ``p*`` the taught position;
- bearing error: the angle at the person between ``p_true`` and ``p*`` (rad);
- zones (Hall's proxemics as the benchmarks use them) on the distance between the bodies,
  ``|p_true|`` less the robot's and the person's radii: intimate ``< 0.45 m``, personal
  ``0.45-1.2 m``, social ``1.2-3.6 m``, public beyond; the share of ticks in each;
- the smallest distance between the bodies, and collisions: the times the bodies come
  into contact (a tick at distance ``<= 0`` after one apart), each with the speed at which
  the bodies closed over the tick before it (the fall of ``|p_true|`` per second, the
  same in any frame): how hard they met;
- time not moving: the share of ticks the robot moves slower than ``still_mm_s = 10`` mm/s;
- path irregularity: the robot's total turning per metre travelled (rad/m), the
  benchmarks' "path irregularity" normalised by length (our reading of it);
- jerk: the mean size of the third difference of the robot's global position (mm/s³);
- with the person's poses, **who closed the gap**: each contact, and each entry into the
  intimate and the personal zone, is the robot's (the robot on the person) when over the
  tick before it the robot moved towards the person faster than ``still_mm_s`` and at
  least as fast as the person moved towards the robot, else the person's (the person on
  the robot), as SEANavBench counts violations both ways;
- the following distance: the mean distance between the centres, against the person's
  preferred one, ``|p*|``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from plants.pioneer.spec import BODY_RADIUS_MM, PERSON_RADIUS_MM
from uwl.errors import UwlInputError

ZONES_MM = (("intimate", 0.0, 450.0), ("personal", 450.0, 1200.0),
            ("social", 1200.0, 3600.0), ("public", 3600.0, math.inf))
"""The proxemic zones on the distance between bodies (mm)."""


@dataclass(frozen=True)
class RunMetrics:
    """The measures of one run (see the module)."""

    distance_error_mm: float
    """The mean ``|p_true - p*|`` (mm)."""
    final_distance_error_mm: float
    """``|p_true - p*|`` at the last tick (mm)."""
    bearing_error_rad: float
    """The mean absolute bearing error (rad)."""
    zones: dict[str, float]
    """The share of ticks in each proxemic zone."""
    min_distance_mm: float
    """The smallest distance between the bodies (mm)."""
    collisions: int
    """The times the bodies came into contact."""
    contact_speeds_mm_s: tuple[float, ...]
    """Per contact after the first tick, the speed at which the bodies closed over the
    tick before it (mm/s)."""
    still_share: float
    """The share of ticks the robot did not move."""
    path_irregularity_rad_m: float
    """Total turning per metre travelled (rad/m); 0 for a run that did not move."""
    jerk_mm_s3: float
    """The mean size of the robot's jerk (mm/s³)."""
    following_distance_mm: float = math.nan
    """The mean distance between the centres, ``|p_true|`` (mm)."""
    preferred_distance_mm: float = math.nan
    """The person's preferred one, ``|p*|`` (mm)."""
    robot_contacts: int | None = None
    """The contacts the robot caused (see the module); ``None`` without the person's poses."""
    person_contacts: int | None = None
    """The contacts the person caused, walking into the robot."""
    entries: dict[str, dict[str, int]] | None = None
    """Per zone (``intimate``, ``personal``), the entries into it by ``robot`` and by
    ``person``."""

    def to_dict(self) -> dict[str, Any]:
        """The measures as plain numbers, for JSON.

        Returns
        -------
        dict
            Every field.
        """
        return asdict(self)


def _closers(robot_xy: np.ndarray, person_xy: np.ndarray, onsets: np.ndarray,
             tick_s: float, still_mm_s: float) -> tuple[int, int]:
    """``(robot's, person's)``: who closed the gap over the tick before each onset."""
    mine = theirs = 0
    for k in onsets:
        if k < 1:
            theirs += 1  # from the start: placed so, no one moved
            continue
        line = person_xy[k - 1] - robot_xy[k - 1]
        size = float(np.hypot(*line))
        if size == 0.0:
            mine += 1
            continue
        u = line / size
        robot_toward = float((robot_xy[k] - robot_xy[k - 1]) @ u) / tick_s
        person_toward = float(-(person_xy[k] - person_xy[k - 1]) @ u) / tick_s
        if robot_toward > still_mm_s and robot_toward >= person_toward:
            mine += 1
        else:
            theirs += 1
    return mine, theirs


def measure(robot: ArrayLike, p_true: ArrayLike, goal: ArrayLike, tick_s: float = 0.1,
            still_mm_s: float = 10.0, person: ArrayLike | None = None) -> RunMetrics:
    """The measures of a run.

    Parameters
    ----------
    robot
        The robot's global poses, one row ``(x, y, θ)`` per tick (mm, rad).
    p_true
        The robot's true positions in the person's frame, one row per tick (mm).
    goal
        The taught position ``p*`` (mm).
    tick_s
        The time between ticks (s).
    still_mm_s
        Slower than this the robot counts as not moving (mm/s).
    person
        The person's global poses, one row ``(x, y, θ)`` per tick: with them the contacts
        and the zones' entries are split by who closed the gap; ``None``: not split.

    Returns
    -------
    RunMetrics
        The measures.

    Raises
    ------
    UwlInputError
        If the arrays are empty or of the wrong shapes.
    """
    poses = np.asarray(robot, dtype=np.float64)
    p = np.asarray(p_true, dtype=np.float64)
    g = np.asarray(goal, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 3 or len(poses) < 1 or p.shape != (len(poses), 2):
        raise UwlInputError(f"robot must be (T, 3) and p_true (T, 2) with T >= 1, got "
                            f"{poses.shape} and {p.shape}")
    if g.shape != (2,):
        raise UwlInputError(f"goal must be a 2-vector, got shape {g.shape}")
    err = np.linalg.norm(p - g, axis=1)
    bearing = np.arctan2(p[:, 1], p[:, 0]) - math.atan2(g[1], g[0])
    bearing = np.abs((bearing + np.pi) % (2 * np.pi) - np.pi)
    gap = np.linalg.norm(p, axis=1) - BODY_RADIUS_MM - PERSON_RADIUS_MM
    zones = {name: float(np.mean((gap >= lo) & (gap < hi))) for name, lo, hi in ZONES_MM}
    zones["intimate"] += float(np.mean(gap < 0))  # contact counts as intimate
    touching = gap <= 0
    onsets = np.flatnonzero(touching[1:] & ~touching[:-1]) + 1
    collisions = int(touching[0]) + len(onsets)
    dist = np.linalg.norm(p, axis=1)
    contact = tuple(float(v) for v in (dist[onsets - 1] - dist[onsets]) / tick_s)
    xy = poses[:, :2]
    steps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    still = float(np.mean(steps / tick_s < still_mm_s)) if len(steps) else 1.0
    length_m = float(np.sum(steps)) / 1000.0
    turn = np.abs((np.diff(poses[:, 2]) + np.pi) % (2 * np.pi) - np.pi)
    irregularity = float(np.sum(turn)) / length_m if length_m > 0 else 0.0
    jerk = (np.linalg.norm(np.diff(xy, n=3, axis=0), axis=1) / tick_s ** 3
            if len(xy) >= 4 else np.zeros(1))
    robot_contacts = person_contacts = None
    entries = None
    if person is not None:
        people = np.asarray(person, dtype=np.float64)
        if people.shape != poses.shape:
            raise UwlInputError(f"person must be shaped as robot, {poses.shape}, got "
                                f"{people.shape}")
        hxy = people[:, :2]
        starts = np.concatenate([[0] if touching[0] else [], onsets]).astype(int)
        robot_contacts, person_contacts = _closers(xy, hxy, starts, tick_s, still_mm_s)
        entries = {}
        for name, _, high in ZONES_MM[:2]:
            inside = gap < high
            into = np.flatnonzero(inside[1:] & ~inside[:-1]) + 1
            into = np.concatenate([[0] if inside[0] else [], into]).astype(int)
            r, h = _closers(xy, hxy, into, tick_s, still_mm_s)
            entries[name] = {"robot": r, "person": h}
    return RunMetrics(float(np.mean(err)), float(err[-1]), float(np.mean(bearing)), zones,
                      float(np.min(gap)), collisions, contact, still, irregularity,
                      float(np.mean(jerk)), float(np.mean(dist)), float(np.hypot(*g)),
                      robot_contacts, person_contacts, entries)
