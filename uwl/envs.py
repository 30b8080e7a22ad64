"""Registers uwl's gymnasium environments; ``import uwl`` does it."""

from __future__ import annotations

import gymnasium

ENVIRONMENTS = {
    "uwl/SocialPositioning-v0": "uwl.gym_env:social_env",
    "uwl/CartPoleForce-v0": "plants.cart_pole:cart_pole_env",
}
"""Environment id -> entry point."""


def register_envs() -> None:
    """Register every id in :data:`ENVIRONMENTS` that gymnasium does not know yet."""
    for env_id, entry_point in ENVIRONMENTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point)
