"""The set-point report: ``docs/set-points.md`` and its figure, from a summary.

``write_report(summary, doc, figures)`` writes the page from the summary of
:mod:`lab.reproduce.tracking`; nothing in it is typed in by hand. To rebuild it from a
run's cache, running nothing::

    python -m lab.docgen.set_points --out runs/set-points --seeds 10 \\
        --doc docs/set-points.md --figures docs/figures/set-points \\
        --json docs/set-points.json
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from lab.docgen import pages
from lab.docgen.format import NONE, fixed, plural
from uwl.checkpoint import atomic_write_bytes

DPI = 80
LABELS = {"uwl-advantage": "uwl, advantage rule + dither", "uwl-default": "uwl default "
          "(rules 8-6 + 8-7)", "lqr": "LQR at the set point",
          "sac": "SAC (stable-baselines3)"}
PLANTS = {"mass-spring-damper": "mass-spring-damper to 0.5 m (LinearPlant)",
          "dc-motor": "DC motor to 5 rad/s (LinearPlant)",
          "pendulum-upright": "pendulum upright (CasadiPlant)"}



def _default_line(results: dict[str, Any]) -> str:
    """How many seeds uwl's default rules, without the advantage rule, brought to each goal."""
    rows = [v for v in results.values() if v["method"] == "uwl-default"]
    if not any(v["competent"] for v in rows):
        return "uwl's default rules (8-6 and 8-7) reach and hold none of the goals."
    return ("uwl's default rules (8-6 and 8-7) reach and hold the goal on "
            + "; ".join(f"{_name(v['plant'])}: {v['competent']} of "
                        f"{len(v['seeds'])}" for v in rows) + ".")

def plot_successes(summary: dict[str, Any], path: Path) -> Path:
    """One panel per plant and method: each seed a row, each walk a square, dark where
    the walk held the goal."""
    results = summary["results"]
    names = list(results)
    methods = [m for m in LABELS if any(v["method"] == m for v in results.values())]
    plants = [p for p in PLANTS if any(v["plant"] == p for v in results.values())]
    fig = Figure(figsize=(3.6 * len(methods), 1.8 * len(plants) + 0.6))
    for i, plant in enumerate(plants):
        for j, method in enumerate(methods):
            key = f"{plant}/{method}"
            ax = fig.add_subplot(len(plants), len(methods), i * len(methods) + j + 1)
            if key in names:
                runs = results[key]["runs"]
                grid = np.array([[1.0 if s else 0.0 for s in runs[k]["successes"]]
                                 for k in sorted(runs, key=int)])
                ax.imshow(grid, cmap="Greys", vmin=0, vmax=1, aspect="auto",
                          interpolation="nearest")
                ax.yaxis.set_major_locator(MaxNLocator(nbins=10, integer=True, min_n_ticks=1))
                ax.set_ylim(len(grid) - 0.5, -0.5)
            else:
                ax.text(0.5, 0.5, "not run", ha="center", va="center", fontsize=8)
                ax.set_xticks([])
                ax.set_yticks([])
            ax.set_title(f"{PLANTS[plant].split(' (')[0]}: {LABELS[method]}", fontsize=7)
            ax.set_xlabel("walk", fontsize=7)
            ax.set_ylabel("seed", fontsize=7)
            ax.tick_params(labelsize=6)
    fig.suptitle("Walks that reached and held the goal (dark), per seed", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return path


def _ratio(value: float | None, lqr: float | None) -> str:
    return fixed(value / lqr, 1) if value is not None and lqr is not None and lqr > 0 else NONE


def _name(plant: str) -> str:
    return PLANTS[plant].split(" (")[0]


def render(summary: dict[str, Any], figures: dict[str, str]) -> str:
    """The page's Markdown, from ``templates/set-points.md.j2``; ``figures`` maps a figure to
    its relative path."""
    from lab.reproduce.tracking import CEILING, CEILING_SEEDS, RESOLUTION

    results = summary["results"]
    rows = []
    for v in results.values():
        lqr = results.get(f"{v['plant']}/lqr", {}).get("regret_per_step")
        regret = v.get("regret_per_step")
        rows.append({"v": v, "plant": PLANTS[v["plant"]], "method": LABELS[v["method"]],
                     "regret": regret, "ratio": _ratio(regret, lqr)})
    verdicts = []
    for v in results.values():
        if v["method"] != "uwl-advantage":
            continue
        n = len(v["seeds"])
        need = -(-9 * n // 10)
        short = need - v["competent"]
        verdicts.append(f"{_name(v['plant'])}: {v['competent']} of {n}, "
                        + ("met" if short <= 0 else f"missed by {plural(short, 'seed')}"))
    sac_walks = int(summary.get("sac_walks", summary["walks"]))
    against = []
    for v in results.values():
        if v["method"] != "sac":
            continue
        uwl = results.get(f"{v['plant']}/uwl-advantage")
        if uwl is None:
            continue
        seeds = [str(x) for x in v["seeds"]]
        within = sum(1 for x in seeds if x in uwl["runs"]
                     and uwl["runs"][x]["competent_at"] is not None
                     and uwl["runs"][x]["competent_at"] + summary["run"] <= sac_walks)
        against.append(f"{_name(v['plant'])}: SAC {v['competent']} of {len(seeds)} seeds, "
                       f"uwl {within} of those {len(seeds)} within the same walks")
    sac = [f"{_name(v['plant'])} (seeds {', '.join(str(x) for x in v['seeds'])})"
           for v in results.values() if v["method"] == "sac"]
    reused = sorted({f"{_name(v['plant'])}, {LABELS[v['method']]}"
                     for v in results.values() for r in v["runs"].values()
                     if r.get("reused_from")})
    return pages.render("set-points.md.j2", s=summary, figures=figures, rows=rows,
                        verdicts=verdicts, default_line=_default_line(results),
                        sac_walks=sac_walks, against=against, sac=sac, reused=reused,
                        CEILING=CEILING, CEILING_SEEDS=CEILING_SEEDS, RESOLUTION=RESOLUTION)


def write_report(summary: dict[str, Any], doc: Path, figures: Path,
                 json_path: Path | None = None) -> Path:
    """Draw the figure into ``figures``, write the page to ``doc`` (and the summary to
    ``json_path``); returns the page's path."""
    paths = {"successes": plot_successes(summary, figures / "successes.png")}
    rel = {k: os.path.relpath(p, doc.parent) for k, p in paths.items()}
    doc.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(doc, (render(summary, rel) + "\n").encode())
    if json_path is not None:
        atomic_write_bytes(json_path, (json.dumps(summary) + "\n").encode())
    return doc


def main(argv: list[str] | None = None) -> None:
    """Rebuild the page from a run's summary, running nothing."""
    parser = argparse.ArgumentParser(description="Write the set-point report.")
    parser.add_argument("--summary", type=Path, default=None,
                        help="a run's summary.json; without it, the cache under --out")
    parser.add_argument("--out", type=Path, default=Path("runs/set-points"))
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--doc", type=Path, default=Path("docs/set-points.md"))
    parser.add_argument("--figures", type=Path, default=Path("docs/figures/set-points"))
    parser.add_argument("--json", type=Path, default=Path("docs/set-points.json"))
    args = parser.parse_args(argv)
    if args.summary is not None:
        summary = json.loads(args.summary.read_text())
    else:
        from lab.reproduce import ReproduceOptions
        from lab.reproduce.tracking import cached_summary

        summary = cached_summary(ReproduceOptions(seeds=args.seeds, out=args.out))
    print(write_report(summary, args.doc, args.figures, args.json))


if __name__ == "__main__":
    main()
