"""Figures of ``uwl reproduce ch4-rl``: Fig. 4-5 (convergence against D) and Fig. 4-8/4-9
(the secondary scoring surface beside the reward surface).

Each function draws on its own Agg figure, writes a PNG and returns its path.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from uwl.analysis.figures import new_figure, save_figure
from uwl.checks import FloatArray
from uwl.plant import Plant

DPI = 110


def plot_convergence(per_distance: dict[str, Any], path: Path, walks: int) -> Path:
    """Fig. 4-5: the mean over states of ``max_a P(a|p)`` after ``walks`` walks against D;
    squares are the means over seeds, bars one standard deviation over seeds, the grey band
    the mean spread over the states."""
    ds = sorted(int(d) for d in per_distance)
    mean = np.array([per_distance[str(d)]["convergence"]["mean"] for d in ds])
    sd = np.array([per_distance[str(d)]["convergence"]["std"] for d in ds])
    spread = np.array([per_distance[str(d)]["convergence_spread_over_states"]["mean"]
                       for d in ds])
    fig = new_figure(4.6, 3.2)
    ax = fig.add_subplot()
    ax.fill_between(ds, mean - spread, np.minimum(mean + spread, 1.0), color="0.88",
                    label="± spread over states")
    ax.errorbar(ds, mean, yerr=sd, fmt="s", color="k", capsize=4, label="mean ± sd over seeds")
    ax.set_xticks(ds)
    ax.set_xlabel("neighbour distance D (states)")
    ax.set_ylabel("mean over states of max_a P(a|p)")
    ax.set_ylim(0.0, 1.05)
    ax.set_title(f"Convergence after {walks} walks (cf. Fig. 4-5)", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    return save_figure(fig, path, DPI)


def plot_secondary(plant: Plant, scores: FloatArray, path: Path, title: str) -> Path:
    """Fig. 4-8/4-9: the reward surface and the secondary scoring surface, as contours."""
    res = scores.shape[0]
    lo, hi = plant.state_low, plant.state_high
    xs = np.linspace(lo[0], hi[0], res + 1)
    ys = np.linspace(lo[1], hi[1], res + 1)
    cx, cy = (xs[:-1] + xs[1:]) / 2, (ys[:-1] + ys[1:]) / 2
    reward = np.array([[plant.reward(np.array([x, y])) for y in cy] for x in cx])
    fig = new_figure(7.6, 3.4)
    levels = np.linspace(0.0, 1.0, 21)  # fine steps: rs descends by (1 - ηs) per state
    for k, (data, name) in enumerate([(reward, "reward surface r"),
                                      (scores, f"secondary surface rs: {title}")]):
        ax = fig.add_subplot(1, 2, k + 1)
        cs = ax.contourf(cx, cy, data.T, levels=levels, cmap="viridis")
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=8)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
    fig.colorbar(cs, ax=fig.axes, shrink=0.8, label="score")
    return save_figure(fig, path, DPI)
