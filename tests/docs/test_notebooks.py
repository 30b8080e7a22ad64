"""The notebooks of ``examples/`` are stored without outputs, run from start to end, and
learn: each is executed in a fresh kernel and its printed results are checked."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

nbformat = pytest.importorskip("nbformat", reason="the notebooks need uwl's 'docs' extra")
nbclient = pytest.importorskip("nbclient", reason="the notebooks need uwl's 'docs' extra")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NOTEBOOKS = sorted(EXAMPLES.glob("*.ipynb"))
pytestmark = pytest.mark.docs
REQUIRED = {"quickstart", "own_plant", "clicks", "model_lqr", "gymnasium_sb3"}


def execute(name: str, cwd: Path) -> tuple[str, int]:
    """Run ``examples/NAME.ipynb``; its printed text and how many images it showed."""
    nb = nbformat.read(EXAMPLES / f"{name}.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(cwd)}}).execute()
    text, images = [], 0
    for cell in nb.cells:
        for output in cell.get("outputs", []):
            if output["output_type"] == "stream":
                text.append(output["text"])
            elif "image/png" in output.get("data", {}):
                images += 1
    return "".join(text), images


def test_the_required_notebooks_exist_and_are_stored_without_outputs() -> None:
    assert REQUIRED <= {nb.stem for nb in NOTEBOOKS}
    for path in NOTEBOOKS:
        nb: dict[str, Any] = json.loads(path.read_text())
        code = [c for c in nb["cells"] if c["cell_type"] == "code"]
        assert code, f"{path.name} has no code"
        assert all(not c["outputs"] and c["execution_count"] is None for c in code), (
            f"{path.name} is stored with outputs: clear them before committing")


def test_every_notebook_is_in_the_sites_nav() -> None:
    nav = (EXAMPLES.parent / "mkdocs.yml").read_text()
    assert all(f"examples/{nb.name}" in nav for nb in NOTEBOOKS)


def test_quickstart_learns_one_peak(tmp_path: Path) -> None:
    text, images = execute("quickstart", tmp_path)
    successes = re.search(r"successes by walk: ([x.]+)", text)
    assert successes is not None and len(successes[1]) == 10
    assert successes[1][1:] == "x" * 9  # every walk after the first succeeds
    assert images == 4


def test_own_plant_holds_the_set_point(tmp_path: Path) -> None:
    text, images = execute("own_plant", tmp_path)
    assert "check_plant ok: True" in text
    rows = re.findall(r"step (\d+): (\d+\.\d+) °C, reward (\d\.\d)", text)
    assert [int(k) for k, _, _ in rows] == [100, 200, 300, 400, 500]
    assert all(abs(float(t) - 21.0) <= 1.0 for k, t, _ in rows if int(k) >= 200)
    heating = {float(t): float(y) for t, y in re.findall(r"(\d+\.\d) °C: heating ([+-]\d\.\d+)",
                                                         text)}
    assert heating[16.0] > 0.05 and heating[26.0] < 0.55  # it heats below, cools above
    assert images == 1


def test_clicks_teach_and_lateness_harms(tmp_path: Path) -> None:
    text, images = execute("clicks", tmp_path)
    ends = {(name.strip(), int(seed)): [float(r) for r in row.split()]
            for name, seed, row in re.findall(r"^(.{11}) seed (\d): ([\d. ]+)$", text, re.M)}
    assert len(ends) == 12
    assert all(r == 1.0 for seed in range(3) for r in ends["clicks", seed])
    late = [r for seed in range(3) for r in ends["late by 2", seed]]
    assert sum(late) < 0.95 * len(late)  # a late person teaches worse than a prompt one
    assert images == 1
    rare = {(name, int(seed)): [float(r) for r in row.split()] for name, seed, row in
            re.findall(r"^5% and 10% wrong, (learner|anchored) +seed (\d): ([\d. ]+)", text,
                       re.M)}
    assert len(rare) == 6
    # anchored to a belief of the set point, the last episodes end nearer it
    assert (sum(rare["anchored", s][-1] for s in range(3))
            > sum(rare["learner", s][-1] for s in range(3)))


def test_lqr_is_the_reference_on_the_model_plants(tmp_path: Path) -> None:
    text, images = execute("model_lqr", tmp_path)
    rows = dict(((plant, who), marks) for plant, who, marks in
                re.findall(r"^(\w+Plant)\s+(learner|LQR)\s+successes ([x.]+)", text, re.M))
    assert rows["LinearPlant", "LQR"] == rows["CasadiPlant", "LQR"] == "x" * 8
    assert rows["LinearPlant", "learner"].count("x") < 8
    assert images == 1


def test_ppo_and_uwl_both_hold_the_heater(tmp_path: Path) -> None:
    text, _ = execute("gymnasium_sb3", tmp_path)
    for who in ("PPO", "uwl"):
        results = re.findall(rf"^{who}: .* success (True|False)$", text, re.M)
        assert results == ["True"] * 5, f"{who}: {results}"
