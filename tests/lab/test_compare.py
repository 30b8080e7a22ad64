"""The comparison harness: its measures by hand, the same starts for every method, and
``uwl compare --quick`` end to end."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from lab.compare.harness import describe, ratio
from lab.compare.runs import (
    QUICK,
    Budget,
    MethodRun,
    as_walks,
    load_or_run,
    run_method,
    run_path,
)
from plants.social import SocialPositioning
from uwl.analysis.competence import (
    Walk,
    competence_established,
    mean_ci,
    regret_over,
    steps_to_competence,
    walks_to_competence,
    window_success,
)
from uwl.cli.commands import main
from uwl.config import LearnerConfig
from uwl.envs import PlantEnv
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.teacher import RewardTeacher
from uwl.walk import WalkProtocol, draw_starts, run_walk, run_walks

T, F = True, False


def test_walks_to_competence_by_hand() -> None:
    flags = [F, F, T, F, T, T, T, T, T, T, T, T, T]
    # walks 2-11 hold 8 successes, walks 3-12 hold 9: c = 2
    assert walks_to_competence(flags) == 2
    assert walks_to_competence([T] * 11) == 1  # competent after its first walk: the best
    assert walks_to_competence([F, T, F] + [T] * 8) == 1  # 9 of walks 2-11
    assert walks_to_competence([T] * 10) is None  # too few walks to tell
    assert walks_to_competence([F, F] * 10) is None
    assert not competence_established(flags[:11]) and competence_established(flags[:12])
    assert not competence_established([T] * 10) and competence_established([T] * 11)
    with pytest.raises(UwlInputError, match="window"):
        walks_to_competence(flags, window=3, needed=4)


def test_steps_and_regret_by_hand() -> None:
    flags = [F, F, T, F, T, T, T, T, T, T, T, T, T]
    walks = [Walk(10 * (i + 1), ok, float(i)) for i, ok in enumerate(flags)]
    assert steps_to_competence(walks) == 10 + 20  # walks 1 and 2
    assert regret_over(walks, 1, 4) == 0 + 1 + 2 + 3
    assert regret_over(walks, 3, 5) == 2 + 3 + 4
    assert regret_over(walks, 1, 40) is None
    assert window_success([T, F, T, T, F], 2) == [0.5, 1.0]


def test_mean_ci_by_hand() -> None:
    got = mean_ci([1.0, 2.0, 3.0])
    assert got is not None
    # sd = 1, t(0.975, 2) = 4.302653, half-width = 4.302653 / sqrt(3) = 2.484138
    assert got.mean == 2.0 and got.high - got.mean == pytest.approx(2.484138, abs=1e-6)
    one = mean_ci([5.0])
    assert one is not None and one.low == one.high == 5.0
    assert mean_ci([]) is None


def test_ratio_counts_never_at_the_budget() -> None:
    ours = {"walks_to_competence": [2, 4, 3], "walks_run": [50, 50, 50]}
    lri = {"walks_to_competence": [120, None, 200], "walks_run": [130, 2000, 210]}
    got = ratio(lri, ours, "walks_to_competence")
    assert got is not None  # medians 200 (of 120, 200, 2000 counted) and 3: exact
    assert got["value"] == pytest.approx(200 / 3) and not got["at_least"]
    assert "66.67x (target ≥ 50x met)" in describe("walks", got, 50.0, True)
    short = {"walks_to_competence": [120, None, None], "walks_run": [130, 130, 1000]}
    low = ratio(short, ours, "walks_to_competence")  # 130 could be more: a lower bound
    assert low is not None and low["at_least"] and low["value"] == pytest.approx(130 / 3)
    assert "≥ 43.33x" in describe("walks", low, 10.0, True)
    assert "cannot tell" in describe("walks", low, 50.0, True)
    low = describe("steps", {"value": 4.0}, 10.0, True)
    assert "missed by a factor of 2.50" in low
    reg = describe("regret", {"value": 3.0}, 2.0, False)
    assert "missed by a factor of 1.50" in reg
    none = ratio({"walks_to_competence": [None], "walks_run": [9]},
                 {"walks_to_competence": [None], "walks_run": [9]}, "walks_to_competence")
    assert none is not None and none["undetermined"] and math.isclose(none["value"], 1.0)
    # a never-competent run above the median leaves the median exact
    exact = ratio({"walks_to_competence": [1, 1, 1], "walks_run": [40, 40, 40]},
                  {"walks_to_competence": [None, 2, 2], "walks_run": [50, 50, 50]},
                  "walks_to_competence")
    assert exact is not None and exact["value"] == 0.5
    assert not (exact["at_least"] or exact["at_most"] or exact["undetermined"])
    upper = ratio({"walks_to_competence": [40, 40, 40], "walks_run": [50, 50, 50]},
                  {"walks_to_competence": [None, None, 2], "walks_run": [9, 9, 9]},
                  "walks_to_competence")
    assert upper is not None and upper["at_most"] and upper["value"] == pytest.approx(40 / 9)
    assert "cannot tell" in describe("walks", {**upper, "value": 60.0}, 50.0, True)
    assert "missed by a factor of 11.25" in describe("walks", upper, 50.0, True)


def test_starts_are_those_of_the_walk_protocol(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(system="A"), seed=0)
    results = run_walks(learner, social, RewardTeacher(social.reward),
                        WalkProtocol(walks=5, steps=1, hold=1), seed=11)
    starts = draw_starts(social, 5, 3, seed=11)
    assert [tuple(s) for s in starts] == [r.start for r in results]
    assert all(0 < social.reward(s) < 1 for s in starts[:3])


def test_env_takes_the_same_starts(social: SocialPositioning) -> None:
    starts = draw_starts(social, 3, 3, seed=4)
    env = PlantEnv(social, max_steps=2, hold=1, starts=starts)
    for repeat in range(2):  # a seeded reset restarts the list
        for i, s in enumerate(starts):
            env.reset(seed=0 if (i == 0 and repeat) else None)
            assert np.array_equal(env.state, s)
    env.reset()
    assert not any(np.array_equal(env.state, s) for s in starts)  # past the list: drawn
    with pytest.raises(UwlInputError, match=r"starts\[1\]"):
        PlantEnv(social, starts=[[0.0, 0.0], [np.nan, 0.0]])


def test_goal_stop_holds_the_goal(social: SocialPositioning) -> None:
    class Wander:
        def act(self, x: np.ndarray) -> np.ndarray:
            return np.array([-100.0, 0.0])

        def observe(self, *args: object) -> None:
            raise AssertionError("nothing is learnt at the goal")

    walk = run_walk(Wander(), social, RewardTeacher(social.reward), np.array([-900.0, 600.0]),
                    10, hold=5, goal_stop=True)
    (counted,) = as_walks([walk])
    assert counted.steps == 10 and counted.success and counted.regret == 0.0


def test_the_budget_is_a_walk_protocol() -> None:
    budget = Budget(steps=20, hold=5, walks=12, lri_walks=40, sb3_steps=200, regret_walks=3)
    assert budget.protocol_for("lri") == WalkProtocol(walks=40, steps=20, slope_starts=3,
                                                      hold=5)
    assert budget.protocol_for("oracle").walks == 12
    assert budget.protocol_for("sac").walks == 10  # 200 steps of 20-step walks
    # comparison.json keeps its names: uwl_walks for the protocol's walks
    assert list(budget.to_json()) == ["steps", "hold", "slope_starts", "uwl_walks",
                                      "lri_walks", "sb3_steps", "regret_walks"]
    assert budget.to_json()["uwl_walks"] == 12
    with pytest.raises(UwlInputError, match="lri_walks"):
        Budget(lri_walks=0)
    with pytest.raises(UwlInputError, match="hold"):
        Budget(steps=5, hold=6)


def test_cache_is_reused_only_for_the_same_settings(tmp_path: Path) -> None:
    run = load_or_run(tmp_path, "oracle", "one-peak", 0, QUICK)
    assert run_path(tmp_path, "oracle", 0).is_file()
    again = load_or_run(tmp_path, "oracle", "one-peak", 0, QUICK)
    assert again.wall_s == pytest.approx(run.wall_s, abs=1e-4)  # loaded, not rerun
    other = Budget(steps=20, hold=5, walks=11, lri_walks=12, sb3_steps=200, regret_walks=5)
    fresh = load_or_run(tmp_path, "oracle", "one-peak", 0, other)
    assert len(fresh.walks) == 11
    assert MethodRun.from_json(run.to_json()).walks == run.walks
    with pytest.raises(UwlInputError, match="unknown method"):
        load_or_run(tmp_path, "dqn", "one-peak", 0, QUICK)


def test_compare_quick_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cmp"
    assert main(["compare", "one-peak", "--quick", "--seeds", "1", "--jobs", "1",
                 "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    for method in ("uwl-AR", "lri", "sac", "ppo", "oracle"):
        entry = data[method]
        for key in ("walks_to_competence", "steps_to_competence", "regret_40",
                    "compute_s_per_step"):
            assert isinstance(entry[key], list)
            if not entry.get("skipped"):
                assert len(entry[key]) == 1
    assert data["oracle"]["walks_to_competence"] == [1]  # the oracle is never wrong
    assert data["oracle"]["regret_40"][0] < data["lri"]["regret_40"][0]
    assert (out / "learning_curve.png").stat().st_size > 1000
    assert "| oracle |" in (out / "comparison.md").read_text()
    assert "oracle" in capsys.readouterr().out


def test_compare_runs_the_methods_asked_tamer_and_coach_among_them(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cmp"
    assert main(["compare", "one-peak", "--quick", "--seeds", "1", "--jobs", "1",
                 "--out", str(out), "--methods", "uwl-AR", "tamer", "coach"]) == 0
    data = json.loads((out / "comparison.json").read_text())
    for method in ("uwl-AR", "tamer", "coach"):
        assert data[method]["seeds"] == [0] and len(data[method]["regret_40"]) == 1
    assert data["sac"]["skipped"] and data["lri"]["skipped"]  # not asked for
    assert set(data["ratios"]) == {"tamer", "coach"}
    text = (out / "comparison.md").read_text()
    assert "| TAMER (Knox & Stone 2009) |" in text and "| COACH (MacGlashan" in text
    capsys.readouterr()
    assert main(["compare", "one-peak", "--quick", "--out", str(tmp_path / "x"),
                 "--methods", "dqn"]) == 2
    assert "unknown method 'dqn'" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()  # refused before any work


def test_tamer_learns_the_one_peak_from_delta_r() -> None:
    # TAMER told ΔR on every step is a greedy one-step learner: on one-peak it is competent
    # within the comparison's 50 walks (47 of 50 succeed on seed 0 at the full budget)
    run = run_method("tamer", "one-peak", 0, Budget(walks=15))
    assert sum(w.success for w in run.walks[5:]) >= 8


def test_comparison_doc_quick(tmp_path: Path) -> None:
    from lab.docgen.comparison import main as doc_main

    docs = tmp_path / "docs"
    assert doc_main(["--quick", "--seeds", "1", "--sb3-seeds", "1", "--runs",
                     str(tmp_path / "runs"), "--docs", str(docs)]) == 0
    text = (docs / "comparison.md").read_text()
    assert "## one-peak" in text and "## corridor" in text and "## The targets" in text
    assert "regret over walks 6-40, uwl / oracle" in text
    assert (docs / "figures" / "comparison" / "corridor.png").is_file()
    data = json.loads((docs / "comparison.json").read_text())
    assert set(data["preferences"]) == {"one-peak", "corridor"}


def test_compare_without_stable_baselines3(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                           ) -> None:
    import lab.compare.harness as cmp

    monkeypatch.setattr(cmp, "sb3_available", lambda: False)
    result = cmp.compare("one-peak", [0], tmp_path, quick=True, figures=False,
                         methods=["oracle", "sac", "ppo"])
    assert result["sac"]["skipped"] and result["ppo"]["skipped"]
    assert result["oracle"]["walks_to_competence"] == [1]
    assert "stable-baselines3 is not installed" in result["meta"]["notes"][0]
