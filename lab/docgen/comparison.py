"""Generate ``docs/comparison.md`` from the comparison's cached runs.

``python -m lab.docgen.comparison`` runs (or loads) ``uwl compare`` on ``one-peak`` and
``corridor`` and writes the document, its figures under ``docs/figures/comparison/`` and
the numbers behind it as ``docs/comparison.json``. SAC and PPO runs are long, so by default
they are only loaded from the cache (``runs/compare/PREFERENCE/runs/``, filled by
``uwl compare`` or ``python -m lab.compare.runs``); the seeds that have none are reported as
missing. uwl, linear reward-inaction, TAMER, COACH and the oracle are run where the cache
lacks them.
The figures of ``uwl bench --vs sac`` and ``uwl reproduce ch4-rl`` are read from their
JSON outputs when given.

``--reuse docs/comparison.json`` reads some methods' rows back from the JSON an earlier run
of this generator wrote instead of loading or running them (``--reuse-methods``, by default
every method but ``uwl-AR`` that the file holds): the baselines do not use uwl's learner, so
a change to it needs only uwl's rows rerun. The file's budget must be this run's. The rows
read back are the per-seed lists of the file, so the tables and ratios are what their runs
gave. The file keeps no per-walk record, so the learning-curve figures draw those methods
from what it keeps (:func:`lab.compare.figures.stored_curves`): their success per block
of 10 walks, and their regret over walks 1-40 at walk 40. Without ``--ch4``, the
``uwl reproduce ch4-rl`` section is read back from the file too, with the figures an
earlier run left under ``docs/figures/comparison/``.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from lab.compare.figures import plot_learning_curves
from lab.compare.harness import (
    CI_KEYS,
    LABELS,
    REGRET_FROM,
    TARGETS,
    compare,
    describe,
    ratios,
    summary_ci,
    table,
)
from lab.compare.runs import (
    ALL_METHODS,
    FULL,
    QUICK,
    SB3_SETTINGS,
    Budget,
    MethodRun,
    run_path,
)
from lab.docgen import pages
from lab.docgen.format import NONE, fixed
from uwl.baselines.lri import LriConfig
from uwl.errors import UwlInputError

PREFERENCES = ("one-peak", "corridor")
FIGURES = Path("figures") / "comparison"
KEEP = ("seeds", "walks_to_competence", "steps_to_competence", "regret_40", "regret_after_5",
        "compute_s_per_step", "walks_run", "env_steps_run", "stopped_at_deadline",
        "window_success")
"""The per-seed lists of each method that ``docs/comparison.json`` keeps, and that
``--reuse`` reads back."""


def _shown(path: Path) -> str:
    """``path`` as the page may print it: relative as given, or to the working folder; an
    absolute path elsewhere is shortened to its name, so that no machine's folders show."""
    if not path.is_absolute():
        return path.as_posix()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return path.name


def _rows_summary(rows: Mapping[str, Any], seeds: Sequence[int]) -> dict[str, Any]:
    """A method's summary rebuilt from its stored per-seed lists, for the seeds in ``seeds``.

    Parameters
    ----------
    rows
        The method's entry in a ``comparison.json``: a list per key of :data:`KEEP`, one
        item per seed.
    seeds
        The seeds wanted; the others are left out.

    Returns
    -------
    dict
        The lists of :data:`KEEP` for those seeds, with the intervals and the count of
        competent seeds that :func:`lab.compare.harness.method_summary` gives.
    """
    keep = [i for i, s in enumerate(rows["seeds"]) if s in seeds]
    out: dict[str, Any] = {k: [rows[k][i] for i in keep] for k in KEEP}
    out["ci"] = {key: summary_ci(out[key]) for key in CI_KEYS}
    out["competent_seeds"] = sum(c is not None for c in out["walks_to_competence"])
    return out


def load_reuse(path: Path, budget: Budget, methods: Sequence[str] | None = None,
               preferences: Sequence[str] = PREFERENCES
               ) -> tuple[dict[str, dict[str, dict[str, Any]]], dict[str, Any]]:
    """The methods' rows of an earlier ``comparison.json``, to read back instead of rerun.

    Parameters
    ----------
    path
        A ``comparison.json`` this generator wrote.
    budget
        This run's budget; the file's must be the same for every preference.
    methods
        The methods to read back; ``None``: every method but ``uwl-AR`` that the file holds
        with at least one seed, for each preference.
    preferences
        The preferences to read.

    Returns
    -------
    rows : dict
        Per preference, per method read back, the method's entry in the file.
    data : dict
        The whole file (its ``bench_vs_sac``, ``ch4_rl`` and each preference's ``meta``).

    Raises
    ------
    UwlInputError
        If the file is missing or not a comparison's JSON, if a preference's budget is not
        ``budget``, or if a method named in ``methods`` has no rows for a preference, or
        rows that lack one of :data:`KEEP`.
    """
    if not path.is_file():
        raise UwlInputError(f"--reuse {path}: no such file")
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise UwlInputError(f"--reuse {path}: not readable as JSON ({err})") from err
    prefs = data.get("preferences") if isinstance(data, dict) else None
    if not isinstance(prefs, dict):
        raise UwlInputError(f"--reuse {path}: not a comparison.json of "
                            "python -m lab.docgen.comparison (no \"preferences\")")
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for pref in preferences:
        entry = prefs.get(pref)
        if not isinstance(entry, dict):
            raise UwlInputError(f"--reuse {path}: no rows for the preference {pref!r}")
        theirs = entry.get("meta", {}).get("budget")
        if theirs != budget.to_json():
            raise UwlInputError(f"--reuse {path}: {pref}'s budget {theirs} is not this run's "
                                f"{budget.to_json()} (--quick or not?)")
        if methods is None:
            chosen = [m for m in ALL_METHODS if m != "uwl-AR"
                      and isinstance(entry.get(m), dict) and entry[m].get("seeds")]
        else:
            chosen = list(methods)
        out[pref] = {}
        for m in chosen:
            rows = entry.get(m)
            if not isinstance(rows, dict) or not rows.get("seeds"):
                raise UwlInputError(f"--reuse {path}: no rows for {m} on {pref}")
            lacking = [k for k in KEEP if not isinstance(rows.get(k), list)
                       or len(rows[k]) != len(rows["seeds"])]
            if lacking:
                raise UwlInputError(f"--reuse {path}: {m} on {pref} lacks a per-seed list "
                                    f"for {', '.join(lacking)}")
            out[pref][m] = rows
    return out, data


def merge_reused(result: dict[str, Any], reused: Mapping[str, Mapping[str, Any]],
                 old_meta: Mapping[str, Any], seeds: Mapping[str, Sequence[int]],
                 budget: Budget, source: str) -> dict[str, Any]:
    """``result`` of :func:`lab.compare.harness.compare` with rows read back added.

    Parameters
    ----------
    result
        The comparison of the methods run (or loaded from the cache) here.
    reused
        Per method read back, its entry in the earlier ``comparison.json``.
    old_meta
        That preference's ``meta`` in the earlier file.
    seeds
        Per method read back, the seeds wanted; the file's other seeds are left out.
    budget
        The budget of both.
    source
        The file, as the page names it.

    Returns
    -------
    dict
        ``result`` with those methods' summaries, its ratios recomputed over every method,
        and in ``meta`` their seeds, their runs' files as the file gave them, and
        ``reused``: each method read back and the file it came from.
    """
    meta = result["meta"]
    by_method = dict(meta["seeds_by_method"])
    runs = dict(meta["runs"])
    for m, rows in reused.items():
        summary = _rows_summary(rows, seeds[m])
        result[m] = summary
        by_method[m] = summary["seeds"]
        files = old_meta.get("runs", {}).get(m, [])
        if len(files) == len(rows["seeds"]):
            runs[m] = [f for f, s in zip(files, rows["seeds"], strict=True) if s in seeds[m]]
    order = [m for m in ALL_METHODS if m in by_method]
    meta["seeds_by_method"] = {m: by_method[m] for m in order}
    meta["runs"] = {m: runs[m] for m in ALL_METHODS if m in runs}
    meta["reused"] = {m: source for m in ALL_METHODS if m in reused}
    result["ratios"] = ratios({m: result[m] for m in ALL_METHODS
                               if isinstance(result.get(m), dict) and result[m].get("seeds")},
                              budget)
    return result


def _names(methods: Sequence[str]) -> str:
    """The methods' labels, in italics, one from the next by a semicolon (labels hold
    commas)."""
    return "; ".join(f"*{LABELS[m]}*" for m in methods)


def _reuse_lines(results: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """The method section's note on the rows read back with ``--reuse``, if any."""
    groups: dict[tuple[tuple[str, ...], str], list[str]] = {}
    run_here: dict[tuple[str, ...], list[str]] = {}
    for pref, result in results.items():
        reused = result["meta"].get("reused") or {}
        for source in dict.fromkeys(reused.values()):
            names = tuple(m for m in ALL_METHODS if reused.get(m) == source)
            groups.setdefault((names, source), []).append(pref)
        ran = tuple(m for m in ALL_METHODS if m not in reused
                    and isinstance(result.get(m), dict) and result[m].get("seeds"))
        if reused:
            run_here.setdefault(ran, []).append(pref)
    if not groups:
        return []
    every = len(results)
    parts = []
    for (names, source), prefs in groups.items():
        where = "" if len(prefs) == every else f" on {', '.join(prefs)}"
        parts.append(f"the rows of {_names(names)}{where} are those an "
                     f"earlier run of this generator wrote to `{source}`")
    ran_parts = []
    for ran, prefs in run_here.items():
        where = "" if len(prefs) == every else f" (on {', '.join(prefs)})"
        ran_parts.append((_names(ran) or "nothing") + where)
    return [
        f"- **Read back**: {'; '.join(parts)}, read back with `--reuse` rather than loaded "
        "from the cache or rerun. These methods do not use uwl's learner, and the file's "
        "walks and budget are this page's; their compute per step is that of their own runs. "
        f"Run (or loaded from the cache) for this page: {'; '.join(ran_parts)}. The file "
        "keeps each run's success per block of 10 walks and its regret over walks 1-40, "
        "not its every walk, so the learning-curve figures draw the methods read back from "
        "those: a dashed line through their rate of each block (walks 1-10, 11-20, ...) "
        "at the steps where it ends, where the methods run here have the rate over the last "
        "10 walks after every walk, and one marker at walk 40 for their regret, where the "
        "others have the regret after every walk.",
    ]


def _runs_of(folder: Path, result: Mapping[str, Any]) -> dict[str, list[MethodRun]]:
    """The runs behind ``result`` of :func:`lab.compare.harness.compare`, for its figure.

    Parameters
    ----------
    folder
        The comparison's folder, where ``compare`` cached each run.
    result
        Its result, before :func:`merge_reused` adds the files of the rows read back.

    Returns
    -------
    dict
        Per method run (or loaded from the cache), its runs, as ``meta["runs"]`` lists them.
    """
    return {m: [MethodRun.from_json(json.loads((folder / f).read_text())) for f in files]
            for m, files in result["meta"]["runs"].items() if files}


def _cached_seeds(folder: Path, method: str, seeds: list[int]) -> list[int]:
    return [s for s in seeds if run_path(folder, method, s).is_file()]


def _fmt_ratio(got: dict[str, Any] | None) -> str:
    if not got:
        return NONE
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
                       f"{reg['all_walks']:.2f}x | {NONE} | {NONE} |")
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


def _ch4_section(ch4: dict[str, Any] | None, figures: list[str],
                 read_from: str | None = None, lost: Sequence[str] = ()) -> list[str]:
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
                    f"{fixed(flat, 3)} | "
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
    if read_from is not None:
        text += [f"This summary was read back from `{read_from}` (`--reuse`, no `--ch4` "
                 "given), as an earlier run of this generator stored it; linear "
                 "reward-inaction does not use uwl's learner. Its figures are those that run "
                 "left beside this page" + (f"; not found there: {', '.join(lost)}" if lost
                                            else "") + ".", ""]
    for f in figures:
        text.append(f"![{Path(f).stem}]({f})")
    return text


def write_doc(results: dict[str, dict[str, Any]], wanted: dict[str, dict[str, list[int]]],
              docs: Path, bench: dict[str, Any] | None, ch4: dict[str, Any] | None,
              ch4_figures: list[str], budget: Budget = FULL, seeds: int = 3,
              sb3_seeds: int = 3, ch4_from: str | None = None,
              ch4_lost: Sequence[str] = ()) -> Path:
    """Write ``docs/comparison.md`` from the comparison results of each preference.

    Parameters
    ----------
    results
        Per preference, the comparison (:func:`lab.compare.harness.compare`, with the
        rows read back by :func:`merge_reused`, whose ``meta["reused"]`` the method section
        reports).
    wanted
        Per preference, per method, the seeds planned; those without a run are reported.
    docs
        The folder of the page.
    bench
        ``uwl bench --vs sac``'s JSON output, or ``None``.
    ch4
        ``uwl reproduce ch4-rl``'s summary, or ``None``.
    ch4_figures
        Its figures, relative to ``docs``.
    budget
        The comparison's budget.
    seeds
        The seeds of uwl, LRI, TAMER, COACH and the oracle.
    sb3_seeds
        The seeds of SAC and PPO.
    ch4_from
        The file ``ch4`` was read back from, if it was.
    ch4_lost
        Its figures that were not found.

    Returns
    -------
    Path
        The page written.
    """
    b = budget
    prefs = []
    for pref, result in results.items():
        summaries = {k: v for k, v in result.items() if k in ALL_METHODS and v.get("seeds")}
        r = result["ratios"]
        never = []
        ours = result.get("uwl-AR", {})
        for seed, c, regret in zip(ours.get("seeds", []), ours.get("walks_to_competence", []),
                                   ours.get("regret_after_5", []), strict=False):
            if c is None and regret is not None:
                walks = b.regret_walks - min(REGRET_FROM, b.regret_walks) + 1
                mean_r = 1.0 - regret / (walks * b.steps)
                never.append(f"uwl never became competent on seed {seed}: over walks "
                             f"{min(REGRET_FROM, b.regret_walks)}-{b.regret_walks} its mean "
                             f"reward was {mean_r:.3f} (the top step is 1), against the "
                             f"oracle's {_oracle_mean(result, seed, b):.3f} on the same starts.")
        reused = [m for m in ALL_METHODS if m in (result["meta"].get("reused") or {})]
        ran = any(isinstance(result.get(m), dict) and result[m].get("seeds")
                  for m in ALL_METHODS)
        prefs.append({"name": pref, "table": table(summaries), "never": never,
                      "ratios": [(LABELS[m], _fmt_ratio(r[m]["walks"]),
                                  _fmt_ratio(r[m]["steps"])) for m in ALL_METHODS if m in r],
                      "figure": str(FIGURES / (pref + ".png")) if ran else "",
                      "reused": _names(reused) if reused else ""})
    text = pages.render(
        "comparison.md.j2", b=b, lri=LriConfig(), prefs=prefs,
        targets=[row for pref, result in results.items() for row in _targets(pref, result)],
        sb3=_sb3_lines(), reuse=_reuse_lines(results),
        missing=[line for pref, result in results.items()
                 for line in _missing(pref, result, wanted[pref], b)],
        bench=_bench_section(bench), ch4=_ch4_section(ch4, ch4_figures, ch4_from, ch4_lost),
        seeds=seeds, sb3_seeds=sb3_seeds, bench_steps=bench["steps_each"] if bench else 2000,
        ch4_seeds=len(ch4["seeds"]) if ch4 else 6)
    path = docs / "comparison.md"
    path.write_text(text)
    return path


def main(argv: list[str] | None = None) -> int:
    """``python -m lab.docgen.comparison``: write ``docs/comparison.md`` and its figures."""
    import torch

    parser = argparse.ArgumentParser(prog="python -m lab.docgen.comparison")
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
    parser.add_argument("--reuse", type=Path, default=None, metavar="JSON",
                        help="read the rows of --reuse-methods back from an earlier "
                        "comparison.json instead of loading or running them; without --ch4, "
                        "its ch4-rl summary too")
    parser.add_argument("--reuse-methods", nargs="+", choices=ALL_METHODS, default=None,
                        metavar="M", help="the methods --reuse reads back (default: every "
                        "method but uwl-AR that the file holds); one of "
                        f"{', '.join(ALL_METHODS)}")
    args = parser.parse_args(argv)
    budget = QUICK if args.quick else FULL
    if args.reuse_methods is not None and args.reuse is None:
        raise UwlInputError("--reuse-methods needs --reuse JSON")
    reuse: dict[str, dict[str, dict[str, Any]]] = {p: {} for p in PREFERENCES}
    earlier: dict[str, Any] = {}
    source = ""
    if args.reuse is not None:
        reuse, earlier = load_reuse(args.reuse, budget, args.reuse_methods)
        source = _shown(args.reuse)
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
        reused = reuse[pref]
        for m in reused:
            wanted[pref][m] = sb3 if m in SB3_SETTINGS else seeds
        run_here = [m for m in ALL_METHODS if m not in reused]
        results[pref] = compare(pref, seeds, folder, quick=args.quick, jobs=args.jobs,
                                methods=run_here, seeds_by_method=by_method, figures=False)
        runs = _runs_of(folder, results[pref])
        if reused:
            merge_reused(results[pref], reused,
                         earlier["preferences"][pref].get("meta", {}),
                         {m: wanted[pref][m] for m in reused}, budget, source)
            print(f"{pref}: read back {', '.join(reused)} from {source}")
        stored = {m: results[pref][m] for m in reused}
        if runs or any(rows.get("seeds") for rows in stored.values()):
            plot_learning_curves(runs, figures / f"{pref}.png",
                                 results[pref]["meta"]["preference"], budget, stored)
    bench = json.loads(args.bench.read_text()) if args.bench else None
    ch4 = None
    ch4_figures: list[str] = []
    ch4_from: str | None = None
    ch4_lost: list[str] = []
    if args.ch4:
        ch4 = json.loads((args.ch4 / "summary.json").read_text())
        for name in ch4.get("figures", []):
            shutil.copyfile(args.ch4 / name, figures / f"ch4-{name}")
            ch4_figures.append(str(FIGURES / f"ch4-{name}"))
    elif earlier.get("ch4_rl"):
        ch4, ch4_from = earlier["ch4_rl"], source
        for name in ch4.get("figures", []):
            if (figures / f"ch4-{name}").is_file():
                ch4_figures.append(str(FIGURES / f"ch4-{name}"))
            else:
                ch4_lost.append(f"ch4-{name}")
        print(f"read the ch4-rl summary back from {source}")
    compact = {"generated_by": "python -m lab.docgen.comparison",
               "preferences": {p: {"ratios": r["ratios"], "meta": r["meta"],
                                   **{m: {k: v for k, v in r[m].items() if k in KEEP}
                                      for m in ALL_METHODS if m in r}}
                               for p, r in results.items()},
               "bench_vs_sac": bench,
               "ch4_rl": None if ch4 is None else {k: v for k, v in ch4.items()
                                                   if k != "headline"}}
    (args.docs / "comparison.json").write_text(json.dumps(compact, indent=1) + "\n")
    path = write_doc(results, wanted, args.docs, bench, ch4, ch4_figures, budget, args.seeds,
                     args.sb3_seeds, ch4_from, ch4_lost)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
