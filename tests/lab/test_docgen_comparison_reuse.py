"""``python -m lab.docgen.comparison --reuse``: rows read back from an earlier JSON."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import lab.docgen.comparison as docgen
from lab.compare.figures import plot_learning_curves, stored_curves
from lab.compare.runs import FULL, QUICK
from lab.docgen.comparison import KEEP, PREFERENCES, main
from uwl.errors import UwlInputError


def _rows(seeds: list[int], walks: list[int | None], regret: float, compute: float
          ) -> dict[str, Any]:
    """A method's stored per-seed lists, as ``docs/comparison.json`` keeps them."""
    steps = QUICK.steps
    return {
        "seeds": seeds,
        "walks_to_competence": walks,
        "steps_to_competence": [None if w is None else w * steps for w in walks],
        "regret_40": [regret + s for s in seeds],
        "regret_after_5": [regret / 2 + s for s in seeds],
        "compute_s_per_step": [compute * (1 + s) for s in seeds],
        "walks_run": [QUICK.lri_walks for _ in seeds],
        "env_steps_run": [QUICK.lri_walks * steps for _ in seeds],
        "window_success": [[0.3] for _ in seeds],
        "stopped_at_deadline": [False for _ in seeds],
    }


def _earlier(path: Path) -> dict[str, Any]:
    """A fake earlier ``comparison.json`` at the quick budget; its numbers are made up."""
    prefs = {}
    for pref in PREFERENCES:
        prefs[pref] = {
            "ratios": {},
            "meta": {"preference": pref, "seeds": [0, 1], "quick": True,
                     "budget": QUICK.to_json(),
                     "runs": {"lri": ["runs/lri-s0.json", "runs/lri-s1.json"]}},
            # uwl-AR's rows are there but not read back by default
            "uwl-AR": _rows([0], [1], 999.0, 0.5),
            "lri": _rows([0, 1], [7, None], 41.25, 0.000123),
            "oracle": _rows([0], [1], 3.5, 0.000321),
            "sac": _rows([0], [None], 88.0, 0.0123),
        }
    data = {"generated_by": "python -m lab.docgen.comparison", "preferences": prefs,
            "bench_vs_sac": None,
            "ch4_rl": {"seeds": [0, 1], "slope_starts": 9, "max_steps": 1000, "walks": 2000,
                       "best_distance_by_convergence": 0, "figures": ["fig4-5_convergence.png"],
                       "by_distance": {
                           str(d): {"convergence": {"mean": 0.8 - d / 10, "std": 0.01},
                                    "convergence_spread_over_states": {"mean": 0.17},
                                    "secondary_coverage": {"mean": 0.9 + d / 100},
                                    "mean_steps_first_walks": {"mean": 250.0},
                                    "mean_steps_last_walks": {"mean": 18.0 - d}}
                           for d in (0, 2)}}}
    path.write_text(json.dumps(data))
    return data


def test_reuse_reads_rows_back_and_runs_the_rest(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    earlier = _earlier(tmp_path / "earlier.json")
    drawn: dict[str, tuple[list[str], list[str]]] = {}

    def spy(runs: Any, path: Path, preference: str, budget: Any, stored: Any = None) -> Path:
        drawn[path.stem] = (sorted(runs), sorted(stored or {}))
        return plot_learning_curves(runs, path, preference, budget, stored)

    monkeypatch.setattr(docgen, "plot_learning_curves", spy)
    docs = tmp_path / "docs"
    assert main(["--quick", "--seeds", "1", "--sb3-seeds", "1", "--runs",
                 str(tmp_path / "runs"), "--docs", str(docs),
                 "--reuse", str(tmp_path / "earlier.json")]) == 0
    data = json.loads((docs / "comparison.json").read_text())
    text = (docs / "comparison.md").read_text()
    for pref in PREFERENCES:
        got, old = data["preferences"][pref], earlier["preferences"][pref]
        # read back unchanged: every stored list, for the seeds asked for (LRI's seed 1 is
        # left out by --seeds 1)
        assert {k: got["oracle"][k] for k in KEEP} == old["oracle"]
        assert {k: got["sac"][k] for k in KEEP} == old["sac"]
        assert {k: got["lri"][k] for k in KEEP} == {k: v[:1] for k, v in old["lri"].items()}
        assert got["meta"]["reused"] == {"lri": "earlier.json", "sac": "earlier.json",
                                         "oracle": "earlier.json"}
        assert got["meta"]["runs"]["lri"] == ["runs/lri-s0.json"]
        assert got["meta"]["seeds_by_method"]["sac"] == [0]
        # uwl (not reused by default), TAMER and COACH (not in the file) were run here
        for m in ("uwl-AR", "tamer", "coach"):
            assert got[m]["seeds"] == [0]
            assert got[m]["walks_run"] == [QUICK.walks]
            assert (tmp_path / "runs" / pref / "runs" / f"{m}-s0.json").is_file()
        assert got["uwl-AR"]["regret_40"] != old["uwl-AR"]["regret_40"]
        # the ratios are recomputed against the new uwl rows
        assert got["ratios"]["lri"]["walks"]["baseline_median"] == 7.0
        assert "regret_vs_oracle" in got["ratios"]
        # the page's table carries the numbers read back
        assert "| linear reward-inaction (Ch. 4) | 1 | 7 [7-7] |" in text
    assert "- **Read back**: the rows of *linear reward-inaction (Ch. 4)*; *SAC, SB3 " \
           "defaults*; *oracle* are those an earlier run of this generator wrote to " \
           "`earlier.json`" in text
    assert "Run (or loaded from the cache) for this page: *uwl (System A-R)*; *TAMER" in text
    assert "--reuse docs/comparison.json" in text  # the regeneration instructions
    # the ch4-rl summary is read back too (no --ch4), its figure missing beside this page
    assert data["ch4_rl"] == earlier["ch4_rl"]
    assert "read back from `earlier.json`" in text
    assert "not found there: ch4-fig4-5_convergence.png" in text
    assert str(tmp_path) not in text
    # the figures draw the methods run here from their walks and those read back from
    # their stored rows, and the page says how
    for pref in PREFERENCES:
        assert drawn[pref] == (["coach", "tamer", "uwl-AR"], ["lri", "oracle", "sac"])
        assert (docs / "figures" / "comparison" / f"{pref}.png").stat().st_size > 1000
        assert f"![{pref} learning curves](figures/comparison/{pref}.png)" in text
    assert "cannot be redrawn" not in text and "are not drawn" not in text
    assert "*linear reward-inaction (Ch. 4)*; *SAC, SB3 defaults*; *oracle*: read back " \
           "with `--reuse`, drawn from their stored success per block of 10 walks" in text
    assert "the learning-curve figures draw the methods read back from those" in text


def test_stored_curves_place_each_block_where_it_ends(tmp_path: Path) -> None:
    rows = {"seeds": [3, 4, 5], "window_success": [[0.2, 0.5, 1.0], [0.0, 0.1], []],
            # seed 4: PPO's last rollout ran 352 steps past its last walk
            "walks_run": [30, 20, 0], "env_steps_run": [12_000, 8_352, 0],
            "steps_to_competence": [4_400, None, None], "regret_40": [120.5, None, 9.0]}
    curves = stored_curves(rows, FULL)
    assert [c.seed for c in curves] == [3, 4, 5]
    np.testing.assert_array_equal(curves[0].steps, [4_000.0, 8_000.0, 12_000.0])
    np.testing.assert_array_equal(curves[0].rates, [0.2, 0.5, 1.0])
    np.testing.assert_array_equal(curves[1].steps, [4_000.0, 8_000.0])  # not 4,176 a walk
    assert curves[2].steps.size == 0
    assert [c.competent_at for c in curves] == [4_400, None, None]
    assert [c.regret for c in curves] == [120.5, None, 9.0]
    # walks shorter than the budget's (a plant that falls): their mean length
    short = stored_curves({**rows, "env_steps_run": [6_000, 8_352, 0]}, FULL)
    np.testing.assert_array_equal(short[0].steps, [2_000.0, 4_000.0, 6_000.0])
    # a figure from stored rows alone
    path = plot_learning_curves({}, tmp_path / "f" / "stored.png", "one-peak", FULL,
                                {"sac": rows})
    assert path.stat().st_size > 1000


def test_reuse_errors_name_the_file(tmp_path: Path) -> None:
    runs, docs = tmp_path / "runs", tmp_path / "docs"
    base = ["--quick", "--seeds", "1", "--runs", str(runs), "--docs", str(docs)]
    missing = tmp_path / "no-such-comparison.json"
    with pytest.raises(UwlInputError, match=r"--reuse .*no-such-comparison\.json: no such"):
        main([*base, "--reuse", str(missing)])
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(UwlInputError, match=r"broken\.json: not readable as JSON"):
        main([*base, "--reuse", str(tmp_path / "broken.json")])
    _earlier(tmp_path / "earlier.json")
    with pytest.raises(UwlInputError, match=r"earlier\.json: no rows for ppo on one-peak"):
        main([*base, "--reuse", str(tmp_path / "earlier.json"), "--reuse-methods", "ppo"])
    with pytest.raises(UwlInputError, match=r"earlier\.json: one-peak's budget"):
        main(["--seeds", "1", "--runs", str(runs), "--docs", str(docs),
              "--reuse", str(tmp_path / "earlier.json")])  # the full budget, not --quick
    with pytest.raises(UwlInputError, match="--reuse-methods needs --reuse"):
        main([*base, "--reuse-methods", "lri"])
    assert not runs.exists() and not docs.exists()  # refused before any work
