"""The lab's verbs of the ``uwl`` command: ``reproduce``, ``compare`` and ``pass``.

:mod:`uwl.cli.checkout` adds them to the command when the lab is there (a checkout); each
verb's arguments are checked before its work starts, as every verb's are.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from uwl.cli.commands import check_engine, check_output_folder, positive_number, seed_number
from uwl.errors import UwlInputError


def add_parsers(sub: argparse._SubParsersAction[Any]
                ) -> list[argparse.ArgumentParser]:
    """``reproduce``, ``compare`` and ``pass``; returns those that take an engine."""
    from lab.reproduce import METHODS, PROTOCOLS

    rep = sub.add_parser("reproduce", help="run one of the thesis's experiments over seeds")
    rep.add_argument("name", choices=sorted(PROTOCOLS), metavar="NAME",
                     help="; ".join(f"{k}: {v[1]}" for k, v in sorted(PROTOCOLS.items())))
    rep.add_argument("--seeds", type=positive_number, default=20, help="seeds (default 20)")
    rep.add_argument("--first-seed", type=seed_number, default=0, help="the first seed (default 0)")
    rep.add_argument("--out", type=Path, default=None, help="output folder "
                     "(default runs/reproduce/NAME, runs/reproduce-VARIANT/NAME for another "
                     "--variant)")
    rep.add_argument("--jobs", type=positive_number, default=None,
                     help="worker processes (default: the machine's cores)")
    rep.add_argument("--quick", action="store_true",
                     help="a tiny budget that only checks the protocol runs")
    rep.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    rep.add_argument("--variant", choices=METHODS, default="thesis",
                     help="the method: the thesis's as written (default) or uwl's default "
                     "learner (Chapter 5 and 6 protocols only)")

    cmp = sub.add_parser("compare", help="uwl against linear reward-inaction, TAMER, COACH, "
                         "SAC, PPO and the oracle on one preference")
    cmp.add_argument("preference", help="a built-in name or a TOML file")
    cmp.add_argument("--seeds", type=positive_number, default=5, help="seeds (default 5)")
    cmp.add_argument("--first-seed", type=seed_number, default=0, help="the first seed (default 0)")
    cmp.add_argument("--out", type=Path, default=None,
                     help="output folder (default runs/compare/PREFERENCE)")
    cmp.add_argument("--jobs", type=positive_number, default=None,
                     help="worker processes (default: the machine's cores)")
    cmp.add_argument("--quick", action="store_true",
                     help="a tiny budget that only checks the harness runs")
    cmp.add_argument("--methods", nargs="+", default=None, metavar="METHOD",
                     help="the methods to run (default: all of uwl-AR, lri, tamer, coach, "
                     "sac, ppo, sac-tuned, ppo-tuned, oracle)")

    pas = sub.add_parser("pass", help="one corridor's day: a robot passing a sequence of "
                         "simulated people, learning from their clicks")
    pas.add_argument("--plant", choices=("ideal", "robot"), default="ideal",
                     help="ideal kinematics (default) or the Pioneer robot")
    pas.add_argument("--method", choices=("uwl", "uwl-per-person", "rule", "oracle"),
                     default="uwl", help="uwl: one learner for everyone (default); "
                     "uwl-per-person; rule: the fixed proxemic rule; oracle")
    pas.add_argument("--people", type=positive_number, default=8, help="people (default 8)")
    pas.add_argument("--meetings", type=positive_number, default=5,
                     help="meetings with each person (default 5)")
    pas.add_argument("--seed", type=seed_number, default=0, help="seed (default 0)")
    pas.add_argument("--out", type=Path, default=None,
                     help="output folder (default runs/pass/PLANT-METHOD-sSEED)")
    pas.add_argument("--no-figures", action="store_true", help="skip the PNG figure")
    return [rep, cmp]


def _check_reproduce(args: argparse.Namespace) -> None:
    """Check ``uwl reproduce``'s arguments and fill in its output folder."""
    from lab.reproduce import VARIANT_PROTOCOLS

    if args.variant != "thesis" and args.name not in VARIANT_PROTOCOLS:
        raise UwlInputError(f"--variant {args.variant}: {args.name} runs one method only; "
                            f"the variants apply to {', '.join(VARIANT_PROTOCOLS)}")
    folder = "reproduce" if args.variant == "thesis" else f"reproduce-{args.variant}"
    args.out = check_output_folder(args.out or Path("runs") / folder / args.name)
    check_engine(args)


def _reproduce(args: argparse.Namespace) -> int:
    from lab.reproduce import ReproduceOptions, reproduce
    from uwl.cli.parallel import default_jobs

    out = args.out
    options = ReproduceOptions(seeds=args.seeds, out=out, first_seed=args.first_seed,
                               jobs=args.jobs or default_jobs(), quick=args.quick,
                               figures=not args.no_figures)
    summary = reproduce(args.name, options, args.variant)
    if args.name == "ch8-pole" and options.figures:
        # the page is a generated document: docgen imports the protocol, never the reverse
        from lab.docgen.pole import write_report

        write_report(summary, out / "pole-balancing.md", out / "figures")
    for line in summary.get("headline", []):
        print(line)
    print(f"{args.name}: {args.seeds} seeds; wrote {out / 'summary.json'}")
    return 0


def _check_pass(args: argparse.Namespace) -> None:
    """Check ``uwl pass``'s arguments and fill in its output folder."""
    args.out = check_output_folder(
        args.out or Path("runs") / "pass" / f"{args.plant}-{args.method}-s{args.seed}")


def _pass(args: argparse.Namespace) -> int:
    from lab.reproduce.passing import corridor_day

    rows = corridor_day(args.plant, args.method, args.seed, args.people, args.meetings,
                        args.out, figures=not args.no_figures)
    print(f"{'walk':>4} {'person':>6} {'side':>5} {'clear_mm':>8} {'comfort':>7} "
          f"{'intr':>4} {'clicks':>6} ok")
    for r in rows:
        clicks = "-" if r["clicks"] is None else str(r["clicks"])
        print(f"{r['walk']:>4} {r['person']:>6} {r['side']:>5} "
              f"{r['lateral_clearance_mm']:8.0f} {r['comfort']:7.3f} {r['intrusions']:>4} "
              f"{clicks:>6} {'yes' if r['success'] else 'no'}")
    ok = sum(r["success"] for r in rows)
    print(f"{args.plant} {args.method} seed {args.seed}: {ok}/{len(rows)} passes succeeded; "
          f"wrote {args.out}")
    return 0


def _check_compare(args: argparse.Namespace) -> None:
    """Check ``uwl compare``'s arguments, its output folder among them."""
    from lab.compare.runs import ALL_METHODS
    from plants.preference import load_preference
    from plants.social import SocialPositioning

    SocialPositioning(load_preference(args.preference))
    unknown = [m for m in args.methods or [] if m not in ALL_METHODS]
    if unknown:
        raise UwlInputError(f"unknown method {unknown[0]!r}; expected one of "
                            f"{', '.join(ALL_METHODS)}")
    # the harness's own default, checked here: runs/compare[-quick]/PREFERENCE
    default = Path("runs") / ("compare-quick" if args.quick else "compare") / \
        Path(args.preference).stem
    check_output_folder(args.out or default)
    check_engine(args)


def _compare(args: argparse.Namespace) -> int:
    from lab.compare.harness import compare_cli

    return int(compare_cli(args))

COMMANDS: dict[str, tuple[Callable[[argparse.Namespace], None],
                          Callable[[argparse.Namespace], int]]] = {
    "reproduce": (_check_reproduce, _reproduce), "compare": (_check_compare, _compare),
    "pass": (_check_pass, _pass)}
"""Each lab verb's check of its arguments, and its work."""
