"""The ``uwl`` command line: ``uwl run``, ``reproduce``, ``compare``, ``sweep``, ``bench``,
``teach`` and ``pass``.

Every argument of a sub-command is checked before its work starts (the preference loaded
and placed on the map, the output folder writable, the hold within the walk): bad input
prints one line, ``uwl: error: ...``, and exits with code 2.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NoReturn

from uwl.config import SYSTEMS
from uwl.errors import UwlInputError


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors take uwl's one-line exit-2 path, not a usage dump."""

    def error(self, message: str) -> NoReturn:
        raise UwlInputError(f"{message} (see {self.prog} --help)")


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def _positive(text: str) -> int:
    value = _whole(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _seed(text: str) -> int:
    # numpy's generators take no negative seed
    value = _whole(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"a seed must be 0 or more, got {value}")
    return value


def _unwritable(folder: Path) -> str | None:
    """Why ``folder`` cannot be made or written into, or ``None`` if it can (nothing made)."""
    if folder.exists() and not folder.is_dir():
        return f"{folder} is a file, not a folder"
    existing = folder
    while not existing.exists() and existing.parent != existing:
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot make the folder: {existing} is a file"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"cannot write in {existing}"
    return None


def check_output_folder(path: Path, what: str = "--out") -> Path:
    """Check, before any work, that ``path`` is or can be made a folder that can be written.

    Nothing is created: the nearest existing folder on the way must be one this process
    may write into, and no part of the path may be a regular file.

    Raises
    ------
    UwlInputError
        Naming the path and the part of it that is in the way.
    """
    reason = _unwritable(path)
    if reason is not None:
        raise UwlInputError(f"{what} {path}: {reason}")
    return path


def check_output_file(path: Path, what: str = "--out") -> Path:
    """Check, before any work, that the file ``path`` can be written: it is no folder, and
    its folder is or can be made one that can be written (as :func:`check_output_folder`)."""
    reason = f"{path} is a folder, not a file" if path.is_dir() else _unwritable(path.parent)
    if reason is not None:
        raise UwlInputError(f"{what} {path}: {reason}")
    return path


def build_parser() -> argparse.ArgumentParser:
    """The argument parser for every sub-command; its errors raise :class:`UwlInputError`."""
    from uwl.lab.run import HOLD

    parser = _Parser(prog="uwl", description="Using-while-learning control.")
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="learn a social positioning preference over walks")
    run.add_argument("preference", help="a built-in name (one-peak, corridor, "
                     "corridor-lower) or a TOML file")
    run.add_argument("--system", choices=SYSTEMS, default="AR",
                     help="A adaptive only, R reactive only, AR both (default)")
    run.add_argument("--walks", type=_positive, default=40, help="walks (default 40)")
    run.add_argument("--steps", type=_positive, default=400, help="steps per walk (default 400)")
    run.add_argument("--hold", type=_positive, default=HOLD,
                     help=f"a walk succeeds when its last HOLD steps are at the top reward "
                     f"step (default {HOLD}; at most --steps)")
    run.add_argument("--seed", type=_seed, default=0, help="seed (default 0)")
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
    bench.add_argument("--seed", type=_seed, default=0, help="seed (default 0)")
    bench.add_argument("--out", type=Path, default=None, help="also write the figures as JSON")
    bench.add_argument("--vs", choices=("sac",), default=None,
                       help="also time a general RL learner side by side on the same plant")

    from uwl.lab.reproduce import METHODS, PROTOCOLS

    rep = sub.add_parser("reproduce", help="run one of the thesis's experiments over seeds")
    rep.add_argument("name", choices=sorted(PROTOCOLS), metavar="NAME",
                     help="; ".join(f"{k}: {v[1]}" for k, v in sorted(PROTOCOLS.items())))
    rep.add_argument("--seeds", type=_positive, default=20, help="seeds (default 20)")
    rep.add_argument("--first-seed", type=_seed, default=0, help="the first seed (default 0)")
    rep.add_argument("--out", type=Path, default=None, help="output folder "
                     "(default runs/reproduce/NAME, runs/reproduce-VARIANT/NAME for another "
                     "--variant)")
    rep.add_argument("--jobs", type=_positive, default=None,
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
    cmp.add_argument("--seeds", type=_positive, default=5, help="seeds (default 5)")
    cmp.add_argument("--first-seed", type=_seed, default=0, help="the first seed (default 0)")
    cmp.add_argument("--out", type=Path, default=None,
                     help="output folder (default runs/compare/PREFERENCE)")
    cmp.add_argument("--jobs", type=_positive, default=None,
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
    pas.add_argument("--people", type=_positive, default=8, help="people (default 8)")
    pas.add_argument("--meetings", type=_positive, default=5,
                     help="meetings with each person (default 5)")
    pas.add_argument("--seed", type=_seed, default=0, help="seed (default 0)")
    pas.add_argument("--out", type=Path, default=None,
                     help="output folder (default runs/pass/PLANT-METHOD-sSEED)")
    pas.add_argument("--no-figures", action="store_true", help="skip the PNG figure")
    sweep = sub.add_parser("sweep", help="a grid of settings times seeds, one results table")
    sweep.add_argument("spec", type=Path, help="the sweep's TOML spec")
    sweep.add_argument("--out", type=Path, default=None,
                       help="output folder (default runs/sweep/SPEC)")
    sweep.add_argument("--jobs", type=_positive, default=None,
                       help="worker processes of the local engine (default: the cores)")
    sweep.add_argument("--no-figures", action="store_true", help="skip the summary plots")
    for p in (rep, cmp, sweep):
        p.add_argument("--engine", choices=("local", "ray"), default="local",
                       help="local: worker processes here (default); ray: a Ray cluster")
        p.add_argument("--address", default=None,
                       help="the Ray cluster's address (with --engine ray; default: a "
                       "local Ray instance)")

    teach = sub.add_parser("teach", help="teach the robot yourself, by clicks in a browser")
    what = teach.add_mutually_exclusive_group()
    what.add_argument("preference", nargs="?", default=None,
                      help="a hidden reference preference that scores the teaching "
                      "(a built-in name or a TOML file)")
    what.add_argument("--blank", action="store_true", help="no reference: nothing is scored")
    what.add_argument("--resume", type=Path, default=None, metavar="FILE",
                      help="continue the session whose log (session.jsonl) is FILE")
    teach.add_argument("--plant", choices=("social", "pioneer"), default="social",
                       help="social: ideal kinematics (default); pioneer: the simulated robot")
    teach.add_argument("--port", type=_port, default=8765,
                       help="port on 127.0.0.1 (default 8765; 0: any free one)")
    teach.add_argument("--steps", type=_positive, default=100,
                       help="steps per walk (default 100)")
    teach.add_argument("--pace", type=float, default=2.0,
                       help="steps per second to begin with (default 2)")
    teach.add_argument("--seed", type=_seed, default=0, help="seed (default 0)")
    teach.add_argument("--out", type=Path, default=None,
                       help="session folder (default runs/teach/PREFERENCE-sSEED)")
    return parser


def _port(text: str) -> int:
    value = _whole(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is in [0, 65535], got {value}")
    return value


def _check_teach(args: argparse.Namespace) -> None:
    """Check ``uwl teach``'s arguments: the web extra, the preference, the folder, the pace."""
    if importlib.util.find_spec("starlette") is None or importlib.util.find_spec("uvicorn") is None:
        raise UwlInputError("uwl teach needs starlette and uvicorn: install uwl's 'teach' "
                            "extra, pip install -e '.[teach]'")
    from uwl.lab.teach.app import check_pace
    from uwl.lab.teach.session import LOG_NAME, make_plant, read_log

    check_pace(args.pace)
    if args.resume is not None:
        read_log(args.resume)
        return
    if args.preference is None and not args.blank:
        raise UwlInputError("give a reference PREFERENCE, --blank or --resume FILE "
                            "(see uwl teach --help)")
    make_plant(args.plant, args.preference, args.seed)
    if args.out is None:
        name = "blank" if args.preference is None else Path(args.preference).stem
        args.out = Path("runs") / "teach" / f"{name}-{args.plant}-s{args.seed}"
    check_output_folder(args.out)
    if (args.out / LOG_NAME).exists():
        raise UwlInputError(f"--out {args.out} holds a session: continue it with --resume "
                            f"{args.out / LOG_NAME}, or choose another --out")


def _teach(args: argparse.Namespace) -> int:
    from uwl.lab.teach.serve import serve
    from uwl.lab.teach.session import TeachingSession

    if args.resume is not None:
        session = TeachingSession.resume(args.resume)
    else:
        session = TeachingSession(args.out, args.plant, args.preference, args.steps, args.seed)
    return serve(session, args.port, args.pace)


def _check_run(args: argparse.Namespace) -> None:
    """Check ``uwl run``'s arguments and fill in its output folder."""
    from plants.preference import load_preference
    from plants.social import SocialPositioning

    if args.hold > args.steps:
        raise UwlInputError(f"--hold {args.hold} exceeds --steps {args.steps}: a walk "
                            f"succeeds when its last --hold steps are at the top reward step, "
                            f"so give --hold {args.steps} or less, or more steps")
    pref = load_preference(args.preference)
    SocialPositioning(pref)  # places the peaks and the region on the map
    if pref.steps < 3:
        raise UwlInputError(f"{pref.origin}: steps = {pref.steps} leaves no reward slope (a "
                            f"reward strictly between 0 and 1), where uwl run starts its first "
                            f"walks; give 3 steps or more")
    args.out = check_output_folder(
        args.out or Path("runs") / f"{pref.name}-{args.system}-s{args.seed}")


def _run(args: argparse.Namespace) -> int:
    from uwl.config import LearnerConfig
    from uwl.lab.run import run_social, write_run

    config = LearnerConfig.faithful(args.system) if args.faithful else None
    outcome = run_social(args.preference, args.system, args.walks, args.steps, args.seed,
                         config=config, hold=args.hold)
    name = outcome.report["preference"]
    out = args.out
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


def _check_reproduce(args: argparse.Namespace) -> None:
    """Check ``uwl reproduce``'s arguments and fill in its output folder."""
    from uwl.lab.reproduce import VARIANT_PROTOCOLS

    if args.variant != "thesis" and args.name not in VARIANT_PROTOCOLS:
        raise UwlInputError(f"--variant {args.variant}: {args.name} runs one method only; "
                            f"the variants apply to {', '.join(VARIANT_PROTOCOLS)}")
    folder = "reproduce" if args.variant == "thesis" else f"reproduce-{args.variant}"
    args.out = check_output_folder(args.out or Path("runs") / folder / args.name)
    _check_engine(args)


def _reproduce(args: argparse.Namespace) -> int:
    from uwl.lab.parallel import default_jobs
    from uwl.lab.reproduce import ReproduceOptions, reproduce

    out = args.out
    options = ReproduceOptions(seeds=args.seeds, out=out, first_seed=args.first_seed,
                               jobs=args.jobs or default_jobs(), quick=args.quick,
                               figures=not args.no_figures)
    summary = reproduce(args.name, options, args.variant)
    if args.name == "ch8-pole" and options.figures:
        # the page is a generated document: docgen imports the protocol, never the reverse
        from uwl.lab.docgen.pole import write_report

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
    from uwl.lab.reproduce.passing import corridor_day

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
    from plants.preference import load_preference
    from plants.social import SocialPositioning
    from uwl.lab.compare.runs import ALL_METHODS

    SocialPositioning(load_preference(args.preference))
    unknown = [m for m in args.methods or [] if m not in ALL_METHODS]
    if unknown:
        raise UwlInputError(f"unknown method {unknown[0]!r}; expected one of "
                            f"{', '.join(ALL_METHODS)}")
    # the harness's own default, checked here: runs/compare[-quick]/PREFERENCE
    default = Path("runs") / ("compare-quick" if args.quick else "compare") / \
        Path(args.preference).stem
    check_output_folder(args.out or default)
    _check_engine(args)


def _compare(args: argparse.Namespace) -> int:
    from uwl.lab.compare.harness import compare_cli

    return int(compare_cli(args))


def _check_engine(args: argparse.Namespace) -> None:
    from uwl.lab.parallel import use_engine

    use_engine(args.engine, args.address)


def _check_sweep(args: argparse.Namespace) -> None:
    """Check ``uwl sweep``'s spec, engine and output folder."""
    from uwl.lab.sweep import load_spec

    args.sweep = load_spec(args.spec)
    args.out = check_output_folder(args.out or Path("runs") / "sweep" / args.spec.stem)
    _check_engine(args)


def _sweep(args: argparse.Namespace) -> int:
    from uwl.lab.parallel import default_jobs
    from uwl.lab.sweep import run_sweep

    done = run_sweep(args.sweep, args.out, args.jobs or default_jobs(),
                     figures=not args.no_figures)
    print(f"sweep {args.spec}: {done['runs']} runs ({done['ran']} run now, {done['cached']} "
          f"from the cache); wrote {done['table']}")
    return 0


def _check_bench(args: argparse.Namespace) -> None:
    """Check ``uwl bench``'s arguments: its output file, and SAC's library for ``--vs``."""
    if args.out is not None:
        check_output_file(args.out)
    if args.vs == "sac" and importlib.util.find_spec("stable_baselines3") is None:
        raise UwlInputError("--vs sac needs stable-baselines3: install uwl's 'baselines' "
                            "extra, pip install -e '.[baselines]'")


def _bench(args: argparse.Namespace) -> int:
    if args.vs is not None:
        from uwl.lab.bench_vs import bench_vs_cli

        return int(bench_vs_cli(args))
    from uwl.lab.bench import bench, format_bench, write_bench

    figures = bench(args.steps, args.walks, args.seed)
    print(format_bench(figures))
    if args.out:
        write_bench(figures, args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; bad input prints one line and returns exit code 2."""
    commands: dict[str, tuple[Callable[[argparse.Namespace], None],
                              Callable[[argparse.Namespace], int]]] = {
        "run": (_check_run, _run), "reproduce": (_check_reproduce, _reproduce),
        "compare": (_check_compare, _compare), "bench": (_check_bench, _bench),
        "teach": (_check_teach, _teach), "pass": (_check_pass, _pass),
        "sweep": (_check_sweep, _sweep)}
    try:
        args = build_parser().parse_args(argv)
        check, work = commands[args.command]
        check(args)  # every argument, before any work
        return work(args)
    except UwlInputError as exc:
        print(f"uwl: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
