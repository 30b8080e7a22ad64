"""Figures of ``uwl reproduce passing``: walks around the person with the zones drawn,
learning curves, and each person's comfort under the shared and their own learner."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from lab.reproduce.common import seed_dir
from plants.passing.plant import FAR_MM
from plants.passing.zones import Zones
from uwl.analysis.figures import new_figure, save_figure

COLOURS = {"uwl-shared": "tab:blue", "uwl-per-person": "tab:cyan", "uwl-default": "tab:gray",
           "rule": "tab:orange", "oracle": "tab:green", "sac": "tab:red"}


def draw_zones(ax: Any, zones: Zones) -> None:
    """Draw the intimate, personal and social zones' edges and the person.

    Parameters
    ----------
    ax
        The axes (person's frame, mm).
    zones
        The zones drawn.
    """
    t = np.linspace(-np.pi / 2, np.pi / 2, 100)
    for r, name, style in ((zones.intimate_mm, "intimate", "-"),
                           (zones.personal_mm, "personal", "--"),
                           (zones.social_mm, "social", ":")):
        a = r + zones.bodies_mm
        front = np.c_[zones.front * a * np.cos(t), a * np.sin(t)]
        back = np.c_[-zones.back * a * np.cos(t[::-1]), a * np.sin(t[::-1])]
        ring = np.vstack([front, back, front[:1]])
        ax.plot(*ring.T, style, color="k", lw=0.8, label=f"{name} zone (Hall)")
    ax.plot(0, 0, "k>", ms=9)
    ax.axvline(FAR_MM, color="tab:purple", lw=0.8, label="far side")


def paths_figure(out: Path, seed: int, walks: int) -> Path:
    """The first and last walks of each method on both plants, around the person."""
    data = np.load(seed_dir(out, seed) / "paths.npz")
    fig = new_figure(13.0, 5.2)
    axes = fig.subplots(2, 3, sharex=True, sharey=True)
    panels = (("uwl-shared", (1, 2, 3), "uwl, shared: walks 1-3"),
              ("uwl-shared", (walks - 2, walks - 1, walks), f"uwl, shared: walks "
               f"{walks - 2}-{walks}"),
              ("rule+oracle", (walks - 2, walks - 1, walks), f"rule and oracle: walks "
               f"{walks - 2}-{walks}"))
    for row, kind in enumerate(("ideal", "robot")):
        for col, (method, chosen, title) in enumerate(panels):
            ax = axes[row, col]
            draw_zones(ax, Zones())
            methods = ("rule", "oracle") if method == "rule+oracle" else (method,)
            for m in methods:
                for w in chosen:
                    key = f"{kind}__{m}__{w}"
                    if key in data:
                        p = data[key]
                        ax.plot(p[:, 0], p[:, 1], color=COLOURS[m], lw=1.2, alpha=0.85,
                                label=m if w == chosen[0] else None)
                        ax.plot(*p[0], "o", color=COLOURS[m], ms=3)
            ax.set_title(f"{kind}: {title}", fontsize=9)
            ax.set_xlim(-3000, 10500)
            ax.set_ylim(-2000, 2000)
            ax.set_aspect("equal")
            if row == 1:
                ax.set_xlabel("ahead of the person (mm)")
            if col == 0:
                ax.set_ylabel("left of the person (mm)")
    handles, labels = [], []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="outside lower center", ncol=7, fontsize=8)
    fig.suptitle(f"Passing a person walking to +x (seed {seed}); each walk meets its own "
                 "person, the zones drawn are Hall's with front 1.5, back 1.0", fontsize=10)
    return save_figure(fig, out / "passing-paths.png")


def walks_figure(path: Path, paths: dict[int, np.ndarray], title: str) -> Path:
    """Every walk of one run around the person, the early ones pale.

    Parameters
    ----------
    path
        The PNG to write.
    paths
        Each walk's true path, by walk number.
    title
        What ran.

    Returns
    -------
    Path
        The PNG.
    """
    fig = new_figure(9.0, 3.8)
    ax = fig.add_subplot()
    draw_zones(ax, Zones())
    n = max(paths) if paths else 1
    for w, p in sorted(paths.items()):
        ax.plot(p[:, 0], p[:, 1], color="tab:blue", lw=1.0, alpha=0.15 + 0.85 * w / n)
    ax.set_xlim(-3000, 10500)
    ax.set_ylim(-2000, 2000)
    ax.set_aspect("equal")
    ax.set_xlabel("ahead of the person (mm)")
    ax.set_ylabel("left of the person (mm)")
    ax.set_title(f"Every walk, the later darker ({title})", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    return save_figure(fig, path)


def learning_figure(out: Path, curves: dict[str, Any], seeds: int) -> Path:
    """Success and comfort per walk, over seeds, for every method on both plants."""
    fig = new_figure(11.0, 7.0)
    axes = fig.subplots(2, 2, sharex=True)
    for col, kind in enumerate(("ideal", "robot")):
        for key, c in curves.items():
            k, m = key.split("/")
            if k != kind:
                continue
            w = np.arange(1, len(c["success"]) + 1)
            succ = np.array([np.nan if v is None else v for v in c["success"]], dtype=float)
            axes[0, col].plot(w, succ, color=COLOURS[m], label=m)
            axes[1, col].plot(w, c["comfort"], color=COLOURS[m], label=m)
        axes[0, col].set_title(f"{kind}: success (passed, no intrusion), share of seeds",
                               fontsize=9)
        axes[1, col].set_title(f"{kind}: comfort at the worst moment, mean over seeds",
                               fontsize=9)
        axes[1, col].set_xlabel("walk (meeting) in the corridor's sequence")
        for ax in axes[:, col]:
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"Learning to pass, taught by a sequence of people ({seeds} seeds; SAC "
                 "on fewer, its first walks)", fontsize=10)
    return save_figure(fig, out / "passing-learning.png")


def people_figure(out: Path, summary: dict[str, Any]) -> Path:
    """Each person's mean comfort: the shared learner against their own learner."""
    fig = new_figure(9.0, 4.2)
    axes = fig.subplots(1, 2)
    for ax, kind in zip(axes, ("ideal", "robot"), strict=True):
        pairs = summary[f"{kind}_per_person"]["pairs"]
        ax.scatter(pairs["own_comfort"], pairs["shared_comfort"], s=10, alpha=0.6)
        ax.plot([0, 1], [0, 1], "k--", lw=0.8)
        ax.set_xlabel("comfort, their own learner")
        ax.set_ylabel("comfort, the shared learner")
        ax.set_title(f"{kind}: each person, mean over their meetings", fontsize=9)
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
    return save_figure(fig, out / "passing-people.png")


def draw_all(out: Path, seed: int, summary: dict[str, Any], budget: Any) -> list[Path]:
    """Every figure of the protocol.

    Parameters
    ----------
    out
        The protocol's folder.
    seed
        The representative seed, whose walks are drawn.
    summary
        The summary (its curves and per-person comfort).
    budget
        The budget (the walks).

    Returns
    -------
    list of Path
        The PNGs written.
    """
    seeds = summary.get("seeds_run", 0)
    return [paths_figure(out, seed, budget.walks),
            learning_figure(out, summary["curves"], seeds),
            people_figure(out, summary)]
