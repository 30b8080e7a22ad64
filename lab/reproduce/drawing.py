"""Figures of the reproduction protocols that :mod:`uwl.analysis.figures` does not draw.

- :func:`plot_implied_reward`: the reward beside the integrated output surface (Fig. 5-4,
  6-4, 6-17).
- :func:`plot_success_by_walk`: the share of seeds whose walk succeeded, walk by walk.
- :func:`plot_walk_comparison`: outputs, reward and error of one walk under several
  systems (Fig. 6-13).

Like :mod:`uwl.analysis.figures`, each draws on its own Agg figure, writes a PNG and returns
its path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from uwl.analysis.figures import new_figure, save_figure
from uwl.analysis.integrate import ImpliedReward
from uwl.checks import FloatArray

DPI = 110
"""Resolution of the written PNGs (dots per inch)."""
_SYSTEM_STYLE = {"A": ("tab:blue", "-"), "R": ("tab:red", "-"), "AR": ("k", "-")}


def plot_implied_reward(implied: Sequence[ImpliedReward], titles: Sequence[str],
                        path: str | Path, labels: tuple[str, str] = ("x (mm)", "y (mm)")
                        ) -> Path:
    """The reward surface beside one or more integrated output surfaces (Fig. 5-4).

    The first panel is the reward of the first surface; each further panel is an
    integrated, normalised output surface with contour lines every 0.1 and at 0.98 (the
    thesis's Fig. 5-4(b) line), its correlation with the reward over the slope in the title.
    """
    if not implied or len(implied) != len(titles):
        raise ValueError("give one title per implied surface, and at least one surface")
    fig = new_figure(3.3 * (len(implied) + 1), 3.4)
    axes = fig.subplots(1, len(implied) + 1, sharey=True)
    first = implied[0]
    X, Y = first.grid.mesh()
    steps = np.unique(np.round(first.reward, 9))
    edges = np.concatenate([[steps[0] - 0.05], (steps[1:] + steps[:-1]) / 2,
                            [steps[-1] + 0.05]]) if len(steps) > 1 else np.array([-0.5, 0.5])
    axes[0].contourf(X, Y, first.reward, levels=edges, cmap="Greys")
    axes[0].set_title("reward $r(x)$", fontsize=10)
    for ax, item, title in zip(axes[1:], implied, titles, strict=True):
        Xi, Yi = item.grid.mesh()
        ax.contourf(Xi, Yi, item.surface, levels=np.linspace(0, 1, 11), cmap="viridis")
        lines = ax.contour(Xi, Yi, item.surface, levels=[0.5, 0.9, 0.98], colors="w",
                           linewidths=0.7)
        ax.clabel(lines, fontsize=6, fmt="%.2f")
        ax.contour(Xi, Yi, item.reward, levels=[1e-9], colors="tab:red", linewidths=0.8,
                   linestyles="--")
        corr = "n/a" if not np.isfinite(item.correlation) else f"{item.correlation:.2f}"
        ax.set_title(f"{title}\ncorrelation on the slope {corr}", fontsize=9)
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_xlabel(labels[0])
    axes[0].set_ylabel(labels[1])
    fig.suptitle("integrated output surface, normalised to [0, 1] (red dashes: edge of the "
                 "reward slope)", fontsize=9)
    return save_figure(fig, path, DPI)


def plot_success_by_walk(success: Sequence[Sequence[bool]], path: str | Path,
                         phases: Sequence[tuple[int, str]] = (), title: str = "") -> Path:
    """The share of seeds whose walk succeeded, for each walk index (walks from 1).

    ``success[s][w]`` is seed ``s``'s walk ``w + 1``; ``phases`` marks where a phase begins
    (its first walk index and its name).
    """
    table: NDArray[np.float64] = np.asarray(success, dtype=np.float64)
    if table.ndim != 2 or table.size == 0:
        raise ValueError("success must be a non-empty seeds x walks table")
    walks = np.arange(1, table.shape[1] + 1)
    fig = new_figure(7.0, 3.0)
    ax = fig.subplots()
    ax.bar(walks, table.mean(axis=0), width=0.85, color="0.55")
    for first, name in phases:
        ax.axvline(first - 0.5, color="tab:red", linestyle="--", linewidth=0.9)
        ax.text(first - 0.3, 1.02, name, color="tab:red", fontsize=8, va="bottom")
    ax.set_ylim(0, 1.12)
    ax.set_xlim(0.4, walks[-1] + 0.6)
    ax.set_xlabel("walk")
    ax.set_ylabel("share of seeds\nthat succeeded")
    ax.set_title(title or f"{table.shape[0]} seeds", fontsize=10)
    ax.grid(True, axis="y", color="0.9")
    return save_figure(fig, path, DPI)


def plot_walk_comparison(traces: Mapping[str, Mapping[str, FloatArray]], path: str | Path,
                         title: str = "") -> Path:
    """Outputs, reward and error of one walk under several systems, step by step (Fig. 6-13).

    ``traces[system]`` holds ``"y"`` (T, 2) outputs in units of K, ``"reward"`` (T,) and
    ``"mse"`` (T, 2), the training set's mean squared error per axis network; with
    ``"probe"`` (T,), which moves were probes, those are marked on the reward.
    """
    if not traces:
        raise ValueError("traces is empty")
    fig = new_figure(8.0, 8.0)
    axes = fig.subplots(5, 1, sharex=True, height_ratios=[1, 1, 0.8, 1, 1])
    names = ["(a) X output / K", "(b) Y output / K", "(c) reward (x: probes)",
             "(d) MSE, X network",
             "(e) MSE, Y network"]
    for system, trace in traces.items():
        colour, style = _SYSTEM_STYLE.get(system, ("tab:green", "-"))
        label = {"AR": "A-R"}.get(system, system)
        y, reward, mse = trace["y"], trace["reward"], trace["mse"]
        steps = np.arange(1, len(reward) + 1)
        axes[0].plot(steps, y[:, 0], style, color=colour, linewidth=0.8, label=label)
        axes[1].plot(steps, y[:, 1], style, color=colour, linewidth=0.8)
        axes[2].plot(steps, reward, style, color=colour, linewidth=0.8)
        if "probe" in trace:
            probed = np.asarray(trace["probe"], dtype=bool)
            axes[2].scatter(steps[probed], reward[probed], marker="x", s=10,
                            color=colour, linewidths=0.7)
        for i in (0, 1):
            col = np.where(mse[:, i] > 0, mse[:, i], np.nan)
            axes[3 + i].plot(steps, col, style, color=colour, linewidth=0.8)
    for ax, name in zip(axes, names, strict=True):
        ax.set_ylabel(name, fontsize=8)
        ax.grid(True, color="0.92")
    for ax in axes[3:]:
        ax.set_yscale("log")
    axes[2].set_ylim(-0.05, 1.05)
    axes[0].legend(loc="upper right", fontsize=8, ncols=len(traces))
    axes[-1].set_xlabel("step of the walk")
    if title:
        axes[0].set_title(title, fontsize=10)
    return save_figure(fig, path, DPI)
