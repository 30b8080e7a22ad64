"""The robot protocols run end to end at their quick budget, and the page is generated."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lab.docgen.following import main as write_page
from lab.reproduce import ReproduceOptions, reproduce


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("robot")
    for name in ("ch7-moves", "ch7-pre-learnt", "follow-walking"):
        reproduce(name, ReproduceOptions(seeds=1, out=root / name, quick=True,
                                         show_progress=False))
    return root


def test_moves_measure_the_thesis_spread(runs: Path) -> None:
    import json
    s = json.loads((runs / "ch7-moves" / "summary.json").read_text())
    # a standing person measured over 150 ticks: a cloud a few hundred mm wide
    assert 200.0 < s["cloud_width_mm"]["median"] < 500.0
    assert (runs / "ch7-moves" / "fig7-4-moves.png").stat().st_size > 0


def test_follow_walking_compares_the_arms(runs: Path) -> None:
    import json
    s = json.loads((runs / "follow-walking" / "summary.json").read_text())
    assert set(s) >= {"ideal", "robot-thesis-limits", "robot-fast", "ideal-realised",
                      "robot-fast-realised"}
    # the realised arm's ratio is to the ideal plant learning as it does
    mine, base = (s[a]["regret"]["median"] for a in ("robot-fast-realised", "ideal-realised"))
    assert s["robot-fast-realised"]["regret_ratio_to_ideal"] == pytest.approx(mine / base,
                                                                               abs=1e-4)
    zones = s["robot-fast"]["late_zones"]
    assert sum(zones.values()) == pytest.approx(1.0, abs=1e-3)
    assert (runs / "follow-walking" / "follow-top-view.gif").stat().st_size > 0


def test_the_realised_arms_credit_the_realised_move() -> None:
    from lab.reproduce.robot import REALISED_TARGET_LIMIT, arm_config

    for arm in ("ideal-realised", "robot-fast-realised"):
        cfg = arm_config(arm)
        assert cfg.credit_move == "realised" and cfg.target_limit == REALISED_TARGET_LIMIT
    assert arm_config("robot-fast").credit_move == "applied"


def test_the_page_is_generated(runs: Path, tmp_path: Path) -> None:
    doc = tmp_path / "following.md"
    write_page(["--runs", str(runs), "--doc", str(doc), "--figures",
                str(tmp_path / "figures" / "following")])
    text = doc.read_text()
    assert "# Social positioning on the Pioneer" in text and "over 1 seeds" in text
    assert (tmp_path / "figures" / "following" / "fig7-6-replay-backward.png").exists()


def test_the_braking_arms_stop_for_a_person_who_brakes(runs: Path) -> None:
    import json

    from lab.reproduce.robot import BRAKING_PERSON_DECEL, follow_plant
    from plants.pioneer.loop import EmergencyStop

    s = json.loads((runs / "follow-walking" / "summary.json").read_text())
    assert {"robot-fast-braking-taught", "robot-fast-braking-realised"} <= set(s)
    for arm, decel in (("robot-fast-braking-taught", BRAKING_PERSON_DECEL),
                       ("robot-fast-braking-realised", BRAKING_PERSON_DECEL),
                       ("robot-fast-taught", 0.0)):
        plant = follow_plant(arm, 0)
        plant.place(np.array([-700.0, 700.0]))
        assert plant.loop is not None
        stop = next(b for b in plant.loop.behaviours if isinstance(b, EmergencyStop))
        assert stop.person_decel == decel


def test_an_arm_whose_computation_changed_is_redone_alone(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import json

    from lab.reproduce import robot

    budget = robot.QUICK
    ran: list[str] = []

    def fake_arm(arm: str, seed: int, b: object, folder: Path) -> dict[str, object]:
        ran.append(arm)
        return {"walks": [{"walk": i + 1} for i in range(budget.walks)]}

    monkeypatch.setattr(robot, "follow_arm", fake_arm)
    robot.follow_seed(0, tmp_path, budget)
    assert ran == list(robot.ARMS)  # a first run computes every arm
    path = tmp_path / "seed-0" / "results.json"
    stored = json.loads(path.read_text())
    changed = "robot-fast-anchored"
    assert stored[changed]["format"] == robot.ARM_FORMATS[changed]
    stored[changed]["format"] = 1  # as stored before its computation changed
    path.write_text(json.dumps(stored))
    ran.clear()
    robot.follow_seed(0, tmp_path, budget)
    assert ran == [changed]
