"""Tests for the learner anchored to a belief of the goal (``uwl.anchor``).

Worked by hand on the mover (``g(y, x) = y``, ``h(x, dx) = dx``, K = 500, cells 50 wide)
with a belief held at the goal (1000, 500): the anchor's control from the origin is the
way there, (1000, 500), shortened along its direction to the default step limit of 0.8 K
(400 per axis): (400, 200).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tests.core.movers import Mover
from uwl import Learner, LearnerConfig, UwlInputError, check_controller, run_walk
from uwl.anchor import GoalAnchor
from uwl.belief import GoalBelief
from uwl.people import Judge, Person, distance_to, goal_progress


class Held(GoalBelief):
    """A belief that has heard and holds its goal where the test puts it."""

    def __init__(self, goal: tuple[float, float]) -> None:
        super().__init__([-1500.0, -1500.0], [1500.0, 1500.0], cells=3)
        self.held = np.array(goal)
        self.heard = 1

    def goal(self) -> np.ndarray:
        return self.held


def anchored(goal: tuple[float, float] = (1000.0, 500.0), **kwargs: float) -> GoalAnchor:
    return GoalAnchor(Learner(Mover(), seed=0), belief=Held(goal), **kwargs)


def test_far_from_the_goal_it_goes_straight_for_it_within_the_step_limit() -> None:
    a = anchored()
    assert a.act([0.0, 0.0]) == pytest.approx([400.0, 200.0])
    assert a.anchored


def test_a_step_share_sets_the_limit() -> None:
    # within 0.2 K = 100 per axis: (100, 50)
    assert anchored(step=0.2).act([0.0, 0.0]) == pytest.approx([100.0, 50.0])


class HeldMover(Mover):
    """A mover whose loop holds a place: its next step starts 200 to the right of x."""

    def step_origin(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(x, dtype=np.float64) + np.array([200.0, 0.0])


def test_it_goes_for_the_goal_from_where_the_plants_step_starts() -> None:
    # from the origin (200, 0) the way to (1000, 500) is (800, 500), shortened along its
    # direction to 400 per axis: (400, 250); from x itself it would be (400, 200)
    a = GoalAnchor(Learner(HeldMover(), seed=0), belief=Held((1000.0, 500.0)))
    assert a.act([0.0, 0.0]) == pytest.approx([400.0, 250.0])


def test_near_the_goal_the_learner_acts() -> None:
    # 100 from the goal is 2 cells of 50, within the radius of 3
    a = anchored()
    own = Learner(Mover(), seed=0)
    x = [900.0, 500.0]
    assert np.array_equal(a.act(x, explore=False), own.act(x, explore=False))
    assert not a.anchored


def test_before_any_evidence_the_learner_acts() -> None:
    a = GoalAnchor(Learner(Mover(), seed=0))
    own = Learner(Mover(), seed=0)
    for x in ([0.0, 0.0], [1200.0, -800.0]):
        assert np.array_equal(a.act(x, explore=False), own.act(x, explore=False))


def test_observe_teaches_the_learner_and_the_belief() -> None:
    a = GoalAnchor(Learner(Mover(), seed=0))
    a.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], 1.0)
    assert a.belief.heard == 1
    assert a.learner.step == 1
    assert len(a.learner.memory) == 1


def test_a_bad_step_changes_neither() -> None:
    a = GoalAnchor(Learner(Mover(), seed=0))
    with pytest.raises(UwlInputError, match="x_next"):
        a.observe([0.0, 0.0], [100.0, 0.0], [math.nan, 0.0], 1.0)
    with pytest.raises(UwlInputError, match="dR"):
        a.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], 2.0)
    assert a.belief.heard == 0
    assert a.learner.step == 0
    with pytest.raises(UwlInputError, match="state x"):
        a.act([5000.0, 0.0])


def test_it_needs_h_and_a_control_per_axis() -> None:
    with pytest.raises(UwlInputError, match="has_inverse False"):
        GoalAnchor(Learner(Mover(inverse=False), seed=0))


@pytest.mark.parametrize(("kwargs", "named"), [({"radius": -1.0}, "radius"),
                                               ({"step": 0.0}, "step"),
                                               ({"step": 1.5}, "step")])
def test_bad_settings_are_named(kwargs: dict[str, float], named: str) -> None:
    with pytest.raises(UwlInputError, match=named):
        GoalAnchor(Learner(Mover(), seed=0), **kwargs)


def test_a_belief_of_another_size_is_refused() -> None:
    with pytest.raises(UwlInputError, match="axes"):
        GoalAnchor(Learner(Mover(), seed=0), belief=GoalBelief([-1.0], [1.0]))


def test_from_clicks_alone_it_finds_the_place_and_holds_near_it() -> None:
    # a person who clicks on 30% of the moves, 10% of them wrongly, wanting (-700, 700)
    goal = (-700.0, 700.0)
    plant = Mover()
    person = Person(Judge(goal_progress(distance_to(goal)), threshold=25.0, equal_within=None),
                    comment_rate=0.3, wrong=0.1, seed=0)
    a = GoalAnchor(Learner(plant, LearnerConfig(binary_feedback=True), seed=0))
    ends = []
    for walk in range(6):
        result = run_walk(a, plant, person, np.array([1000.0, -1000.0]), 60, index=walk + 1)
        ends.append(float(np.linalg.norm(np.asarray(result.end) - np.array(goal))))
    assert np.linalg.norm(a.belief.goal() - np.array(goal)) < 250.0
    assert ends[-1] < 300.0


def test_a_late_click_is_weighed_over_the_walks_last_moves() -> None:
    config = LearnerConfig(binary_feedback=True, credit_weights=(0.5, 0.5))
    a = GoalAnchor(Learner(Mover(), config, seed=0))
    a.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], 0.0)
    a.observe([100.0, 0.0], [0.0, 100.0], [100.0, 100.0], 1.0)
    expected = GoalBelief([-1500.0, -1500.0], [1500.0, 1500.0])
    expected.judge([([100.0, 0.0], [100.0, 100.0]), ([0.0, 0.0], [100.0, 0.0])], [0.5, 0.5],
                   1.0)
    assert np.array_equal(a.belief.posterior(), expected.posterior())
    a.begin_walk()
    assert not a.moves


def clicking_mover() -> tuple[Mover, Person]:
    goal = (-700.0, 700.0)
    person = Person(Judge(goal_progress(distance_to(goal)), threshold=25.0, equal_within=None),
                    comment_rate=0.3, wrong=0.1, seed=0)
    return Mover(), person


def test_it_passes_the_controller_check_with_a_save_and_load_round_trip() -> None:
    plant, _ = clicking_mover()
    config = LearnerConfig(binary_feedback=True, credit_weights=(0.5, 0.5))
    report = check_controller(lambda s: GoalAnchor(Learner(plant, config, seed=s)), plant,
                              teacher=lambda p: clicking_mover()[1], start=[1000.0, -1000.0])
    assert report.ok, report.problems
    assert report.saved


def test_a_loaded_anchor_goes_on_as_the_saved_one(tmp_path: Path) -> None:
    plant, person = clicking_mover()
    a = GoalAnchor(Learner(plant, LearnerConfig(binary_feedback=True), seed=0), radius=2.0,
                   step=0.5, belief=GoalBelief(plant.state_low, plant.state_high, memory=30.0,
                                               settled=(0.0, 2.0)))
    run_walk(a, plant, person, np.array([1000.0, -1000.0]), 40)
    a.save(tmp_path / "a.npz", person)
    b = GoalAnchor.load(tmp_path / "a.npz", plant)
    assert (b.radius, b.step, b.belief.memory, b.belief.settled) == (2.0, 0.5, 30.0,
                                                                     (0.0, 2.0))
    assert np.array_equal(a.belief.posterior(), b.belief.posterior())
    assert b.belief.heard == a.belief.heard > 0
    for x in ([1000.0, -1000.0], [-300.0, 200.0]):
        assert np.array_equal(a.act(x, explore=False), b.act(x, explore=False))


def test_a_learners_checkpoint_is_not_an_anchors(tmp_path: Path) -> None:
    learner = Learner(Mover(), seed=0)
    learner.save(tmp_path / "l.npz")
    with pytest.raises(UwlInputError, match="not an anchored learner's checkpoint"):
        GoalAnchor.load(tmp_path / "l.npz", Mover())


def test_a_broken_belief_in_the_file_is_named(tmp_path: Path) -> None:
    from uwl.checkpoint import read_checkpoint, write_checkpoint

    a = GoalAnchor(Learner(Mover(), seed=0))
    a.save(tmp_path / "a.npz")
    meta, arrays = read_checkpoint(tmp_path / "a.npz")
    arrays["anchor_evidence"] = np.full((1, 5), np.nan)
    write_checkpoint(tmp_path / "b.npz", meta, arrays)
    with pytest.raises(UwlInputError, match=r"b\.npz: a belief's evidence"):
        GoalAnchor.load(tmp_path / "b.npz", Mover())


def test_an_anchors_checkpoint_is_not_a_learners(tmp_path: Path) -> None:
    GoalAnchor(Learner(Mover(), seed=0)).save(tmp_path / "a.npz")
    with pytest.raises(UwlInputError, match="unexpected arrays anchor_evidence"):
        Learner.load(tmp_path / "a.npz", Mover())
