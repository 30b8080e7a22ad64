"""``uwl run``: the social positioning walk protocol on a preference, with its report."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from plants.preference import load_preference
from plants.social import SocialPositioning
from uwl.checkpoint import atomic_write_bytes
from uwl.config import LearnerConfig, System
from uwl.learner import Learner
from uwl.measurements import Record
from uwl.progress import progress
from uwl.teacher import RewardTeacher
from uwl.walk import WalkProtocol, WalkResult, run_walks, success_rate

HOLD = 20
"""Steps at the top reward step that end a successful walk (5.4.1): ``uwl run --hold``."""
FIRST_WALKS = 5
"""Walks that ``measurements_first.png`` draws, from walk 1 (Fig. 5-6)."""


@dataclass
class RunOutcome:
    """What a run produced: its learner, walks, measurements and report."""

    learner: Learner
    plant: SocialPositioning
    results: list[WalkResult]
    record: Record
    report: dict[str, Any]


def summary(results: list[WalkResult]) -> dict[str, Any]:
    """The run's summary: successes over all walks and over walks 2 on."""
    successes = sum(r.success for r in results)
    reached = [r.steps_to_top for r in results if r.steps_to_top is not None]
    return {
        "walks": len(results),
        "successes": successes,
        "success_rate": round(successes / len(results), 6),
        "success_rate_from_walk_2": (round(success_rate(results, 2), 6)
                                     if len(results) > 1 else None),
        "hit_wall": sum(r.hit_wall for r in results),
        "median_steps_to_top": float(np.median(reached)) if reached else None,
    }


def run_social(preference: str, system: System = "AR", walks: int = 40, steps: int = 400,
               seed: int = 0, config: LearnerConfig | None = None, show_progress: bool | None
               = None, hold: int = HOLD) -> RunOutcome:
    """Learn a preference from scratch over a walk protocol and report each walk.

    ``config`` overrides ``system``: with a config given, its own ``system`` is used.
    A walk succeeds when the robot holds the top reward step for its last ``hold`` steps,
    so ``hold`` may not exceed ``steps``.

    Raises
    ------
    UwlInputError
        If the protocol is impossible (``hold`` above ``steps``, say) or the preference
        cannot be loaded or lies off the map; raised before any step is run.
    """
    protocol = WalkProtocol(walks=walks, steps=steps, hold=hold)
    pref = load_preference(preference)
    plant = SocialPositioning(pref)
    cfg = config if config is not None else LearnerConfig(system=system)
    teacher = RewardTeacher(plant.reward)
    learner = Learner(plant, cfg, seed=seed, teacher=teacher)
    record = Record()
    with progress(walks, f"{pref.name} {cfg.system}", show_progress) as bar:
        results = run_walks(learner, plant, teacher, protocol, seed=seed,
                            record=record, on_walk=lambda _: bar.update(1))
    report = {
        "preference": pref.name,
        "system": cfg.system,
        "seed": seed,
        "protocol": {"walks": walks, "steps": steps, "slope_starts": protocol.slope_starts,
                     "hold": protocol.hold},
        "config": cfg.cache_key(),
        "walks": [r.to_json(unit="_mm") for r in results],
        "summary": summary(results),
    }
    return RunOutcome(learner, plant, results, record, report)


def write_run(outcome: RunOutcome, out: Path, figures: bool = True) -> list[Path]:
    """Write ``results.json``, the record, the final learner and the figures under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps(outcome.report, indent=1, sort_keys=False) + "\n"
    atomic_write_bytes(out / "results.json", text.encode())
    written = [out / "results.json"]
    outcome.record.save_npz(out / "record.npz")
    outcome.learner.save(out / "learner.npz")
    written += [out / "record.npz", out / "learner.npz"]
    if figures:
        from uwl.analysis import figures as fig

        written.append(fig.plot_walks(outcome.record, outcome.plant, out / "walks.png"))
        written.append(fig.plot_output_surface(outcome.learner, out / "output_surface.png",
                                               plant=outcome.plant))
        first = min(FIRST_WALKS, len(outcome.results))
        unit = outcome.plant.control_unit
        written.append(fig.plot_measurements(outcome.record, out / "measurements.png",
                                             unit=unit))
        written.append(fig.plot_measurements(outcome.record, out / "measurements_first.png",
                                             walks=range(1, first + 1), unit=unit))
        written.append(fig.plot_learning_curve(outcome.results, out / "learning_curve.png"))
    return written
