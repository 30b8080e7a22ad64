"""Finding the lab: the thesis's protocols, the comparison and the page generators.

The lab lives in the repository's top-level ``lab/`` folder, beside ``uwl/`` and ``plants/``,
and the wheel does not ship it (as river keeps its benchmarks and Stable-Baselines3 its zoo
apart). ``uwl reproduce``, ``uwl compare`` and ``uwl pass`` need it, so they work from a
checkout: an editable install, or a command run from the repository's root.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from uwl.errors import UwlInputError

LAB_VERBS = ("reproduce", "compare", "pass")
"""The sub-commands that run the lab's protocols, and so need a checkout."""


def _is_lab(root: Path) -> bool:
    return (root / "lab" / "__init__.py").is_file() and (root / "lab" / "reproduce").is_dir()


def checkout_root() -> Path | None:
    """The repository root that holds the lab, or ``None`` outside a checkout.

    Looked for beside the installed ``uwl`` package (an editable install), then in the
    working folder and its parents.
    """
    package = Path(__file__).resolve().parents[2]
    for root in (package, *Path.cwd().resolve().parents[::-1], Path.cwd().resolve()):
        if _is_lab(root):
            return root
    return None


def lab_available() -> bool:
    """Whether ``import lab`` gives uwl's lab, putting the checkout on the path if needed."""
    spec = importlib.util.find_spec("lab")
    if spec is not None and spec.origin is not None:
        return _is_lab(Path(spec.origin).resolve().parents[1])
    root = checkout_root()
    if root is None:
        return False
    sys.path.insert(0, str(root))
    importlib.invalidate_caches()
    return True


def require_lab(verb: str) -> None:
    """Make the lab importable for ``uwl VERB``, or say why it cannot be.

    Raises
    ------
    UwlInputError
        Outside a checkout of uwl's repository, where the lab is not installed.
    """
    if not lab_available():
        raise UwlInputError(
            f"uwl {verb} runs the lab's protocols, which live in the repository's lab/ "
            f"folder and are not installed with the package: run it from a checkout "
            f"(git clone, then pip install -e .)")


Command = tuple[Callable[[argparse.Namespace], None], Callable[[argparse.Namespace], int]]
"""A verb's check of its arguments, and its work."""


def _lab_cli() -> object | None:
    # the lab is loaded by name, as a plug-in: nothing shipped imports it
    return importlib.import_module("lab.cli") if lab_available() else None


def add_lab_parsers(sub: argparse._SubParsersAction[Any]
                    ) -> list[argparse.ArgumentParser]:
    """Add the lab's verbs to the command; returns the parsers that take an engine.

    Outside a checkout the verbs are still named, and say what they need when run.
    """
    lab = _lab_cli()
    if lab is not None:
        parsers: list[argparse.ArgumentParser] = lab.add_parsers(sub)  # type: ignore[attr-defined]
        return parsers
    for verb in LAB_VERBS:
        stub = sub.add_parser(verb, help="(from a checkout of uwl's repository)")
        stub.add_argument("rest", nargs=argparse.REMAINDER)
    return []


def _needs_checkout(args: argparse.Namespace) -> None:
    require_lab(args.command)


def _never(args: argparse.Namespace) -> int:  # pragma: no cover - its check always raises
    raise AssertionError(args.command)


def lab_commands() -> dict[str, Command]:
    """The lab's verbs: their checks and work, or checks that say a checkout is needed."""
    lab = _lab_cli()
    if lab is not None:
        commands: dict[str, Command] = lab.COMMANDS  # type: ignore[attr-defined]
        return commands
    return {verb: (_needs_checkout, _never) for verb in LAB_VERBS}
