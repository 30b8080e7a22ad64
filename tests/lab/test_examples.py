"""Tests for the scripts in ``examples/``: each runs as a user would run it, at a tiny budget."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NUMBER = r"[+-]?\d+\.\d+"
WALK_ROW = re.compile(rf"^\s*(\d+)\s+({NUMBER})\s+({NUMBER})\s+->\s+({NUMBER})\s+({NUMBER})"
                      rf"\s+({NUMBER})\s+({NUMBER})\s+(\d+)/(\d+)$")
FORCE_ROW = re.compile(rf"^\s+p = ({NUMBER}) m, v = ({NUMBER}) m/s:\s+F = ({NUMBER})$")
TOTALS = re.compile(r"steps at top: learner (\d+), no force (\d+)$")


def _run(script: str, *args: str) -> str:
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True,
                          text=True, timeout=120, cwd=EXAMPLES.parent, check=False)
    assert done.returncode == 0, f"{script} exited {done.returncode}:\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="module")
def point_mass_output() -> str:
    return _run("point_mass.py", "--seed", "3", "--walks", "2", "--steps", "15")


def test_point_mass_checks_the_plant(point_mass_output: str) -> None:
    first = point_mass_output.splitlines()[0]
    assert first.startswith("check_plant: ok=True, max inverse error ")
    assert float(first.rsplit(" ", 1)[1]) < 1e-9


def test_point_mass_prints_one_row_per_walk(point_mass_output: str) -> None:
    rows = [WALK_ROW.match(line) for line in point_mass_output.splitlines()]
    found = [m for m in rows if m is not None]
    assert [int(m[1]) for m in found] == [1, 2]
    for m in found:
        p, v = float(m[4]), float(m[5])
        assert -1.0 <= p <= 1.0 and -1.0 <= v <= 1.0  # the end state lies in the box
        assert 0.0 <= float(m[7]) <= 1.0              # the reward
        assert 0 <= int(m[8]) <= int(m[9]) == 15      # steps at the top, of 15


def test_point_mass_prints_the_learnt_force(point_mass_output: str) -> None:
    assert "learnt force F (N) after 30 steps" in point_mass_output
    forces = [FORCE_ROW.match(line) for line in point_mass_output.splitlines()]
    values = [float(m[3]) for m in forces if m is not None]
    assert len(values) == 5
    assert all(abs(f) <= 5.0 for f in values)  # within the force limit


def test_point_mass_is_reproducible(point_mass_output: str) -> None:
    again = _run("point_mass.py", "--seed", "3", "--walks", "2", "--steps", "15")
    assert again == point_mass_output


def test_point_mass_learns_at_its_default_budget() -> None:
    """Each of the last walks spends more than twice the first walk's steps at the top reward
    step, far more than no force does, and the learnt force pushes the mass towards the set
    point."""
    output = _run("point_mass.py")
    lines = output.splitlines()
    at_top = [int(m[8]) for m in map(WALK_ROW.match, lines) if m is not None]
    assert len(at_top) == 8
    assert all(t > 2 * at_top[0] for t in at_top[4:]) and sum(at_top[4:]) > 4 * 100
    totals = next(m for m in map(TOTALS.search, lines) if m is not None)
    assert int(totals[1]) > int(totals[2]) + 500
    force = {(float(m[1]), float(m[2])): float(m[3])
             for m in map(FORCE_ROW.match, lines) if m is not None}
    assert force[(-0.5, 0.0)] > 0.0 > force[(0.5, 0.0)]  # back towards p* = 0
    assert force[(0.0, 0.5)] < 0.0 < force[(0.0, -0.5)]  # against the velocity
