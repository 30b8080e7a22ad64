"""``uwl compare PREFERENCE``: uwl against linear reward-inaction, TAMER, COACH, SAC, PPO and
the oracle.

Every method learns from scratch on the same preference, with the same start points and
seeds (:mod:`lab.compare.runs`), and is measured the same way (:mod:`uwl.analysis.competence`):

- walks to competence: the first walk after which 9 of the next 10 succeed;
- environment steps to competence: the steps of those walks;
- cumulative regret ``sum (r_max - r(x[k+1]))`` over the first 40 walks, and over walks
  6 to 40 (after the first five);
- the success rate per window of 10 walks (the learning curve);
- compute time per environment step (wall time of acting and learning over steps).

It writes ``OUT/comparison.json`` (one key per method with its per-seed lists, plus
``meta`` and ``ratios``), ``OUT/comparison.md`` (the table) and ``OUT/learning_curve.png``,
and caches each run under ``OUT/runs/`` so that a second call only adds what is missing.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from functools import partial
from pathlib import Path
from typing import Any

from lab.compare.runs import (
    ALL_METHODS,
    FULL,
    METHODS,
    QUICK,
    SB3_SETTINGS,
    Budget,
    MethodRun,
    load_or_run,
    run_path,
)
from uwl.analysis.competence import (
    MeanCI,
    mean_ci,
    regret_over,
    steps_to_competence,
    walks_to_competence,
    window_success,
)
from uwl.checkpoint import atomic_write_bytes
from uwl.cli.parallel import map_seeds
from uwl.errors import UwlInputError
from uwl.progress import progress

WINDOW = 10
"""Walks per window of the learning curve."""
REGRET_FROM = 6
"""The regret target counts from walk 6: "within 2x of the oracle's after walk 5"."""
TARGETS = {"walks_vs_lri": 50.0, "steps_vs_sb3": 10.0, "regret_vs_oracle": 2.0}
"""The comparison's targets: at least 50x fewer walks than LRI, at least 10x fewer
environment steps than SAC and PPO, regret within 2x of the oracle's after walk 5."""
LABELS = {"uwl-AR": "uwl (System A-R)", "lri": "linear reward-inaction (Ch. 4)",
          "tamer": "TAMER (Knox & Stone 2009)", "coach": "COACH (MacGlashan et al. 2017)",
          "sac": "SAC, SB3 defaults", "ppo": "PPO, SB3 defaults",
          "sac-tuned": "SAC, tuned", "ppo-tuned": "PPO, tuned", "oracle": "oracle"}


def sb3_available() -> bool:
    """Whether stable-baselines3 (the ``baselines`` extra) can be imported."""
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        return False
    return True


# -- running --------------------------------------------------------------------------------
def _task(index: int, tasks: tuple[tuple[str, int], ...], folder: Path, preference: str,
          budget: Budget) -> MethodRun:
    method, seed = tasks[index]
    return load_or_run(folder, method, preference, seed, budget, show_progress=False)


def run_all(preference: str, seeds: Sequence[int], out: Path, budget: Budget,
            methods: Sequence[str] = ALL_METHODS, jobs: int = 1,
            show_progress: bool | None = None,
            seeds_by_method: Mapping[str, Sequence[int]] | None = None
            ) -> dict[str, list[MethodRun]]:
    """Every method's run for every seed, from the cache under ``out`` where it holds one.

    ``seeds_by_method`` gives some methods other seeds than ``seeds`` (fewer SAC seeds
    than uwl seeds where SAC's compute is short, say).
    """
    for m in methods:
        if m not in ALL_METHODS:
            raise UwlInputError(f"unknown method {m!r}; expected one of {', '.join(ALL_METHODS)}")
    chosen = dict(seeds_by_method or {})
    tasks = tuple((m, int(s)) for m in methods for s in chosen.get(m, seeds))
    fn = partial(_task, tasks=tasks, folder=out, preference=preference, budget=budget)
    runs: dict[str, list[MethodRun]] = {m: [] for m in methods}
    with progress(len(tasks), f"compare {preference}", show_progress) as bar:
        if jobs > 1:
            for (m, _), run in zip(tasks, map_seeds(fn, list(range(len(tasks))), jobs),
                                   strict=True):
                runs[m].append(run)
            bar.update(len(tasks))
        else:
            for i, (m, _) in enumerate(tasks):
                runs[m].append(fn(i))
                bar.update(1)
    return runs


# -- measuring ------------------------------------------------------------------------------
CI_KEYS = ("walks_to_competence", "steps_to_competence", "regret_40", "regret_after_5",
           "compute_s_per_step")
"""The per-seed lists of a method's summary that get a mean with its 95% interval."""


def summary_ci(values: Sequence[float | int | None]) -> dict[str, float] | None:
    """The mean of the values that are not ``None`` and its 95% interval, rounded, as a
    summary's ``ci`` holds it; ``None`` where there is none.

    Parameters
    ----------
    values
        One value per seed, ``None`` where a seed has none (never competent, say).

    Returns
    -------
    dict or None
        :class:`uwl.analysis.competence.MeanCI`'s fields, each to 6 decimals.
    """
    got: MeanCI | None = mean_ci([float(v) for v in values if v is not None])
    return None if got is None else {k: round(v, 6) for k, v in asdict(got).items()}


def _median(values: Sequence[float]) -> float | None:
    xs = sorted(values)
    if not xs:
        return None
    mid = len(xs) // 2
    return float(xs[mid]) if len(xs) % 2 else (xs[mid - 1] + xs[mid]) / 2.0


def method_summary(runs: list[MethodRun], budget: Budget) -> dict[str, Any]:
    """The per-seed lists of one method, and their means with 95% intervals."""
    last = budget.regret_walks
    first_after = min(REGRET_FROM, last)
    walks = [walks_to_competence([w.success for w in r.walks]) for r in runs]
    steps = [steps_to_competence(r.walks) for r in runs]
    regret = [regret_over(r.walks, 1, last) for r in runs]
    regret_after = [regret_over(r.walks, first_after, last) for r in runs]
    compute = [r.compute_s_per_step for r in runs]
    out: dict[str, Any] = {
        "seeds": [r.seed for r in runs],
        "walks_to_competence": walks,
        "steps_to_competence": steps,
        "regret_40": regret,
        "regret_after_5": regret_after,
        "regret_walks": [1, last],
        "regret_after_walks": [first_after, last],
        "compute_s_per_step": compute,
        "walks_run": [len(r.walks) for r in runs],
        "env_steps_run": [r.env_steps for r in runs],
        "max_walks": runs[0].settings["max_walks"] if runs else None,
        "window_success": [window_success([w.success for w in r.walks], WINDOW) for r in runs],
        "competent_seeds": sum(c is not None for c in walks),
        "stopped_at_deadline": [bool(r.extra.get("stopped_at_deadline")) for r in runs],
        "settings": runs[0].settings if runs else {},
    }
    out["ci"] = {key: summary_ci(out[key]) for key in CI_KEYS}
    extra = [r.extra for r in runs if r.extra]
    if extra:
        out["extra"] = extra
    return out


def _median_bound(summary: dict[str, Any], key: str) -> tuple[float | None, bool]:
    """The median over seeds of ``key``, a never-competent run counted at what it ran (its
    walks, or its environment steps); and whether that median is only a lower bound, which
    it is when a run so counted could move it (one at or below the median)."""
    values = summary[key]
    ran = summary.get("walks_run" if key == "walks_to_competence" else "env_steps_run")
    if ran is None or len(ran) != len(values):
        ran = [math.inf] * len(values)
    capped = [float(v) if v is not None else float(r) for v, r in zip(values, ran, strict=True)]
    unbounded = [float(v) if v is not None else math.inf for v in values]
    med = _median(capped)
    return med, med is not None and _median(unbounded) != med


def ratio(baseline: dict[str, Any], ours: dict[str, Any], key: str) -> dict[str, Any] | None:
    """Median ``key`` of ``baseline`` over median ``key`` of ``ours`` (medians over seeds).

    A run that never reached competence counts at what it ran. Where such a run could move
    the baseline's median, the ratio is a lower bound (``at_least``); where one could move
    ours, an upper bound (``at_most``); both: ``undetermined``.
    """
    if not baseline.get(key) or not ours.get(key):
        return None
    mb, b_low = _median_bound(baseline, key)
    mo, o_low = _median_bound(ours, key)
    if mb is None or mo is None:
        return None
    value = math.inf if mo == 0 else mb / mo
    return {"value": value, "baseline_median": mb, "uwl_median": mo,
            "at_least": b_low and not o_low, "at_most": o_low and not b_low,
            "undetermined": b_low and o_low}


def ratios(summaries: dict[str, dict[str, Any]], budget: Budget) -> dict[str, Any]:
    """uwl against each baseline: walks and steps to competence, and regret."""
    ours = summaries.get("uwl-AR")
    out: dict[str, Any] = {}
    if ours is None:
        return out
    for m, s in summaries.items():
        if m in ("uwl-AR", "oracle") or not s.get("seeds"):
            continue  # the oracle is competent from walk 1: its bar is the regret
        out[m] = {"walks": ratio(s, ours, "walks_to_competence"),
                  "steps": ratio(s, ours, "steps_to_competence")}
    orc = summaries.get("oracle")
    if orc and orc.get("seeds"):
        first = min(REGRET_FROM, budget.regret_walks)
        def paired(key: str) -> list[tuple[float, float]]:  # the same seed, the same starts
            theirs = dict(zip(orc["seeds"], orc[key], strict=True))
            return [(u, theirs[s]) for s, u in zip(ours["seeds"], ours[key], strict=True)
                    if u is not None and theirs.get(s) is not None and theirs[s] > 0]

        pairs, full = paired("regret_after_5"), paired("regret_40")
        if pairs:
            out["regret_vs_oracle"] = {
                "after_walk_5": sum(u for u, _ in pairs) / sum(o for _, o in pairs),
                "per_seed_after_walk_5": [u / o for u, o in pairs],
                "all_walks": (sum(u for u, _ in full) / sum(o for _, o in full)) if full
                else None,
                "walks": [first, budget.regret_walks]}
    return out


# -- reporting ------------------------------------------------------------------------------
def _fmt(v: float | None, digits: int = 0) -> str:
    if v is None:
        return "-"
    if math.isinf(v):
        return "∞"
    return f"{v:,.{digits}f}"


def _cell(values: Sequence[float | int | None], ci: dict[str, float] | None,
          digits: int = 0) -> str:
    got = [float(v) for v in values if v is not None]
    never = sum(v is None for v in values)
    if not got:
        return f"never ({never}/{len(values)})" if values else "-"
    text = f"{_fmt(_median(got), digits)} [{_fmt(min(got), digits)}-{_fmt(max(got), digits)}]"
    if ci is not None and ci["n"] > 1:
        text += f"; {_fmt(ci['mean'], digits)} ± {_fmt(ci['high'] - ci['mean'], digits)}"
    if never:
        text += f"; never in {never}/{len(values)}"
    return text


def table(summaries: dict[str, dict[str, Any]]) -> str:
    """The comparison as a markdown table."""
    head = ("| method | seeds | walks to competence | env steps to competence | "
            "regret, walks 1-40 | regret, walks 6-40 | success per 10 walks (mean) | "
            "µs per step |")
    lines = [head, "|" + "---|" * 8]
    for m in ALL_METHODS:
        s = summaries.get(m)
        if not s or not s.get("seeds"):
            continue
        ci = s["ci"]
        windows = s["window_success"]
        width = max((len(w) for w in windows), default=0)
        means = []
        for i in range(min(width, 4)):
            vals = [w[i] for w in windows if len(w) > i]
            means.append(f"{sum(vals) / len(vals):.2f}")
        compute = [v * 1e6 for v in s["compute_s_per_step"]]
        cut = [n for n, c in zip(s["env_steps_run"], s["stopped_at_deadline"], strict=True)
               if c]
        seeds_text = str(len(s["seeds"]))
        if cut:
            seeds_text += f" ({len(cut)} cut short at {', '.join(f'{n:,}' for n in cut)} steps)"
        lines.append(
            f"| {LABELS[m]} | {seeds_text} | "
            f"{_cell(s['walks_to_competence'], ci['walks_to_competence'])} | "
            f"{_cell(s['steps_to_competence'], ci['steps_to_competence'])} | "
            f"{_cell(s['regret_40'], ci['regret_40'], 1)} | "
            f"{_cell(s['regret_after_5'], ci['regret_after_5'], 1)} | {' / '.join(means) or '-'} | "
            f"{_cell(compute, None, 0)} |")
    return "\n".join(lines)


def compare(preference: str, seeds: Sequence[int], out: Path, quick: bool = False,
            jobs: int = 1, methods: Sequence[str] | None = None,
            show_progress: bool | None = None, figures: bool = True,
            seeds_by_method: Mapping[str, Sequence[int]] | None = None) -> dict[str, Any]:
    """Run (or load) every method on ``preference`` and write the comparison under ``out``.

    SAC and PPO are left out, with a note, when stable-baselines3 is not installed;
    ``seeds_by_method`` gives some methods other seeds (see :func:`run_all`).
    """
    budget = QUICK if quick else FULL
    chosen = list(methods) if methods is not None else list(ALL_METHODS)
    notes = []
    if not sb3_available():
        dropped = [m for m in chosen if m in SB3_SETTINGS]
        chosen = [m for m in chosen if m not in SB3_SETTINGS]
        if dropped:
            notes.append("stable-baselines3 is not installed: " + ", ".join(dropped) +
                         " left out (pip install -e '.[baselines]')")
    out.mkdir(parents=True, exist_ok=True)
    runs = run_all(preference, seeds, out, budget, chosen, jobs, show_progress,
                   seeds_by_method)
    runs = {m: r for m, r in runs.items() if r}
    summaries = {m: method_summary(r, budget) for m, r in runs.items()}
    name = next(iter(runs.values()))[0].preference if runs and seeds else preference
    result: dict[str, Any] = {
        m: summaries.get(m, {"seeds": [], "walks_to_competence": [],
                             "steps_to_competence": [], "regret_40": [],
                             "compute_s_per_step": [], "skipped": True})
        for m in (*METHODS, *[t for t in chosen if t not in METHODS])}
    result["ratios"] = ratios(summaries, budget)
    result["meta"] = {"preference": name, "seeds": list(seeds), "quick": quick,
                      "seeds_by_method": {m: [r.seed for r in rs] for m, rs in runs.items()},
                      "budget": budget.to_json(), "window": WINDOW, "targets": TARGETS,
                      "notes": notes,
                      "runs": {m: [str(run_path(out, m, r.seed).relative_to(out)) for r in rs]
                               for m, rs in runs.items()}}
    atomic_write_bytes(out / "comparison.json", (json.dumps(result, indent=1) + "\n").encode())
    text = table(summaries)
    atomic_write_bytes(out / "comparison.md", (f"# {name}\n\n{text}\n").encode())
    if figures:
        from lab.compare.figures import plot_learning_curves

        plot_learning_curves(runs, out / "learning_curve.png", name, budget)
    return result


def compare_cli(args: argparse.Namespace) -> int:
    """``uwl compare``: run the comparison and print its table."""
    import torch

    from uwl.cli.parallel import default_jobs

    # one thread for every method, in this process as in the workers, so that the compute
    # per step compares like with like
    torch.set_num_threads(1)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    quick = bool(args.quick)
    out = args.out or Path("runs") / ("compare-quick" if quick else "compare") / \
        Path(args.preference).stem
    result = compare(args.preference, seeds, out, quick=quick, jobs=args.jobs or default_jobs(),
                     methods=getattr(args, "methods", None))
    summaries = {k: v for k, v in result.items() if k in ALL_METHODS and v.get("seeds")}
    print(table(summaries))
    for line in headline(result):
        print(line)
    for note in result["meta"]["notes"]:
        print(f"note: {note}")
    print(f"wrote {out / 'comparison.json'}, {out / 'comparison.md'}")
    return 0


def headline(result: dict[str, Any]) -> list[str]:
    """One line per target: the measured ratio and whether it is met."""
    lines = []
    r = result.get("ratios", {})
    if r.get("lri", {}).get("walks"):
        lines.append(describe("walks to competence, LRI / uwl", r["lri"]["walks"],
                              TARGETS["walks_vs_lri"], True))
    for m in ("sac", "ppo", "sac-tuned", "ppo-tuned"):
        if r.get(m, {}).get("steps"):
            lines.append(describe(f"env steps to competence, {m} / uwl", r[m]["steps"],
                                  TARGETS["steps_vs_sb3"], True))
    if "regret_vs_oracle" in r:
        reg = r["regret_vs_oracle"]
        lines.append(describe("regret after walk 5, uwl / oracle",
                              {"value": reg["after_walk_5"]}, TARGETS["regret_vs_oracle"], False))
    return lines


def describe(what: str, got: dict[str, Any], target: float, at_least: bool) -> str:
    """``what``'s ratio against its target, and by how much a missed target is missed."""
    value = float(got["value"])
    bound = ("≥ " if got.get("at_least") else "≤ " if got.get("at_most") else
             "undetermined, " if got.get("undetermined") else "")
    met = value >= target if at_least else value <= target
    # a bound decides only on one side of the target
    unknown = (at_least and ((got.get("at_most") and met) or (got.get("at_least") and not met))
               ) or bool(got.get("undetermined"))
    if got.get("undetermined"):
        verdict = "undetermined: neither became competent often enough within its budget"
    elif unknown:
        verdict = (f"cannot tell against the target {'≥' if at_least else '≤'} {target:g}x: "
                   "the value is only a bound on that side")
    elif met:
        verdict = f"target {'≥' if at_least else '≤'} {target:g}x met"
    else:
        factor = target / value if at_least else value / target
        verdict = (f"target {'≥' if at_least else '≤'} {target:g}x missed by a factor of "
                   f"{factor:.2f}")
    return f"{what}: {bound}{_fmt(value, 2)}x ({verdict})"
