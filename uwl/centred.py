"""A plant as the learner sees it: its controls around the centre of their range.

The learner's networks give ``tanh`` outputs times ``K`` (5-1 to 5-4), symmetric about 0,
and every rule, probe and limit inside it is written for ``[-K, K]``. A plant whose
control range is not symmetric (``Plant(control_low=..., control_high=...)``: a heater of 0
to P watts, a throttle of 0 to 1) is seen through :class:`Centred`: its controls less the
range's centre ``c``, so that ``g'(y, x) = g(y + c, x)`` and ``h'(x, dx) = h(x, dx) - c``,
within ``[-K, K]`` with ``K`` half the span. The learner adds ``c`` back to what it acts
and takes it from what it is told was applied. A symmetric plant is seen as it is.
"""

from __future__ import annotations

import numpy as np

from uwl.checks import FloatArray
from uwl.plant import Plant


class Centred(Plant):
    """``plant`` with its controls measured from the centre of their range.

    Parameters
    ----------
    plant
        The plant seen; its state, reward, region and declarations are its own.
    """

    def __init__(self, plant: Plant):
        self.has_inverse = plant.has_inverse
        self.dt = plant.dt
        self.reward_top = plant.reward_top
        self.wraps = plant.wraps
        super().__init__(plant.state_low, plant.state_high, plant.control_limit)
        self.plant = plant
        """The plant seen."""
        self.centre = plant.control_centre
        """``c``, the centre of the plant's control range."""
        resolution = getattr(plant, "memory_resolution", None)
        if resolution is not None:
            self.memory_resolution = resolution

    def g(self, y: FloatArray, x: FloatArray) -> FloatArray:
        """``g(y + c, x)``: the plant's state increment for the centred control ``y``."""
        return self.plant.g(np.asarray(y, dtype=np.float64) + self.centre, x)

    def h(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        """``h(x, dx) - c``: the plant's inverse model, centred."""
        return np.asarray(self.plant.h(x, dx), dtype=np.float64) - self.centre

    def reward(self, x: FloatArray) -> float:
        """The plant's reward."""
        return self.plant.reward(x)

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """The plant's region."""
        return self.plant.bounds()

    def loop_move(self, x: FloatArray, y: FloatArray, x_next: FloatArray) -> FloatArray:
        """The plant's own loop's move, for the centred control ``y``."""
        return self.plant.loop_move(x, np.asarray(y, dtype=np.float64) + self.centre, x_next)

    def step_origin(self, x: FloatArray) -> FloatArray:
        """Where the plant's next step starts."""
        return self.plant.step_origin(x)

    def failed(self, x: FloatArray) -> bool:
        """Whether the plant has failed at ``x``."""
        return self.plant.failed(x)


def centred(plant: Plant) -> Plant:
    """The plant as the learner sees it: itself where its controls are symmetric, else
    :class:`Centred`.

    Parameters
    ----------
    plant
        The plant.

    Returns
    -------
    Plant
        ``plant``, or its centred view.
    """
    centre = getattr(plant, "control_centre", None)
    if centre is None or not np.any(centre):
        return plant
    return Centred(plant)
