"""Evidence per cell and penalties heard on one move (uwl.credit), hand-worked and as rules."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import Learner, UwlInputError
from uwl.config import LearnerConfig
from uwl.credit import evidence_step, penalised
from uwl.memory import TrainingMemory


def small_memory() -> TrainingMemory:
    """A 10 x 10 grid over [0, 100]^2: cells are 10 wide, two control axes."""
    return TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2)


def test_evidence_step_by_hand() -> None:
    # W = 2, s = 0.5: rate 0.5 / 2.5 = 0.2, W' = 2.5; with the cap 2.2, W' = 2.2
    assert evidence_step(2.0, 0.5, 5.0) == pytest.approx((0.2, 2.5))
    assert evidence_step(2.0, 0.5, 2.2) == pytest.approx((0.2, 2.2))
    assert evidence_step(0.0, 0.3, 5.0) == pytest.approx((1.0, 0.3))  # a new cell: all


@pytest.mark.parametrize("args", [(-1.0, 0.5, 5.0), (0.0, 0.0, 5.0), (0.0, 1.5, 5.0),
                                  (0.0, 0.5, 0.0), (float("nan"), 0.5, 5.0)])
def test_evidence_step_refuses_bad_values(args: tuple[float, float, float]) -> None:
    with pytest.raises(UwlInputError):
        evidence_step(*args)


def test_one_wrong_click_moves_an_agreed_target_a_quarter_of_the_way() -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])
    for k in range(3):  # three clicks for the same move: W = 3
        mem.binary_reward(k, x, np.array([4.0, -2.0]), evidence=5.0)
    assert mem.evidence((1, 3)) == 3.0
    # a fourth, for the opposite move: (4, -2) + 1/4 ((-4, 2) - (4, -2)) = (2, -1)
    up = mem.binary_penalty(3, x, np.array([-4.0, 2.0]), evidence=5.0)
    assert (up.rule, up.old_target, up.new_target) == ("6-4", (4.0, -2.0), (2.0, -1.0))
    assert mem.evidence((1, 3)) == 4.0
    # without evidence the latest click wins (6-4 as written)
    plain = small_memory()
    plain.binary_reward(0, x, np.array([4.0, -2.0]))
    assert plain.binary_penalty(1, x, np.array([-4.0, 2.0])).new_target == (-4.0, 2.0)


def test_the_cap_keeps_the_newest_click_a_share() -> None:
    mem = small_memory()
    x = np.array([55.0, 5.0])
    for k in range(20):
        mem.binary_reward(k, x, np.array([1.0, 1.0]), evidence=2.0)
    assert mem.evidence((5, 0)) == 2.0
    # W = 2 (capped): the next click moves it 1/3 of the way, (1, 1) + ((4, 1) - (1, 1)) / 3
    up = mem.binary_reward(20, x, np.array([4.0, 1.0]), evidence=2.0)
    assert up.new_target == pytest.approx((2.0, 1.0))


def test_a_refused_click_changes_nothing() -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])
    mem.binary_reward(0, x, np.array([4.0, -2.0]), evidence=5.0)
    with pytest.raises(UwlInputError):
        mem.binary_reward(1, x, np.array([np.nan, 0.0]), evidence=5.0)
    with pytest.raises(UwlInputError):
        mem.binary_reward(1, x, np.array([1.0, 0.0]), share=0.0, evidence=5.0)
    assert mem.evidence((1, 3)) == 1.0
    assert tuple(mem.target((1, 3))) == (4.0, -2.0)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(0.01, 1.0)),
                min_size=1, max_size=12))
def test_below_the_cap_the_target_is_the_credit_weighted_mean(
        clicks: list[tuple[float, float, float]]) -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])
    for k, (a, b, s) in enumerate(clicks):
        mem.binary_reward(k, x, np.array([a, b]), share=s, evidence=1e9)
    ys = np.array([[a, b] for a, b, _ in clicks])
    ws = np.array([s for _, _, s in clicks])
    assert mem.target((1, 3)) == pytest.approx(ws @ ys / ws.sum(), abs=1e-9)
    assert mem.evidence((1, 3)) == pytest.approx(ws.sum())
    # and it stays inside the box of the clicked moves, whatever the cap
    capped = small_memory()
    for k, (a, b, s) in enumerate(clicks):
        capped.binary_reward(k, x, np.array([a, b]), share=s, evidence=0.5)
    t = capped.target((1, 3))
    assert np.all(t >= ys.min(axis=0) - 1e-9) and np.all(t <= ys.max(axis=0) + 1e-9)
    assert capped.evidence((1, 3)) <= 0.5


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.01, 1.0), min_size=1, max_size=5))
def test_penalties_go_to_the_window_the_heard_move_or_nowhere(shares: list[float]) -> None:
    credited = [(s, f"move {i}") for i, s in enumerate(shares)]
    heard = credited[-1][1]
    assert penalised(credited, heard, "window") == credited
    assert penalised(credited, heard, "heard") == [(1.0, heard)]
    assert penalised(credited, heard, "none") == []


def test_the_round_trip_keeps_each_cells_credit() -> None:
    mem = small_memory()
    mem.binary_reward(0, np.array([12.0, 37.0]), np.array([4.0, -2.0]), share=0.5,
                      evidence=5.0)
    copy = small_memory()
    copy.load_arrays(mem.to_arrays())
    assert copy.evidence((1, 3)) == 0.5
    older = {k: v for k, v in mem.to_arrays().items() if k != "evidence"}
    copy.load_arrays(older)  # a checkpoint from before evidence weighs no clicks
    assert copy.evidence((1, 3)) == 0.0


def test_config_checks_and_leaves_the_defaults_out() -> None:
    assert "click_evidence" not in LearnerConfig().cache_key()
    assert "penalty_credit" not in LearnerConfig().cache_key()
    cfg = LearnerConfig(binary_feedback=True, click_evidence=5.0, penalty_credit="heard")
    assert LearnerConfig.from_dict(cfg.to_dict()) == cfg
    with pytest.raises(UwlInputError, match="click_evidence"):
        LearnerConfig(click_evidence=-1.0)
    with pytest.raises(UwlInputError, match="penalty_credit"):
        LearnerConfig(penalty_credit="late")  # type: ignore[arg-type]


def test_for_people_weighs_clicks_and_leaves_the_thesis_rule_the_default() -> None:
    cfg = LearnerConfig.for_people((0.5, 1.0, 1.0, 0.5))
    assert (cfg.binary_feedback, cfg.credit_weights, cfg.click_evidence,
            cfg.penalty_credit, cfg.exploration, cfg.penalty_erosion, cfg.penalty_doubt,
            cfg.credit_salience) == \
        (True, (0.5, 1.0, 1.0, 0.5), 5.0, "none", 0.15, 1.0, True, 1.0)
    plain = LearnerConfig(binary_feedback=True)
    assert (plain.click_evidence, plain.penalty_credit) == (0.0, "window")
    assert LearnerConfig.faithful().click_evidence == 0.0


def test_erosion_takes_credit_and_leaves_the_target() -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])
    for k in range(3):  # W = 3
        mem.binary_reward(k, x, np.array([4.0, -2.0]), evidence=5.0)
    assert mem.erode((1, 3), 1.5) == 1.5
    assert mem.target((1, 3)).tolist() == [4.0, -2.0]
    # W = 1.5: the next click moves the target 1 / 2.5 of the way, (4, -2) + 0.4 (-5, 5)
    up = mem.binary_reward(3, x, np.array([-1.0, 3.0]), evidence=5.0)
    assert up.new_target == pytest.approx((2.0, 0.0))
    assert mem.erode((1, 3), 10.0) == 0.0  # never below 0
    assert mem.erode((9, 9), 1.0) == 0.0  # a cell that holds nothing
    for bad in (-1.0, float("nan"), True):
        with pytest.raises(UwlInputError, match="erode"):
            mem.erode((1, 3), bad)  # type: ignore[arg-type]


def test_a_penalty_erodes_the_credited_cells_without_teaching_them() -> None:
    from movers import Mover

    from uwl import Learner

    cfg = LearnerConfig(binary_feedback=True, click_evidence=5.0, penalty_credit="none",
                        penalty_erosion=0.25, credit_weights=(0.5, 1.0))
    learner = Learner(Mover(), cfg, seed=0)
    # cells of 50: a, b, c in cells 30, 32 and 34 of the first axis
    a, b, c = np.array([0.0, 0.0]), np.array([100.0, 0.0]), np.array([200.0, 0.0])
    y1, y2 = np.array([100.0, 0.0]), np.array([100.0, 0.0])
    learner.observe(a, y1, b, 0.0)
    # a reward heard on b -> c: share 0.5 for it (delay 0) and 1 for a -> b (delay 1)
    learner.observe(b, y2, c, 1.0)
    cell_a, cell_b = learner.memory.cell(a), learner.memory.cell(b)
    assert (learner.memory.evidence(cell_a), learner.memory.evidence(cell_b)) == (1.0, 0.5)
    m = learner.observe(c, -y2, b, -1.0)  # a penalty on c -> b: 0.5 for it, 1 for b -> c
    assert m.updates == ()  # penalties teach no target
    assert learner.memory.evidence(cell_b) == 0.25  # 0.5 - 1 x 0.25
    assert learner.memory.evidence(cell_a) == 1.0  # not credited: unchanged
    assert learner.memory.target(cell_b).tolist() == [100.0, 0.0]
    with pytest.raises(UwlInputError, match="penalty_erosion"):
        LearnerConfig(penalty_erosion=-1.0)
    assert "penalty_erosion" not in LearnerConfig().cache_key()


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from([-1.0, 0.0, 1.0]), st.floats(-200, 200)),
                min_size=1, max_size=20), st.floats(0.0, 3.0))
def test_penalties_never_change_targets_and_credit_stays_in_range(
        clicks: list[tuple[float, float]], erosion: float) -> None:
    from movers import Mover

    from uwl import Learner

    cfg = LearnerConfig(binary_feedback=True, click_evidence=5.0, penalty_credit="none",
                        penalty_erosion=erosion, credit_weights=(1.0, 1.0))
    learner = Learner(Mover(), cfg, seed=0)
    x = np.zeros(2)
    for d, dx in clicks:
        y = np.array([dx, 0.0])
        cells = [tuple(int(v) for v in c) for c in learner.memory.cells()]
        before = {c: learner.memory.target(c).tolist() for c in cells}
        learner.observe(x, y, x + y, d)
        if d < 0:  # a penalty changes no target
            assert {c: learner.memory.target(c).tolist() for c in before} == before
        x = x + y
    for c in learner.memory.cells():
        assert 0.0 <= learner.memory.evidence(tuple(int(v) for v in c)) <= 5.0


def doubting(inverse: bool = True) -> Learner:
    from movers import Mover

    cfg = LearnerConfig(binary_feedback=True, click_evidence=5.0, penalty_credit="none",
                        penalty_erosion=1.0, penalty_doubt=True, credit_weights=(0.5, 1.0))
    return Learner(Mover(inverse), cfg, seed=0)


def test_a_penalty_that_spends_a_cells_credit_makes_it_keep_the_state() -> None:
    learner = doubting()
    a, b, c = np.array([0.0, 0.0]), np.array([100.0, 0.0]), np.array([200.0, 0.0])
    y = np.array([100.0, 0.0])
    learner.observe(a, y, b, 0.0)
    learner.observe(b, y, c, 1.0)  # W: 1 for a's cell (delay 1), 0.5 for b's (delay 0)
    cell_a, cell_b = learner.memory.cell(a), learner.memory.cell(b)
    # a penalty on c -> b: b -> c gets share 1, so b's 0.5 goes; c -> b's cell holds nothing
    m = learner.observe(c, -y, b, -1.0)
    assert [(u.rule, u.cell, u.new_target, u.gain) for u in m.updates] == [
        ("doubt", cell_b, (0.0, 0.0), 0.0)]  # h(x, 0) = 0 on the Mover
    assert learner.memory.evidence(cell_b) == 0.0
    assert learner.memory.target(cell_a).tolist() == [100.0, 0.0]  # not credited
    # with no credit left, the next rewarding click sets b's target outright
    up = np.array([0.0, 60.0])
    learner.observe(b, up, b + up, 1.0)
    assert learner.memory.target(cell_b).tolist() == [0.0, 60.0]


def test_without_h_doubt_is_refused_by_name() -> None:
    # doubt keeps the state by h(x, 0): asked for on a plant without h, it is refused
    with pytest.raises(UwlInputError, match=r"doubt \(penalty_doubt=True\).*inverse model h"):
        doubting(inverse=False)


def test_doubt_writes_only_a_spent_cell() -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])
    assert mem.doubt(0, (1, 3), np.zeros(2)) is None  # holds nothing
    mem.binary_reward(0, x, np.array([4.0, -2.0]), evidence=5.0)
    assert mem.doubt(1, (1, 3), np.zeros(2)) is None  # W = 1 left
    assert mem.erode((1, 3), 1.0) == 0.0
    up = mem.doubt(2, (1, 3), np.array([1.0, 1.0]))
    assert up is not None and (up.rule, up.old_target, up.new_target) == (
        "doubt", (4.0, -2.0), (1.0, 1.0))
    assert mem.gain((1, 3)) == 0.0 and mem.evidence((1, 3)) == 0.0


def test_doubt_needs_erosion_and_evidence() -> None:
    for bad in ({"penalty_erosion": 0.0, "click_evidence": 5.0},
                {"penalty_erosion": 1.0, "click_evidence": 0.0}):
        with pytest.raises(UwlInputError, match="penalty_doubt needs"):
            LearnerConfig(penalty_doubt=True, **bad)  # type: ignore[arg-type]
    assert "penalty_doubt" not in LearnerConfig().cache_key()
