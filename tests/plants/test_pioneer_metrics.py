"""Tests for :mod:`plants.pioneer.metrics`, with runs worked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from plants.pioneer.metrics import measure
from uwl import UwlInputError


def test_a_robot_parked_at_the_goal() -> None:
    poses = np.zeros((10, 3))
    p = np.tile([-900.0, 600.0], (10, 1))
    m = measure(poses, p, [-900.0, 600.0])
    assert m.distance_error_mm == 0.0 and m.bearing_error_rad == pytest.approx(0.0)
    # |p| = 1081.7 mm, less 450 mm of bodies: 631.7 mm, the personal zone
    assert m.zones == {"intimate": 0.0, "personal": 1.0, "social": 0.0, "public": 0.0}
    assert m.min_distance_mm == pytest.approx(math.hypot(900, 600) - 450.0)
    assert m.still_share == 1.0 and m.collisions == 0 and m.jerk_mm_s3 == 0.0
    assert m.path_irregularity_rad_m == 0.0


def test_a_straight_drive_and_a_touch() -> None:
    # 100 mm a tick straight along x: 1 m/s, no turning, no jerk
    poses = np.array([[100.0 * k, 0.0, 0.0] for k in range(11)])
    # the robot passes the person: apart, touching at ticks 4-5, apart, touching at tick 8
    d = [1000, 800, 600, 500, 400, 440, 600, 500, 300, 700, 900]
    p = np.array([[float(v), 0.0] for v in d])
    m = measure(poses, p, [800.0, 0.0])
    assert m.collisions == 2 and m.min_distance_mm == pytest.approx(-150.0)
    # |p| fell 500 -> 400 and 500 -> 300 mm over the ticks before the contacts
    assert m.contact_speeds_mm_s == pytest.approx((1000.0, 2000.0))
    assert m.still_share == 0.0 and m.jerk_mm_s3 == pytest.approx(0.0)
    assert m.path_irregularity_rad_m == 0.0
    assert m.final_distance_error_mm == pytest.approx(100.0)
    assert m.zones["intimate"] == pytest.approx(9 / 11)  # gaps under 450 mm


def test_bad_input() -> None:
    with pytest.raises(UwlInputError, match="goal"):
        measure(np.zeros((3, 3)), np.zeros((3, 2)), [1.0, 2.0, 3.0])
    with pytest.raises(UwlInputError, match="p_true"):
        measure(np.zeros((3, 3)), np.zeros((2, 2)), [1.0, 2.0])
