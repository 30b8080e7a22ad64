"""Tests for :class:`uwl.config.LearnerConfig`'s dicts: a dict fills every missing field
with its default; format 1, as uwl wrote it before the format was named, reads as it meant
where it is named, through :func:`uwl.config.upgrade_config`."""

from __future__ import annotations

import json
from dataclasses import fields
from pathlib import Path

import pytest

from uwl import LearnerConfig, UwlInputError
from uwl.config import (
    ABSENT_MEANT,
    CONFIG_FORMAT,
    FORMAT_1_OMITTED,
    HINDSIGHT_OFF,
    upgrade_config,
)

FORMAT_1 = Path(__file__).resolve().parents[1] / "data" / "config-format-1.json"
"""``to_dict`` of four configurations as commit 334c152 wrote them (format 1)."""

PRESETS = {"default": LearnerConfig(), "A": LearnerConfig(system="A"),
           "faithful": LearnerConfig.faithful(),
           "for_people": LearnerConfig.for_people((0.2, 0.5, 0.3))}


def test_a_dict_fills_every_missing_field_with_its_default() -> None:
    assert LearnerConfig.from_dict({"system": "A"}) == LearnerConfig(system="A")
    assert LearnerConfig.from_dict({"format": CONFIG_FORMAT, "system": "A"}) == \
        LearnerConfig(system="A")
    assert LearnerConfig.from_dict({}) == LearnerConfig()
    assert LearnerConfig.from_dict(LearnerConfig(system="R").to_dict()) == \
        LearnerConfig.from_dict({"system": "R"})
    # any one field left out of a whole dict comes back at its default
    for f in fields(LearnerConfig):
        data = LearnerConfig.faithful().to_dict()
        del data[f.name]
        got = LearnerConfig.from_dict(data)
        assert getattr(got, f.name) == getattr(LearnerConfig(), f.name), f.name


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_to_dict_names_every_field_and_its_format(name: str) -> None:
    cfg = PRESETS[name]
    data = cfg.to_dict()
    assert data["format"] == CONFIG_FORMAT
    assert set(data) == {f.name for f in fields(LearnerConfig)} | {"format"}
    assert LearnerConfig.from_dict(json.loads(json.dumps(data))) == cfg
    assert LearnerConfig.from_dict(json.loads(json.dumps(cfg.cache_key())), version=1) == cfg


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_a_format_1_dict_reads_as_it_did_and_the_cache_key_is_unchanged(name: str) -> None:
    stored = json.loads(FORMAT_1.read_text())[name]
    assert "format" not in stored
    assert LearnerConfig.from_dict(stored, version=1) == PRESETS[name]
    assert LearnerConfig.from_dict({**stored, "format": 1}) == PRESETS[name]
    # the lab's cache keys are what 334c152 wrote, so stored runs are still found
    assert json.loads(json.dumps(PRESETS[name].cache_key())) == stored


def test_format_1_is_read_as_it_meant_only_where_it_is_named() -> None:
    # stored before hindsight existed: it names none of its fields, so they were off
    old = LearnerConfig.from_dict({"system": "A"}, version=1)
    assert old == LearnerConfig(system="A", **HINDSIGHT_OFF)
    assert old == LearnerConfig.from_dict({"format": 1, "system": "A"})
    assert old != LearnerConfig.from_dict({"system": "A"})
    assert upgrade_config({"system": "A"}, 1) == {**ABSENT_MEANT[1], "system": "A",
                                                  "format": CONFIG_FORMAT}
    assert upgrade_config({"system": "A"}) == {"system": "A", "format": CONFIG_FORMAT}
    with pytest.raises(UwlInputError, match="format 2 read as format 1"):
        LearnerConfig.from_dict(LearnerConfig().to_dict(), version=1)


def test_format_1_leaves_out_only_the_fields_it_left_out() -> None:
    assert set(FORMAT_1_OMITTED) <= set(ABSENT_MEANT[1])
    key = LearnerConfig.faithful().cache_key()
    assert key["hindsight"] == 0  # named in format 1 even when off
    assert "secant_step" not in key and "wall_probe" not in key


@pytest.mark.parametrize("version", [0, 3, "2", True, None])
def test_an_unknown_format_is_refused(version: object) -> None:
    with pytest.raises(UwlInputError, match="format"):
        LearnerConfig.from_dict({"format": version, "system": "A"})
    if version is not None:  # None: the current format
        with pytest.raises(UwlInputError, match="format"):
            LearnerConfig.from_dict({"system": "A"}, version=version)  # type: ignore[arg-type]
    if version not in (None, True):
        with pytest.raises(UwlInputError, match="format"):
            LearnerConfig().to_dict(version)  # type: ignore[arg-type]


def test_an_unknown_field_is_refused() -> None:
    with pytest.raises(UwlInputError, match="colour"):
        LearnerConfig.from_dict({"format": CONFIG_FORMAT, "colour": 1})
