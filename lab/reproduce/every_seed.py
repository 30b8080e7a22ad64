"""``uwl reproduce every-seed``: uwl's default learner on every seed and preference.

A user runs one seed on their own preference, so the bad seeds are what they meet. This
protocol measures uwl's default, :class:`uwl.config.LearnerConfig`, per seed, never as a
median alone, on the social positioning plant:

- ``one-peak``: 40 walks of 400 steps, the first 3 from the reward slope (5.4.1), with
  System A-R, System A, and System A-R on the same plant without its inverse model
  (``has_inverse = False``: rule 8-6 and the reverse-move rule 8-7 only); the oracle
  (:class:`uwl.baselines.Oracle`) walks the same starts;
- the corridor's upper half (``corridor``, y >= 0) and its lower half
  (``corridor-lower``): the same walks with A-R, A and the oracle;
- random single-peak preferences, drawn by :func:`plants.preference.random_single_peak`
  from ``preference_seed``, one learner seed each;
- the thesis's single walk to the lower peak (``ch6-single-walk``) on the same seeds, with
  A, R and A-R from the identical state after 40 upper walks.

Per run: success over walks 2-40, the walk after which 9 of the next 10 succeed
(competence), and the regret of walks 6-40 against the oracle's on the same starts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from lab.compare.runs import as_walks
from lab.reproduce import ReproduceOptions
from lab.reproduce.common import (
    Clock,
    LabBudget,
    cached_seed,
    cpu_seconds,
    map_with_progress,
    seed_dir,
    spread,
    store_seed,
)
from plants.preference import Preference, load_preference, random_single_peak
from plants.social import SocialPositioning
from uwl.analysis.competence import regret_over, walks_to_competence
from uwl.baselines.oracle import Oracle
from uwl.config import LearnerConfig
from uwl.controller import Controller
from uwl.learner import Learner
from uwl.teacher import RewardTeacher
from uwl.walk import run_walks, success_rate

REGRET_FROM = 6
"""Regret counts from walk 6: "within 2x of the oracle's after walk 5"."""
TARGETS = {"regret_ratio": 2.0, "worst_regret_ratio": 4.0, "competent_by": 5,
           "preferences_median": 0.95, "preferences_p10": 0.85, "no_h_median": 0.9,
           "single_walk_stops": 0.9, "single_walk_step": 300}
"""The targets the page checks, set before the runs."""
RUNS = ("one-peak/AR", "one-peak/A", "one-peak/AR-no-h", "corridor/AR", "corridor/A",
        "corridor-lower/AR", "corridor-lower/A")
"""The learner runs of each seed: preference / system."""
PREFERENCES = tuple(dict.fromkeys(run.split("/")[0] for run in RUNS))
"""The built-in preferences the runs learn, each walked by the oracle too."""


class WithoutInverse(SocialPositioning):
    """The social positioning plant as a plant without an inverse model ``h``."""

    has_inverse = False


@dataclass(frozen=True)
class Budget(LabBudget):
    """The walks of every run, and how many random preferences."""

    preferences: int = 50
    """Random single-peak preferences, one learner seed each."""
    preference_seed: int = 8675309
    """The seed the preferences are drawn from; never used to choose anything."""

    reported: ClassVar[tuple[tuple[str, str], ...]] = (
        ("walks", "walks"), ("steps", "steps"), ("hold", "hold"),
        ("slope_starts", "slope_starts"), ("preferences", "preferences"),
        ("preference_seed", "preference_seed"))


FULL = Budget(walks=40, steps=400, hold=20, slope_starts=3)
QUICK = Budget(walks=12, steps=40, hold=5, slope_starts=3, preferences=2)


def _walks(controller: Controller, plant: SocialPositioning, budget: Budget, seed: int
           ) -> dict[str, Any]:
    results = run_walks(controller, plant, RewardTeacher(plant.reward), budget, seed=seed)
    walks = as_walks(results)
    last = len(walks)
    return {"success": [bool(w.success) for w in walks],
            "regret": [round(w.regret, 6) for w in walks],
            "success_2_on": round(success_rate(results, 2), 6),
            "competent_after": walks_to_competence([w.success for w in walks]),
            "regret_after": regret_over(walks, min(REGRET_FROM, last), last)}


def _learner_run(plant: SocialPositioning, system: str, budget: Budget, seed: int
                 ) -> dict[str, Any]:
    learner = Learner(plant, LearnerConfig(system=system), seed=seed)  # type: ignore[arg-type]
    return _walks(learner, plant, budget, seed)


def _plant(name: str, inverse: bool = True) -> SocialPositioning:
    pref = load_preference(name)
    return SocialPositioning(pref) if inverse else WithoutInverse(pref)


def run_seed(seed: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One seed: every run of :data:`RUNS` and the oracles."""
    folder = seed_dir(out, seed)
    key = {"protocol": "every-seed", "config": LearnerConfig().cache_key(),
           "budget": budget.to_json(), "seed": seed, "runs": list(RUNS)}
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    start = cpu_seconds()
    metrics: dict[str, Any] = {}
    for pref in PREFERENCES:
        metrics[f"{pref}/oracle"] = _walks(Oracle(_plant(pref)), _plant(pref), budget, seed)
    for run in RUNS:
        pref, system = run.split("/")
        plant = _plant(pref, inverse=not system.endswith("no-h"))
        metrics[run] = _learner_run(plant, system.removesuffix("-no-h"), budget, seed)
    metrics["cpu_s"] = round(cpu_seconds() - start, 2)
    folder.mkdir(parents=True, exist_ok=True)
    store_seed(folder, key, metrics)
    return metrics


def preference(index: int, budget: Budget) -> Preference:
    """The random preference ``index`` of the budget's draw.

    Parameters
    ----------
    index
        Its place in the draw, from 0.
    budget
        Holds the draw's seed.

    Returns
    -------
    Preference
        The same preference for the same index and seed.
    """
    rng = np.random.default_rng([budget.preference_seed, index])
    return random_single_peak(rng, name=f"random-{index:02d}")


def run_preference(index: int, out: Path, budget: Budget) -> dict[str, Any]:
    """One random preference, learnt with System A-R and the learner seed ``index``."""
    pref = preference(index, budget)
    folder = out / "preferences" / f"random-{index:02d}"
    key = {"protocol": "every-seed/preference",
           "config": LearnerConfig().cache_key(),
           "budget": budget.to_json(), "index": index}
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    plant = SocialPositioning(pref)
    peak = pref.peaks[0]
    metrics = {"peak": {"center_mm": list(peak.center), "radius_mm": list(peak.radius),
                        "angle_deg": peak.angle_deg, "plateau": peak.plateau,
                        "steps": pref.steps},
               "AR": _learner_run(plant, "AR", budget, index),
               "oracle": _walks(Oracle(plant), plant, budget, index)}
    folder.mkdir(parents=True, exist_ok=True)
    store_seed(folder, key, metrics)
    return metrics


def _task(task: int, out: Path, budget: Budget, seeds: tuple[int, ...]) -> dict[str, Any]:
    # one pool for both kinds of work: the seeds first, then the preferences
    if task < len(seeds):
        return run_seed(seeds[task], out, budget)
    return run_preference(task - len(seeds), out, budget)


def _ratio(runs: list[dict[str, Any]], oracles: list[dict[str, Any]]) -> dict[str, Any]:
    ours = [r["regret_after"] for r in runs]
    base = [o["regret_after"] for o in oracles]
    per = [a / b if b > 0 else None for a, b in zip(ours, base, strict=True)]
    worst = max((p for p in per if p is not None), default=None)
    return {"ratio": round(sum(ours) / sum(base), 4) if sum(base) > 0 else None,
            "per_seed": [None if p is None else round(p, 4) for p in per],
            "worst": None if worst is None else round(worst, 4)}


def summarise_runs(runs: list[dict[str, Any]], by: int = 5) -> dict[str, Any]:
    """Success, competence and its spread over a list of runs.

    Parameters
    ----------
    runs
        Runs as :func:`run_seed` stores them.
    by
        Competence by this walk counts as early.

    Returns
    -------
    dict
        Per-run success over walks 2-40 and competence, their spread, the 10th
        percentile of success and how many runs were competent by walk ``by``.
    """
    rates = [r["success_2_on"] for r in runs]
    competent = [r["competent_after"] for r in runs]
    return {"success_2_on": rates, "success": spread(rates),
            "success_p10": round(float(np.percentile(rates, 10)), 6),
            "below_0_6": int(sum(v < 0.6 for v in rates)),
            "competent_after": competent,
            "competent_by": int(sum(c is not None and c <= by for c in competent)),
            "runs": len(runs)}


def single_walk(options: ReproduceOptions) -> dict[str, Any]:
    """``ch6-single-walk`` with uwl's default learner on the options' seeds, into
    ``OUT/ch6-single-walk``.

    Parameters
    ----------
    options
        The every-seed run's options.

    Returns
    -------
    dict
        The protocol's metrics, claims, timing, its figures (paths under
        ``OUT/ch6-single-walk``) and the seed they show.
    """
    from lab.reproduce.ch6 import run_single_walk

    walk = run_single_walk(replace(options, out=options.out / "ch6-single-walk"),
                           variant="uwl")
    return {key: walk[key] for key in ("metrics", "claims", "timing", "figures",
                                       "representative_seed")}


def run(options: ReproduceOptions) -> dict[str, Any]:
    """Run ``every-seed`` over the options' seeds; returns the summary."""
    clock = Clock()
    budget = QUICK if options.quick else FULL
    seeds = tuple(options.seed_list)
    tasks = list(range(len(seeds) + budget.preferences))
    fn = partial(_task, out=options.out, budget=budget, seeds=seeds)
    done = map_with_progress(fn, tasks, options.jobs, "every-seed", options.show_progress)
    per_seed, per_pref = done[:len(seeds)], done[len(seeds):]
    table: dict[str, Any] = {}
    for name in RUNS:
        runs = [m[name] for m in per_seed]
        entry = summarise_runs(runs)
        pref = name.split("/")[0]
        entry["regret"] = _ratio(runs, [m[f"{pref}/oracle"] for m in per_seed])
        table[name] = entry
    prefs = summarise_runs([p["AR"] for p in per_pref])
    prefs["regret"] = _ratio([p["AR"] for p in per_pref], [p["oracle"] for p in per_pref])
    prefs["peaks"] = [p["peak"] for p in per_pref]
    ar, pr = table["one-peak/AR"], prefs
    walk = single_walk(options)
    return {
        "budget": budget.to_json(),
        "seeds": list(seeds),
        "config": LearnerConfig().cache_key(),
        "targets": TARGETS,
        "table": table,
        "preferences": prefs,
        "single_walk": walk,
        "timing": {**clock.stop(options.jobs),
                   "cpu_s": round(sum(m["cpu_s"] for m in per_seed), 1),
                   "single_walk_cpu_s": walk["timing"]["cpu_s"]},
        "headline": [
            f"every-seed: one-peak A-R lowest success over walks 2-40 "
            f"{min(ar['success_2_on'])}, regret after walk 5 {ar['regret']['ratio']}x the "
            f"oracle's (worst seed {ar['regret']['worst']}x); random preferences median "
            f"{pr['success']['median']}, 10th percentile {pr['success_p10']}"],
    }


PROTOCOL_FUNCTIONS = {"every-seed": run}
