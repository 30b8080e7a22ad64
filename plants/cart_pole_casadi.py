"""The cart-pole of :mod:`plants.cart_pole` written symbolically in CasADi.

The same continuous dynamics as :func:`plants.cart_pole.accelerations`, as a
:class:`~uwl.models.CasadiPlant`, so that CasADi derives the inverse model and a
Runge-Kutta integration can stand beside the plant's explicit Euler step.
"""

from __future__ import annotations

from typing import Literal

import casadi as ca

from plants.cart_pole import (
    CART_MASS,
    FORCE_LIMIT,
    GRAVITY,
    HALF_LENGTH,
    POLE_MASS,
    TIME_STEP,
    CartPole,
    Variant,
)
from uwl.models.casadi import CasadiPlant


def casadi_cart_pole(variant: Variant = 3, integrator: Literal["rk4", "euler"] = "rk4",
                     substeps: int = 1, force_limit: float = FORCE_LIMIT) -> CasadiPlant:
    """The same cart-pole written symbolically in CasADi, as a :class:`CasadiPlant`.

    The continuous dynamics are those of :func:`~plants.cart_pole.accelerations`; the
    integrator steps them over ``dt``. With ``integrator="euler"`` and one substep it is
    :class:`CartPole` step for step; with Runge-Kutta 4 it is the more accurate integration
    of the same model.
    Its ``h`` is derived by CasADi (closed form for Euler, a rootfinder for RK4, whose
    step is not affine in the force).

    The plant has the cart-pole's box, force limit, reward (8-10) and falls (``failed``:
    ``|θ| > 12°``, a rate at its box's edge, the track's end), but not the rest of
    :class:`CartPole`: its starts are drawn over the whole box, and, having no
    ``memory_resolution``, it gets the learner's default memory grid.

    Parameters
    ----------
    variant
        3 for ``x = [θ, θ̇, ẋ]``, 4 to add the cart's position on the track.
    integrator
        ``"rk4"`` (classic Runge-Kutta) or ``"euler"`` (explicit Euler).
    substeps
        Integrator steps per time step ``dt = 0.02 s``, a whole number >= 1.
    force_limit
        K, the largest force either way (N), finite and > 0.

    Returns
    -------
    CasadiPlant
        The symbolic cart-pole, ``n = variant`` states and one control.

    Raises
    ------
    UwlInputError
        If ``variant`` is not 3 or 4, ``force_limit`` is not a positive force, the
        integrator is unknown, or ``substeps`` is not a whole number >= 1.
    """
    plant = CartPole(variant, force_limit)
    s = ca.SX.sym("x", plant.n)
    u = ca.SX.sym("F", 1)
    theta, theta_dot = s[0], s[1]
    total = POLE_MASS + CART_MASS
    ml = POLE_MASS * HALF_LENGTH
    temp = (u[0] + ml * theta_dot**2 * ca.sin(theta)) / total
    theta_acc = (GRAVITY * ca.sin(theta) - ca.cos(theta) * temp) / (
        HALF_LENGTH * (4.0 / 3.0 - POLE_MASS * ca.cos(theta) ** 2 / total))
    x_acc = temp - ml * theta_acc * ca.cos(theta) / total
    rates = [theta_dot, theta_acc, x_acc] + ([s[2]] if variant == 4 else [])
    return CasadiPlant(s, u, ca.vertcat(*rates), TIME_STEP, plant.state_low, plant.state_high,
                       plant.control_limit, integrator=integrator, substeps=substeps,
                       reward=plant.reward, failed=plant.failed)
