"""Any uwl plant with a teacher as a ``gymnasium.Env``, for general RL libraries.

The observation is the state scaled from the plant's state box to [-1, 1]; the action is
in [-1, 1] per control axis, scaled to the control limit K. The reward is the teacher's
ΔR (``reward="delta"``, what uwl's learner sees) or the reward level r(x_next)
(``reward="level"``). An episode is one walk: it is truncated after ``max_steps`` steps and
terminated when the plant says the state failed (a fallen pole). The last step's ``info``
holds ``"walk"``: the walk's steps, success, final reward and regret, in the form the
comparison harness reads.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

import gymnasium
import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from uwl.checks import FloatArray, as_whole
from uwl.errors import UwlInputError
from uwl.plant import Plant
from uwl.teacher import RewardTeacher, Teacher
from uwl.walk import draw_start, held_top

RewardMode = Literal["delta", "level"]
SuccessRule = Literal["hold", "survive"]
Observation = NDArray[np.float32]


class PlantEnv(gymnasium.Env[Observation, Observation]):
    """A plant and a teacher as a gymnasium environment.

    Parameters
    ----------
    plant
        The plant.
    teacher
        Where ΔR comes from; defaults to :class:`~uwl.teacher.RewardTeacher` on the plant's
        reward.
    reward
        ``"delta"``: the env's reward is ΔR; ``"level"``: it is r(x_next).
    max_steps
        Steps per episode (a walk); the episode is truncated after them.
    slope_starts
        The first episodes after construction start on the reward slope (5.4.1), the
        rest anywhere in the plant's region, drawn as :func:`uwl.walk.draw_start` draws
        them.
    hold
        Success under ``success="hold"``: the top reward step held for the last ``hold``
        steps of an episode that was not terminated (:func:`uwl.walk.held_top`).
    success
        ``"hold"`` (a walk that ends at the goal) or ``"survive"`` (an episode that lasts
        ``max_steps`` steps without failing).
    starts
        Fixed start states: episode ``i`` (counted from construction or from the last
        seeded reset) starts at ``starts[i]``; episodes past the list are drawn as above.
        This is how a comparison gives every learner the same start points.
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 - gymnasium's convention

    def __init__(self, plant: Plant, teacher: Teacher | None = None,
                 reward: RewardMode = "delta", max_steps: int = 400, slope_starts: int = 0,
                 hold: int = 20, success: SuccessRule = "hold",
                 starts: Sequence[ArrayLike] | None = None):
        if not isinstance(reward, str) or reward not in ("delta", "level"):
            raise UwlInputError(f"reward must be 'delta' or 'level', got {reward!r}")
        if not isinstance(success, str) or success not in ("hold", "survive"):
            raise UwlInputError(f"success must be 'hold' or 'survive', got {success!r}")
        max_steps = as_whole("max_steps", max_steps, 1)
        if not 1 <= as_whole("hold", hold, 1) <= max_steps:
            raise UwlInputError(f"need max_steps >= 1 and hold in [1, max_steps], got "
                                f"max_steps={max_steps}, hold={hold}")
        slope_starts = as_whole("slope_starts", slope_starts, 0)
        self.plant = plant
        self.teacher = teacher if teacher is not None else RewardTeacher(plant.reward)
        self.reward_mode: RewardMode = reward
        self.max_steps = int(max_steps)
        self.slope_starts = int(slope_starts)
        self.hold = int(hold)
        self.success_rule: SuccessRule = success
        self.starts: list[FloatArray] = [self._start_state(f"starts[{i}]", x)
                                         for i, x in enumerate(starts or [])]
        n, m = plant.n, plant.m
        self.observation_space = spaces.Box(-1.0, 1.0, (n,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (m,), np.float32)
        self._mid = (plant.state_high + plant.state_low) / 2.0
        self._half = (plant.state_high - plant.state_low) / 2.0
        self.episodes = 0
        self._x: FloatArray = self._mid.copy()
        self._t = 0
        self._rewards: list[float] = []  # the episode's rewards, for the success rule
        self._regret = 0.0
        self._start: FloatArray = self._x.copy()

    # -- conversions -------------------------------------------------------------------------
    def observe(self, x: FloatArray) -> Observation:
        """The observation of state ``x``: the state box scaled to [-1, 1].

        Parameters
        ----------
        x
            A state of the plant.

        Returns
        -------
        Observation
            The scaled state, float32.
        """
        return np.clip((x - self._mid) / self._half, -1.0, 1.0).astype(np.float32)

    def control(self, action: NDArray[Any]) -> FloatArray:
        """The control ``y`` of an action in [-1, 1]: the action times K.

        Parameters
        ----------
        action
            The agent's action, one value per control axis (clipped to [-1, 1]).

        Returns
        -------
        FloatArray
            The control.
        """
        try:
            a = np.asarray(action, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError) as exc:
            raise UwlInputError(f"action must be a finite vector of shape ({self.plant.m},), "
                                f"got {action!r}") from exc
        if a.shape != (self.plant.m,) or not np.all(np.isfinite(a)):
            raise UwlInputError(f"action must be a finite vector of shape ({self.plant.m},), "
                                f"got {action!r}")
        y = np.clip(a, -1.0, 1.0) * self.plant.control_limit
        centre = self.plant.control_centre
        return y + centre if np.any(centre) else y  # -1..1 spans the control range

    def _start_state(self, name: str, value: ArrayLike) -> FloatArray:
        try:
            start = np.asarray(value, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError) as exc:
            raise UwlInputError(f"{name} must be a finite state of shape ({self.plant.n},), "
                                f"got {value!r}") from exc
        if start.shape != (self.plant.n,) or not np.all(np.isfinite(start)):
            raise UwlInputError(f"{name} must be a finite state of shape ({self.plant.n},), "
                                f"got {value!r}")
        return start

    @property
    def state(self) -> FloatArray:
        """The plant's current state, in its own units."""
        return self._x.copy()

    # -- gymnasium API ---------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[Observation, dict[str, Any]]:
        """Start an episode; ``options={"start": x}`` fixes its start state.

        A ``seed`` restarts the sequence of starts, slope starts first, so that the same
        seed gives the same episodes.

        Parameters
        ----------
        seed
            Reseeds the environment's generator and restarts the starts.
        options
            ``{"start": x}`` for a given start state.

        Returns
        -------
        observation, info
            The first observation, and ``{"r": r(x)}``.
        """
        super().reset(seed=seed)
        if seed is not None:
            self.episodes = 0
        options = options or {}
        if "start" in options:
            start = self._start_state("options['start']", options["start"])
        elif self.episodes < len(self.starts):
            start = self.starts[self.episodes].copy()
        else:
            start = draw_start(self.plant, self.np_random, self.episodes, self.slope_starts)
        self.episodes += 1
        self.teacher.begin_walk()
        self._x = start.copy()
        self._start = start.copy()
        self._t = 0
        self._rewards = []
        self._regret = 0.0
        return self.observe(self._x), {"r": self.plant.reward(self._x)}

    def step(self, action: Observation) -> tuple[Observation, float, bool, bool, dict[str, Any]]:
        """Apply an action for one step of the plant.

        Parameters
        ----------
        action
            The agent's action in [-1, 1] per control axis.

        Returns
        -------
        observation, reward, terminated, truncated, info
            As gymnasium's ``step``; the last step's ``info`` holds the walk's ``"walk"``.
        """
        y = self.control(action)
        x = self._x
        x_next, wall = self.plant.step(x, y)
        dR = float(self.teacher.feedback(x, x_next))
        r = float(self.plant.reward(x_next))
        top = self.plant.reward_top
        self._t += 1
        self._rewards.append(r)
        self._regret += top - r
        self._x = x_next
        terminated = bool(self.plant.failed(x_next))
        truncated = not terminated and self._t >= self.max_steps
        info: dict[str, Any] = {"r": r, "feedback": dR, "hit_wall": wall}
        if terminated or truncated:
            if self.success_rule == "hold":
                success = held_top(self._rewards, top, self.hold, terminated)
            else:
                success = not terminated
            info["is_success"] = success
            info["walk"] = {"steps": self._t, "success": success, "terminated": terminated,
                            "final_reward": r, "regret": self._regret,
                            "start": self._start.tolist(), "end": x_next.tolist()}
        value = dR if self.reward_mode == "delta" else r
        return self.observe(x_next), value, terminated, truncated, info
