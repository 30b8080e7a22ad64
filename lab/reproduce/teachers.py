"""``uwl reproduce teachers``: uwl, TAMER and COACH taught by simulated people (issue 11).

Every method meets the same people (:mod:`uwl.people`), on the same seeds and the same
starts, on two of the social positioning plant's preferences (:data:`PREFERENCES`):
``one-peak`` and the corridor's upper half (``corridor``, whose person wants the robot at
its upper peak, [-700, 700] mm, on a slope that covers nearly all of the half): 40 walks
of 400 steps,
the first 3 from the reward slope (5.4.1). A person judges *movement*: a move is good
when it ends on the top reward step or brings the robot at least 25 mm (5% of K) nearer
the peak, bad otherwise, and a standing robot away from the peak is not commented on
(as the thesis's users did, 6.5.2). Each row of :data:`PEOPLE` is one kind of person
(B-Pref's kinds), a comment rate, a reaction delay in seconds (1 s steps on this plant)
and a share of wrong clicks.

The methods:

- ``uwl``: System A-R with clicks, :meth:`uwl.config.LearnerConfig.for_people`: credit
  for late clicks over the person's delays, each weighted by its chance
  (:meth:`uwl.people.ReactionDelay.weights`), evidence per cell, rewards alone taught,
  half-size probes (:mod:`uwl.credit`), a dead band in taught cells and penalties that
  doubt a cell whose credit they spend;
- ``uwl-thesis``: the same with the thesis's rule, the click credited to the move it is
  heard on;
- ``tamer``: :class:`uwl.baselines.Tamer`, its credit weighted by the delay's chances;
- ``coach``: :class:`uwl.baselines.Coach`.

Measured per run: success over walks 2-40, walks to competence (the first walk after
which 9 of the next 10 succeed) and the clicks the person gave up to it. The preference
change: 40 walks on the preference, then 40 on the page's own preference (a peak at
[600, -400] mm, 6 reward steps, turned 30°), the controller kept; recovery is the walks,
steps and clicks until competent again.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from lab.reproduce import ReproduceOptions
from lab.reproduce.common import (
    Clock,
    LabBudget,
    cached_seed,
    cpu_seconds,
    run_seeds,
    seed_dir,
    spread,
    store_seed,
    write_json,
)
from plants.preference import Peak, Preference
from plants.social import SocialPositioning
from uwl.analysis.competence import walks_to_competence
from uwl.baselines import Coach, CoachConfig, Tamer, TamerConfig
from uwl.config import LearnerConfig
from uwl.controller import Controller
from uwl.learner import Learner
from uwl.people import Kind, Person, ReactionDelay, distance_to, goal_progress, make_person
from uwl.recipes import recipe
from uwl.teacher import Teacher
from uwl.walk import WalkProtocol, run_walks

PROGRESS_MM = 25.0
"""The progress a move must make to be good (5% of K)."""
STILL_MM = 25.0
"""A shorter move away from the peak is not commented on."""
CLOSE_MM = 10.0
"""An ``equal`` person says nothing on progress of at most this."""
METHODS = ("uwl", "uwl-thesis", "tamer", "coach")
"""The methods compared, in the table's order."""


@dataclass(frozen=True)
class PersonSetting:
    """One row of the table: a kind of person and how they click."""

    name: str
    kind: Kind
    comment_rate: float
    delay_s: tuple[float, float]
    wrong: float

    def delay(self) -> ReactionDelay | None:
        """The reaction delay, ``None`` for a person who clicks on the move itself."""
        low, high = self.delay_s
        return None if high == 0 else ReactionDelay(low, high)


PEOPLE = (
    PersonSetting("oracle, 5%, on time", "oracle", 0.05, (0.0, 0.0), 0.0),
    PersonSetting("mistaken, 5%, 0-3 s, 10% wrong", "mistaken", 0.05, (0.0, 3.0), 0.1),
    PersonSetting("mistaken, 1%, 0-3 s, 10% wrong", "mistaken", 0.01, (0.0, 3.0), 0.1),
    PersonSetting("mistaken, 10%, 0.2-1 s, 30% wrong", "mistaken", 0.10, (0.2, 1.0), 0.3),
    PersonSetting("myopic, 5%, 0-3 s, 10% wrong", "myopic", 0.05, (0.0, 3.0), 0.1),
    PersonSetting("skipping, 5%, 0-3 s, 10% wrong", "skipping", 0.05, (0.0, 3.0), 0.1),
    PersonSetting("equal when close, 5%, 0-3 s, 10% wrong", "equal", 0.05, (0.0, 3.0), 0.1),
)
"""The people of the table; the second row is the issue's target person."""
CHANGE = PEOPLE[1]
"""The person who changes their preference mid-run."""
PREFERENCES = ("one-peak", "corridor")
"""The preferences taught, each with every person and the change; ``one-peak`` first."""


def own_preference() -> Preference:
    """The page's own preference: one peak at [600, -400] mm, 6 steps, turned 30°."""
    return Preference(6, (Peak((600.0, -400.0), (800.0, 450.0), 30.0),), name="own-peak")


@dataclass(frozen=True)
class Budget(LabBudget):
    """Walks per phase (40) of 400 steps; the first 3 start on the reward slope."""

    reported: ClassVar[tuple[tuple[str, str], ...]] = (
        ("walks", "walks"), ("steps", "steps"), ("slope_starts", "slope_starts"),
        ("hold", "hold"))


FULL = Budget(walks=40, steps=400, slope_starts=3, hold=20)
QUICK = Budget(walks=2, steps=30, slope_starts=1, hold=3)


def person_for(setting: PersonSetting, plant: SocialPositioning, seed: int) -> Teacher:
    """The person of a row on a plant: they judge progress towards its first peak."""
    peak = plant.preference.peaks[0]
    top = plant.reward_top
    return make_person(setting.kind, goal_progress(distance_to(peak.center)),
                       comment_rate=setting.comment_rate, wrong=setting.wrong,
                       delay=setting.delay(), dt=plant.dt, seed=seed, reward=plant.reward,
                       settled=lambda x: plant.reward(x) >= top, still=STILL_MM,
                       threshold=PROGRESS_MM, close=CLOSE_MM)


def clicks_given(teacher: Teacher) -> int:
    """The clicks a person (inside any wrappers) has given so far."""
    inner: Any = teacher
    while not isinstance(inner, Person):
        inner = inner.teacher
    return int(inner.counts["rewarding"] + inner.counts["penalising"])


def learner_config(method: str, plant: SocialPositioning, setting: PersonSetting
                   ) -> LearnerConfig:
    """The configuration of ``uwl`` or ``uwl-thesis`` for a person on a plant: ``uwl`` is
    :meth:`LearnerConfig.for_people` with every delay weighted by its chance,
    ``uwl-thesis`` the thesis's rules 6-3 and 6-4."""
    delay = setting.delay()
    if method == "uwl-thesis":
        return replace(recipe("without_hindsight").config(), binary_feedback=True)
    credit = (1.0,) if delay is None else tuple(delay.weights(plant.dt).tolist())
    return replace(recipe("people").config(plant=plant), credit_weights=credit)


def controller(method: str, plant: SocialPositioning, setting: PersonSetting, seed: int
               ) -> Controller:
    """The controller of a method, set for the person's delay where it uses one."""
    delay = setting.delay()
    if method in ("uwl", "uwl-thesis"):
        return Learner(plant, learner_config(method, plant, setting), seed=seed)
    if method == "tamer":
        weights = (1.0,) if delay is None else tuple(delay.weights(plant.dt).tolist())
        return Tamer(plant, TamerConfig(credit_weights=weights), seed=seed)
    return Coach(plant, seed=seed)


def method_settings(method: str) -> list[Any]:
    """What a method's numbers depend on besides the seed and budget, per person: the
    learner's configuration for uwl, the baseline's for TAMER and COACH (the cache key)."""
    plant = SocialPositioning("one-peak")
    if method in ("uwl", "uwl-thesis"):
        return [learner_config(method, plant, s).cache_key() for s in PEOPLE]
    if method == "tamer":
        return [TamerConfig().to_dict()]
    return [CoachConfig().to_dict()]


def phase(ctrl: Controller, plant: SocialPositioning, teacher: Teacher, budget: Budget,
          seed: int) -> dict[str, Any]:
    """One run of walks: success over walks 2 on, competence, and the clicks it took."""
    clicks: list[int] = []
    protocol = WalkProtocol(budget.walks, budget.steps, budget.slope_starts, budget.hold)
    walks = run_walks(ctrl, plant, teacher, protocol, seed=seed,
                      on_walk=lambda w: clicks.append(clicks_given(teacher)))
    flags = [w.success for w in walks]
    competent = walks_to_competence(flags)
    return {"success_2_on": round(float(np.mean(flags[1:])), 6) if len(flags) > 1 else None,
            "walks_to_competence": competent,
            "steps_to_competence": None if competent is None else competent * budget.steps,
            "clicks_to_competence": None if competent is None else clicks[competent - 1],
            "clicks": clicks[-1]}


def run_method(seed: int, method: str, out: Path, budget: Budget,
               preference: str = PREFERENCES[0]) -> dict[str, Any]:
    """One seed of one method on one preference: every person, and the preference change;
    cached per method and preference, so that a change of one method's settings reruns
    that method alone."""
    first_preference = preference == PREFERENCES[0]
    folder = seed_dir(out, seed) / (method if first_preference else f"{preference}-{method}")
    key = {"protocol": "teachers", "budget": budget.to_json(), "seed": seed,
           "people": [asdict(p) for p in PEOPLE], "method": method,
           "settings": method_settings(method)}
    if not first_preference:  # one-peak's key stays as it was, and its stored runs valid
        key["preference"] = preference
    key = json.loads(json.dumps(key))  # as the stored key reads back: tuples are lists
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    start = cpu_seconds()
    folder.mkdir(parents=True, exist_ok=True)
    rows: dict[str, Any] = {}
    for setting in PEOPLE:
        plant = SocialPositioning(preference)
        teacher = person_for(setting, plant, 1000 + seed)
        rows[setting.name] = phase(controller(method, plant, setting, seed), plant, teacher,
                                   budget, seed)
    first = SocialPositioning(preference)
    ctrl = controller(method, first, CHANGE, seed)
    before = phase(ctrl, first, person_for(CHANGE, first, 1000 + seed), budget, seed)
    second = SocialPositioning(own_preference())
    if isinstance(ctrl, Learner):
        ctrl = ctrl.clone(plant=second)
    elif isinstance(ctrl, (Tamer, Coach)):
        ctrl.plant = second
    after = phase(ctrl, second, person_for(CHANGE, second, 3000 + seed), budget, seed + 500)
    metrics = {"rows": rows, "change": {"before": before, "after": after},
               "cpu_s": round(cpu_seconds() - start, 2)}
    store_seed(folder, key, metrics)
    return metrics


def run_seed(seed: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One seed: on each preference, every method with every person, and the preference
    change."""
    metrics: dict[str, Any] = {}
    cpu = 0.0
    for preference in PREFERENCES:
        per_method = {m: run_method(seed, m, out, budget, preference) for m in METHODS}
        metrics[preference] = {
            "rows": {s.name: {m: per_method[m]["rows"][s.name] for m in METHODS}
                     for s in PEOPLE},
            "change": {m: per_method[m]["change"] for m in METHODS}}
        cpu += sum(per_method[m]["cpu_s"] for m in METHODS)
    metrics["cpu_s"] = round(cpu, 2)
    write_json(seed_dir(out, seed) / "results.json", {"seed": seed, **metrics})
    return metrics


def _median_walks(values: list[int | None]) -> float | None:
    """The median with 'never' (``None``) counted as later than any walk; ``None`` when
    the median seed never got there."""
    never = float("inf")
    med = float(np.median([never if v is None else v for v in values]))
    return None if med == never else med


def summarise(runs: list[dict[str, Any]], *path: str) -> dict[str, Any]:
    """The per-seed figures of one cell of the table (at ``path`` in each seed's metrics),
    across seeds."""
    cells = []
    for r in runs:
        cell = r
        for step in path:
            cell = cell[step]
        cells.append(cell)
    return {
        "success_2_on": spread([c["success_2_on"] for c in cells]),
        "walks_to_competence_median": _median_walks([c["walks_to_competence"] for c in cells]),
        "competent_share": round(float(np.mean([c["walks_to_competence"] is not None
                                                for c in cells])), 6),
        "clicks_to_competence": spread([c["clicks_to_competence"] for c in cells]),
        "steps_to_competence": spread([c["steps_to_competence"] for c in cells]),
    }


def run(options: ReproduceOptions) -> dict[str, Any]:
    """Run ``teachers`` over the options' seeds; returns the summary."""
    clock = Clock()
    budget, per_seed = run_seeds(options, "teachers", run_seed, FULL, QUICK)
    table = {pref: {s.name: {m: summarise(per_seed, pref, "rows", s.name, m)
                             for m in METHODS} for s in PEOPLE} for pref in PREFERENCES}
    change = {pref: {m: {"before": summarise(per_seed, pref, "change", m, "before"),
                         "after": summarise(per_seed, pref, "change", m, "after")}
                     for m in METHODS} for pref in PREFERENCES}
    summary = {
        "budget": budget.to_json(),
        "seeds": options.seed_list,
        "preferences": list(PREFERENCES),
        "people": [asdict(p) for p in PEOPLE],
        "methods": list(METHODS),
        "table": table,
        "change": change,
        "timing": clock.stop(options.jobs),
        "headline": [f"teachers, {pref}: uwl with the target person: median success over "
                     f"walks 2-40 {cell['success_2_on']['median']}, median walks to "
                     f"competence {cell['walks_to_competence_median']}"
                     for pref, cell in ((p, table[p][CHANGE.name]["uwl"])
                                        for p in PREFERENCES)],
    }
    return summary


PROTOCOL_FUNCTIONS = {"teachers": run}
