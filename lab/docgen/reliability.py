"""``docs/reliability.md``: fuzzing, kills, the soak, noisy people and the sweep engines,
generated from the JSON of ``uwl reproduce reliability``.

Run ``python -m lab.docgen.reliability RUN_FOLDER docs/reliability.md`` after
``uwl reproduce reliability --out RUN_FOLDER``; the soak figure is copied from the run's
``figures/soak.png`` to ``docs/figures/reliability-soak.png``. Every number on the page
comes from the run's ``summary.json``.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path
from typing import Any

from lab.docgen import pages
from lab.docgen.format import NONE
from uwl.checkpoint import CHECKPOINT_FORMAT, atomic_write_bytes


def _filled(blocks: list[dict[str, Any]]) -> int:
    """The first block from which the patterns stayed within 1% of their last count."""
    last = blocks[-1]["patterns"]
    i = len(blocks) - 1
    while i > 0 and blocks[i - 1]["patterns"] >= 0.99 * last:
        i -= 1
    return i


def _median(values: list[float]) -> float:
    ordered = sorted(values)
    mid = len(ordered) // 2
    return ordered[mid] if len(ordered) % 2 else (ordered[mid - 1] + ordered[mid]) / 2


def _soak_rows(soaks: dict[str, Any]) -> list[dict[str, Any]]:
    """Per soak, what its table row shows beside the soak's own numbers."""
    rows = []
    for name, s in soaks.items():
        b = s["blocks"]
        refused = s.get("refused")
        f = _filled(b)
        after = [r["us_per_step"] for r in b[f:]]
        tenth = max(1, len(after) // 10)
        rows.append({"name": name, "soak": s, "filled": b[f],
                     "guards": NONE if refused is None else str(sum(refused.values())),
                     "first_tenth": _median(after[:tenth]),
                     "last_tenth": _median(after[-tenth:])})
    return rows


def _moves(moves: dict[str, Any] | None, soaks: dict[str, Any]) -> list[str]:
    if moves is None or moves.get("median") is None:
        return []
    peak = soaks.get("one-peak-clicks", {})
    last = peak["blocks"][-1]["patterns"] if peak.get("blocks") else None
    held = ""
    if last is not None and peak.get("click_cells"):
        b = peak["blocks"]
        back = [r for r in b if r["step"] <= b[-1]["step"] - 100_000]
        grew = (f", {last - back[-1]['patterns']} of them added in its last "
                f"{b[-1]['step'] - back[-1]['step']:,} steps" if back else "")
        held = (f"; the soak's memory ended with {last:,} patterns{grew}, of the "
                f"{peak['click_cells']:,} cells that clicks on moves up to K could reach")
    return [f"Why the one-peak memory holds fewer cells than a click could reach: in the "
            f"soak's first {moves['steps']:,} steps (the same walks, the same seed) the "
            f"{moves['clicks']:,} moves that drew a click were {moves['median']:.0f} mm at "
            f"the median along their longer axis, {moves['p99']:.0f} mm at the 99th "
            f"percentile and {moves['longest']:.0f} mm at the longest, against K = 500 mm: "
            "the learner crosses the reward slope's steps in short moves and probes, and "
            f"clicks on moves no longer than {moves['longest']:.0f} mm reach "
            f"{moves['click_cells']:,} cells{held}.", ""]


def _log(soaks: dict[str, Any], log: dict[str, Any] | None) -> list[str]:
    if log is None:
        return []
    counted = {n: s["blocks"][-1]["changes"] for n, s in soaks.items()
               if "changes" in s["blocks"][-1]}
    if not counted:
        return []
    name = max(counted, key=lambda n: counted[n])
    mib = counted[name] * log["record_bytes"] / 2**20
    kept = min(counted[name], log["kept"]) * log["record_bytes"] / 2**20
    return [f"The memory logs its changes as `Update` records, {log['record_bytes']:.0f} "
            f"bytes each (measured with `tracemalloc`), and keeps the latest "
            f"{log['kept']:,} (`uwl.memory.UPDATE_LOG`). A log of every change, as the "
            f"memory once kept, grows with every click: the {name} soak changed the memory "
            f"{counted[name]:,} times, which such a log would hold as {mib:.0f} MiB at the "
            f"end and the bounded one holds as {kept:.1f} MiB.", ""]


def render(summary: dict[str, Any], figure: str) -> str:
    """The page's Markdown for a run's summary, from ``templates/reliability.md.j2``; the
    soak figure at ``figure``."""
    notes = [*_moves(summary.get("moves"), summary["soak"]),
             *_log(summary["soak"], summary.get("log"))]
    return pages.render("reliability.md.j2", s=summary, figure=figure,
                        checkpoint_format=CHECKPOINT_FORMAT,
                        soaks=_soak_rows(summary["soak"]), notes=[p for p in notes if p])


def write_report(run: Path, page: Path) -> Path:
    """Write ``page`` from the run folder ``run``; copy the soak figure beside the docs."""
    summary = json.loads((run / "summary.json").read_text(encoding="utf-8"))
    figures = page.parent / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    source = run / "figures" / "soak.png"
    if source.is_file():
        shutil.copyfile(source, figures / "reliability-soak.png")
    atomic_write_bytes(page, render(summary, "figures/reliability-soak.png").encode())
    return page


if __name__ == "__main__":
    write_report(Path(sys.argv[1]), Path(sys.argv[2]))
