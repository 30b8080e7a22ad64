"""Data selection for continuous rewards and dynamic plants: the advantage rule and dither.

Not in the thesis. Rules 8-6 and 8-7 keep, per memory cell, the move with the best reward
change ΔR seen there. On a plant whose reward is continuous and whose state moves on
between steps (a cart-pole, a motor), two things go wrong: ΔR across different states of
one cell mostly measures where in the cell, and on which way through it, the plant was,
not how good the move was; and since the reward is never quiet, the probes of
:mod:`uwl.probing` never fire, so no other move is ever tried. This module changes both,
opt-in through :class:`~uwl.config.LearnerConfig`:

- **The advantage rule** (``selection="advantage"``): each cell ``x̂`` keeps a baseline
  ``b(x̂)``, an exponential average of the ΔR of the moves made from it, that is, what the
  cell's current output achieves there. A move whose ΔR beats it, advantage
  ``A = ΔR - b(x̂) > 0``, moves the cell's target ``advantage_share`` of the way towards
  itself (a cell that held nothing takes it whole); then ``b(x̂) += advantage_rate
  (ΔR - b(x̂))``. It is CACLA's actor update (van Hasselt & Wiering 2007) with the one-step
  ΔR in place of the temporal-difference error, so the targets climb the reward's ascent
  in the control, towards the one-step greedy controller of the reward: give it a reward
  whose greedy controller stabilises (:func:`uwl.rewards.lyapunov_reward`).
- **The ceiling** (``advantage_ceiling < 1``): the targets stay within that share of K.
  A target at K asks the tanh output for its asymptote; its weights then grow until the
  networks give ±K nearly everywhere, a bang-bang controller that chatters about a set
  point instead of holding it, or pins the plant at a corner of its box.
- **The ascent undo** (``advantage_undo``): a dithered move whose ΔR falls short of the
  baseline, ``A < 0``, moves the target ``advantage_share`` of the way from the move
  towards the networks' output, the finite-difference ascent of ΔR in the control. It is
  the undo of rule 8-7 aimed at the reward's ascent rather than at the previous state,
  which a second-order plant cannot return to in a step. A move that was not dithered
  says nothing about the ascent, and changes nothing: reflecting it about the cell's
  target instead pushes every target outwards, and measured, reached no set point.
- **Dither** (``dither > 0``): Gaussian noise of standard deviation ``dither`` K added to
  every move (``dither_when="always"``) or only after a step whose ΔR was negative
  (``"falling"``: exploring where the reward falls, not only where it is quiet), so that
  the rule sees moves other than the output.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray
from uwl.config import LearnerConfig
from uwl.memory import Proposal, TrainingMemory, Update

Cell = tuple[int, ...]


class ContinuousSelection:
    """The advantage rule's per-cell baselines and the dither of every move.

    Parameters
    ----------
    config
        The learner's configuration; read are ``selection``, ``advantage_rate``,
        ``advantage_share``, ``advantage_ceiling``, ``advantage_undo``, ``dither`` and
        ``dither_when``.
    control_limit
        K per control axis: the dither is a share of it, and never leaves it.
    seed
        Seeds the dither's generator (its own, so the probes' draws are unchanged).
    """

    def __init__(self, config: LearnerConfig, control_limit: ArrayLike, seed: int):
        self.config = config
        self.limit: FloatArray = np.asarray(control_limit, dtype=np.float64)
        self.rng = np.random.default_rng([int(seed), 15])
        """Draws the dither."""
        self.baselines: dict[Cell, float] = {}
        """Per cell, ``b(x̂)``: the average ΔR of the moves made from it."""
        self.falling = False
        """Whether the last step's ΔR was negative (for ``dither_when="falling"``)."""
        self.dithered: tuple[FloatArray, FloatArray] | None = None
        """The last move's control before and after the dither, where it was dithered."""

    @property
    def advantage(self) -> bool:
        """Whether the advantage rule replaces rules 8-6 and 8-7."""
        return self.config.selection == "advantage"

    def dither(self, y: FloatArray) -> FloatArray:
        """The move to make where the networks (or a probe) say ``y``.

        Parameters
        ----------
        y
            The control.

        Returns
        -------
        FloatArray
            ``y`` plus Gaussian noise of standard deviation ``dither`` K, clipped to ±K;
            ``y`` itself where ``dither`` is 0, or with ``dither_when="falling"`` after a
            step whose ΔR was not negative.
        """
        cfg = self.config
        self.dithered = None
        if cfg.dither <= 0 or (cfg.dither_when == "falling" and not self.falling):
            return y
        noise = self.rng.normal(0.0, cfg.dither, self.limit.size) * self.limit
        moved = np.asarray(np.clip(y + noise, -self.limit, self.limit), dtype=np.float64)
        self.dithered = (np.asarray(y, dtype=np.float64).copy(), moved)
        return moved

    def select(self, memory: TrainingMemory, step: int, y: FloatArray, dR: float,
               cell: Cell) -> list[Update]:
        """The advantage rule for the move ``y`` made from ``cell`` with feedback ``dR``.

        Parameters
        ----------
        memory
            The training memory to write to.
        step
            The step ``k``.
        y
            The move.
        dR
            Its reward change ΔR.
        cell
            The cell the move started from.

        Returns
        -------
        list of Update
            The target's change where ``A = ΔR - b(x̂) > 0``, within ``±advantage_ceiling``
            K; with ``advantage_undo``, also where a dithered move fell short, ``A < 0``
            (its gain then ``A``); none at a cell's first move (no baseline yet) or else.
        """
        cfg = self.config
        base = self.baselines.get(cell)
        updates: list[Update] = []
        target = memory.target(cell)
        share = cfg.advantage_share
        new: FloatArray | None = None
        if base is not None and dR > base:
            new = y if target is None else target + share * (np.asarray(y) - target)
        elif (cfg.advantage_undo and base is not None and dR < base and target is not None
              and self.dithered is not None and np.array_equal(y, self.dithered[1])):
            # a dithered move fell short of what the cell's output achieves: the reward's
            # ascent in the control lies from the move towards the output, and beyond
            out, moved = self.dithered
            new = target + share * (out - moved)
        if new is not None and base is not None:
            ceiling = cfg.advantage_ceiling * self.limit
            new = np.clip(np.asarray(new, dtype=np.float64), -ceiling, ceiling)
            update = memory.propose(step, Proposal("advantage", cell, new, dR - base))
            assert update is not None  # the advantage rule's target is always written
            updates.append(update)
        self.baselines[cell] = dR if base is None else base + cfg.advantage_rate * (dR - base)
        return updates

    def feedback(self, dR: float) -> None:
        """Note whether the reward fell this step.

        Parameters
        ----------
        dR
            The step's feedback ΔR.
        """
        self.falling = dR < 0

    # -- checkpoints ------------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """The baselines, the fall flag and the generator, as JSON values."""
        dithered = (None if self.dithered is None
                    else [v.tolist() for v in self.dithered])
        return {"baselines": [[*cell, b] for cell, b in self.baselines.items()],
                "falling": self.falling, "rng": self.rng.bit_generator.state,
                "dithered": dithered}

    def load(self, state: dict[str, Any]) -> None:
        """Restore what :meth:`state` gave.

        Parameters
        ----------
        state
            The JSON values.
        """
        self.baselines = {tuple(int(v) for v in row[:-1]): float(row[-1])
                          for row in state["baselines"]}
        self.falling = bool(state["falling"])
        self.rng.bit_generator.state = state["rng"]
        dithered = state.get("dithered")  # absent from checkpoints written before it
        self.dithered = (None if dithered is None else
                         (np.asarray(dithered[0], dtype=np.float64),
                          np.asarray(dithered[1], dtype=np.float64)))

    def __repr__(self) -> str:
        return (f"ContinuousSelection(selection={self.config.selection!r}, "
                f"dither={self.config.dither:g}, baselines={len(self.baselines)})")
