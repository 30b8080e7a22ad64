"""stable-baselines3 on the gymnasium adapter, at tiny budgets (needs the extra)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")

from lab.sb3 import train_sb3
from plants.social import SocialPositioning
from uwl.cli.commands import main
from uwl.envs import PlantEnv
from uwl.errors import UwlInputError
from uwl.walk import draw_starts


def _env(seed: int) -> tuple[PlantEnv, list[list[float]]]:
    plant = SocialPositioning("one-peak")
    starts = [s.tolist() for s in draw_starts(plant, 20, 3, seed)]
    return PlantEnv(plant, max_steps=20, hold=5, starts=starts), starts


def test_ppo_walks_start_where_they_are_told() -> None:
    env, starts = _env(2)
    run = train_sb3("ppo", env, 120, seed=2, hyperparameters={"n_steps": 40, "batch_size": 20})
    assert run.steps >= 120 and len(run.episodes) >= 6
    assert [e["start"] for e in run.episodes] == starts[:len(run.episodes)]
    assert all(e["steps"] == 20 for e in run.episodes)
    assert run.compute_s_per_step > 0


def test_sac_is_seeded_and_stops_when_told() -> None:
    got = []
    for _ in range(2):
        env, _ = _env(0)
        run = train_sb3("sac", env, 200, seed=0, hyperparameters={"learning_starts": 20},
                        stop_when=lambda eps: len(eps) >= 3)
        got.append([(e["end"], e["regret"]) for e in run.episodes])
    assert len(got[0]) == 3 and got[0] == got[1]


def test_bad_algorithm() -> None:
    env, _ = _env(0)
    with pytest.raises(UwlInputError, match="algorithm"):
        train_sb3("dqn", env, 10)  # type: ignore[arg-type]


def test_bench_vs_sac_times_both_side_by_side(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "bench.json"
    assert main(["bench", "--vs", "sac", "--steps", "120", "--out", str(out)]) == 0
    figures = json.loads(out.read_text())
    assert figures["steps_each"] == 120 and figures["walks_each"] == 1
    assert figures["ratio_sac_over_uwl"] == pytest.approx(
        figures["sac"]["s_per_step"] / figures["uwl"]["s_per_step"])
    assert "SAC / uwl compute per step" in capsys.readouterr().out
