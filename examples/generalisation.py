"""Learn single-peak preferences drawn at random: is the method tuned to one surface?

Draws ``--preferences`` single-peak preferences (a peak 500 to 1300 mm from the person at any
bearing, slope radii 300 to 900 mm, turned by any angle, 3 to 10 reward steps, with or without
a plateau), writes each as TOML under ``--out``, runs the one-peak walk protocol on each
(``uwl run`` with its defaults, or ``--config``) and prints the success rate over walks 2 on,
per preference and as a median.

Run it as ``python examples/generalisation.py [--preferences N] [--walks W] [--seed S]``.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from uwl import LearnerConfig
from uwl.cli.run import run_social


def random_preference(rng: np.random.Generator) -> str:
    """One single-peak preference as TOML text."""
    distance = rng.uniform(500.0, 1300.0)
    bearing = rng.uniform(-math.pi, math.pi)
    center = [round(distance * math.cos(bearing)), round(distance * math.sin(bearing))]
    radius = [round(v) for v in rng.uniform(300.0, 900.0, 2)]
    lines = [f"steps = {int(rng.integers(3, 11))}", "[[peak]]",
             f"center_mm = [{center[0]}, {center[1]}]",
             f"radius_mm = [{radius[0]}, {radius[1]}]",
             f"angle_deg = {round(float(rng.uniform(0.0, 180.0)), 1)}"]
    if rng.random() < 0.5:
        lines.append(f"plateau = {round(float(rng.uniform(0.1, 0.4)), 2)}")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preferences", type=int, default=10)
    parser.add_argument("--walks", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("runs/generalisation"))
    parser.add_argument("--config", default="{}",
                        help="LearnerConfig fields as a JSON object (default: uwl's defaults)")
    args = parser.parse_args()
    config = LearnerConfig(**json.loads(args.config))
    rng = np.random.default_rng(args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    rates = []
    rows = []
    for i in range(args.preferences):
        path = args.out / f"peak-{i:02d}.toml"
        path.write_text(random_preference(rng))
        outcome = run_social(str(path), walks=args.walks, seed=args.seed + i, config=config,
                             show_progress=False)
        summary = outcome.report["summary"]
        rate = summary["success_rate_from_walk_2"]
        rates.append(rate)
        rows.append({"preference": path.name, "toml": path.read_text(), **summary})
        print(f"{path.name}: success over walks 2 on {rate:.3f} "
              f"({summary['successes']}/{summary['walks']} walks)", flush=True)
    print(f"median success rate over walks 2 on: {float(np.median(rates)):.3f} "
          f"(mean {float(np.mean(rates)):.3f}, {len(rates)} preferences)")
    (args.out / "summary.json").write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
