"""``docs/teachers.md``: the robustness table of ``uwl reproduce teachers``, generated.

Run ``python -m lab.docgen.teachers RUN_FOLDER docs/teachers.md`` after
``uwl reproduce teachers --out RUN_FOLDER``; every figure on the page comes from the run's
``summary.json``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from lab.docgen import pages
from lab.docgen.format import trimmed
from lab.reproduce.teachers import CHANGE, METHODS, PEOPLE
from uwl.checkpoint import atomic_write_bytes

PLACES = {
    "one-peak": "one peak behind on the left at [-900, 600] mm, 10 reward steps, a plateau "
                "of a quarter of the slope, about 90% of the map flat",
    "corridor": "the corridor's upper half, y ≥ 0: the person wants the robot at "
                "[-700, 700] mm, on a slope of 10 steps that covers nearly all of the half, "
                "so the map is many narrow flat bands",
}
"""What each preference asks, in words."""


def ratio_text(name: str, a: float | None, b: float | None, what: str,
               budget: int | None = None) -> str:
    """How many times uwl's ``a`` the method ``name`` needs (``b``), in words.

    Parameters
    ----------
    name
        The method compared with uwl.
    a, b
        uwl's and the method's median (walks or clicks); ``None`` where it never got there.
    what
        What ``a`` and ``b`` count.
    budget
        The walks a phase had: where ``name`` never got there, the least ratio that
        implies (more than ``budget`` walks against uwl's ``a``).

    Returns
    -------
    str
        The sentence's end.
    """
    if a is None:
        return "no ratio: uwl did not become competent on the median seed"
    if b is None:
        bound = ("" if budget is None or not a else
                 f"; it needs more than the {budget} walks, so at least "
                 f"{budget / a:.2f} times uwl's")
        return (f"{name} did not become competent on the median seed (uwl: {trimmed(a, 1)} "
                f"{what}{bound})")
    return f"{name} needs {b / a:.2f} times uwl's {what} ({trimmed(b, 1)} against {trimmed(a, 1)})"


def page(summary: dict[str, Any]) -> str:
    """The page's Markdown, from a ``teachers`` summary and ``templates/teachers.md.j2``.

    Parameters
    ----------
    summary
        What ``uwl reproduce teachers`` wrote to ``summary.json``.

    Returns
    -------
    str
        The page.
    """
    return pages.render("teachers.md.j2", s=summary, PLACES=PLACES, METHODS=METHODS,
                        PEOPLE=PEOPLE, CHANGE=CHANGE, ratio_text=ratio_text,
                        clicks_ratio_text=clicks_ratio_text)


def clicks_ratio_text(u: dict[str, Any], t: dict[str, Any]) -> str:
    """TAMER's clicks to competence against uwl's, in words, judged on the median seed.

    Parameters
    ----------
    u, t
        uwl's and TAMER's cells of the table (:func:`lab.reproduce.teachers.summarise`).

    Returns
    -------
    str
        The sentence's end: the ratio of the medians, or, where TAMER's median seed never
        became competent, that and the seeds that did named apart.
    """
    a, b = u["clicks_to_competence"]["median"], t["clicks_to_competence"]["median"]
    if t["walks_to_competence_median"] is not None or b is None:
        return ratio_text("TAMER", a, b, "clicks")
    text = ratio_text("TAMER", a, None, "clicks")
    if a is None:
        return text
    return (f"{text}; on the {trimmed(t['competent_share'] * 100, 0)}% of seeds where it did, "
            f"it needed a median {trimmed(b, 1)} clicks, {b / a:.2f} times uwl's")


def write_page(run: Path, out: Path) -> Path:
    """Write the page from a run folder's ``summary.json``.

    Parameters
    ----------
    run
        The folder ``uwl reproduce teachers --out`` wrote.
    out
        The page to write.

    Returns
    -------
    Path
        ``out``.
    """
    summary = json.loads((run / "summary.json").read_text())
    atomic_write_bytes(out, page(summary).encode())
    return out


if __name__ == "__main__":  # pragma: no cover - a command line
    print(write_page(Path(sys.argv[1]), Path(sys.argv[2])))
