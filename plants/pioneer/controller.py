"""The robot's controller (VI-11, VI-12, 7-1): desired speeds from a desired displacement.

The social positioning behaviour asks for ``μ̃(p)``, a displacement over one learning step
(``step_s = 1 s``, the ideal plant's step) in the person's frame. The controller turns it
into the robot's frame, ``s_d = T(β) μ̃(p)`` (VI-12; the thesis writes ``T_{-β}`` with its
sign of ``β``), and asks for

- forwards, ``|θ| <= π/2`` with ``θ = ∠ s_d``: ``v_d = c_v P(|s_d| / step_s)``,
  ``ω_d = c_ω θ / step_s`` with ``c_ω = 1/4`` (VI-11), so ``|ω_d| <= π/4 rad/s``;
- backwards, when allowed and ``|θ| > π/2``: ``v_d = -c_v P(|s_d| / step_s)``,
  ``ω_d = c_ωb (θ ∓ π) / step_s`` with ``c_ωb = 0.5`` (7-1).

VI-11's ``f`` is the rate of the behaviour's output: the thesis's ``s_d`` is the displacement
of one behaviour step, so ``f |s_d|`` is a speed; here that step is ``step_s``.

The speed profile ``P`` (Fig. VI-3) scales small desired speeds down hard; its shape is lost,
so we chose one: ``P(u) = 0`` below a dead band ``dead_mm_s = 20`` mm/s, else
``u · u² / (u² + half_mm_s²)`` with ``half_mm_s = 100`` mm/s, capped at ``v_max``. A desired
50 mm/s becomes 10 mm/s, 100 mm/s becomes 50, 250 becomes 216, 500 becomes 481: the noise of
the estimate (±150 mm, 7.4) does not make a robot at its place twitch, and a robot far from
it goes nearly at the asked speed.

Alignment (new, off by default): with ``align``, ``v_d`` is scaled by ``|cos θ|``, so
that a robot asked to move sideways turns first rather than driving off along its heading.

Feed-forward (new, not in the thesis): with ``feed_forward``, the person's estimated motion
over one step, ``s_h / window_s × step_s`` (App. VI's ``s_h``), is added to ``s_d`` while the
person moves, so that a robot at its place in the person's frame keeps walking with them.
The profile then applies to the behaviour's part only: cutting the sum would leave the
robot a little slower than the person at every step (1% at 0.9 m/s), a gap that grows.

The following law (new, ``tracking``): VI-11 steers at ``c_ω = 1/4`` of the heading
error per second and drives at the full asked speed whatever the heading, which beside a
standing person is a gentle approach, and behind a walking person overshoots every stop
and turn (measured behind the corridor walker, with the taught displacement in place of
the learner: 14% of the time at the top step, 21% with a noise-free sensor; the following
law with the wall and the servo, 31%; ``docs/choices.md``).
With ``tracking`` the robot tracks a velocity instead. The learnt displacement is a rate
of change of ``p`` in the person's frame, ``ṗ = μ̃ / step_s``; since
``p = T(-θ_h)(r - h)``, the robot's velocity that makes it is

    ``ṙ = ḣ + T(θ_h)(ṗ + ω_h J p)``, ``J = [[0, -1], [1, 0]]``,

the person's velocity, the asked change, and the motion a place fixed in the person's
frame has while the person turns. In the robot's frame ``ḣ`` is the estimator's filtered
:attr:`~plants.pioneer.estimation.Estimate.v_h` (taken in full above 400 mm/s, not at all
below 200 mm/s, so that a standing person's noise is not followed) and ``T(θ_h)`` is
``T(β)``. The unicycle then drives the projection of that velocity on its heading,
``v = |u| cos α``, and turns at ``ω = k_θ α`` (``turn_gain = 2`` per second), ``α`` the
angle of the velocity from its heading; with ``backward``, a velocity behind the robot
of at most ``backward_max_mm_s`` is driven backwards (7-1) with ``α`` taken from its tail,
and a faster one is turned to. Without ``backward`` a robot asked to go behind itself
turns on the spot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from plants.pioneer.estimation import Estimate, rotation
from plants.pioneer.spec import BODY_RADIUS_MM, OMEGA_MAX_RAD_S, PERSON_RADIUS_MM, V_MAX_MM_S
from uwl.errors import UwlInputError


@dataclass(frozen=True)
class SpeedProfile:
    """Fig. VI-3's translational speed profile, as we chose it (see the module)."""

    dead_mm_s: float = 20.0
    """Desired speeds below this give 0 (mm/s)."""
    half_mm_s: float = 100.0
    """The desired speed that is halved (mm/s); smaller ones are cut harder."""

    def __call__(self, u: float) -> float:
        """The commanded speed for a desired speed ``u >= 0`` (mm/s).

        Parameters
        ----------
        u
            The desired speed (mm/s).

        Returns
        -------
        float
            The speed to command, at most ``u``; the controller caps it at ``v_max``.
        """
        if u < self.dead_mm_s:
            return 0.0
        return u * u * u / (u * u + self.half_mm_s ** 2)


@dataclass(frozen=True)
class ControllerParams:
    """The controller's constants; thesis values where it gives them."""

    c_v: float = 1.0
    """``c_v`` (VI-11); the profile does the scaling."""
    c_omega: float = 0.25
    """``c_ω`` forwards (App. VI: 1/4)."""
    c_omega_back: float = 0.5
    """``c_ω`` backwards (7-1: 0.5)."""
    backward: bool = True
    """Whether the robot may drive backwards to a target behind it (7-1)."""
    feed_forward: bool = False
    """Whether the person's estimated motion is added to ``s_d`` (new)."""
    align: bool = False
    """Whether ``v_d`` is scaled by ``|cos θ|`` so the robot turns before it drives
    sideways (new; the thesis drives at full speed whatever ``θ``)."""
    step_s: float = 1.0
    """The behaviour's step: ``μ̃`` is a displacement over this time (s)."""
    v_max: float = V_MAX_MM_S
    """The largest ``|v_d|`` (mm/s)."""
    omega_max: float = OMEGA_MAX_RAD_S
    """The largest ``|ω_d|`` (rad/s)."""
    profile: SpeedProfile = SpeedProfile()
    """The speed profile ``P``."""
    tracking: bool = False
    """Whether to use the following law (see the module) in place of VI-11 (new)."""
    turn_gain: float = 2.0
    """``k_θ`` of the following law: the turn rate per radian of heading error (1/s)."""
    backward_max_mm_s: float = 500.0
    """The following law drives backwards only at most this fast (mm/s)."""
    follow_low_mm_s: float = 200.0
    """The following law ignores a person's estimated speed below this (mm/s)..."""
    follow_high_mm_s: float = 400.0
    """...and takes it in full above this, in between a linear share (mm/s)."""
    turn_first_rad: float = math.pi / 3
    """The following law drives only when the velocity is within this of its heading (or
    its tail, backwards); further off it turns on the spot first (rad)."""
    keep_out_mm: float | None = 450.0
    """The following law's barrier (new): the gap between the bodies it steers to keep,
    the intimate zone's edge (0.45 m, :data:`plants.pioneer.metrics.ZONES_MM`); ``None``:
    no barrier."""
    keep_out_rate: float = 1.0
    """``γ`` of the barrier: the gap may close at most ``γ (gap - keep_out_mm)`` (1/s)."""

    def __post_init__(self) -> None:
        if not self.follow_high_mm_s > self.follow_low_mm_s >= 0:
            raise UwlInputError(f"ControllerParams needs follow_high_mm_s > follow_low_mm_s "
                                f">= 0, got {self.follow_high_mm_s!r}, "
                                f"{self.follow_low_mm_s!r}")
        if self.keep_out_mm is not None and not self.keep_out_mm >= 0:
            raise UwlInputError(f"ControllerParams.keep_out_mm must be >= 0 or None, got "
                                f"{self.keep_out_mm!r}")
        for name in ("c_v", "c_omega", "c_omega_back", "step_s", "v_max", "omega_max",
                     "turn_gain", "backward_max_mm_s", "turn_first_rad", "keep_out_rate"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise UwlInputError(f"ControllerParams.{name} must be positive, got {value!r}")


class SocialController:
    """Desired speeds from the behaviour's displacement (VI-11, VI-12, 7-1).

    Parameters
    ----------
    params
        The constants.
    """

    def __init__(self, params: ControllerParams | None = None):
        self.params = params or ControllerParams()

    def target(self, estimate: Estimate, mu: np.ndarray) -> np.ndarray:
        """``s_d`` in the robot's frame (VI-12), plus the feed-forward if on.

        With feed-forward the behaviour's part goes through the speed profile here and the
        person's motion is added after it, so that the profile does not cut the speed the
        robot needs to keep up (:meth:`command` then applies no profile to the sum).

        Parameters
        ----------
        estimate
            The current estimate (``β``, ``s_h``).
        mu
            The desired displacement over one step in the person's frame (mm).

        Returns
        -------
        numpy.ndarray
            The displacement to make over one step, in the robot's frame (mm).
        """
        p = self.params
        if p.tracking:
            return self._follow(estimate, np.asarray(mu, dtype=np.float64))
        s_d = np.asarray(rotation(estimate.beta) @ np.asarray(mu, dtype=np.float64),
                         dtype=np.float64)
        if p.feed_forward:
            size = float(np.hypot(*s_d))
            if size > 0:
                s_d = s_d * (p.profile(size / p.step_s) * p.step_s / size)
            if estimate.moving and estimate.window_s > 0:
                s_d = s_d + estimate.s_h / estimate.window_s * p.step_s
        return s_d

    def _follow(self, estimate: Estimate, mu: np.ndarray) -> np.ndarray:
        """The following law's ``s_d``: ``ṙ`` of the module over one step, robot frame."""
        p = self.params
        size = float(np.hypot(*mu))
        if size > 0:  # the profile applies to the behaviour's part, as with feed-forward
            mu = mu * (p.profile(size / p.step_s) * p.step_s / size)
        p_now = np.asarray(estimate.p, dtype=np.float64)
        rate = mu / p.step_s + estimate.omega_h * np.array([-p_now[1], p_now[0]])
        u = rotation(estimate.beta) @ rate
        speed = float(np.hypot(*estimate.v_h))
        share = min(1.0, max(0.0, (speed - p.follow_low_mm_s)
                             / (p.follow_high_mm_s - p.follow_low_mm_s)))
        velocity = u + share * estimate.v_h
        if p.keep_out_mm is not None:
            velocity = self.keep_out(velocity, estimate, share * estimate.v_h)
        s_d: np.ndarray = velocity * p.step_s
        return s_d

    def keep_out(self, velocity: np.ndarray, estimate: Estimate,
                 person_v: np.ndarray | None = None) -> np.ndarray:
        """The barrier of the following law: ``velocity`` (robot frame, mm/s) turned, at its
        speed, until the gap to the person closes at most ``γ (gap - keep_out_mm)``.

        With ``n`` the unit vector from the person to the robot and ``w = u - v_h`` the
        velocity relative to the person's, the gap's rate is ``n · w``; where
        ``n · w < c = -γ (gap - keep_out_mm)`` the relative velocity becomes
        ``c n + sqrt(|w|² - c²) t``, ``t`` the tangent on ``w``'s side (counter-clockwise
        on a tie): the robot goes round the person rather than into them, as a
        single-integrator control-barrier filter with the speed kept.

        Parameters
        ----------
        velocity
            The velocity the law asks for (mm/s, robot frame).
        estimate
            The estimate (``q``).
        person_v
            The person's velocity the law follows (mm/s, robot frame); ``None``: at rest.

        Returns
        -------
        numpy.ndarray
            The velocity to track (mm/s).
        """
        p = self.params
        assert p.keep_out_mm is not None
        q = np.asarray(estimate.q, dtype=np.float64)
        dist = float(np.hypot(*q))
        if dist == 0.0:
            return velocity
        n = -q / dist
        v_h = np.zeros(2) if person_v is None else np.asarray(person_v, dtype=np.float64)
        w = velocity - v_h
        gap = dist - BODY_RADIUS_MM - PERSON_RADIUS_MM
        c = -p.keep_out_rate * (gap - p.keep_out_mm)
        if float(n @ w) >= c:
            return velocity
        t = np.array([-n[1], n[0]])
        if float(t @ w) < 0:
            t = -t
        size = float(np.hypot(*w))
        out: np.ndarray = c * n + math.sqrt(max(size * size - c * c, 0.0)) * t + v_h
        return out

    def _track(self, sx: float, sy: float) -> tuple[float, float]:
        """The following law's ``(v, ω)`` for the velocity ``s_d / step_s``."""
        p = self.params
        ux, uy = sx / p.step_s, sy / p.step_s
        speed = math.hypot(ux, uy)
        if speed == 0.0:
            return 0.0, 0.0
        alpha = math.atan2(uy, ux)
        if abs(alpha) > math.pi / 2:
            if p.backward and speed <= p.backward_max_mm_s:  # 7-1: steer by the tail
                alpha = alpha - math.pi if alpha > 0 else alpha + math.pi
                v = ux
            else:
                v = 0.0  # behind: turn towards it on the spot
        else:
            v = ux
        if abs(alpha) > p.turn_first_rad:
            v = 0.0  # far off the heading: turn before driving
        omega = p.turn_gain * alpha
        return (max(-p.v_max, min(p.v_max, v)),
                max(-p.omega_max, min(p.omega_max, omega)))

    def command(self, s_d: np.ndarray) -> tuple[float, float]:
        """``(v_d, ω_d)`` for the displacement ``s_d`` (robot frame), within the limits.

        Parameters
        ----------
        s_d
            The displacement to make over one step (mm).

        Returns
        -------
        tuple of float
            ``v_d`` (mm/s) and ``ω_d`` (rad/s).
        """
        p = self.params
        sx, sy = float(s_d[0]), float(s_d[1])
        if not (math.isfinite(sx) and math.isfinite(sy)):
            raise UwlInputError(f"s_d must be finite, got {[sx, sy]}")
        if p.tracking:
            return self._track(sx, sy)
        asked = math.hypot(sx, sy) / p.step_s
        # with feed-forward, target() has already profiled the behaviour's part
        speed = p.c_v * (asked if p.feed_forward else p.profile(asked))
        if speed == 0.0:
            return 0.0, 0.0
        theta = math.atan2(sy, sx)
        if p.backward and abs(theta) > math.pi / 2:  # 7-1
            v = -speed
            omega = p.c_omega_back * (theta - math.pi if theta > 0 else theta + math.pi)
        else:  # VI-11
            v, omega = speed, p.c_omega * theta
        omega /= p.step_s
        if p.align:
            v *= abs(math.cos(theta))
        return (max(-p.v_max, min(p.v_max, v)),
                max(-p.omega_max, min(p.omega_max, omega)))
