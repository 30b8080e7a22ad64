"""Generate ``docs/comparison.md`` from the comparison's cached runs.

``python -m uwl.lab.docgen.comparison`` runs (or loads) ``uwl compare`` on ``one-peak`` and
``corridor`` and writes the document, its figures under ``docs/figures/comparison/`` and
the numbers behind it as ``docs/comparison.json``. SAC and PPO runs are long, so by default
they are only loaded from the cache (``runs/compare/PREFERENCE/runs/``, filled by
``uwl compare`` or ``python -m uwl.lab.compare.runs``); the seeds that have none are reported as
missing. uwl, linear reward-inaction, TAMER, COACH and the oracle are run where the cache
lacks them.
The figures of ``uwl bench --vs sac`` and ``uwl reproduce ch4-rl`` are read from their
JSON outputs when given.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
from pathlib import Path
from typing import Any

from uwl.baselines.lri import LriConfig
from uwl.lab.compare.harness import LABELS, REGRET_FROM, TARGETS, compare, describe, table
from uwl.lab.compare.runs import ALL_METHODS, FULL, QUICK, SB3_SETTINGS, Budget, run_path

PREFERENCES = ("one-peak", "corridor")
FIGURES = Path("figures") / "comparison"
KEEP = ("seeds", "walks_to_competence", "steps_to_competence", "regret_40", "regret_after_5",
        "compute_s_per_step", "walks_run", "env_steps_run", "stopped_at_deadline",
        "window_success")


def _cached_seeds(folder: Path, method: str, seeds: list[int]) -> list[int]:
    return [s for s in seeds if run_path(folder, method, s).is_file()]


def _fmt_ratio(got: dict[str, Any] | None) -> str:
    if not got:
        return "-"
    v = got["value"]
    text = "∞" if math.isinf(v) else f"{v:,.1f}x"
    if got.get("at_least"):
        return "≥ " + text
    if got.get("at_most"):
        return "≤ " + text
    if got.get("undetermined"):
        return "undetermined (neither competent)"
    return text


def _targets(pref: str, result: dict[str, Any]) -> list[str]:
    r = result["ratios"]
    rows = []
    if r.get("lri", {}).get("walks"):
        rows.append(("walks to competence, LRI / uwl", r["lri"]["walks"],
                     TARGETS["walks_vs_lri"], True))
    for m in ("sac", "sac-tuned", "ppo", "ppo-tuned"):
        if r.get(m, {}).get("steps"):
            rows.append((f"env steps to competence, {LABELS[m]} / uwl", r[m]["steps"],
                         TARGETS["steps_vs_sb3"], True))
    out = []
    for what, got, target, at_least in rows:
        verdict = describe(what, got, target, at_least).split("(", 1)[1].rstrip(")")
        out.append(f"| {pref} | {what} | {_fmt_ratio(got)} | "
                   f"{'≥' if at_least else '≤'} {target:g}x | {verdict} |")
    reg = r.get("regret_vs_oracle")
    if reg:
        verdict = describe("", {"value": reg["after_walk_5"]}, TARGETS["regret_vs_oracle"],
                           False).split("(", 1)[1].rstrip(")")
        seeds = sorted(reg["per_seed_after_walk_5"])
        mid = seeds[len(seeds) // 2] if len(seeds) % 2 else \
            (seeds[len(seeds) // 2 - 1] + seeds[len(seeds) // 2]) / 2
        per = ", ".join(f"{v:.2f}" for v in reg["per_seed_after_walk_5"]) + \
            f"; median {mid:.2f}"
        out.append(f"| {pref} | regret over walks {REGRET_FROM}-40, uwl / oracle | "
                   f"{reg['after_walk_5']:.2f}x (per seed: {per}) | ≤ "
                   f"{TARGETS['regret_vs_oracle']:g}x | {verdict} |")
        if reg.get("all_walks") is not None:
            out.append(f"| {pref} | regret over walks 1-40, uwl / oracle (for reference) | "
                       f"{reg['all_walks']:.2f}x | - | - |")
    return out


def _sb3_lines() -> list[str]:
    lines = []
    for m, s in SB3_SETTINGS.items():
        hp = ", ".join(f"`{k}={v}`" for k, v in s["hyperparameters"].items()) or \
            "SB3's defaults"
        reward = "ΔR (what uwl sees)" if s["reward"] == "delta" else "the reward level r"
        lines.append(f"- **{m}** ({LABELS[m]}): {hp}; env reward {reward}.")
    return lines


def _missing(pref: str, result: dict[str, Any], wanted: dict[str, list[int]],
             budget: Budget) -> list[str]:
    got = result["meta"]["seeds_by_method"]
    out = []
    for m, seeds in wanted.items():
        have = got.get(m, [])
        lacking = [s for s in seeds if s not in have]
        if lacking:
            out.append(f"- {pref}, {m}: no run for seed(s) {', '.join(map(str, lacking))}.")
        s = result.get(m, {})
        for seed, cut, n in zip(s.get("seeds", []), s.get("stopped_at_deadline", []),
                                s.get("env_steps_run", []), strict=False):
            if cut:
                out.append(f"- {pref}, {m}, seed {seed}: cut short at {n:,} of its "
                           f"{budget.sb3_steps:,} steps, when the machine's time ran out.")
    return out


def _oracle_mean(result: dict[str, Any], seed: int, budget: Budget) -> float:
    orc = result.get("oracle", {})
    for s, regret in zip(orc.get("seeds", []), orc.get("regret_after_5", []), strict=False):
        if s == seed and regret is not None:
            walks = budget.regret_walks - min(REGRET_FROM, budget.regret_walks) + 1
            return 1.0 - float(regret) / (walks * budget.steps)
    return math.nan


def _bench_section(bench: dict[str, Any] | None) -> list[str]:
    if bench is None:
        return ["No `uwl bench --vs sac` output was given."]
    m = bench["machine"]
    return [
        f"`uwl bench --vs sac --steps {bench['steps_each']}`: uwl (System A-R) and SAC (SB3 "
        "defaults) learn side by side in one process, one torch thread each, taking turns "
        "a walk at a time with the order flipped every walk.",
        "",
        "| learner | steps | seconds | µs per step |", "|---|---|---|---|",
        f"| uwl, System A-R | {bench['steps_each']:,} | {bench['uwl']['seconds']:.2f} | "
        f"{bench['uwl']['s_per_step'] * 1e6:,.0f} |",
        f"| SAC, SB3 defaults | {bench['steps_each']:,} | {bench['sac']['seconds']:.2f} | "
        f"{bench['sac']['s_per_step'] * 1e6:,.0f} |",
        "",
        f"**SAC / uwl compute per step: {bench['ratio_sac_over_uwl']:.2f}x** (after the first "
        f"walk, whose first 100 SAC steps are random and untrained: "
        f"{bench['ratio_after_first_walk']:.2f}x). Machine: {m['cpus']} CPUs, "
        f"{m['processor']}, Python {m['python']}, torch {m['torch']}, stable-baselines3 "
        f"{m['stable_baselines3']}; load average {m['load_average_before'][0]:.1f} before and "
        f"{m['load_average_after'][0]:.1f} after (the machine was shared with other work, so "
        "both absolute times are inflated; the ratio is what the side-by-side run is for).",
    ]


def _ch4_section(ch4: dict[str, Any] | None, figures: list[str]) -> list[str]:
    if ch4 is None:
        return ["No `uwl reproduce ch4-rl` summary was given."]
    rows = ["| D | convergence (mean over seeds ± sd) | spread over states | secondary "
            "surface covers | its mean on the flat area | steps per walk, first 100 | "
            "last 100 |", "|---|---|---|---|---|---|---|"]
    for d, e in sorted(ch4["by_distance"].items()):
        flat = e.get("secondary_mean_flat", {}).get("mean")
        rows.append(f"| {d} | {e['convergence']['mean']:.3f} ± {e['convergence']['std']:.3f} | "
                    f"{e['convergence_spread_over_states']['mean']:.3f} | "
                    f"{e['secondary_coverage']['mean']:.0%} | "
                    f"{'-' if flat is None else f'{flat:.3f}'} | "
                    f"{e['mean_steps_first_walks']['mean']:.0f} | "
                    f"{e['mean_steps_last_walks']['mean']:.1f} |")
    best = ch4["best_distance_by_convergence"]
    bd = ch4["by_distance"]
    d2, d0 = bd["2"], bd["0"]
    shorter = d2["mean_steps_last_walks"]["mean"] < d0["mean_steps_last_walks"]["mean"]
    wider = d2["secondary_coverage"]["mean"] > d0["secondary_coverage"]["mean"] + 0.01
    effects = (f"with D = 2 the last walks take {d2['mean_steps_last_walks']['mean']:.1f} steps "
               f"against {d0['mean_steps_last_walks']['mean']:.1f} with D = 0 "
               f"({'shorter' if shorter else 'not shorter'}), and the secondary surface covers "
               f"{d2['secondary_coverage']['mean']:.0%} of the states against "
               f"{d0['secondary_coverage']['mean']:.0%} ({'wider' if wider else 'no wider'})")
    if "secondary_mean_flat" in d2 and "secondary_mean_flat" in d0:
        m2, m0 = d2["secondary_mean_flat"]["mean"], d0["secondary_mean_flat"]["mean"]
        effects += (f" and stands {'higher' if m2 > m0 else 'no higher'} on the flat area "
                    f"({m2:.3f} against {m0:.3f}: {'more' if m2 > m0 else 'not more'} "
                    "developed, as Fig. 4-8 and 4-9 say)")
    text = [
        f"`uwl reproduce ch4-rl --seeds {len(ch4['seeds'])}`: Ch. 4's own protocol, the "
        f"robot as a position counter on the 30 x 30 states, {ch4['slope_starts']} slope "
        f"starts, walks that end at the goal or after {ch4['max_steps']} steps, "
        f"{ch4['walks']} walks, for each neighbour distance D.", "", *rows, "",
        f"The convergence measure of Fig. 4-5 is highest at D = {best}; the thesis reports "
        "D = 2." + ("" if best == 2 else " This is not reproduced: in our runs neighbour "
                    "learning spreads a rewarded action to states whose own best action "
                    "differs, which keeps their probabilities spread.")
        + f" Besides, {effects}.", ""]
    for f in figures:
        text.append(f"![{Path(f).stem}]({f})")
    return text


def write_doc(results: dict[str, dict[str, Any]], wanted: dict[str, dict[str, list[int]]],
              docs: Path, bench: dict[str, Any] | None, ch4: dict[str, Any] | None,
              ch4_figures: list[str], budget: Budget = FULL, seeds: int = 3,
              sb3_seeds: int = 3) -> Path:
    """Write ``docs/comparison.md`` from the comparison results of each preference."""
    b = budget
    lri = LriConfig()
    lines = [
        "# uwl against reinforcement learning",
        "",
        "*Generated by `python -m uwl.lab.docgen.comparison` from the runs of `uwl compare`; "
        "edit the generator, not this page.*",
        "",
        "The thesis argues that its learner needs orders of magnitude fewer walks than "
        "reinforcement learning. This page measures that on two preferences against the "
        "thesis's own reinforcement learner (linear reward-inaction, Ch. 4), against what a "
        "user would pick today (SAC and PPO from stable-baselines3), against the learners "
        "from a person's signal (TAMER and COACH, told ΔR on every step as uwl is), and "
        "against an oracle that knows the reward surface.",
        "",
        "## The targets",
        "",
        "| preference | measure | measured | target | verdict |", "|---|---|---|---|---|",
    ]
    for pref, result in results.items():
        lines += _targets(pref, result)
    lines += [
        "",
        "Walks and steps: ratios of medians over seeds. A run that never became competent "
        "counts at what it ran (its walks or its steps); where such a run could move a "
        "median, the ratio is a bound, marked ≥ (the baseline would need at least that "
        "many times uwl's walks or steps) or ≤ (uwl's own median is the uncertain one). "
        "Regret: the ratio of the sums over seeds, which the same seeds and starts make a "
        "paired comparison; the per-seed ratios and their median are given beside it.",
        "",
        "## What was run",
        "",
        f"- **Walks.** Every method is measured on the same walks: {b.steps} steps each, "
        f"whatever happens (5.4.1); a walk *succeeds* when the top reward step is held for "
        f"its last {b.hold} steps. Walk k of seed s starts at the same point for every "
        f"method: the starts are drawn as `uwl run` draws them (the first {b.slope_starts} "
        "on the reward slope, the rest anywhere in the allowed region) and handed to SAC "
        "and PPO through the environment's `starts`.",
        "- **Competence**: the first walk after which 9 of the next 10 succeed; environment "
        "steps to competence are the steps of the walks before it. **Regret**: "
        "Σ (r_max - r(x[k+1])) over every step of the first 40 walks, r_max = 1.",
        "- **Corridor**: the `corridor` preference, the upper half of the map (y ≥ 0, "
        "where the first 40 walks of 6.1.2 are), starts and competence within that half.",
        f"- **uwl**: `Learner(plant, LearnerConfig(system=\"AR\"))`, the defaults, "
        f"{b.walks} walks.",
        f"- **Linear reward-inaction** (`uwl.baselines.lri`): 30 x 30 states, 9 actions (the "
        f"8 neighbouring states and staying), H = {lri.rate_limit} in the learning-rate "
        f"control 4-10, ηs = {lri.eta_s}, D = {lri.neighbour_distance:g}; up to "
        f"{b.lri_walks} walks, stopped once competence is established (and 40 walks are "
        "done). It moves one state (100 mm) per step, as Ch. 4's position counter does, "
        "and keeps Ch. 4's goal detector: once on the top step it stands still for the rest "
        "of the walk. Without it, LRI could never hold the goal (staying gives ΔR = 0 and "
        "ΔRs = 0, which 4.2 penalises), so the detector favours LRI here.",
        "- **TAMER and COACH** (`uwl.baselines.Tamer`, `uwl.baselines.Coach`, with their "
        "defaults, those of [teachers](teachers.md)): told ΔR on every step, a graded "
        f"signal both take; {b.walks} walks.",
        f"- **SAC and PPO** (stable-baselines3, `uwl.lab.sb3.train_sb3`): trained "
        f"online from scratch on `uwl/SocialPositioning-v0` (the action in [-1, 1] scaled to "
        f"K = 500 mm), one environment, CPU, seeded; a budget of {b.sb3_steps:,} environment "
        "steps, stopped once competence is established (and 40 walks are done).",
        *_sb3_lines(),
        "  The tuned set is one set, chosen before the runs, not searched: ΔR pays nothing "
        "for holding the goal while the level r pays every step held; γ = 0.95 gives a "
        "horizon of about 20 steps, while the goal is at most about 7 steps away at the "
        "limit; a learning rate of 1e-3 suits a 2-D problem; PPO's rollout of one walk "
        "(400 steps instead of 2048) lets it update every walk.",
        "- **Oracle** (`uwl.baselines.oracle`): knows the surface; from below the top step "
        "it picks the nearest point of the top step, nearest in steps at the limit (the "
        "Chebyshev distance over K, ties by Euclidean distance) on a 10 mm grid, and drives "
        "straight to it with its largest axis at K; on the top step it stays. That is the "
        "fewest steps any controller can take, and a floor for the regret.",
        "- **Compute per step**: the wall time of a run (acting, the plant's steps, "
        "learning) over its environment steps, one torch thread. The runs shared a 2-core "
        "machine with other work, so absolute times are inflated by an amount that varied; "
        "the side-by-side `uwl bench --vs sac` below is the fair comparison.",
        "",
    ]
    for pref, result in results.items():
        summaries = {k: v for k, v in result.items() if k in ALL_METHODS and v.get("seeds")}
        r = result["ratios"]
        lines += [f"## {pref}", "", table(summaries), "",
                  "Each cell: median [range] over seeds; then mean ± the 95% half-width "
                  "(Student t) where there are several seeds. Success per 10 walks: walks "
                  "1-10, 11-20, 21-30, 31-40, over the seeds that ran them.", "",
                  "| baseline | walks to competence, baseline / uwl | env steps to "
                  "competence, baseline / uwl |", "|---|---|---|"]
        for m in ALL_METHODS:
            if m in r:
                lines.append(f"| {LABELS[m]} | {_fmt_ratio(r[m]['walks'])} | "
                             f"{_fmt_ratio(r[m]['steps'])} |")
        ours = result.get("uwl-AR", {})
        for seed, c, regret in zip(ours.get("seeds", []), ours.get("walks_to_competence", []),
                                   ours.get("regret_after_5", []), strict=False):
            if c is None and regret is not None:
                walks = b.regret_walks - min(REGRET_FROM, b.regret_walks) + 1
                mean_r = 1.0 - regret / (walks * b.steps)
                lines += ["", f"uwl never became competent on seed {seed}: over walks "
                          f"{min(REGRET_FROM, b.regret_walks)}-{b.regret_walks} its mean reward "
                          f"was {mean_r:.3f} (the top step is 1), against the oracle's "
                          f"{_oracle_mean(result, seed, b):.3f} on the same starts."]
        lines += ["", f"![{pref} learning curves]({FIGURES / (pref + '.png')})", ""]
    missing = [line for pref, result in results.items()
               for line in _missing(pref, result, wanted[pref], b)]
    lines += ["## What did not finish", ""]
    if missing:
        lines += ["The runs shared a 2-core machine with other work, so each got a small share "
                  "of a core and SAC's steps cost tens of milliseconds; these planned runs did "
                  "not fit in the time there was. Ratios above use the seeds that ran.", ""]
    lines += missing or ["Every planned run finished."]
    lines += ["", "## Compute per step, side by side: `uwl bench --vs sac`", "",
              *_bench_section(bench), "",
              "## Linear reward-inaction on its own protocol: `uwl reproduce ch4-rl`", "",
              *_ch4_section(ch4, ch4_figures), "",
              "## Choices where the issue and the thesis are silent", "",
              "- 4.4.1 gives both H = 0.7 and \"learning rate η is 0.1\". Since 4-10 defines "
              "η from H and the maturity of the action, we use 4-10 with H = 0.7; a fixed "
              "η = η' is available as `LriConfig(fixed_rate=0.1)`.",
              "- 4-7 writes (1 - ηs) rs(p[k]) where 4-8 and the summary 4-9 have "
              "(1 - ηs) rs(p[k+1]); we follow 4-9, which is what makes the surface descend "
              "from the slope.",
              "- Neighbour learning spreads rewards only (\"if state p learns action a, all "
              "other states within distance d learn action a as well\"), to the states "
              "within Euclidean distance D (in states) whose secondary score is lower, each "
              "at its own 4-10 rate times ψr(d). Spreading penalties too gave longer walks.",
              "- LRI's actions move to the centre of the chosen neighbouring state; a move "
              "out of the region is a stay. At a walk's first step ΔR[k-1] is taken as 0.",
              "- LRI needs the reward level r as well as ΔR, for the secondary surface (4-6, "
              "4-9); it takes the plant's reward function.",
              "- The oracle's \"nearest top-step point\" is nearest in steps at the limit.",
              "- \"The first walk after which 9 of the next 10 succeed\" counts from walk 1: "
              "the best possible is walk 1 (400 steps), which the oracle scores; a learner "
              "whose walks 1-10 already hold 9 successes is still at 1, not 0, so that the "
              "ratios stay finite.",
              "- Competence needs 10 walks after it, so uwl and the oracle run 50 walks; "
              "regret is over the first 40 walks for every method, so no run stops before "
              "walk 40.",
              "",
              "## Regenerating this page", "",
              "```bash",
              "# every run, cached under runs/compare/PREF/runs/ (SAC's take hours on a",
              "# shared machine; python -m uwl.lab.compare.runs OUT PREF METHOD SEED ... runs one",
              "# method in a process of its own, --deadline HH:MM cuts an SB3 run short)",
              f"uwl compare one-peak --seeds {seeds} --out runs/compare/one-peak",
              f"uwl compare corridor --seeds {seeds} --out runs/compare/corridor",
              f"uwl bench --vs sac --steps {bench['steps_each'] if bench else 2000} "
              "--out runs/bench-vs-sac.json",
              f"uwl reproduce ch4-rl --seeds {len(ch4['seeds']) if ch4 else 6} "
              "--out runs/reproduce/ch4-rl",
              f"python -m uwl.lab.docgen.comparison --seeds {seeds} --sb3-seeds {sb3_seeds} "
              "--bench runs/bench-vs-sac.json --ch4 runs/reproduce/ch4-rl",
              "```", ""]
    path = docs / "comparison.md"
    path.write_text("\n".join(lines))
    return path


def main(argv: list[str] | None = None) -> int:
    """``python -m uwl.lab.docgen.comparison``: write ``docs/comparison.md`` and its figures."""
    import torch

    parser = argparse.ArgumentParser(prog="python -m uwl.lab.docgen.comparison")
    parser.add_argument("--seeds", type=int, default=3,
                        help="seeds 0..N-1 for uwl, LRI and the oracle (default 3)")
    parser.add_argument("--sb3-seeds", type=int, default=3,
                        help="seeds 0..N-1 for SAC and PPO, loaded from the cache (default 3)")
    parser.add_argument("--run-sb3", action="store_true",
                        help="run the SB3 seeds the cache lacks (long)")
    parser.add_argument("--cached-only", action="store_true",
                        help="uwl, LRI and the oracle too: only the seeds the cache holds")
    parser.add_argument("--runs", type=Path, default=Path("runs/compare"))
    parser.add_argument("--docs", type=Path, default=Path("docs"))
    parser.add_argument("--bench", type=Path, default=None, help="uwl bench --vs sac --out JSON")
    parser.add_argument("--ch4", type=Path, default=None, help="uwl reproduce ch4-rl's --out")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--quick", action="store_true",
                        help="the tiny budget of uwl compare --quick (checks the generator)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    figures = args.docs / FIGURES
    figures.mkdir(parents=True, exist_ok=True)
    results: dict[str, dict[str, Any]] = {}
    wanted: dict[str, dict[str, list[int]]] = {}
    for pref in PREFERENCES:
        folder = args.runs / pref
        seeds = list(range(args.seeds))
        sb3 = list(range(args.sb3_seeds))
        by_method = {m: (sb3 if args.run_sb3 else _cached_seeds(folder, m, sb3))
                     for m in SB3_SETTINGS}
        if args.cached_only:
            by_method.update({m: _cached_seeds(folder, m, seeds) for m in ALL_METHODS
                              if m not in SB3_SETTINGS})
        wanted[pref] = {m: sb3 for m in SB3_SETTINGS}
        if args.cached_only:
            wanted[pref].update({m: seeds for m in ALL_METHODS if m not in SB3_SETTINGS})
        results[pref] = compare(pref, seeds, folder, quick=args.quick, jobs=args.jobs,
                                seeds_by_method=by_method)
        shutil.copyfile(folder / "learning_curve.png", figures / f"{pref}.png")
    bench = json.loads(args.bench.read_text()) if args.bench else None
    ch4 = None
    ch4_figures: list[str] = []
    if args.ch4:
        ch4 = json.loads((args.ch4 / "summary.json").read_text())
        for name in ch4.get("figures", []):
            shutil.copyfile(args.ch4 / name, figures / f"ch4-{name}")
            ch4_figures.append(str(FIGURES / f"ch4-{name}"))
    compact = {"generated_by": "python -m uwl.lab.docgen.comparison",
               "preferences": {p: {"ratios": r["ratios"], "meta": r["meta"],
                                   **{m: {k: v for k, v in r[m].items() if k in KEEP}
                                      for m in ALL_METHODS if m in r}}
                               for p, r in results.items()},
               "bench_vs_sac": bench,
               "ch4_rl": None if ch4 is None else {k: v for k, v in ch4.items()
                                                   if k != "headline"}}
    (args.docs / "comparison.json").write_text(json.dumps(compact, indent=1) + "\n")
    path = write_doc(results, wanted, args.docs, bench, ch4, ch4_figures,
                     QUICK if args.quick else FULL, args.seeds, args.sb3_seeds)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
