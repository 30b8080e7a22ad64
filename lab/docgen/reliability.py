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

from lab.docgen.format import percent
from uwl.checkpoint import atomic_write_bytes


def _fuzz(f: dict[str, Any]) -> list[str]:
    lines = [f"{f['total']:,} generated calls, {f['cases_per_target']:,} per entry point "
             f"(hypothesis seed {f['seed']}). A call is *accepted* (good values) or *refused* "
             "with one `UwlInputError`, the object called left exactly as it was (its whole "
             "state compared before and after); anything else is a failure.", "",
             "| entry point | calls | accepted | refused | failure |", "|---|---|---|---|---|"]
    for r in f["targets"]:
        lines.append(f"| {r['target']} | {r['accepted'] + r['refused']:,} | {r['accepted']:,} "
                     f"| {r['refused']:,} | {r['failure'] or 'none'} |")
    return lines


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


def _soak(soaks: dict[str, Any]) -> list[str]:
    lines = ["| plant | walk (steps) | steps | walks | non-finite | past the limits | refused "
             "by the guards | patterns, first → last (cells a click can reach) | filled at "
             "step | memory (MiB): first, at the fill, last | µs per step after the fill: "
             "first tenth → last tenth (median) | changes to the memory (kept in the log) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, s in soaks.items():
        b = s["blocks"]
        refused = s.get("refused")
        guards = "?" if refused is None else str(sum(refused.values()))
        done = "" if s.get("finished") else f" of {s['planned']:,} (stopped)"
        reach = f" ({s['click_cells']:,})" if s.get("click_cells") else ""
        f = _filled(b)
        after = [r["us_per_step"] for r in b[f:]]
        tenth = max(1, len(after) // 10)
        changes = (f"{b[-1]['changes']:,} ({b[-1]['logged']:,})" if "changes" in b[-1]
                   else "not counted")
        lines.append(
            f"| {name} | {s.get('walk_steps', '?')} | {s['steps']:,}{done} | "
            f"{s.get('walks', 0):,} | {s.get('non_finite', 'not counted')} | "
            f"{s.get('past_limits', 'not counted')} | {guards} | "
            f"{b[0]['patterns']} → {b[-1]['patterns']}{reach} | {b[f]['step']:,} | "
            f"{b[0]['rss_mib']:.1f}, {b[f]['rss_mib']:.1f}, {b[-1]['rss_mib']:.1f} | "
            f"{_median(after[:tenth]):.0f} → {_median(after[-tenth:]):.0f} | {changes} |")
    return lines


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


def _noisy(n: dict[str, Any]) -> list[str]:
    lines = [f"Seeds {', '.join(map(str, n['seeds']))}; {n['walks']} walks of {n['steps']} "
             "steps per run; success is the share of walks 2 on that held the top; "
             "competence is the first walk after which 9 of the next 10 succeed (mean over "
             "the seeds that reached it, and how many did).", "",
             "| wrong clicks | delay (steps) | feedback rate | success | walks to competence |",
             "|---|---|---|---|---|"]
    for r in n["rows"]:
        comp = ("never" if r["competence"] is None else
                f"{r['competence']:.1f} ({r['competent']}/{len(r['seeds'])})")
        lines.append(f"| {percent(r['wrong'])} | {r['delay']} | {percent(r['rate'])} | "
                     f"{r['success']:.2f} | {comp} |")
    return lines


def render(summary: dict[str, Any], figure: str) -> str:
    """The page's Markdown for a run's summary, the soak figure at ``figure``."""
    k, t = summary["kills"], summary["sweep_timing"]
    same = "identical" if t.get("identical") else "DIFFERENT"
    ray = ("Ray not installed" if t.get("ray_s") is None else
           f"{t['ray_s']} s on a local Ray instance ({t['jobs']} CPUs, started in "
           f"{t.get('ray_start_s', '?')} s), results {same}")
    parts = [
        "# Reliability", "",
        "*Generated by `python -m lab.docgen.reliability` from `uwl reproduce "
        "reliability`; do not edit by hand.*", "",
        "A learner that runs for hours beside people must not lose what it learnt, must "
        "never command past its limits and must refuse bad data. This page measures it.", "",
        "## Bad input: fuzzing", "", *_fuzz(summary["fuzz"]), "",
        "## Checkpoints killed while saving", "",
        f"A process saving a learner over and over was killed with SIGKILL {k['kills']} "
        f"times at random moments (uniform in [0, {k['max_delay_s'] * 1000:.0f}] ms after it "
        f"started; one save takes {k['save_ms']:.1f} ms). After **{k['loaded']} of "
        f"{k['kills']}** kills the checkpoint loaded ({k['refused']} refused); "
        f"{k['leftover_temporaries']} kills landed inside a save and left its temporary "
        "file, which never replaced the checkpoint. A save writes a temporary file, "
        "flushes it to the disk and renames it over the old one.", "",
        "Files that were edited or made to attack the loader (a key or an array removed, a "
        "window of another width, a negative step, NaN weights, another plant class or "
        "preference, truncation, wrong dtypes, huge declared arrays, extra members, a "
        "pickle inside) are refused with one `UwlInputError` naming the file and the "
        "problem, and nothing in a file is ever executed (`tests/core/"
        "test_checkpoint_hostile.py`). The format is versioned (`CHECKPOINT_FORMAT = 3`); "
        "`uwl.checkpoint.UPGRADES` brings every older format up to date on loading.", "",
        "## The soak", "",
        "Walk after walk on one plant; every control checked against the limits, every "
        "number for finiteness, the resident memory, the time per step, the memory's "
        "patterns and its changes taken every block of steps. Each soak runs in a process "
        "of its own. The times are wall-clock, on the machine that ran the soak beside "
        "whatever else ran there; each step trains on every pattern (one adaptive epoch), "
        "so the time per step follows the patterns the memory holds.", "",
        "Taught by clicks, a memory cell takes a pattern only from a click (rules 6-3 and "
        "6-4), and a click needs a move of at most K from the cell that changes the reward: "
        "cells on the flat rest of the map farther than K from the reward slope, and cells "
        "wholly on its top step, never take one. The memory is full when it holds the cells "
        "a click can reach (`lab.reliability.soak.click_cells`). A learner reaches the "
        "top within a few steps of a start and then holds it, so each walk adds only the "
        "few cells it passed: the one-peak soak walks fewer steps than the protocols' 400 "
        "(the table's *walk*), from starts uniform over the map, for more starts in the "
        "same steps; with walks of 400 steps the memory was still filling after 1,000,000 "
        "steps. *Filled at step* is the first block from which the patterns stayed within "
        "1% of their last count.", "",
        *_soak(summary["soak"]), "",
        *_moves(summary.get("moves"), summary["soak"]),
        *_log(summary["soak"], summary.get("log")),
        f"![soak curves]({figure})", "",
        "## Noisy people", "",
        "The one-peak preference taught by clicks through `Sparse(Noisy(Delayed(ClickTeacher,"
        " delay), wrong), rate)`; the learner is not told about the delay.", "",
        *_noisy(summary["noisy"]), "",
        "## Sweeps: local processes and Ray", "",
        f"A sweep of {t['runs']} runs ({t['walks']} walks of {t['steps']} steps each) on a "
        f"machine with {t['cpus']} cores: {t['local_s']} s on the local engine "
        f"({t['jobs']} worker processes), {ray}.", "",
    ]
    return "\n".join(parts)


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
