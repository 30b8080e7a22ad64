"""Probes that wait while a person is content (``praise_backoff``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from movers import Mover, plain_config

from uwl import Learner, UwlInputError
from uwl.config import LearnerConfig
from uwl.probing import Prober


def _config(**kw: object) -> LearnerConfig:
    # delays 0 and 1 equally likely: a click may be about the last two moves
    base = dict(binary_feedback=True, credit_weights=(1.0, 1.0), praise_backoff=True,
                exploration=0.15, exploration_after=10, exploration_backoff=2.0)
    base.update(kw)
    return plain_config(**base)


def test_a_praise_of_a_robot_that_stood_backs_off_its_block_for_the_walk() -> None:
    prober = Prober(_config(), [500.0, 500.0], np.random.default_rng(0))
    assert prober.wait((3, 4)) == 10.0
    prober.content_with((3, 4))
    prober.content_with((3, 4))
    assert prober.wait((3, 4)) == 40.0  # 10 x 2^2
    assert prober.wait((3, 5)) == 10.0  # another cell (blocks of one cell)
    prober.fails[(3, 4)] = 1
    assert prober.wait((3, 4)) == 80.0  # a failed round and two praises: 10 x 2^3
    prober.new_walk()
    assert prober.wait((3, 4)) == 20.0  # the praises were this walk's alone


def test_the_learner_backs_off_where_a_standing_robot_is_praised() -> None:
    learner = Learner(Mover(), _config(), seed=0)
    x, still = np.array([10.0, 10.0]), np.array([0.0, 0.0])
    creep = np.array([5.0, -5.0])  # a tenth of a cell: still to the learner
    learner.observe(x, still, x, 0.0)
    learner.observe(x, creep, x + creep, 1.0)  # both moves of the window stood
    assert learner.probe_wait(x + creep) == 20.0
    learner.begin_walk()
    assert learner.probe_wait(x + creep) == 10.0


@pytest.mark.parametrize("first", [np.array([30.0, 0.0]), np.array([0.0, -26.0])])
def test_a_praise_that_may_be_about_a_move_backs_off_nothing(first: np.ndarray) -> None:
    # 30 and 26 are more than half a 50-unit cell: the click may be about that move
    learner = Learner(Mover(), _config(), seed=0)
    x = np.array([10.0, 10.0])
    learner.observe(x, first, x + first, 0.0)
    learner.observe(x + first, np.zeros(2), x + first, 1.0)
    assert learner.probe_wait(x + first) == 10.0


def test_a_praised_probe_and_a_penalty_back_off_nothing() -> None:
    learner = Learner(Mover(), _config(exploration_after=0), seed=0)
    x = np.array([10.0, 10.0])
    probe = learner.act(x)  # quiet 0 >= wait 0: a probe
    assert learner.prober.probing is not None
    learner.observe(x, probe, x + probe, 1.0)
    assert learner.prober.content == {}
    learner.observe(x + probe, np.zeros(2), x + probe, 0.0)
    learner.observe(x + probe, np.zeros(2), x + probe, -1.0)
    assert learner.prober.content == {}


def test_without_it_a_praise_backs_off_nothing() -> None:
    learner = Learner(Mover(), _config(praise_backoff=False), seed=0)
    x = np.array([10.0, 10.0])
    learner.observe(x, np.zeros(2), x, 0.0)
    learner.observe(x, np.zeros(2), x, 1.0)
    assert learner.probe_wait(x) == 10.0


def test_it_needs_clicks() -> None:
    with pytest.raises(UwlInputError, match="praise_backoff needs binary_feedback"):
        LearnerConfig(praise_backoff=True)


def test_for_people_waits_while_content() -> None:
    assert LearnerConfig.for_people().praise_backoff
    assert not LearnerConfig().praise_backoff


def test_a_checkpoint_keeps_the_walks_back_off(tmp_path: Path) -> None:
    learner = Learner(Mover(), _config(), seed=0)
    x = np.array([10.0, 10.0])
    learner.observe(x, np.zeros(2), x, 0.0)
    learner.observe(x, np.zeros(2), x, 1.0)
    learner.save(tmp_path / "c")
    back = Learner.load(tmp_path / "c", Mover())
    assert back.prober.content == learner.prober.content != {}
    assert back.probe_wait(x) == 20.0
