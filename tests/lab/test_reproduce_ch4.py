"""``uwl reproduce ch4-rl`` at a tiny budget: it runs, writes its figures, and repeats."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lab.reproduce import ReproduceOptions, reproduce
from uwl.cli.commands import main


def test_ch4_quick_writes_its_summary_and_figures(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ch4"
    assert main(["reproduce", "ch4-rl", "--quick", "--seeds", "2", "--jobs", "1",
                 "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["protocol"] == "ch4-rl" and summary["seeds"] == [0, 1]
    by_d = summary["by_distance"]
    assert sorted(by_d) == ["0", "1", "2", "3", "4"]
    for entry in by_d.values():
        assert 1.0 / 9.0 <= entry["convergence"]["mean"] <= 1.0
    for name in ("fig4-5_convergence.png", "fig4-8_secondary_D2.png",
                 "fig4-9_secondary_D0.png"):
        assert (out / name).stat().st_size > 1000
    seed = json.loads((out / "seed-1" / "ch4.json").read_text())
    assert len(seed["distances"]["2"]["secondary_surface"]) == 30
    assert "convergence" in capsys.readouterr().out


def test_ch4_same_seed_same_numbers(tmp_path: Path) -> None:
    a = reproduce("ch4-rl", ReproduceOptions(seeds=1, out=tmp_path / "a", quick=True,
                                             figures=False))
    b = reproduce("ch4-rl", ReproduceOptions(seeds=1, out=tmp_path / "b", quick=True,
                                             figures=False))
    assert a["by_distance"] == b["by_distance"]
