"""Tests for crediting the realised move (``LearnerConfig.credit_move``).

Worked by hand on a plant whose state moves by twice the control, ``g(y, x) = 2y`` and
``h(x, dx) = dx / 2``, K = 500 per axis, a box of ±1500 with 60 cells per axis (50-unit
cells); its loop adds ``added`` to every move it is asked about (``loop_move``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from movers import plain_config

from uwl import Learner, LearnerConfig, UwlInputError
from uwl.plant import Plant


class Doubler(Plant):
    """The state moves by twice the control; its loop adds :attr:`added`."""

    def __init__(self) -> None:
        super().__init__([-1500.0, -1500.0], [1500.0, 1500.0], [500.0, 500.0])
        self.added = np.zeros(2)

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return 2.0 * np.asarray(y, dtype=np.float64)

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64) / 2.0

    def loop_move(self, x: np.ndarray, y: np.ndarray, x_next: np.ndarray) -> np.ndarray:
        return self.added.copy()

    def reward(self, x: np.ndarray) -> float:
        return 0.0


class Blind(Doubler):
    """The same plant without an inverse model."""

    has_inverse = False


X0 = np.array([0.0, 0.0])
Y = np.array([100.0, 0.0])


def stored(plant: Plant, x_next: np.ndarray, dR: float = 0.5, x: np.ndarray = X0,
           y: np.ndarray = Y, **kw: object) -> np.ndarray | None:
    learner = Learner(plant, plain_config(credit_move="realised", **kw),  # type: ignore[arg-type]
                      seed=0)
    learner.observe(x, y, x_next, dR)
    return learner.memory.target(learner.memory.cell(x))


def test_the_realised_move_is_stored_by_rule_8_6() -> None:
    # y = (100, 0) asked for (200, 0); the plant went to (150, 40): h gives (75, 20)
    assert stored(Doubler(), np.array([150.0, 40.0])) == pytest.approx([75.0, 20.0])
    applied = Learner(Doubler(), plain_config(), seed=0)
    applied.observe(X0, Y, np.array([150.0, 40.0]), 0.5)
    assert applied.memory.target(applied.memory.cell(X0)) == pytest.approx([100.0, 0.0])


def test_what_the_loop_added_is_taken_off_the_move() -> None:
    # the loop added (50, 0) of the (150, 40) made: h((100, 40)) = (50, 20)
    plant = Doubler()
    plant.added = np.array([50.0, 0.0])
    assert stored(plant, np.array([150.0, 40.0])) == pytest.approx([50.0, 20.0])
    # the move the model says y makes, plus what the loop added: y itself
    assert np.array_equal(stored(plant, np.array([250.0, 0.0])), Y)


def test_a_move_the_model_makes_stores_y_exactly() -> None:
    # x + g(y, x) = (200, 0) to the bit: y, not h((200, 0)) = (100, 0) recomputed
    y = np.array([100.1, -0.3])
    x = np.array([10.7, 3.3])
    got = stored(Doubler(), x + 2.0 * y, x=x, y=y)
    assert got is not None and np.array_equal(got, y)


def test_a_move_stopped_at_the_edge_as_the_model_says_stores_y() -> None:
    # from (1450, 0), 2y = (200, 0) is stopped at 1500 by Plant.step: y made that move
    x = np.array([1450.0, 0.0])
    got = stored(Doubler(), np.array([1500.0, 0.0]), x=x)
    assert got is not None and np.array_equal(got, Y)


def test_the_realised_control_is_clipped_to_k() -> None:
    # a move of (1400, -1200) needs h = (700, -600): clipped to (500, -500)
    assert stored(Doubler(), np.array([1400.0, -1200.0])) == pytest.approx([500.0, -500.0])


def test_a_plant_without_h_refuses_the_realised_move() -> None:
    # the realised control is found by h: without it the part is refused by name
    with pytest.raises(UwlInputError, match=r"realised move.*Blind.has_inverse is False"):
        stored(Blind(), np.array([150.0, 40.0]))


def test_a_rewarding_click_stores_the_realised_move() -> None:
    # rule 6-3: the click +1 on the move to (150, 40) stores (75, 20)
    got = stored(Doubler(), np.array([150.0, 40.0]), dR=1.0, binary_feedback=True)
    assert got == pytest.approx([75.0, 20.0])


def test_a_late_click_credits_each_move_its_realised_control() -> None:
    # two moves of one walk, both weighed 1: (0,0) -> (150, 40) with y = (100, 0), then
    # (150, 40) -> (150, 340) with y = (0, 100); the click heard on the second credits
    # the first (75, 20) and the second (0, 150)
    learner = Learner(Doubler(), plain_config(credit_move="realised", binary_feedback=True,
                                               credit_weights=(1.0, 1.0)), seed=0)
    x1, x2 = np.array([150.0, 40.0]), np.array([150.0, 340.0])
    learner.observe(X0, Y, x1, 0.0)
    learner.observe(x1, np.array([0.0, 100.0]), x2, 1.0)
    mem = learner.memory
    assert mem.target(mem.cell(X0)) == pytest.approx([75.0, 20.0])
    assert mem.target(mem.cell(x1)) == pytest.approx([0.0, 150.0])
    assert mem.recent[-1].y == pytest.approx([0.0, 150.0])  # the record holds the credit


def test_a_penalty_still_undoes_the_move_by_rule_8_7() -> None:
    # -ΔR: h(x', x - x') = (-75, -20) at x' = (150, 40), whatever the credit
    learner = Learner(Doubler(), plain_config(credit_move="realised"), seed=0)
    x1 = np.array([150.0, 40.0])
    learner.observe(X0, Y, x1, -0.5)
    assert learner.memory.target(learner.memory.cell(x1)) == pytest.approx([-75.0, -20.0])
    assert learner.memory.target(learner.memory.cell(X0)) is None


def test_a_bad_credit_move_is_refused() -> None:
    with pytest.raises(UwlInputError, match="credit_move"):
        plain_config(credit_move="commanded")  # type: ignore[arg-type]


class BadLoop(Doubler):
    def loop_move(self, x: np.ndarray, y: np.ndarray, x_next: np.ndarray) -> np.ndarray:
        return np.array([np.nan, 0.0])


def test_a_bad_loop_move_is_refused_and_the_learner_left_as_it_was() -> None:
    learner = Learner(BadLoop(), plain_config(credit_move="realised"), seed=0)
    before = [a.copy() for a in learner.networks.arrays]
    with pytest.raises(UwlInputError, match="loop_move"):
        learner.observe(X0, Y, np.array([150.0, 40.0]), 0.5)
    assert len(learner.memory) == 0 and learner.step == 0 and not learner.window
    assert all(np.array_equal(a, b) for a, b in zip(before, learner.networks.arrays,
                                                    strict=True))


def test_a_bad_state_leaves_the_learner_as_it_was() -> None:
    learner = Learner(Doubler(), plain_config(credit_move="realised"), seed=0)
    with pytest.raises(UwlInputError):
        learner.observe(X0, Y, np.array([np.inf, 40.0]), 0.5)
    assert len(learner.memory) == 0 and learner.step == 0


def test_the_field_round_trips_and_is_left_out_at_its_default() -> None:
    assert "credit_move" not in plain_config().cache_key()
    cfg = plain_config(credit_move="realised")
    assert cfg.to_dict()["credit_move"] == "realised"
    assert LearnerConfig.from_dict(cfg.to_dict()) == cfg


def test_a_checkpoint_keeps_the_field(tmp_path: Path) -> None:
    learner = Learner(Doubler(), plain_config(credit_move="realised"), seed=0)
    learner.observe(X0, Y, np.array([150.0, 40.0]), 0.5)
    learner.save(tmp_path / "l.npz")
    back = Learner.load(tmp_path / "l.npz", Doubler())
    assert back.config.credit_move == "realised"
    back.observe(np.array([500.0, 500.0]), Y, np.array([650.0, 540.0]), 0.5)
    assert back.memory.target(back.memory.cell(np.array([500.0, 500.0]))) == pytest.approx(
        [75.0, 20.0])
