"""Named recipes: every configuration of the learner that a result of uwl's was measured
with, in one place, each with what it is for and where it was measured.

A recipe builds a :class:`~uwl.config.LearnerConfig` for a plant and a teacher:
``recipe("set_points").config(plant=plant)``, or by name in the learner,
``Learner(plant, "set_points")``. A recipe reads clicks where the teacher gives them
(``Teacher.binary``) unless it needs a graded reward, and a recipe whose needs the plant
or the teacher cannot meet is refused. With no configuration and no recipe named,
:func:`for_teacher` picks one from what the teacher declares, and that is what
``Learner(plant)`` and ``Learner(plant, teacher=person)`` run.

Where two recipes differ only because each was tuned on its own plants, their entries say
so: ``set_points`` and ``foresight`` are one advantage rule, with the settings found on
the set points' pendulum and on the cart-pole.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from uwl.config import LearnerConfig, System
from uwl.errors import UwlInputError
from uwl.parts import NEEDS, Need, unmet

if TYPE_CHECKING:
    from uwl.plant import Plant
    from uwl.teacher import Teacher

SET_POINT_CEILING = 0.8
"""``advantage_ceiling`` of ``set_points``: the advantage rule's targets within 0.8 K,
the speed hindsight's targets keep for the same reason; chosen against 0.6 and 1 (none) on
the set points' pendulum, seeds 10-17, none of them reported (``docs/set-points.md``)."""
SET_POINT_DITHER = 0.2
"""``dither`` of ``set_points``, a share of K, after a step whose reward fell."""
SET_POINT_EXPLORATION = 1.0
"""``exploration`` of ``set_points``: probes of the whole K where the plant is pinned at a
wall."""
POLE_DITHER = 0.2
"""``dither`` of ``foresight``, a share of K: chosen on the cart-pole's seeds 0 and 1 among
0.05, 0.1 and 0.2 (``docs/pole-balancing.md``)."""
ROBOT_TARGET_LIMIT = 0.2
"""``target_limit`` of ``robot``: targets of at most 100 mm per step on the Pioneer (chosen
on seeds 100-104 among 1, 0.5, 0.3, 0.2 and 0.1; ``docs/following.md``)."""
ROBOT_LOOKAHEAD = 5
"""``lookahead`` of ``robot``: it acts on where its field leads in 5 steps."""
PASSING_EXPLORATION = 1.0
"""``exploration`` of ``passing``: probes of the whole K (``docs/passing.md``)."""
PASSING_AFTER = 2
"""``exploration_after`` of ``passing``: a probe after two quiet steps, as a pass is
short."""

Builder = Callable[[System, "Plant | None", "Teacher | None"], LearnerConfig]


@dataclass(frozen=True)
class Recipe:
    """A named configuration of the learner, with what it is for and where it was measured.

    Parameters
    ----------
    name
        The name it is asked for by.
    purpose
        What it is for, in a sentence.
    measured
        The pages whose results it gave.
    base
        The recipe it was tuned on, ``None`` for the thesis and for uwl's default.
    needs
        What it needs of the plant and the teacher (:data:`uwl.parts.Need`).
    build
        Builds its configuration from the threads, the plant and the teacher.
    """

    name: str
    purpose: str
    measured: str
    base: str | None
    needs: tuple[Need, ...]
    build: Builder

    def config(self, system: System = "AR", plant: Plant | None = None,
               teacher: Teacher | None = None) -> LearnerConfig:
        """The recipe's configuration, reading clicks where the teacher gives them.

        Parameters
        ----------
        system
            The threads that run: ``"A"``, ``"R"`` or ``"AR"``.
        plant
            The plant, for the recipes that read it and to check the recipe's needs.
        teacher
            The teacher, for the recipes that read its declarations and to check them.

        Returns
        -------
        LearnerConfig
            The configuration.

        Raises
        ------
        UwlInputError
            If the plant or the teacher does not meet the recipe's needs.
        """
        clicks = bool(teacher is not None and teacher.binary)
        if clicks and "reward" in self.needs:
            raise UwlInputError(f"recipe {self.name!r} needs {NEEDS['reward']}; the "
                                f"teacher {type(teacher).__name__} gives clicks")
        cfg = self.build(system, plant, teacher)
        if clicks and not cfg.binary_feedback:
            cfg = replace(cfg, binary_feedback=True)
        if plant is not None:
            missing = unmet(self.needs, cfg, plant)
            if missing:
                raise UwlInputError(f"recipe {self.name!r} cannot run on "
                                    f"{type(plant).__name__}: it {'; '.join(missing)}")
        return cfg

    def describe(self) -> str:
        """The recipe in words: its name, purpose, base and where it was measured."""
        base = f" Tuned on {self.base!r}." if self.base else ""
        return f"{self.name}: {self.purpose}{base} Measured in {self.measured}."


def _default(system: System, plant: Plant | None, teacher: Teacher | None) -> LearnerConfig:
    return LearnerConfig(system=system)


def _thesis(system: System, plant: Plant | None, teacher: Teacher | None) -> LearnerConfig:
    return LearnerConfig.faithful(system)


def _without_hindsight(system: System, plant: Plant | None, teacher: Teacher | None
                       ) -> LearnerConfig:
    return LearnerConfig.without_hindsight(system)


def credit_of(plant: Plant | None, teacher: Teacher | None) -> tuple[float, ...]:
    """The credit window for a teacher's declared delay at the plant's time step:
    every delay weighted by its chance (``ReactionDelay.weights``), or ``(1.0,)`` where
    the teacher declares none (it clicks on the move it is about).

    Parameters
    ----------
    plant
        The plant, whose ``dt`` turns seconds into steps.
    teacher
        The teacher, whose ``delay`` says how late it clicks.

    Returns
    -------
    tuple of float
        ``LearnerConfig.credit_weights``.
    """
    delay = getattr(teacher, "delay", None)
    if delay is None or plant is None:
        return (1.0,)
    return tuple(float(w) for w in delay.weights(plant.dt))


def _people(system: System, plant: Plant | None, teacher: Teacher | None) -> LearnerConfig:
    cfg = LearnerConfig.for_people(credit_of(plant, teacher), system)
    if plant is not None and not plant.has_inverse:
        # doubt and the dead band keep the state by h(x, 0): without h they cannot run
        cfg = replace(cfg, penalty_doubt=False, still_band=0.0)
    return cfg


def _set_points(system: System, plant: Plant | None, teacher: Teacher | None
                ) -> LearnerConfig:
    return replace(LearnerConfig(system=system), selection="advantage",
                   advantage_ceiling=SET_POINT_CEILING, dither=SET_POINT_DITHER,
                   dither_when="falling", exploration=SET_POINT_EXPLORATION)


def _foresight(system: System, plant: Plant | None, teacher: Teacher | None
               ) -> LearnerConfig:
    return replace(LearnerConfig(system=system), selection="advantage", dither=POLE_DITHER)


def _robot(system: System, plant: Plant | None, teacher: Teacher | None) -> LearnerConfig:
    return replace(LearnerConfig.without_hindsight(system), credit_move="realised",
                   target_limit=ROBOT_TARGET_LIMIT, lookahead=ROBOT_LOOKAHEAD)


def _passing(system: System, plant: Plant | None, teacher: Teacher | None
             ) -> LearnerConfig:
    return replace(LearnerConfig.without_hindsight(system), exploration=PASSING_EXPLORATION,
                   exploration_after=PASSING_AFTER)


RECIPES: dict[str, Recipe] = {r.name: r for r in (
    Recipe("default", "uwl's learner: the thesis's threads with normalised steps, probes "
           "and hindsight, for a reward rising where the plant's inverse model leads.",
           "docs/results.md and docs/every-seed.md", None, (), _default),
    Recipe("thesis", "the thesis's method as written: plain backpropagation steps, no "
           "probes, no tie replacement, the open values at their measured best.",
           "docs/reproduction.md", None, (), _thesis),
    Recipe("without_hindsight", "uwl's default without hindsight and the probing and memory "
           "rules that came with it; with clicks, the thesis's rules 6-3 and 6-4.",
           "docs/every-seed.md (what hindsight adds) and docs/teachers.md (uwl-thesis)",
           "default", (), _without_hindsight),
    Recipe("people", "clicks from a person who is late, sparse and sometimes wrong: each "
           "click credited over the person's declared delay, a cell's target the "
           "credit-weighted mean of its clicked moves, smaller probes, a dead band and "
           "penalties that doubt (doubt and the dead band only with h).",
           "docs/teachers.md, on the social positioning plant and one person model",
           "without_hindsight", ("clicks",), _people),
    Recipe("set_points", "set points on second-order plants: the advantage rule within "
           "0.8 K, dither after a fall in reward, probes of the whole K. The same rule as "
           "'foresight', with the settings found on the set points' pendulum.",
           "docs/set-points.md", "default", ("reward",), _set_points),
    Recipe("foresight", "a reward with foresight (a Lyapunov reward) on an unstable plant: "
           "the advantage rule with dither on every move. The same rule as 'set_points', "
           "with the settings found on the cart-pole; with set_points' ceiling it balanced "
           "as often.", "docs/pole-balancing.md", "default", ("reward",), _foresight),
    Recipe("robot", "a robot whose own loop moves it otherwise than its model says: the "
           "realised move credited, targets within 0.2 K, a 5-step plan.",
           "docs/following.md", "without_hindsight", ("inverse", "full_control"), _robot),
    Recipe("passing", "passing a person, where a walk is a few seconds: probes of the whole "
           "K after two quiet steps.", "docs/passing.md", "without_hindsight", (),
           _passing),
)}
"""Every recipe, by name."""


def recipe(name: str) -> Recipe:
    """The recipe called ``name``.

    Parameters
    ----------
    name
        One of :data:`RECIPES`.

    Returns
    -------
    Recipe
        The recipe.

    Raises
    ------
    UwlInputError
        On an unknown name, listing the known ones.
    """
    if name not in RECIPES:
        raise UwlInputError(f"unknown recipe {name!r}; the recipes are "
                            f"{', '.join(RECIPES)}")
    return RECIPES[name]


def for_teacher(teacher: Teacher | None) -> Recipe:
    """The recipe the learner picks for a teacher: ``people`` for a person who declares
    a delay or comments on some steps only, else ``default`` (a reward, or clicks on
    every move, on time, read by rules 6-3 and 6-4).

    Parameters
    ----------
    teacher
        The teacher, ``None`` for a reward.

    Returns
    -------
    Recipe
        The recipe.
    """
    if teacher is None or not teacher.binary:
        return RECIPES["default"]
    person = getattr(teacher, "delay", None) is not None or teacher.comment_rate < 1.0
    return RECIPES["people" if person else "default"]
