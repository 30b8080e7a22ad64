"""The robot report: ``docs/following.md`` and its figures, from the robot protocols' runs.

Reads the ``summary.json`` of ``ch7-moves``, ``ch7-pre-learnt`` and ``follow-walking``
under one folder (``RUNS/<protocol>/``), copies their figures and writes the page; nothing
in it is typed in by hand. To rebuild it::

    uwl reproduce ch7-moves --seeds 20 --out runs/robot/ch7-moves
    uwl reproduce ch7-pre-learnt --seeds 20 --out runs/robot/ch7-pre-learnt
    uwl reproduce follow-walking --seeds 20 --out runs/robot/follow-walking
    python -m lab.docgen.following --runs runs/robot
"""

from __future__ import annotations

import argparse
import inspect
import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from lab.docgen.format import IQR_N, NONE, fixed, spread
from lab.reproduce.robot import ANCHOR_RADIUS, BRAKING_PERSON_DECEL, ROBOT_ANCHOR_STEP
from uwl.belief import GoalBelief
from uwl.checkpoint import atomic_write_bytes

FIGURES = {"ch7-moves": ("fig7-4-moves.png",),
           "ch7-pre-learnt": ("fig7-5-replay-forward.png", "fig7-6-replay-backward.png"),
           "follow-walking": ("follow-success.png", "follow-estimate-error.png",
                              "follow-top-view.png", "follow-top-view.gif")}
_BELIEF = inspect.signature(GoalBelief).parameters
"""The belief's defaults, which the anchored arms run with."""


LEARNER_NAMES = {"ideal": "ideal plant", "robot-thesis-limits": "robot, thesis's limits",
                 "robot-fast": "robot, fast", "ideal-realised": "ideal plant, realised move",
                 "robot-fast-realised": "robot, fast, realised move",
                 "robot-fast-braking-realised": "robot, fast, realised move, braking person",
                 "ideal-anchored": "ideal plant, anchored",
                 "robot-fast-anchored": "robot, fast, anchored",
                 "robot-fast-braking-anchored": "robot, fast, anchored, braking person"}
TAUGHT_NAMES = {"robot-fast-taught": "fast", "robot-fast-forward-taught": "fast, forwards only",
                "robot-fast-reacting-taught": "fast, reacting person",
                "robot-thesis-limits-reacting-taught": "thesis's limits, reacting person",
                "robot-fast-vi11-taught": "fast, VI-11 (before)",
                "robot-fast-braking-taught": "fast, braking person"}
ALL_NAMES = {**LEARNER_NAMES, **{k: f"taught: {v}" for k, v in TAUGHT_NAMES.items()}}
LEARNERS = tuple(LEARNER_NAMES)
TAUGHT = tuple(TAUGHT_NAMES)
Row = tuple[str, Callable[[dict[str, Any]], str]]


def _per_seed_gain(follow: dict[str, Any]) -> str:
    """How many seeds the anchored robot arm's late top share beat the unanchored one's."""
    gain = follow.get("robot-fast-anchored", {}).get("late_walks_top_share_above_unanchored")
    if not gain:
        return ""
    return f"Its late top share is the higher on {gain['seeds']} of the {gain['of']} seeds. "


def _anchored(follow: dict[str, Any]) -> list[str]:
    """The bullet on the anchored arms, beside the unanchored learner and the taught arm."""
    anchored, ideal_anchored = follow.get("robot-fast-anchored"), follow.get("ideal-anchored")
    realised, ft = follow.get("robot-fast-realised"), follow.get("robot-fast-taught")
    if not (anchored and ideal_anchored and realised and ft):
        return []
    return [
        f"- **Anchored to a belief of the place.** The same learner, anchored, holds the "
        f"top step for {spread(anchored['late_walks_top_share'], IQR_N, 3)} of the late "
        f"walks' last steps (unanchored "
        f"{spread(realised['late_walks_top_share'], IQR_N, 3)}; the taught displacement "
        f"{ft['top_share']['median']:.2f}), {spread(anchored['top_share'], IQR_N, 3)} over all "
        f"walks (unanchored {realised['top_share']['median']:.3f}); its first walk is "
        f"{anchored['first_walk_distance_error_mm']['median']:.0f} mm from the taught "
        f"place (unanchored {realised['first_walk_distance_error_mm']['median']:.0f} "
        "mm) and the late walks are "
        f"{anchored['late_distance_error_mm']['median']:.0f} mm (unanchored "
        f"{realised['late_distance_error_mm']['median']:.0f} mm); collisions "
        f"{anchored['collisions']} (unanchored "
        f"{realised['collisions']}), intimate zone "
        f"{anchored['late_zones']['intimate']:.0%} of the late walks' time "
        f"({realised['late_zones']['intimate']:.0%}). {_per_seed_gain(follow)}"
        f"Its strict success is still "
        f"{anchored['success_rate']['median']:.2f}. On the ideal plant the anchor "
        f"takes the top share over all walks to "
        f"{ideal_anchored['top_share']['median']:.2f} (from "
        f"{follow['ideal-realised']['top_share']['median']:.2f}) and success to "
        f"{ideal_anchored['success_rate']['median']:.2f} (from "
        f"{follow['ideal-realised']['success_rate']['median']:.2f}), with regret "
        f"{ideal_anchored['regret']['median']:.0f} against "
        f"{follow['ideal-realised']['regret']['median']:.0f}"
        f"{_ideal_cost(ideal_anchored, follow['ideal-realised'])}. What else was tried is "
        "in `docs/choices.md`."]


def _ideal_cost(anchored: dict[str, Any], alone: dict[str, Any]) -> str:
    """Why the anchor costs strict success on the ideal plant, where it does."""
    if anchored["success_rate"]["median"] >= alone["success_rate"]["median"]:
        return ""
    return (": it finds the place sooner, but a belief off the top step by more than the "
            "radius pulls a state that was holding it")


def _ratio(a: dict[str, Any], key: str) -> str:
    value = a.get(key)
    return "1" if key not in a and "collisions" not in a else (
        fixed(value, 2))


def _contact_speeds(fb: dict[str, Any], ft: dict[str, Any], rb: dict[str, Any],
                    realised: dict[str, Any]) -> str:
    """The braking arms' median closing speeds at contact beside the others', as a
    sentence; empty where an arm met no one."""
    speeds = [a.get("contact_speed_mm_s", {}).get("median") for a in (fb, ft, rb, realised)]
    if any(v is None for v in speeds):
        return ""
    return (f"The bodies meet at a median closing speed of {speeds[0]:.0f} mm/s against "
            f"{speeds[1]:.0f} (the taught displacement), and {speeds[2]:.0f} against "
            f"{speeds[3]:.0f} (the learner). ")


def _braking_anchored(follow: dict[str, Any]) -> str:
    """The anchored learner with and without the braking stop, as a sentence; empty where
    either arm was not run."""
    a, b = follow.get("robot-fast-anchored"), follow.get("robot-fast-braking-anchored")
    if not (a and b):
        return ""
    gain = b.get("late_walks_top_share_above_unanchored")
    beside = (f", higher than the unanchored learner's with the same stop on {gain['seeds']} "
              f"of {gain['of']} seeds" if gain else "")
    return (f"With the anchored learner: collisions {a['collisions']} → {b['collisions']}, "
            f"late top share {a['late_walks_top_share']['median']:.3f} → "
            f"{b['late_walks_top_share']['median']:.3f}{beside}, intimate zone "
            f"{a['late_zones']['intimate']:.0%} → {b['late_zones']['intimate']:.0%}. ")


def _robot(f: Callable[[dict[str, Any]], str]) -> Callable[[dict[str, Any]], str]:
    return lambda a: f(a) if "collisions" in a else NONE


ROBOT_ROWS: list[Row] = [
    ("late walks' mean distance to the taught place (mm)",
     _robot(lambda a: spread(a["late_distance_error_mm"], IQR_N))),
    ("late walks' bearing error (rad)",
     _robot(lambda a: spread(a["late_bearing_error_rad"], IQR_N, 2))),
    ("smallest distance between bodies (mm)",
     _robot(lambda a: spread(a["min_distance_mm"], IQR_N))),
    ("collisions, all seeds", _robot(lambda a: str(a["collisions"]))),
    ("closing speed at contact (mm/s), contacts after a walk's first tick",
     _robot(lambda a: spread(a.get("contact_speed_mm_s"), IQR_N) if a["collisions"] else NONE)),
    ("share of time not moving, late walks", _robot(lambda a: spread(a["still_share"], IQR_N, 2))),
    ("path irregularity (rad/m), late walks",
     _robot(lambda a: spread(a["path_irregularity_rad_m"], IQR_N, 2))),
    ("jerk (mm/s³), late walks", _robot(lambda a: spread(a["jerk_mm_s3"], IQR_N))),
    ("estimate's error, median step (mm)",
     _robot(lambda a: spread(a["estimate_error_mm"]["median"], IQR_N))),
    ("estimate's error, 95th percentile (mm)",
     _robot(lambda a: spread(a["estimate_error_mm"]["p95"], IQR_N))),
    ("share of steps with the person within the tether's reach",
     _robot(lambda a: spread(a["estimate_error_mm"]["in_range_share"], IQR_N, 2))),
    ("estimate's error within reach, median step (mm)",
     _robot(lambda a: spread(a["estimate_error_mm"]["in_range_median"], IQR_N))),
    ("estimate's error within reach, 95th percentile (mm)",
     _robot(lambda a: spread(a["estimate_error_mm"]["in_range_p95"], IQR_N))),
]


def _rows(arms: dict[str, dict[str, Any]], rows: list[Row]) -> list[str]:
    """One table row per measure, one cell per arm."""
    return [f"| {name} | " + " | ".join(f(a) for a in arms.values()) + " |"
            for name, f in rows]


def render(moves: dict[str, Any], replay: dict[str, Any], follow: dict[str, Any],
           figures: str) -> str:
    """The page's Markdown.

    Parameters
    ----------
    moves, replay, follow
        The three protocols' summaries.
    figures
        The figures' folder, relative to the page.

    Returns
    -------
    str
        The page.
    """
    n = len(follow["seeds"])
    b = follow["budget"]
    ideal = follow["ideal"]
    lines = [
        "# Social positioning on the Pioneer: following a person",
        "",
        "*Generated by `python -m lab.docgen.following` from the protocols `ch7-moves`, "
        "`ch7-pre-learnt` and `follow-walking` over "
        f"{n} seeds; every number below is measured. Spreads are median (quartiles), over "
        "seeds unless said.*",
        "",
        "The robot side of the thesis (Ch. 7, App. IV-VI) is the package `plants.pioneer`: a "
        "Pioneer 2DX as a unicycle at 10 Hz, the tether sensor's model (App. V), the window "
        "estimator (App. VI), the controller (VI-11, VI-12, 7-1) and the behaviour loop (7.3), "
        "with `PioneerSocialPositioning`, the same plant as the ideal one with the robot "
        "in between.",
        "",
        "## The estimate beside a standing person (Fig. 7-4)",
        "",
        f"The robot drives pre-defined moves beside a standing person. The person's "
        f"position, as measured and placed by the robot's dead reckoning, spreads over "
        f"{spread(moves['cloud_width_mm'], IQR_N, unit=' mm')} (the wider axis); the thesis "
        f"saw a cluster "
        f"about 300 mm wide (±150 mm, 7.4). The estimate of the robot's place in the "
        f"person's frame is off by {spread(moves['p_error_median_mm'], IQR_N, unit=' mm')} "
        f"at the median "
        f"tick and {spread(moves['p_error_p95_mm'], IQR_N, unit=' mm')} at the 95th percentile.",
        "",
        f"![Fig. 7-4]({figures}/fig7-4-moves.png)",
        "",
        "## A pre-learnt behaviour replayed (Fig. 7-5, 7-6)",
        "",
        "A learner taught on the ideal plant (`one-peak`) is replayed, without learning, on "
        "the robot beside a standing person, with the thesis's controller (VI-11, 7-1) and "
        "limits; the goal is behind on the left. From ahead on the right the straight line "
        "to the goal runs through the person; from ahead on the left it passes them. The "
        "learner is uwl's default without hindsight (`LearnerConfig.without_hindsight()`, "
        "as on the robot's learning arms below; the figures are its replays) and, in the "
        "last two rows, uwl's default. Each cell: seeds that reach the top step; steps (s) "
        "to it; the final distance to the taught place (mm); the path driven (mm); "
        "collisions.",
        "",
        "| start | forwards only | backwards allowed (7-1) |",
        "|---|---|---|",
    ]
    for prefix, who in (("", ""), ("default-", ", uwl's default")):
        for where in ("ahead-right", "ahead-left"):
            if f"{prefix}{where}-forward" not in replay:
                continue
            cells = []
            for mode in ("forward", "backward"):
                r = replay[f"{prefix}{where}-{mode}"]
                cells.append(f"{r['reached_top']:.2f}; {spread(r['steps_to_top'], IQR_N)}; "
                             f"{spread(r['final_error_mm'], IQR_N)}; "
                             f"{spread(r['path_mm'], IQR_N)}; "
                             f"{r['collisions']}")
            lines.append(f"| {where}{who} | {cells[0]} | {cells[1]} |")
    base, dflt = replay.get("ahead-right-forward"), replay.get("default-ahead-right-forward")
    left = replay.get("default-ahead-left-forward")
    if base and dflt and left:
        lines += [
            "",
            f"Forwards only, uwl's default reaches the top from ahead on the right on "
            f"{dflt['reached_top']:.2f} of the seeds and from ahead on the left on "
            f"{left['reached_top']:.2f} (the base without hindsight: "
            f"{base['reached_top']:.2f} and "
            f"{replay['ahead-left-forward']['reached_top']:.2f}), and drives "
            f"{dflt['path_mm']['median']:.0f} mm (median) from ahead on the right. Its "
            "field asks for more than the base's around the person, and VI-11 drives at "
            "the asked speed "
            "whatever the heading while it turns a quarter of the heading error per "
            "second, so the robot circles the goal. What was measured of the field, and "
            "what the controller's alignment and the following law make of it, is in "
            "`docs/choices.md`.",
        ]
    lines += [
        "",
        f"![Fig. 7-5]({figures}/fig7-5-replay-forward.png)",
        "",
        f"![Fig. 7-6]({figures}/fig7-6-replay-backward.png)",
        "",
        "## Learning online behind a walking person (new)",
        "",
        f"{b['walks']} walks of {b['steps']} steps (1 s each) behind a person who walks a "
        "corridor at 0.8-1.4 m/s with turns, stops and a new walk each time; the person wants "
        f"the robot behind on the left for {b['switch']} walks, then behind on the right. "
        "The clicks are `ch6-clicks`' simulated person (8.4% of steps, 10% wrong, "
        "progress of 25 mm along the straight route to the wanted place, silent on a robot "
        "that stands), judging the robot's true moves. The same learner seeds, preferences, "
        "starts and clicking person ran on the ideal plant, `p[k+1] = p[k] + y[k]` in the "
        "person's frame. Success: the top reward step held, on the true position, for the "
        f"walk's last {b['hold']} steps (the ideal plant's rule); the top share: the share "
        f"of those {b['hold']} steps at the top step. Competence: the walks until the first "
        "of three successes in a row, counted from the side's first walk. Late walks: the "
        f"last {b['switch'] // 2} of each side.",
        "",
        "Every robot arm drives with the following law (the person's estimated velocity, "
        "their turn, and the asked change of `p`, tracked by a unicycle), the region's wall, "
        "the servo that holds each step's place `p + y`, a walk already under way (robot "
        "and person at the person's pace) and odometry errors of 2% scale and 1% noise; see "
        "`docs/choices.md`. The thesis's robot is limited to 500 mm/s and π/4 rad/s; the "
        "fast one (1500 mm/s, π/2 rad/s, 600 mm/s²) is our assumption.",
        "",
        "The first three columns learn with uwl's default without hindsight "
        "(`LearnerConfig.without_hindsight()`, the base the robot's arms were chosen on; "
        "the secant step measured worse on the robot, `docs/choices.md`). The next three "
        "learn with it and `credit_move=\"realised\", target_limit=0.2, lookahead=5`: a "
        "move that gained, or was clicked for, is stored as the control "
        "that makes the move the robot made (`h(x, x' - x)`, the estimated move), not the "
        "control it asked for; every target is kept within 100 mm per step; and the "
        "learner acts on where its field leads in 5 steps on the plant's model, within the "
        "same 100 mm, while the memory is given what the field asked for (`uwl.lookahead`). "
        "On the ideal plant the realised move is `y` itself, so there the target limit and "
        "the plan differ from the default; the realised robot arms' ratios are to that "
        "ideal arm. The sixth column's and the last one's emergency stop takes the person to "
        "brake "
        f"({BRAKING_PERSON_DECEL / 1000:g} m/s², below); every other arm's takes them to "
        "keep their velocity. The last three anchor that learner to a belief of the wanted "
        "place (`uwl.anchor.GoalAnchor`): from the same clicks, a posterior over the place "
        "on a 50 mm grid (`uwl.belief.GoalBelief`: each judged move a soft half-plane, "
        "or a person content with a move that ends within "
        f"{'/'.join(f'{50 * r:g}' for r in _BELIEF['settled'].default if r > 0)} mm of "
        f"the place, {_BELIEF['wrong'].default:.0%} of clicks taken as wrong, the last "
        f"{_BELIEF['memory'].default:g} clicks' evidence weighing most); "
        f"farther than {ANCHOR_RADIUS:g} memory cells (150 mm) from its mean, the robot is "
        "asked for the way straight there from the place its servo holds "
        "(`Plant.step_origin`), within the whole "
        f"K ({ROBOT_ANCHOR_STEP:g} K, as the taught displacement) on the robot and within "
        "the learner's 100 mm on the ideal plant, nearer it the learner's own control. The "
        "anchored robot arms' ratios are to the anchored ideal arm.",
        "",
        "### The learner",
        "",
        "| | " + " | ".join(LEARNER_NAMES[a] for a in LEARNERS) + " |",
        "|---|" + "---|" * len(LEARNERS),
    ]
    arms = {a: follow[a] for a in LEARNERS if a in follow}
    lines += _rows(arms, [
        ("success rate per seed", lambda a: spread(a["success_rate"], IQR_N, 2)),
        ("success, ratio to the ideal plant", lambda a: _ratio(a, "success_ratio_to_ideal")),
        ("top share, all walks", lambda a: spread(a.get("top_share"), IQR_N, 2)),
        ("top share, late walks", lambda a: spread(a.get("late_walks_top_share"), IQR_N, 2)),
        ("top share of late walks, ratio to the ideal plant",
         lambda a: _ratio(a, "late_walks_top_share_ratio_to_ideal")),
        ("regret (sum of 1 - r over all steps)", lambda a: spread(a["regret"], IQR_N)),
        ("regret, ratio to the ideal plant", lambda a: _ratio(a, "regret_ratio_to_ideal")),
        ("walks to competence, left", lambda a: spread(a["walks_to_competence_left"], IQR_N)),
        ("walks to competence, right", lambda a: spread(a["walks_to_competence_right"], IQR_N)),
        ("first walk's mean distance to the taught place (mm)",
         _robot(lambda a: spread(a["first_walk_distance_error_mm"], IQR_N))),
        *ROBOT_ROWS])
    taught = {a: follow[a] for a in TAUGHT if a in follow}
    fast, slow = follow["robot-fast"], follow["robot-thesis-limits"]
    realised = follow.get("robot-fast-realised")
    lines += [
        "",
        "Zones in the late walks (on the true distance between the bodies: intimate "
        "< 0.45 m, personal 0.45-1.2 m, social 1.2-3.6 m, public beyond):",
        "",
        "| | intimate | personal | social | public |",
        "|---|---|---|---|---|",
    ]
    for a, v in {**arms, **taught}.items():
        if "late_zones" in v:
            zz = v["late_zones"]
            lines.append(f"| {ALL_NAMES[a]} | {zz['intimate']:.1%} | {zz['personal']:.1%} | "
                         f"{zz['social']:.1%} | {zz['public']:.1%} |")
    lines += [
        "",
        "### The taught displacement in place of the learner",
        "",
        "What each robot makes of a perfect behaviour: `y = clip(p* - p̂, ±K)` from the "
        "estimate, nothing learnt, on the same walks. \"VI-11 (before)\" is the method these "
        "protocols used before: VI-11 with feed-forward, without the wall, the servo or a "
        "walk under way. \"Braking person\" is the fast robot with the emergency stop that "
        "takes the person to brake.",
        "",
        "| | " + " | ".join(TAUGHT_NAMES[a] for a in TAUGHT) + " |",
        "|---|" + "---|" * len(TAUGHT),
    ]
    lines += _rows(taught, [
        ("success rate per seed", lambda a: spread(a["success_rate"], IQR_N, 2)),
        ("top share, all walks", lambda a: spread(a.get("top_share"), IQR_N, 2)),
        *ROBOT_ROWS])
    ft, ff = follow.get("robot-fast-taught"), follow.get("robot-fast-forward-taught")
    old = follow.get("robot-fast-vi11-taught")
    lines += ["", "### What it shows", ""]
    if ft and old:
        lines.append(
            f"- **The realisation.** With the taught displacement the fast robot is at the "
            f"top step for {ft['top_share']['median']:.0%} of the walks' last steps "
            f"(median over seeds) and has the person within the tether's reach for "
            f"{ft['estimate_error_mm']['in_range_share']['median']:.0%} of the steps; "
            f"with the method used before (VI-11, feed-forward) "
            f"{old['top_share']['median']:.0%} and "
            f"{old['estimate_error_mm']['in_range_share']['median']:.0%}. The "
            f"strict success, {b['hold']} steps on end at the top, is "
            f"{ft['success_rate']['median']:.2f}: the walker's corners (90° at π/2 rad/s), "
            "stops and set-offs move the taught place faster than the robot's 600 mm/s² "
            "and π/2 rad/s follow, and the estimate's ±150 mm is as wide as the top step "
            "(`docs/choices.md`).")
    lines.append(
        f"- **The learner.** On the ideal plant it holds the top step for "
        f"{ideal['late_walks_top_share']['median']:.0%} of the late walks' last steps; on "
        f"the fast robot {fast['late_walks_top_share']['median']:.0%} and within the "
        f"thesis's limits {slow['late_walks_top_share']['median']:.0%}. This learner "
        "does not learn behind a walking person; the two learners below do, the anchored "
        "one the more (`docs/choices.md` has what was measured).")
    if realised and ft:
        lines.append(
            f"- **Crediting the realised move.** The fast robot's learner that stores the "
            f"move the robot made, with its targets and its plan within 100 mm, holds the "
            f"top step for "
            f"{spread(realised['late_walks_top_share'], IQR_N, 3)} of the late walks' last steps "
            f"(the default's {spread(fast['late_walks_top_share'], IQR_N, 3)}), and is "
            f"{realised['late_distance_error_mm']['median']:.0f} mm from the taught place "
            f"in the late walks (the default's "
            f"{fast['late_distance_error_mm']['median']:.0f} mm, the taught displacement's "
            f"{ft['late_distance_error_mm']['median']:.0f} mm); its success is "
            f"{realised['success_rate']['median']:.2f}. Nearer the person, it is also in "
            f"their intimate zone more ({realised['late_zones']['intimate']:.0%} of the "
            f"late walks' time, against {fast['late_zones']['intimate']:.0%}; the taught "
            f"displacement's {ft['late_zones']['intimate']:.0%}) and meets them more "
            f"({realised['collisions']} collisions, against {fast['collisions']} and "
            f"{ft['collisions']}). On the ideal plant the same learner's success is "
            f"{follow['ideal-realised']['success_rate']['median']:.2f} (the default's "
            f"{ideal['success_rate']['median']:.2f}). "
            "The targets now point the way the "
            "clicks approved, but the moves the robot makes behind a walker are the "
            "servo's and the person's corners' more than the learner's, and the estimate's "
            "error is as large as a step's move: see `docs/choices.md`.")
    lines += _anchored(follow)
    if ft and ff:
        lines.append(
            f"- **Backward driving.** With the taught displacement: top share "
            f"{ft['top_share']['median']:.2f} with backward driving, "
            f"{ff['top_share']['median']:.2f} forwards only; collisions {ft['collisions']} "
            f"and {ff['collisions']}; path irregularity "
            f"{spread(ft['path_irregularity_rad_m'], IQR_N, 2)} and "
            f"{spread(ff['path_irregularity_rad_m'], IQR_N, 2)} rad/m; smallest distance between "
            f"the bodies {spread(ft['min_distance_mm'], IQR_N)} and "
            f"{spread(ff['min_distance_mm'], IQR_N)} mm.")
    fr = follow.get("robot-fast-reacting-taught")
    if ft and fr:
        lines.append(
            f"- **A person who reacts.** Behind the reacting person (repulsion, and waiting "
            f"for a robot more than 1.5 m away) the fast robot's taught displacement holds "
            f"the top step for {fr['top_share']['median']:.0%} of the last steps (against "
            f"{ft['top_share']['median']:.0%}), collisions {fr['collisions']} (against "
            f"{ft['collisions']}), the person within reach "
            f"{fr['estimate_error_mm']['in_range_share']['median']:.0%} of the steps.")
    rt = follow.get("robot-thesis-limits-reacting-taught")
    if rt:
        lines.append(
            f"- **The thesis's limits.** 500 mm/s cannot keep up with a walker at "
            f"0.8-1.4 m/s: learning, the person is within the tether's reach for "
            f"{slow['estimate_error_mm']['in_range_share']['median']:.0%} of the steps and "
            f"the robot is in the public zone {slow['late_zones']['public']:.0%} of the late "
            f"walks' time. Behind a person who waits for the robot (the social force), the "
            f"taught displacement keeps the person within reach for "
            f"{rt['estimate_error_mm']['in_range_share']['median']:.0%} of the steps, public "
            f"zone {rt['late_zones']['public']:.0%}, top share "
            f"{rt['top_share']['median']:.2f}.")
    fb, rb = follow.get("robot-fast-braking-taught"), follow.get("robot-fast-braking-realised")
    if ft and fb and realised and rb:
        lines.append(
            f"- **A stop that takes the person to brake.** The emergency stop of every other "
            f"arm takes the person to keep their velocity, so behind a walker it waits for "
            f"the closing speed; one that takes them to brake at "
            f"{BRAKING_PERSON_DECEL / 1000:g} m/s² along the line to the robot (a stop, or "
            f"a corner turned at π/2 rad/s) brakes before they do "
            f"(`EmergencyStop(person_decel=...)`). With the taught displacement: "
            f"collisions {ft['collisions']} → {fb['collisions']}, top share "
            f"{ft['top_share']['median']:.2f} → {fb['top_share']['median']:.2f}, intimate "
            f"zone {ft['late_zones']['intimate']:.0%} → {fb['late_zones']['intimate']:.0%}; "
            f"with the realised learner: collisions {realised['collisions']} → "
            f"{rb['collisions']}, late top share "
            f"{realised['late_walks_top_share']['median']:.3f} → "
            f"{rb['late_walks_top_share']['median']:.3f}, intimate zone "
            f"{realised['late_zones']['intimate']:.0%} → {rb['late_zones']['intimate']:.0%}. "
            f"{_contact_speeds(fb, ft, rb, realised)}{_braking_anchored(follow)}"
            f"The smallest distance between the bodies stays "
            f"{fb['min_distance_mm']['median']:.0f} mm and "
            f"{rb['min_distance_mm']['median']:.0f} mm (medians over seeds): a walker who "
            "turns into the robot comes on after it has stopped.")
    lines += [
        "",
        "Collisions count the times the bodies touch. The emergency stop can only stop the "
        "robot: a person who stops in front of a robot closing at walking pace, or walks "
        "into it, still meets it; the reacting person steps aside (the social force's "
        "repulsion), the other does not. What each collision was is in `docs/choices.md`.",
        "",
        f"![success per walk]({figures}/follow-success.png)",
        "",
        f"![the estimate's error]({figures}/follow-estimate-error.png)",
        "",
        f"![top view]({figures}/follow-top-view.png)",
        "",
        f"An animation of the same walk: [follow-top-view.gif]({figures}/follow-top-view.gif).",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """``python -m lab.docgen.following``: write the page from the runs."""
    parser = argparse.ArgumentParser(description="Write docs/following.md from the runs.")
    parser.add_argument("--runs", type=Path, default=Path("runs/robot"))
    parser.add_argument("--doc", type=Path, default=Path("docs/following.md"))
    parser.add_argument("--figures", type=Path, default=Path("docs/figures/following"))
    args = parser.parse_args(argv)
    summaries = {}
    for name, files in FIGURES.items():
        folder = args.runs / name
        summaries[name] = json.loads((folder / "summary.json").read_text())
        args.figures.mkdir(parents=True, exist_ok=True)
        for f in files:
            if (folder / f).exists():
                shutil.copyfile(folder / f, args.figures / f)
    rel = Path("figures") / args.figures.name
    text = render(summaries["ch7-moves"], summaries["ch7-pre-learnt"],
                  summaries["follow-walking"], rel.as_posix())
    atomic_write_bytes(args.doc, text.encode())


if __name__ == "__main__":
    main()
