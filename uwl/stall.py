"""A learner that says when it is not learning: walks that end no better than they began.

On a plant where the learner learns, a walk from the reward's slope ends higher than it
started. When several walks in a row end no higher (the reward never rose, or it fell as
the state drifted), something the learner relies on is missing, and it says what to check,
once, as a :class:`LearningStalled` warning. Graded feedback only: a click's sum says
nothing of where a walk ended. Not in the thesis.
"""

from __future__ import annotations

import warnings

STALL_WALKS = 5
"""Walks in a row that end no higher than they began before the learner warns."""

ADVICE = (
    "check that the reward has steps the moves can see, or a slope the first moves meet "
    "(a start on a flat reward learns only from probes); that g and h are right "
    "(uwl.check_plant); that the plant declares has_inverse = False where it has no h; and "
    "what the learner picked, print(learner.describe()). A plant with lag or inertia may "
    "need a reward with foresight (uwl.lyapunov_reward) or a recipe such as set_points "
    "(uwl.recipes)."
)
"""What the warning asks the user to check."""


class LearningStalled(UserWarning):
    """Walk after walk ended no better than it began: the learner is not learning."""


class StallWatch:
    """Counts the walks in a row whose summed ΔR was not above 0, and warns once.

    Parameters
    ----------
    plant_name
        The plant's name, for the warning.
    walks
        How many such walks in a row make a stall.
    """

    def __init__(self, plant_name: str, walks: int = STALL_WALKS):
        self.plant_name = plant_name
        self.walks = walks
        self.gain = 0.0
        """The summed ΔR of the walk under way."""
        self.steps = 0
        """The steps of the walk under way."""
        self.flat = 0
        """Walks in a row that ended no higher than they began."""
        self.warned = False
        """Whether the warning was given (it is given once)."""

    def observe(self, d: float) -> None:
        """Add a step's ΔR to the walk under way."""
        self.gain += d
        self.steps += 1

    def end_walk(self) -> None:
        """A walk ended: count it, and warn once the count reaches :attr:`walks`."""
        if self.steps == 0:
            return
        self.flat = self.flat + 1 if self.gain <= 0 else 0
        self.gain, self.steps = 0.0, 0
        if self.flat >= self.walks and not self.warned:
            self.warned = True
            warnings.warn(LearningStalled(
                f"uwl: {self.flat} walks in a row on {self.plant_name} ended no higher than "
                f"they began: {ADVICE}"), stacklevel=3)
