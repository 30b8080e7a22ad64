"""Simulated people: seeded teachers that click as real people do (6.5).

Real people click late (0.2 to 1 s after the move, and their delay varies), comment on a
few percent of steps, sometimes click wrongly, and judge the robot's *movement* rather than
its position: in the thesis's tests (6.5.2) they rewarded progress towards what they
wanted. This module gives such people as ordinary :class:`~uwl.teacher.Teacher` objects on
any plant with a reward surface or a goal; each is seeded, so a run is repeatable.

A person is a :class:`Person`: a *judgement* of each move (:class:`Judge`), a share of steps
commented on, a share of wrong clicks, and the patience not to comment on a robot that
stands still away from the goal. The kinds of person of the preference-learning benchmark
B-Pref (Lee et al. 2021, "B-Pref: Benchmarking Preference-Based Reinforcement Learning")
are judgements and settings of it, built by :func:`make_person`:

``oracle``
    clicks the sign of the progress, always right;
``mistaken``
    the oracle, with a share ``wrong`` of clicks flipped;
``myopic``
    judges the recent moves, each earlier one discounted by ``gamma`` (B-Pref's myopic
    teacher weights the end of a segment most);
``skipping``
    says nothing while the robot is far from anything it wants: neither end of the move
    is on the reward slope (B-Pref skips queries where both segments are poor);
``equal``
    says nothing when a move's progress is too small to tell (B-Pref's equal-when-close).

:class:`Late` makes any teacher click late by a delay drawn per click from a
:class:`ReactionDelay` in seconds, turned into steps by the plant's time step. It composes
with :class:`~uwl.teacher.Sparse`, :class:`~uwl.teacher.Noisy` and the others; on a step
where no click falls due every wrapper answers 0, which the learner reads as no comment.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from uwl.checks import FloatArray, as_number, as_seed
from uwl.errors import UwlInputError
from uwl.teacher import Teacher, TeacherWrapper, finite_signal, generator_state

Progress = Callable[[FloatArray, FloatArray], float]
"""How much a move from ``x`` to ``x_next`` brought the robot towards what the person wants;
positive is better."""
Kind = Literal["oracle", "mistaken", "myopic", "skipping", "equal"]
KINDS: tuple[str, ...] = ("oracle", "mistaken", "myopic", "skipping", "equal")
"""The kinds of person :func:`make_person` builds (B-Pref's teachers)."""


def _fraction(name: str, value: float) -> float:
    try:
        return as_number(name, value, 0.0, 1.0)
    except UwlInputError:
        raise UwlInputError(f"{name} must be a fraction in [0, 1], got {value!r}") from None


# -- what the person judges -------------------------------------------------------------------
def reward_progress(reward: Callable[[FloatArray], float]) -> Progress:
    """Progress as the change of a reward surface, ``r(x_next) - r(x)`` (5.2).

    Parameters
    ----------
    reward
        The reward surface, e.g. a plant's ``reward`` method.

    Returns
    -------
    Progress
        The reward change of a move.
    """
    def progress(x: FloatArray, x_next: FloatArray) -> float:
        return float(reward(x_next)) - float(reward(x))
    return progress


def goal_progress(cost: Callable[[FloatArray], float]) -> Progress:
    """Progress as the fall of a cost to go, ``cost(x) - cost(x_next)``.

    Parameters
    ----------
    cost
        What is left to go from a state, e.g. :func:`distance_to` a goal, or the length of
        a route around an obstacle.

    Returns
    -------
    Progress
        How much nearer a move brought the robot.
    """
    def progress(x: FloatArray, x_next: FloatArray) -> float:
        return float(cost(x)) - float(cost(x_next))
    return progress


def distance_to(goal: FloatArray | tuple[float, ...]) -> Callable[[FloatArray], float]:
    """The straight-line distance from a state to ``goal``, a cost for :func:`goal_progress`.

    Parameters
    ----------
    goal
        The state the person wants, in the plant's units.

    Returns
    -------
    callable
        ``x -> |x - goal|``.
    """
    g = np.asarray(goal, dtype=np.float64)

    def cost(x: FloatArray) -> float:
        return float(np.linalg.norm(np.asarray(x, dtype=np.float64) - g))
    return cost


@dataclass
class Judge:
    """A person's judgement of one move: +1 (good), -1 (bad) or 0 (cannot tell).

    A move that ends where the person wants the robot (``settled``) is good; else a move
    whose progress is within ``equal_within`` of nothing cannot be told; else it is good
    when its progress is at least ``threshold``, bad otherwise. With ``gamma`` the person is
    myopic over a horizon of moves: the progress judged is the sum of the last ``horizon``
    moves' progress, each earlier one discounted by ``gamma``.

    Parameters
    ----------
    progress
        The progress of a move (:func:`reward_progress`, :func:`goal_progress`).
    threshold
        The least progress that is good; 0 with ``equal_within=0`` clicks the sign.
    equal_within
        Progress of magnitude at most this is not judged (0 is judged then only when it is
        exactly 0); ``None`` judges every move.
    settled
        Where the person wants the robot: a move ending there is good whatever its progress.
    gamma
        Myopia: the discount of earlier moves; ``None`` judges the last move alone.
    horizon
        The moves a myopic person looks back over.
    """

    progress: Progress
    threshold: float = 0.0
    equal_within: float | None = 0.0
    settled: Callable[[FloatArray], bool] | None = None
    gamma: float | None = None
    horizon: int = 5

    def __post_init__(self) -> None:
        if self.equal_within is not None and not self.equal_within >= 0:
            raise UwlInputError(f"equal_within must be >= 0 or None, got {self.equal_within}")
        if self.gamma is not None:
            _fraction("gamma", self.gamma)
        if self.horizon < 1:
            raise UwlInputError(f"horizon must be at least 1, got {self.horizon}")
        self._recent: list[float] = []

    def begin_walk(self) -> None:
        """Forget the moves of the last walk (a myopic person's memory)."""
        self._recent = []

    def __call__(self, x: FloatArray, x_next: FloatArray) -> float:
        """The judgement of the move from ``x`` to ``x_next``.

        Parameters
        ----------
        x
            The state before the move.
        x_next
            The state after it.

        Returns
        -------
        float
            1.0, -1.0 or 0.0.
        """
        p = self.progress(x, x_next)
        if self.gamma is not None:  # the newest move counts fully, each earlier one less
            self._recent = [p, *self._recent[: self.horizon - 1]]
            p = float(sum(v * self.gamma ** i for i, v in enumerate(self._recent)))
        if self.settled is not None and self.settled(x_next):
            return 1.0
        if self.equal_within is not None and abs(p) <= self.equal_within:
            return 0.0
        return 1.0 if p >= self.threshold else -1.0


# -- the person -------------------------------------------------------------------------------
class Person(Teacher):
    """A person with two buttons who comments on a random share of the robot's moves.

    Each step is drawn for comment with probability ``comment_rate``. A comment due while
    the robot stands (moved less than ``still``) away from where the person wants it waits
    for its next move: the person comments on movement, and over a walk about
    ``comment_rate`` of the steps are still commented on. The click is the :class:`Judge`'s
    answer, flipped with probability ``wrong``; a move the judge cannot tell, or one the
    person skips (``skip``), uses the comment up and answers 0. A satisfied person
    (:attr:`teaching` false) is silent. On every step without a comment the answer is 0.

    Parameters
    ----------
    judge
        How the person judges a move.
    comment_rate
        The share of steps commented on, in [0, 1].
    wrong
        The share of clicks that are wrong, in [0, 1].
    seed
        Seeds which steps are commented on and which clicks are wrong.
    still
        The shortest move (in the state's units) the person comments on away from where
        they want the robot; 0 comments on every step drawn.
    skip
        Moves the person says nothing about (B-Pref's skipping teacher).

    Raises
    ------
    UwlInputError
        If a share is not in [0, 1] or ``still`` is negative.
    """

    binary = True

    def __init__(self, judge: Judge, comment_rate: float = 1.0, wrong: float = 0.0,
                 seed: int = 0, still: float = 0.0,
                 skip: Callable[[FloatArray, FloatArray], bool] | None = None):
        self.judge = judge
        self.comment_rate = _fraction("comment_rate", comment_rate)
        self.wrong = _fraction("wrong", wrong)
        if not still >= 0.0:
            raise UwlInputError(f"still must be >= 0, got {still}")
        self.still = float(still)
        self.skip = skip
        self.seed = as_seed("seed", seed)
        self.rng = np.random.default_rng(self.seed)
        self.teaching = True
        """Whether the person still gives feedback; false once they are satisfied."""
        self.pending = 0
        """Comments due, waiting for the robot to move."""
        self.counts = {"steps": 0, "rewarding": 0, "penalising": 0, "wrong": 0, "silent": 0}
        """Steps seen while teaching, clicks of each sign, wrong clicks, comments that
        came out as no click."""

    def begin_walk(self) -> None:
        """Start a walk: a myopic judge forgets the last one; comments due are kept."""
        self.judge.begin_walk()

    def state(self) -> dict[str, Any]:
        """The person's state: the generator, comments due, counts and the judge's memory.

        Returns
        -------
        dict
            JSON values, for :meth:`restore`.
        """
        return {**super().state(), "rng": self.rng.bit_generator.state,
                "teaching": self.teaching, "pending": self.pending,
                "counts": dict(self.counts), "recent": list(self.judge._recent)}

    def _restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        super()._restorer(state)
        rng = generator_state(self.rng, state["rng"])
        teaching, pending, counts = state["teaching"], state["pending"], state["counts"]
        if not isinstance(teaching, bool):
            raise UwlInputError(f"teaching is {teaching!r}, expected true or false")
        if isinstance(pending, bool) or not isinstance(pending, int) or pending < 0:
            raise UwlInputError(f"pending is {pending!r}, expected a whole number >= 0")
        if not isinstance(counts, dict) or set(counts) != set(self.counts) or any(
                isinstance(v, bool) or not isinstance(v, int) or v < 0
                for v in counts.values()):
            raise UwlInputError(f"counts {counts!r} are not the person's counts")
        recent = [float(v) for v in state["recent"]]
        if len(recent) > self.judge.horizon or not all(math.isfinite(v) for v in recent):
            raise UwlInputError(f"the judge's recent progress {recent} is not finite "
                                f"within a horizon of {self.judge.horizon}")

        def apply() -> None:
            rng()
            self.teaching, self.pending = teaching, pending
            self.counts = dict(counts)
            self.judge._recent = recent
        return apply

    def at_goal(self, x: FloatArray) -> bool:
        """Whether the robot at ``x`` is where the person wants it (the judge's ``settled``).

        Parameters
        ----------
        x
            A state.

        Returns
        -------
        bool
            False when the judge knows no such place.
        """
        return self.judge.settled is not None and bool(self.judge.settled(x))

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The click for the move from ``x`` to ``x_next``, or 0 on a step not commented on.

        Parameters
        ----------
        x
            The state before the move.
        x_next
            The state after it.

        Returns
        -------
        float
            1.0, -1.0, or 0.0 for no comment.
        """
        if not self.teaching:
            return 0.0
        self.counts["steps"] += 1
        judged = self.judge(x, x_next) if self.judge.gamma is not None else None
        if self.rng.random() < self.comment_rate:
            self.pending += 1
        if self.pending == 0:
            return 0.0
        moved = float(np.linalg.norm(np.asarray(x_next) - np.asarray(x)))
        if moved < self.still and not self.at_goal(x_next):
            return 0.0  # nothing moved: the patient person waits for the next move
        self.pending -= 1
        click = judged if judged is not None else self.judge(x, x_next)
        if self.skip is not None and self.skip(x, x_next):
            click = 0.0
        if self.rng.random() < self.wrong and click != 0.0:
            click = -click
            self.counts["wrong"] += 1
        key = "rewarding" if click > 0 else "penalising" if click < 0 else "silent"
        self.counts[key] += 1
        return click


# -- late clicks -------------------------------------------------------------------------------
@dataclass(frozen=True)
class ReactionDelay:
    """How late a person clicks: uniform between ``low_s`` and ``high_s`` seconds.

    People press a button 0.2 to 1 s after the move they mean, and not always equally late;
    the delay is drawn afresh for every click.

    Parameters
    ----------
    low_s, high_s
        The shortest and longest delay, in seconds, ``0 <= low_s <= high_s``.
    """

    low_s: float = 0.2
    high_s: float = 1.0

    def __post_init__(self) -> None:
        low = as_number("low_s", self.low_s, 0.0)
        if not low <= as_number("high_s", self.high_s, 0.0):
            raise UwlInputError(f"a reaction delay needs 0 <= low_s <= high_s, got "
                                f"low_s={self.low_s}, high_s={self.high_s}")

    def steps(self, dt: float, rng: np.random.Generator) -> int:
        """One click's delay in whole steps: a draw in seconds over ``dt``, rounded.

        Parameters
        ----------
        dt
            The plant's time step (s), ``> 0``.
        rng
            The generator drawn from.

        Returns
        -------
        int
            The delay in steps, from ``round(low_s / dt)`` to ``round(high_s / dt)``.
        """
        return round(rng.uniform(self.low_s, self.high_s) / dt)

    def weights(self, dt: float) -> FloatArray:
        """The chance of each delay in steps, ``0 .. round(high_s / dt)``: a credit window.

        Parameters
        ----------
        dt
            The plant's time step (s), ``> 0``.

        Returns
        -------
        FloatArray
            ``w[d]``, the probability that a click comes ``d`` steps late; sums to 1.
        """
        top = round(self.high_s / dt)
        w = np.zeros(top + 1)
        if self.high_s == self.low_s:
            w[round(self.low_s / dt)] = 1.0
            return w
        span = self.high_s - self.low_s
        for d in range(top + 1):  # the share of [low, high] that rounds to d steps
            lo, hi = max(self.low_s, (d - 0.5) * dt), min(self.high_s, (d + 0.5) * dt)
            w[d] = max(hi - lo, 0.0) / span
        share: FloatArray = w / w.sum()
        return share

    def credit_window(self, dt: float, keep: float = 1.0) -> tuple[float, ...]:
        """Credit weights for the learner (``LearnerConfig.credit_weights``): weight 1 on
        each delay at least ``keep`` times as likely as the likeliest, 0 elsewhere.

        With ``keep=1`` only the likeliest delays get a click's credit: for 0 to 3 s in
        1 s steps, the delays 1 and 2, ``(0, 1, 1)``. Measured on the one-peak plant with
        a person commenting on 5% of steps, 10% wrong, this did better than weighting
        every delay by its chance (:meth:`weights`), which also credits the move the
        click is heard on and the oldest one, with the thesis's latest-click-wins
        memory; with evidence per cell (``LearnerConfig.click_evidence``) the chances
        did better (``docs/choices.md``).

        Parameters
        ----------
        dt
            The plant's time step (s), ``> 0``.
        keep
            The least chance, as a share of the largest, of a delay that gets credit.

        Returns
        -------
        tuple of float
            One weight per delay in steps, from 0, ending at the last delay credited.
        """
        _fraction("keep", keep)
        w = self.weights(dt)
        chosen = [1.0 if v >= keep * w.max() - 1e-12 else 0.0 for v in w]
        while chosen[-1] == 0.0:
            chosen.pop()
        return tuple(chosen)


class Late(TeacherWrapper):
    """Clicks late: each answer comes a delay drawn from ``delay`` after the move it is about.

    The learner cannot tell, so it hears the click on a later move, as it would from a
    slow person. A click is delivered on the step it falls due; when two fall due on one
    step the later waits a step (one button press at a time). On steps where nothing falls
    due the answer is 0. Nothing carries over from one walk to the next: clicks still
    pending when a walk ends are dropped by :meth:`begin_walk`.

    Parameters
    ----------
    teacher
        The teacher whose answers are delayed; its :attr:`~uwl.teacher.Teacher.binary` is
        kept.
    delay
        The reaction delay, in seconds.
    dt
        The plant's time step (s), which turns seconds into steps.
    seed
        Seed of the wrapper's generator, drawn from once per non-zero answer.

    Raises
    ------
    UwlInputError
        If ``dt`` is not positive.
    """

    def __init__(self, teacher: Teacher, delay: ReactionDelay, dt: float, seed: int = 0):
        super().__init__(teacher)
        self.delay = delay
        self._delay = delay  # typed as the person's delay, for its draws
        self.dt = as_number("dt (s)", dt, 0.0, low_open=True)
        self.rng = np.random.default_rng(as_seed("seed", seed))
        self._t = 0
        self._due: list[tuple[int, int, float]] = []  # (due step, order given, click)
        self.lags: list[int] = []
        """The delay in steps of every click delivered, in order."""

    def begin_walk(self) -> None:
        """Start a walk: drop the clicks still pending from the last one."""
        super().begin_walk()
        self._t = 0
        self._due.clear()

    def _own_state(self) -> dict[str, Any]:
        return {"rng": self.rng.bit_generator.state, "t": self._t,
                "due": [list(d) for d in self._due], "lags": list(self.lags)}

    def _own_restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        rng = generator_state(self.rng, state["rng"])
        t = state["t"]
        if isinstance(t, bool) or not isinstance(t, int) or t < 0:
            raise UwlInputError(f"the step count t is {t!r}, expected a whole number >= 0")
        due = [(int(d), int(g), finite_signal("a pending click", c))
               for d, g, c in state["due"]]
        if any(g < 0 or g >= t or d < g for d, g, _ in due):
            raise UwlInputError(f"pending clicks {due} do not fit step {t}")
        lags = [int(v) for v in state["lags"]]

        def apply() -> None:
            rng()
            self._t = t
            self._due = due
            self.lags = lags
        return apply

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The click falling due now, about a move some steps ago, else 0.

        Parameters
        ----------
        x
            The state before the move; asked about now, answered later.
        x_next
            The state after the move.

        Returns
        -------
        float
            The earliest-given pending answer due by now, or 0.0.
        """
        signal = self.teacher.feedback(x, x_next)
        t = self._t
        if signal != 0.0:
            self._due.append((t + self._delay.steps(self.dt, self.rng), t, signal))
        self._t = t + 1
        ready = [d for d in self._due if d[0] <= t]
        if not ready:
            return 0.0
        first = min(ready, key=lambda d: (d[0], d[1]))
        self._due.remove(first)
        self.lags.append(t - first[1])
        return first[2]


# -- the kinds ---------------------------------------------------------------------------------
def make_person(kind: Kind, progress: Progress, *, comment_rate: float = 0.05,
                wrong: float = 0.1, delay: ReactionDelay | None = None, dt: float = 1.0,
                seed: int = 0, reward: Callable[[FloatArray], float] | None = None,
                settled: Callable[[FloatArray], bool] | None = None, still: float = 0.0,
                threshold: float = 0.0, close: float = 0.0, gamma: float = 0.7) -> Teacher:
    """A simulated person of one of B-Pref's kinds, late by ``delay`` if given.

    Parameters
    ----------
    kind
        One of :data:`KINDS`: ``oracle`` (never wrong), ``mistaken`` (``wrong`` of clicks
        flipped), ``myopic`` (judges the discounted recent progress), ``skipping``
        (silent where neither end of the move has reward), ``equal`` (silent on progress
        of magnitude at most ``close``).
    progress
        What the person judges (:func:`reward_progress`, :func:`goal_progress`).
    comment_rate
        The share of steps commented on.
    wrong
        The share of wrong clicks, for every kind but ``oracle``.
    delay
        The reaction delay; ``None`` clicks on the move itself.
    dt
        The plant's time step (s).
    seed
        Seeds the person and the delay.
    reward
        The reward surface, which a ``skipping`` person needs.
    settled
        Where the person wants the robot (a move ending there is good).
    still
        The shortest move commented on away from ``settled``.
    threshold
        The least progress that is good (:class:`Judge`); above 0, a move that makes less
        is bad, standing included.
    close
        For ``equal``: progress of magnitude at most this is not judged.
    gamma
        For ``myopic``: the discount of earlier moves.

    Returns
    -------
    Teacher
        The person, wrapped in :class:`Late` when ``delay`` is given.

    Raises
    ------
    UwlInputError
        On an unknown kind, or a ``skipping`` person without ``reward``.
    """
    if kind not in KINDS:
        raise UwlInputError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    judge = Judge(progress, threshold=threshold, settled=settled,
                  equal_within=close if kind == "equal" else 0.0 if threshold == 0 else None,
                  gamma=gamma if kind == "myopic" else None)
    skip = None
    if kind == "skipping":
        if reward is None:
            raise UwlInputError("a skipping person needs the reward surface, got reward=None")
        surface = reward

        def skip(x: FloatArray, x_next: FloatArray) -> bool:
            return float(surface(x)) <= 0.0 and float(surface(x_next)) <= 0.0
    person: Teacher = Person(judge, comment_rate, 0.0 if kind == "oracle" else wrong, seed,
                             still, skip)
    if delay is not None:
        person = Late(person, delay, dt, seed + 1)
    return person
