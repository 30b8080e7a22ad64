"""The gymnasium adapter: the checker passes, actions scale to K, walks are reported."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import plants.envs  # noqa: F401 - registers the environments
from plants.social import SocialPositioning
from uwl.cli.parallel import map_seeds
from uwl.envs import PlantEnv
from uwl.errors import UwlInputError


@pytest.mark.parametrize("preference", ["one-peak", "corridor"])
def test_registered_social_env_passes_the_checker(preference: str) -> None:
    env = gymnasium.make("uwl/SocialPositioning-v0", preference=preference)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.unwrapped.plant.preference.name == preference


def test_action_is_scaled_to_the_control_limit_and_reward_is_delta() -> None:
    plant = SocialPositioning("one-peak")
    env = PlantEnv(plant, max_steps=5, hold=1)
    env.reset(seed=0, options={"start": [0.0, 0.0]})
    obs, reward, terminated, truncated, info = env.step(np.array([-0.5, 1.0], np.float32))
    assert np.allclose(env.state, [-250.0, 500.0])
    assert np.allclose(obs, [-250.0 / 1500.0, 500.0 / 1500.0])
    assert reward == pytest.approx(plant.reward(env.state) - plant.reward(np.zeros(2)))
    assert not terminated and not truncated and "walk" not in info


def test_truncation_reports_the_walk_and_its_regret() -> None:
    plant = SocialPositioning("one-peak")
    env = PlantEnv(plant, reward="level", max_steps=3, hold=1)
    env.reset(seed=0, options={"start": [1400.0, -1400.0]})
    total = 0.0
    for _ in range(3):
        _, r, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        total += 1.0 - r
    assert truncated and not terminated
    assert info["walk"]["steps"] == 3
    assert info["walk"]["regret"] == pytest.approx(total) == pytest.approx(3.0)
    assert info["walk"]["success"] is False


def test_bad_action_names_the_value() -> None:
    env = PlantEnv(SocialPositioning("one-peak"))
    env.reset(seed=0)
    with pytest.raises(UwlInputError, match="shape"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(UwlInputError, match="reward must be"):
        PlantEnv(SocialPositioning("one-peak"), reward="sum")  # type: ignore[arg-type]


def _square(seed: int) -> int:
    return seed * seed


def test_map_seeds_keeps_the_order_of_the_seeds() -> None:
    assert map_seeds(_square, [3, 1, 2], jobs=2) == [9, 1, 4] == map_seeds(_square, [3, 1, 2])
