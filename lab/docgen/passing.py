"""The passing report: ``docs/passing.md`` and its figures, from ``uwl reproduce passing``.

Reads ``RUNS/summary.json``, copies the figures and writes the page; nothing in it is typed
in by hand but the targets, which were set before the runs (:data:`TARGETS`). To rebuild
it::

    nice -n 10 uwl reproduce passing --seeds 20 --out runs/passing
    python -m lab.docgen.passing --runs runs/passing
"""

from __future__ import annotations

import argparse
import json
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lab.docgen import pages
from lab.docgen.format import meets
from uwl.checkpoint import atomic_write_bytes

FIGURES = ("passing-paths.png", "passing-learning.png", "passing-people.png")
METHOD_NAMES = {"uwl-shared": "uwl, one learner shared by all people",
                "uwl-per-person": "uwl, one learner per person",
                "uwl-default": "uwl, shared, default probes",
                "rule": "fixed proxemic rule", "oracle": "oracle", "sac": "SAC (SB3)"}


@dataclass(frozen=True)
class Target:
    """A target the page set before the runs."""

    name: str
    """What is measured, as the page says it."""
    plant: str
    """``"ideal"`` or ``"robot"``."""
    method: str
    """Whose number."""
    key: str
    """Which number: a key of the second half's summary, or a special one."""
    bound: float
    """The bound."""
    at_least: bool
    """Whether the number must be at least the bound (else at most)."""
    relative_to: str | None = None
    """A method whose number, plus ``bound``, is the bound instead."""


TARGETS = (
    Target("success, second half of the walks", "ideal", "uwl-shared", "success_rate", 0.9, True),
    Target("success, second half of the walks", "robot", "uwl-shared", "success_rate", 0.8, True),
    Target("intrusion rate (walks with any intimate-zone entry), second half", "ideal",
           "uwl-shared", "intrusion_rate", 0.05, False),
    Target("intrusion rate, second half of the walks", "robot", "uwl-shared",
           "intrusion_rate", 0.10, False),
    Target("mean comfort, second half, at least the oracle's less 0.05", "ideal",
           "uwl-shared", "comfort_mean", -0.05, True, "oracle"),
    Target("mean comfort, second half, at least the oracle's less 0.05", "robot",
           "uwl-shared", "comfort_mean", -0.05, True, "oracle"),
    Target("success, second half, at least the fixed rule's less 0.05", "ideal",
           "uwl-shared", "success_rate", -0.05, True, "rule"),
    Target("success, second half, at least the fixed rule's less 0.05", "robot",
           "uwl-shared", "success_rate", -0.05, True, "rule"),
    Target("walks to competence (median; 3 successes in a row)", "ideal", "uwl-shared",
           "walks_to_competence", 10, False),
    Target("clicks to competence (median)", "ideal", "uwl-shared", "clicks_to_competence",
           100, False),
    Target("per-person comfort, shared less own learner (median)", "ideal", "per-person",
           "comfort_shared_minus_own", -0.05, True),
    Target("per-person comfort, shared less own learner (median)", "robot", "per-person",
           "comfort_shared_minus_own", -0.05, True),
)
"""The targets, set before the runs."""


def _value(summary: dict[str, Any], plant: str, method: str, key: str) -> float | None:
    if method == "per-person":
        v = summary[f"{plant}_per_person"][key]["median"]
    elif key in ("walks_to_competence", "clicks_to_competence"):
        v = summary[plant][method][key]["median"]
    else:
        v = summary[plant][method]["second_half"][key]
        v = v["median"] if isinstance(v, dict) else v
    return None if v is None else float(v)


def verdicts(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """Each target's measured number, its bound and by how much it is missed.

    Parameters
    ----------
    summary
        The protocol's summary.

    Returns
    -------
    list of dict
        One per target: name, plant, measured, bound, met, miss (0 when met).
    """
    out = []
    for t in TARGETS:
        v = _value(summary, t.plant, t.method, t.key)
        bound: float | None = t.bound
        if t.relative_to is not None:
            ref = _value(summary, t.plant, t.relative_to, t.key)
            bound = None if ref is None else ref + t.bound
        if v is None or bound is None:
            out.append({"target": t, "measured": v, "bound": bound, "met": False,
                        "miss": None})
            continue
        met = meets(v, bound, t.at_least)
        out.append({"target": t, "measured": v, "bound": bound, "met": met,
                    "miss": 0.0 if met else abs(v - bound)})
    return out


def _sides(summary: dict[str, Any]) -> str:
    side = summary.get("shared_side")
    if not side:
        return ""
    n = len(side["ideal"]["right_share_per_seed"])
    parts = [f"{kind}: all of its second half on one side in {side[kind]['seeds_one_side']} "
             f"of {n} seeds, the right in {side[kind]['seeds_right']}, the left in "
             f"{side[kind]['seeds_left']}" for kind in ("ideal", "robot")]
    return " (" + "; ".join(parts) + ")"


def render(summary: dict[str, Any], figures: str) -> str:
    """The page's Markdown, from ``templates/passing.md.j2``.

    Parameters
    ----------
    summary
        The ``passing`` protocol's summary.
    figures
        The figures' folder, relative to the page.

    Returns
    -------
    str
        The page.
    """
    return pages.render("passing.md.j2", s=summary, figures=figures,
                        verdicts=verdicts(summary), sides=_sides(summary),
                        sac=summary["ideal"].get("sac"), robot_sac=summary["robot"].get("sac"),
                        METHOD_NAMES=METHOD_NAMES)


def main(argv: list[str] | None = None) -> None:
    """``python -m lab.docgen.passing``: write the page from the runs.

    Parameters
    ----------
    argv
        The arguments; the command line's by default.
    """
    parser = argparse.ArgumentParser(description="Write docs/passing.md from the runs.")
    parser.add_argument("--runs", type=Path, default=Path("runs/passing"))
    parser.add_argument("--doc", type=Path, default=Path("docs/passing.md"))
    parser.add_argument("--figures", type=Path, default=Path("docs/figures/passing"))
    args = parser.parse_args(argv)
    summary = json.loads((args.runs / "summary.json").read_text())
    args.figures.mkdir(parents=True, exist_ok=True)
    for f in FIGURES:
        if (args.runs / f).exists():
            shutil.copyfile(args.runs / f, args.figures / f)
    rel = Path("figures") / args.figures.name
    atomic_write_bytes(args.doc, render(summary, rel.as_posix()).encode())


if __name__ == "__main__":
    main()
