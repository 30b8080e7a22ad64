"""Walks: the thesis's protocol for running a learner on a plant (5.4.1, 6.1.2).

A walk is a fixed number of steps from a start state; the learner keeps learning
throughout and is never reset between walks. The first walks may start on the reward
slope, so that early steps meet feedback; later ones start anywhere in the allowed region.
A walk succeeds when the plant holds the top reward step for its last ``hold`` steps.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from uwl.checks import FloatArray
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.measurements import Record
from uwl.plant import Plant, StartKind
from uwl.teacher import Teacher


@dataclass(frozen=True)
class WalkProtocol:
    """How many walks, how long, where they start and what counts as success."""

    walks: int = 40
    """Walks in the run."""
    steps: int = 400
    """Steps per walk, whatever happens (5.4.1)."""
    slope_starts: int = 3
    """The first walks that start on the reward slope (5.4.1: 3); the rest start anywhere."""
    hold: int = 20
    """Success: the top reward step is held for the last ``hold`` steps."""

    def __post_init__(self) -> None:
        for name in ("walks", "steps"):
            if getattr(self, name) < 1:
                raise UwlInputError(f"{name} must be at least 1, got {getattr(self, name)}")
        if self.slope_starts < 0:
            raise UwlInputError(f"slope_starts must be >= 0, got {self.slope_starts}")
        if not 1 <= self.hold <= self.steps:
            raise UwlInputError(f"hold must be in [1, steps={self.steps}], got {self.hold}")


@dataclass(frozen=True)
class WalkResult:
    """One walk's outcome, as ``results.json`` reports it."""

    index: int
    start: tuple[float, ...]
    end: tuple[float, ...]
    success: bool
    steps_to_top: int | None
    final_reward: float
    hit_wall: bool

    def to_json(self, unit: str = "") -> dict[str, Any]:
        """The walk as JSON values; ``unit`` suffixes the start and end keys (``_mm``)."""
        d = asdict(self)
        d[f"start{unit}"] = [round(v, 6) for v in d.pop("start")]
        d[f"end{unit}"] = [round(v, 6) for v in d.pop("end")]
        d["final_reward"] = round(d["final_reward"], 6)
        order = ["index", f"start{unit}", f"end{unit}", "success", "steps_to_top",
                 "final_reward", "hit_wall"]
        return {k: d[k] for k in order}


def run_walk(learner: Learner, plant: Plant, teacher: Teacher, start: FloatArray, steps: int,
             index: int = 1, hold: int = 20, record: Record | None = None) -> WalkResult:
    """Drive one walk of ``steps`` steps from ``start``, learning at every step."""
    if steps < 1 or not 1 <= hold <= steps:
        raise UwlInputError(f"a walk needs steps >= 1 and hold in [1, steps], got steps={steps}, "
                            f"hold={hold}")
    teacher.begin_walk()
    x = np.asarray(start, dtype=np.float64)
    top = plant.reward_top
    rewards = np.empty(steps)
    steps_to_top = 0 if plant.reward(x) >= top else None
    any_wall = False
    for t in range(steps):
        y = learner.act(x)
        x_next, wall = plant.step(x, y)
        dR = teacher.feedback(x, x_next)
        measured = learner.observe(x, y, x_next, dR)
        r = plant.reward(x_next)
        rewards[t] = r
        if steps_to_top is None and r >= top:
            steps_to_top = t + 1
        any_wall = any_wall or wall
        if record is not None:
            record.append(index, x, x_next, r, wall, measured)
        x = x_next
    success = bool(np.all(rewards[-hold:] >= top))
    return WalkResult(index, tuple(float(v) for v in start), tuple(float(v) for v in x), success,
                      steps_to_top, float(rewards[-1]), any_wall)


def run_walks(learner: Learner, plant: Plant, teacher: Teacher, protocol: WalkProtocol,
              seed: int = 0, record: Record | None = None, first_index: int = 1,
              on_walk: Callable[[WalkResult], None] | None = None) -> list[WalkResult]:
    """Run a protocol's walks; start states are drawn from ``seed``.

    ``on_walk`` is called after each walk (a progress bar, say).
    """
    rng = np.random.default_rng(seed)
    results = []
    for i in range(protocol.walks):
        where: StartKind = "slope" if i < protocol.slope_starts else "any"
        start = plant.sample_start(rng, where)
        result = run_walk(learner, plant, teacher, start, protocol.steps, first_index + i,
                          protocol.hold, record)
        results.append(result)
        if on_walk is not None:
            on_walk(result)
    return results


def success_rate(results: list[WalkResult], first: int = 1) -> float:
    """The share of successful walks among those with index >= ``first``."""
    chosen = [r for r in results if r.index >= first]
    return float(np.mean([r.success for r in chosen])) if chosen else float("nan")
