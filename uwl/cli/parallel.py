"""Run one function over many seeds or tasks: in this process, in worker processes, or on
a Ray cluster.

The engine is the local one (processes) unless :func:`use_engine` chose Ray (``uwl
reproduce``, ``uwl compare`` and ``uwl sweep`` take ``--engine ray [--address ADDR]``).
Results come back in the order of the inputs whatever the engine, and every run is
seeded by its input alone, so the numbers do not depend on the engine or the workers.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

from uwl.errors import UwlInputError

T = TypeVar("T")
ENGINES = ("local", "ray")
"""The engines: ``local`` (worker processes on this machine) and ``ray`` (a Ray cluster)."""

_engine: dict[str, Any] = {"name": "local", "address": None}


def _single_threaded() -> None:
    # Each worker is one core's worth of work; torch's own threads would oversubscribe.
    import torch

    torch.set_num_threads(1)


def default_jobs() -> int:
    """Worker processes to use by default: the machine's cores, at most 8."""
    return max(1, min(8, os.cpu_count() or 1))


def use_engine(name: str = "local", address: str | None = None) -> None:
    """Choose the engine that :func:`map_seeds` runs on from now on.

    Parameters
    ----------
    name
        ``"local"`` or ``"ray"``.
    address
        The Ray cluster's address for ``ray.init(address=...)``; ``None`` starts a local
        Ray instance (or joins the one ``RAY_ADDRESS`` names).

    Raises
    ------
    UwlInputError
        If the engine is unknown, or Ray is asked for and not installed (the ``sweep``
        extra).
    """
    if name not in ENGINES:
        raise UwlInputError(f"engine must be one of {', '.join(ENGINES)}, got {name!r}")
    if name == "ray":
        import importlib.util

        if importlib.util.find_spec("ray") is None:
            raise UwlInputError("--engine ray needs Ray: install uwl's 'sweep' extra, "
                                "pip install -e '.[sweep]'")
    elif address is not None:
        raise UwlInputError("--address goes with --engine ray")
    _engine.update(name=name, address=address)


def current_engine() -> tuple[str, str | None]:
    """The engine :func:`map_seeds` uses now and its address."""
    return _engine["name"], _engine["address"]


def _ray_call(fn: Callable[[Any], T], arg: Any) -> T:
    _single_threaded()
    return fn(arg)


def map_ray(fn: Callable[[Any], T], items: Sequence[Any], address: str | None = None
            ) -> list[T]:
    """``[fn(i) for i in items]`` as Ray tasks, one per item, in the order of ``items``.

    Ray is started (``ray.init``) if it is not yet: on ``address``, or a local instance
    without its dashboard.

    Parameters
    ----------
    fn
        A function Ray can pickle (a module-level function or a ``functools.partial``).
    items
        The inputs.
    address
        The cluster's address.

    Returns
    -------
    list
        The results.
    """
    import ray

    if not ray.is_initialized():
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        ray.init(address=address, include_dashboard=False, log_to_driver=False,
                 runtime_env={"env_vars": {"PYTHONPATH": os.environ.get("PYTHONPATH", "")}})
    call: Any = ray.remote(num_cpus=1)(_ray_call)
    return list(ray.get([call.remote(fn, i) for i in items]))


def map_seeds(fn: Callable[[int], T], seeds: Sequence[int], jobs: int = 1) -> list[T]:
    """``[fn(s) for s in seeds]``, in ``jobs`` processes when ``jobs > 1``, or on Ray when
    :func:`use_engine` chose it.

    ``fn`` must be picklable (a module-level function or a ``functools.partial`` of one).
    Results come back in the order of ``seeds``, whatever order the workers finish in, so
    a run's report does not depend on ``jobs`` or the engine.
    """
    name, address = current_engine()
    if name == "ray" and len(seeds) > 0:
        return map_ray(fn, seeds, address)
    if jobs <= 1 or len(seeds) <= 1:
        return [fn(s) for s in seeds]
    with ProcessPoolExecutor(max_workers=min(jobs, len(seeds)),
                             initializer=_single_threaded) as pool:
        return list(pool.map(fn, seeds))
