"""``uwl reproduce ch7-moves | ch7-pre-learnt | follow-walking``: social positioning on the
Pioneer (Ch. 7, App. IV-VI), and past the thesis: learning online behind a walking person.

``ch7-moves`` (Fig. 7-4)
    The robot drives pre-defined moves beside a standing person; the robot dead-reckons
    its pose from its reported speeds (VI-6 to VI-8) and places the person's measured
    position (App. V) in its start frame. The person stands still, so the cloud of these
    positions is the measurement error; the thesis saw a cluster about 300 mm wide.
``ch7-pre-learnt`` (Fig. 7-5, 7-6)
    A learner is taught on the ideal plant (``one-peak``, 40 walks of 200 steps, its
    reward as teacher), then only replayed (``y = μ̃(p)``, nothing learnt) on the robot
    beside a standing person, from ``p = (900, -600)`` mm (ahead on the right: the straight
    line to the goal, behind on the left, runs through the person) and from
    ``(900, 900)`` (ahead on the left: it passes them), without and with backward driving
    (7-1).
``follow-walking`` (new)
    The person walks a corridor with turns and stops: by default a companion who reacts
    to the robot at a pace it can follow (:func:`~plants.pioneer.plant.companion_on`,
    0.6-1.0 m/s, corners at π/4 rad/s), at the thesis's limits a slower one
    (:func:`~plants.pioneer.plant.slow_companion_on`), and in named rows the corridor's
    pace (0.8-1.4 m/s, corners at π/2 rad/s) reacting or not; below the emergency stop the
    robot keeps :data:`SAFETY_MARGIN_MM` from them (:mod:`plants.pioneer.safety`). The
    robot learns from its first step, judged by ``ch6-clicks``' simulated person (8.4% of
    steps, 10% wrong,
    progress along the straight route to the wanted place), who sees the robot's true
    moves. The wanted place is behind on the left, ``(-700, 700)`` mm, for 20 walks, then
    behind on the right, ``(-700, -700)``, for 20 more. The same learner seeds,
    preferences, starts and person run on the ideal plant, so that the cost of the robot
    is a ratio. The robot arms (:data:`LEARNER_ARMS`, :data:`TAUGHT_ARMS`) drive with the
    following law (:mod:`plants.pioneer.controller`), the region's wall, the servo that
    holds each step's place ``p + y``, a walk under way and odometry errors; the robot at
    the thesis's limits (500 mm/s, π/4 rad/s), which cannot keep up with a walker, and
    one fast enough to (1500 mm/s, π/2 rad/s, 600 mm/s²: our assumption); backwards
    allowed or not; behind a person who reacts to the robot or not; and with the taught
    displacement in place of the learner, which measures what each robot realises of a
    perfect behaviour. The ``robot-fast-realised`` arm's learner credits the move the
    robot made rather than the control it asked for (``credit_move="realised"``), with
    its targets kept small (:data:`REALISED_TARGET_LIMIT`); the ``-anchored`` arms anchor
    that learner to a belief of the wanted place built from the same clicks
    (:class:`uwl.anchor.GoalAnchor`).

Success on the robot is judged on the true positions: the top reward step held for the
walk's last 20 steps (the ideal plant's rule); the top share is the share of those steps
at the top. The measures of :mod:`plants.pioneer.metrics` are per walk.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from lab.reproduce import ReproduceOptions
from lab.reproduce.clicks import COMMENT_RATE, Route, SimulatedPerson
from lab.reproduce.common import (
    LabBudget,
    rate,
    representative,
    run_seeds,
    seed_dir,
    spread,
    write_json,
)
from plants.pioneer.controller import ControllerParams
from plants.pioneer.estimation import WindowEstimator, robot_step, rotation
from plants.pioneer.metrics import measure
from plants.pioneer.people import COMPANION, SLOW_COMPANION, SocialForceParams, StandingPerson
from plants.pioneer.plant import (
    PioneerSocialPositioning,
    companion_on,
    reacting_on,
    slow_companion_on,
    standing,
    walking,
    walking_on,
)
from plants.pioneer.robot import Pose, RobotParams
from plants.pioneer.safety import SafetyParams
from plants.pioneer.simulation import World
from plants.pioneer.teacher import SeesTheRobot
from plants.preference import Peak, Preference
from plants.social import SocialPositioning
from uwl.anchor import GoalAnchor
from uwl.checks import FloatArray
from uwl.config import LearnerConfig
from uwl.controller import Controller
from uwl.learner import Learner
from uwl.people import Late, ReactionDelay
from uwl.recipes import ROBOT_LOOKAHEAD, ROBOT_TARGET_LIMIT, recipe
from uwl.teacher import RewardTeacher, Teacher
from uwl.walk import WalkProtocol, draw_starts, held_top, run_walk, run_walks

PRE_LEARNT_STARTS_MM = {"ahead-right": (900.0, -600.0), "ahead-left": (900.0, 900.0)}
"""Where the replayed behaviour starts in the person's frame. From ahead on the right the
straight line to the goal runs through the person; from ahead on the left it passes them."""
LEFT = Preference(10, (Peak((-700.0, 700.0), (900.0, 600.0), plateau=0.25),), name="left")
"""Behind on the left: the first 20 walks of ``follow-walking``."""
RIGHT = Preference(10, (Peak((-700.0, -700.0), (900.0, 600.0), plateau=0.25),), name="right")
"""Behind on the right: the person changes side after 20 walks."""
FAST_ROBOT = RobotParams(v_max=1500.0, omega_max=math.pi / 2, accel=600.0,
                         rot_accel=math.pi / 2)
"""A robot fast enough to walk with a person (our assumption, not the thesis's limits)."""
FAST_CONTROL = ControllerParams(feed_forward=True, v_max=1500.0, omega_max=math.pi / 2,
                                c_omega=0.5, c_omega_back=1.0)
"""Its controller under VI-11: the thesis's law with twice the turn gains, and
feed-forward (the ``robot-fast-vi11`` arm)."""
FAST_TRACKING = ControllerParams(tracking=True, v_max=1500.0, omega_max=math.pi / 2)
"""The fast robot's following law (:mod:`plants.pioneer.controller`)."""
THESIS_TRACKING = ControllerParams(tracking=True)
"""The following law within the thesis's limits."""
SERVO_GAIN = 1.0
"""The following arms' servo gain (1/s): each step's ``p + y`` is a place to reach (a
gain of 2 or 3 made the taught displacement's error worse on seeds 100-103: the loop's
lags)."""
ODOMETRY = (0.02, 0.01)
"""``follow-walking``'s odometry: 2% scale errors, 1% tick noise (an assumption)."""


@dataclass(frozen=True)
class Budget(LabBudget):
    """The robot protocols' budget."""

    walks: int = 40
    steps: int = 100
    pre_walks: int = 40
    """``ch7-pre-learnt``: walks on the ideal plant before the replay."""
    pre_steps: int = 200
    """Their length."""
    replay_steps: int = 60
    """The replay's length (s)."""
    switch: int = 20
    """``follow-walking``: the walk after which the person changes side."""


FULL = Budget()
QUICK = Budget(walks=4, steps=20, pre_walks=3, pre_steps=30, replay_steps=10, switch=2,
               hold=5)


# -- ch7-moves ---------------------------------------------------------------------------------
MOVES = ((300.0, 0.0, 40), (0.0, math.pi / 8, 40), (-200.0, 0.0, 30), (250.0, -0.3, 40))
"""The pre-defined moves: (v mm/s, ω rad/s, ticks)."""


def moves_seed(seed: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One seed of ``ch7-moves``: the measured person's cloud in the robot's start frame."""
    person = StandingPerson(Pose(1500.0, 500.0, 0.0))
    world = World(person, Pose(0.0, 0.0, 0.0), seed=seed)
    est = WindowEstimator()
    est.reset(world.true_beta())
    pose = np.zeros(3)  # dead-reckoned (x, y, θ)
    prev = (0.0, 0.0)
    seen, robot_true, robot_hat, p_err = [], [], [], []
    ticks = [(v, w) for v, w, n in MOVES for _ in range(n)]
    for v, w in ticks:
        world.send(v, w)
        raw = world.read()
        q = world.sensor.position(raw.readings)
        step, turn = robot_step(prev[0], prev[1], raw.v, raw.omega, 0.1)
        pose[:2] += rotation(pose[2]) @ step
        pose[2] += turn
        prev = (raw.v, raw.omega)
        e = est.update(raw.v, raw.omega, q)
        seen.append(pose[:2] + rotation(pose[2]) @ q)
        robot_true.append((world.robot.pose.x, world.robot.pose.y))
        robot_hat.append(pose[:2].copy())
        p_err.append(float(np.linalg.norm(e.p - world.true_p())))
    cloud = np.array(seen)
    truth = np.array([person.pose.x, person.pose.y])
    width = cloud.max(axis=0) - cloud.min(axis=0)
    folder = seed_dir(out, seed)
    folder.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(folder / "moves.npz", cloud=cloud, truth=truth,
                        robot_true=np.array(robot_true), robot_hat=np.array(robot_hat))
    metrics = {"cloud_width_mm": [round(float(v), 1) for v in width],
               "cloud_error_p95_mm": round(float(np.percentile(
                   np.linalg.norm(cloud - truth, axis=1), 95)), 1),
               "p_error_median_mm": round(float(np.median(p_err)), 1),
               "p_error_p95_mm": round(float(np.percentile(p_err, 95)), 1)}
    write_json(folder / "results.json", metrics)
    return metrics


def run_moves(options: ReproduceOptions) -> dict[str, Any]:
    """Run ``ch7-moves``; returns the summary."""
    _, per_seed = run_seeds(options, "ch7-moves", moves_seed, FULL, QUICK)
    width = [max(m["cloud_width_mm"]) for m in per_seed]
    summary = {"cloud_width_mm": spread(width),
               "cloud_error_p95_mm": spread([m["cloud_error_p95_mm"] for m in per_seed]),
               "p_error_median_mm": spread([m["p_error_median_mm"] for m in per_seed]),
               "p_error_p95_mm": spread([m["p_error_p95_mm"] for m in per_seed]),
               "thesis": "a cluster about 300 mm wide, ±150 mm (7.4)"}
    if options.figures:
        from lab.reproduce.robot_figures import moves_figure
        rep = representative(options.seed_list, width)
        moves_figure(options.out, rep)
    return summary


# -- ch7-pre-learnt ----------------------------------------------------------------------------
def _replay(learner: Learner, backward: bool, seed: int, steps: int, start: tuple[float, float]
            ) -> tuple[PioneerSocialPositioning, list[float]]:
    plant = PioneerSocialPositioning("one-peak", person=standing, seed=seed,
                                     controller=replace(REPLAY_CONTROL, backward=backward),
                                     trace=True)
    x = np.array(start)
    rewards = []
    for _ in range(steps):
        y = learner.output(x[None, :])[0]
        x, _ = plant.step(x, y)
        rewards.append(plant.reward(plant.true_p))
    return plant, rewards


REPLAY_CONTROL = ControllerParams(tracking=True)
"""``ch7-pre-learnt``'s controller: the following law within the thesis's limits, which
turns before it drives and steers round the person (its barrier, ``keep_out_mm``), over
the safety filter (:mod:`plants.pioneer.safety`). VI-11, which drives at the asked speed
whatever the heading, circled the goal (0/20 seeds reached the top from ahead on the
right with uwl's default); the law was chosen on seeds 100-101."""
PRE_LEARNERS = {"": recipe("without_hindsight").config(), "default-": recipe("default").config()}
"""The learners ``ch7-pre-learnt`` teaches on the ideal plant and replays, by the prefix of
their replays' names: uwl's default without hindsight (the base the robot's arms were
chosen on; the figures are its replays) and uwl's default."""


def pre_learnt_seed(seed: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One seed of ``ch7-pre-learnt``: learn on the ideal plant, replay on the robot, for
    each learner of :data:`PRE_LEARNERS`."""
    folder = seed_dir(out, seed)
    folder.mkdir(parents=True, exist_ok=True)
    metrics: dict[str, Any] = {}
    for prefix, config in PRE_LEARNERS.items():
        ideal = SocialPositioning("one-peak")
        learner = Learner(ideal, config, seed=seed)
        run_walks(learner, ideal, RewardTeacher(ideal.reward),
                  WalkProtocol(walks=budget.pre_walks, steps=budget.pre_steps), seed=seed)
        metrics.update(_replays(learner, prefix, seed, budget, folder,
                                np.array(ideal.preference.peaks[0].center)))
    write_json(folder / "results.json", metrics)
    return metrics


def _replays(learner: Learner, prefix: str, seed: int, budget: Budget, folder: Path,
             goal: np.ndarray) -> dict[str, Any]:
    """Replay ``learner`` from each start, forwards only and backwards allowed."""
    metrics: dict[str, Any] = {}
    for (where, start), backward in [(s, b) for s in PRE_LEARNT_STARTS_MM.items()
                                     for b in (False, True)]:
        plant, rewards = _replay(learner, backward, seed, budget.replay_steps, start)
        assert plant.trace is not None
        t = plant.trace
        m = measure(t.robot, t.p_true, goal, person=t.person)
        top = next((i + 1 for i, r in enumerate(rewards) if r >= 1.0), None)
        path = float(np.sum(np.linalg.norm(np.diff(np.array(t.robot)[:, :2], axis=0), axis=1)))
        name = f"{prefix}{where}-{'backward' if backward else 'forward'}"
        metrics[name] = {"steps_to_top": top, "final_error_mm": round(m.final_distance_error_mm, 1),
                         "mean_error_mm": round(m.distance_error_mm, 1),
                         "path_mm": round(path, 1), "min_distance_mm": round(m.min_distance_mm, 1),
                         "collisions": m.collisions, "robot_contacts": m.robot_contacts,
                         "jerk_mm_s3": round(m.jerk_mm_s3, 1)}
        np.savez_compressed(folder / f"replay-{name}.npz", robot=np.array(t.robot),
                            person=np.array(t.person), p_true=np.array(t.p_true),
                            p_hat=np.array(t.p_hat))
    return metrics


def run_pre_learnt(options: ReproduceOptions) -> dict[str, Any]:
    """Run ``ch7-pre-learnt``; returns the summary."""
    _, per_seed = run_seeds(options, "ch7-pre-learnt", pre_learnt_seed, FULL, QUICK)
    summary: dict[str, Any] = {}
    for name in REPLAYS:
        rows = [m[name] for m in per_seed]
        summary[name] = {
            "reached_top": rate([r["steps_to_top"] is not None for r in rows]),
            "steps_to_top": spread([r["steps_to_top"] for r in rows]),
            "final_error_mm": spread([r["final_error_mm"] for r in rows]),
            "path_mm": spread([r["path_mm"] for r in rows]),
            "collisions": int(sum(r["collisions"] for r in rows))}
    if options.figures:
        from lab.reproduce.robot_figures import replay_figures
        rep = representative(options.seed_list, [m["ahead-right-forward"]["final_error_mm"]
                                                 for m in per_seed])
        replay_figures(options.out, rep)
    return summary


REPLAYS = tuple(f"{p}{s}-{mode}" for p in PRE_LEARNERS for s in PRE_LEARNT_STARTS_MM
                for mode in ("forward", "backward"))
"""The replays of ``ch7-pre-learnt``: each learner and start, forwards only and backwards
allowed."""


# -- follow-walking ----------------------------------------------------------------------------
LEARNER_ARMS = ("ideal", "robot-thesis-limits", "robot-fast", "ideal-realised",
                "robot-fast-realised", "robot-fast-braking-realised", "ideal-anchored",
                "robot-fast-anchored", "robot-fast-braking-anchored", "ideal-default",
                "robot-fast-default")
"""The arms that learn: the ideal plant; the robot at the thesis's limits and a fast one,
both with the following law, the region's wall and the place-holding servo, driving
backwards when allowed; and the ideal plant and the fast robot again with a learner that
credits the realised move (:func:`arm_config`), the robot's ratios taken to that ideal
arm; the last with an emergency stop that takes the person to brake
(:data:`BRAKING_PERSON_DECEL`); and the ideal plant and the fast robot with that learner
anchored to a belief of the wanted place (:class:`uwl.anchor.GoalAnchor`, radius
:data:`ANCHOR_RADIUS`), the robot also with the braking stop. (The fast one forwards only
and both behind a reacting person learnt as little as these on seeds 0 and 1; they run as
taught arms, which cost a fifth.) The ``-default`` arms run uwl's default as
``Learner(plant, teacher=person)`` picks it, taught by the people issue's person
(:data:`PEOPLE_COMMENT_RATE`, :data:`PEOPLE_DELAY`)."""
REALISED_TARGET_LIMIT = ROBOT_TARGET_LIMIT
"""``target_limit`` of the ``-realised`` arm: targets of at most 100 mm per step (chosen on
seeds 100-104 among 1, 0.5, 0.3, 0.2 and 0.1; ``docs/choices.md``)."""
REALISED_LOOKAHEAD = ROBOT_LOOKAHEAD
"""``lookahead`` of the ``-realised`` arm: it acts on where its field leads in 5 steps, within
the target limit (chosen on seeds 100-103 among 3, 5, 10 and 20; ``docs/choices.md``)."""
ANCHOR_RADIUS = 3.0
"""The ``-anchored`` arms' radius in memory cells (150 mm): nearer the believed place the
learner's own control (chosen on seeds 100-103 among 0, 1.5, 3 and 6, and again on seeds
100-119 with :data:`ROBOT_ANCHOR_STEP`; ``docs/choices.md``)."""
ROBOT_ANCHOR_STEP = 1.0
"""The robot's ``-anchored`` arms' anchor step as a share of K: the whole K, as the taught
displacement's, from the place the servo holds (:meth:`uwl.plant.Plant.step_origin`).
Chosen on seeds 100-119 among 0.2 (the learner's target limit, the ideal plant's anchored
arm's), 0.5 and 1; ``docs/choices.md``."""
ARM_FORMATS = {"ideal-anchored": 2, "robot-fast-anchored": 3, "robot-fast-braking-anchored": 3}
# (FOLLOW_FORMAT 4: the safety filter, the companion and the measures of who closed the gap)
"""Per arm, bumped when that arm's computation changes, so that its stored results alone are
redone (1 when not named)."""
TAUGHT_ARMS = ("robot-fast-taught", "robot-fast-forward-taught", "robot-fast-reacting-taught",
               "robot-thesis-limits-reacting-taught", "robot-fast-vi11-taught",
               "robot-fast-braking-taught", "robot-fast-unaware-taught",
               "robot-thesis-limits-taught")
"""The arms whose displacement is the taught one, ``y = clip(p* - p̂, ±K)``, in place of the
learner (nothing learnt): what each robot realises of a perfect behaviour. Their servo
starts each step from the estimate (no ``hold_place``): the taught displacement is a whole
correction each step, and holding the last step's place as well counts the lag twice (on
seeds 0-7 it halved the fast robot's top share, 0.07 against VI-11's 0.13). ``-vi11-`` drives
with VI-11 and feed-forward, without the wall, the servo or a walk under way: the method
these protocols used before the following law. ``-braking-`` arms' emergency stop takes the
person to brake at :data:`BRAKING_PERSON_DECEL` (the others': to keep their velocity)."""
SAFETY_MARGIN_MM = 300.0
"""The follow-walking arms' safety margin (mm): CrowdNav's 0.2 m and 0.1 m for the
estimate's error. Chosen on seeds 100-102 (8 walks, the taught displacement) among 200,
300 and 400: one contact of the robot's at 200, none at 300, and the top share 0.33, 0.31
and 0.15."""
COMPANION_BRAKING = COMPANION.accel + SocialForceParams().pull_max
"""How hard the companion may slow (mm/s²): their own 1 m/s², and the pull of a robot left
more than 1.5 m behind, up to 2 m/s², as they wait for it."""
COMPANION_SAFETY = SafetyParams(margin_mm=SAFETY_MARGIN_MM, turn_rate=COMPANION.turn_rate,
                                person_decel=COMPANION_BRAKING)
"""The safety filter behind the companion: the person may slow at up to 3 m/s² or walk a
corner either way at their π/4 rad/s (the robot knows whom it walks with). On seeds
100-101 (40 walks, uwl's default taught by 5% late clicks) the robot caused 5 contacts
with the companion's 1 m/s² alone, none at 3 m/s²; with the taught displacement (seeds
100-102, 8 walks) the top share is 0.31 and 0.19. With the corridor walker's π/2 rad/s
and 2 m/s² instead, on seeds 100-101, the taught displacement's top share was 0.09."""
PEOPLE_COMMENT_RATE = 0.05
"""The ``-default`` arms' person comments on 5% of steps (the people issue's rate)."""
PEOPLE_DELAY = ReactionDelay(0.0, 3.0)
"""...0 to 3 s late, and 10% of their clicks are wrong (``ch6-clicks``' person)."""
BRAKING_PERSON_DECEL = 2000.0
"""``person_decel`` of the ``-braking-`` arms' emergency stop (mm/s²): what the walker's
corners, π/2 rad/s at up to 1.3-1.4 m/s, take off their speed along the line to the robot,
and more than their stops (1 m/s²). Set from the walker's model, not chosen on runs."""
ARMS = LEARNER_ARMS + TAUGHT_ARMS
"""Every arm of ``follow-walking``."""
IDEAL_ARMS = ("ideal", "ideal-realised", "ideal-anchored", "ideal-default")
"""The arms on the ideal plant."""
ROBOT_ARMS = tuple(a for a in ARMS if a not in IDEAL_ARMS)


class TaughtDisplacement:
    """The taught displacement as a controller: ``y = clip(p* - x, ±K)``, ``p*`` the peak of
    the plant's current preference; it learns nothing.

    Parameters
    ----------
    plant
        The plant whose preference names ``p*``.
    """

    def __init__(self, plant: SocialPositioning):
        self.plant = plant

    def act(self, x: ArrayLike) -> FloatArray:
        """The displacement to the taught place, at most ``K`` per axis.

        Parameters
        ----------
        x
            The (estimated) position (mm).

        Returns
        -------
        FloatArray
            ``clip(p* - x, -K, K)``.
        """
        goal = np.asarray(self.plant.preference.peaks[0].center, dtype=np.float64)
        limit = self.plant.control_limit
        return np.clip(goal - np.asarray(x, dtype=np.float64), -limit, limit)

    def observe(self, x: ArrayLike, y: ArrayLike, x_next: ArrayLike, dR: float) -> object:
        """Nothing is learnt.

        Parameters
        ----------
        x, y, x_next, dR
            The step (unused).

        Returns
        -------
        None
            Nothing is measured.
        """
        return None


class SideTeacher(Teacher):
    """``ch6-clicks``' simulated person, wanting the place the plant's preference peaks at
    (behind on the left, then behind on the right): one person per side, so that the
    clicks change with the side.

    Parameters
    ----------
    plant
        The plant whose ``preference`` names the side.
    seed
        Seeds each side's person.
    comment_rate
        The share of steps each person comments on (``ch6-clicks``' 8.4% by default).
    """

    binary = True

    def __init__(self, plant: SocialPositioning, seed: int,
                 comment_rate: float = COMMENT_RATE):
        self.plant = plant
        self.comment_rate = comment_rate
        self.persons = {pref.name: SimulatedPerson(Route(pref.name, pref.peaks[0].center),
                                                   comment_rate=comment_rate, seed=seed + i)
                        for i, pref in enumerate((LEFT, RIGHT))}

    def _current(self) -> SimulatedPerson:
        return self.persons[self.plant.preference.name]

    def begin_walk(self) -> None:
        """A new walk: the current side's person forgets the last one."""
        self._current().begin_walk()

    def feedback(self, x: FloatArray, x_next: FloatArray) -> float:
        """The current side's click on the move, 0 where none is given.

        Parameters
        ----------
        x, x_next
            The positions before and after the move (mm).

        Returns
        -------
        float
            +1, -1 or 0.
        """
        return self._current().feedback(x, x_next)


def arm_config(arm: str) -> LearnerConfig:
    """The configuration a learner arm of ``follow-walking`` learns with.

    Parameters
    ----------
    arm
        One of :data:`LEARNER_ARMS`.

    Returns
    -------
    LearnerConfig
        uwl's default without hindsight (:meth:`LearnerConfig.without_hindsight`, the base
        the robot's arms were chosen on; the secant step measured worse on the robot); for
        an arm ending ``-realised``, the realised move credited
        (``credit_move="realised"``), targets within :data:`REALISED_TARGET_LIMIT` K and a
        plan of :data:`REALISED_LOOKAHEAD` steps; an ``-anchored`` arm's learner is the
        ``-realised`` one (:func:`follow_arm` anchors it).
    """
    if arm.endswith(("-realised", "-anchored")):
        return recipe("robot").config()
    return recipe("without_hindsight").config()


def _person(plant: SocialPositioning, seed: int, people: bool = False) -> Teacher:
    """The arm's clicking person; with ``people``, the people issue's: comments on
    :data:`PEOPLE_COMMENT_RATE` of steps, clicks 0-3 s late (:class:`uwl.people.Late`)."""
    clicks: Teacher = SideTeacher(plant, seed)
    if people:
        clicks = Late(SideTeacher(plant, seed, PEOPLE_COMMENT_RATE), PEOPLE_DELAY,
                      plant.dt, seed=seed)
    return SeesTheRobot(clicks, plant) if isinstance(plant, PioneerSocialPositioning) else clicks


def follow_plant(arm: str, seed: int) -> SocialPositioning:
    """The plant an arm of ``follow-walking`` runs on.

    Parameters
    ----------
    arm
        One of :data:`ARMS`.
    seed
        Seeds the robot's people and noise.

    Returns
    -------
    SocialPositioning
        The ideal plant for :data:`IDEAL_ARMS`, else the robot the arm's name says.
    """
    if arm in IDEAL_ARMS:
        return SocialPositioning(LEFT)
    name = arm
    for tail in ("-taught", "-realised", "-anchored", "-default"):
        name = name.removesuffix(tail)
    robot = FAST_ROBOT if "fast" in name else RobotParams()
    control = FAST_TRACKING if "fast" in name else THESIS_TRACKING
    if "forward" in name:
        control = replace(control, backward=False)
    person: Any = companion_on  # by default, a companion who reacts to the robot
    safety = COMPANION_SAFETY
    if name.startswith("robot-thesis-limits"):
        person = slow_companion_on
        safety = SafetyParams(margin_mm=SAFETY_MARGIN_MM, turn_rate=SLOW_COMPANION.turn_rate,
                              person_decel=SLOW_COMPANION.accel
                              + SocialForceParams().pull_max)
    if name.endswith("-reacting"):  # the corridor's pace, reacting
        person, safety = reacting_on, SafetyParams(margin_mm=SAFETY_MARGIN_MM)
    if "unaware" in name:  # the corridor walker, who does not see the robot
        person, safety = walking_on, SafetyParams(margin_mm=SAFETY_MARGIN_MM)
    person_decel = BRAKING_PERSON_DECEL if "braking" in name else 0.0
    if name == "robot-fast-vi11":  # the method before the following law
        return PioneerSocialPositioning(LEFT, person=walking, seed=seed, robot=robot,
                                        controller=FAST_CONTROL, trace=True,
                                        odometry=ODOMETRY, safety=None)
    return PioneerSocialPositioning(LEFT, person=person,
                                    seed=seed, robot=robot, controller=control, trace=True,
                                    walls=True, odometry=ODOMETRY, servo_gain=SERVO_GAIN,
                                    hold_place=not arm.endswith("-taught"),
                                    person_decel=person_decel, safety=safety)


def follow_arm(arm: str, seed: int, budget: Budget, folder: Path,
               config: LearnerConfig | None = None) -> dict[str, Any]:
    """One arm of one seed of ``follow-walking``: per-walk success, regret and measures.

    ``config`` replaces the arm's learner configuration (:func:`arm_config`); an
    ``-anchored`` arm's learner is anchored to a belief of the wanted place
    (:class:`uwl.anchor.GoalAnchor`)."""
    plant = follow_plant(arm, seed)
    learner: Controller
    people = arm.endswith("-default")
    teacher = _person(plant, seed, people)
    if arm.endswith("-taught"):
        learner = TaughtDisplacement(plant)
    elif people and config is None:  # uwl's default for the person it is taught by
        learner = Learner(plant, teacher=teacher, seed=seed)
    else:
        learner = Learner(plant, config or arm_config(arm), seed=seed)
        if arm.endswith("-anchored"):
            step = None if arm in IDEAL_ARMS else ROBOT_ANCHOR_STEP
            learner = GoalAnchor(learner, radius=ANCHOR_RADIUS, step=step)
    starts = draw_starts(plant, budget.walks, budget.slope_starts, seed)
    walks: list[dict[str, Any]] = []
    est_error: list[float] = []
    in_range: list[bool] = []
    for i, start in enumerate(starts, start=1):
        if i == budget.switch + 1:
            plant.preference = RIGHT
        goal = np.array(plant.preference.peaks[0].center)
        robot = plant if isinstance(plant, PioneerSocialPositioning) else None
        if robot is not None and robot.trace is not None:
            robot.trace.clear()
        true_r: list[float] = []

        def on_step(step: Any, robot: PioneerSocialPositioning | None = robot,
                    true_r: list[float] = true_r) -> bool:
            if robot is None:
                true_r.append(plant.reward(step.x_next))
            else:
                true_r.append(plant.reward(robot.true_p))
                est_error.append(float(np.linalg.norm(step.x_next - robot.true_p)))
                assert robot.world is not None
                in_range.append(bool(np.hypot(*robot.world.true_q()) < robot.sensor.range_mm))
            return False

        run_walk(learner, plant, teacher, start, budget.steps, index=i, hold=budget.hold,
                 on_step=on_step)
        late = np.asarray(true_r[-budget.hold:])
        row: dict[str, Any] = {
            "walk": i, "success": held_top(true_r, 1.0, budget.hold),
            "late_top_share": round(float(np.mean(late >= 1.0)), 4),
            "steps_to_top": next((k + 1 for k, r in enumerate(true_r) if r >= 1.0), None),
            "regret": round(float(np.sum(1.0 - np.asarray(true_r))), 3)}
        if robot is not None and robot.trace is not None:
            t = robot.trace
            m = measure(t.robot, t.p_true, goal, person=t.person)
            row.update({"robot_contacts": m.robot_contacts,
                        "person_contacts": m.person_contacts, "entries": m.entries,
                        "following_distance_mm": round(m.following_distance_mm, 1),
                        "preferred_distance_mm": round(m.preferred_distance_mm, 1),
                        "distance_error_mm": round(m.distance_error_mm, 1),
                        "bearing_error_rad": round(m.bearing_error_rad, 4),
                        "zones": {k: round(v, 4) for k, v in m.zones.items()},
                        "min_distance_mm": round(m.min_distance_mm, 1),
                        "collisions": m.collisions,
                        "contact_speeds_mm_s": [round(v, 1) for v in m.contact_speeds_mm_s],
                        "still_share": round(m.still_share, 4),
                        "path_irregularity_rad_m": round(m.path_irregularity_rad_m, 4),
                        "jerk_mm_s3": round(m.jerk_mm_s3, 1)})
            if i in (1, budget.switch):
                np.savez_compressed(folder / f"walk{i}-{arm}.npz", robot=np.array(t.robot),
                                    person=np.array(t.person), p_true=np.array(t.p_true),
                                    p_hat=np.array(t.p_hat), target=np.array(t.target))
        walks.append(row)
    err, near = np.asarray(est_error), np.asarray(in_range, dtype=bool)
    return {"walks": walks,
            "estimate_error_mm": {
                "median": round(float(np.median(err)), 1),
                "p95": round(float(np.percentile(err, 95)), 1),
                "in_range_share": round(float(np.mean(near)), 4),
                "in_range_median": round(float(np.median(err[near])), 1) if near.any() else None,
                "in_range_p95": (round(float(np.percentile(err[near], 95)), 1) if near.any()
                                 else None)}
            if est_error else None}


FOLLOW_FORMAT = 4
"""Bumped when an arm's computation changes, so that its stored results are redone."""


def follow_seed(seed: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One seed of ``follow-walking``: every arm."""
    import json

    folder = seed_dir(out, seed)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "results.json"
    old: dict[str, Any] = json.loads(path.read_text()) if path.exists() else {}
    key = {"walks": budget.walks, "steps": budget.steps, "switch": budget.switch,
           "hold": budget.hold, "format": FOLLOW_FORMAT}
    if old.get("key", key) != key:  # a file from before keys holds this format's arms
        old = {}
    result: dict[str, Any] = {"key": key}
    for arm in ARMS:  # an arm already run with this budget and format is kept
        kept = old.get(arm)
        fmt = ARM_FORMATS.get(arm, 1)
        if (kept is None or len(kept.get("walks", ())) != budget.walks
                or kept.get("format", 1) != fmt):
            kept = {**follow_arm(arm, seed, budget, folder), "format": fmt}
        result[arm] = kept
        write_json(path, result)
    return result


def _competence(walks: list[dict[str, Any]], first: int, last: int, run: int = 3) -> int | None:
    """The first walk in ``[first, last]`` that begins ``run`` successes in a row, counted
    from ``first``; ``None`` if none does."""
    flags = [w["success"] for w in walks if first <= w["walk"] <= last]
    for k in range(len(flags) - run + 1):
        if all(flags[k:k + run]):
            return k + 1
    return None


def run_follow(options: ReproduceOptions) -> dict[str, Any]:
    """Run ``follow-walking``; returns the summary."""
    budget, per_seed = run_seeds(options, "follow-walking", follow_seed, FULL, QUICK)
    half = budget.switch // 2
    summary: dict[str, Any] = {"budget": {"walks": budget.walks, "steps": budget.steps,
                                          "switch": budget.switch, "hold": budget.hold}}
    late_shares: dict[str, list[float]] = {}  # per arm, per seed: the late walks' top share
    for arm in ARMS:
        rows = [s[arm]["walks"] for s in per_seed]
        success = [float(np.mean([w["success"] for w in r])) for r in rows]
        regret = [float(np.sum([w["regret"] for w in r])) for r in rows]
        late_walks = [[w for w in r if budget.switch - half < w["walk"] <= budget.switch
                       or w["walk"] > budget.walks - half] for r in rows]
        late_shares[arm] = [float(np.mean([w["late_top_share"] for w in r]))
                            for r in late_walks]
        a: dict[str, Any] = {
            "success_rate": spread(success), "regret": spread(regret),
            "top_share": spread([float(np.mean([w["late_top_share"] for w in r]))
                                 for r in rows]),
            "late_walks_top_share": spread(late_shares[arm]),
            "walks_to_competence_left": spread([_competence(r, 1, budget.switch) for r in rows]),
            "walks_to_competence_right": spread([_competence(r, budget.switch + 1,
                                                             budget.walks) for r in rows]),
            "first_walk_regret": spread([r[0]["regret"] for r in rows])}
        if arm not in IDEAL_ARMS:
            a["first_walk_distance_error_mm"] = spread([r[0]["distance_error_mm"] for r in rows])
            late = [w for r in late_walks for w in r]
            a["late_zones"] = {z: round(float(np.mean([w["zones"][z] for w in late])), 4)
                               for z in ("intimate", "personal", "social", "public")}
            a["late_distance_error_mm"] = spread([w["distance_error_mm"] for w in late])
            a["late_bearing_error_rad"] = spread([w["bearing_error_rad"] for w in late])
            a["min_distance_mm"] = spread([min(w["min_distance_mm"] for w in r) for r in rows])
            a["collisions"] = int(sum(w["collisions"] for r in rows for w in r))
            a["robot_contacts"] = int(sum(w["robot_contacts"] for r in rows for w in r))
            a["person_contacts"] = int(sum(w["person_contacts"] for r in rows for w in r))
            a["seeds_with_robot_contact"] = int(sum(
                any(w["robot_contacts"] for w in r) for r in rows))
            a["entries"] = {z: {who: int(sum(w["entries"][z][who] for r in rows for w in r))
                                for who in ("robot", "person")}
                            for z in ("intimate", "personal")}
            a["late_following_distance_mm"] = spread([w["following_distance_mm"]
                                                      for w in late])
            a["preferred_distance_mm"] = late[0]["preferred_distance_mm"] if late else None
            a["contact_speed_mm_s"] = spread([v for r in rows for w in r
                                              for v in w["contact_speeds_mm_s"]])
            a["still_share"] = spread([w["still_share"] for w in late])
            a["path_irregularity_rad_m"] = spread([w["path_irregularity_rad_m"] for w in late])
            a["jerk_mm_s3"] = spread([w["jerk_mm_s3"] for w in late])
            a["estimate_error_mm"] = {k: spread([s[arm]["estimate_error_mm"][k]
                                                 for s in per_seed])
                                      for k in ("median", "p95", "in_range_share",
                                                "in_range_median", "in_range_p95")}
        summary[arm] = a
    for arm in ARMS:  # an anchored arm against the same plant's unanchored learner, per seed
        base = arm.removesuffix("-anchored") + "-realised"
        if arm.endswith("-anchored") and base in ARMS:
            mine, theirs = late_shares[arm], late_shares[base]
            summary[arm]["late_walks_top_share_above_unanchored"] = {
                "seeds": int(sum(m > t for m, t in zip(mine, theirs, strict=True))),
                "of": len(mine)}
    for arm in ARMS:
        if arm in IDEAL_ARMS:
            continue
        # the same learner on the ideal plant: a -realised arm's is ideal-realised
        ideal = summary[next((f"ideal{t}" for t in ("-realised", "-anchored")
                              if arm.endswith(t)), "ideal")]
        for key in ("success_rate", "regret", "top_share", "late_walks_top_share"):
            mine, base = summary[arm][key]["median"], ideal[key]["median"]
            summary[arm][f"{key}_ratio_to_ideal"] = (round(mine / base, 4) if base else None)
        # the older names the page has always read
        summary[arm]["success_ratio_to_ideal"] = summary[arm]["success_rate_ratio_to_ideal"]
        summary[arm]["regret_ratio_to_ideal"] = summary[arm]["regret_ratio_to_ideal"]
    if options.figures:
        from lab.reproduce.robot_figures import follow_figures
        rep = representative(options.seed_list, [float(np.mean(
            [w["late_top_share"] for w in s["robot-fast"]["walks"]])) for s in per_seed])
        follow_figures(options.out, rep, per_seed, options.seed_list, budget.switch,
                       LEARNER_ARMS, TAUGHT_ARMS)
    return summary


PROTOCOL_FUNCTIONS = {"ch7-moves": run_moves, "ch7-pre-learnt": run_pre_learnt,
                      "follow-walking": run_follow}
