"""Tests for checkpoints that were edited, broken or made to attack the loader, for the
format's upgrade path, and for the teachers' state saved with the learner.

Every such file raises one :class:`uwl.UwlInputError` that names the file and the problem,
and nothing in a file is ever executed.
"""

from __future__ import annotations

import io
import json
import struct
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import uwl.archive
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
    UwlInputError,
    goal_progress,
    make_person,
)
from uwl.archive import MAX_BYTES, read_archive
from uwl.checkpoint import CHECKPOINT_FORMAT, META_KEY, UPGRADES, read_checkpoint, upgrade
from uwl.checkpoint import write_checkpoint as write

START = [-400.0, 700.0]
FIXTURES = Path(__file__).resolve().parents[1] / "data" / "checkpoints"
"""Checkpoints written by commit 334c152 (format 3)."""


@pytest.fixture
def saved(social: SocialPositioning, tmp_path: Path, drive) -> tuple[Path, dict[str, Any],
                                                                     dict[str, np.ndarray]]:
    learner = Learner(social, LearnerConfig(momentum=0.5), seed=2)
    drive(learner, social, RewardTeacher(social.reward), START, 12)
    path = tmp_path / "good.npz"
    learner.save(path)
    meta, arrays = read_checkpoint(path)
    return path, meta, arrays


def refused(path: Path, plant: SocialPositioning, pattern: str) -> None:
    with pytest.raises(UwlInputError, match=rf"{path.name}.*{pattern}"):
        Learner.load(path, plant)


def test_an_array_removed_is_named(saved, social, tmp_path) -> None:
    _, meta, arrays = saved
    for name in ("net_W2", "mem_targets", "torch_rng", "window_states"):
        edited = tmp_path / "edited.npz"
        write(edited, meta, {k: v for k, v in arrays.items() if k != name})
        refused(edited, social, name)


def test_a_header_key_removed_is_named(saved, social, tmp_path) -> None:
    _, meta, arrays = saved
    for key in ("config", "step", "prober", "seed"):
        edited = tmp_path / "edited.npz"
        write(edited, {k: v for k, v in meta.items() if k != key}, arrays)
        refused(edited, social, key)
    for key in ("rng", "quiet", "fails"):
        prober = {k: v for k, v in meta["prober"].items() if k != key}
        write(edited, {**meta, "prober": prober}, arrays)
        refused(edited, social, f"prober's state has no {key}")


@pytest.mark.parametrize(("key", "value", "pattern"), [
    ("quiet", -1, "quiet is -1"), ("turn", 1.5, "turn is 1.5"),
    ("probing", [], "probing is"), ("held", [0.0], "held is"),
    ("held", [float("nan"), 0.0], "held is"), ("lost", 1, "lost is 1"),
    ("fails", [[1]], "fails is"), ("content", [[0, 0, -2]], "content is"),
    ("rng", {"bit_generator": "MT19937"}, "rng is not"),
])
def test_a_bad_prober_state_is_named_and_changes_nothing(saved, social, tmp_path, key, value,
                                                         pattern) -> None:
    _, meta, arrays = saved
    edited = tmp_path / "edited.npz"
    write(edited, {**meta, "prober": {**meta["prober"], key: value}}, arrays)
    refused(edited, social, pattern)
    learner = Learner(social, seed=2)
    before = learner.prober.state()
    with pytest.raises(UwlInputError, match=pattern):
        learner.prober.load({**before, key: value})
    assert learner.prober.state() == before


def test_a_negative_step_is_refused(saved, social, tmp_path) -> None:
    _, meta, arrays = saved
    edited = tmp_path / "edited.npz"
    write(edited, {**meta, "step": -3}, arrays)
    refused(edited, social, "step is -3")
    write(edited, {**meta, "step": 2.5}, arrays)
    refused(edited, social, "step is 2.5")


def test_a_window_of_another_width_is_refused(saved, social, tmp_path) -> None:
    _, meta, arrays = saved
    width = LearnerConfig().reactive_window + 1
    step = meta["step"]
    steps = list(range(step))  # one more than the window holds
    states = np.repeat(arrays["window_states"][-1:], len(steps), axis=0)
    edited = tmp_path / "edited.npz"
    write(edited, {**meta, "window_steps": steps}, {**arrays, "window_states": states})
    refused(edited, social, f"more than the {width}")
    # a window that is the right length but for a learner with a narrower one
    narrow = {**meta["config"], "reactive_window": 2}
    write(edited, {**meta, "config": narrow}, arrays)
    refused(edited, social, "reactive window")
    # steps out of order, or after the learner's step
    window = meta["window_steps"]
    write(edited, {**meta, "window_steps": window[::-1]}, arrays)
    refused(edited, social, "not increasing")


@pytest.mark.parametrize("name", ["net_W1", "net_b2", "vel_W2", "mem_targets", "mem_gains",
                                  "window_states"])
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_numbers_are_refused(saved, social, tmp_path, name: str, bad: float
                                        ) -> None:
    _, meta, arrays = saved
    a = arrays[name].copy()
    a.flat[0] = bad
    edited = tmp_path / "edited.npz"
    write(edited, meta, {**arrays, name: a})
    refused(edited, social, f"{name} holds non-finite")


def test_wrong_dtypes_and_shapes_are_refused(saved, social, tmp_path) -> None:
    _, meta, arrays = saved
    edited = tmp_path / "edited.npz"
    for name, value, what in (
        ("net_W1", arrays["net_W1"].astype(np.int32), "dtype int32"),
        ("mem_cells", arrays["mem_cells"].astype(np.float64), "dtype float64"),
        ("net_W1", arrays["net_W1"][:, :5], "shape"),
        ("mem_targets", arrays["mem_targets"][:-1], "shape"),
        ("torch_rng", np.array(["x"] * 8), "dtype <U1"),
        ("window_states", np.zeros((len(meta["window_steps"]), 3)), "shape"),
    ):
        write(edited, meta, {**arrays, name: value})
        refused(edited, social, what)


def test_a_torch_state_of_another_length_is_refused(saved, social, tmp_path) -> None:
    _, meta, arrays = saved
    edited = tmp_path / "edited.npz"
    write(edited, meta, {**arrays, "torch_rng": arrays["torch_rng"][:100]})
    refused(edited, social, "")


def test_extra_members_are_refused(saved, social, tmp_path) -> None:
    path, meta, arrays = saved
    edited = tmp_path / "edited.npz"
    write(edited, meta, {**arrays, "payload": np.zeros(3)})
    refused(edited, social, "unexpected arrays payload")
    other = tmp_path / "other.npz"
    other.write_bytes(path.read_bytes())
    with zipfile.ZipFile(other, "a") as zf:
        zf.writestr("run.sh", b"echo hi")
    refused(other, social, "unexpected member 'run.sh'")


class Bomb:
    """Unpickling this would write a file: the loader must never get that far."""

    def __init__(self, target: Path) -> None:
        self.target = target

    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        return (Path.write_text, (str(self.target), "executed"))  # type: ignore[return-value]


@pytest.mark.filterwarnings("ignore:Duplicate name")
def test_a_pickle_inside_is_refused_and_never_run(saved, social, tmp_path) -> None:
    path, _, _ = saved
    canary = tmp_path / "canary.txt"
    evil = tmp_path / "evil.npz"
    evil.write_bytes(path.read_bytes())
    buf = io.BytesIO()
    np.save(buf, np.array([Bomb(canary)], dtype=object), allow_pickle=True)
    with zipfile.ZipFile(evil, "a") as zf:
        zf.writestr("net_W1.npy", buf.getvalue())  # a second member of the same name
    refused(evil, social, "twice")
    lone = tmp_path / "lone.npz"
    with zipfile.ZipFile(lone, "w") as zf:
        zf.writestr(f"{META_KEY}.npy", buf.getvalue())
    refused(lone, social, "Python objects")
    assert not canary.exists()


def _npy_header(shape: tuple[int, ...]) -> bytes:
    text = repr({"descr": "<f8", "fortran_order": False, "shape": shape}).encode()
    text += b" " * (63 - (10 + len(text)) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(text)) + text


def test_a_huge_declared_array_is_refused_without_allocating(social, tmp_path,
                                                            monkeypatch) -> None:
    huge = tmp_path / "huge.npz"
    with zipfile.ZipFile(huge, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("net_W1.npy", _npy_header((10**12,)) + b"\0" * 64)  # 8 TB declared
    refused(huge, social, "declares 8000000000000 bytes")
    # a zip bomb: small compressed, more than the limit uncompressed (the limit lowered
    # from its 1 GiB so that the test writes little)
    assert MAX_BYTES == 1 << 30
    monkeypatch.setattr(uwl.archive, "MAX_BYTES", 1 << 20)
    bomb = tmp_path / "bomb.npz"
    with zipfile.ZipFile(bomb, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("a.npy", _npy_header((1 << 18,)) + b"\0" * (1 << 21))
    assert bomb.stat().st_size < 1 << 16
    with pytest.raises(UwlInputError, match="more than the 1048576"):
        read_archive(bomb)


def test_truncated_at_every_tenth_is_refused(saved, social, tmp_path) -> None:
    path, _, _ = saved
    data = path.read_bytes()
    cut = tmp_path / "cut.npz"
    for i in range(1, 10):
        cut.write_bytes(data[: len(data) * i // 10])
        refused(cut, social, "")


def test_another_plant_class_with_the_same_box_is_refused(saved, tmp_path) -> None:
    class Lookalike(SocialPositioning):
        """The social plant under another name."""

    path, _, _ = saved
    refused(path, Lookalike("one-peak"), "'SocialPositioning' plant, not a 'Lookalike'")


def test_a_learner_for_another_preference_is_refused(saved) -> None:
    path, _, _ = saved
    corridor = SocialPositioning("corridor")
    refused(path, corridor, "another preference")
    assert Learner.load(path, corridor, any_reward=True).step == 12  # when asked for


def test_a_format_2_file_is_upgraded(social, tmp_path, assert_same_state) -> None:
    # a format-3 file as 334c152 wrote it, less what format 3 added
    path = FIXTURES / "social-default.npz"
    meta, arrays = read_checkpoint(path)
    assert meta["format"] == 3
    old = {k: v for k, v in meta.items() if k not in ("plant_reward", "teacher")}
    old["format"] = 2
    legacy = tmp_path / "legacy.npz"
    write(legacy, old, arrays)
    assert CHECKPOINT_FORMAT == 4 and sorted(UPGRADES) == [2, 3]
    up, _ = upgrade(old, arrays, "here")
    assert up["format"] == 4 and up["plant_reward"] is None and up["teacher"] is None
    assert_same_state(Learner.load(legacy, social).state_dict(),
                      Learner.load(path, social).state_dict())
    with pytest.raises(UwlInputError, match="format 1"):
        upgrade({**old, "format": 1}, arrays, "here")


def test_a_header_that_is_not_a_table_is_refused(social, tmp_path) -> None:
    path = tmp_path / "list.npz"
    np.savez(path, **{META_KEY: np.array(json.dumps([1, 2]))})
    refused(path, social, "not a table")


# -- teachers ---------------------------------------------------------------------------------
def _teachers(social: SocialPositioning) -> dict[str, Any]:
    progress = goal_progress(lambda x: float(np.hypot(x[0] + 900.0, x[1] - 600.0)))
    return {
        "sparse-noisy-delayed": lambda: Sparse(Noisy(Delayed(ClickTeacher(social.reward), 2),
                                                     0.2, seed=3), 0.5, seed=4),
        "late-person": lambda: make_person("mistaken", progress, comment_rate=0.5, wrong=0.2,
                                           delay=ReactionDelay(0.5, 2.0), dt=0.5, seed=5),
        "myopic": lambda: make_person("myopic", progress, comment_rate=0.6, seed=6),
    }


@pytest.mark.parametrize("kind", ["sparse-noisy-delayed", "late-person", "myopic"])
def test_a_run_with_its_teacher_resumes_identically(social, tmp_path, drive, kind: str
                                                    ) -> None:
    make = _teachers(social)[kind]
    cfg = LearnerConfig(binary_feedback=True)
    steady, stopped = Learner(social, cfg, seed=1), Learner(social, cfg, seed=1)
    t_steady, t_stopped = make(), make()
    _, _, xa = drive(steady, social, t_steady, START, 20)
    _, _, xb = drive(stopped, social, t_stopped, START, 20)
    stopped.save(tmp_path / "c.npz", teacher=t_stopped)
    fresh_teacher = make()
    resumed = Learner.load(tmp_path / "c.npz", social, teacher=fresh_teacher)
    assert fresh_teacher.state() == t_stopped.state()
    _, ma, _ = drive(steady, social, t_steady, xa, 30)
    _, mb, _ = drive(resumed, social, fresh_teacher, xb, 30)
    assert [m.feedback for m in ma] == [m.feedback for m in mb]
    assert any(m.feedback != 0 for m in ma)
    assert np.array_equal(steady.output([START]), resumed.output([START]))
    # without the teacher's state the resumed run would differ
    unrestored = make()
    _, mc, _ = drive(Learner.load(tmp_path / "c.npz", social), social, unrestored, xb, 30)
    assert [m.feedback for m in mc] != [m.feedback for m in ma]


def test_a_teacher_state_is_json(social) -> None:
    for make in _teachers(social).values():
        teacher = make()
        assert json.loads(json.dumps(teacher.state())) == teacher.state()


def test_a_bad_teacher_state_leaves_the_teacher_as_it_was(social) -> None:
    teacher: Teacher = Sparse(Delayed(ClickTeacher(social.reward), 3), 0.5, seed=1)
    teacher.feedback(np.array(START), np.array([-500.0, 650.0]))
    before = teacher.state()
    inner = before["inner"]
    for bad in ({**before, "kind": "Noisy"},
                {**before, "rng": {"bit_generator": "MT19937"}},
                {**before, "inner": {**inner, "pending": [0.0, 2.0]}},
                {**before, "inner": {**inner, "pending": [0.0] * 4}},
                {k: v for k, v in before.items() if k != "inner"},
                [1, 2]):
        with pytest.raises(UwlInputError):
            teacher.restore(bad)  # type: ignore[arg-type]
        assert teacher.state() == before


def test_loading_a_teacher_from_a_file_without_one_is_refused(saved, social) -> None:
    path, _, _ = saved
    teacher = Sparse(ClickTeacher(social.reward), 0.5, seed=1)
    before = teacher.state()
    with pytest.raises(UwlInputError, match=r"good\.npz.*no teacher"):
        Learner.load(path, social, teacher=teacher)
    assert teacher.state() == before


def test_a_zip_that_claims_a_newer_zip_version_is_refused(saved, social, tmp_path) -> None:
    path, _, _ = saved
    raw = bytearray(path.read_bytes())
    at = raw.find(b"PK\x01\x02")  # the first central-directory entry
    raw[at + 6:at + 8] = (64).to_bytes(2, "little")  # "version needed to extract": 6.4
    edited = tmp_path / "zip64.npz"
    edited.write_bytes(bytes(raw))
    refused(edited, social, "zip file version")
