"""Control ranges that are not symmetric: a heater of 0 to 2 °C a step (uwl.centred)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import uwl
from plants.social import SocialPositioning
from uwl import Learner, UwlInputError, check_controller, check_plant
from uwl.centred import Centred, centred


class Heater(uwl.Plant):
    """A room heated by 0-2 °C a step, losing a tenth of its excess over 15 °C."""

    def __init__(self) -> None:
        super().__init__([10.0], [30.0], control_low=[0.0], control_high=[2.0])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.array([y[0] - 0.1 * (x[0] - 15.0)])

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.array([dx[0] + 0.1 * (x[0] - 15.0)])

    def reward(self, x: np.ndarray) -> float:
        return float(np.ceil(10 * max(0.0, 1.0 - abs(x[0] - 21.0) / 6.0)) / 10)


def test_a_range_is_its_centre_and_half_its_span() -> None:
    heater = Heater()
    assert heater.control_limit.tolist() == [1.0] and heater.control_centre.tolist() == [1.0]
    assert (heater.control_low.tolist(), heater.control_high.tolist()) == ([0.0], [2.0])
    # the step clips to the range: -1 applies 0, 5 applies 2 (at 15 °C nothing is lost)
    assert heater.step([15.0], [-1.0])[0].tolist() == [15.0]
    assert heater.step([15.0], [5.0])[0].tolist() == [17.0]
    assert check_plant(heater).ok


def test_a_range_is_given_one_way_and_in_order() -> None:
    with pytest.raises(UwlInputError, match="not both"):
        uwl.Plant.__init__(Heater(), [0.0], [1.0], [1.0], control_low=[0.0],
                           control_high=[1.0])
    with pytest.raises(UwlInputError, match="low < high"):
        uwl.Plant.__init__(Heater(), [0.0], [1.0], control_low=[1.0], control_high=[1.0])
    with pytest.raises(UwlInputError, match="needs its control range"):
        uwl.Plant.__init__(Heater(), [0.0], [1.0], control_low=[0.0])


def test_the_learner_sees_the_controls_about_the_centre() -> None:
    heater = Heater()
    view = centred(heater)
    assert isinstance(view, Centred) and view.control_limit.tolist() == [1.0]
    # at 20 °C the loss is 0.5: a centred 0.5 is 1.5 applied, a gain of 1.0
    assert view.g(np.array([0.5]), np.array([20.0])).tolist() == [1.0]
    # h(20, 1) = 1.5 applied, 0.5 about the centre
    assert view.h(np.array([20.0]), np.array([1.0])).tolist() == [0.5]
    social = SocialPositioning()
    assert centred(social) is social  # a symmetric plant is seen as it is


@settings(max_examples=50, deadline=None)
@given(st.floats(10.0, 30.0), st.integers(0, 5))
def test_every_control_lies_in_the_range(temperature: float, seed: int) -> None:
    learner = Learner(Heater(), seed=seed)
    y = learner.act(np.array([temperature]))
    assert 0.0 <= y[0] <= 2.0
    out = learner.output(np.array([[temperature]]))
    assert 0.0 <= out[0, 0] <= 2.0


def test_a_control_outside_the_range_is_refused_and_changes_nothing() -> None:
    learner = Learner(Heater())
    before = learner.state_dict()[0]
    with pytest.raises(UwlInputError, match=r"outside the control range \[\[0.0\], \[2.0\]\]"):
        learner.observe([20.0], [-0.5], [19.5], 0.0)
    assert learner.state_dict()[0] == before
    learner.observe([20.0], [0.0], [19.5], -0.1)  # 0 is in the range: no heat at all
    assert learner.step == 1


def test_the_heater_passes_the_controller_check_and_learns() -> None:
    heater = Heater()
    report = check_controller(lambda s: Learner(heater, seed=s), heater, steps=10, samples=8)
    assert report.ok and report.saved
    learner = Learner(heater, seed=0)
    walks = uwl.run_walks(learner, heater, uwl.RewardTeacher(heater.reward),
                          uwl.WalkProtocol(walks=10, steps=100), seed=0)
    assert uwl.success_rate(walks[1:]) >= 0.7


def test_a_checkpoint_keeps_the_range(tmp_path: object) -> None:
    from pathlib import Path

    path = Path(str(tmp_path)) / "heater.npz"
    learner = Learner(Heater(), seed=1)
    learner.observe([20.0], [1.5], [21.0], 0.1)
    learner.save(path)
    back = Learner.load(path, Heater())
    assert back.act(np.array([22.0])).tolist() == learner.act(np.array([22.0])).tolist()

    class Wider(Heater):
        def __init__(self) -> None:
            uwl.Plant.__init__(self, [10.0], [30.0], control_low=[-1.0], control_high=[1.0])

    with pytest.raises(UwlInputError, match=r"saved control_centre"):
        Learner.load(path, Wider())
