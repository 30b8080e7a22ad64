"""The ``uwl`` command line: ``uwl run``, ``reproduce``, ``compare``, ``sweep``, ``bench``,
``teach`` and ``pass``.

``reproduce``, ``compare`` and ``pass`` run the lab's protocols, which live in the
repository's ``lab/`` folder: they work from a checkout (:mod:`uwl.cli.checkout`).

Every argument of a sub-command is checked before its work starts (the preference loaded
and placed on the map, the output folder made and a file written in it, the hold within
the walk): bad input prints one line, ``uwl: error: ...``, and exits with code 2. Should
``uwl run`` still fail to write its results at the end, it writes them to a new temporary
folder instead, names it in that one line and exits with code 1.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import os
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NoReturn

from uwl.cli.checkout import add_lab_parsers, lab_commands
from uwl.config import SYSTEMS
from uwl.errors import UwlInputError
from uwl.recipes import RECIPES, recipe


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors take uwl's one-line exit-2 path, not a usage dump."""

    def error(self, message: str) -> NoReturn:
        raise UwlInputError(f"{message} (see {self.prog} --help)")


REWARD_RECIPES = sorted(n for n, r in RECIPES.items() if "clicks" not in r.needs)
"""The recipes ``uwl run`` offers: its teacher is the plant's reward."""

def whole_number(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def positive_number(text: str) -> int:
    value = whole_number(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def seed_number(text: str) -> int:
    # numpy's generators take no negative seed
    value = whole_number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"a seed must be 0 or more, got {value}")
    return value


def _unwritable(folder: Path) -> str | None:
    """Why ``folder`` cannot be made or written into, or ``None`` if it can (nothing left)."""
    if folder.exists() and not folder.is_dir():
        return f"{folder} is a file, not a folder"
    existing = folder
    while not existing.exists() and existing.parent != existing:
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot make the folder: {existing} is a file"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"cannot write in {existing}"
    return _probe(folder, existing)


def _probe(folder: Path, existing: Path) -> str | None:
    """Make ``folder`` and write a file in it, then remove both; why that failed, or ``None``.

    Permissions alone do not tell: a file system may refuse new entries (``/proc``), be
    read-only or be full, and root passes every permission check.
    """
    made = [folder, *folder.parents]
    made = made[:made.index(existing)]  # the folders this probe makes, deepest first
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle, name = tempfile.mkstemp(prefix=".uwl-probe-", dir=folder)
        os.close(handle)
        os.unlink(name)
    except OSError as exc:
        return f"cannot make or write the folder ({exc.strerror or exc})"
    finally:
        for path in made:
            with contextlib.suppress(OSError):
                path.rmdir()
    return None


def check_output_folder(path: Path, what: str = "--out") -> Path:
    """Check, before any work, that ``path`` is or can be made a folder that can be written.

    No part of the path may be a regular file, and the folder is really made and a file
    written in it; nothing is left behind: the probe file and the folders made for it are
    removed again.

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
    from uwl.cli.run import HOLD

    parser = _Parser(prog="uwl", description="Using-while-learning control.")
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="learn a social positioning preference over walks")
    run.add_argument("preference", help="a built-in name (one-peak, corridor, "
                     "corridor-lower) or a TOML file")
    run.add_argument("--system", choices=SYSTEMS, default="AR",
                     help="A adaptive only, R reactive only, AR both (default)")
    run.add_argument("--walks", type=positive_number, default=40, help="walks (default 40)")
    run.add_argument("--steps", type=positive_number, default=400,
                     help="steps per walk (default 400)")
    run.add_argument("--hold", type=positive_number, default=HOLD,
                     help=f"a walk succeeds when its last HOLD steps are at the top reward "
                     f"step (default {HOLD}; at most --steps)")
    run.add_argument("--seed", type=seed_number, default=0, help="seed (default 0)")
    run.add_argument("--out", type=Path, default=None,
                     help="output folder (default runs/PREFERENCE-SYSTEM-sSEED)")
    run.add_argument("--faithful", action="store_true",
                     help="the thesis's method as written (plain steps, no probes): the same "
                     "as --recipe thesis")
    run.add_argument("--recipe", choices=REWARD_RECIPES, default=None,
                     help="a named recipe of uwl.recipes (default: the one the learner picks "
                     "for a reward, 'default')")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")

    bench = sub.add_parser("bench", help="measure steps per second and a run's wall time")
    bench.add_argument("--steps", type=positive_number, default=2000,
                       help="steps timed per system (default 2000: the first 5 walks)")
    bench.add_argument("--walks", type=positive_number, default=40,
                       help="walks in the timed full run (default 40)")
    bench.add_argument("--seed", type=seed_number, default=0, help="seed (default 0)")
    bench.add_argument("--out", type=Path, default=None, help="also write the figures as JSON")
    bench.add_argument("--vs", choices=("sac",), default=None,
                       help="also time a general RL learner side by side on the same plant")

    lab_parsers = add_lab_parsers(sub)
    sweep = sub.add_parser("sweep", help="a grid of settings times seeds, one results table")
    sweep.add_argument("spec", type=Path, help="the sweep's TOML spec")
    sweep.add_argument("--out", type=Path, default=None,
                       help="output folder (default runs/sweep/SPEC)")
    sweep.add_argument("--jobs", type=positive_number, default=None,
                       help="worker processes of the local engine (default: the cores)")
    sweep.add_argument("--no-figures", action="store_true", help="skip the summary plots")
    for p in (*lab_parsers, sweep):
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
    teach.add_argument("--steps", type=positive_number, default=100,
                       help="steps per walk (default 100)")
    teach.add_argument("--pace", type=float, default=2.0,
                       help="steps per second to begin with (default 2)")
    teach.add_argument("--seed", type=seed_number, default=0, help="seed (default 0)")
    teach.add_argument("--out", type=Path, default=None,
                       help="session folder (default runs/teach/PREFERENCE-PLANT-sSEED, "
                       "PREFERENCE being blank with --blank)")
    return parser




def _port(text: str) -> int:
    value = whole_number(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is in [0, 65535], got {value}")
    return value


def _check_teach(args: argparse.Namespace) -> None:
    """Check ``uwl teach``'s arguments: the web extra, the preference, the folder, the pace."""
    if importlib.util.find_spec("starlette") is None or importlib.util.find_spec("uvicorn") is None:
        raise UwlInputError("uwl teach needs starlette and uvicorn: install uwl's 'teach' "
                            "extra, pip install -e '.[teach]'")
    from uwl.teach.app import check_pace
    from uwl.teach.session import LOG_NAME, make_plant, read_log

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
    from uwl.teach.serve import serve
    from uwl.teach.session import TeachingSession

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
    from uwl.cli.run import run_social, write_run
    if args.faithful and args.recipe not in (None, "thesis"):
        print(f"uwl run: --faithful is --recipe thesis; it cannot go with --recipe "
              f"{args.recipe}", file=sys.stderr)
        return 2
    name = "thesis" if args.faithful else args.recipe
    config = None if name is None else recipe(name).config(args.system)
    outcome = run_social(args.preference, args.system, args.walks, args.steps, args.seed,
                         config=config, hold=args.hold)
    name = outcome.report["preference"]
    out = args.out
    failed: OSError | None = None
    try:
        write_run(outcome, out, figures=not args.no_figures)
    except OSError as exc:  # checked up front, but a disk fills and folders vanish
        failed, out = exc, Path(tempfile.mkdtemp(prefix="uwl-run-"))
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
    if failed is not None:
        print(f"uwl: error: --out {args.out}: cannot write the results "
              f"({failed.strerror or failed}); they are in {out} instead", file=sys.stderr)
        return 1
    return 0








def check_engine(args: argparse.Namespace) -> None:
    from uwl.cli.parallel import use_engine

    use_engine(args.engine, args.address)


def _check_sweep(args: argparse.Namespace) -> None:
    """Check ``uwl sweep``'s spec, engine and output folder."""
    from uwl.cli.sweep import load_spec

    args.sweep = load_spec(args.spec)
    args.out = check_output_folder(args.out or Path("runs") / "sweep" / args.spec.stem)
    check_engine(args)


def _sweep(args: argparse.Namespace) -> int:
    from uwl.cli.parallel import default_jobs
    from uwl.cli.sweep import run_sweep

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
        from uwl.cli.bench_vs import bench_vs_cli

        return int(bench_vs_cli(args))
    from uwl.cli.bench import bench, format_bench, write_bench

    figures = bench(args.steps, args.walks, args.seed)
    print(format_bench(figures))
    if args.out:
        write_bench(figures, args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; bad input prints one line and returns exit code 2."""
    commands: dict[str, tuple[Callable[[argparse.Namespace], None],
                              Callable[[argparse.Namespace], int]]] = {
        "run": (_check_run, _run), "bench": (_check_bench, _bench),
        "teach": (_check_teach, _teach), "sweep": (_check_sweep, _sweep), **lab_commands()}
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
