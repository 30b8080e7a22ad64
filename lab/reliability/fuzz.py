"""Fuzzing of uwl's public entry points with hypothesis: bad values give one clear error.

Each *target* is a function of one hypothesis ``data`` object that draws a call to one
entry point (a plant's step, ``check_plant``, a teacher and its wrappers, the memory's
rules, ``act``/``observe``/``output``, the TOML preference loader, the checkpoint loader,
the gymnasium adapter), mixing good values with bad ones: NaN and infinities, values
outside the box or the limits, wrong shapes, wrong types, edited files. It makes the call
and returns its outcome, ``"accepted"`` or ``"refused"`` (a :class:`~uwl.UwlInputError`);
where refused it asserts that the object called is exactly as it was before. Any other
exception, or a changed state, is a bug: it propagates, and hypothesis shrinks it to the
smallest call that shows it.

:func:`run_target` runs one target for a number of cases and counts the outcomes: the
tests run a few hundred cases in all, a slow-marked run and ``uwl reproduce reliability``
more than 10,000.
"""

from __future__ import annotations

import math
import tempfile
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st

from plants.cart_pole import CartPole
from plants.preference import load_preference, preference_from_dict
from plants.social import SocialPositioning
from uwl import (
    ClickTeacher,
    Delayed,
    Learner,
    LearnerConfig,
    Noisy,
    ReactionDelay,
    RewardTeacher,
    Sparse,
    Teacher,
    TrainingMemory,
    UwlInputError,
    check_plant,
    goal_progress,
    make_person,
)
from uwl.checkpoint import read_checkpoint, write_checkpoint
from uwl.envs import PlantEnv
from uwl.people import KINDS, Late

Outcome = str
Target = Callable[[st.DataObject], Outcome]

# -- values -----------------------------------------------------------------------------------
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-2000.0, 2000.0),
    st.integers(-10**6, 10**6),
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 5e-324, math.nan, math.inf]),
)
JUNK = st.one_of(st.none(), st.text(max_size=4), st.booleans(), st.just([]), st.just({}),
                 st.just(object()), st.just(b"\x00"), st.just(1j))

JSON_JUNK: st.SearchStrategy[Any] = st.one_of(st.none(), st.text(max_size=4), st.booleans(),
                                              st.just([]), st.just({}))
"""Wrong values that a JSON file can hold."""


def mostly(good: st.SearchStrategy[Any], bad: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """Good values about three times in four, bad ones otherwise."""
    return st.tuples(st.integers(0, 3), good, bad).map(lambda t: t[2] if t[0] == 0 else t[1])


def box_vectors(low: np.ndarray, high: np.ndarray) -> st.SearchStrategy[Any]:
    """Vectors inside the box, as lists of floats."""
    return st.tuples(*[st.floats(float(lo), float(hi)) for lo, hi in zip(low, high,
                                                                         strict=True)]
                     ).map(list)


def vectors(low: np.ndarray, high: np.ndarray) -> st.SearchStrategy[Any]:
    """Mostly good vectors (in the box), and bad ones: wrong lengths, NaN, outside, junk."""
    n = len(low)
    return mostly(box_vectors(low, high), st.one_of(
        st.lists(NUMBERS, min_size=n, max_size=n),
        st.lists(NUMBERS, min_size=0, max_size=n + 2),
        st.lists(st.lists(NUMBERS, max_size=2), max_size=n),
        st.lists(JUNK, min_size=n, max_size=n),
        JUNK, NUMBERS,
    ))


def feedbacks() -> st.SearchStrategy[Any]:
    """Mostly good ΔR, and bad ones."""
    return st.one_of(st.floats(-1.0, 1.0), st.sampled_from([-1.0, 0.0, 1.0]), NUMBERS, JUNK,
                     st.lists(NUMBERS, max_size=2))


# -- state snapshots -------------------------------------------------------------------------
def _same(a: Any, b: Any) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and a.dtype == b.dtype and bool(
            np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


def learner_snapshot(learner: Learner) -> Any:
    """Everything a refused call must leave as it was: the state and the guards' counts."""
    return learner.state_dict(), learner.refused


def _refused_unchanged(before: Any, after: Any, what: str) -> Outcome:
    assert _same(before, after), f"a refused call changed the {what}"
    return "refused"


# -- the targets ------------------------------------------------------------------------------
@dataclass
class Fixtures:
    """The objects the targets call, built once per run and shared by its cases."""

    social: SocialPositioning
    learner: Learner
    clicker: Learner
    checkpoint: bytes
    folder: Path


def build_fixtures(folder: Path) -> Fixtures:
    """A one-peak plant, a graded and a clicks learner driven a few steps, a checkpoint.

    Parameters
    ----------
    folder
        Where the targets write their files.

    Returns
    -------
    Fixtures
        The objects.
    """
    social = SocialPositioning("one-peak")
    learner = Learner(social, seed=0)
    clicker = Learner(social, LearnerConfig(binary_feedback=True,
                                            credit_weights=(1.0, 0.5)), seed=1)
    teacher, clicks = RewardTeacher(social.reward), ClickTeacher(social.reward)
    for lrn, t in ((learner, teacher), (clicker, clicks)):
        x = np.array([-400.0, 700.0])
        for _ in range(8):
            y = lrn.act(x)
            x_next, _ = social.step(x, y)
            lrn.observe(x, y, x_next, t.feedback(x, x_next))
            x = x_next
    path = folder / "good.npz"
    learner.save(path, teacher=Sparse(teacher, 0.5, seed=2))
    return Fixtures(social, learner, clicker, path.read_bytes(), folder)


def _learner_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    learner = data.draw(st.sampled_from([fx.learner, fx.clicker]))
    plant = fx.social
    verb = data.draw(st.sampled_from(["act", "observe", "observe", "output", "probe_wait"]))
    box = vectors(plant.state_low, plant.state_high)
    before = learner_snapshot(learner)
    try:
        if verb == "act":
            y = learner.act(data.draw(box), explore=data.draw(st.booleans()))
            assert np.all(np.abs(y) <= plant.control_limit * (1 + 1e-9)), "act past the limit"
            return "accepted"
        if verb == "output":
            out = learner.output(data.draw(st.one_of(st.lists(box, max_size=3), box, JUNK)))
            assert np.all(np.abs(out) <= plant.control_limit * (1 + 1e-9))
            return "accepted"
        if verb == "probe_wait":
            learner.probe_wait(data.draw(box))
            return "accepted"
        limit = plant.control_limit
        controls = st.one_of(box_vectors(-limit, limit), vectors(-limit, limit))
        good_box = box_vectors(plant.state_low, plant.state_high)
        good_y = box_vectors(-limit, limit)
        if data.draw(st.booleans()):  # one value bad at most, or all good
            learner.observe(data.draw(good_box), data.draw(good_y), data.draw(good_box),
                            data.draw(st.sampled_from([-1.0, 0.0, 1.0])))
            return "accepted"
        learner.observe(data.draw(box), data.draw(controls), data.draw(box),
                        data.draw(feedbacks()))
        return "accepted"
    except UwlInputError:
        return _refused_unchanged(before, learner_snapshot(learner), "learner")


def _memory_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    plant = fx.social
    memory = TrainingMemory(plant.state_low, plant.state_high, 60, 2,
                            control_limit=plant.control_limit, recent=2)
    memory.primary(0, np.array([-900.0, 600.0]), np.array([10.0, -5.0]), 0.5)
    box = vectors(plant.state_low, plant.state_high)
    limit = plant.control_limit
    controls = st.one_of(box_vectors(-limit, limit), vectors(-limit, limit))
    rule = data.draw(st.sampled_from(["primary", "secondary", "binary_reward",
                                      "binary_penalty", "cell"]))
    before = memory.to_arrays()
    step = data.draw(st.integers(0, 10**6))
    try:
        if rule == "cell":
            memory.cell(np.asarray(data.draw(box), dtype=object))
        elif rule == "primary":
            memory.primary(step, data.draw(box), data.draw(controls), data.draw(feedbacks()))
        elif rule == "secondary":
            memory.secondary(step, data.draw(box), data.draw(controls), data.draw(feedbacks()))
        else:
            share = data.draw(st.one_of(st.floats(0.01, 1.0), NUMBERS, JUNK))
            getattr(memory, rule)(step, data.draw(box), data.draw(controls), share=share)
        return "accepted"
    except UwlInputError:
        return _refused_unchanged(before, memory.to_arrays(), "memory")


def _make_teacher(fx: Fixtures, data: st.DataObject) -> Teacher:
    reward = fx.social.reward
    base: Teacher = data.draw(st.sampled_from([RewardTeacher(reward), ClickTeacher(reward)]))
    param = st.one_of(st.floats(0.0, 1.0), NUMBERS, JUNK)
    seeds = st.one_of(st.integers(0, 2**32), st.integers(-5, -1), JUNK)
    kind = data.draw(st.sampled_from(["base", "sparse", "noisy", "delayed", "late",
                                      "person"]))
    if kind == "sparse":
        return Sparse(base, data.draw(param), seed=data.draw(seeds))
    if kind == "noisy":
        return Noisy(base, data.draw(param), seed=data.draw(seeds))
    if kind == "delayed":
        steps: Any = data.draw(st.one_of(st.integers(0, 5), NUMBERS, JUNK))
        return Delayed(base, steps)
    if kind == "late":
        delay = ReactionDelay(data.draw(param), data.draw(st.one_of(st.floats(0.0, 3.0),
                                                                    NUMBERS)))
        return Late(base, delay, data.draw(st.one_of(st.floats(0.01, 1.0), NUMBERS, JUNK)),
                    seed=data.draw(seeds))
    if kind == "person":
        progress = goal_progress(lambda x: float(np.hypot(x[0] + 900.0, x[1] - 600.0)))
        return make_person(data.draw(st.one_of(st.sampled_from(KINDS), st.text(max_size=3))),
                           progress, comment_rate=data.draw(param), wrong=data.draw(param),
                           seed=data.draw(seeds), gamma=data.draw(param))
    return base


def _teacher_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    try:
        teacher = _make_teacher(fx, data)
    except UwlInputError:
        return "refused"  # nothing was built, so nothing to compare
    plant = fx.social
    box = st.one_of(box_vectors(plant.state_low, plant.state_high),
                    st.lists(NUMBERS, min_size=2, max_size=2))
    for _ in range(data.draw(st.integers(1, 4))):
        before = teacher.state()
        try:
            x, x_next = np.asarray(data.draw(box)), np.asarray(data.draw(box))
            signal = teacher.feedback(x, x_next)
            assert -1.0 <= signal <= 1.0, f"feedback {signal} outside [-1, 1]"
        except UwlInputError:
            return _refused_unchanged(before, teacher.state(), "teacher")
    state = teacher.state()
    edited = _edit_json(data, state)
    try:
        teacher.restore(edited)
    except UwlInputError:
        return _refused_unchanged(state, teacher.state(), "teacher")
    return "accepted"


def _edit_json(data: st.DataObject, value: Any, depth: int = 0) -> Any:
    """``value`` with, perhaps, one entry somewhere replaced, removed or added."""
    if depth > 4 or not data.draw(st.booleans()):
        return value
    replacement = st.one_of(NUMBERS, JSON_JUNK, st.lists(NUMBERS, max_size=3),
                            st.dictionaries(st.text(max_size=3), NUMBERS, max_size=2))
    if isinstance(value, dict) and value:
        key = data.draw(st.sampled_from(sorted(value, key=str)))
        action = data.draw(st.sampled_from(["edit", "drop", "add", "deeper"]))
        if action == "drop":
            return {k: v for k, v in value.items() if k != key}
        if action == "add":
            return {**value, data.draw(st.text(max_size=4)): data.draw(replacement)}
        new = (_edit_json(data, value[key], depth + 1) if action == "deeper"
               else data.draw(replacement))
        return {**value, key: new}
    if isinstance(value, list) and value:
        i = data.draw(st.integers(0, len(value) - 1))
        return [*value[:i], _edit_json(data, value[i], depth + 1), *value[i + 1:]]
    return data.draw(replacement)


def _plant_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    what = data.draw(st.sampled_from(["social", "cart", "check"]))
    try:
        if what == "check":
            checked: Any = data.draw(st.sampled_from([fx.social, CartPole(3)]))
            tolerance = data.draw(mostly(st.floats(1e-6, 1.0), NUMBERS))
            report = check_plant(checked, seed=data.draw(mostly(st.integers(0, 100), NUMBERS)),
                                 samples=data.draw(mostly(st.integers(1, 4), st.one_of(
                                     st.integers(-3, 0), st.floats(-9, 9), JUNK))),
                                 tolerance=tolerance, strict=False)
            # a sound plant passes at any tolerance a float round-off can meet
            assert report.ok or tolerance < 1e-6, f"check_plant: {checked}: {report.problems}"
            return "accepted"
        if what == "cart":
            cart = CartPole(data.draw(mostly(st.sampled_from([3, 4]), st.one_of(NUMBERS, JUNK))),
                            data.draw(mostly(st.floats(0.1, 50.0), st.one_of(NUMBERS, JUNK))))
            plant: Any = cart
        else:
            plant = fx.social
        x = data.draw(vectors(plant.state_low, plant.state_high))
        y = data.draw(vectors(-plant.control_limit, plant.control_limit))
        x_next, _ = plant.step(x, y)
        low, high = plant.bounds()
        assert np.all(np.isfinite(x_next)) and np.all((low <= x_next) & (x_next <= high))
        return "accepted"
    except UwlInputError:
        return "refused"  # plants keep no state between steps


def _preference_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    peak = st.fixed_dictionaries(
        {"center_mm": mostly(st.lists(st.floats(-1000, 1000), min_size=2, max_size=2),
                             st.one_of(st.lists(NUMBERS, max_size=3), JUNK)),
         "radius_mm": mostly(st.lists(st.floats(10, 900), min_size=2, max_size=2),
                             st.one_of(st.lists(NUMBERS, max_size=3), JUNK))},
        optional={"angle_deg": NUMBERS, "plateau": st.one_of(st.floats(0.01, 1.0), NUMBERS),
                  "extra": NUMBERS})
    table = st.fixed_dictionaries(
        {"steps": mostly(st.integers(2, 8), st.one_of(NUMBERS, JUNK)),
         "peak": mostly(st.lists(peak, min_size=1, max_size=3), JUNK)},
        optional={"name": st.text(max_size=5),
                  "region": st.dictionaries(st.sampled_from(["x_min_mm", "x_max_mm",
                                                             "y_min_mm", "y_max_mm", "q"]),
                                            NUMBERS, max_size=3)})
    try:
        if data.draw(st.booleans()):
            pref = preference_from_dict(data.draw(table))
            SocialPositioning(pref)
        else:
            path = fx.folder / "pref.toml"
            base = 'steps = 4\n[[peak]]\ncenter_mm = [-900, 600]\nradius_mm = [300, 300]\n'
            text = data.draw(st.one_of(st.text(max_size=60), st.just(base),
                                       st.builds(lambda i, s: base[:i] + s + base[i:],
                                                 st.integers(0, len(base)),
                                                 st.text(max_size=6))))
            path.write_text(text, encoding="utf-8", errors="surrogatepass")
            SocialPositioning(load_preference(path))
        return "accepted"
    except UwlInputError:
        return "refused"


def _checkpoint_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    path = fx.folder / "fuzzed.npz"
    how = data.draw(st.sampled_from(["bytes", "truncate", "header", "array"]))
    raw = bytearray(fx.checkpoint)
    if how == "bytes":
        for _ in range(data.draw(st.integers(1, 8))):
            raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
        path.write_bytes(bytes(raw))
    elif how == "truncate":
        path.write_bytes(bytes(raw[: data.draw(st.integers(0, len(raw) - 1))]))
    else:
        (fx.folder / "good.npz").write_bytes(fx.checkpoint)
        meta, arrays = read_checkpoint(fx.folder / "good.npz")
        if how == "header":
            meta = _edit_json(data, meta)
            if not isinstance(meta, dict):
                meta = {"format": meta}
        else:
            name = data.draw(st.sampled_from(sorted(arrays)))
            arr = arrays[name]
            change = data.draw(st.sampled_from(["nan", "dtype", "shape", "drop", "extra"]))
            if change == "nan" and arr.size and arr.dtype.kind == "f":
                arr = arr.copy()
                arr.flat[data.draw(st.integers(0, arr.size - 1))] = data.draw(NUMBERS)
            elif change == "dtype":
                arr = arr.astype(data.draw(st.sampled_from(["int32", "float32", "uint8",
                                                            "bool", "U3"])))
            elif change == "shape":
                arr = arr.reshape(-1)[: data.draw(st.integers(0, arr.size))]
            elif change == "drop":
                arrays = {k: v for k, v in arrays.items() if k != name}
            else:
                arrays = {**arrays, data.draw(st.text("abc_", min_size=1, max_size=5)):
                          np.zeros(data.draw(st.integers(0, 3)))}
            arrays = {**arrays, name: arr} if change not in ("drop", "extra") else arrays
        write_checkpoint(path, meta, arrays)
    teacher = Sparse(RewardTeacher(fx.social.reward), 0.5, seed=2)
    before = teacher.state()
    try:
        Learner.load(path, fx.social, teacher=teacher)
        return "accepted"
    except UwlInputError as exc:
        assert str(path) in str(exc), f"the error does not name the file: {exc}"
        return _refused_unchanged(before, teacher.state(), "teacher")


def _gym_calls(fx: Fixtures, data: st.DataObject) -> Outcome:
    bad = st.one_of(NUMBERS, JUNK)
    try:
        env = PlantEnv(fx.social,
                       reward=data.draw(mostly(st.sampled_from(["delta", "level"]), JUNK)),
                       max_steps=data.draw(mostly(st.integers(20, 40), bad)),
                       hold=data.draw(mostly(st.integers(1, 20), bad)),
                       slope_starts=data.draw(mostly(st.integers(0, 3), bad)),
                       success=data.draw(mostly(st.sampled_from(["hold", "survive"]), JUNK)),
                       starts=data.draw(st.one_of(st.none(), st.lists(
                           vectors(fx.social.state_low, fx.social.state_high), max_size=2))))
    except UwlInputError:
        return "refused"
    start = vectors(fx.social.state_low, fx.social.state_high)
    try:
        options = data.draw(st.one_of(st.none(), st.fixed_dictionaries({"start": start})))
        env.reset(seed=data.draw(st.one_of(st.none(), st.integers(0, 2**31))), options=options)
    except UwlInputError:
        return "refused"
    for _ in range(data.draw(st.integers(1, 3))):
        before = (env.state, env.episodes)
        try:
            obs, reward, *_ = env.step(data.draw(vectors(-np.ones(2), np.ones(2))))
            assert env.observation_space.contains(obs) and math.isfinite(reward)
        except UwlInputError:
            return _refused_unchanged(before, (env.state, env.episodes), "environment")
    return "accepted"


TARGETS: dict[str, Callable[[Fixtures, st.DataObject], Outcome]] = {
    "act/observe/output": _learner_calls,
    "memory rules": _memory_calls,
    "teachers and wrappers": _teacher_calls,
    "plants and check_plant": _plant_calls,
    "TOML preferences": _preference_calls,
    "checkpoint loader": _checkpoint_calls,
    "gymnasium adapter": _gym_calls,
}
"""Every fuzzed entry point, by name."""


def run_target(name: str, cases: int, seed: int = 0, folder: Path | None = None
               ) -> dict[str, int]:
    """Run the target ``name`` for ``cases`` generated calls and count their outcomes.

    Parameters
    ----------
    name
        A key of :data:`TARGETS`.
    cases
        How many calls hypothesis generates.
    seed
        Seeds hypothesis's generation: the same seed tries the same calls.
    folder
        Where the target's files go; a temporary folder by default.

    Returns
    -------
    dict
        ``{"accepted": a, "refused": r}``, ``a + r`` the calls tried (hypothesis may stop
        early where it has run out of distinct calls).

    Raises
    ------
    AssertionError
        Or any other exception, for a call that was neither accepted nor refused
        cleanly, after hypothesis has shrunk it.
    """
    if name not in TARGETS:
        raise UwlInputError(f"no fuzz target {name!r}; known: {', '.join(TARGETS)}")
    target = TARGETS[name]
    counts: Counter[str] = Counter()
    with tempfile.TemporaryDirectory() as tmp:
        fx = build_fixtures(Path(tmp) if folder is None else folder)

        @hypothesis_seed(seed)
        @settings(max_examples=cases, deadline=None, database=None, derandomize=False,
                  suppress_health_check=list(HealthCheck), print_blob=False)
        @given(st.data())
        def run(data: st.DataObject) -> None:
            with np.errstate(all="ignore"):
                counts[target(fx, data)] += 1

        run()
    return {"accepted": counts["accepted"], "refused": counts["refused"]}
