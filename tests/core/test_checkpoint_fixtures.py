"""Checkpoints written by an earlier uwl still load, through :data:`uwl.checkpoint.UPGRADES`,
and the learner in them does exactly what it did when the file was written.

The files under ``tests/data/checkpoints/`` were written by commit 334c152 (checkpoint
format 3, its configuration in format 1) with ``tests/data/checkpoints/make.py``, which
also recorded, in ``actions.json``, what each loaded learner did next.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from uwl import Learner
from uwl.checkpoint import CHECKPOINT_FORMAT, read_checkpoint, upgrade

FIXTURES = Path(__file__).resolve().parents[1] / "data" / "checkpoints"
RECORD: dict[str, Any] = json.loads((FIXTURES / "actions.json").read_text())


def _make() -> Any:
    from tests.data.checkpoints import make

    return make


@pytest.mark.parametrize("name", sorted(RECORD["cases"]))
def test_a_format_3_file_loads_and_acts_as_it_did(name: str) -> None:
    make = _make()
    plant, config, _, _, clicks = make.cases()[name]
    case = RECORD["cases"][name]
    meta, _ = read_checkpoint(FIXTURES / f"{name}.npz")
    assert meta["format"] == 3 and "format" not in meta["config"]
    teacher = make.teacher_for(plant, clicks)
    learner = Learner.load(FIXTURES / f"{name}.npz", plant, teacher if clicks else None)
    assert learner.config == config
    states = np.array(case["probe_states"])
    assert np.array_equal(learner.output(states), np.array(case["outputs"]))
    controls, _ = make.drive(learner, plant, teacher, np.array(case["state"]),
                             RECORD["steps_after"])
    assert controls == case["controls"]
    assert repr(learner.prober) == case["prober"]  # as it was after those steps


@pytest.mark.parametrize("name", sorted(RECORD["cases"]))
def test_an_upgraded_file_saves_in_the_current_format_and_acts_the_same(
        name: str, tmp_path: Path) -> None:
    make = _make()
    plant, _, _, _, clicks = make.cases()[name]
    case = RECORD["cases"][name]
    old, arrays = read_checkpoint(FIXTURES / f"{name}.npz")
    meta, _ = upgrade(old, arrays, name)
    assert meta["format"] == CHECKPOINT_FORMAT and "quiet" not in meta
    assert meta["prober"]["quiet"] == old["quiet"] and meta["prober"]["rng"] == old["rng"]
    teacher = make.teacher_for(plant, clicks)
    learner = Learner.load(FIXTURES / f"{name}.npz", plant, teacher if clicks else None)
    path = tmp_path / "again.npz"
    learner.save(path, teacher if clicks else None)
    again_teacher = make.teacher_for(plant, clicks)
    again = Learner.load(path, plant, again_teacher if clicks else None)
    assert read_checkpoint(path)[0]["format"] == CHECKPOINT_FORMAT
    controls, _ = make.drive(again, plant, again_teacher, np.array(case["state"]),
                             RECORD["steps_after"])
    assert controls == case["controls"]
