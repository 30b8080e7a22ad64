"""The training memory: a quantised grid holding one target per visited cell (5.2, 8.2.1).

Each cell ``x̂`` holds a target control ``μt(x̂)`` and ``Δrt(x̂) >= 0``, the best reward gain
seen by a move from it; both start at 0. Only cells that have been given a target are
stored, so the memory grows with what has been explored, not with the size of the grid.
The last :data:`UPDATE_LOG` changes are logged as :class:`Update` records: a learner that
runs for hours changes its cells millions of times (every click rewrites one), and a log
of them all would grow without bound in memory and in every checkpoint; each step's
changes also come back to the caller in its :class:`~uwl.measurements.StepMeasurement`.

The memory also keeps its patterns as the networks train on them, the cell centres scaled
to the networks' inputs and the targets divided by K, computed once when a cell or a target
is written rather than at every epoch.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uwl.checks import FloatArray, as_vector
from uwl.credit import evidence_step
from uwl.errors import UwlInputError
from uwl.scaling import InputScaling

Rule = Literal["8-6", "8-7", "6-3", "6-4", "hindsight", "advantage", "hold", "doubt"]
RULES: tuple[Rule, ...] = ("8-6", "8-7", "6-3", "6-4", "hindsight", "advantage", "hold",
                          "doubt")
UPDATE_LOG = 10_000
"""How many of its latest changes a memory keeps in :attr:`TrainingMemory.updates` unless
told otherwise: about 4 MiB of records (some 400 bytes each)."""


@dataclass(frozen=True)
class Update:
    """One change of the memory: at ``step``, ``rule`` set cell ``cell``'s target."""

    step: int
    """The step ``k`` of the change."""
    cell: tuple[int, ...]
    """The cell ``x̂`` whose target changed."""
    rule: Rule
    """The rule that changed it: 8-6, 8-7, 6-3, 6-4, ``"hindsight"``
    (:meth:`TrainingMemory.hindsight`), ``"advantage"`` (:mod:`uwl.selection`), ``"hold"``
    (:meth:`TrainingMemory.hold`) or ``"doubt"`` (:meth:`TrainingMemory.doubt`)."""
    old_target: tuple[float, ...] | None
    """The target before, ``None`` for a cell that held nothing."""
    new_target: tuple[float, ...]
    """The target ``μt(x̂)`` after."""
    gain: float
    """``Δrt(x̂)`` after."""


COMPARED: frozenset[str] = frozenset({"8-6", "8-7", "hold", "hindsight"})
"""The rules whose proposal replaces a cell's target only where its gain beats the cell's
``Δrt(x̂)`` (8-6, 8-7)."""
CLICKED: frozenset[str] = frozenset({"6-3", "6-4"})
"""The rules of clicks, whose proposal moves a cell's target its share of the way."""


class Proposal(NamedTuple):
    """A target one rule proposes for one cell: what every rule gives the memory, through
    its one way in, :meth:`TrainingMemory.propose`."""

    rule: Rule
    """The rule that proposes it."""
    cell: tuple[int, ...]
    """The cell ``x̂``."""
    target: FloatArray
    """The proposed ``μt(x̂)``, shape ``(m,)``."""
    gain: float = 1.0
    """For a compared rule (:data:`COMPARED`), the gain it would set, ``Δrt(x̂)``,
    compared with the cell's; for ``"advantage"``, the gain set."""
    share: float = 1.0
    """For a click (:data:`CLICKED`), the share of its credit, in (0, 1]."""
    evidence: float = 0.0
    """For a click, ``W_max`` of the cell's credit-weighted mean (:mod:`uwl.credit`)."""


class Move(NamedTuple):
    """One move the memory keeps for a click that comes late (:meth:`TrainingMemory.credit`)."""

    step: int
    """The step ``k`` of the move."""
    x: FloatArray
    """The state it started from."""
    y: FloatArray
    """The control it is credited as: the control applied, or with
    ``credit_move="realised"`` the one that made the move (:mod:`uwl.learner`)."""
    x_next: FloatArray
    """The state it went to."""


class TrainingMemory:
    """The quantised training memory over a state box.

    Parameters
    ----------
    low, high
        The state box.
    resolution
        Cells per state dimension (the thesis uses 60 x 60 over the map, 50 mm cells).
    m
        Number of control axes, the length of each target.
    replace_ties
        Rules 8-6 and 8-7 also replace a target on an equal positive gain.
    scaling
        How the networks see a state; the box onto [-1, 1] if not given.
    control_limit
        K per control axis, which the networks' targets are divided by; 1 if not given.
    recent
        How many past moves to remember for late clicks (:meth:`credit`); 0 remembers none.
    log
        How many of the latest changes :attr:`updates` keeps; ``None`` keeps them all (the
        log then grows with every change, without bound).
    """

    def __init__(self, low: ArrayLike, high: ArrayLike, resolution: ArrayLike, m: int,
                 replace_ties: bool = False, scaling: InputScaling | None = None,
                 control_limit: ArrayLike | None = None, recent: int = 0,
                 log: int | None = UPDATE_LOG):
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        res = np.broadcast_to(np.asarray(resolution, dtype=np.int64), self.low.shape).copy()
        if np.any(res < 1):
            raise UwlInputError(f"memory resolution must be >= 1 per axis, got {res.tolist()}")
        self.resolution: NDArray[np.int64] = res
        self.m = int(m)
        self.replace_ties = bool(replace_ties)
        self.width = (self.high - self.low) / res
        self.scaling = scaling if scaling is not None else InputScaling(self.low, self.high)
        self.control_limit: FloatArray = (np.ones(self.m) if control_limit is None else
                                          np.asarray(control_limit, dtype=np.float64))
        self.target_limit: FloatArray | None = None
        """Where set, every target written is clipped to ``±target_limit``
        (:attr:`uwl.config.LearnerConfig.target_limit` times K); ``None`` keeps it whole."""
        self._top = [int(r) - 1 for r in res.tolist()]  # the last cell on each axis
        self._index: dict[tuple[int, ...], int] = {}
        self._empty(0)
        if recent < 0:
            raise UwlInputError(f"recent moves must be >= 0, got {recent}")
        if log is not None and (isinstance(log, bool) or not isinstance(log, int) or log < 0):
            raise UwlInputError(f"the update log's length must be a whole number >= 0 or "
                                f"None, got {log!r}")
        self.updates: deque[Update] = deque(maxlen=log)
        """The latest changes, oldest first: at most ``log`` of them."""
        self.recent: deque[Move] = deque(maxlen=int(recent))
        """The last moves, oldest first, that a late click may be about."""

    # -- the grid ------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of state dimensions."""
        return int(self.low.size)

    def cell(self, x: FloatArray) -> tuple[int, ...]:
        """The cell ``x̂`` whose centre is nearest ``x`` (states on the box edge included).

        Parameters
        ----------
        x
            A state (n,) in the box.

        Returns
        -------
        tuple of int
            The cell's index on each axis.
        """
        # floored as Python floats: the same integers as np.floor, without an array per call
        try:
            q = ((x - self.low) / self.width).tolist()
            return tuple([min(max(math.floor(v), 0), top)
                          for v, top in zip(q, self._top, strict=True)])
        except (TypeError, ValueError, OverflowError) as exc:  # NaN, inf, a wrong shape
            raise UwlInputError(f"state {x!r} has no memory cell: expected a finite state "
                                f"of shape ({self.n},)") from exc

    def centre(self, cell: tuple[int, ...]) -> FloatArray:
        """The centre of a cell.

        Parameters
        ----------
        cell
            The cell's index on each axis.

        Returns
        -------
        FloatArray
            The state (n,) at its centre.
        """
        return self.low + (np.asarray(cell, dtype=np.float64) + 0.5) * self.width

    def __len__(self) -> int:
        return self._size

    # -- reading ---------------------------------------------------------------------------
    def gain(self, cell: tuple[int, ...]) -> float:
        """``Δrt(x̂)``, the best gain seen from a cell.

        Parameters
        ----------
        cell
            The cell ``x̂``.

        Returns
        -------
        float
            Its gain; 0 for a cell that holds nothing.
        """
        i = self._index.get(cell)
        return 0.0 if i is None else float(self._gains[i])

    def target(self, cell: tuple[int, ...]) -> FloatArray | None:
        """``μt(x̂)``, a cell's target control.

        Parameters
        ----------
        cell
            The cell ``x̂``.

        Returns
        -------
        FloatArray or None
            A copy of its target (m,), or ``None`` for a cell that holds nothing.
        """
        i = self._index.get(cell)
        return None if i is None else self._targets[i].copy()

    def patterns(self) -> tuple[FloatArray, FloatArray]:
        """The training set: cell centres (N, n) and targets (N, m), oldest cell first."""
        return self._centres[: self._size], self._targets[: self._size]

    def scaled_patterns(self) -> tuple[FloatArray, FloatArray]:
        """The training set as the networks see it, in the order of :meth:`patterns`: the
        centres through :attr:`scaling` (N, n) and the targets divided by K (N, m).

        Views of the memory's own arrays, valid until the next write; do not change them.
        """
        return self._inputs[: self._size], self._outputs[: self._size]

    def scaled_target(self, cell: tuple[int, ...]) -> FloatArray | None:
        """``μt(x̂) / K``, a cell's target as the networks train on it.

        Parameters
        ----------
        cell
            The cell ``x̂``.

        Returns
        -------
        FloatArray or None
            A view (m,) of the memory's own row (do not change it), or ``None`` for a cell
            that holds nothing.
        """
        i = self._index.get(cell)
        return None if i is None else self._outputs[i]

    def cells(self) -> NDArray[np.int64]:
        """The stored cells' indices, (N, n), in the order of :meth:`patterns`."""
        return self._cells[: self._size]

    # -- the rules --------------------------------------------------------------------------
    def _beats(self, gain: float, cell: tuple[int, ...]) -> bool:
        old = self.gain(cell)
        try:
            return bool(gain > old or (self.replace_ties and gain > 0.0 and gain == old))
        except (TypeError, ValueError) as exc:
            raise UwlInputError(f"feedback dR must be a number, got {gain!r}") from exc

    def propose(self, step: int, proposal: Proposal) -> Update | None:
        """The memory's one way in: take a rule's proposal for a cell, or leave it.

        A compared rule (8-6, 8-7, the hold, hindsight) replaces the target where its
        gain beats the cell's (:data:`COMPARED`); a click (6-3, 6-4) moves the target its
        share of the way, or by the cell's evidence; a doubt writes where the cell holds a
        target whose credit is spent; the advantage rule's target, decided by
        :mod:`uwl.selection`, is written.

        Parameters
        ----------
        step
            The step ``k``.
        proposal
            The rule, the cell and the target it proposes.

        Returns
        -------
        Update or None
            The change, or ``None`` where the proposal was not taken.

        Raises
        ------
        UwlInputError
            On a gain that is not a number, a share outside (0, 1] or a target that is not
            a finite control; nothing is changed.
        """
        rule, cell, target = proposal.rule, proposal.cell, proposal.target
        if rule in COMPARED:
            if self._beats(proposal.gain, cell):
                return self._write(step, cell, rule, target, proposal.gain)
            return None
        if rule in CLICKED:
            return self._click(step, cell, rule, target, proposal.share, proposal.evidence)
        if rule == "doubt":
            i = self._index.get(cell)
            if i is None or self._evidence[i] > 0:
                return None
            return self._write(step, cell, rule, target, 0.0)
        return self._write(step, cell, rule, target, proposal.gain)

    def primary(self, step: int, x: FloatArray, y: FloatArray, dR: float,
                cell: tuple[int, ...] | None = None) -> Update | None:
        """Rule 8-6 (5-6): if ``ΔR > Δrt(x̂)``, then ``μt(x̂) = y`` and ``Δrt(x̂) = ΔR``.

        With ``replace_ties``, an equal positive gain also replaces the target.

        Parameters
        ----------
        step
            The step ``k``.
        x
            The state the move started from.
        y
            The move.
        dR
            Its reward change ΔR.
        cell
            ``x``'s cell, where the caller has found it already.

        Returns
        -------
        Update or None
            The change, or ``None`` where the gain did not beat the cell's.
        """
        cell = self.cell(x) if cell is None else cell
        return self.propose(step, Proposal("8-6", cell, y, dR))

    def hindsight(self, step: int, x: FloatArray, target: FloatArray, gain: float,
                  cell: tuple[int, ...] | None = None) -> Update | None:
        """Rule 8-6 for a move seen in hindsight: if ``gain > Δrt(x̂)``, then
        ``μt(x̂) = target`` and ``Δrt(x̂) = gain``.

        The learner calls it when a walk's reward rose (ΔR > 0), for the states the walk
        passed on its way there (:attr:`uwl.config.LearnerConfig.hindsight`): ``target``
        is the control that goes from ``x`` to where the reward rose and ``gain`` the
        reward gained on the way per step that control needs. Rule 8-6 compares one
        move's ΔR; this compares the same quantity for a move the walk made in several
        steps. Not in the thesis.

        Parameters
        ----------
        step
            The step ``k``.
        x
            A state the walk passed.
        target
            The control from ``x`` towards the state where the reward rose.
        gain
            The reward gained per step of that control.
        cell
            ``x``'s cell, where the caller has found it already.

        Returns
        -------
        Update or None
            The change, or ``None`` where the gain did not beat the cell's.
        """
        cell = self.cell(x) if cell is None else cell
        return self.propose(step, Proposal("hindsight", cell, target, gain))

    def hold(self, step: int, x: FloatArray, target: FloatArray, dR: float,
             cell: tuple[int, ...] | None = None) -> Update | None:
        """Rule 8-7 for the state a move left: if ``-ΔR > Δrt(x̂)``, then ``μt(x̂) = target``
        and ``Δrt(x̂) = -ΔR``, where ``target = h(x, 0)`` keeps the state where it is.

        The learner calls it when a move from the best reward its walk has reached lost
        reward (:attr:`uwl.config.LearnerConfig.hold_best`): rule 8-7 sends the state the
        move went to back, and this keeps the state it left, so that a top step narrower
        than the moves around it is held rather than crossed. Not in the thesis.

        Parameters
        ----------
        step
            The step ``k``.
        x
            The state the move started from, at the walk's best reward.
        target
            ``h(x, 0)``, the control that keeps the state.
        dR
            The move's reward change ΔR, a loss.
        cell
            ``x``'s cell, where the caller has found it already.

        Returns
        -------
        Update or None
            The change, or ``None`` where the loss did not beat the cell's gain.
        """
        cell = self.cell(x) if cell is None else cell
        return self.propose(step, Proposal("hold", cell, target, -float(dR)))

    def secondary(self, step: int, x_next: FloatArray, target: FloatArray, dR: float,
                  cell: tuple[int, ...] | None = None) -> Update | None:
        """Rule 8-7 (5-7): if ``-ΔR > Δrt(x̂')``, then ``μt(x̂') = target``, ``Δrt(x̂') = -ΔR``.

        Parameters
        ----------
        step
            The step ``k``.
        x_next
            The state the move went to.
        target
            ``h(x', x - x')``, the control that undoes the move.
        dR
            The move's reward change ΔR (a loss, for a change).
        cell
            ``x_next``'s cell, where the caller has found it already.

        Returns
        -------
        Update or None
            The change, or ``None`` where the loss did not beat the cell's gain.
        """
        cell = self.cell(x_next) if cell is None else cell
        try:
            loss = -dR
        except TypeError as exc:
            raise UwlInputError(f"feedback dR must be a number, got {dR!r}") from exc
        return self.propose(step, Proposal("8-7", cell, target, loss))

    def binary_reward(self, step: int, x: FloatArray, y: FloatArray,
                      cell: tuple[int, ...] | None = None, share: float = 1.0,
                      evidence: float = 0.0) -> Update:
        """Rule 6-3: a rewarding click makes the move the target, ``μt(x̂) = y``.

        With ``share`` below 1 (a late click's credit, :meth:`credit`) the target moves only
        that share of the way to the move: ``μt(x̂) += share (y - μt(x̂))``; a cell that
        held nothing takes the move whole.

        Parameters
        ----------
        step
            The step ``k``.
        x
            The state the move started from.
        y
            The move.
        cell
            ``x``'s cell, where the caller has found it already.
        share
            The share of the click's credit this move gets, in (0, 1].
        evidence
            ``W_max`` of the cell's credit-weighted mean (:func:`uwl.credit.evidence_step`):
            above 0 the target moves ``share / (W + share)`` of the way and the cell's
            credit :meth:`evidence` grows by ``share``; 0 moves it ``share`` of the way.

        Returns
        -------
        Update
            The change: without ``evidence`` the latest click wins, whatever the cell held.
        """
        cell = self.cell(x) if cell is None else cell
        update = self.propose(step, Proposal("6-3", cell, y, share=share, evidence=evidence))
        assert update is not None  # a click always writes
        return update

    def binary_penalty(self, step: int, x_next: FloatArray, target: FloatArray,
                       cell: tuple[int, ...] | None = None, share: float = 1.0,
                       evidence: float = 0.0) -> Update:
        """Rule 6-4: a penalising click makes the undoing move the target at ``x̂'``.

        ``share`` below 1 moves the target that share of the way, as in
        :meth:`binary_reward`.

        Parameters
        ----------
        step
            The step ``k``.
        x_next
            The state the move went to.
        target
            ``h(x', x - x')``, the control that undoes the move.
        cell
            ``x_next``'s cell, where the caller has found it already.
        share
            The share of the click's credit this move gets, in (0, 1].
        evidence
            ``W_max`` of the cell's credit-weighted mean, as in :meth:`binary_reward`.

        Returns
        -------
        Update
            The change: without ``evidence`` the latest click wins, whatever the cell held.
        """
        cell = self.cell(x_next) if cell is None else cell
        update = self.propose(step, Proposal("6-4", cell, target, share=share,
                                             evidence=evidence))
        assert update is not None  # a click always writes
        return update

    def evidence(self, cell: tuple[int, ...]) -> float:
        """``W(x̂)``, the credit the clicks written into a cell carried (:mod:`uwl.credit`).

        Parameters
        ----------
        cell
            The cell ``x̂``.

        Returns
        -------
        float
            Its credit, at most the ``evidence`` cap of the clicks; 0 for a cell that holds
            nothing or was written without ``evidence``.
        """
        i = self._index.get(cell)
        return 0.0 if i is None else float(self._evidence[i])

    def erode(self, cell: tuple[int, ...], amount: float) -> float:
        """Take ``amount`` from a cell's credit ``W(x̂)``, never below 0; its target stays.

        A penalising click does it to the cells of the moves it is credited to
        (``LearnerConfig.penalty_erosion``), so that the next rewarding click there moves
        the target further. Not in the thesis.

        Parameters
        ----------
        cell
            The cell ``x̂``.
        amount
            The credit to take, ``>= 0``.

        Returns
        -------
        float
            The cell's credit after it; 0 for a cell that holds nothing.

        Raises
        ------
        UwlInputError
            If ``amount`` is not a number ``>= 0``; nothing is changed.
        """
        if isinstance(amount, bool) or not isinstance(amount, int | float) or not (
                math.isfinite(amount) and amount >= 0):
            raise UwlInputError(f"the credit to erode must be a number >= 0, got {amount!r}")
        i = self._index.get(cell)
        if i is None:
            return 0.0
        self._evidence[i] = max(0.0, float(self._evidence[i]) - float(amount))
        return float(self._evidence[i])

    def doubt(self, step: int, cell: tuple[int, ...], target: FloatArray) -> Update | None:
        """Write ``target``, the control that keeps the state, into a cell whose credit
        ``W(x̂)`` penalties have spent (:meth:`erode`), with gain 0 and no credit.

        The learner calls it with ``LearnerConfig.penalty_doubt``: a target whose moves
        kept being called bad stops being followed, so the robot waits there for a probe,
        and the next rewarding click sets the target afresh. Not in the thesis.

        Parameters
        ----------
        step
            The step ``k``.
        cell
            The cell ``x̂``.
        target
            ``h(x̂, 0)``, shape ``(m,)``.

        Returns
        -------
        Update or None
            The change; ``None`` where the cell holds nothing or still has credit.
        """
        return self.propose(step, Proposal("doubt", cell, target, 0.0))

    def _click(self, step: int, cell: tuple[int, ...], rule: Rule, target: FloatArray,
               share: float, evidence: float) -> Update:
        if evidence <= 0:
            return self._write(step, cell, rule, self._toward(cell, target, share), 1.0)
        self._toward(cell, target, share)  # checks the share before anything changes
        rate, weight = evidence_step(self.evidence(cell), share, evidence)
        update = self._write(step, cell, rule, self._toward(cell, target, rate), 1.0)
        self._evidence[self._index[cell]] = weight
        return update

    def _toward(self, cell: tuple[int, ...], target: FloatArray, share: float) -> FloatArray:
        if isinstance(share, bool) or not isinstance(share, int | float) or not 0 < share <= 1:
            raise UwlInputError(f"a click's share must be in (0, 1], got {share!r}")
        i = self._index.get(cell)
        if share >= 1.0 or i is None:
            return target
        old = self._targets[i]
        blended: FloatArray = old + share * (np.asarray(target, dtype=np.float64) - old)
        return blended

    # -- late clicks ---------------------------------------------------------------------------
    def remember(self, move: Move) -> None:
        """Keep a move for the late clicks that may be about it (the oldest is forgotten).

        Parameters
        ----------
        move
            The move just made.
        """
        if self.recent.maxlen:
            self.recent.append(move)

    def credit(self, weights: tuple[float, ...], move: Move) -> list[tuple[float, Move]]:
        """The moves a click heard now is about, with their shares of its credit.

        A click heard on the move ``move`` may be about it (delay 0) or about one of the
        :attr:`recent` moves before it (delay d): ``weights[d]`` is how likely delay d is,
        e.g. :meth:`uwl.people.ReactionDelay.weights`, as TAMER's credit assignment
        (Knox & Stone 2009) weights recent steps by the person's reaction time. Each
        move's share is its weight over the largest weight, so the likeliest move gets
        the click whole, as rules 6-3 and 6-4 give it; a move of weight 0 gets nothing.
        Only moves of the same walk are credited: the chain stops where a move did not
        start where the one before it ended.

        Parameters
        ----------
        weights
            The chance of each delay in steps, from 0.
        move
            The move on which the click is heard.

        Returns
        -------
        list of (share, Move)
            The credited moves, oldest first, with shares in (0, 1].
        """
        top = max(weights)
        moves = [move]
        for before in reversed(self.recent):  # the move before ``move`` first
            if len(moves) == len(weights) or not np.array_equal(before.x_next, moves[-1].x):
                break  # a new walk started there: a click is never about the last walk
            moves.append(before)
        credited = [(w / top, mv) for w, mv in zip(weights, moves, strict=False) if w > 0]
        return credited[::-1]

    def _write(self, step: int, cell: tuple[int, ...], rule: Rule, target: FloatArray,
               gain: float) -> Update:
        # checked before anything changes: a target that is not a finite control is refused
        target = as_vector("target", target, self.m)
        if self.target_limit is not None:
            target = np.clip(target, -self.target_limit, self.target_limit)
        i = self._index.get(cell)
        old: tuple[float, ...] | None = None
        if i is None:
            i = self._append(cell)
        else:
            old = tuple(self._targets[i].tolist())
        self._set(i, target, gain)
        update = Update(step, cell, rule, old, tuple(self._targets[i].tolist()), float(gain))
        self.updates.append(update)
        return update

    def _set(self, i: int, target: ArrayLike, gain: float) -> None:
        self._targets[i] = target
        self._outputs[i] = self._targets[i] / self.control_limit
        self._gains[i] = gain

    def _empty(self, cap: int) -> None:
        n = self.low.size
        self._cells = np.zeros((cap, n), dtype=np.int64)
        self._centres = np.zeros((cap, n))
        self._inputs = np.zeros((cap, n))
        self._targets = np.zeros((cap, self.m))
        self._outputs = np.zeros((cap, self.m))
        self._gains = np.zeros(cap)
        self._evidence = np.zeros(cap)
        self._size = 0

    def _append(self, cell: tuple[int, ...]) -> int:
        if self._size == len(self._gains):  # grow by doubling: amortised O(1) appends
            cap = max(16, 2 * self._size)
            self._cells = _grow(self._cells, cap)
            self._centres = _grow(self._centres, cap)
            self._inputs = _grow(self._inputs, cap)
            self._targets = _grow(self._targets, cap)
            self._outputs = _grow(self._outputs, cap)
            self._gains = _grow(self._gains, cap)
            self._evidence = _grow(self._evidence, cap)
        i = self._size
        self._cells[i] = cell
        self._centres[i] = self.centre(cell)
        self._inputs[i] = self.scaling(self._centres[i])
        self._index[cell] = i
        self._size += 1
        return i

    # -- saving ------------------------------------------------------------------------------
    def to_arrays(self) -> dict[str, NDArray[np.generic]]:
        """The memory as arrays, for a checkpoint."""
        ups = self.updates
        return {
            "cells": self.cells().copy(),
            "targets": self._targets[: self._size].copy(),
            "gains": self._gains[: self._size].copy(),
            "evidence": self._evidence[: self._size].copy(),
            "update_step": np.array([u.step for u in ups], dtype=np.int64),
            "update_cell": np.array([u.cell for u in ups], dtype=np.int64).reshape(-1, self.n),
            "update_rule": np.array([RULES.index(u.rule) for u in ups], dtype=np.int64),
            "update_old": np.array([u.old_target if u.old_target is not None
                                    else (np.nan,) * self.m for u in ups]).reshape(-1, self.m),
            "update_new": np.array([u.new_target for u in ups]).reshape(-1, self.m),
            "update_gain": np.array([u.gain for u in ups]),
            "recent_step": np.array([mv.step for mv in self.recent], dtype=np.int64),
            "recent_x": np.array([mv.x for mv in self.recent]).reshape(-1, self.n),
            "recent_y": np.array([mv.y for mv in self.recent]).reshape(-1, self.m),
            "recent_x_next": np.array([mv.x_next for mv in self.recent]).reshape(-1, self.n),
        }

    def load_arrays(self, arrays: dict[str, NDArray[np.generic]]) -> None:
        """Replace the contents with :meth:`to_arrays` output.

        Parameters
        ----------
        arrays
            What :meth:`to_arrays` gave, by name.
        """
        self._index.clear()
        cells = np.asarray(arrays["cells"], dtype=np.int64)
        self._empty(max(16, len(cells)))
        for cell, target, gain in zip(cells, arrays["targets"], arrays["gains"], strict=True):
            i = self._append(tuple(int(v) for v in cell))
            self._set(i, target, gain)
        if "evidence" in arrays:  # older checkpoints weigh no clicks
            self._evidence[: len(cells)] = np.asarray(arrays["evidence"], dtype=np.float64)
        self.updates.clear()
        for step, cell, rule, old, new, gain in zip(
            arrays["update_step"], arrays["update_cell"], arrays["update_rule"],
            arrays["update_old"], arrays["update_new"], arrays["update_gain"], strict=True,
        ):
            old_t = None if np.isnan(old[0]) else tuple(float(v) for v in old)
            self.updates.append(Update(int(step), tuple(int(v) for v in cell),
                                       RULES[int(rule)], old_t,
                                       tuple(float(v) for v in new), float(gain)))
        self.recent.clear()
        if "recent_step" in arrays:  # older checkpoints remember no moves
            for step, x, y, xn in zip(arrays["recent_step"], arrays["recent_x"],
                                      arrays["recent_y"], arrays["recent_x_next"], strict=True):
                self.remember(Move(int(step), np.asarray(x, dtype=np.float64),
                                   np.asarray(y, dtype=np.float64),
                                   np.asarray(xn, dtype=np.float64)))


def _grow(arr: Any, cap: int) -> Any:
    out = np.zeros((cap, *arr.shape[1:]), dtype=arr.dtype)
    out[: len(arr)] = arr
    return out
