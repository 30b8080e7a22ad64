"""The ``uwl`` command line: its report, its determinism and its errors."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from uwl.cli.commands import main


def _run(tmp_path: Path, name: str, *extra: str) -> Path:
    out = tmp_path / name
    code = main(["run", "one-peak", "--walks", "2", "--steps", "30", "--seed", "3",
                 "--out", str(out), *extra])
    assert code == 0
    return out


def test_run_writes_results_in_the_documented_form(tmp_path: Path) -> None:
    out = _run(tmp_path, "a", "--no-figures")
    report = json.loads((out / "results.json").read_text())
    assert report["preference"] == "one-peak"
    assert report["system"] == "AR"
    assert report["seed"] == 3
    assert [w["index"] for w in report["walks"]] == [1, 2]
    walk = report["walks"][0]
    assert set(walk) == {"index", "start_mm", "end_mm", "success", "steps_to_top",
                         "final_reward", "hit_wall"}
    assert len(walk["start_mm"]) == 2 and len(walk["end_mm"]) == 2
    assert walk["steps_to_top"] is None or 0 <= walk["steps_to_top"] <= 30
    s = report["summary"]
    assert s["walks"] == 2
    assert s["successes"] == sum(w["success"] for w in report["walks"])
    assert s["success_rate"] == s["successes"] / 2
    assert (out / "record.npz").is_file() and (out / "learner.npz").is_file()


def test_same_seed_gives_the_same_results_byte_for_byte(tmp_path: Path) -> None:
    a = _run(tmp_path, "a", "--no-figures")
    b = _run(tmp_path, "b", "--no-figures")
    assert (a / "results.json").read_bytes() == (b / "results.json").read_bytes()


def test_run_writes_the_figures(tmp_path: Path) -> None:
    out = _run(tmp_path, "figs")
    for name in ("walks.png", "output_surface.png", "measurements.png",
                 "measurements_first.png", "learning_curve.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", name


def test_a_toml_preference_runs(tmp_path: Path) -> None:
    pref = tmp_path / "mine.toml"
    pref.write_text("steps = 4\n[[peak]]\ncenter_mm = [500, -500]\nradius_mm = [600, 600]\n"
                    "angle_deg = 30\n")
    code = main(["run", str(pref), "--walks", "1", "--steps", "10", "--hold", "5", "--out",
                 str(tmp_path / "o"), "--no-figures"])
    assert code == 0
    assert json.loads((tmp_path / "o" / "results.json").read_text())["preference"] == "mine"


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("steps = 10\n[[peak]\n", "malformed TOML"),
        ("steps = 1\n[[peak]]\ncenter_mm = [0, 0]\nradius_mm = [100, 100]\n", "steps"),
        ("steps = 5\n[[peak]]\ncenter_mm = [0]\nradius_mm = [100, 100]\n", "center_mm"),
        ("steps = 5\n[[peak]]\ncentre_mm = [0, 0]\nradius_mm = [100, 100]\n", "centre_mm"),
    ],
)
def test_bad_preferences_exit_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              text: str, needle: str) -> None:
    pref = tmp_path / "bad.toml"
    pref.write_text(text)
    code = main(["run", str(pref), "--walks", "1", "--steps", "5", "--hold", "5", "--out",
                 str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1
    assert needle in err


def test_unknown_preference_name_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "no-such-preference", "--walks", "1"]) == 2
    assert "no-such-preference" in capsys.readouterr().err


def test_bench_reports_both_systems(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "bench.json"
    assert main(["bench", "--steps", "400", "--walks", "1", "--out", str(out)]) == 0
    figures = json.loads(out.read_text())
    assert set(figures["systems"]) == {"A", "AR"}
    assert all(row["steps_per_second"] > 0 for row in figures["systems"].values())
    assert "steps/s" in capsys.readouterr().out


def test_hold_is_explicit_and_reported(tmp_path: Path) -> None:
    out = tmp_path / "held"
    assert main(["run", "one-peak", "--walks", "1", "--steps", "12", "--hold", "4", "--out",
                 str(out), "--no-figures"]) == 0
    assert json.loads((out / "results.json").read_text())["protocol"]["hold"] == 4


def _blocker(tmp_path: Path) -> Path:
    """A regular file: a folder under it cannot be made, even by root."""
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    return blocker


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["run", "one-peak", "--seed", "-1"], "--seed"),
        (["run", "one-peak", "--walks", "0"], "--walks"),
        (["run", "one-peak", "--steps", "ten"], "--steps"),
        (["run", "one-peak", "--steps", "10"], "--hold 20 exceeds --steps 10"),
        (["run", "one-peak", "--steps", "30", "--hold", "31"], "--hold 31"),
        (["run", "one-peak", "--system", "B"], "--system"),
        (["run", "one-peak", "--out", "{blocker}/run"], "a-file is a file"),
        (["run", "one-peak", "--out", "{blocker}"], "not a folder"),
        (["run"], "preference"),
        (["reproduce", "ch5-one-peak", "--first-seed", "-2"], "--first-seed"),
        (["reproduce", "ch5-one-peak", "--jobs", "0"], "--jobs"),
        (["reproduce", "ch8-pole", "--variant", "uwl"], "ch8-pole runs one method only"),
        (["reproduce", "ch5-one-peak", "--out", "{blocker}/rep"], "a-file is a file"),
        (["reproduce", "no-such-protocol"], "no-such-protocol"),
        (["compare", "one-peak", "--first-seed", "-1"], "--first-seed"),
        (["compare", "no-such-preference"], "no-such-preference"),
        (["compare", "one-peak", "--quick", "--out", "{blocker}/cmp"], "a-file is a file"),
        (["bench", "--seed", "-5"], "--seed"),
        (["bench", "--out", "{blocker}/bench.json"], "a-file is a file"),
        (["bench", "--out", "{tmp}"], "is a folder, not a file"),
        (["no-such-command"], "no-such-command"),
    ],
)
def test_bad_arguments_exit_2_with_one_line_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str],
        needle: str) -> None:
    blocker = _blocker(tmp_path)
    args = [a.format(blocker=blocker, tmp=tmp_path) for a in argv]
    if args[0] == "run" and "--out" not in args:
        args += ["--out", str(tmp_path / "never")]
    before = time.perf_counter()
    code = main(args)
    elapsed = time.perf_counter() - before
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1, err
    assert err.startswith("uwl: error: ") and needle in err
    assert not (tmp_path / "never").exists()  # the run never started
    assert elapsed < 5.0  # refused at once, not after the work


def test_a_peak_off_the_map_names_the_file_and_the_peak(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pref = tmp_path / "far.toml"
    pref.write_text("steps = 4\n[[peak]]\ncenter_mm = [-500, 0]\nradius_mm = [300, 300]\n"
                    "[[peak]]\ncenter_mm = [0, 2500]\nradius_mm = [300, 300]\n")
    assert main(["run", str(pref), "--out", str(tmp_path / "never")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(pref) in err and "peak 2" in err and "outside the map" in err
    assert not (tmp_path / "never").exists()


def test_run_takes_a_named_recipe(tmp_path: Path) -> None:
    from plants.social import SocialPositioning
    from uwl import Learner
    from uwl.recipes import recipe

    out = _run(tmp_path, "r", "--no-figures", "--recipe", "set_points", "--system", "A")
    saved = Learner.load(out / "learner.npz", SocialPositioning("one-peak"))
    assert saved.config == recipe("set_points").config("A")


def test_run_refuses_faithful_with_another_recipe(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "one-peak", "--faithful", "--recipe", "set_points"]) == 2
    assert "--faithful is --recipe thesis" in capsys.readouterr().err
