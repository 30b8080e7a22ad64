"""A plant from symbolic continuous dynamics ``ẋ = f(x, u)`` written in CasADi (8-5).

``CasadiPlant(x, u, xdot, dt, ...)`` takes CasADi symbols for the state ``x`` (n) and the
control ``u`` (m) and an expression ``xdot`` of them, and gives the learner

- ``g(y, x)``: the state increment of one step, by a fixed-step integrator (classic
  Runge-Kutta 4 or explicit Euler, ``substeps`` steps per ``dt``), built symbolically;
- ``h(x, dx)``: the inverse model, derived automatically. Where the step is affine in the
  control, ``g(y, x) = g(0, x) + J(x) y``, CasADi proves it (the Jacobian ``J`` does not
  depend on ``u``) and ``h`` is the closed form ``J(x)⁺ (dx - g(0, x))``, least squares
  through the pseudo-inverse. Where it is not affine, ``h`` is a Newton rootfinder on the
  least-squares condition ``J(x, u)ᵀ (g(u, x) - dx) = 0`` (just ``g(u, x) = dx`` when
  ``n = m``), started from the affine solution at ``u = 0``;
- ``r(x)``: a given reward function, or the weighted distance to a goal (the form of 8-10).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray
from uwl.errors import UwlInputError
from uwl.plant import Plant
from uwl.rewards import GoalReward, RewardFunction

Integrator = Literal["rk4", "euler"]
INTEGRATORS: tuple[str, ...] = ("rk4", "euler")


def _integrate(ca: Any, f: Any, x: Any, u: Any, dt: float, substeps: int,
               integrator: Integrator) -> Any:
    step = dt / substeps
    X = x
    for _ in range(substeps):
        if integrator == "euler":
            X = X + step * f(X, u)
        else:
            k1 = f(X, u)
            k2 = f(X + step / 2 * k1, u)
            k3 = f(X + step / 2 * k2, u)
            k4 = f(X + step * k3, u)
            X = X + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return X - x


class HNotConverged(UserWarning):
    """A :class:`CasadiPlant`'s inverse model ``h`` returned a Newton solve that had not
    converged."""


class CasadiPlant(Plant):
    """A plant from CasADi dynamics ``ẋ = f(x, u)``, stepped by a fixed-step integrator.

    Parameters
    ----------
    x, u
        CasADi symbols (``SX`` or ``MX``) of the state (n) and the control (m).
    xdot
        The expression ``f(x, u)``, n long.
    dt
        The time step (s), > 0.
    state_low, state_high
        The state box, ``(n,)`` each.
    control_limit
        K per control axis, ``(m,)``, > 0.
    integrator
        ``"rk4"`` (classic Runge-Kutta) or ``"euler"`` (explicit Euler).
    substeps
        Integrator steps per time step, a whole number >= 1.
    reward_weights, goal
        ``w`` and ``x*`` of the default reward ``1 - sqrt(Σ w_i (x_i - x*_i)² / Σ w_i)``,
        ``(n,)`` each: ones and the origin unless given; ``w >= 0`` with a positive sum.
    reward
        A reward function ``r(x)`` in [0, 1] to use instead.
    goal_radius
        The default reward's goal region: within this weighted distance of ``x*`` the
        reward is 1, the plant's ``reward_top``, so walks can reach and hold the goal;
        0 (the default) makes only ``x*`` itself the goal, which no walk reaches.
    reward_levels
        Quantise the default reward to this many steps
        (:func:`uwl.rewards.quantise`), or ``None`` (the default) to keep it continuous.
    newton_tolerance
        The rootfinder's absolute tolerance on its residual, where ``h`` needs one.
    failed
        Where an episode ends in a fall (:meth:`~uwl.plant.Plant.failed`), as a function of
        the state; never, unless given.

    Raises
    ------
    UwlInputError
        If ``x`` or ``u`` is not a CasADi symbol, the integrator is unknown, ``substeps``
        is not a whole number >= 1, ``dt`` is not positive, the box or the limits are bad,
        the symbols' or ``xdot``'s sizes disagree with them, or the reward terms (weights,
        goal, goal region, levels) are bad.
    """

    def __init__(self, x: Any, u: Any, xdot: Any, dt: float, state_low: ArrayLike,
                 state_high: ArrayLike, control_limit: ArrayLike,
                 integrator: Integrator = "rk4", substeps: int = 1,
                 reward_weights: ArrayLike | None = None, goal: ArrayLike | None = None,
                 reward: RewardFunction | None = None, newton_tolerance: float = 1e-12,
                 goal_radius: float = 0.0, reward_levels: int | None = None,
                 failed: Callable[[FloatArray], bool] | None = None):
        import casadi as ca

        for name, sym in (("x", x), ("u", u)):
            if not isinstance(sym, ca.SX | ca.MX) or not sym.is_valid_input():
                raise UwlInputError(f"{name} must be a CasADi symbol (SX or MX), got {sym!r}")
        if integrator not in INTEGRATORS:
            raise UwlInputError(f"integrator must be one of {', '.join(INTEGRATORS)}, got "
                                f"{integrator!r}")
        if not (isinstance(substeps, int) and substeps >= 1):
            raise UwlInputError(f"substeps must be a whole number >= 1, got {substeps!r}")
        if not (isinstance(dt, int | float) and np.isfinite(dt) and dt > 0):
            raise UwlInputError(f"dt must be a positive time step in seconds, got {dt!r}")
        super().__init__(state_low, state_high, control_limit)
        if x.numel() != self.n or u.numel() != self.m:
            raise UwlInputError(f"x has {x.numel()} elements and u {u.numel()}; the box has "
                                f"{self.n} states and the limits {self.m} controls")
        if xdot.numel() != self.n:
            raise UwlInputError(f"xdot has {xdot.numel()} elements, expected {self.n}")
        self.dt = float(dt)
        self.integrator: Integrator = integrator
        self.substeps = substeps
        f = ca.Function("f", [x, u], [xdot])
        xs = type(x).sym("x", self.n)
        us = type(u).sym("u", self.m)
        G = _integrate(ca, f, xs, us, self.dt, substeps, integrator)
        J = ca.jacobian(G, us)
        self._g = ca.Function("g", [xs, us], [G])
        self.affine = not bool(ca.depends_on(J, us))
        """Whether the step is affine in the control, so ``h`` has a closed form."""
        zero = ca.DM.zeros(self.m)
        self._g0 = ca.Function("g0", [xs], [ca.substitute(G, us, zero)])
        self._J0 = ca.Function("J0", [xs], [ca.substitute(J, us, zero)])
        self._root: Any = None
        if not self.affine:
            dxs = type(x).sym("dx", self.n)
            residual = G - dxs if self.n == self.m else ca.mtimes(J.T, G - dxs)
            self._newton_tolerance = newton_tolerance
            self._root = ca.rootfinder("h", "newton",
                                       {"x": us, "p": ca.vertcat(xs, dxs), "g": residual},
                                       {"abstol": newton_tolerance, "error_on_fail": False,
                                        "max_iter": 50})
        self._failed = failed
        self.unconverged = 0
        """How many of ``h``'s Newton solves ended without converging (each warns once)."""
        self._reward = GoalReward(self.n, reward_weights, goal, reward, goal_radius,
                                  reward_levels)
        self.reward_weights, self.goal = self._reward.weights, self._reward.goal

    def g(self, y: FloatArray, x: FloatArray) -> FloatArray:
        """The state increment of one integrated step (8-5).

        ``substeps`` steps of the chosen integrator over ``dt``, the control held.

        Parameters
        ----------
        y
            The control held over the step, shape ``(m,)``; not clipped here
            (:meth:`~uwl.plant.Plant.step` clips it to ``[-K, K]`` first).
        x
            The state, shape ``(n,)``.

        Returns
        -------
        numpy.ndarray
            The increment ``x[k+1] - x[k]``, shape ``(n,)``.
        """
        out = self._g(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        return np.asarray(out, dtype=np.float64).reshape(self.n)

    def _affine_solve(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        J = np.asarray(self._J0(x), dtype=np.float64).reshape(self.n, self.m)
        g0 = np.asarray(self._g0(x), dtype=np.float64).reshape(self.n)
        sol, *_ = np.linalg.lstsq(J, np.asarray(dx, dtype=np.float64) - g0, rcond=None)
        return np.asarray(sol, dtype=np.float64)

    def h(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        """The control whose step changes the state by ``dx`` at ``x`` (least squares).

        The inverse model of the secondary rule (8-7). Where :attr:`affine` holds it is the
        closed form ``J(x)⁺ (dx - g(0, x))``; otherwise the Newton rootfinder refines that
        guess, at most 50 iterations to ``newton_tolerance``. A rootfinder that does not
        converge returns its last iterate: it is counted in :attr:`unconverged`, and the
        first such solve warns (:class:`HNotConverged`) with its state and increment.

        Parameters
        ----------
        x
            The state, shape ``(n,)``.
        dx
            The asked-for increment, shape ``(n,)``.

        Returns
        -------
        numpy.ndarray
            The control, shape ``(m,)``; not clipped to ``[-K, K]``.
        """
        xv = np.asarray(x, dtype=np.float64)
        guess = self._affine_solve(xv, np.asarray(dx, dtype=np.float64))
        if self.affine:
            return guess
        out = self._root(guess, np.concatenate([xv, np.asarray(dx, dtype=np.float64)]))
        if not self._root.stats().get("success", True):
            self.unconverged += 1
            if self.unconverged == 1:
                warnings.warn(HNotConverged(
                    f"h's Newton solve did not converge at x={xv.tolist()}, dx="
                    f"{np.asarray(dx).tolist()} within 50 iterations to "
                    f"{self._newton_tolerance:g}: its last iterate is used (counted in "
                    "CasadiPlant.unconverged; later ones warn no more)"), stacklevel=2)
        return np.asarray(out, dtype=np.float64).reshape(self.m)

    def failed(self, x: FloatArray) -> bool:
        """Whether ``x`` ends an episode, by the ``failed`` rule given; never otherwise.

        Parameters
        ----------
        x
            The state, shape ``(n,)``.

        Returns
        -------
        bool
            ``True`` when the episode ends in a fall at ``x``.
        """
        return False if self._failed is None else bool(self._failed(x))

    def reward(self, x: FloatArray) -> float:  # documented by Plant.reward and GoalReward
        return self._reward(x)

    def __repr__(self) -> str:
        return (f"CasadiPlant(n={self.n}, m={self.m}, dt={self.dt:g}, "
                f"integrator={self.integrator!r}, substeps={self.substeps})")
