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

from lab.docgen import pages
from lab.docgen.format import fixed, general
from uwl.checkpoint import atomic_write_bytes

FIGURE = "figures/every-seed/per-seed.png"
WALK_FIGURE = "figures/every-seed/single-walk.png"
"""The single walk's comparison of A, R and A-R (Fig. 6-13), copied from the run."""
COMPARISON = "figures/fig6-13-comparison.png"
"""Where ``ch6-single-walk`` draws that comparison, under its folder."""


SYSTEM_NAMES = {"A": "A", "R": "R", "AR": "A-R"}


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
    """The page's Markdown, from ``templates/every-seed.md.j2``.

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
    seeds = summary["seeds"]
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
    return pages.render("every-seed.md.j2", s=summary, checks=checks, walk=walk,
                        reactive=reactive_verdict(table, walk), SYSTEM_NAMES=SYSTEM_NAMES,
                        FIGURE=FIGURE, WALK_FIGURE=WALK_FIGURE, COMPARISON=COMPARISON)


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
