"""``uwl sweep SPEC.toml``: a grid of settings times seeds, one results table, summary plots.

The spec is a TOML file::

    seeds = 5            # seeds first_seed, first_seed + 1, ...
    first_seed = 0
    walks = 40           # the walk protocol of every run
    steps = 400

    [grid]               # every combination of these values is one setting
    protocol = ["reward", "clicks"]      # graded ΔR (8-6, 8-7) or clicks (6-3, 6-4)
    preference = ["one-peak", "corridor"]
    system = ["A", "AR"]                 # any LearnerConfig field
    hidden = [5, 10]

Each run (a setting and a seed) is cached in ``OUT/runs/KEY.json`` as soon as it is done,
its key a hash of the setting, the seed and the protocol, so a stopped sweep continues
where it stopped. ``OUT/results.csv`` holds one row per run; ``OUT/summary-KEY.png`` the
mean success per value of each grid key. The runs go to the engine of
:mod:`uwl.cli.parallel`: worker processes here, or a Ray cluster; each run is seeded by
its own seed alone, so every engine gives the same table.
"""

from __future__ import annotations

import csv
import hashlib
import itertools
import json
import tomllib
from dataclasses import dataclass, field, fields
from functools import partial
from pathlib import Path
from typing import Any

from uwl.checkpoint import atomic_write_bytes
from uwl.config import LearnerConfig
from uwl.errors import UwlInputError

PROTOCOLS = ("reward", "clicks")
"""How a sweep's run is taught: ``reward`` (the reward change, as ``uwl run``) or
``clicks`` (a click teacher on every step, rules 6-3 and 6-4)."""
RUN_KEYS = ("protocol", "preference")
"""The grid keys that are not LearnerConfig fields."""
COLUMNS = ("success_rate", "success_rate_from_walk_2", "walks_to_competence",
           "median_steps_to_top", "hit_wall")
"""The measured columns of the results table, after the setting and the seed."""


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep: its grid, seeds and walk protocol."""

    grid: dict[str, list[Any]]
    seeds: int = 5
    first_seed: int = 0
    walks: int = 40
    steps: int = 400
    source: str = "spec"
    settings: list[dict[str, Any]] = field(default_factory=list)

    @property
    def seed_list(self) -> list[int]:
        """The seeds, in order."""
        return list(range(self.first_seed, self.first_seed + self.seeds))

    def runs(self) -> list[tuple[dict[str, Any], int]]:
        """Every (setting, seed), settings in grid order, seeds within each."""
        return [(s, seed) for s in self.settings for seed in self.seed_list]


def _whole(source: str, key: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise UwlInputError(f"{source}: {key} must be a whole number >= {low}, got {value!r}")
    return value


def spec_from_dict(data: dict[str, Any], source: str = "spec") -> SweepSpec:
    """Check a parsed spec and expand its grid.

    Parameters
    ----------
    data
        The TOML's tables.
    source
        The file, for the messages.

    Returns
    -------
    SweepSpec
        The spec, every setting of its grid checked (a LearnerConfig is built for each).

    Raises
    ------
    UwlInputError
        Naming the file and the key that is wrong.
    """
    from plants.preference import load_preference

    known = {"grid", "seeds", "first_seed", "walks", "steps"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise UwlInputError(f"{source}: unknown keys {', '.join(unknown)}; known: "
                            f"{', '.join(sorted(known))}")
    grid = data.get("grid", {})
    if not isinstance(grid, dict):
        raise UwlInputError(f"{source}: [grid] must be a table")
    config_fields = {f.name for f in fields(LearnerConfig)}
    for key, values in grid.items():
        if key not in config_fields and key not in RUN_KEYS:
            raise UwlInputError(f"{source}: grid key {key!r} is neither a LearnerConfig field "
                                f"nor one of {', '.join(RUN_KEYS)}")
        if not isinstance(values, list) or not values:
            raise UwlInputError(f"{source}: grid.{key} must be a non-empty list of values")
    for value in grid.get("protocol", []):
        if value not in PROTOCOLS:
            raise UwlInputError(f"{source}: grid.protocol {value!r} is not one of "
                                f"{', '.join(PROTOCOLS)}")
    for value in grid.get("preference", []):
        if not isinstance(value, str):
            raise UwlInputError(f"{source}: grid.preference {value!r} is not a name or file")
        load_preference(value)
    keys = list(grid)
    settings = [dict(zip(keys, combo, strict=True))
                for combo in itertools.product(*(grid[k] for k in keys))]
    for setting in settings:
        _config(setting, source)
    return SweepSpec(grid={k: list(v) for k, v in grid.items()},
                     seeds=_whole(source, "seeds", data.get("seeds", 5), 1),
                     first_seed=_whole(source, "first_seed", data.get("first_seed", 0), 0),
                     walks=_whole(source, "walks", data.get("walks", 40), 1),
                     steps=_whole(source, "steps", data.get("steps", 400), 20),
                     source=source, settings=settings)


def load_spec(path: str | Path) -> SweepSpec:
    """Read and check a sweep's TOML spec.

    Parameters
    ----------
    path
        The file.

    Returns
    -------
    SweepSpec
        The spec.

    Raises
    ------
    UwlInputError
        If the file is missing or malformed, or a value is wrong; naming the file.
    """
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise UwlInputError(f"{path}: no such sweep spec") from exc
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise UwlInputError(f"{path}: not a readable TOML sweep spec ({exc})") from exc
    return spec_from_dict(data, str(path))


def _config(setting: dict[str, Any], source: str = "spec") -> LearnerConfig:
    fields_ = {k: v for k, v in setting.items() if k not in RUN_KEYS}
    if setting.get("protocol") == "clicks":
        fields_["binary_feedback"] = True
    try:
        return LearnerConfig(**fields_)
    except TypeError as exc:
        raise UwlInputError(f"{source}: setting {setting} is not a LearnerConfig ({exc})"
                            ) from exc
    except UwlInputError as exc:
        raise UwlInputError(f"{source}: setting {setting}: {exc}") from exc


def run_key(setting: dict[str, Any], seed: int, walks: int, steps: int) -> str:
    """The cache key of one run: a hash of what decides its numbers."""
    text = json.dumps({"setting": setting, "seed": seed, "walks": walks, "steps": steps},
                      sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def sweep_run(task: tuple[dict[str, Any], int, int, int]) -> dict[str, Any]:
    """One run of a sweep: learn the setting's preference over the walks, from its seed.

    Parameters
    ----------
    task
        ``(setting, seed, walks, steps)``.

    Returns
    -------
    dict
        The setting, the seed and the :data:`COLUMNS`.
    """
    from plants.preference import load_preference
    from plants.social import SocialPositioning
    from uwl.analysis.competence import walks_to_competence
    from uwl.cli.run import summary
    from uwl.learner import Learner
    from uwl.teacher import ClickTeacher, RewardTeacher
    from uwl.walk import WalkProtocol, run_walks

    setting, seed, walks, steps = task
    plant = SocialPositioning(load_preference(setting.get("preference", "one-peak")))
    cfg = _config(setting)
    teacher = ClickTeacher(plant.reward) if cfg.binary_feedback else RewardTeacher(plant.reward)
    results = run_walks(Learner(plant, cfg, seed=seed), plant, teacher,
                        WalkProtocol(walks=walks, steps=steps), seed=seed)
    s = summary(results)
    return {"setting": setting, "seed": seed,
            "success_rate": s["success_rate"],
            "success_rate_from_walk_2": s["success_rate_from_walk_2"],
            "walks_to_competence": walks_to_competence([r.success for r in results]),
            "median_steps_to_top": s["median_steps_to_top"], "hit_wall": s["hit_wall"]}


def _cached_run(folder: Path, task: tuple[dict[str, Any], int, int, int]) -> dict[str, Any]:
    row = sweep_run(task)
    atomic_write_bytes(folder / f"{run_key(*task)}.json", json.dumps(row).encode())
    return row


def run_sweep(spec: SweepSpec, out: Path, jobs: int = 1, figures: bool = True
              ) -> dict[str, Any]:
    """Run every run of ``spec`` not cached under ``out`` yet, then write the table.

    Parameters
    ----------
    spec
        The sweep.
    out
        The output folder: ``runs/`` (the cache), ``results.csv``, ``summary-*.png``.
    jobs
        Worker processes of the local engine.
    figures
        Whether to draw the summary plots.

    Returns
    -------
    dict
        ``runs`` in all, ``ran`` now, ``cached`` (found done), ``table`` (the CSV's path).
    """
    from uwl.cli.parallel import map_seeds

    cache = out / "runs"
    cache.mkdir(parents=True, exist_ok=True)
    tasks = [(s, seed, spec.walks, spec.steps) for s, seed in spec.runs()]
    rows: dict[str, dict[str, Any]] = {}
    todo = []
    for task in tasks:
        key = run_key(*task)
        path = cache / f"{key}.json"
        if path.is_file():
            try:
                rows[key] = json.loads(path.read_text(encoding="utf-8"))
                continue
            except (OSError, json.JSONDecodeError):
                pass  # a damaged cache entry is run again
        todo.append(task)
    done = map_seeds(partial(_indexed, cache, todo), list(range(len(todo))), jobs)
    for task, row in zip(todo, done, strict=True):
        rows[run_key(*task)] = row
    ordered = [rows[run_key(*t)] for t in tasks]
    table = out / "results.csv"
    write_table(ordered, list(spec.grid), table)
    if figures:
        plot_summary(ordered, spec, out)
    return {"runs": len(tasks), "ran": len(todo), "cached": len(tasks) - len(todo),
            "table": str(table)}


def _indexed(cache: Path, todo: list[tuple[dict[str, Any], int, int, int]], i: int
             ) -> dict[str, Any]:
    return _cached_run(cache, todo[i])


def write_table(rows: list[dict[str, Any]], keys: list[str], path: Path) -> None:
    """Write the results table: one row per run, the grid keys, the seed, the columns."""
    import io

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([*keys, "seed", *COLUMNS])
    for row in rows:
        writer.writerow([*(row["setting"][k] for k in keys), row["seed"],
                         *("" if row[c] is None else row[c] for c in COLUMNS)])
    atomic_write_bytes(path, buf.getvalue().encode())


def plot_summary(rows: list[dict[str, Any]], spec: SweepSpec, out: Path) -> list[Path]:
    """One PNG per grid key: the mean success from walk 2 for each of its values, over
    every other setting and seed, with the runs' spread as dots."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for key, values in spec.grid.items():
        fig, ax = plt.subplots(figsize=(5, 3.2))
        for i, value in enumerate(values):
            ys = [r["success_rate_from_walk_2"] or 0.0 for r in rows
                  if r["setting"][key] == value]
            ax.bar(i, sum(ys) / len(ys), color="tab:blue", alpha=0.6)
            ax.plot([i] * len(ys), ys, "k.", alpha=0.5)
        ax.set_xticks(range(len(values)), [str(v) for v in values])
        ax.set_xlabel(key)
        ax.set_ylabel("success from walk 2")
        ax.set_ylim(0, 1.05)
        ax.set_title(f"{len(rows)} runs, {spec.seeds} seeds per setting")
        fig.tight_layout()
        path = out / f"summary-{key}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written
