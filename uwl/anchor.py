"""A learner that, far from where it believes the goal is, goes straight for it.

The networks learn a field from the moves a learner made and what was said of them. Near
where it was taught that field is good, but far from there it is what the networks
extrapolate from a few judged moves: on a plant whose own loop makes most of the moves (a
robot behind a walker), it points the right way but too weakly and loosely to bring the
state back. :class:`GoalAnchor` keeps a :class:`~uwl.belief.GoalBelief` of where the
teacher wants the state, from the same feedback the learner is given. Farther than
``radius`` memory cells from the belief's goal it applies the control that goes straight
there, ``h(o, goal - o)`` (the inverse of 8-5) shortened to within the step limit, from
the origin ``o`` the plant's next step starts from (:meth:`uwl.plant.Plant.step_origin`:
``x`` itself unless the plant's own loop holds the last step's place); nearer, the
learner's own control. The learner is given every step as it was made, so it learns from
the anchored moves as from its own. A person who answers late judges an earlier move: the
belief weighs the walk's last moves by the learner's ``credit_weights`` (belief-5), as the
learner credits them. Not in the thesis.

Measured (``docs/choices.md``): behind a walking person, where the robot's own loop makes
most of the moves, it more than doubled the share of time at the wanted place, higher on
all 20 seeds; on the ideal plant it halved regret and raised strict success; with the
simulated people of the teachers page, whose learner already succeeds, it did harm. Judge
it on your own runs before relying on it.
"""

from __future__ import annotations

from collections import deque
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from uwl.belief import GoalBelief
from uwl.checkpoint import (
    learner_state,
    read_checkpoint,
    restore_learner,
    restore_teacher,
    write_checkpoint,
)
from uwl.checks import FloatArray, StateCheck, as_number, as_vector
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.lookahead import shortened
from uwl.measurements import StepMeasurement
from uwl.plant import Plant
from uwl.teacher import Teacher

ANCHOR_KEY = "anchor"
"""The name under which a checkpoint keeps the anchor's settings and its belief."""


class GoalAnchor:
    """A controller: a :class:`~uwl.learner.Learner` anchored to a belief of the goal.

    Parameters
    ----------
    learner
        The learner; its plant must have ``h`` and a control for every state axis (the
        anchor moves the state straight towards a goal state).
    radius
        How near the belief's goal, in the learner's memory cells, its own control is
        applied (at least 0).
    step
        The anchor's largest control as a share of the limits K, in (0, 1]; by default
        the learner's ``target_limit``.
    belief
        The belief to keep; by default a :class:`~uwl.belief.GoalBelief` over the plant's
        box with its default settings.

    Raises
    ------
    UwlInputError
        If the plant has no ``h`` or fewer controls than state axes, or on a bad value.
    """

    def __init__(self, learner: Learner, radius: float = 3.0, step: float | None = None,
                 belief: GoalBelief | None = None):
        plant = learner.plant
        if not plant.has_inverse or plant.m < plant.n:
            raise UwlInputError(f"a goal anchor moves the state straight to a goal: the plant "
                                f"needs h and a control per state axis (has_inverse "
                                f"{plant.has_inverse}, m = {plant.m}, n = {plant.n})")
        self.learner = learner
        self.plant = plant
        self.radius = as_number("radius", radius, 0.0)
        share = learner.config.target_limit if step is None else as_number(
            "step", step, 0.0, 1.0, low_open=True)
        self.step = share
        """The anchor's largest control as a share of K."""
        self.limit = share * np.asarray(plant.control_limit, dtype=np.float64)
        """The anchor's largest control per axis."""
        self.belief = belief if belief is not None else GoalBelief(plant.state_low,
                                                                   plant.state_high)
        """Where the teacher is believed to want the state."""
        if self.belief.low.size != plant.n:
            raise UwlInputError(f"the belief has {self.belief.low.size} axes, the plant "
                                f"{plant.n}")
        self.anchored = False
        """Whether the last :meth:`act` applied the anchor's control."""
        self.chances = np.asarray(learner.config.credit_weights, dtype=np.float64)
        """The chance that a click is about the move ``d`` steps before the one it is heard
        on (the learner's ``credit_weights``)."""
        self.moves: deque[tuple[FloatArray, FloatArray]] = deque(maxlen=self.chances.size)
        """The walk's last moves, newest first, that a click may be about."""
        self._check_state = StateCheck(plant.state_low, plant.state_high)

    def begin_walk(self) -> None:
        """Start a new walk: the learner's walk ends, and the moves a late click may be
        about; the belief is kept."""
        self.learner.begin_walk()
        self.moves.clear()

    def act(self, x: ArrayLike, explore: bool = True) -> FloatArray:
        """The learner's control at ``x``, or, farther than ``radius`` cells from the
        belief's goal, the control that goes straight there within the step limit, from
        where the plant's next step starts (:meth:`uwl.plant.Plant.step_origin`).

        Parameters
        ----------
        x
            The plant's state, inside its box.
        explore
            Passed to :meth:`uwl.learner.Learner.act` where the learner's control is
            applied; an anchored step is never a probe.

        Returns
        -------
        FloatArray
            The control (m,), within the limits K.

        Raises
        ------
        UwlInputError
            If ``x`` is not a finite state inside the box; nothing is changed.
        """
        xv = self._check_state("state x", x)
        goal = self.belief.goal()
        far = (self.belief.heard > 0 and float(np.linalg.norm(
            self.plant.difference(xv, goal) / self.learner.memory.width)) > self.radius)
        y = self.learner.act(xv, explore=explore and not far)
        self.anchored = far
        if not far:
            return y
        # a plant whose loop holds the last step's place moves from there, not from x
        origin = as_vector("step_origin(x)", self.plant.step_origin(xv), self.plant.n)
        # shortened about the centre of the control range, as the learner sees it
        model = self.learner.model
        made = as_vector("h(x, dx)", model.h(origin, self.plant.difference(origin, goal)),
                         self.plant.m)
        y = shortened(made, self.limit)
        return y if model is self.plant else y + self.plant.control_centre

    def observe(self, x: ArrayLike, y: ArrayLike, x_next: ArrayLike, dR: float
                ) -> StepMeasurement:
        """Learn from one step, as :meth:`uwl.learner.Learner.observe`, and take its
        feedback as evidence of the goal (:meth:`uwl.belief.GoalBelief.update`).

        Parameters
        ----------
        x, x_next
            The states before and after the step.
        y
            The control applied.
        dR
            The feedback, as the learner takes it.

        Returns
        -------
        StepMeasurement
            The learner's measurement of the step.

        Raises
        ------
        UwlInputError
            On a bad value; the learner and the belief are then left as they were.
        """
        measured = self.learner.observe(x, y, x_next, dR)  # checks every value first
        xv, xn = self._check_state("state x", x), self._check_state("state x_next", x_next)
        if self.moves and not np.array_equal(self.moves[0][1], xv):
            self.moves.clear()  # a move that does not start where the last ended: a new walk
        self.moves.appendleft((xv, xn))
        self.belief.judge(list(self.moves), self.chances[:len(self.moves)], float(dR))
        return measured

    # -- checkpoints -------------------------------------------------------------------------
    def save(self, path: str | Path, teacher: Teacher | None = None) -> None:
        """Write the learner, the belief and the anchor's settings to one NPZ file,
        atomically, as :meth:`uwl.learner.Learner.save` does.

        Parameters
        ----------
        path
            The file; missing folders are made.
        teacher
            A teacher whose own state is saved too, for :meth:`load` to restore.
        """
        meta, arrays = learner_state(self.learner, teacher)
        moves = np.array([np.stack(m) for m in self.moves]).reshape(-1, 2, self.plant.n)
        meta[ANCHOR_KEY] = {"radius": self.radius,
                            "step": self.step,
                            "belief": self.belief.settings()}
        arrays = {**arrays, f"{ANCHOR_KEY}_evidence": self.belief.evidence,
                  f"{ANCHOR_KEY}_moves": moves}
        write_checkpoint(path, meta, arrays)

    @classmethod
    def load(cls, path: str | Path, plant: Plant, teacher: Teacher | None = None
             ) -> GoalAnchor:
        """Read an anchored learner written by :meth:`save`; it goes on as if it had never
        stopped.

        Parameters
        ----------
        path
            The file.
        plant
            The plant to control, as for :meth:`uwl.learner.Learner.load`.
        teacher
            A teacher built as the one saved; its saved state is restored into it.

        Returns
        -------
        GoalAnchor
            The anchored learner as it was saved.

        Raises
        ------
        UwlInputError
            If the file is not an anchored learner's checkpoint or does not fit the plant,
            naming the file and the problem.
        """
        meta, arrays = read_checkpoint(path)
        saved = meta.pop(ANCHOR_KEY, None)
        evidence = arrays.pop(f"{ANCHOR_KEY}_evidence", None)
        moves = arrays.pop(f"{ANCHOR_KEY}_moves", None)
        if not isinstance(saved, dict) or evidence is None or moves is None:
            raise UwlInputError(f"{path}: not an anchored learner's checkpoint (use "
                                f"Learner.load for a learner's)")
        learner = restore_learner(meta, arrays, plant, str(path), Learner, same_class=True,
                                  same_reward=True)
        try:
            belief = GoalBelief.restored(plant.state_low, plant.state_high,
                                         saved.get("belief"), evidence)
            anchor = cls(learner, as_number("radius", saved.get("radius"), 0.0),
                         as_number("step", saved.get("step"), 0.0, 1.0, low_open=True),
                         belief)
            if (moves.ndim != 3 or moves.shape[1:] != (2, plant.n) or moves.dtype.kind != "f"
                    or len(moves) > anchor.chances.size or not np.all(np.isfinite(moves))):
                raise UwlInputError(f"the moves must be finite, (k, 2, {plant.n}) with k at "
                                    f"most {anchor.chances.size}, got {moves.shape}")
        except UwlInputError as exc:
            raise UwlInputError(f"{path}: {exc}") from exc
        anchor.moves.extend((np.array(m[0]), np.array(m[1])) for m in moves)
        if teacher is not None:
            restore_teacher(meta, teacher, path)
        return anchor

    def __repr__(self) -> str:
        return f"GoalAnchor({self.learner!r}, radius={self.radius}, belief={self.belief!r})"
