"""Figures of the robot protocols (Fig. 7-4 to 7-6, and the walking person's runs).

Each reads what its protocol stored under ``OUT/seed-S/`` and writes PNGs in ``OUT``; the
top view of a walk is also an animated GIF.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.patches import Circle

from lab.reproduce.common import seed_dir
from plants.pioneer.estimation import rotation
from plants.pioneer.sensor import TetherSensor
from plants.pioneer.spec import BODY_RADIUS_MM, PERSON_RADIUS_MM
from uwl.analysis.figures import new_figure, save_figure

TETHER_RANGE_MM = TetherSensor().range_mm
"""The tether's reach, |q| (mm), for the estimate-error figure."""


def moves_figure(out: Path, seed: int) -> Path:
    """Fig. 7-4: the robot's moves and the measured positions of a standing person."""
    d = np.load(seed_dir(out, seed) / "moves.npz")
    fig = new_figure(6.0, 4.5)
    ax = fig.add_subplot()
    ax.plot(*d["robot_true"].T, color="tab:blue", label="robot, true path")
    ax.plot(*d["robot_hat"].T, "--", color="tab:cyan", label="robot, dead-reckoned (VI-8)")
    ax.scatter(d["cloud"][:, 0], d["cloud"][:, 1], s=6, color="tab:red", alpha=0.5,
               label="person, as measured (App. V)")
    ax.plot(*d["truth"], "k*", ms=12, label="person, true")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm), the robot's start frame")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"Pre-defined moves beside a standing person (seed {seed})")
    ax.legend(fontsize=7, loc="upper left")
    return save_figure(fig, out / "fig7-4-moves.png")


def replay_figures(out: Path, seed: int) -> list[Path]:
    """Fig. 7-5 and 7-6: the replayed behaviour, (a) global and (b) in the person's frame,
    forwards only and backwards allowed, from both starts."""
    paths = []
    for mode, fig_no in (("forward", "7-5"), ("backward", "7-6")):
        fig = new_figure(9.0, 4.2)
        a, b = fig.subplots(1, 2)
        for where, colour in (("ahead-right", "tab:blue"), ("ahead-left", "tab:purple")):
            d = np.load(seed_dir(out, seed) / f"replay-{where}-{mode}.npz")
            a.plot(d["robot"][:, 0], d["robot"][:, 1], color=colour, label=f"robot, {where}")
            a.plot(*d["robot"][0, :2], "o", color=colour)
            b.plot(*d["p_hat"].T, color="tab:orange", lw=0.5, alpha=0.6)
            b.plot(*d["p_true"].T, color=colour, label=f"true p, {where}")
        a.plot(0, 0, "k>", ms=10, label="person, facing +x")
        a.set_title("(a) global view, " + ("forwards only" if mode == "forward"
                                           else "backwards allowed"))
        b.plot([], [], color="tab:orange", label="estimated p")
        b.plot(-900, 600, "g*", ms=12, label="taught position")
        b.plot(0, 0, "k>", ms=10)
        b.set_title("(b) in the person's frame")
        for ax in (a, b):
            ax.set_aspect("equal")
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            ax.legend(fontsize=6)
        fig.suptitle(f"Fig. {fig_no}: a pre-learnt behaviour replayed on the robot (seed {seed})")
        paths.append(save_figure(fig, out / f"fig{fig_no}-replay-{mode}.png"))
    return paths


def follow_figures(out: Path, seed: int, per_seed: list[dict[str, Any]], seeds: list[int],
                   switch: int, learners: tuple[str, ...] = (),
                   taught: tuple[str, ...] = ()) -> list[Path]:
    """The share of each walk's last steps at the top step, per arm (learning arms solid,
    taught ones dotted), the estimator's error over walk 1 and a top view of walk
    ``switch`` (the last before the person changes side)."""
    paths = []
    groups = [("learning online", [a for a in learners if a in per_seed[0]]),
              ("the taught displacement, nothing learnt", [a for a in taught
                                                           if a in per_seed[0]])]
    groups = [g for g in groups if g[1]] or [("arms", [a for a in per_seed[0]
                                                      if a != "key"])]
    fig = new_figure(10.0, 4.2)
    colours = plt_colours()
    for k, (title, arms) in enumerate(groups):
        ax = fig.add_subplot(1, len(groups), k + 1)
        for j, arm in enumerate(arms):
            share = np.array([[w["late_top_share"] for w in s[arm]["walks"]]
                              for s in per_seed], float)
            ax.plot(np.arange(1, share.shape[1] + 1), share.mean(axis=0), marker=".",
                    ms=3, color=colours[j % len(colours)], lw=1.0, label=arm)
        ax.axvline(switch + 0.5, color="gray", ls="--", lw=0.8, label="person changes side")
        ax.set_xlabel("walk")
        if k == 0:
            ax.set_ylabel(f"share of the last steps at the top step\n"
                          f"(mean of {len(seeds)} seeds)")
        ax.set_ylim(-0.02, 1.02)
        ax.legend(fontsize=6, loc="upper right")
        ax.set_title(f"Behind a walking person: {title}", fontsize=8)
    paths.append(save_figure(fig, out / "follow-success.png"))

    d = np.load(seed_dir(out, seed) / "walk1-robot-fast.npz")
    err = np.linalg.norm(d["p_hat"] - d["p_true"], axis=1)
    near = np.linalg.norm(d["p_true"], axis=1) < TETHER_RANGE_MM
    t = np.arange(len(err)) * 0.1
    fig = new_figure(7.0, 3.2)
    ax = fig.add_subplot()
    ax.plot(t, np.where(near, err, np.nan), lw=0.8, label="person within the tether's reach")
    ax.plot(t, np.where(near, np.nan, err), lw=0.8, color="tab:gray", label="out of reach")
    ax.set_yscale("log")
    ax.axhline(150.0, color="k", ls=":", label="the thesis's ±150 mm")
    if near.any():
        ax.axhline(float(np.median(err[near])), color="tab:red", ls="--",
                   label=f"median within reach {np.median(err[near]):.0f} mm")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("|estimated p - true p| (mm)")
    ax.set_title(f"The estimate's error over walk 1 behind a walking person (seed {seed})")
    ax.legend(fontsize=7)
    paths.append(save_figure(fig, out / "follow-estimate-error.png"))
    late = seed_dir(out, seed) / f"walk{switch}-robot-fast.npz"
    paths += _top_view(out, seed, np.load(late) if late.exists() else d,
                       switch if late.exists() else 1)
    return paths


def plt_colours() -> list[str]:
    """Matplotlib's ten default colours, for arms that need more than the cycle's order."""
    return [f"tab:{c}" for c in ("blue", "orange", "green", "red", "purple", "brown", "pink",
                                 "gray", "olive", "cyan")]


def _global(person: np.ndarray, p: np.ndarray) -> np.ndarray:
    g: np.ndarray = person[:2] + rotation(float(person[2])) @ p
    return g


def _top_view(out: Path, seed: int, d: Any, walk: int = 1) -> list[Path]:
    robot, person, p_hat = d["robot"], d["person"], d["p_hat"]
    goal = np.array([-700.0, 700.0])
    est = np.array([_global(person[i], p_hat[i]) for i in range(len(p_hat))])
    taught = np.array([_global(person[i], goal) for i in range(len(person))])
    fig = new_figure(6.5, 5.0)
    ax = fig.add_subplot()
    ax.plot(*person[:, :2].T, color="k", lw=1, label="person")
    ax.plot(*robot[:, :2].T, color="tab:blue", lw=1, label="robot")
    ax.plot(*est.T, color="tab:orange", lw=0.5, alpha=0.7, label="robot, as estimated")
    ax.plot(*taught.T, color="tab:green", lw=0.5, ls=":", label="taught position")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"Top view of walk {walk}, the fast robot learning (seed {seed})")
    ax.legend(fontsize=7)
    paths = [save_figure(fig, out / "follow-top-view.png")]

    fig = new_figure(5.0, 5.0)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    man = Circle((0, 0), PERSON_RADIUS_MM, color="k")
    bot = Circle((0, 0), BODY_RADIUS_MM, color="tab:blue", alpha=0.7)
    ax.add_patch(man)
    ax.add_patch(bot)
    (hat,) = ax.plot([], [], "o", color="tab:orange", label="robot, as estimated")
    (aim,) = ax.plot([], [], "*", color="tab:green", ms=12, label="taught position")
    ax.legend(fontsize=7, loc="upper right")
    frames = range(0, len(robot), 10)  # one frame a second, shown at ten times real time

    def draw(i: int) -> tuple[Any, ...]:
        c = person[i, :2]
        ax.set_xlim(c[0] - 3000, c[0] + 3000)
        ax.set_ylim(c[1] - 3000, c[1] + 3000)
        man.center, bot.center = tuple(c), tuple(robot[i, :2])
        hat.set_data([est[i, 0]], [est[i, 1]])
        aim.set_data([taught[i, 0]], [taught[i, 1]])
        ax.set_title(f"walk {walk}, t = {i / 10:.1f} s")
        return man, bot, hat, aim

    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    gif = out / "follow-top-view.gif"
    anim.save(gif, writer=PillowWriter(fps=10), dpi=60)
    paths.append(gif)
    return paths
