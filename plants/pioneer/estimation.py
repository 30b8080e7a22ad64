"""Estimation (App. VI): the robot's and the person's displacements over a window, the
person's heading ``β`` and the robot's position ``p`` in the person's frame.

Every vector here is in the robot's frame at the current tick ``k`` unless named otherwise;
``u = k - window`` is the tick the window starts at.

- Robot step between ticks (VI-6, VI-7): ``s_r ≈ v̄ dt [cos(ω̄ dt / 2), sin(ω̄ dt / 2)]`` in
  the frame of the earlier tick, with ``v̄, ω̄`` the means of the two readings.
- Window sum (VI-8): the steps summed in the frame of ``u``, each turned by the heading the
  robot had gained since ``u``; the heading change over the window is ``α = Σ ω̄ dt``.
- A vector seen in the frame of ``u`` is seen in the frame of ``k`` turned by ``-α`` (VI-2;
  the thesis writes the rotation with the opposite sign of the angle).
- The person's displacement (VI-5): ``s_h|k = q[k] - q[u]|k + s_r|k``.
- The person's heading (VI-10): ``β = ∠ s_h|k``, the person facing where they move.
- The robot in the person's frame (VI-9): ``p = T(-β)(-q[k])``, ``T`` the rotation (VI-3);
  the thesis writes ``T_β`` for the same turn with its sign of ``β``.

Choices (the thesis is silent)
    The window is ``k - u = 5`` ticks (7.4: "the time window length ... was 5"), 0.5 s.
    A person who moves less than ``min_move_mm = 250`` mm over the window (0.5 m/s) is
    standing, and so is one who has not moved that far for ``confirm = 3`` ticks running
    (three independent windows: noise alone passes the threshold in about one window in 80,
    three in a row about once in half a million): ``β`` is then not re-measured, since the
    direction of a noise vector is noise; it is kept, turned by the robot's own rotation.
    When the person moves, ``β`` follows the measurement through a first-order filter of
    gain ``heading_gain = 0.3`` per tick, so that one noisy window does not turn the whole
    frame. The start heading is given
    (the thesis's experiments start with robot and person facing the same way, 7.4).

The person's motion (new, for the following controller)
    App. VI's ``s_h / window_s`` is the person's velocity, but the jitter of the two
    readings it differences (60 mm per axis) puts about 170 mm/s of noise on each axis.
    :attr:`Estimate.v_h` is that velocity through a first-order filter of time constant
    ``motion_tau_s = 0.5`` s, kept in the robot's frame (turned by the robot's own turn each
    tick): about half the noise, 0.5 s of lag. :attr:`Estimate.omega_h` is the person's
    turn rate, the change the measurement makes to ``β`` (the robot's own turn taken out),
    through the same filter; 0 while the person stands.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from itertools import pairwise

import numpy as np

from plants.pioneer.spec import TICK_S, wrap_angle
from uwl.errors import UwlInputError


def rotation(a: float) -> np.ndarray:
    """The rotation matrix ``T_a`` (VI-3), turning a vector by ``a`` counter-clockwise.

    Parameters
    ----------
    a
        The angle (rad).

    Returns
    -------
    numpy.ndarray
        The 2 × 2 matrix ``[[cos a, -sin a], [sin a, cos a]]``.
    """
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s], [s, c]])


def robot_step(v0: float, w0: float, v1: float, w1: float, dt: float) -> tuple[np.ndarray, float]:
    """The robot's displacement between two ticks (VI-6, VI-7) and its heading change.

    Parameters
    ----------
    v0, w0
        The speeds read at the earlier tick (mm/s, rad/s).
    v1, w1
        The speeds read at the later tick.
    dt
        The time between the ticks (s).

    Returns
    -------
    step : numpy.ndarray
        ``v̄ dt [cos(ω̄ dt / 2), sin(ω̄ dt / 2)]`` (mm), in the earlier tick's frame.
    turn : float
        ``ω̄ dt`` (rad).
    """
    v_bar, w_bar = (v0 + v1) / 2, (w0 + w1) / 2
    turn = w_bar * dt
    return v_bar * dt * np.array([math.cos(turn / 2), math.sin(turn / 2)]), turn


@dataclass(frozen=True)
class Estimate:
    """What the estimator knows after a tick; vectors in the robot's frame unless said."""

    q: np.ndarray
    """The person's position (mm), as measured."""
    s_r: np.ndarray
    """The robot's displacement over the window (mm), VI-8, in the frame of tick ``k``."""
    s_h: np.ndarray
    """The person's displacement over the window (mm), VI-5."""
    beta: float
    """The person's heading (rad) from the robot's heading, VI-10 (filtered)."""
    p: np.ndarray
    """The robot's position in the person's frame (mm), VI-9."""
    moving: bool
    """Whether the person moved at least ``min_move_mm`` over the last ``confirm`` windows."""
    window_s: float
    """The window's duration (s); ``s_h / window_s`` is the person's velocity."""
    v_h: np.ndarray = field(default_factory=lambda: np.zeros(2))
    """The person's velocity (mm/s), filtered (see the module); robot frame."""
    omega_h: float = 0.0
    """The person's turn rate (rad/s), filtered; 0 while they stand."""


class WindowEstimator:
    """App. VI's estimator, one :meth:`update` per tick.

    Parameters
    ----------
    window
        ``k - u``, the window's length in ticks (7.4: 5).
    tick
        The time between ticks (s).
    min_move_mm
        The person's displacement over the window below which ``β`` is kept.
    heading_gain
        The share of a new heading measurement taken each tick, in (0, 1].
    confirm
        Ticks running the person must move before ``β`` is re-measured.
    motion_tau_s
        The time constant of the filters of :attr:`Estimate.v_h` and
        :attr:`Estimate.omega_h` (s).
    """

    def __init__(self, window: int = 5, tick: float = TICK_S, min_move_mm: float = 250.0,
                 heading_gain: float = 0.3, confirm: int = 3, motion_tau_s: float = 0.5):
        if not isinstance(window, int) or window < 1:
            raise UwlInputError(f"window must be an integer >= 1, got {window!r}")
        if not 0.0 < heading_gain <= 1.0:
            raise UwlInputError(f"heading_gain must be in (0, 1], got {heading_gain!r}")
        if not (tick > 0 and min_move_mm >= 0):
            raise UwlInputError(f"tick must be > 0 and min_move_mm >= 0, got {tick!r}, "
                                f"{min_move_mm!r}")
        self.window, self.tick = window, float(tick)
        if not isinstance(confirm, int) or confirm < 1:
            raise UwlInputError(f"confirm must be an integer >= 1, got {confirm!r}")
        self.min_move_mm, self.heading_gain = float(min_move_mm), float(heading_gain)
        self.confirm = confirm
        if not (math.isfinite(motion_tau_s) and motion_tau_s > 0):
            raise UwlInputError(f"motion_tau_s must be > 0, got {motion_tau_s!r}")
        self.motion_gain = min(1.0, self.tick / float(motion_tau_s))
        self._v_h = np.zeros(2)
        self._omega_h = 0.0
        self._moving_for = 0
        self._samples: deque[tuple[np.ndarray, float, float]] = deque(maxlen=window + 1)
        self.beta = 0.0

    def reset(self, beta: float = 0.0, v_h: np.ndarray | None = None) -> None:
        """Forget the history and take ``beta`` as the person's heading.

        Parameters
        ----------
        beta
            The person's heading from the robot's (rad).
        v_h
            The person's velocity (mm/s, robot frame), known at the start; ``None``: 0.
        """
        self._samples.clear()
        self._moving_for = 0
        self._v_h = np.zeros(2) if v_h is None else np.asarray(v_h, dtype=np.float64).copy()
        self._omega_h = 0.0
        self.beta = wrap_angle(float(beta))

    def update(self, v: float, omega: float, q: np.ndarray) -> Estimate:
        """Take one tick's readings and estimate.

        Until the window has filled, the oldest sample stands in for ``u``.

        Parameters
        ----------
        v, omega
            The robot's reported speeds (mm/s, rad/s).
        q
            The measured position of the person (mm), robot frame.

        Returns
        -------
        Estimate
            The estimate at this tick.
        """
        qk = np.asarray(q, dtype=np.float64).copy()
        last_turn = 0.0
        if self._samples:
            w_prev = self._samples[-1][2]
            last_turn = (w_prev + omega) / 2 * self.tick
        self._samples.append((qk, float(v), float(omega)))
        samples = list(self._samples)
        s_r_u = np.zeros(2)  # VI-8: the sum in the frame of u
        alpha = 0.0
        for (_, v0, w0), (_, v1, w1) in pairwise(samples):
            step, turn = robot_step(v0, w0, v1, w1, self.tick)
            s_r_u += rotation(alpha) @ step
            alpha += turn
        back = rotation(-alpha)  # frame u -> frame k (VI-2)
        s_r = back @ s_r_u
        q_u = samples[0][0]
        s_h = qk - back @ q_u + s_r  # VI-5
        # the person's heading, seen from the robot, turns against the robot's own turn
        self.beta = wrap_angle(self.beta - last_turn)
        self._moving_for = self._moving_for + 1 if np.hypot(*s_h) >= self.min_move_mm else 0
        moving = self._moving_for >= self.confirm
        beta_before = self.beta
        if moving:
            measured = math.atan2(s_h[1], s_h[0])  # VI-10
            self.beta = wrap_angle(self.beta + self.heading_gain
                                   * wrap_angle(measured - self.beta))
        p = rotation(-self.beta) @ (-qk)  # VI-9
        window_s = (len(samples) - 1) * self.tick
        a = self.motion_gain
        # the filtered velocity lives in the robot's frame, which turned by last_turn
        v_now = s_h / window_s if window_s > 0 else np.zeros(2)
        self._v_h = (1 - a) * (rotation(-last_turn) @ self._v_h) + a * v_now
        # β was already turned against the robot's turn: what the measurement adds is the
        # person's own turn in the global frame
        turn_h = wrap_angle(self.beta - beta_before) / self.tick if moving else 0.0
        self._omega_h = (1 - a) * self._omega_h + a * turn_h
        return Estimate(qk, s_r, s_h, self.beta, p, moving, window_s, self._v_h.copy(),
                        self._omega_h)
