"""Tests for :mod:`uwl.models.casadi`: CasADi dynamics as a plant, h derived automatically."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from uwl import UwlInputError
from uwl.models.casadi import CasadiPlant
from uwl.plant import check_plant


def pendulum(integrator: str = "rk4", cubic: float = 0.0) -> CasadiPlant:
    # a damped pendulum; with cubic != 0 the torque enters as u + cubic u³ (not affine)
    x = ca.SX.sym("x", 2)
    u = ca.SX.sym("u", 1)
    torque = u[0] + cubic * u[0] ** 3
    xdot = ca.vertcat(x[1], -9.8 * ca.sin(x[0]) - 0.1 * x[1] + torque)
    return CasadiPlant(x, u, xdot, 0.05, [-np.pi, -8.0], [np.pi, 8.0], [2.0],
                       integrator=integrator)  # type: ignore[arg-type]


def test_euler_step_by_hand() -> None:
    plant = pendulum("euler")
    # dx = dt [θ̇, -9.8 sin θ - 0.1 θ̇ + u] at θ = 0.5, θ̇ = 1, u = 1
    dx = plant.g(np.array([1.0]), np.array([0.5, 1.0]))
    assert dx == pytest.approx(0.05 * np.array([1.0, -9.8 * np.sin(0.5) - 0.1 + 1.0]),
                               rel=1e-12)


def test_affine_detection() -> None:
    assert pendulum("euler").affine
    assert not pendulum("rk4").affine  # RK4's later stages feed u through sin(θ)
    assert not pendulum("euler", cubic=0.5).affine


@pytest.mark.parametrize(("integrator", "cubic"), [("euler", 0.0), ("rk4", 0.0),
                                                   ("euler", 0.5), ("rk4", 0.5)])
def test_h_recovers_y(integrator: str, cubic: float) -> None:
    plant = pendulum(integrator, cubic)
    rng = np.random.default_rng(0)
    for _ in range(40):
        x = rng.uniform(plant.state_low, plant.state_high)
        y = rng.uniform(-2.0, 2.0, 1)
        assert plant.h(x, plant.g(y, x)) == pytest.approx(y, abs=1e-8)
    assert check_plant(plant, tolerance=1e-8).ok


def test_square_system_uses_the_plain_rootfinder() -> None:
    # n = m = 1: ẋ = -x + u + u³
    x = ca.SX.sym("x", 1)
    u = ca.SX.sym("u", 1)
    plant = CasadiPlant(x, u, -x + u + u**3, 0.1, [-5.0], [5.0], [1.5])
    assert not plant.affine
    assert check_plant(plant, tolerance=1e-8).ok


def test_rk4_converges_at_fourth_order() -> None:
    exact = CasadiPlant(*_pendulum_parts(), 0.05, [-np.pi, -8.0], [np.pi, 8.0], [2.0],
                        substeps=64)
    coarse = pendulum("rk4")
    x, y = np.array([1.0, 2.0]), np.array([0.5])
    err1 = np.max(np.abs(coarse.g(y, x) - exact.g(y, x)))
    twice = CasadiPlant(*_pendulum_parts(), 0.05, [-np.pi, -8.0], [np.pi, 8.0], [2.0],
                        substeps=2)
    err2 = np.max(np.abs(twice.g(y, x) - exact.g(y, x)))
    assert 10 < err1 / err2 < 40  # halving the step cuts the error about 2⁴ = 16 times


def _pendulum_parts() -> tuple[ca.SX, ca.SX, ca.SX]:
    x = ca.SX.sym("x", 2)
    u = ca.SX.sym("u", 1)
    return x, u, ca.vertcat(x[1], -9.8 * ca.sin(x[0]) - 0.1 * x[1] + u[0])


def test_reward() -> None:
    x, u, xdot = _pendulum_parts()
    plant = CasadiPlant(x, u, xdot, 0.05, [-4.0, -8.0], [4.0, 8.0], [2.0],
                        reward_weights=[1.0, 3.0], goal=[np.pi, 0.0])
    assert plant.reward(np.array([np.pi, 0.0])) == 1.0
    assert plant.reward(np.array([np.pi, 0.2])) == pytest.approx(1 - np.sqrt(0.12 / 4))


def test_bad_input() -> None:
    x, u, xdot = _pendulum_parts()
    box = ([-np.pi, -8.0], [np.pi, 8.0], [2.0])
    with pytest.raises(UwlInputError, match="x must be a CasADi symbol"):
        CasadiPlant(x * 2, u, xdot, 0.05, *box)
    with pytest.raises(UwlInputError, match="integrator must be one of rk4, euler, got 'rk5'"):
        CasadiPlant(x, u, xdot, 0.05, *box, integrator="rk5")  # type: ignore[arg-type]
    with pytest.raises(UwlInputError, match="substeps must be a whole number >= 1, got 0"):
        CasadiPlant(x, u, xdot, 0.05, *box, substeps=0)
    with pytest.raises(UwlInputError, match="xdot has 1 elements, expected 2"):
        CasadiPlant(x, u, x[0], 0.05, *box)
    with pytest.raises(UwlInputError, match="x has 2 elements and u 1; the box has 3"):
        CasadiPlant(x, u, xdot, 0.05, [-1.0] * 3, [1.0] * 3, [2.0])
    with pytest.raises(UwlInputError, match="dt must be a positive time step"):
        CasadiPlant(x, u, xdot, 0.0, *box)


def test_mx_symbols_work_too() -> None:
    x = ca.MX.sym("x", 2)
    u = ca.MX.sym("u", 1)
    xdot = ca.vertcat(x[1], -9.8 * ca.sin(x[0]) + u[0] + 0.3 * u[0] ** 3)
    plant = CasadiPlant(x, u, xdot, 0.05, [-3.0, -8.0], [3.0, 8.0], [2.0])
    assert not plant.affine
    assert check_plant(plant, tolerance=1e-8).ok


def test_h_says_when_its_newton_solve_does_not_converge() -> None:
    import warnings

    from uwl.models import HNotConverged

    x, u = ca.SX.sym("x", 1), ca.SX.sym("u", 1)
    plant = CasadiPlant(x, u, ca.sin(u), 1.0, [-10.0], [10.0], [1.5], integrator="euler")
    assert not plant.affine
    # sin(u) = 0.5: u = π/6, converged, nothing said
    assert plant.h(np.array([0.0]), np.array([0.5]))[0] == pytest.approx(math.pi / 6)
    assert plant.unconverged == 0
    # sin(u) = 5 has no root: counted, and the first such solve warns with its numbers
    with pytest.warns(HNotConverged, match=r"x=\[0.0\], dx=\[5.0\]"):
        plant.h(np.array([0.0]), np.array([5.0]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plant.h(np.array([0.0]), np.array([6.0]))  # counted, not said again
    assert plant.unconverged == 2


def test_the_casadi_cart_pole_falls_as_the_cart_pole_does() -> None:
    from plants.cart_pole import CartPole
    from plants.cart_pole_casadi import casadi_cart_pole

    symbolic, explicit = casadi_cart_pole(3, "rk4"), CartPole(3)
    for state in ([0.3, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, -3.0]):
        x = np.array(state)
        assert symbolic.failed(x) == explicit.failed(x)
    assert symbolic.failed(np.array([0.3, 0.0, 0.0]))
