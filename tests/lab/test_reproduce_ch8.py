"""Tests for ``uwl reproduce ch8-pole``: the pole protocol at a tiny budget, and its report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from lab.docgen.pole import compact, main, render, write_report
from lab.reproduce import ReproduceOptions, reproduce
from lab.reproduce.ch8_pole import (
    OneStepGreedy,
    ZeroForce,
    cached_summary,
    foresight_reward,
    greedy_analysis,
    part_key,
    reuse_records,
    reuse_sac,
    run_greedy,
    run_lqr,
    run_parts,
    run_uwl,
    sac_progress,
    uwl_runs,
)
from plants.cart_pole import CartPole
from uwl import check_controller


def test_quick_protocol_writes_its_summary_and_report(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "pole"
    summary = reproduce("ch8-pole", ReproduceOptions(seeds=1, out=out, quick=True))
    write_report(summary, out / "pole-balancing.md", out / "figures")  # as `uwl reproduce` does
    written = json.loads((out / "summary.json").read_text())
    assert written["protocol"] == "ch8-pole" and written["quick"] is True
    configs = written["configs"]
    for name in ("A", "A-no-8-7", "AR", "AR-no-8-7", "AR-faithful", "AR-track", "sac",
                 "greedy", "lqr-3", "lqr-4"):
        assert name in configs, name
    # LQR balances the whole (quick) episode; the learners start from scratch
    assert configs["lqr-3"]["balanced"] == 1
    assert configs["A-no-8-7"]["runs"]["0"]["updates"]["8-7"] == 0
    assert configs["A"]["runs"]["0"]["updates"]["8-7"] > 0
    # the runs with foresight: the advantage rule writes every target, 8-6 and 8-7 none
    adv = configs["AR-adv"]["runs"]["0"]["updates"]
    assert adv["advantage"] > 0 and adv["8-6"] == adv["8-7"] == 0
    assert configs["AR-lyap"]["runs"]["0"]["updates"]["advantage"] == 0
    assert summary["headline"] and (out / "figures" / "episodes.png").stat().st_size > 1000
    report = (out / "pole-balancing.md").read_text()
    assert "A quick run" in report and "| uwl A-R, rule 8-6 alone |" in report
    # the report rebuilds from the cache alone, with the same numbers
    again = cached_summary(ReproduceOptions(seeds=1, out=out, quick=True))
    assert again["configs"]["AR"]["runs"] == configs["AR"]["runs"]
    doc = tmp_path / "doc.md"
    main(["--out", str(out), "--seeds", "1", "--quick", "--doc", str(doc), "--figures",
          str(tmp_path / "fig"), "--json", str(tmp_path / "c.json")])
    assert doc.read_text().splitlines()[0] == "# Pole balancing (Chapter 8.2.2.2)"
    small = json.loads((tmp_path / "c.json").read_text())
    assert "episode_steps" not in small["configs"]["AR"]["runs"]["0"]


def test_runs_are_seeded_and_stop_when_hopeless() -> None:
    run = uwl_runs()[1]  # A, rule 8-6 alone
    a = run_uwl(run, 3, budget=400, episode_steps=150)
    b = run_uwl(run, 3, budget=400, episode_steps=150)
    a.pop("wall_s")
    b.pop("wall_s")
    assert a == b
    # no episode of 150 steps can end once fewer than 150 are left
    assert not a["balanced"] and 250 < a["steps"] <= 400
    assert sum(a["episode_steps"]) == a["steps"]


def test_references() -> None:
    lqr = run_lqr(0, 3, episode_steps=500)
    assert lqr["balanced"] and lqr["closed_loop_radius"] < 1
    assert lqr["regret_per_step"] < 0.01
    greedy = run_greedy(0, 3, episode_steps=500, episodes=3)
    assert not greedy["balanced"] and greedy["longest"] < 500
    an = greedy_analysis()
    assert an["greedy_radius"] > 1 > an["lqr_radius"]
    assert an["open_loop_radius"] > 1


def test_render_handles_missing_parts() -> None:
    summary = {"episode_steps": 10_000, "uwl_budget": 20_000, "sac_budget": 30_000,
               "labels": {"AR": "uwl A-R"}, "quick": False,
               "configs": {"AR": {"seeds": [0], "balanced": 0,
                                  "falls_before": {"n": 1, "median": 5.0, "min": 5.0,
                                                   "max": 5.0},
                                  "steps_to_balance": {"n": 0, "median": None, "min": None,
                                                       "max": None},
                                  "longest": {"n": 1, "median": 40.0, "min": 40.0,
                                              "max": 40.0},
                                  "regret_per_step": {"n": 1, "median": 0.1, "min": 0.1,
                                                      "max": 0.1},
                                  "runs": {"0": {"episode_steps": list(range(1, 50)),
                                                 "steps": 1225, "episodes": 49}}}}}
    text = render(summary, {})
    assert "**With the thesis's rules and reward, the target is not met.**" in text
    small = compact(summary, bins=5)
    curve = small["configs"]["AR"]["runs"]["0"]["curve"]
    assert curve[0] == [0, 1] and curve[-1] == [48, 49] and len(curve) == 5
    assert np.all(np.diff([c[0] for c in curve]) > 0)


def test_unknown_part() -> None:
    from uwl import UwlInputError

    with pytest.raises(UwlInputError, match="unknown parts"):
        run_parts(ReproduceOptions(seeds=1, quick=True), ("nope",))


@pytest.mark.parametrize("reference", [ZeroForce, OneStepGreedy])
def test_the_references_are_controllers(reference: type) -> None:
    plant = CartPole(3)
    report = check_controller(lambda seed: reference(plant), plant, steps=5, samples=4,
                              start=[0.02, 0.0, 0.0])
    assert report.ok and not report.saved


def test_the_foresight_reward_has_a_stabilising_greedy_controller() -> None:
    # the design rule on the linearised cart-pole: the force minimising V(x+) is
    # -(BᵀPB)⁻¹ BᵀPA x, and A - B K has spectral radius < 1 (that of (8-10) is 1.0637)
    from uwl.models.lqr import linearise

    plant = CartPole(3)
    lin = linearise(plant, np.zeros(3), [0.0], plant.dt)
    reward = foresight_reward(3)
    A, B, P = lin.A_d, lin.B_d, reward.P
    gain = np.linalg.solve(B.T @ P @ B, B.T @ P @ A)
    assert np.max(np.abs(np.linalg.eigvals(A - B @ gain))) < 1
    assert reward(np.zeros(3)) == 1.0 and 0 < reward(np.full(3, 0.05)) < 1


def test_sac_records_are_read_back_into_the_cache(tmp_path: Path) -> None:
    from uwl import UwlInputError

    rec = {"episodes": 3, "steps": 10_300, "balanced": True, "falls_before": 2,
           "steps_to_balance": 10_300, "longest": 10_000, "regret_per_step": 0.2,
           "wall_s": 1.0, "curve": [[0, 100], [1, 200], [2, 10_000]]}
    summary = {"quick": False, "episode_steps": 10_000, "sac_budget": 30_000,
               "configs": {"sac": {"runs": {"0": rec}}}}
    path = tmp_path / "old.json"
    path.write_text(json.dumps(summary))
    written = reuse_sac(path, tmp_path / "cache")
    assert [p.name for p in written] == ["sac.json"]
    assert reuse_sac(path, tmp_path / "cache") == []  # a cached seed is left as it is
    again = cached_summary(ReproduceOptions(seeds=1, out=tmp_path / "cache"))
    sac = again["configs"]["sac"]
    assert sac["balanced"] == 1 and sac["steps_before"]["median"] == 300
    summary["sac_budget"] = 5
    path.write_text(json.dumps(summary))
    with pytest.raises(UwlInputError, match="no SAC records"):
        reuse_sac(path, tmp_path / "other")


def test_a_uwl_record_read_back_is_what_the_protocol_finds_in_its_cache(tmp_path: Path
                                                                        ) -> None:
    # a quick record with the key the protocol computes now: its cache lookup takes it
    rec = {"episodes": 2, "steps": 150, "balanced": True, "falls_before": 1,
           "steps_to_balance": 150, "longest": 100, "regret_per_step": 0.3,
           "wall_s": 0.5, "curve": [[0, 50], [1, 100]]}
    summary = {"quick": True, "episode_steps": 100, "uwl_budget": 300, "sac_budget": 300,
               "configs": {"AR-adv": {"runs": {"0": rec}}}}
    path = tmp_path / "old.json"
    path.write_text(json.dumps(summary))
    cache = tmp_path / "cache"
    assert reuse_records(path, cache, ["AR-adv", "AR"], quick=True) == [
        cache / "seed-0" / "AR-adv.json"]
    stored = json.loads((cache / "seed-0" / "AR-adv.json").read_text())
    assert stored["key"] == part_key("AR-adv", True) and stored["steps_before"] == 50
    found = cached_summary(ReproduceOptions(seeds=1, out=cache, quick=True))
    adv = found["configs"]["AR-adv"]
    assert adv["runs"]["0"]["reused_from"] == str(path) and adv["balanced"] == 1
    text = render(found, {})
    assert "**Read back**" in text and "*uwl A-R, advantage rule + dither, Lyapunov reward*" \
        in text
    # summarised again, the record read back keeps the curve it was stored with
    assert compact(found)["configs"]["AR-adv"]["runs"]["0"]["curve"] == [[0, 50], [1, 100]]
    # another budget: nothing is read back
    assert reuse_records(path, tmp_path / "other", ["AR-adv"], quick=False) == []


def test_sac_progress_is_read_from_its_file(tmp_path: Path) -> None:
    folder = tmp_path / "seed-1"
    folder.mkdir()
    (folder / "sac-progress.json").write_text(json.dumps(
        {"seed": 1, "budget": 30_000, "steps": 400, "episodes": 8, "longest": 90,
         "balanced": False, "regret": 100.0, "wall_s": 12.0, "episode_steps": [50] * 8}))
    progress = sac_progress(tmp_path, [0, 1])
    assert list(progress) == ["1"] and progress["1"]["regret_per_step"] == 0.25
    summary = cached_summary(ReproduceOptions(seeds=2, out=tmp_path))
    assert summary["sac_progress"] == progress and "sac-progress" not in summary["configs"]


def test_part_key_refuses_an_unknown_part() -> None:
    from uwl import UwlInputError

    with pytest.raises(UwlInputError, match="unknown part"):
        part_key("nope", quick=True)
