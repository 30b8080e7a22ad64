"""The Chapter 5 and 6 protocols at a tiny budget: they run, write what they promise, and
give the same numbers whatever the worker count; plus their hand-checked parts."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from lab.docgen.reproduction import write_page
from lab.reproduce import QUICK_NOTE, ReproduceOptions, quick_labelled, reproduce
from lab.reproduce.ch6 import walk_events
from lab.reproduce.clicks import Route, SimulatedPerson
from lab.reproduce.common import representative, spread
from uwl import UwlInputError
from uwl.cli.commands import main


def _run(name: str, out: Path, seeds: int = 1, jobs: int = 1, figures: bool = False
         ) -> dict[str, Any]:
    return reproduce(name, ReproduceOptions(seeds=seeds, out=out, jobs=jobs, quick=True,
                                            figures=figures, show_progress=False))


def _results(out: Path, seed: int = 0) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((out / f"seed-{seed}" / "results.json").read_text())
    return data


def _without_cost(per_seed: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in m.items() if k != "cpu_s"} for m in per_seed]


def test_ch5_writes_its_summary_results_and_figures(tmp_path: Path) -> None:
    out = tmp_path / "ch5"
    summary = _run("ch5-one-peak", out, figures=True)
    assert json.loads((out / "summary.json").read_text())["protocol"] == "ch5-one-peak"
    assert {c["claim"] for c in summary["claims"]} >= {"success from walk 2 on"}
    assert all(c["verdict"] in ("reproduced", "not reproduced", "not measured")
               for c in summary["claims"])
    # at a quick budget every verdict is labelled as meaningless, and the headline says so
    assert all(c["note"] == QUICK_NOTE for c in summary["claims"])
    assert summary["headline"][0].startswith(QUICK_NOTE)
    report = _results(out)
    assert [w["index"] for w in report["walks"]] == [1, 2, 3, 4]
    assert report["config"]["normalised_step"] is False  # the thesis's method
    for fig in summary["figures"]:
        assert (out / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "fig5-4-integrated-output" in " ".join(summary["figures"])


def test_results_do_not_depend_on_the_worker_count_and_seeds_are_reused(
        tmp_path: Path) -> None:
    one = _run("ch5-one-peak", tmp_path / "one", seeds=2, jobs=1)
    two = _run("ch5-one-peak", tmp_path / "two", seeds=2, jobs=2)
    assert _without_cost(one["per_seed"]) == _without_cost(two["per_seed"])
    stamp = (tmp_path / "one" / "seed-1" / "results.json").stat().st_mtime_ns
    again = _run("ch5-one-peak", tmp_path / "one", seeds=2, jobs=1)
    assert again["per_seed"] == one["per_seed"]
    assert (tmp_path / "one" / "seed-1" / "results.json").stat().st_mtime_ns == stamp


def test_the_corridor_indexes_walks_across_both_halves(tmp_path: Path) -> None:
    out = tmp_path / "ch6-corridor-a"
    summary = _run("ch6-corridor-a", out)
    report = _results(out)
    assert [(w["index"], w["phase"]) for w in report["walks"]] == [
        (1, "upper"), (2, "upper"), (3, "upper"), (4, "lower"), (5, "lower")]
    assert all(w["start_mm"][1] >= 0 for w in report["walks"][:3])
    assert all(w["start_mm"][1] <= 0 for w in report["walks"][3:])
    assert len(summary["per_seed"][0]["retention_mse"]) == 2
    ar = _run("ch6-corridor-ar", tmp_path / "ch6-corridor-ar")
    assert ar["config"]["system"] == "AR"
    assert _results(tmp_path / "ch6-corridor-ar")["system"] == "AR"


def test_the_single_walk_starts_from_the_corridor_state_or_its_own(tmp_path: Path) -> None:
    _run("ch6-corridor-a", tmp_path / "suite" / "ch6-corridor-a")
    reused = _run("ch6-single-walk", tmp_path / "suite" / "ch6-single-walk")
    alone = _run("ch6-single-walk", tmp_path / "alone" / "ch6-single-walk")
    assert _results(tmp_path / "suite" / "ch6-single-walk")["upper_walks_from"] == \
        "ch6-corridor-a"
    assert _results(tmp_path / "alone" / "ch6-single-walk")["upper_walks_from"] == "this run"
    assert _without_cost(reused["per_seed"]) == _without_cost(alone["per_seed"])
    assert set(reused["metrics"]["systems"]) == {"A", "R", "AR"}


def test_clicks_runs_three_phases(tmp_path: Path) -> None:
    out = tmp_path / "clicks"
    summary = _run("ch6-clicks", out)
    assert set(summary["metrics"]) == {"target", "around", "difficult"}
    walks = _results(out)["walks"]
    assert [w["index"] for w in walks] == list(range(1, len(walks) + 1))
    assert walks[0]["phase"] == "target"
    assert walks[-1]["phase"] == "difficult"


def test_the_cli_runs_a_protocol(tmp_path: Path) -> None:
    out = tmp_path / "cli"
    assert main(["reproduce", "ch6-clicks", "--quick", "--seeds", "1", "--jobs", "1",
                 "--no-figures", "--out", str(out)]) == 0
    assert (out / "summary.json").is_file() and (out / "seed-0" / "results.json").is_file()


def test_the_cli_runs_uwls_default_learner(tmp_path: Path) -> None:
    out = tmp_path / "cli-uwl"
    assert main(["reproduce", "ch5-one-peak", "--quick", "--seeds", "1", "--jobs", "1",
                 "--no-figures", "--variant", "uwl", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["variant"] == "uwl" and summary["config"]["probe"] == "axes"


def test_a_variant_only_for_the_protocols_that_have_one(tmp_path: Path) -> None:
    options = ReproduceOptions(seeds=1, out=tmp_path / "x", quick=True, show_progress=False)
    with pytest.raises(UwlInputError, match="ch4-rl runs one method only"):
        reproduce("ch4-rl", options, "uwl")
    with pytest.raises(UwlInputError, match="variant must be one of thesis, uwl"):
        reproduce("ch5-one-peak", options, "best")
    assert not (tmp_path / "x").exists()  # refused before anything was written


def test_the_page_is_written_from_the_summaries(tmp_path: Path) -> None:
    runs = tmp_path / "runs"
    _run("ch5-one-peak", runs / "ch5-one-peak", figures=True)
    page = write_page(runs, tmp_path / "docs")
    text = page.read_text()
    assert "## Verdicts" in text and "success from walk 2 on" in text
    assert "Not run" in text  # the protocols that were not run say so
    figures = list((tmp_path / "docs" / "figures" / "reproduction").glob("*.png"))
    assert figures and all(f.stat().st_size < 80_000 for f in figures)
    compact = json.loads((tmp_path / "docs" / "reproduction-summary.json").read_text())
    assert compact["ch5-one-peak"]["seeds"] == [0]


# -- parts checked by hand --------------------------------------------------------------------
def test_walk_events_by_hand() -> None:
    got = walk_events(np.array([0.0, 1.0, 1.0, 0.5, 1.0, 1.0, 1.0]), 1.0, 3)
    assert got == {"entries": 2, "exits": 1, "stopped": True, "stop_step": 5,
                   "first_entry_step": 2, "field_stop_step": None}
    assert walk_events(np.array([1.0, 0.0]), 1.0, 1)["stop_step"] is None


def test_walk_events_tell_a_probe_from_the_field_by_hand() -> None:
    # the top reached at step 2; left by the field at step 4 (back at 5), by a probe at
    # step 7 (back at 8): the field holds the top from step 5, the walk from step 8
    reward = np.array([0.5, 1.0, 1.0, 0.9, 1.0, 1.0, 0.9, 1.0, 1.0, 1.0])
    probe = np.zeros(10, dtype=bool)
    probe[6] = True
    got = walk_events(reward, 1.0, 3, probe)
    assert (got["first_entry_step"], got["stop_step"], got["field_stop_step"]) == (2, 8, 5)
    assert got["stopped_but_probes"]
    probe[3] = True  # every exit a probe: the field held it from the first entry
    assert walk_events(reward, 1.0, 3, probe)["field_stop_step"] == 2
    # a probe in the last 4 steps (at step 7, back at 8): stopped but for probes, not
    # stopped; left by the field there instead, neither
    assert walk_events(reward, 1.0, 4, probe)["stopped_but_probes"]
    assert not walk_events(reward, 1.0, 4, probe)["stopped"]
    probe[6] = False
    assert not walk_events(reward, 1.0, 4, probe)["stopped_but_probes"]
    assert walk_events(np.zeros(4), 1.0, 2, probe[:4])["first_entry_step"] is None


def test_spread_and_representative_by_hand() -> None:
    s = spread([4.0, None, 1.0, 2.0, float("nan"), 3.0])
    assert (s["n"], s["median"], s["min"], s["max"]) == (4, 2.5, 1.0, 4.0)
    assert spread([None])["n"] == 0
    assert representative([7, 8, 9], [0.1, 0.5, 0.9]) == 8
    assert representative([7, 8], [1.0, 3.0]) == 7  # a tie goes to the lower seed


def test_the_route_around_the_person_by_hand() -> None:
    straight = Route("s", (0.0, 1000.0))
    assert straight.cost(np.array([0.0, -1000.0])) == pytest.approx(2000.0)
    around = Route("a", (0.0, 1000.0), 900.0)
    # two tangents of sqrt(1000^2 - 900^2) and an arc of 900 (pi - 2 acos 0.9)
    by_hand = 2 * math.sqrt(1000**2 - 900**2) + 900 * (math.pi - 2 * math.acos(0.9))
    assert around.cost(np.array([0.0, -1000.0])) == pytest.approx(by_hand)
    assert around.cost(np.array([1000.0, 1000.0])) == pytest.approx(1000.0)  # clear line
    with pytest.raises(UwlInputError):
        Route("bad", (0.0, 500.0), 900.0)


def test_the_simulated_person_clicks_as_stated() -> None:
    route = Route("t", (-1000.0, 1000.0))
    always = SimulatedPerson(route, comment_rate=1.0, wrong=0.0)
    assert always.feedback(np.array([-1000.0, 0.0]), np.array([-1000.0, 500.0])) == 1.0
    assert always.feedback(np.array([-1000.0, 500.0]), np.array([-1000.0, 440.0])) == -1.0
    assert always.feedback(np.array([-1000.0, 1000.0]), np.array([-1000.0, 1000.0])) == 1.0
    # standing (moved under 25 mm) away from the goal: no click; the comments due wait for
    # the next moves of 25 mm or more, one per move
    assert always.feedback(np.array([0.0, 0.0]), np.array([10.0, 20.0])) == 0.0
    assert always.feedback(np.array([0.0, 0.0]), np.array([10.0, 20.0])) == 0.0
    assert always.pending == 2
    assert always.feedback(np.array([0.0, 0.0]), np.array([25.0, 0.0])) == -1.0
    assert always.pending == 2  # one more came due, one was given
    eager = SimulatedPerson(route, comment_rate=1.0, wrong=0.0, still=0.0)
    assert eager.feedback(np.array([0.0, 0.0]), np.array([0.0, 0.0])) == -1.0
    wrong = SimulatedPerson(route, comment_rate=1.0, wrong=1.0)
    assert wrong.feedback(np.array([-1000.0, 0.0]), np.array([-1000.0, 500.0])) == -1.0
    silent = SimulatedPerson(route, comment_rate=0.0)
    assert silent.feedback(np.array([0.0, 0.0]), np.array([-1000.0, 1000.0])) == 0.0
    sparse = SimulatedPerson(route, comment_rate=0.084, seed=3)
    clicks = [sparse.feedback(np.array([0.0, 0.0]), np.array([-100.0, 100.0]))
              for _ in range(20_000)]
    assert np.mean(np.array(clicks) != 0) == pytest.approx(0.084, abs=0.006)
    assert sparse.counts["rewarding"] + sparse.counts["penalising"] == \
        int(np.sum(np.array(clicks) != 0))
    with pytest.raises(UwlInputError, match="wrong"):
        SimulatedPerson(route, wrong=1.5)
    with pytest.raises(UwlInputError, match="still"):
        SimulatedPerson(route, still=-1.0)


def test_the_simulated_person_is_a_public_person() -> None:
    from uwl import Person

    assert isinstance(SimulatedPerson(Route("t", (-1000.0, 1000.0))), Person)


def test_teachers_runs_every_method_with_every_person(tmp_path: Path) -> None:
    from lab.docgen.teachers import page
    from lab.reproduce.teachers import METHODS, PEOPLE, PREFERENCES

    out = tmp_path / "teachers"
    summary = _run("teachers", out)
    assert summary["preferences"] == list(PREFERENCES) == ["one-peak", "corridor"]
    for pref in PREFERENCES:
        assert set(summary["table"][pref]) == {p.name for p in PEOPLE}
        assert all(set(row) == set(METHODS) for row in summary["table"][pref].values())
        assert set(summary["change"][pref]) == set(METHODS)
    seed = _results(out)
    # the quick budget: 2 walks of 30 steps; a 5% person gives few clicks in 60 steps
    clicks = seed["one-peak"]["rows"][PEOPLE[0].name]["uwl"]["clicks"]
    assert 0 <= clicks <= 60
    # the corridor is its own run, stored apart: its walks start elsewhere
    assert (out / "seed-0" / "corridor-uwl" / "metrics.json").is_file()
    text = page(summary)
    assert "| oracle, 5%, on time |" in text and "### A change of preference" in text
    assert "## `one-peak`" in text and "## `corridor`" in text
    assert text.count("- Person clicking on 5% of steps") == 2
    # each method is cached apart, under a key that holds its own settings: a rerun reads
    # every method back, and a change of uwl's configuration reruns uwl alone
    from lab.reproduce.teachers import QUICK, method_settings, run_method

    stored = (out / "seed-0" / "uwl" / "metrics.json").stat().st_mtime_ns
    again = run_method(0, "uwl", out, QUICK)
    assert all(again["rows"][p.name] == seed["one-peak"]["rows"][p.name]["uwl"]
               for p in PEOPLE) and \
        (out / "seed-0" / "uwl" / "metrics.json").stat().st_mtime_ns == stored
    assert method_settings("uwl") != method_settings("uwl-thesis")
    assert all(s["penalty_credit"] == "none" for s in method_settings("uwl"))


def test_quick_labels_only_summaries_with_verdicts() -> None:
    plain = {"headline": ["balanced 2/2"], "configs": {}}
    assert quick_labelled(plain) == plain  # no claims, nothing to label
    claims = [{"claim": "a", "verdict": "reproduced"}, {"claim": "b", "verdict": "reproduced"},
              {"claim": "c", "verdict": "not reproduced"}]
    got = quick_labelled({"headline": ["h"], "claims": claims})
    assert got["headline"] == [f"{QUICK_NOTE} (2 reproduced, 1 not reproduced): the tiny "
                               "budget only checks that the protocol runs", "h"]
    assert [c["verdict"] for c in got["claims"]] == ["reproduced", "reproduced",
                                                     "not reproduced"]
    assert "note" not in claims[0]  # the summary given is left as it was


def test_teachers_page_bounds_the_ratio_of_a_method_that_never_got_there() -> None:
    from lab.docgen.teachers import ratio_text

    assert ratio_text("tamer", 26.0, None, "walks", 40) == (
        "tamer did not become competent on the median seed (uwl: 26 walks; it needs more "
        "than the 40 walks, so at least 1.54 times uwl's)")
    assert ratio_text("tamer", 20.0, 60.0, "clicks") == (
        "tamer needs 3.00 times uwl's clicks (60 against 20)")
    assert ratio_text("tamer", None, 60.0, "clicks").startswith("no ratio")


def test_teachersclicks_ratio_text_is_judged_on_the_median_seed() -> None:
    from lab.docgen.teachers import clicks_ratio_text

    uwl = {"clicks_to_competence": {"median": 20.0}}
    # TAMER competent on 2 of 20 seeds: its median seed never got there, the 2 are named apart
    few = {"clicks_to_competence": {"median": 225.0}, "walks_to_competence_median": None,
           "competent_share": 0.1}
    assert clicks_ratio_text(uwl, few) == (
        "TAMER did not become competent on the median seed (uwl: 20 clicks); on the 10% of "
        "seeds where it did, it needed a median 225 clicks, 11.25 times uwl's")
    most = {**few, "walks_to_competence_median": 12.0, "competent_share": 0.8}
    assert clicks_ratio_text(uwl, most) == "TAMER needs 11.25 times uwl's clicks (225 against 20)"
    none = {"clicks_to_competence": {"median": None}, "walks_to_competence_median": None,
            "competent_share": 0.0}
    assert clicks_ratio_text(uwl, none) == ("TAMER did not become competent on the median seed "
                                        "(uwl: 20 clicks)")
