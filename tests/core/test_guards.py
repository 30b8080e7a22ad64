"""Tests for the numerical guards: a non-finite output, target or weight update is refused
and counted in :attr:`uwl.Learner.refused`, never written into the networks."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from plants.social import SocialPositioning
from uwl import Learner, RewardTeacher, UwlInputError
from uwl.network import AxisNetworks


def networks() -> AxisNetworks:
    return AxisNetworks(2, 2, 10, 0.3, 0.5, torch.Generator().manual_seed(0))


def weights(net: AxisNetworks) -> list[np.ndarray]:
    return [a.copy() for a in net.arrays]


def same(a: list[np.ndarray], b: list[np.ndarray]) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


U = np.array([[0.1, -0.2], [0.5, 0.3]])
T = np.array([[0.4, -0.4], [0.2, 0.1]])
ONES, RATE = np.ones(2), np.array([0.5, 0.5])


@pytest.mark.parametrize("pattern", [True, False])
@pytest.mark.parametrize("where", ["U", "T", "weights", "rate"])
def test_an_epoch_with_a_non_finite_number_is_not_run(pattern: bool, where: str) -> None:
    net = networks()
    before = weights(net)
    args = {"U": U.copy(), "T": T.copy(), "weights": ONES.copy(), "rate": RATE.copy()}
    args[where].flat[0] = np.nan
    net.train(args["U"], args["T"], args["weights"], args["rate"], pattern)
    assert same(before, weights(net))
    assert net.refused == {"outputs": 0, "targets": 1, "updates": 0}


@pytest.mark.parametrize("pattern", [True, False])
def test_an_update_that_overflows_is_undone(pattern: bool) -> None:
    net = networks()
    net.momentum = 0.5
    before = weights(net)
    velocity = {k: v.copy() for k, v in net.velocity.items()}
    # a finite but absurd target: its error times the rate overflows to inf
    with np.errstate(over="ignore", invalid="ignore"):
        net.train(U, np.full((2, 2), 1e300), ONES, np.array([1e10, 1e10]), pattern)
    assert same(before, weights(net))
    assert all(np.array_equal(velocity[k], net.velocity[k]) for k in velocity)
    assert net.refused["updates"] == 1
    net.train(U, T, ONES, RATE, pattern)  # a sane epoch still trains
    assert not same(before, weights(net)) and net.refused["updates"] == 1


def test_a_non_finite_output_is_answered_with_the_middle() -> None:
    net = networks()
    net.arrays[3][0] = np.nan  # the first axis's output bias, as a fault would leave it
    out = net(np.array([0.1, 0.2]))
    assert out[0] == 0.0 and np.isfinite(out[1])
    many = net(U)
    assert np.all(many[:, 0] == 0.0)
    assert net.refused["outputs"] == 2


def test_loading_non_finite_weights_changes_nothing() -> None:
    net = networks()
    before = weights(net)
    params = {k: v.numpy().copy() for k, v in net.parameters().items()}
    params["b2"][1] = np.inf
    with pytest.raises(ValueError, match="b2 holds non-finite"):
        net.load(params)
    assert same(before, weights(net))


def test_a_healthy_run_refuses_nothing(social: SocialPositioning, drive) -> None:
    learner = Learner(social, seed=0)
    drive(learner, social, RewardTeacher(social.reward), [-400.0, 700.0], 30)
    assert learner.refused == {"outputs": 0, "targets": 0, "updates": 0}


def test_output_refuses_non_finite_states(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    with pytest.raises(UwlInputError, match="finite"):
        learner.output([[np.nan, 0.0]])
    with pytest.raises(UwlInputError, match="numbers"):
        learner.output([["a", "b"]])


def test_a_float32_state_at_the_boxs_edge_is_inside_and_clipped_to_it() -> None:
    from uwl.checks import StateCheck

    check = StateCheck(np.array([-1.2, -0.07]), np.array([0.6, 0.07]))
    edge = np.array([-1.2, 0.07], dtype=np.float32)  # -1.2000000476837158 as float64
    assert float(edge[0]) < -1.2
    assert check("state x", edge).tolist() == [-1.2, 0.07]
    with pytest.raises(UwlInputError, match="outside the state box"):
        check("state x", np.array([-1.21, 0.0], dtype=np.float32))
    with pytest.raises(UwlInputError, match="outside the state box"):
        check("state x", np.array([float(edge[0]), 0.0]))  # float64 keeps its strict box
