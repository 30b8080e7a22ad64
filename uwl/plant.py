"""The plant: what a control engineer subclasses (Ch. 8.2.1).

A plant has a state ``x`` in a box ``X ⊂ R^n`` and a control ``y`` in
``Y = [-K, K]^m``, or in ``[low, high]^m`` for a control that is not symmetric (a heater of
0 to P watts). It moves by ``x[k+1] = x[k] + g(y[k], x[k])`` (8-5), its inverse model
``h(x, dx)`` gives the control that changes the state by ``dx`` at ``x`` (used by the
secondary rule 8-7), and ``reward(x)`` in [0, 1] scores a state.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray, as_number, as_seed, as_vector, as_whole
from uwl.errors import UwlInputError

StartKind = Literal["any", "slope"]


@dataclass(frozen=True)
class StateMark:
    """A named point of the state space that figures of the state plane mark.

    Parameters
    ----------
    label
        What the point is, as the figure's legend gives it.
    point
        Where it is, one coordinate per state dimension.
    marker
        A matplotlib marker for it (``"o"`` a dot, ``">"`` a triangle pointing to +x).
    """

    label: str
    point: tuple[float, ...]
    marker: str = "o"


class Plant(ABC):
    """Abstract base for plants.

    Subclasses call ``super().__init__(state_low, state_high, control_limit)`` (or
    ``control_low=..., control_high=...`` in place of the limit) and write
    :meth:`g` and :meth:`reward`. They also write :meth:`h`, or declare
    ``has_inverse = False`` as a class attribute, in which case the learner collects
    training data with the primary rule (8-6) alone. A subclass that does neither fails
    when it is built.

    Parameters
    ----------
    state_low, state_high
        The state box ``X``, one bound per state dimension (n of each).
    control_limit
        The limit ``K`` of each control axis (m of them), so ``y`` lies in ``[-K, K]``.
    control_low, control_high
        In place of ``control_limit``, the lowest and highest control of each axis, as a
        gymnasium ``Box`` has them: ``y`` lies in ``[control_low, control_high]``. The
        learner works around the range's centre, with ``K`` half its span.

    Raises
    ------
    UwlInputError
        If the box or the control range is not finite and ordered, or both ``control_limit``
        and ``control_low``/``control_high`` are given.
    """

    has_inverse: bool = True
    """Whether :meth:`h` is available; ``False`` restricts the learner to rule 8-6 and the
    parts that do not need ``h`` (:mod:`uwl.parts`)."""
    dt: float = 1.0
    """The time step in seconds: one call of :meth:`step`. The learner reads it to turn a
    person's reaction delay into steps (:func:`uwl.recipes.credit_of`)."""
    reward_top: float = 1.0
    """The top reward step: a state with this reward is at the goal."""
    state_labels: tuple[str, ...] | None = None
    """Axis labels of the state dimensions for figures, units included; ``None`` labels
    them "state x1", "state x2", ..."""
    state_marks: tuple[StateMark, ...] = ()
    """Points that figures of the state plane mark, e.g. a person at the origin; none by
    default."""
    wraps: tuple[int, ...] = ()
    """The state axes that wrap around their box, as an angle in ``[-π, π)`` does: a step
    past one end comes in at the other (:meth:`confine`), and a difference of states goes
    the short way round (:meth:`difference`). None by default: every axis has walls."""
    control_unit: str | None = None
    """The unit of the control ``y``, which figures of the outputs put on their axis (e.g.
    ``"mm"``); ``None`` leaves the axis without one."""

    def __init__(self, state_low: ArrayLike, state_high: ArrayLike,
                 control_limit: ArrayLike | None = None, *, control_low: ArrayLike | None = None,
                 control_high: ArrayLike | None = None):
        low = np.atleast_1d(np.asarray(state_low, dtype=np.float64))
        high = np.atleast_1d(np.asarray(state_high, dtype=np.float64))
        limit, centre = _control_range(control_limit, control_low, control_high)
        if low.ndim != 1 or low.shape != high.shape:
            raise UwlInputError(
                f"state_low and state_high must be vectors of one length, got shapes "
                f"{low.shape} and {high.shape}"
            )
        if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(low < high)):
            raise UwlInputError(
                f"the state box needs finite bounds with low < high, got {low.tolist()} "
                f"and {high.tolist()}"
            )
        self.state_low: FloatArray = low
        self.state_high: FloatArray = high
        self.control_limit: FloatArray = limit
        """``K``, half the span of each control axis: ``y`` lies in
        ``control_centre ± K``, which is ``[-K, K]`` for symmetric limits."""
        self.control_centre: FloatArray = centre
        """The middle of each control axis's range; zeros for symmetric limits."""
        self.control_low: FloatArray = centre - limit
        """The lowest control of each axis (a gymnasium ``Box``'s ``low``)."""
        self.control_high: FloatArray = centre + limit
        """The highest control of each axis (a ``Box``'s ``high``)."""
        if any(isinstance(a, bool) or not isinstance(a, int | np.integer) or not 0 <= a < low.size
               for a in self.wraps):
            raise UwlInputError(f"wraps must name state axes 0..{low.size - 1}, got "
                                f"{self.wraps!r}")
        if self.has_inverse and type(self).h is Plant.h:
            raise TypeError(f"{type(self).__name__} must define h(x, dx) or declare "
                            "has_inverse = False")

    # -- sizes ---------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of state dimensions."""
        return int(self.state_low.size)

    @property
    def m(self) -> int:
        """Number of control axes."""
        return int(self.control_limit.size)

    # -- the model -------------------------------------------------------------------------
    @abstractmethod
    def g(self, y: FloatArray, x: FloatArray) -> FloatArray:
        """The state increment ``g(y, x)`` of one step (8-5): ``x[k+1] = x[k] + g(y, x)``.

        Parameters
        ----------
        y
            The control, shape ``(m,)``, already clipped to ``[control_low, control_high]``
            (``[-K, K]``) by :meth:`step`.
        x
            The state, shape ``(n,)``.

        Returns
        -------
        numpy.ndarray
            The increment, shape ``(n,)``; :meth:`step` stops the sum at the region's edge.
        """

    def h(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        """The inverse model: the control that changes the state by ``dx`` at ``x``.

        The secondary rule (8-7) asks it for ``h(x', x - x')``, the control that would undo
        a move that lowered the reward.

        Parameters
        ----------
        x
            The state, shape ``(n,)``.
        dx
            The wanted increment, shape ``(n,)``; it need not be one ``g`` can make.

        Returns
        -------
        numpy.ndarray
            The control, shape ``(m,)``; the learner clips it to ``[-K, K]``.

        Raises
        ------
        NotImplementedError
            In a plant that declares ``has_inverse = False``.
        """
        raise NotImplementedError(f"{type(self).__name__} has no inverse model h")

    def loop_move(self, x: FloatArray, y: FloatArray, x_next: FloatArray) -> FloatArray:
        """The part of the move from ``x`` to ``x_next`` that the plant's own loop made,
        whatever ``y`` asked for: a servo taking back the last step's error, say.

        The learner's ``credit_move="realised"``
        (:attr:`uwl.config.LearnerConfig.credit_move`) takes it off the move before it
        asks :meth:`h` which control made the rest. A plant whose every move comes from
        ``y`` adds nothing (the default); one that adds something knows it only for the
        steps it took itself, and adds nothing to any other move it is asked about.

        Parameters
        ----------
        x
            The state the move started from, shape ``(n,)``.
        y
            The control applied, shape ``(m,)``.
        x_next
            The state it went to, shape ``(n,)``.

        Returns
        -------
        numpy.ndarray
            The state's change the loop made on its own, shape ``(n,)``; zeros by default.
        """
        return np.zeros(self.n)

    def step_origin(self, x: FloatArray) -> FloatArray:
        """The state the next step from ``x`` starts from, as far as ``y`` is concerned.

        A plant whose own loop holds the place the last step was to reach (a servo) moves
        the state from that place by ``y``, not from ``x``; a controller that wants the
        state at a goal ``G`` then asks for ``h(o, G - o)`` from the origin ``o`` this
        returns. It is ``x`` itself for a plant whose steps start where the state is (the
        default), and for any state the plant did not step to last.

        Parameters
        ----------
        x
            The state, shape ``(n,)``.

        Returns
        -------
        numpy.ndarray
            The origin, shape ``(n,)``; a copy of ``x`` by default.
        """
        return np.array(x, dtype=np.float64)

    @abstractmethod
    def reward(self, x: FloatArray) -> float:
        """The reward ``r(x)`` in [0, 1] of state ``x`` (3-1).

        Parameters
        ----------
        x
            The state, shape ``(n,)``.

        Returns
        -------
        float
            The reward; :attr:`reward_top` is the goal's step.
        """

    def failed(self, x: FloatArray) -> bool:
        """Whether state ``x`` ends an episode (a fallen pole, say); never, by default.

        Parameters
        ----------
        x
            The state, shape ``(n,)``.

        Returns
        -------
        bool
            ``True`` when the episode ends at ``x``.
        """
        return False

    def succeeded(self, x: FloatArray) -> bool:
        """Whether state ``x`` ends an episode as a success (a car at its flag, a gymnasium
        env's ``terminated`` at its goal); never, by default, and the walk's success is
        then the top reward step held (:func:`uwl.walk.held_top`).

        Parameters
        ----------
        x
            The state, shape ``(n,)``.

        Returns
        -------
        bool
            ``True`` when the episode ends at ``x``, a success.
        """
        return False

    # -- stepping --------------------------------------------------------------------------
    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """The region the state may be in; the state box unless a plant narrows it."""
        return self.state_low, self.state_high

    def step(self, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, bool]:
        """Apply control ``y`` at state ``x``: ``x + g(y, x)`` (8-5), stopped at the region's edge.

        Parameters
        ----------
        x
            The state, shape ``(n,)``.
        y
            The control, shape ``(m,)``; clipped to ``[control_low, control_high]``
            before ``g`` sees it.

        Returns
        -------
        x_next : numpy.ndarray
            The next state, shape ``(n,)``, inside :meth:`bounds`.
        hit_wall : bool
            Whether the region's edge stopped it.

        Raises
        ------
        UwlInputError
            If ``x``, ``y`` or ``g(y, x)`` is not a finite vector of the right length.
        """
        xv = as_vector("state x", x, self.n)
        yv = np.clip(as_vector("control y", y, self.m), self.control_low, self.control_high)
        return self.confine(xv + as_vector("g(y, x)", self.g(yv, xv), self.n))

    def confine(self, raw: FloatArray) -> tuple[FloatArray, bool]:
        """A state a step reached, put into the region: stopped at its edge, or on an axis
        of :attr:`wraps`, brought round into the box.

        Parameters
        ----------
        raw
            ``x + g(y, x)``, shape ``(n,)``.

        Returns
        -------
        x_next : numpy.ndarray
            The state inside :meth:`bounds`.
        hit_wall : bool
            Whether an edge stopped it (a wrap is not a wall).
        """
        low, high = self.bounds()
        if not self.wraps:
            x_next = np.clip(raw, low, high)
            return x_next, bool(np.any(x_next != raw))
        axes = list(self.wraps)
        turned = raw.copy()
        span = self.state_high[axes] - self.state_low[axes]
        turned[axes] = self.state_low[axes] + np.mod(raw[axes] - self.state_low[axes], span)
        x_next = np.clip(turned, low, high)
        return x_next, bool(np.any(x_next != turned))

    def difference(self, x: FloatArray, x_next: FloatArray) -> FloatArray:
        """``x_next - x``; on an axis of :attr:`wraps`, the short way round.

        Parameters
        ----------
        x, x_next
            Two states, shape ``(n,)``.

        Returns
        -------
        numpy.ndarray
            The change from ``x`` to ``x_next``, shape ``(n,)``.
        """
        d: FloatArray = x_next - x
        if self.wraps:
            axes = list(self.wraps)
            span = self.state_high[axes] - self.state_low[axes]
            d[axes] = np.mod(d[axes] + span / 2.0, span) - span / 2.0
        return d

    def sample_start(self, rng: np.random.Generator, where: StartKind = "any") -> FloatArray:
        """Draw a start state in the allowed region.

        Parameters
        ----------
        rng
            The generator to draw from; the same state of it gives the same start.
        where
            ``"any"``: uniform over :meth:`bounds`. ``"slope"``: draws until the reward is
            strictly between 0 and the top step, so that the first moves meet feedback
            (5.4.1).

        Returns
        -------
        numpy.ndarray
            The start state, shape ``(n,)``.

        Raises
        ------
        UwlInputError
            If 100,000 draws found no state on the reward slope.
        """
        low, high = self.bounds()
        if where == "any":
            return rng.uniform(low, high)
        for _ in range(100_000):
            x = rng.uniform(low, high)
            if 0.0 < self.reward(x) < self.reward_top:
                return x
        raise UwlInputError(f"{type(self).__name__}: found no state on the reward slope")


@dataclass
class PlantCheck:
    """What :func:`check_plant` found: ``ok`` when ``problems`` is empty."""

    plant: str
    """The plant's class name."""
    samples: int
    """The (state, control) pairs tried."""
    problems: list[str] = field(default_factory=list)
    """One sentence per problem found; empty when the plant passed."""
    max_inverse_error: float | None = None
    """The largest ``|h(x, g(y, x)) - y| / K`` seen; ``None`` for a plant without ``h``."""

    @property
    def ok(self) -> bool:
        """Whether the plant passed every check."""
        return not self.problems


def check_plant(
    plant: Plant, seed: int = 0, samples: int = 64, tolerance: float = 1e-6, strict: bool = True
) -> PlantCheck:
    """Check a plant the way the learner will use it.

    Checks the box and the control limits, that ``g`` returns finite vectors of the
    state's shape, that rewards lie in [0, 1], that ``step`` keeps the state in the
    region and is deterministic, and, where ``h`` exists, that ``h(x, g(y, x))``
    recovers ``y`` to ``tolerance`` relative to the control limit.

    Parameters
    ----------
    plant
        The plant to check.
    seed
        Seed for the random states and controls.
    samples
        How many random (state, control) pairs to try.
    tolerance
        Largest accepted ``|h(x, g(y, x)) - y| / K``.
    strict
        Raise :class:`AssertionError` listing the problems, rather than only reporting them.

    Returns
    -------
    PlantCheck
        The problems found and the largest inverse-model error.

    Raises
    ------
    AssertionError
        With ``strict`` (the default), if any check failed.
    UwlInputError
        If ``seed``, ``samples`` or ``tolerance`` is not a whole number >= 0, a whole
        number >= 1 or a finite number >= 0.
    """
    seed = as_seed("seed", seed)
    samples = as_whole("samples", samples, 1)
    tolerance = as_number("tolerance", tolerance, 0.0)
    rng = np.random.default_rng(seed)
    report = PlantCheck(plant=type(plant).__name__, samples=samples)
    problems = report.problems
    low, high = plant.bounds()
    if low.shape != (plant.n,) or high.shape != (plant.n,):
        problems.append(f"bounds() must give two vectors of shape ({plant.n},)")
    worst = 0.0
    for i in range(samples):
        x = rng.uniform(low, high)
        y = rng.uniform(plant.control_low, plant.control_high)
        try:
            dx = np.asarray(plant.g(y, x), dtype=np.float64)
            if dx.shape != (plant.n,) or not np.all(np.isfinite(dx)):
                problems.append(f"g(y, x) gave {dx!r}, expected a finite vector of shape "
                                f"({plant.n},)")
                break
            r = float(plant.reward(x))
            if not 0.0 <= r <= 1.0:
                problems.append(f"reward({x.tolist()}) = {r}, expected a value in [0, 1]")
                break
            x1, _ = plant.step(x, y)
            x2, _ = plant.step(x, y)
            if not np.array_equal(x1, x2):
                problems.append("step(x, y) is not deterministic")
                break
            if np.any(x1 < low) or np.any(x1 > high):
                problems.append(f"step left the region: {x1.tolist()}")
                break
            if plant.has_inverse:
                y_back = np.asarray(plant.h(x, dx), dtype=np.float64)
                if y_back.shape != (plant.m,):
                    problems.append(f"h(x, dx) gave shape {y_back.shape}, expected ({plant.m},)")
                    break
                err = float(np.max(np.abs(y_back - y) / plant.control_limit))
                worst = max(worst, err)
        except Exception as exc:  # a user's plant may raise anything: report it
            problems.append(f"sample {i}: {type(exc).__name__}: {exc}")
            break
    if plant.has_inverse:
        report.max_inverse_error = worst
        if worst > tolerance:
            problems.append(f"h does not invert g: max |h(x, g(y, x)) - y| / K = {worst:.3g} "
                            f"> {tolerance:g}")
    if strict and problems:
        raise AssertionError(f"{report.plant} failed check_plant: " + "; ".join(problems))
    return report


def _control_range(limit: ArrayLike | None, low: ArrayLike | None, high: ArrayLike | None
                   ) -> tuple[FloatArray, FloatArray]:
    """``K`` and the centre of the control range, from a symmetric limit or low and high."""
    if limit is not None and (low is not None or high is not None):
        raise UwlInputError("give control_limit (symmetric, [-K, K]) or control_low and "
                            "control_high, not both")
    if limit is not None:
        k = np.atleast_1d(np.asarray(limit, dtype=np.float64))
        if k.ndim != 1 or not np.all(np.isfinite(k)) or not np.all(k > 0):
            raise UwlInputError(f"control_limit must be a vector of positive limits, got {k}")
        return k, np.zeros_like(k)
    if low is None or high is None:
        raise UwlInputError("a plant needs its control range: control_limit K for [-K, K], "
                            "or control_low and control_high")
    lo = np.atleast_1d(np.asarray(low, dtype=np.float64))
    hi = np.atleast_1d(np.asarray(high, dtype=np.float64))
    if lo.ndim != 1 or lo.shape != hi.shape or not (
            np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo < hi)):
        raise UwlInputError(f"control_low and control_high must be finite vectors of one "
                            f"length with low < high, got {lo.tolist()} and {hi.tolist()}")
    return (hi - lo) / 2.0, (hi + lo) / 2.0
