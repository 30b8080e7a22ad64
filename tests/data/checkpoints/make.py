"""Write the checkpoint fixtures of ``tests/core/test_checkpoint_fixtures.py``.

Run from the repository's root as ``python -m tests.data.checkpoints.make``. The files here
were written by commit 334c152 (checkpoint format 3, configuration format 1) and are kept
as that commit wrote them: rerunning this with a later uwl writes that uwl's format, which
is not what the fixtures are for. Each case saves a learner trained a few steps, then
loads the file back and records what the loaded learner does next (``actions.json``): the
controls of a few more steps on the same plant, each observed, and the networks' outputs
at fixed states.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from plants.cart_pole import CartPole
from plants.social import SocialPositioning
from uwl import ClickTeacher, Learner, LearnerConfig, RewardTeacher
from uwl.plant import Plant
from uwl.teacher import Teacher

HERE = Path(__file__).resolve().parent
STEPS_BEFORE = 30
"""Steps the learner is trained before it is saved."""
STEPS_AFTER = 12
"""Steps the loaded learner is driven for, its controls recorded."""


def cases() -> dict[str, tuple[Plant, LearnerConfig, Any, list[float], bool]]:
    """Per fixture: the plant, the configuration, the seed, the start and whether a
    person clicks (its teacher's state saved with the learner)."""
    social = SocialPositioning("one-peak")
    return {
        # uwl's default on the social plant, from a slope: hindsight's path, probes
        "social-default": (social, LearnerConfig(), 3, [-400.0, 700.0], False),
        # the flat area, probing after one quiet step: excursions, turns and back-offs
        "social-probing": (social, LearnerConfig(exploration_after=1), 5, [900.0, -900.0],
                           False),
        # a person's clicks: credit, evidence, praise back-off, the teacher's generator
        "social-clicks": (social, LearnerConfig.for_people((0.2, 0.5, 0.3)), 7,
                          [-400.0, 700.0], True),
        # another plant: the advantage rule, dither and momentum on the 3-state cart-pole
        "cartpole-advantage": (CartPole(3), LearnerConfig(
            selection="advantage", dither=0.1, momentum=0.5, binary_feedback=False),
            9, [0.05, 0.0, 0.0], False),
    }


def teacher_for(plant: Plant, clicks: bool) -> Teacher:
    """The teacher of a case."""
    return ClickTeacher(plant.reward) if clicks else RewardTeacher(plant.reward)


def drive(learner: Learner, plant: Plant, teacher: Teacher, x: np.ndarray, steps: int
          ) -> tuple[list[list[float]], np.ndarray]:
    """``steps`` steps of act, step and observe from ``x``: the controls and the last
    state."""
    controls = []
    for _ in range(steps):
        y = learner.act(x)
        x_next, _ = plant.step(x, y)
        learner.observe(x, y, x_next, teacher.feedback(x, x_next))
        controls.append(y.tolist())
        x = x_next
    return controls, x


def probe_states(plant: Plant) -> np.ndarray:
    """Fixed states across the plant's box at which the outputs are recorded."""
    rng = np.random.default_rng(334)
    return rng.uniform(plant.state_low, plant.state_high, size=(6, plant.n))


def main() -> None:
    """Write every case's checkpoint, and what its loaded learner does, here."""
    record: dict[str, Any] = {"commit": "334c152", "steps_before": STEPS_BEFORE,
                              "steps_after": STEPS_AFTER, "cases": {}}
    for name, (plant, config, seed, start, clicks) in cases().items():
        teacher = teacher_for(plant, clicks)
        learner = Learner(plant, config, seed=seed)
        _, x = drive(learner, plant, teacher, np.asarray(start, dtype=np.float64),
                     STEPS_BEFORE)
        path = HERE / f"{name}.npz"
        learner.save(path, teacher if clicks else None)
        fresh = teacher_for(plant, clicks)
        loaded = Learner.load(path, plant, fresh if clicks else None)
        states = probe_states(plant)
        outputs = loaded.output(states).tolist()
        controls, _ = drive(loaded, plant, fresh, x, STEPS_AFTER)
        record["cases"][name] = {"state": x.tolist(), "clicks": clicks,
                                 "probe_states": states.tolist(), "outputs": outputs,
                                 "controls": controls, "prober": repr(loaded.prober)}
    (HERE / "actions.json").write_text(json.dumps(record, indent=1) + "\n")
    # a configuration as this commit's to_dict writes it, for the configuration's upgrade
    configs = {"default": LearnerConfig().to_dict(),
               "A": LearnerConfig(system="A").to_dict(),
               "faithful": LearnerConfig.faithful().to_dict(),
               "for_people": LearnerConfig.for_people((0.2, 0.5, 0.3)).to_dict()}
    (HERE.parent / "config-format-1.json").write_text(json.dumps(configs, indent=1) + "\n")


if __name__ == "__main__":
    main()
