"""The learner's parts, what each needs of the plant and the teacher, and which it runs.

Each part of the method (the thesis's rules and uwl's extensions of them) is set by a few
fields of :class:`~uwl.config.LearnerConfig` and needs something of the plant or the
teacher: the inverse model ``h``, a control for every state axis, clicks or a graded
reward, probes to ride on. :func:`choose` reads what a plant and a teacher declare
(``Plant.has_inverse``, ``n``, ``m``; ``Teacher.binary``) and says, for every part, whether
it runs and why. A part the configuration asks for by name (a field set away from its
default) whose needs are not met is refused by :func:`refuse_unmet`; a part that is on by
default and cannot run on this plant is off, and :meth:`uwl.learner.Learner.describe` says
so in words. Nothing turns itself off without a reason the learner can give.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from uwl.config import LearnerConfig
from uwl.errors import UwlInputError

if TYPE_CHECKING:
    from uwl.plant import Plant
    from uwl.teacher import Teacher

Need = Literal["inverse", "no_inverse", "full_control", "clicks", "reward", "probes"]
"""What a part can need: the plant's inverse model ``h`` (``has_inverse``), a plant
without one (the fallback of rule 8-7), a control for every state axis (``m >= n``),
clicks (``binary_feedback``) or a graded reward, and probes (``exploration > 0``) to ride
on."""

NEEDS: dict[str, str] = {
    "inverse": "the plant's inverse model h",
    "no_inverse": "a plant without an inverse model",
    "full_control": "a control for every state axis (m >= n)",
    "clicks": "clicks (binary_feedback=True, or a teacher whose binary is true)",
    "reward": "a graded reward (binary_feedback=False)",
    "probes": "probes (exploration > 0)",
}
"""Each need in words, for the learner's description and its refusals."""


@dataclass(frozen=True)
class Part:
    """One part of the learner: what it does, the fields that set it, what it needs.

    Parameters
    ----------
    name
        A short name, as :meth:`uwl.learner.Learner.describe` lists it.
    what
        What it does, in one line, with the equation where it is the thesis's.
    fields
        The :class:`~uwl.config.LearnerConfig` fields that set it.
    asked
        Whether a configuration asks for it.
    needs
        What it needs of the plant and the teacher (:data:`Need`).
    thesis
        Whether it is the thesis's method rather than uwl's extension of it.
    ask
        The settings that ask for it by name from uwl's default; empty for a part the
        default runs wherever its needs are met.
    """

    name: str
    what: str
    fields: tuple[str, ...]
    asked: Callable[[LearnerConfig], bool]
    needs: tuple[Need, ...] = ()
    thesis: bool = False
    ask: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Choice:
    """Whether a part runs in one learner, and why.

    Parameters
    ----------
    part
        The part.
    on
        Whether it runs.
    why
        Why, in words: the needs it lacks where it is off.
    settings
        Its fields that are set away from uwl's default, as ``(name, value)``.
    """

    part: Part
    on: bool
    why: str
    settings: tuple[tuple[str, Any], ...] = ()

    def line(self) -> str:
        """The choice as one line: ``on``/``off``, the part and the settings it was given
        away from the default, then what it does or why not."""
        mark = "on " if self.on else "off"
        given = ", ".join(f"{name}={value!r}" for name, value in self.settings)
        name = f"{self.part.name} ({given})" if given else self.part.name
        return f"{mark}  {name}: {self.part.what if self.on else self.why}"


def _clicks(cfg: LearnerConfig) -> bool:
    return cfg.binary_feedback


PARTS: tuple[Part, ...] = (
    Part("rule 8-6", "a move whose reward rose is stored as its state's target (8-6)",
         ("binary_feedback",), lambda c: not c.binary_feedback, ("reward",), thesis=True),
    Part("undo by h", "the state a move that lost reward (or was penalised) reached gets "
         "the control back, h(x', x - x') (8-7, 6-4)", ("secondary_rule",),
         lambda c: c.secondary_rule, ("inverse",), thesis=True),
    Part("rules 6-3, 6-4", "a rewarding click stores the move, a penalising one its "
         "reverse (6-3, 6-4)", ("binary_feedback",), _clicks, ("clicks",), thesis=True,
         ask={"binary_feedback": True}),
    Part("reverse undo", "without h, the undo's target is -y, the reverse of the move "
         "that lost reward (or was penalised)", ("reverse_undo",),
         lambda c: c.secondary_rule and c.reverse_undo, ("no_inverse",)),
    Part("adaptive thread", "one epoch over the memory each step (5-10, Ch. 5)",
         ("system",), lambda c: c.adaptive, thesis=True),
    Part("reactive thread", "one epoch over the last c steps each step (6-1, 6-2)",
         ("system", "reactive_window"), lambda c: c.reactive, thesis=True),
    Part("late-click credit", "a click is credited to the moves it may be about, by the "
         "person's delay and the cell's evidence (uwl.credit)",
         ("credit_weights", "click_evidence", "penalty_credit", "credit_salience",
          "penalty_erosion"),
         lambda c: (len(c.credit_weights) > 1 or c.click_evidence > 0
                    or c.penalty_credit != "window" or c.credit_salience > 0
                    or c.penalty_erosion > 0), ("clicks",),
         ask={"binary_feedback": True, "credit_weights": (0.5, 1.0)}),
    Part("doubt", "a cell whose credit penalties spend keeps the state, h(x, 0), until "
         "praised", ("penalty_doubt",), lambda c: c.penalty_doubt, ("clicks", "inverse"),
         ask={"binary_feedback": True, "click_evidence": 5.0, "penalty_erosion": 1.0,
              "penalty_doubt": True}),
    Part("praise back-off", "praise for a robot that stood still backs off its block's "
         "probes for the walk", ("praise_backoff",), lambda c: c.praise_backoff,
         ("clicks", "probes"), ask={"binary_feedback": True, "praise_backoff": True}),
    Part("advantage rule", "a move whose ΔR beats its cell's average moves the cell's "
         "target towards it (uwl.selection)",
         ("selection", "advantage_rate", "advantage_share", "advantage_ceiling",
          "advantage_undo"), lambda c: c.selection == "advantage", ("reward",),
         ask={"selection": "advantage"}),
    Part("dither", "Gaussian noise on every move, or after a fall in reward",
         ("dither", "dither_when"), lambda c: c.dither > 0, ask={"dither": 0.2}),
    Part("probes", "after a quiet spell, a move along one control axis (uwl.probing)",
         ("exploration", "probe", "exploration_after", "exploration_backoff",
          "exploration_max_wait", "probe_shrink", "probe_block", "probe_growth",
          "quiet_per_walk"),
         lambda c: c.exploration > 0),
    Part("excursions", "a probe from a flat area is held for several steps",
         ("probe_steps", "excursion_growth", "excursion_after"),
         lambda c: c.probe_steps > 1, ("reward", "probes")),
    Part("wall probes", "a move the plant did not make starts its block's probe wait "
         "afresh", ("wall_probe",), lambda c: c.wall_probe, ("probes",)),
    Part("loss probes", "below the walk's best reward, the probe wait is the shortest",
         ("loss_probe",), lambda c: c.loss_probe, ("probes",)),
    Part("hindsight", "when the reward rises, the states passed on the way get the "
         "control straight to it, by h", ("hindsight",), lambda c: c.hindsight > 0,
         ("inverse", "full_control")),
    Part("hold", "a move that loses from the walk's best gives the state it left "
         "h(x, 0), the control that keeps it", ("hold_best",), lambda c: c.hold_best,
         ("inverse",)),
    Part("still band", "in a taught cell, a move too small to see is not made",
         ("still_band",), lambda c: c.still_band > 0, ("inverse",), ask={"still_band": 0.1}),
    Part("realised move", "a move is credited as the control that made the move the "
         "plant made, by h", ("credit_move",), lambda c: c.credit_move == "realised",
         ("inverse",), ask={"credit_move": "realised"}),
    Part("lookahead", "the control goes straight to where the learnt field leads in a "
         "few steps, by h", ("lookahead",), lambda c: c.lookahead > 0,
         ("inverse", "full_control"), ask={"lookahead": 3}),
    Part("normalised step", "each pattern's step corrects a share of its error, sized on "
         "the output's pre-activation (secant) with a floor on its slope",
         ("normalised_step", "secant_step", "slope_floor", "epoch"),
         lambda c: c.normalised_step),
    Part("target limit", "every target is kept within a share of K, short of tanh's "
         "asymptote", ("target_limit",), lambda c: c.target_limit < 1.0),
    Part("tie replacement", "rules 8-6 and 8-7 also replace a target on an equal gain",
         ("replace_ties",), lambda c: c.replace_ties),
    Part("momentum", "a heavy-ball term in both threads' steps (8.3.1)", ("momentum",),
         lambda c: c.momentum > 0, ask={"momentum": 0.5}),
)
"""Every part, in the order a step meets them: the rules, the threads, the credit of
clicks, the selection of graded feedback, probes, and the parts that read ``h``."""

_DEFAULT = LearnerConfig()


def unmet(needs: tuple[Need, ...], cfg: LearnerConfig, plant: Plant) -> list[str]:
    """The needs of ``needs`` that ``plant`` and ``cfg`` do not meet, in words.

    Parameters
    ----------
    needs
        What a part needs.
    cfg
        The configuration (its ``binary_feedback`` says what the teacher gives).
    plant
        The plant.

    Returns
    -------
    list of str
        One phrase per unmet need, naming what the plant or the configuration has.
    """
    name = type(plant).__name__
    have: dict[str, tuple[bool, str]] = {
        "inverse": (plant.has_inverse, f"{name}.has_inverse is False"),
        "no_inverse": (not plant.has_inverse, f"{name} has h, which rule 8-7 uses"),
        "full_control": (plant.m >= plant.n,
                         f"{name} has m={plant.m} controls for n={plant.n} states"),
        "clicks": (cfg.binary_feedback, "the feedback is a graded reward"),
        "reward": (not cfg.binary_feedback, "the feedback is clicks"),
        "probes": (cfg.exploration > 0, "exploration is 0"),
    }
    return [f"needs {NEEDS[n]}; {have[n][1]}" for n in needs if not have[n][0]]


def choose(cfg: LearnerConfig, plant: Plant) -> list[Choice]:
    """Which parts run for ``cfg`` on ``plant``, and why.

    Parameters
    ----------
    cfg
        The configuration.
    plant
        The plant.

    Returns
    -------
    list of Choice
        One per part of :data:`PARTS`, in order.
    """
    choices = []
    for part in PARTS:
        if not part.asked(cfg):
            choices.append(Choice(part, False, "not asked for"))
            continue
        missing = unmet(part.needs, cfg, plant)
        choices.append(Choice(part, not missing, "; ".join(missing), _given(part, cfg)))
    return choices


def _given(part: Part, cfg: LearnerConfig) -> tuple[tuple[str, Any], ...]:
    """The part's fields that ``cfg`` sets away from uwl's default, with their values."""
    return tuple((f, getattr(cfg, f)) for f in part.fields
                 if getattr(cfg, f) != getattr(_DEFAULT, f))


def asked_by_name(part: Part, cfg: LearnerConfig) -> bool:
    """Whether ``cfg`` asks for ``part`` by name: it runs under ``cfg`` and one of its
    fields is set away from uwl's default (a part on by default is not asked for)."""
    return part.asked(cfg) and bool(_given(part, cfg))


def refuse_unmet(cfg: LearnerConfig, plant: Plant, teacher: Teacher | None = None) -> None:
    """Refuse a configuration that asks by name for a part the plant cannot serve, or that
    reads the feedback otherwise than the teacher gives it.

    Parameters
    ----------
    cfg
        The configuration.
    plant
        The plant.
    teacher
        The teacher, if known: its ``binary`` must agree with ``cfg.binary_feedback``.

    Raises
    ------
    UwlInputError
        Naming the part, the field set and the need it lacks.
    """
    if teacher is not None and bool(teacher.binary) != cfg.binary_feedback:
        gives = "clicks (binary = True)" if teacher.binary else "a graded reward"
        raise UwlInputError(f"the teacher {type(teacher).__name__} gives {gives}, but the "
                            f"configuration has binary_feedback={cfg.binary_feedback}: "
                            "leave the configuration out to let the learner choose, or set "
                            f"binary_feedback={bool(teacher.binary)}")
    for choice in choose(cfg, plant):
        if not choice.on and choice.settings:
            given = ", ".join(f"{name}={value!r}" for name, value in choice.settings)
            raise UwlInputError(f"{choice.part.name} ({given}) cannot run on "
                                f"{type(plant).__name__}: it {choice.why}")
