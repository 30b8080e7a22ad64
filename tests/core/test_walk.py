"""Tests for :mod:`uwl.walk`: single walks, protocols, success and wall contacts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from plants.cart_pole import CartPole
from plants.social import SocialPositioning
from uwl import (
    Learner,
    Record,
    RewardTeacher,
    Step,
    UwlInputError,
    WalkProtocol,
    WalkResult,
    draw_start,
    draw_starts,
    held_top,
    run_walk,
    run_walks,
    success_rate,
)


class Scripted:
    """Stands in for a learner: plays a fixed list of controls and learns nothing."""

    def __init__(self, controls: list[list[float]]):
        self.controls = [np.array(c, dtype=np.float64) for c in controls]
        self.observed: list[float] = []

    def act(self, x: np.ndarray) -> np.ndarray:
        return self.controls[len(self.observed)]

    def observe(self, x: np.ndarray, y: np.ndarray, x_next: np.ndarray, dR: float) -> None:
        self.observed.append(dR)


# the one-peak centre is [-900, 600]; [-600, 600] has d = 300/700 = 0.43, level 7 (not top)
OFF = [-600.0, 600.0]
IN, OUT, STAY = [-300.0, 0.0], [300.0, 0.0], [0.0, 0.0]


@pytest.mark.parametrize("controls,hold,success,steps_to_top", [
    ([IN, STAY, STAY, STAY, STAY], 3, True, 1),       # rewards 1 1 1 1 1
    ([IN, STAY, STAY, STAY, STAY], 5, True, 1),       # held for the whole walk
    ([STAY, STAY, IN, STAY, STAY], 3, True, 3),       # r r 1 1 1: the last 3 at the top
    ([STAY, STAY, IN, STAY, STAY], 4, False, 3),      # r r 1 1 1: the last 4 are not
    ([IN, STAY, STAY, STAY, OUT], 1, False, 1),       # 1 1 1 1 r: left at the last step
    ([IN, OUT, IN, STAY, STAY], 3, True, 1),          # 1 r 1 1 1
    ([IN, OUT, IN, OUT, IN], 2, False, 1),            # 1 r 1 r 1
    ([STAY] * 5, 1, False, None),                     # never reaches the top
])
def test_success_iff_last_hold_rewards_at_top(social: SocialPositioning, controls: list,
                                              hold: int, success: bool,
                                              steps_to_top: int | None) -> None:
    learner = Scripted(controls)
    result = run_walk(learner, social, RewardTeacher(social.reward), np.array(OFF), 5,
                      index=4, hold=hold)
    assert result.success is success
    assert result.steps_to_top == steps_to_top
    assert result.index == 4
    assert len(learner.observed) == 5
    assert not result.hit_wall


def test_start_at_the_top_counts_zero_steps(social: SocialPositioning) -> None:
    result = run_walk(Scripted([STAY] * 3), social, RewardTeacher(social.reward),
                      np.array([-900.0, 600.0]), 3, hold=3)
    assert result.steps_to_top == 0 and result.success
    assert result.final_reward == 1.0


def test_walk_result_fields(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    start = np.array([-400.0, 700.0])
    record = Record()
    result = run_walk(learner, social, RewardTeacher(social.reward), start, 6, index=2,
                      hold=2, record=record)
    assert isinstance(result, WalkResult)
    assert [f.name for f in dataclasses.fields(WalkResult)] == [
        "index", "start", "end", "success", "steps_to_top", "final_reward", "hit_wall",
        "steps", "regret", "failed", "reached"]
    assert result.steps == 6 and not result.failed and not result.reached
    assert result.regret == pytest.approx(float(np.sum(1.0 - record.arrays()["reward"])))
    assert result.index == 2
    assert result.start == (-400.0, 700.0)
    assert isinstance(result.end, tuple) and len(result.end) == 2
    assert all(isinstance(v, float) for v in result.start + result.end)
    assert isinstance(result.success, bool) and isinstance(result.hit_wall, bool)
    assert result.final_reward == social.reward(np.array(result.end))
    assert learner.step == 6
    # the record holds one row per step, and its last state is the walk's end
    assert len(record) == 6
    arrays = record.arrays()
    assert np.array_equal(arrays["walk"], [2] * 6)
    assert np.array_equal(arrays["step"], np.arange(6))
    assert np.array_equal(arrays["x"][0], start)
    assert np.array_equal(arrays["x_next"][-1], result.end)
    assert np.array_equal(arrays["x"][1:], arrays["x_next"][:-1])
    assert arrays["reward"][-1] == result.final_reward
    js = result.to_json("_mm")
    assert list(js) == ["index", "start_mm", "end_mm", "success", "steps_to_top",
                        "final_reward", "hit_wall"]


def pushing_learner(plant: SocialPositioning, direction: list[float]) -> Learner:
    """A learner whose networks output ≈ K * direction (b2 = 5 * direction, no hidden path)."""
    learner = Learner(plant, seed=0)
    learner.networks.W2.zero_()
    learner.networks.b2.copy_(learner.networks.b2.new_tensor(direction) * 5.0)
    return learner


def test_hit_wall_when_pushed_into_it(social: SocialPositioning) -> None:
    # tanh(5) * 500 = 499.95 mm per step towards +x, +y, from the flat area at [1000, 1000]:
    # step 1 reaches [1499.95, 1499.95], step 2 is stopped by the wall
    learner = pushing_learner(social, [1.0, 1.0])
    result = run_walk(learner, social, RewardTeacher(social.reward),
                      np.array([1000.0, 1000.0]), 3, hold=1)
    assert result.hit_wall
    assert result.end == (1500.0, 1500.0)
    assert not result.success and result.final_reward == 0.0


def test_hit_wall_is_kept_after_leaving_the_wall(social: SocialPositioning) -> None:
    # [1400, 0] + [300, 0] is stopped at [1500, 0]; then back to [1200, 0] and stay there
    learner = Scripted([[300.0, 0.0], [-300.0, 0.0], STAY])
    result = run_walk(learner, social, RewardTeacher(social.reward), np.array([1400.0, 0.0]),
                      3, hold=1)
    assert result.hit_wall
    assert result.end == (1200.0, 0.0)


def test_no_wall_when_standing_still(social: SocialPositioning) -> None:
    learner = pushing_learner(social, [0.0, 0.0])
    learner.networks.W1.zero_()
    result = run_walk(learner, social, RewardTeacher(social.reward),
                      np.array([1000.0, 1000.0]), 3, hold=1)
    assert not result.hit_wall
    assert result.end == (1000.0, 1000.0)


def test_hit_wall_on_the_corridor_midline() -> None:
    plant = SocialPositioning("corridor")
    learner = pushing_learner(plant, [0.0, -1.0])
    result = run_walk(learner, plant, RewardTeacher(plant.reward), np.array([1400.0, 300.0]),
                      2, hold=1)
    assert result.hit_wall and result.end[1] == 1.0  # 1 mm short of the midline


def test_same_seed_same_walk(social: SocialPositioning, assert_same_state) -> None:
    def walk(seed: int) -> tuple[WalkResult, Learner]:
        learner = Learner(social, seed=seed)
        result = run_walk(learner, social, RewardTeacher(social.reward),
                          np.array([-400.0, 700.0]), 25, hold=5)
        return result, learner

    (ra, la), (rb, lb) = walk(9), walk(9)
    assert ra == rb
    assert_same_state(la.state_dict(), lb.state_dict())
    rc, _ = walk(10)
    assert rc.end != ra.end


def test_run_walks_protocol(social: SocialPositioning) -> None:
    protocol = WalkProtocol(walks=3, steps=4, slope_starts=2, hold=2)

    def run(seed: int) -> list[WalkResult]:
        learner = Learner(social, seed=0)
        seen: list[int] = []
        results = run_walks(learner, social, RewardTeacher(social.reward), protocol,
                            seed=seed, first_index=5, on_walk=lambda r: seen.append(r.index))
        assert seen == [5, 6, 7]
        assert learner.step == 12  # never reset between walks
        return results

    results = run(1)
    assert [r.index for r in results] == [5, 6, 7]
    for r in results[:2]:  # slope starts meet feedback
        assert 0.0 < social.reward(np.array(r.start)) < 1.0
    assert run(1) == results
    assert [r.start for r in run(2)] != [r.start for r in results]


def test_success_rate() -> None:
    def res(index: int, success: bool) -> WalkResult:
        return WalkResult(index, (0.0,), (0.0,), success, None, 0.0, False, 1, 0.0)

    results = [res(1, False), res(2, True), res(3, True), res(4, False)]
    assert success_rate(results) == 0.5
    assert success_rate(results, first=2) == pytest.approx(2 / 3)
    assert np.isnan(success_rate(results, first=10))


@pytest.mark.parametrize("kwargs,pattern", [
    ({"walks": 0}, "walks"), ({"steps": 0}, "steps"), ({"slope_starts": -1}, "slope_starts"),
    ({"steps": 5, "hold": 6}, "hold"), ({"hold": 0}, "hold"),
])
def test_protocol_checks_itself(kwargs: dict, pattern: str) -> None:
    with pytest.raises(UwlInputError, match=pattern):
        WalkProtocol(**kwargs)


def test_run_walk_rejects_hold_zero(social: SocialPositioning) -> None:
    # rewards 7/9, 1, 1: hold=0 is accepted and judged on all three (success False)
    learner = Scripted([STAY, IN, STAY])
    with pytest.raises(UwlInputError, match="hold"):
        run_walk(learner, social, RewardTeacher(social.reward), np.array(OFF), 3, hold=0)


@pytest.mark.parametrize("rewards,hold,failed,success", [
    ([0.5, 1.0, 1.0], 2, False, True),
    ([0.5, 1.0, 1.0], 3, False, False),
    ([1.0, 1.0], 3, False, False),       # shorter than the hold
    ([1.0, 1.0, 1.0], 2, True, False),   # a fall is never a success
    ([1.0, 0.9, 1.0], 2, False, False),
])
def test_held_top_by_hand(rewards: list[float], hold: int, failed: bool, success: bool) -> None:
    assert held_top(rewards, 1.0, hold, failed) is success
    assert held_top(np.array(rewards), 1.0, hold, failed) is success


def test_draw_starts_slope_first(social: SocialPositioning) -> None:
    starts = draw_starts(social, 6, 2, seed=5)
    assert all(0.0 < social.reward(s) < 1.0 for s in starts[:2])
    rng = np.random.default_rng(5)
    assert all(np.array_equal(draw_start(social, rng, i, 2), s) for i, s in enumerate(starts))
    assert not np.array_equal(draw_starts(social, 6, 2, seed=6)[0], starts[0])


def test_a_fall_ends_the_walk() -> None:
    plant = CartPole(3)
    # no force from a tilted pole: it falls well within 200 steps
    walk = run_walk(Scripted([[0.0]] * 200), plant, RewardTeacher(plant.reward),
                    np.array([0.1, 0.0, 0.0]), 200, hold=5)
    assert walk.failed and not walk.success and walk.steps < 200
    assert plant.failed(np.array(walk.end))


def test_on_step_sees_every_step_and_may_end_the_walk(social: SocialPositioning) -> None:
    seen: list[Step] = []

    def watch(step: Step) -> bool:
        seen.append(step)
        return step.reward >= 1.0

    learner = Scripted([STAY, IN, STAY, STAY])
    walk = run_walk(learner, social, RewardTeacher(social.reward), np.array(OFF), 4, hold=1,
                    on_step=watch)
    assert [s.t for s in seen] == [0, 1] and walk.steps == 2 and walk.success
    assert np.array_equal(seen[1].x, seen[0].x_next) and seen[1].y.tolist() == IN


def test_goal_stop_stands_still_at_the_top(social: SocialPositioning) -> None:
    learner = Scripted([IN, OUT, OUT])
    walk = run_walk(learner, social, RewardTeacher(social.reward), np.array(OFF), 3, hold=2,
                    goal_stop=True)
    assert len(learner.observed) == 1 and walk.success and walk.steps == 3
    assert walk.end == (-900.0, 600.0)


def test_run_walks_stops_when_told(social: SocialPositioning) -> None:
    protocol = WalkProtocol(walks=5, steps=2, slope_starts=0, hold=1)
    results = run_walks(Scripted([STAY] * 10), social, RewardTeacher(social.reward), protocol,
                        stop=lambda done: len(done) == 3)
    assert [r.index for r in results] == [1, 2, 3]


def test_a_record_needs_step_measurements(social: SocialPositioning) -> None:
    with pytest.raises(UwlInputError, match="StepMeasurement"):
        run_walk(Scripted([STAY]), social, RewardTeacher(social.reward), np.array(OFF), 1,
                 hold=1, record=Record())


def test_a_plant_that_succeeds_ends_the_walk_as_a_success() -> None:
    from plants.social import SocialPositioning

    class Flag(SocialPositioning):
        """The social plant whose episode ends once the robot is within 300 mm of it."""

        def succeeded(self, x: np.ndarray) -> bool:
            return bool(np.linalg.norm(x - np.array([0.0, 800.0])) < 300.0)

    plant = Flag("one-peak")

    class Towards:
        def act(self, x: np.ndarray) -> np.ndarray:
            return np.clip(np.array([0.0, 800.0]) - x, -50.0, 50.0)

        def observe(self, x: object, y: object, x_next: object, dR: float) -> None:
            return None

    result = run_walk(Towards(), plant, RewardTeacher(plant.reward),
                      np.array([0.0, 0.0]), steps=100, hold=20)
    # 500 mm at 50 mm a step: 11 steps to come within 300 mm, then the walk ends
    assert result.reached and result.success and result.steps == 11
    assert not result.failed
