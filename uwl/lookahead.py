"""Acting on where the learnt field leads: a plan of a few steps on the plant's model.

A field learnt from the moves a learner made is as slow as those moves were: the rules
8-6 and 8-7 store the controls applied, and the first controls that found the way were
small. With ``lookahead`` (:class:`uwl.config.LearnerConfig`) the learner follows its own
field ``n`` steps ahead on the plant's model (8-5, ``x' = x + g(y, x)`` inside the box) and
applies the control that goes straight to where that leads, ``h(x, x_n - x)`` (the inverse
of 8-5), within a limit. The memory is given what the field asked for at ``x`` (its first
step), not the plan: stored plans would make the next field faster, its plan faster again,
until the field sits at its limit everywhere. Not in the thesis.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from uwl.checks import FloatArray, as_vector
from uwl.plant import Plant

Field = Callable[[FloatArray], FloatArray]
"""A control field: the state (n,) in, the control (m,) out."""


def plan(x: FloatArray, y: FloatArray, field: Field, plant: Plant, steps: int,
         limit: FloatArray) -> FloatArray:
    """The control that goes straight to where ``field`` leads from ``x`` in ``steps`` steps.

    Parameters
    ----------
    x
        The state (n,) the control is for.
    y
        The field's control at ``x`` (m,), the plan's first step.
    field
        The control field, asked at each later state of the plan.
    plant
        The plant whose model ``g`` (8-5) and inverse ``h`` the plan uses; it needs ``h``.
    steps
        Steps of the field followed on the model, at least 1; 1 gives ``y`` back, up to
        the model's box and the limit.
    limit
        The largest control per axis (m,): a plan that asks for more is shortened along
        its direction until its largest axis is at its limit.

    Returns
    -------
    FloatArray
        ``h(x, x_steps - x)``, shortened to within ``limit``.
    """
    # the model by hand, not plant.step: a plant's step may drive a robot, simulated or real
    z, control = x, y
    for k in range(steps):
        z, _ = plant.confine(z + as_vector("g(y, x)", plant.g(control, z), plant.n))
        if k + 1 < steps:
            control = field(z)
    return shortened(as_vector("h(x, dx)", plant.h(x, plant.difference(x, z)), plant.m),
                     limit)


def shortened(control: FloatArray, limit: FloatArray) -> FloatArray:
    """``control`` shortened along its direction until its largest axis is within ``limit``.

    Parameters
    ----------
    control
        A control (m,).
    limit
        The largest control per axis (m,), each above 0.

    Returns
    -------
    FloatArray
        ``control`` itself where every axis is within its limit, else ``control / over``
        with ``over`` the largest ``|control_i| / limit_i``.
    """
    # along its direction, not per axis: a clipped axis would turn the move
    over = float(np.max(np.abs(control) / limit))
    return control / over if over > 1.0 else control
