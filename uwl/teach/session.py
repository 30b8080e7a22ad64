"""A teaching session: a person's clicks teach a learner on a social positioning plant (6.5).

The robot moves one step per :meth:`TeachingSession.tick`; the move it has just made stays
*pending* until the next tick, and a click that arrives meanwhile is the person's comment on
it: ``+1`` rewards, ``-1`` penalises (the binary rules 6-3 and 6-4,
``LearnerConfig(binary_feedback=True)``). The next tick hands the move and its comment (0
without one) to :meth:`~uwl.learner.Learner.observe`. One comment per step counts; a second
one on the same step is refused, so a flood of clicks cannot weigh a step twice.

Everything that changes the learner is logged, one JSON object a line, in
``session.jsonl``: a header with the session's settings, each walk's start, each comment
with the learner step it was applied at and the clock's time, and each walk's end with its
steps. The log alone rebuilds the learner (:func:`replay`), so a session replays to exactly
the same state. After every walk the learner is checkpointed to ``learner.npz``; a session
resumes (:meth:`TeachingSession.resume`) by replaying its log, and checks the result against
that checkpoint.

The clock is injected (``time.monotonic`` by default), so tests run without waiting.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from plants.pioneer.plant import PioneerSocialPositioning
from plants.social import SocialPositioning
from uwl.checkpoint import atomic_write_bytes
from uwl.checks import FloatArray
from uwl.config import LearnerConfig
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.walk import WalkResult, held_top

PlantKind = Literal["social", "pioneer"]
PLANTS: tuple[PlantKind, ...] = ("social", "pioneer")
BLANK_MAP = "one-peak"
"""The preference whose map and region a session without a reference uses (its reward unseen
and unused: the learner hears only the person)."""
LOG_NAME = "session.jsonl"
CHECKPOINT_NAME = "learner.npz"
HOLD = 20
"""A walk succeeds when its last ``HOLD`` steps are at the reference's top step (5.4.1)."""
THESIS_RATES = {"comments": 8.4, "rewarding": 2.4, "penalising": 6.0}
"""The thesis's users' comments per 100 steps: all, rewarding and penalising (6.5)."""
LOG_VERSION = 1


def make_plant(kind: PlantKind, reference: str | None, seed: int = 0) -> SocialPositioning:
    """The plant a session teaches on.

    Parameters
    ----------
    kind
        ``"social"``: ideal kinematics (:class:`~plants.social.SocialPositioning`);
        ``"pioneer"``: the simulated Pioneer (:class:`~plants.pioneer.PioneerSocialPositioning`).
    reference
        The hidden reference preference (a built-in name or a TOML file) that scores the
        teaching, or ``None`` (the blank map).
    seed
        The Pioneer world's seed.

    Returns
    -------
    SocialPositioning
        The plant; its reward is the reference's.

    Raises
    ------
    UwlInputError
        On an unknown kind or a preference that does not load.
    """
    if kind not in PLANTS:
        raise UwlInputError(f"plant {kind!r}: expected one of {', '.join(PLANTS)}")
    pref = BLANK_MAP if reference is None else reference
    if kind == "pioneer":
        return PioneerSocialPositioning(pref, seed=seed)
    return SocialPositioning(pref)


@dataclass(frozen=True)
class FeedbackStats:
    """How often the person commented: the counts over the steps taught."""

    steps: int
    """Steps the robot took (moves settled)."""
    rewarding: int
    """Rewarding comments (+1)."""
    penalising: int
    """Penalising comments (-1)."""

    def per_100(self) -> dict[str, float]:
        """Comments, rewarding and penalising, per 100 steps (the thesis's 8.4, 2.4, 6.0).

        Returns
        -------
        dict
            ``comments``, ``rewarding`` and ``penalising`` per 100 steps (0 without steps).
        """
        scale = 100.0 / self.steps if self.steps else 0.0
        return {"comments": (self.rewarding + self.penalising) * scale,
                "rewarding": self.rewarding * scale, "penalising": self.penalising * scale}


def feedback_stats(events: list[dict[str, Any]]) -> FeedbackStats:
    """Count a log's settled steps and comments.

    Parameters
    ----------
    events
        A session log's events, as :attr:`TeachingSession.events` holds them.

    Returns
    -------
    FeedbackStats
        The steps of the ended walks and every comment logged.
    """
    steps = sum(int(e["steps"]) for e in events if e["event"] == "end_walk")
    values = [int(e["value"]) for e in events if e["event"] == "feedback"]
    return FeedbackStats(steps, values.count(1), values.count(-1))


@dataclass
class Move:
    """The move the robot has just made, awaiting the person's comment."""

    x: FloatArray
    y: FloatArray
    x_next: FloatArray
    step: int
    """The learner step it will be observed as."""
    feedback: int = 0


class TeachingSession:
    """A person teaching a learner, walk by walk, one click at a time.

    Parameters
    ----------
    folder
        Where the log, the checkpoint and the figures go; a log already there is refused
        (resume it with :meth:`resume`).
    plant
        ``"social"`` or ``"pioneer"`` (see :func:`make_plant`).
    reference
        The hidden reference preference that scores the walks, or ``None``.
    walk_steps
        Steps in a walk before the robot starts from a new point.
    seed
        Seeds the learner, the starts and the Pioneer world.
    clock
        Seconds, for the log's times.
    """

    def __init__(self, folder: str | Path, plant: PlantKind = "social",
                 reference: str | None = None, walk_steps: int = 100, seed: int = 0,
                 clock: Callable[[], float] = time.monotonic, *, _log: bool = True):
        if not isinstance(walk_steps, int) or walk_steps < 1:
            raise UwlInputError(f"walk_steps must be a whole number >= 1, got {walk_steps!r}")
        self.folder = Path(folder)
        self.plant_kind: PlantKind = plant
        self.reference = reference
        self.walk_steps = walk_steps
        self.seed = int(seed)
        self.clock = clock
        self.plant = make_plant(plant, reference, self.seed)
        self.learner = Learner(self.plant, LearnerConfig(binary_feedback=True), seed=self.seed)
        self.events: list[dict[str, Any]] = []
        """The log's events, the header first."""
        self.results: list[WalkResult] = []
        """The ended walks, scored against the reference (meaningless without one)."""
        self.walk = 0
        """The current walk's number, from 1 (0 before the first)."""
        self.open = False
        """Whether a walk is under way."""
        self.x: FloatArray = np.zeros(self.plant.n)
        self.pending: Move | None = None
        self.trace: list[FloatArray] = []
        """The current walk's states, its start first."""
        self._rewards: list[float] = []
        self._start: FloatArray = self.x
        self._wall = False
        self._t0 = clock()
        self._log = _log
        self.log_path = self.folder / LOG_NAME
        if _log and self.log_path.exists():
            raise UwlInputError(f"{self.log_path} exists: resume that session or choose "
                                f"another folder")
        self._write({"event": "session", "version": LOG_VERSION, "plant": plant,
                     "reference": reference, "walk_steps": walk_steps, "seed": self.seed})

    # -- the log ---------------------------------------------------------------------------
    def _write(self, event: dict[str, Any]) -> None:
        self.events.append(event)
        if self._log:
            self.folder.mkdir(parents=True, exist_ok=True)
            with self.log_path.open("a", encoding="utf-8") as f:
                f.write(json.dumps(event, sort_keys=True) + "\n")

    def _now(self) -> float:
        return round(self.clock() - self._t0, 3)

    # -- walks -----------------------------------------------------------------------------
    def begin_walk(self, start: FloatArray | None = None) -> FloatArray:
        """End the walk under way (if any) and start the next from ``start``.

        Parameters
        ----------
        start
            The start; by default drawn in the allowed region from the session's seed and
            the walk's number.

        Returns
        -------
        FloatArray
            The start.
        """
        if self.open:
            self.end_walk()
        self.walk += 1
        self.learner.begin_walk()
        if start is None:
            start = self.plant.sample_start(np.random.default_rng([self.seed, self.walk]))
        self.x = np.asarray(start, dtype=np.float64).copy()
        self._start = self.x.copy()
        self.trace = [self.x.copy()]
        self._rewards, self._wall, self.open = [], False, True
        self._write({"event": "walk", "walk": self.walk, "start": self.x.tolist(),
                     "t": self._now()})
        return self.x

    def tick(self) -> bool:
        """One step: settle the pending move with its comment, then make the next move.

        Returns
        -------
        bool
            Whether the walk goes on; after its ``walk_steps`` steps it is ended instead.

        Raises
        ------
        UwlInputError
            If no walk is under way.
        """
        if not self.open:
            raise UwlInputError("no walk is under way: start one first")
        self._settle()
        if len(self._rewards) >= self.walk_steps:
            self.end_walk()
            return False
        y = self.learner.act(self.x)
        x_next, wall = self.plant.step(self.x, y)
        self._wall = self._wall or wall
        self.pending = Move(self.x.copy(), np.asarray(y).copy(), x_next, self.learner.step)
        self.x = x_next
        self.trace.append(x_next.copy())
        return True

    def _settle(self) -> None:
        move, self.pending = self.pending, None
        if move is None:
            return
        self.learner.observe(move.x, move.y, move.x_next, float(move.feedback))
        self._rewards.append(self.plant.reward(move.x_next))

    def click(self, value: int) -> int:
        """The person's comment on the pending move: ``+1`` rewards, ``-1`` penalises.

        Parameters
        ----------
        value
            ``1`` or ``-1``.

        Returns
        -------
        int
            The learner step the comment will be applied at.

        Raises
        ------
        UwlInputError
            On another value, with no move to comment on, or on a second comment on the
            same step; nothing is changed or logged then.
        """
        if isinstance(value, bool) or value not in (1, -1):
            raise UwlInputError(f"a comment must be 1 (reward) or -1 (penalty), got {value!r}")
        move = self.pending
        if move is None:
            raise UwlInputError("there is no move to comment on yet")
        if move.feedback:
            raise UwlInputError(f"step {move.step} already has a comment: one per step")
        move.feedback = value
        self._write({"event": "feedback", "walk": self.walk, "step": move.step,
                     "value": value, "t": self._now()})
        return move.step

    def end_walk(self) -> WalkResult | None:
        """Settle the pending move, score the walk, log its end and checkpoint the learner.

        Returns
        -------
        WalkResult or None
            The walk scored against the reference; ``None`` if no walk was under way.
        """
        if not self.open:
            return None
        self._settle()
        self.open = False
        rewards = self._rewards
        top = self.plant.reward_top
        reached = [i + 1 for i, r in enumerate(rewards) if r >= top]
        to_top = 0 if self.plant.reward(self._start) >= top else (reached[0] if reached else None)
        result = WalkResult(self.walk, tuple(self._start.tolist()), tuple(self.x.tolist()),
                            held_top(rewards, top, min(HOLD, self.walk_steps)), to_top,
                            float(rewards[-1]) if rewards else self.plant.reward(self.x),
                            self._wall, len(rewards),
                            float(np.sum(top - np.asarray(rewards))) if rewards else 0.0)
        self.results.append(result)
        self._write({"event": "end_walk", "walk": self.walk, "steps": len(rewards),
                     "t": self._now()})
        if self._log:
            self.learner.save(self.folder / CHECKPOINT_NAME)
        return result

    # -- what the page shows -----------------------------------------------------------------
    def stats(self) -> FeedbackStats:
        """The comments so far, over the settled steps (the walk under way included)."""
        ended = feedback_stats(self.events)
        return FeedbackStats(ended.steps + (len(self._rewards) if self.open else 0),
                             ended.rewarding, ended.penalising)

    def snapshot(self) -> dict[str, Any]:
        """The session as the page draws it: JSON values.

        Returns
        -------
        dict
            walk, its step, the robot, the pending move, the trace, the counts and the
            learner's step and patterns.
        """
        s = self.stats()
        return {"walk": self.walk, "walk_step": len(self._rewards), "walk_steps": self.walk_steps,
                "open": self.open, "robot": self.x.tolist(),
                "move": None if self.pending is None else self.pending.y.tolist(),
                "commented": bool(self.pending is not None and self.pending.feedback),
                "trace": [p.tolist() for p in self.trace], "steps": s.steps,
                "rewarding": s.rewarding, "penalising": s.penalising,
                "per_100": s.per_100(), "learner_step": self.learner.step,
                "patterns": len(self.learner.memory)}

    # -- resuming ------------------------------------------------------------------------------
    @classmethod
    def resume(cls, log: str | Path, clock: Callable[[], float] = time.monotonic
               ) -> TeachingSession:
        """Continue a session from its log: replay it, check it against its checkpoint.

        A walk the log began but never ended (the page was closed) is dropped from the log.

        Parameters
        ----------
        log
            The session's ``session.jsonl``.
        clock
            Seconds, for the new events' times.

        Returns
        -------
        TeachingSession
            The session after its last ended walk, logging on into the same file.

        Raises
        ------
        UwlInputError
            If the log does not read, or its replay disagrees with ``learner.npz``.
        """
        path = Path(log)
        events = read_log(path)
        session = replay(events, path.parent, clock)
        ckpt = path.parent / CHECKPOINT_NAME
        if ckpt.exists() and not same_state(session.learner, Learner.load(ckpt, session.plant)):
            raise UwlInputError(f"{path}: its replay disagrees with {ckpt}; the files are "
                                f"from different sessions or one was changed")
        text = "".join(json.dumps(e, sort_keys=True) + "\n" for e in session.events)
        atomic_write_bytes(path, text.encode("utf-8"))
        session._log = True
        return session


def read_log(path: str | Path) -> list[dict[str, Any]]:
    """Read a session log.

    Parameters
    ----------
    path
        The ``session.jsonl`` file.

    Returns
    -------
    list of dict
        Its events, the header first.

    Raises
    ------
    UwlInputError
        If the file is missing or not text, a line is not a JSON object, or the header is
        not a session's.
    """
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise UwlInputError(f"{p}: cannot read the session log ({exc})") from exc
    except UnicodeDecodeError:
        raise UwlInputError(f"{p}: not a session log: expected the text file {LOG_NAME} "
                            f"that uwl teach writes (JSON lines), got binary data") from None
    try:
        events = [json.loads(line) for line in lines if line.strip()]
    except json.JSONDecodeError as exc:
        raise UwlInputError(f"{p}: not a session log ({exc})") from exc
    if not all(isinstance(e, dict) for e in events):
        raise UwlInputError(f"{p}: not a session log (a line is not a JSON object)")
    if not events or events[0].get("event") != "session":
        raise UwlInputError(f"{p}: not a session log (no session header)")
    if events[0].get("version") != LOG_VERSION:
        raise UwlInputError(f"{p}: log version {events[0].get('version')!r}, expected "
                            f"{LOG_VERSION}")
    return events


def replay(events: list[dict[str, Any]], folder: str | Path,
           clock: Callable[[], float] = time.monotonic) -> TeachingSession:
    """Rebuild a session from its log: every ended walk, each comment at its step.

    Parameters
    ----------
    events
        The log's events (:func:`read_log`).
    folder
        The rebuilt session's folder (nothing is written there).
    clock
        Seconds, for the rebuilt session's later events.

    Returns
    -------
    TeachingSession
        The session in the state the log ended in, after its last ended walk.
    """
    head = events[0]
    session = TeachingSession(folder, head["plant"], head["reference"], int(head["walk_steps"]),
                              int(head["seed"]), clock, _log=False)
    comments = {int(e["step"]): int(e["value"]) for e in events if e["event"] == "feedback"}
    ends = {int(e["walk"]): int(e["steps"]) for e in events if e["event"] == "end_walk"}
    for e in events:
        if e["event"] != "walk" or int(e["walk"]) not in ends:
            continue
        session.walk = int(e["walk"]) - 1
        session.begin_walk(np.asarray(e["start"], dtype=np.float64))
        for _ in range(ends[session.walk]):
            session.tick()
            pending = session.pending
            if pending is not None and pending.step in comments:
                session.click(comments[pending.step])
        session.end_walk()
    # the replayed log in the original's times
    kept = [e for e in events if e["event"] == "session"
            or int(e.get("walk", 0)) in ends]
    session.events = kept
    return session


def same_state(a: Learner, b: Learner) -> bool:
    """Whether two learners hold the identical state, array by array and byte by byte.

    Parameters
    ----------
    a, b
        The learners.

    Returns
    -------
    bool
        Equal metadata and, for every array, equal dtype, shape and bytes.
    """
    meta_a, arr_a = a.state_dict()
    meta_b, arr_b = b.state_dict()
    if json.dumps(meta_a, sort_keys=True) != json.dumps(meta_b, sort_keys=True):
        return False
    if arr_a.keys() != arr_b.keys():
        return False
    return all(arr_a[k].dtype == arr_b[k].dtype and arr_a[k].shape == arr_b[k].shape
               and arr_a[k].tobytes() == arr_b[k].tobytes() for k in arr_a)
