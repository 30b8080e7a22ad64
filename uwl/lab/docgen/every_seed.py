"""Write ``docs/every-seed.md`` from a run of ``uwl reproduce every-seed``.

Run it as ``python -m uwl.lab.docgen.every_seed RUN_DIR [DOCS_DIR]``: it reads
``RUN_DIR/summary.json``, draws the per-seed figure into ``DOCS_DIR/figures/every-seed/``
and writes ``DOCS_DIR/every-seed.md``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from uwl.checkpoint import atomic_write_bytes

FIGURE = "figures/every-seed/per-seed.png"


def _num(v: float | None, digits: int = 2) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _verdict(ok: bool) -> str:
    return "met" if ok else "missed"


def _row(name: str, entry: dict[str, Any]) -> str:
    s, r = entry["success"], entry["regret"]
    return (f"| {name} | {entry['runs']} | {_num(s['median'])} | {_num(s['min'])} | "
            f"{_num(entry['success_p10'])} | {entry['below_0_6']} | "
            f"{entry['competent_by']} of {entry['runs']} | {_num(r['ratio'])} | "
            f"{_num(r['worst'])} |")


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
        ("regret of walks 6-40 / the oracle's, one-peak", f"{_num(ar['regret']['ratio'])}",
         f"<= {t['regret_ratio']}", ar["regret"]["ratio"] <= t["regret_ratio"]),
        ("the same, worst seed", f"{_num(ar['regret']['worst'])}",
         f"<= {t['worst_regret_ratio']}", ar["regret"]["worst"] <= t["worst_regret_ratio"]),
        ("regret of walks 6-40 / the oracle's, corridor upper half",
         f"{_num(cor['regret']['ratio'])}", f"<= {t['regret_ratio']}",
         cor["regret"]["ratio"] <= t["regret_ratio"]),
        ("the same, worst seed", f"{_num(cor['regret']['worst'])}",
         f"<= {t['worst_regret_ratio']}", cor["regret"]["worst"] <= t["worst_regret_ratio"]),
        ("seeds competent by walk 5, one-peak", f"{ar['competent_by']} of {n}",
         f"{n} of {n}", ar["competent_by"] == n),
        ("seeds competent by walk 5, corridor upper half", f"{cor['competent_by']} of {n}",
         f"{n} of {n}", cor["competent_by"] == n),
        ("seeds competent by walk 5, corridor lower half", f"{low['competent_by']} of {n}",
         f"{n} of {n}", low["competent_by"] == n),
        ("random preferences: median success over walks 2-40",
         _num(prefs["success"]["median"]), f">= {t['preferences_median']}",
         prefs["success"]["median"] >= t["preferences_median"]),
        ("random preferences: 10th percentile", _num(prefs["success_p10"]),
         f">= {t['preferences_p10']}", prefs["success_p10"] >= t["preferences_p10"]),
        ("without h: one-peak median success over walks 2-40",
         _num(no_h["success"]["median"]), f">= {t['no_h_median']}",
         no_h["success"]["median"] >= t["no_h_median"]),
    ]
    lines = [
        "# Every seed, every preference",
        "",
        "*Generated by `python -m uwl.lab.docgen.every_seed` from a run of "
        "`uwl reproduce every-seed`; edit the generator, not this page.*",
        "",
        "A user runs one seed on their own preference, so this page reports uwl's learner "
        "with hindsight (`LearnerConfig.with_hindsight()`: uwl's default with hindsight, "
        "excursions from a flat area that grow where they find nothing, probe waits shared "
        "by blocks of cells, quiet spells per walk, a fresh probe wait at a wall, a hold "
        "where a move leaves the walk's best reward, the shortest probe wait while a walk is "
        "below the best reward it reached (where the way back up leaves a top's probe "
        "back-off as it was), targets within 0.8 K, an output "
        "slope of at least 0.05 in the networks' training, and each training step sized "
        "by the secant of the output's tanh to its target) per seed "
        "rather than as a median alone. It is not the default ([choices](choices.md) says "
        "why). Every run: "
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
        f"{_num(ar['regret']['ratio'])}x the oracle's against {_num(a['regret']['ratio'])}x, "
        f"lowest success {_num(ar['success']['min'])} against {_num(a['success']['min'])}; "
        f"on the corridor's upper half {_num(cor['regret']['ratio'])}x against "
        f"{_num(aa['regret']['ratio'])}x; on its lower half {_num(low['regret']['ratio'])}x "
        f"against {_num(la['regret']['ratio'])}x, competent by walk 5 on "
        f"{low['competent_by']} and {la['competent_by']} of {n} seeds.",
        "",
        "## How it was measured",
        "",
        "```bash",
        f"uwl reproduce every-seed --seeds {n} --first-seed {seeds[0]} --jobs 2 "
        "--out runs/reproduce/every-seed",
        "python -m uwl.lab.docgen.every_seed runs/reproduce/every-seed docs",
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
    out = docs / "every-seed.md"
    atomic_write_bytes(out, page(summary).encode())
    return out


if __name__ == "__main__":  # pragma: no cover - a command line
    print(write_page(Path(sys.argv[1]), Path(sys.argv[2] if len(sys.argv) > 2 else "docs")))
