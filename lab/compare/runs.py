"""The runs behind ``uwl compare``: every method on the same start points and seeds.

For a preference and a seed, the start of walk ``k`` is drawn by :func:`uwl.walk.draw_starts`
(the seed's generator; the first ``slope_starts`` walks on the reward slope, the rest
anywhere in the allowed region), and every method's walk ``k`` starts there: uwl's learner,
linear reward-inaction, TAMER, COACH and the oracle through :func:`uwl.walk.run_walks`, SAC
and PPO through :class:`~uwl.envs.plant_env.PlantEnv`'s ``starts``. TAMER and COACH, which
learn from a person's signal, are told here what uwl is told, ΔR on every step (both take
a graded signal); ``docs/teachers.md`` runs them on clicks from simulated people.

Every walk has the same length and the same success rule (:func:`uwl.walk.held_top`: the
top reward step held for the last ``hold`` steps), and its regret is
``sum_k (r_max - r(x[k+1]))`` over its steps. Each
finished run is cached as JSON, one file per (method, seed), so that a table or a document
can be rebuilt without rerunning, and a long run can be done in another process.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from lab.reproduce.common import LabBudget
from plants.preference import load_preference
from plants.social import SocialPositioning
from uwl.analysis.competence import Walk, competence_established
from uwl.checkpoint import atomic_write_bytes
from uwl.checks import FloatArray
from uwl.controller import Controller
from uwl.errors import UwlInputError
from uwl.plant import Plant
from uwl.teacher import RewardTeacher
from uwl.walk import WalkProtocol, WalkResult, draw_starts, run_walks

METHODS = ("uwl-AR", "lri", "tamer", "coach", "sac", "ppo", "oracle")
"""The methods every comparison reports, by their keys in ``comparison.json``."""
TUNED = ("sac-tuned", "ppo-tuned")
"""SB3 with the tuned set of :data:`SB3_SETTINGS`, reported beside the defaults."""
ALL_METHODS = METHODS + TUNED
SB3_SETTINGS: dict[str, dict[str, Any]] = {
    "sac": {"algorithm": "sac", "reward": "delta", "hyperparameters": {}},
    "ppo": {"algorithm": "ppo", "reward": "delta", "hyperparameters": {}},
    "sac-tuned": {"algorithm": "sac", "reward": "level",
                  "hyperparameters": {"gamma": 0.95, "learning_rate": 1e-3}},
    "ppo-tuned": {"algorithm": "ppo", "reward": "level",
                  "hyperparameters": {"gamma": 0.95, "learning_rate": 1e-3, "n_steps": 400,
                                      "batch_size": 100}},
}
"""SB3 runs: SB3's defaults on ΔR (what uwl sees), and one tuned set on the reward level.

Tuned: the level r instead of ΔR, because ΔR pays nothing for holding the goal and the
level pays every step held; ``gamma = 0.95`` (a horizon of about 20 steps, since the goal
is at most about 7 steps away at the control limit); ``learning_rate = 1e-3`` for a 2-D
problem; for PPO a rollout of one walk (400 steps) instead of 2048, so that it updates
every walk rather than every five.
"""


PPO_ROLLOUT = 2048
"""SB3's default rollout for PPO (``n_steps``)."""


@dataclass(frozen=True)
class Budget(LabBudget):
    """How long each method may learn, and the walk every method is measured on.

    The walk protocol's ``walks`` are uwl's and the oracle's; ``steps``, ``hold`` and
    ``slope_starts`` hold for every method (5.4.1).
    """

    walks: int = 50
    """Walks for uwl and the oracle: 40 for the regret, 10 more to see competence."""
    lri_walks: int = 2000
    """Most walks for linear reward-inaction (Ch. 4's 2000); it stops at competence."""
    sb3_steps: int = 100_000
    """Most environment steps for SAC and PPO; they stop at competence."""
    regret_walks: int = 40
    """Regret is summed over the first ``regret_walks`` walks."""

    reported: ClassVar[tuple[tuple[str, str], ...]] = (
        ("steps", "steps"), ("hold", "hold"), ("slope_starts", "slope_starts"),
        ("uwl_walks", "walks"), ("lri_walks", "lri_walks"), ("sb3_steps", "sb3_steps"),
        ("regret_walks", "regret_walks"))

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("lri_walks", "sb3_steps", "regret_walks"):
            if getattr(self, name) < 1:
                raise UwlInputError(f"{name} must be at least 1, got {getattr(self, name)}")

    def walks_for(self, method: str) -> int:
        """The most walks ``method`` may take.

        Parameters
        ----------
        method
            A key of :data:`ALL_METHODS`.

        Returns
        -------
        int
            Its walks; for SAC and PPO, the walks its step budget covers.
        """
        if method == "lri":
            return self.lri_walks
        if method in SB3_SETTINGS:
            return -(-self.sb3_steps // self.steps)
        return self.walks

    def protocol_for(self, method: str) -> WalkProtocol:
        """The walk protocol that ``method``'s walks follow: :meth:`walks_for` walks of the
        length, hold and slope starts every method shares.

        Parameters
        ----------
        method
            Which method, by its key in ``comparison.json``.

        Returns
        -------
        WalkProtocol
            For :func:`uwl.walk.run_walks`.
        """
        return WalkProtocol(walks=self.walks_for(method), steps=self.steps,
                            slope_starts=self.slope_starts, hold=self.hold)


FULL = Budget()
"""The budget of the published comparison."""
QUICK = Budget(steps=20, hold=5, walks=12, lri_walks=12, sb3_steps=200, regret_walks=5)
"""A tiny budget that checks the harness end to end; its numbers mean nothing."""


@dataclass
class MethodRun:
    """One method's run on one preference and seed."""

    method: str
    preference: str
    seed: int
    settings: dict[str, Any]
    """What the run depends on (budget, hyperparameters); a cached run is reused only when
    they match."""
    walks: list[Walk] = field(default_factory=list)
    env_steps: int = 0
    """Environment steps taken."""
    wall_s: float = 0.0
    """Seconds spent learning and acting, the plant's steps included."""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def compute_s_per_step(self) -> float:
        """Seconds per environment step."""
        return self.wall_s / max(self.env_steps, 1)

    def to_json(self) -> dict[str, Any]:
        """The run as JSON values; the walks as three parallel lists."""
        return {"method": self.method, "preference": self.preference, "seed": self.seed,
                "settings": self.settings, "env_steps": self.env_steps,
                "wall_s": round(self.wall_s, 4),
                "compute_s_per_step": self.compute_s_per_step,
                "walk_steps": [w.steps for w in self.walks],
                "walk_success": [w.success for w in self.walks],
                "walk_regret": [w.regret for w in self.walks],
                "extra": self.extra}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> MethodRun:
        """The run that :meth:`to_json` wrote."""
        walks = [Walk(int(s), bool(ok), float(r)) for s, ok, r in
                 zip(data["walk_steps"], data["walk_success"], data["walk_regret"], strict=True)]
        return cls(data["method"], data["preference"], int(data["seed"]), data["settings"],
                   walks, int(data["env_steps"]), float(data["wall_s"]), data.get("extra", {}))


def run_path(folder: Path, method: str, seed: int) -> Path:
    """Where the run of ``method`` with ``seed`` is cached under ``folder``."""
    return folder / "runs" / f"{method}-s{seed}.json"


def settings_for(method: str, budget: Budget) -> dict[str, Any]:
    """What a run of ``method`` depends on."""
    if method not in ALL_METHODS:
        raise UwlInputError(f"unknown method {method!r}; expected one of "
                            f"{', '.join(ALL_METHODS)}")
    s: dict[str, Any] = {"steps": budget.steps, "hold": budget.hold,
                         "slope_starts": budget.slope_starts,
                         "max_walks": budget.walks_for(method)}
    if method in SB3_SETTINGS:
        sb3 = SB3_SETTINGS[method]
        hp = dict(sb3["hyperparameters"])
        if sb3["algorithm"] == "ppo" and budget.sb3_steps < PPO_ROLLOUT:
            # a tiny budget (--quick) would still run PPO's whole first rollout
            hp.setdefault("n_steps", budget.sb3_steps // 2)
            hp["n_steps"] = min(hp["n_steps"], budget.sb3_steps // 2)
            hp["batch_size"] = hp["n_steps"] // 2
        s.update(sb3, hyperparameters=hp, sb3_steps=budget.sb3_steps)
    return s



def as_walks(results: list[WalkResult]) -> list[Walk]:
    """The walks as the comparison counts them: steps, success and regret.

    Parameters
    ----------
    results
        The walks of a run.

    Returns
    -------
    list of Walk
        One per walk, in order.
    """
    return [Walk(r.steps, r.success, r.regret) for r in results]


# -- one run per method -----------------------------------------------------------------------
def _plant(preference: str) -> SocialPositioning:
    return SocialPositioning(load_preference(preference))


def run_method(method: str, preference: str, seed: int, budget: Budget = FULL,
               show_progress: bool | None = None, deadline: float | None = None
               ) -> MethodRun:
    """Run ``method`` on ``preference`` with ``seed`` under ``budget``.

    ``deadline`` (a ``time.time()`` value) cuts an SB3 run short when the machine has no
    more time for it; the run then records ``extra["stopped_at_deadline"]`` and the steps
    it took, and a never-competent run counts at those steps, not at the budget.
    """
    settings = settings_for(method, budget)
    plant = _plant(preference)
    name = plant.preference.name
    run = MethodRun(method, name, int(seed), settings)
    if method in SB3_SETTINGS:
        starts = draw_starts(plant, budget.walks_for(method), budget.slope_starts, seed)
        return _run_sb3(run, plant, starts, budget, show_progress, deadline)
    teacher = RewardTeacher(plant.reward)
    learner: Controller
    goal_stop = False
    if method == "uwl-AR":
        from uwl.config import LearnerConfig
        from uwl.learner import Learner

        learner = Learner(plant, LearnerConfig(system="AR"), seed=seed)
    elif method == "lri":
        from uwl.baselines.lri import LinearRewardInaction

        learner = LinearRewardInaction(plant, seed=seed)
        goal_stop = True  # Ch. 4's goal detector
    elif method == "tamer":
        from uwl.baselines.tamer import Tamer

        learner = Tamer(plant, seed=seed)
    elif method == "coach":
        from uwl.baselines.coach import Coach

        learner = Coach(plant, seed=seed)
    else:
        from uwl.baselines.oracle import Oracle

        learner = Oracle(plant)

    def competent(results: list[WalkResult]) -> bool:
        # linear reward-inaction stops once competence is known and the regret's walks done
        return method == "lri" and len(results) >= budget.regret_walks and \
            competence_established([r.success for r in results])

    begin = time.perf_counter()
    results = run_walks(learner, plant, teacher, budget.protocol_for(method), seed=seed,
                        goal_stop=goal_stop, stop=competent)
    run.walks = as_walks(results)
    run.env_steps = sum(w.steps for w in run.walks)
    run.wall_s = time.perf_counter() - begin
    if method == "lri":
        from uwl.baselines.lri import LinearRewardInaction

        assert isinstance(learner, LinearRewardInaction)
        run.extra["convergence"] = learner.convergence()
    return run


def _run_sb3(run: MethodRun, plant: Plant, starts: list[FloatArray], budget: Budget,
             show_progress: bool | None, deadline: float | None = None) -> MethodRun:
    from lab.sb3 import train_sb3
    from uwl.envs import PlantEnv

    s = run.settings
    env = PlantEnv(plant, reward=s["reward"], max_steps=budget.steps, hold=budget.hold,
                   starts=starts)
    late: list[bool] = []

    def stop(episodes: list[dict[str, Any]]) -> bool:
        if deadline is not None and time.time() > deadline:
            late.append(True)
            return True
        return len(episodes) >= budget.regret_walks and competence_established(
            [e["success"] for e in episodes])

    result = train_sb3(s["algorithm"], env, budget.sb3_steps, seed=run.seed,
                       hyperparameters=s["hyperparameters"], stop_when=stop,
                       show_progress=show_progress)
    if late:
        run.extra["stopped_at_deadline"] = True
    run.walks = [Walk(int(e["steps"]), bool(e["success"]), float(e["regret"]))
                 for e in result.episodes]
    run.env_steps = result.steps
    run.wall_s = result.wall_s
    return run


def load_or_run(folder: Path, method: str, preference: str, seed: int, budget: Budget = FULL,
                show_progress: bool | None = None, deadline: float | None = None
                ) -> MethodRun:
    """The cached run under ``folder`` when its settings match, else a new run, cached."""
    path = run_path(folder, method, seed)
    settings = settings_for(method, budget)
    if path.is_file():
        cached = MethodRun.from_json(json.loads(path.read_text()))
        if cached.settings == json.loads(json.dumps(settings)):
            return cached
    run = run_method(method, preference, seed, budget, show_progress, deadline)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, (json.dumps(run.to_json()) + "\n").encode())
    return run


def main(argv: list[str] | None = None) -> int:
    """``python -m lab.compare.runs OUT PREFERENCE METHOD SEED [SEED ...]``: fill the cache
    of one method in a process of its own (a long SB3 run, say), one torch thread."""
    import argparse

    import torch

    parser = argparse.ArgumentParser(prog="python -m lab.compare.runs")
    parser.add_argument("out", type=Path)
    parser.add_argument("preference")
    parser.add_argument("method", choices=ALL_METHODS)
    parser.add_argument("seeds", type=int, nargs="+")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--deadline", default=None,
                        help="HH:MM (UTC, today): stop an SB3 run there, keeping its walks")
    args = parser.parse_args(argv)
    deadline = None
    if args.deadline:
        import datetime as dt

        hh, mm = (int(v) for v in args.deadline.split(":"))
        now = dt.datetime.now(dt.UTC)
        deadline = now.replace(hour=hh, minute=mm, second=0, microsecond=0).timestamp()
    torch.set_num_threads(1)
    budget = QUICK if args.quick else FULL
    for seed in args.seeds:
        run = load_or_run(args.out, args.method, args.preference, seed, budget,
                          deadline=deadline)
        flags = [w.success for w in run.walks]
        print(f"{args.preference} {args.method} seed {seed}: {len(run.walks)} walks, "
              f"{run.env_steps} steps, {sum(flags)} successes, "
              f"{run.compute_s_per_step * 1e3:.3f} ms/step", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
