"""Probes: the moves uwl tries after a quiet spell, so that a flat reward still teaches.

Not in the thesis. Where no feedback has come (ΔR = 0) for a while, the thesis's learner
keeps repeating its output and learns nothing more. A :class:`Prober` counts those quiet
steps; once they reach the wait of the state's memory cell, the next move is a probe: a
move of ``exploration`` K along one control axis (``probe="axes"``, each axis and sign in
turn) or Gaussian noise around the output (``probe="random"``). A probe that finds a better
state (ΔR > 0) resets that cell's wait; a round that finds nothing multiplies it by
``exploration_backoff``, up to ``exploration_max_wait``, so a flat top is probed ever more
rarely and everywhere else is not. The wait is shared by blocks of ``probe_block`` cells
per side, so that a top spread over many cells is not probed afresh in each. Until the
walk has gained any reward, a probe is an excursion: held for up to ``probe_steps`` steps
while nothing comes, so that it crosses a flat area to the slope rather than being pulled
back by the field at once; not with clicks (``binary_feedback``), whose silence says
nothing of the reward. With ``loss_probe``, while a walk is below the best reward it has
reached the wait is the shortest, and a round made there neither backs its block off nor,
by finding the way back up, resets it: a walk that crept off a flat top is not on a top,
whatever the block learnt on the top itself, and a probe that falls off a small top and
is undone does not make the top's block probe afresh.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray
from uwl.config import LearnerConfig
from uwl.errors import UwlInputError
from uwl.teacher import generator_state

Cell = tuple[int, ...]

EXCURSION_GROWTH = 4
"""The longest excursion, as a multiple of ``probe_steps`` (``excursion_growth``)."""


def below_best(level: float, best: float) -> bool:
    """Whether a walk at reward ``level`` is below a ``best`` above where it began: it
    gained reward, then lost some (``loss_probe``).

    Parameters
    ----------
    level
        The walk's reward so far, ``R(x) - R(x_0)``.
    best
        The most of ``level`` the walk has reached.

    Returns
    -------
    bool
        ``best > 0`` and ``level`` below it.
    """
    return best > 0 and level < best - 1e-12


class Prober:
    """The quiet counter, the probe turn, the per-cell back-off and the probe move.

    Parameters
    ----------
    config
        The learner's configuration; the prober reads ``exploration``, ``probe``,
        ``exploration_after``, ``exploration_backoff`` and ``exploration_max_wait``.
    control_limit
        K per control axis: probes are shares of it, and never leave it.
    rng
        Draws the ``"random"`` probes.
    """

    def __init__(self, config: LearnerConfig, control_limit: ArrayLike,
                 rng: np.random.Generator):
        self.config = config
        self.limit: FloatArray = np.asarray(control_limit, dtype=np.float64)
        self.m = int(self.limit.size)
        self.rng = rng
        self.quiet = 0
        """Quiet steps (ΔR = 0) since the last feedback or probe."""
        self.probing: Cell | None = None
        """The cell of the probe the last :meth:`move` chose, until :meth:`feedback`."""
        self.turn = 0
        """Probes that found nothing better; modulo 2m, the next axis and sign."""
        self.lost = True
        """Whether the walk has gained no reward yet, so a quiet state is on a flat area
        away from any top: only there is a probe held for an excursion."""
        self.held: FloatArray | None = None
        """The probe an excursion holds (``probe_steps > 1``), ``None`` outside one."""
        self.remaining = 0
        """The steps the excursion's probe is held for after the current one."""
        self.origin: Cell | None = None
        """The cell an excursion under way started from: its round is that block's."""
        self.walled: Cell | None = None
        """The block where a wall stopped the last move (:meth:`blocked`), else ``None``."""
        self.below = False
        """Whether the walk is below the best reward it has reached (``loss_probe``)."""
        self.from_below = False
        """Whether the last probe was made below the walk's best (``loss_probe``)."""
        self.fails: dict[Cell, int] = {}
        """Per block of cells (:meth:`block`), the probe rounds that found nothing better
        there."""
        self.content: dict[Cell, int] = {}
        """Per block, this walk's praises of a robot that stood there
        (:meth:`content_with`); each backs off the block's wait as a round in
        :attr:`fails` does, until :meth:`new_walk`."""

    @property
    def active(self) -> bool:
        """Whether this prober ever probes (``exploration > 0``)."""
        return self.config.exploration > 0

    def wait(self, cell: Cell) -> float:
        """The quiet steps after which a probe is tried in ``cell``.

        Parameters
        ----------
        cell
            A memory cell.

        Returns
        -------
        float
            ``exploration_after`` times ``exploration_backoff`` to the power of the probe
            rounds that found nothing better there and of this walk's praises of a robot
            that stood there (:meth:`content_with`), at most ``exploration_max_wait``.
        """
        cfg = self.config
        block = self.block(cell)
        if self.walled is not None and block == self.walled:
            return float(cfg.exploration_after)
        if self.below and cfg.loss_probe:
            return float(cfg.exploration_after)
        fails = self.fails.get(block, 0) + self.content.get(block, 0)
        return float(min(cfg.exploration_after * cfg.exploration_backoff ** fails,
                         cfg.exploration_max_wait))

    def block(self, cell: Cell) -> Cell:
        """The block of ``probe_block`` cells per side that ``cell`` shares its wait with.

        Parameters
        ----------
        cell
            A memory cell.

        Returns
        -------
        tuple of int
            The block's index on each axis.
        """
        b = self.config.probe_block
        return cell if b == 1 else tuple(c // b for c in cell)

    def move(self, cell: Cell | None, y: FloatArray) -> FloatArray:
        """The move to make in ``cell`` where the networks say ``y``.

        Parameters
        ----------
        cell
            The state's memory cell; ``None`` where the prober is not :attr:`active`, so
            that a caller need not find the cell of a state it will never probe in.
        y
            The networks' control.

        Returns
        -------
        FloatArray
            ``y`` itself, or a probe once the quiet spell has lasted the cell's wait (then
            :attr:`probing` is the cell until :meth:`feedback`).
        """
        self.probing = None
        if cell is not None and self.held is not None:  # an excursion goes on
            self.probing = cell
            return self.held.copy()
        if cell is not None and self.active and self.quiet >= self.wait(cell):
            self.probing = cell
            self.from_below = self.below
            move = self.probe(y, self.shrink(cell))
            # not for clicks: a person is silent on most steps, so silence does not say
            # that the reward is flat, and an excursion would leave what was taught
            after = self.config.excursion_after
            # or from a plateau where single probes keep finding nothing: cross it
            far = after > 0 and self.fails.get(self.block(cell), 0) >= after
            if (self.config.probe_steps > 1 and (self.lost or far)
                    and not self.config.binary_feedback):
                self.held, self.remaining = move.copy(), self.excursion(cell) - 1
                self.origin = cell
            return move
        return y

    def cancel(self) -> None:
        """End a probe or excursion under way (a new walk, or a move without probes)."""
        self.probing = None
        self.held, self.remaining, self.origin = None, 0, None

    def shrink(self, cell: Cell) -> float:
        """The share of ``exploration`` that a probe in ``cell`` moves.

        Parameters
        ----------
        cell
            A memory cell.

        Returns
        -------
        float
            ``probe_shrink`` to the power of the probe rounds that found nothing better in
            the cell's block, once the walk has gained reward (a top smaller than a probe
            is then found by ever smaller probes, and a probe from a top stays on it); 1
            while the walk has gained none, so that a flat area is crossed at full size;
            with ``probe_growth``, from that many rounds on, 2, 4, ... times it, at most
            the whole of K.
        """
        if self.lost:
            return 1.0
        fails = self.fails.get(self.block(cell), 0)
        grow = self.config.probe_growth
        if grow > 0 and fails >= grow:  # a plateau wider than a probe: a larger step
            return float(min(2.0 ** (fails - grow + 1), 1.0 / self.config.exploration))
        return float(self.config.probe_shrink ** fails)

    def probe(self, y: FloatArray, scale: float = 1.0) -> FloatArray:
        """The probe: in place of (``"axes"``) or around (``"random"``) the output ``y``.

        Parameters
        ----------
        y
            The networks' control.
        scale
            The share of ``exploration`` the probe moves (:meth:`shrink`).

        Returns
        -------
        FloatArray
            ``exploration`` K along the axis and sign of :attr:`turn`, or ``y`` plus
            Gaussian noise of standard deviation ``exploration`` K, clipped to ±K.
        """
        cfg, limit = self.config, self.limit
        if cfg.probe == "axes":
            # one control axis, one sign, in turn: +axis 0, -axis 0, +axis 1, ...; a move of
            # its own, so that an output saturated against a wall can still turn
            turn = self.turn % (2 * self.m)
            step = np.zeros(self.m)
            step[turn // 2] = (1.0 if turn % 2 == 0 else -1.0) * cfg.exploration * scale
            return step * limit
        noise = self.rng.normal(0.0, cfg.exploration * scale, self.m) * limit
        return np.clip(y + noise, -limit, limit)

    def feedback(self, d: float) -> None:
        """Count the step's feedback: after a probe, reset or back off its cell; otherwise
        count a quiet step or end the quiet spell.

        Parameters
        ----------
        d
            The step's feedback ΔR.
        """
        cell = self.probing
        if d > 0:
            self.lost = False
        if cell is None:
            self.quiet = 0 if d != 0 else self.quiet + 1
            return
        self.probing = None
        if self.held is not None:
            if d == 0 and self.remaining > 0:  # nothing found yet: the excursion goes on
                self.remaining -= 1
                return
            self.held, self.remaining = None, 0
            if self.origin is not None:  # the round is the block's it started from
                cell, self.origin = self.origin, None
        self.quiet = 0
        # below the walk's best a round says nothing of the block: a gain there is the way
        # back to a level already reached, a loss is no top's (loss_probe)
        below = self.from_below and self.config.loss_probe
        if d > 0:  # the probe found a better state: probe soon again here
            if not below:
                self.fails.pop(self.block(cell), None)
            return
        self.turn += 1
        if below:
            return
        # a round found nothing better (for "axes": no direction did): wait longer here
        if self.config.probe == "random" or self.turn % (2 * self.m) == 0:
            block = self.block(cell)
            self.fails[block] = self.fails.get(block, 0) + 1

    def content_with(self, cell: Cell) -> None:
        """Back off the probes of ``cell``'s block for the rest of the walk: a person
        praised the robot standing there (``praise_backoff``).

        Parameters
        ----------
        cell
            The memory cell the praised robot stood in.
        """
        block = self.block(cell)
        self.content[block] = self.content.get(block, 0) + 1

    def new_walk(self) -> None:
        """Start a walk: the last walk's :attr:`content` is forgotten, a probe under way
        ends, the walk has gained no reward yet (:attr:`lost`) and is below no best; with
        ``quiet_per_walk``, the quiet spell ends too."""
        if self.config.quiet_per_walk:
            self.quiet = 0
        self.content.clear()
        self.below, self.lost = False, True
        self.cancel()

    def at_level(self, level: float, best: float) -> None:
        """Say where the walk's reward is against the best it has reached
        (``loss_probe``, :func:`below_best`).

        Parameters
        ----------
        level
            The walk's reward so far, ``R(x) - R(x_0)``.
        best
            The most of ``level`` the walk has reached.
        """
        self.below = below_best(level, best)

    def blocked(self, cell: Cell | None) -> None:
        """Say whether the last move was stopped by a wall, and from which cell.

        At a wall the wait is the shortest, whatever the block's back-off, and the walk
        counts as lost, so the next probe there is an excursion away from the wall.

        Parameters
        ----------
        cell
            The memory cell the stopped move started from; ``None`` if it was not stopped.
        """
        self.walled = None if cell is None else self.block(cell)
        if cell is not None:
            self.lost = True

    def excursion(self, cell: Cell) -> int:
        """The steps an excursion from ``cell`` is held for at most.

        Parameters
        ----------
        cell
            A memory cell.

        Returns
        -------
        int
            ``probe_steps`` times one more than the probe rounds that found nothing in the
            cell's block, at most ``EXCURSION_GROWTH`` times ``probe_steps``: a flat area
            wider than one excursion is crossed by the later ones.
        """
        rounds = self.fails.get(self.block(cell), 0) if self.config.excursion_growth else 0
        return self.config.probe_steps * min(1 + rounds, EXCURSION_GROWTH)

    # -- checkpoints ------------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """The counters, the probe under way, the per-block back-offs and the generator,
        as JSON values; :meth:`load` restores them."""
        return {"quiet": self.quiet, "turn": self.turn,
                "probing": _cell_out(self.probing),
                "held": None if self.held is None else self.held.tolist(),
                "remaining": self.remaining, "origin": _cell_out(self.origin),
                "walled": _cell_out(self.walled), "lost": self.lost, "below": self.below,
                "from_below": self.from_below, "fails": _counts_out(self.fails),
                "content": _counts_out(self.content), "rng": self.rng.bit_generator.state}

    def load(self, state: dict[str, Any]) -> None:
        """Restore what :meth:`state` gave, after checking all of it: on a bad state
        nothing is changed.

        Parameters
        ----------
        state
            The JSON values.

        Raises
        ------
        UwlInputError
            Naming the value that is missing or wrong.
        """
        if not isinstance(state, dict):
            raise UwlInputError(f"the prober's state is {state!r}, expected a table")
        missing = sorted(PROBER_KEYS - set(state))
        if missing:
            raise UwlInputError(f"the prober's state has no {', '.join(missing)}")
        held = state["held"]
        if held is not None and not (
                isinstance(held, list) and len(held) == self.m
                and all(_number(v) and math.isfinite(v) for v in held)):
            raise UwlInputError(f"the prober's held is {held!r}, expected null or a "
                                f"control of {self.m} finite numbers")
        try:  # checked on a copy, so that a refused state leaves the generator as it was
            set_rng = generator_state(self.rng, state["rng"])
        except UwlInputError as exc:
            raise UwlInputError(f"the prober's rng is not a generator's state: {exc}") from exc
        quiet, turn = _whole("quiet", state["quiet"]), _whole("turn", state["turn"])
        remaining = _whole("remaining", state["remaining"])
        cells = {k: _cell_in(k, state[k]) for k in ("probing", "origin", "walled")}
        fails, content = _counts_in("fails", state["fails"]), _counts_in("content",
                                                                        state["content"])
        flags = {k: state[k] for k in ("lost", "below", "from_below")}
        for k, v in flags.items():
            if not isinstance(v, bool):
                raise UwlInputError(f"the prober's {k} is {v!r}, expected true or false")
        self.quiet, self.turn, self.remaining = quiet, turn, remaining
        self.probing, self.origin, self.walled = (cells["probing"], cells["origin"],
                                                  cells["walled"])
        self.held = None if held is None else np.array(held, dtype=np.float64)
        self.lost, self.below, self.from_below = (flags["lost"], flags["below"],
                                                  flags["from_below"])
        self.fails, self.content = fails, content
        set_rng()

    def __repr__(self) -> str:
        return (f"Prober(probe={self.config.probe!r}, quiet={self.quiet}, turn={self.turn}, "
                f"cells backed off={len(self.fails)})")


PROBER_KEYS = frozenset({"quiet", "turn", "probing", "held", "remaining", "origin", "walled",
                         "lost", "below", "from_below", "fails", "content", "rng"})
"""The keys of :meth:`Prober.state`."""


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _whole(name: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < 0:
        raise UwlInputError(f"the prober's {name} is {v!r}, expected a whole number >= 0")
    return v


def _cell_out(cell: Cell | None) -> list[int] | None:
    return None if cell is None else list(cell)


def _cell_in(name: str, v: Any) -> Cell | None:
    if v is None:
        return None
    if not isinstance(v, list) or not v:
        raise UwlInputError(f"the prober's {name} is {v!r}, expected null or a cell")
    return tuple(_whole(f"{name} index", i) for i in v)


def _counts_out(counts: dict[Cell, int]) -> list[list[int]]:
    """Per-block counts as JSON rows: the block's indices, then the count."""
    return [[*cell, n] for cell, n in counts.items()]


def _counts_in(name: str, rows: Any) -> dict[Cell, int]:
    """The per-block counts that :func:`_counts_out` wrote."""
    if not isinstance(rows, list) or not all(isinstance(r, list) and len(r) >= 2
                                             for r in rows):
        raise UwlInputError(f"the prober's {name} is {rows!r}, expected rows of a block's "
                            "indices and a count")
    return {tuple(_whole(f"{name} index", v) for v in row[:-1]): _whole(name, row[-1])
            for row in rows}
