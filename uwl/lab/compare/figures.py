"""The learning-curve figure of ``uwl compare``.

Left: the success rate over the last 10 walks (fewer at the start) against the
environment steps taken (log scale), one thin line per seed, one colour per method, a dot
where a run became competent. Right: the cumulative regret over the first walks against the walk.
Drawn on its own Agg figure; writes a PNG and returns its path.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from uwl.analysis.competence import walks_to_competence
from uwl.lab.compare.runs import ALL_METHODS, Budget, MethodRun

DPI = 100
COLOURS = {"uwl-AR": "#1b6ca8", "lri": "#8c564b", "tamer": "#9467bd", "coach": "#e377c2",
           "sac": "#d62728", "sac-tuned": "#ff9896",
           "ppo": "#2ca02c", "ppo-tuned": "#98df8a", "oracle": "#000000"}
WINDOW = 10


def plot_learning_curves(runs: dict[str, list[MethodRun]], path: Path, preference: str,
                         budget: Budget) -> Path:
    """Success per window against env steps, and cumulative regret against walks."""
    fig = Figure(figsize=(9.0, 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for j, method in enumerate(ALL_METHODS):
        colour = COLOURS[method]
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
                left.plot([ends[c - 1]], [1.03 + 0.012 * j], "o", color=colour, ms=3)
            regret = np.cumsum([w.regret for w in run.walks[:budget.regret_walks]])
            if regret.size:
                right.plot(np.arange(1, regret.size + 1), regret, color=colour, lw=1.0,
                           alpha=0.8, label=method if k == 0 else None)
    left.set_xscale("log")
    left.set_xlabel("environment steps")
    left.set_ylabel(f"success over the last {WINDOW} walks")
    left.set_ylim(-0.03, 1.12)
    left.set_title(f"{preference}: learning curves (dot: competent)", fontsize=9)
    left.legend(fontsize=7, loc="center left")
    right.set_yscale("log")
    right.set_xlabel("walk")
    right.set_ylabel("cumulative regret Σ (r_max - r)")
    right.set_title(f"regret over the first {budget.regret_walks} walks", fontsize=9)
    right.legend(fontsize=7, loc="lower right")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path
