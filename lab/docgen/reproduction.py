"""Write ``docs/reproduction.md`` from the Chapter 5 and 6 protocols' summaries.

Usage::

    python -m lab.docgen.reproduction --run --seeds 20 --jobs 2   # run, then write
    python -m lab.docgen.reproduction                             # write from the runs
    python -m lab.docgen.reproduction --run --variant uwl --runs runs/reproduce-uwl
    python -m lab.docgen.reproduction --beside runs/reproduce-uwl # both methods
    python -m lab.docgen.reproduction --run --variant uwl --first-seed 100 \
        --names ch5-one-peak ch6-corridor-a ch6-corridor-ar --runs runs/reproduce-uwl-100
    python -m lab.docgen.reproduction --beside runs/reproduce-uwl \
        --holdout runs/reproduce-uwl-100                              # and held-out seeds

``--run`` runs the five protocols in order (``ch6-single-walk`` after ``ch6-corridor-a``,
whose state after walk 40 it starts from) into ``RUNS/NAME`` and times them; seeds already
done there are reused, so ``--seeds 10`` after ``--seeds 5`` computes five more. The page, its
figures (shrunk copies of the protocols' own) and a compact ``reproduction-summary.json``
are then written from the ``summary.json`` files alone: every number on the page comes from
a run, none is typed.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import time
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any

from lab.docgen import pages
from lab.docgen.format import FULL, NONE, auto, spread
from lab.reproduce import ReproduceOptions, reproduce
from lab.reproduce.common import VARIANTS, Variant
from uwl.checkpoint import atomic_write_bytes

ORDER = ("ch5-one-peak", "ch6-corridor-a", "ch6-single-walk", "ch6-corridor-ar", "ch6-clicks")
"""The protocols, in the order they run."""
DOC_FIGURES = {
    "ch5-one-peak": ("fig5-2-walks.png", "fig5-4-integrated-output.png",
                     "success-by-walk.png"),
    "ch6-corridor-a": ("fig6-2-walks-a.png", "fig6-4-integrated-output-a.png",
                       "success-by-walk-a.png"),
    "ch6-single-walk": ("fig6-13-comparison.png",),
    "ch6-corridor-ar": ("fig6-14-walks-ar.png", "fig6-17-integrated-output-ar.png",
                        "success-by-walk-ar.png"),
    "ch6-clicks": ("fig6-19-walks-target.png", "fig6-20-walks-around.png",
                   "fig6-21-walks-difficult.png"),
}
"""The figures each section shows (the protocols draw more, under ``RUNS/NAME/figures``)."""
FIGURE_WIDTH = 560
"""Pixels across a figure copied into the docs."""
TITLES = {
    "ch5-one-peak": "Chapter 5: System A on one peak (Fig. 5-2 to 5-7)",
    "ch6-corridor-a": "Chapter 6.1: the corridor with System A (Fig. 6-2 to 6-5)",
    "ch6-single-walk": "Chapter 6.3: one walk to the lower peak with A, R and A-R (Fig. 6-13)",
    "ch6-corridor-ar": "Chapter 6.4: the corridor with System A-R (Fig. 6-14 to 6-17)",
    "ch6-clicks": "Chapter 6.5: teaching by sparse, noisy clicks (Fig. 6-19 to 6-21)",
}


# -- running ---------------------------------------------------------------------------------
def _protocol_functions() -> dict[str, Callable[..., dict[str, Any]]]:
    from lab.reproduce import ch5, ch6, clicks

    return {"ch5-one-peak": ch5.run, "ch6-corridor-a": partial(ch6.run_corridor, system="A"),
            "ch6-single-walk": ch6.run_single_walk,
            "ch6-corridor-ar": partial(ch6.run_corridor, system="AR"), "ch6-clicks": clicks.run}


def run_variant(name: str, options: ReproduceOptions, variant: Variant) -> dict[str, Any]:
    """Run protocol ``name`` with the method ``variant`` and write its ``summary.json``."""
    return reproduce(name, options, variant)


def run_all(runs: Path, seeds: int, jobs: int, quick: bool = False,
            names: Sequence[str] = ORDER, variant: Variant = "thesis",
            first_seed: int = 0) -> dict[str, Any]:
    """Run the protocols into ``runs/NAME``; returns their wall times."""
    import os

    timing: dict[str, Any] = {"protocols": {}, "cpu_count": os.cpu_count(), "jobs": jobs,
                              "seeds": seeds, "load_average_start": os.getloadavg()[0]}
    start = time.perf_counter()
    for name in names:
        t0 = time.perf_counter()
        run_variant(name, ReproduceOptions(seeds=seeds, out=runs / name, jobs=jobs,
                                           first_seed=first_seed, quick=quick,
                                           show_progress=None), variant)
        timing["protocols"][name] = round(time.perf_counter() - t0, 1)
    timing["total_s"] = round(time.perf_counter() - start, 1)
    timing["load_average_end"] = os.getloadavg()[0]
    # a run with more seeds computes only the seeds not yet done: keep every round's times
    path = runs / "timing.json"
    rounds = json.loads(path.read_text())["rounds"] if path.is_file() else []
    rounds = [r for r in rounds if r["seeds"] < seeds and r.get("quick") == quick]
    timing["quick"] = quick
    rounds.append(timing)
    atomic_write_bytes(path, (json.dumps({"rounds": rounds}, indent=1) + "\n").encode())
    return timing


# -- formatting ------------------------------------------------------------------------------
def _spread(s: dict[str, Any] | None) -> str:
    """A spread in :data:`~lab.docgen.format.FULL`; a dict of values that is no spread as
    ``key value, ...``."""
    if s and "median" not in s:
        return ", ".join(f"{k} {auto(v)}" for k, v in s.items())
    return spread(s, FULL, number="auto")


def _measured(m: dict[str, Any]) -> str:
    if "median" in m:
        return _spread(m)
    parts = []
    for k, v in m.items():
        parts.append(f"{k.replace('_', ' ')}: " + (_spread(v) if isinstance(v, dict)
                                                    else f"**{auto(v)}**"))
    return "; ".join(parts)


def _verdict(v: str) -> str:
    return {"reproduced": "reproduced", "not reproduced": "**not reproduced**"}.get(v, v)


def _table(rows: list[list[str]], header: list[str]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    out += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows]
    return out


def _load(runs: Path, name: str) -> dict[str, Any] | None:
    path = runs / name / "summary.json"
    if not path.is_file():
        return None
    data: dict[str, Any] = json.loads(path.read_text())
    return data


# -- cross-protocol contrasts ----------------------------------------------------------------
def corridor_contrasts(a: dict[str, Any] | None, ar: dict[str, Any] | None
                       ) -> list[dict[str, Any]]:
    """The corridor's A-R against A: lower-half successes and retention of the upper peak."""
    if a is None or ar is None:
        return []
    from scipy.stats import mannwhitneyu

    sa = [s["lower_successes"] for s in a["per_seed"]]
    sar = [s["lower_successes"] for s in ar["per_seed"]]
    med_a = a["metrics"]["lower_successes"]["median"]
    med_ar = ar["metrics"]["lower_successes"]["median"]
    p = float(mannwhitneyu(sar, sa, alternative="greater").pvalue) if sa and sar else math.nan
    clearly = med_ar is not None and med_a is not None and med_ar - med_a >= 3 and p < 0.05
    ratios = []
    for axis in ("x", "y"):
        ma = a["metrics"][f"retention_mse_{axis}"]["median"]
        mar = ar["metrics"][f"retention_mse_{axis}"]["median"]
        ratios.append(mar / ma if ma and mar is not None else None)
    return [
        {"claim": "A-R succeeds on more lower walks than A",
         "thesis": "A-R: 18 of 20 lower walks succeed; A: the desired performance is not "
         "reached", "measured": f"median lower successes A-R {auto(med_ar)} against A "
         f"{auto(med_a)} (one-sided Mann-Whitney p = {auto(p)})",
         "verdict": "reproduced" if clearly else "not reproduced"},
        {"claim": "A-R keeps the upper peak as A does",
         "thesis": "A-R's upper surface is as close to the old one as A's",
         "measured": "median retention MSE of A-R over A's, per axis: " + auto(ratios),
         "verdict": "reproduced" if all(r is not None and r <= 2 for r in ratios)
         else "not reproduced"},
    ]


# -- the page ---------------------------------------------------------------------------------
def _contrast_rows(contrasts: list[dict[str, Any]], alt: list[dict[str, Any]] | None
                   ) -> list[list[str]]:
    rows = []
    others = {c["claim"]: c for c in alt or []}
    for c in contrasts:
        row = [c["claim"], c["thesis"], c["measured"], _verdict(c["verdict"])]
        if alt is not None:
            o = others.get(c["claim"])
            row += [o["measured"], _verdict(o["verdict"])] if o else [NONE, NONE]
        rows.append(row)
    return rows


def _figures(runs: Path, docs: Path, name: str, summary: dict[str, Any], tag: str = ""
             ) -> list[str]:
    out = docs / "figures" / "reproduction"
    lines = []
    for fig in DOC_FIGURES[name]:
        src = runs / name / "figures" / fig
        if not src.is_file():
            continue
        dst = out / f"{tag}{name}-{fig}"
        shrink_png(src, dst, FIGURE_WIDTH)
        lines.append(f"![{tag}{name}: {fig[:-4]}](figures/reproduction/{dst.name})")
    return lines


def shrink_png(src: Path, dst: Path, width: int) -> Path:
    """Copy a PNG at most ``width`` pixels wide, in 128 colours, to keep the docs small."""
    from PIL import Image

    dst.parent.mkdir(parents=True, exist_ok=True)
    with Image.open(src) as img:
        rgb = img.convert("RGB")
        if rgb.width > width:
            rgb = rgb.resize((width, round(rgb.height * width / rgb.width)),
                             Image.Resampling.LANCZOS)
        rgb.quantize(colors=128).save(dst, optimize=True)
    return dst


def _claims_rows(summary: dict[str, Any], other: dict[str, Any] | None = None
                 ) -> list[list[str]]:
    rows = []
    others = {c["claim"]: c for c in (other or {}).get("claims", [])}
    for c in summary.get("claims", []):
        row = [c["claim"], c["thesis"], _claim_value(c), _verdict(c["verdict"])]
        if other is not None:
            o = others.get(c["claim"])
            row += [_claim_value(o), _verdict(o["verdict"])] if o else [NONE, NONE]
        rows.append(row)
    return rows


def _claim_value(c: dict[str, Any]) -> str:
    unit = f" ({c['unit']})" if c.get("unit") else ""
    measured = c["measured"] if isinstance(c["measured"], str) else _measured(c["measured"])
    return measured + unit


def _timing_lines(present: dict[str, dict[str, Any]], rounds: list[dict[str, Any]]
                  ) -> list[str]:
    """The suite's cost: CPU time per protocol, the wall time that implies on 2 free cores,
    and the wall time measured by ``--run`` under whatever else shared the machine."""
    timed = {n: s["timing"] for n, s in present.items() if "timing" in s}
    if not timed:
        return []
    cpu = sum(t.get("cpu_s", 0.0) for t in timed.values())
    per = ", ".join(f"{n} {t.get('cpu_s', 0.0):.0f} s for {len(present[n]['seeds'])} seeds"
                    for n, t in timed.items())
    at_20 = sum(t.get("cpu_s", 0.0) * 20 / len(present[n]["seeds"]) for n, t in timed.items())
    lines = [f"- Cost of the seeds' computation: **{cpu / 60:.1f} CPU minutes** ({per}), "
             f"so **{at_20 / 120:.1f} min** of wall time for the suite at 20 seeds on 2 "
             "free cores with `--jobs 2` (CPU time per seed times 20, over 2; figures and "
             "start-up add under a minute per protocol)."]
    if rounds:
        wall = sum(r["total_s"] for r in rounds)
        each = "; ".join(f"up to {r['seeds']} seeds, {r['total_s'] / 60:.1f} min with "
                         f"{r['jobs']} worker(s), load average {r['load_average_start']:.1f} "
                         f"to {r['load_average_end']:.1f}" for r in rounds)
        lines.append(f"- Measured: **{wall / 60:.1f} min** of wall time on "
                     f"{rounds[-1]['cpu_count']} cores in {len(rounds)} round(s) of `--run`, "
                     f"each computing only the seeds not yet done ({each}); the load "
                     "average above the core count is other work that shared the machine.")
    return lines


SECTION_NOTES = {
    "ch5-one-peak": [
        "40 walks of 400 steps on `one-peak`; walks 1-3 start on the reward slope, the rest "
        "anywhere; weights never reset (5.4.1). Success: the top reward step held for the "
        "last 20 steps.",
        "Oscillation at the peak: half the peak-to-peak swing of each output over the last 20 "
        "steps of the successful walks among walks 31-40, as a share of K = 500 mm/step "
        "(the largest axis; per-seed median).",
        "Flat-area starts: the random-start walks (4-40) whose start has reward 0.",
        "Oscillations are rounded to 1e-6 of K (0.5 µm): a 0 means the robot stood still.",
    ],
    "ch6-corridor-a": [
        "40 walks in the upper half (`corridor`), then 20 in the lower (`corridor-lower`), "
        "400 steps each, random starts within the half; walks 41-60 are the lower half.",
        "A failed lower walk that ends with reward >= the `near_goal_reward` counts as a "
        "local minimum near the goal.",
        "Retention MSE: the upper half of the output surface after walk 60 against after walk "
        "40, per output network, in units of K.",
    ],
    "ch6-single-walk": [
        "From the state of `ch6-corridor-a` after its walk 40 (the same seed), one 400-step "
        "walk in the lower half from [-700, -1300] mm, with A, R and A-R each from the "
        "identical state (its checkpoint with the system changed).",
        "Stops: the top step held for the last 20 steps; stop step: the step from which it "
        "stayed; enters and leaves: at least 2 entries into and 2 exits from the top step.",
        "Retention MSE: the upper half of the output surface after the walk against before, "
        "per output network, in units of K; the ratios are taken seed by seed.",
    ],
    "ch6-corridor-ar": [
        "As `ch6-corridor-a`, with both threads (Fig. 6-10).",
    ],
    "ch6-clicks": [
        "A simulated person comments on a random share `comment_rate` of steps: +1 when the "
        "move ended at the goal (within `goal_radius_mm`) or brought the robot at least "
        "`progress_mm` nearer along the wanted route, else -1; a share `wrong_clicks` of "
        "clicks is flipped. A robot that moved less than `still_mm` away from the goal gets "
        "no click, and a comment due then waits for its next move: people \"comment on the "
        "movement of the robot rather than its position\" and learnt to wait when it stopped "
        "(6.5.2). Rules 6-3 and 6-4 select the training data; System A-R.",
        "Phases: `target` [-1000, 1000] mm straight, from random weights; `around` the same "
        "goal around a disc about the person (do not cross their front or back), from the "
        "learnt state; `difficult` [1000, -1000] mm around the disc, from random weights.",
        "A walk ends when the robot has stayed at the goal for `hold` steps, or after "
        "`max_steps`. The person stops giving feedback after a walk in which the robot "
        "reached and held the goal within `prompt_steps` steps (walks until satisfied); "
        "`check_walks` silent walks then test what was learnt.",
    ],
}


def _details(name: str, s: dict[str, Any]) -> list[str]:
    m = s.get("metrics", {})
    rows: list[list[str]] = []
    if name == "ch6-single-walk":
        for system, v in m.get("systems", {}).items():
            for k, val in v.items():
                rows.append([f"{system}: {k.replace('_', ' ')}",
                             _spread(val) if isinstance(val, dict) else auto(val)])
        for k, val in m.get("retention_ratios", {}).items():
            rows.append([k.replace("_", " "), _spread(val)])
        u = m.get("upper_success_rate_from_walk_2")
        rows.append(["upper walks 2-40 that succeed (System A)", _spread(u)])
    elif name == "ch6-clicks":
        for phase, v in m.items():
            for k, val in v.items():
                if k == "route":
                    rows.append([f"{phase}: route", f"goal {auto(val['goal_mm'])} mm, "
                                 f"keep-out radius {auto(val['keep_out_mm'])} mm"])
                    continue
                rows.append([f"{phase}: {k.replace('_', ' ')}",
                             _spread(val) if isinstance(val, dict) else auto(val)])
    else:
        for k, val in m.items():
            rows.append([k.replace("_", " "), _spread(val) if isinstance(val, dict)
                         else auto(val)])
    return _table(rows, ["measurement", "median over seeds (spread)"])


def _holdout_lines(holdout: Path) -> list[str]:
    """uwl's default on seeds no choice was made on: each protocol's claims and the
    corridor's contrasts."""
    found = {n: s for n in ORDER if (s := _load(holdout, n)) is not None}
    if not found:
        return []
    header = ["protocol", "claim", "the thesis", "uwl's default: median (spread)", "verdict"]
    rows = [[f"`{n}` (seeds {s['seeds'][0]}-{s['seeds'][-1]})", *r]
            for n, s in found.items() for r in _claims_rows(s)]
    rows += [["`ch6-corridor-a` vs `-ar`", *r] for r in _contrast_rows(corridor_contrasts(
        found.get("ch6-corridor-a"), found.get("ch6-corridor-ar")), None)]
    return ["", "## uwl's default on held-out seeds", "",
            "uwl's probes were chosen on seeds 0-5 of the corridor (`docs/choices.md`), which "
            "are among the seeds above. The same protocols on seeds no choice was made on:",
            "", *_table(rows, header)]


def write_page(runs: Path, docs: Path, other: Path | None = None,
               holdout: Path | None = None) -> Path:
    """Write ``docs/reproduction.md``, its figures and ``reproduction-summary.json``.

    ``other`` holds the same protocols run with uwl's default method, if they were: their
    claims are shown beside the thesis's method's. ``holdout`` holds uwl's default run on
    other seeds, shown in a section of its own.
    """
    summaries = {n: _load(runs, n) for n in ORDER}
    alt = {n: _load(other, n) for n in ORDER} if other is not None else {}
    alt_contrasts = corridor_contrasts(alt.get("ch6-corridor-a"), alt.get("ch6-corridor-ar"))
    present = {n: s for n, s in summaries.items() if s is not None}
    timing_path = runs / "timing.json"
    rounds = json.loads(timing_path.read_text())["rounds"] if timing_path.is_file() else []
    contrasts = corridor_contrasts(summaries["ch6-corridor-a"], summaries["ch6-corridor-ar"])
    shutil.rmtree(docs / "figures" / "reproduction", ignore_errors=True)
    shown_alt = any(v is not None for v in alt.values())
    header = ["claim", "the thesis", "thesis's method: median (spread)", "verdict"]
    if shown_alt:
        header += ["uwl's default: median (spread)", "verdict"]
    rows = []
    for n, s in present.items():
        for r in _claims_rows(s, alt.get(n) or ({} if shown_alt else None)):
            rows.append([f"`{n}`", *r])
    contrast_rows = _contrast_rows(contrasts, alt_contrasts if shown_alt else None)
    rows += [["`ch6-corridor-a` vs `-ar`", *r] for r in contrast_rows]
    sections = []
    for n in ORDER:
        found = summaries[n]
        section: dict[str, Any] = {"name": n, "title": TITLES[n], "s": found}
        sections.append(section)
        if found is None:
            continue
        s = found
        found_alt = alt.get(n)
        extra = {k: s[k] for k in ("comment_rate", "wrong_clicks", "goal_radius_mm",
                                   "progress_mm", "still_mm", "near_goal_reward",
                                   "lower_seed_offset")
                 if k in s}
        section.update(
            budget={**s.get("budget", {}), **extra},
            claims="\n".join(_table(_claims_rows(s, found_alt or ({} if shown_alt else None)),
                                    header)),
            contrasts=("\n".join(_table(contrast_rows, header))
                       if n == "ch6-corridor-ar" and contrast_rows else ""),
            details="\n".join(_details(n, s)), alt=found_alt,
            alt_details="\n".join(_details(n, found_alt)) if found_alt is not None else "",
            figures=_figures(runs, docs, n, s),
            alt_figures=(_figures(other, docs, n, found_alt, tag="uwl-")
                         if found_alt is not None and other is not None else []))
    text = pages.render(
        "reproduction.md.j2", present=present, alt=alt, shown_alt=shown_alt,
        quick=any(s.get("quick") for s in present.values()),
        variants=sorted({s.get("variant", NONE) for s in present.values()}),
        counts=sorted({len(s["seeds"]) for s in present.values()}),
        timing=_timing_lines(present, rounds),
        verdicts="\n".join(_table(rows, ["protocol", *header])),
        sections=sections, NOTES=SECTION_NOTES,
        holdout=_holdout_lines(holdout) if holdout is not None else [],
        weakness_lost=_weakness_lost(summaries.get("ch6-single-walk"),
                                     alt.get("ch6-single-walk")))
    page = docs / "reproduction.md"
    atomic_write_bytes(page, text.encode())
    compact = {n: {k: s[k] for k in ("seeds", "quick", "variant", "metrics", "claims",
                                      "representative_seed", "timing") if k in s}
               for n, s in present.items()}
    compact["corridor_contrasts"] = contrasts  # type: ignore[assignment]
    if rounds:
        compact["suite_timing"] = rounds  # type: ignore[assignment]
    atomic_write_bytes(docs / "reproduction-summary.json",
                       (json.dumps(compact, indent=1) + "\n").encode())
    return page


def _weakness_lost(thesis: dict[str, Any] | None, default: dict[str, Any] | None
                   ) -> list[str]:
    """Why *A fails to stop at the lower peak* holds for the thesis's method and not for
    uwl's default, where that is what was measured; else nothing."""
    def claim(s: dict[str, Any] | None) -> dict[str, Any] | None:
        return next((c for c in (s or {}).get("claims", [])
                     if c["claim"] == "A fails to stop at the lower peak"), None)
    mine, base = claim(default), claim(thesis)
    if not (mine and base and base["verdict"] == "reproduced"
            and mine["verdict"] != "reproduced"):
        return []
    return [f"- *A fails to stop at the lower peak* holds for the thesis's method (A does "
            f"not stop on {base['measured']['rate']:.2f} of the seeds) and not for uwl's "
            f"default ({mine['measured']['rate']:.2f}). The thesis's reason for A's "
            "failure (6.3) is that a few new patterns among many old ones are slow to form "
            "the new peak. uwl's hindsight writes a target for every state a walk passed as "
            "soon as the reward rises, which removes that weakness. The claim could be kept "
            "only by taking hindsight out of System A alone, a data-selection rule every "
            "system shares as 8-6 and 8-7 are, which would make the method worse to keep a "
            "claim of its weakness. So the verdict stands."]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: ``--run`` runs the protocols first, then the page is written."""
    parser = argparse.ArgumentParser(prog="python -m lab.docgen.reproduction",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--run", action="store_true", help="run the protocols first")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--runs", type=Path, default=Path("runs/reproduce"))
    parser.add_argument("--docs", type=Path, default=Path("docs"))
    parser.add_argument("--variant", choices=VARIANTS, default="thesis",
                        help="the method --run runs: the thesis's (default) or uwl's")
    parser.add_argument("--first-seed", type=int, default=0, help="the first seed --run runs")
    parser.add_argument("--names", nargs="+", choices=ORDER, default=list(ORDER),
                        help="the protocols --run runs (default all, in order)")
    parser.add_argument("--beside", type=Path, default=None,
                        help="runs of uwl's default to show beside the thesis's method")
    parser.add_argument("--holdout", type=Path, default=None,
                        help="runs of uwl's default on held-out seeds, shown in their own "
                        "section")
    args = parser.parse_args(argv)
    if args.run:
        run_all(args.runs, args.seeds, args.jobs, args.quick, names=args.names,
                variant=args.variant, first_seed=args.first_seed)
    if args.variant == "thesis":
        page = write_page(args.runs, args.docs, args.beside, args.holdout)
        print(f"wrote {page}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
