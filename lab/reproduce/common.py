"""What the Chapter 5 and 6 protocols share: the method variants, seeds, statistics, files.

Every protocol runs the thesis's method as written (``"thesis"``:
:meth:`uwl.config.LearnerConfig.faithful`) unless it is asked for uwl's default
(``"uwl"``: normalised steps and probes, see ``docs/choices.md``). Per-seed work runs in
worker processes through :func:`uwl.cli.parallel.map_seeds`, so the numbers do not depend on
``--jobs``; the figures are drawn from the *representative seed*, the one whose headline
figure lies nearest the median over seeds.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, ClassVar, Literal, TypeVar

import numpy as np

from uwl.checkpoint import atomic_write_bytes
from uwl.cli.parallel import map_seeds
from uwl.config import LearnerConfig, System
from uwl.errors import UwlInputError
from uwl.progress import progress
from uwl.recipes import recipe
from uwl.walk import WalkProtocol, WalkResult

Variant = Literal["thesis", "uwl"]
VARIANTS: tuple[Variant, ...] = ("thesis", "uwl")
"""The methods the Chapter 5 and 6 protocols run: the thesis's as written
(:meth:`LearnerConfig.faithful`) and uwl's default."""
T = TypeVar("T")


@dataclass(frozen=True)
class LabBudget(WalkProtocol):
    """The size of a lab protocol: the walk protocol its walks follow, and its own numbers.

    Every protocol and the comparison build their budget on the core's
    :class:`~uwl.walk.WalkProtocol`, so the walks, their steps, the success hold and the
    slope starts are one type, validated in one place; a subclass adds its own fields.
    """

    reported: ClassVar[tuple[tuple[str, str], ...]] = ()
    """(JSON key, attribute) of each number the protocol reports, in order: the protocol's
    own names, which its summaries and cache keys have always used."""

    def to_json(self) -> dict[str, Any]:
        """The budget as the protocol's summary and cache key report it.

        Returns
        -------
        dict
            The reported numbers by their keys; every field when none are named.
        """
        if not self.reported:
            return {name: getattr(self, name) for name in self.__dataclass_fields__}
        return {key: getattr(self, name) for key, name in self.reported}


def learner_config(variant: Variant, system: System, binary: bool = False) -> LearnerConfig:
    """The learner for a variant: the recipe ``thesis`` (the method as written) or
    ``default`` (:mod:`uwl.recipes`), reading clicks where ``binary``."""
    if variant not in VARIANTS:
        raise UwlInputError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")
    cfg = recipe("thesis" if variant == "thesis" else "default").config(system)
    return replace(cfg, binary_feedback=True) if binary else cfg


def spread(values: Sequence[float | None]) -> dict[str, Any]:
    """Median, quartiles, extremes and count of the finite values (``None``/NaN left out)."""
    finite = np.array([v for v in values if v is not None and math.isfinite(v)],
                      dtype=np.float64)
    if not len(finite):
        return {"n": 0, "median": None, "q25": None, "q75": None, "min": None, "max": None}
    q25, med, q75 = np.percentile(finite, [25, 50, 75])
    return {"n": len(finite), "median": _round(med), "q25": _round(q25), "q75": _round(q75),
            "min": _round(finite.min()), "max": _round(finite.max())}


def rate(flags: Sequence[bool]) -> float | None:
    """The share of true flags (``None`` for none)."""
    return round(float(np.mean(flags)), 6) if len(flags) else None


def _round(value: float) -> float:
    return float(f"{float(value):.6g}")


def representative(seeds: Sequence[int], values: Sequence[float | None]) -> int:
    """The seed whose value lies nearest the median of the values (the lowest on a tie).

    Seeds without a value are chosen only when no seed has one.
    """
    pairs = [(s, v) for s, v in zip(seeds, values, strict=True)
             if v is not None and math.isfinite(v)]
    if not pairs:
        return int(seeds[0])
    med = float(np.median([v for _, v in pairs]))
    return int(min(pairs, key=lambda p: (abs(p[1] - med), p[0]))[0])


def seed_dir(out: Path, seed: int) -> Path:
    """``OUT/seed-S``."""
    return out / f"seed-{seed}"


def write_json(path: Path, data: dict[str, Any]) -> Path:
    """Write ``data`` as indented JSON, atomically."""
    atomic_write_bytes(path, (json.dumps(data, indent=1) + "\n").encode())
    return path


def walks_json(results: Sequence[WalkResult], phase: str) -> list[dict[str, Any]]:
    """Walk records as ``uwl run`` writes them, each tagged with its phase."""
    return [{**r.to_json(unit="_mm"), "phase": phase} for r in results]


def map_with_progress(fn: Callable[[int], T], seeds: Sequence[int], jobs: int, desc: str,
                      show: bool | None) -> list[T]:
    """:func:`uwl.cli.parallel.map_seeds`, with a progress bar on a terminal (then in chunks of
    ``jobs`` seeds). The results come back in the order of ``seeds``."""
    out: list[T] = []
    with progress(len(seeds), desc, show) as bar:
        # without a bar to update, one pool for all seeds keeps every worker busy
        chunk = max(1, jobs) if not bar.disable else max(1, len(seeds))
        for i in range(0, len(seeds), chunk):
            part = list(seeds[i:i + chunk])
            out += map_seeds(fn, part, jobs)
            bar.update(len(part))
    return out


B = TypeVar("B", bound=LabBudget)


def run_seeds(options: Any, name: str, work: Callable[..., T], full: B, quick: B,
              **settings: Any) -> tuple[B, list[T]]:
    """Run a protocol's per-seed ``work`` over the options' seeds, at the budget they ask for.

    Parameters
    ----------
    options
        The :class:`~lab.reproduce.ReproduceOptions`: seeds, output folder, workers,
        ``quick`` and the progress bar.
    name
        The protocol, for the progress bar.
    work
        ``work(seed, out=..., budget=..., **settings)`` runs one seed.
    full, quick
        The protocol's budgets; ``quick`` for a ``--quick`` run.
    **settings
        More keyword arguments for ``work`` (the method variant, say).

    Returns
    -------
    budget, per_seed
        The budget run, and each seed's result in the order of the seeds.
    """
    budget = quick if options.quick else full
    fn = partial(work, out=options.out, budget=budget, **settings)
    return budget, map_with_progress(fn, options.seed_list, options.jobs, name,
                                     options.show_progress)


class Clock:
    """Wall time and machine load over a protocol run, for its summary."""

    def __init__(self) -> None:
        import os
        import time

        self._time = time.perf_counter
        self._start = self._time()
        self._load = os.getloadavg()[0]

    def stop(self, jobs: int) -> dict[str, Any]:
        """Seconds since the clock started, the worker count, the cores and the load."""
        import os

        return {"wall_s": round(self._time() - self._start, 1), "jobs": jobs,
                "cpu_count": os.cpu_count(), "load_average_start": round(self._load, 2),
                "load_average_end": round(os.getloadavg()[0], 2)}


CACHE_FORMAT = 1
"""Bumped whenever a protocol's per-seed computation changes, so old results are redone."""


def cached_seed(folder: Path, key: dict[str, Any]) -> dict[str, Any] | None:
    """The per-seed figures stored by :func:`store_seed` under the same key, if any.

    A protocol rerun with more seeds (or after an interruption) then computes only the seeds
    it has not finished; the key holds everything the numbers depend on (the protocol, the
    variant, the learner's configuration and the budget).
    """
    path = folder / "metrics.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if data.get("key") != {**key, "format": CACHE_FORMAT}:
        return None
    metrics: dict[str, Any] = data["metrics"]
    return metrics


def store_seed(folder: Path, key: dict[str, Any], metrics: dict[str, Any]) -> None:
    """Store a seed's figures for :func:`cached_seed`."""
    write_json(folder / "metrics.json", {"key": {**key, "format": CACHE_FORMAT},
                                         "metrics": metrics})


def cpu_seconds() -> float:
    """This process's CPU time so far (s); a seed's cost, whatever else shares the machine."""
    import time

    return time.process_time()


def cpu_timing(per_seed: Sequence[dict[str, Any]], cores: int = 2) -> dict[str, Any]:
    """The CPU seconds the seeds took, and the wall time they need on ``cores`` free cores."""
    spent = [float(m.get("cpu_s", 0.0)) for m in per_seed]
    return {"cpu_s": round(sum(spent), 1), "cpu_s_per_seed": spread(spent),
            f"projected_wall_s_{cores}_cores": round(sum(spent) / cores, 1)}


def claim(name: str, thesis: str, measured: dict[str, Any], holds: bool, unit: str = ""
          ) -> dict[str, Any]:
    """One of the thesis's claims beside what was measured, with a verdict: reproduced, not
    reproduced, or not measured (no seed gave a value)."""
    empty = measured.get("n") == 0 or (
        "rate" in measured and measured["rate"] is None and len(measured) == 1)
    verdict = "not measured" if empty else ("reproduced" if holds else "not reproduced")
    return {"claim": name, "thesis": thesis, "measured": measured, "unit": unit,
            "verdict": verdict}
