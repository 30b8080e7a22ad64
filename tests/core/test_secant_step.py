"""Tests for the normalised step sized by the secant (``LearnerConfig.secant_step``).

Worked by hand on one axis, one hidden neuron and one input: with ``w1 = c1 = w2 = 0`` the
hidden output is tanh(0) = 0, so only the output bias ``c2`` moves and the output is
tanh(c2). The normalised step divides by ``|∇out|² + ε = slope² (1 + h²) + ε =
slope² + 1e-6`` here; the secant step by ``slope s + 1e-6``, ``s`` the secant's slope
``(t - out) / (atanh(t) - c2)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from plants.preference import load_preference
from plants.social import SocialPositioning
from uwl import Learner, LearnerConfig
from uwl.kernels import SECANT_EDGE
from uwl.network import pattern_epoch


def bias_only(c2: float) -> tuple[np.ndarray, ...]:
    return (np.zeros((1, 1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), np.array([c2]))


def step(c2: float, target: float, rate: float, secant: bool) -> float:
    w = bias_only(c2)
    pattern_epoch(w, np.zeros((1, 1)), np.array([[target]]), np.ones(1), np.full(1, rate),
                  0.3, normalised=True, secant=secant)
    return float(w[3][0])


def test_the_tangent_step_throws_a_saturated_output_to_the_other_asymptote() -> None:
    # out = tanh(4) = 0.999329, slope = 1 - out² = 0.0013409; the whole error -1.499329
    # times the slope over slope² + 1e-6 = 2.7981e-6 moves c2 by -718.5: the output lands
    # at -1, not at -0.5
    c2 = step(4.0, -0.5, 1.0, secant=False)
    assert c2 == pytest.approx(4.0 - 718.5, abs=0.5)
    assert math.tanh(c2) == -1.0


def test_the_secant_step_lands_on_the_target() -> None:
    # s = -1.499329 / (atanh(-0.5) - 4) = -1.499329 / -4.549306 = 0.329573; the step
    # -1.499329 x 0.0013409 / (0.0013409 x 0.329573 + 1e-6) = -4.5390 moves c2 nearly the
    # whole way to atanh(-0.5) = -0.549306 (the ε keeps 0.2% of it back)
    c2 = step(4.0, -0.5, 1.0, secant=True)
    assert c2 == pytest.approx(4.0 - 4.5390, abs=1e-3)
    assert math.tanh(c2) == pytest.approx(-0.5, abs=0.01)


def test_a_share_of_the_way_on_the_pre_activation() -> None:
    # rate 0.25 on c2 = 2 towards 0.3: c2 + 0.25 (atanh(0.3) - 2) = 2 + 0.25 (0.309520 - 2)
    # = 1.577380, less the ε's share: slope 0.070651, s = 0.392798, so the step is
    # 0.25 x (-0.664028 x 0.070651) / (0.070651 x 0.392798 + 1e-6) = -0.422611
    c2 = step(2.0, 0.3, 0.25, secant=True)
    assert c2 == pytest.approx(2.0 - 0.422611, abs=1e-5)


def test_a_target_at_the_limit_is_aimed_just_inside_it() -> None:
    # from c2 = 0 (slope 1) to atanh(0.995) = 2.994481, less the ε's share
    c2 = step(0.0, 1.0, 1.0, secant=True)
    assert c2 == pytest.approx(math.atanh(SECANT_EDGE), abs=2e-5)


@settings(max_examples=60, deadline=None)
@given(st.floats(-6.0, 6.0), st.floats(-0.99, 0.99), st.floats(0.01, 1.0))
def test_the_secant_step_never_passes_its_target(c2: float, target: float,
                                                 rate: float) -> None:
    # one step moves the output towards its target and stops at it, from anywhere
    out = math.tanh(step(c2, target, rate, secant=True))
    before = math.tanh(c2)
    assert min(before, target) - 1e-9 <= out <= max(before, target) + 1e-9


def test_without_the_normalised_step_it_changes_nothing() -> None:
    args = (np.zeros((1, 1)), np.array([[-0.5]]), np.ones(1), np.full(1, 0.2), 0.3)
    a, b = bias_only(1.5), bias_only(1.5)
    pattern_epoch(a, *args)
    pattern_epoch(b, *args, secant=True)
    assert a[3][0] == b[3][0]


def test_the_learner_hands_it_to_its_networks() -> None:
    plant = SocialPositioning(load_preference("one-peak"))
    assert Learner(plant, LearnerConfig(), seed=0).networks.secant  # in uwl's default
    assert not Learner(plant, LearnerConfig(secant_step=False), seed=0).networks.secant


def test_the_default_sizes_its_steps_by_the_secant() -> None:
    assert LearnerConfig().secant_step and LearnerConfig.with_hindsight().secant_step
    assert not LearnerConfig.without_hindsight().secant_step
    assert not LearnerConfig.faithful().secant_step


def test_a_config_without_it_reads_as_it_did_before_the_field() -> None:
    assert "secant_step" not in LearnerConfig.without_hindsight().cache_key()
    assert LearnerConfig().to_dict()["secant_step"] is True
    cfg = LearnerConfig(secant_step=False)
    assert LearnerConfig.from_dict(cfg.to_dict()) == cfg
