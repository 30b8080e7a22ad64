"""Fuzzing of the public entry points (:mod:`lab.reliability.fuzz`): every generated
call is accepted or refused with one :class:`uwl.UwlInputError`, a refused one leaving its
object as it was. The default suite tries a few hundred calls; the slow run over 10,000."""

from __future__ import annotations

from pathlib import Path

import pytest

from lab.reliability.fuzz import TARGETS, run_target
from uwl import UwlInputError

FAST_CASES = 60
SLOW_CASES = 1500  # x 7 targets: 10,500 calls


@pytest.mark.parametrize("name", list(TARGETS))
def test_fuzzed_calls_are_accepted_or_cleanly_refused(name: str, tmp_path: Path) -> None:
    counts = run_target(name, FAST_CASES, seed=0, folder=tmp_path)
    assert counts["accepted"] + counts["refused"] == FAST_CASES
    assert counts["refused"] > 0  # the generator does reach the bad values


@pytest.mark.slow
@pytest.mark.parametrize("name", list(TARGETS))
def test_ten_thousand_fuzzed_calls(name: str, tmp_path: Path) -> None:
    counts = run_target(name, SLOW_CASES, seed=1, folder=tmp_path)
    assert counts["accepted"] + counts["refused"] == SLOW_CASES
    assert counts["accepted"] > 0 and counts["refused"] > 0


def test_the_same_seed_tries_the_same_calls(tmp_path: Path) -> None:
    a = run_target("memory rules", 40, seed=3, folder=tmp_path)
    assert run_target("memory rules", 40, seed=3, folder=tmp_path) == a


def test_an_unknown_target_is_refused() -> None:
    with pytest.raises(UwlInputError, match="no fuzz target 'nothing'"):
        run_target("nothing", 1)
