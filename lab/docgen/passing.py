"""The passing report: ``docs/passing.md`` and its figures, from ``uwl reproduce passing``.

Reads ``RUNS/summary.json``, copies the figures and writes the page; nothing in it is typed
in by hand but the targets, which were set before the runs (:data:`TARGETS`). To rebuild
it::

    nice -n 10 uwl reproduce passing --seeds 20 --out runs/passing
    python -m lab.docgen.passing --runs runs/passing
"""

from __future__ import annotations

import argparse
import json
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lab.docgen.format import IQR, NONE, fixed, spread
from uwl.checkpoint import atomic_write_bytes

FIGURES = ("passing-paths.png", "passing-learning.png", "passing-people.png")
METHOD_NAMES = {"uwl-shared": "uwl, one learner shared by all people",
                "uwl-per-person": "uwl, one learner per person",
                "uwl-default": "uwl, shared, default probes",
                "rule": "fixed proxemic rule", "oracle": "oracle", "sac": "SAC (SB3)"}


@dataclass(frozen=True)
class Target:
    """A target the page set before the runs."""

    name: str
    """What is measured, as the page says it."""
    plant: str
    """``"ideal"`` or ``"robot"``."""
    method: str
    """Whose number."""
    key: str
    """Which number: a key of the second half's summary, or a special one."""
    bound: float
    """The bound."""
    at_least: bool
    """Whether the number must be at least the bound (else at most)."""
    relative_to: str | None = None
    """A method whose number, plus ``bound``, is the bound instead."""


TARGETS = (
    Target("success, second half of the walks", "ideal", "uwl-shared", "success_rate", 0.9, True),
    Target("success, second half of the walks", "robot", "uwl-shared", "success_rate", 0.8, True),
    Target("intrusion rate (walks with any intimate-zone entry), second half", "ideal",
           "uwl-shared", "intrusion_rate", 0.05, False),
    Target("intrusion rate, second half of the walks", "robot", "uwl-shared",
           "intrusion_rate", 0.10, False),
    Target("mean comfort, second half, at least the oracle's less 0.05", "ideal",
           "uwl-shared", "comfort_mean", -0.05, True, "oracle"),
    Target("mean comfort, second half, at least the oracle's less 0.05", "robot",
           "uwl-shared", "comfort_mean", -0.05, True, "oracle"),
    Target("success, second half, at least the fixed rule's less 0.05", "ideal",
           "uwl-shared", "success_rate", -0.05, True, "rule"),
    Target("success, second half, at least the fixed rule's less 0.05", "robot",
           "uwl-shared", "success_rate", -0.05, True, "rule"),
    Target("walks to competence (median; 3 successes in a row)", "ideal", "uwl-shared",
           "walks_to_competence", 10, False),
    Target("clicks to competence (median)", "ideal", "uwl-shared", "clicks_to_competence",
           100, False),
    Target("per-person comfort, shared less own learner (median)", "ideal", "per-person",
           "comfort_shared_minus_own", -0.05, True),
    Target("per-person comfort, shared less own learner (median)", "robot", "per-person",
           "comfort_shared_minus_own", -0.05, True),
)
"""The targets, set before the runs."""


def _value(summary: dict[str, Any], plant: str, method: str, key: str) -> float | None:
    if method == "per-person":
        v = summary[f"{plant}_per_person"][key]["median"]
    elif key in ("walks_to_competence", "clicks_to_competence"):
        v = summary[plant][method][key]["median"]
    else:
        v = summary[plant][method]["second_half"][key]
        v = v["median"] if isinstance(v, dict) else v
    return None if v is None else float(v)


def verdicts(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """Each target's measured number, its bound and by how much it is missed.

    Parameters
    ----------
    summary
        The protocol's summary.

    Returns
    -------
    list of dict
        One per target: name, plant, measured, bound, met, miss (0 when met).
    """
    out = []
    for t in TARGETS:
        v = _value(summary, t.plant, t.method, t.key)
        bound: float | None = t.bound
        if t.relative_to is not None:
            ref = _value(summary, t.plant, t.relative_to, t.key)
            bound = None if ref is None else ref + t.bound
        if v is None or bound is None:
            out.append({"target": t, "measured": v, "bound": bound, "met": False,
                        "miss": None})
            continue
        met = v >= bound if t.at_least else v <= bound
        out.append({"target": t, "measured": v, "bound": bound, "met": met,
                    "miss": 0.0 if met else abs(v - bound)})
    return out


def _table(summary: dict[str, Any], plant: str) -> list[str]:
    arms = summary[plant]
    half = summary["budget"]["walks"] // 2
    first, second = f"walks 1-{half}", f"walks {half + 1}-{2 * half}"
    lines = ["| | " + " | ".join(METHOD_NAMES[m] for m in arms) + " |",
             "|---|" + "---|" * len(arms)]
    rows: list[tuple[str, Any]] = [
        ("seeds", lambda a, h: str(a["all"]["seeds"])),
        (f"success, {first}", lambda a, h: fixed(a["first_half"]["success_rate"])),
        (f"success, {second}", lambda a, h: fixed(h["success_rate"])),
        (f"intrusion rate, {first}", lambda a, h: fixed(a["first_half"]["intrusion_rate"])),
        (f"intrusion rate, {second}", lambda a, h: fixed(h["intrusion_rate"])),
        (f"mean comfort, {second}", lambda a, h: fixed(h["comfort_mean"])),
        (f"comfort, {second}, median (quartiles)", lambda a, h: spread(h["comfort"], IQR, 2)),
        (f"passed on the person's side, {second}", lambda a, h: fixed(h["preferred_side"])),
        ("lateral clearance at the closest point (mm)",
         lambda a, h: spread(h["lateral_clearance_mm"], IQR)),
        ("manoeuvre starts, ahead of the person (mm)",
         lambda a, h: spread(h["manoeuvre_start_mm"], IQR)),
        ("passing speed over the ground (mm/s)", lambda a, h: spread(h["passing_speed_mm_s"], IQR)),
        ("time to pass (s)", lambda a, h: spread(h["time_to_pass_s"], IQR, 1)),
        ("time in the intimate / personal zone (s, mean)",
         lambda a, h: (f"{h['zone_time_s']['intimate']:.2f} / "
                       f"{h['zone_time_s']['personal']:.2f}") if h["zone_time_s"] else NONE),
        ("walks to competence (3 in a row)", lambda a, h: spread(a["walks_to_competence"], IQR)),
        ("seeds competent within 40 walks", lambda a, h: fixed(a["competent_share"])),
        ("clicks to competence", lambda a, h: spread(a.get("clicks_to_competence"), IQR)
         if "clicks_to_competence" in a else NONE),
        ("clicks per walk", lambda a, h: spread(a.get("clicks_per_walk"), IQR, 1)
         if "clicks_per_walk" in a else NONE),
    ]
    for label, fn in rows:
        lines.append(f"| {label} | " + " | ".join(fn(a, a["second_half"]) for a in
                                                  arms.values()) + " |")
    return lines


def _sides(summary: dict[str, Any]) -> str:
    side = summary.get("shared_side")
    if not side:
        return ""
    n = len(side["ideal"]["right_share_per_seed"])
    parts = [f"{kind}: all of its second half on one side in {side[kind]['seeds_one_side']} "
             f"of {n} seeds, the right in {side[kind]['seeds_right']}, the left in "
             f"{side[kind]['seeds_left']}" for kind in ("ideal", "robot")]
    return " (" + "; ".join(parts) + ")"


def render(summary: dict[str, Any], figures: str) -> str:
    """The page's Markdown.

    Parameters
    ----------
    summary
        The ``passing`` protocol's summary.
    figures
        The figures' folder, relative to the page.

    Returns
    -------
    str
        The page.
    """
    b = summary["budget"]
    n = len(summary["seeds"])
    pop = summary["population"]
    sac = summary["ideal"].get("sac")
    lines = [
        "# Passing a person in a corridor",
        "",
        f"*Generated by `python -m lab.docgen.passing` from `uwl reproduce passing` over "
        f"{n} seeds; every number below is measured but the targets, which were set before "
        "the runs. Spreads are median (quartiles).*",
        "",
        "The thesis proposes human passing (8.2.2.1) as the same learner with another "
        "reward surface, \"possibly an aggregate of many people's preferences\", and never "
        "builds it. `plants.passing` builds it: the robot's position in the frame of a "
        "person who walks towards it down a 4 m corridor, its control its own displacement "
        "over a step of 0.5 s (at most 250 mm per axis, the thesis's 500 mm/s), on ideal "
        "kinematics (`PassingPlant`) and on the Pioneer robot of `plants.pioneer` "
        "(`PioneerPassing`: its unicycle, controller, behaviour loop with the emergency stop "
        "and App. VI's estimation, with a person tracker in place of the 3 m tether). A walk "
        "is one meeting, 8 to 10 m ahead of the person; it succeeds when the robot reaches "
        "the far side, 1.5 m behind them, within 20 s without entering their intimate zone.",
        "",
        "## The people and their preferences",
        "",
        "Hall's zones (The Hidden Dimension, 1966: intimate 0.45 m, personal 1.2 m, social "
        "3.6 m) on the gap between the bodies, elongated ahead of the walking person as the "
        "thesis's Fig. 2-1 and 8-1 draw them. The reward is a passing preference: one wide "
        "peak behind the person on the side they want to be passed on, less "
        "the levels each zone costs (`plants/preferences/passing.toml`, a `[zones]` table "
        "beside the `[[peak]]`s, with the side). Comfort is the inverted Gaussian that "
        "Neggers, Cuijpers, Ruijten and IJsselsteijn (2022, \"The effect of robot speed on "
        "comfortable passing distances\", Frontiers in Robotics and AI 9) fitted to comfort "
        "against passing distance, scaled to each person's zones (0.9 at their personal "
        "zone's edge); a walk's comfort is its worst moment's.",
        "",
        f"Each seed draws {b['people']} people, each met {b['meetings']} times in a shuffled "
        f"order ({b['walks']} walks): zone scale log-normal about 1 (people keep more or less "
        "room: Hecht et al. 2019, \"The shape of personal space\", measured about 1 m for "
        "strangers; Pacchierotti, Christensen and Jensfelt 2006, \"Evaluation of passing "
        "distance for social robots\", found entering the intimate zone uncomfortable and a "
        "much wider swerve unnecessary), elongation ahead 1.2-2.0 and behind 0.7-1.0, the "
        "right side with probability 0.7 (avoidance is biased to the right: Moussaïd et al. "
        "2009), pace 1.3 ± 0.15 m/s (Bohannon 1997). The spreads are our choices. Drawn over "
        f"all seeds: {pop['people']} people, right side {fixed(pop['right_share'])}, zone scale "
        f"{spread(pop['zone_scale'], IQR, 2)}, personal edge "
        f"{spread(pop['personal_mm'], IQR)} mm, pace "
        f"{spread(pop['speed_mm_s'], IQR)} mm/s.",
        "",
        f"The people click: `uwl.people.make_person('mistaken')` on {summary['comment_rate']:.0%}"
        f" of steps, {summary['wrong']:.0%} of clicks wrong, judging the robot's own move "
        "(the reward where it is against where it would be had it stood still while they "
        "walked on); on the robot they judge its true positions.",
        "",
        "## Targets, set before the runs",
        "",
        "| target | plant | bound | measured | verdict |",
        "|---|---|---|---|---|",
    ]
    for v in verdicts(summary):
        t = v["target"]
        rel = "at least" if t.at_least else "at most"
        verdict = "met" if v["met"] else (f"missed by {v['miss']:.3g}" if v["miss"] is not None
                                          else "not measured")
        lines.append(f"| {t.name} | {t.plant} | {rel} {fixed(v['bound'], 3)} | "
                     f"{fixed(v['measured'], 3)} | {verdict} |")
    lines += [
        "",
        "On the robot the comfort target is weak: the oracle it is measured against plans "
        "for ideal kinematics and does poorly there (see below).",
        "",
        "## Results",
        "",
        "All methods meet the same people, in the same order, from the same starts. The "
        "learner is uwl's default without hindsight (`LearnerConfig.without_hindsight()`, "
        "the base its probes were chosen on) but for its probes, a whole `K` along one "
        "axis after two "
        "quiet steps (`exploration = 1.0`, `exploration_after = 2`), chosen on seeds 100-102, "
        "which the reported seeds do not include: a pass lasts about 15 steps, too few for "
        "the default's probes of 0.3 K after ten quiet steps; the `uwl-default` column is "
        "that base. SAC (stable-baselines3's defaults) runs on the first "
        f"{b['sac_seeds']} seeds only, for its cost, learning online from the graded ΔR of "
        f"the robot's own move through the same meetings, repeated until {b['sac_steps']} "
        "steps; its columns are its first 40 walks, as uwl's are.",
        "",
        "### Ideal kinematics",
        "",
        *_table(summary, "ideal"),
        "",
        "### The Pioneer robot",
        "",
        *_table(summary, "robot"),
        "",
        "The oracle knows the person's surface and pace but plans for ideal kinematics: "
        "its best pass swerves late and fast, which the unicycle (500 mm/s, π/4 rad/s, "
        "turning before it can move sideways) cannot follow, and it acts on the robot's "
        "estimate, whose heading error of a few degrees (App. VI's `β` from 0.5 s of the "
        "person's walk) puts a person 6-10 m ahead several hundred millimetres to one side. "
        f"Its success falls from {fixed(summary['ideal']['oracle']['second_half']['success_rate'])}"
        f" to {fixed(summary['robot']['oracle']['second_half']['success_rate'])}; it is the "
        "bound on ideal kinematics only. The learners, taught on the robot's own moves, "
        "learn to swerve early. Passing speeds on ideal kinematics can exceed 500 mm/s: "
        "the limit holds per axis, as on the social positioning plant.",
        "",
        "On the robot the shared learner's intrusions in the second half miss their target "
        "(see the targets). Three changes of the robot, tried on seeds 100-109 before this "
        "run, did not lower them: turning before driving sideways (the controller's "
        "`align`), no backward driving, and a person tracker with half or a quarter of the "
        "jitter; the last says the estimate's noise is not what costs most, the unicycle's "
        "slow turn is.",
        "",
    ]
    if sac is not None:
        late = sac["last_walks"]
        rs = summary["robot"].get("sac")
        lines += [
            f"SAC's last 20 walks of its {b['sac_steps']} steps ({spread(sac['walks_run'], IQR)} "
            f"walks in all): success {fixed(late['success_rate'])} on ideal kinematics"
            + (f", {fixed(rs['last_walks']['success_rate'])} on the robot" if rs else "")
            + f"; intrusion rate {fixed(late['intrusion_rate'])}"
            + (f" and {fixed(rs['last_walks']['intrusion_rate'])}" if rs else "") + ".",
            "",
        ]
    lines += ["## One learner for everyone, or one per person", ""]
    for plant in ("ideal", "robot"):
        pp = summary[f"{plant}_per_person"]
        lines.append(
            f"- {plant}: over {pp['people']} people, each person's mean comfort over their "
            f"meetings is {spread(pp['shared_comfort'], IQR, 2)} with the shared learner and "
            f"{spread(pp['own_comfort'], IQR, 2)} with their own; shared less own "
            f"{spread(pp['comfort_shared_minus_own'], IQR, 3)}, the shared learner better for "
            f"{fixed(pp['shared_better_share'])} of people. Success per person: shared "
            f"{spread(pp['shared_success'], IQR, 2)}, own {spread(pp['own_success'], IQR, 2)}; "
            f"the oracle's comfort {spread(pp['oracle_comfort'], IQR, 2)}, the rule's "
            f"{spread(pp['rule_comfort'], IQR, 2)}.")
    lines += [
        "",
        "The shared learner has met every person before a person's own learner has met "
        "them more than a few times: a robot in a public corridor learns to keep its "
        "distance sooner than it could learn it from each person alone. What it cannot "
        "learn is each person's side: its state is its place in the person's frame, which "
        "does not tell people apart, so it settles on one side for everyone"
        + _sides(summary) + ". In the second half of the walks it passes on the person's "
        f"side in {fixed(summary['ideal']['uwl-shared']['second_half']['preferred_side'])} of "
        "walks on ideal kinematics and "
        f"{fixed(summary['robot']['uwl-shared']['second_half']['preferred_side'])} on the "
        "robot; the rule, always right, in "
        f"{fixed(summary['ideal']['rule']['second_half']['preferred_side'])}; the per-person "
        f"learners in {fixed(summary['ideal']['uwl-per-person']['second_half']['preferred_side'])};"
        f" the oracle in {fixed(summary['ideal']['oracle']['second_half']['preferred_side'])}. "
        "Comfort and success, as defined here, are the zones' and do not count the side; "
        "the side costs reward levels only.",
        "",
        "## Figures",
        "",
        f"Walks of the representative seed ({summary.get('representative_seed')}), the "
        "one whose shared learner's success lies nearest the median:",
        "",
        f"![walk paths around the person]({figures}/passing-paths.png)",
        "",
        f"![learning curves]({figures}/passing-learning.png)",
        "",
        f"![per-person comfort]({figures}/passing-people.png)",
        "",
        "## Reproduce",
        "",
        "```",
        "nice -n 10 uwl reproduce passing --seeds 20 --out runs/passing",
        "python -m lab.docgen.passing --runs runs/passing",
        "uwl pass --plant robot --method uwl --seed 0   # one corridor's day",
        "```",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """``python -m lab.docgen.passing``: write the page from the runs.

    Parameters
    ----------
    argv
        The arguments; the command line's by default.
    """
    parser = argparse.ArgumentParser(description="Write docs/passing.md from the runs.")
    parser.add_argument("--runs", type=Path, default=Path("runs/passing"))
    parser.add_argument("--doc", type=Path, default=Path("docs/passing.md"))
    parser.add_argument("--figures", type=Path, default=Path("docs/figures/passing"))
    args = parser.parse_args(argv)
    summary = json.loads((args.runs / "summary.json").read_text())
    args.figures.mkdir(parents=True, exist_ok=True)
    for f in FIGURES:
        if (args.runs / f).exists():
            shutil.copyfile(args.runs / f, args.figures / f)
    rel = Path("figures") / args.figures.name
    atomic_write_bytes(args.doc, render(summary, rel.as_posix()).encode())


if __name__ == "__main__":
    main()
