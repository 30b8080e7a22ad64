"""stable-baselines3 (SAC, PPO) trained online from scratch on a :class:`~uwl.envs.PlantEnv`.

stable-baselines3 is the optional extra ``baselines``: ``pip install -e '.[baselines]'``.
Every finished episode's ``info["walk"]`` is collected, so an SB3 run reports walks in
the same form as uwl's own protocols.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from uwl.envs import PlantEnv
from uwl.errors import UwlInputError
from uwl.progress import progress

Algorithm = Literal["sac", "ppo"]
ALGORITHMS: tuple[Algorithm, ...] = ("sac", "ppo")


@dataclass
class SB3Run:
    """What one SB3 training run produced."""

    algorithm: Algorithm
    seed: int
    hyperparameters: dict[str, Any]
    steps: int = 0
    """Environment steps taken."""
    wall_s: float = 0.0
    """Seconds of training, learning updates included."""
    episodes: list[dict[str, Any]] = field(default_factory=list)
    """Each finished episode's ``info["walk"]``, in order."""

    @property
    def compute_s_per_step(self) -> float:
        """Seconds of training per environment step."""
        return self.wall_s / max(self.steps, 1)


def _require_sb3() -> Any:
    try:
        import stable_baselines3
    except ImportError as exc:  # pragma: no cover - depends on the extra
        raise UwlInputError("stable-baselines3 is not installed; install uwl's 'baselines' "
                            "extra: pip install -e '.[baselines]'") from exc
    return stable_baselines3


def train_sb3(algorithm: Algorithm, env: PlantEnv, total_steps: int, seed: int = 0,
              hyperparameters: Mapping[str, Any] | None = None,
              stop_when: Callable[[list[dict[str, Any]]], bool] | None = None,
              show_progress: bool | None = None) -> SB3Run:
    """Train SAC or PPO on ``env`` for ``total_steps`` environment steps.

    Parameters
    ----------
    algorithm
        ``"sac"`` or ``"ppo"``.
    env
        The environment; the model acts on it directly (one env, no vectorising).
    total_steps
        The step budget.
    seed
        Seeds the model, the environment's starts and torch.
    hyperparameters
        Keyword arguments for the SB3 model; empty gives SB3's defaults.
    stop_when
        Called with the episodes so far after each finished episode; training stops when
        it returns True (competence reached, say), which saves the rest of the budget.
    show_progress
        A progress bar over the steps: ``None`` shows one on a terminal only.
    """
    if algorithm not in ALGORITHMS:
        raise UwlInputError(f"algorithm must be one of {ALGORITHMS}, got {algorithm!r}")
    if total_steps < 1:
        raise UwlInputError(f"total_steps must be at least 1, got {total_steps}")
    sb3 = _require_sb3()
    from stable_baselines3.common.callbacks import BaseCallback

    params = dict(hyperparameters or {})
    run = SB3Run(algorithm, int(seed), params)
    bar = progress(total_steps, f"{algorithm} seed {seed}", show_progress)

    class _Collect(BaseCallback):
        def _on_step(self) -> bool:
            bar.update(1)
            for info in self.locals.get("infos", []):
                if "walk" in info:
                    run.episodes.append(dict(info["walk"]))
                    if stop_when is not None and stop_when(run.episodes):
                        return False
            return True

    cls = sb3.SAC if algorithm == "sac" else sb3.PPO
    env.reset(seed=seed)
    model = cls("MlpPolicy", env, seed=seed, verbose=0, device="cpu", **params)
    start = time.perf_counter()
    try:
        model.learn(total_timesteps=total_steps, callback=_Collect())
    finally:
        bar.close()
    run.wall_s = time.perf_counter() - start
    run.steps = int(model.num_timesteps)
    return run
