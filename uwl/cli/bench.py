"""``uwl bench``: how fast the learner runs on the one-peak protocol.

The first steps of a process load the networks' compiled loops (:mod:`uwl.kernels`) from
numba's cache, which takes a fixed fraction of a second however fast a step is. The bench
times that once, as ``warm_up_seconds``, before the timed runs, so that their steps per
second measure steps.
"""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from plants.social import SocialPositioning
from uwl.config import LearnerConfig, System
from uwl.learner import Learner
from uwl.teacher import RewardTeacher
from uwl.walk import WalkProtocol, run_walks


def _timed_run(system: System, walks: int, steps: int, seed: int) -> tuple[float, int, int]:
    plant = SocialPositioning("one-peak")
    learner = Learner(plant, LearnerConfig(system=system), seed=seed)
    start = time.perf_counter()
    run_walks(learner, plant, RewardTeacher(plant.reward), WalkProtocol(walks=walks,
              steps=steps), seed=seed)
    return time.perf_counter() - start, walks * steps, len(learner.memory)


def bench(steps: int = 2000, walks: int = 40, seed: int = 0) -> dict[str, Any]:
    """Steps per second of systems A and A-R over the first ``steps`` steps of the one-peak
    protocol, and the wall time of a ``walks``-walk A-R run, after a short warm-up run
    that loads the compiled loops (its wall time is ``warm_up_seconds``)."""
    warm_up, _, _ = _timed_run("AR", 1, 20, seed)
    out: dict[str, Any] = {
        "machine": {"python": platform.python_version(), "torch": torch.__version__,
                    "numpy": np.__version__, "processor": platform.processor() or
                    platform.machine(), "torch_threads": torch.get_num_threads()},
        "warm_up_seconds": round(warm_up, 3),
        "systems": {},
    }
    per_walk = 400
    short_walks = max(1, steps // per_walk)
    systems: tuple[System, ...] = ("A", "AR")
    for system in systems:
        seconds, n, patterns = _timed_run(system, short_walks, per_walk, seed)
        out["systems"][system] = {"steps": n, "seconds": round(seconds, 3),
                                  "steps_per_second": round(n / seconds, 1),
                                  "patterns_at_end": patterns}
    seconds, n, patterns = _timed_run("AR", walks, per_walk, seed)
    out["full_run"] = {"system": "AR", "walks": walks, "steps": n, "seconds": round(seconds, 2),
                       "steps_per_second": round(n / seconds, 1), "patterns_at_end": patterns}
    return out


def format_bench(figures: dict[str, Any]) -> str:
    """The figures as a short table."""
    lines = [f"{'what':<26} {'steps':>7} {'seconds':>9} {'steps/s':>9} {'patterns':>8}"]
    for system, row in figures["systems"].items():
        lines.append(f"{'system ' + system + ' (first walks)':<26} {row['steps']:>7} "
                     f"{row['seconds']:>9.2f} {row['steps_per_second']:>9.1f} "
                     f"{row['patterns_at_end']:>8}")
    full = figures["full_run"]
    lines.append(f"{'A-R, ' + str(full['walks']) + '-walk run':<26} {full['steps']:>7} "
                 f"{full['seconds']:>9.2f} {full['steps_per_second']:>9.1f} "
                 f"{full['patterns_at_end']:>8}")
    if "warm_up_seconds" in figures:
        lines.append(f"(loading the compiled loops took {figures['warm_up_seconds']:.2f} s "
                     "before the timed runs)")
    return "\n".join(lines)


def write_bench(figures: dict[str, Any], path: Path) -> None:
    """Write the figures as JSON."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(figures, indent=1) + "\n")
