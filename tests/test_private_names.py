"""No test, example or notebook script imports a private name of uwl, plants or the lab.

The tests, like a user, reach the library through its public names, so a private helper can
change without breaking a test that was not about it; what a test needs is public.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
OURS = ("uwl", "plants", "lab")


def private_imports(source: str) -> list[str]:
    """The private names of ours that ``source`` imports (``from uwl.x import _y``,
    ``import uwl._x``) or reaches through a module it imported (``uwl.x._y``)."""
    tree = ast.parse(source)
    modules: set[str] = set()
    found: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] in OURS:
            parts = (node.module or "").split(".")
            found += [f"{node.module}.{p}" for p in parts if p.startswith("_")][:1]
            for alias in node.names:
                if alias.name.startswith("_"):
                    found.append(f"{node.module}.{alias.name}")
                else:
                    modules.add(alias.asname or alias.name)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] in OURS:
                    if any(p.startswith("_") for p in alias.name.split(".")):
                        found.append(alias.name)
                    modules.add(alias.asname or alias.name.split(".")[0])
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and node.attr.startswith("_")
                and not node.attr.startswith("__")):
            root = node.value
            while isinstance(root, ast.Attribute):
                root = root.value
            if isinstance(root, ast.Name) and root.id in modules and root.id in OURS:
                found.append(f"{ast.unparse(node)}")
    return found


FILES = sorted([*(ROOT / "tests").rglob("*.py"), *(ROOT / "examples").rglob("*.py")])


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_name_is_imported(path: Path) -> None:
    assert not private_imports(path.read_text()), path.name


def test_the_check_catches_each_form() -> None:
    assert private_imports("from uwl.network import AxisNetworks, _pattern_epoch") == [
        "uwl.network._pattern_epoch"]
    assert private_imports("import uwl._secret") == ["uwl._secret"]
    assert private_imports("import uwl\nuwl.learner._helper()") == ["uwl.learner._helper"]
    assert private_imports("from numpy import _core\nfrom uwl import Learner") == []
