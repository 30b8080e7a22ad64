"""``uwl bench --vs sac``: uwl's compute per step against SAC's, side by side in one run.

Both learn from scratch on the one-peak preference, from the same start points, in one
process with one torch thread each. They take turns, one walk (400 steps) at a time, and
the order flips every walk (uwl first, then SAC first, ...), so that both meet the same
load on the machine; each walk of each is timed on its own. A step is everything one
environment step costs the learner: acting, the plant's step, the feedback and learning
(for SAC: its own rollout and gradient step, as ``model.learn`` does them).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from plants.social import SocialPositioning
from uwl.config import LearnerConfig
from uwl.envs import PlantEnv
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.teacher import RewardTeacher
from uwl.walk import draw_starts, run_walk

WALK_STEPS = 400
"""Steps per walk, and per timed turn (fewer when fewer steps are asked for)."""


def bench_vs_sac(steps: int = 2000, seed: int = 0, preference: str = "one-peak"
                 ) -> dict[str, Any]:
    """Time ``steps`` steps of uwl (System A-R) and of SAC (SB3 defaults), interleaved."""
    import torch

    if steps < 1:
        raise UwlInputError(f"steps must be at least 1, got {steps}")
    try:
        import stable_baselines3 as sb3
    except ImportError as exc:  # pragma: no cover - depends on the extra
        raise UwlInputError("uwl bench --vs sac needs stable-baselines3: install uwl's "
                            "'baselines' extra, pip install -e '.[baselines]'") from exc
    torch.set_num_threads(1)
    turn = min(WALK_STEPS, steps)
    walks = -(-steps // turn)
    plant = SocialPositioning(preference)
    starts = draw_starts(plant, walks, 3, seed)
    learner = Learner(plant, LearnerConfig(system="AR"), seed=seed)
    teacher = RewardTeacher(plant.reward)
    env = PlantEnv(SocialPositioning(preference), max_steps=turn, hold=min(20, turn),
                   starts=starts)
    env.reset(seed=seed)
    model = sb3.SAC("MlpPolicy", env, seed=seed, verbose=0, device="cpu")
    load_before = os.getloadavg()
    uwl_s: list[float] = []
    sac_s: list[float] = []

    def uwl_turn(i: int) -> None:
        begin = time.perf_counter()
        run_walk(learner, plant, teacher, starts[i], turn, i + 1, hold=min(20, turn))
        uwl_s.append(time.perf_counter() - begin)

    def sac_turn(i: int) -> None:
        begin = time.perf_counter()
        model.learn(total_timesteps=turn, reset_num_timesteps=i == 0)
        sac_s.append(time.perf_counter() - begin)

    for i in range(walks):
        first, second = (uwl_turn, sac_turn) if i % 2 == 0 else (sac_turn, uwl_turn)
        first(i)
        second(i)
    n = walks * turn
    uwl_per = sum(uwl_s) / n
    sac_per = sum(sac_s) / n
    later = slice(1, None) if walks > 1 else slice(None)
    return {
        "preference": preference, "seed": seed, "steps_each": n, "walks_each": walks,
        "uwl": {"method": "uwl System A-R", "seconds": sum(uwl_s), "s_per_step": uwl_per,
                "s_per_walk": uwl_s},
        "sac": {"method": "SAC, stable-baselines3 defaults (learning_starts=100, one "
                "gradient step per env step)", "seconds": sum(sac_s), "s_per_step": sac_per,
                "s_per_walk": sac_s},
        "ratio_sac_over_uwl": sac_per / uwl_per,
        "ratio_after_first_walk": float(np.sum(sac_s[later]) / np.sum(uwl_s[later])),
        "machine": {"python": platform.python_version(), "torch": torch.__version__,
                    "stable_baselines3": sb3.__version__,
                    "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count(), "torch_threads": torch.get_num_threads(),
                    "load_average_before": [round(v, 2) for v in load_before],
                    "load_average_after": [round(v, 2) for v in os.getloadavg()]},
    }


def format_bench_vs(figures: dict[str, Any]) -> str:
    """The figures as a short table."""
    lines = [f"{'learner':<38} {'steps':>7} {'seconds':>9} {'µs/step':>10}"]
    for key in ("uwl", "sac"):
        row = figures[key]
        lines.append(f"{row['method'][:38]:<38} {figures['steps_each']:>7} "
                     f"{row['seconds']:>9.2f} {row['s_per_step'] * 1e6:>10.1f}")
    lines.append(f"SAC / uwl compute per step: {figures['ratio_sac_over_uwl']:.2f}x "
                 f"(after the first walk: {figures['ratio_after_first_walk']:.2f}x); "
                 f"load average {figures['machine']['load_average_before'][0]:.2f} on "
                 f"{figures['machine']['cpus']} CPUs")
    return "\n".join(lines)


def bench_vs_cli(args: argparse.Namespace) -> int:
    """``uwl bench --vs sac [--steps N] [--seed S] [--out FILE]``."""
    if args.vs != "sac":
        raise UwlInputError(f"--vs must be 'sac', got {args.vs!r}")
    figures = bench_vs_sac(args.steps, args.seed)
    print(format_bench_vs(figures))
    if args.out:
        path = Path(args.out)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(figures, indent=1) + "\n")
    return 0
