"""The thesis's numbers, each named once with the equation it comes from.

Where the thesis leaves a value open, the value here was chosen by measurement;
the docstring of :class:`uwl.config.LearnerConfig` says how.
"""

from __future__ import annotations

#: Hidden neurons per network (5.3.1: one hidden layer of 10).
HIDDEN_NEURONS = 10
#: Slope of the hidden activation tanh(x / α) (5-9).
ACTIVATION_ALPHA = 0.3
#: β in the adaptive learning rate (5-10).
ADAPTIVE_BETA = 0.8
#: H_r, the reactive learning-rate limit (6-2).
REACTIVE_LIMIT = 0.5
#: β in the reactive learning rate (6-2).
REACTIVE_BETA = 0.2
#: α, the time weighting of the reactive error (6-1).
REACTIVE_DECAY = 0.2
#: c, the reactive window in steps (6-1).
REACTIVE_WINDOW = 10
#: H, the adaptive learning-rate limit (5-10). Not given by the thesis: chosen by a sweep
#: (docs/choices.md) for uwl's default, normalised steps.
ADAPTIVE_LIMIT = 3.0
#: H for the thesis's plain backpropagation steps, chosen by a sweep (docs/choices.md).
FAITHFUL_ADAPTIVE_LIMIT = 1.0
#: Initial weights for the plain steps, chosen by a sweep (docs/choices.md).
FAITHFUL_INIT_SCALE = 0.3
#: Initial output-layer weights (not in the thesis beyond "small random"), chosen on the
#: one-peak seeds whose field pointed into a wall from the first walk (docs/choices.md).
OUTPUT_INIT_SCALE = 0.03
#: Probe size as a share of K (not in the thesis), chosen by a sweep (docs/choices.md).
EXPLORATION = 0.3
