"""Noisy people: success and walks to competence when the clicks are wrong, late and rare.

Each cell of the table teaches the one-peak preference by clicks through
``Sparse(Noisy(Delayed(ClickTeacher, delay), wrong), rate)``: a share ``wrong`` of the
clicks flipped, every click ``delay`` steps late, and a share ``rate`` of the steps
commented on at all. The learner is uwl's default clicks learner (it is not told of the
delay). A walk succeeds by the one success rule (:func:`uwl.held_top`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from functools import partial
from typing import Any

from uwl import (
    ClickTeacher,
    Delayed,
    Learner,
    LearnerConfig,
    Noisy,
    Sparse,
    WalkProtocol,
    run_walks,
    success_rate,
)
from uwl.analysis.competence import walks_to_competence

WRONG = (0.0, 0.1, 0.2, 0.3)
DELAYS = (0, 2, 4)
RATES = (0.01, 0.05, 0.10)


def noisy_run(cell: tuple[float, int, float], seed: int, walks: int = 40, steps: int = 400
              ) -> dict[str, Any]:
    """One learner taught by one noisy person: its success rate and walks to competence.

    Parameters
    ----------
    cell
        ``(wrong, delay, rate)``.
    seed
        Seeds the learner, the walks' starts and the person.
    walks, steps
        The protocol.

    Returns
    -------
    dict
        ``success`` (walks 2 on), ``competence`` (walk number or None), ``successes``.
    """
    from plants.social import SocialPositioning

    wrong, delay, rate = cell
    plant = SocialPositioning("one-peak")
    person = Sparse(Noisy(Delayed(ClickTeacher(plant.reward), delay), wrong, seed=seed + 1),
                    rate, seed=seed + 2)
    learner = Learner(plant, replace(LearnerConfig.without_hindsight(), binary_feedback=True),
                      seed=seed)
    results = run_walks(learner, plant, person, WalkProtocol(walks=walks, steps=steps),
                        seed=seed)
    flags = [r.success for r in results]
    return {"success": success_rate(results, first=2), "competence": walks_to_competence(flags),
            "successes": flags}


def _task(args: tuple[tuple[float, int, float], int, int, int]) -> dict[str, Any]:
    cell, seed, walks, steps = args
    return noisy_run(cell, seed, walks, steps)


def noisy_table(seeds: Sequence[int], walks: int = 40, steps: int = 400, jobs: int = 1,
                wrong: Sequence[float] = WRONG, delays: Sequence[int] = DELAYS,
                rates: Sequence[float] = RATES) -> list[dict[str, Any]]:
    """The table: for each (wrong, delay, rate), the mean success and walks to competence.

    Parameters
    ----------
    seeds
        The seeds of each cell.
    walks, steps
        The protocol.
    jobs
        Worker processes.
    wrong, delays, rates
        The grid.

    Returns
    -------
    list of dict
        One row per cell: ``wrong``, ``delay``, ``rate``, ``success`` (mean over seeds),
        ``competent`` (seeds that reached competence), ``competence`` (their mean walk),
        ``seeds``.
    """
    from uwl.cli.parallel import map_seeds

    cells = [(w, d, r) for w in wrong for d in delays for r in rates]
    tasks = [(c, s, walks, steps) for c in cells for s in seeds]
    out = map_seeds(partial(_pick, tasks), list(range(len(tasks))), jobs)
    rows = []
    for i, cell in enumerate(cells):
        runs = out[i * len(seeds):(i + 1) * len(seeds)]
        reached = [r["competence"] for r in runs if r["competence"] is not None]
        rows.append({"wrong": cell[0], "delay": cell[1], "rate": cell[2],
                     "success": sum(r["success"] for r in runs) / len(runs),
                     "competent": len(reached),
                     "competence": sum(reached) / len(reached) if reached else None,
                     "seeds": list(seeds)})
    return rows


def _pick(tasks: list[tuple[tuple[float, int, float], int, int, int]], i: int
          ) -> dict[str, Any]:
    return _task(tasks[i])
