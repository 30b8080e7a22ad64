"""The controller: one small feedforward network per control axis, in torch (5.3).

Each axis network has one hidden layer (10 neurons) with activation tanh(a / α), α = 0.3
(5-9), and a tanh output in [-1, 1] that the learner scales by the axis limit K. Inputs are
the state normalised to [-1, 1] over the state box (the thesis does not say how it scaled
them). The m networks are independent; their weights are stored stacked, one slice per
axis, so that one call evaluates or trains all of them.

Backpropagation is written out (5-3, 5-4) rather than left to autograd: for networks this
small, autograd's bookkeeping costs more than the arithmetic. The weights are torch
tensors, drawn by a torch generator, and the networks keep numpy views of them: the
incremental epoch, the weighted error and ``AxisNetworks.__call__`` (what the learner acts
and draws surfaces with) are the compiled loops of :mod:`uwl.kernels` on those views, so a
step passes numpy arrays from the memory to the kernels without a conversion. The batched
step and :meth:`AxisNetworks.forward` are torch. Tests check both against autograd.
"""

from __future__ import annotations

import numpy as np
import torch

from uwl import kernels
from uwl.checks import FloatArray

DTYPE = torch.float64


def _forward(W1: torch.Tensor, b1: torch.Tensor, W2: torch.Tensor, b2: torch.Tensor,
             U: torch.Tensor, alpha: float) -> tuple[torch.Tensor, torch.Tensor]:
    # U (N, n) -> hidden (N, m, H), output (N, m)
    A = torch.einsum("mhn,Nn->Nmh", W1, U) + b1
    hidden = torch.tanh(A / alpha)
    out = torch.tanh((hidden * W2).sum(2) + b2)
    return out, hidden


Weights = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
"""``W1`` (m, H, n), ``b1`` (m, H), ``W2`` (m, H), ``b2`` (m) as numpy arrays."""


def batched_step(weights: Weights, U: FloatArray, T: FloatArray, w: FloatArray,
                 lr: FloatArray, alpha: float) -> None:
    """One step down the summed gradient of ``sum_i w_i / 2 (T_i - out_i)^2`` (5-3, 5-4),
    with rate ``lr`` (m,) per axis, on the ``weights`` in place (in torch, on their memory).

    ``U`` (N, n) are normalised inputs, ``T`` (N, m) targets already divided by K, ``w``
    (N,) the patterns' weights.
    """
    W1, b1, W2, b2 = (torch.from_numpy(a) for a in weights)
    Ut, Tt, wt, lrt = (torch.from_numpy(a) for a in (U, T, w, lr))
    with torch.no_grad():
        out, hidden = _forward(W1, b1, W2, b2, Ut, alpha)
        d2 = (Tt - out) * (1.0 - out * out) * wt.unsqueeze(1)          # output delta (5-4)
        d1 = d2.unsqueeze(2) * W2 * (1.0 - hidden * hidden) / alpha    # hidden delta (5-4)
        W2.add_(lrt.unsqueeze(1) * torch.einsum("Nm,Nmh->mh", d2, hidden))
        b2.add_(lrt * d2.sum(0))
        W1.add_(lrt.view(-1, 1, 1) * torch.einsum("Nmh,Nn->mhn", d1, Ut))
        b1.add_(lrt.unsqueeze(1) * d1.sum(0))


_NONE1, _NONE2, _NONE3 = np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0, 0))
"""Empty velocities for the compiled epoch when there is no momentum."""


def pattern_epoch(weights: Weights, U: FloatArray, T: FloatArray, w: FloatArray,
                  lr: FloatArray, alpha: float, normalised: bool = False,
                  momentum: float = 0.0, velocity: Weights | None = None,
                  slope_floor: float = 0.0, secant: bool = False) -> None:
    """One incremental epoch: the weights change after every pattern (5-3), in place.

    The arguments are those of :func:`batched_step`; with ``normalised`` each pattern's
    step is divided by the squared norm of the output's gradient, and with ``momentum`` > 0
    each change adds ``momentum`` times the previous one, kept in ``velocity`` (the shapes
    of ``weights``). With ``slope_floor`` > 0 the output's slope ``1 - out²`` in the
    output delta (5-4) is never below it; with ``secant`` (and ``normalised``) the step is
    sized on the output's pre-activation, by the secant of the tanh to the target. The loop
    is :func:`uwl.kernels.pattern_epoch`.
    """
    if velocity is None or momentum <= 0.0:
        momentum = 0.0
        velocity = (_NONE3, _NONE2, _NONE2, _NONE1)
    w1, c1, w2, c2 = weights
    v1, u1, v2, u2 = velocity
    kernels.pattern_epoch(w1, c1, w2, c2, U, T, w, lr, 1.0 / alpha, normalised, momentum,
                          v1, u1, v2, u2, slope_floor, secant)


class AxisNetworks:
    """``m`` single-hidden-layer networks, one per control axis.

    Parameters
    ----------
    n
        Inputs (state dimensions).
    m
        Networks (control axes).
    hidden
        Hidden neurons per network.
    alpha
        α in the hidden activation tanh(a / α) (5-9).
    init_scale
        Initial weights are drawn uniformly from ``[-init_scale, init_scale]``.
    output_scale
        The same for the output layer; ``None`` uses ``init_scale``.
    generator
        The torch generator that draws the initial weights.
    """

    def __init__(self, n: int, m: int, hidden: int, alpha: float, init_scale: float,
                 generator: torch.Generator, output_scale: float | None = None):
        self.n, self.m, self.hidden, self.alpha = n, m, hidden, float(alpha)

        def draw(*shape: int, scale: float = init_scale) -> torch.Tensor:
            r = torch.rand(*shape, generator=generator, dtype=DTYPE)
            return (2.0 * r - 1.0) * scale

        self.W1 = draw(m, hidden, n)
        self.b1 = draw(m, hidden)
        out = init_scale if output_scale is None else output_scale
        self.W2 = draw(m, hidden, scale=out)
        self.b2 = draw(m, scale=out)
        # numpy views sharing the tensors' memory, made once: what the kernels work on.
        # The tensors change in place only (load, the epochs), so the views stay theirs.
        self._arrays: Weights = (self.W1.numpy(), self.b1.numpy(), self.W2.numpy(),
                                 self.b2.numpy())
        self._inv_alpha = 1.0 / self.alpha
        self.momentum = 0.0
        self.slope_floor = 0.0
        """The least output slope an incremental epoch uses (``LearnerConfig.slope_floor``)."""
        self.secant = False
        """Size the normalised step by the secant to the target (``LearnerConfig.secant_step``)."""
        """μ of the heavy-ball step, pattern by pattern only; 0 (the thesis) for none."""
        self.velocity = {k: np.zeros(v.shape) for k, v in self.parameters().items()}
        """The last weight change of each parameter, which momentum carries on."""
        self.refused = {"outputs": 0, "targets": 0, "updates": 0}
        """Numbers refused by the guards: outputs that were not finite (answered with 0,
        the middle of the range), epochs whose patterns held a non-finite input, target,
        weight or rate (not run), and epochs whose update would have made a weight
        non-finite (undone). All stay 0 in a healthy run."""

    @property
    def arrays(self) -> Weights:
        """``W1, b1, W2, b2`` as numpy arrays that share the tensors' memory."""
        return self._arrays

    def parameters(self) -> dict[str, torch.Tensor]:
        """The weights by name (views, not copies)."""
        return {"W1": self.W1, "b1": self.b1, "W2": self.W2, "b2": self.b2}

    def load(self, params: dict[str, np.ndarray],
             velocity: dict[str, np.ndarray] | None = None) -> None:
        """Overwrite the weights from arrays of the same shapes, in place (the way to set
        them: a tensor bound anew to ``W1``, say, would not be the one the kernels see),
        and the momentum's :attr:`velocity` of each parameter ``velocity`` names.
        A shape that differs or a non-finite value raises ``ValueError`` before any weight
        is changed."""
        velocity = velocity or {}
        for name, tensor in self.parameters().items():
            value = torch.as_tensor(np.asarray(params[name]), dtype=DTYPE)
            if value.shape != tensor.shape:
                raise ValueError(f"weight {name} has shape {tuple(value.shape)}, "
                                 f"expected {tuple(tensor.shape)}")
            if not torch.isfinite(value).all():
                raise ValueError(f"weight {name} holds non-finite values")
            if name in velocity and np.shape(velocity[name]) != tuple(tensor.shape):
                raise ValueError(f"velocity {name} has shape {np.shape(velocity[name])}, "
                                 f"expected {tuple(tensor.shape)}")
        for name, tensor in self.parameters().items():  # all checked first: all or nothing
            tensor.copy_(torch.as_tensor(np.asarray(params[name]), dtype=DTYPE))
            if name in velocity:
                self.velocity[name][...] = velocity[name]

    @torch.no_grad()
    def forward(self, U: torch.Tensor) -> torch.Tensor:
        """Outputs in [-1, 1] for normalised inputs ``U`` (N, n): shape (N, m)."""
        out, _ = _forward(self.W1, self.b1, self.W2, self.b2, U, self.alpha)
        return out

    def __call__(self, u: FloatArray) -> FloatArray:
        """Outputs in [-1, 1] for normalised inputs (n,) or (N, n), as numpy."""
        arr = np.asarray(u, dtype=np.float64)
        w1, c1, w2, c2 = self._arrays
        # the compiled loop: a step's single state costs far less than through torch
        if arr.ndim == 1:
            out = kernels.output(w1, c1, w2, c2, arr, self._inv_alpha)
        else:
            out = kernels.forward(w1, c1, w2, c2, np.ascontiguousarray(arr), self._inv_alpha)
        if not np.isfinite(out).all():  # never a NaN command: the guard answers the middle
            self.refused["outputs"] += 1
            out = np.where(np.isfinite(out), out, 0.0)
        return out

    def error(self, U: FloatArray, T: FloatArray, weights: FloatArray) -> FloatArray:
        """``sum_i weights_i / 2 (T_i - out_i)^2`` per axis (5-8, 6-1), for normalised
        inputs ``U`` (N, n) and targets ``T`` (N, m) divided by K: shape (m,)."""
        if U.shape[0] == 0:
            return np.zeros(self.m)
        w1, c1, w2, c2 = self._arrays
        return kernels.weighted_error(w1, c1, w2, c2, U, T, weights, self._inv_alpha)

    def train(self, U: FloatArray, T: FloatArray, weights: FloatArray, rate: FloatArray,
              pattern_by_pattern: bool, normalised: bool = False) -> None:
        """One epoch on patterns ``U`` (N, n) with normalised targets ``T`` (N, m).

        The error is ``sum_i weights_i / 2 (T_i - out_i)^2`` for each axis, descended with
        that axis's ``rate`` (m,), pattern by pattern or in one summed step. The arrays are
        float64 numpy arrays. An epoch given a non-finite number is not run, and one
        whose update leaves a weight non-finite is undone; both are counted in
        :attr:`refused`.
        """
        if U.shape[0] == 0:
            return
        v = self.velocity
        if pattern_by_pattern:
            # checks, epoch and undo in one compiled call: numpy's checks of these few
            # numbers cost more than the epoch's arithmetic
            moving = self.momentum > 0
            velocity = ((v["W1"], v["b1"], v["W2"], v["b2"]) if moving
                        else (_NONE3, _NONE2, _NONE2, _NONE1))
            done = kernels.train(*self._arrays, U, T, weights, rate, self._inv_alpha,
                                 normalised, float(self.momentum) if moving else 0.0, *velocity,
                                 self.slope_floor, self.secant)
            if done == kernels.REFUSED_INPUT:
                self.refused["targets"] += 1
            elif done == kernels.REFUSED_UPDATE:
                self.refused["updates"] += 1
            return
        if not (np.isfinite(T).all() and np.isfinite(U).all() and np.isfinite(weights).all()
                and np.isfinite(rate).all()):
            self.refused["targets"] += 1  # a non-finite number never reaches the weights
            return
        moved: tuple[FloatArray, ...] = ((v["W1"], v["b1"], v["W2"], v["b2"])
                                         if self.momentum > 0 else ())
        changed = (*self._arrays, *moved)
        kept = [a.copy() for a in changed]
        batched_step(self._arrays, U, T, weights, rate, self.alpha)
        if not all(np.isfinite(a).all() for a in changed):  # overflow: undo the epoch
            self.refused["updates"] += 1
            for a, old in zip(changed, kept, strict=True):
                a[...] = old
