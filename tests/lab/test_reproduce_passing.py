"""``uwl reproduce passing`` and ``uwl pass`` run end to end at a tiny budget, and the page
is generated with its targets."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from lab.docgen.passing import TARGETS, verdicts
from lab.docgen.passing import main as write_page
from lab.reproduce import ReproduceOptions, reproduce
from lab.reproduce import passing as protocol
from uwl.cli.commands import main as cli


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("passing")
    # the quick budget without SAC, whose own test is tests/lab/test_sb3.py
    quick = replace(protocol.QUICK, sac_seeds=0)
    old = protocol.QUICK
    protocol.QUICK = quick
    try:
        reproduce("passing", ReproduceOptions(seeds=1, out=out, quick=True,
                                              show_progress=False))
    finally:
        protocol.QUICK = old
    return out


def test_summary_compares_every_method_on_both_plants(run: Path) -> None:
    s = json.loads((run / "summary.json").read_text())
    assert set(s["ideal"]) == {"uwl-shared", "uwl-per-person", "uwl-default", "rule",
                               "oracle"}
    assert set(s["robot"]) == {"uwl-shared", "uwl-per-person", "rule", "oracle"}
    rows = json.loads((run / "seed-0" / "results.json").read_text())["ideal"]["oracle"]
    assert len(rows) == protocol.QUICK.walks and all(r["clicks"] is None for r in rows)
    for r in rows:
        assert sum(r["zone_time_s"].values()) > 0 and 0.0 <= r["comfort"] <= 1.0
    for name in ("passing-paths.png", "passing-learning.png", "passing-people.png"):
        assert (run / name).stat().st_size > 0


def test_the_page_states_the_targets(run: Path, tmp_path: Path) -> None:
    doc = tmp_path / "passing.md"
    write_page(["--runs", str(run), "--doc", str(doc), "--figures",
                str(tmp_path / "figures" / "passing")])
    text = doc.read_text()
    assert "## Targets, set before the runs" in text
    assert text.count("| met |") + text.count("| missed by") == len(TARGETS)
    assert (tmp_path / "figures" / "passing" / "passing-paths.png").exists()


def test_a_missed_target_says_by_how_much() -> None:
    summary = {"ideal": {"uwl-shared": {"second_half": {"success_rate": 0.7}}}}
    v = [d for d in _verdicts_of(summary) if d["target"].name.startswith("success, second half")
         and d["target"].relative_to is None]
    assert v[0]["met"] is False and v[0]["miss"] == pytest.approx(0.2)


def _verdicts_of(summary: dict) -> list[dict]:
    # only the targets this partial summary can answer
    keep = [t for t in TARGETS if t.plant == "ideal" and t.relative_to is None
            and t.key == "success_rate"]
    import lab.docgen.passing as page
    old = page.TARGETS
    page.TARGETS = tuple(keep)
    try:
        return verdicts(summary)
    finally:
        page.TARGETS = old


def test_competence_counts_the_clicks_before_it() -> None:
    rows = [{"success": s, "clicks": c} for s, c in
            [(False, 4), (True, 3), (False, 5), (True, 2), (True, 1), (True, 6)]]
    assert protocol.competence(rows) == (4, 12)
    assert protocol.competence(rows[:5]) == (None, None)


def test_uwl_pass_writes_a_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "day"
    assert cli(["pass", "--people", "2", "--meetings", "1", "--method", "rule",
                "--out", str(out)]) == 0
    data = json.loads((out / "results.json").read_text())
    assert len(data["walks"]) == 2 and (out / "passing-walks.png").exists()
    assert "passes succeeded" in capsys.readouterr().out
    assert cli(["pass", "--plant", "moon"]) == 2
