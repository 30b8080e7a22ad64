"""The learner's configuration: one frozen dataclass, each field tied to the thesis."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any, Literal

from uwl import constants
from uwl.credit import PENALTY_CREDITS, PenaltyCredit
from uwl.errors import UwlInputError

System = Literal["A", "R", "AR"]
Epoch = Literal["pattern", "batched"]
SYSTEMS: tuple[str, ...] = ("A", "R", "AR")
EPOCHS: tuple[str, ...] = ("pattern", "batched")
Probe = Literal["random", "axes"]
PROBES: tuple[str, ...] = ("random", "axes")
Selection = Literal["thesis", "advantage"]
SELECTIONS: tuple[str, ...] = ("thesis", "advantage")
DitherWhen = Literal["always", "falling"]
DITHER_WHEN: tuple[str, ...] = ("always", "falling")
CreditMove = Literal["applied", "realised"]
CREDIT_MOVES: tuple[str, ...] = ("applied", "realised")


@dataclass(frozen=True)
class LearnerConfig:
    """How a :class:`uwl.learner.Learner` learns.

    Systems A, R and A-R (6.3) are three values of ``system`` for one learner. The defaults
    are uwl's learner: the thesis's threads with normalised steps, probes and hindsight
    (``docs/choices.md``); :meth:`faithful` is the thesis's method as written and
    :meth:`without_hindsight` the default without hindsight and the rules that came with it.
    """

    system: System = "AR"
    """Which threads run each step: ``"A"`` adaptive only (Ch. 5), ``"R"`` reactive only,
    ``"AR"`` both (Fig. 6-10)."""
    hidden: int = constants.HIDDEN_NEURONS
    """Hidden neurons in each axis network (5.3.1)."""
    activation_alpha: float = constants.ACTIVATION_ALPHA
    """α in the hidden activation tanh(x / α) (5-9)."""
    adaptive_limit: float = constants.ADAPTIVE_LIMIT
    """H, the adaptive learning-rate limit (5-10); open in the thesis, chosen by a sweep."""
    adaptive_beta: float = constants.ADAPTIVE_BETA
    """β in the adaptive learning rate (5-10)."""
    reactive_limit: float = constants.REACTIVE_LIMIT
    """H_r, the reactive learning-rate limit (6-2)."""
    reactive_beta: float = constants.REACTIVE_BETA
    """β in the reactive learning rate (6-2)."""
    reactive_decay: float = constants.REACTIVE_DECAY
    """α, the time weighting of the reactive error (6-1)."""
    reactive_window: int = constants.REACTIVE_WINDOW
    """c, the reactive window in steps (6-1)."""
    secondary_rule: bool = True
    """Use the secondary rule (8-7): with the plant's inverse model ``h``, or without one
    the reverse move where ``reverse_undo`` says so."""
    reverse_undo: bool = True
    """On a plant without an inverse model (``has_inverse = False``), rule 8-7's target is
    ``-y``, the reverse of the move that lost reward: the control that undoes it wherever
    the state's change is odd in the control and does not depend on the state, as on the
    social positioning plant, and a first guess elsewhere. ``False`` runs rule 8-6 alone
    there, as the thesis would (8.3.2). Not in the thesis."""
    binary_feedback: bool = False
    """Feedback is clicks in {-1, 0, 1}: rules 6-3 and 6-4 replace 8-6 and 8-7."""
    credit_weights: tuple[float, ...] = (1.0,)
    """Credit for late clicks (with ``binary_feedback``): ``credit_weights[d]`` is how likely
    a click is about the move ``d`` steps before the one it is heard on, e.g.
    :meth:`uwl.people.ReactionDelay.weights`. Rules 6-3 and 6-4 are applied to each such
    move of the walk, its target moved the share ``credit_weights[d] / max`` of the way
    (:meth:`uwl.memory.TrainingMemory.credit`), as TAMER weights recent steps by the
    person's reaction time (Knox & Stone 2009). ``(1.0,)``, the thesis's rule, credits
    the move the click is heard on alone. Not in the thesis."""
    click_evidence: float = 0.0
    """``W_max`` of a cell's credit-weighted mean of clicked moves (with
    ``binary_feedback``, :mod:`uwl.credit`): a click of share ``s`` moves the target
    ``s / (W + s)`` of the way and adds ``s`` to the cell's credit ``W``, at most
    ``W_max``; one wrong or mis-credited click then cannot flip a target the cell's
    earlier clicks agreed on. 0 (the thesis) lets the latest click win. Not in the
    thesis."""
    penalty_credit: PenaltyCredit = "window"
    """How a penalising click is credited (with ``binary_feedback``, :mod:`uwl.credit`):
    ``"window"`` over ``credit_weights`` as a rewarding one, ``"heard"`` to the move it is
    heard on alone (rule 6-4 as written), ``"none"`` not at all. Not in the thesis."""
    penalty_erosion: float = 0.0
    """With ``click_evidence``, a penalising click takes ``share`` times this from the
    credit ``W`` of the cell of every move it is credited to over ``credit_weights``
    (never below 0), whatever ``penalty_credit`` says of targets: a cell whose moves keep
    being called bad, as where a person has changed their mind, is then taught afresh by
    the next rewarding click, while a rare wrong penalty only makes the cell a little more
    ready to change. 0 leaves the credit to rewarding clicks alone. Not in the thesis."""
    penalty_doubt: bool = False
    """With ``penalty_erosion``, a cell whose credit a penalising click spends is doubted:
    its target becomes ``h(x̂, 0)``, the control that keeps the state
    (:meth:`uwl.memory.TrainingMemory.doubt`). Where a person has changed their mind, the
    robot then stops doing what keeps being called bad and waits there for a probe, whose
    approved move the next rewarding click stores, in place of going on towards what the
    person wanted before. Needs ``h``; without it the target stays. Not in the thesis."""
    praise_backoff: bool = False
    """With ``binary_feedback``, a rewarding click heard when every move it may be about
    (over ``credit_weights``) stood still, each under half a memory cell on every axis,
    backs off the probes of its cell's block for the rest of the walk, as one more probe
    round that found nothing better (:meth:`uwl.probing.Prober.content_with`): a person
    who praises a robot that stands is content with where it is, and a probe from there
    risks more than it tells. The back-off ends with the walk (``Learner.begin_walk``),
    so the next walk probes as before. Not in the thesis."""
    credit_salience: float = 0.0
    """With ``credit_weights``, a click's share for each move of the window is also
    weighted by the move's size over the largest move's in the window, to this power
    (:func:`uwl.credit.salient`): people judge the moves they see, so a late click after a
    creep and a probe reaches the probe. 0 (the delay's chance alone) leaves the shares as
    ``credit_weights`` gives them. Not in the thesis."""
    credit_move: CreditMove = "applied"
    """The control a move that gained (rule 8-6) or was clicked for (rule 6-3, and the
    moves late clicks are credited to) is stored as. ``"applied"``: the control ``y``
    the learner applied, the thesis's rule. ``"realised"``: the control that makes the
    move that happened, where the plant did not do what its model says ``y`` does: by
    the plant's inverse model, ``h(x, x' - x - a)`` clipped to K, ``a`` what the plant's
    own loop added to the move (:meth:`uwl.plant.Plant.loop_move`); where the plant made
    the move its model ``g`` says ``y`` makes (stopped at the region's edge, plus ``a``),
    ``y`` itself, so that on a plant that does what it is told (the ideal social
    positioning plant) it stores exactly what ``"applied"`` stores. On a plant whose
    loop moves the state on its own (a servo, a person who walks), a reward or a click
    judges the move made, and ``y`` may not be what made it. Without ``h``
    (``has_inverse = False``) there is no realised control to find: ``y`` is stored,
    as with ``"applied"``. Rule 8-7's target, ``h(x', x - x')``, is a realised move
    already; the advantage rule (``selection="advantage"``) weighs the control applied,
    its dither included, either way. Not in the thesis."""
    epoch: Epoch = "pattern"
    """``"pattern"``: the thesis's incremental epoch, pattern by pattern (5.4.1).
    ``"batched"``: one step on the summed gradient of the same error with the same rate."""
    input_range: float = 1.0
    """The state box is scaled to ``[-input_range, input_range]`` at the networks' inputs;
    the thesis does not say how it scaled them."""
    normalised_step: bool = True
    """Divide each pattern's step by the squared gradient norm of the network's output, so a
    rate r corrects the share r of that pattern's error (normalised least mean squares) and
    the thesis's rate limits do not depend on how the inputs are scaled. Capped so that no
    step corrects more than the whole error. Not in the thesis."""
    init_scale: float = 0.3
    """Half-width of the uniform range the initial weights are drawn from ("small random")."""
    output_init_scale: float | None = constants.OUTPUT_INIT_SCALE
    """Half-width of the uniform range of the initial output-layer weights; ``None`` uses
    ``init_scale``. Small, so that the first field is nearly still everywhere rather than
    saturated towards a wall, where no feedback comes. Not in the thesis."""
    replace_ties: bool = True
    """Rules 8-6 and 8-7 also replace a target on an equal gain (``>=`` for ``>``), so on a
    quantised surface the newest of equally good moves is kept, not the first: a probe that
    finds a way up where an older move found the same gain can then teach it. Not in the
    thesis."""
    momentum: float = 0.0
    """μ of a heavy-ball step inside both threads (8.3.1 suggests momentum): each
    pattern's weight change adds μ times the previous one. 0 (the thesis) adds none.
    Pattern-by-pattern epochs only. Not in the thesis."""
    exploration: float = constants.EXPLORATION
    """Standard deviation, as a share of K, of a probe: a random move added to the output
    once no feedback has come for a while. 0 (the thesis) never probes. Not in the thesis."""
    probe: Probe = "axes"
    """``"random"``: a probe adds Gaussian noise to the output. ``"axes"``: a probe is a move
    of ``exploration`` K along one control axis, replacing the output, each axis and sign in
    turn; the wait grows only once every direction has found nothing. Not in the thesis."""
    exploration_after: int = 10
    """Quiet steps (ΔR = 0) before the first probe."""
    exploration_backoff: float = 2.0
    """After a probe that found nothing better (ΔR <= 0), the quiet wait before the next
    probe grows by this factor; a probe that found better (ΔR > 0) resets it."""
    exploration_max_wait: int = 400
    """The longest quiet wait between probes."""
    quiet_per_walk: bool = True
    """A quiet spell is counted within a walk: :meth:`uwl.learner.Learner.begin_walk` ends
    it, so the quiet at the end of one walk does not make the next walk's first move a
    probe. ``False`` counts it across walks. Not in the thesis."""
    probe_steps: int = 8
    """Steps a probe is held for, an excursion: the same move again while no feedback
    comes, ended by the first ΔR (found better or worse) or after this many steps. On a
    flat area a one-step probe is pulled back by the field at once; an excursion goes
    far enough to meet the slope, and ``hindsight`` then gives the states it passed the
    way there. 1 probes for one step. Not with ``binary_feedback``: a person is silent on
    most steps, so silence does not mean a flat reward. Not in the thesis."""
    probe_shrink: float = 1.0
    """After each probe round that found nothing better in a block, once the walk has
    gained reward, probes there move this share of the last round's size: a top smaller
    than a probe is then found, and a probe from a top stays on it. 1 keeps the size.
    Not in the thesis."""
    probe_block: int = 6
    """Memory cells per side of the blocks that share a probe wait: a probe round that
    found nothing makes the whole block wait longer, so that a top step spread over many
    cells is not probed afresh in each. 1 gives every cell its own wait. Not in the thesis."""
    wall_probe: bool = True
    """A move the plant did not make is a wall: where the plant's model ``g`` says the
    state moves at least a quarter of a memory cell and it moved less than half as far
    along that way, the probe wait of the state's block starts afresh and the walk counts
    as having gained no reward yet, so the next probe is an excursion away from the wall.
    Without it, a field that drives the state into a wall from a flat area holds it there
    once the block's wait has backed off to its longest. Not in the thesis."""
    target_limit: float = 0.8
    """Every target the memory is given is clipped to this share of K: below 1 the
    networks' tanh outputs are never asked for their asymptote, where they no longer
    learn, so that a field learnt fast in one place can still be turned in another.
    1 keeps targets whole, as the thesis does. Not in the thesis."""
    lookahead: int = 0
    """Steps of the learnt field followed on the plant's model before each act: the learner
    applies the control that goes straight to where its field leads in this many steps,
    shortened along its direction to within ``target_limit`` K (:mod:`uwl.lookahead`),
    and the memory is given what the field itself asked for. A field learnt from slow
    moves then acts as fast as its plan reaches. 0 applies the field's control. Needs
    ``h`` and a control for every state axis, as ``hindsight`` does. Not in the thesis."""
    slope_floor: float = 0.05
    """The least output slope ``1 - out²`` the incremental epoch's output delta (5-4)
    uses: a tanh output driven to its asymptote has no gradient left and never learns
    again, whatever its targets; a floor keeps it learning. 0 is the thesis's delta.
    Not in the thesis."""
    secant_step: bool = True
    """Size the normalised step (``normalised_step``) on the output neuron's
    pre-activation: each pattern's step moves it the share the rate asks of the way to
    ``atanh(target)`` (a target at K is aimed at 0.995 K), where the plain normalised step
    moves the linearised output that share of the way. The two agree on an output near 0;
    on a saturated one the plain step, sized by the tanh's tangent, throws the output past
    its target, often to the other asymptote, and an output network can then swing
    between its asymptotes from step to step. No effect without ``normalised_step``. Not
    in the thesis."""
    hold_best: bool = True
    """A move that loses reward from the best reward its walk has reached (above where the
    walk began) gives the state it left, by rule 8-7's comparison, the control that keeps
    it there, ``h(x, 0)`` (:meth:`uwl.memory.TrainingMemory.hold`): a top step narrower
    than the field's moves is then held rather than crossed, since no rule gives the top
    itself a target otherwise. Needs ``h``. Not in the thesis."""
    still_band: float = 0.0
    """In a memory cell that holds a target, a control whose move by the plant's model ``g``
    (8-5) is shorter than this share of a cell on every axis is applied as the control
    that keeps the state, ``h(x, 0)``: a dead band. A field a little off zero on a top
    carries the robot across it at moves too small to see, and a person's "good" for a
    robot that looks settled credits that creep. Where no cell's target is held the field
    is the networks' extrapolation and is applied as it is. Needs ``h``; 0 (the thesis)
    applies every control as it is. Not in the thesis."""
    loss_probe: bool = True
    """While a walk is below the best reward it has reached (it gained and then lost
    some), the probe wait of its state is the shortest, whatever its block's back-off: a
    walk that crept off a flat top is then one probe from it, where the back-off earned
    on the top itself would leave it a reward step below for the rest of the walk. A
    probe round made there neither backs its block off nor, where it finds the way back
    up, resets the block's back-off: on a small top, the probes that fall off and come
    back would otherwise keep the top probed at the shortest wait. Not in the thesis."""
    probe_growth: int = 0
    """Once a block's probe rounds have found nothing this many times (and the walk has
    gained reward), each further round's probes are twice as large as the last, up to K:
    a plateau one reward step below a top and wider than a probe is left by a larger
    step, where probes of one size would back the block off until its wait outlasts a
    walk and it is never probed again. From a top such a probe falls off in one step and
    is undone, as a smaller one is. 0: probes keep their size. Measured and not in uwl's
    default (``docs/choices.md``). Not in the thesis."""
    excursion_after: int = 0
    """With ``probe_steps > 1``, a probe from a block whose probe rounds found nothing this
    many times is an excursion too, even once the walk has gained reward: a plateau one
    reward step below a top and wider than a probe is crossed, where single probes would
    back the block off until its wait outlasts a walk and it is never probed again. 0:
    excursions only while the walk has gained nothing. Measured and not in uwl's default:
    on a top that is itself a plateau an excursion crosses it and falls off
    (``docs/choices.md``). Not in the thesis."""
    excursion_growth: bool = True
    """An excursion (``probe_steps > 1``) is held for one more ``probe_steps`` for each
    probe round that found nothing in its block, up to four times ``probe_steps``: a flat
    area wider than one excursion is crossed by the later ones. Not in the thesis."""
    hindsight: int = 400
    """How many of the walk's last moves are looked back on when its reward rises: each
    state ``x_j`` passed on the way gets, by rule 8-6's comparison, the control that goes
    from ``x_j`` straight to the state where the reward rose (``h``, clipped to K) with
    the reward gained on the way per step of that control
    (:meth:`uwl.memory.TrainingMemory.hindsight`). The states far from the reward, where
    no move ever gained, so get targets that lead to it, and at the speed of a straight
    line rather than of the moves that found it. Needs ``h`` and a control for every
    state axis (``m >= n``): on a plant whose state cannot be moved anywhere in a step (a
    second-order one) it is off, and a control that the plant's ``g`` says does not get
    there is never stored. 0 (the thesis) looks back on none. Not in the thesis."""
    # -- data selection for continuous rewards and dynamic plants (uwl.selection) -------------
    selection: Selection = "thesis"
    """``"thesis"``: rules 8-6 and 8-7 (6-3, 6-4 for clicks). ``"advantage"``: the advantage
    rule of :mod:`uwl.selection` replaces 8-6 and 8-7 for graded ΔR: a move whose ΔR beats
    the average ΔR of its cell moves the cell's target towards itself. Not in the thesis."""
    advantage_rate: float = 0.2
    """The rate of each cell's baseline, the exponential average of its moves' ΔR."""
    advantage_share: float = 0.3
    """The share of the way a move with positive advantage moves its cell's target."""
    advantage_ceiling: float = 1.0
    """The advantage rule's targets stay within ``±advantage_ceiling`` K: below 1, a cell
    never asks the tanh output for its asymptote, where the networks saturate into a
    bang-bang controller. 1 clips to K alone."""
    advantage_undo: bool = False
    """Whether a move whose ΔR falls short of its cell's baseline moves the cell's target
    ``advantage_share`` of the way away from itself, the undo of the advantage rule aimed
    at the reward's ascent in the control rather than at the previous state. False: such a
    move changes nothing."""
    dither: float = 0.0
    """Standard deviation, as a share of K, of Gaussian noise added to every move (see
    ``dither_when``); 0 (the thesis) adds none. Not in the thesis."""
    dither_when: DitherWhen = "always"
    """``"always"``: dither every move. ``"falling"``: only after a step whose ΔR was
    negative."""

    def __post_init__(self) -> None:
        if self.system not in SYSTEMS:
            raise UwlInputError(f"system must be one of {', '.join(SYSTEMS)}, got {self.system!r}")
        if self.epoch not in EPOCHS:
            raise UwlInputError(f"epoch must be one of {', '.join(EPOCHS)}, got {self.epoch!r}")
        self._check_selection()
        if self.probe not in PROBES:
            raise UwlInputError(f"probe must be one of {', '.join(PROBES)}, got {self.probe!r}")
        weights = tuple(float(w) for w in self.credit_weights)
        object.__setattr__(self, "credit_weights", weights)  # a JSON list comes back a tuple
        if not weights or not all(math.isfinite(w) and w >= 0 for w in weights) \
                or max(weights) <= 0:
            raise UwlInputError(f"credit_weights must be finite weights >= 0, not all 0, got "
                                f"{list(weights)}")
        if not (math.isfinite(self.click_evidence) and self.click_evidence >= 0):
            raise UwlInputError(f"click_evidence must be a credit cap >= 0, got "
                                f"{self.click_evidence}")
        if self.credit_move not in CREDIT_MOVES:
            raise UwlInputError(f"credit_move must be one of {', '.join(CREDIT_MOVES)}, "
                                f"got {self.credit_move!r}")
        if self.penalty_credit not in PENALTY_CREDITS:
            raise UwlInputError(f"penalty_credit must be one of {', '.join(PENALTY_CREDITS)}, "
                                f"got {self.penalty_credit!r}")
        if self.hidden < 1:
            raise UwlInputError(f"hidden must be at least 1, got {self.hidden}")
        if self.probe_steps < 1:
            raise UwlInputError(f"probe_steps must be >= 1, got {self.probe_steps}")
        if isinstance(self.probe_growth, bool) or not (
                isinstance(self.probe_growth, int) and self.probe_growth >= 0):
            raise UwlInputError("probe_growth must be a whole number of probe rounds >= 0, "
                                f"got {self.probe_growth!r}")
        if isinstance(self.excursion_after, bool) or not (
                isinstance(self.excursion_after, int) and self.excursion_after >= 0):
            raise UwlInputError("excursion_after must be a whole number of probe rounds >= 0, "
                                f"got {self.excursion_after!r}")
        if not (math.isfinite(self.penalty_erosion) and self.penalty_erosion >= 0):
            raise UwlInputError("penalty_erosion must be a number >= 0, got "
                                f"{self.penalty_erosion}")
        if not (math.isfinite(self.credit_salience) and self.credit_salience >= 0):
            raise UwlInputError(f"credit_salience must be a power >= 0, got "
                                f"{self.credit_salience}")
        if self.penalty_doubt and not (self.penalty_erosion > 0 and self.click_evidence > 0):
            raise UwlInputError("penalty_doubt needs penalty_erosion > 0 and "
                                f"click_evidence > 0, got {self.penalty_erosion} and "
                                f"{self.click_evidence}")
        if self.praise_backoff and not self.binary_feedback:
            raise UwlInputError("praise_backoff needs binary_feedback: it listens for a "
                                "person's praise, got binary_feedback=False")
        if not 0 <= self.still_band < 1:
            raise UwlInputError(f"still_band must be in [0, 1), got {self.still_band}")
        if not 0 < self.probe_shrink <= 1:
            raise UwlInputError(f"probe_shrink must be in (0, 1], got {self.probe_shrink}")
        if not (0.0 <= self.slope_floor < 1.0):
            raise UwlInputError(f"slope_floor must be in [0, 1), got {self.slope_floor}")
        if not (0.0 < self.target_limit <= 1.0):
            raise UwlInputError(f"target_limit must be in (0, 1], got {self.target_limit}")
        if isinstance(self.lookahead, bool) or not (
                isinstance(self.lookahead, int) and self.lookahead >= 0):
            raise UwlInputError("lookahead must be a whole number of steps >= 0, "
                                f"got {self.lookahead!r}")
        if self.probe_block < 1:
            raise UwlInputError(f"probe_block must be >= 1, got {self.probe_block}")
        if self.hindsight < 0:
            raise UwlInputError(f"hindsight must be >= 0, got {self.hindsight}")
        if self.reactive_window < 0:
            raise UwlInputError(f"reactive_window must be >= 0, got {self.reactive_window}")
        if not 0 <= self.exploration_after <= self.exploration_max_wait:
            raise UwlInputError("exploration_after must be in [0, exploration_max_wait], got "
                                f"{self.exploration_after}")
        if self.exploration_backoff < 1:
            raise UwlInputError(f"exploration_backoff must be >= 1, got "
                                f"{self.exploration_backoff}")
        if not 0 <= self.momentum < 1:
            raise UwlInputError(f"momentum must be in [0, 1), got {self.momentum}")
        if self.momentum > 0 and self.epoch != "pattern":
            raise UwlInputError("momentum needs epoch='pattern', got epoch="
                                f"{self.epoch!r}")
        if self.output_init_scale is not None and not self.output_init_scale > 0:
            raise UwlInputError(f"output_init_scale must be > 0 or None, got "
                                f"{self.output_init_scale}")
        for name in ("activation_alpha", "init_scale", "input_range"):
            if not getattr(self, name) > 0:
                raise UwlInputError(f"{name} must be > 0, got {getattr(self, name)}")
        for name in ("adaptive_limit", "adaptive_beta", "reactive_limit", "reactive_beta",
                     "reactive_decay", "exploration"):
            if not getattr(self, name) >= 0:
                raise UwlInputError(f"{name} must be >= 0, got {getattr(self, name)}")

    def _check_selection(self) -> None:
        if self.selection not in SELECTIONS:
            raise UwlInputError(f"selection must be one of {', '.join(SELECTIONS)}, got "
                                f"{self.selection!r}")
        if self.dither_when not in DITHER_WHEN:
            raise UwlInputError(f"dither_when must be one of {', '.join(DITHER_WHEN)}, got "
                                f"{self.dither_when!r}")
        if self.selection == "advantage" and self.binary_feedback:
            raise UwlInputError("selection='advantage' needs graded feedback, got "
                                "binary_feedback=True")
        for name in ("advantage_rate", "advantage_share", "advantage_ceiling"):
            if not 0 < getattr(self, name) <= 1:
                raise UwlInputError(f"{name} must be in (0, 1], got {getattr(self, name)}")
        if not (math.isfinite(self.dither) and self.dither >= 0):
            raise UwlInputError(f"dither must be a share of K >= 0, got {self.dither}")

    @property
    def adaptive(self) -> bool:
        """Whether the adaptive thread runs."""
        return "A" in self.system

    @property
    def reactive(self) -> bool:
        """Whether the reactive thread runs."""
        return "R" in self.system

    @classmethod
    def faithful(cls, system: System = "AR") -> LearnerConfig:
        """The thesis's method as written: plain backpropagation steps, no probes, no tie
        replacement, with the open values (H, the initial weights) at their measured best
        for that method.

        Parameters
        ----------
        system
            ``"A"``, ``"R"`` or ``"AR"``.

        Returns
        -------
        LearnerConfig
            That configuration.
        """
        return cls(system=system, adaptive_limit=constants.FAITHFUL_ADAPTIVE_LIMIT,
                   normalised_step=False, exploration=0.0, replace_ties=False,
                   reverse_undo=False, init_scale=constants.FAITHFUL_INIT_SCALE,
                   output_init_scale=None, **HINDSIGHT_OFF)

    @classmethod
    def without_hindsight(cls, system: System = "AR") -> LearnerConfig:
        """uwl's default without hindsight and the probing and memory rules that came with
        it (:data:`HINDSIGHT_OFF`): rules 8-6 and 8-7 on the moves taken, one-step probes
        with a wait per cell, targets whole and the plain normalised step. It learns one
        peak on the median seed but not on every seed (``docs/every-seed.md``); kept to
        measure what hindsight adds, and for the plants whose settings were chosen on it.

        Parameters
        ----------
        system
            The threads that run: ``"A"``, ``"R"`` or ``"AR"``.

        Returns
        -------
        LearnerConfig
            The default with :data:`HINDSIGHT_OFF` applied.
        """
        return cls(system=system, **HINDSIGHT_OFF)

    @classmethod
    def with_hindsight(cls, system: System = "AR") -> LearnerConfig:
        """uwl's default, which has hindsight, under the name it had before it was the
        default.

        Parameters
        ----------
        system
            System A, R or A-R: ``"A"``, ``"R"`` or ``"AR"``.

        Returns
        -------
        LearnerConfig
            ``LearnerConfig(system=system)``.
        """
        return cls(system=system)

    @classmethod
    def for_people(cls, credit_weights: tuple[float, ...] = (1.0,), system: System = "AR"
                   ) -> LearnerConfig:
        """uwl's default taught by a person's clicks, weighed for people as they are: late,
        sparse and sometimes wrong (:mod:`uwl.credit`, ``docs/choices.md``).

        Clicks (``binary_feedback``) credited over ``credit_weights`` (the person's delay,
        e.g. ``tuple(ReactionDelay().weights(dt))``), each cell's target the
        credit-weighted mean of the moves clicked for there (``click_evidence=5``),
        rewarding clicks alone taught (``penalty_credit="none"``), probes of half the
        default's size (``exploration=0.15``): with a comment on a few percent of steps
        a probe is rarely judged, and one that leaves the top step costs the walk more
        than it tells; and a dead band (``still_band=0.1``): in a taught cell a move
        under a tenth of a cell is not made, so a person's "good" for a settled robot
        does not teach it to creep off the top; and penalties that doubt
        (``penalty_erosion=1``, ``penalty_doubt=True``): a penalty takes its share from
        the credit of the cells it is credited to, and a cell whose credit runs out keeps
        the state until a probe there is praised, so that a person who has changed their
        mind is heard; and credit for the moves a person saw (``credit_salience=1``): a
        late click's shares weighted by each move's size, so that a click after a creep
        and a probe teaches the probe; and probes that wait while a person is content
        (``praise_backoff=True``): praise for a robot that stood still backs off the probes
        of its block for the rest of the walk. Without hindsight and the rules that came
        with it (:data:`HINDSIGHT_OFF`): these settings were chosen on that base, and a
        click says a move was good rather than that a place was reached, which is what
        hindsight reads a rise in reward as (``docs/choices.md`` has what was measured of
        them together). Not the default for ``binary_feedback``: the thesis's rules 6-3
        and 6-4 stay that.

        Parameters
        ----------
        credit_weights
            The chance of each delay in steps, from 0; ``(1.0,)`` for a person on time.
        system
            ``"A"``, ``"R"`` or ``"AR"``.

        Returns
        -------
        LearnerConfig
            That configuration.
        """
        return cls(system=system, binary_feedback=True, credit_weights=credit_weights,
                   click_evidence=PEOPLE_EVIDENCE, penalty_credit="none",
                   exploration=PEOPLE_EXPLORATION, still_band=PEOPLE_BAND,
                   penalty_erosion=PEOPLE_EROSION, penalty_doubt=True,
                   credit_salience=PEOPLE_SALIENCE, praise_backoff=True, **HINDSIGHT_OFF)

    def to_dict(self, version: int | None = None) -> dict[str, Any]:
        """The configuration as plain JSON values.

        Parameters
        ----------
        version
            The format to write (:data:`CONFIG_FORMAT` unless given): the current one
            names every field and its ``"format"``; format 1, what uwl wrote before the
            format was named, names no format and leaves out the fields of
            :data:`FORMAT_1_OMITTED` while they are at what their absence meant
            (:data:`ABSENT_MEANT`), as a cache key of a stored run holds them
            (:meth:`cache_key`).

        Returns
        -------
        dict
            Field names and values; :meth:`from_dict` reads them back as this
            configuration (format 1 with ``version=1``).

        Raises
        ------
        UwlInputError
            On a format that is not 1 or :data:`CONFIG_FORMAT`.
        """
        data = asdict(self)
        if version is None or version == CONFIG_FORMAT:
            return {"format": CONFIG_FORMAT, **data}
        if version != 1:
            raise UwlInputError(f"a configuration is written in format 1 or "
                                f"{CONFIG_FORMAT}, not {version!r}")
        meant = ABSENT_MEANT[1]
        return {k: v for k, v in data.items()
                if not (k in FORMAT_1_OMITTED and v == meant[k])}

    def cache_key(self) -> dict[str, Any]:
        """The configuration as a stored run's cache key names it: format 1
        (:meth:`to_dict`), so that the runs stored before the format was named are found.

        A field added after format 1 is named in the key, and so changes every key; one
        that should not is left out here at its value from before it existed.

        Returns
        -------
        dict
            ``to_dict(KEY_FORMAT)``.
        """
        return self.to_dict(KEY_FORMAT)

    @classmethod
    def from_dict(cls, data: dict[str, Any], version: int | None = None) -> LearnerConfig:
        """Build a configuration from :meth:`to_dict` output.

        Every field the dict does not name takes its default, so
        ``from_dict({"system": "A"}) == LearnerConfig(system="A")``. A dict written in an
        older format is read as it meant only where that format is named, in the dict's
        ``"format"`` or as ``version`` (as python-control's ``use_legacy_defaults`` names
        the release whose defaults it wants): :func:`upgrade_config` then gives each field
        that format left out what its absence meant (:data:`ABSENT_MEANT`), so that, say,
        a configuration uwl stored before its default took hindsight reads back as the
        learner it was.

        Parameters
        ----------
        data
            Field names and values, and optionally ``"format"``.
        version
            The format of a dict that names none: 1 for what uwl wrote before the format
            was named (a checkpoint of format 3 or older, a stored run's cache key);
            :data:`CONFIG_FORMAT` unless given.

        Returns
        -------
        LearnerConfig
            The configuration.

        Raises
        ------
        UwlInputError
            On an unknown field or format, or a bad value.
        """
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known - {"format"})
        if unknown:
            raise UwlInputError(f"unknown LearnerConfig fields: {', '.join(unknown)}")
        current = upgrade_config(data, version)
        return cls(**{k: v for k, v in current.items() if k != "format"})

CONFIG_FORMAT = 2
"""The version of :meth:`LearnerConfig.to_dict`'s dict, written in it as ``"format"``.
Format 2 names every field, and a field a dict does not name takes its default; format 1
(what uwl wrote before the format was named, without ``"format"``) left fields out, and a
field it does not name meant what :data:`ABSENT_MEANT` says: it is read so where it is
named, ``LearnerConfig.from_dict(data, version=1)``."""
KEY_FORMAT = 1
"""The format of :meth:`LearnerConfig.cache_key`: the one the stored runs' keys are in."""


def upgrade_config(data: dict[str, Any], version: int | None = None) -> dict[str, Any]:
    """A stored configuration brought to :data:`CONFIG_FORMAT`, one format at a time.

    Each step from format ``v`` names every field that a format-``v`` dict left out with
    what that meant, :data:`ABSENT_MEANT` ``[v]``; a field missing from a current-format
    dict then takes its default.

    Parameters
    ----------
    data
        Field names and values; ``"format"``, where named, a format from 1 to
        :data:`CONFIG_FORMAT`.
    version
        The format of a dict that names none (:data:`CONFIG_FORMAT` unless given); a dict
        that names one must name this one.

    Returns
    -------
    dict
        A new dict, with ``"format": CONFIG_FORMAT``.

    Raises
    ------
    UwlInputError
        On a format that is not one of those, or a dict whose format is not ``version``.
    """
    given = CONFIG_FORMAT if version is None else version
    named = data.get("format", given)
    for v in (given, named):
        if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= CONFIG_FORMAT:
            raise UwlInputError(f"configuration format {v!r}, expected 1 to "
                                f"{CONFIG_FORMAT}")
    if version is not None and named != version:
        raise UwlInputError(f"a configuration of format {named} read as format {version}")
    out = dict(data)
    for v in range(named, CONFIG_FORMAT):
        out = {**ABSENT_MEANT[v], **out, "format": v + 1}
    out["format"] = CONFIG_FORMAT
    return out

HINDSIGHT_OFF: dict[str, Any] = {
    "hindsight": 0, "probe_steps": 1, "probe_block": 1, "quiet_per_walk": False,
    "wall_probe": False, "excursion_growth": False, "hold_best": False, "loss_probe": False,
    "target_limit": 1.0, "slope_floor": 0.0, "secant_step": False}
"""The fields uwl's default sets for hindsight, excursions from a flat area, probe waits
shared by blocks of cells, quiet spells per walk, a fresh probe wait at a wall, the hold of
a walk's best reward, the shortest probe wait below it, targets within 0.8 K, an output
slope of at least 0.05 and the secant step (``docs/choices.md``), at the values that turn
each off: :meth:`LearnerConfig.faithful` and :meth:`LearnerConfig.without_hindsight`."""
PEOPLE_EVIDENCE = 5.0
"""``click_evidence`` of :meth:`LearnerConfig.for_people`, chosen on seeds 100-109."""
PEOPLE_EXPLORATION = 0.15
"""``exploration`` of :meth:`LearnerConfig.for_people`, chosen on seeds 100-109."""
PEOPLE_EROSION = 1.0
"""``penalty_erosion`` of :meth:`LearnerConfig.for_people`, with ``penalty_doubt``: a
penalty spends as much credit as a rewarding click gives; chosen on seeds 100-129 (of 1
and 5)."""
PEOPLE_SALIENCE = 1.0
"""``credit_salience`` of :meth:`LearnerConfig.for_people`: a click's shares weighted by
each move's size; chosen on seeds 100-159 (of 0, 1 and 2)."""
PEOPLE_BAND = 0.1
"""``still_band`` of :meth:`LearnerConfig.for_people`, chosen on seeds 100-109 (of 0.1 and
0.25)."""
ABSENT_MEANT: dict[int, dict[str, Any]] = {
    1: {
        # the fields of uwl.selection and the later opt-in fields of probing and the
        # memory, which format 1 left out while they were off
        "selection": "thesis", "advantage_rate": 0.2, "advantage_share": 0.3,
        "advantage_ceiling": 1.0, "advantage_undo": False, "dither": 0.0,
        "dither_when": "always", "excursion_after": 0, "probe_growth": 0, "still_band": 0.0,
        # the fields of uwl.credit and credit_move, left out while off
        "credit_weights": (1.0,), "click_evidence": 0.0, "penalty_credit": "window",
        "credit_move": "applied", "penalty_erosion": 0.0, "penalty_doubt": False,
        "credit_salience": 0.0, "praise_backoff": False,
        # hindsight and the rules that came with it, off: a format-1 dict stored before
        # they existed names none of them (HINDSIGHT_OFF, frozen as it was then)
        "hindsight": 0, "probe_steps": 1, "probe_block": 1, "quiet_per_walk": False,
        "wall_probe": False, "excursion_growth": False, "hold_best": False,
        "loss_probe": False, "target_limit": 1.0, "slope_floor": 0.0, "secant_step": False,
    },
}
"""Per old format ``v``, what a field a format-``v`` dict does not name meant: the value it
had before it existed. :func:`upgrade_config` fills them in; a new format that adds a
field whose absence from older dicts did not mean its default adds an entry here."""
FORMAT_1_OMITTED: tuple[str, ...] = (
    "credit_weights", "selection", "advantage_rate", "advantage_share", "advantage_ceiling",
    "advantage_undo", "dither", "dither_when", "wall_probe", "excursion_growth",
    "excursion_after", "probe_growth", "hold_best", "target_limit", "loss_probe",
    "still_band", "secant_step", "click_evidence", "penalty_credit", "credit_move",
    "penalty_erosion", "penalty_doubt", "credit_salience", "praise_backoff")
"""The fields format 1 left out while they were at what their absence meant
(:data:`ABSENT_MEANT` ``[1]``), so that its keys read as they did before the fields
existed; every other field it named."""
