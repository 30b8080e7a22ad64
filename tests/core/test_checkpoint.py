"""Tests for checkpoints: :meth:`uwl.Learner.save`, :meth:`uwl.Learner.load` and
:mod:`uwl.checkpoint`.

A learner saved, loaded and continued must match, number for number, one that never
stopped; the file is a pickle-free NPZ written atomically; bad files raise
:class:`uwl.UwlInputError`.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from plants.social import SocialPositioning
from uwl import ClickTeacher, Learner, LearnerConfig, RewardTeacher, UwlInputError
from uwl.checkpoint import (
    CHECKPOINT_FORMAT,
    META_KEY,
    STALE_UNTAGGED_S,
    check_against_plant,
    clone_learner,
    learner_state,
    load_learner,
    read_checkpoint,
    save_learner,
    write_checkpoint,
)
from uwl.plant import Plant

START = [-400.0, 700.0]


@pytest.mark.parametrize("config", [LearnerConfig(), LearnerConfig(system="A"),
                                    LearnerConfig(system="R", epoch="batched"),
                                    LearnerConfig(binary_feedback=True),
                                    LearnerConfig(exploration=0.3, exploration_after=1,
                                                  replace_ties=True)],
                         ids=["AR", "A", "R-batched", "clicks", "exploring"])
def test_continued_learner_matches_one_that_never_stopped(
        social: SocialPositioning, tmp_path: Path, drive, assert_same_state,
        assert_same_measurement, config: LearnerConfig) -> None:
    teacher = ClickTeacher(social.reward) if config.binary_feedback else \
        RewardTeacher(social.reward)
    steady = Learner(social, config, seed=11)
    stopped = Learner(social, config, seed=11)
    _, _, x_steady = drive(steady, social, teacher, START, 15)
    _, _, x_stop = drive(stopped, social, teacher, START, 15)
    path = tmp_path / "learner.npz"
    stopped.save(path)
    resumed = Learner.load(path, social)
    assert_same_state(stopped.state_dict(), resumed.state_dict())
    assert len(resumed.memory) > 0 and resumed.step == 15
    ya, ma, xa = drive(steady, social, teacher, x_steady, 15)
    yb, mb, xb = drive(resumed, social, teacher, x_stop, 15)
    for a, b in zip(ya, yb, strict=True):
        assert np.array_equal(a, b)
    for a, b in zip(ma, mb, strict=True):
        assert_same_measurement(a, b)
    assert np.array_equal(xa, xb)
    assert np.array_equal(steady.output([[0.0, 0.0], [-900.0, 600.0]]),
                          resumed.output([[0.0, 0.0], [-900.0, 600.0]]))
    assert steady.memory.updates == resumed.memory.updates
    assert_same_state(steady.state_dict(), resumed.state_dict())


def test_exploration_noise_continues_after_loading(social: SocialPositioning,
                                                  tmp_path: Path) -> None:
    """In the flat area a move differs from the network's output only by exploration noise:
    the RNG and the exploration counters must come back from the file for it to go on."""
    cfg = LearnerConfig(exploration=0.2, exploration_after=1)

    def flat_steps(learner: Learner, x: np.ndarray, steps: int
                   ) -> tuple[list[np.ndarray], list[bool], np.ndarray]:
        ys, noisy = [], []
        for _ in range(steps):
            y = learner.act(x)
            noisy.append(not np.array_equal(y, learner.output([x])[0]))
            x_next, _ = social.step(x, y)
            learner.observe(x, y, x_next, 0.0)
            ys.append(y)
            x = np.clip(x_next, 800.0, 1200.0)  # stay on the flat area
        return ys, noisy, x

    steady, stopped = Learner(social, cfg, seed=4), Learner(social, cfg, seed=4)
    x0 = np.array([1000.0, 1000.0])
    _, noisy_before, xa = flat_steps(steady, x0, 5)
    _, _, xb = flat_steps(stopped, x0, 5)
    stopped.save(tmp_path / "c.npz")
    resumed = Learner.load(tmp_path / "c.npz", social)
    assert resumed.prober.quiet == stopped.prober.quiet
    ya, noisy_after, _ = flat_steps(steady, xa, 10)
    yb, _, _ = flat_steps(resumed, xb, 10)
    assert all(np.array_equal(a, b) for a, b in zip(ya, yb, strict=True))
    assert any(noisy_before) and any(noisy_after)  # there was noise to reproduce


def test_fresh_learner_round_trips(social: SocialPositioning, tmp_path: Path,
                                   assert_same_state) -> None:
    learner = Learner(social, seed=2)
    learner.save(tmp_path / "fresh.npz")
    assert_same_state(learner.state_dict(), Learner.load(tmp_path / "fresh.npz",
                                                         social).state_dict())


def test_file_is_a_pickle_free_npz(social: SocialPositioning, tmp_path: Path, drive) -> None:
    learner = Learner(social, seed=3)
    drive(learner, social, RewardTeacher(social.reward), START, 5)
    path = tmp_path / "c.npz"
    learner.save(path)
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}  # reading every array needs no pickle
    assert META_KEY in arrays
    assert {"net_W1", "net_b1", "net_W2", "net_b2", "mem_cells", "window_states"} <= set(arrays)
    assert all(a.dtype != object for a in arrays.values())
    meta, _ = read_checkpoint(path)
    assert meta["step"] == 5 and meta["format"] == CHECKPOINT_FORMAT


def test_saving_leaves_no_temporary_files(social: SocialPositioning, tmp_path: Path) -> None:
    learner = Learner(social, seed=0)
    path = tmp_path / "c.npz"
    learner.save(path)
    learner.observe([-550.0, 600.0], [-350.0, 0.0], [-900.0, 600.0], 0.3)
    learner.save(path)  # overwrite in place
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.npz"]
    assert Learner.load(path, social).step == 1


def _stopped_inside_a_save(learner: Learner, path: Path, sig: signal.Signals) -> int:
    """A child process that saves ``learner`` and gets ``sig`` between writing its
    temporary file and renaming it over ``path``; its pid, once it is dead or stopped."""
    pid = os.fork()
    if pid == 0:  # the child
        try:
            os.replace = lambda *_: os.kill(os.getpid(), sig)  # type: ignore[assignment]
            learner.save(path)
        finally:
            os._exit(1)
    os.waitpid(pid, os.WUNTRACED)
    return pid


def _temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob(".c.npz.*.tmp"))


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_the_next_save_clears_what_killed_saves_left(social: SocialPositioning,
                                                     tmp_path: Path) -> None:
    learner = Learner(social, seed=0)
    path = tmp_path / "c.npz"
    learner.save(path)
    for _ in range(3):
        # SIGKILL inside a save leaves its temporary file, and the next save clears it
        _stopped_inside_a_save(learner, path, signal.SIGKILL)
        assert len(_temporaries(tmp_path)) == 1
    learner.observe([-550.0, 600.0], [-350.0, 0.0], [-900.0, 600.0], 0.3)
    learner.save(path)
    assert _temporaries(tmp_path) == []
    assert Learner.load(path, social).step == 1


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_save_under_way_keeps_its_temporary_file(social: SocialPositioning,
                                                   tmp_path: Path) -> None:
    learner = Learner(social, seed=0)
    path = tmp_path / "c.npz"
    pid = _stopped_inside_a_save(learner, path, signal.SIGSTOP)  # still running
    try:
        ongoing = _temporaries(tmp_path)
        assert len(ongoing) == 1
        learner.save(path)
        assert _temporaries(tmp_path) == ongoing  # not another's to remove
    finally:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    # a file named as uwl named them before it named the writer: removed once old
    old, fresh = tmp_path / ".c.npz.abcd_123.tmp", tmp_path / ".c.npz.wxyz_789.tmp"
    old.write_bytes(b"half")
    fresh.write_bytes(b"half")
    an_hour_ago = time.time() - STALE_UNTAGGED_S - 1
    os.utime(old, (an_hour_ago, an_hour_ago))
    other = tmp_path / ".c.npz.other-host-1.abcd_123.tmp"  # another machine's
    other.write_bytes(b"half")
    learner.save(path)
    assert _temporaries(tmp_path) == sorted([fresh.name, other.name])


def test_a_failed_save_keeps_the_old_file(social: SocialPositioning, tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    learner = Learner(social, seed=0)
    path = tmp_path / "c.npz"
    learner.save(path)
    old = path.read_bytes()
    learner.observe([-550.0, 600.0], [-350.0, 0.0], [-900.0, 600.0], 0.3)

    def broken_replace(src: object, dst: object) -> None:
        raise OSError("disk pulled out")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk pulled out"):
        learner.save(path)
    monkeypatch.undo()
    assert path.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.npz"]


def test_save_creates_missing_folders(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "a" / "b" / "c.npz"
    Learner(social).save(path)
    assert path.is_file()


def test_missing_file_raises(social: SocialPositioning, tmp_path: Path) -> None:
    with pytest.raises(UwlInputError, match=r"nothing\.npz"):
        Learner.load(tmp_path / "nothing.npz", social)


def test_junk_file_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "junk.npz"
    path.write_bytes(b"this is not a checkpoint\n" * 20)
    with pytest.raises(UwlInputError, match=r"junk\.npz"):
        Learner.load(path, social)


def test_npz_without_header_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "plain.npz"
    np.savez(path, a=np.zeros(3))
    with pytest.raises(UwlInputError, match="header"):
        Learner.load(path, social)


def test_wrong_format_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "future.npz"
    meta, arrays = Learner(social).state_dict()
    meta["format"] = 99
    write_checkpoint(path, meta, arrays)
    with pytest.raises(UwlInputError, match="99"):
        Learner.load(path, social)


def test_other_plant_box_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "c.npz"
    Learner(social).save(path)
    with pytest.raises(UwlInputError, match="state_low"):
        Learner.load(path, SocialPositioning(map_mm=1000.0))
    with pytest.raises(UwlInputError, match="control_limit"):
        Learner.load(path, SocialPositioning(limit_mm=300.0))


def test_reserved_array_name_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=META_KEY):
        write_checkpoint(tmp_path / "x.npz", {}, {META_KEY: np.zeros(1)})


def test_truncated_file_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "c.npz"
    Learner(social).save(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(UwlInputError, match=r"c\.npz"):
        Learner.load(path, social)


def test_corrupted_member_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "c.npz"
    Learner(social).save(path)
    data = bytearray(path.read_bytes())
    data[100] ^= 0xFF  # inside the first compressed member
    path.write_bytes(bytes(data))
    with pytest.raises(UwlInputError, match=r"c\.npz"):
        Learner.load(path, social)


class Line(Plant):
    """A 1-D plant whose box and limit equal the social plant's first axis."""

    def __init__(self) -> None:
        super().__init__([-1500.0], [1500.0], [500.0])

    def g(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(y, dtype=np.float64)

    def h(self, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
        return np.asarray(dx, dtype=np.float64)

    def reward(self, x: np.ndarray) -> float:
        return 0.0


def test_plant_of_another_dimension_raises(social: SocialPositioning, tmp_path: Path) -> None:
    path = tmp_path / "c.npz"
    Learner(social).save(path)
    with pytest.raises(UwlInputError):
        Learner.load(path, Line())


# -- the module's functions -----------------------------------------------------------------
def test_module_round_trip_keeps_the_probe_state(social: SocialPositioning, tmp_path: Path,
                                                 drive, assert_same_state) -> None:
    cfg = LearnerConfig(exploration=0.2, exploration_after=1, probe="random")
    learner = Learner(social, cfg, seed=8)
    drive(learner, social, RewardTeacher(social.reward), [-600.0, 500.0], 12)
    x = np.array([1000.0, -1000.0])  # the flat area: quiet until a probe is under way
    for _ in range(50):
        y = learner.act(x)
        if learner.prober.probing is not None:
            break
        learner.observe(x, y, x, 0.0)
    assert learner.prober.probing is not None  # its cell is part of the state
    meta, _ = learner_state(learner)
    assert meta["format"] == CHECKPOINT_FORMAT == 4
    assert meta["prober"] == learner.prober.state()  # the prober's own, as it gives it
    assert meta["prober"]["probing"] == list(learner.prober.probing)
    assert meta["prober"]["fails"] == [[*c, n] for c, n in learner.prober.fails.items()]
    assert meta["prober"]["rng"] == learner.prober.rng.bit_generator.state
    path = tmp_path / "m.npz"
    save_learner(learner, path)
    back = load_learner(path, social, Learner)
    assert isinstance(back, Learner)
    assert_same_state(learner.state_dict(), back.state_dict())
    assert back.prober.probing == learner.prober.probing
    # the probe's feedback lands on the restored prober as on the original
    for lrn in (learner, back):
        lrn.observe(x, [0.0, 0.0], x, 0.0)
    assert back.prober.fails == learner.prober.fails and learner.prober.fails


def test_an_edited_file_is_refused(social: SocialPositioning, tmp_path: Path, drive) -> None:
    learner = Learner(social, seed=2)
    drive(learner, social, RewardTeacher(social.reward), START, 10)
    path = tmp_path / "c.npz"
    learner.save(path)
    meta, arrays = read_checkpoint(path)
    # a memory cell moved off the 60 x 60 grid
    cells = arrays["mem_cells"].copy()
    cells[0, 1] = 60
    edited = tmp_path / "edited.npz"
    write_checkpoint(edited, meta, {**arrays, "mem_cells": cells})
    with pytest.raises(UwlInputError, match=r"edited\.npz.*outside the grid"):
        Learner.load(edited, social)
    # a header with a key taken out
    short = {k: v for k, v in meta.items() if k != "window_steps"}
    write_checkpoint(edited, short, arrays)
    with pytest.raises(UwlInputError, match=r"edited\.npz.*window_steps"):
        Learner.load(edited, social)
    # a window whose steps and states do not pair up
    write_checkpoint(edited, {**meta, "window_steps": meta["window_steps"][:-1]}, arrays)
    with pytest.raises(UwlInputError, match=r"edited\.npz"):
        Learner.load(edited, social)
    assert Learner.load(path, social).step == 10  # the unedited file still loads


def test_check_against_plant_names_what_differs(social: SocialPositioning) -> None:
    meta, _ = Learner(social).state_dict()
    check_against_plant(meta, social, "here")  # its own plant: no complaint
    with pytest.raises(UwlInputError, match=r"here: saved state_low"):
        check_against_plant(meta, SocialPositioning(map_mm=1000.0), "here")
    with pytest.raises(UwlInputError, match=r"here: saved control_limit"):
        check_against_plant(meta, SocialPositioning(limit_mm=300.0), "here")
    with pytest.raises(UwlInputError, match=r"here: the checkpoint has no control_limit"):
        check_against_plant({k: v for k, v in meta.items() if k != "control_limit"},
                            social, "here")


def test_clone_is_a_checkpoint_round_trip_in_memory(social: SocialPositioning, drive,
                                                    assert_same_state) -> None:
    learner = Learner(social, seed=4)
    drive(learner, social, RewardTeacher(social.reward), START, 8)
    twin = clone_learner(learner, Learner)
    assert_same_state(learner.state_dict(), twin.state_dict())
    assert twin.networks is not learner.networks and twin.memory is not learner.memory
    other = learner.clone(config=LearnerConfig(system="A"))
    assert other.config.system == "A" and other.step == learner.step
    with pytest.raises(UwlInputError, match="state_low"):
        learner.clone(plant=SocialPositioning(map_mm=1000.0))
