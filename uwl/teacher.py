"""Teachers: where the learner's feedback ΔR comes from.

A teacher watches one move, from ``x`` to ``x_next``, and answers with ΔR. The reward
teacher answers with the change of a reward surface, ``r(x_next) - r(x)`` (5.2); the click
teacher answers as a person with two buttons does, with -1, 0 or 1 (6.5). Wrappers make
any teacher sparse, late or wrong, which is how real people teach: in the thesis's tests
they commented on 8.4% of steps.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable

import numpy as np

from uwl.checks import FloatArray, as_reward
from uwl.errors import UwlInputError

RewardFunction = Callable[[FloatArray], float]


class Teacher(ABC):
    """Abstract base: ``feedback(x, x_next)`` gives ΔR for the move from ``x`` to ``x_next``."""

    binary: bool = False
    """Whether the feedback is clicks in {-1, 0, 1} (rules 6-3, 6-4) rather than graded."""

    @abstractmethod
    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """ΔR for the move from ``x`` to ``x_next``."""

    def begin_walk(self) -> None:  # noqa: B027 - a hook, empty by default
        """Called by the walk runner before each walk; a wrapper clears what it holds."""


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
        r0 = as_reward("reward r(x)", self.reward(x))
        r1 = as_reward("reward r(x_next)", self.reward(x_next))
        return r1 - r0


class ClickTeacher(RewardTeacher):
    """A person with two buttons: 1 when the move raised the reward, -1 when it lowered it.

    Feedback in {-1, 0, 1} makes the learner use rules 6-3 and 6-4.
    """

    binary = True

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        return float(np.sign(super().feedback(x, x_next)))


class TeacherWrapper(Teacher):
    """Base for teachers that alter another teacher's answers."""

    def __init__(self, teacher: Teacher):
        self.teacher = teacher
        self.binary = teacher.binary

    def begin_walk(self) -> None:
        self.teacher.begin_walk()


def _fraction(name: str, value: float) -> float:
    if not 0.0 <= value <= 1.0:
        raise UwlInputError(f"{name} must be a fraction in [0, 1], got {value}")
    return float(value)


class Sparse(TeacherWrapper):
    """Comments on a fraction ``rate`` of steps, chosen at random; silent (ΔR = 0) otherwise."""

    def __init__(self, teacher: Teacher, rate: float, seed: int = 0):
        super().__init__(teacher)
        self.rate = _fraction("rate", rate)
        self.rng = np.random.default_rng(seed)

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        signal = self.teacher.feedback(x, x_next)
        return signal if self.rng.random() < self.rate else 0.0


class Noisy(TeacherWrapper):
    """Flips the sign of a fraction ``flip`` of the teacher's non-zero signals."""

    def __init__(self, teacher: Teacher, flip: float, seed: int = 0):
        super().__init__(teacher)
        self.flip = _fraction("flip", flip)
        self.rng = np.random.default_rng(seed)

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        signal = self.teacher.feedback(x, x_next)
        if signal != 0.0 and self.rng.random() < self.flip:
            return -signal
        return signal


class Delayed(TeacherWrapper):
    """Answers ``steps`` steps late: the signal given now is about the move ``steps`` ago.

    The learner cannot tell, so it files the signal under the current move, as it would
    with a slow person. Nothing carries over from one walk to the next.
    """

    def __init__(self, teacher: Teacher, steps: int):
        super().__init__(teacher)
        if steps < 0:
            raise UwlInputError(f"delay steps must be >= 0, got {steps}")
        self.steps = int(steps)
        self._pending: deque[float] = deque()

    def begin_walk(self) -> None:
        super().begin_walk()
        self._pending.clear()

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        self._pending.append(self.teacher.feedback(x, x_next))
        if len(self._pending) > self.steps:
            return self._pending.popleft()
        return 0.0
