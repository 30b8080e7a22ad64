"""Tests for ``uwl sweep``: the spec's checks, the table, the cache a stopped sweep
continues from, and the same table from the local engine and from Ray."""

from __future__ import annotations

import csv
import importlib.util
import os
from pathlib import Path

import pytest

from uwl import UwlInputError
from uwl.cli.commands import main
from uwl.cli.parallel import current_engine, use_engine
from uwl.cli.sweep import load_spec, run_sweep, spec_from_dict

TINY = """seeds = 2
walks = 2
steps = 40
[grid]
protocol = ["reward", "clicks"]
hidden = [4, 10]
"""


def test_the_grid_expands_to_every_setting_times_seeds(tmp_path: Path) -> None:
    (tmp_path / "s.toml").write_text(TINY)
    spec = load_spec(tmp_path / "s.toml")
    assert len(spec.settings) == 4 and len(spec.runs()) == 8
    assert spec.settings[1] == {"protocol": "reward", "hidden": 10}


@pytest.mark.parametrize(("data", "message"), [
    ({"grid": {"nothing": [1]}}, "neither a LearnerConfig field"),
    ({"grid": {"hidden": []}}, "non-empty list"),
    ({"grid": {"hidden": [0]}}, "hidden must be at least 1"),
    ({"grid": {"protocol": ["telepathy"]}}, "not one of reward, clicks"),
    ({"grid": {"preference": ["no-such-thing"]}}, "no-such-thing"),
    ({"seeds": 0}, "seeds must be a whole number >= 1"),
    ({"walks": "many"}, "walks must be"),
    ({"extra": 1}, "unknown keys extra"),
])
def test_a_bad_spec_is_refused(data: dict, message: str) -> None:
    with pytest.raises(UwlInputError, match=message):
        spec_from_dict(data, "s.toml")


def test_a_missing_or_broken_spec_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(UwlInputError, match=r"none\.toml"):
        load_spec(tmp_path / "none.toml")
    (tmp_path / "bad.toml").write_text("seeds = = 2")
    with pytest.raises(UwlInputError, match=r"bad\.toml: not a readable TOML"):
        load_spec(tmp_path / "bad.toml")


def test_a_stopped_sweep_continues_from_its_cache(tmp_path: Path) -> None:
    spec = spec_from_dict({"seeds": 2, "walks": 2, "steps": 40,
                           "grid": {"system": ["A", "AR"]}})
    first = run_sweep(spec, tmp_path, jobs=1, figures=False)
    assert (first["ran"], first["cached"]) == (4, 0)
    table = (tmp_path / "results.csv").read_text()
    rows = list(csv.DictReader(table.splitlines()))
    assert [(r["system"], r["seed"]) for r in rows] == [("A", "0"), ("A", "1"), ("AR", "0"),
                                                        ("AR", "1")]
    victim = sorted((tmp_path / "runs").iterdir())[0]
    victim.unlink()  # as if the sweep had stopped before this run
    again = run_sweep(spec, tmp_path, jobs=1, figures=True)
    assert (again["ran"], again["cached"]) == (1, 3)
    assert (tmp_path / "results.csv").read_text() == table
    assert (tmp_path / "summary-system.png").stat().st_size > 1000


def test_the_cli_runs_a_sweep_with_two_workers(tmp_path: Path, capsys) -> None:
    (tmp_path / "s.toml").write_text(TINY)
    assert main(["sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out"),
                 "--jobs", "2", "--no-figures"]) == 0
    assert "8 runs (8 run now, 0 from the cache)" in capsys.readouterr().out
    assert main(["sweep", str(tmp_path / "s.toml"), "--address", "x:1"]) == 2


def test_an_unknown_engine_is_refused() -> None:
    with pytest.raises(UwlInputError, match="engine must be one of"):
        use_engine("spark")
    assert current_engine() == ("local", None)


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="needs the sweep extra")
def test_ray_gives_the_local_engines_table(tmp_path: Path) -> None:
    import ray

    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    (tmp_path / "s.toml").write_text(TINY)
    spec = load_spec(tmp_path / "s.toml")
    run_sweep(spec, tmp_path / "local", jobs=2, figures=False)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             runtime_env={"env_vars": {"PYTHONPATH": os.environ.get("PYTHONPATH", "")}})
    try:
        use_engine("ray")
        run_sweep(spec, tmp_path / "ray", figures=False)
    finally:
        use_engine("local")
        ray.shutdown()
    assert (tmp_path / "ray" / "results.csv").read_bytes() == \
        (tmp_path / "local" / "results.csv").read_bytes()
