"""``uwl reproduce ch5-one-peak``: System A on the one-peak preference (5.4, Fig. 5-2 to 5-7).

Protocol (5.4.1): 40 walks of 400 steps on the one-peak preference, the first 3 from the
reward slope and the rest from anywhere, the weights never reset. Measured per seed:

- the success rate over walks 2 to 40 (the thesis: every walk from walk 2 on succeeds);
- the success rate of the random-start walks that start on the flat area (generalisation);
- the oscillation at the peak, half the output's peak-to-peak swing over the last 20 steps of
  the successful walks among the last 10, as a share of K (the thesis: under 1%);
- the adaptive MSE per axis network over the last walk (the thesis: about 1e-3 for Y,
  under 1e-4 for X);
- the correlation of the integrated output surface with the reward over the slope, after
  30 walks (Fig. 5-4) and at the end.
"""

from __future__ import annotations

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
from plants.social import SocialPositioning
from uwl.analysis.integrate import ImpliedReward, implied_reward
from uwl.analysis.oscillation import walk_oscillation
from uwl.analysis.surface import state_grid
from uwl.cli.run import summary as walk_summary
from uwl.learner import Learner
from uwl.measurements import Record
from uwl.teacher import RewardTeacher
from uwl.walk import WalkResult, run_walks, success_rate

PREFERENCE = "one-peak"
SURFACE_WALK = 30
"""The walk after which the thesis drew the output surface and its integral (Fig. 5-3, 5-4)."""
LATE_WALKS = 10
"""The last walks whose oscillation at the peak is measured (Fig. 5-7: walks 30 to 40)."""
GRID = 60
"""Grid points per axis for the output surface (the thesis's 60 x 60 memory grid)."""


@dataclass(frozen=True)
class Budget(LabBudget):
    """The protocol's size: its walks (the first 3 from the slope, 5.4.1) and its measures."""

    surface_walk: int = SURFACE_WALK
    """The walk after which the output surface is drawn."""
    late_walks: int = LATE_WALKS
    """The last walks whose oscillation at the peak is measured."""
    grid: int = GRID
    """Grid points per axis for the output surface."""

    reported: ClassVar[tuple[tuple[str, str], ...]] = (
        ("walks", "walks"), ("steps", "steps"), ("hold", "hold"),
        ("surface_walk", "surface_walk"), ("late_walks", "late_walks"), ("grid", "grid"))


FULL = Budget(walks=40, steps=400, hold=20)
QUICK = Budget(walks=4, steps=30, hold=5, surface_walk=2, late_walks=2, grid=12)


def _implied_json(item: ImpliedReward) -> float | None:
    return None if not np.isfinite(item.correlation) else round(item.correlation, 6)


def run_seed(seed: int, out: Path, budget: Budget, variant: Variant) -> dict[str, Any]:
    """One seed of the protocol: walk, measure, and write ``OUT/seed-S/``."""
    plant = SocialPositioning(PREFERENCE)
    cfg = learner_config(variant, "A")
    folder = seed_dir(out, seed)
    key = {"protocol": "ch5-one-peak", "variant": variant, "config": cfg.cache_key(),
           "budget": budget.to_json(), "seed": seed}
    hit = cached_seed(folder, key)
    if hit is not None:
        return hit
    start = cpu_seconds()
    learner = Learner(plant, cfg, seed=seed)
    grid = state_grid(plant.state_low, plant.state_high, budget.grid)
    folder.mkdir(parents=True, exist_ok=True)
    snapshot: dict[str, ImpliedReward] = {}

    def after(result: WalkResult) -> None:
        if result.index == budget.surface_walk:
            snapshot["surface_walk"] = implied_reward(learner, grid)
            learner.save(folder / f"learner-walk{budget.surface_walk}.npz")

    record = Record()
    results = run_walks(learner, plant, RewardTeacher(plant.reward), budget, seed=seed,
                        record=record, on_walk=after)
    final = implied_reward(learner, grid)
    late = [r for r in results if r.index > budget.walks - budget.late_walks and r.success]
    oscillation = [walk_oscillation(record, r.index, plant.control_limit, budget.hold)
                   for r in late]
    flat = [r for r in results if r.index > budget.slope_starts
            and plant.reward(np.asarray(r.start)) == 0.0]
    rows = np.asarray(record.columns["walk"]) == budget.walks
    late_mse = np.asarray(record.columns["adaptive_mse"], dtype=np.float64)[rows].mean(axis=0)
    metrics = {
        "success_rate_from_walk_2": round(success_rate(results, 2), 6),
        "flat_start_walks": len(flat),
        "flat_start_success_rate": rate([r.success for r in flat]),
        "oscillation_at_peak": (round(float(np.median(oscillation)), 6) if oscillation
                                else None),
        "late_mse": [float(f"{v:.4g}") for v in late_mse],
        "correlation_surface_walk": _implied_json(snapshot["surface_walk"]),
        "correlation_final": _implied_json(final),
        "success": [r.success for r in results],
    }
    measurements = {k: v for k, v in metrics.items() if k != "success"}
    report = {
        "preference": PREFERENCE,
        "system": cfg.system,
        "variant": variant,
        "seed": seed,
        "protocol": {"walks": budget.walks, "steps": budget.steps,
                     "slope_starts": budget.slope_starts, "hold": budget.hold},
        "config": cfg.cache_key(),
        "walks": walks_json(results, "one-peak"),
        "summary": walk_summary(results),
        "measurements": measurements,
    }
    write_json(folder / "results.json", report)
    record.save_npz(folder / "record.npz")
    learner.save(folder / "learner.npz")
    np.savez_compressed(folder / "surfaces.npz", surface_walk=snapshot["surface_walk"].surface,
                        final=final.surface)
    metrics["cpu_s"] = round(cpu_seconds() - start, 2)
    store_seed(folder, key, metrics)
    return metrics


def _figures(out: Path, seed: int, budget: Budget, seeds_success: list[list[bool]]
             ) -> list[str]:
    from lab.reproduce import drawing
    from uwl.analysis import figures as fig

    plant = SocialPositioning(PREFERENCE)
    folder = seed_dir(out, seed)
    figs = out / "figures"
    record = Record.load_npz(folder / "record.npz")
    at_walk = Learner.load(folder / f"learner-walk{budget.surface_walk}.npz", plant)
    final = Learner.load(folder / "learner.npz", plant)
    grid = state_grid(plant.state_low, plant.state_high, budget.grid)
    shown = [w for w in (1, 2, 3, 5, 10, 20, 30, budget.walks) if w <= budget.walks]
    labels = ("x (mm)", "y (mm)")
    written = [
        fig.plot_walks(record, plant, figs / "fig5-2-walks.png", sorted(set(shown)),
                       labels=labels),
        fig.plot_output_surface(at_walk, figs / "fig5-3-output-surface.png", plant=plant,
                                labels=labels),
        drawing.plot_implied_reward(
            [implied_reward(at_walk, grid), implied_reward(final, grid)],
            [f"after {budget.surface_walk} walks", f"after {budget.walks} walks"],
            figs / "fig5-4-integrated-output.png"),
        fig.plot_measurements(record, figs / "fig5-6-measurements-first.png",
                              walks=range(1, min(5, budget.walks) + 1), unit=plant.control_unit),
        fig.plot_measurements(record, figs / "fig5-7-measurements-late.png",
                              walks=range(max(1, budget.walks - budget.late_walks),
                                          budget.walks + 1), unit=plant.control_unit),
        drawing.plot_success_by_walk(seeds_success, figs / "success-by-walk.png",
                                     title=f"one peak, System A: {len(seeds_success)} seeds"),
    ]
    return [str(p.relative_to(out)) for p in written]


def run(options: ReproduceOptions, variant: Variant = "thesis") -> dict[str, Any]:
    """Run the protocol over the options' seeds; returns the summary."""
    clock = Clock()
    budget, per_seed = run_seeds(options, "ch5-one-peak", run_seed, FULL, QUICK,
                                 variant=variant)
    seeds = options.seed_list
    names = ("success_rate_from_walk_2", "flat_start_success_rate", "oscillation_at_peak",
             "correlation_surface_walk", "correlation_final")
    metrics = {k: spread([m[k] for m in per_seed]) for k in names}
    metrics["late_mse_x"] = spread([m["late_mse"][0] for m in per_seed])
    metrics["late_mse_y"] = spread([m["late_mse"][1] for m in per_seed])
    success = metrics["success_rate_from_walk_2"]
    chosen = representative(seeds, [m["success_rate_from_walk_2"] for m in per_seed])
    figures = (_figures(options.out, chosen, budget, [m["success"] for m in per_seed])
               if options.figures else [])
    seeds_at_095 = sum(m["success_rate_from_walk_2"] >= 0.95 for m in per_seed)
    osc = metrics["oscillation_at_peak"]
    flat = metrics["flat_start_success_rate"]
    claims = [
        claim("success from walk 2 on", "every walk from walk 2 succeeds (median >= 0.95 "
               "over walks 2-40)", success, success["median"] is not None
               and success["median"] >= 0.95),
        claim("oscillation at the peak", "under 5 mm, 1% of the output limit", osc,
               osc["median"] is not None and osc["median"] <= 0.01, unit="share of K"),
        claim("walks from the flat area succeed", "the walks that start on the flat "
               "surface locate the goal", flat, flat["median"] is not None
               and flat["median"] >= 0.95),
        claim("late MSE", "about 1e-3 for the Y network and under 1e-4 for the X network "
              "(read here as Y <= 3e-3, X <= 1e-4)",
              {"x": metrics["late_mse_x"], "y": metrics["late_mse_y"]},
              _at_most(metrics["late_mse_x"], 1e-4) and _at_most(metrics["late_mse_y"], 3e-3),
              unit="adaptive MSE over the last walk, per axis network"),
    ]
    return {
        "variant": variant,
        "config": learner_config(variant, "A").cache_key(),
        "budget": budget.to_json(),
        "metrics": metrics,
        "seeds_with_success_at_least_0.95": seeds_at_095,
        "claims": claims,
        "per_seed": [{"seed": s, **{k: v for k, v in m.items() if k != "success"}}
                     for s, m in zip(seeds, per_seed, strict=True)],
        "success_by_walk": [[int(v) for v in m["success"]] for m in per_seed],
        "representative_seed": chosen,
        "timing": {**clock.stop(options.jobs), **cpu_timing(per_seed)},
        "figures": figures,
        "headline": [
            f"one peak, System A ({variant}): success over walks 2-{budget.walks}, median "
            f"{success['median']} (IQR {success['q25']}-{success['q75']}); "
            f"{seeds_at_095}/{len(seeds)} seeds at >= 0.95",
            f"oscillation at the peak, median {osc['median']} of K; flat-area starts "
            f"succeed at median {flat['median']}",
        ],
    }


def _at_most(s: dict[str, Any], bound: float) -> bool:
    return s["median"] is not None and s["median"] <= bound


PROTOCOL_FUNCTIONS = {"ch5-one-peak": run}
