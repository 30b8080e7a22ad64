"""Kills while saving: a process that saves a checkpoint over and over is killed (SIGKILL)
at random moments, and after every kill the last checkpoint must load.

:func:`kill_loop` forks a child from the already-imported parent (so a kill costs
milliseconds, not an interpreter's start), lets it learn a step and save, over and over,
kills it after a random delay, and loads what the file then holds. A save writes a
temporary file, flushes it to the disk and renames it over the checkpoint
(:func:`uwl.checkpoint.atomic_write_bytes`), so the file is always a whole checkpoint: the
one before the interrupted save, or the interrupted one itself if the rename had happened.
The temporary file of a killed save stays until the next save removes it
(:func:`uwl.checkpoint.clear_stale_temporaries`).
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path
from typing import Any

import numpy as np

from uwl import Learner, RewardTeacher, UwlInputError


def _saver(learner: Learner, path: Path, teacher: RewardTeacher) -> None:
    """The child: learn a step and save, until killed."""
    plant = learner.plant
    x = np.array([-400.0, 700.0])
    rng = np.random.default_rng(os.getpid())
    while True:
        y = learner.act(x)
        x_next, _ = plant.step(x, y)
        learner.observe(x, y, x_next, teacher.feedback(x, x_next))
        x = x_next if rng.random() > 0.01 else plant.sample_start(rng)
        learner.save(path)


def kill_loop(kills: int, folder: Path, seed: int = 0, max_delay_s: float = 0.05
              ) -> dict[str, Any]:
    """Kill a saving process ``kills`` times and load the checkpoint after each kill.

    Parameters
    ----------
    kills
        How many kills (at least 200 for the report).
    folder
        Where the checkpoint is written.
    seed
        Seeds the delays before each kill.
    max_delay_s
        Each kill comes a delay uniform in [0, ``max_delay_s``] after the child started;
        a save takes a few milliseconds, so most kills land inside one.

    Returns
    -------
    dict
        ``kills``, ``loaded`` (loads that gave a learner), ``refused`` (loads that raised
        a UwlInputError: a lost checkpoint), ``leftover_temporaries`` (temporary files a
        kill left behind, which the next save removes), ``left_after_a_save`` (temporary
        files still there after one more save, removed after counting: 0 unless a save
        fails to clear a killed one's), ``saves_completed`` (steps the file advanced by,
        in all) and ``save_ms`` (the mean time of one save).
    """
    from plants.social import SocialPositioning

    if kills < 1:
        raise UwlInputError(f"kills must be at least 1, got {kills}")
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "learner.npz"
    plant = SocialPositioning("one-peak")
    teacher = RewardTeacher(plant.reward)
    learner = Learner(plant, seed=seed)
    x = np.array([-400.0, 700.0])
    for _ in range(300):  # a memory with some patterns, so that a save has work to do
        y = learner.act(x)
        x_next, _ = plant.step(x, y)
        learner.observe(x, y, x_next, teacher.feedback(x, x_next))
        x = x_next
    t = time.perf_counter()
    for _ in range(10):
        learner.save(path)
    save_ms = (time.perf_counter() - t) / 10 * 1e3
    rng = np.random.default_rng(seed)
    loaded = refused = leftovers = advanced = 0
    seen: set[str] = set()
    last_step = learner.step
    for _ in range(kills):
        pid = os.fork()
        if pid == 0:  # the child saves until it is killed
            try:
                _saver(learner, path, teacher)
            finally:
                os._exit(1)
        time.sleep(rng.uniform(0.0, max_delay_s))
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        try:
            back = Learner.load(path, plant)
            loaded += 1
            advanced += back.step - last_step
            learner, last_step = back, back.step  # the next child goes on from the file
        except UwlInputError:
            refused += 1
        present = {tmp.name for tmp in folder.glob(".learner.npz.*.tmp")}
        leftovers += len(present - seen)  # the next child's first save clears them
        seen = present
    learner.save(path)  # clears what the last kill left
    stale = list(folder.glob(".learner.npz.*.tmp"))
    for tmp in stale:
        tmp.unlink()
    return {"kills": kills, "loaded": loaded, "refused": refused,
            "leftover_temporaries": leftovers, "left_after_a_save": len(stale),
            "saves_completed": advanced, "save_ms": save_ms, "max_delay_s": max_delay_s}
