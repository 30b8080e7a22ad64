"""The networks' per-step inner loops, compiled with numba (5-3, 5-4, 5-8, 6-1).

The thesis trains pattern by pattern: the weights change after every pattern, so an epoch
is a loop that cannot be vectorised over patterns. For networks this small (10 hidden
neurons, a few inputs) a Python loop spends almost all of its time on call overhead; these
loops run the same arithmetic compiled. They work in place on the numpy views of the torch
weight tensors, and ``tests/core/test_network.py`` checks them against torch autograd.

Arrays: ``w1`` (m, H, n), ``c1`` (m, H), ``w2`` (m, H), ``c2`` (m); states ``us`` (N, n)
already normalised; targets ``ts`` (N, m) already divided by K.

The compiled loops are kept in numba's cache, beside this file or in ``NUMBA_CACHE_DIR``,
so that a new process loads them rather than compiling them again. Where no cache can be
written (a read-only install, another user's), they are compiled in each process instead,
with one warning.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numba import njit

from uwl.checks import FloatArray

cached = True
"""Whether the loops are cached; false once numba found nowhere to write its cache."""


Loop = TypeVar("Loop", bound=Callable[..., Any])
"""A function that :func:`_compiled` compiles, its signature kept."""


def _compiled(func: Loop) -> Loop:
    """``func`` compiled by numba, cached where numba can write its cache, else not.

    Numba refuses ``cache=True`` outright (``RuntimeError: cannot cache function ...``)
    when neither ``NUMBA_CACHE_DIR``, nor the ``__pycache__`` beside this file, nor the
    user's cache folder can be written: then every loop is compiled without a cache,
    after one warning.
    """
    global cached
    if cached:
        try:
            return cast(Loop, njit(cache=True)(func))
        except RuntimeError as exc:
            if "cannot cache" not in str(exc):
                raise
            cached = False
            warnings.warn(f"uwl's compiled loops cannot be cached ({exc}); they are compiled "
                          "in each process instead, which takes some seconds at the first "
                          "step. Set NUMBA_CACHE_DIR to a writable folder to keep them.",
                          RuntimeWarning, stacklevel=2)
    return cast(Loop, njit(func))


EPS = 1e-6
"""Keeps the normalised step finite where a tanh output saturates."""
SECANT_EDGE = 0.995
"""The secant step aims a target of magnitude 1 (K itself) at this output instead: the
pre-activation of an output at ±1 is infinite."""


@_compiled
def _hidden(w1: FloatArray, c1: FloatArray, u: FloatArray, inv: float, j: int,
            hidden: FloatArray) -> None:
    # hidden_h = tanh((W1 u + b1)_h / α) (5-9), for axis network j
    H, n = w1.shape[1], w1.shape[2]
    for h in range(H):
        a = c1[j, h]
        for i in range(n):
            a += w1[j, h, i] * u[i]
        hidden[h] = math.tanh(a * inv)


@_compiled
def _activation(w2: FloatArray, c2: FloatArray, hidden: FloatArray, j: int) -> float:
    # the output neuron's pre-activation a, out = tanh(a)
    a = c2[j]
    for h in range(hidden.shape[0]):
        a += w2[j, h] * hidden[h]
    return float(a)


@_compiled
def _output(w2: FloatArray, c2: FloatArray, hidden: FloatArray, j: int) -> float:
    return math.tanh(_activation(w2, c2, hidden, j))


@_compiled
def output(w1: FloatArray, c1: FloatArray, w2: FloatArray, c2: FloatArray, u: FloatArray,
           inv: float) -> FloatArray:
    """Outputs in [-1, 1], shape (m,), for one normalised state ``u`` (n,): a row of
    :func:`forward`, without making the state a batch of one."""
    m, H = w1.shape[0], w1.shape[1]
    out = np.empty(m)
    hidden = np.empty(H)
    for j in range(m):
        _hidden(w1, c1, u, inv, j, hidden)
        out[j] = _output(w2, c2, hidden, j)
    return out


@_compiled
def forward(w1: FloatArray, c1: FloatArray, w2: FloatArray, c2: FloatArray, us: FloatArray,
            inv: float) -> FloatArray:
    """Outputs in [-1, 1], shape (N, m), for normalised states ``us`` (N, n)."""
    N, m, H = us.shape[0], w1.shape[0], w1.shape[1]
    out = np.empty((N, m))
    hidden = np.empty(H)
    for k in range(N):
        for j in range(m):
            _hidden(w1, c1, us[k], inv, j, hidden)
            out[k, j] = _output(w2, c2, hidden, j)
    return out


@_compiled
def _hidden_all(w1: FloatArray, c1: FloatArray, u: FloatArray, inv: float,
                hidden: FloatArray) -> None:
    # every axis network's hidden layer for one state, into ``hidden`` (m, H): the axes
    # are independent networks, so their tanh calls need not wait on one another
    m, H, n = w1.shape[0], w1.shape[1], w1.shape[2]
    for j in range(m):
        for h in range(H):
            a = c1[j, h]
            for i in range(n):
                a += w1[j, h, i] * u[i]
            hidden[j, h] = math.tanh(a * inv)


@_compiled
def weighted_error(w1: FloatArray, c1: FloatArray, w2: FloatArray, c2: FloatArray,
                   us: FloatArray, ts: FloatArray, ws: FloatArray, inv: float) -> FloatArray:
    """``sum_i ws_i / 2 (ts_i - out_i)^2`` per axis (5-8, 6-1): shape (m,)."""
    m, H = w1.shape[0], w1.shape[1]
    err = np.zeros(m)
    hidden = np.empty((m, H))
    for k in range(us.shape[0]):
        _hidden_all(w1, c1, us[k], inv, hidden)
        for j in range(m):
            e = ts[k, j] - math.tanh(_activation(w2, c2, hidden[j], j))
            err[j] += 0.5 * ws[k] * e * e
    return err


@_compiled
def pattern_epoch(w1: FloatArray, c1: FloatArray, w2: FloatArray, c2: FloatArray,
                  us: FloatArray, ts: FloatArray, ws: FloatArray, rate: FloatArray,
                  inv: float, normalised: bool, momentum: float, v1: FloatArray,
                  u1: FloatArray, v2: FloatArray, u2: FloatArray, floor: float = 0.0,
                  secant: bool = False) -> None:
    """One incremental epoch: a gradient step after every pattern (5-3, 5-4), in place.

    Pattern ``i`` descends ``ws_i / 2 (ts_i - out_i)^2`` with axis ``j``'s rate ``rate_j``.
    With ``normalised`` the step is divided by the squared norm of the output's gradient, so
    it corrects the share ``min(rate_j ws_i, 1)`` of the pattern's error. With ``momentum``
    > 0 each change adds μ times the previous change, kept in ``v1, u1, v2, u2`` (the
    shapes of ``w1, c1, w2, c2``); with 0 they are not touched. With ``normalised`` and
    ``secant`` the share is measured on the output's pre-activation ``a`` rather than on
    its linearised output: the step moves ``a`` the share ``min(rate_j ws_i, 1)`` of the
    way to ``atanh(t)`` (to first order in the weights), so a saturated output is never
    thrown past its target to the other asymptote.
    """
    m, H, n = w1.shape[0], w1.shape[1], w1.shape[2]
    hiddens = np.empty((m, H))
    d1 = np.empty(H)
    # the secant's aims, atanh of the clipped targets, all before the loop: they do not
    # depend on the weights, and out of the loop they do not wait on its steps
    aims = np.empty((us.shape[0], m) if secant else (0, 0))
    if secant:
        for k in range(us.shape[0]):
            for j in range(m):
                aims[k, j] = math.atanh(min(max(ts[k, j], -SECANT_EDGE), SECANT_EDGE))
    # each pattern in phases over all the axes (hidden layers, outputs, then each axis's
    # step): an axis's step changes only its own network, so this is the arithmetic of
    # one axis after another, while the axes' tanh calls overlap
    for k in range(us.shape[0]):
        u = us[k]
        uu = 1.0
        for i in range(n):
            uu += u[i] * u[i]
        _hidden_all(w1, c1, u, inv, hiddens)
        for j in range(m):
            hidden = hiddens[j]
            act = _activation(w2, c2, hidden, j)
            out = math.tanh(act)
            # the output's slope, at least ``floor``: a tanh driven to its asymptote
            # otherwise has no gradient left and never learns again
            slope = max(1.0 - out * out, floor)
            target = ts[k, j]
            # the slope the normalised step divides by: the tangent's, or the secant's
            # from the output to its target (the tanh is far from its tangent when
            # saturated, and a step sized by the tangent overshoots)
            secant_slope = slope
            if secant:
                target = min(max(target, -SECANT_EDGE), SECANT_EDGE)
                gap = aims[k, j] - act
                if abs(gap) > 1e-12:
                    secant_slope = (target - out) / gap
            d2 = (target - out) * slope * ws[k]            # output delta (5-4)
            hh = 1.0
            qq = 0.0
            for h in range(H):
                q = w2[j, h] * (1.0 - hidden[h] * hidden[h]) * inv
                d1[h] = d2 * q                              # hidden delta (5-4)
                hh += hidden[h] * hidden[h]
                qq += q * q
            step = rate[j]
            if normalised:
                norm = slope * secant_slope * (hh + qq * uu) + EPS
                step = min(rate[j] * ws[k], 1.0) / (ws[k] * norm)
            if momentum > 0.0:
                for h in range(H):
                    v2[j, h] = momentum * v2[j, h] + step * d2 * hidden[h]
                    w2[j, h] += v2[j, h]
                    u1[j, h] = momentum * u1[j, h] + step * d1[h]
                    c1[j, h] += u1[j, h]
                    for i in range(n):
                        v1[j, h, i] = momentum * v1[j, h, i] + step * d1[h] * u[i]
                        w1[j, h, i] += v1[j, h, i]
                u2[j] = momentum * u2[j] + step * d2
                c2[j] += u2[j]
            else:
                for h in range(H):
                    w2[j, h] += step * d2 * hidden[h]
                    c1[j, h] += step * d1[h]
                    for i in range(n):
                        w1[j, h, i] += step * d1[h] * u[i]
                c2[j] += step * d2


TRAINED, REFUSED_INPUT, REFUSED_UPDATE = 0, 1, 2
"""What :func:`train` did: ran the epoch, refused a non-finite input, undid the epoch."""


@_compiled
def _finite(a: FloatArray) -> bool:
    for v in a.ravel():
        if not math.isfinite(v):
            return False
    return True


@_compiled
def train(w1: FloatArray, c1: FloatArray, w2: FloatArray, c2: FloatArray, us: FloatArray,
          ts: FloatArray, ws: FloatArray, rate: FloatArray, inv: float, normalised: bool,
          momentum: float, v1: FloatArray, u1: FloatArray, v2: FloatArray, u2: FloatArray,
          floor: float, secant: bool) -> int:
    """:func:`pattern_epoch` behind the networks' guards, in one call.

    An epoch given a non-finite target, input, weight or rate is not run
    (:data:`REFUSED_INPUT`); one that leaves a weight (or, with ``momentum`` > 0, a
    velocity) non-finite is undone (:data:`REFUSED_UPDATE`). The checks are those numpy's
    ``isfinite(...).all()`` makes, and a step spends less on them here than on the
    epoch; the arithmetic is :func:`pattern_epoch`'s, unchanged.
    """
    if not (_finite(ts) and _finite(us) and _finite(ws) and _finite(rate)):
        return REFUSED_INPUT
    moving = momentum > 0.0
    k1, d1, k2, d2 = w1.copy(), c1.copy(), w2.copy(), c2.copy()
    kv1, ku1, kv2, ku2 = v1.copy(), u1.copy(), v2.copy(), u2.copy()
    pattern_epoch(w1, c1, w2, c2, us, ts, ws, rate, inv, normalised, momentum, v1, u1, v2,
                  u2, floor, secant)
    if (_finite(w1) and _finite(c1) and _finite(w2) and _finite(c2)
            and (not moving or (_finite(v1) and _finite(u1) and _finite(v2)
                                and _finite(u2)))):
        return TRAINED
    w1[:] = k1
    c1[:] = d1
    w2[:] = k2
    c2[:] = d2
    if moving:
        v1[:] = kv1
        u1[:] = ku1
        v2[:] = kv2
        u2[:] = ku2
    return REFUSED_UPDATE
