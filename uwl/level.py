"""The walk's reward level: how much reward a walk has gained, and the most it reached.

The hold (``LearnerConfig.hold_best``) and loss probes (``loss_probe``) read it; neither is
in the thesis. The level is the sum of the walk's ΔR, ``R(x) - R(x_0)``; a move that
starts elsewhere than where the last one ended starts a new walk, whether or not the
learner was told (:meth:`uwl.learner.Learner.begin_walk`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from uwl.checks import FloatArray
from uwl.errors import UwlInputError

LEVEL_TOLERANCE = 1e-12
"""How far below its best a level may sum and still be at the best (rounding of ΔR)."""


class WalkLevel:
    """The reward a walk has gained so far, the most it has reached, and where it is."""

    def __init__(self) -> None:
        self.level = 0.0
        """The walk's reward so far, ``R(x) - R(x_0)``, summed from its ΔR."""
        self.best = 0.0
        """The most of :attr:`level` the walk has reached."""
        self.end: FloatArray | None = None
        """Where the last move ended: a move that starts elsewhere starts a new walk."""

    def new_walk(self) -> None:
        """A walk begins: nothing gained yet (where the last one ended is kept)."""
        self.level = self.best = 0.0

    def goes_on(self, x: FloatArray) -> bool:
        """Whether a move from ``x`` goes on from where the last move ended."""
        return self.end is not None and np.array_equal(self.end, x)

    def at_best_and_lost(self, d: float) -> bool:
        """Whether a move of ΔR ``d`` lost reward from the walk's best, above its start:
        the state it left is then held (:meth:`uwl.memory.TrainingMemory.hold`)."""
        return d < 0 and self.best > 0 and self.level >= self.best - LEVEL_TOLERANCE

    def climb(self, x_next: FloatArray, d: float, goes_on: bool) -> None:
        """Add a move's ΔR ``d`` to the level; a move that does not go on starts anew.

        Parameters
        ----------
        x_next
            Where the move ended.
        d
            Its ΔR.
        goes_on
            Whether it started where the last one ended (:meth:`goes_on`).
        """
        if not goes_on:
            self.level = self.best = 0.0  # a new walk, even one begin_walk was not told of
        self.level += d
        self.best = max(self.best, self.level)
        self.end = x_next.copy()

    def state(self) -> dict[str, Any]:
        """The level's state, as JSON values, for :meth:`load`."""
        return {"level": self.level, "best": self.best,
                "last": None if self.end is None else self.end.tolist()}

    def load(self, state: dict[str, Any], n: int) -> None:
        """Take a state written by :meth:`state`; a bad one changes nothing.

        Parameters
        ----------
        state
            The state; a missing key reads as a new walk's (a checkpoint from before the
            hold kept none).
        n
            The plant's state dimension, that ``last`` must have.

        Raises
        ------
        UwlInputError
            If a value is not finite or ``last`` is not a state of ``n`` numbers.
        """
        level, best = state.get("level", 0.0), state.get("best", 0.0)
        for name, value in (("level", level), ("best", best)):
            if isinstance(value, bool) or not isinstance(value, int | float) \
                    or not math.isfinite(value):
                raise UwlInputError(f"the walk's {name} must be a finite number, got {value!r}")
        last = state.get("last")
        end = None
        if last is not None:
            try:
                end = np.array(last, dtype=np.float64)
            except (TypeError, ValueError):
                end = np.full(0, np.nan)
            if end.shape != (n,) or not np.all(np.isfinite(end)):
                raise UwlInputError(f"the walk's last state must be {n} finite numbers, got "
                                    f"{last!r}")
        self.level, self.best, self.end = float(level), float(best), end
