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

from lab.docgen import pages
from lab.docgen.format import IQR_N, NONE, fixed, spread
from lab.reproduce.robot import (
    ANCHOR_RADIUS,
    BRAKING_PERSON_DECEL,
    PEOPLE_COMMENT_RATE,
    ROBOT_ANCHOR_STEP,
    SAFETY_MARGIN_MM,
)
from plants.pioneer.people import COMPANION, SLOW_COMPANION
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
                 "robot-fast-braking-anchored": "robot, fast, anchored, braking person",
                 "ideal-default": "ideal plant, uwl's default, 5% late clicks",
                 "robot-fast-default": "robot, fast, uwl's default, 5% late clicks"}
TAUGHT_NAMES = {"robot-fast-taught": "fast", "robot-fast-forward-taught": "fast, forwards only",
                "robot-fast-reacting-taught": "fast, reacting person",
                "robot-thesis-limits-reacting-taught": "thesis's limits, reacting person",
                "robot-fast-vi11-taught": "fast, VI-11 (before)",
                "robot-fast-braking-taught": "fast, braking person",
                "robot-fast-unaware-taught": "fast, corridor walker (unaware)",
                "robot-thesis-limits-taught": "thesis's limits, slow companion"}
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


def _who(a: dict[str, Any], f: Callable[[dict[str, Any]], str]) -> str:
    """``f(a)`` where the arm was measured with who closed the gap, else —."""
    return f(a) if "robot_contacts" in a else NONE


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
    ("contacts the robot caused, all seeds (seeds with one)",
     _robot(lambda a: _who(a, lambda v: f"{v['robot_contacts']} "
                       f"({v['seeds_with_robot_contact']})"))),
    ("contacts the person caused, all seeds",
     _robot(lambda a: _who(a, lambda v: str(v["person_contacts"])))),
    ("entries into the intimate zone, robot / person",
     _robot(lambda a: _who(a, lambda v: f"{v['entries']['intimate']['robot']} / "
                       f"{v['entries']['intimate']['person']}"))),
    ("entries into the personal zone, robot / person",
     _robot(lambda a: _who(a, lambda v: f"{v['entries']['personal']['robot']} / "
                       f"{v['entries']['personal']['person']}"))),
    ("following distance, late walks (mm; preferred: the taught place's)",
     _robot(lambda a: _who(a, lambda v: f"{spread(v['late_following_distance_mm'], IQR_N)}; "
                       f"{v['preferred_distance_mm']:.0f}"))),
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


def _rows(arms: dict[str, dict[str, Any]], rows: list[Row]) -> list[tuple[str, list[str]]]:
    """One table row per measure, one cell per arm."""
    return [(name, [f(a) for a in arms.values()]) for name, f in rows]


LEARNER_ROWS: list[Row] = [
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
    *ROBOT_ROWS]
"""The learner's table: its measures on the ideal plant and on the robot."""
TAUGHT_ROWS: list[Row] = [
    ("success rate per seed", lambda a: spread(a["success_rate"], IQR_N, 2)),
    ("top share, all walks", lambda a: spread(a.get("top_share"), IQR_N, 2)),
    *ROBOT_ROWS]
"""The taught displacement's table."""


def targets(replay: dict[str, Any], follow: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The issue's targets, each with what was measured and whether it was met.

    Parameters
    ----------
    replay, follow
        The summaries of ``ch7-pre-learnt`` and ``follow-walking``.

    Returns
    -------
    list of tuple
        ``(target, measured, met)``, ``met`` a word: yes, no (by how much) or —.
    """
    out: list[tuple[str, str, str]] = []

    def add(target: str, value: float | None, goal: float, above: bool, text: str) -> None:
        if value is None:
            out.append((target, NONE, NONE))
            return
        ok = value >= goal if above else value <= goal
        miss = "" if ok else f" (by {abs(value - goal):.3g})"
        out.append((target, text, "yes" if ok else f"no{miss}"))

    ft, dflt = follow.get("robot-fast-taught"), follow.get("robot-fast-default")
    if ft:
        add("the taught displacement's late top share >= 0.9",
            ft["late_walks_top_share"]["median"], 0.9, True,
            f"{ft['late_walks_top_share']['median']:.2f}")
        add("the taught displacement's late time intimate < 1%",
            ft["late_zones"]["intimate"], 0.01, False,
            f"{ft['late_zones']['intimate']:.1%}")
        if "robot_contacts" in ft:
            add("the taught displacement: no contact the robot caused, any seed",
                ft["seeds_with_robot_contact"], 0, False,
                f"{ft['robot_contacts']} on {ft['seeds_with_robot_contact']} seeds")
    if ft and dflt:
        share = dflt["late_walks_top_share"]["median"] / max(
            ft["late_walks_top_share"]["median"], 1e-9)
        add("the learner (5% clicks, 0-3 s late, 10% wrong): >= 0.8 of the taught late "
            "top share", share, 0.8, True, f"{share:.2f}")
        for side in ("left", "right"):
            comp = dflt[f"walks_to_competence_{side}"]
            value = comp.get("median") if comp and comp.get("n") else None
            target = f"the learner competent within 10 walks, {side}"
            if value is None:
                out.append((target, "no seed reached it", "no"))
            else:
                add(target, value, 10, False, f"{value:.0f} (n = {comp['n']})")
        if "robot_contacts" in dflt:
            add("the learner: no contact the robot caused", dflt["seeds_with_robot_contact"],
                0, False, f"{dflt['robot_contacts']} on {dflt['seeds_with_robot_contact']} "
                "seeds")
    for where in ("ahead-right", "ahead-left"):
        for mode in ("forward", "backward"):
            r = replay.get(f"default-{where}-{mode}")
            if r:
                add(f"the replay with uwl's default reaches the top, {where}, {mode}",
                    r["reached_top"], 0.9, True, f"{r['reached_top']:.2f}")
    return out


def render(moves: dict[str, Any], replay: dict[str, Any], follow: dict[str, Any],
           figures: str) -> str:
    """The page's Markdown, from ``templates/following.md.j2``.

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
    arms = {a: follow[a] for a in LEARNERS if a in follow}
    taught = {a: follow[a] for a in TAUGHT if a in follow}
    realised, ft = follow.get("robot-fast-realised"), follow.get("robot-fast-taught")
    fb, rb = follow.get("robot-fast-braking-taught"), follow.get("robot-fast-braking-realised")
    speeds = (_contact_speeds(fb, ft, rb, realised) if ft and fb and realised and rb else "")
    return pages.render(
        "following.md.j2", moves=moves, replay=replay, follow=follow, figures=figures,
        learner_names=[LEARNER_NAMES[a] for a in LEARNERS], learner_rows=_rows(arms, LEARNER_ROWS),
        taught_names=[TAUGHT_NAMES[a] for a in TAUGHT], taught_rows=_rows(taught, TAUGHT_ROWS),
        zones=[(ALL_NAMES[a], v["late_zones"]) for a, v in {**arms, **taught}.items()
               if "late_zones" in v],
        anchored="".join(_anchored(follow)), contact_speeds=speeds,
        targets=targets(replay, follow), companion=COMPANION, slow_person=SLOW_COMPANION,
        margin=SAFETY_MARGIN_MM, people_rate=PEOPLE_COMMENT_RATE,
        braking_anchored=_braking_anchored(follow),
        settled="/".join(f"{50 * r:g}" for r in _BELIEF["settled"].default if r > 0),
        belief_wrong=_BELIEF["wrong"].default, belief_memory=_BELIEF["memory"].default,
        BRAKING_PERSON_DECEL=BRAKING_PERSON_DECEL, ANCHOR_RADIUS=ANCHOR_RADIUS,
        ROBOT_ANCHOR_STEP=ROBOT_ANCHOR_STEP)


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
