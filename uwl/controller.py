"""The controller contract, two verbs, and the conformance check every controller passes.

A controller is anything with ``act(x) -> y`` and ``observe(x, y, x_next, dR)``: uwl's
:class:`~uwl.learner.Learner`, the baselines, a model-based regulator, a user's own. The walk
runner (:mod:`uwl.walk`) drives any of them. :func:`check_controller` runs the same checks
on each, as gymnasium's ``check_env`` does on every environment and river's estimator
checks on every estimator:

- the same seed gives the same actions;
- ``act`` stays within the control limits, everywhere in the state box;
- ``observe`` with bad input (NaN, a wrong shape, a control beyond the limits, a state
  outside the box, NaN feedback) raises :class:`~uwl.errors.UwlInputError` and leaves the
  controller as it was: it then acts exactly as a twin that never saw the bad call, and
  its ``state_dict()``, where it has one, is unchanged;
- where the controller can be saved and loaded, the loaded copy continues identically.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray, as_feedback, as_vector, in_box
from uwl.errors import UwlInputError
from uwl.plant import Plant
from uwl.teacher import RewardTeacher, Teacher

LIMIT_TOLERANCE = 1e-9
"""How far, relative to ``K``, an action may pass the control limit (rounding)."""


@runtime_checkable
class Controller(Protocol):
    """Anything with uwl's two verbs: ``y = act(x)``, then ``observe(x, y, x_next, dR)``.

    Each step the caller asks for the control at the state, applies it to the plant, gets
    the feedback ΔR from a teacher and tells the controller what happened. A controller
    that learns nothing (an oracle, LQR) still checks what it is told.

    A protocol is never built: a class conforms by having the two methods
    (``isinstance(obj, Controller)`` checks that it has them).
    """

    def act(self, x: ArrayLike) -> FloatArray:
        """The control ``y`` at state ``x``, within the plant's limits ``[-K, K]``.

        Parameters
        ----------
        x
            The state, a vector of the plant's ``n`` values inside its state box.

        Returns
        -------
        FloatArray
            The control, a vector of the plant's ``m`` values.
        """
        ...

    def observe(self, x: ArrayLike, y: ArrayLike, x_next: ArrayLike, dR: float) -> object:
        """Learn from one step: ``y`` was applied at ``x``, the plant went to ``x_next``.

        Parameters
        ----------
        x, x_next
            The states before and after the step.
        y
            The control applied.
        dR
            The teacher's feedback ΔR for the move.

        Returns
        -------
        object
            What the controller reports about the step (a measurement, or ``None``).

        Raises
        ------
        UwlInputError
            On a bad value; the controller is then left exactly as it was.
        """
        ...


def checked_step(x: ArrayLike, y: ArrayLike, x_next: ArrayLike, dR: float,
                 state_low: FloatArray, state_high: FloatArray, control_limit: FloatArray,
                 control_centre: FloatArray | None = None
                 ) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    """One observed step, checked as every controller's ``observe`` must check it.

    Parameters
    ----------
    x, x_next
        The states before and after the step: finite, of the box's length, inside it.
    y
        The control applied: finite, of the limits' length, within them.
    dR
        The feedback: a finite reward change in [-1, 1].
    state_low, state_high
        The state box.
    control_limit
        The limits ``K``.
    control_centre
        The centre of each control axis's range; ``None`` for ``[-K, K]``.

    Returns
    -------
    x, y, x_next, dR
        The values as float vectors and a float.

    Raises
    ------
    UwlInputError
        Naming the first bad value and what was expected.
    """
    n, m = state_low.size, control_limit.size
    xv = as_vector("state x", x, n)
    in_box("state x", xv, state_low, state_high)
    xn = as_vector("state x_next", x_next, n)
    in_box("state x_next", xn, state_low, state_high)
    yv = as_vector("control y", y, m)
    off = yv if control_centre is None else yv - control_centre
    if np.any(np.abs(off) > control_limit * (1.0 + LIMIT_TOLERANCE)):
        where = (f"±{control_limit.tolist()}" if control_centre is None else
                 f"{(control_centre - control_limit).tolist()} to "
                 f"{(control_centre + control_limit).tolist()}")
        raise UwlInputError(f"control y {yv.tolist()} exceeds the control limits {where}")
    return xv, yv, xn, as_feedback(dR, binary=False)


@dataclass
class ControllerCheck:
    """What :func:`check_controller` found: ``ok`` when ``problems`` is empty.

    Parameters
    ----------
    controller
        The controller's class name.
    steps
        The steps of each run the check compared.
    problems
        One line per failed check.
    saved
        Whether the save/load round trip was checked (the controller has ``save`` and a
        class method ``load(path, plant)``).
    """

    controller: str
    steps: int
    problems: list[str] = field(default_factory=list)
    saved: bool = False

    @property
    def ok(self) -> bool:
        """Whether the controller passed every check."""
        return not self.problems


TeacherFactory = Callable[[Plant], Teacher]


class _Twin:
    """A controller driven on the plant with its own teacher, its actions logged."""

    def __init__(self, controller: Controller, plant: Plant, teacher: Teacher, x: FloatArray):
        self.controller, self.plant, self.teacher = controller, plant, teacher
        self.x = x
        self.actions: list[FloatArray] = []

    def propose(self) -> tuple[FloatArray, FloatArray, float]:
        """Act at the current state; the action, the next state and the feedback."""
        y = np.asarray(self.controller.act(self.x), dtype=np.float64)
        _check_action(y, self.plant)
        self.actions.append(y)
        x_next, _ = self.plant.step(self.x, y)
        return y, x_next, float(self.teacher.feedback(self.x, x_next))

    def advance(self, steps: int) -> None:
        """``steps`` whole steps: act, move, observe."""
        for _ in range(steps):
            y, x_next, dR = self.propose()
            self.controller.observe(self.x, y, x_next, dR)
            self.x = x_next


class _FailedCheckError(Exception):
    """A failed check found while driving the controller; its message is the problem."""


def _check_action(y: FloatArray, plant: Plant) -> None:
    if y.shape != (plant.m,) or not np.all(np.isfinite(y)):
        raise _FailedCheckError(f"act gave {y!r}, expected a finite vector of shape ({plant.m},)")
    centre = getattr(plant, "control_centre", np.zeros(plant.m))
    if np.any(np.abs(y - centre) > plant.control_limit * (1.0 + LIMIT_TOLERANCE)):
        raise _FailedCheckError(f"act gave {y.tolist()}, beyond the control limits "
                                f"{(centre - plant.control_limit).tolist()} to "
                                f"{(centre + plant.control_limit).tolist()}")


def _fingerprint(controller: Controller) -> str | None:
    """The whole state of a controller that exposes it (``state_dict()``, as the learner
    does), as text; ``None`` for one that does not."""
    state_dict = getattr(controller, "state_dict", None)
    if not callable(state_dict):
        return None
    meta, arrays = state_dict()
    digests = {k: hashlib.sha256(np.ascontiguousarray(v).tobytes()).hexdigest()
               for k, v in sorted(arrays.items())}
    return json.dumps([meta, digests], sort_keys=True, default=str)


def _same_actions(a: list[FloatArray], b: list[FloatArray]) -> bool:
    return len(a) == len(b) and all(np.array_equal(u, v) for u, v in zip(a, b, strict=True))


def _bad_steps(plant: Plant, x: FloatArray, y: FloatArray, x_next: FloatArray, dR: float
               ) -> dict[str, tuple[FloatArray, FloatArray, FloatArray, float]]:
    """Observations a controller must refuse, by what is wrong with them."""
    span = plant.state_high - plant.state_low
    nan_x = x.copy()
    nan_x[0] = np.nan
    return {
        "x holding NaN": (nan_x, y, x_next, dR),
        "x of the wrong shape": (np.append(x, 0.0), y, x_next, dR),
        "y of the wrong shape": (x, np.append(y, 0.0), x_next, dR),
        "y beyond the control limits": (x, getattr(plant, "control_centre", 0.0)
                                        + 2.0 * plant.control_limit, x_next, dR),
        "x outside the state box": (plant.state_high + span, y, x_next, dR),
        "x_next outside the state box": (x, y, plant.state_low - span, dR),
        "dR NaN": (x, y, x_next, float("nan")),
    }


def check_controller(make: Callable[[int], Controller], plant: Plant, seed: int = 0,
                     steps: int = 30, teacher: TeacherFactory | None = None,
                     start: ArrayLike | None = None, samples: int = 64, strict: bool = True
                     ) -> ControllerCheck:
    """Check a controller the way a walk uses it.

    Two controllers made with the same seed are driven side by side on ``plant``; they
    must act identically, within the limits; one of them is then given each bad
    observation of a list (each must raise :class:`~uwl.errors.UwlInputError`), after
    which both must still act identically; where the controller saves and loads, the
    loaded copy must act as the original does.

    Parameters
    ----------
    make
        Builds a fresh controller from a seed.
    plant
        The plant the controller controls.
    seed
        The seed given to ``make``, and the seed of the start and of the sampled states.
    steps
        Steps of each stretch the twins are compared over.
    teacher
        Builds the feedback's teacher for a plant; a
        :class:`~uwl.teacher.RewardTeacher` on its reward by default (give a click
        teacher to a controller that takes clicks).
    start
        The state the runs start from; by default one drawn on the reward slope.
    samples
        States drawn across the box (and its corners) at which ``act`` must keep within
        the limits.
    strict
        Raise :class:`AssertionError` listing the problems, rather than only reporting them.

    Returns
    -------
    ControllerCheck
        The problems found, empty when the controller passed.
    """
    if steps < 1 or samples < 0:
        raise UwlInputError(f"need steps >= 1 and samples >= 0, got steps={steps}, "
                            f"samples={samples}")
    rng = np.random.default_rng(seed)
    x0 = (plant.sample_start(rng, "slope") if start is None
          else np.asarray(start, dtype=np.float64))
    make_teacher = teacher if teacher is not None else (lambda p: RewardTeacher(p.reward))
    first = make(seed)
    report = ControllerCheck(type(first).__name__, steps)
    try:
        _run_checks(first, make, plant, seed, steps, samples, x0, make_teacher, rng, report)
    except _FailedCheckError as failed:
        report.problems.append(str(failed))
    except Exception as exc:  # a controller may raise anything: report it
        report.problems.append(f"driving it raised {type(exc).__name__}: {exc}")
    if strict and report.problems:
        raise AssertionError(f"{report.controller} failed check_controller: "
                             + "; ".join(report.problems))
    return report


def _run_checks(first: Controller, make: Callable[[int], Controller], plant: Plant, seed: int,
                steps: int, samples: int, x0: FloatArray, make_teacher: TeacherFactory,
                rng: np.random.Generator, report: ControllerCheck) -> None:
    problems = report.problems
    a = _Twin(first, plant, make_teacher(plant), x0.copy())
    b = _Twin(make(seed), plant, make_teacher(plant), x0.copy())
    a.advance(steps)
    b.advance(steps)
    if not _same_actions(a.actions, b.actions):
        problems.append("two controllers made with the same seed act differently")
        return  # the remaining checks compare the twins
    # acting may draw random numbers, so the states across the box go to a third copy
    _check_limits(make(seed), plant, rng, samples)
    y, x_next, dR = a.propose()
    b.propose()
    before = _fingerprint(first)
    for what, bad in _bad_steps(plant, a.x, y, x_next, dR).items():
        try:
            first.observe(*bad)
        except UwlInputError:
            continue
        except Exception as exc:  # any other exception is a failed check, reported
            problems.append(f"observe with {what} raised {type(exc).__name__}, not "
                            f"UwlInputError: {exc}")
            continue
        problems.append(f"observe accepted {what}")
    if _fingerprint(first) != before:
        problems.append("a refused observation changed the controller's state_dict()")
    for twin in (a, b):
        twin.controller.observe(twin.x, y, x_next, dR)
        twin.x = x_next
        twin.advance(steps)
    if not _same_actions(a.actions, b.actions):
        problems.append("a refused observation changed the controller: it acts differently "
                        "from its twin afterwards")
    _check_round_trip(a, plant, steps, report, make_teacher)


def _check_limits(controller: Controller, plant: Plant, rng: np.random.Generator,
                  samples: int) -> None:
    low, high = plant.state_low, plant.state_high
    corners = [np.array(c) for c in itertools.product(*zip(low, high, strict=True))]
    for x in [*rng.uniform(low, high, (samples, plant.n)), *corners[:2 ** 4]]:
        _check_action(np.asarray(controller.act(x), dtype=np.float64), plant)


def _check_round_trip(a: _Twin, plant: Plant, steps: int, report: ControllerCheck,
                      make_teacher: TeacherFactory) -> None:
    controller = a.controller
    load = getattr(type(controller), "load", None)
    if not (callable(getattr(controller, "save", None)) and callable(load)):
        return
    report.saved = True
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "controller.npz"
        controller.save(path)  # type: ignore[attr-defined]
        loaded = _Twin(load(path, plant), plant, make_teacher(plant), a.x.copy())
    original = _Twin(controller, plant, make_teacher(plant), a.x.copy())
    original.advance(steps)
    loaded.advance(steps)
    if not _same_actions(original.actions, loaded.actions):
        report.problems.append("a saved and loaded controller acts differently from the "
                               "original")
