"""Compare learner configurations on a preference over seeds: how the defaults were chosen.

Each configuration is a JSON object of :class:`uwl.LearnerConfig` fields. For every
configuration and seed it runs the walk protocol from scratch and prints the success rate
over walks 2 on with a line of walk outcomes (``1`` success, ``t`` reached the top step but
did not hold it, ``0`` never reached it), then the median and mean per configuration.

Example::

    python examples/sweep.py '[{"system": "A"}, {"system": "AR"}]' --seeds 10
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np


def one_run(cfg: dict[str, Any], seed: int, preference: str, walks: int
            ) -> tuple[float, str, int]:
    """Success rate over walks 2 on, the outcome line and the final training-set size."""
    import torch

    from uwl import LearnerConfig
    from uwl.cli.run import run_social

    torch.set_num_threads(1)
    outcome = run_social(preference, walks=walks, seed=seed, config=LearnerConfig(**cfg),
                         show_progress=False)
    line = "".join("1" if r.success else ("t" if r.steps_to_top is not None else "0")
                   for r in outcome.results)
    rate = outcome.report["summary"]["success_rate_from_walk_2"]
    return float(rate), line, len(outcome.learner.memory)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", help="a JSON list of LearnerConfig field objects")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--preference", default="one-peak")
    parser.add_argument("--walks", type=int, default=40)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    configs = json.loads(args.configs)
    jobs = [(c, s) for c in configs for s in range(args.seeds)]
    rates: dict[str, list[float]] = {}
    with ProcessPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(one_run, c, s, args.preference, args.walks) for c, s in jobs]
        for (cfg, seed), fut in zip(jobs, futures, strict=True):
            rate, line, patterns = fut.result()
            key = json.dumps(cfg, sort_keys=True)
            rates.setdefault(key, []).append(rate)
            print(f"{key} seed {seed}: {rate:.3f} {line} ({patterns} patterns)", flush=True)
    for key, values in rates.items():
        print(f"{key}: median {np.median(values):.3f}, mean {np.mean(values):.3f} "
              f"over {len(values)} seeds")


if __name__ == "__main__":
    main()
