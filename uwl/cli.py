"""The ``uwl`` command line: ``uwl run`` and ``uwl bench``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from uwl.config import SYSTEMS
from uwl.errors import UwlInputError


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser for every sub-command."""
    parser = argparse.ArgumentParser(prog="uwl", description="Using-while-learning control.")
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="learn a social positioning preference over walks")
    run.add_argument("preference", help="a built-in name (one-peak, corridor, "
                     "corridor-lower) or a TOML file")
    run.add_argument("--system", choices=SYSTEMS, default="AR",
                     help="A adaptive only, R reactive only, AR both (default)")
    run.add_argument("--walks", type=_positive, default=40, help="walks (default 40)")
    run.add_argument("--steps", type=_positive, default=400, help="steps per walk (default 400)")
    run.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    run.add_argument("--out", type=Path, default=None,
                     help="output folder (default runs/PREFERENCE-SYSTEM-sSEED)")
    run.add_argument("--faithful", action="store_true",
                     help="the thesis's method as written (plain steps, no probes)")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")

    bench = sub.add_parser("bench", help="measure steps per second and a run's wall time")
    bench.add_argument("--steps", type=_positive, default=2000,
                       help="steps timed per system (default 2000: the first 5 walks)")
    bench.add_argument("--walks", type=_positive, default=40,
                       help="walks in the timed full run (default 40)")
    bench.add_argument("--seed", type=int, default=0)
    bench.add_argument("--out", type=Path, default=None, help="also write the figures as JSON")
    return parser


def _run(args: argparse.Namespace) -> int:
    from uwl.config import LearnerConfig
    from uwl.social_run import run_social, write_run

    config = LearnerConfig.faithful(args.system) if args.faithful else None
    outcome = run_social(args.preference, args.system, args.walks, args.steps, args.seed,
                         config=config)
    name = outcome.report["preference"]
    out = args.out or Path("runs") / f"{name}-{args.system}-s{args.seed}"
    write_run(outcome, out, figures=not args.no_figures)
    print(f"{'walk':>4} {'start_mm':>18} {'end_mm':>18} {'top@':>5} {'reward':>6} ok")
    for w in outcome.report["walks"]:
        start = "[{:7.0f},{:7.0f}]".format(*w["start_mm"])
        end = "[{:7.0f},{:7.0f}]".format(*w["end_mm"])
        top = "-" if w["steps_to_top"] is None else str(w["steps_to_top"])
        mark = "yes" if w["success"] else ("wall" if w["hit_wall"] else "no")
        print(f"{w['index']:>4} {start:>18} {end:>18} {top:>5} {w['final_reward']:6.3f} {mark}")
    s = outcome.report["summary"]
    tail = s["success_rate_from_walk_2"]
    print(f"{name} {args.system} seed {args.seed}: {s['successes']}/{s['walks']} walks "
          f"succeeded (rate {s['success_rate']:.3f}; walks 2 on: "
          f"{'-' if tail is None else f'{tail:.3f}'}); wrote {out}")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from uwl.bench import bench, format_bench, write_bench

    figures = bench(args.steps, args.walks, args.seed)
    print(format_bench(figures))
    if args.out:
        write_bench(figures, args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; bad input prints one line and returns exit code 2."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            return _run(args)
        return _bench(args)
    except UwlInputError as exc:
        print(f"uwl: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
