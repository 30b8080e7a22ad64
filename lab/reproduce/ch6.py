"""The corridor protocols of Chapter 6: two peaks, one in each half of the map (6.1-6.4).

- ``ch6-corridor-a``: System A, 40 walks in the upper half, then 20 in the lower (6.1.2,
  Fig. 6-2 to 6-5).
- ``ch6-single-walk``: from the state after those 40 upper walks, one 400-step walk from
  [-700, -1300] mm with A, R and A-R from the identical state (6.3, Fig. 6-6 to 6-13). It
  reuses the state of a ``ch6-corridor-a`` run beside its output folder when one with the
  same variant, configuration and budget is there (:func:`corridor_state`), else it runs
  the 40 upper walks itself; the numbers are the same either way.
- ``ch6-corridor-ar``: the same corridor run with System A-R (6.4, Fig. 6-14 to 6-17).

Walks are indexed across the whole protocol: walks 1-40 are the upper half, 41-60 the
lower. Starts are random within the half (6.1.2: "no longer a need to restrict the
starting point"); the lower half's starts are drawn from ``seed + LOWER_SEED_OFFSET`` so
they are not the upper half's draws mirrored.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, replace
from functools import partial
from itertools import pairwise
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from lab.reproduce import ReproduceOptions
from lab.reproduce.common import (
    Clock,
    LabBudget,
    Variant,
    cached_seed,
    claim,
    cpu_seconds,
    cpu_timing,
    learner_config,
    rate,
    representative,
    run_seeds,
    seed_dir,
    spread,
    store_seed,
    walks_json,
    write_json,
)
from plants.preference import Region, load_preference
from plants.social import SocialPositioning
from uwl.analysis.integrate import ImpliedReward, implied_reward
from uwl.analysis.oscillation import walk_oscillation
from uwl.analysis.retention import retention_mse
from uwl.analysis.surface import state_grid
from uwl.cli.run import summary as walk_summary
from uwl.config import System
from uwl.learner import Learner
from uwl.measurements import Record
from uwl.teacher import RewardTeacher
from uwl.walk import Step, WalkResult, held_top, run_walk, run_walks, success_rate

UPPER, LOWER = "corridor", "corridor-lower"
LOWER_SEED_OFFSET = 10_000
"""The lower half's starts come from ``seed + LOWER_SEED_OFFSET``."""
SINGLE_START_MM = (-700.0, -1300.0)
"""The start of the single walk (6.3): near the lower peak, on the learnt path to the upper."""
NEAR_GOAL = 0.75
"""A failed walk that ends with at least this reward ended at a local minimum near the goal
(the thesis: "a reward value of 0.9 rather than 1")."""
LATE_WALKS = 10
"""The last upper walks whose oscillation at the peak is measured."""


@dataclass(frozen=True)
class Budget(LabBudget):
    """The protocol's size: ``walks`` upper walks, then ``lower_walks`` lower ones, every
    walk from a random start in its half (6.1.2: no slope starts)."""

    slope_starts: int = 0
    """No walk needs to start on the slope (6.1.2)."""
    lower_walks: int = 20
    """Walks in the lower half, after the upper ones."""
    grid: int = 60
    """Grid points per axis for the surfaces."""

    reported: ClassVar[tuple[tuple[str, str], ...]] = (
        ("upper_walks", "walks"), ("lower_walks", "lower_walks"), ("steps", "steps"),
        ("hold", "hold"), ("grid", "grid"))


FULL = Budget(walks=40, lower_walks=20, steps=400, hold=20, grid=60)
QUICK = Budget(walks=3, lower_walks=2, steps=30, hold=5, grid=12)


def whole_map_plant() -> SocialPositioning:
    """The corridor preference over the whole map (both halves), for figures and surfaces."""
    return SocialPositioning(load_preference(UPPER).with_region(Region(), name="corridor-both"))


def _corr(item: ImpliedReward) -> float | None:
    return None if not np.isfinite(item.correlation) else round(item.correlation, 6)


def _mse_list(v: np.ndarray) -> list[float]:
    return [float(f"{x:.4g}") for x in v]


def _upper_walks(seed: int, variant: Variant, budget: Budget, record: Record
                 ) -> tuple[Learner, list[WalkResult]]:
    upper = SocialPositioning(UPPER)
    learner = Learner(upper, learner_config(variant, "A"), seed=seed)
    return learner, _walks(learner, upper, budget.walks, budget, seed, 1, record)


def _walks(learner: Learner, plant: SocialPositioning, walks: int, budget: Budget, seed: int,
           first: int, record: Record) -> list[WalkResult]:
    return run_walks(learner, plant, RewardTeacher(plant.reward), replace(budget, walks=walks),
                     seed=seed, record=record, first_index=first)


# -- the corridor ---------------------------------------------------------------------------
def corridor_seed(seed: int, out: Path, budget: Budget, variant: Variant, system: System
                  ) -> dict[str, Any]:
    """One seed of a corridor run with ``system``: 40 upper walks, 20 lower; writes
    ``OUT/seed-S/``."""
    upper, lower = SocialPositioning(UPPER), SocialPositioning(LOWER)
    both = whole_map_plant()
    cfg = learner_config(variant, system)
    folder = seed_dir(out, seed)
    key = {"protocol": f"corridor-{system}", "variant": variant, "config": cfg.cache_key(),
           "budget": budget.to_json(), "seed": seed}
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    start = cpu_seconds()
    learner = Learner(upper, cfg, seed=seed)
    record = Record()
    first = _walks(learner, upper, budget.walks, budget, seed, 1, record)
    folder.mkdir(parents=True, exist_ok=True)
    learner.save(folder / f"learner-walk{budget.walks}.npz")
    before = learner.clone()
    grid = state_grid(both.state_low, both.state_high, budget.grid)
    mesh_y = grid.mesh()[1]
    implied_40 = implied_reward(learner, grid, both, region=mesh_y >= 0)
    second = _walks(learner, lower, budget.lower_walks, budget,
                    seed + LOWER_SEED_OFFSET, budget.walks + 1, record)
    implied_60_lower = implied_reward(learner, grid, both, region=mesh_y <= 0)
    implied_60 = implied_reward(learner, grid, both)
    lo, hi = upper.bounds()
    retention = retention_mse(before, learner, lo, hi, points=budget.grid // 2)
    late = [r for r in first if r.index > budget.walks - LATE_WALKS and r.success]
    oscillation = [walk_oscillation(record, r.index, upper.control_limit, budget.hold)
                   for r in late]
    near = [r for r in second if not r.success and r.final_reward >= NEAR_GOAL]
    results = first + second
    metrics: dict[str, Any] = {
        "upper_success_rate_from_walk_2": round(success_rate(first, 2), 6),
        "lower_successes": sum(r.success for r in second),
        "lower_walks": len(second),
        "lower_near_goal_failures": len(near),
        "first_lower_walk_success": second[0].success,
        "lower_recovered_after_failure": rate([b.success for a, b in pairwise(second)
                                               if not a.success]),
        "oscillation_at_peak_upper": (round(float(np.median(oscillation)), 6) if oscillation
                                      else None),
        "retention_mse": _mse_list(retention),
        "correlation_upper_after_upper": _corr(implied_40),
        "correlation_lower_after_lower": _corr(implied_60_lower),
        "correlation_map_after_lower": _corr(implied_60),
        "success": [r.success for r in results],
    }
    report = {
        "preference": UPPER,
        "system": cfg.system,
        "variant": variant,
        "seed": seed,
        "protocol": {"walks": len(results), "steps": budget.steps, "slope_starts": 0,
                     "hold": budget.hold,
                     "phases": [{"name": "upper", "preference": UPPER,
                                 "walks": [1, budget.walks]},
                                {"name": "lower", "preference": LOWER,
                                 "walks": [budget.walks + 1, len(results)],
                                 "start_seed": seed + LOWER_SEED_OFFSET}]},
        "config": cfg.cache_key(),
        "walks": walks_json(first, "upper") + walks_json(second, "lower"),
        "summary": walk_summary(results),
        "measurements": {k: v for k, v in metrics.items() if k != "success"},
    }
    write_json(folder / "results.json", report)
    record.save_npz(folder / "record.npz")
    learner.save(folder / "learner.npz")
    metrics["cpu_s"] = round(cpu_seconds() - start, 2)
    store_seed(folder, key, metrics)
    return metrics


def _corridor_figures(out: Path, seed: int, budget: Budget, system: System,
                      seeds_success: list[list[bool]]) -> list[str]:
    from lab.reproduce import drawing
    from uwl.analysis import figures as fig

    both = whole_map_plant()
    folder = seed_dir(out, seed)
    figs = out / "figures"
    record = Record.load_npz(folder / "record.npz")
    at_40 = Learner.load(folder / f"learner-walk{budget.walks}.npz", both, any_reward=True)
    final = Learner.load(folder / "learner.npz", both, any_reward=True)
    grid = state_grid(both.state_low, both.state_high, budget.grid)
    n = budget.walks
    total = n + budget.lower_walks
    shown = sorted({w for w in (1, 2, 10, n, n + 1, n + 2, n + 10, total) if 1 <= w <= total})
    labels = ("x (mm)", "y (mm)")
    tag = "a" if system == "A" else "ar"
    nums = ("6-2", "6-3", "6-4", "6-5") if system == "A" else ("6-14", "6-16", "6-17", "6-15")
    written = [
        fig.plot_walks(record, both, figs / f"fig{nums[0]}-walks-{tag}.png", shown,
                       labels=labels),
        fig.plot_output_surface(at_40, figs / f"fig{nums[1]}-output-after-{n}-{tag}.png",
                                plant=both, labels=labels),
        fig.plot_output_surface(final, figs / f"fig{nums[1]}-output-after-{total}-{tag}.png",
                                plant=both, labels=labels),
        drawing.plot_implied_reward(
            [implied_reward(at_40, grid, both), implied_reward(final, grid, both)],
            [f"after {n} walks", f"after {total} walks"],
            figs / f"fig{nums[2]}-integrated-output-{tag}.png"),
        fig.plot_measurements(record, figs / f"fig{nums[3]}-measurements-{tag}.png",
                              walks=range(max(1, n - 1), total + 1), unit=both.control_unit),
        drawing.plot_success_by_walk(seeds_success, figs / f"success-by-walk-{tag}.png",
                                     phases=[(1, "upper half"), (n + 1, "lower half")],
                                     title=f"corridor, System {system}: "
                                     f"{len(seeds_success)} seeds"),
    ]
    return [str(p.relative_to(out)) for p in written]


def run_corridor(options: ReproduceOptions, system: System, variant: Variant = "thesis"
                 ) -> dict[str, Any]:
    """Run a corridor protocol with ``system`` over the options' seeds; returns the summary."""
    clock = Clock()
    name = "ch6-corridor-a" if system == "A" else "ch6-corridor-ar"
    budget, per_seed = run_seeds(options, name, corridor_seed, FULL, QUICK, variant=variant,
                                 system=system)
    seeds = options.seed_list
    names = ("upper_success_rate_from_walk_2", "lower_successes", "lower_near_goal_failures",
             "lower_recovered_after_failure", "oscillation_at_peak_upper",
             "correlation_upper_after_upper", "correlation_lower_after_lower",
             "correlation_map_after_lower")
    metrics = {k: spread([m[k] for m in per_seed]) for k in names}
    metrics["retention_mse_x"] = spread([m["retention_mse"][0] for m in per_seed])
    metrics["retention_mse_y"] = spread([m["retention_mse"][1] for m in per_seed])
    metrics["first_lower_walk_success_rate"] = {"rate": rate(
        [m["first_lower_walk_success"] for m in per_seed])}
    chosen = representative(seeds, [m["lower_successes"] for m in per_seed])
    figures = (_corridor_figures(options.out, chosen, budget, system,
                                 [m["success"] for m in per_seed]) if options.figures else [])
    lower = metrics["lower_successes"]
    label = "A-R" if system == "AR" else "A"
    claims: list[dict[str, Any]] = []
    if system == "AR":
        claims.append(claim(
            "A-R succeeds on the lower walks", "only two of the 20 lower walks end at a "
            "local minimum near the goal (at least 18 of 20 succeed)", lower,
            lower["median"] is not None and lower["median"] >= 0.9 * budget.lower_walks,
            unit="lower walks that succeed"))
        osc = metrics["oscillation_at_peak_upper"]
        claims.append(claim("oscillation after 40 walks", "about 1% of the output range",
                             osc, osc["median"] is not None and osc["median"] <= 0.015,
                             unit="share of K"))
    else:
        fails = spread([budget.lower_walks - m["lower_successes"] for m in per_seed])
        # "not reached": A stays below the 18 of 20 that A-R's claim asks for
        reached = budget.lower_walks - math.ceil(0.9 * budget.lower_walks)
        claims.append(claim(
            "A fails in the lower half", "the first lower walks fail; later ones stick at a "
            "local minimum near the lower peak; the desired performance (A-R's 18 of 20) is "
            "not reached (more than 2 of 20 fail)",
            fails, fails["median"] is not None and fails["median"] > reached,
            unit="lower walks that fail"))
    upper = metrics["upper_success_rate_from_walk_2"]
    claims.insert(0, claim(
        "the upper half is learnt", "after a failed first walk, the further upper walks "
        "succeed (median >= 0.9 over walks 2-40)", upper,
        upper["median"] is not None and upper["median"] >= 0.9,
        unit="upper walks 2-40 that succeed"))
    return {
        "variant": variant,
        "system": system,
        "config": learner_config(variant, system).cache_key(),
        "budget": budget.to_json(),
        "lower_seed_offset": LOWER_SEED_OFFSET,
        "near_goal_reward": NEAR_GOAL,
        "metrics": metrics,
        "claims": claims,
        "per_seed": [{"seed": s, **{k: v for k, v in m.items() if k != "success"}}
                     for s, m in zip(seeds, per_seed, strict=True)],
        "success_by_walk": [[int(v) for v in m["success"]] for m in per_seed],
        "representative_seed": chosen,
        "timing": {**clock.stop(options.jobs), **cpu_timing(per_seed)},
        "figures": figures,
        "headline": [
            f"corridor, System {label} ({variant}): upper walks 2-{budget.walks} "
            f"succeed at median {upper['median']}; lower walks that succeed: median "
            f"{lower['median']} of {budget.lower_walks} (IQR {lower['q25']}-{lower['q75']})",
            f"retention MSE (upper half, after the lower walks against before): median "
            f"[{metrics['retention_mse_x']['median']}, {metrics['retention_mse_y']['median']}]",
        ],
    }


# -- the single walk --------------------------------------------------------------------------
def with_system(learner: Learner, system: System, plant: SocialPositioning) -> Learner:
    """A copy of ``learner`` in the identical state (weights, memory, RNGs) that learns as
    ``system``, on ``plant``."""
    return learner.clone(config=replace(learner.config, system=system), plant=plant)


def training_mse(learner: Learner) -> np.ndarray:
    """The training set's mean squared error per axis network, in units of K (5-8 over m)."""
    centres, targets = learner.memory.patterns()
    if not len(centres):
        return np.zeros(learner.plant.m)
    diff = (learner.output(centres) - targets) / learner.plant.control_limit
    return np.asarray(np.mean(diff * diff, axis=0), dtype=np.float64)


def single_walk(learner: Learner, plant: SocialPositioning, steps: int, index: int,
                record: Record) -> dict[str, np.ndarray]:
    """One walk from :data:`SINGLE_START_MM`, recording outputs, reward, training MSE and
    which moves were probes."""
    ys, rewards, mses, probes = [], [], [], []

    def trace(step: Step) -> None:
        ys.append(step.y / plant.control_limit)
        rewards.append(step.reward)
        mses.append(training_mse(learner))
        probes.append(bool(getattr(step.measured, "probe", False)))

    run_walk(learner, plant, RewardTeacher(plant.reward), np.asarray(SINGLE_START_MM), steps,
             index, hold=1, record=record, on_step=trace)
    return {"y": np.array(ys), "reward": np.array(rewards), "mse": np.array(mses),
            "probe": np.array(probes, dtype=bool)}


def walk_events(reward: np.ndarray, top: float, hold: int,
                probe: np.ndarray | None = None) -> dict[str, Any]:
    """Entries into and exits from the top step, whether the walk stopped there (held it for
    the last ``hold`` steps), the step from which it stayed, the step it first reached the
    top and, given which moves were probes, the step from which only probes left it (all
    1-based), and whether it held the top for its last ``hold`` steps but for probes."""
    at = np.asarray(reward) >= top
    entries = int(at[0]) + int(np.sum(~at[:-1] & at[1:]))
    leaving = np.flatnonzero(at[:-1] & ~at[1:]) + 1  # the moves that left the top
    stopped = held_top(reward, top, hold)
    stop_step = field_stop_step = held_from = None
    if stopped:
        outside = np.flatnonzero(~at)
        stop_step = int(outside[-1] + 2) if len(outside) else 1
    if probe is not None and len(at) and at[-1]:
        # a probe leaves a top on purpose and is brought back: the field held it from the
        # first return after the field's own last exit
        by_field = [i for i in leaving if not probe[i]]
        last = int(by_field[-1]) if by_field else 0
        held_from = last + int(np.argmax(at[last:])) + 1
        field_stop_step = held_from if stopped else None
    first = int(np.argmax(at)) + 1 if at.any() else None
    events = {"entries": entries, "exits": len(leaving), "stopped": stopped,
              "stop_step": stop_step, "first_entry_step": first,
              "field_stop_step": field_stop_step}
    if probe is not None:
        # the field held the top through the last hold steps, whatever probes did
        events["stopped_but_probes"] = held_from is not None and \
            held_from <= len(at) - hold + 1
    return events


SYSTEMS: tuple[System, ...] = ("A", "R", "AR")
THESIS_RETENTION_A = (1.35e-5, 4.9e-4)
"""System A's retention MSE vector after the single walk, as the thesis reports it (6.3.1)."""


def corridor_state(corridor_out: Path, seed: int, budget: Budget, variant: Variant
                   ) -> tuple[Learner, list[WalkResult]] | None:
    """The learner and upper walks of a ``ch6-corridor-a`` seed after its upper walks, if
    that run lies in ``corridor_out`` with the same variant, configuration and budget.

    The single walk starts from exactly this state (6.3: "the system from Section 6.1
    after its 40th walk"); reusing it saves running those walks twice, and gives the same
    numbers as running them, since both are the same seeded computation.
    """
    folder = seed_dir(corridor_out, seed)
    checkpoint = folder / f"learner-walk{budget.walks}.npz"
    try:
        report = json.loads((folder / "results.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None
    protocol = report.get("protocol", {})
    phases = protocol.get("phases", [{}])
    if (report.get("variant") != variant or report.get("seed") != seed
            or report.get("config") != learner_config(variant, "A").cache_key()
            or protocol.get("steps") != budget.steps or protocol.get("hold") != budget.hold
            or phases[0].get("walks") != [1, budget.walks] or not checkpoint.is_file()):
        return None
    walks = [w for w in report["walks"] if w["index"] <= budget.walks]
    # results.json holds no regret: it is not measured here, and NaN says so
    first = [WalkResult(w["index"], tuple(w["start_mm"]), tuple(w["end_mm"]), w["success"],
                        w["steps_to_top"], w["final_reward"], w["hit_wall"], budget.steps,
                        math.nan) for w in walks]
    return Learner.load(checkpoint, SocialPositioning(UPPER), any_reward=True), first


def single_walk_seed(seed: int, out: Path, budget: Budget, variant: Variant
                     ) -> dict[str, Any]:
    """One seed: 40 upper walks with System A, then the single walk with A, R and A-R from
    the identical state; writes ``OUT/seed-S/``."""
    upper, lower = SocialPositioning(UPPER), SocialPositioning(LOWER)
    folder = seed_dir(out, seed)
    key = {"protocol": "single-walk", "variant": variant,
           "config": learner_config(variant, "A").cache_key(), "budget": budget.to_json(),
           "seed": seed}
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    start = cpu_seconds()
    reused = corridor_state(out.parent / "ch6-corridor-a", seed, budget, variant)
    if reused is None:
        learner, first = _upper_walks(seed, variant, budget, Record())
    else:
        learner, first = reused
    folder = seed_dir(out, seed)
    folder.mkdir(parents=True, exist_ok=True)
    learner.save(folder / f"learner-walk{budget.walks}.npz")
    lo, hi = upper.bounds()
    per_system: dict[str, Any] = {}
    traces: dict[str, dict[str, np.ndarray]] = {}
    for i, system in enumerate(SYSTEMS):
        walker = with_system(learner, system, lower)
        walk_record = Record()
        trace = single_walk(walker, lower, budget.steps, budget.walks + 1 + i,
                            walk_record)
        traces[system] = trace
        events = walk_events(trace["reward"], lower.reward_top, budget.hold, trace["probe"])
        first_in = None if events["first_entry_step"] is None else \
            events["first_entry_step"] - 1
        per_system[system] = {
            **events,
            "final_reward": round(float(trace["reward"][-1]), 6),
            "retention_mse": _mse_list(retention_mse(learner, walker, lo, hi,
                                                     points=budget.grid // 2)),
            "mse_start": _mse_list(trace["mse"][0]),
            "mse_end": _mse_list(trace["mse"][-1]),
            "mse_rose_after_first_entry": (None if first_in is None else
                                           bool(np.all(trace["mse"][-1] >
                                                       trace["mse"][first_in]))),
        }
        walk_record.save_npz(folder / f"record-single-{system}.npz")
        walker.save(folder / f"learner-single-{system}.npz")
    flat: dict[str, Any] = {f"{s}_{k}": v for s, t in traces.items() for k, v in t.items()}
    np.savez_compressed(folder / "single-walk-traces.npz", **flat)
    cfg = learner_config(variant, "A")
    report = {
        "preference": UPPER,
        "system": cfg.system,
        "variant": variant,
        "seed": seed,
        "protocol": {"walks": len(first), "steps": budget.steps, "slope_starts": 0,
                     "hold": budget.hold,
                     "single_walk": {"preference": LOWER, "start_mm": list(SINGLE_START_MM),
                                     "steps": budget.steps, "systems": list(SYSTEMS),
                                     "walk_index": {s: budget.walks + 1 + i
                                                    for i, s in enumerate(SYSTEMS)}}},
        "config": cfg.cache_key(),
        "walks": walks_json(first, "upper"),
        "summary": walk_summary(first),
        "upper_walks_from": "ch6-corridor-a" if reused is not None else "this run",
        "single_walk": per_system,
    }
    write_json(folder / "results.json", report)
    metrics = {"upper_success_rate_from_walk_2": round(success_rate(first, 2), 6),
               **per_system, "cpu_s": round(cpu_seconds() - start, 2)}
    store_seed(folder, key, metrics)
    return metrics


def _single_figures(out: Path, seed: int, budget: Budget) -> list[str]:
    from lab.reproduce import drawing
    from uwl.analysis import figures as fig

    both = whole_map_plant()
    folder = seed_dir(out, seed)
    figs = out / "figures"
    with np.load(folder / "single-walk-traces.npz") as data:
        traces: dict[str, dict[str, np.ndarray]] = {
            s: {k: np.asarray(data[f"{s}_{k}"], dtype=np.float64)
                for k in ("y", "reward", "mse")} for s in SYSTEMS}
        for s in SYSTEMS:  # traces stored before probes were recorded have none
            if f"{s}_probe" in data:
                traces[s]["probe"] = np.asarray(data[f"{s}_probe"], dtype=bool)
    numbers = {"A": ("6-6", "6-7"), "R": ("6-8", "6-9"), "AR": ("6-11", "6-12")}
    labels = ("x (mm)", "y (mm)")
    written = [drawing.plot_walk_comparison(
        traces, figs / "fig6-13-comparison.png",
        title=f"one walk from {list(SINGLE_START_MM)} mm, seed {seed}")]
    written.append(fig.plot_output_surface(
        Learner.load(folder / f"learner-walk{budget.walks}.npz", both, any_reward=True),
        figs / "fig6-3a-output-before.png", plant=both, labels=labels))
    for system in SYSTEMS:
        rec = Record.load_npz(folder / f"record-single-{system}.npz")
        walk_no, surface_no = numbers[system]
        written.append(fig.plot_walks(rec, both, figs / f"fig{walk_no}-walk-{system}.png",
                                      labels=labels))
        written.append(fig.plot_output_surface(
            Learner.load(folder / f"learner-single-{system}.npz", both, any_reward=True),
            figs / f"fig{surface_no}-output-after-{system}.png", plant=both, labels=labels))
    return [str(p.relative_to(out)) for p in written]


def run_single_walk(options: ReproduceOptions, variant: Variant = "thesis") -> dict[str, Any]:
    """Run ``ch6-single-walk`` over the options' seeds; returns the summary."""
    clock = Clock()
    budget, per_seed = run_seeds(options, "ch6-single-walk", single_walk_seed, FULL, QUICK,
                                 variant=variant)
    seeds = options.seed_list
    systems: dict[str, Any] = {}
    for s in SYSTEMS:
        rows = [m[s] for m in per_seed]
        systems[s] = {
            "stopped_rate": rate([r["stopped"] for r in rows]),
            "stopped_but_probes_rate": rate([r["stopped_but_probes"] for r in rows
                                             if "stopped_but_probes" in r]),
            "enters_and_leaves_rate": rate([r["entries"] >= 2 and r["exits"] >= 2
                                            for r in rows]),
            "entries": spread([r["entries"] for r in rows]),
            "stop_step": spread([r["stop_step"] for r in rows]),
            # absent from a seed stored before they were measured
            "first_entry_step": spread([r.get("first_entry_step") for r in rows]),
            "field_stop_step": spread([r.get("field_stop_step") for r in rows]),
            "retention_mse_x": spread([r["retention_mse"][0] for r in rows]),
            "retention_mse_y": spread([r["retention_mse"][1] for r in rows]),
            "mse_rose_after_first_entry_rate": rate([bool(r["mse_rose_after_first_entry"])
                                                     for r in rows
                                                     if r["mse_rose_after_first_entry"]
                                                     is not None]),
        }
    ratios: dict[str, Any] = {}
    for s in ("R", "AR"):
        for axis, name in ((0, "x"), (1, "y")):
            ratios[f"{s}_over_A_{name}"] = spread([
                m[s]["retention_mse"][axis] / m["A"]["retention_mse"][axis]
                if m["A"]["retention_mse"][axis] > 0 else None for m in per_seed])
    chosen = representative(seeds, [m["AR"]["stop_step"] if m["AR"]["stopped"]
                                    else budget.steps + 1 for m in per_seed])
    figures = _single_figures(options.out, chosen, budget) if options.figures else []
    a, r, ar = systems["A"], systems["R"], systems["AR"]
    r_ratio = [ratios["R_over_A_x"]["median"], ratios["R_over_A_y"]["median"]]
    ar_ratio = [ratios["AR_over_A_x"]["median"], ratios["AR_over_A_y"]["median"]]
    claims = [
        claim("A fails to stop at the lower peak", "System A fails the walk",
               {"rate": None if a["stopped_rate"] is None else round(1 - a["stopped_rate"], 6)},
               a["stopped_rate"] is not None and a["stopped_rate"] <= 0.5,
               unit="share of seeds where A does not stop"),
        claim("R enters and leaves the lower peak", "System R goes in and out of the lower "
               "peak many times and its MSE keeps rising",
               {"rate": r["enters_and_leaves_rate"]},
               r["enters_and_leaves_rate"] is not None and r["enters_and_leaves_rate"] >= 0.5,
               unit="share of seeds, >= 2 entries and >= 2 exits"),
        claim("A-R stops at the lower peak", "System A-R stabilises at the lower peak by "
               "about step 270", {"rate": ar["stopped_rate"], "stop_step": ar["stop_step"]},
               ar["stopped_rate"] is not None and ar["stopped_rate"] >= 0.5,
               unit="share of seeds where A-R stops"),
        claim("A keeps the upper peak", "A's retention MSE is [1.35e-5, 4.9e-4] (read here "
              "as within 10x of it, per axis)",
              {"x": a["retention_mse_x"], "y": a["retention_mse_y"]},
              all(m["median"] is not None and m["median"] <= 10 * bound for m, bound in
                  ((a["retention_mse_x"], THESIS_RETENTION_A[0]),
                   (a["retention_mse_y"], THESIS_RETENTION_A[1]))),
              unit="A's retention MSE per axis"),
        claim("A-R keeps the upper peak", "A-R's retention MSE equals A's (within 2x)",
               {"ratio_median": ar_ratio},
               all(v is not None and v <= 2.0 for v in ar_ratio),
               unit="A-R's retention MSE over A's, per axis"),
        claim("R corrupts the upper peak", "R's retention MSE is about ten times A's "
               "(at least 5x)", {"ratio_median": r_ratio},
               all(v is not None and v >= 5.0 for v in r_ratio),
               unit="R's retention MSE over A's, per axis"),
    ]
    return {
        "variant": variant,
        "config": learner_config(variant, "A").cache_key(),
        "budget": budget.to_json(),
        "start_mm": list(SINGLE_START_MM),
        "metrics": {"upper_success_rate_from_walk_2": spread(
            [m["upper_success_rate_from_walk_2"] for m in per_seed]), "systems": systems,
            "retention_ratios": ratios},
        "claims": claims,
        "per_seed": [{"seed": s, **m} for s, m in zip(seeds, per_seed, strict=True)],
        "representative_seed": chosen,
        "timing": {**clock.stop(options.jobs), **cpu_timing(per_seed)},
        "figures": figures,
        "headline": [
            f"single walk ({variant}): stops at the lower peak A {a['stopped_rate']}, "
            f"R {r['stopped_rate']}, A-R {ar['stopped_rate']} of seeds; R enters and leaves "
            f"{r['enters_and_leaves_rate']}; A-R stops by step {ar['stop_step']['median']} "
            f"(median)",
            f"retention MSE over A's (median): R {r_ratio}, A-R {ar_ratio}",
            f"first at the lower top by step (median) A {a['first_entry_step']['median']}, "
            f"R {r['first_entry_step']['median']}, A-R {ar['first_entry_step']['median']}; "
            f"left only by probes from step (median) A {a['field_stop_step']['median']}, "
            f"A-R {ar['field_stop_step']['median']}",
        ],
    }


PROTOCOL_FUNCTIONS = {
    "ch6-corridor-a": partial(run_corridor, system="A"),
    "ch6-single-walk": run_single_walk,
    "ch6-corridor-ar": partial(run_corridor, system="AR"),
}
