"""Write ``docs/every-seed.md`` from a run of ``uwl reproduce every-seed``.

Run it as ``python -m lab.docgen.every_seed RUN_DIR [DOCS_DIR]``: it reads
``RUN_DIR/summary.json``, draws the per-seed figure into ``DOCS_DIR/figures/every-seed/``
and writes ``DOCS_DIR/every-seed.md``.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

from lab.docgen.format import fixed, general, share
from uwl.checkpoint import atomic_write_bytes

FIGURE = "figures/every-seed/per-seed.png"
WALK_FIGURE = "figures/every-seed/single-walk.png"
"""The single walk's comparison of A, R and A-R (Fig. 6-13), copied from the run."""
COMPARISON = "figures/fig6-13-comparison.png"
"""Where ``ch6-single-walk`` draws that comparison, under its folder."""


def _verdict(ok: bool) -> str:
    return "met" if ok else "missed"


def _row(name: str, entry: dict[str, Any]) -> str:
    s, r = entry["success"], entry["regret"]
    return (f"| {name} | {entry['runs']} | {fixed(s['median'])} | {fixed(s['min'])} | "
            f"{fixed(entry['success_p10'])} | {entry['below_0_6']} | "
            f"{entry['competent_by']} of {entry['runs']} | {fixed(r['ratio'])} | "
            f"{fixed(r['worst'])} |")


SYSTEM_NAMES = {"A": "A", "R": "R", "AR": "A-R"}


def _median(entry: dict[str, Any]) -> str:
    return general(entry["median"])


def _single_walk_checks(walk: dict[str, Any], n: int, t: dict[str, Any]
                        ) -> list[tuple[str, str, str, bool]]:
    ar = walk["metrics"]["systems"]["AR"]
    stops = round((ar["stopped_rate"] or 0.0) * n)
    need = math.ceil(t["single_walk_stops"] * n)
    step = ar["stop_step"]["median"]
    return [("single walk: seeds where A-R stops at the lower peak", f"{stops} of {n}",
             f">= {need} of {n}", stops >= need),
            ("single walk: A-R's median stop step", general(step),
             f"<= {t['single_walk_step']}",
             step is not None and step <= t["single_walk_step"])]


BENEFIT = 0.9
"""A-R shows a benefit over A where its measure is below this share of A's."""


def reactive_verdict(table: dict[str, Any], walk: dict[str, Any] | None) -> str:
    """Whether the reactive thread earns its place on these runs, said plainly.

    Parameters
    ----------
    table
        The summary's per-run table: ``PREFERENCE/SYSTEM`` to its regret ratio.
    walk
        The single walk's summary, or ``None`` for a run made before it was measured.

    Returns
    -------
    str
        One or two sentences: where A-R's regret is at least 10% below A's, and whether
        A-R reached the single walk's lower top sooner.
    """
    halves = (("one-peak", "one peak"), ("corridor", "the corridor's upper half"),
              ("corridor-lower", "its lower half"))
    better = [name for key, name in halves
              if table[f"{key}/AR"]["regret"]["ratio"] is not None
              and table[f"{key}/A"]["regret"]["ratio"] is not None
              and table[f"{key}/AR"]["regret"]["ratio"]
              < BENEFIT * table[f"{key}/A"]["regret"]["ratio"]]
    share = f"{1 - BENEFIT:.0%}"
    if better:
        text = (f"A-R's regret is at least {share} below A's on {', '.join(better)}: there "
                "the reactive thread earns its place.")
    else:
        text = (f"So in uwl's default the reactive thread shows no measurable benefit in "
                f"regret on these runs: A-R's is not {share} below A's on any of the three. "
                "Hindsight gives the states a walk passed fast targets as soon as the reward "
                "rises, so the adaptive thread is no longer slow where the reactive thread "
                "was to make up for it (6.2).")
    if walk is None:
        return text
    systems = walk["metrics"]["systems"]
    first_ar = systems["AR"]["first_entry_step"]["median"]
    first_a = systems["A"]["first_entry_step"]["median"]
    if first_ar is not None and first_a is not None and first_ar < BENEFIT * first_a:
        return (text + f" Where it does help is the single walk below: A-R first reaches "
                f"the lower top at a median step of {first_ar:g}, A at {first_a:g}.")
    return text + " Nor does it reach the single walk's lower top sooner than A (below)."


def _single_walk_section(walk: dict[str, Any], n: int) -> list[str]:
    systems = walk["metrics"]["systems"]
    ratios = walk["metrics"]["retention_ratios"]
    rows = [f"| {SYSTEM_NAMES[s]} | {share(m['stopped_rate'], n)} | "
            f"{share(m.get('stopped_but_probes_rate'), n)} | "
            f"{_median(m['stop_step'])} | {_median(m['first_entry_step'])} | "
            f"{_median(m['field_stop_step'])} | {fixed(m['enters_and_leaves_rate'])} |"
            for s, m in systems.items()]
    a, ar = systems["A"], systems["AR"]
    lines = [
        "## The single walk",
        "",
        "The thesis's one walk to the lower peak (`ch6-single-walk`, 6.3) with this "
        "learner, on the same seeds: 40 walks in the corridor's upper half with System A, "
        "then one walk of 400 steps from (-700, -1300) mm into the lower half with A, R "
        "and A-R from the identical state. A walk stops when it holds the top for its "
        "last 20 steps; its stop step is the step from which it never left the top again. "
        "Probes leave a top on purpose and are brought back by the field, so the table "
        "also gives the step from which only probes left it, and the walks that held the "
        "top for their last 20 steps but for probes.",
        "",
        "| system | stops | stops but for probes | stop step (median) | first at the top "
        "(median step) | left only by probes from (median step) | enters and leaves twice "
        "or more |",
        "| --- | --- | --- | --- | --- | --- | --- |",
        *rows,
        "",
        f"Retention of the upper peak, MSE over A's (median per axis): R "
        f"[{fixed(ratios['R_over_A_x']['median'])}, {fixed(ratios['R_over_A_y']['median'])}],"
        f" A-R [{fixed(ratios['AR_over_A_x']['median'])}, "
        f"{fixed(ratios['AR_over_A_y']['median'])}]. The reproduction page's claims for "
        "the single walk, with this learner: "
        + "; ".join(f"*{c['claim']}*: {c['verdict']}" for c in walk["claims"]) + ".",
        "",
    ]
    if COMPARISON in walk.get("figures", []):
        lines += [f"![The single walk]({WALK_FIGURE})", "",
                  f"Seed {walk['representative_seed']} (the seed whose A-R stop step is "
                  "nearest the median): outputs, reward and training error of the walk "
                  "with each system; an x on the reward marks a probe.", ""]
    held, left = ar["field_stop_step"]["median"], ar["stop_step"]["median"]
    if held is not None and left is not None and held < left:
        lines += [
            f"A-R first reaches the lower top at a median step of "
            f"{_median(ar['first_entry_step'])} (A: {_median(a['first_entry_step'])}), and "
            f"its field holds the top from a median step of {held:g} (A: "
            f"{_median(a['field_stop_step'])}); every exit after that is a probe, which "
            "falls off the top and is brought back. A top is probed after a quiet spell "
            "that doubles with each probe round that finds nothing, so probes still leave "
            "it late in the walk, and a stop that allows no exit comes at a median step of "
            f"{left:g}, {left - held:g} steps after the field held the top. Counting a "
            "walk whose last 20 steps leave the top by probes only as stopped, A-R stops "
            f"on {share(ar.get('stopped_but_probes_rate'), n)} seeds (A: "
            f"{share(a.get('stopped_but_probes_rate'), n)}). Without probes "
            "the walk would stop where its field holds the top, but probes are what find "
            "it: [choices](choices.md#the-single-walk-the-probes-not-the-field) has the "
            "single walk with them switched off.",
            "",
        ]
    return lines


def draw(summary: dict[str, Any], path: Path) -> Path:
    """The per-seed figure: success over walks 2-40 and regret against the oracle's.

    Parameters
    ----------
    summary
        The protocol's summary.
    path
        The PNG to write.

    Returns
    -------
    Path
        ``path``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table, prefs = summary["table"], summary["preferences"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    names = [*table, "random preferences"]
    data = [table[n]["success_2_on"] for n in table] + [prefs["success_2_on"]]
    for i, values in enumerate(data):
        left.scatter([i] * len(values), values, s=14, alpha=0.6)
    left.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
    left.set_ylabel("success over walks 2-40, per seed")
    left.set_ylim(-0.05, 1.05)
    left.axhline(summary["targets"]["preferences_p10"], color="grey", lw=0.8, ls="--")
    for name in ("one-peak/AR", "corridor/AR", "corridor-lower/AR"):
        per = [v for v in table[name]["regret"]["per_seed"] if v is not None]
        right.plot(sorted(per), marker="o", ms=3, label=name)
    right.axhline(summary["targets"]["regret_ratio"], color="grey", lw=0.8, ls="--",
                  label="target for the sum")
    right.axhline(summary["targets"]["worst_regret_ratio"], color="grey", lw=0.8, ls=":",
                  label="target for the worst seed")
    right.set_yscale("log")  # one bad seed would flatten the rest
    right.set_xlabel("seeds, sorted")
    right.set_ylabel("regret of walks 6-40 / the oracle's")
    right.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def page(summary: dict[str, Any]) -> str:
    """The page's Markdown.

    Parameters
    ----------
    summary
        The protocol's summary.

    Returns
    -------
    str
        The page.
    """
    t, table, prefs = summary["targets"], summary["table"], summary["preferences"]
    budget, seeds = summary["budget"], summary["seeds"]
    ar, cor, low = table["one-peak/AR"], table["corridor/AR"], table["corridor-lower/AR"]
    no_h = table["one-peak/AR-no-h"]
    n = len(seeds)
    checks = [
        ("regret of walks 6-40 / the oracle's, one-peak", f"{fixed(ar['regret']['ratio'])}",
         f"<= {t['regret_ratio']}", ar["regret"]["ratio"] <= t["regret_ratio"]),
        ("the same, worst seed", f"{fixed(ar['regret']['worst'])}",
         f"<= {t['worst_regret_ratio']}", ar["regret"]["worst"] <= t["worst_regret_ratio"]),
        ("regret of walks 6-40 / the oracle's, corridor upper half",
         f"{fixed(cor['regret']['ratio'])}", f"<= {t['regret_ratio']}",
         cor["regret"]["ratio"] <= t["regret_ratio"]),
        ("the same, worst seed", f"{fixed(cor['regret']['worst'])}",
         f"<= {t['worst_regret_ratio']}", cor["regret"]["worst"] <= t["worst_regret_ratio"]),
        ("seeds competent by walk 5, one-peak", f"{ar['competent_by']} of {n}",
         f"{n} of {n}", ar["competent_by"] == n),
        ("seeds competent by walk 5, corridor upper half", f"{cor['competent_by']} of {n}",
         f"{n} of {n}", cor["competent_by"] == n),
        ("seeds competent by walk 5, corridor lower half", f"{low['competent_by']} of {n}",
         f"{n} of {n}", low["competent_by"] == n),
        ("random preferences: median success over walks 2-40",
         fixed(prefs["success"]["median"]), f">= {t['preferences_median']}",
         prefs["success"]["median"] >= t["preferences_median"]),
        ("random preferences: 10th percentile", fixed(prefs["success_p10"]),
         f">= {t['preferences_p10']}", prefs["success_p10"] >= t["preferences_p10"]),
        ("without h: one-peak median success over walks 2-40",
         fixed(no_h["success"]["median"]), f">= {t['no_h_median']}",
         no_h["success"]["median"] >= t["no_h_median"]),
    ]
    walk = summary.get("single_walk")  # absent from a run made before it was measured
    if walk is not None:
        checks += _single_walk_checks(walk, n, t)
    lines = [
        "# Every seed, every preference",
        "",
        "*Generated by `python -m lab.docgen.every_seed` from a run of "
        "`uwl reproduce every-seed`; edit the generator, not this page.*",
        "",
        "A user runs one seed on their own preference, so this page reports uwl's default "
        "learner (`LearnerConfig()`: rules 8-6 and 8-7 with hindsight, excursions from a "
        "flat area that grow where they find nothing, probe waits shared by blocks of "
        "cells, quiet spells per walk, a fresh probe wait at a wall, a hold where a move "
        "leaves the walk's best reward, the shortest probe wait while a walk is below the "
        "best reward it reached (where the way back up leaves a top's probe back-off as it "
        "was), targets within 0.8 K, an output slope of at least 0.05 in the networks' "
        "training, and each training step sized by the secant of the output's tanh to its "
        "target) per seed rather than as a median alone; [choices](choices.md) says what "
        "each part does and what it measured against the default without them "
        "(`LearnerConfig.without_hindsight()`). Every run: "
        f"{budget['walks']} walks of {budget['steps']} steps, the first "
        f"{budget['slope_starts']} from the reward slope, success when the top reward step "
        f"is held for the last {budget['hold']} steps; seeds {seeds[0]}-{seeds[-1]}. Each "
        "half of the corridor (`corridor`, `corridor-lower`) is learnt by a fresh learner; "
        "the thesis's sequence, the upper half's walks and then the lower's, is "
        "`ch6-corridor-ar` on the [reproduction](reproduction.md) page. The "
        "method was chosen on seeds 0-19, on the corridor's seeds 0-39 and on "
        "preferences drawn from other seeds; but the wall and "
        "growing excursions were looked for because of one seed of this set (1019), and "
        "the kept back-off on the way back up because of another (1014), each on an "
        "earlier version of this page, so those seeds are not unseen (the choices page "
        "has their traces). The "
        f"{budget['preferences']} random "
        "preferences come from `plants.preference.random_single_peak` with seed "
        f"{budget['preference_seed']}, one learner seed each: peaks 400-1400 mm from the "
        "person at any bearing, radii 250-1000 mm, any rotation, 3-12 reward steps, half "
        "of them with a plateau. Regret is the ratio of sums over seeds of "
        "`sum (r_max - r)` over walks 6-40, against the oracle on the same starts, as "
        "`uwl compare` computes it.",
        "",
        "## Targets",
        "",
        "| measure | measured | target | verdict |",
        "| --- | --- | --- | --- |",
        *[f"| {a} | {b} | {c} | {_verdict(ok)} |" for a, b, c, ok in checks],
        "",
        "Where a target is missed, [choices](choices.md#every-seed-hindsight-excursions-"
        "from-a-flat-area-probe-blocks-the-reverse-move) says what the walks show of why.",
        "",
        "## Per run",
        "",
        "| run | seeds | median success | lowest | 10th percentile | below 0.6 | "
        "competent by walk 5 | regret / oracle | worst seed |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        *[_row(name, entry) for name, entry in table.items()],
        _row("random preferences, A-R", prefs),
        "",
        f"![Per seed]({FIGURE})",
        "",
        "Left: each dot one seed (or one random preference). Right: each seed's regret "
        "over the oracle's, sorted.",
        "",
        "## The reactive thread",
        "",
    ]
    a, aa, la = table["one-peak/A"], table["corridor/A"], table["corridor-lower/A"]
    lines += [
        f"System A-R against System A, same seeds and starts: on one-peak, regret "
        f"{fixed(ar['regret']['ratio'])}x the oracle's against {fixed(a['regret']['ratio'])}x, "
        f"lowest success {fixed(ar['success']['min'])} against {fixed(a['success']['min'])}; "
        f"on the corridor's upper half {fixed(cor['regret']['ratio'])}x against "
        f"{fixed(aa['regret']['ratio'])}x; on its lower half {fixed(low['regret']['ratio'])}x "
        f"against {fixed(la['regret']['ratio'])}x, competent by walk 5 on "
        f"{low['competent_by']} and {la['competent_by']} of {n} seeds. "
        + reactive_verdict(table, walk),
        "",
        *(_single_walk_section(walk, n) if walk is not None else []),
        "The thesis's Chapter 5-6 protocols with this learner, and their verdicts, are on "
        "the [reproduction](reproduction.md) page.",
        "",
        "## How it was measured",
        "",
        "```bash",
        f"uwl reproduce every-seed --seeds {n} --first-seed {seeds[0]} --jobs 2 "
        "--out runs/reproduce/every-seed",
        "python -m lab.docgen.every_seed runs/reproduce/every-seed docs",
        "```",
        "",
        f"It took {summary['timing']['wall_s']} s on {summary['timing']['jobs']} workers "
        f"({summary['timing']['cpu_s']} CPU s for the seeds). "
        "[Choices](choices.md) says what each part of the default does and what it "
        "measured on its own.",
    ]
    return "\n".join(lines) + "\n"


def write_page(run: Path, docs: Path) -> Path:
    """Write the page and its figure from a run folder's ``summary.json``.

    Parameters
    ----------
    run
        The folder ``uwl reproduce every-seed --out`` wrote.
    docs
        The documentation folder.

    Returns
    -------
    Path
        The page.
    """
    summary = json.loads((run / "summary.json").read_text())
    draw(summary, docs / FIGURE)
    walk = summary.get("single_walk") or {}
    if COMPARISON in walk.get("figures", []):
        target = docs / WALK_FIGURE
        target.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(target, (run / "ch6-single-walk" / COMPARISON).read_bytes())
    out = docs / "every-seed.md"
    atomic_write_bytes(out, page(summary).encode())
    return out


if __name__ == "__main__":  # pragma: no cover - a command line
    print(write_page(Path(sys.argv[1]), Path(sys.argv[2] if len(sys.argv) > 2 else "docs")))
