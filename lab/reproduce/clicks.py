"""``uwl reproduce ch6-clicks``: teaching by sparse, noisy clicks (6.5, Fig. 6-19 to 6-21).

In the thesis three people taught a simulated robot with two mouse buttons (reward,
penalise), the trace hidden; they commented on 8.4% of steps (2.4 rewarding and 6.0
penalising per 100), the first walk needed about 2000 steps to learn to stop at the goal,
the robot had fully learnt after about 5 walks, and a changed preference was re-learnt
from the old weights. Here a simulated person stands in for them
(:class:`SimulatedPerson`): on a random 8.4% of steps they judge the move against the
route they want, click, and sometimes click wrongly. It is a public
:class:`uwl.people.Person` whose judgement is progress along the route.

Three phases, each a sequence of walks from random starts (walks indexed across the
protocol):

1. ``target``: reach and stay at [-1000, 1000] mm, from random weights (Fig. 6-19).
2. ``around``: the same goal, but going around the person rather than across their front
   or back, from the state learnt in phase 1 (Fig. 6-20).
3. ``difficult``: a goal in the lower half reached around the person, from random
   weights (Fig. 6-21).

A walk ends when the robot has stayed at the goal for ``hold`` steps, or after
``max_steps``. The person is satisfied, and stops giving feedback, after a walk in which
the robot reached and held the goal within ``prompt_steps``; then ``check_walks`` silent
walks from random starts test what was learnt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from lab.reproduce import ReproduceOptions
from lab.reproduce.common import (
    Clock,
    LabBudget,
    Variant,
    cached_seed,
    cpu_seconds,
    cpu_timing,
    learner_config,
    rate,
    representative,
    run_seeds,
    seed_dir,
    spread,
    store_seed,
    write_json,
)
from plants.preference import Peak, Preference
from plants.social import SocialPositioning
from uwl.checks import FloatArray
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.measurements import Record
from uwl.people import Judge, Person, distance_to, goal_progress
from uwl.walk import Step, run_walk

COMMENT_RATE = 0.084
"""The share of steps the person comments on (6.5.2: 8.4 of 100)."""
WRONG_CLICKS = 0.1
"""The share of clicks that are wrong (the thesis gives no figure: "sparse, noisy")."""
GOAL_RADIUS_MM = 150.0
"""How near the goal counts as at the goal."""
PROGRESS_MM = 25.0
"""A move must bring the robot this much nearer along the wanted route (5% of K) for the
person to call it progress."""
STILL_MM = 25.0
"""A move shorter than this, away from the goal, is not commented on: people "comment on
the movement of the robot rather than its position" and learnt to be patient when it
stopped at a wrong place (6.5.2). A comment due on such a step waits for the next move."""
KEEP_OUT_MM = 900.0
"""The radius around the person that the ``around`` and ``difficult`` routes avoid."""


@dataclass(frozen=True)
class Route:
    """What the simulated person wants: a goal, reached around a disc about the person.

    ``keep_out = 0`` wants the straight line; otherwise the wanted route is the shortest
    path that stays outside the disc of that radius around the origin.
    """

    name: str
    goal: tuple[float, float]
    keep_out: float = 0.0

    def __post_init__(self) -> None:
        if self.keep_out < 0 or math.hypot(*self.goal) <= self.keep_out:
            raise UwlInputError(f"route {self.name}: the goal {list(self.goal)} must lie "
                                f"outside the keep-out disc of radius {self.keep_out}")

    def cost(self, x: FloatArray) -> float:
        """The length of the wanted route from ``x`` to the goal (mm); inside the disc, the
        way out counts three times."""
        p = np.asarray(x, dtype=np.float64)
        g = np.asarray(self.goal)
        radius = self.keep_out
        if radius == 0.0:
            return float(np.linalg.norm(p - g))
        r = float(np.linalg.norm(p))
        penalty = 0.0
        if r < radius:  # inside the disc: push out radially
            direction = p / r if r > 0 else np.array([1.0, 0.0])
            penalty = 3.0 * (radius - r)
            p = direction * radius
        return penalty + _around_disc(p, g, radius)


def _around_disc(p: FloatArray, g: FloatArray, radius: float) -> float:
    """The shortest path from ``p`` to ``g`` outside the disc of ``radius`` at the origin
    (both on or outside it): the straight line, or two tangents and an arc."""
    d = g - p
    length = float(np.linalg.norm(d))
    if length == 0.0:
        return 0.0
    t = float(np.clip(-(p @ d) / (length * length), 0.0, 1.0))
    if float(np.linalg.norm(p + t * d)) >= radius:
        return length
    rp, rg = float(np.linalg.norm(p)), float(np.linalg.norm(g))
    cos = float(np.clip((p @ g) / (rp * rg), -1.0, 1.0))
    theta = math.acos(cos)
    ap = math.acos(min(1.0, radius / rp))
    ag = math.acos(min(1.0, radius / rg))
    arc = max(0.0, theta - ap - ag)
    return (math.sqrt(max(rp * rp - radius * radius, 0.0))
            + math.sqrt(max(rg * rg - radius * radius, 0.0)) + radius * arc)


ROUTES = (
    Route("target", (-1000.0, 1000.0)),
    Route("around", (-1000.0, 1000.0), KEEP_OUT_MM),
    Route("difficult", (1000.0, -1000.0), KEEP_OUT_MM),
)
"""The three phases' routes (Fig. 6-19, 6-20, 6-21)."""
CONTINUES = {"target": False, "around": True, "difficult": False}
"""Whether a phase starts from the previous phase's learnt state (else random weights)."""


PERSON = {"comment_rate": COMMENT_RATE, "wrong_clicks": WRONG_CLICKS,
          "goal_radius_mm": GOAL_RADIUS_MM, "progress_mm": PROGRESS_MM, "still_mm": STILL_MM}
"""The simulated person, as the cache key and the reports give it."""


class SimulatedPerson(Person):
    """The thesis's user as a public :class:`~uwl.people.Person`, judging a route.

    On a commented step the click is +1 when the move ended at the goal or brought the
    robot at least :data:`PROGRESS_MM` nearer along the wanted route, else -1; a share
    ``wrong`` of clicks is flipped. A robot that stands (moved less than ``still`` mm)
    away from the goal gets no click: the person comments on movement, and a comment due
    while the robot stands is given on its next move, so that over a walk about
    ``comment_rate`` of the steps are still commented on. A satisfied person
    (:attr:`teaching` false) is silent.

    Parameters
    ----------
    route
        What the person wants.
    comment_rate
        The share of steps commented on.
    wrong
        The share of clicks that are wrong.
    seed
        Seeds which steps are commented on and which clicks are wrong.
    still
        The shortest move (mm) the person comments on away from the goal; 0 comments on
        every step drawn.
    """

    def __init__(self, route: Route, comment_rate: float = COMMENT_RATE,
                 wrong: float = WRONG_CLICKS, seed: int = 0, still: float = STILL_MM):
        if not still >= 0.0:
            raise UwlInputError(f"still must be >= 0 mm, got {still}")
        goal = distance_to(route.goal)
        judge = Judge(goal_progress(route.cost), threshold=PROGRESS_MM, equal_within=None,
                      settled=lambda x: goal(x) <= GOAL_RADIUS_MM)
        super().__init__(judge, comment_rate, wrong, seed, still)
        self.route = route


@dataclass(frozen=True)
class Budget(LabBudget):
    """The protocol's size: at most ``walks`` taught walks of at most ``steps`` steps each,
    from random starts, a walk ending once the goal is held ``hold`` steps."""

    slope_starts: int = 0
    """Starts are random (6.5.2)."""
    prompt_steps: int = 400
    """A walk that held the goal within this many steps satisfies the person."""
    check_walks: int = 3
    """Silent walks after the teaching, to test what was learnt."""
    check_steps: int = 400
    """The most steps of a silent walk."""

    reported: ClassVar[tuple[tuple[str, str], ...]] = (
        ("max_walks", "walks"), ("max_steps", "steps"), ("prompt_steps", "prompt_steps"),
        ("hold", "hold"), ("check_walks", "check_walks"), ("check_steps", "check_steps"))


FULL = Budget(walks=5, steps=2000, prompt_steps=400, hold=20, check_walks=3, check_steps=400)
QUICK = Budget(walks=2, steps=40, prompt_steps=20, hold=3, check_walks=1, check_steps=20)


def route_plant(route: Route) -> SocialPositioning:
    """Social positioning whose reward is the person's two levels: 1 at the goal, else 0."""
    peak = Peak(route.goal, (GOAL_RADIUS_MM, GOAL_RADIUS_MM), plateau=1.0)
    return SocialPositioning(Preference(2, (peak,), name=f"clicks-{route.name}"))


def click_walk(learner: Learner, plant: SocialPositioning, person: SimulatedPerson,
               start: FloatArray, max_steps: int, hold: int, index: int, record: Record
               ) -> dict[str, Any]:
    """One walk: until the robot has stayed at the goal ``hold`` steps, or ``max_steps``."""
    at_goal = 0  # the steps the robot has stayed at the goal, up to now
    inside = 0  # the steps that ended inside the keep-out disc

    def judge(step: Step) -> bool:
        nonlocal at_goal, inside
        inside += int(person.route.keep_out > 0
                      and float(np.linalg.norm(step.x_next)) < person.route.keep_out)
        at_goal = at_goal + 1 if person.at_goal(step.x_next) else 0
        return at_goal >= hold

    walk = run_walk(learner, plant, person, start, max_steps, index, hold=min(hold, max_steps),
                    record=record, on_step=judge)
    stopped = at_goal >= hold
    return {"index": index, "start_mm": [round(float(v), 6) for v in start],
            "end_mm": [round(v, 6) for v in walk.end], "steps": walk.steps,
            "stopped": stopped, "stop_step": walk.steps - hold + 1 if stopped else None,
            "inside_keep_out": inside}


def teach(learner: Learner, route: Route, budget: Budget, seed: int, first_index: int,
          record: Record) -> dict[str, Any]:
    """One phase: walks with feedback until the person is satisfied, then silent checks."""
    plant = route_plant(route)
    person = SimulatedPerson(route, seed=seed)
    rng = np.random.default_rng(seed + 1)
    walks: list[dict[str, Any]] = []
    total = 0
    first_stop = None
    satisfied_after = None
    index = first_index
    for w in range(budget.walks):
        walk = click_walk(learner, plant, person, plant.sample_start(rng), budget.steps,
                          budget.hold, index, record)
        walk["feedback"] = True
        walks.append(walk)
        if walk["stopped"] and first_stop is None:
            first_stop = total + walk["stop_step"]
        total += walk["steps"]
        index += 1
        if walk["stopped"] and walk["stop_step"] <= budget.prompt_steps:
            satisfied_after = w + 1
            break
    teaching_steps = person.counts["steps"]
    counts = dict(person.counts)
    person.teaching = False
    checks = []
    for _ in range(budget.check_walks):
        walk = click_walk(learner, plant, person, plant.sample_start(rng),
                          budget.check_steps, budget.hold, index, record)
        walk["feedback"] = False
        checks.append(walk)
        walks.append(walk)
        index += 1
    per100 = {k: round(100.0 * counts[k] / teaching_steps, 4) if teaching_steps else None
              for k in ("rewarding", "penalising", "wrong")}
    check_steps = sum(c["steps"] for c in checks)
    return {
        "route": {"name": route.name, "goal_mm": list(route.goal),
                  "keep_out_mm": route.keep_out},
        "walks": walks,
        "steps_to_first_stop": first_stop,
        "walks_until_satisfied": satisfied_after,
        "teaching_steps": teaching_steps,
        "feedback_per_100_steps": per100,
        "comments_per_100_steps": (round(100.0 * (counts["rewarding"] + counts["penalising"])
                                         / teaching_steps, 4) if teaching_steps else None),
        "check_success_rate": rate([c["stopped"] for c in checks]),
        "check_inside_keep_out_share": (round(sum(c["inside_keep_out"] for c in checks)
                                              / check_steps, 6) if check_steps else None),
        "next_index": index,
    }


def run_seed(seed: int, out: Path, budget: Budget, variant: Variant) -> dict[str, Any]:
    """One seed: the three phases; writes ``OUT/seed-S/``."""
    cfg = learner_config(variant, "AR", binary=True)
    folder = seed_dir(out, seed)
    key = {"protocol": "clicks", "variant": variant, "config": cfg.cache_key(),
           "budget": budget.to_json(), "seed": seed, "person": PERSON}
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    start = cpu_seconds()
    folder.mkdir(parents=True, exist_ok=True)
    learner: Learner | None = None
    index = 1
    phases = {}
    for i, route in enumerate(ROUTES):
        plant = route_plant(route)
        if learner is None or not CONTINUES[route.name]:
            learner = Learner(plant, cfg, seed=seed * len(ROUTES) + i)
        record = Record()
        phase = teach(learner, route, budget, seed * 100 + i, index, record)
        index = phase.pop("next_index")
        phases[route.name] = phase
        record.save_npz(folder / f"record-{route.name}.npz")
        learner.save(folder / f"learner-{route.name}.npz")
    walks = [{**w, "phase": name} for name, p in phases.items() for w in p["walks"]]
    report = {
        "preference": "clicks",
        "system": cfg.system,
        "variant": variant,
        "seed": seed,
        "protocol": {"budget": budget.to_json(), **PERSON,
                     "phases": [{"name": r.name, "goal_mm": list(r.goal),
                                 "keep_out_mm": r.keep_out,
                                 "from_previous_state": CONTINUES[r.name]} for r in ROUTES]},
        "config": cfg.cache_key(),
        "walks": walks,
        "summary": {name: {k: v for k, v in p.items() if k not in ("walks", "route")}
                    for name, p in phases.items()},
    }
    write_json(folder / "results.json", report)
    metrics: dict[str, Any] = {name: {k: v for k, v in p.items() if k != "walks"}
                               for name, p in phases.items()}
    metrics["cpu_s"] = round(cpu_seconds() - start, 2)
    store_seed(folder, key, metrics)
    return metrics


def _figures(out: Path, seed: int) -> list[str]:
    from uwl.analysis import figures as fig

    folder = seed_dir(out, seed)
    figs = out / "figures"
    numbers = {"target": "6-19", "around": "6-20", "difficult": "6-21"}
    labels = ("x (mm)", "y (mm)")
    written = []
    for route in ROUTES:
        plant = route_plant(route)
        record = Record.load_npz(folder / f"record-{route.name}.npz")
        written.append(fig.plot_walks(record, plant,
                                      figs / f"fig{numbers[route.name]}-walks-{route.name}.png",
                                      labels=labels))
        written.append(fig.plot_output_surface(
            Learner.load(folder / f"learner-{route.name}.npz", plant),
            figs / f"fig{numbers[route.name]}-output-{route.name}.png", plant=plant,
            labels=labels))
    return [str(p.relative_to(out)) for p in written]


def run(options: ReproduceOptions, variant: Variant = "thesis") -> dict[str, Any]:
    """Run ``ch6-clicks`` over the options' seeds; returns the summary."""
    clock = Clock()
    budget, per_seed = run_seeds(options, "ch6-clicks", run_seed, FULL, QUICK, variant=variant)
    seeds = options.seed_list
    phases: dict[str, Any] = {}
    for route in ROUTES:
        rows = [m[route.name] for m in per_seed]
        phases[route.name] = {
            "route": rows[0]["route"],
            "satisfied_rate": rate([r["walks_until_satisfied"] is not None for r in rows]),
            "walks_until_satisfied": spread([r["walks_until_satisfied"] for r in rows]),
            "steps_to_first_stop": spread([r["steps_to_first_stop"] for r in rows]),
            "stopped_rate": rate([r["steps_to_first_stop"] is not None for r in rows]),
            "check_success_rate": spread([r["check_success_rate"] for r in rows]),
            "comments_per_100_steps": spread([r["comments_per_100_steps"] for r in rows]),
            "rewarding_per_100_steps": spread([r["feedback_per_100_steps"]["rewarding"]
                                               for r in rows]),
            "penalising_per_100_steps": spread([r["feedback_per_100_steps"]["penalising"]
                                                for r in rows]),
            "check_inside_keep_out_share": spread([r["check_inside_keep_out_share"]
                                                   for r in rows]),
        }
    target = phases["target"]
    chosen = representative(seeds, [m["target"]["steps_to_first_stop"] for m in per_seed])
    figures = _figures(options.out, chosen) if options.figures else []
    checks = target["check_success_rate"]
    claims = [
        {"claim": "a target learnt from sparse, noisy clicks", "thesis": "the robot learnt "
         "to stop at the goal (about 2000 steps in the first walk) and had fully learnt "
         "after about 5 walks", "measured": {"stopped_rate": target["stopped_rate"],
                                             "check_success_rate": checks},
         "unit": "share of seeds whose robot stopped at the goal; silent check walks that "
         "stop there",
         "verdict": "reproduced" if (target["stopped_rate"] or 0) >= 0.5
         and (checks["median"] or 0) >= 0.6 else "not reproduced"},
    ]
    return {
        "variant": variant,
        "config": learner_config(variant, "AR", binary=True).cache_key(),
        "budget": budget.to_json(),
        **PERSON,
        "metrics": phases,
        "claims": claims,
        "per_seed": [{"seed": s, **m} for s, m in zip(seeds, per_seed, strict=True)],
        "representative_seed": chosen,
        "timing": {**clock.stop(options.jobs), **cpu_timing(per_seed)},
        "figures": figures,
        "headline": [
            f"clicks ({variant}): {name}: robot stopped at the goal on "
            f"{p['stopped_rate']} of seeds after a median {p['steps_to_first_stop']['median']} "
            f"steps; person satisfied on {p['satisfied_rate']} of seeds after a median "
            f"{p['walks_until_satisfied']['median']} walks; silent checks succeed at median "
            f"{p['check_success_rate']['median']}" for name, p in phases.items()
        ],
    }


PROTOCOL_FUNCTIONS = {"ch6-clicks": run}
