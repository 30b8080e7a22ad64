"""The controller: one small feedforward network per control axis, in torch (5.3).

Each axis network has one hidden layer (10 neurons) with activation tanh(a / α), α = 0.3
(5-9), and a tanh output in [-1, 1] that the learner scales by the axis limit K. Inputs are
the state normalised to [-1, 1] over the state box (the thesis does not say how it scaled
them). The m networks are independent; their weights are stored stacked, one slice per
axis, so that one call evaluates or trains all of them.

Backpropagation is written out (5-3, 5-4) rather than left to autograd: for networks this
small, autograd's bookkeeping costs more than the arithmetic. The batched step and
:meth:`AxisNetworks.forward` are torch; the incremental epoch, the weighted error and
``AxisNetworks.__call__`` (what the learner acts and draws surfaces with) are the compiled
loops of :mod:`uwl.kernels`. Tests check both against autograd.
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


def _batched_step(W1: torch.Tensor, b1: torch.Tensor, W2: torch.Tensor, b2: torch.Tensor,
                  U: torch.Tensor, T: torch.Tensor, w: torch.Tensor, lr: torch.Tensor,
                  alpha: float) -> None:
    # One step down the summed gradient of sum_i w_i/2 (t_i - o_i)^2, per axis rate lr (m,).
    out, hidden = _forward(W1, b1, W2, b2, U, alpha)
    d2 = (T - out) * (1.0 - out * out) * w.unsqueeze(1)          # output delta (5-4), (N, m)
    d1 = d2.unsqueeze(2) * W2 * (1.0 - hidden * hidden) / alpha  # hidden delta (5-4), (N, m, H)
    W2.add_(lr.unsqueeze(1) * torch.einsum("Nm,Nmh->mh", d2, hidden))
    b2.add_(lr * d2.sum(0))
    W1.add_(lr.view(-1, 1, 1) * torch.einsum("Nmh,Nn->mhn", d1, U))
    b1.add_(lr.unsqueeze(1) * d1.sum(0))


_NONE1, _NONE2, _NONE3 = np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0, 0))
"""Empty velocities for the compiled epoch when there is no momentum."""


def _pattern_epoch(W1: torch.Tensor, b1: torch.Tensor, W2: torch.Tensor, b2: torch.Tensor,
                   U: torch.Tensor, T: torch.Tensor, w: torch.Tensor, lr: torch.Tensor,
                   alpha: float, normalised: bool = False, momentum: float = 0.0,
                   velocity: tuple[np.ndarray, ...] | None = None) -> None:
    # Incremental backpropagation: the weights change after every pattern (5-3). The loop
    # is compiled (uwl.kernels) and works on numpy views that share the tensors' memory, so
    # the tensors are updated in place.
    if velocity is None or momentum <= 0.0:
        momentum = 0.0
        velocity = (_NONE3, _NONE2, _NONE2, _NONE1)
    v1, u1, v2, u2 = velocity
    kernels.pattern_epoch(W1.numpy(), b1.numpy(), W2.numpy(), b2.numpy(),
                          np.ascontiguousarray(U.numpy()), np.ascontiguousarray(T.numpy()),
                          np.ascontiguousarray(w.numpy()), np.ascontiguousarray(lr.numpy()),
                          1.0 / alpha, normalised, momentum, v1, u1, v2, u2)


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
        self.momentum = 0.0
        """μ of the heavy-ball step, pattern by pattern only; 0 (the thesis) for none."""
        self.velocity = {k: np.zeros(v.shape) for k, v in self.parameters().items()}
        """The last weight change of each parameter, which momentum carries on."""

    def parameters(self) -> dict[str, torch.Tensor]:
        """The weights by name (views, not copies)."""
        return {"W1": self.W1, "b1": self.b1, "W2": self.W2, "b2": self.b2}

    def load(self, params: dict[str, np.ndarray]) -> None:
        """Overwrite the weights from arrays of the same shapes."""
        for name, tensor in self.parameters().items():
            value = torch.as_tensor(np.asarray(params[name]), dtype=DTYPE)
            if value.shape != tensor.shape:
                raise ValueError(f"weight {name} has shape {tuple(value.shape)}, "
                                 f"expected {tuple(tensor.shape)}")
            tensor.copy_(value)

    @torch.no_grad()
    def forward(self, U: torch.Tensor) -> torch.Tensor:
        """Outputs in [-1, 1] for normalised inputs ``U`` (N, n): shape (N, m)."""
        out, _ = _forward(self.W1, self.b1, self.W2, self.b2, U, self.alpha)
        return out

    def __call__(self, u: FloatArray) -> FloatArray:
        """Outputs in [-1, 1] for normalised inputs (n,) or (N, n), as numpy."""
        arr = np.asarray(u, dtype=np.float64)
        # the compiled loop: a step's single state costs far less than through torch
        res = kernels.forward(self.W1.numpy(), self.b1.numpy(), self.W2.numpy(),
                              self.b2.numpy(), np.ascontiguousarray(np.atleast_2d(arr)),
                              1.0 / self.alpha)
        return res[0] if arr.ndim == 1 else res

    @torch.no_grad()
    def train(self, U: torch.Tensor, T: torch.Tensor, weights: torch.Tensor,
              rate: torch.Tensor, pattern_by_pattern: bool, normalised: bool = False) -> None:
        """One epoch on patterns ``U`` (N, n) with normalised targets ``T`` (N, m).

        The error is ``sum_i weights_i / 2 (T_i - out_i)^2`` for each axis, descended with
        that axis's ``rate`` (m,), pattern by pattern or in one summed step.
        """
        if U.shape[0] == 0:
            return
        if pattern_by_pattern:
            v = self.velocity
            velocity = ((v["W1"], v["b1"], v["W2"], v["b2"]) if self.momentum > 0 else None)
            _pattern_epoch(self.W1, self.b1, self.W2, self.b2, U, T, weights, rate, self.alpha,
                           normalised, self.momentum, velocity)
        else:
            _batched_step(self.W1, self.b1, self.W2, self.b2, U, T, weights, rate, self.alpha)
