"""Crediting the realised move (``credit_move="realised"``) on the ideal social positioning
plant stores what crediting the applied control stores: the plant does what it is told,
walls included, so ``y`` itself is the realised control."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from plants.preference import Peak, Preference, Region
from plants.social import SocialPositioning
from uwl import Learner, LearnerConfig

# a corridor's left half: y >= 0 is the region, so moves across y = 0 meet a wall
CORRIDOR = Preference(10, (Peak((-700.0, 700.0), (900.0, 600.0), plateau=0.25),),
                      region=Region(y_min=0.0), name="left-half")

moves = st.lists(st.tuples(st.floats(-500, 500), st.floats(-500, 500),
                           st.sampled_from([-1.0, 0.0, 0.0, 1.0])), min_size=1, max_size=12)


@settings(max_examples=25, deadline=None)
@given(moves, st.floats(-1500, 1500), st.floats(0, 1500), st.booleans(), st.booleans())
def test_realised_and_applied_store_the_same_targets(
        steps: list[tuple[float, float, float]], x0: float, y0: float, clicks: bool,
        walled: bool) -> None:
    plant = SocialPositioning(CORRIDOR if walled else "one-peak")
    base = (LearnerConfig.for_people(credit_weights=(0.5, 1.0, 0.3)) if clicks
            else LearnerConfig())
    learners = [Learner(plant, base, seed=3), Learner(
        plant, LearnerConfig.from_dict({**base.to_dict(), "credit_move": "realised"}), seed=3)]
    x = np.clip(np.array([x0, y0]), *plant.bounds())
    for a, b, feedback in steps:
        y = np.array([a, b])
        x_next, _ = plant.step(x, y)
        for learner in learners:
            learner.observe(x, y, x_next, feedback)
        x = x_next
    (c1, t1), (c2, t2) = (lr.memory.patterns() for lr in learners)
    assert np.array_equal(c1, c2) and np.array_equal(t1, t2)
    assert all(np.array_equal(u.y, v.y) for u, v in zip(learners[0].memory.recent,
                                                        learners[1].memory.recent, strict=True))
