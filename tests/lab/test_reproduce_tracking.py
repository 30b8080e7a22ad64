"""Tests for ``uwl reproduce set-points`` at a tiny budget, and its page."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lab.docgen.set_points import main, write_report
from lab.reproduce import ReproduceOptions, reproduce
from lab.reproduce.tracking import advantage_config, cached_summary, reuse_records
from lab.reproduce.tracking import main as measure
from uwl import UwlInputError


def test_quick_protocol_writes_its_summary_and_page(tmp_path: Path) -> None:
    out = tmp_path / "sp"
    summary = reproduce("set-points", ReproduceOptions(seeds=1, out=out, quick=True))
    results = summary["results"]
    assert {f"{p}/{m}" for p in ("mass-spring-damper", "dc-motor", "pendulum-upright")
            for m in ("uwl-advantage", "uwl-default", "lqr")} <= set(results)
    assert all(len(v["runs"]["0"]["successes"]) == 3 for v in results.values()
               if v["method"] != "sac")
    doc = write_report(summary, tmp_path / "set-points.md", tmp_path / "fig")
    text = doc.read_text()
    assert "A quick run" in text and "| DC motor to 5 rad/s (LinearPlant) |" in text
    assert "regret/step | × LQR's |" in text and summary["sac_walks"] == 3
    assert all(0 <= v["regret_per_step"] <= 1 for v in results.values())
    assert (tmp_path / "fig" / "successes.png").stat().st_size > 1000
    main(["--summary", str(out / "summary.json"), "--doc", str(tmp_path / "again.md"),
          "--figures", str(tmp_path / "fig2"), "--json", str(tmp_path / "s.json")])
    assert (tmp_path / "again.md").read_text() == text.replace("fig/", "fig2/")
    assert json.loads((tmp_path / "s.json").read_text())["quick"] is True
    cached = cached_summary(ReproduceOptions(seeds=1, out=out, quick=True))
    assert cached["results"] == json.loads(json.dumps(results))  # the cache alone
    # read back into another cache, the records are what the protocol finds there
    again = tmp_path / "again"
    written = reuse_records(out / "summary.json", again, ["uwl-advantage", "lqr"])
    assert sorted(p.name for p in written) == sorted(
        f"{p}-{m}.json" for p in ("mass-spring-damper", "dc-motor", "pendulum-upright")
        for m in ("uwl-advantage", "lqr"))
    back = cached_summary(ReproduceOptions(seeds=1, out=again, quick=True))["results"]
    row = back["dc-motor/lqr"]["runs"]["0"]
    assert row.pop("reused_from") == str(out / "summary.json")
    assert row == json.loads(json.dumps(results["dc-motor/lqr"]["runs"]["0"]))
    assert "dc-motor/uwl-default" not in back
    assert reuse_records(out / "summary.json", again, ["lqr"]) == []  # already there
    with pytest.raises(UwlInputError, match="methods"):
        reuse_records(out / "summary.json", again, ["ppo"])



def test_a_variant_is_measured_one_line_a_seed(capsys: pytest.CaptureFixture[str]) -> None:
    measure(["--plant", "dc-motor", "--first-seed", "4", "--seeds", "2", "--walks", "2",
             "--steps", "10", "--set", "advantage_undo=true", "dither=0.1"])
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["seed"] for r in lines] == [4, 5]
    assert lines[0]["set"] == ["advantage_undo=true", "dither=0.1"]
    assert all(0 <= r["walks_held"] <= 2 for r in lines)
    assert advantage_config().advantage_ceiling == 0.8


@pytest.mark.parametrize("setting", ["nope=1", "dither", "advantage_ceiling=2"])
def test_a_bad_variant_is_refused(setting: str) -> None:
    from uwl import UwlInputError

    with pytest.raises(UwlInputError):
        measure(["--seeds", "1", "--walks", "1", "--steps", "5", "--set", setting])
