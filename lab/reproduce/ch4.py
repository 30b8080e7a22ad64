"""``uwl reproduce ch4-rl``: linear reward-inaction on the one-peak preference (Ch. 4.3-4.4).

The protocol of 4.4.2: the robot is Ch. 4's position counter on the 30 x 30 states of the
map; the first 9 walks start on the reward slope, the rest at random states; a walk ends at
the goal (the top reward step, Ch. 4's goal detector) or after 1000 steps; 2000 walks. It
is run for the neighbour distances ``D = 0 .. 4`` (4-12) on every seed, and reports:

- Fig. 4-5: the convergence measure, the mean over the states of ``max_a P(a | p)``,
  after 2000 walks, for each ``D`` (mean and standard deviation over the seeds, and the
  spread over the states);
- Fig. 4-8 and 4-9: the secondary scoring surface after 2000 walks with neighbour learning
  (``D = 2``) and without (``D = 0``), how much of the map it covers and how high it
  stands on the flat area (its mean there: a more developed surface stands higher);
- the walk lengths, early and late.

Writes ``OUT/seed-S/ch4.json`` per seed, ``OUT/fig4-5_convergence.png``,
``OUT/fig4-8_secondary_D2.png`` and ``OUT/fig4-9_secondary_D0.png``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from lab.reproduce import ReproduceOptions
from plants.social import SocialPositioning
from uwl.baselines.lri import LinearRewardInaction, LriConfig
from uwl.checkpoint import atomic_write_bytes
from uwl.cli.parallel import map_seeds
from uwl.progress import progress

DISTANCES = (0, 1, 2, 3, 4)
"""The neighbour distances D of Fig. 4-5."""
WALKS = 2000
"""Walks per run (4.4.2)."""
MAX_STEPS = 1000
"""A walk ends at the goal or after 1000 steps (4.4.2)."""
SLOPE_STARTS = 9
"""The first 9 walks start on the reward slope (4.4.2)."""
QUICK_WALKS, QUICK_STEPS = 30, 100
"""The ``--quick`` budget."""
LATE_WALKS = 100
"""Walk lengths are averaged over the first and the last 100 walks."""


def run_lri(plant: SocialPositioning, distance: float, seed: int, walks: int, max_steps: int,
            slope_starts: int = SLOPE_STARTS) -> tuple[LinearRewardInaction, list[int]]:
    """Ch. 4's protocol for one ``D`` and seed; returns the learner and each walk's steps.

    Starts are drawn from the seed's own generator (states on the slope for the first
    ``slope_starts`` walks, then any state of the region); the learner's draws come from
    its own, so every ``D`` sees the same starts.
    """
    lri = LinearRewardInaction(plant, LriConfig(neighbour_distance=distance), seed=seed)
    rewards = lri.grid_rewards()
    allowed = np.flatnonzero(lri.allowed)
    slope = np.flatnonzero(lri.allowed & (rewards > 0) & (rewards < plant.reward_top))
    rng = np.random.default_rng(seed)
    lengths = []
    for w in range(walks):
        pool = slope if w < slope_starts and slope.size else allowed
        lengths.append(lri.walk_cells(int(rng.choice(pool)), max_steps, rewards))
    return lri, lengths


def _seed_result(seed: int, quick: bool) -> dict[str, Any]:
    plant = SocialPositioning("one-peak")
    walks, steps = (QUICK_WALKS, QUICK_STEPS) if quick else (WALKS, MAX_STEPS)
    late = min(LATE_WALKS, walks)
    out: dict[str, Any] = {"seed": seed, "walks": walks, "max_steps": steps, "distances": {}}
    for d in DISTANCES:
        lri, lengths = run_lri(plant, d, seed, walks, steps)
        scores = lri.surface.scores[lri.allowed]
        flat = lri.surface.scores[lri.allowed & (lri.grid_rewards() == 0)]
        entry: dict[str, Any] = {
            "convergence": lri.convergence(),
            "convergence_spread_over_states": lri.convergence_spread(),
            "secondary_coverage": float(np.mean(scores > 0)),
            "secondary_mean_flat": float(np.mean(flat)) if flat.size else 0.0,
            "mean_steps_first_walks": float(np.mean(lengths[:late])),
            "mean_steps_last_walks": float(np.mean(lengths[-late:])),
            "goal_reached": float(np.mean(np.array(lengths) < steps)),
            "total_steps": int(sum(lengths)),
        }
        if d in (0, 2):
            entry["secondary_surface"] = np.round(lri.secondary_scores(), 6).tolist()
        out["distances"][str(d)] = entry
    return out


def _stats(values: list[float]) -> dict[str, float]:
    arr = np.asarray(values, dtype=np.float64)
    return {"mean": float(arr.mean()), "std": float(arr.std(ddof=1)) if arr.size > 1 else 0.0}


def ch4_rl(options: ReproduceOptions) -> dict[str, Any]:
    """Run the protocol over ``options.seed_list`` and summarise it (Fig. 4-5, 4-8, 4-9)."""
    fn: Callable[[int], dict[str, Any]] = partial(_seed_result, quick=options.quick)
    seeds = options.seed_list
    with progress(len(seeds), "ch4-rl seeds", options.show_progress) as bar:
        if options.jobs > 1:
            results = map_seeds(fn, seeds, options.jobs)
            bar.update(len(seeds))
        else:
            results = []
            for s in seeds:
                results.append(fn(s))
                bar.update(1)
    for res in results:
        folder = options.out / f"seed-{res['seed']}"
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(folder / "ch4.json", (json.dumps(res) + "\n").encode())
    per_d: dict[str, Any] = {}
    for d in DISTANCES:
        rows = [r["distances"][str(d)] for r in results]
        per_d[str(d)] = {key: _stats([row[key] for row in rows]) for key in
                         ("convergence", "convergence_spread_over_states",
                          "secondary_coverage", "secondary_mean_flat", "mean_steps_first_walks",
                          "mean_steps_last_walks", "goal_reached")}
    best = max(DISTANCES, key=lambda d: per_d[str(d)]["convergence"]["mean"])
    walks = results[0]["walks"]
    summary: dict[str, Any] = {
        "walks": walks, "max_steps": results[0]["max_steps"], "slope_starts": SLOPE_STARTS,
        "config": LriConfig().to_dict(), "by_distance": per_d,
        "best_distance_by_convergence": best,
    }
    if options.figures:
        from lab.reproduce.ch4_figures import plot_convergence, plot_secondary

        plant = SocialPositioning("one-peak")
        first = results[0]
        files = [plot_convergence(per_d, options.out / "fig4-5_convergence.png", walks),
                 plot_secondary(plant, np.array(first["distances"]["2"]["secondary_surface"]),
                                options.out / "fig4-8_secondary_D2.png",
                                f"neighbour learning, D = 2 (seed {first['seed']})"),
                 plot_secondary(plant, np.array(first["distances"]["0"]["secondary_surface"]),
                                options.out / "fig4-9_secondary_D0.png",
                                f"no neighbour learning, D = 0 (seed {first['seed']})")]
        summary["figures"] = [str(Path(f).name) for f in files]
    c = {d: per_d[str(d)]["convergence"] for d in DISTANCES}
    summary["headline"] = [
        f"ch4-rl: {walks} walks per run, D = 0..4, {len(seeds)} seed(s)",
        "convergence (mean max_a P over states, Fig. 4-5): " + ", ".join(
            f"D={d}: {c[d]['mean']:.3f}±{c[d]['std']:.3f}" for d in DISTANCES),
        f"highest convergence at D = {best} (the thesis reports D = 2)",
        "secondary surface covers {:.0%} of the states with D = 2, {:.0%} with D = 0; its "
        "mean on the flat area is {:.3f} and {:.3f}".format(
            per_d["2"]["secondary_coverage"]["mean"], per_d["0"]["secondary_coverage"]["mean"],
            per_d["2"]["secondary_mean_flat"]["mean"], per_d["0"]["secondary_mean_flat"]["mean"]),
        "mean steps per walk over the last {} walks: D=2 {:.1f}, D=0 {:.1f}".format(
            min(LATE_WALKS, walks), per_d["2"]["mean_steps_last_walks"]["mean"],
            per_d["0"]["mean_steps_last_walks"]["mean"]),
    ]
    return summary


PROTOCOL_FUNCTIONS: dict[str, Callable[[ReproduceOptions], dict[str, Any]]] = {
    "ch4-rl": ch4_rl}
