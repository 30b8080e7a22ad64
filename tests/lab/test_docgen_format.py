"""The result pages' formatters (``lab.docgen.format``), worked by hand, and the templates'
environment they are registered in."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path

import pytest

from lab.docgen import format as fmt
from lab.docgen.format import (
    FULL,
    IQR,
    IQR_N,
    NONE,
    QUARTILES,
    RANGE,
    Spread,
    auto,
    fixed,
    general,
    grouped,
    meets,
    percent,
    plural,
    share,
    sig,
    spread,
    trimmed,
    verdict,
)
from lab.docgen.pages import environment

STATS = {"median": 1234.5, "q25": 1000.25, "q75": 1500.75, "min": 12.0, "max": 20000.0,
         "n": 8}


def test_numbers_worked_by_hand() -> None:
    assert fixed(0.456) == "0.46"
    assert fixed(0.456, 1) == "0.5"
    assert fixed(3, 0) == "3"
    assert grouped(24202) == "24,202"
    assert grouped(1234.567, 2) == "1,234.57"
    assert general(3.0) == "3"
    assert general(2.5) == "2.5"
    assert sig(0.012345) == "0.0123"
    assert sig(123456.0) == "1.23e+05"
    assert trimmed(0.50) == "0.5"
    assert trimmed(2.0) == "2"
    assert trimmed(0.125, 1) == "0.1"
    assert trimmed(2.6, 0) == "3"
    assert percent(0.125) == "12%"
    assert percent(0.125, 1) == "12.5%"
    assert share(0.25, 20) == "5 of 20"
    assert plural(1, "seed") == "1 seed"
    assert plural(3, "seed") == "3 seeds"


def test_auto_reads_any_value_of_a_summary() -> None:
    assert auto(True) == "yes"
    assert auto(False) == "no"
    assert auto(7) == "7"
    assert auto(0.5) == "0.5"
    assert auto(0.0) == "0"
    assert auto(12.345) == "12.3"
    assert auto(0.001234) == "1.23e-03"
    assert auto(12345.0) == "1.23e+04"
    assert auto([1, 0.5, None]) == f"[1, 0.5, {NONE}]"
    assert auto("A-R") == "A-R"


@pytest.mark.parametrize("f", [fixed, grouped, general, sig, trimmed, auto, percent])
def test_every_formatter_marks_a_missing_value_the_same_way(f: Callable[[None], str]) -> None:
    assert f(None) == NONE


def test_the_one_none_mark() -> None:
    assert NONE == "—"
    assert share(None, 10) == NONE
    assert auto(math.nan) == NONE
    assert auto(math.inf) == NONE
    for shape in (IQR, IQR_N, RANGE, QUARTILES, FULL):
        assert spread(None, shape) == NONE
        assert spread({}, shape) == NONE
        assert spread({"n": 0, "median": None}, shape) == NONE


def test_spreads_worked_by_hand() -> None:
    assert spread(STATS) == "1234 (1000-1501)"  # round half to even: 1234.5 -> 1234
    assert spread(STATS, IQR, 1) == "1234.5 (1000.2-1500.8)"
    assert spread(STATS, IQR_N, unit=" mm") == "1234 mm (1000-1501), n = 8"
    assert spread(STATS, RANGE, number="grouped") == "1,234 [12, 20,000]"
    assert spread({"median": 0.5, "q25": 0.25, "q75": 0.75}, QUARTILES, 2,
                  number="trimmed") == "0.5 [0.25, 0.75]"
    assert spread(STATS, FULL, number="auto") == (
        "**1.23e+03** (IQR 1e+03 to 1.5e+03; range 12 to 2.00e+04; n = 8)")


def test_a_target_is_met_or_missed() -> None:
    assert meets(0.9, 0.9, True) and not meets(0.89, 0.9, True)
    assert meets(10, 10, False) and not meets(11, 10, False)
    assert not meets(None, 10, False)  # never got there: no bound is met
    assert not meets(None, 0.9, True)
    assert verdict(True) == "met"
    assert verdict(meets(None, 10, False)) == "missed"


def test_a_spread_is_read_once_whatever_holds_it() -> None:
    s = Spread.of(STATS)
    assert s == Spread(median=1234.5, q25=1000.25, q75=1500.75, min=12.0, max=20000.0, n=8)
    assert Spread.of(s) is s
    assert Spread.of({"median": 3, "min": 1, "max": 5}) == Spread(3, min=1, max=5)
    assert Spread.of({"median": None, "n": 0}) is None
    assert spread(s, RANGE) == spread(STATS, RANGE)


def test_the_templates_see_every_formatter_as_a_filter() -> None:
    env = environment()
    assert set(fmt.FILTERS) <= set(env.filters)
    page = env.from_string("{{ x | fixed(1) }}; {{ s | spread(RANGE, number='grouped') }}; "
                           "{{ none | grouped }}; {{ 3 | plural('seed') }}")
    assert page.render(x=0.25, s=STATS, none=None) == f"0.2; 1,234 [12, 20,000]; {NONE}; 3 seeds"


@pytest.mark.parametrize("page", ["pole-balancing", "set-points", "passing"])
def test_a_committed_page_is_what_its_template_renders_from_its_json(page: str) -> None:
    """The pages whose JSON keeps everything they show: rendered again from it, each is
    the committed page, byte for byte (regenerate both together)."""
    from lab.docgen import passing, pole, set_points

    docs = Path(__file__).resolve().parents[2] / "docs"
    summary = json.loads((docs / f"{page}.json").read_text())
    if page == "pole-balancing":
        got = pole.render(summary, {"curves": "figures/pole/episodes.png",
                                    "references": "figures/pole/references.png"}) + "\n"
    elif page == "set-points":
        got = set_points.render(summary, {"successes": "figures/set-points/successes.png"}) + "\n"
    else:
        got = passing.render(summary, "figures/passing")
    assert got == (docs / f"{page}.md").read_text()
