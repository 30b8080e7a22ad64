"""A plant for hand-worked learner tests: the state moves by the control.

``g(y, x) = y`` and ``h(x, dx) = dx``, K = 500 per axis, a box of ±1500; with the
learner's 60 cells per axis each cell is 50 units wide.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from uwl.config import LearnerConfig
from uwl.plant import Plant


class Mover(Plant):
    """The state moves by the control; K = 500.

    Parameters
    ----------
    inverse
        Whether the plant offers its inverse model ``h``.
    """

    def __init__(self, inverse: bool = True) -> None:
        super().__init__([-1500.0, -1500.0], [1500.0, 1500.0], [500.0, 500.0])
        self.has_inverse = inverse

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64)

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64)

    def reward(self, x: np.ndarray) -> float:
        return 0.0


def plain_config(**fields: Any) -> LearnerConfig:
    """uwl's default without hindsight and its rules, with ``fields`` changed: the base the
    hand-worked tests of one field against the plain learner work their numbers on."""
    return replace(LearnerConfig.without_hindsight(), **fields)
