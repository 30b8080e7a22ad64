"""The pages' examples of the command line match what the command line does."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

from uwl.cli.commands import main
from uwl.config import LearnerConfig

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "social-positioning.md"
COMMANDS = ("run", "reproduce", "compare", "bench", "teach", "sweep")


def _same_shape(shown: Any, written: Any, where: str) -> None:
    """``shown`` (the page's abridged example) has ``written``'s keys, at every level;
    a ``"..."`` key or list item stands for what the page leaves out."""
    if isinstance(shown, dict):
        assert isinstance(written, dict), where
        keys = set(shown) - {"..."}
        assert keys <= set(written), f"{where}: the page shows {sorted(keys - set(written))}"
        if "..." not in shown:
            assert keys == set(written), f"{where}: the page lacks {sorted(set(written) - keys)}"
        for key in keys:
            _same_shape(shown[key], written[key], f"{where}.{key}")
    elif isinstance(shown, list) and shown and isinstance(shown[0], dict):
        assert isinstance(written, list) and written, where
        _same_shape(shown[0], written[0], f"{where}[0]")
    elif shown is not None and written is not None:
        assert type(shown) is type(written), f"{where}: {shown!r} against {written!r}"


def test_the_results_example_has_the_files_keys_and_the_commands_defaults(
        tmp_path: Path) -> None:
    text = PAGE.read_text()
    shown = json.loads(re.findall(r"```json\n(.*?)```", text, flags=re.S)[0])
    out = tmp_path / "run"
    assert main(["run", "one-peak", "--walks", "2", "--steps", "30", "--hold", "5",
                 "--out", str(out), "--no-figures"]) == 0
    written = json.loads((out / "results.json").read_text())
    _same_shape(shown, written, "results.json")
    # the example is of `uwl run one-peak`: its protocol and configuration are the defaults
    assert shown["protocol"] == {"walks": 40, "steps": 400, "slope_starts": 3, "hold": 20}
    assert shown["preference"] == "one-peak" and shown["seed"] == 0
    defaults = LearnerConfig().cache_key()
    assert all(defaults[k] == v for k, v in shown["config"].items() if k != "...")
    assert written["config"] == defaults


def _options(command: str, capsys: pytest.CaptureFixture[str]) -> set[str]:
    with pytest.raises(SystemExit):
        main([command, "--help"])
    return set(re.findall(r"(--[a-z][a-z-]*)", capsys.readouterr().out)) - {"--help"}


@pytest.mark.parametrize("command", COMMANDS)
def test_the_readmes_usage_lines_name_every_option(command: str,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    usage = [line for line in (ROOT / "README.md").read_text().splitlines()
             if line.startswith(f"uwl {command} ")]
    assert len(usage) == 1, f"the README has no usage line for uwl {command}"
    missing = _options(command, capsys) - set(re.findall(r"(--[a-z][a-z-]*)", usage[0]))
    assert not missing, f"uwl {command}'s usage line lacks {sorted(missing)}"


def test_the_social_pages_usage_line_names_every_option_of_uwl_run(
        capsys: pytest.CaptureFixture[str]) -> None:
    usage = [line for line in PAGE.read_text().splitlines() if line.startswith("uwl run ")]
    assert len(usage) == 1
    assert _options("run", capsys) <= set(re.findall(r"(--[a-z][a-z-]*)", usage[0]))
