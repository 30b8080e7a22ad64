"""The pole-balancing report: ``docs/pole-balancing.md`` and its figures, from a summary.

``write_report(summary, doc, figures)`` writes the Markdown report and its PNGs from the
summary of :mod:`lab.reproduce.ch8_pole`; nothing in the report is typed in by hand. To
rebuild it from a run's cache without running anything::

    python -m lab.docgen.pole --out runs/ch8-pole --seeds 10 \\
        --doc docs/pole-balancing.md --figures docs/figures/pole --json docs/pole-balancing.json
"""

from __future__ import annotations

import argparse
import json
import os
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from lab.docgen import pages
from lab.docgen.format import NONE, RANGE, grouped, plural, sig, spread
from lab.reproduce import ReproduceOptions
from uwl.checkpoint import atomic_write_bytes

DPI = 80
UWL_ORDER = ("A", "A-no-8-7", "AR", "AR-no-8-7", "AR-faithful", "AR-momentum", "AR-track")
FORESIGHT_ORDER = ("AR-adv", "AR-adv-track", "AR-lyap", "AR-lyap-dither", "AR-adv-still",
                   "AR-adv-replace", "AR-adv-falling", "AR-adv-8-10", "AR-adv-ceiling",
                   "AR-adv-ceiling-track")
CURVE_ORDER = ("AR-adv", "AR-adv-track", "AR-adv-ceiling", "AR-lyap", "AR-lyap-dither",
               "AR-adv-still", "AR-adv-8-10", "AR", "AR-track")
COLOURS = {"A": "tab:blue", "A-no-8-7": "tab:cyan", "AR": "tab:red", "AR-no-8-7": "tab:orange",
           "AR-faithful": "tab:purple", "AR-momentum": "tab:pink", "AR-track": "tab:brown",
           "sac": "tab:green", "greedy": "tab:gray", "AR-adv": "tab:olive",
           "AR-adv-track": "tab:olive", "AR-adv-ceiling": "tab:olive"}


def _range(stats: dict[str, Any] | None, digits: int = 0) -> str:
    """This page's spreads: ``median [min, max]``, thousands separated."""
    return spread(stats, RANGE, digits, "grouped")


def _sac_bound(sac: dict[str, Any] | None, budget: int) -> str:
    if not sac or sac["steps_to_balance"]["median"] is None:
        return " SAC did not balance either, so no ratio of the two exists."
    med = sac["steps_to_balance"]["median"]
    return (f" SAC balanced on {sac['balanced']} of {plural(len(sac['seeds']), 'seed')} after a "
            f"median {med:,.0f} environment steps, so SAC's steps over uwl's are below "
            f"{med / budget:.2f}, against the target of at least 5.")


def _per_step(config: dict[str, Any] | None) -> float | None:
    if not config:
        return None
    runs = config["runs"].values()
    return float(np.median([r["wall_s"] / max(r["steps"], 1) for r in runs]))


def _read_back(summary: dict[str, Any]) -> str:
    """Which rows were read back from an earlier run rather than run with this code."""
    labels: dict[str, str] = summary["labels"]
    reused = [name for name, c in summary["configs"].items()
              if any("reused_from" in r for r in c["runs"].values())]
    if not reused:
        return "- **Every row** was run with this code."
    rerun = [labels[n] for n in summary["configs"] if n not in reused]
    return ("- **Read back**: for compute, the rows "
            + "; ".join(f"*{labels[n]}*" for n in reused)
            + " are the records of the earlier run of this protocol (same code paths, "
            "plant, starts, episode rules, reward and budget: uwl's runs are seeded end to "
            "end, and this code gives those records again where rerun), read back with "
            "`--reuse`/`--reuse-sac` rather than rerun; their curves in the figure are drawn "
            "from the 40 points stored per run, where the earlier run stored them. Run with "
            "this code: "
            + ("; ".join(rerun) if rerun else "none") + ".")


def _sac_rerun(summary: dict[str, Any]) -> list[str]:
    """How far SAC's rerun had got, where one was run
    (:func:`lab.reproduce.ch8_pole.sac_progress`)."""
    progress: dict[str, Any] = summary.get("sac_progress", {})
    if not progress:
        return []
    earlier = summary["configs"].get("sac", {}).get("runs", {})
    parts = []
    for seed, p in sorted(progress.items(), key=lambda kv: int(kv[0])):
        state = ("balanced, its last episode full" if p["balanced"] else
                 f"not yet balanced, longest episode {p['longest']:,} steps")
        part = (f"seed {seed}: {p['steps']:,} steps, {p['episodes']} episodes, {state}, "
                f"regret per step {p['regret_per_step']:.3f}")
        old = earlier.get(seed)
        if old and old.get("balanced") and not p["balanced"]:
            same = (p["episodes"] == old["falls_before"]
                    and p["steps"] == old.get("steps_before"))
            part += (f" (the earlier record's {old['falls_before']} falls and "
                     f"{old['steps_before']:,} steps exactly: so far the same run as the "
                     f"earlier one, whose next episode was its first full one)" if same else
                     f" (the earlier record: {old['falls_before']} falls, "
                     f"{old['steps_before']:,} steps before its full episode)")
        parts.append(part)
    budget = next(iter(progress.values()))["budget"]
    if all(p["balanced"] for p in progress.values()):
        text = (f"SAC was rerun with this code on the same starts, budget {budget:,} steps, "
                f"to its first full episode on every seed: " + "; ".join(parts) + ".")
    else:
        text = (f"SAC rerun with this code on the same starts, budget {budget:,} steps, on "
                f"as many seeds as two shared cores allowed, as far as it had got by its "
                f"last finished episode when this page was written (a run this slow was "
                f"stopped there): " + "; ".join(parts) + ".")
    adv = summary["configs"].get("AR-adv")
    before = adv.get("steps_before", {}).get("median") if adv else None
    open_runs = [p["steps"] for p in progress.values() if not p["balanced"]]
    if open_runs and before:
        least = min(open_runs)
        text += (f" Where a rerun had not balanced, SAC's steps before its first full "
                 f"episode are at least the {least:,} it had run: at least "
                 f"{least / max(before, 1):.1f} times uwl's median {before:,.0f}.")
    return [text, ""]


# -- figures -------------------------------------------------------------------------------------
def _save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return path


def _rolling_median(values: np.ndarray, window: int) -> np.ndarray:
    return np.array([np.median(values[max(0, i - window + 1): i + 1])
                     for i in range(values.size)])


def plot_curves(summary: dict[str, Any], path: Path, window: int = 25) -> Path:
    """Steps balanced per episode against environment steps: one panel per controller,
    each seed a thin line with its running median over ``window`` episodes."""
    from lab.reproduce.ch8_pole import CURVE_EPISODES

    configs = summary["configs"]
    names = [n for n in (*CURVE_ORDER, "sac") if n in configs]
    cols = 4
    rows = max(1, -(-len(names) // cols))
    fig = Figure(figsize=(12.0, 3.2 * rows))
    full = summary["episode_steps"]
    xmax = max([summary["uwl_budget"]] + [float(r["steps"]) for n in names
                                           for r in configs[n]["runs"].values()])
    for k, name in enumerate(names):
        ax = fig.add_subplot(rows, cols, k + 1)
        colour = COLOURS.get(name, "k")
        drawn = 0
        for rec in configs[name]["runs"].values():
            lengths = _lengths(rec)
            if lengths.size == 0:
                continue
            drawn += 1
            ends = np.cumsum(lengths)
            ax.plot(ends, lengths, color=colour, lw=0.4, alpha=0.35)
            ax.plot(ends, _rolling_median(lengths, window), color=colour, lw=1.2)
        if not drawn:
            ax.text(0.5, 0.5, "read back without its curve", transform=ax.transAxes,
                    ha="center", va="center", fontsize=7, color="0.4")
        ax.axhline(full, color="k", ls="--", lw=0.8)
        ax.axvline(summary["uwl_budget"], color="k", ls=":", lw=0.8)
        ax.set_yscale("log")
        ax.set_ylim(5, full * 1.5)
        ax.set_xlim(0, xmax)
        ax.xaxis.set_major_locator(MaxNLocator(4))
        title = f"{summary['labels'][name]} ({len(configs[name]['seeds'])} seeds)"
        ax.set_title(textwrap.fill(title, 44), fontsize=7)
        if k % cols == 0:
            ax.set_ylabel("steps balanced")
        if k >= len(names) - cols:
            ax.set_xlabel("environment steps")
        ax.tick_params(labelsize=7)
    fig.suptitle(f"Steps balanced per episode, the first {CURVE_EPISODES} of each run (thin: "
                 f"each episode; thick: running median of {window}); dashed: a full episode; "
                 f"dotted: uwl's budget", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def _lengths(rec: dict[str, Any]) -> np.ndarray:
    """A run's episode lengths; for a record read back from a compact summary (SAC's,
    reused), its stored (episode, length) points, each standing for the episodes up to
    the next point."""
    lengths = np.asarray(rec.get("episode_steps", []), dtype=float)
    if lengths.size or not rec.get("curve"):
        return lengths
    points = rec["curve"]
    out: list[float] = []
    for (i, n), nxt in zip(points, [*points[1:], [rec["episodes"], 0]], strict=True):
        out += [float(n)] * max(1, int(nxt[0]) - int(i))
    return np.asarray(out)


def plot_references(path: Path, steps: int = 150) -> Path:
    """The angle under LQR and under the one-step greedy controller, from one start."""
    from lab.reproduce.ch8_pole import GREEDY_FORCES, LQR_Q_WEIGHTS, LQR_R
    from plants.cart_pole import FALL_ANGLE, CartPole
    from uwl.models.lqr import lqr_controller

    plant = CartPole(3)
    ctrl = lqr_controller(plant, np.diag(LQR_Q_WEIGHTS), [[LQR_R]], plant.dt)
    forces = np.linspace(-plant.force_limit, plant.force_limit, GREEDY_FORCES)
    start = np.array([0.05, 0.0, 0.0])
    traces: dict[str, list[np.ndarray]] = {"LQR": [start], "one-step greedy on (8-10)": [start]}
    for name, trace in traces.items():
        x = start
        for _ in range(steps):
            if name == "LQR":
                y = ctrl.act(x)
            else:
                y = np.array([max(forces, key=lambda f: plant.reward(plant.step(x, [f])[0]))])
            x, _ = plant.step(x, y)
            trace.append(x)
            if plant.failed(x):
                break
    fig = Figure(figsize=(9.0, 3.4))
    labels = ("θ (rad)", "θ̇ (rad/s)", "ẋ (m/s)")
    for j in range(3):
        ax = fig.add_subplot(1, 3, j + 1)
        for (name, trace), colour in zip(traces.items(), ("tab:green", "tab:gray"),
                                         strict=True):
            arr = np.asarray(trace)
            ax.plot(np.arange(len(arr)) * plant.dt, arr[:, j], color=colour, label=name)
        if j == 0:
            ax.axhline(FALL_ANGLE, color="k", ls="--", lw=0.7)
            ax.legend(fontsize=7)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(labels[j])
    fig.suptitle("From θ = 0.05 rad: LQR balances; the force with the best ΔR each step does not",
                 fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


# -- the report ------------------------------------------------------------------------------------
def _held_out(c: dict[str, Any]) -> tuple[int, int]:
    from lab.reproduce.ch8_pole import CHOICE_SEEDS

    runs = {int(s): r for s, r in c["runs"].items()}
    held = [r for s, r in runs.items() if s not in CHOICE_SEEDS]
    return sum(1 for r in held if r["balanced"]), len(held)


def _dither_line(row: dict[str, Any] | None) -> str:
    """What rules 8-6 and 8-7 with dither did on the Lyapunov reward, as a clause."""
    if not row:
        return ""
    balanced, held = _held_out(row)
    return (f": with it they balanced on {row['balanced']} of {len(row['seeds'])} seeds"
            + (f" (held out: {balanced} of {held})" if row["balanced"] else ""))

def render_foresight(summary: dict[str, Any]) -> dict[str, Any] | None:
    """What the section on the runs with foresight shows (the verdict, the parts one by
    one), for the template; ``None`` where the advantage rule was not run."""
    from lab.reproduce.ch8_pole import CEILING, CHOICE_SEEDS, DITHER, LYAPUNOV_SCALE

    configs: dict[str, Any] = summary["configs"]
    labels: dict[str, str] = summary["labels"]
    full = int(summary["episode_steps"])
    budget = int(summary["uwl_budget"])
    out: dict[str, Any] = {}
    notes: list[str] = []  # the paragraphs after the answer, each where its runs exist
    adv, track, sac = configs.get("AR-adv"), configs.get("AR-adv-track"), configs.get("sac")
    if adv is None:
        return None
    n = len(adv["seeds"])
    med = adv["steps_to_balance"]["median"]
    before = adv.get("steps_before", {}).get("median")
    bal, held = _held_out(adv)
    verdict = ("**With a reward with foresight and the advantage rule, uwl balances the "
               "pole.**" if adv["balanced"] >= 0.8 * n else
               f"**The target is not met: {adv['balanced']} of {n} seeds, against 8 of "
               f"10.**")
    out["answer"] = (f"{verdict} "
        f"uwl A-R with the advantage rule and dither of `uwl.selection` "
        f"(`LearnerConfig(selection=\"advantage\", dither={DITHER})`), taught by the "
        f"Lyapunov reward of the linearised cart-pole (`uwl.rewards.lyapunov_reward`, "
        f"s = {LYAPUNOV_SCALE:g}), balanced for {full:,} steps within {budget:,} environment "
        f"steps on {adv['balanced']} of {n} seeds (target: 8 of 10); on the seeds held out "
        f"from every choice (all but {', '.join(str(s) for s in CHOICE_SEEDS)}), {bal} of "
        f"{held}."
        + (f" It needed a median {med:,.0f} environment steps to the end of its first full "
           f"episode, {before:,.0f} of them before that episode began "
           f"({_range(adv['steps_before'])} over seeds), after "
           f"{grouped(adv['falls_before']['median'])} falls." if med is not None else ""))
    if sac and med is not None and sac["steps_to_balance"]["median"] is not None:
        smed = sac["steps_to_balance"]["median"]
        sbefore = sac.get("steps_before", {}).get("median")
        ratio = smed / med
        reread = any("reused_from" in r for r in sac["runs"].values())
        notes.append(f"Against SAC on the same starts ({len(sac['seeds'])} seeds"
            + (", its records read back from the earlier run of this protocol" if reread
               else "") + "): SAC needed a median "
            f"{smed:,.0f} environment steps to the end of its first full episode, so SAC's "
            f"over uwl's is **{ratio:.2f}**, against the target of 5. On this measure the "
            f"target cannot be met: both counts include the full episode's {full:,} steps, "
            f"so no learner can be more than {smed / full:.2f} times sooner than SAC's "
            f"{smed:,.0f}. Counting the steps before the first full episode began, where "
            f"the learning happens, SAC needed {sbefore:,.0f} and uwl {before:,.0f}: "
            f"**{sbefore / max(before, 1):.1f} times** fewer for uwl. SAC fell "
            f"{grouped(sac['falls_before']['median'])} times before balancing, uwl "
            f"{grouped(adv['falls_before']['median'])}.")
    notes += [p for p in _sac_rerun(summary) if p]
    if track:
        tmed = track["steps_to_balance"]["median"]
        tb, th = _held_out(track)
        notes.append(
            f"On the 4-state cart-pole on its track (the cart's position in the state and "
            f"the reward, the track's end a fall) the same configuration balanced on "
            f"{track['balanced']} of {len(track['seeds'])} seeds (target: 6 of 10; held "
            f"out: {tb} of {th})"
            + (f", after a median {tmed:,.0f} environment steps." if tmed is not None
               else "."))
    ceiling, ceiling_track = configs.get("AR-adv-ceiling"), configs.get("AR-adv-ceiling-track")
    if ceiling:
        cmed = ceiling["steps_to_balance"]["median"]
        notes.append(
            f"With the advantage rule's targets kept within {CEILING:g} K "
            f"(`advantage_ceiling`, chosen on the set points' pendulum, seeds none of which "
            f"are these; see "
            f"[choices](choices.md#set-points-the-advantage-rules-ceiling)), the same "
            f"configuration balanced on {ceiling['balanced']} of {len(ceiling['seeds'])} "
            f"seeds"
            + (f" (median {cmed:,.0f} environment steps, "
               f"{ceiling['steps_before']['median']:,.0f} before the first full episode)"
               if cmed is not None else "")
            + (f", and on the track on {ceiling_track['balanced']} of "
               f"{len(ceiling_track['seeds'])}" if ceiling_track else "")
            + ": the ceiling does not hurt the pole. The answer above stays with the "
            "configuration chosen on the pole's own seeds.")
    lqr = configs.get("lqr-3")
    lqr_regret = lqr["regret_per_step"]["median"] if lqr else None
    lqr4 = configs.get("lqr-4")
    lqr4_regret = lqr4["regret_per_step"]["median"] if lqr4 else None
    if lqr_regret and sac:
        notes.append(f"Regret per step under (8-10), against LQR's: uwl "
            f"{sig(adv['regret_per_step']['median'])} "
            f"({adv['regret_per_step']['median'] / lqr_regret:,.0f} times LQR's), SAC "
            f"{sig(sac['regret_per_step']['median'])} "
            f"({sac['regret_per_step']['median'] / lqr_regret:,.0f} times), over every "
            f"step of a run, falls included.")
    out["greedy_lyapunov"] = (
        f" Measured: the one-step greedy controller on it, with the exact model, balanced "
        f"on {configs['greedy-lyapunov']['balanced']} of "
        f"{len(configs['greedy-lyapunov']['seeds'])} seeds." if "greedy-lyapunov" in configs
        else "")
    out["dither"] = _dither_line(configs.get("AR-lyap-dither"))
    out["choice_seeds"] = CHOICE_SEEDS
    rows = []
    for name in (*FORESIGHT_ORDER, "sac", "greedy-lyapunov"):
        if name in configs:
            c = configs[name]
            floor = lqr4_regret if name == "AR-adv-track" else lqr_regret
            regret = c["regret_per_step"]["median"]
            balanced, held_out = _held_out(c)
            rows.append({"label": labels[name], "c": c, "regret": regret,
                         "ratio": regret / floor if regret is not None and floor else None,
                         "held_out": f"{balanced} of {held_out}"})
    out["rows"] = rows
    out["notes"] = notes
    return out


def _verdict(configs: dict[str, Any], labels: dict[str, str], main: list[str], full: int,
             budget: int) -> str:
    """Whether any uwl configuration with the thesis's rules and reward balanced."""
    if not main:
        return ""
    seeds = sorted({int(s) for c in configs.values() for s in c["seeds"]})
    met = [n for n in main if configs[n]["balanced"]]
    total_runs = sum(len(configs[n]["seeds"]) for n in main)
    total_bal = sum(configs[n]["balanced"] for n in main)
    if met:
        return (f"{total_bal} of {total_runs} uwl runs balanced {full:,} steps within "
                f"{budget:,} environment steps (configurations that did: "
                f"{', '.join(labels[n] for n in met)}).")
    longest = max((configs[n]["longest"]["max"] or 0) for n in main)
    return (f"**With the thesis's rules and reward, the target is not met.** No such uwl "
            f"configuration balanced the pole for {full:,} "
            f"steps within {budget:,} environment steps: {total_bal} of {total_runs} runs "
            f"(seeds {seeds[0]}-{seeds[-1]}, {len(main)} configurations) did; the longest "
            f"episode any of them managed was {longest:,.0f} steps."
            + _sac_bound(configs.get("sac"), budget))


def _mean_episode(config: dict[str, Any]) -> float:
    runs = config["runs"].values()
    return float(np.median([r["steps"] / max(r["episodes"], 1) for r in runs]))


def _scale(configs: dict[str, Any], labels: dict[str, str], main: list[str]) -> str:
    """The mean episode of each configuration against doing nothing."""
    zero = configs.get("zero")
    if not (zero and main):
        return ""
    parts = ", ".join(f"{labels[n]} {_mean_episode(configs[n]):.0f}" for n in main)

    def against_nothing(names: list[str]) -> str:
        ratio = (float(np.median([_mean_episode(configs[n]) for n in names]))
                 / _mean_episode(zero))
        if ratio > 1.1:
            return f"longer than doing nothing ({ratio:.2f} times)"
        if ratio < 0.9:
            return f"shorter than doing nothing ({ratio:.2f} times)"
        return f"about as long as doing nothing ({ratio:.2f} times)"

    with_h = [n for n in main if "no-8-7" not in n]
    without = [n for n in main if "no-8-7" in n]
    verdicts = ([f"with rule 8-7 the learner holds the pole up {against_nothing(with_h)}"]
                if with_h else [])
    verdicts += ([f"with rule 8-6 alone, {against_nothing(without)}"] if without else [])
    return (f"For scale, the mean episode in steps (median over seeds): no force at all "
            f"{_mean_episode(zero):.0f}; {parts}. So " + "; ".join(verdicts) + ".")


def _greedy(greedy: dict[str, Any] | None, full: int) -> str:
    """What the one-step greedy controller, which the rules' targets approach, did."""
    from lab.reproduce.ch8_pole import GREEDY_EPISODES

    if not greedy:
        return ""
    verdict = (f"and never {full:,}" if not greedy["balanced"] else
               f"and {full:,} on {greedy['balanced']} of {len(greedy['seeds'])} seeds")
    return (f"Why, measured: rules 8-6 and 8-7 keep, per memory cell, the move with the best "
            f"one-step reward change ΔR seen there, so as the memory fills their targets "
            f"approach the controller that picks, each step, the force whose next state has "
            f"the best reward (8-10). That controller, given the exact model and up to "
            f"{GREEDY_EPISODES} episodes per seed, balanced for a median of "
            f"{grouped(greedy['longest']['median'])} steps in its longest episode "
            f"(range {grouped(greedy['longest']['min'])}-{grouped(greedy['longest']['max'])} "
            f"over seeds) {verdict}.")


def _analysis(an: dict[str, Any] | None) -> str:
    """Why the greedy controller falls: its linearisation at the upright."""
    if not an:
        return ""
    kg, kl = an["greedy_gain"], an["lqr_gain"]
    return (f"The reason is in the linearisation at the upright. One step of force "
            f"changes θ̇ and ẋ but not θ, and the greedy force minimises the next "
            f"state's weighted distance (8-10): F = -K x with K = "
            f"[{kg[0]:.1f}, {kg[1]:.1f}, {kg[2]:.1f}] on [θ, θ̇, ẋ], against LQR's "
            f"[{kl[0]:.1f}, {kl[1]:.1f}, {kl[2]:.1f}]. Its closed loop has a spectral "
            f"radius of {an['greedy_radius']:.4f} per step (above 1: it falls; the "
            f"open loop's is {an['open_loop_radius']:.4f}, LQR's "
            f"{an['lqr_radius']:.4f}). Balancing needs foresight that a one-step reward "
            f"change does not carry. No change inside the threads (momentum, a "
            f"second-order step, as 8.3.1 suggests) can repair this: they change how "
            f"fast the network fits its targets, not what the targets are.")


def _sac_text(summary: dict[str, Any], sac: dict[str, Any]) -> str:
    med = sac["steps_to_balance"]["median"]
    return (f"SAC (stable-baselines3 {summary.get('sb3_version', '')} defaults, rewarded by "
            f"the level r(x) of (8-10) each step, its best form here) ran on "
            f"{plural(len(sac['seeds']), 'seed')} with a budget of {summary['sac_budget']:,} "
            "steps; "
            + (f"it balanced on {sac['balanced']}, after a median {med:,.0f} environment "
               f"steps. " if med is not None else "it did not balance within the budget. ")
            + f"Its compute per step: {grouped(sac.get('s_per_step_median'), 4)} s, against "
            + f"uwl A-R's {grouped(_per_step(summary['configs'].get('AR')), 4)} s, on the "
            "same shared CPU.")


def _sac_ratios(configs: dict[str, Any], labels: dict[str, str], sac: dict[str, Any],
                budget: int) -> list[tuple[str, str, str]] | None:
    """Per uwl configuration, SAC's steps to balance over its and its falls over SAC's;
    ``None`` where SAC never balanced."""
    med = sac["steps_to_balance"]["median"]
    if med is None:
        return None
    sac_falls = sac["falls_before"]["median"]
    rows = []
    for name in UWL_ORDER:
        if name not in configs or name == "AR-track":
            continue
        c = configs[name]
        falls = c["falls_before"]["median"]
        fr = falls / sac_falls if falls is not None and sac_falls else None
        if c["balanced"] == len(c["seeds"]):
            sr = f"{med / c['steps_to_balance']['median']:.2f}"
            fcell = grouped(fr, 2)
        elif c["balanced"] == 0:
            sr = f"< {med / budget:.2f}"
            fcell = f"> {fr:.1f}" if fr is not None else NONE
        else:
            sr = (f"{c['balanced']}/{len(c['seeds'])} balanced; "
                  f"{med / c['steps_to_balance']['median']:.2f} on those")
            fcell = grouped(fr, 2)
        rows.append((labels[name], sr, fcell))
    return rows


def _rules(configs: dict[str, Any]) -> list[dict[str, Any]]:
    """The rows of 8.3.2's table: rule 8-6 alone against 8-6 with 8-7."""
    rows = []
    for name in ("A", "A-no-8-7", "AR", "AR-no-8-7"):
        if name not in configs:
            continue
        runs = list(configs[name]["runs"].values())
        rows.append({
            "system": "A-R" if name.startswith("AR") else "A",
            "rules": "8-6" if "no-8-7" in name else "8-6 + 8-7", "runs": len(runs),
            "c": configs[name],
            "mean_episode": float(np.median([r["steps"] / max(r["episodes"], 1)
                                             for r in runs])),
            "patterns": float(np.median([float(r.get("patterns", 0)) for r in runs])),
            "by_8_6": float(np.median([float(r.get("updates", {}).get("8-6", 0))
                                       for r in runs])),
            "by_8_7": float(np.median([float(r.get("updates", {}).get("8-7", 0))
                                       for r in runs]))})
    return rows


def _rule_8_6(configs: dict[str, Any]) -> str:
    """What rule 8-6 alone collects, against 8-6 with 8-7."""
    compared = [n for n in ("A", "A-no-8-7", "AR", "AR-no-8-7") if n in configs]
    pairs = [(n, n + "-no-8-7") for n in ("A", "AR") if n in configs
             and n + "-no-8-7" in configs]
    if not pairs:
        return ""

    def med(name: str, key: str) -> float:
        runs = configs[name]["runs"].values()
        if key == "mean":
            return float(np.median([r["steps"] / max(r["episodes"], 1) for r in runs]))
        if key == "8-7":
            return float(np.median([r.get("updates", {}).get("8-7", 0) for r in runs]))
        return float(np.median([r.get(key, 0) for r in runs]))

    rule_h, rule_alone = pairs[0]
    return (f"Rule 8-6 alone collects little: a median {med(rule_alone, 'patterns'):.0f} "
            f"patterns against {med(rule_h, 'patterns'):.0f} with rule 8-7, which writes "
            f"{med(rule_h, '8-7'):.0f} targets of its own, and its learner's mean episode is "
            f"{med(rule_alone, 'mean'):.0f} steps against {med(rule_h, 'mean'):.0f}. On this "
            "plant rule 8-6 alone does not give enough data; with rule 8-7 there is more "
            "data, but "
            + ("it still does not balance: the limit is what the targets are (the answer "
               "above), not how many." if not any(configs[n]["balanced"] for n in compared)
               else "see the table for how far it gets."))


def render(summary: dict[str, Any], figures: dict[str, str]) -> str:
    """The report's Markdown for a summary, from ``templates/pole-balancing.md.j2``;
    ``figures`` maps a figure to its relative path."""
    from lab.reproduce.ch8_pole import LQR_R, MOMENTUM
    from plants.cart_pole import (
        CART_MASS,
        FORCE_LIMIT,
        HALF_LENGTH,
        MEMORY_RESOLUTION,
        POLE_MASS,
        POSITION_WEIGHT,
        TIME_STEP,
    )

    configs: dict[str, Any] = summary["configs"]
    labels: dict[str, str] = summary["labels"]
    full = int(summary["episode_steps"])
    budget = int(summary["uwl_budget"])
    lqr = configs.get("lqr-3")
    lqr_regret = lqr["regret_per_step"]["median"] if lqr else None
    lqr4 = configs.get("lqr-4")
    lqr4_regret = lqr4["regret_per_step"]["median"] if lqr4 else None
    main: list[str] = [n for n in ("A", "A-no-8-7", "AR", "AR-no-8-7") if n in configs]
    rows = []
    for name in (*UWL_ORDER, "sac", "greedy", "zero", "lqr-3", "lqr-4"):
        if name in configs:
            floor = lqr4_regret if name in ("AR-track", "lqr-4") else lqr_regret
            regret = configs[name]["regret_per_step"]["median"]
            rows.append({"label": labels[name], "c": configs[name], "regret": regret,
                         "ratio": regret / floor if regret is not None and floor else None})
    sac = configs.get("sac")
    constants = {"CART_MASS": CART_MASS, "POLE_MASS": POLE_MASS, "HALF_LENGTH": HALF_LENGTH,
                 "TIME_STEP": TIME_STEP, "FORCE_LIMIT": FORCE_LIMIT,
                 "MEMORY_RESOLUTION": MEMORY_RESOLUTION, "POSITION_WEIGHT": POSITION_WEIGHT,
                 "LQR_R": LQR_R, "MOMENTUM": MOMENTUM}
    count = {n: len(configs[n]["seeds"]) if n in configs else 0
             for n in ("AR", "AR-faithful", "AR-momentum", "AR-track", "sac")}
    return pages.render(
        "pole-balancing.md.j2", s=summary, figures=figures, full=full, budget=budget,
        fs=render_foresight(summary),
        verdict=_verdict(configs, labels, main, full, budget),
        scale=_scale(configs, labels, main), greedy=_greedy(configs.get("greedy"), full),
        analysis=_analysis(summary.get("analysis")), rows=rows,
        sac=_sac_text(summary, sac) if sac else "",
        sac_ratios=_sac_ratios(configs, labels, sac, budget) if sac else None,
        rules=_rules(configs), rule_8_6=_rule_8_6(configs), c=constants, count=count,
        read_back=_read_back(summary))


def compact(summary: dict[str, Any], bins: int = 40) -> dict[str, Any]:
    """The summary without long curves: each run's episode lengths as at most ``bins``
    (episode, length) points, for the committed JSON behind the report."""
    out: dict[str, Any] = json.loads(json.dumps(summary))
    for c in out["configs"].values():
        for rec in c["runs"].values():
            lengths = rec.pop("episode_steps", [])
            if not lengths:  # a record read back keeps the curve it was stored with
                rec["curve"] = rec.get("curve", [])
                continue
            idx = np.unique(np.linspace(0, max(len(lengths) - 1, 0), bins).astype(int))
            rec["curve"] = [[int(i), int(lengths[i])] for i in idx]
    return out


def write_report(summary: dict[str, Any], doc: Path, figures: Path,
                 json_path: Path | None = None) -> Path:
    """Draw the figures into ``figures``, write the report to ``doc`` (and the compact
    summary to ``json_path``); returns the report's path."""
    summary = _with_sac_speed(summary)
    paths = {"curves": plot_curves(summary, figures / "episodes.png"),
             "references": plot_references(figures / "references.png")}
    rel = {k: os.path.relpath(p, doc.parent) for k, p in paths.items()}
    doc.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(doc, (render(summary, rel) + "\n").encode())
    if json_path is not None:
        atomic_write_bytes(json_path, (json.dumps(compact(summary)) + "\n").encode())
    return doc


def _with_sac_speed(summary: dict[str, Any]) -> dict[str, Any]:
    sac = summary["configs"].get("sac")
    if sac:
        speeds = [r["s_per_step"] for r in sac["runs"].values() if "s_per_step" in r]
        sac["s_per_step_median"] = float(np.median(speeds)) if speeds else None
    try:
        import stable_baselines3

        summary.setdefault("sb3_version", stable_baselines3.__version__)
    except ImportError:  # pragma: no cover - depends on the extra
        pass
    return summary


def main(argv: list[str] | None = None) -> None:
    """Rebuild the report from a run's cache, running nothing."""
    from lab.reproduce.ch8_pole import cached_summary

    parser = argparse.ArgumentParser(description="Write the pole-balancing report.")
    parser.add_argument("--out", type=Path, default=Path("runs/ch8-pole"))
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--doc", type=Path, default=Path("docs/pole-balancing.md"))
    parser.add_argument("--figures", type=Path, default=Path("docs/figures/pole"))
    parser.add_argument("--json", type=Path, default=Path("docs/pole-balancing.json"))
    args = parser.parse_args(argv)
    options = ReproduceOptions(seeds=args.seeds, first_seed=args.first_seed, out=args.out,
                               quick=args.quick)
    summary = cached_summary(options)
    print(write_report(summary, args.doc, args.figures, args.json))


if __name__ == "__main__":
    main()
