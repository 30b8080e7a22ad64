"""A belief over the state a teacher wants, read from what they say of the moves.

A person who clicks approves a move that brought the robot nearer the place they want and
disapproves one that did not; a reward that rises towards a set point says the same. Each
judged move is a soft half-space: an approved move from ``x`` to ``x'`` makes the goals
it came nearer to more likely. :class:`GoalBelief` keeps that evidence as a posterior on a
grid over the plant's box, forgetting old evidence at a fixed rate so that it follows a
teacher who changes their mind. It knows nothing of the networks; :mod:`uwl.anchor` acts on
it. Not in the thesis: the thesis's learner holds no model of the goal, so its field far
from where it was taught is only what the networks extrapolate.

For a grid goal ``G`` and a move from ``x`` to ``x'`` (both scaled onto ``±1`` per axis by
the box, so that no axis's unit weighs more), with ``L = |x' - x|``::

    u(G) = (|x - G| - |x' - G|) / L                      (belief-1, in [-1, 1])
    P(approve | G) = ε + (1 - 2ε) σ(s u(G))              (belief-2)
    log P(G) <- (1 - 1/M) log P(G) + log P(feedback | G)  (belief-3)

``u`` is the share of the move that went towards ``G`` (1 straight at it, -1 straight
away), ``σ`` the logistic function, ``s`` its sharpness, ``ε`` the share of judgements
taken to be wrong and ``M`` the memory in judgements. A teacher may also be content with
a move that ends where they want the state, whatever its direction (``Judge.settled`` of
:mod:`uwl.people`); with ``settled`` radii ``ρ`` the belief is over the goal and ``ρ``::

    P(approve | G, ρ) = ε + (1 - 2ε) max(σ(s u(G)), exp(-|x' - G|² / 2ρ²))   (belief-4)

and the goal's posterior is summed over ``ρ``. A move that starts or ends on the
box's boundary is not evidence: the state was clipped there, so the move seen is not the
move judged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray, as_number, as_vector
from uwl.errors import UwlInputError

MAX_POINTS = 250_000
"""The most grid points a belief holds when its cells per axis are not given."""
DEFAULT_CELLS = 61
"""Grid points per axis on a box of one or two axes (50 mm on the social plant's ±1.5 m)."""
CONTENT_RADII = (0.0, 2.0, 4.0, 8.0)
"""The default ``settled`` radii ρ of (belief-4), in grid steps: a teacher who judges
progress alone (0), or one content with a move that ends within 2, 4 or 8 steps of the goal
(100, 200 or 400 mm on the social plant). Chosen on seeds 100-119 of ``follow-walking``
against progress alone (``docs/choices.md``)."""


class GoalBelief:
    """A posterior over the goal state on a grid over the box (belief-1 to belief-3).

    Parameters
    ----------
    low, high
        The box's corners (n,), each ``low < high``.
    cells
        Grid points per axis, at least 2; by default :data:`DEFAULT_CELLS`, fewer on a box
        of many axes so that the grid holds at most :data:`MAX_POINTS` points.
    wrong
        ε of (belief-2): the share of judgements taken to be wrong, in [0, 0.5).
    sharpness
        s of (belief-2), above 0: how sharply a judgement tells the goals its move went
        towards from those it went away from.
    memory
        M of (belief-3), at least 1: old evidence weighs ``(1 - 1/M)`` less with each new
        judgement; ``inf`` forgets nothing.
    settled
        The radii ρ of (belief-4) in grid steps, each at least 0 (0: progress alone); by
        default :data:`CONTENT_RADII`; none, ``()``, is progress alone (belief-2). With
        ``ch6-clicks``' person the default found the place better than progress alone,
        on the ideal social plant and behind a walker (``docs/choices.md``).

    Raises
    ------
    UwlInputError
        On a bad value.
    """

    def __init__(self, low: ArrayLike, high: ArrayLike, cells: int | None = None,
                 wrong: float = 0.15, sharpness: float = 10.0, memory: float = 40.0,
                 settled: tuple[float, ...] = CONTENT_RADII):
        lo = np.asarray(low, dtype=np.float64).reshape(-1)
        hi = as_vector("high", high, lo.size)
        if lo.size == 0 or not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))
                                and np.all(lo < hi)):
            raise UwlInputError(f"the box must be finite with low < high on every axis, got "
                                f"low {lo.tolist()} and high {hi.tolist()}")
        n = lo.size
        if cells is None:
            cells = max(2, min(DEFAULT_CELLS, math.floor(MAX_POINTS ** (1.0 / n))))
        if isinstance(cells, bool) or not isinstance(cells, int) or cells < 2:
            raise UwlInputError(f"cells must be a whole number >= 2, got {cells!r}")
        self.wrong = as_number("wrong", wrong, 0.0, 0.5)
        if self.wrong >= 0.5:
            raise UwlInputError(f"wrong must be below 0.5, got {self.wrong}")
        self.sharpness = as_number("sharpness", sharpness, 0.0, low_open=True)
        self.memory = (math.inf if isinstance(memory, float) and memory == math.inf
                       else as_number("memory", memory, 1.0))
        self.low, self.high = lo, hi
        self._centre, self._half = (lo + hi) / 2.0, (hi - lo) / 2.0
        axis = np.linspace(-1.0, 1.0, cells)
        self._grid = np.stack(np.meshgrid(*([axis] * n), indexing="ij"), -1).reshape(-1, n)
        """The grid's goals, scaled onto ``±1`` per axis (points, n)."""
        radii = tuple(as_number("settled radius", r, 0.0) for r in settled)
        self.settled = radii or (0.0,)
        """The radii, in grid steps, of the places the teacher may be content with (0: a
        teacher who judges progress alone); the belief is over goal and radius."""
        self._radii = np.asarray(self.settled) * (2.0 / (cells - 1))
        self._log = np.zeros((len(self._radii), len(self._grid)))
        self.heard = 0
        """The judgements taken as evidence so far."""
        self._goal: FloatArray | None = None

    @property
    def points(self) -> FloatArray:
        """The grid's goals in the plant's units (points, n)."""
        return np.asarray(self._centre + self._grid * self._half, dtype=np.float64)

    def _scaled(self, name: str, x: ArrayLike) -> FloatArray:
        v = as_vector(name, x, self.low.size)
        if not np.all(np.isfinite(v)):
            raise UwlInputError(f"{name} must be finite, got {v.tolist()}")
        return np.asarray((v - self._centre) / self._half, dtype=np.float64)

    def update(self, x: ArrayLike, x_next: ArrayLike, feedback: float) -> bool:
        """Take a judgement of the move from ``x`` to ``x_next`` as evidence (belief-3).

        Parameters
        ----------
        x, x_next
            The states before and after the move, in the plant's units.
        feedback
            Its judgement: above 0 approves, below 0 disapproves, 0 says nothing.

        Returns
        -------
        bool
            Whether it was evidence: not when ``feedback`` is 0, the move is nil, or
            either state is on the box's boundary (or outside it).

        Raises
        ------
        UwlInputError
            If a state is not a finite vector of the box's size or ``feedback`` is not a
            finite number; the belief is then left as it was.
        """
        return self.judge([(x, x_next)], [1.0], feedback)

    def judge(self, moves: Sequence[tuple[ArrayLike, ArrayLike]], chances: ArrayLike,
              feedback: float) -> bool:
        """Take a judgement of one of several recent moves as evidence (belief-5).

        A person who answers late judges a move made before the one their click is heard
        on. With the chance ``c_j`` that the click is about move ``j``::

            P(feedback | G) = sum_j c_j P(feedback | G, move j) / sum_j c_j   (belief-5)

        where a move that says nothing (nil, or on the box's boundary) answers either way
        with chance 1/2.

        Parameters
        ----------
        moves
            The moves ``(x, x_next)`` the judgement may be about, in the plant's units:
            the one it is heard on first, then earlier ones.
        chances
            The chance of each (as many, each at least 0, not all 0), e.g.
            :attr:`uwl.config.LearnerConfig.credit_weights`.
        feedback
            The judgement: above 0 approves, below 0 disapproves, 0 says nothing.

        Returns
        -------
        bool
            Whether it was evidence: not when ``feedback`` is 0 or no move with a chance
            above 0 says anything.

        Raises
        ------
        UwlInputError
            On a bad value; the belief is then left as it was.
        """
        c = np.asarray(chances, dtype=np.float64).reshape(-1)
        if len(moves) == 0 or c.size != len(moves) or not np.all(np.isfinite(c)) or np.any(
                c < 0) or not c.sum() > 0:
            raise UwlInputError(f"chances must be one finite number >= 0 per move, not all "
                                f"0: got {c.tolist()} for {len(moves)} move(s)")
        ends = [(self._scaled("state x", a), self._scaled("state x_next", b))
                for a, b in moves]
        d = as_number("feedback", feedback)
        if d == 0.0:
            return False
        rows, told = [], False
        for (a, b), chance in zip(ends, c.tolist(), strict=True):
            length = float(np.linalg.norm(b - a))
            if chance == 0.0 or length == 0.0 or np.any(np.abs(a) >= 1.0) or np.any(
                    np.abs(b) >= 1.0):
                rows.append(np.full((len(self._radii), len(self._grid)), 0.5))
                continue
            told = True
            rows.append(self._approve(a, b, length))
        if not told:
            return False
        approve = rows[0] if len(rows) == 1 else np.tensordot(c / c.sum(), np.stack(rows), 1)
        evidence = np.log(approve) if d > 0 else np.log1p(-approve)
        self._log = (1.0 - 1.0 / self.memory) * self._log + evidence
        self.heard += 1
        self._goal = None
        return True

    def _approve(self, a: FloatArray, b: FloatArray, length: float) -> FloatArray:
        """P(approve | G, ρ) of the move from ``a`` to ``b`` (scaled), (belief-2, -4)."""
        g = self._grid
        towards = (np.linalg.norm(g - a, axis=1) - np.linalg.norm(g - b, axis=1)) / length
        if not self._radii.any():  # (belief-2) as first written: stored runs replay to the bit
            return np.asarray((self.wrong + (1.0 - 2.0 * self.wrong)
                               / (1.0 + np.exp(-self.sharpness * towards)))[None, :])
        nearer = 1.0 / (1.0 + np.exp(-self.sharpness * towards))
        there = np.linalg.norm(g - b, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            content = np.where(self._radii[:, None] > 0.0,
                               np.exp(-0.5 * (there / self._radii[:, None]) ** 2), 0.0)
        # (belief-4): content with where the move ended, or it came nearer
        return np.asarray(self.wrong + (1.0 - 2.0 * self.wrong)
                          * np.maximum(nearer, content))

    def posterior(self) -> FloatArray:
        """The posterior over :attr:`points`, summing to 1 (flat before any evidence)."""
        w = np.exp(self._log - self._log.max()).sum(axis=0)
        return np.asarray(w / w.sum(), dtype=np.float64)

    def goal(self) -> FloatArray:
        """The posterior mean goal, in the plant's units (n,)."""
        # kept until the next evidence: a controller asks for it every step, and the
        # evidence changes on the few steps that are judged
        if self._goal is None:
            self._goal = np.asarray(self.posterior() @ self.points, dtype=np.float64)
        return np.array(self._goal)

    def spread(self) -> float:
        """The posterior's standard deviation about :meth:`goal` (the root of the summed
        variances of the axes), in the plant's units."""
        w, pts = self.posterior(), self.points
        return float(np.sqrt(w @ np.sum((pts - w @ pts) ** 2, axis=1)))

    def settings(self) -> dict[str, Any]:
        """The belief's settings as JSON values (``memory`` ``None`` for ``inf``): what
        :meth:`restored` builds it from."""
        cells = round(len(self._grid) ** (1.0 / self.low.size))
        return {"cells": cells, "wrong": self.wrong, "sharpness": self.sharpness,
                "memory": None if math.isinf(self.memory) else self.memory,
                "settled": list(self.settled) if self._radii.any() else [],
                "heard": self.heard}

    @property
    def evidence(self) -> FloatArray:
        """A copy of the log evidence per settled radius and grid goal (radii, points)."""
        return np.array(self._log)

    @classmethod
    def restored(cls, low: ArrayLike, high: ArrayLike, settings: object,
                 evidence: ArrayLike) -> GoalBelief:
        """A belief rebuilt from :meth:`settings` and :attr:`evidence`.

        Parameters
        ----------
        low, high
            The box, as the saved belief's.
        settings
            What :meth:`settings` gave.
        evidence
            What :attr:`evidence` gave.

        Returns
        -------
        GoalBelief
            The belief as it was.

        Raises
        ------
        UwlInputError
            If the settings are not a belief's, or the evidence is not finite or of the
            grid's shape.
        """
        if not isinstance(settings, dict):
            raise UwlInputError(f"a belief's settings must be a table, got {settings!r}")
        try:
            memory = settings["memory"]
            belief = cls(low, high, settings["cells"], settings["wrong"],
                         settings["sharpness"], math.inf if memory is None else memory,
                         tuple(settings["settled"]))
            heard = settings["heard"]
        except (KeyError, TypeError) as exc:
            raise UwlInputError(f"a belief's settings lack or mistype {exc}") from exc
        if isinstance(heard, bool) or not isinstance(heard, int) or heard < 0:
            raise UwlInputError(f"a belief's heard must be a whole number >= 0, got {heard!r}")
        log = np.asarray(evidence)
        if log.shape != belief._log.shape or log.dtype.kind != "f" or not np.all(
                np.isfinite(log)):
            raise UwlInputError(f"a belief's evidence must be finite floats of shape "
                                f"{belief._log.shape}, got {log.dtype} {log.shape}")
        belief._log = np.array(log, dtype=np.float64)
        belief.heard = heard
        belief._goal = None
        return belief

    def forget(self) -> None:
        """Forget every judgement: the belief is flat again."""
        self._log = np.zeros_like(self._log)
        self.heard = 0
        self._goal = None

    def __repr__(self) -> str:
        return (f"GoalBelief({len(self._grid)} points, wrong={self.wrong}, "
                f"sharpness={self.sharpness}, memory={self.memory}, heard={self.heard})")
