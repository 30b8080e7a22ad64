"""Teachers: where the learner's feedback ΔR comes from.

A teacher watches one move, from ``x`` to ``x_next``, and answers with ΔR. The reward
teacher answers with the change of a reward surface, ``r(x_next) - r(x)`` (5.2); the click
teacher answers as a person with two buttons does, with -1, 0 or 1 (6.5). Wrappers make
any teacher sparse, late or wrong, which is how real people teach: in the thesis's tests
they commented on 8.4% of steps. Simulated people, with reaction delays in seconds and the
kinds of person of the preference-learning literature, are in :mod:`uwl.people`. On a step
without feedback every teacher and wrapper answers 0, which the learner reads as no
comment.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from uwl.checks import FloatArray, as_number, as_reward, as_seed
from uwl.errors import UwlInputError

RewardFunction = Callable[[FloatArray], float]


class DelayDistribution(Protocol):
    """How late a teacher's answers come, as a teacher declares it
    (:class:`uwl.people.ReactionDelay` is one)."""

    @property
    def low_s(self) -> float:
        """The shortest delay (s)."""
        ...

    @property
    def high_s(self) -> float:
        """The longest delay (s)."""
        ...

    def weights(self, dt: float) -> FloatArray:
        """The chance of each delay in whole steps of ``dt`` seconds, from 0."""
        ...


class Teacher(ABC):
    """Abstract base: ``feedback(x, x_next)`` gives ΔR for the move from ``x`` to ``x_next``."""

    binary: bool = False
    """Whether the feedback is clicks in {-1, 0, 1} (rules 6-3, 6-4) rather than graded."""
    comment_rate: float = 1.0
    """The share of steps the teacher answers on: 1 for a reward, a few percent for a
    person. The learner reads it to choose its recipe (:func:`uwl.recipes.for_teacher`)."""
    delay: DelayDistribution | None = None
    """How late the teacher's answers come, where it says: a person's reaction delay
    (:class:`uwl.people.ReactionDelay`). ``None``: each answer is about the move it is
    heard on. The learner credits clicks over it (:func:`uwl.recipes.credit_of`)."""

    @abstractmethod
    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """ΔR for the move from ``x`` to ``x_next``: the signal of rules 8-6 and 8-7.

        Called once per step, in step order, by the walk runner; a stateful teacher (a
        wrapper drawing random numbers, a delay) advances on every call.

        Parameters
        ----------
        x
            The state before the move, shape ``(n,)``, in the plant's units.
        x_next
            The state after the move, shape ``(n,)``.

        Returns
        -------
        float
            ΔR: a reward change in [-1, 1], or, for a teacher whose :attr:`binary` is true,
            a click in {-1, 0, 1}; 0 means no comment on this move.
        """

    def begin_walk(self) -> None:  # noqa: B027 - a hook, empty by default
        """Called by the walk runner before each walk; a wrapper clears what it holds."""

    def state(self) -> dict[str, Any]:
        """The teacher's own state, as JSON values: what a checkpoint keeps of it.

        A teacher that draws random numbers or holds answers back keeps them here, so
        that a run resumed from a checkpoint (:meth:`uwl.Learner.save` with ``teacher``)
        goes on exactly as one that never stopped. A wrapper's state holds the wrapped
        teacher's under ``"inner"``.

        Returns
        -------
        dict
            ``{"kind": class name, ...}``; JSON-serialisable.
        """
        return {"kind": type(self).__name__}

    def restore(self, state: dict[str, Any]) -> None:
        """Take back a state that :meth:`state` gave, on a teacher built the same way.

        Parameters
        ----------
        state
            What :meth:`state` returned (perhaps through a JSON file).

        Raises
        ------
        UwlInputError
            If ``state`` is not one of this kind of teacher (another class, a key missing,
            a bad value); the teacher is then left as it was.
        """
        try:
            apply = self._restorer(state)
        except UwlInputError:
            raise
        except (KeyError, IndexError, TypeError, ValueError, AttributeError) as exc:
            what = f"no {exc}" if isinstance(exc, KeyError) else f"{type(exc).__name__}: {exc}"
            raise UwlInputError(f"not a {type(self).__name__} teacher's state ({what})"
                                ) from exc
        apply()

    def _restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        """Check ``state`` whole and return what applies it: nothing changes before the
        check has passed, so a bad state leaves the teacher as it was."""
        if not isinstance(state, dict) or state.get("kind") != type(self).__name__:
            kind = state.get("kind") if isinstance(state, dict) else state
            raise UwlInputError(f"a state of teacher {kind!r} given to a "
                                f"{type(self).__name__}")
        return _nothing


def _nothing() -> None:
    """What restoring a teacher without a state of its own does."""


def generator_state(rng: np.random.Generator, state: Any) -> Callable[[], None]:
    """Check that ``state`` is a state of ``rng``'s bit generator; return what sets it.

    Parameters
    ----------
    rng
        The generator to be restored.
    state
        A ``bit_generator.state`` dict.

    Returns
    -------
    Callable
        Sets ``rng``'s state when called.

    Raises
    ------
    UwlInputError
        If ``state`` is not a state of that bit generator.
    """
    scratch = type(rng.bit_generator)()
    try:
        scratch.state = state
    except (TypeError, ValueError, KeyError) as exc:
        raise UwlInputError(f"not a {type(scratch).__name__} state ({exc})") from exc

    def apply() -> None:
        rng.bit_generator.state = state
    return apply


class RewardTeacher(Teacher):
    """ΔR = r(x_next) - r(x), the change of a reward surface (4-1, 5.2).

    Parameters
    ----------
    reward
        The reward surface ``r(x)`` in [0, 1], e.g. a plant's ``reward`` method.
    """

    def __init__(self, reward: RewardFunction):
        self.reward = reward

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """ΔR = r(x_next) - r(x) (5.2): how much the move raised the reward.

        Parameters
        ----------
        x
            The state before the move, shape ``(n,)``.
        x_next
            The state after the move, shape ``(n,)``.

        Returns
        -------
        float
            The reward change, in [-1, 1].

        Raises
        ------
        UwlInputError
            If the reward function gives a value that is not a number in [0, 1].
        """
        r0 = as_reward("reward r(x)", self.reward(x))
        r1 = as_reward("reward r(x_next)", self.reward(x_next))
        return r1 - r0


class ClickTeacher(RewardTeacher):
    """A person with two buttons: 1 when the move raised the reward, -1 when it lowered it.

    It answers 0 when the move left the reward unchanged (on a plateau, say). Feedback in
    {-1, 0, 1} makes the learner use rules 6-3 and 6-4 (6.5) in place of 8-6 and 8-7.

    Parameters
    ----------
    reward
        The reward surface ``r(x)`` in [0, 1] whose change the person judges, e.g. a
        plant's ``reward`` method.
    """

    binary = True

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The click for the move: the sign of ``r(x_next) - r(x)`` (6.5).

        Parameters
        ----------
        x
            The state before the move, shape ``(n,)``.
        x_next
            The state after the move, shape ``(n,)``.

        Returns
        -------
        float
            1.0 if the reward rose, -1.0 if it fell, 0.0 if it did not change.

        Raises
        ------
        UwlInputError
            If the reward function gives a value that is not a number in [0, 1].
        """
        return float(np.sign(super().feedback(x, x_next)))


class TeacherWrapper(Teacher):
    """Base for teachers that alter another teacher's answers.

    Parameters
    ----------
    teacher
        The teacher wrapped; the wrapper takes over its :attr:`~Teacher.binary`,
        :attr:`~Teacher.comment_rate` and :attr:`~Teacher.delay`, and passes
        :meth:`~Teacher.begin_walk` on to it.
    """

    def __init__(self, teacher: Teacher):
        self.teacher = teacher
        self.binary = teacher.binary
        self.comment_rate = teacher.comment_rate
        self.delay = teacher.delay

    def begin_walk(self) -> None:
        self.teacher.begin_walk()

    def state(self) -> dict[str, Any]:
        """The wrapper's state, with the wrapped teacher's under ``"inner"``."""
        return {**super().state(), "inner": self.teacher.state(), **self._own_state()}

    def _own_state(self) -> dict[str, Any]:
        return {}

    def _restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        super()._restorer(state)
        inner = self.teacher._restorer(state["inner"])
        own = self._own_restorer(state)

        def apply() -> None:
            inner()
            own()
        return apply

    def _own_restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        return _nothing


def finite_signal(name: str, value: Any) -> float:
    """``value`` as a float ΔR in [-1, 1], or :class:`UwlInputError` naming it.

    Parameters
    ----------
    name
        What the value is, for the message.
    value
        The value, from a saved teacher's state.

    Returns
    -------
    float
        The value.
    """
    if isinstance(value, bool) or not isinstance(value, int | float) or not -1 <= value <= 1:
        raise UwlInputError(f"{name} is {value!r}, expected a number in [-1, 1]")
    return float(value)


def _fraction(name: str, value: float) -> float:
    try:
        return as_number(name, value, 0.0, 1.0)
    except UwlInputError:
        raise UwlInputError(f"{name} must be a fraction in [0, 1], got {value!r}") from None


class Sparse(TeacherWrapper):
    """Comments on a fraction ``rate`` of steps, chosen at random; silent (ΔR = 0) otherwise.

    The people in the thesis's tests commented on 8.4% of steps (``rate=0.084``). The
    wrapped teacher is asked on every step, so a stateful one (a :class:`Delayed`) keeps
    its own count of moves; each step then keeps its answer with probability ``rate``.

    Parameters
    ----------
    teacher
        The teacher whose answers are thinned; its :attr:`~Teacher.binary` is kept and
        its :attr:`~Teacher.comment_rate` multiplied by ``rate``.
    rate
        The probability in [0, 1] that a step's answer is passed on.
    seed
        Seed of the wrapper's own random generator, so a run is repeatable.

    Raises
    ------
    UwlInputError
        If ``rate`` is not in [0, 1].
    """

    def __init__(self, teacher: Teacher, rate: float, seed: int = 0):
        super().__init__(teacher)
        self.rate = _fraction("rate", rate)
        self.comment_rate = teacher.comment_rate * self.rate
        self.rng = np.random.default_rng(as_seed("seed", seed))

    def _own_state(self) -> dict[str, Any]:
        return {"rng": self.rng.bit_generator.state}

    def _own_restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        return generator_state(self.rng, state["rng"])

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The wrapped teacher's ΔR with probability ``rate``, else 0.

        Parameters
        ----------
        x
            The state before the move, shape ``(n,)``.
        x_next
            The state after the move, shape ``(n,)``.

        Returns
        -------
        float
            The wrapped teacher's answer, or 0.0 when this step goes unremarked.
        """
        signal = self.teacher.feedback(x, x_next)
        return signal if self.rng.random() < self.rate else 0.0


class Noisy(TeacherWrapper):
    """Flips the sign of a fraction ``flip`` of the teacher's non-zero signals.

    A wrong answer, as a person gives who misjudges a move; silence (ΔR = 0) stays silent.

    Parameters
    ----------
    teacher
        The teacher whose answers are corrupted; its :attr:`~Teacher.binary` is kept.
    flip
        The probability in [0, 1] that a non-zero answer has its sign reversed.
    seed
        Seed of the wrapper's own random generator, drawn from only on non-zero answers.

    Raises
    ------
    UwlInputError
        If ``flip`` is not in [0, 1].
    """

    def __init__(self, teacher: Teacher, flip: float, seed: int = 0):
        super().__init__(teacher)
        self.flip = _fraction("flip", flip)
        self.rng = np.random.default_rng(as_seed("seed", seed))

    def _own_state(self) -> dict[str, Any]:
        return {"rng": self.rng.bit_generator.state}

    def _own_restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        return generator_state(self.rng, state["rng"])

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The wrapped teacher's ΔR, its sign reversed with probability ``flip``.

        Parameters
        ----------
        x
            The state before the move, shape ``(n,)``.
        x_next
            The state after the move, shape ``(n,)``.

        Returns
        -------
        float
            ``-ΔR`` for a flipped answer, otherwise ΔR unchanged (always so when ΔR is 0).
        """
        signal = self.teacher.feedback(x, x_next)
        if signal != 0.0 and self.rng.random() < self.flip:
            return -signal
        return signal


class Delayed(TeacherWrapper):
    """Answers ``steps`` steps late: the signal given now is about the move ``steps`` ago.

    The learner cannot tell, so it files the signal under the current move, as it would
    with a slow person, unless told how late clicks come
    (:attr:`uwl.config.LearnerConfig.credit_weights`). Nothing carries over from one walk
    to the next: the first ``steps`` moves of a walk get ΔR = 0, and answers still pending
    when a walk ends are dropped by :meth:`begin_walk`.

    Parameters
    ----------
    teacher
        The teacher whose answers are delayed; its :attr:`~Teacher.binary` is kept.
    steps
        The delay in moves, ``>= 0`` (0 passes answers straight through); a float is
        truncated to a whole number.

    Raises
    ------
    UwlInputError
        If ``steps`` is negative.
    """

    def __init__(self, teacher: Teacher, steps: int):
        super().__init__(teacher)
        if isinstance(steps, bool) or not isinstance(steps, int | float) or not steps >= 0 \
                or not math.isfinite(steps):
            raise UwlInputError(f"delay steps must be a number >= 0, got {steps!r}")
        self.steps = int(steps)
        self._pending: deque[float] = deque()

    def begin_walk(self) -> None:
        super().begin_walk()
        self._pending.clear()

    def _own_state(self) -> dict[str, Any]:
        return {"pending": list(self._pending)}

    def _own_restorer(self, state: dict[str, Any]) -> Callable[[], None]:
        pending = [finite_signal("a pending answer", v) for v in state["pending"]]
        if len(pending) > self.steps:
            raise UwlInputError(f"{len(pending)} pending answers, more than a delay of "
                                f"{self.steps} steps holds")

        def apply() -> None:
            self._pending = deque(pending)
        return apply

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The wrapped teacher's ΔR for the move ``steps`` moves before this one.

        Parameters
        ----------
        x
            The state before the move, shape ``(n,)``; asked about now, answered later.
        x_next
            The state after the move, shape ``(n,)``.

        Returns
        -------
        float
            The answer about the move ``steps`` moves ago in this walk, or 0.0 for each
            of the walk's first ``steps`` moves.
        """
        self._pending.append(self.teacher.feedback(x, x_next))
        if len(self._pending) > self.steps:
            return self._pending.popleft()
        return 0.0
