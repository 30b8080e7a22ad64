"""``uwl reproduce set-points``: second-order plants driven to a set point and held there.

The plants of :mod:`plants.dynamic`, built as a user builds them (``control.ss`` through
``LinearPlant``, CasADi through ``CasadiPlant``), each rewarded by the Lyapunov reward
around its set point, with a goal region where the reward is 1. Per plant, method and
seed: :data:`WALKS` walks of :data:`STEPS` steps from starts anywhere on the reward slope
(the whole box, but the goal region), the learner never reset between walks. A walk
succeeds when it holds the goal region for its last :data:`HOLD` steps.

- **Competence**: the first walk from which :data:`RUN` walks in a row succeed; the steps
  to competence are the environment steps of the walks before it. A seed "reaches and
  holds the goal" when it gets there within the walks.
- Methods: uwl with the advantage rule, dither after a fall in reward and probes of the
  whole K (:func:`advantage_config`); uwl's default configuration (rules 8-6 and 8-7);
  LQR at the set point (:func:`uwl.models.lqr.lqr_controller`), the model-based
  reference; SAC (stable-baselines3 defaults, rewarded by the reward's level each step,
  on the same starts) on the first :data:`SAC_SEEDS` seeds, where it is installed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from lab.reproduce import ReproduceOptions
from uwl.cli.parallel import map_seeds
from uwl.config import LearnerConfig
from uwl.controller import Controller
from uwl.errors import UwlInputError
from uwl.recipes import SET_POINT_CEILING, recipe
from uwl.teacher import RewardTeacher
from uwl.walk import WalkProtocol, run_walks

WALKS = 40
"""Walks per run."""
STEPS = 200
"""Steps per walk (10 s at dt = 0.05 s)."""
HOLD = 20
"""A walk succeeds when it holds the goal region for its last this many steps."""
RUN = 3
"""Competence: this many successful walks in a row."""
LAST = 10
"""The success rate is also reported over the last this many walks."""
RESOLUTION = 20
"""Memory cells per state axis."""
CHOICE_SEEDS = (0, 1, 2)
"""The seeds the advantage configuration's values were chosen on (mass-spring-damper and
pendulum); the others are held out."""
METHODS = ("uwl-advantage", "uwl-default", "lqr", "sac")
SAC_SEEDS = 3
"""SAC runs on the first seeds only (compute: several times uwl's per step)."""
SAC_WALKS = WALKS
"""SAC's walks per run: uwl's budget, walk for walk on the learner's starts (a run stops at
competence)."""
QUICK_WALKS = 3
QUICK_STEPS = 30


CEILING = SET_POINT_CEILING
"""The advantage rule's ceiling, a share of K: the speed hindsight's targets keep for the
same reason (:data:`uwl.hindsight.HINDSIGHT_SPEED`), chosen against 0.6 and 1 (none) on
the pendulum's seeds :data:`CEILING_SEEDS`, none of them reported."""
CEILING_SEEDS = tuple(range(10, 18))
"""The seeds the ceiling was chosen on."""


def advantage_config() -> LearnerConfig:
    """uwl's configuration for set points: the recipe ``set_points``
    (:mod:`uwl.recipes`), the advantage rule with its targets kept within 0.8 K, dither of
    0.2 K after a step whose reward fell, probes of the whole K where the plant is pinned
    at a wall."""
    return recipe("set_points").config()


def competence(successes: list[bool], run: int = RUN) -> int | None:
    """The first walk (from 0) from which ``run`` walks in a row succeed, or ``None``.

    Parameters
    ----------
    successes
        Each walk's success, in order.
    run
        How many in a row.

    Returns
    -------
    int or None
        The walk's index.
    """
    for i in range(len(successes) - run + 1):
        if all(successes[i:i + run]):
            return i
    return None


def run_set_point(name: str, method: str, seed: int, walks: int = WALKS,
                  steps: int = STEPS, config: LearnerConfig | None = None,
                  resolution: int = RESOLUTION) -> dict[str, Any]:
    """One run: ``method`` on the set point ``name`` for ``seed``.

    Parameters
    ----------
    name
        A builder of :data:`plants.dynamic.SET_POINTS`.
    method
        One of :data:`METHODS`.
    seed
        Seeds the learner and the starts.
    walks, steps
        The budget.
    config
        For the uwl methods, the learner's configuration in place of the method's own
        (to measure a variant of it, :func:`main`).
    resolution
        Memory cells per state axis.

    Returns
    -------
    dict
        Successes per walk, competence, steps to it, the last walks' success rate, the
        regret per step.
    """
    from plants.dynamic import LQR_R, SET_POINTS, TIME_STEP
    from uwl.learner import Learner
    from uwl.models.lqr import lqr_controller

    sp = SET_POINTS[name]()
    plant = sp.plant
    if method == "sac":
        return _run_sac(plant, seed, walks, steps)
    controller: Controller
    if method == "lqr":
        controller = lqr_controller(plant, sp.Q, [[LQR_R]], TIME_STEP, x0=sp.goal, y0=sp.hold)
    else:
        cfg = config if config is not None else (
            advantage_config() if method == "uwl-advantage"
            else LearnerConfig())
        controller = Learner(plant, cfg, seed=seed, resolution=resolution)
    protocol = WalkProtocol(walks=walks, steps=steps, slope_starts=walks,
                            hold=min(HOLD, steps))
    start = time.perf_counter()
    results = run_walks(controller, plant, RewardTeacher(plant.reward), protocol, seed=seed)
    ok = [w.success for w in results]
    first = competence(ok)
    return {"successes": ok, "competent_at": first,
            "steps_to_competence": (sum(w.steps for w in results[:first])
                                    if first is not None else None),
            "last_rate": float(np.mean(ok[-LAST:])),
            "regret_per_step": sum(w.regret for w in results) / max(sum(w.steps for w in
                                                                        results), 1),
            "wall_s": time.perf_counter() - start}


def _run_sac(plant: Any, seed: int, walks: int, steps: int) -> dict[str, Any]:
    import torch

    from lab.sb3 import train_sb3
    from uwl.envs import PlantEnv
    from uwl.walk import draw_starts

    torch.set_num_threads(1)
    starts = draw_starts(plant, walks, walks, seed)  # the learner's starts, walk for walk
    env = PlantEnv(plant, reward="level", max_steps=steps, hold=min(HOLD, steps),
                   starts=starts)

    def done(eps: list[dict[str, Any]]) -> bool:
        return competence([bool(e["success"]) for e in eps]) is not None

    run = train_sb3("sac", env, walks * steps, seed=seed, stop_when=done, show_progress=False)
    ok = [bool(e["success"]) for e in run.episodes]
    first = competence(ok)
    return {"successes": ok, "competent_at": first,
            "steps_to_competence": (sum(int(e["steps"]) for e in run.episodes[:first])
                                    if first is not None else None),
            "last_rate": float(np.mean(ok[-LAST:])) if ok else 0.0,
            "regret_per_step": (sum(float(e["regret"]) for e in run.episodes)
                                / max(sum(int(e["steps"]) for e in run.episodes), 1)),
            "wall_s": run.wall_s,
            "stopped_at_competence": True}


def _sac_installed() -> bool:
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        return False
    return True


def _walks(method: str, walks: int, quick: bool) -> int:
    """The walks ``method`` runs: SAC's :data:`SAC_WALKS`, but in a quick run."""
    return min(walks, SAC_WALKS) if method == "sac" and not quick else walks


def _cache_key(method: str, walks: int, steps: int, quick: bool) -> dict[str, Any]:
    """What a cached record of ``method`` depends on: its walks (:func:`_walks`), the
    walks' length, the budget and the memory's resolution."""
    return {"walks": _walks(method, walks, quick), "steps": steps, "quick": quick,
            "method": method, "resolution": RESOLUTION}


def _task(seed: int, out: Path, quick: bool) -> dict[str, Any]:
    import json

    from plants.dynamic import SET_POINTS
    from uwl.checkpoint import atomic_write_bytes

    walks, steps = (QUICK_WALKS, QUICK_STEPS) if quick else (WALKS, STEPS)
    found: dict[str, Any] = {}
    for name in SET_POINTS:
        for method in METHODS:
            if method == "sac" and (seed >= SAC_SEEDS or not _sac_installed()
                                    or (quick and name != "dc-motor")):
                continue  # a quick run checks SAC's path on one plant
            path = out / f"seed-{seed}" / f"{name}-{method}.json"
            key = _cache_key(method, walks, steps, quick)
            if path.exists():
                data = json.loads(path.read_text())
                if data.get("key") == key:
                    found[f"{name}/{method}"] = data
                    continue
            data = {"key": key, **run_set_point(name, method, seed, key["walks"], steps)}
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_bytes(path, (json.dumps(data) + "\n").encode())
            found[f"{name}/{method}"] = data
    return found


def summarise(per_seed: dict[int, dict[str, Any]], quick: bool) -> dict[str, Any]:
    """Per plant and method: the seeds competent, the steps to competence, the success
    rates, and each seed's record."""
    from plants.dynamic import SET_POINTS

    table: dict[str, Any] = {}
    for name in SET_POINTS:
        for method in METHODS:
            recs = {s: r[f"{name}/{method}"] for s, r in per_seed.items()
                    if f"{name}/{method}" in r}
            if not recs:
                continue
            steps = [r["steps_to_competence"] for r in recs.values()
                     if r["steps_to_competence"] is not None]
            held = [r for s, r in recs.items() if s not in CHOICE_SEEDS]
            table[f"{name}/{method}"] = {
                "plant": name, "method": method, "seeds": sorted(recs),
                "competent": sum(1 for r in recs.values() if r["competent_at"] is not None),
                "competent_held_out": sum(1 for r in held if r["competent_at"] is not None),
                "held_out": len(held),
                "steps_to_competence": {"median": float(np.median(steps)) if steps else None,
                                        "min": min(steps) if steps else None,
                                        "max": max(steps) if steps else None},
                "success_rate": float(np.mean([np.mean(r["successes"])
                                               for r in recs.values()])),
                "last_rate": float(np.mean([r["last_rate"] for r in recs.values()])),
                "regret_per_step": (float(np.mean([r["regret_per_step"]
                                                   for r in recs.values()]))
                                    if all("regret_per_step" in r for r in recs.values())
                                    else None),
                "runs": {str(s): {k: v for k, v in r.items() if k != "key"}
                         for s, r in recs.items()},
            }
    return {"quick": quick, "walks": QUICK_WALKS if quick else WALKS,
            "steps": QUICK_STEPS if quick else STEPS, "hold": HOLD, "run": RUN, "last": LAST,
            "sac_walks": QUICK_WALKS if quick else SAC_WALKS,
            "choice_seeds": list(CHOICE_SEEDS), "results": table,
            "headline": [f"{v['plant']}, {v['method']}: {v['competent']}/{len(v['seeds'])} "
                         f"seeds reach and hold the goal" for v in table.values()]}


def cached_summary(options: ReproduceOptions) -> dict[str, Any]:
    """Summarise whatever the cache under ``options.out`` holds, running nothing (SAC's
    runs, say, where only some were run).

    Parameters
    ----------
    options
        The seeds, the folder and whether the run is quick.

    Returns
    -------
    dict
        As :func:`summarise`.
    """
    import json

    from plants.dynamic import SET_POINTS

    walks, steps = (QUICK_WALKS, QUICK_STEPS) if options.quick else (WALKS, STEPS)
    per_seed: dict[int, dict[str, Any]] = {}
    for seed in options.seed_list:
        per_seed[seed] = {}
        for name in SET_POINTS:
            for method in METHODS:
                path = options.out / f"seed-{seed}" / f"{name}-{method}.json"
                if not path.exists():
                    continue
                data = json.loads(path.read_text())
                key = data.get("key", {})
                if (key.get("walks"), key.get("steps"), key.get("quick")) == (
                        _walks(method, walks, options.quick), steps, options.quick):
                    per_seed[seed][f"{name}/{method}"] = data
    return summarise(per_seed, options.quick)


def reuse_records(summary_json: Path, out: Path, methods: list[str]) -> list[Path]:
    """Write the per-seed records of ``methods`` from an earlier run's summary into the cache.

    Every method is seeded end to end, so a rerun with the same code and budget gives the
    same record; each is marked ``reused_from``. A record already in the cache is left as
    it is, and so is a summary of another budget.

    Parameters
    ----------
    summary_json
        The summary an earlier run wrote (``docs/set-points.json``).
    out
        The cache folder.
    methods
        Names of :data:`METHODS`.

    Returns
    -------
    list of Path
        The cache files written.

    Raises
    ------
    UwlInputError
        If a method is not one of :data:`METHODS`.
    """
    import json

    from uwl.checkpoint import atomic_write_bytes

    unknown = [m for m in methods if m not in METHODS]
    if unknown:
        raise UwlInputError(f"expected methods among {METHODS}, got {unknown}")
    data = json.loads(Path(summary_json).read_text())
    quick = bool(data.get("quick"))
    if (data.get("walks"), data.get("steps")) != ((QUICK_WALKS, QUICK_STEPS) if quick
                                                   else (WALKS, STEPS)):
        return []
    written: list[Path] = []
    for row in data.get("results", {}).values():
        method = row["method"]
        if method not in methods:
            continue
        walks = (data.get("sac_walks", data["walks"]) if method == "sac" else data["walks"])
        if walks != _walks(method, data["walks"], quick):
            continue
        key = _cache_key(method, data["walks"], data["steps"], quick)
        for seed, rec in row["runs"].items():
            path = out / f"seed-{seed}" / f"{row['plant']}-{method}.json"
            if path.exists():
                continue
            path.parent.mkdir(parents=True, exist_ok=True)
            record = {"key": key, **rec, "reused_from": str(summary_json)}
            atomic_write_bytes(path, (json.dumps(record) + "\n").encode())
            written.append(path)
    return written


def set_points(options: ReproduceOptions) -> dict[str, Any]:
    """The whole protocol over ``options``' seeds (cached per seed, plant and method)."""
    task = partial(_task, out=options.out, quick=options.quick)
    seeds = options.seed_list
    per_seed = dict(zip(seeds, map_seeds(task, seeds, options.jobs), strict=True))
    return summarise(per_seed, options.quick)


PROTOCOL_FUNCTIONS: dict[str, Callable[[ReproduceOptions], dict[str, Any]]] = {
    "set-points": set_points,
}


def _variant(settings: list[str]) -> LearnerConfig:
    """:func:`advantage_config` with ``FIELD=VALUE`` settings applied."""
    cfg = advantage_config()
    for item in settings:
        field, _, text = item.partition("=")
        if not hasattr(cfg, field) or not text:
            raise UwlInputError(f"expected FIELD=VALUE with a LearnerConfig field, got "
                                f"{item!r}")
        current = getattr(cfg, field)
        value: Any = (text.lower() in ("1", "true") if isinstance(current, bool)
                      else type(current)(text))
        cfg = replace(cfg, **{field: value})
    return cfg


def main(argv: list[str] | None = None) -> None:
    """Measure a variant of the advantage configuration on one plant, one JSON line a seed:
    ``python -m lab.reproduce.tracking --plant pendulum-upright --first-seed 10
    --seeds 8 --set advantage_ceiling=0.8``, the lines of ``docs/measurements/``; or, with
    ``--reuse docs/set-points.json --out DIR``, fill a cache with an earlier run's records
    (:func:`reuse_records`), so that ``uwl reproduce set-points --out DIR`` runs only
    what is missing (SAC, say)."""
    import argparse
    import json

    from plants.dynamic import SET_POINTS

    parser = argparse.ArgumentParser(description="Measure a variant on one set point.")
    parser.add_argument("--plant", choices=sorted(SET_POINTS), default="pendulum-upright")
    parser.add_argument("--first-seed", type=int, default=10)
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--set", nargs="*", default=[], metavar="FIELD=VALUE")
    parser.add_argument("--resolution", type=int, default=RESOLUTION)
    parser.add_argument("--walks", type=int, default=WALKS)
    parser.add_argument("--steps", type=int, default=STEPS)
    parser.add_argument("--reuse", type=Path, default=None,
                        help="write the records of --methods from an earlier run's summary "
                             "JSON into the cache --out, and stop")
    parser.add_argument("--methods", nargs="+", default=[m for m in METHODS if m != "sac"])
    parser.add_argument("--out", type=Path, default=Path("runs/set-points"))
    args = parser.parse_args(argv)
    if args.reuse is not None:
        written = reuse_records(args.reuse, args.out, args.methods)
        print(f"{len(written)} records written under {args.out}")
        return
    cfg = _variant(args.set)
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        rec = run_set_point(args.plant, "uwl-advantage", seed, args.walks, args.steps,
                            config=cfg, resolution=args.resolution)
        print(json.dumps({"plant": args.plant, "seed": seed, "set": args.set,
                          "resolution": args.resolution, "competent_at": rec["competent_at"],
                          "walks_held": int(sum(rec["successes"])),
                          "last_rate": rec["last_rate"]}), flush=True)


if __name__ == "__main__":
    main()
