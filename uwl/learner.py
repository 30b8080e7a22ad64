"""The using-while-learning learner: two verbs, ``act`` and ``observe`` (Fig. 6-10).

Every step the caller asks ``y = learner.act(x)``, applies ``y`` to the plant, gets the
feedback ΔR from a teacher and tells the learner ``learner.observe(x, y, x_next, dR)``. The
learner then selects training data (8-6, 8-7, or 6-3, 6-4 for clicks), runs one adaptive
epoch and one reactive epoch, as its :class:`~uwl.config.LearnerConfig` says. A move is
credited as the control applied, ``y``, or with ``credit_move="realised"`` as the control
that makes the move the plant made (``h``, less what the plant's own loop added).

What is not the thesis's method lives beside it: probes after a quiet spell in
:mod:`uwl.probing`, the scaling of states to the networks' inputs in :mod:`uwl.scaling`,
and checkpoint files in :mod:`uwl.checkpoint`.
"""

from __future__ import annotations

from collections import deque
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import ArrayLike

from uwl import checkpoint
from uwl.centred import centred
from uwl.checks import ControlCheck, FloatArray, StateCheck, as_feedback, as_vector
from uwl.config import LearnerConfig
from uwl.credit import penalised, salient
from uwl.errors import UwlInputError
from uwl.hindsight import Hindsight
from uwl.level import WalkLevel
from uwl.lookahead import plan
from uwl.measurements import StepMeasurement
from uwl.memory import Move, Proposal, TrainingMemory, Update
from uwl.network import AxisNetworks
from uwl.parts import choose, refuse_unmet
from uwl.plant import Plant
from uwl.probing import Prober
from uwl.recipes import Recipe, for_teacher, recipe
from uwl.scaling import InputScaling
from uwl.selection import ContinuousSelection
from uwl.stall import StallWatch
from uwl.teacher import Teacher
from uwl.threads import AdaptiveThread, ReactiveThread, ThreadStep, Visit, no_step

STOOD = 0.5
"""A move shorter than this share of a memory cell on every axis stood still, for
``praise_backoff``: a probe is longer, and so is a move a person would call progress
on the social positioning plant (25 mm of 50 mm cells)."""


class Learner:
    """A controller that learns online from ΔR and is usable from its first step.

    Parameters
    ----------
    plant
        The plant it controls; its box scales the inputs, its limits K the outputs, and
        its ``h`` (if any) turns bad moves into targets (8-7).
    config
        How it learns: a configuration, whose parts are checked against what the plant and
        the teacher declare (:func:`uwl.parts.refuse_unmet`); or the name of a recipe
        (:mod:`uwl.recipes`); or ``None``, and the learner picks the recipe that fits the
        teacher (:func:`uwl.recipes.for_teacher`). System A, R or A-R is
        ``config.system``.
    seed
        Seeds the initial weights: the same seed gives the same numbers.
    resolution
        Memory cells per state axis; defaults to the plant's ``memory_resolution``
        attribute, else 60 (the thesis's 60 x 60 grid).
    teacher
        The teacher it will be taught by, if known: a reward (``binary`` false) or clicks,
        with the comment rate and delay a person declares. It is read here, not kept; the
        caller still passes the feedback to :meth:`observe`.

    Raises
    ------
    UwlInputError
        If a configuration asks for a part the plant cannot serve, reads the feedback
        otherwise than the teacher gives it, or names an unknown recipe.
    """

    def __init__(self, plant: Plant, config: LearnerConfig | str | None = None, seed: int = 0,
                 resolution: ArrayLike | None = None, *, teacher: Teacher | None = None):
        self.plant = plant
        self.model = centred(plant)
        """The plant as the learner sees it (:mod:`uwl.centred`): itself, or for a control
        range that is not symmetric, its controls less the range's centre."""
        self._centre = None if self.model is plant else plant.control_centre
        self.recipe: Recipe | None = None
        """The recipe the configuration came from; ``None`` for a configuration given."""
        if isinstance(config, LearnerConfig):
            refuse_unmet(config, plant, teacher)
            self.config = config
        else:
            self.recipe = for_teacher(teacher) if config is None else recipe(config)
            self.config = self.recipe.config(plant=plant, teacher=teacher)
        self.teacher_kind = _teacher_kind(teacher, self.config)
        """What the learner was told of its teacher, in words (:meth:`describe`)."""
        self.seed = int(seed)
        cfg = self.config
        self.choices = choose(cfg, plant)
        """Which parts run, and why (:mod:`uwl.parts`)."""
        on = {c.part.name: c.on for c in self.choices}
        if resolution is None:
            resolution = getattr(plant, "memory_resolution", 60)
        self.scaling = InputScaling(plant.state_low, plant.state_high, cfg.input_range)
        """How the networks see a state (the box onto ``±input_range``)."""
        self.memory = TrainingMemory(plant.state_low, plant.state_high, resolution, plant.m,
                                     replace_ties=cfg.replace_ties, scaling=self.scaling,
                                     control_limit=plant.control_limit,
                                     recent=len(cfg.credit_weights) - 1)
        if cfg.target_limit < 1.0:
            self.memory.target_limit = cfg.target_limit * np.asarray(plant.control_limit,
                                                                      dtype=np.float64)
        self.generator = torch.Generator().manual_seed(self.seed)
        """The torch generator that drew the initial weights."""
        self.networks = AxisNetworks(plant.n, plant.m, cfg.hidden, cfg.activation_alpha,
                                     cfg.init_scale, self.generator, cfg.output_init_scale)
        self.networks.momentum = cfg.momentum
        self.networks.slope_floor = cfg.slope_floor
        self.networks.secant = cfg.secant_step
        pattern = cfg.epoch == "pattern"
        norm = cfg.normalised_step
        self.adaptive = AdaptiveThread(cfg.adaptive_limit, cfg.adaptive_beta, pattern, norm)
        self.reactive = ReactiveThread(cfg.reactive_limit, cfg.reactive_beta,
                                       cfg.reactive_decay, cfg.reactive_window, pattern, norm)
        self.prober = Prober(cfg, plant.control_limit, np.random.default_rng(self.seed))
        """The probes after a quiet spell (not in the thesis; off with ``exploration=0``)."""
        self.step = 0
        self.window: deque[Visit] = deque(maxlen=cfg.reactive_window + 1)
        """The reactive window: the last c + 1 steps' states, oldest first (6-1)."""
        self.hindsight = Hindsight(cfg.hindsight, self.model, self.memory)
        """The walk's last moves, looked back on when its reward rises (:mod:`uwl.hindsight`)."""
        # what each part needs of the plant decides whether it runs (uwl.parts)
        self._use_h = on["undo by h"]
        self._reverse = on["reverse undo"]
        self._doubt = on["doubt"]
        self._hindsight_on = on["hindsight"]
        self._wall_probe = on["wall probes"]
        self._hold = on["hold"]
        # the walk's reward level is followed for the hold and for loss probes
        self._track = self._hold or on["loss probes"]
        self._realised = on["realised move"]
        self._band = on["still band"]
        self.stall = None if cfg.binary_feedback else StallWatch(type(plant).__name__)
        """Warns once when walk after walk ends no higher than it began (:mod:`uwl.stall`);
        ``None`` for clicks."""
        self.walk = WalkLevel()
        """The walk's reward level, which the hold and loss probes read (:mod:`uwl.level`)."""
        self._limit = plant.control_limit
        self._m = plant.m
        # the thesis's rules 6-3, 6-4 as written, or with credit for late clicks (uwl.credit)
        self._weighs_clicks = (len(cfg.credit_weights) > 1 or cfg.click_evidence > 0
                               or cfg.penalty_credit != "window")
        self._idle = no_step(plant.m)  # the record of a thread the system does not run
        self._check_state = StateCheck(plant.state_low, plant.state_high)
        self._check_control = ControlCheck(plant.control_limit, plant.control_centre)
        self.selection: ContinuousSelection | None = (
            ContinuousSelection(cfg, plant.control_limit, self.seed)
            if cfg.selection != "thesis" or cfg.dither > 0 else None)
        """The advantage rule and dither (:mod:`uwl.selection`), where the config asks."""
        # what act() found for its state, which observe() is usually given next: the raw
        # bytes of the checked state, its network inputs and its memory cell (if looked up)
        self._acted: tuple[bytes, FloatArray, tuple[int, ...] | None] | None = None
        # the plan act() made (lookahead): the state's bytes, the plan, the field's control
        self._planned: tuple[bytes, FloatArray, FloatArray] | None = None
        self._plans = on["lookahead"]
        self._plan_limit = cfg.target_limit * np.asarray(plant.control_limit, dtype=np.float64)

    # -- the two verbs --------------------------------------------------------------------------
    def act(self, x: ArrayLike, explore: bool = True) -> FloatArray:
        """The control ``y = μ̃(x)`` for state ``x``: each axis network's output times K.

        Parameters
        ----------
        x
            The plant's state, inside its box.
        explore
            Whether the learner may probe (:mod:`uwl.probing`). ``False`` gives the
            networks' control alone, and the step is not a probe: the way to use what was
            learnt without learning on, since a learner that is never told its feedback
            (no :meth:`observe`) counts no quiet steps, and once a quiet spell had begun
            it would probe at every step.

        Returns
        -------
        FloatArray
            The control (m,), within the limits K; with ``explore``, a probe instead once
            the learner has had no feedback for a while.

        Raises
        ------
        UwlInputError
            If ``x`` is not a finite state inside the box; nothing is changed.
        """
        y = self._act(self._check_state("state x", x), explore)
        return y if self._centre is None else y + self._centre

    def _act(self, xv: FloatArray, explore: bool) -> FloatArray:
        """:meth:`act` around the centre of the control range (:mod:`uwl.centred`)."""
        u = self.scaling(xv)
        y = self._banded(xv, self.networks(u) * self._limit)
        if self._plans:
            planned = plan(xv, y, self._field, self.model, self.config.lookahead,
                           self._plan_limit)
            self._planned = (xv.tobytes(), planned, y)
            y = planned
        if not explore:
            self.prober.cancel()
            return np.asarray(y, dtype=np.float64)
        cell = self.memory.cell(xv) if self.prober.active else None
        self._acted = (xv.tobytes(), u, cell)
        if self.selection is not None:
            return self.selection.dither(self.prober.move(cell, y))
        return self.prober.move(cell, y)

    def _field(self, x: FloatArray) -> FloatArray:
        """The networks' control at ``x``, times K: the field a plan follows."""
        return np.asarray(self.networks(self.scaling(x)) * self._limit, dtype=np.float64)

    def _asked(self, x: FloatArray, y: FloatArray, credited: FloatArray) -> FloatArray:
        """What the move is credited as: where ``y`` is the plan act() made at ``x`` and the
        move is credited as ``y``, the field's own control there (:mod:`uwl.lookahead`)."""
        planned = self._planned
        if (planned is None or planned[0] != x.tobytes() or not np.array_equal(y, planned[1])
                or not np.array_equal(credited, y)):
            return credited
        return planned[2]

    def _banded(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """``y``, or ``h(x, 0)`` where its move by ``g`` is inside the ``still_band`` and the
        state's cell holds a target (elsewhere the field is the networks' extrapolation,
        and a robot kept still there would go unjudged)."""
        if not self._band:
            return y
        band = self.config.still_band
        move = as_vector("g(y, x)", self.model.g(y, x), self.plant.n)
        if (np.all(np.abs(move) < band * self.memory.width)
                and self.memory.target(self.memory.cell(x)) is not None):
            return self._keep(x)
        return y

    def _keep(self, x: FloatArray) -> FloatArray:
        """``h(x, 0)``, the control that keeps the state at ``x``, clipped to the limits."""
        still = as_vector("h(x, dx)", self.model.h(x, np.zeros_like(x)), self._m)
        return np.clip(still, -self._limit, self._limit)

    def begin_walk(self) -> None:
        """Start a new walk (an episode): the quiet spell and the walk's path end here.

        A quiet spell counts the steps of one walk without feedback (with
        ``quiet_per_walk``), so one that ended the last walk (at its top step, say) does
        not make the new walk's first move a probe; and ``hindsight`` looks back only on
        this walk's moves, as ``praise_backoff``'s back-off lasts for this walk alone. A
        loop that does not call it loses neither data nor safety: the path is also cut
        wherever a move does not start where the last one ended.
        """
        if self.stall is not None:
            self.stall.end_walk()
        self.prober.new_walk()
        self.walk.new_walk()
        self.hindsight.clear()

    def probe_wait(self, x: ArrayLike) -> float:
        """The quiet steps after which the learner probes at state ``x``.

        Parameters
        ----------
        x
            The plant's state, inside its box.

        Returns
        -------
        float
            ``exploration_after`` times ``exploration_backoff`` to the power of the probe
            rounds that found nothing better in ``x``'s cell, at most
            ``exploration_max_wait``.
        """
        return self.prober.wait(self.memory.cell(self._check_state("state x", x)))

    def observe(self, x: ArrayLike, y: ArrayLike, x_next: ArrayLike, dR: float
                ) -> StepMeasurement:
        """Learn from one step: ``y`` was applied at ``x``, the plant went to ``x_next``, and
        the teacher said ``dR``.

        Parameters
        ----------
        x
            The state the step started from.
        y
            The control applied, within the limits K.
        x_next
            The state the plant went to.
        dR
            The feedback ΔR: a reward change in [-1, 1], or a click in {-1, 0, 1} with
            ``binary_feedback``.

        Returns
        -------
        StepMeasurement
            What the step measured: the updates of the memory, each thread's error and rate.

        Raises
        ------
        UwlInputError
            On a bad value; the learner is then left exactly as it was.
        """
        xv = self._check_state("state x", x)
        xn = self._check_state("state x_next", x_next)
        yv = self._check_control("control y", y)
        if self._centre is not None:
            yv = yv - self._centre
        d = as_feedback(dR, self.config.binary_feedback)
        undo = self._undo(xv, yv, xn) if d < 0 else None
        # asked of the plant before anything changes, as the undo is
        credited = self._asked(xv, yv, self._credited(xv, yv, xn))
        # asked of g before anything changes: a g that is refused leaves the learner as it was
        stopped = self._wall_probe and d == 0 and self._stopped(xv, yv, xn)
        # asked before the memory remembers this move: the window it looks back over
        content = self._content(xv, yv, xn, d)

        k = self.step
        probed = self.prober.probing is not None  # the prober forgets it in feedback
        u, cell = self._inputs_and_cell(xv)
        sel = self.selection
        if sel is not None and sel.advantage:
            # the advantage rule weighs the control applied, dither included (uwl.selection)
            updates = sel.select(self.memory, k, yv, d, cell)
        else:
            updates = self._select(k, xv, credited, xn, d, undo, cell)
        if sel is not None:
            sel.feedback(d)
        self.window.append(Visit(k, xv, u, cell))
        adaptive = self._adaptive_epoch() if self.config.adaptive else self._idle
        reactive = self._reactive_epoch(k) if self.config.reactive else self._idle
        self.step = k + 1
        self.prober.feedback(d)
        if content:
            self.prober.content_with(cell)
        if self._wall_probe:
            self.prober.blocked(cell if stopped else None)
        if self.stall is not None:
            self.stall.observe(d)
        return StepMeasurement(k, yv, d, tuple(updates), len(self.memory), adaptive, reactive,
                               probed)

    # -- inside a step ---------------------------------------------------------------------------
    def _content(self, x: FloatArray, y: FloatArray, x_next: FloatArray, d: float) -> bool:
        """Whether a rewarding click praises a robot that stood (``praise_backoff``): no
        probe was made, and every move the click may be about over ``credit_weights`` is
        under :data:`STOOD` of a cell on every axis."""
        if not (self.config.praise_backoff and d > 0) or self.prober.probing is not None:
            return False
        mem = self.memory
        window = mem.credit(self.config.credit_weights, Move(self.step, x, y, x_next))
        return all(bool(np.all(np.abs(self.model.difference(mv.x, mv.x_next))
                                < STOOD * mem.width))
                   for _, mv in window)

    def _inputs_and_cell(self, xv: FloatArray) -> tuple[FloatArray, tuple[int, ...]]:
        # the state act() was asked about, as a walk passes it: its inputs and cell are known
        acted = self._acted
        if acted is not None and acted[0] == xv.tobytes():
            cell = acted[2]
            return acted[1], self.memory.cell(xv) if cell is None else cell
        return self.scaling(xv), self.memory.cell(xv)

    def _credited(self, x: FloatArray, y: FloatArray, x_next: FloatArray) -> FloatArray:
        """The control the move from ``x`` to ``x_next`` is credited as (``credit_move``):
        ``y``, or, where the plant did not make the move its model says ``y`` makes, the
        control that makes the move it did make, less what its loop added:
        ``h(x, x' - x - a)`` clipped to K."""
        if not self._realised:
            return y
        plant = self.model
        added = as_vector("loop_move(x, y, x_next)", plant.loop_move(x, y, x_next), plant.n)
        # the move by the model, as Plant.step makes it (8-5): on a plant that does what it
        # is told this is x_next to the bit, so y is stored exactly as the thesis stores it
        model, _ = plant.confine(x + as_vector("g(y, x)", plant.g(y, x), plant.n) + added)
        if np.array_equal(model, x_next):
            return y
        made = as_vector("h(x, dx)", plant.h(x, plant.difference(x, x_next) - added), self._m)
        return np.clip(made, -self._limit, self._limit)

    def _undo(self, x: FloatArray, y: FloatArray, x_next: FloatArray) -> FloatArray | None:
        """The control that undoes a move (8-7): ``h``'s, else the reverse move, or none."""
        if self._use_h:
            return self._undo_target(x, x_next)
        return -y if self._reverse else None

    def _undo_target(self, x: FloatArray, x_next: FloatArray) -> FloatArray:
        """h(x', x - x') (8-7), the control that undoes the move, clipped to the limits."""
        target = as_vector("h(x, dx)", self.model.h(x_next, self.model.difference(x_next, x)),
                           self._m)
        return np.clip(target, -self._limit, self._limit)

    def _select(self, k: int, x: FloatArray, y: FloatArray, x_next: FloatArray, d: float,
                undo: FloatArray | None, cell: tuple[int, ...]) -> list[Update]:
        # y is the control the move is credited as (_credited): the applied one by default
        mem = self.memory
        proposals: list[Proposal] = []
        if self.config.binary_feedback:
            move = Move(k, x, y, x_next)
            if self._weighs_clicks:
                updates = self._credit(k, move, d, undo)
                mem.remember(move)
                return updates
            if d > 0:  # rule 6-3
                proposals.append(Proposal("6-3", cell, y))
            elif d < 0 and undo is not None:  # rule 6-4
                proposals.append(Proposal("6-4", mem.cell(x_next), undo))
            mem.remember(move)
            return self._propose(k, proposals)
        # the walk goes on where the last move ended; else its level is not known yet
        goes_on = self._track and self.walk.goes_on(x)
        hold = self._keep(x) if goes_on and self._hold and self.walk.at_best_and_lost(d) else None
        hindsight = None
        if self._hindsight_on:
            move = Move(k, x, y, x_next)
            # planned first: an h that is refused leaves the memory as it was
            hindsight = self.hindsight.propose(move, d, cell)
        proposals.append(Proposal("8-6", cell, y, d))  # rule 8-6
        if undo is not None:  # rule 8-7
            proposals.append(Proposal("8-7", mem.cell(x_next), undo, -d))
        if hold is not None:
            proposals.append(Proposal("hold", cell, hold, -d))
        if self._track:
            self._climb(x_next, d, goes_on)
        if hindsight is not None:
            proposals += hindsight
            self.hindsight.extend(move, d)
        return self._propose(k, proposals)

    def _propose(self, k: int, proposals: list[Proposal]) -> list[Update]:
        """Give the memory each proposal in turn, through its one way in; the changes."""
        updates = []
        for proposal in proposals:
            update = self.memory.propose(k, proposal)
            if update is not None:
                updates.append(update)
        return updates

    def _climb(self, x_next: FloatArray, d: float, goes_on: bool) -> None:
        self.walk.climb(x_next, d, goes_on)
        self.prober.at_level(self.walk.level, self.walk.best)

    def _credit(self, k: int, move: Move, d: float, undo: FloatArray | None) -> list[Update]:
        """Rules 6-3 and 6-4 for each move a late click may be about (``credit_weights``),
        weighed as :mod:`uwl.credit` says (``click_evidence``, ``penalty_credit``)."""
        if d == 0:
            return []
        mem, cfg = self.memory, self.config
        credited = mem.credit(cfg.credit_weights, move)
        if cfg.credit_salience > 0:  # the moves the person could see (uwl.credit)
            sizes = [float(np.linalg.norm(self.model.difference(mv.x, mv.x_next) / mem.width))
                     for _, mv in credited]
            credited = salient(credited, sizes, cfg.credit_salience)
        cap = cfg.click_evidence
        if d > 0:  # rule 6-3 for each move the click may be about
            return self._propose(k, [Proposal("6-3", mem.cell(mv.x), mv.y, share=share,
                                              evidence=cap) for share, mv in credited])
        eroded = [(mem.cell(mv.x), share * cfg.penalty_erosion) for share, mv in credited
                   if cfg.penalty_erosion > 0 and cap > 0]
        credited = penalised(credited, move, cfg.penalty_credit)
        # all first: a refused one leaves the memory as it was
        targets = [undo if mv is move else self._undo(mv.x, mv.y, mv.x_next)
                   for _, mv in credited] if undo is not None else []
        keeps = [self._keep(mem.centre(cell)) for cell, _ in eroded] if self._doubt else []
        updates: list[Update] = []
        for i, (cell, amount) in enumerate(eroded):
            spent = mem.erode(cell, amount) <= 0
            if spent and keeps:
                updates += self._propose(k, [Proposal("doubt", cell, keeps[i], 0.0)])
        if undo is None or not credited:
            return updates
        # rule 6-4 for each move the click may be about
        return updates + self._propose(k, [
            Proposal("6-4", mem.cell(mv.x_next), target, share=share, evidence=cap)
            for (share, mv), target in zip(credited, targets, strict=True)
            if target is not None])

    def _stopped(self, x: FloatArray, y: FloatArray, x_next: FloatArray) -> bool:
        """Whether the plant made less than half the move its model ``g`` (8-5) says ``y``
        makes from ``x``, a move of at least a quarter of a memory cell: a wall."""
        want = as_vector("g(y, x)", self.model.g(y, x), self.plant.n) / self.memory.width
        size = float(want @ want)
        if size < 0.0625:  # a quarter of a cell, in cells
            return False
        made = float((self.model.difference(x, x_next) / self.memory.width) @ want)
        return made < 0.5 * size

    def _adaptive_epoch(self) -> ThreadStep:
        U, T = self.memory.scaled_patterns()
        return self.adaptive.epoch(self.networks, U, T)

    def _reactive_epoch(self, k: int) -> ThreadStep:
        target_of = self.memory.scaled_target
        # oldest first, so the newest pattern comes last; a visit whose cell holds no
        # target is not a pattern
        held = [(visit, target) for visit in self.window
                if (target := target_of(visit.cell)) is not None]
        if not held:
            return ThreadStep(np.zeros(self._m), np.zeros(self._m), 0)
        steps = np.array([visit.step for visit, _ in held], dtype=np.float64)
        return self.reactive.epoch(self.networks, k, steps,
                                   np.array([visit.inputs for visit, _ in held]),
                                   np.array([target for _, target in held]))

    # -- surfaces --------------------------------------------------------------------------------
    def output(self, states: ArrayLike) -> FloatArray:
        """The controller's output ``μ̃(x)`` for many states at once, without probes.

        Parameters
        ----------
        states
            States (N, n).

        Returns
        -------
        FloatArray
            The controls (N, m).

        Raises
        ------
        UwlInputError
            If ``states`` is not a finite array of shape (N, n).
        """
        try:
            xs = np.asarray(states, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise UwlInputError(f"states must be numbers, got {states!r}") from exc
        if xs.ndim != 2 or xs.shape[1] != self.plant.n:
            raise UwlInputError(f"states must have shape (N, {self.plant.n}), got {xs.shape}")
        if not np.isfinite(xs).all():
            raise UwlInputError("states must be finite, got NaN or inf")
        out = np.asarray(self.networks(self.scaling(xs)) * self._limit)
        return out if self._centre is None else out + self._centre

    @property
    def refused(self) -> dict[str, int]:
        """The numbers the networks' guards refused: non-finite outputs, epochs given a
        non-finite target and weight updates that would have made a weight non-finite
        (:attr:`uwl.network.AxisNetworks.refused`); all 0 in a healthy run."""
        return dict(self.networks.refused)

    # -- checkpoints -------------------------------------------------------------------------------
    def state_dict(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """The learner's whole state: JSON metadata and arrays, as a checkpoint holds them."""
        return checkpoint.learner_state(self)

    def save(self, path: str | Path, teacher: Teacher | None = None) -> None:
        """Write the whole learner to one NPZ file, atomically (temporary file, fsync, then
        rename): a process killed while saving leaves the last whole file.

        Parameters
        ----------
        path
            The file; missing folders are made.
        teacher
            A teacher whose own state (random generators, answers held back) is saved
            with the learner, for :meth:`load` to restore.
        """
        checkpoint.save_learner(self, path, teacher)

    @classmethod
    def load(cls, path: str | Path, plant: Plant, teacher: Teacher | None = None,
             any_reward: bool = False) -> Learner:
        """Read a learner written by :meth:`save`; it continues as if it had never stopped.

        Parameters
        ----------
        path
            The checkpoint file.
        plant
            The plant to control: of the saved one's class, with its dimensions, box,
            limits and reward.
        teacher
            A teacher built as the one saved with the learner; its saved state is
            restored into it.
        any_reward
            Allow a plant whose reward differs from the saved one's (another preference
            on the same map), to learn it on from what was learnt.

        Returns
        -------
        Learner
            The learner as it was saved.

        Raises
        ------
        UwlInputError
            If the file is not a whole learner checkpoint, was saved for another plant or
            preference, or keeps no state for ``teacher``; naming the file and the problem.
        """
        return checkpoint.load_learner(path, plant, cls, teacher, any_reward)

    def clone(self, config: LearnerConfig | None = None, plant: Plant | None = None
              ) -> Learner:
        """An independent copy in the identical state (weights, memory, probes, RNGs).

        Parameters
        ----------
        config
            Learn on with this configuration instead (another system, say); the state is
            kept as it is.
        plant
            Control this plant instead: one with the same box and limits (another
            preference on the same map, say).

        Returns
        -------
        Learner
            The copy; the same calls give the same numbers as they would on ``self``.
        """
        return checkpoint.clone_learner(self, type(self), config, plant)

    def describe(self) -> str:
        """What the learner picked and why, in words: the plant and teacher it was told
        of, the recipe, and every part (:mod:`uwl.parts`) with whether it runs.

        Returns
        -------
        str
            Several lines, one per part.
        """
        plant = self.plant
        has = "with" if plant.has_inverse else "without"
        lines = [repr(self),
                 f"plant: {type(plant).__name__}, n={plant.n} states, m={plant.m} controls, "
                 f"{has} an inverse model h, dt={plant.dt:g} s",
                 f"teacher: {self.teacher_kind}",
                 "recipe: " + (self.recipe.describe() if self.recipe is not None
                               else "none, a configuration given"),
                 "parts:"]
        lines += ["  " + c.line() for c in self.choices if c.why != "not asked for"]
        quiet = [c.part.name for c in self.choices if c.why == "not asked for"]
        if quiet:
            lines.append("  not asked for: " + ", ".join(quiet))
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (f"Learner(plant={type(self.plant).__name__}, system={self.config.system!r}, "
                f"seed={self.seed}, step={self.step}, patterns={len(self.memory)})")


def _teacher_kind(teacher: Teacher | None, cfg: LearnerConfig) -> str:
    """The teacher as the learner was told of it, in words."""
    if teacher is None:
        return ("clicks (binary_feedback), no teacher declared" if cfg.binary_feedback
                else "a reward (no teacher declared)")
    name = type(teacher).__name__
    if not teacher.binary:
        return f"{name}, a graded reward on {teacher.comment_rate:.0%} of steps"
    delay = teacher.delay
    late = ("on time" if delay is None
            else f"{delay.low_s:g}-{delay.high_s:g} s late")
    return f"{name}, clicks on {teacher.comment_rate:.0%} of steps, {late}"
