"""The learning-curve figure of ``uwl compare``.

Left: the success rate over the last 10 walks (fewer at the start) against the
environment steps taken (log scale), one thin line per seed, one colour per method, a dot
where a run became competent. Right: the cumulative regret over the first walks against the walk.

A method whose rows were read back from an earlier ``comparison.json`` (``--reuse`` of
:mod:`lab.docgen.comparison`) has no per-walk record, only what that file keeps per
seed: it is drawn from those rows (:func:`stored_curves`), on the left as its success per
block of 10 walks (walks 1-10, 11-20, ...), a dashed line with a marker where each block
ends, and on the right as one marker, its regret over all the regret's walks, at the last
of them. Drawn on its own Agg figure; writes a PNG and returns its path.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from lab.compare.runs import ALL_METHODS, Budget, MethodRun
from uwl.analysis.competence import walks_to_competence
from uwl.checks import FloatArray

DPI = 100
COLOURS = {"uwl-AR": "#1b6ca8", "lri": "#8c564b", "tamer": "#9467bd", "coach": "#e377c2",
           "sac": "#d62728", "sac-tuned": "#ff9896",
           "ppo": "#2ca02c", "ppo-tuned": "#98df8a", "oracle": "#000000"}
WINDOW = 10


@dataclass(frozen=True)
class StoredCurve:
    """One seed's learning curve as a ``comparison.json`` keeps it, without its walks."""

    seed: int
    steps: FloatArray
    """The environment steps at the end of each block of :data:`WINDOW` walks."""
    rates: FloatArray
    """The success rate of each block (its ``window_success``)."""
    competent_at: int | None
    """Its ``steps_to_competence``; ``None`` when it never became competent."""
    regret: float | None
    """Its ``regret_40``, the regret over walks 1 to the budget's ``regret_walks``."""


def stored_curves(rows: Mapping[str, Any], budget: Budget) -> list[StoredCurve]:
    """The learning curves of a method's stored per-seed rows, one per seed.

    Every walk of the comparison is ``budget.steps`` long unless the plant fails, so block
    ``i`` (walks ``10 i - 9 .. 10 i``) ends at ``10 i`` walks of that length. A run's
    ``env_steps_run / walks_run`` is used instead only where it is shorter (walks that
    ended in a fall): where it is longer, the surplus is steps no walk finished (PPO's last
    rollout runs on past the last walk, 100,352 steps for 250 walks).

    Parameters
    ----------
    rows
        A method's entry in ``comparison.json``: one item per seed in each of ``seeds``,
        ``window_success``, ``walks_run``, ``env_steps_run``, ``steps_to_competence`` and
        ``regret_40``.
    budget
        The comparison's budget.

    Returns
    -------
    list of StoredCurve
        In the order of ``rows["seeds"]``.
    """
    out = []
    for i, seed in enumerate(rows["seeds"]):
        walks, steps = int(rows["walks_run"][i]), float(rows["env_steps_run"][i])
        per_walk = min(float(budget.steps), steps / walks) if walks else float(budget.steps)
        rates = np.asarray(rows["window_success"][i], dtype=np.float64)
        ends = WINDOW * per_walk * np.arange(1, rates.size + 1, dtype=np.float64)
        competent, regret = rows["steps_to_competence"][i], rows["regret_40"][i]
        out.append(StoredCurve(int(seed), ends, rates,
                               None if competent is None else int(competent),
                               None if regret is None else float(regret)))
    return out


def plot_learning_curves(runs: dict[str, list[MethodRun]], path: Path, preference: str,
                         budget: Budget, stored: Mapping[str, Mapping[str, Any]] | None = None
                         ) -> Path:
    """Success per window against env steps, and cumulative regret against walks.

    Parameters
    ----------
    runs
        Per method, its runs, drawn walk by walk.
    path
        The PNG to write.
    preference
        The preference's name, for the titles.
    budget
        The comparison's budget.
    stored
        Per method read back instead of run, its rows in an earlier ``comparison.json``
        (:func:`stored_curves`); a method in both is drawn from ``runs``.

    Returns
    -------
    Path
        ``path``.
    """
    fig = Figure(figsize=(10.5, 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    last, stored = budget.regret_walks, stored or {}
    for j, method in enumerate(ALL_METHODS):
        colour, dot_y = COLOURS[method], 1.03 + 0.012 * j
        for k, run in enumerate(runs.get(method, [])):
            flags = np.array([w.success for w in run.walks], dtype=np.float64)
            if not flags.size:
                continue
            ends = np.cumsum([w.steps for w in run.walks])
            sums = np.cumsum(flags)
            lagged = np.concatenate([np.zeros(WINDOW), sums[:-WINDOW]])[:flags.size]
            rates = (sums - lagged) / np.minimum(np.arange(1, flags.size + 1), WINDOW)
            label = method if k == 0 else None
            left.plot(ends, rates, color=colour, lw=1.0, alpha=0.8, label=label)
            c = walks_to_competence(flags.astype(bool).tolist())
            if c is not None:
                left.plot([ends[c - 1]], [dot_y], "o", color=colour, ms=3)
            regret = np.cumsum([w.regret for w in run.walks[:last]])
            if regret.size:
                right.plot(np.arange(1, regret.size + 1), regret, color=colour, lw=1.0,
                           alpha=0.8)
        if runs.get(method) or method not in stored:
            continue
        for k, curve in enumerate(stored_curves(stored[method], budget)):
            label = f"{method} (read back)" if k == 0 else None
            left.plot(curve.steps, curve.rates, color=colour, lw=0.9, ls="--", marker=".",
                      ms=4, alpha=0.8, label=label)
            if curve.competent_at is not None:
                left.plot([curve.competent_at], [dot_y], "o", color=colour, ms=3)
            if curve.regret is not None:
                right.plot([last], [curve.regret], "D", color=colour, ms=4, mfc="none",
                           alpha=0.9)
    left.set_xscale("log")
    left.set_xlabel("environment steps")
    left.set_ylabel(f"success over the last {WINDOW} walks")
    left.set_ylim(-0.03, 1.04 + 0.012 * len(ALL_METHODS))
    left.set_title(f"{preference}: learning curves (dot: competent)", fontsize=9)
    right.set_yscale("log")
    right.set_xlim(0, last + 2)
    right.set_xlabel("walk")
    right.set_ylabel("cumulative regret Σ (r_max - r)")
    right.set_title(f"regret over the first {last} walks", fontsize=9)
    handles, labels = left.get_legend_handles_labels()
    if any(label.endswith("(read back)") for label in labels):
        handles += [Line2D([], [], color="#555555", lw=0.9, ls="--", marker=".", ms=4),
                    Line2D([], [], color="#555555", ls="none", marker="D", ms=4, mfc="none")]
        labels += [f"read back: success\nper block of {WINDOW} walks",
                   f"read back: regret\nover walks 1-{last}"]
    if handles:
        fig.legend(handles, labels, loc="outside right center", fontsize=7)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path
