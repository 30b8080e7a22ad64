"""``uwl reproduce reliability``: fuzzing, kills while saving, the soak, noisy people and
the sweep engines' timing, measured for ``docs/reliability.md``.

Each part writes its own JSON under ``OUT`` as soon as it is done (``fuzz.json``,
``kills.json``, ``soak/NAME.json``, ``log.json``, ``moves.json``, ``noisy.json``,
``sweep-timing.json``) and is skipped when its file is there and finished, so a stopped
run continues where it stopped; the soak's file is rewritten after every block of steps,
and a soak that did not finish is reported with the steps it reached (delete its file to
soak again: a soak does not resume). The two soaks run side by side in worker processes
with ``--jobs 2`` or more. ``OUT/summary.json`` gathers them all, and the soak curves are
drawn to ``OUT/figures/``.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

from lab.reproduce import ReproduceOptions
from uwl.checkpoint import atomic_write_bytes

FULL: dict[str, Any] = {"fuzz_cases": 1500, "kills": 200, "soak_steps": 1_000_000,
                        "noisy_walks": 20, "noisy_seeds": 2, "sweep_runs": 200}
"""The report's budget: cases per fuzz target (7 targets), kills, soak steps per plant,
walks and seeds per noisy-people cell, runs of the timed sweep."""
QUICK: dict[str, Any] = {"fuzz_cases": 20, "kills": 5, "soak_steps": 600, "noisy_walks": 11,
         "noisy_seeds": 1, "sweep_runs": 4, "noisy_grid": ((0.0, 0.3), (0, 4), (0.1,))}
"""A budget that only checks the protocol runs end to end."""


def _done(path: Path) -> dict[str, Any] | None:
    try:
        data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None
    return data if data.get("finished") else None


def _write(path: Path, data: dict[str, Any]) -> dict[str, Any]:
    atomic_write_bytes(path, (json.dumps(data, indent=1) + "\n").encode())
    return data


def fuzz_part(out: Path, cases: int, seed: int) -> dict[str, Any]:
    """Every fuzz target for ``cases`` calls (:mod:`lab.reliability.fuzz`); the
    targets that passed in an earlier run of the same budget are kept, those that failed
    are run again (after a fix)."""
    from lab.reliability.fuzz import TARGETS, run_target

    before = _done(out / "fuzz.json") or {}
    kept = {r["target"]: r for r in before.get("targets", []) if r["failure"] is None} if (
        before.get("cases_per_target") == cases and before.get("seed") == seed) else {}
    rows: list[dict[str, Any]] = []
    for name in TARGETS:
        if name in kept:  # a target that passed is not run again; one that failed is
            rows.append(kept[name])
            continue
        t = time.perf_counter()
        try:
            counts: dict[str, int] = run_target(name, cases, seed=seed)
            failure: str | None = None
        except Exception as exc:  # a bug found: reported, not hidden
            counts, failure = {"accepted": 0, "refused": 0}, f"{type(exc).__name__}: {exc}"
        rows.append({"target": name, **counts, "failure": failure,
                     "seconds": round(time.perf_counter() - t, 1)})
    total = sum(r["accepted"] + r["refused"] for r in rows)
    return _write(out / "fuzz.json", {"cases_per_target": cases, "seed": seed, "total": total,
                                      "failures": sum(r["failure"] is not None for r in rows),
                                      "targets": rows, "finished": True})


def kills_part(out: Path, kills: int, seed: int) -> dict[str, Any]:
    """The kill loop (:func:`lab.reliability.kills.kill_loop`)."""
    from lab.reliability.kills import kill_loop

    result = kill_loop(kills, out / "kills", seed=seed)
    return _write(out / "kills.json", {**result, "finished": True})


def _soak_one(names: list[str], steps: int, folder: Path, seed: int, index: int
              ) -> dict[str, Any]:
    from lab.reliability.soak import soak_to_file

    name = names[index]
    return soak_to_file(name, steps, folder / f"{name}.json", seed=seed,
                        block=max(100, min(10_000, steps // 20)))


def soak_part(out: Path, steps: int, seed: int, jobs: int = 1) -> dict[str, Any]:
    """Both soaks (:func:`lab.reliability.soak.soak_to_file`), continued where done;
    side by side in worker processes with ``jobs`` >= 2, so that each measures the
    resident memory of a process of its own."""
    from functools import partial

    from lab.reliability.soak import SETUPS
    from uwl.cli.parallel import map_seeds

    folder = out / "soak"
    folder.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {}
    for name in SETUPS:
        try:
            done = json.loads((folder / f"{name}.json").read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError):
            done = None
        if done is not None and done.get("planned") == steps:
            results[name] = done
    todo = [name for name in SETUPS if name not in results]
    ran = map_seeds(partial(_soak_one, todo, steps, folder, seed), range(len(todo)),
                    jobs=min(jobs, 2))
    results.update(zip(todo, ran, strict=True))
    return {name: results[name] for name in SETUPS}


def log_part(out: Path) -> dict[str, Any]:
    """The bytes of one record in the memory's update log
    (:func:`lab.reliability.soak.update_log_bytes`), against which the soak's count of
    the memory's changes says what an unbounded log would have held."""
    from lab.reliability.soak import update_log_bytes
    from uwl.memory import UPDATE_LOG

    return _write(out / "log.json", {"record_bytes": round(update_log_bytes(), 1),
                                     "kept": UPDATE_LOG, "finished": True})


def moves_part(out: Path, steps: int, seed: int) -> dict[str, Any]:
    """The moves that drew a click in the first ``steps`` steps of the one-peak soak
    (:func:`lab.reliability.soak.clicked_moves`): how far the learner's clicks reach."""
    from lab.reliability.soak import SETUPS, clicked_moves

    return _write(out / "moves.json", {**clicked_moves(SETUPS["one-peak-clicks"](), steps,
                                                       seed), "finished": True})


def noisy_part(out: Path, seeds: list[int], walks: int, jobs: int,
               grid: tuple[Any, Any, Any] | None = None) -> dict[str, Any]:
    """The noisy-people table (:func:`lab.reliability.noisy.noisy_table`), on its
    full grid unless ``grid`` gives (wrong shares, delays, rates)."""
    from lab.reliability.noisy import DELAYS, RATES, WRONG, noisy_table

    wrong, delays, rates = grid if grid is not None else (WRONG, DELAYS, RATES)
    rows = noisy_table(seeds, walks=walks, steps=400, jobs=jobs, wrong=wrong, delays=delays,
                       rates=rates)
    return _write(out / "noisy.json", {"walks": walks, "steps": 400, "seeds": seeds,
                                       "rows": rows, "finished": True})


def sweep_timing_part(out: Path, runs: int, jobs: int) -> dict[str, Any]:
    """A sweep of ``runs`` runs timed on the local engine and on a local Ray instance."""
    import importlib.util

    from uwl.cli.parallel import use_engine
    from uwl.cli.sweep import run_sweep, spec_from_dict

    seeds = max(1, runs // 4)
    spec = spec_from_dict({"seeds": seeds, "walks": 5, "steps": 100,
                           "grid": {"protocol": ["reward", "clicks"], "system": ["A", "AR"]}})
    timing: dict[str, Any] = {"runs": len(spec.runs()), "walks": 5, "steps": 100,
                              "cpus": os.cpu_count(), "jobs": jobs}
    t = time.perf_counter()
    run_sweep(spec, out / "sweep" / "local", jobs=jobs, figures=False)
    timing["local_s"] = round(time.perf_counter() - t, 2)
    if importlib.util.find_spec("ray") is None:
        timing.update(ray_s=None, identical=None, note="Ray is not installed")
    else:
        import ray

        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        t = time.perf_counter()
        ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False,
                 runtime_env={"env_vars": {"PYTHONPATH": os.environ.get("PYTHONPATH", "")}})
        timing["ray_start_s"] = round(time.perf_counter() - t, 2)
        try:
            use_engine("ray")
            t = time.perf_counter()
            run_sweep(spec, out / "sweep" / "ray", figures=False)
            timing["ray_s"] = round(time.perf_counter() - t, 2)
        finally:
            use_engine("local")
            ray.shutdown()
        local = (out / "sweep" / "local" / "results.csv").read_bytes()
        timing["identical"] = local == (out / "sweep" / "ray" / "results.csv").read_bytes()
    return _write(out / "sweep-timing.json", {**timing, "finished": True})


def plot_soak(soaks: dict[str, Any], folder: Path, moves: dict[str, Any] | None = None
              ) -> list[Path]:
    """The soak curves against the steps done: resident memory, time per step, the
    memory's patterns (with the cells a click can reach, where known, and those that clicks
    on the learner's moves reach, from ``moves``) and its changes (all of them, and those
    its log keeps)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.4))
    ax_rss, ax_time, ax_pat, ax_log = axes.ravel()
    for i, (name, result) in enumerate(soaks.items()):
        colour = f"C{i}"
        blocks = result["blocks"]
        steps = [b["step"] for b in blocks]
        ax_rss.plot(steps, [b["rss_mib"] for b in blocks], color=colour, label=name)
        ax_time.plot(steps, [b["us_per_step"] for b in blocks], color=colour, label=name)
        ax_pat.plot(steps, [b["patterns"] for b in blocks], color=colour, label=name)
        if result.get("click_cells"):
            ax_pat.axhline(result["click_cells"], color=colour, ls="--", lw=1,
                           label=f"{name}: cells a click on a move up to K can reach")
        if name == "one-peak-clicks" and moves is not None and moves.get("click_cells"):
            ax_pat.axhline(moves["click_cells"], color=colour, ls=":", lw=1,
                           label=f"{name}: cells a click on a move up to "
                                 f"{moves['longest']:.0f} mm can reach")
        if "changes" in blocks[-1]:
            ax_log.plot(steps, [b["changes"] for b in blocks], color=colour,
                        label=f"{name}: changes made")
            ax_log.plot(steps, [b["logged"] for b in blocks], color=colour, ls=":",
                        label=f"{name}: kept in the log")
    for ax, label in ((ax_rss, "resident memory (MiB)"), (ax_time, "time per step (µs)"),
                      (ax_pat, "patterns in memory"), (ax_log, "changes to the memory")):
        ax.set_xlabel("steps")
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    ax_log.set_yscale("symlog", linthresh=100)
    ax_pat.set_ylim(0, 1.45 * ax_pat.get_ylim()[1])  # room for the legend above the lines
    fig.tight_layout()
    path = folder / "soak.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [path]


def run(options: ReproduceOptions) -> dict[str, Any]:
    """Measure every part not measured yet under ``options.out``; write the summary."""
    out = options.out
    out.mkdir(parents=True, exist_ok=True)
    budget = QUICK if options.quick else FULL
    seed = options.first_seed
    parts: dict[str, Any] = {}
    fuzz = _done(out / "fuzz.json")
    parts["fuzz"] = fuzz if fuzz is not None and fuzz["failures"] == 0 else fuzz_part(
        out, budget["fuzz_cases"], seed)
    parts["kills"] = _done(out / "kills.json") or kills_part(out, budget["kills"], seed)
    parts["soak"] = soak_part(out, budget["soak_steps"], seed, options.jobs)
    parts["log"] = _done(out / "log.json") or log_part(out)
    parts["moves"] = _done(out / "moves.json") or moves_part(
        out, min(budget["soak_steps"], 50_000), seed)
    noisy_seeds = options.seed_list[: budget["noisy_seeds"]]
    parts["noisy"] = _done(out / "noisy.json") or noisy_part(
        out, noisy_seeds, budget["noisy_walks"], options.jobs, budget.get("noisy_grid"))
    parts["sweep_timing"] = _done(out / "sweep-timing.json") or sweep_timing_part(
        out, budget["sweep_runs"], options.jobs)
    if options.figures:
        plot_soak(parts["soak"], out / "figures", parts["moves"])
    k, f = parts["kills"], parts["fuzz"]
    parts["headline"] = [
        f"fuzz: {f['total']} calls, {f['failures']} targets with a failure",
        f"kills: {k['loaded']}/{k['kills']} checkpoints loaded after a kill",
        *(f"soak {n}: {s['steps']} steps, {s.get('non_finite', '?')} non-finite, "
          f"{s.get('past_limits', '?')} past the limits" for n, s in parts["soak"].items()),
    ]
    parts["quick"] = options.quick
    _write(out / "summary.json", parts)
    return parts


PROTOCOL_FUNCTIONS = {"reliability": run}
