"""What a teaching session leaves behind: its feedback statistics and figures.

The figures are the learner's output surface (:func:`uwl.analysis.figures.plot_output_surface`,
over the reference's reward), the learning curve against the reference
(:func:`uwl.analysis.figures.plot_learning_curve`) and the person's comments per 100 steps
beside the thesis's users' (6.5: 8.4 comments, 2.4 rewarding and 6.0 penalising).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from uwl.analysis.figures import new_figure, plot_learning_curve, plot_output_surface, save_figure
from uwl.teach.session import THESIS_RATES, FeedbackStats, TeachingSession

FIGURES = ("output-surface.png", "learning-curve.png", "feedback.png")


def plot_feedback(stats: FeedbackStats, path: str | Path) -> Path:
    """Bars of the person's comments per 100 steps beside the thesis's users'.

    Parameters
    ----------
    stats
        The session's counts.
    path
        Where to write the PNG.

    Returns
    -------
    Path
        The file written.
    """
    rates = stats.per_100()
    names = list(THESIS_RATES)
    at = np.arange(len(names), dtype=np.float64)
    fig = new_figure(6.0, 3.6)
    ax = fig.subplots()
    ax.bar(at - 0.2, [rates[n] for n in names], 0.4, color="tab:blue", label="this session")
    ax.bar(at + 0.2, [THESIS_RATES[n] for n in names], 0.4, color="0.7",
           label="the thesis's users (6.5)")
    ax.set_xticks(at, [f"{n}" for n in names])
    ax.set_ylabel("per 100 steps")
    ax.set_title(f"{stats.rewarding + stats.penalising} comments over {stats.steps} steps")
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", color="0.92", linewidth=0.6)
    return save_figure(fig, path)


def write_report(session: TeachingSession) -> dict[str, Any]:
    """End the walk under way and write the statistics and figures into the session's folder.

    Parameters
    ----------
    session
        The session.

    Returns
    -------
    dict
        ``stats`` (counts and rates per 100 steps, the thesis's beside them), ``walks`` (each
        ended walk's score, with a reference) and ``figures`` (the names written).
    """
    session.end_walk()
    folder = session.folder
    folder.mkdir(parents=True, exist_ok=True)
    stats = session.stats()
    written = [plot_output_surface(session.learner, folder / FIGURES[0]).name]
    scored = session.reference is not None and bool(session.results)
    if scored:
        written.append(plot_learning_curve(session.results, folder / FIGURES[1]).name)
    written.append(plot_feedback(stats, folder / FIGURES[2]).name)
    summary = {"stats": {"steps": stats.steps, "rewarding": stats.rewarding,
                         "penalising": stats.penalising, "per_100": stats.per_100(),
                         "thesis_per_100": THESIS_RATES},
               "reference": session.reference,
               "walks": [r.to_json("_mm") for r in session.results] if scored else [],
               "figures": written}
    (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return summary
