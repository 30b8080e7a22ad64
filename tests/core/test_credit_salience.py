"""Credit for the moves a person saw (uwl.credit.salient, ``credit_salience``)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from movers import Mover

from uwl import Learner, UwlInputError
from uwl.config import LearnerConfig
from uwl.credit import LEAST_SHARE, salient


def test_shares_by_hand() -> None:
    credited = [(0.5, "a"), (1.0, "b"), (1.0, "c"), (0.5, "d")]
    # sizes in cells: a stood still, b moved 1.5 cells, c 0.1, d 0.2
    out = salient(credited, [0.0, 1.5, 0.1, 0.2], 1.0)
    # w (size / 1.5): 0, 1, 0.0667, 0.0667; over the largest (1): a gets nothing
    assert [mv for _, mv in out] == ["b", "c", "d"]
    assert [s for s, _ in out] == pytest.approx([1.0, 0.1 / 1.5, 0.5 * 0.2 / 1.5])
    # squared: c gets (0.1 / 1.5)^2 = 0.00444, d 0.5 (0.2 / 1.5)^2 = 0.00889
    assert [s for s, _ in salient(credited, [0.0, 1.5, 0.1, 0.2], 2.0)] == pytest.approx(
        [1.0, (0.1 / 1.5) ** 2, 0.5 * (0.2 / 1.5) ** 2])


def test_the_likeliest_of_the_larger_moves_gets_the_click_whole() -> None:
    # b is likelier (1 against 0.5) but moved a third of a's: a 0.5 x 1, b 1 x 1/3
    out = salient([(0.5, "a"), (1.0, "b")], [3.0, 1.0], 1.0)
    assert out == [(1.0, "a"), (pytest.approx(2 / 3), "b")]


def test_no_power_or_no_move_leaves_the_delays_shares() -> None:
    credited = [(0.5, "a"), (1.0, "b")]
    assert salient(credited, [0.2, 3.0], 0.0) == credited
    assert salient(credited, [0.0, 0.0], 1.0) == credited  # a still robot praised


@pytest.mark.parametrize(("sizes", "power", "match"), [
    ([1.0], 1.0, "one size per credited move"),
    ([1.0, float("nan")], 1.0, "finite"),
    ([1.0, -0.5], 1.0, ">= 0"),
    ([1.0, 1.0], -1.0, "power"),
])
def test_bad_values_are_refused(sizes: list[float], power: float, match: str) -> None:
    with pytest.raises(UwlInputError, match=match):
        salient([(1.0, "a"), (0.5, "b")], sizes, power)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0.01, 1.0), st.floats(0.0, 10.0)), min_size=1,
                max_size=8), st.floats(0.0, 3.0))
def test_shares_stay_shares_in_order(window: list[tuple[float, float]], power: float
                                     ) -> None:
    shares = [w for w, _ in window]
    top = max(shares)
    credited = [(w / top, i) for i, (w, _) in enumerate(window)]
    out = salient(credited, [s for _, s in window], power)
    moves = [mv for _, mv in out]
    assert moves == sorted(moves)  # a subset, in order
    assert all(LEAST_SHARE <= s <= 1.0 + 1e-12 for s, _ in out)
    assert max(s for s, _ in out) == pytest.approx(1.0)


def test_a_late_click_after_a_probe_and_a_creep_teaches_the_probe() -> None:
    # cells of 50; delays 0 and 1 equally likely: the click may be about either move
    cfg = LearnerConfig(binary_feedback=True, click_evidence=5.0, credit_weights=(1.0, 1.0),
                        credit_salience=1.0, exploration=0.0)
    learner = Learner(Mover(), cfg, seed=0)
    a, probe, creep = np.array([0.0, 0.0]), np.array([100.0, 0.0]), np.array([0.0, 5.0])
    b = a + probe
    learner.observe(a, probe, b, 0.0)
    learner.observe(b, creep, b + creep, 1.0)  # heard on the creep: 2 cells against 0.1
    mem = learner.memory
    assert mem.evidence(mem.cell(a)) == pytest.approx(1.0)
    assert mem.evidence(mem.cell(b)) == pytest.approx(0.05)  # 0.1 / 2 of the click
    assert mem.target(mem.cell(a)).tolist() == [100.0, 0.0]
    # without salience the creep's cell gets the click whole, as the probe's does
    plain = Learner(Mover(), LearnerConfig(binary_feedback=True, click_evidence=5.0,
                                           credit_weights=(1.0, 1.0), exploration=0.0),
                    seed=0)
    plain.observe(a, probe, b, 0.0)
    plain.observe(b, creep, b + creep, 1.0)
    assert plain.memory.evidence(plain.memory.cell(b)) == pytest.approx(1.0)


def test_config_checks_and_leaves_the_default_out() -> None:
    assert "credit_salience" not in LearnerConfig().cache_key()
    cfg = LearnerConfig(binary_feedback=True, credit_salience=1.0)
    assert LearnerConfig.from_dict(cfg.to_dict()) == cfg
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(UwlInputError, match="credit_salience"):
            LearnerConfig(credit_salience=bad)
