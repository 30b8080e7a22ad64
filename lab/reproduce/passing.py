"""``uwl reproduce passing``: passing a person in a corridor, taught by many people (new;
the thesis proposes it in 8.2.2.1 and never builds it).

Each seed draws a population of ``people`` people (:mod:`plants.passing.people`) and a
corridor's day: each person meets the robot ``meetings`` times, in a shuffled order, each
meeting starting 8 to 10 m ahead of them near their line. On the same meetings, starts
and people, on ideal kinematics and on the Pioneer robot:

``uwl-shared``
    one learner taught by the whole sequence of people through their clicks, as one robot
    in a public corridor would be;
``uwl-per-person``
    one learner per person, taught by that person alone over their own meetings;
``uwl-default`` (ideal kinematics only)
    the shared learner with uwl's default probes, to show what the chosen probes change;
``rule``
    the fixed proxemic rule (keep 1.65 m to the person's right);
``oracle``
    value iteration on the person's own surface and pace (:mod:`plants.passing.oracle`);
``sac``
    SAC of stable-baselines3 with its defaults, on the first ``sac_seeds`` seeds only (its
    cost), learning online through the same meetings repeated until ``sac_steps`` steps,
    from the graded ΔR of the robot's own move (a denser signal than clicks).

The people click as :func:`uwl.people.make_person` people do (``mistaken``: a share
``wrong = 0.1`` of clicks flipped) on a share ``comment_rate = 0.5`` of steps, judging the
robot's own move (:mod:`plants.passing.teacher`); on the robot they judge its true
positions. A walk ends when the robot reaches the far side or after ``steps`` steps
(20 s). Success: passed, and never in the intimate zone (:mod:`plants.passing.metrics`).

The learner: uwl's default with probes of a whole ``K`` along one axis after two quiet
steps (``exploration = 1.0``, ``exploration_after = 2``), chosen on seeds 100-102, which
the reported seeds (from 0) do not include: a pass lasts about 15 steps, too few for the
default's probes of 0.3 K after ten quiet steps.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from lab.reproduce import ReproduceOptions
from lab.reproduce.common import (
    LabBudget,
    map_with_progress,
    rate,
    representative,
    seed_dir,
    spread,
    write_json,
)
from plants.passing.metrics import PassMetrics, densify, measure_pass
from plants.passing.oracle import PassingOracle
from plants.passing.people import Pedestrian, population
from plants.passing.plant import PassingPlant
from plants.passing.robot import PioneerPassing
from plants.passing.rule import FixedOffsetRule
from plants.passing.teacher import OwnMoveTeacher, own_move_progress
from plants.pioneer.teacher import SeesTheRobot
from uwl.controller import Controller
from uwl.learner import Learner
from uwl.people import make_person
from uwl.recipes import recipe
from uwl.teacher import Teacher, TeacherWrapper
from uwl.walk import run_walk

PLANTS = ("ideal", "robot")
METHODS = ("uwl-shared", "uwl-per-person", "uwl-default", "rule", "oracle", "sac")
COMMENT_RATE = 0.5
WRONG = 0.1
LEARNER = recipe("passing").config()
"""The learner of every uwl arm but ``uwl-default``: the recipe ``passing``
(:mod:`uwl.recipes`; see the module)."""
DEFAULT = recipe("without_hindsight").config()
"""The learner of ``uwl-default``: uwl's default without hindsight, the base the arms were
chosen on."""


@dataclass(frozen=True)
class Budget(LabBudget):
    """The passing protocol's budget."""

    walks: int = 40
    steps: int = 40
    hold: int = 1
    slope_starts: int = 0
    people: int = 8
    """People in each seed's population."""
    meetings: int = 5
    """Times each meets the robot; ``walks = people × meetings``."""
    sac_seeds: int = 5
    """The first seeds SAC runs on."""
    sac_steps: int = 2000
    """SAC's environment steps on each plant."""


FULL = Budget()
QUICK = Budget(walks=4, steps=30, people=2, meetings=2, sac_seeds=1, sac_steps=120)


class Counted(TeacherWrapper):
    """A teacher that counts its clicks (non-zero answers).

    Parameters
    ----------
    teacher
        The teacher counted.
    """

    def __init__(self, teacher: Teacher):
        super().__init__(teacher)
        self.clicks = 0

    def feedback(self, x: Any, x_next: Any) -> float:
        """The wrapped teacher's answer, counted when it is not 0.

        Parameters
        ----------
        x, x_next
            The step's states.

        Returns
        -------
        float
            The answer.
        """
        d = self.teacher.feedback(x, x_next)
        self.clicks += d != 0
        return d


def make_plant(kind: str, seed: int) -> PassingPlant:
    """The plant of an arm: ``"ideal"`` or ``"robot"``.

    Parameters
    ----------
    kind
        Which.
    seed
        Seeds the robot's noise.

    Returns
    -------
    PassingPlant
        The plant.
    """
    return PassingPlant() if kind == "ideal" else PioneerPassing(seed=seed)


def schedule(seed: int, budget: Budget) -> tuple[list[Pedestrian], list[int], list[np.ndarray]]:
    """A seed's people, the order they meet the robot in and each meeting's start.

    Parameters
    ----------
    seed
        The seed.
    budget
        People and meetings.

    Returns
    -------
    people, order, starts
        The population, the person of each walk, and each walk's start (mm).
    """
    people = population(seed, budget.people)
    rng = np.random.default_rng([seed, 14])
    order = [int(i) for i in rng.permutation(np.repeat(np.arange(budget.people),
                                                        budget.meetings))]
    probe = PassingPlant()
    starts = [probe.sample_meeting(rng) for _ in order]
    return people, order, starts


def person_teacher(plant: PassingPlant, seed: int, walk: int) -> Teacher:
    """The clicking person of one walk, judging the robot's own (true) move.

    Parameters
    ----------
    plant
        The plant, meeting the person.
    seed, walk
        Seed the person's clicks.

    Returns
    -------
    Teacher
        The person.
    """
    t = make_person("mistaken", own_move_progress(plant), comment_rate=COMMENT_RATE,
                    wrong=WRONG, seed=seed * 1000 + walk)
    return SeesTheRobot(t, plant) if isinstance(plant, PioneerPassing) else t


def pass_walk(controller: Controller, plant: PassingPlant, person: Pedestrian,
              start: np.ndarray, steps: int, teacher: Teacher, index: int
              ) -> tuple[PassMetrics, np.ndarray]:
    """One meeting: the walk until the far side or ``steps`` steps, and its measures.

    Parameters
    ----------
    controller
        What drives.
    plant
        The plant; it meets ``person`` first.
    person
        Who the robot meets.
    start
        Where (mm).
    steps
        The time limit in steps.
    teacher
        Who teaches.
    index
        The walk's number.

    Returns
    -------
    metrics, path
        The measures, and the true path at 10 Hz (mm).
    """
    plant.meet(person.preference, person.speed_mm_s)
    robot = plant if isinstance(plant, PioneerPassing) else None
    states = [np.asarray(start, dtype=np.float64)]
    if robot is not None:
        robot.trace.clear()

    def on_step(step: Any) -> bool:
        states.append(step.x_next)
        return plant.passed(robot.true_p if robot is not None else step.x_next)

    run_walk(controller, plant, teacher, start, steps, index=index, hold=1, on_step=on_step)
    if robot is not None:
        path = np.vstack([robot.trace.p_true[:1], robot.trace.p_true])
    else:
        path = densify(states, 5)
    return measure_pass(path, person.preference, person.speed_mm_s, 0.1, plant.far_mm), path


def _row(m: PassMetrics, walk: int, person: int, clicks: int | None) -> dict[str, Any]:
    return {"walk": walk, "person": person, "clicks": clicks, **m.to_json()}


def run_arm(method: str, kind: str, seed: int, budget: Budget, keep: Callable[[str, int,
            np.ndarray], None] | None = None, oracles: dict[int, PassingOracle] | None = None
            ) -> list[dict[str, Any]]:
    """One method on one plant over a seed's meetings: a row of measures per walk.

    Parameters
    ----------
    method
        A key of :data:`METHODS` but ``sac`` (:func:`run_sac`).
    kind
        ``"ideal"`` or ``"robot"``.
    seed
        The seed.
    budget
        The budget.
    keep
        Called with (method, walk, path) for each walk, to keep paths for the figures.
    oracles
        The oracle of each person, planned on ideal kinematics once and shared by both
        plants; filled as people are met.

    Returns
    -------
    list of dict
        One row per walk.
    """
    people, order, starts = schedule(seed, budget)
    plant = make_plant(kind, seed)
    rows = []
    shared: Controller | None = None
    if method in ("uwl-shared", "uwl-default"):
        shared = Learner(plant, LEARNER if method == "uwl-shared" else DEFAULT,
                         seed=seed)
    own: dict[int, Controller] = {}
    for w, (i, start) in enumerate(zip(order, starts, strict=True), start=1):
        person = people[i]
        plant.meet(person.preference, person.speed_mm_s)
        teacher = Counted(person_teacher(plant, seed, w))
        if shared is not None:
            ctrl = shared
        elif method == "uwl-per-person":
            if i not in own:
                own[i] = Learner(plant, LEARNER, seed=seed * 100 + i)
            ctrl = own[i]
        elif method == "rule":
            ctrl = FixedOffsetRule(plant)
        else:  # the oracle plans for the person it meets, on their own ideal plant
            oracles = {} if oracles is None else oracles
            if i not in oracles:
                oracles[i] = PassingOracle(PassingPlant(person.preference, person.speed_mm_s))
            ctrl = oracles[i]
        m, path = pass_walk(ctrl, plant, person, start, budget.steps, teacher, w)
        learns = method.startswith("uwl")
        rows.append(_row(m, w, i, teacher.clicks if learns else None))
        if keep is not None:
            keep(method, w, path)
    return rows


def run_sac(kind: str, seed: int, budget: Budget) -> list[dict[str, Any]]:
    """SAC (stable-baselines3's defaults) online through the seed's meetings, repeated
    until ``sac_steps`` steps; a row per walk.

    Parameters
    ----------
    kind
        ``"ideal"`` or ``"robot"``.
    seed
        The seed.
    budget
        The budget.

    Returns
    -------
    list of dict
        One row per finished walk.
    """
    from lab.sb3 import train_sb3
    from uwl.envs import PlantEnv

    people, order, starts = schedule(seed, budget)
    plant = make_plant(kind, seed)
    robot = plant if isinstance(plant, PioneerPassing) else None
    rows: list[dict[str, Any]] = []

    class PassingEnv(PlantEnv):
        """The meetings as episodes: each reset meets the next person at their start."""

        def __init__(self) -> None:
            super().__init__(plant, OwnMoveTeacher(plant), max_steps=budget.steps, hold=1)
            self.walk = 0
            self.path: list[np.ndarray] = []

        def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
                  ) -> tuple[Any, dict[str, Any]]:
            if len(self.path) > 1:  # a walk was taken: the next meeting
                self.walk += 1
            k = self.walk % len(order)
            self.person = people[order[k]]
            plant.meet(self.person.preference, self.person.speed_mm_s)
            self.path = [starts[k]]
            if robot is not None:
                robot.trace.clear()
            return super().reset(seed=seed, options={"start": starts[k]})

        def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
            obs, r, term, trunc, info = super().step(action)
            self.path.append(self.state)
            passed = plant.passed(robot.true_p if robot is not None else self.state)
            if passed or term or trunc:
                path = (np.vstack([robot.trace.p_true[:1], robot.trace.p_true])
                        if robot is not None else densify(self.path, 5))
                m = measure_pass(path, self.person.preference, self.person.speed_mm_s, 0.1,
                                 plant.far_mm)
                rows.append(_row(m, self.walk + 1, order[self.walk % len(order)], None))
            return obs, r, bool(term or passed), trunc, info

    train_sb3("sac", PassingEnv(), budget.sac_steps, seed=seed, show_progress=False)
    return rows


def competence(rows: list[dict[str, Any]], run: int = 3) -> tuple[int | None, int | None]:
    """The walk that begins ``run`` successes in a row, and the clicks given before it.

    Parameters
    ----------
    rows
        The walks, in order.
    run
        Successes in a row.

    Returns
    -------
    walk, clicks
        The walk's number and the clicks of the walks before it; ``None`` if none does.
    """
    ok = [r["success"] for r in rows]
    for k in range(len(ok) - run + 1):
        if all(ok[k:k + run]):
            clicks = [r["clicks"] for r in rows[:k]]
            return k + 1, (int(sum(clicks)) if all(c is not None for c in clicks) else None)
    return None, None


def seed_work(seed: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One seed: every method on both plants; paths of the figures' walks stored.

    Parameters
    ----------
    seed
        The seed.
    out
        The protocol's folder.
    budget
        The budget.

    Returns
    -------
    dict
        ``{plant: {method: rows}}``.
    """
    folder = seed_dir(out, seed)
    folder.mkdir(parents=True, exist_ok=True)
    paths: dict[str, np.ndarray] = {}
    last = budget.walks

    def keep(kind: str) -> Callable[[str, int, np.ndarray], None]:
        def store(method: str, walk: int, path: np.ndarray) -> None:
            if walk in (1, 2, 3, last - 2, last - 1, last):
                paths[f"{kind}/{method}/{walk}"] = path
        return store

    result: dict[str, Any] = {}
    oracles: dict[int, PassingOracle] = {}
    for kind in PLANTS:
        arms = [m for m in METHODS if m != "sac" and not (kind == "robot"
                                                         and m == "uwl-default")]
        result[kind] = {m: run_arm(m, kind, seed, budget, keep(kind), oracles) for m in arms}
        if seed < budget.sac_seeds:
            result[kind]["sac"] = run_sac(kind, seed, budget)
    people, order, _ = schedule(seed, budget)
    result["people"] = [{"index": p.index, "zone_scale": round(p.zone_scale, 4),
                         "side": p.side, "speed_mm_s": round(p.speed_mm_s, 1),
                         "front": round(p.zones.front, 4), "back": round(p.zones.back, 4),
                         "personal_mm": round(p.zones.personal_mm, 1)} for p in people]
    result["order"] = order
    arrays: dict[str, Any] = {k.replace("/", "__"): v for k, v in paths.items()}
    np.savez_compressed(folder / "paths.npz", **arrays)
    write_json(folder / "results.json", result)
    return result


def _summarise(rows_by_seed: list[list[dict[str, Any]]], first: int, last: int
               ) -> dict[str, Any]:
    late = [r for rows in rows_by_seed for r in rows if first <= r["walk"] <= last]
    per_seed = [[r for r in rows if first <= r["walk"] <= last] for rows in rows_by_seed]
    s: dict[str, Any] = {
        "seeds": len(rows_by_seed), "walks": len(late),
        "success": spread([float(np.mean([r["success"] for r in rs])) for rs in per_seed if rs]),
        "success_rate": rate([r["success"] for r in late]),
        "intrusion_rate": rate([r["intrusions"] > 0 for r in late]),
        "comfort": spread([r["comfort"] for r in late]),
        "comfort_mean": round(float(np.mean([r["comfort"] for r in late])), 4) if late else None,
        "preferred_side": rate([r["preferred_side"] for r in late]),
        "lateral_clearance_mm": spread([r["lateral_clearance_mm"] for r in late]),
        "manoeuvre_start_mm": spread([r["manoeuvre_start_mm"] for r in late]),
        "passing_speed_mm_s": spread([r["passing_speed_mm_s"] for r in late]),
        "time_to_pass_s": spread([r["time_to_pass_s"] for r in late]),
        "zone_time_s": {z: round(float(np.mean([r["zone_time_s"][z] for r in late])), 3)
                        for z in ("intimate", "personal", "social", "public")} if late else None}
    return s


def run_passing(options: ReproduceOptions) -> dict[str, Any]:
    """Run ``passing``; returns the summary.

    Parameters
    ----------
    options
        Seeds, folder, workers, budget.

    Returns
    -------
    dict
        The summary.
    """
    budget = QUICK if options.quick else FULL
    fn = partial(seed_work, out=options.out, budget=budget)
    per_seed = map_with_progress(fn, options.seed_list, options.jobs, "passing",
                                 options.show_progress)
    return summarise(options, budget, per_seed)


def summarise(options: ReproduceOptions, budget: Budget, per_seed: list[dict[str, Any]]
              ) -> dict[str, Any]:
    """The summary (and figures) of the seeds' results, as :func:`seed_work` returned or
    wrote them.

    Parameters
    ----------
    options
        The run's options (seeds, folder, figures).
    budget
        Its budget.
    per_seed
        Each seed's result, in the order of the seeds.

    Returns
    -------
    dict
        The summary.
    """
    half = budget.walks // 2
    summary: dict[str, Any] = {"budget": budget.to_json(), "comment_rate": COMMENT_RATE,
                               "wrong": WRONG, "learner": LEARNER.cache_key()}
    curves: dict[str, Any] = {}
    for kind in PLANTS:
        arms: dict[str, Any] = {}
        for method in METHODS:
            rows = [s[kind][method] for s in per_seed if method in s[kind]]
            if not rows:
                continue
            a: dict[str, Any] = {"first_half": _summarise(rows, 1, half),
                                 "second_half": _summarise(rows, half + 1, budget.walks),
                                 "all": _summarise(rows, 1, budget.walks)}
            if method == "sac":
                n = max(len(r) for r in rows)
                a["last_walks"] = _summarise([r[-half:] for r in rows], 1, n)
                a["walks_run"] = spread([len(r) for r in rows])
            comp = [competence(r[:budget.walks]) for r in rows]
            a["walks_to_competence"] = spread([c[0] for c in comp])
            a["competent_share"] = rate([c[0] is not None for c in comp])
            if method.startswith("uwl"):
                a["clicks_to_competence"] = spread([c[1] for c in comp])
                a["clicks_per_walk"] = spread([float(np.mean([w["clicks"] for w in r]))
                                               for r in rows])
            arms[method] = a
            curves[f"{kind}/{method}"] = {
                "success": [rate([r[w]["success"] for r in rows if len(r) > w])
                            for w in range(budget.walks)],
                "comfort": [round(float(np.mean([r[w]["comfort"] for r in rows
                                                 if len(r) > w])), 4)
                            for w in range(budget.walks)]}
        summary[kind] = arms
        summary[f"{kind}_per_person"] = _per_person(per_seed, kind, budget)
    summary["curves"] = curves
    summary["shared_side"] = {kind: _shared_side(per_seed, kind, half) for kind in PLANTS}
    summary["seeds_run"] = len(options.seed_list)
    summary["population"] = _population(per_seed)
    if options.figures:
        from lab.reproduce.passing_figures import draw_all

        rep = representative(options.seed_list, [float(np.mean(
            [r["success"] for r in s["ideal"]["uwl-shared"]])) for s in per_seed])
        summary["representative_seed"] = rep
        summary["figures"] = [p.name for p in draw_all(options.out, rep, summary, budget)]
    return summary


def _per_person(per_seed: list[dict[str, Any]], kind: str, budget: Budget) -> dict[str, Any]:
    """Each person's mean comfort and success over their meetings, shared against own."""
    pairs: dict[str, list[float]] = {"shared_comfort": [], "own_comfort": [],
                                     "shared_success": [], "own_success": [],
                                     "oracle_comfort": [], "rule_comfort": []}
    for s in per_seed:
        arms = s[kind]
        for i in range(budget.people):
            for key, method in (("shared", "uwl-shared"), ("own", "uwl-per-person"),
                                ("oracle", "oracle"), ("rule", "rule")):
                rs = [r for r in arms[method] if r["person"] == i]
                pairs[f"{key}_comfort"].append(float(np.mean([r["comfort"] for r in rs])))
                if key in ("shared", "own"):
                    pairs[f"{key}_success"].append(float(np.mean([r["success"] for r in rs])))
    diff = np.array(pairs["shared_comfort"]) - np.array(pairs["own_comfort"])
    return {"people": len(diff), "comfort_shared_minus_own": spread(diff.tolist()),
            "shared_better_share": rate([bool(d > 0) for d in diff]),
            "shared_comfort": spread(pairs["shared_comfort"]),
            "own_comfort": spread(pairs["own_comfort"]),
            "oracle_comfort": spread(pairs["oracle_comfort"]),
            "rule_comfort": spread(pairs["rule_comfort"]),
            "shared_success": spread(pairs["shared_success"]),
            "own_success": spread(pairs["own_success"]),
            "pairs": {k: [round(v, 4) for v in vs] for k, vs in pairs.items()}}


def _shared_side(per_seed: list[dict[str, Any]], kind: str, half: int) -> dict[str, Any]:
    """Which side the shared learner passes on in the second half, seed by seed."""
    right = [float(np.mean([r["side"] == "right" for r in s[kind]["uwl-shared"][half:]]))
             for s in per_seed]
    return {"right_share_per_seed": [round(v, 4) for v in right],
            "seeds_one_side": int(sum(v in (0.0, 1.0) for v in right)),
            "seeds_right": int(sum(v == 1.0 for v in right)),
            "seeds_left": int(sum(v == 0.0 for v in right))}


def _population(per_seed: list[dict[str, Any]]) -> dict[str, Any]:
    everyone = [p for s in per_seed for p in s["people"]]
    return {"people": len(everyone),
            "right_share": rate([p["side"] == "right" for p in everyone]),
            "zone_scale": spread([p["zone_scale"] for p in everyone]),
            "personal_mm": spread([p["personal_mm"] for p in everyone]),
            "front": spread([p["front"] for p in everyone]),
            "back": spread([p["back"] for p in everyone]),
            "speed_mm_s": spread([p["speed_mm_s"] for p in everyone])}


CLI_METHODS = {"uwl": "uwl-shared", "uwl-per-person": "uwl-per-person", "rule": "rule",
               "oracle": "oracle"}
"""``uwl pass --method``: the protocol's methods by their command-line names."""


def corridor_day(kind: str, method: str, seed: int, people: int, meetings: int, out: Path,
                 figures: bool = True) -> list[dict[str, Any]]:
    """``uwl pass``: one method on one plant over one seed's meetings, written to ``out``.

    Parameters
    ----------
    kind
        ``"ideal"`` or ``"robot"``.
    method
        A key of :data:`CLI_METHODS`.
    seed
        The seed.
    people, meetings
        The population and the meetings with each.
    out
        Where ``results.json`` (and ``passing-walks.png``) go.
    figures
        Whether to draw the walks.

    Returns
    -------
    list of dict
        One row of measures per walk.
    """
    budget = Budget(walks=people * meetings, people=people, meetings=meetings)
    paths: dict[int, np.ndarray] = {}
    rows = run_arm(CLI_METHODS[method], kind, seed, budget,
                   lambda m, w, p: paths.__setitem__(w, p))
    out.mkdir(parents=True, exist_ok=True)
    people_drawn, order, _ = schedule(seed, budget)
    write_json(out / "results.json", {
        "plant": kind, "method": method, "seed": seed, "budget": budget.to_json(),
        "people": [{"index": p.index, "side": p.side, "zone_scale": round(p.zone_scale, 4),
                    "speed_mm_s": round(p.speed_mm_s, 1)} for p in people_drawn],
        "order": order, "walks": rows,
        "success_rate": rate([r["success"] for r in rows])})
    if figures:
        from lab.reproduce.passing_figures import walks_figure

        walks_figure(out / "passing-walks.png", paths, f"{kind}, {method}, seed {seed}")
    return rows


PROTOCOL_FUNCTIONS = {"passing": run_passing}
