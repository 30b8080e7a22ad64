"""The soak: a learner run for a long time, watched for NaN, memory growth, outputs past
the limits and a time per step that creeps up.

:func:`soak` runs walk after walk on one plant, checking every control against the limits
and every number the learner is given or gives for finiteness, and every ``block`` steps
records the process's resident memory (from ``/proc/self/statm``), the mean time per step
of the block, the memory's patterns, the changes made to it so far and the guards'
refusals.

The memory's fill is judged against what it can hold: on the social plant taught by clicks
a cell takes a pattern only from a click, and a click needs a move of at most K from the
cell that changes the reward (:func:`click_cells`); cells on the flat rest of the map
farther than K from the reward slope, and cells wholly on the top step, never take one.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from uwl import ClickTeacher, Learner, LearnerConfig, Plant, RewardTeacher, Teacher, UwlInputError
from uwl.checks import FloatArray


def resident_mib() -> float:
    """The process's resident memory in MiB (Linux ``/proc/self/statm``), else NaN."""
    try:
        with open("/proc/self/statm", encoding="ascii") as fh:
            pages = int(fh.read().split()[1])
    except (OSError, ValueError, IndexError):
        return float("nan")
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def click_cells(plant: Plant, spacing: float = 10.0, move: float | None = None
                ) -> int | None:
    """The memory cells a click can ever write on a plant whose state moves by its control
    (the social plant), or ``None`` for a plant without a reward over many states at once.

    Rules 6-3 and 6-4 write a cell ``x̂`` only when a move from it raised the reward (6-3)
    or a move into it lowered it (6-4, the cell of ``x'``); either needs a state in the cell
    with a higher reward within one move, ``K`` per axis (the map's edge stops a move; a
    region's wall inside the map is not modelled). Counted on a grid of states ``spacing``
    apart, each cell's states among them.

    Parameters
    ----------
    plant
        A plant with ``preference.reward`` taking many states, ``x' = x + y``, and a memory
        grid that the spacing divides.
    spacing
        The grid's spacing, in the state's units.
    move
        The largest move per axis, if less than ``K``: the cells that clicks on moves no
        longer than the learner's can reach.

    Returns
    -------
    int or None
        The number of such cells.
    """
    preference = getattr(plant, "preference", None)
    if preference is None or plant.n != 2:
        return None
    res = int(getattr(plant, "memory_resolution", 60))
    low, high = plant.state_low, plant.state_high
    per_cell = np.rint((high - low) / res / spacing).astype(int)
    axes = [low[i] + (np.arange(res * per_cell[i]) + 0.5) * (high[i] - low[i]) /
            (res * per_cell[i]) for i in range(2)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    r = np.asarray(preference.reward(grid), dtype=np.float64)
    best = r
    for axis in range(2):  # the best reward within K: a box maximum, one axis at a time
        longest = plant.control_limit[axis] if move is None else min(
            move, plant.control_limit[axis])
        reach = int(longest / ((high[axis] - low[axis]) / r.shape[axis]))
        pad = [(0, 0), (0, 0)]
        pad[axis] = (reach, reach)
        padded = np.pad(best, pad, mode="edge")  # a move past the edge stops at it
        windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * reach + 1, axis=axis)
        best = windows.max(axis=-1)
    can = (best > r + 1e-12).reshape(res, per_cell[0], res, per_cell[1])
    return int(can.any(axis=(1, 3)).sum())


def update_log_bytes(changes: int = 10_000, seed: int = 0) -> float:
    """The bytes one :class:`uwl.memory.Update` record takes in a memory's log, measured.

    The same ``changes`` clicks (rule 6-3 on cells of a 60 x 60 grid) are written into a
    memory that logs every change and into one that logs none; the difference in the
    Python memory they hold (``tracemalloc``) over ``changes`` is one record's share.

    Parameters
    ----------
    changes
        Clicks written.
    seed
        Draws the clicks' states and moves.

    Returns
    -------
    float
        Bytes per record.
    """
    import tracemalloc

    from uwl.memory import TrainingMemory

    rng = np.random.default_rng(seed)
    states = rng.uniform(-1500.0, 1500.0, (changes, 2))
    moves = rng.uniform(-500.0, 500.0, (changes, 2))
    held = []
    for log in (None, 0):
        tracemalloc.start()
        memory = TrainingMemory([-1500.0, -1500.0], [1500.0, 1500.0], 60, 2, log=log)
        for step, (x, y) in enumerate(zip(states, moves, strict=True)):
            memory.binary_reward(step, x, y)
        held.append(tracemalloc.get_traced_memory()[0])
        tracemalloc.stop()
        del memory
    return (held[0] - held[1]) / changes


@dataclass(frozen=True)
class SoakSetup:
    """One soak: the plant, how it is taught and how long a walk is."""

    name: str
    plant: Callable[[], Plant]
    config: LearnerConfig
    teacher: Callable[[Plant], Teacher]
    walk_steps: int
    note: str = ""
    """Why the walks are as long as they are."""


ONE_PEAK_WALK = 50
"""Steps per walk of the one-peak soak: a learner reaches the top within about 10 steps of
a start and then holds it, clicked only when it steps off, so each walk adds at most the few
cells it passed. Walks of the protocols' 400 steps held 620 patterns after 1,000,000
steps, still growing; walks of 50 give eight times the starts."""


def one_peak_clicks() -> SoakSetup:
    """The one-peak preference taught by clicks (rules 6-3, 6-4), walks of
    :data:`ONE_PEAK_WALK` steps from starts uniform over the map."""
    from plants.social import SocialPositioning

    return SoakSetup("one-peak-clicks", lambda: SocialPositioning("one-peak"),
                     replace(LearnerConfig.without_hindsight(), binary_feedback=True),
                     lambda p: ClickTeacher(p.reward), ONE_PEAK_WALK,
                     f"walks of {ONE_PEAK_WALK} steps, so that the memory fills")


def cart_pole() -> SoakSetup:
    """The thesis's 3-state cart-pole taught by its reward change; a walk ends at 400
    steps or when the pole falls."""
    from plants.cart_pole import CartPole

    return SoakSetup("cart-pole", lambda: CartPole(3), LearnerConfig.without_hindsight(),
                     lambda p: RewardTeacher(p.reward), 400, "walks of 400 steps")


SETUPS: dict[str, Callable[[], SoakSetup]] = {"one-peak-clicks": one_peak_clicks,
                                               "cart-pole": cart_pole}


def soak(setup: SoakSetup, steps: int, seed: int = 0, block: int = 10_000,
         on_block: Callable[[dict[str, Any]], None] | None = None,
         on_step: Callable[[FloatArray, float], None] | None = None) -> dict[str, Any]:
    """Run ``steps`` learning steps of ``setup`` and measure them block by block.

    Parameters
    ----------
    setup
        The plant, teacher and learner.
    steps
        Steps in all (1,000,000 for the report); any whole number >= 1.
    seed
        Seeds the learner and the walks' starts.
    block
        Steps per measurement.
    on_block
        Called with each block's row (a progress bar, a log).
    on_step
        Called with each step's control and feedback.

    Returns
    -------
    dict
        ``steps`` done, ``walks``, ``non_finite`` (numbers that were not finite),
        ``past_limits`` (controls past K), ``refused`` (the guards' counts), ``errors``
        (steps refused with a UwlInputError), ``walk_steps``, ``click_cells`` (what
        :func:`click_cells` counts, or ``None``) and ``blocks``: per block the step
        reached, the resident MiB, µs per step, patterns in memory, ``changes`` (the
        memory's changes so far) and ``logged`` (those its update log holds); and
        ``learner``, the learner itself.
    """
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise UwlInputError(f"steps must be a whole number >= 1, got {steps!r}")
    plant = setup.plant()
    teacher = setup.teacher(plant)
    learner = Learner(plant, setup.config, seed=seed)
    rng = np.random.default_rng(seed)
    limit = plant.control_limit * (1 + 1e-9)
    blocks: list[dict[str, Any]] = []
    non_finite = past = errors = walks = changes = 0
    done = 0
    x = plant.sample_start(rng)
    t_walk = 0
    teacher.begin_walk()
    t0 = time.perf_counter()
    while done < steps:
        y = learner.act(x)
        if not np.all(np.isfinite(y)):
            non_finite += 1
        if np.any(np.abs(y) > limit):
            past += 1
        x_next, _ = plant.step(x, y)
        dR = teacher.feedback(x, x_next)
        if on_step is not None:
            on_step(y, dR)
        try:
            m = learner.observe(x, y, x_next, dR)
            changes += len(m.updates)
            if not (np.all(np.isfinite(m.output)) and np.isfinite(m.feedback)):
                non_finite += 1
        except UwlInputError:
            errors += 1
        done += 1
        t_walk += 1
        x = x_next
        if t_walk >= setup.walk_steps or plant.failed(x):
            walks += 1
            t_walk = 0
            teacher.begin_walk()
            x = plant.sample_start(rng)
        if done % block == 0 or done == steps:
            now = time.perf_counter()
            size = done - (blocks[-1]["step"] if blocks else 0)
            row = {"step": done, "rss_mib": resident_mib(),
                   "us_per_step": (now - t0) / size * 1e6, "patterns": len(learner.memory),
                   "changes": changes, "logged": len(learner.memory.updates)}
            blocks.append(row)
            if on_block is not None:
                on_block(row)
            t0 = time.perf_counter()
    return {"name": setup.name, "steps": done, "walks": walks, "non_finite": non_finite,
            "past_limits": past, "errors": errors, "refused": learner.refused,
            "walk_steps": setup.walk_steps, "note": setup.note,
            "click_cells": click_cells(plant), "blocks": blocks, "learner": learner}


def soak_to_file(name: str, steps: int, path: Any, seed: int = 0, block: int = 10_000
                 ) -> dict[str, Any]:
    """:func:`soak` of ``SETUPS[name]``, its result (so far) rewritten to the JSON file
    ``path`` after every block, so that a stopped soak still reports the steps it reached.

    Parameters
    ----------
    name
        A key of :data:`SETUPS`.
    steps, seed, block
        As :func:`soak`.
    path
        The JSON file.

    Returns
    -------
    dict
        What :func:`soak` returned, with ``"planned"`` steps.
    """
    import json

    from uwl.checkpoint import atomic_write_bytes

    if name not in SETUPS:
        raise UwlInputError(f"no soak {name!r}; known: {', '.join(SETUPS)}")
    rows: list[dict[str, Any]] = []

    def write(row: dict[str, Any]) -> None:
        rows.append(row)
        partial = {"name": name, "planned": steps, "steps": row["step"], "blocks": rows,
                   "finished": False}
        atomic_write_bytes(path, json.dumps(partial, indent=1).encode())

    result = soak(SETUPS[name](), steps, seed, block, on_block=write)
    del result["learner"]
    result.update(planned=steps, finished=True)
    atomic_write_bytes(path, json.dumps(result, indent=1).encode())
    return result


def clicked_moves(setup: SoakSetup, steps: int, seed: int = 0) -> dict[str, Any]:
    """How long the moves were that drew a click, over the first ``steps`` steps of
    :func:`soak` (the same walks, for the same seed), and the cells clicks on moves no
    longer can reach (:func:`click_cells`).

    Parameters
    ----------
    setup
        A soak's setup, taught by clicks.
    steps
        Steps to watch.
    seed
        As :func:`soak`.

    Returns
    -------
    dict
        ``steps``, ``clicks``, the ``median``, ``p99`` and ``longest`` clicked move (the
        largest axis of the control, in the state's units), ``patterns`` after them and
        ``click_cells`` for moves up to the longest.
    """
    sizes: list[float] = []

    def watch(y: FloatArray, dR: float) -> None:
        if dR != 0:
            sizes.append(float(np.max(np.abs(y))))

    learner = soak(setup, steps, seed, block=steps, on_step=watch)["learner"]
    plant = setup.plant()
    longest = max(sizes, default=0.0)
    return {"steps": steps, "clicks": len(sizes),
            "median": float(np.median(sizes)) if sizes else None,
            "p99": float(np.percentile(sizes, 99)) if sizes else None, "longest": longest,
            "patterns": len(learner.memory), "click_cells": click_cells(plant, move=longest)}
