"""Walks: the thesis's protocol for running a controller on a plant (5.4.1, 6.1.2).

A walk is a fixed number of steps from a start state; the controller keeps learning
throughout and is never reset between walks. This module is the one walk loop
(:func:`run_walk`, :func:`run_walks`), the one success rule (:func:`held_top`) and the one
start draw (:func:`draw_start`, :func:`draw_starts`) of the library; what differs between
protocols is a hook:

- the start draw: the first ``slope_starts`` walks start on the reward slope, so that
  early steps meet feedback; later ones start anywhere in the allowed region;
- success: the plant holds the top reward step for the walk's last ``hold`` steps;
- a fall ends a walk early: the plant's ``failed(x)`` (a fallen pole); a walk that fell
  never succeeds;
- ``goal_stop``: Ch. 4's goal detector; once at the top step, the rest of the walk stands
  still and nothing is learnt;
- ``on_step``: called after every step (a trace, a person's judgement); it may end the walk;
- ``stop``: ends a run of walks early (at competence, say).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any, NamedTuple

import numpy as np

from uwl.checks import FloatArray
from uwl.controller import Controller
from uwl.errors import UwlInputError
from uwl.measurements import Record, StepMeasurement
from uwl.plant import Plant, StartKind
from uwl.teacher import Teacher


@dataclass(frozen=True)
class WalkProtocol:
    """How many walks, how long, where they start and what counts as success.

    The lab's protocols and the comparison build their budgets on it, so that these four
    numbers are validated in one place.
    """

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


# -- the start draw and the success rule -----------------------------------------------------
def draw_start(plant: Plant, rng: np.random.Generator, index: int, slope_starts: int
               ) -> FloatArray:
    """The start of walk ``index`` (counted from 0): on the reward slope for the first
    ``slope_starts`` walks (5.4.1), anywhere in the allowed region after them.

    Parameters
    ----------
    plant
        The plant, whose ``sample_start`` draws the state.
    rng
        The generator the starts are drawn from, in walk order.
    index
        The walk's place in the run, from 0.
    slope_starts
        How many walks start on the slope.

    Returns
    -------
    FloatArray
        The start state.
    """
    where: StartKind = "slope" if index < slope_starts else "any"
    return plant.sample_start(rng, where)


def draw_starts(plant: Plant, walks: int, slope_starts: int, seed: int) -> list[FloatArray]:
    """The starts of a run of ``walks`` walks, drawn from ``np.random.default_rng(seed)``.

    Every method of a comparison, and :func:`run_walks`, start walk ``k`` of a seed here.

    Parameters
    ----------
    plant
        The plant.
    walks
        How many starts.
    slope_starts
        How many of the first walks start on the reward slope.
    seed
        The seed of the starts' generator.

    Returns
    -------
    list of FloatArray
        One start per walk, in order.
    """
    rng = np.random.default_rng(seed)
    return [draw_start(plant, rng, i, slope_starts) for i in range(walks)]


def held_top(rewards: Sequence[float] | FloatArray, top: float, hold: int,
             failed: bool = False) -> bool:
    """The success rule: the walk held the top reward step for its last ``hold`` steps.

    Parameters
    ----------
    rewards
        The reward of the state after each step of the walk, in order.
    top
        The top reward step.
    hold
        How many last steps must be at the top.
    failed
        Whether a fall ended the walk; a walk that fell never succeeds.

    Returns
    -------
    bool
        Whether the walk succeeded.
    """
    last = np.asarray(rewards[-hold:], dtype=np.float64)
    return not failed and len(rewards) >= hold and bool(np.all(last >= top))


# -- one walk -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class WalkResult:
    """One walk's outcome, as ``results.json`` reports it.

    Parameters
    ----------
    index
        The walk's number in its run (from 1).
    start, end
        The first and the last state.
    success
        Whether the walk ended holding the top reward step (:func:`held_top`).
    steps_to_top
        The step at which the top step was first reached (0: the start was there), or
        ``None``.
    final_reward
        The reward of the last state.
    hit_wall
        Whether the region's edge stopped any step.
    steps
        The steps the walk took: all of them unless a fall or ``on_step`` ended it.
    regret
        ``sum_k (r_top - r(x[k+1]))`` over the walk's steps.
    failed
        Whether a fall (the plant's ``failed``) ended the walk.
    reached
        Whether the plant's ``succeeded`` ended the walk, a success.
    """

    index: int
    start: tuple[float, ...]
    end: tuple[float, ...]
    success: bool
    steps_to_top: int | None
    final_reward: float
    hit_wall: bool
    steps: int
    regret: float
    failed: bool = False
    reached: bool = False

    def to_json(self, unit: str = "") -> dict[str, Any]:
        """The walk as JSON values.

        Parameters
        ----------
        unit
            Suffixes the start and end keys (``"_mm"``).

        Returns
        -------
        dict
            index, start, end, success, steps_to_top, final_reward and hit_wall.
        """
        d = asdict(self)
        d[f"start{unit}"] = [round(v, 6) for v in d.pop("start")]
        d[f"end{unit}"] = [round(v, 6) for v in d.pop("end")]
        d["final_reward"] = round(d["final_reward"], 6)
        order = ["index", f"start{unit}", f"end{unit}", "success", "steps_to_top",
                 "final_reward", "hit_wall"]
        return {k: d[k] for k in order}


class Step(NamedTuple):
    """One step of a walk, as :func:`run_walk` hands it to ``on_step``."""

    t: int
    """The step's number in the walk, from 0."""
    x: FloatArray
    """The state before the step."""
    y: FloatArray
    """The control applied."""
    x_next: FloatArray
    """The state after it."""
    reward: float
    """``r(x_next)``."""
    hit_wall: bool
    """Whether the region's edge stopped the step."""
    measured: object
    """What the controller's ``observe`` returned."""


StepHook = Callable[[Step], bool | None]
"""Called after every step; a true answer ends the walk there."""


def run_walk(controller: Controller, plant: Plant, teacher: Teacher, start: FloatArray,
             steps: int, index: int = 1, hold: int = 20, record: Record | None = None,
             goal_stop: bool = False, on_step: StepHook | None = None) -> WalkResult:
    """Drive one walk of ``steps`` steps from ``start``, learning at every step.

    Each step: ``y = act(x)``, the plant's step, the teacher's ΔR, ``observe``, then the
    reward of the new state. A fall (``plant.failed``), a success (``plant.succeeded``)
    or ``on_step`` ends the walk early.

    Parameters
    ----------
    controller
        What acts and learns: a :class:`~uwl.learner.Learner`, a baseline, any
        :class:`~uwl.controller.Controller`.
    plant
        The plant.
    teacher
        Gives ΔR; told ``begin_walk`` first.
    start
        The start state.
    steps
        The walk's length.
    index
        The walk's number, for the record and the result.
    hold
        Success: the top step held for the last ``hold`` steps.
    record
        Collects every step's measurements (the controller's ``observe`` must return a
        :class:`~uwl.measurements.StepMeasurement`, as the learner's does).
    goal_stop
        Ch. 4's goal detector: once at the top step, the remaining steps stand still, and
        nothing acts or learns.
    on_step
        Called after every step taken with its :class:`Step`; a true answer ends the walk.

    Returns
    -------
    WalkResult
        The walk's outcome.
    """
    if steps < 1 or not 1 <= hold <= steps:
        raise UwlInputError(f"a walk needs steps >= 1 and hold in [1, steps], got steps={steps}, "
                            f"hold={hold}")
    teacher.begin_walk()
    begin = getattr(controller, "begin_walk", None)  # optional: a learner's new episode
    if begin is not None:
        begin()
    x = np.asarray(start, dtype=np.float64)
    top = plant.reward_top
    rewards: list[float] = []
    steps_to_top = 0 if plant.reward(x) >= top else None
    any_wall = failed = reached = False
    for t in range(steps):
        if goal_stop and steps_to_top is not None:  # at the goal: stand still
            rewards.append(plant.reward(x))
            continue
        y = controller.act(x)
        x_next, wall = plant.step(x, y)
        measured = controller.observe(x, y, x_next, teacher.feedback(x, x_next))
        r = plant.reward(x_next)
        rewards.append(r)
        if steps_to_top is None and r >= top:
            steps_to_top = t + 1
        any_wall = any_wall or wall
        if record is not None:
            if not isinstance(measured, StepMeasurement):
                raise UwlInputError(f"a record needs observe to return a StepMeasurement, "
                                    f"got {type(measured).__name__}")
            record.append(index, x, x_next, r, wall, measured)
        failed = plant.failed(x_next)
        reached = not failed and plant.succeeded(x_next)
        ended = on_step is not None and on_step(Step(t, x, y, x_next, r, wall, measured))
        x = x_next
        if failed or reached or ended:
            break
    return WalkResult(index, tuple(float(v) for v in start), tuple(float(v) for v in x),
                      reached or held_top(rewards, top, hold, failed), steps_to_top,
                      float(rewards[-1]), any_wall, len(rewards),
                      float(np.sum(top - np.asarray(rewards))), failed, reached)


# -- a run of walks -----------------------------------------------------------------------------
def run_walks(controller: Controller, plant: Plant, teacher: Teacher, protocol: WalkProtocol,
              seed: int = 0, record: Record | None = None, first_index: int = 1,
              on_walk: Callable[[WalkResult], None] | None = None, goal_stop: bool = False,
              on_step: StepHook | None = None,
              stop: Callable[[list[WalkResult]], bool] | None = None) -> list[WalkResult]:
    """Run a protocol's walks from the starts :func:`draw_starts` draws for ``seed``.

    Parameters
    ----------
    controller
        What acts and learns; never reset between walks.
    plant
        The plant.
    teacher
        Gives ΔR.
    protocol
        The walks, their length, their starts and the success rule.
    seed
        The seed of the starts.
    record
        Collects every step's measurements (see :func:`run_walk`).
    first_index
        The number of the first walk.
    on_walk
        Called after each walk (a progress bar, say).
    goal_stop
        Ch. 4's goal detector, for every walk (see :func:`run_walk`).
    on_step
        Called after every step of every walk (see :func:`run_walk`).
    stop
        Called with the walks so far after each walk; a true answer ends the run (at
        competence, say).

    Returns
    -------
    list of WalkResult
        The walks run, in order.
    """
    results: list[WalkResult] = []
    starts = draw_starts(plant, protocol.walks, protocol.slope_starts, seed)
    for i, start in enumerate(starts):
        result = run_walk(controller, plant, teacher, start, protocol.steps, first_index + i,
                          protocol.hold, record, goal_stop, on_step)
        results.append(result)
        if on_walk is not None:
            on_walk(result)
        if stop is not None and stop(results):
            break
    return results


def success_rate(results: list[WalkResult], first: int = 1) -> float:
    """The share of successful walks among those with index >= ``first``.

    Parameters
    ----------
    results
        The walks.
    first
        The lowest walk number counted.

    Returns
    -------
    float
        The share, NaN when no walk is counted.
    """
    chosen = [r for r in results if r.index >= first]
    return float(np.mean([r.success for r in chosen])) if chosen else float("nan")
