"""Tests for wall probes (``LearnerConfig.wall_probe``) and growing excursions
(``LearnerConfig.excursion_growth``).

Worked by hand on a plant whose state moves by the control (``g = y``), K = 500 per axis,
a box of ±1500 with 60 cells per axis (50-unit cells), so a quarter of a cell is 12.5.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from movers import Mover, plain_config

from uwl import Learner, UwlInputError
from uwl.probing import Prober

LIMIT = np.array([500.0, 500.0])




def walled(**kw: object) -> Learner:
    return Learner(Mover(), plain_config(wall_probe=True, **kw), seed=0)  # type: ignore[arg-type]


def test_a_move_the_plant_did_not_make_is_a_wall() -> None:
    learner = walled()
    x = np.array([1500.0, 0.0])
    # g says +200 along x (4 cells); the state stayed: 0 < half of 16 cells²
    assert learner._stopped(x, np.array([200.0, 0.0]), x)
    # moved 150 of 200: 3 cells x 4 cells = 12 >= 8, not a wall
    assert not learner._stopped(x, np.array([200.0, 0.0]), x + np.array([150.0, 0.0]))
    # moved 90 of 200: 1.8 x 4 = 7.2 < 8, a wall
    assert learner._stopped(x, np.array([200.0, 0.0]), x + np.array([90.0, 0.0]))
    # 10 units asked (0.2 cells, under a quarter): too small to tell
    assert not learner._stopped(x, np.array([10.0, 0.0]), x)


def test_a_stopped_quiet_move_makes_the_wait_the_shortest_and_the_walk_lost() -> None:
    learner = walled(exploration_after=10)
    x = np.array([1500.0, 0.0])
    block = learner.prober.block(learner.memory.cell(x))
    learner.prober.fails[block] = 5  # backed off to 10 * 2^5 = 320
    learner.prober.lost = False
    assert learner.probe_wait(x) == 320.0
    learner.observe(x, np.array([300.0, 0.0]), x, 0.0)
    assert learner.prober.walled == block and learner.prober.lost
    assert learner.probe_wait(x) == 10.0
    assert learner.probe_wait(np.array([-1500.0, 0.0])) == 10.0  # never backed off
    # a move that went where g said ends it: the block's back-off holds again
    learner.observe(x, np.array([-300.0, 0.0]), x + np.array([-300.0, 0.0]), 0.0)
    assert learner.prober.walled is None and learner.probe_wait(x) == 320.0


def test_a_move_with_feedback_or_without_the_field_is_no_wall() -> None:
    x = np.array([1500.0, 0.0])
    learner = walled()
    learner.observe(x, np.array([300.0, 0.0]), x, -0.1)  # the reward said something
    assert learner.prober.walled is None
    plain = Learner(Mover(), plain_config(), seed=0)
    plain.observe(x, np.array([300.0, 0.0]), x, 0.0)
    assert plain.prober.walled is None


def test_excursions_grow_by_probe_steps_per_failed_round_up_to_four_times() -> None:
    cfg = plain_config(probe_steps=3, excursion_growth=True)
    p = Prober(cfg, LIMIT, np.random.default_rng(0))
    got = []
    for fails in range(6):
        p.fails[(0, 0)] = fails
        got.append(p.excursion((0, 0)))
    assert got == [3, 6, 9, 12, 12, 12]
    fixed = Prober(plain_config(probe_steps=3), LIMIT, np.random.default_rng(0))
    fixed.fails[(0, 0)] = 4
    assert fixed.excursion((0, 0)) == 3


def test_a_grown_excursion_holds_its_probe_that_long() -> None:
    cfg = plain_config(exploration=0.2, exploration_after=1, exploration_backoff=1.0,
                        probe_steps=2, excursion_growth=True)
    p = Prober(cfg, LIMIT, np.random.default_rng(0))
    p.fails[(1, 1)] = 1  # one failed round: 2 * 2 = 4 steps
    p.feedback(0.0)
    moves = []
    for _ in range(5):
        moves.append(p.move((1, 1), np.zeros(2)).tolist())
        p.feedback(0.0)
    assert moves == [[100.0, 0.0]] * 4 + [[0.0, 0.0]]


@settings(max_examples=60, deadline=None)
@given(st.floats(-500, 500), st.floats(-500, 500), st.floats(0, 1))
def test_a_wall_is_never_found_where_the_move_was_made(yx: float, yy: float, share: float
                                                        ) -> None:
    learner = walled()
    x = np.zeros(2)
    y = np.array([yx, yy])
    assert not learner._stopped(x, y, x + y)  # the whole move: never a wall
    size = float(((y / learner.memory.width) ** 2).sum())
    stopped = learner._stopped(x, y, x + share * y)
    assert stopped == (size >= 0.0625 and share < 0.5)


def test_the_wall_is_kept_in_a_checkpoint(tmp_path: Path) -> None:
    learner = walled()
    x = np.array([1500.0, 0.0])
    learner.observe(x, np.array([300.0, 0.0]), x, 0.0)
    learner.save(tmp_path / "l.npz")
    back = Learner.load(tmp_path / "l.npz", Mover())
    assert back.prober.walled == learner.prober.walled is not None


def test_a_move_that_leaves_the_walks_best_reward_holds_the_state_it_left() -> None:
    # (0,0) -> (100,0) gains 0.2 (best 0.2), -> (200,0) loses 0.1: rule 8-7 sends (200,0)
    # back by (-100, 0) with gain 0.1, and the hold rule keeps (100,0) with h(x, 0) = 0
    learner = Learner(Mover(), plain_config(hold_best=True), seed=0)
    learner.observe(np.zeros(2), np.array([100.0, 0.0]), np.array([100.0, 0.0]), 0.2)
    assert (learner.walk.level, learner.walk.best) == (0.2, 0.2)
    m = learner.observe(np.array([100.0, 0.0]), np.array([100.0, 0.0]),
                        np.array([200.0, 0.0]), -0.1)
    cell = learner.memory.cell
    got = sorted((u.rule, u.cell, u.new_target, round(u.gain, 9)) for u in m.updates)
    assert got == [("8-7", cell(np.array([200.0, 0.0])), (-100.0, 0.0), 0.1),
                   ("hold", cell(np.array([100.0, 0.0])), (0.0, 0.0), 0.1)]
    assert round(learner.walk.level, 9) == 0.1 and learner.walk.best == 0.2


def test_no_hold_below_the_best_at_the_start_or_without_the_field() -> None:
    x0, x1, x2 = np.zeros(2), np.array([100.0, 0.0]), np.array([200.0, 0.0])
    y = np.array([100.0, 0.0])
    learner = Learner(Mover(), plain_config(hold_best=True), seed=0)
    m = learner.observe(x0, y, x1, -0.1)  # the walk has gained nothing: no hold
    assert [u.rule for u in m.updates] == ["8-7"]
    m = learner.observe(x1, y, x2, -0.1)  # below the walk's best (its start): no hold
    assert [u.rule for u in m.updates] == ["8-7"]
    plain = Learner(Mover(), plain_config(), seed=0)
    plain.observe(x0, y, x1, 0.2)
    m = plain.observe(x1, y, x2, -0.1)
    assert [u.rule for u in m.updates] == ["8-7"]


def test_a_move_from_elsewhere_starts_a_new_walk_level() -> None:
    learner = Learner(Mover(), plain_config(hold_best=True), seed=0)
    learner.observe(np.zeros(2), np.array([100.0, 0.0]), np.array([100.0, 0.0]), 0.2)
    # a move from a state the last one did not end in: a new walk, level and best from 0
    m = learner.observe(np.array([-500.0, 0.0]), np.array([100.0, 0.0]),
                        np.array([-400.0, 0.0]), -0.1)
    assert [u.rule for u in m.updates] == ["8-7"]
    assert (round(learner.walk.level, 9), learner.walk.best) == (-0.1, 0.0)


def test_targets_are_clipped_to_the_target_limit() -> None:
    # K = 500, target_limit 0.8: a move of 480 that gained is stored as 400
    learner = Learner(Mover(), plain_config(target_limit=0.8), seed=0)
    m = learner.observe(np.zeros(2), np.array([480.0, -450.0]), np.array([480.0, -450.0]),
                        0.1)
    assert m.updates[0].new_target == (400.0, -400.0)
    whole = Learner(Mover(), plain_config(), seed=0)
    m = whole.observe(np.zeros(2), np.array([480.0, -450.0]), np.array([480.0, -450.0]), 0.1)
    assert m.updates[0].new_target == (480.0, -450.0)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-500, 500), st.floats(-500, 500),
                          st.sampled_from([-0.2, -0.1, 0.0, 0.1, 0.2])), min_size=1, max_size=12),
       st.floats(0.1, 1.0))
def test_no_target_ever_exceeds_the_limit(moves: list, share: float) -> None:
    learner = Learner(Mover(), plain_config(target_limit=share, hold_best=True,
                                             hindsight=50), seed=0)
    x = np.zeros(2)
    for dx, dy, d in moves:
        y = np.array([dx, dy])
        xn = np.clip(x + y, -1500, 1500)
        learner.observe(x, y, xn, d)
        x = xn
    targets = np.array([u.new_target for u in learner.memory.updates]).reshape(-1, 2)
    assert np.all(np.abs(targets) <= share * 500.0 + 1e-9)


def test_the_walks_level_is_kept_in_a_checkpoint(tmp_path: Path) -> None:
    learner = Learner(Mover(), plain_config(hold_best=True), seed=0)
    learner.observe(np.zeros(2), np.array([100.0, 0.0]), np.array([100.0, 0.0]), 0.2)
    learner.save(tmp_path / "l.npz")
    back = Learner.load(tmp_path / "l.npz", Mover())
    assert (back.walk.level, back.walk.best) == (0.2, 0.2)
    assert back.walk.end is not None and back.walk.end.tolist() == [100.0, 0.0]


def test_a_bad_target_limit_is_refused() -> None:
    for bad in (0.0, -0.5, 1.5):
        with pytest.raises(UwlInputError, match="target_limit"):
            plain_config(target_limit=bad)


def test_no_excursion_when_taught_by_clicks() -> None:
    cfg = plain_config(exploration=0.2, exploration_after=1, probe_steps=3,
                        binary_feedback=True)
    p = Prober(cfg, LIMIT, np.random.default_rng(0))
    p.feedback(0.0)
    assert p.move((1, 1), np.zeros(2)).tolist() == [100.0, 0.0]
    assert p.held is None  # a one-step probe: silence is not a flat reward


def test_an_excursions_round_is_counted_on_the_block_it_started_from() -> None:
    cfg = plain_config(exploration=0.2, exploration_after=1, probe_steps=2, probe="axes")
    p = Prober(cfg, np.array([500.0]), np.random.default_rng(0))  # one axis: rounds of 2
    p.feedback(0.0)
    for _ in range(2):  # two excursions from cell (0,), each ending in cell (20,)
        p.move((0,), np.zeros(1))
        p.feedback(0.0)
        p.move((20,), np.zeros(1))
        p.feedback(0.0)
        p.quiet = 1
    assert p.fails == {(0,): 1}
    p.quiet = 2  # the block's wait is now 2
    assert p.move((0,), np.zeros(1)).tolist() == [100.0]
    p.feedback(0.0)
    p.move((20,), np.zeros(1))
    p.feedback(0.1)  # found better at its end: the block it started from probes soon again
    assert p.fails == {} and p.origin is None


# -- loss probes (LearnerConfig.loss_probe) ----------------------------------------------------
def lossy(**kw: object) -> Learner:
    return Learner(Mover(), plain_config(loss_probe=True, exploration_after=10, **kw),  # type: ignore[arg-type]
                   seed=0)


def test_below_the_walks_best_the_probe_wait_is_the_shortest() -> None:
    learner = lossy(probe_block=6)  # 100 and 200 share a block of 6 cells of 50
    x1, x2 = np.array([100.0, 0.0]), np.array([200.0, 0.0])
    block = learner.prober.block(learner.memory.cell(x2))
    learner.prober.fails[block] = 3  # backed off to 10 * 2^3 = 80
    learner.observe(np.zeros(2), x1, x1, 0.2)  # gains 0.2: the walk's best
    assert not learner.prober.below and learner.probe_wait(x2) == 80.0
    learner.observe(x1, np.array([100.0, 0.0]), x2, -0.1)  # loses 0.1 of it
    assert learner.prober.below and learner.probe_wait(x2) == 10.0
    learner.observe(x2, np.array([-100.0, 0.0]), x1, 0.1)  # back at the best
    assert not learner.prober.below and learner.probe_wait(x1) == 80.0


def test_no_short_wait_where_the_walk_gained_nothing_or_without_the_field() -> None:
    x1 = np.array([100.0, 0.0])
    learner = lossy()
    learner.prober.fails[learner.prober.block(learner.memory.cell(x1))] = 3
    learner.observe(np.zeros(2), x1, x1, -0.1)  # below where it began, never above it
    assert not learner.prober.below and learner.probe_wait(x1) == 80.0
    plain = Learner(Mover(), plain_config(exploration_after=10), seed=0)
    plain.prober.fails[plain.prober.block(plain.memory.cell(2 * x1))] = 3
    plain.observe(np.zeros(2), x1, x1, 0.2)
    plain.observe(x1, x1, 2 * x1, -0.1)
    assert plain.probe_wait(2 * x1) == 80.0


def test_a_round_from_below_the_best_does_not_back_off_but_one_from_it_does() -> None:
    cfg = plain_config(exploration=0.2, exploration_after=1, probe="axes", loss_probe=True)
    p = Prober(cfg, np.array([500.0]), np.random.default_rng(0))  # one axis: rounds of 2
    p.feedback(0.0)
    p.below = True
    for _ in range(2):  # a whole round from below: both probes find nothing
        p.move((0,), np.zeros(1))
        p.feedback(0.0)
    assert p.fails == {}
    p.below = False
    for d in (-0.1, 0.0):  # a round from the best: the first probe loses (below after it)
        p.move((0,), np.zeros(1))
        p.below = d < 0
        p.feedback(d)
    assert p.fails == {(0,): 1}


def test_the_way_back_up_from_below_keeps_the_blocks_back_off() -> None:
    cfg = plain_config(exploration=0.2, exploration_after=1, probe="axes", loss_probe=True)
    p = Prober(cfg, np.array([500.0]), np.random.default_rng(0))
    p.fails[(0,)] = 3  # the top's block, backed off 3 rounds
    p.feedback(0.0)
    p.below = True  # fell off the top: the shortest wait
    assert p.move((0,), np.zeros(1)).tolist() == [100.0]
    p.below = False
    p.feedback(0.1)  # the probe found the way back up
    assert p.fails == {(0,): 3}
    p.quiet = 8  # the top's wait, 2^3
    assert p.move((0,), np.zeros(1)).tolist() == [100.0]  # from the top itself ...
    p.feedback(0.1)  # ... a gain is news: the wait starts afresh
    assert p.fails == {}
    plain = Prober(plain_config(exploration=0.2, exploration_after=1, probe="axes"),
                   np.array([500.0]), np.random.default_rng(0))
    plain.fails[(0,)] = 3
    plain.feedback(0.0)
    plain.below = True
    plain.quiet = 8
    plain.move((0,), np.zeros(1))
    plain.feedback(0.1)  # without loss probes any gain resets it
    assert plain.fails == {}


@settings(max_examples=40, deadline=None)
@given(st.lists(st.sampled_from([-0.2, -0.1, 0.0, 0.1, 0.2]), min_size=1, max_size=15))
def test_the_wait_is_the_shortest_exactly_while_below_a_gained_best(ds: list) -> None:
    learner = lossy(exploration_max_wait=400)
    x = np.zeros(2)
    y = np.array([60.0, 0.0])
    level = best = 0.0
    for d in ds:
        block = learner.prober.block(learner.memory.cell(x + y))
        learner.prober.fails[block] = 4
        learner.observe(x, y, x + y, d)
        x = x + y
        level += d
        best = max(best, level)
        below = best > 0 and level < best - 1e-12
        assert learner.probe_wait(x) == (10.0 if below else 160.0)


def test_the_probe_from_below_is_kept_in_a_checkpoint(tmp_path: Path) -> None:
    learner = lossy()
    x1 = np.array([100.0, 0.0])
    learner.observe(np.zeros(2), x1, x1, 0.2)
    learner.observe(x1, x1, 2 * x1, -0.1)
    learner.prober.from_below = True
    learner.save(tmp_path / "l.npz")
    back = Learner.load(tmp_path / "l.npz", Mover())
    assert back.prober.below and back.prober.from_below


def test_the_walks_level_refuses_a_bad_state_and_keeps_its_own() -> None:
    from uwl.level import WalkLevel

    walk = WalkLevel()
    walk.climb(np.array([1.0, 2.0]), 0.3, goes_on=False)
    for bad in ({"level": float("nan")}, {"best": "0.2"}, {"last": [1.0]},
                {"last": ["a", "b"]}):
        with pytest.raises(UwlInputError, match="the walk's"):
            walk.load(bad, 2)
        assert walk.state() == {"level": 0.3, "best": 0.3, "last": [1.0, 2.0]}
    walk.load({}, 2)  # a checkpoint from before the hold: a new walk, nowhere yet
    assert walk.state() == {"level": 0.0, "best": 0.0, "last": None}
