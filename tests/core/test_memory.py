"""Tests for :mod:`uwl.memory`: the quantised grid and the data-selection rules.

Rules 8-6 and 8-7 (reward-gain checked) and 6-3, 6-4 (binary, latest wins) are checked
with hand-worked numbers and with hypothesis properties over random move sequences.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uwl import UwlInputError
from uwl.memory import UPDATE_LOG, Move, Proposal, TrainingMemory, Update
from uwl.scaling import InputScaling


def small_memory() -> TrainingMemory:
    """A 10 x 10 grid over [0, 100]^2: cells are 10 wide, two control axes."""
    return TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2)


# -- the grid -------------------------------------------------------------------------------
def test_cell_and_centre_by_hand() -> None:
    mem = small_memory()
    # width = 100 / 10 = 10; [12, 37] -> floor(1.2), floor(3.7) = (1, 3), centre [15, 35]
    assert mem.cell(np.array([12.0, 37.0])) == (1, 3)
    assert np.array_equal(mem.centre((1, 3)), [15.0, 35.0])
    # the box corners: [0, 0] -> (0, 0); [100, 100] is on the edge and belongs to (9, 9)
    assert mem.cell(np.array([0.0, 0.0])) == (0, 0)
    assert mem.cell(np.array([100.0, 100.0])) == (9, 9)
    assert np.array_equal(mem.centre((9, 9)), [95.0, 95.0])
    assert np.array_equal(mem.width, [10.0, 10.0])


def test_bad_resolution_raises() -> None:
    with pytest.raises(UwlInputError, match="resolution"):
        TrainingMemory([0.0], [1.0], 0, 1)


def test_empty_memory_reads_zero() -> None:
    mem = small_memory()
    assert len(mem) == 0
    assert mem.gain((3, 3)) == 0.0
    assert mem.target((3, 3)) is None
    centres, targets = mem.patterns()
    assert centres.shape == (0, 2) and targets.shape == (0, 2)


@st.composite
def box_and_point(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    n = draw(st.integers(1, 3))
    low = np.array(draw(st.lists(st.floats(-1e4, 1e4), min_size=n, max_size=n)))
    span = np.array(draw(st.lists(st.floats(1e-2, 1e4), min_size=n, max_size=n)))
    res = np.array(draw(st.lists(st.integers(1, 80), min_size=n, max_size=n)))
    frac = np.array(draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n)))
    high = low + span
    x = np.clip(low + frac * span, low, high)
    return low, high, res, x


@settings(max_examples=300, deadline=None)
@given(box_and_point())
def test_cell_is_the_nearest_centre(case: tuple[np.ndarray, ...]) -> None:
    low, high, res, x = case
    mem = TrainingMemory(low, high, res, 1)
    cell = mem.cell(x)
    assert all(0 <= c < r for c, r in zip(cell, res, strict=True))
    centre = mem.centre(cell)
    tol = 1e-9 * np.maximum(np.abs(high) + np.abs(low), 1.0)
    assert np.all(np.abs(x - centre) <= mem.width / 2 + tol)


# -- rule 8-6 ---------------------------------------------------------------------------------
def test_primary_rule_8_6_by_hand() -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])  # cell (1, 3)
    # Δrt starts at 0: ΔR = 0.2 > 0, so μt = y = [5, -5] and Δrt = 0.2
    up = mem.primary(0, x, np.array([5.0, -5.0]), 0.2)
    assert up == Update(0, (1, 3), "8-6", None, (5.0, -5.0), 0.2)
    # ΔR = 0.1 is not > 0.2: nothing changes
    assert mem.primary(1, x, np.array([1.0, 1.0]), 0.1) is None
    # ΔR = 0.2 is not > 0.2 either (strict inequality)
    assert mem.primary(2, np.array([18.0, 31.0]), np.array([1.0, 1.0]), 0.2) is None
    assert np.array_equal(mem.target((1, 3)), [5.0, -5.0])
    assert mem.gain((1, 3)) == 0.2
    # ΔR = 0.3 > 0.2: replaced, old target recorded
    up = mem.primary(3, x, np.array([7.0, 0.0]), 0.3)
    assert up == Update(3, (1, 3), "8-6", (5.0, -5.0), (7.0, 0.0), 0.3)
    assert mem.gain((1, 3)) == 0.3
    # a negative or zero ΔR never passes 8-6 (Δrt >= 0)
    assert mem.primary(4, np.array([50.0, 50.0]), np.array([1.0, 1.0]), 0.0) is None
    assert mem.primary(5, np.array([50.0, 50.0]), np.array([1.0, 1.0]), -0.5) is None
    assert len(mem) == 1
    assert len(mem.updates) == 2


# -- the update log ----------------------------------------------------------------------------
def test_the_update_log_keeps_the_latest_changes_only() -> None:
    mem = TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2, log=3)
    for step in range(5):  # five clicks on five cells: the log keeps steps 2, 3 and 4
        mem.binary_reward(step, np.array([10.0 * step + 1, 1.0]), np.array([1.0, 0.0]))
    assert [u.step for u in mem.updates] == [2, 3, 4] and len(mem) == 5
    copy = TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2, log=2)
    copy.load_arrays(mem.to_arrays())  # a longer saved log loads its latest changes
    assert [u.step for u in copy.updates] == [3, 4] and len(copy) == 5
    assert small_memory().updates.maxlen == UPDATE_LOG
    assert TrainingMemory([0.0], [1.0], 1, 1, log=None).updates.maxlen is None


@pytest.mark.parametrize("log", [-1, 2.5, True, "10"])
def test_a_bad_log_length_is_refused(log: object) -> None:
    with pytest.raises(UwlInputError, match="update log"):
        TrainingMemory([0.0], [1.0], 1, 1, log=log)  # type: ignore[arg-type]


# -- rule 8-7 ---------------------------------------------------------------------------------
def test_secondary_rule_8_7_by_hand() -> None:
    mem = small_memory()
    x_next = np.array([55.0, 55.0])  # cell (5, 5)
    # ΔR = -0.2: -ΔR = 0.2 > Δrt(x̂') = 0, so μt(x̂') = target, Δrt(x̂') = 0.2
    up = mem.secondary(0, x_next, np.array([-5.0, 5.0]), -0.2)
    assert up == Update(0, (5, 5), "8-7", None, (-5.0, 5.0), 0.2)
    # ΔR = -0.1: 0.1 is not > 0.2
    assert mem.secondary(1, x_next, np.array([9.0, 9.0]), -0.1) is None
    # a positive ΔR never passes 8-7
    assert mem.secondary(2, np.array([5.0, 5.0]), np.array([9.0, 9.0]), 0.3) is None
    # ΔR = -0.4: 0.4 > 0.2, replaced
    up = mem.secondary(3, x_next, np.array([-1.0, 2.0]), -0.4)
    assert up == Update(3, (5, 5), "8-7", (-5.0, 5.0), (-1.0, 2.0), 0.4)
    assert mem.gain((5, 5)) == 0.4
    assert len(mem) == 1


def test_rules_share_one_gain_per_cell() -> None:
    mem = small_memory()
    x = np.array([55.0, 55.0])
    mem.primary(0, x, np.array([1.0, 1.0]), 0.3)     # Δrt = 0.3
    # -ΔR = 0.2 is not > 0.3, so 8-7 leaves the cell alone
    assert mem.secondary(1, x, np.array([2.0, 2.0]), -0.2) is None
    # -ΔR = 0.5 > 0.3
    assert mem.secondary(2, x, np.array([2.0, 2.0]), -0.5) is not None
    assert mem.gain((5, 5)) == 0.5


# -- rules 6-3, 6-4 ---------------------------------------------------------------------------
def test_replace_ties_keeps_the_newest_equal_move() -> None:
    mem = TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2, replace_ties=True)
    x = np.array([12.0, 37.0])
    # 8-6 with ties: ΔR = 0 never writes (a tie needs a positive gain)
    assert mem.primary(0, x, np.array([1.0, 1.0]), 0.0) is None
    mem.primary(1, x, np.array([1.0, 1.0]), 0.2)
    # ΔR = 0.2 == Δrt = 0.2: replaced
    up = mem.primary(2, x, np.array([2.0, 2.0]), 0.2)
    assert up is not None and up.old_target == (1.0, 1.0) and up.new_target == (2.0, 2.0)
    # ΔR = 0.1 < 0.2 still does not
    assert mem.primary(3, x, np.array([3.0, 3.0]), 0.1) is None
    # 8-7 with ties: -ΔR = 0.2 == Δrt
    up = mem.secondary(4, x, np.array([4.0, 4.0]), -0.2)
    assert up is not None and up.rule == "8-7" and up.old_target == (2.0, 2.0)
    assert mem.gain((1, 3)) == 0.2


def test_binary_rules_latest_wins() -> None:
    mem = small_memory()
    x = np.array([12.0, 37.0])       # cell (1, 3)
    x_next = np.array([25.0, 37.0])  # cell (2, 3)
    # 6-3: ΔR = 1 makes y the target at x̂, no gain check
    up = mem.binary_reward(0, x, np.array([5.0, 0.0]))
    assert (up.rule, up.cell, up.old_target, up.new_target) == ("6-3", (1, 3), None, (5.0, 0.0))
    # a second reward in the same cell replaces it: the latest wins
    up = mem.binary_reward(1, x, np.array([3.0, 1.0]))
    assert (up.old_target, up.new_target) == ((5.0, 0.0), (3.0, 1.0))
    # 6-4: ΔR = -1 makes the undoing move the target at x̂'
    up = mem.binary_penalty(2, x_next, np.array([-13.0, 0.0]))
    assert (up.rule, up.cell, up.new_target) == ("6-4", (2, 3), (-13.0, 0.0))
    # and a penalty overwrites a rewarded cell too
    up = mem.binary_penalty(3, x, np.array([-1.0, -1.0]))
    assert (up.rule, up.old_target, up.new_target) == ("6-4", (3.0, 1.0), (-1.0, -1.0))
    assert np.array_equal(mem.target((1, 3)), [-1.0, -1.0])
    assert len(mem) == 2
    assert [u.rule for u in mem.updates] == ["6-3", "6-3", "6-4", "6-4"]


def test_patterns_are_centres_oldest_first() -> None:
    mem = small_memory()
    mem.primary(0, np.array([55.0, 55.0]), np.array([1.0, 2.0]), 0.1)
    mem.primary(1, np.array([3.0, 91.0]), np.array([3.0, 4.0]), 0.1)
    centres, targets = mem.patterns()
    assert np.array_equal(centres, [[55.0, 55.0], [5.0, 95.0]])
    assert np.array_equal(targets, [[1.0, 2.0], [3.0, 4.0]])
    assert np.array_equal(mem.cells(), [[5, 5], [0, 9]])


def test_scaled_patterns_are_what_the_networks_train_on() -> None:
    # the box [0, 100]^2 onto [-2, 2]: mid 50, half 25; targets over K = [10, 4]
    scaling = InputScaling([0.0, 0.0], [100.0, 100.0], input_range=2.0)
    mem = TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2, scaling=scaling,
                         control_limit=[10.0, 4.0])
    mem.primary(0, np.array([55.0, 55.0]), np.array([1.0, 2.0]), 0.1)   # centre [55, 55]
    mem.secondary(1, np.array([3.0, 91.0]), np.array([-5.0, 4.0]), -0.2)  # centre [5, 95]
    inputs, outputs = mem.scaled_patterns()
    # (55 - 50) / 25 = 0.2; (5 - 50) / 25 = -1.8, (95 - 50) / 25 = 1.8
    assert np.allclose(inputs, [[0.2, 0.2], [-1.8, 1.8]], rtol=0, atol=1e-15)
    assert np.array_equal(outputs, [[0.1, 0.5], [-0.5, 1.0]])
    # bit for bit the scaling of the centres and the targets over K, as an epoch had them
    centres, targets = mem.patterns()
    assert np.array_equal(inputs, scaling(centres))
    assert np.array_equal(outputs, targets / np.array([10.0, 4.0]))
    assert np.array_equal(mem.scaled_target((5, 5)), [0.1, 0.5])
    assert mem.scaled_target((1, 1)) is None
    # a replaced target is scaled anew
    mem.primary(2, np.array([52.0, 58.0]), np.array([-3.0, 3.0]), 0.5)
    assert np.array_equal(mem.scaled_target((5, 5)), [-0.3, 0.75])
    # and a memory loaded from arrays holds the same scaled patterns
    copy = TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2, scaling=scaling,
                          control_limit=[10.0, 4.0])
    copy.load_arrays(mem.to_arrays())
    for a, b in zip(copy.scaled_patterns(), mem.scaled_patterns(), strict=True):
        assert np.array_equal(a, b)


def test_a_cell_the_caller_found_is_not_looked_up_again() -> None:
    # the rules trust the cell they are given: here (2, 2), although [12, 37] is in (1, 3)
    mem = small_memory()
    up = mem.primary(0, np.array([12.0, 37.0]), np.array([1.0, 1.0]), 0.2, cell=(2, 2))
    assert up is not None and up.cell == (2, 2) and mem.target((1, 3)) is None
    up = mem.binary_reward(1, np.array([12.0, 37.0]), np.array([2.0, 2.0]), cell=(2, 2))
    assert up.old_target == (1.0, 1.0)
    # without one, the state's own cell
    assert mem.primary(2, np.array([12.0, 37.0]), np.array([3.0, 3.0]), 0.2).cell == (1, 3)


# -- properties -------------------------------------------------------------------------------
coord = st.floats(0.0, 30.0)
point = st.tuples(coord, coord)
control = st.tuples(st.floats(-5.0, 5.0), st.floats(-5.0, 5.0))
gain = st.one_of(st.sampled_from([-0.5, -0.2, 0.0, 0.2, 0.5]), st.floats(-1.0, 1.0))
graded_op = st.tuples(st.sampled_from(["8-6", "8-7"]), point, control, gain)
any_op = st.tuples(st.sampled_from(["8-6", "8-7", "6-3", "6-4"]), point, control, gain)


def coarse_memory(replace_ties: bool = False) -> TrainingMemory:
    """A 3 x 3 grid over [0, 30]^2, so random points share cells often."""
    return TrainingMemory([0.0, 0.0], [30.0, 30.0], 3, 2, replace_ties=replace_ties)


def apply(mem: TrainingMemory, step: int, op: tuple) -> Update | None:
    rule, x, y, dR = op
    xv, yv = np.array(x), np.array(y)
    if rule == "8-6":
        return mem.primary(step, xv, yv, dR)
    if rule == "8-7":
        return mem.secondary(step, xv, yv, dR)
    if rule == "6-3":
        return mem.binary_reward(step, xv, yv)
    return mem.binary_penalty(step, xv, yv)


@settings(max_examples=200, deadline=None)
@given(st.lists(graded_op, max_size=40), st.booleans())
def test_graded_rules_properties(ops: list, ties: bool) -> None:
    mem = coarse_memory(ties)
    written: set[tuple[int, ...]] = set()
    for step, op in enumerate(ops):
        rule, x, y, dR = op
        cell = mem.cell(np.array(x))
        gain_before = mem.gain(cell)
        target_before = mem.target(cell)
        n_before = len(mem.updates)
        signal = dR if rule == "8-6" else -dR
        up = apply(mem, step, op)
        condition = signal > gain_before or (ties and signal > 0 and signal == gain_before)
        gain_after = mem.gain(cell)
        assert gain_after >= gain_before                 # gains never decrease
        assert gain_after >= 0.0
        if condition:
            written.add(cell)
            old = None if target_before is None else tuple(float(v) for v in target_before)
            expected = Update(step, cell, rule, old, (float(y[0]), float(y[1])), float(signal))
            assert up == expected
            assert mem.updates[-1] == expected
            assert len(mem.updates) == n_before + 1
            assert np.array_equal(mem.target(cell), y)
            assert gain_after == signal
        else:
            assert up is None
            assert len(mem.updates) == n_before
            if target_before is None:
                assert mem.target(cell) is None
            else:
                assert np.array_equal(mem.target(cell), target_before)
            assert gain_after == gain_before
        assert len(mem) == len(written)
    # every target in memory is the new target of the cell's last logged write
    last: dict[tuple[int, ...], Update] = {u.cell: u for u in mem.updates}
    assert set(last) == written
    for cell, u in last.items():
        assert tuple(float(v) for v in mem.target(cell)) == u.new_target
        assert mem.gain(cell) == u.gain


@settings(max_examples=100, deadline=None)
@given(st.lists(any_op, max_size=40))
def test_every_write_is_logged_with_old_and_new(ops: list) -> None:
    mem = coarse_memory()
    shadow: dict[tuple[int, ...], tuple[float, ...]] = {}
    for step, op in enumerate(ops):
        up = apply(mem, step, op)
        if up is None:
            continue
        assert up is mem.updates[-1]
        assert up.old_target == shadow.get(up.cell)
        assert up.cell == mem.cell(np.array(op[1]))
        shadow[up.cell] = up.new_target
    assert len(mem) == len(shadow)
    for cell, target in shadow.items():
        assert tuple(float(v) for v in mem.target(cell)) == target


@settings(max_examples=100, deadline=None)
@given(st.lists(any_op, max_size=40))
def test_to_arrays_load_arrays_round_trip(ops: list) -> None:
    mem = coarse_memory()
    for step, op in enumerate(ops):
        apply(mem, step, op)
    copy = coarse_memory()
    copy.load_arrays(mem.to_arrays())
    assert len(copy) == len(mem)
    assert np.array_equal(copy.cells(), mem.cells())
    for a, b in zip(copy.patterns(), mem.patterns(), strict=True):
        assert np.array_equal(a, b)
    assert copy.updates == mem.updates
    for cell in map(tuple, mem.cells().tolist()):
        assert copy.gain(cell) == mem.gain(cell)
    arrays_a, arrays_b = mem.to_arrays(), copy.to_arrays()
    for key in arrays_a:
        assert np.array_equal(arrays_a[key], arrays_b[key], equal_nan=True), key
    # the copy goes on exactly like the original
    extra = ("8-6", (1.0, 29.0), (0.5, -0.5), 0.9)
    assert apply(copy, 999, extra) == apply(mem, 999, extra)
    assert len(copy) == len(mem)


# -- credit for late clicks ----------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(weights=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=6).filter(lambda w: max(w) > 0),
       n=st.integers(0, 8), broken=st.integers(0, 8))
def test_credit_reaches_back_over_the_walk_only(weights: list[float], n: int,
                                                broken: int) -> None:
    mem = TrainingMemory([0.0, 0.0], [100.0, 100.0], 10, 2, recent=len(weights) - 1)
    x = np.array([50.0, 50.0])
    for k in range(n):  # a chain of moves, one of them starting a new walk at ``broken``
        start = np.array([10.0, 10.0]) if k == broken else x
        mem.remember(Move(k, start, np.zeros(2), start + 1.0))
        x = start + 1.0
    now = Move(n, x, np.zeros(2), x + 1.0)
    credited = mem.credit(tuple(weights), now)
    # the chain back from ``now`` stops at the new walk, and at the window's length
    chain = 1 + (n - broken if broken < n else n)
    reach = min(chain, len(weights))
    assert [mv.step for _, mv in credited] == \
        [n - d for d in reversed(range(reach)) if weights[d] > 0]
    assert all(0 < share <= 1 for share, _ in credited)
    assert (bool(credited) and credited[-1][1] is now) == (weights[0] > 0)


def test_a_share_moves_the_target_part_of_the_way() -> None:
    mem = small_memory()
    mem.binary_reward(0, np.array([12.0, 37.0]), np.array([4.0, -2.0]))
    # (4, -2) + 0.25 ((8, 2) - (4, -2)) = (5, -1)
    up = mem.binary_reward(1, np.array([12.0, 37.0]), np.array([8.0, 2.0]), share=0.25)
    assert (up.rule, up.old_target, up.new_target) == ("6-3", (4.0, -2.0), (5.0, -1.0))
    # a cell that held nothing takes the move whole
    up = mem.binary_penalty(2, np.array([55.0, 5.0]), np.array([8.0, 2.0]), share=0.25)
    assert (up.rule, up.cell, up.new_target) == ("6-4", (5, 0), (8.0, 2.0))


# -- the one way in ------------------------------------------------------------------------------
def test_a_compared_proposal_is_taken_only_where_its_gain_beats_the_cells() -> None:
    mem = small_memory()  # 10 cells of 10 per axis: (15, 15) is in cell (1, 1)
    cell = mem.cell(np.array([15.0, 15.0]))
    first = mem.propose(0, Proposal("8-6", cell, np.array([1.0, 2.0]), 0.3))
    assert first is not None and first.gain == 0.3 and first.old_target is None
    assert mem.propose(1, Proposal("8-7", cell, np.array([5.0, 5.0]), 0.2)) is None
    taken = mem.propose(2, Proposal("hold", cell, np.array([0.0, 0.0]), 0.4))
    assert taken is not None and taken.old_target == (1.0, 2.0) and taken.new_target == (0.0, 0.0)


def test_a_click_proposal_moves_the_target_its_share_and_a_doubt_waits_for_spent_credit() -> None:
    mem = small_memory()
    cell = mem.cell(np.array([15.0, 15.0]))
    mem.propose(0, Proposal("6-3", cell, np.array([10.0, 0.0])))
    half = mem.propose(1, Proposal("6-4", cell, np.array([0.0, 10.0]), share=0.5))
    assert half is not None and half.new_target == (5.0, 5.0)  # half way from (10, 0)
    # written without evidence, the cell's credit is 0: a doubt is taken
    doubt = mem.propose(2, Proposal("doubt", cell, np.zeros(2), 0.0))
    assert doubt is not None and doubt.rule == "doubt" and doubt.gain == 0.0
    assert mem.propose(3, Proposal("doubt", mem.cell(np.array([95.0, 95.0])), np.zeros(2),
                                   0.0)) is None  # an empty cell is not doubted


def test_a_refused_proposal_leaves_the_memory_as_it_was() -> None:
    mem = small_memory()
    cell = mem.cell(np.array([15.0, 15.0]))
    with pytest.raises(UwlInputError, match="share must be in"):
        mem.propose(0, Proposal("6-3", cell, np.ones(2), share=1.5))
    with pytest.raises(UwlInputError, match="target"):
        mem.propose(0, Proposal("advantage", cell, np.array([np.nan, 0.0]), 0.1))
    assert len(mem) == 0 and not mem.updates
