"""Tests for hindsight (``LearnerConfig.hindsight``), excursions and ``Learner.begin_walk``.

The numbers are worked by hand on a plant whose state moves by the control (``g = y``,
``h = dx``), K = 500 per axis, a box of ±1500 with 60 cells per axis (50-unit cells).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from movers import Mover, plain_config

from uwl import Learner, LearnerConfig, UwlInputError
from uwl.memory import TrainingMemory
from uwl.probing import Prober

HINDSIGHT = LearnerConfig.with_hindsight()




def walk(learner: Learner, moves: list[tuple[float, float, float]],
         start: tuple[float, float] = (0.0, 0.0)) -> list:
    """Observe a chain of moves ``(dx, dy, dR)`` from ``start``; the last step's updates."""
    x = np.array(start)
    ups = []
    for dx, dy, d in moves:
        y = np.array([dx, dy])
        ups = list(learner.observe(x, y, x + y, d).updates)
        x = x + y
    return ups


def test_a_gain_gives_the_states_before_it_the_move_straight_there() -> None:
    # (0,0) -> (100,0) -> (200,0) quiet, then (200,0) -> (300,0) gains 0.2. Rule 8-6
    # stores (100, 0) at (200,0); hindsight: (100,0) gets h = (200, 0), (0,0) gets
    # (300, 0), both within 0.8 K = 400 so in one step, each with the whole gain 0.2
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    ups = walk(learner, [(100, 0, 0.0), (100, 0, 0.0), (100, 0, 0.2)])
    got = [(u.rule, u.cell, u.new_target, round(u.gain, 9)) for u in ups]
    cell = learner.memory.cell
    assert got == [("8-6", cell(np.array([200.0, 0.0])), (100.0, 0.0), 0.2),
                   ("hindsight", cell(np.array([100.0, 0.0])), (200.0, 0.0), 0.2),
                   ("hindsight", cell(np.array([0.0, 0.0])), (300.0, 0.0), 0.2)]


def test_a_far_state_gets_equal_steps_of_at_most_0_8_k_and_the_gain_per_step() -> None:
    # (0,0) -> (300,0) quiet, then (300,0) -> (600,0) gains 0.3: from (0,0) the way is
    # 600 = 1.2 K, so ceil(1.2 / 0.8) = 2 steps of (300, 0), gaining 0.3 / 2 = 0.15 a step
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    ups = walk(learner, [(300, 0, 0.0), (300, 0, 0.3)])
    assert [(u.rule, u.new_target, round(u.gain, 9)) for u in ups] == \
        [("8-6", (300.0, 0.0), 0.3), ("hindsight", (300.0, 0.0), 0.15)]


def test_the_gain_is_summed_back_along_the_path() -> None:
    # (0,0) -> (0,100) lost 0.1 (rule 8-7 undoes it there), (0,100) -> (0,200) gained
    # 0.3: (0,0) gained 0.3 - 0.1 = 0.2 on the way, and gets h = (0, 200)
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    ups = walk(learner, [(0, 100, -0.1), (0, 100, 0.3)])
    assert [(u.rule, u.new_target, round(u.gain, 9)) for u in ups] == \
        [("8-6", (0.0, 100.0), 0.3), ("hindsight", (0.0, 200.0), 0.2)]
    # a state from which the walk lost more than it gained is given nothing (nor is
    # (0,100), whose undo target of gain 0.4 the gain 0.3 does not beat)
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    ups = walk(learner, [(0, 100, -0.4), (0, 100, 0.3)])
    assert ups == []


def test_hindsight_is_in_the_default_and_off_in_the_thesis() -> None:
    assert LearnerConfig() == HINDSIGHT and LearnerConfig().hindsight == 400
    for cfg in (LearnerConfig.without_hindsight(), LearnerConfig.faithful()):
        learner = Learner(Mover(), cfg, seed=0)
        assert [u.rule for u in walk(learner, [(100, 0, 0.0), (100, 0, 0.2)])] == ["8-6"]


def test_hindsight_keeps_a_better_gain_and_is_off_in_the_thesis() -> None:
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    walk(learner, [(100, 0, 0.5)])  # (0,0) holds (100, 0) with gain 0.5
    ups = walk(learner, [(100, 0, 0.0), (100, 0, 0.2)])
    assert [u.rule for u in ups] == ["8-6"]  # not (0,0): 0.2 does not beat 0.5
    assert learner.memory.target(learner.memory.cell(np.zeros(2))).tolist() == [100.0, 0.0]
    faithful = Learner(Mover(), LearnerConfig.faithful(), seed=0)
    assert [u.rule for u in walk(faithful, [(100, 0, 0.0), (100, 0, 0.2)])] == ["8-6"]


def test_a_new_walk_cuts_the_path() -> None:
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    walk(learner, [(100, 0, 0.0), (100, 0, 0.0)])
    assert len(learner.hindsight.path) == 2
    learner.prober.quiet = 7
    learner.begin_walk()
    assert len(learner.hindsight.path) == 0 and learner.prober.quiet == 0 and learner.prober.lost
    walk(learner, [(100, 0, 0.0)])
    # a move that does not start where the last one ended starts a new path too
    ups = walk(learner, [(0, 100, 0.2)], start=(-500.0, -500.0))
    assert [u.rule for u in ups] == ["8-6"] and len(learner.hindsight.path) == 1


def test_a_refused_h_leaves_the_memory_as_it_was() -> None:
    class Broken(Mover):
        def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
            return np.array([np.nan, 0.0]) if x[0] == 0 else np.asarray(dx)

    learner = Learner(Broken(), HINDSIGHT, seed=0)
    walk(learner, [(100, 0, 0.0)])
    before = len(learner.memory)
    with pytest.raises(UwlInputError):
        learner.observe(np.array([100.0, 0.0]), np.array([100.0, 0.0]),
                        np.array([200.0, 0.0]), 0.2)
    assert len(learner.memory) == before


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(-4, 4), st.integers(-4, 4),
                          st.sampled_from([-0.1, 0.0, 0.0, 0.1])), min_size=1, max_size=12))
def test_hindsight_targets_stay_within_0_8_k_and_gains_are_positive(moves: list) -> None:
    learner = Learner(Mover(), HINDSIGHT, seed=0)
    x = np.zeros(2)
    for dx, dy, d in moves:
        y = np.array([dx * 60.0, dy * 60.0])
        xn = np.clip(x + y, -1500, 1500)
        for u in learner.observe(x, y, xn, d).updates:
            if u.rule == "hindsight":
                assert u.gain > 0
                assert np.all(np.abs(u.new_target) <= 0.8 * 500 + 1e-9)
        x = xn


def test_memory_hindsight_is_rule_8_6_s_comparison() -> None:
    mem = TrainingMemory([0.0], [10.0], 10, 1, replace_ties=False)
    x = np.array([2.5])
    assert mem.hindsight(0, x, np.array([1.0]), 0.2).rule == "hindsight"
    assert mem.hindsight(1, x, np.array([2.0]), 0.1) is None  # 0.1 does not beat 0.2
    assert mem.hindsight(2, x, np.array([2.0]), 0.2) is None  # nor does a tie here
    assert mem.target(mem.cell(x)).tolist() == [1.0]


def test_an_excursion_holds_its_probe_while_nothing_comes() -> None:
    cfg = LearnerConfig(exploration=0.2, exploration_after=1, probe_steps=3, probe_block=1)
    p = Prober(cfg, np.array([500.0, 500.0]), np.random.default_rng(0))
    y = np.zeros(2)
    p.feedback(0.0)  # one quiet step
    moves = []
    for _ in range(4):
        moves.append(p.move((1, 1), y).tolist())
        p.feedback(0.0)
    # +x at 0.2 K three times, then the quiet wait again (1 step), then -x
    assert moves == [[100.0, 0.0], [100.0, 0.0], [100.0, 0.0], [0.0, 0.0]]
    assert p.move((1, 1), y).tolist() == [-100.0, 0.0]
    p.feedback(0.1)  # found better: the excursion ends at once
    assert p.held is None and p.move((1, 1), y).tolist() == [0.0, 0.0]


def test_no_excursion_once_the_walk_has_gained() -> None:
    cfg = LearnerConfig(exploration=0.2, exploration_after=1, probe_steps=3, probe_block=1)
    p = Prober(cfg, np.array([500.0, 500.0]), np.random.default_rng(0))
    p.feedback(0.1)
    assert not p.lost
    p.feedback(0.0)
    assert p.move((1, 1), np.zeros(2)).tolist() == [100.0, 0.0]
    assert p.held is None  # a one-step probe: the walk is near what it gained


def test_a_block_that_keeps_finding_nothing_gets_excursions_again() -> None:
    # excursion_after=2: single probes while the block has failed fewer than 2 rounds
    cfg = plain_config(exploration=0.2, exploration_after=1, probe_steps=3, probe_block=1,
                       excursion_after=2, exploration_backoff=1.0)
    p = Prober(cfg, np.array([500.0, 500.0]), np.random.default_rng(0))
    p.feedback(0.1)  # the walk has gained: no longer lost
    p.feedback(0.0)
    y = np.zeros(2)
    probes = []
    for _ in range(8):  # two rounds of four axis probes, each a single step
        probes.append(p.move((1, 1), y).tolist())
        assert p.held is None
        p.feedback(0.0)
        p.feedback(0.0)  # the quiet wait (1 step) before the next probe
    assert probes[:4] == [[100.0, 0.0], [-100.0, 0.0], [0.0, 100.0], [0.0, -100.0]]
    assert p.fails == {(1, 1): 2}
    # the third round's probes are excursions of probe_steps moves
    moves = []
    for _ in range(3):
        moves.append(p.move((1, 1), y).tolist())
        p.feedback(0.0)
    assert moves == [[100.0, 0.0]] * 3 and p.held is None
    # elsewhere the walk's single probes go on
    p.feedback(0.0)
    assert p.move((5, 5), y).tolist() == [-100.0, 0.0] and p.held is None


def test_excursion_after_is_a_whole_number_of_rounds() -> None:
    for bad in (-1, 1.5, True):
        with pytest.raises(UwlInputError, match="excursion_after"):
            LearnerConfig(excursion_after=bad)  # type: ignore[arg-type]
    assert "excursion_after" not in LearnerConfig().cache_key()
    assert LearnerConfig.with_hindsight().excursion_after == 0


def test_probes_double_where_rounds_keep_finding_nothing() -> None:
    cfg = LearnerConfig(exploration=0.2, probe_growth=2, probe_shrink=0.5)
    p = Prober(cfg, np.array([500.0, 500.0]), np.random.default_rng(0))
    assert p.shrink((1, 1)) == 1.0  # the walk has gained nothing: full size
    p.lost = False
    got = []
    for fails in range(6):
        p.fails[(0, 0)] = fails
        got.append(p.shrink((0, 0)))
    # shrinking by 0.5 for rounds 0, 1; then 2, 4 and at most 1 / 0.2 = 5 times the probe
    assert got == [1.0, 0.5, 2.0, 4.0, 5.0, 5.0]
    p.fails[(0, 0)] = 3
    p.turn = 2  # +y
    assert p.probe(np.zeros(2), p.shrink((0, 0))).tolist() == [0.0, 400.0]
    for bad in (-1, 2.5, False):
        with pytest.raises(UwlInputError, match="probe_growth"):
            LearnerConfig(probe_growth=bad)  # type: ignore[arg-type]
    assert "probe_growth" not in LearnerConfig().cache_key()
    assert LearnerConfig.with_hindsight().probe_growth == 0
