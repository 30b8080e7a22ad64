"""Tests for :mod:`uwl.selection`: the advantage rule, dither, and their configuration."""

from __future__ import annotations

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import Learner, LearnerConfig, RewardTeacher, TrainingMemory, UwlInputError
from uwl.models.linear import LinearPlant
from uwl.selection import ContinuousSelection

CELL = (0,)


def memory() -> TrainingMemory:
    return TrainingMemory([-1.0], [1.0], 1, 1, control_limit=[2.0])


def rule(**kwargs: object) -> ContinuousSelection:
    return ContinuousSelection(LearnerConfig(selection="advantage", **kwargs),  # type: ignore[arg-type]
                               [2.0], seed=0)


def test_advantage_rule_by_hand() -> None:
    mem, sel = memory(), rule()  # rate 0.2, share 0.3
    # a cell's first move only sets its baseline: b = 0.1
    assert sel.select(mem, 0, np.array([1.0]), 0.1, CELL) == []
    assert sel.baselines[CELL] == pytest.approx(0.1)
    # ΔR = 0.3 beats b = 0.1: an empty cell takes the move whole, gain A = 0.2;
    # then b = 0.1 + 0.2 (0.3 - 0.1) = 0.14
    (up,) = sel.select(mem, 1, np.array([1.5]), 0.3, CELL)
    assert up.rule == "advantage" and up.new_target == (1.5,) and up.gain == pytest.approx(0.2)
    assert sel.baselines[CELL] == pytest.approx(0.14)
    # ΔR = 0.2 beats 0.14: the target moves 0.3 of the way, 1.5 + 0.3 (-0.5 - 1.5) = 0.9,
    # gain 0.06; b = 0.14 + 0.2 (0.06) = 0.152
    (up,) = sel.select(mem, 2, np.array([-0.5]), 0.2, CELL)
    assert up.new_target == pytest.approx((0.9,)) and up.gain == pytest.approx(0.06)
    assert sel.baselines[CELL] == pytest.approx(0.152)
    # ΔR = -0.1 does not beat 0.152: nothing is written, b = 0.152 - 0.2 (0.252) = 0.1016
    assert sel.select(mem, 3, np.array([2.0]), -0.1, CELL) == []
    assert mem.target(CELL) == pytest.approx([0.9])
    assert sel.baselines[CELL] == pytest.approx(0.1016)


def test_ceiling_keeps_targets_off_the_tanh_asymptote() -> None:
    # K = 2, ceiling 0.8: targets within ±1.6
    mem, sel = memory(), rule(advantage_ceiling=0.8)
    sel.select(mem, 0, np.array([2.0]), 0.0, CELL)  # b = 0
    (up,) = sel.select(mem, 1, np.array([2.0]), 0.5, CELL)  # taken whole, then clipped
    assert up.new_target == pytest.approx((1.6,)) and up.gain == pytest.approx(0.5)
    # b = 0.1; ΔR 0.3 beats it: 1.6 + 0.3 (-2 - 1.6) = 0.52, inside the ceiling
    (up,) = sel.select(mem, 2, np.array([-2.0]), 0.3, CELL)
    assert up.new_target == pytest.approx((0.52,))


def test_ascent_undo_moves_the_target_away_from_a_dithered_move_that_fell_short() -> None:
    mem, sel = memory(), rule(advantage_undo=True, dither=0.5)
    sel.select(mem, 0, np.array([0.0]), 0.2, CELL)  # b = 0.2
    sel.select(mem, 1, np.array([1.0]), 0.4, CELL)  # target 1.0; b = 0.24
    # a move that was not dithered and fell short changes nothing: no ascent is known
    sel.dithered = None
    assert sel.select(mem, 2, np.array([0.9]), 0.0, CELL) == []  # b = 0.192
    # the networks said 0.8, the dither made it 1.4, ΔR 0.1 < b: the ascent is from 1.4
    # towards 0.8, the target moves 0.3 of that: 1.0 + 0.3 (0.8 - 1.4) = 0.82
    moved = np.array([1.4])
    sel.dithered = (np.array([0.8]), moved)
    (up,) = sel.select(mem, 3, moved, 0.1, CELL)
    assert up.new_target == pytest.approx((0.82,)) and up.gain == pytest.approx(0.1 - 0.192)
    # without advantage_undo the same step writes nothing
    mem2, plain = memory(), rule(dither=0.5)
    plain.select(mem2, 0, np.array([0.0]), 0.2, CELL)
    plain.select(mem2, 1, np.array([1.0]), 0.4, CELL)
    plain.dithered = (np.array([0.8]), moved)
    assert plain.select(mem2, 3, moved, 0.1, CELL) == []


def test_dither_remembers_the_output_it_moved() -> None:
    sel = rule(dither=0.5)
    y = np.array([0.3])
    moved = sel.dither(y)
    assert sel.dithered is not None
    assert np.array_equal(sel.dithered[0], y) and np.array_equal(sel.dithered[1], moved)
    assert rule().dither(y) is y and rule().dithered is None


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-2, 2), st.floats(-1, 1)), min_size=1, max_size=20),
       st.floats(0.05, 1.0), st.floats(0.05, 1.0))
def test_targets_stay_between_the_moves(moves: list[tuple[float, float]], rate: float,
                                        share: float) -> None:
    # every target is a convex blend of moves made, every gain is positive
    mem, sel = memory(), rule(advantage_rate=rate, advantage_share=share)
    for k, (y, d) in enumerate(moves):
        for up in sel.select(mem, k, np.array([y]), d, CELL):
            assert up.gain > 0
    ys = [y for y, _ in moves]
    target = mem.target(CELL)
    if target is not None:
        assert min(ys) - 1e-12 <= target[0] <= max(ys) + 1e-12


def test_dither_is_seeded_clipped_and_waits_for_a_fall() -> None:
    y = np.array([1.9])
    a, b = rule(dither=0.5), rule(dither=0.5)
    draws = [a.dither(y) for _ in range(50)]
    assert all(np.array_equal(d, b.dither(y)) for d in draws)  # same seed, same moves
    assert all(-2.0 <= d[0] <= 2.0 for d in draws) and len({d[0] for d in draws}) > 10
    assert rule().dither(y) is y  # dither 0: the move itself
    falling = rule(dither=0.5, dither_when="falling")
    assert falling.dither(y) is y
    falling.feedback(-0.01)
    assert falling.dither(y)[0] != y[0]
    falling.feedback(0.0)
    assert falling.dither(y) is y


@pytest.mark.parametrize("kwargs", [{"selection": "greedy"}, {"dither_when": "never"},
                                    {"advantage_rate": 0.0}, {"advantage_share": 1.5},
                                    {"advantage_ceiling": 0.0}, {"advantage_ceiling": 1.2},
                                    {"dither": -0.1}, {"dither": float("nan")},
                                    {"selection": "advantage", "binary_feedback": True}])
def test_config_refuses_bad_selection(kwargs: dict[str, object]) -> None:
    with pytest.raises(UwlInputError):
        LearnerConfig(**kwargs)  # type: ignore[arg-type]


def test_the_cache_key_leaves_out_the_defaults() -> None:
    assert "selection" not in LearnerConfig().cache_key()
    cfg = LearnerConfig(selection="advantage", dither=0.1)
    data = cfg.cache_key()
    assert data["selection"] == "advantage" and data["dither"] == 0.1
    assert "advantage_rate" not in data
    assert LearnerConfig.from_dict(data) == cfg


def double_integrator() -> LinearPlant:
    # position and velocity with a continuous reward, so every step gives graded ΔR
    sys = control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.eye(2), np.zeros((2, 1)))
    return LinearPlant(sys, 0.1, [-1.0, -1.0], [1.0, 1.0], [2.0])


def drive(learner: Learner, plant: LinearPlant, x: np.ndarray, steps: int
          ) -> tuple[list[np.ndarray], np.ndarray]:
    teacher = RewardTeacher(plant.reward)
    moves = []
    for _ in range(steps):
        y = learner.act(x)
        x_next, _ = plant.step(x, y)
        learner.observe(x, y, x_next, teacher.feedback(x, x_next))
        moves.append(y)
        x = x_next
    return moves, x


def test_learner_with_the_advantage_rule_writes_only_its_rule() -> None:
    plant = double_integrator()
    learner = Learner(plant, LearnerConfig(selection="advantage", dither=0.2), seed=3,
                      resolution=6)
    drive(learner, plant, np.array([0.5, 0.0]), 200)
    rules = {u.rule for u in learner.memory.updates}
    assert rules == {"advantage"}
    assert learner.selection is not None and len(learner.selection.baselines) > 0
    assert Learner(plant).selection is None  # the thesis's rules: no such object


def test_a_saved_learner_continues_as_one_that_never_stopped(tmp_path) -> None:
    plant = double_integrator()
    cfg = LearnerConfig(selection="advantage", dither=0.3, dither_when="falling")
    steady, stopped = (Learner(plant, cfg, seed=5, resolution=6) for _ in range(2))
    _, xa = drive(steady, plant, np.array([0.5, 0.0]), 80)
    _, xb = drive(stopped, plant, np.array([0.5, 0.0]), 80)
    stopped.save(tmp_path / "learner.npz")
    resumed = Learner.load(tmp_path / "learner.npz", plant)
    assert len(resumed.memory) > 0 and resumed.selection is not None
    assert resumed.selection.baselines == stopped.selection.baselines  # type: ignore[union-attr]
    ya, _ = drive(steady, plant, xa, 40)
    yb, _ = drive(resumed, plant, xb, 40)
    assert all(np.array_equal(a, b) for a, b in zip(ya, yb, strict=True))
