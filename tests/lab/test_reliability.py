"""Tests for the reliability protocol's parts: the kill loop, the soak and the page."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lab.docgen.reliability import render
from lab.reliability.kills import kill_loop
from lab.reliability.soak import (
    SETUPS,
    click_cells,
    clicked_moves,
    soak,
    soak_to_file,
    update_log_bytes,
)
from uwl import UwlInputError


def test_every_kill_while_saving_leaves_a_loadable_checkpoint(tmp_path: Path) -> None:
    result = kill_loop(6, tmp_path, seed=0, max_delay_s=0.03)
    assert result["kills"] == 6 and result["loaded"] == 6 and result["refused"] == 0
    assert result["left_after_a_save"] == 0  # a save clears what killed saves left
    assert not list(tmp_path.glob(".learner.npz.*.tmp"))


@pytest.mark.parametrize("name", list(SETUPS))
def test_a_short_soak_measures_every_block(name: str) -> None:
    result = soak(SETUPS[name](), 500, seed=0, block=100)
    assert result["steps"] == 500 and [b["step"] for b in result["blocks"]] == [
        100, 200, 300, 400, 500]
    assert result["non_finite"] == 0 and result["past_limits"] == 0 and result["errors"] == 0
    assert all(b["rss_mib"] > 0 and b["us_per_step"] > 0 for b in result["blocks"])
    changes = [b["changes"] for b in result["blocks"]]
    assert changes == sorted(changes) and all(
        b["logged"] == min(b["changes"], 10_000) for b in result["blocks"])


def test_the_cells_a_click_can_reach_by_hand() -> None:
    from plants.preference import Peak, Preference
    from plants.social import SocialPositioning

    # two reward steps: 1 within 100 mm of (0, 0), 0 elsewhere; moves of at most 100 mm,
    # cells of 100 mm. The centre cell [-50, 50]^2 lies wholly on the top (its corner is
    # 71 mm out), so no click is ever about it; every other cell within 250 mm per axis
    # holds a state of reward 0 with a top state within 100 mm per axis (the corner cell
    # [150, 250]^2 too: from (150, 150) to (71, 71) is 79 mm per axis), none farther out
    disc = Preference(2, (Peak((0.0, 0.0), (100.0, 100.0), plateau=1.0),), name="disc")
    plant = SocialPositioning(disc, limit_mm=100.0, map_mm=150.0)
    plant.memory_resolution = 3  # a 3 x 3 map: the 8 cells around the centre
    assert click_cells(plant) == 8
    big = SocialPositioning(disc, limit_mm=100.0, map_mm=450.0)
    big.memory_resolution = 9  # a 9 x 9 map: the 5 x 5 block around the centre, less it
    assert click_cells(big) == 24
    from plants.cart_pole import CartPole

    assert click_cells(CartPole(3)) is None


def test_an_update_record_costs_hundreds_of_bytes() -> None:
    assert 150 < update_log_bytes(500) < 1000


def test_the_clicked_moves_are_measured_on_the_soaks_walks() -> None:
    moves = clicked_moves(SETUPS["one-peak-clicks"](), 300, seed=0)
    assert moves["clicks"] > 0 and 0 < moves["median"] <= moves["p99"] <= moves["longest"]
    assert moves["longest"] <= 500.0 and moves["patterns"] > 0
    # the cells that clicks on the learner's moves reach are among those moves up to K reach
    plant = SETUPS["one-peak-clicks"]().plant()
    assert moves["patterns"] <= moves["click_cells"] <= click_cells(plant) == 1244
    assert click_cells(plant, move=100.0) < click_cells(plant, move=300.0)


def test_the_soak_file_is_written_as_it_goes(tmp_path: Path) -> None:
    soak_to_file("cart-pole", 300, tmp_path / "s.json", block=100)
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["finished"] and data["planned"] == 300 and len(data["blocks"]) == 3
    with pytest.raises(UwlInputError, match="no soak 'boat'"):
        soak_to_file("boat", 10, tmp_path / "b.json")
    with pytest.raises(UwlInputError, match="steps"):
        soak(SETUPS["cart-pole"](), 0)


def test_the_page_shows_the_measured_numbers() -> None:
    block = {"step": 10, "rss_mib": 300.0, "us_per_step": 250.0, "patterns": 5,
             "changes": 20_000, "logged": 10_000}
    summary = {
        "fuzz": {"total": 14, "cases_per_target": 7, "seed": 0, "failures": 0,
                 "targets": [{"target": "memory rules", "accepted": 3, "refused": 4,
                              "failure": None}]},
        "kills": {"kills": 200, "loaded": 200, "refused": 0, "leftover_temporaries": 150,
                  "save_ms": 4.0, "max_delay_s": 0.05},
        "soak": {"cart-pole": {"steps": 10, "planned": 1_000_000, "finished": False,
                               "walk_steps": 50, "click_cells": 1244, "blocks": [block]}},
        "log": {"record_bytes": 2**20 / 10_000, "kept": 10_000},
        "moves": {"steps": 50_000, "clicks": 9_000, "median": 52.0, "p99": 150.0,
                  "longest": 170.4, "patterns": 450, "click_cells": 620},
        "noisy": {"seeds": [0, 1], "walks": 20, "steps": 400,
                  "rows": [{"wrong": 0.1, "delay": 2, "rate": 0.05, "success": 0.5,
                            "competent": 1, "competence": 4.0, "seeds": [0, 1]}]},
        "sweep_timing": {"runs": 200, "walks": 5, "steps": 100, "cpus": 2, "jobs": 2,
                         "local_s": 60.0, "ray_s": 70.0, "ray_start_s": 5.0,
                         "identical": True},
    }
    page = render(summary, "figures/x.png")
    assert "**200 of 200**" in page and "| memory rules | 7 | 3 | 4 | none |" in page
    assert ("| cart-pole | 50 | 10 of 1,000,000 (stopped) |" in page
            and "| 5 → 5 (1,244) | 10 | 300.0, 300.0, 300.0 | 250 → 250 | 20,000 (10,000) |"
            in page)
    assert "170 mm at the longest" in page
    assert "no longer than 170 mm reach 620 cells" in page
    assert "such a log would hold as 2 MiB at the end and the bounded one holds as 1.0" in page
    assert "| 10% | 2 | 5% | 0.50 | 4.0 (1/2) |" in page
    assert "60.0 s on the local engine" in page and "results identical" in page


@pytest.mark.slow
def test_the_quick_protocol_runs_end_to_end(tmp_path: Path) -> None:
    from lab.reproduce import ReproduceOptions, reproduce

    summary = reproduce("reliability", ReproduceOptions(seeds=1, out=tmp_path, quick=True,
                                                        jobs=2))
    assert summary["fuzz"]["failures"] == 0 and summary["kills"]["refused"] == 0
    assert (tmp_path / "figures" / "soak.png").is_file()
    assert render(summary, "x.png").startswith("# Reliability")
