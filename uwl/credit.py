"""Credit for clicks a person gives late, sparsely and sometimes wrongly (extends 6-3, 6-4).

The thesis's rules 6-3 and 6-4 write a click straight into the cell it is about: the latest
click wins, whatever the cell held. That is right for a person who clicks on time and never
errs (6.5.2). A person who clicks on a few percent of steps, a second or more late, and
wrongly one time in ten, makes every single click a weak piece of evidence: it may be
about another move of the window (``LearnerConfig.credit_weights``), and it may be wrong.
Two extensions weigh the evidence instead of obeying the latest click:

*Evidence per cell* (``LearnerConfig.click_evidence``). Each cell keeps, beside its target
``μt(x̂)``, the credit ``W(x̂)`` that the clicks written into it have carried so far. A
click whose share of credit for the cell is ``s`` moves the target

    μt(x̂) <- μt(x̂) + s / (W(x̂) + s) · (y - μt(x̂)),    W(x̂) <- min(W(x̂) + s, W_max),

so that, until ``W`` reaches ``W_max``, the target is the credit-weighted mean of every
move clicked for in the cell, ``Σ s_i y_i / Σ s_i``: one wrong or mis-credited click among
``n`` moves it ``1/(n+1)`` of the way, not all of it. The cap ``W_max`` keeps the newest
click's weight at least ``s / (W_max + s)``, so that a cell still follows a person who
changes their mind. A cell that held nothing takes the first click whole, as 6-3 does.

*Penalties heard on one move* (``LearnerConfig.penalty_credit``). People reward progress
(6.5.2); a penalty is both rarer and, among the clicks of a mistaken person, more often
wrong (a tenth of the far more numerous rewards are flipped into penalties), and a late
penalty credited back over the window lands on the moves that came before: on the way
back towards the goal after a bad move, exactly the moves it should not undo. ``"heard"``
credits a penalty to the move it is heard on alone (rule 6-4 as written), rewards still
over the whole window; ``"none"`` learns from rewards alone; ``"window"`` credits both
alike.

*Credit for the moves a person saw* (``LearnerConfig.credit_salience``). People judge
movement (6.5.2), and a move too small to see is not what a late click was about: a robot
that creeps a few millimetres a step and then probes is clicked for the probe. The delay's
chance of each move of the window is weighted by the move's size over the largest move's
in the window, to the power ``p``,

    s_d ∝ w_d · (|Δx_d| / max_j |Δx_j|)^p,

each size measured in memory cells per axis, and the shares are scaled so that the
likeliest move gets the click whole; a share under :data:`LEAST_SHARE` is no credit. A
window whose moves all stood still keeps the delay's shares: a still robot praised on
its top is praised for standing there.

None of them is in the thesis; at their defaults (``click_evidence=0``,
``penalty_credit="window"``, ``credit_salience=0``) rules 6-3 and 6-4 are exactly as before.
"""

from __future__ import annotations

import math
from typing import Literal, TypeVar

from uwl.errors import UwlInputError

PenaltyCredit = Literal["window", "heard", "none"]
PENALTY_CREDITS: tuple[str, ...] = ("window", "heard", "none")
"""How a penalising click is credited: over the window, to the move heard on, or not."""

M = TypeVar("M")

LEAST_SHARE = 1e-3
"""A share of a click's credit below this, after :func:`salient`, is no credit: a cell
that holds nothing takes a click's move whole, whatever its share, so a move the person
cannot have seen must not be written at all."""


def evidence_step(weight: float, share: float, cap: float) -> tuple[float, float]:
    """One click's step of a cell's credit-weighted mean.

    Parameters
    ----------
    weight
        ``W(x̂)``, the credit the cell's clicks carried so far, ``>= 0`` (0 for a new cell).
    share
        ``s``, this click's share of credit for the cell, in (0, 1].
    cap
        ``W_max > 0``, the most credit a cell keeps.

    Returns
    -------
    rate, weight
        ``s / (W + s)``, the share of the way the target moves towards the click's move,
        and the cell's credit after it, ``min(W + s, W_max)``.

    Raises
    ------
    UwlInputError
        If a value is outside its range.
    """
    if not (math.isfinite(weight) and weight >= 0):
        raise UwlInputError(f"a cell's credit must be a number >= 0, got {weight!r}")
    if not 0 < share <= 1:
        raise UwlInputError(f"a click's share must be in (0, 1], got {share!r}")
    if not (math.isfinite(cap) and cap > 0):
        raise UwlInputError(f"the credit cap must be > 0, got {cap!r}")
    return share / (weight + share), min(weight + share, cap)


def penalised(credited: list[tuple[float, M]], heard: M, mode: PenaltyCredit
              ) -> list[tuple[float, M]]:
    """The moves a penalising click is credited to, with their shares.

    Parameters
    ----------
    credited
        The window's moves with their shares (``TrainingMemory.credit``), oldest first.
    heard
        The move the click was heard on.
    mode
        ``"window"``: all of ``credited``; ``"heard"``: the move heard on alone, the
        whole click (rule 6-4); ``"none"``: no move.

    Returns
    -------
    list of (share, move)
        The moves to apply rule 6-4 to.
    """
    if mode == "window":
        return credited
    if mode == "heard":
        return [(1.0, heard)]
    return []


def salient(credited: list[tuple[float, M]], sizes: list[float], power: float
            ) -> list[tuple[float, M]]:
    """A click's shares weighted by the size of each move, so that it reaches the moves the
    person could see (``LearnerConfig.credit_salience``).

    Parameters
    ----------
    credited
        The window's moves with the delay's shares (``TrainingMemory.credit``).
    sizes
        Each move's size (``>= 0``, in memory cells), in the same order.
    power
        ``p >= 0``: 0 leaves the shares as they are, 1 weights them by the size.

    Returns
    -------
    list of (share, move)
        The moves whose share ``w · (size / largest)^p``, over the largest such, is at
        least :data:`LEAST_SHARE`, in order; ``credited`` itself where ``power`` is 0 or
        no move moved.

    Raises
    ------
    UwlInputError
        If the lists differ in length, a size is negative or not finite, or ``power`` is
        negative.
    """
    if len(sizes) != len(credited):
        raise UwlInputError(f"one size per credited move: {len(sizes)} sizes for "
                            f"{len(credited)} moves")
    if not all(math.isfinite(v) and v >= 0 for v in sizes):
        raise UwlInputError(f"move sizes must be finite and >= 0, got {sizes}")
    if not (math.isfinite(power) and power >= 0):
        raise UwlInputError(f"the salience power must be >= 0, got {power!r}")
    largest = max(sizes, default=0.0)
    if power == 0 or largest <= 0:
        return credited
    weighed = [share * (size / largest) ** power for (share, _), size in zip(credited, sizes,
                                                                            strict=True)]
    top = max(weighed)
    return [(w / top, mv) for w, (_, mv) in zip(weighed, credited, strict=True)
            if w / top >= LEAST_SHARE]
