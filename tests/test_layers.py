"""The import contract: data and imports flow one way,
core <- integrations <- plants <- the command and the teaching page <- lab.

Every ``import`` statement of every module under ``uwl/`` and ``plants/`` is read from its
source, including those inside functions, so a lazy import cannot hide a reversed edge.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
INTEGRATIONS = ("uwl.models", "uwl.envs", "uwl.analysis", "uwl.baselines")
APPS = ("uwl.cli", "uwl.teach", "uwl.__main__")
"""The layer above the plants, in the package: the ``uwl`` command and the teaching page,
which drive the built-in social scenario."""
"""The layer above the core: plants from models, the gymnasium adapter, measurements and
baselines."""


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for top in ("uwl", "plants", "lab")
            for p in (ROOT / top).rglob("*.py")}


MODULES = _modules()


def _resolve(name: str) -> str | None:
    """The deepest module of ours that ``name`` names (``uwl.plant.Plant`` -> ``uwl.plant``)."""
    while name:
        if name in MODULES:
            return name
        name = name.rpartition(".")[0]
    return None


def imports_of(module: str) -> set[str]:
    """The modules of ours that ``module`` imports anywhere in its source."""
    tree = ast.parse(MODULES[module].read_text(), filename=str(MODULES[module]))
    package = module if MODULES[module].name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            # ``from a import b`` names the submodule ``a.b`` when there is one
            names = [f"{base}.{alias.name}" for alias in node.names] or [base]
        for name in names:
            target = _resolve(name)
            if target is not None and target != module:
                found.add(target)
    return found


GRAPH = {module: imports_of(module) for module in MODULES}


def layer(module: str) -> int:
    """0 core, 1 integrations, 2 plants, 3 the command and the teaching page, 4 lab."""
    if module == "lab" or module.startswith("lab."):
        return 4
    if any(module == app or module.startswith(app + ".") for app in APPS):
        return 3
    if module.startswith("plants"):
        return 2
    if module.startswith(INTEGRATIONS):
        return 1
    return 0


def test_the_graph_found_the_packages() -> None:
    # a contract checked on an empty graph would pass for nothing
    assert {"uwl.learner", "uwl.cli.commands", "plants.social", "uwl.models.linear",
            "lab.reproduce.ch4"} <= set(MODULES)
    assert "uwl.plant" in GRAPH["plants.social"]
    assert "plants.social" in GRAPH["uwl.cli.run"]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_flow_one_way(module: str) -> None:
    upward = sorted(t for t in GRAPH[module] if layer(t) > layer(module))
    assert not upward, f"{module} (layer {layer(module)}) imports a higher layer: {upward}"


def test_only_the_command_and_the_lab_import_plants_and_nothing_shipped_imports_the_lab(
) -> None:
    bad = sorted((m, t) for m, targets in GRAPH.items() for t in targets
                 if (t.startswith("plants") and m.startswith("uwl") and layer(m) < 3)
                 or (not m.startswith("lab") and layer(t) == 4))
    assert not bad


def test_the_wheel_ships_the_package_and_the_plants_but_not_the_lab() -> None:
    import tomllib

    found = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "packages"]["find"]["include"]
    assert found == ["uwl*", "plants*"]


def test_the_import_graph_has_no_cycle() -> None:
    # package __init__ files re-export their submodules, so an edge into a package's own
    # __init__ from inside it is not a cycle of concepts: those edges are left out
    def edges(m: str) -> set[str]:
        return {t for t in GRAPH[m] if not (MODULES[t].name == "__init__.py"
                                            and m.startswith(t + "."))}

    state: dict[str, int] = {}
    path: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        path.append(m)
        for t in sorted(edges(m)):
            if state.get(t) == 1:
                cycle = [*path[path.index(t):], t]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if t not in state:
                visit(t)
        path.pop()
        state[m] = 2

    for m in sorted(MODULES):
        if m not in state:
            visit(m)


def test_a_reversed_edge_would_be_caught() -> None:
    assert layer("uwl.learner") < layer("uwl.models.linear") < layer("plants.social") \
        < layer("uwl.cli.commands")
    assert _resolve("uwl.plant.Plant") == "uwl.plant"
    assert _resolve("numpy.linalg") is None
