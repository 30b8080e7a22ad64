"""Tests for :mod:`uwl.learner`: the two verbs ``act`` and ``observe``.

Covers the choice of data-selection rule on the social plant (8-6, 8-7 with
``h(x, dx) = dx``, and 6-3, 6-4 for clicks), the errors and rates the threads report
inside a step (5-8, 5-10, 6-1, 6-2), the forward pass through the state normalisation
(5-9), bad input, and seeding.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from plants.social import SocialPositioning
from uwl import Learner, LearnerConfig, RewardTeacher, UwlInputError
from uwl.memory import Update
from uwl.plant import Plant

K = 500.0


class NoInverse(Plant):
    """A 2-D integrator without an inverse model."""

    has_inverse = False

    def __init__(self) -> None:
        super().__init__([-1500.0, -1500.0], [1500.0, 1500.0], [K, K])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64)

    def reward(self, x: np.ndarray) -> float:
        return 0.5


# -- rule selection on the social plant ---------------------------------------------------
def test_observe_primary_8_6_on_social(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    teacher = RewardTeacher(social.reward)
    x, y = np.array([-550.0, 600.0]), np.array([-350.0, 0.0])
    x_next, _ = social.step(x, y)                       # [-900, 600], the peak's centre
    dR = teacher.feedback(x, x_next)                    # r: 6/9 -> 1, ΔR = 3/9
    assert dR == pytest.approx(1 / 3)
    m = learner.observe(x, y, x_next, dR)
    # x̂ = floor(([-550, 600] + 1500) / 50) = (19, 42): μt(x̂) = y, Δrt(x̂) = 1/3
    assert m.updates == (Update(0, (19, 42), "8-6", None, (-350.0, 0.0), dR),)
    assert m.memory_size == 1 and m.step == 0 and learner.step == 1
    # same cell, ΔR = 0.2 is not > 1/3: no change
    m = learner.observe([-540.0, 610.0], [-100.0, 0.0], [-640.0, 610.0], 0.2)
    assert m.updates == ()
    assert np.array_equal(learner.memory.target((19, 42)), [-350.0, 0.0])
    # same cell, ΔR = 0.5 > 1/3: replaced
    m = learner.observe([-540.0, 610.0], [-100.0, 0.0], [-640.0, 610.0], 0.5)
    assert m.updates == (Update(2, (19, 42), "8-6", (-350.0, 0.0), (-100.0, 0.0), 0.5),)


def test_observe_secondary_8_7_on_social(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    teacher = RewardTeacher(social.reward)
    x, y = np.array([-900.0, 600.0]), np.array([350.0, 0.0])
    x_next, _ = social.step(x, y)                       # [-550, 600]
    dR = teacher.feedback(x, x_next)                    # 1 -> 6/9: ΔR = -3/9
    m = learner.observe(x, y, x_next, dR)
    # 8-7 at x̂' = (19, 42): μt = h(x', x - x') = x - x' = -y = [-350, 0], Δrt = 3/9
    assert m.updates == (Update(0, (19, 42), "8-7", None, (-350.0, 0.0), -dR),)
    assert learner.memory.target((12, 42)) is None      # nothing at x̂ (no 8-6)
    # a smaller loss into the same cell does not replace it: 0.2 is not > 1/3
    m = learner.observe([-800.0, 600.0], [260.0, 10.0], [-540.0, 610.0], -0.2)
    assert m.updates == ()
    # a larger one does: 0.5 > 1/3, target -[260, 10]
    m = learner.observe([-800.0, 600.0], [260.0, 10.0], [-540.0, 610.0], -0.5)
    assert m.updates == (Update(2, (19, 42), "8-7", (-350.0, 0.0), (-260.0, -10.0), 0.5),)


def test_secondary_target_undoes_the_real_move_at_a_wall(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    x, y = np.array([1480.0, 0.0]), np.array([100.0, 0.0])
    x_next, wall = social.step(x, y)                    # stopped at the wall, x' = [1500, 0]
    assert wall and np.array_equal(x_next, [1500.0, 0.0])
    m = learner.observe(x, y, x_next, -0.1)
    # h(x', x - x') = [-20, 0], not -y = [-100, 0]; x̂' = (59, 30)
    assert m.updates == (Update(0, (59, 30), "8-7", None, (-20.0, 0.0), 0.1),)


def test_zero_feedback_selects_nothing(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    m = learner.observe([0.0, 0.0], [10.0, 10.0], [10.0, 10.0], 0.0)
    assert m.updates == () and len(learner.memory) == 0


def test_binary_feedback_rules_6_3_and_6_4(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(binary_feedback=True), seed=0)
    # 6-3: ΔR = 1 at x = [-550, 600] -> μt((19, 42)) = y
    m = learner.observe([-550.0, 600.0], [-350.0, 0.0], [-900.0, 600.0], 1)
    assert [(u.rule, u.cell, u.old_target, u.new_target) for u in m.updates] == \
        [("6-3", (19, 42), None, (-350.0, 0.0))]
    # another reward in the same cell: the latest wins, no gain check
    m = learner.observe([-540.0, 610.0], [-50.0, 5.0], [-590.0, 615.0], 1)
    assert [(u.rule, u.old_target, u.new_target) for u in m.updates] == \
        [("6-3", (-350.0, 0.0), (-50.0, 5.0))]
    # 6-4: ΔR = -1 -> μt(x̂') = -y at x̂' = floor(([-560, 600] + 1500) / 50) = (18, 42)
    m = learner.observe([-900.0, 600.0], [340.0, 0.0], [-560.0, 600.0], -1)
    assert [(u.rule, u.cell, u.new_target) for u in m.updates] == \
        [("6-4", (18, 42), (-340.0, 0.0))]
    # a second penalty into the same cell wins too
    m = learner.observe([-900.0, 610.0], [330.0, -10.0], [-570.0, 600.0], -1)
    assert [(u.rule, u.cell, u.new_target) for u in m.updates] == \
        [("6-4", (18, 42), (-330.0, 10.0))]
    m = learner.observe([0.0, 0.0], [10.0, 10.0], [10.0, 10.0], 0)
    assert m.updates == ()
    assert len(learner.memory) == 2


def test_no_secondary_rule_without_h_or_reverse_undo() -> None:
    plant = NoInverse()
    learner = Learner(plant, LearnerConfig(reverse_undo=False), seed=0)
    assert learner.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], -0.5).updates == ()
    up = learner.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], 0.5).updates
    assert [u.rule for u in up] == ["8-6"]
    clicks = Learner(plant, LearnerConfig(binary_feedback=True, reverse_undo=False), seed=0)
    assert clicks.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], -1).updates == ()


def test_reverse_undo_without_h() -> None:
    # rule 8-7 without h: the move (100, -20) from (0, 0) to (100, -20) lost 0.5, so the
    # cell of (100, -20) gets the reverse move (-100, 20) with gain 0.5
    plant = NoInverse()
    learner = Learner(plant, seed=0)
    up = learner.observe([0.0, 0.0], [100.0, -20.0], [100.0, -20.0], -0.5).updates
    assert [(u.rule, u.cell, u.new_target, u.gain) for u in up] == \
        [("8-7", learner.memory.cell(np.array([100.0, -20.0])), (-100.0, 20.0), 0.5)]
    clicks = Learner(plant, LearnerConfig(binary_feedback=True), seed=0)
    up = clicks.observe([0.0, 0.0], [100.0, 0.0], [100.0, 0.0], -1).updates
    assert [(u.rule, u.new_target) for u in up] == [("6-4", (-100.0, 0.0))]


def test_secondary_rule_can_be_switched_off(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(secondary_rule=False), seed=0)
    assert learner.observe([-900.0, 600.0], [350.0, 0.0], [-550.0, 600.0], -0.3).updates == ()


# -- the network through the learner (5-9) ---------------------------------------------------
def test_act_is_the_network_on_the_normalised_state(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(hidden=1), seed=0)
    learner.networks.load({
        "W1": np.array([[[0.6, 0.0]], [[0.0, 0.3]]]),
        "b1": np.array([[0.0], [0.15]]),
        "W2": np.array([[1.0], [-2.0]]),
        "b2": np.array([0.0, 0.1]),
    })
    # x = [750, -750] in the box ±1500 -> u = [0.5, -0.5]
    # axis 0: a = 0.6 * 0.5 = 0.3, h = tanh(0.3 / 0.3) = 0.761594, y = 500 tanh(0.761594)
    #         = 500 * 0.642015 = 321.007
    # axis 1: a = 0.3 * -0.5 + 0.15 = 0, h = 0, y = 500 tanh(0.1) = 500 * 0.099668 = 49.834
    y = learner.act([750.0, -750.0])
    assert y.shape == (2,)
    assert y[0] == pytest.approx(321.007, abs=1e-3)
    assert y[1] == pytest.approx(49.834, abs=1e-3)
    assert y[0] == pytest.approx(K * math.tanh(math.tanh(1.0)), rel=1e-12)
    out = learner.output([[750.0, -750.0], [0.0, 0.0]])
    assert np.array_equal(out[0], y)
    # x = [0, 0] -> u = 0: axis 0 gives 0, axis 1 gives 500 tanh(-2 tanh(0.5) + 0.1)
    assert out[1, 0] == pytest.approx(0.0, abs=1e-12)
    assert out[1, 1] == pytest.approx(K * math.tanh(-2 * math.tanh(0.5) + 0.1), rel=1e-12)


def test_act_does_not_change_the_learner(social: SocialPositioning, assert_same_state) -> None:
    learner = Learner(social, seed=0)
    learner.observe([-550.0, 600.0], [-350.0, 0.0], [-900.0, 600.0], 0.3)
    before = learner.state_dict()
    learner.act([100.0, 100.0])
    learner.output([[0.0, 0.0]])
    assert_same_state(before, learner.state_dict())


# -- the threads inside a step ----------------------------------------------------------------
def test_adaptive_error_5_8_at_cell_centres(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(system="A", adaptive_limit=1.0), seed=0)
    x, y = np.array([-560.0, 610.0]), np.array([-100.0, 20.0])
    centre = learner.memory.centre(learner.memory.cell(x))
    assert np.array_equal(centre, [-575.0, 625.0])     # cell (18, 42)
    out_c = learner.output([centre])[0] / K
    out_x = learner.output([x])[0] / K
    m = learner.observe(x, y, [-660.0, 630.0], 0.2)
    # Ea = 1/2 ((μt - μ̃(x̂)) / K)^2 over the one stored pattern, evaluated at the centre
    expected = 0.5 * (y / K - out_c) ** 2
    assert m.adaptive.patterns == 1
    assert np.allclose(m.adaptive.error, expected, rtol=1e-12, atol=0)
    assert not np.allclose(m.adaptive.error, 0.5 * (y / K - out_x) ** 2, rtol=1e-6, atol=0)
    # ηa = H (1 - exp(-β sqrt(Ea / 1))) with H = 1, β = 0.8
    assert np.allclose(m.adaptive.rate, 1.0 - np.exp(-0.8 * np.sqrt(expected)), rtol=1e-12)
    assert m.reactive.patterns == 0 and np.all(np.isnan(m.reactive.error))  # System A


def test_reactive_error_6_1_at_visited_states(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(system="R"), seed=0)
    x0, y0 = np.array([-560.0, 610.0]), np.array([-100.0, 20.0])
    out0 = learner.output([x0])[0] / K
    m = learner.observe(x0, y0, [-660.0, 630.0], 0.2)
    # k = 0, t = 0, c = 10, α = 0.2: weight exp(-0.2 (0 - 10 - 0)) = e^2;
    # Er = 1/2 e^2 ((y0 - μ̃(x0)) / K)^2, the network at the visited x0, not the centre
    expected = 0.5 * math.exp(2.0) * (y0 / K - out0) ** 2
    assert m.reactive.patterns == 1
    assert np.allclose(m.reactive.error, expected, rtol=1e-12, atol=0)
    assert np.allclose(m.reactive.rate, 0.5 * (1 - np.exp(-0.2 * np.sqrt(expected))),
                       rtol=1e-12)
    assert m.adaptive.patterns == 0 and np.all(np.isnan(m.adaptive.error))  # System R
    # k = 1: x0 (t = 0) weighs exp(-0.2 (1 - 10 - 0)) = e^1.8, x1 (t = 1) weighs e^2
    x1, y1 = np.array([-400.0, 300.0]), np.array([50.0, 50.0])
    out = learner.output([x0, x1]) / K
    m = learner.observe(x1, y1, [-350.0, 350.0], 0.1)
    expected = 0.5 * (math.exp(1.8) * (y0 / K - out[0]) ** 2
                      + math.exp(2.0) * (y1 / K - out[1]) ** 2)
    assert m.reactive.patterns == 2
    assert np.allclose(m.reactive.error, expected, rtol=1e-12, atol=0)


def test_reactive_window_holds_c_plus_one_steps(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(system="R", reactive_window=2), seed=0)
    counts = []
    for t in range(5):  # each step rewarded in a new cell
        x = np.array([-1000.0 + 200.0 * t, 0.0])
        m = learner.observe(x, [10.0, 0.0], x + np.array([10.0, 0.0]), 0.1)
        counts.append(m.reactive.patterns)
    # window [k - 2, k]: 1, 2, 3, then 3, 3
    assert counts == [1, 2, 3, 3, 3]
    # a step in a cell without data adds nothing to the window's patterns
    m = learner.observe([1000.0, 1000.0], [0.0, 0.0], [1000.0, 1000.0], 0.0)
    assert m.reactive.patterns == 2


def test_both_threads_run_in_system_ar(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    m = learner.observe([-560.0, 610.0], [-100.0, 20.0], [-660.0, 630.0], 0.2)
    assert m.adaptive.patterns == 1 and m.reactive.patterns == 1
    assert np.all(np.isfinite(m.adaptive.error)) and np.all(np.isfinite(m.reactive.error))


def test_learning_moves_the_output_towards_the_target(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(system="A"), seed=0)
    x, y = np.array([-575.0, 625.0]), np.array([-300.0, 200.0])
    before = np.abs(learner.act(x) - y)
    for _ in range(5):
        learner.observe(x, y, x + y, 0.3)
    assert np.all(np.abs(learner.act(x) - y) < before)


def test_memory_resolution_comes_from_the_plant(social: SocialPositioning) -> None:
    assert np.array_equal(Learner(social).memory.width, [50.0, 50.0])
    assert np.array_equal(Learner(social, resolution=10).memory.width, [300.0, 300.0])


# -- bad input ----------------------------------------------------------------------------------
X, Y, XN, D = [-500.0, 600.0], [50.0, 0.0], [-450.0, 600.0], 0.1
NAN = math.nan

ACT_CASES = {
    "nan": ([NAN, 0.0], "nan"),
    "inf": ([0.0, math.inf], "inf"),
    "shape": ([0.0, 0.0, 0.0], r"\(3,\)"),
    "scalar": (1.0, r"\(\)"),
    "outside": ([2000.0, 0.0], "2000"),
    "text": ("abc", "abc"),
}

OBSERVE_CASES = {
    "x-nan": (([NAN, 600.0], Y, XN, D), "nan"),
    "y-nan": ((X, [NAN, 0.0], XN, D), "nan"),
    "x_next-nan": ((X, Y, [0.0, NAN], D), "nan"),
    "dR-nan": ((X, Y, XN, NAN), "nan"),
    "x-shape": (([1.0, 2.0, 3.0], Y, XN, D), r"\(3,\)"),
    "y-shape": ((X, [1.0], XN, D), r"\(1,\)"),
    "x_next-shape": ((X, Y, [[1.0, 2.0]], D), r"\(1, 2\)"),
    "x-outside": (([-1600.0, 0.0], Y, XN, D), "-1600"),
    "x_next-outside": ((X, Y, [0.0, 1501.0], D), "1501"),
    "y-over-limit": ((X, [600.0, 0.0], XN, D), "600"),
    "y-under-limit": ((X, [0.0, -500.5], XN, D), "-500.5"),
    "dR-high": ((X, Y, XN, 1.5), "1.5"),
    "dR-low": ((X, Y, XN, -2.0), "-2"),
    "dR-text": ((X, Y, XN, "up"), "up"),
}

BINARY_CASES = {"half": 0.5, "two": 2.0, "minus-half": -0.5, "nan": NAN}


def used_learner(plant: SocialPositioning, config: LearnerConfig | None = None) -> Learner:
    """A learner with some memory, a window and trained weights."""
    learner = Learner(plant, config, seed=1)
    binary = learner.config.binary_feedback
    for t in range(4):
        x = np.array([-700.0 + 40.0 * t, 600.0])
        learner.observe(x, [-40.0, 0.0], x - [40.0, 0.0], 1 if binary else 0.1)
    learner.observe([-900.0, 600.0], [300.0, 0.0], [-600.0, 600.0], -1 if binary else -0.2)
    return learner


@pytest.mark.parametrize("case", list(ACT_CASES), ids=list(ACT_CASES))
def test_act_rejects_bad_state(social: SocialPositioning, assert_same_state,
                               case: str) -> None:
    value, pattern = ACT_CASES[case]
    learner = used_learner(social)
    before = learner.state_dict()
    with pytest.raises(UwlInputError, match=pattern):
        learner.act(value)
    assert_same_state(before, learner.state_dict())


@pytest.mark.parametrize("case", list(OBSERVE_CASES), ids=list(OBSERVE_CASES))
def test_observe_rejects_bad_input_and_changes_nothing(social: SocialPositioning,
                                                       assert_same_state, case: str) -> None:
    args, pattern = OBSERVE_CASES[case]
    learner = used_learner(social)
    before = learner.state_dict()
    with pytest.raises(UwlInputError, match=pattern):
        learner.observe(*args)
    assert_same_state(before, learner.state_dict())
    # and it still works afterwards, exactly like an untouched twin
    twin = used_learner(social)
    assert learner.observe(X, Y, XN, D).updates == twin.observe(X, Y, XN, D).updates
    assert_same_state(twin.state_dict(), learner.state_dict())


@pytest.mark.parametrize("case", list(BINARY_CASES), ids=list(BINARY_CASES))
def test_binary_learner_rejects_graded_feedback(social: SocialPositioning, assert_same_state,
                                                case: str) -> None:
    value = BINARY_CASES[case]
    learner = used_learner(social, LearnerConfig(binary_feedback=True))
    before = learner.state_dict()
    with pytest.raises(UwlInputError, match=str(value).replace("-", r"\-")):
        learner.observe(X, Y, XN, value)
    assert_same_state(before, learner.state_dict())


def test_output_rejects_bad_shape(social: SocialPositioning) -> None:
    with pytest.raises(UwlInputError, match=r"\(2,\)"):
        Learner(social).output([1.0, 2.0])


@pytest.mark.parametrize("field,value", [
    ("system", "B"), ("epoch", "minibatch"), ("hidden", 0), ("reactive_window", -1),
    ("activation_alpha", 0.0), ("init_scale", -1.0), ("output_init_scale", 0.0),
    ("adaptive_limit", -0.5),
    ("reactive_beta", math.nan), ("exploration", -0.1), ("exploration_after", -1),
    ("exploration_backoff", 0.5),
])
def test_config_rejects_bad_values(field: str, value: object) -> None:
    with pytest.raises(UwlInputError, match=field):
        LearnerConfig(**{field: value})


def test_config_round_trips_and_rejects_unknown_keys() -> None:
    cfg = LearnerConfig(system="R", epoch="batched", adaptive_limit=0.4)
    assert LearnerConfig.from_dict(cfg.to_dict()) == cfg
    with pytest.raises(UwlInputError, match="colour"):
        LearnerConfig.from_dict({"colour": 1})
    assert cfg.reactive and not cfg.adaptive
    assert LearnerConfig().adaptive and LearnerConfig().reactive


# -- ties and exploration -----------------------------------------------------------------------
def test_replace_ties_reaches_the_memory(social: SocialPositioning) -> None:
    learner = Learner(social, LearnerConfig(replace_ties=True), seed=0)
    assert learner.memory.replace_ties
    learner.observe([-550.0, 600.0], [-350.0, 0.0], [-900.0, 600.0], 0.3)
    m = learner.observe([-540.0, 610.0], [-100.0, 0.0], [-640.0, 610.0], 0.3)
    assert [(u.rule, u.old_target, u.new_target) for u in m.updates] == \
        [("8-6", (-350.0, 0.0), (-100.0, 0.0))]
    assert Learner(social).memory.replace_ties  # uwl's default
    assert not Learner(social, LearnerConfig.faithful()).memory.replace_ties


def test_quiet_counts_steps_without_feedback(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    quiet = []
    for dR in (0.0, 0.0, 0.1, 0.0, -0.1, 0.0, 0.0):
        learner.observe([0.0, 0.0], [10.0, 0.0], [10.0, 0.0], dR)
        quiet.append(learner.prober.quiet)
    assert quiet == [1, 2, 0, 1, 0, 1, 2]


def test_exploration_after_quiet_steps(social: SocialPositioning) -> None:
    cfg = LearnerConfig(exploration=0.2, exploration_after=2, probe="random", probe_steps=1)
    learner = Learner(social, cfg, seed=3)
    x = np.array([1000.0, -1000.0])  # the flat area: ΔR = 0
    for _ in range(2):  # quiet 0, then 1: no exploration yet
        assert np.array_equal(learner.act(x), learner.output([x])[0])
        learner.observe(x, [0.0, 0.0], x, 0.0)
    assert learner.prober.quiet == 2
    noisy = [learner.act(x) for _ in range(20)]
    plain = learner.output([x])[0]
    assert all(not np.array_equal(y, plain) for y in noisy)
    assert all(np.all(np.abs(y) <= K) for y in noisy)
    # the noise has a standard deviation of 0.2 K = 100 mm: its spread is of that size
    spread = np.std(np.array(noisy) - plain)
    assert 40.0 < spread < 200.0
    # the same seed draws the same moves
    twin = Learner(social, cfg, seed=3)
    for _ in range(2):
        twin.act(x)
        twin.observe(x, [0.0, 0.0], x, 0.0)
    assert np.array_equal(twin.act(x), noisy[0])
    # feedback stops the exploring
    learner.observe(x, [0.0, 0.0], x, 0.1)
    assert np.array_equal(learner.act(x), learner.output([x])[0])


def test_faithful_config_never_probes(social: SocialPositioning, assert_same_state) -> None:
    learner = Learner(social, LearnerConfig.faithful(), seed=0)
    x = np.array([1000.0, -1000.0])
    for _ in range(15):
        learner.observe(x, [0.0, 0.0], x, 0.0)
    before = learner.state_dict()
    assert np.array_equal(learner.act(x), learner.output([x])[0])
    assert_same_state(before, learner.state_dict())


def test_default_config_probes_after_quiet_steps(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    x = np.array([1000.0, -1000.0])
    wait = learner.config.exploration_after
    for _ in range(wait - 1):
        assert not learner.observe(x, [0.0, 0.0], x, 0.0).probe
    assert np.array_equal(learner.act(x), learner.output([x])[0])   # not quiet long enough
    learner.observe(x, [0.0, 0.0], x, 0.0)
    probe = learner.act(x)
    # the default probe: 0.3 K = 150 mm along the first axis, in place of the output
    assert np.array_equal(probe, [150.0, 0.0])
    assert learner.observe(x, probe, x, 0.0).probe  # the step says it was a probe
    assert learner.probe_wait(x) == wait  # one direction of four tried: no longer wait yet


def test_axis_probes_take_turns_and_back_off_per_cell(social: SocialPositioning) -> None:
    # wait 2 quiet steps, then try +x, -x, +y, -y (0.2 K = 100 mm); when all four found
    # nothing better, the wait in that cell doubles; elsewhere it does not
    cfg = LearnerConfig(exploration=0.2, exploration_after=2, probe="axes", probe_block=1,
                        probe_steps=1)
    learner = Learner(social, cfg, seed=0)
    x = np.array([1000.0, -1000.0])  # the flat area: ΔR = 0
    probes = []
    for _ in range(4):
        for _ in range(2):
            learner.act(x)
            learner.observe(x, [0.0, 0.0], x, 0.0)
        probes.append(learner.act(x).tolist())
        learner.observe(x, [0.0, 0.0], x, 0.0)
    assert probes == [[100.0, 0.0], [-100.0, 0.0], [0.0, 100.0], [0.0, -100.0]]
    assert learner.probe_wait(x) == 4 and learner.probe_wait([-1000.0, 1000.0]) == 2
    # a probe that finds better resets that cell's wait and keeps its direction
    for _ in range(4):
        learner.act(x)
        learner.observe(x, [0.0, 0.0], x, 0.0)
    assert learner.act(x).tolist() == [100.0, 0.0]
    learner.observe(x, [100.0, 0.0], np.array([1100.0, -1000.0]), 0.1)
    assert learner.probe_wait(x) == 2
    for _ in range(2):
        learner.act(x)
        learner.observe(x, [0.0, 0.0], x, 0.0)
    assert learner.act(x).tolist() == [100.0, 0.0]


def test_probe_state_survives_a_checkpoint(social: SocialPositioning, tmp_path) -> None:
    cfg = LearnerConfig(exploration=0.2, exploration_after=1)
    learner = Learner(social, cfg, seed=0)
    x = np.array([1000.0, -1000.0])
    for _ in range(9):
        learner.observe(x, learner.act(x), x, 0.0)
    learner.act(x)
    learner.save(tmp_path / "l.npz")
    twin = Learner.load(tmp_path / "l.npz", social)
    assert twin.prober.fails == learner.prober.fails and twin.prober.turn == learner.prober.turn
    for _ in range(12):
        a, b = learner.act(x), twin.act(x)
        assert np.array_equal(a, b)
        learner.observe(x, a, x, 0.0)
        twin.observe(x, b, x, 0.0)


def test_bad_state_does_not_draw_exploration(social: SocialPositioning,
                                             assert_same_state) -> None:
    learner = Learner(social, LearnerConfig(exploration=0.2, exploration_after=0), seed=0)
    before = learner.state_dict()
    with pytest.raises(UwlInputError, match="nan"):
        learner.act([NAN, 0.0])
    assert_same_state(before, learner.state_dict())


# -- seeding --------------------------------------------------------------------------------------
def test_same_seed_same_numbers(social: SocialPositioning, drive, assert_same_state,
                                assert_same_measurement) -> None:
    teacher = RewardTeacher(social.reward)
    start = [-400.0, 700.0]
    runs = [drive(Learner(social, seed=5), social, teacher, start, 25) for _ in range(2)]
    (ya, ma, xa), (yb, mb, xb) = runs
    for a, b in zip(ya, yb, strict=True):
        assert np.array_equal(a, b)
    for a, b in zip(ma, mb, strict=True):
        assert_same_measurement(a, b)
    assert np.array_equal(xa, xb)
    assert sum(len(m.updates) for m in ma) > 0  # the run did learn something
    la, lb = Learner(social, seed=5), Learner(social, seed=5)
    drive(la, social, teacher, start, 10)
    drive(lb, social, teacher, start, 10)
    assert_same_state(la.state_dict(), lb.state_dict())
    other = Learner(social, seed=6)
    assert not np.array_equal(other.act(start), Learner(social, seed=5).act(start))


def test_window_does_not_alias_the_callers_array(social: SocialPositioning) -> None:
    learner = Learner(social, seed=0)
    x = np.array([-560.0, 610.0])
    learner.observe(x, [-100.0, 20.0], [-660.0, 630.0], 0.2)
    saved = learner.state_dict()[1]["window_states"].copy()
    x += [1000.0, -1000.0]  # the caller reuses its buffer for the next state
    assert np.array_equal(learner.state_dict()[1]["window_states"], saved)


# -- credit for late clicks (credit_weights) --------------------------------------------------
def test_late_clicks_credit_the_moves_before(social: SocialPositioning) -> None:
    # delay 0 half as likely as delay 1: the move before the click gets it whole, the move
    # the click is heard on half; cells are floor((x + 1500) / 50)
    cfg = LearnerConfig(binary_feedback=True, credit_weights=(0.5, 1.0))
    learner = Learner(social, cfg, seed=0)
    assert learner.observe([-550.0, 600.0], [100.0, 0.0], [-450.0, 600.0], 0).updates == ()
    m = learner.observe([-450.0, 600.0], [50.0, 20.0], [-400.0, 620.0], 1)
    assert [(u.rule, u.cell, u.old_target, u.new_target) for u in m.updates] == \
        [("6-3", (19, 42), None, (100.0, 0.0)), ("6-3", (21, 42), None, (50.0, 20.0))]
    m = learner.observe([-400.0, 620.0], [-50.0, 0.0], [-450.0, 620.0], 1)
    assert [(u.cell, u.new_target) for u in m.updates] == \
        [((21, 42), (50.0, 20.0)), ((22, 42), (-50.0, 0.0))]
    # a half share moves (21, 42)'s target half way: (50, 20) + 0.5 ((10, 0) - (50, 20))
    m = learner.observe([-450.0, 620.0], [10.0, 0.0], [-440.0, 620.0], 1)
    assert [(u.cell, u.old_target, u.new_target) for u in m.updates] == \
        [((22, 42), (-50.0, 0.0), (-50.0, 0.0)), ((21, 42), (50.0, 20.0), (30.0, 10.0))]
    # a new walk: the move does not start where the last ended, so only it is credited
    m = learner.observe([0.0, 0.0], [5.0, 5.0], [5.0, 5.0], 1)
    assert [(u.cell, u.new_target) for u in m.updates] == [((30, 30), (5.0, 5.0))]
    # 6-4 for both: undo [5, 5] -> [0, 0] whole at (30, 30), then half of the undo of
    # [5, 5] -> [15, 5] at (30, 30) too: (-5, -5) + 0.5 ((-10, 0) - (-5, -5)) = (-7.5, -2.5)
    m = learner.observe([5.0, 5.0], [10.0, 0.0], [15.0, 5.0], -1)
    assert [(u.rule, u.cell, u.new_target) for u in m.updates] == \
        [("6-4", (30, 30), (-5.0, -5.0)), ("6-4", (30, 30), (-7.5, -2.5))]


def test_credit_weights_default_to_the_thesis_rule() -> None:
    assert LearnerConfig().credit_weights == (1.0,)
    assert LearnerConfig.faithful().credit_weights == (1.0,)
    assert LearnerConfig.from_dict({"credit_weights": [0.5, 1]}).credit_weights == (0.5, 1.0)
    # left out of the cache key at the thesis's rule, so older reports' keys stay the same
    assert "credit_weights" not in LearnerConfig().cache_key()
    late = LearnerConfig(credit_weights=(0.0, 1.0, 1.0))
    assert LearnerConfig.from_dict(late.to_dict()) == late
    for bad in ((), (0.0, 0.0), (1.0, -0.5), (math.nan,)):
        with pytest.raises(UwlInputError, match="credit_weights"):
            LearnerConfig(credit_weights=bad)


def test_penalties_heard_on_one_move_and_evidence_per_cell(social: SocialPositioning) -> None:
    # cells are floor((x + 1500) / 50); the window credits delays 0 and 1 alike
    cfg = LearnerConfig(binary_feedback=True, credit_weights=(1.0, 1.0), click_evidence=4.0,
                        penalty_credit="heard")
    learner = Learner(social, cfg, seed=0)
    learner.observe([-550.0, 600.0], [100.0, 0.0], [-450.0, 600.0], 0)
    m = learner.observe([-450.0, 600.0], [40.0, 0.0], [-410.0, 600.0], 1)
    assert [(u.cell, u.new_target) for u in m.updates] == \
        [((19, 42), (100.0, 0.0)), ((21, 42), (40.0, 0.0))]
    # two more moves from the same cell clicked for: (40 + (-30)) / 2 = 5, W = 2, then
    # 5 + (20 - 5) / 3 = 10, the mean of the three
    m = learner.observe([-410.0, 600.0], [-30.0, 0.0], [-440.0, 600.0], 0)
    m = learner.observe([-440.0, 600.0], [20.0, 0.0], [-420.0, 600.0], 1)
    assert [(u.cell, u.old_target, u.new_target) for u in m.updates] == \
        [((21, 42), (40.0, 0.0), (5.0, 0.0)), ((21, 42), (5.0, 0.0), (10.0, 0.0))]
    assert learner.memory.evidence((21, 42)) == 3.0
    # a penalty: the move heard on alone, its undo (-20, 0) at x' = (-400, 600)'s cell,
    # (22, 42), which held nothing; the move before it is not penalised
    m = learner.observe([-420.0, 600.0], [20.0, 0.0], [-400.0, 600.0], -1)
    assert [(u.rule, u.cell, u.new_target) for u in m.updates] == \
        [("6-4", (22, 42), (-20.0, 0.0))]
    silent = Learner(social, LearnerConfig(binary_feedback=True, penalty_credit="none"))
    assert silent.observe([-420.0, 600.0], [20.0, 0.0], [-400.0, 600.0], -1).updates == ()


def test_remembered_moves_survive_a_checkpoint(social: SocialPositioning, tmp_path) -> None:
    cfg = LearnerConfig(binary_feedback=True, credit_weights=(0.25, 1.0, 1.0))
    learner = Learner(social, cfg, seed=0)
    learner.observe([-550.0, 600.0], [100.0, 0.0], [-450.0, 600.0], 0)
    learner.observe([-450.0, 600.0], [50.0, 20.0], [-400.0, 620.0], 0)
    learner.save(tmp_path / "l.npz")
    twin = Learner.load(tmp_path / "l.npz", social)
    a = learner.observe([-400.0, 620.0], [-50.0, 0.0], [-450.0, 620.0], 1).updates
    b = twin.observe([-400.0, 620.0], [-50.0, 0.0], [-450.0, 620.0], 1).updates
    assert a == b and len(a) == 3


def test_act_without_exploring_gives_the_networks_control_and_changes_nothing() -> None:
    plant = SocialPositioning("one-peak")
    learner = Learner(plant, LearnerConfig(), seed=0)
    x = np.array([1200.0, -1200.0])  # the flat area: no feedback comes, so probes begin
    for _ in range(100):  # quiet steps until the next act() would probe
        if learner.prober.quiet >= learner.probe_wait(x):
            break
        y = learner.act(x)
        x_next, _ = plant.step(x, y)
        learner.observe(x, y, x_next, 0.0)
    assert learner.prober.quiet >= learner.probe_wait(x)
    before = learner.state_dict()
    greedy = learner.act(x, explore=False)
    assert np.array_equal(greedy, learner.output(x[None, :])[0])
    assert np.array_equal(learner.act(x, explore=False), greedy)
    after = learner.state_dict()
    assert before[0] == after[0]
    assert all(np.array_equal(before[1][k], after[1][k]) for k in before[1])
    assert not np.array_equal(learner.act(x), greedy)  # exploring, it probes instead
