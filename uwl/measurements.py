"""System measurements, the thesis's contribution 4 (5.4.2, 8.1).

Per step: each network's output, the reward, each thread's error and learning rate, the
training-data updates and the training set's size. A :class:`Record` collects them as
columns, saves them as NPZ or JSON, and feeds the figures.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from uwl.checks import FloatArray
from uwl.memory import Update
from uwl.threads import ThreadStep


@dataclass(frozen=True)
class StepMeasurement:
    """What the learner measured in one call of ``observe``."""

    step: int
    """The step ``k``."""
    output: FloatArray
    """The control ``y`` applied at the step (m,)."""
    feedback: float
    """The feedback ΔR."""
    updates: tuple[Update, ...]
    """The changes of the training memory the step made (8-6, 8-7, 6-3, 6-4)."""
    memory_size: int
    """Patterns in the memory after the step."""
    adaptive: ThreadStep
    """The adaptive thread's error, rate and patterns (5-8, 5-10); NaN if it did not run."""
    reactive: ThreadStep
    """The reactive thread's error, rate and patterns (6-1, 6-2); NaN if it did not run."""
    probe: bool = False
    """Whether the move was one the learner's prober chose (:mod:`uwl.probing`), not its
    field's."""


COLUMNS = (
    "walk", "step", "x", "y", "x_next", "reward", "feedback", "hit_wall",
    "adaptive_error", "adaptive_rate", "adaptive_mse", "reactive_error", "reactive_rate",
    "reactive_patterns", "updates", "updates_primary", "updates_secondary", "memory_size",
)


@dataclass
class Record:
    """Columns of per-step measurements, one row per step of every walk."""

    columns: dict[str, list[object]] = field(default_factory=lambda: {c: [] for c in COLUMNS})
    """The values of each column of :data:`COLUMNS`, one per step, oldest first."""

    def append(self, walk: int, x: FloatArray, x_next: FloatArray, reward: float,
               hit_wall: bool, m: StepMeasurement) -> None:
        """Add one step.

        Parameters
        ----------
        walk
            The walk's index.
        x, x_next
            The states before and after the step.
        reward
            The reward of ``x_next``.
        hit_wall
            Whether the plant stopped at its region's edge.
        m
            What the learner measured.
        """
        c = self.columns
        c["walk"].append(walk)
        c["step"].append(m.step)
        c["x"].append(np.asarray(x, dtype=np.float64))
        c["y"].append(np.asarray(m.output, dtype=np.float64))
        c["x_next"].append(np.asarray(x_next, dtype=np.float64))
        c["reward"].append(float(reward))
        c["feedback"].append(float(m.feedback))
        c["hit_wall"].append(bool(hit_wall))
        c["adaptive_error"].append(m.adaptive.error)
        c["adaptive_rate"].append(m.adaptive.rate)
        n_a = max(m.adaptive.patterns, 1)
        c["adaptive_mse"].append(2.0 * m.adaptive.error / n_a)
        c["reactive_error"].append(m.reactive.error)
        c["reactive_rate"].append(m.reactive.rate)
        c["reactive_patterns"].append(m.reactive.patterns)
        c["updates"].append(len(m.updates))
        c["updates_primary"].append(sum(u.rule in ("8-6", "6-3", "hindsight") for u in m.updates))
        c["updates_secondary"].append(sum(u.rule in ("8-7", "6-4", "hold") for u in m.updates))
        c["memory_size"].append(m.memory_size)

    def __len__(self) -> int:
        return len(self.columns["step"])

    def arrays(self) -> dict[str, NDArray[np.generic]]:
        """The columns as numpy arrays (vectors become 2-D)."""
        return {k: np.asarray(v) for k, v in self.columns.items()}

    def save_npz(self, path: str | Path) -> None:
        """Write the record as a compressed NPZ file.

        Parameters
        ----------
        path
            The file.
        """
        np.savez_compressed(path, **self.arrays())  # type: ignore[arg-type]

    def to_json(self) -> dict[str, list[object]]:
        """The record as JSON values (NaN becomes null)."""
        out: dict[str, list[object]] = {}
        for k, v in self.arrays().items():
            arr = np.asarray(v)
            if arr.dtype.kind == "f":
                out[k] = np.where(np.isnan(arr), np.array(None), arr.astype(object)).tolist()
            else:
                out[k] = arr.tolist()
        return out

    def save_json(self, path: str | Path) -> None:
        """Write the record as JSON.

        Parameters
        ----------
        path
            The file.
        """
        Path(path).write_text(json.dumps(self.to_json()))

    @classmethod
    def load_npz(cls, path: str | Path) -> Record:
        """Read a record written by :meth:`save_npz`.

        Parameters
        ----------
        path
            The file.

        Returns
        -------
        Record
            The record.
        """
        rec = cls()
        with np.load(path) as data:
            for k in COLUMNS:
                rec.columns[k] = list(data[k])
        return rec
