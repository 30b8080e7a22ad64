"""``uwl reproduce ch8-pole``: balancing a pole on a cart, learnt online (8.2.2.2, 8.3.2).

The thesis proposes its framework for pole balancing but never ran it. The protocol:

- Every episode starts near upright (each state drawn from ``U(-0.05, 0.05)``) and ends at
  a fall (``|θ| > 12°``, a velocity leaving its box, or in the 4-state variant the track's
  end) or after :data:`EPISODE_STEPS` steps. The learner learns online from its first step,
  with no pre-training, from ΔR of reward (8-10); its weights carry over between episodes.
- Per seed and configuration: the falls before the first full episode, the environment
  steps until it ended, the steps balanced per episode, and the regret ``Σ (1 - r)`` per
  step. A run stops at its first full episode or after its step budget.
- Configurations: uwl's System A and A-R, each with rule 8-7 (through ``h``, 8-9) and with
  rule 8-6 alone (the open question of 8.3.2); the thesis's faithful method; SAC from
  stable-baselines3 on ``uwl/CartPoleForce-v0`` under the same episode rules.
- With foresight (:func:`foresight_runs`): the learner rewarded by the Lyapunov reward of
  the linearised cart-pole (:func:`uwl.rewards.lyapunov_reward`), with the advantage rule
  and dither of :mod:`uwl.selection`, and each of its parts taken away on its own. Its
  regret is still measured under (8-10), so that every row is on one scale.
- References: LQR from python-control on the model linearised at the upright (the
  model-based limit, whose regret is the floor), and the one-step greedy controller that
  knows the model and picks, each step, the force with the best ΔR: the policy that rules
  8-6 and 8-7 collect targets for.

Results are cached per seed and configuration under ``OUT/seed-S/NAME.json``, so a run
that stopped continues where it was, and a part (SAC, say) can run in its own process:
``python -m lab.reproduce.ch8_pole --only sac --seeds 3 --out DIR``. SAC's records of an
earlier run of the same protocol (same code, starts and budget) can be read into the cache
instead of rerunning it: ``--reuse-sac docs/pole-balancing.json``.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from lab.reproduce import ReproduceOptions
from uwl.checkpoint import atomic_write_bytes
from uwl.checks import FloatArray
from uwl.cli.parallel import map_seeds
from uwl.config import LearnerConfig
from uwl.controller import Controller, checked_step
from uwl.errors import UwlInputError
from uwl.plant import Plant
from uwl.recipes import POLE_DITHER, recipe
from uwl.rewards import LyapunovReward, RewardFunction, lyapunov_reward
from uwl.teacher import RewardTeacher
from uwl.walk import Step, run_walk

EPISODE_STEPS = 10_000
"""A full episode: the pole balanced this many steps (200 s at dt = 0.02 s)."""
UWL_BUDGET = 20_000
"""Environment steps a uwl run may take: the target is a full episode within them."""
SAC_BUDGET = 30_000
"""Environment steps a SAC run may take (about 10 minutes of one free CPU core)."""
SAC_SEEDS = 3
"""SAC runs on the first seeds only: it costs several times what uwl does per step."""
FAITHFUL_SEEDS = 5
"""The thesis's faithful method runs on the first seeds only (compute)."""
MOMENTUM = 0.5
"""μ of the momentum variant (8.3.1), an untuned middle value."""
MOMENTUM_SEEDS = 3
"""The momentum variant runs on the first seeds only (compute)."""
TRACK_SEEDS = 3
"""The 4-state variant runs on the first seeds only (compute)."""
STOP_RULE = "until-full-or-hopeless"
"""A uwl run stops at its first full episode, or as soon as none can end within the
budget: when the steps left are fewer than a full episode needs beyond the current one."""
GREEDY_EPISODES = 10
"""Episodes of the one-step greedy reference per seed."""
GREEDY_FORCES = 201
"""Forces the greedy reference tries each step, evenly over [-K, K]."""
GREEDY_LYAPUNOV_SEEDS = 3
"""The greedy reference on the Lyapunov reward runs on the first seeds only: balancing, it
tries 201 forces at each of 10,000 steps (compute)."""
LQR_Q_WEIGHTS = (12.0, 0.25, 1.25)
"""LQR's state weights: the quadratic form of (8-10); 0.25 on x_c in the 4-state variant."""
LQR_R = 0.01
"""LQR's control weight (N⁻²): a 10 N force costs as much as a 0.29 rad tilt."""
QUICK_EPISODE_STEPS = 100
QUICK_BUDGET = 300
CURVE_EPISODES = 600
"""Episodes kept per run in the summary's curves (the runs' totals count them all)."""
LYAPUNOV_SCALE = 10.0
"""s of the Lyapunov reward ``exp(-xᵀPx / s)``: chosen on seeds 0 and 1 among 1, 10, 30,
100 and 1000 (seeds 2-9 held out). V is 0.54 on average over the starts and 25 at the fall
angle alone, so the reward is graded over the whole region the pole lives in."""
DITHER = POLE_DITHER
"""The dither, a share of K, of the runs with foresight: chosen on seeds 0 and 1 among
0.05, 0.1 and 0.2."""
CEILING = 0.8
"""The advantage rule's ceiling of the set points (:mod:`lab.reproduce.tracking`),
tried here as it is, to see whether it hurts the pole."""
CHOICE_SEEDS = (0, 1)
"""The seeds the values of the runs with foresight were chosen on; the others are held out."""

RewardKind = Literal["8-10", "lyapunov"]


@dataclass(frozen=True)
class UwlRun:
    """One uwl configuration of the protocol."""

    name: str
    label: str
    config: LearnerConfig
    reward: RewardKind = "8-10"
    """The reward the teacher's ΔR is of: (8-10), or the Lyapunov reward."""
    variant: int = 3
    """3 states, or 4 on a track."""


def foresight_runs() -> list[UwlRun]:
    """The runs with a reward with foresight, and each part taken away on its own."""
    base = recipe("default").config()
    adv = recipe("foresight").config()
    return [
        UwlRun("AR-adv", "uwl A-R, advantage rule + dither, Lyapunov reward", adv,
               "lyapunov"),
        UwlRun("AR-adv-track", "uwl A-R, advantage rule + dither, Lyapunov reward, "
               "4 states on a track", adv, "lyapunov", 4),
        UwlRun("AR-lyap", "uwl A-R, rules 8-6 + 8-7, Lyapunov reward", base, "lyapunov"),
        UwlRun("AR-lyap-dither", "uwl A-R, rules 8-6 + 8-7 + dither, Lyapunov reward",
               replace(base, dither=DITHER), "lyapunov"),
        UwlRun("AR-adv-still", "uwl A-R, advantage rule without dither, Lyapunov reward",
               replace(base, selection="advantage"), "lyapunov"),
        UwlRun("AR-adv-replace", "uwl A-R, advantage rule replacing targets whole + dither, "
               "Lyapunov reward", replace(adv, advantage_share=1.0), "lyapunov"),
        UwlRun("AR-adv-falling", "uwl A-R, advantage rule + dither after a fall in reward, "
               "Lyapunov reward", replace(adv, dither_when="falling"), "lyapunov"),
        UwlRun("AR-adv-8-10", "uwl A-R, advantage rule + dither, reward (8-10)", adv),
        UwlRun("AR-adv-ceiling", "uwl A-R, advantage rule within 0.8 K + dither, Lyapunov "
               "reward", replace(adv, advantage_ceiling=CEILING), "lyapunov"),
        UwlRun("AR-adv-ceiling-track", "uwl A-R, advantage rule within 0.8 K + dither, "
               "Lyapunov reward, 4 states on a track", replace(adv, advantage_ceiling=CEILING),
               "lyapunov", 4),
    ]


def foresight_reward(variant: int = 3, scale: float = LYAPUNOV_SCALE) -> LyapunovReward:
    """The cart-pole's reward with foresight: :func:`uwl.rewards.lyapunov_reward` of the
    model linearised at the upright, with LQR's weights (:data:`LQR_Q_WEIGHTS`,
    :data:`LQR_R`) and the scale ``s``.

    Parameters
    ----------
    variant
        3 or 4 states.
    scale
        ``s``, where the reward is ``1/e``.

    Returns
    -------
    LyapunovReward
        ``exp(-xᵀPx / s)``.
    """
    from plants.cart_pole import CartPole
    from uwl.models.lqr import linearise

    plant = CartPole(variant)  # type: ignore[arg-type]
    lin = linearise(plant, np.zeros(plant.n), [0.0], plant.dt)
    weights = list(LQR_Q_WEIGHTS) + ([0.25] if variant == 4 else [])
    return lyapunov_reward(lin, np.diag(weights), [[LQR_R]], scale)


def uwl_runs() -> list[UwlRun]:
    """The uwl configurations, in the order the report lists them."""
    base = recipe("default").config()
    faithful = recipe("thesis").config()
    return [
        UwlRun("A", "uwl A, rules 8-6 + 8-7", replace(base, system="A")),
        UwlRun("A-no-8-7", "uwl A, rule 8-6 alone", replace(base, system="A",
                                                             secondary_rule=False)),
        UwlRun("AR", "uwl A-R, rules 8-6 + 8-7", replace(base, system="AR")),
        UwlRun("AR-no-8-7", "uwl A-R, rule 8-6 alone", replace(base, system="AR",
                                                               secondary_rule=False)),
        UwlRun("AR-faithful", "thesis as written, A-R, 8-6 + 8-7", faithful),
        UwlRun("AR-momentum", f"uwl A-R, 8-6 + 8-7, momentum {MOMENTUM}",
               replace(base, system="AR", momentum=MOMENTUM)),
    ]


def _starts(seed: int, variant: int) -> np.random.Generator:
    # the same sequence of starts for every configuration of one seed
    return np.random.default_rng([seed, 8, variant])


def _record(episodes: list[int], regret: float, steps: int, episode_steps: int,
            wall_s: float) -> dict[str, Any]:
    full = [i for i, n in enumerate(episodes) if n >= episode_steps]
    first = full[0] if full else None
    return {
        "episodes": len(episodes),
        "steps": steps,
        "balanced": first is not None,
        "falls_before": first if first is not None else len(episodes),
        "steps_to_balance": (sum(episodes[: first + 1]) if first is not None else None),
        "steps_before": sum(episodes[:first]) if first is not None else None,
        "longest": max(episodes) if episodes else 0,
        "regret_per_step": regret / max(steps, 1),
        "episode_steps": episodes[:CURVE_EPISODES],
        "wall_s": wall_s,
    }


class ZeroForce:
    """No force at all: how long the pole stands by itself. It learns nothing.

    Parameters
    ----------
    plant
        The cart-pole; its box and limits are what ``observe`` checks.
    """

    def __init__(self, plant: Plant):
        self.plant = plant

    def act(self, x: ArrayLike) -> FloatArray:
        """No force, whatever the state.

        Parameters
        ----------
        x
            The state (unused).

        Returns
        -------
        FloatArray
            Zero on every control axis.
        """
        return np.zeros(self.plant.m)

    def observe(self, x: ArrayLike, y: ArrayLike, x_next: ArrayLike, dR: float) -> None:
        """Nothing is learnt; the step is checked, as every controller checks it.

        Parameters
        ----------
        x, y, x_next, dR
            The step (:func:`uwl.controller.checked_step`).
        """
        p = self.plant
        checked_step(x, y, x_next, dR, p.state_low, p.state_high, p.control_limit)


class OneStepGreedy(ZeroForce):
    """The one-step greedy controller with the exact model: each step the force, of
    :data:`GREEDY_FORCES` over ``[-K, K]``, whose next state has the best reward (8-10).

    Parameters
    ----------
    plant
        The cart-pole, whose model it knows.
    reward
        The reward it maximises; the plant's (8-10) unless given.
    """

    def __init__(self, plant: Plant, reward: RewardFunction | None = None):
        super().__init__(plant)
        self.reward = plant.reward if reward is None else reward
        self.forces = np.linspace(-plant.control_limit[0], plant.control_limit[0],
                                  GREEDY_FORCES)

    def act(self, x: ArrayLike) -> FloatArray:
        """The force whose next state has the best reward.

        Parameters
        ----------
        x
            The state.

        Returns
        -------
        FloatArray
            That force, the one control.
        """
        plant = self.plant
        best = max(self.forces, key=lambda f: self.reward(plant.step(x, [f])[0]))
        return np.array([best])


def run_episodes(controller: Controller, plant: Plant, rng: np.random.Generator,
                 episode_steps: int, episodes: int | None = None, budget: int | None = None,
                 until_full: bool = True, feedback: RewardFunction | None = None,
                 on_step: Callable[[Step], None] | None = None
                 ) -> tuple[list[int], float, int]:
    """Episodes from starts drawn from ``rng``, each ending at a fall or after
    ``episode_steps`` steps (:func:`uwl.walk.run_walk`, a fall ends a walk).

    Parameters
    ----------
    controller
        What acts (and learns); never reset between episodes.
    plant
        The cart-pole.
    rng
        Draws each episode's start.
    episode_steps
        A full episode.
    episodes
        The most episodes; no limit when ``None``.
    budget
        The most environment steps; an episode that could not end full within what is
        left is not begun.
    until_full
        Stop after the first full episode.
    feedback
        The reward whose change the teacher reports; the plant's (8-10) unless given. The
        regret is under (8-10) either way.
    on_step
        Also called with every step (to count the memory's changes, say).

    Returns
    -------
    lengths, regret, steps
        Each episode's steps, the regret ``Σ (1 - r)`` over every step, and the steps.
    """
    teacher = RewardTeacher(plant.reward if feedback is None else feedback)
    lengths: list[int] = []
    regret, steps = 0.0, 0

    def add_regret(step: Step) -> None:
        nonlocal regret
        regret += 1.0 - step.reward
        if on_step is not None:
            on_step(step)

    while (episodes is None or len(lengths) < episodes) and (budget is None or steps < budget):
        x = plant.sample_start(rng)
        if budget is not None and budget - steps < episode_steps:
            break  # no full episode can end within the budget
        walk = run_walk(controller, plant, teacher, x, episode_steps, len(lengths) + 1,
                        hold=episode_steps, on_step=add_regret)
        lengths.append(walk.steps)
        steps += walk.steps
        if until_full and walk.steps >= episode_steps:
            break
    return lengths, regret, steps


def run_uwl(run: UwlRun, seed: int, variant: int = 3, budget: int = UWL_BUDGET,
            episode_steps: int = EPISODE_STEPS) -> dict[str, Any]:
    """One uwl run: episodes from near upright, online from the first step, until the
    first full episode, or until none can end within ``budget`` environment steps (an
    episode that starts with fewer than ``episode_steps`` steps left cannot)."""
    from plants.cart_pole import CartPole
    from uwl.learner import Learner

    plant = CartPole(variant)  # type: ignore[arg-type]
    learner = Learner(plant, run.config, seed=seed)
    reward = foresight_reward(variant) if run.reward == "lyapunov" else None
    # counted as they come: the memory's own log keeps only the latest changes
    updates = {"8-6": 0, "8-7": 0, "advantage": 0}

    def count(step: Step) -> None:
        for u in getattr(step.measured, "updates", ()):
            if u.rule in updates:
                updates[u.rule] += 1

    start = time.perf_counter()
    episodes, regret, steps = run_episodes(learner, plant, _starts(seed, variant),
                                           episode_steps, budget=budget, feedback=reward,
                                           on_step=count)
    rec = _record(episodes, regret, steps, episode_steps, time.perf_counter() - start)
    rec["patterns"] = len(learner.memory)
    rec["updates"] = updates
    return rec


def run_lqr(seed: int, variant: int = 3, episode_steps: int = EPISODE_STEPS
            ) -> dict[str, Any]:
    """LQR (``control.lqr`` at the upright) on the seed's first start: one episode."""
    from plants.cart_pole import CartPole
    from uwl.models.lqr import lqr_controller

    plant = CartPole(variant)  # type: ignore[arg-type]
    weights = list(LQR_Q_WEIGHTS) + ([0.25] if variant == 4 else [])
    ctrl = lqr_controller(plant, np.diag(weights), [[LQR_R]], plant.dt)
    start = time.perf_counter()
    lengths, regret, steps = run_episodes(ctrl, plant, _starts(seed, variant), episode_steps,
                                          episodes=1)
    rec = _record(lengths, regret, steps, episode_steps, time.perf_counter() - start)
    rec["gain"] = ctrl.gain.tolist()
    rec["closed_loop_radius"] = float(np.max(np.abs(np.linalg.eigvals(ctrl.closed_loop()))))
    return rec


def run_greedy(seed: int, variant: int = 3, episode_steps: int = EPISODE_STEPS,
               episodes: int = GREEDY_EPISODES, reward: RewardKind = "8-10"
               ) -> dict[str, Any]:
    """:class:`OneStepGreedy` from the seed's starts, until its first full episode.

    Rule 8-6 keeps, per memory cell, the move with the best ΔR seen there, so this is the
    controller those targets approach as the memory fills. With ``reward="lyapunov"`` it
    maximises the Lyapunov reward instead (its regret still under 8-10).
    """
    from plants.cart_pole import CartPole

    plant = CartPole(variant)  # type: ignore[arg-type]
    greedy = OneStepGreedy(plant, foresight_reward(variant) if reward == "lyapunov" else None)
    start = time.perf_counter()
    lengths, regret, steps = run_episodes(greedy, plant, _starts(seed, variant),
                                          episode_steps, episodes=episodes)
    return _record(lengths, regret, steps, episode_steps, time.perf_counter() - start)


def run_zero(seed: int, variant: int = 3, episode_steps: int = EPISODE_STEPS,
             episodes: int = GREEDY_EPISODES) -> dict[str, Any]:
    """No force at all, from the same starts as the greedy reference: how long the pole
    stands by itself, the level a learner has to beat to have learnt anything."""
    from plants.cart_pole import CartPole

    plant = CartPole(variant)  # type: ignore[arg-type]
    start = time.perf_counter()
    lengths, regret, steps = run_episodes(ZeroForce(plant), plant, _starts(seed, variant),
                                          episode_steps, episodes=episodes, until_full=False)
    return _record(lengths, regret, steps, episode_steps, time.perf_counter() - start)


def run_sac(seed: int, variant: int = 3, budget: int = SAC_BUDGET,
            episode_steps: int = EPISODE_STEPS, progress: Path | None = None
            ) -> dict[str, Any]:
    """SAC (stable-baselines3 defaults) on ``uwl/CartPoleForce-v0``, rewarded by the level
    r(x) of (8-10) each step, until its first full episode or ``budget`` steps; after each
    episode, what it has done so far is written to ``progress`` where given, so that a run
    stopped for compute still says how far SAC got (:func:`sac_progress`)."""
    import torch

    from lab.sb3 import train_sb3
    from plants.envs import cart_pole_env

    torch.set_num_threads(1)
    env = cart_pole_env(variant, max_steps=episode_steps, reward="level")  # type: ignore[arg-type]

    start = time.perf_counter()

    def done(eps: list[dict[str, Any]]) -> bool:
        if progress is not None:
            lengths = [int(e["steps"]) for e in eps]
            record = {"seed": seed, "budget": budget, "steps": sum(lengths),
                      "episodes": len(lengths), "longest": max(lengths),
                      "balanced": bool(eps[-1]["success"]),
                      "regret": sum(float(e["regret"]) for e in eps),
                      "wall_s": time.perf_counter() - start, "episode_steps": lengths}
            progress.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_bytes(progress, (json.dumps(record) + "\n").encode())
        return bool(eps[-1]["success"])

    run = train_sb3("sac", env, budget, seed=seed, stop_when=done, show_progress=False)
    lengths = [int(e["steps"]) for e in run.episodes]
    regret = sum(float(e["regret"]) for e in run.episodes)
    rec = _record(lengths, regret, run.steps, episode_steps, run.wall_s)
    rec["regret_per_step"] = regret / max(sum(lengths), 1)
    rec["s_per_step"] = run.compute_s_per_step
    return rec


def greedy_analysis() -> dict[str, Any]:
    """The one-step greedy controller on (8-10), linearised at the upright, against LQR.

    Near the upright, maximising r(x') is minimising ``x'ᵀ W x'`` with ``W`` the weights of
    (8-10) and ``x' = A_d x + B_d F``, so the greedy force is ``F = -K_g x`` with
    ``K_g = (B_dᵀ W B_d)⁻¹ B_dᵀ W A_d``. Returns both gains and the spectral radius of each
    closed loop ``A_d - B_d K``: above 1, the controller lets the pole fall.
    """
    from plants.cart_pole import CartPole
    from uwl.models.lqr import lqr_controller

    plant = CartPole(3)
    ctrl = lqr_controller(plant, np.diag(LQR_Q_WEIGHTS), [[LQR_R]], plant.dt)
    A_d, B_d = ctrl.lin.A_d, ctrl.lin.B_d
    W = np.diag(plant.reward_weights)
    K_g = np.linalg.solve(B_d.T @ W @ B_d, B_d.T @ W @ A_d)

    def radius(K: np.ndarray) -> float:
        return float(np.max(np.abs(np.linalg.eigvals(A_d - B_d @ K))))

    return {"greedy_gain": K_g.ravel().tolist(), "greedy_radius": radius(K_g),
            "lqr_gain": ctrl.gain.ravel().tolist(), "lqr_radius": radius(ctrl.gain),
            "open_loop_radius": float(np.max(np.abs(np.linalg.eigvals(A_d))))}


# -- caching and the protocol ------------------------------------------------------------------
def _cached(path: Path, key: dict[str, Any], work: Callable[[], dict[str, Any]]
            ) -> dict[str, Any]:
    if path.exists():
        data: dict[str, Any] = json.loads(path.read_text())
        if data.get("key") == key:
            return data
    result = {"key": key, **work()}
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, (json.dumps(result) + "\n").encode())
    return result


def _task(seed: int, out: Path, part: str, quick: bool) -> dict[str, Any]:
    """Run (or read from the cache) one part of the protocol for one seed."""
    episode = QUICK_EPISODE_STEPS if quick else EPISODE_STEPS
    folder = out / f"seed-{seed}"
    key = part_key(part, quick)
    work: Callable[[], dict[str, Any]]
    episodes = 2 if quick else GREEDY_EPISODES
    if part in ("lqr-3", "lqr-4"):
        work = partial(run_lqr, seed, int(part[-1]), episode)
    elif part == "greedy":
        work = partial(run_greedy, seed, 3, episode, episodes)
    elif part == "greedy-lyapunov":
        work = partial(run_greedy, seed, 3, episode, episodes, "lyapunov")
    elif part == "zero":
        work = partial(run_zero, seed, 3, episode, episodes)
    elif part == "sac":
        try:
            import stable_baselines3  # noqa: F401
        except ImportError:
            return {"skipped": "stable-baselines3 is not installed"}
        work = partial(run_sac, seed, 3, key["budget"], episode, folder / PROGRESS_FILE)
    else:
        runs = {r.name: r for r in uwl_runs() + foresight_runs()}
        run = runs["AR" if part == "AR-track" else part]
        work = partial(run_uwl, run, seed, key["variant"], key["budget"], episode)
    return _cached(folder / f"{part}.json", key, work)


def part_key(part: str, quick: bool) -> dict[str, Any]:
    """The cache key of one part for one seed: what its result depends on.

    Parameters
    ----------
    part
        A part's name as :func:`_part_runs` gives it (``"sac"``, ``"lqr-3"``, ``"AR-adv"``).
    quick
        Whether the run is quick.

    Returns
    -------
    dict
        The key its cache file holds.
    """
    base: dict[str, Any] = {"episode": QUICK_EPISODE_STEPS if quick else EPISODE_STEPS,
                            "quick": quick}
    if part in ("lqr-3", "lqr-4"):
        return {**base, "variant": int(part[-1])}
    if part in ("greedy", "zero"):
        return base
    if part == "greedy-lyapunov":
        return {**base, "scale": LYAPUNOV_SCALE}
    if part == "sac":
        return {**base, "budget": QUICK_BUDGET if quick else SAC_BUDGET}
    runs = {r.name: r for r in uwl_runs() + foresight_runs()}
    if part != "AR-track" and part not in runs:
        raise UwlInputError(f"unknown part {part!r}")
    run = runs["AR" if part == "AR-track" else part]
    key = {**base, "budget": QUICK_BUDGET if quick else UWL_BUDGET,
           "config": run.config.cache_key(), "variant": 4 if part == "AR-track" else run.variant,
           "stop": STOP_RULE}
    if run.reward != "8-10":
        key.update({"reward": run.reward, "scale": LYAPUNOV_SCALE})
    return key


PROGRESS_FILE = "sac-progress.json"
"""Where a SAC run writes how far it has got, in its seed's cache folder."""


def sac_progress(out: Path, seeds: list[int]) -> dict[str, Any]:
    """How far each seed's SAC run had got by its last finished episode, from the files
    :func:`run_sac` writes: the runs done now, whether or not they ended.

    Parameters
    ----------
    out
        The cache folder.
    seeds
        The seeds to look for.

    Returns
    -------
    dict
        Per seed (as a string) the steps, episodes, longest episode, whether the last
        episode was full, and the regret per step so far.
    """
    found: dict[str, Any] = {}
    for seed in seeds:
        path = out / f"seed-{seed}" / PROGRESS_FILE
        if not path.exists():
            continue
        rec = json.loads(path.read_text())
        found[str(seed)] = {k: rec[k] for k in ("steps", "episodes", "longest", "balanced",
                                                  "budget", "wall_s")}
        found[str(seed)]["regret_per_step"] = rec["regret"] / max(rec["steps"], 1)
    return found


PARTS = ("lqr", "greedy", "uwl", "faithful", "momentum", "track", "foresight", "sac")
"""The protocol's parts, in the order they run."""


def _part_runs(parts: tuple[str, ...], seeds: list[int]) -> list[tuple[str, list[int]]]:
    names = [r.name for r in uwl_runs()]
    plan: list[tuple[str, list[int]]] = []
    for part in parts:
        if part == "lqr":
            plan += [("lqr-3", seeds), ("lqr-4", seeds)]
        elif part == "greedy":
            plan += [("greedy", seeds), ("zero", seeds),
                     ("greedy-lyapunov", seeds[:GREEDY_LYAPUNOV_SEEDS])]
        elif part == "foresight":
            plan += [(r.name, seeds) for r in foresight_runs()]
        elif part == "uwl":
            plan += [(name, seeds) for name in names
                     if name not in ("AR-faithful", "AR-momentum")]
        elif part == "faithful":
            plan.append(("AR-faithful", seeds[:FAITHFUL_SEEDS]))
        elif part == "momentum":
            plan.append(("AR-momentum", seeds[:MOMENTUM_SEEDS]))
        elif part == "track":
            plan.append(("AR-track", seeds[:TRACK_SEEDS]))
        elif part == "sac":
            plan.append(("sac", seeds[:SAC_SEEDS]))
    return plan


def reuse_sac(summary_json: Path, out: Path, quick: bool = False) -> list[Path]:
    """Write SAC's per-seed records of an earlier run's summary into the cache.

    SAC's code, starts, episode rules and budget are those of this protocol, so its records
    are what a rerun would give; each is marked ``reused_from`` and keeps its stored curve
    (at most 40 points) in place of every episode's length. A seed already in the cache is
    left as it is.

    Parameters
    ----------
    summary_json
        The compact summary an earlier run wrote (``docs/pole-balancing.json``).
    out
        The cache folder.
    quick
        Whether the cache is a quick run's.

    Returns
    -------
    list of Path
        The cache files written.

    Raises
    ------
    UwlInputError
        If the file holds no SAC records of the same episode length and budget.
    """
    data = json.loads(Path(summary_json).read_text())
    episode = QUICK_EPISODE_STEPS if quick else EPISODE_STEPS
    budget = QUICK_BUDGET if quick else SAC_BUDGET
    sac = data.get("configs", {}).get("sac")
    if (not sac or data.get("episode_steps") != episode or data.get("sac_budget") != budget
            or bool(data.get("quick")) != quick):
        raise UwlInputError(f"{summary_json}: no SAC records for {episode}-step episodes "
                            f"and a {budget}-step budget")
    return reuse_records(summary_json, out, ["sac"], quick)


def reuse_records(summary_json: Path, out: Path, parts: list[str], quick: bool = False
                  ) -> list[Path]:
    """Write the per-seed records of ``parts`` from an earlier run's summary into the cache.

    The parts' code, starts, episode rules and budgets are this protocol's, so a rerun
    gives the same records (uwl's are seeded end to end); each is marked ``reused_from``
    and keeps its stored curve (at most 40 points) in place of every episode's length. A
    seed already in the cache is left as it is, and so is a part whose earlier run had
    another episode length or budget.

    Parameters
    ----------
    summary_json
        The compact summary an earlier run wrote (``docs/pole-balancing.json``).
    out
        The cache folder.
    parts
        The parts' names (``"sac"``, ``"AR-adv"``, ``"greedy"``, ...).
    quick
        Whether the cache is a quick run's.

    Returns
    -------
    list of Path
        The cache files written.
    """
    data = json.loads(Path(summary_json).read_text())
    episode = QUICK_EPISODE_STEPS if quick else EPISODE_STEPS
    if data.get("episode_steps") != episode or bool(data.get("quick")) != quick:
        return []
    written: list[Path] = []
    for part in parts:
        config = data.get("configs", {}).get(part)
        if not config:
            continue
        field, budget = (("sac_budget", SAC_BUDGET) if part == "sac"
                         else ("uwl_budget", UWL_BUDGET))
        if data.get(field) != (QUICK_BUDGET if quick else budget):
            continue
        key = part_key(part, quick)
        for seed, rec in config["runs"].items():
            path = out / f"seed-{seed}" / f"{part}.json"
            if path.exists():
                continue
            record = {**rec, "episode_steps": [], "reused_from": str(summary_json)}
            record.setdefault("steps_before", (rec["steps_to_balance"] - rec["longest"])
                              if rec["balanced"] else None)
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_bytes(path, (json.dumps({"key": key, **record}) + "\n").encode())
            written.append(path)
    return written


def run_parts(options: ReproduceOptions, parts: tuple[str, ...] = PARTS) -> dict[str, Any]:
    """Run (or read from the cache) the protocol's parts and summarise them.

    Each part runs over its seeds before the next begins, so that a stopped run has
    whole parts; every result is cached, so running again continues it.
    """
    unknown = sorted(set(parts) - set(PARTS))
    if unknown:
        raise UwlInputError(f"unknown parts {unknown}; expected some of {', '.join(PARTS)}")
    per_seed: dict[int, dict[str, Any]] = {s: {} for s in options.seed_list}
    for name, seeds in _part_runs(parts, options.seed_list):
        task = partial(_task, out=options.out, part=name, quick=options.quick)
        for seed, res in zip(seeds, map_seeds(task, seeds, options.jobs), strict=True):
            per_seed[seed][name] = res
    summary = summarise(per_seed, options.quick)
    progress = sac_progress(options.out, options.seed_list)
    if progress:
        summary["sac_progress"] = progress
    return summary


def cached_summary(options: ReproduceOptions) -> dict[str, Any]:
    """Summarise whatever the cache under ``options.out`` holds, running nothing."""
    per_seed: dict[int, dict[str, Any]] = {}
    for seed in options.seed_list:
        folder = options.out / f"seed-{seed}"
        per_seed[seed] = {}
        for path in sorted(folder.glob("*.json")) if folder.exists() else []:
            if path.name == PROGRESS_FILE:
                continue
            data = json.loads(path.read_text())
            if data.get("key", {}).get("quick") == options.quick:
                per_seed[seed][path.stem] = data
    summary = summarise(per_seed, options.quick)
    progress = sac_progress(options.out, options.seed_list)
    if progress:
        summary["sac_progress"] = progress
    return summary


def _stats(values: list[float]) -> dict[str, float | int | None]:
    if not values:
        return {"n": 0, "median": None, "min": None, "max": None}
    return {"n": len(values), "median": float(np.median(values)), "min": float(min(values)),
            "max": float(max(values))}


def summarise(per_seed: dict[int, dict[str, Any]], quick: bool) -> dict[str, Any]:
    """Per configuration: how many seeds balanced, falls and steps to the first full
    episode, regret per step; the per-seed records with their curves."""
    names = ([r.name for r in uwl_runs()] + ["AR-track"] + [r.name for r in foresight_runs()]
             + ["sac", "greedy", "greedy-lyapunov", "zero", "lqr-3", "lqr-4"])
    configs: dict[str, Any] = {}
    for name in names:
        recs = [(s, r[name]) for s, r in per_seed.items()
                if name in r and "skipped" not in r[name]]
        if not recs:
            continue
        balanced = [rec for _, rec in recs if rec["balanced"]]
        configs[name] = {
            "seeds": [s for s, _ in recs],
            "balanced": len(balanced),
            "falls_before": _stats([float(rec["falls_before"]) for _, rec in recs]),
            "steps_to_balance": _stats([float(rec["steps_to_balance"]) for rec in balanced]),
            "steps_before": _stats([float(rec["steps_to_balance"] - rec["longest"])
                                    for rec in balanced]),
            "steps_run": _stats([float(rec["steps"]) for _, rec in recs]),
            "longest": _stats([float(rec["longest"]) for _, rec in recs]),
            "regret_per_step": _stats([float(rec["regret_per_step"]) for _, rec in recs]),
            "wall_s": _stats([float(rec["wall_s"]) for _, rec in recs]),
            "runs": {str(s): {k: v for k, v in rec.items() if k != "key"} for s, rec in recs},
        }
    labels = {r.name: r.label for r in uwl_runs() + foresight_runs()}
    labels.update({"AR-track": "uwl A-R, 8-6 + 8-7, 4 states on a track",
                   "sac": "SAC (stable-baselines3)", "greedy": "one-step greedy, exact model",
                   "greedy-lyapunov": "one-step greedy on the Lyapunov reward, exact model",
                   "zero": "no force at all",
                   "lqr-3": "LQR, 3 states", "lqr-4": "LQR, 4 states on a track"})
    headline = []
    for name, c in configs.items():
        med = c["steps_to_balance"]["median"]
        headline.append(f"{labels[name]}: {c['balanced']}/{len(c['seeds'])} seeds balanced "
                        f"{EPISODE_STEPS if not quick else QUICK_EPISODE_STEPS} steps"
                        + (f", median {med:.0f} env steps" if med is not None else "")
                        + f"; longest episode median {c['longest']['median']:.0f}")
    return {"quick": quick, "episode_steps": QUICK_EPISODE_STEPS if quick else EPISODE_STEPS,
            "analysis": greedy_analysis(),
            "uwl_budget": QUICK_BUDGET if quick else UWL_BUDGET,
            "sac_budget": QUICK_BUDGET if quick else SAC_BUDGET,
            "labels": labels, "configs": configs, "headline": headline}


def ch8_pole(options: ReproduceOptions) -> dict[str, Any]:
    """The whole protocol; ``uwl reproduce ch8-pole`` then writes its page
    (:func:`lab.docgen.pole.write_report`)."""
    return run_parts(options)


PROTOCOL_FUNCTIONS: dict[str, Callable[[ReproduceOptions], dict[str, Any]]] = {
    "ch8-pole": ch8_pole,
}


def main(argv: list[str] | None = None) -> None:
    """Run some parts of the protocol into its cache: ``--only sac`` and so on."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else "")
    parser.add_argument("--only", nargs="+", choices=PARTS, default=list(PARTS))
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("runs/ch8-pole"))
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--reuse-sac", type=Path, default=None,
                        help="read SAC's records from an earlier run's summary JSON")
    parser.add_argument("--reuse", type=Path, default=None,
                        help="read the records of --reuse-parts from an earlier run's "
                        "summary JSON")
    parser.add_argument("--reuse-parts", nargs="+", default=[])
    args = parser.parse_args(argv)
    options = ReproduceOptions(seeds=args.seeds, first_seed=args.first_seed, out=args.out,
                               jobs=args.jobs, quick=args.quick, figures=False)
    if args.reuse_sac is not None:
        for path in reuse_sac(args.reuse_sac, args.out, args.quick):
            print(f"read SAC's record into {path}")
    if args.reuse is not None:
        for path in reuse_records(args.reuse, args.out, args.reuse_parts, args.quick):
            print(f"read a record into {path}")
    summary = run_parts(options, tuple(args.only))
    for line in summary["headline"]:
        print(line)


if __name__ == "__main__":
    main()
