"""Hindsight: when a walk's reward rises, the states it passed get the control to it.

Rule 8-6 credits the move that gained; hindsight also credits the walk's earlier states,
each with the control that goes from it straight to where the reward rose (by the inverse
model ``h``) and the reward gained on the way per step of that control, compared with the
cell's gain as rule 8-6 compares a move's. Not in the thesis (``LearnerConfig.hindsight``,
:mod:`uwl.parts`): it needs ``h`` and a control for every state axis.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np

from uwl.checks import FloatArray, as_vector
from uwl.memory import Move, Proposal, TrainingMemory
from uwl.plant import Plant

HINDSIGHT_SPEED = 0.8
"""The largest hindsight target, as a share of K."""


class Hindsight:
    """The walk's last moves with their ΔR, and the proposals they give when it gains.

    Parameters
    ----------
    length
        How many of the walk's last moves are looked back on (``LearnerConfig.hindsight``).
    plant
        The plant, whose ``h`` gives the controls and ``g`` checks they get there.
    memory
        The memory, whose cells the states fall in.
    """

    def __init__(self, length: int, plant: Plant, memory: TrainingMemory):
        self.plant = plant
        self.memory = memory
        self.path: deque[tuple[Move, float]] = deque(maxlen=length)
        """The walk's last moves with their ΔR, oldest first."""
        self._limit = plant.control_limit

    def clear(self) -> None:
        """A new walk: its reward is not reached from the last walk's states."""
        self.path.clear()

    def extend(self, move: Move, d: float) -> None:
        """Add a move and its ΔR; a move that does not start where the last ended starts a
        new path."""
        path = self.path
        if path and not np.array_equal(path[-1][0].x_next, move.x):
            path.clear()
        path.append((move, d))

    def propose(self, move: Move, d: float, cell: tuple[int, ...]) -> list[Proposal]:
        """The walk's earlier states' proposals, where ``move`` gained ``d > 0``.

        Parameters
        ----------
        move
            The move whose reward rose, not yet on the path.
        d
            Its ΔR.
        cell
            Its start's cell, which rule 8-6 credits.

        Returns
        -------
        list of Proposal
            One ``"hindsight"`` proposal per earlier cell, latest first: the control to
            where the reward rose, in equal steps of at most :data:`HINDSIGHT_SPEED` K,
            and the reward gained on the way per step; none where the plant's model ``g``
            says that control does not get there.

        Raises
        ------
        UwlInputError
            If ``h`` or ``g`` gives a bad value; nothing is changed.
        """
        path = self.path
        if d <= 0 or not path or not np.array_equal(path[-1][0].x_next, move.x):
            return []
        mem, goal, limit = self.memory, move.x_next, self._limit
        gained = d  # R(goal) - R(x_j), summed back along the path
        seen = {cell}  # the move itself is rule 8-6's
        planned: list[Proposal] = []
        for before, dr in reversed(path):
            gained += dr
            if gained <= 0:
                continue
            c = mem.cell(before.x)
            if c in seen:
                continue
            seen.add(c)
            want = as_vector("h(x, dx)", self.plant.h(before.x, self.plant.difference(
                before.x, goal)), self.plant.m)
            # in equal steps of at most HINDSIGHT_SPEED K: a target at K itself would ask
            # the tanh output for its asymptote
            steps = max(1, math.ceil(float(np.max(np.abs(want) / limit)) / HINDSIGHT_SPEED
                                     - 1e-9))
            target = want / steps
            if not self._reaches(before.x, target, steps, goal):
                continue
            planned.append(Proposal("hindsight", c, target, gained / steps))
        return planned

    def _reaches(self, x: FloatArray, y: FloatArray, steps: int, goal: FloatArray) -> bool:
        """Whether ``steps`` steps of ``y`` from ``x`` end in ``goal``'s cell's reach by the
        plant's model ``g`` (8-5): so on a plant whose state cannot be moved anywhere in
        one step (a second-order one), hindsight asks for nothing it cannot do."""
        for _ in range(steps):
            x = x + as_vector("g(y, x)", self.plant.g(y, x), self.plant.n)
        return bool(np.all(np.abs(self.plant.difference(goal, x)) <= self.memory.width))

    # -- saving ------------------------------------------------------------------------------
    def state(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """The path, as JSON values and arrays, for :meth:`load`."""
        meta = {"path_steps": [move.step for move, _ in self.path],
                "path_feedback": [d for _, d in self.path]}
        arrays = {name: np.array([move[i] for move, _ in self.path]).reshape(-1, width)
                  for name, i, width in (("path_x", 1, self.plant.n),
                                         ("path_y", 2, self.plant.m),
                                         ("path_x_next", 3, self.plant.n))}
        return meta, arrays

    def load(self, meta: dict[str, Any], arrays: dict[str, np.ndarray]) -> None:
        """Take a path written by :meth:`state`; a checkpoint from before hindsight holds
        none.

        Raises
        ------
        ValueError
            If the steps, feedback and arrays do not agree.
        """
        steps = meta.get("path_steps", [])
        moves = [(Move(int(t), np.array(arrays["path_x"][j], dtype=np.float64),
                       np.array(arrays["path_y"][j], dtype=np.float64),
                       np.array(arrays["path_x_next"][j], dtype=np.float64)), float(d))
                 for j, (t, d) in enumerate(zip(steps, meta.get("path_feedback", []),
                                                strict=True))]
        self.path.clear()
        self.path.extend(moves)
