"""``uwl reproduce every-seed`` at its tiny budget, and its page."""

from __future__ import annotations

import json
from pathlib import Path

from lab.docgen.every_seed import page, write_page
from lab.reproduce import ReproduceOptions
from lab.reproduce.every_seed import QUICK, RUNS, preference, run


def test_the_protocol_reports_every_run_and_the_page_every_target(tmp_path: Path) -> None:
    out = tmp_path / "every-seed"
    summary = run(ReproduceOptions(seeds=1, out=out, quick=True, figures=True,
                                   show_progress=False))
    assert set(summary["table"]) == set(RUNS)
    for entry in summary["table"].values():
        assert entry["runs"] == 1 and len(entry["success_2_on"]) == 1
        assert entry["regret"]["ratio"] is None or entry["regret"]["ratio"] > 0
    assert summary["preferences"]["runs"] == QUICK.preferences
    # a second run reuses every cached seed and preference: the same numbers
    again = run(ReproduceOptions(seeds=1, out=out, quick=True, figures=False,
                                 show_progress=False))
    assert again["table"] == summary["table"]
    # the single walk, with A, R and A-R, each with its probe-aware steps
    walk = summary["single_walk"]
    assert set(walk["metrics"]["systems"]) == {"A", "R", "AR"}
    for system in walk["metrics"]["systems"].values():
        assert {"first_entry_step", "field_stop_step", "stop_step"} <= set(system)
    assert again["single_walk"]["metrics"] == walk["metrics"]
    text = page(summary)
    assert text.count("| met |") + text.count("| missed |") == 12
    assert "## The single walk" in text
    old = {k: v for k, v in summary.items() if k != "single_walk"}  # a run from before it
    assert page(old).count("| met |") + page(old).count("| missed |") == 10
    (out / "summary.json").write_text(json.dumps(summary))
    docs = tmp_path / "docs"
    assert write_page(out, docs).read_text() == text
    assert (docs / "figures" / "every-seed" / "per-seed.png").stat().st_size > 0
    assert (docs / "figures" / "every-seed" / "single-walk.png").stat().st_size > 0
    assert "![The single walk](figures/every-seed/single-walk.png)" in text


def test_the_random_preferences_are_the_same_for_the_same_seed() -> None:
    a, b = preference(3, QUICK), preference(3, QUICK)
    assert a == b and a != preference(4, QUICK)


def test_the_page_says_plainly_whether_the_reactive_thread_helps() -> None:
    from lab.docgen.every_seed import reactive_verdict

    def table(ar: float, a: float) -> dict[str, dict[str, dict[str, float]]]:
        return {f"{k}/{s}": {"regret": {"ratio": v}} for k in
                ("one-peak", "corridor", "corridor-lower") for s, v in (("AR", ar), ("A", a))}

    walk = {"metrics": {"systems": {"AR": {"first_entry_step": {"median": 30.0}},
                                    "A": {"first_entry_step": {"median": 40.0}}}}}
    same = reactive_verdict(table(1.7, 1.67), walk)
    assert "no measurable benefit" in same and "step of 30, A at 40" in same
    assert "earns its place" in reactive_verdict(table(1.0, 2.0), None)
    walk["metrics"]["systems"]["AR"]["first_entry_step"]["median"] = 39.0
    assert "Nor does it" in reactive_verdict(table(1.7, 1.67), walk)
