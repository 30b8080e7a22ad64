"""One contract for every part and every recipe, as river checks every estimator.

Each part is asked for on three plants (with ``h`` and a control per state axis, without
``h``, and with fewer controls than states) and each recipe run on them: where the needs
are met the learner passes :func:`uwl.check_controller` (twins act alike, bad input is
refused and leaves the state untouched, a checkpoint round trip acts as the original);
where they are not, a part asked for by name, and a recipe, is refused with an error that
names it, and a part the default runs is off with its reason in :meth:`Learner.describe`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pytest

from plants.cart_pole import CartPole
from plants.social import SocialPositioning
from uwl import (
    ClickTeacher,
    Learner,
    LearnerConfig,
    Noisy,
    ReactionDelay,
    RewardTeacher,
    Sparse,
    UwlInputError,
    check_controller,
    make_person,
    reward_progress,
)
from uwl.parts import PARTS, asked_by_name, unmet
from uwl.plant import Plant
from uwl.recipes import RECIPES, credit_of, for_teacher, recipe
from uwl.teacher import Teacher


class BlindSocial(SocialPositioning):
    """The social positioning plant as a user without its inverse model would declare it."""

    has_inverse = False


PLANTS: dict[str, tuple[Callable[[], Plant], tuple[float, ...] | None]] = {
    "social": (lambda: SocialPositioning("one-peak"), None),
    "social-without-h": (lambda: BlindSocial("one-peak"), None),
    "cart-pole": (lambda: CartPole(3), (0.02, -0.01, 0.03)),
}
"""Each plant and the start its check runs from (``None``: one on the reward slope)."""


def _teacher(cfg: LearnerConfig) -> Callable[[Plant], Teacher]:
    if cfg.binary_feedback:
        return lambda p: ClickTeacher(p.reward)
    return lambda p: RewardTeacher(p.reward)


@pytest.mark.parametrize("plant_name", sorted(PLANTS))
@pytest.mark.parametrize("part", PARTS, ids=[p.name for p in PARTS])
def test_every_part_runs_or_is_refused_or_said_off(part: object, plant_name: str) -> None:
    from uwl.parts import Part

    assert isinstance(part, Part)
    make_plant, start = PLANTS[plant_name]
    plant = make_plant()
    cfg = replace(LearnerConfig(), **part.ask)
    missing = unmet(part.needs, cfg, plant)
    if missing and asked_by_name(part, cfg):
        with pytest.raises(UwlInputError, match=re.escape(part.name)):
            Learner(plant, cfg)
        return
    learner = Learner(plant, cfg)
    (choice,) = [c for c in learner.choices if c.part is part]
    if missing:
        assert not choice.on and f"off  {part.name}: needs" in learner.describe()
        assert not choice.settings  # a part on by default, not asked for by name
        return
    assert choice.on and choice.line() in learner.describe()
    assert choice.line().startswith(f"on   {part.name}") and choice.line().endswith(part.what)
    report = check_controller(lambda s: Learner(plant, cfg, seed=s), plant, seed=1, steps=8,
                              teacher=_teacher(cfg), start=start, samples=8)
    assert report.ok and report.saved


@pytest.mark.parametrize("plant_name", sorted(PLANTS))
@pytest.mark.parametrize("name", sorted(RECIPES))
def test_every_recipe_runs_or_is_refused(name: str, plant_name: str) -> None:
    make_plant, start = PLANTS[plant_name]
    plant = make_plant()
    rec = recipe(name)
    clicks = "clicks" in rec.needs
    teacher = ClickTeacher(plant.reward) if clicks else RewardTeacher(plant.reward)
    missing = unmet(rec.needs, rec.build("AR", plant, teacher), plant)
    if missing:
        with pytest.raises(UwlInputError, match=f"recipe {name!r} cannot run"):
            Learner(plant, name, teacher=teacher)
        return
    learner = Learner(plant, name, teacher=teacher)
    assert learner.recipe is rec and learner.config == rec.config(plant=plant, teacher=teacher)
    assert f"recipe: {name}: " in learner.describe()
    report = check_controller(lambda s: Learner(plant, name, seed=s, teacher=teacher), plant,
                              seed=1, steps=8, teacher=_teacher(learner.config), start=start,
                              samples=8)
    assert report.ok and report.saved


def test_recipes_name_their_base_and_where_they_were_measured() -> None:
    for rec in RECIPES.values():
        assert rec.base is None or rec.base in RECIPES
        assert "docs/" in rec.measured and rec.purpose.endswith(".")


def test_an_unknown_recipe_is_refused_with_the_known_ones() -> None:
    with pytest.raises(UwlInputError, match=r"unknown recipe 'fast'.*default, thesis"):
        Learner(SocialPositioning(), "fast")


def test_a_recipe_for_a_reward_refuses_clicks() -> None:
    plant = SocialPositioning()
    with pytest.raises(UwlInputError, match="recipe 'set_points' needs a graded reward"):
        Learner(plant, "set_points", teacher=ClickTeacher(plant.reward))


# -- the learner told by the teacher ------------------------------------------------------------
def _person(plant: Plant, delay: ReactionDelay | None = None) -> Teacher:
    return make_person("mistaken", reward_progress(plant.reward), delay=delay, dt=plant.dt)


def test_the_learner_picks_its_recipe_from_what_the_teacher_declares() -> None:
    plant = SocialPositioning()
    assert for_teacher(None).name == "default"
    assert for_teacher(RewardTeacher(plant.reward)).name == "default"
    # clicks on every move, on time: the thesis's rules 6-3 and 6-4 on uwl's default
    assert for_teacher(ClickTeacher(plant.reward)).name == "default"
    assert for_teacher(Sparse(ClickTeacher(plant.reward), 0.05)).name == "people"
    assert for_teacher(_person(plant)).name == "people"  # comments on 5% of steps
    assert Learner(plant).config == LearnerConfig()
    assert Learner(plant, teacher=ClickTeacher(plant.reward)).config == LearnerConfig(
        binary_feedback=True)


def test_a_late_person_is_credited_over_their_delay_at_the_plants_time_step() -> None:
    plant = SocialPositioning(dt=0.5)
    delay = ReactionDelay(0.0, 2.0)
    person = Noisy(_person(plant, delay), 0.0)  # a wrapper passes the declarations on
    learner = Learner(plant, teacher=person)
    # 0-2 s at 0.5 s: delays 0..4 steps, the ends half as likely as the middle (1/8, 1/4)
    assert learner.config.credit_weights == pytest.approx((0.125, 0.25, 0.25, 0.25, 0.125))
    assert learner.config == LearnerConfig.for_people(credit_of(plant, person))
    assert "clicks on 5% of steps, 0-2 s late" in learner.describe()


def test_the_people_recipe_leaves_out_what_needs_h_on_a_plant_without_it() -> None:
    plant = BlindSocial()
    learner = Learner(plant, teacher=_person(plant))
    assert not learner.config.penalty_doubt and learner.config.still_band == 0.0
    assert "reverse undo: without h" in learner.describe()


def test_a_configuration_that_misreads_the_teacher_is_refused() -> None:
    plant = SocialPositioning()
    with pytest.raises(UwlInputError, match=r"gives clicks \(binary = True\), but the "
                                            r"configuration has binary_feedback=False"):
        Learner(plant, LearnerConfig(), teacher=ClickTeacher(plant.reward))
    with pytest.raises(UwlInputError, match="gives a graded reward"):
        Learner(plant, LearnerConfig(binary_feedback=True),
                teacher=RewardTeacher(plant.reward))


def test_teachers_declare_their_rate_and_delay_through_wrappers() -> None:
    plant = SocialPositioning()
    clicks = ClickTeacher(plant.reward)
    assert clicks.comment_rate == 1.0 and clicks.delay is None
    assert Sparse(Sparse(clicks, 0.5), 0.2).comment_rate == pytest.approx(0.1)
    late = _person(plant, ReactionDelay(0.0, 3.0))
    assert late.delay == ReactionDelay(0.0, 3.0) and late.comment_rate == 0.05


def test_a_part_on_by_default_is_off_in_words_where_the_plant_cannot_serve_it() -> None:
    learner = Learner(CartPole(3))
    text = learner.describe()
    assert ("off  hindsight: needs a control for every state axis (m >= n); CartPole has "
            "m=1 controls for n=3 states") in text
    assert learner.output(np.zeros((1, 3))).shape == (1, 1)


def test_a_checkpoint_keeps_the_recipe_the_learner_came_from(tmp_path: object) -> None:
    from pathlib import Path

    plant = SocialPositioning()
    path = Path(str(tmp_path)) / "l.npz"
    Learner(plant, "set_points").save(path)
    back = Learner.load(path, plant)
    assert back.recipe is recipe("set_points") and "recipe: set_points: " in back.describe()
    Learner(plant, LearnerConfig()).save(path)  # a configuration given names no recipe
    assert Learner.load(path, plant).recipe is None
