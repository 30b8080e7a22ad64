"""``uwl reproduce NAME``: the thesis's experiments as named, seeded protocols.

Each protocol is a function ``run(options) -> summary`` in its own module, listed in
:data:`PROTOCOLS` by name and imported only when it is run. A protocol writes
``OUT/seed-S/...`` for each seed and ``OUT/summary.json`` with its own figures.
"""

from __future__ import annotations

import importlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uwl.checkpoint import atomic_write_bytes
from uwl.errors import UwlInputError


@dataclass(frozen=True)
class ReproduceOptions:
    """What every protocol is run with."""

    seeds: int = 20
    """How many seeds: ``first_seed, first_seed + 1, ...``."""
    out: Path = Path("runs/reproduce")
    """Where the protocol writes its per-seed results, figures and ``summary.json``."""
    first_seed: int = 0
    """The first seed."""
    jobs: int = 1
    """Worker processes for the seeds; the results do not depend on it."""
    quick: bool = False
    """A tiny budget (few walks, few steps) that checks the protocol runs end to end; its
    figures mean nothing."""
    figures: bool = True
    """Whether to draw the PNG figures."""
    show_progress: bool | None = None
    """A progress bar: ``None`` shows one on a terminal only."""

    def __post_init__(self) -> None:
        if self.seeds < 1:
            raise UwlInputError(f"seeds must be at least 1, got {self.seeds}")
        if self.jobs < 1:
            raise UwlInputError(f"jobs must be at least 1, got {self.jobs}")

    @property
    def seed_list(self) -> list[int]:
        """The seeds, in order."""
        return list(range(self.first_seed, self.first_seed + self.seeds))


Protocol = Callable[[ReproduceOptions], dict[str, Any]]

PROTOCOLS: dict[str, tuple[str, str]] = {
    "ch4-rl": ("lab.reproduce.ch4", "linear reward-inaction on the one-peak preference "
               "(Fig. 4-5, 4-8, 4-9)"),
    "ch5-one-peak": ("lab.reproduce.ch5", "System A on the one-peak preference "
                     "(Fig. 5-2 to 5-7)"),
    "ch6-corridor-a": ("lab.reproduce.ch6", "the corridor with System A (Fig. 6-2 to 6-5)"),
    "ch6-single-walk": ("lab.reproduce.ch6", "one walk to the lower peak with A, R and A-R "
                        "(Fig. 6-13)"),
    "ch6-corridor-ar": ("lab.reproduce.ch6", "the corridor with System A-R "
                        "(Fig. 6-14 to 6-17)"),
    "ch6-clicks": ("lab.reproduce.clicks", "teaching by sparse, noisy clicks "
                   "(Fig. 6-19 to 6-21)"),
    "ch8-pole": ("lab.reproduce.ch8_pole", "balancing a pole on a cart with a continuous "
                 "force (8.2.2.2)"),
    "every-seed": ("lab.reproduce.every_seed", "uwl's default on every seed, random "
                   "preferences and without an inverse model, against the oracle (new)"),
    "set-points": ("lab.reproduce.tracking", "second-order plants (a mass-spring-damper, "
                   "a DC motor, a pendulum near upright) to a set point and held (new)"),
    "teachers": ("lab.reproduce.teachers", "uwl, TAMER and COACH taught by simulated "
                 "people on one peak and the corridor's upper half: kinds, delays, comment "
                 "and error rates (new)"),
    "ch7-moves": ("lab.reproduce.robot", "pre-defined moves beside a standing person on "
                  "the Pioneer (Fig. 7-4)"),
    "ch7-pre-learnt": ("lab.reproduce.robot", "a behaviour learnt on the ideal plant "
                       "replayed on the Pioneer (Fig. 7-5, 7-6)"),
    "follow-walking": ("lab.reproduce.robot", "learning online behind a walking person "
                       "on the Pioneer (new)"),
    "passing": ("lab.reproduce.passing", "passing a person in a corridor, taught by many "
                "people, on ideal kinematics and the Pioneer (new)"),
    "reliability": ("lab.reproduce.reliability", "fuzzing, kills while saving, a "
                    "1,000,000-step soak, noisy people and the sweep engines (new)"),
}
"""Protocol name -> (module, one-line description). The module defines
``PROTOCOL_FUNCTIONS: dict[str, Protocol]`` holding the protocol under its name."""


def protocol(name: str) -> Protocol:
    """The protocol called ``name``; a clear error for an unknown one."""
    if name not in PROTOCOLS:
        raise UwlInputError(f"unknown protocol {name!r}; expected one of "
                            f"{', '.join(sorted(PROTOCOLS))}")
    module = importlib.import_module(PROTOCOLS[name][0])
    functions: dict[str, Protocol] = module.PROTOCOL_FUNCTIONS
    return functions[name]


VARIANT_PROTOCOLS = ("ch5-one-peak", "ch6-corridor-a", "ch6-single-walk", "ch6-corridor-ar",
                     "ch6-clicks")
"""The protocols that run any method: ``"thesis"`` (the thesis's method as written),
or ``"uwl"`` (uwl's default learner)."""
METHODS = ("thesis", "uwl")
"""The methods a protocol of :data:`VARIANT_PROTOCOLS` can run."""


QUICK_NOTE = "quick run: verdict not meaningful"
"""What a ``--quick`` run says beside each verdict: at its tiny budget a verdict says
nothing about the thesis's claim, only that the protocol runs."""


def quick_labelled(summary: dict[str, Any]) -> dict[str, Any]:
    """A quick run's summary with every claim's verdict labelled as not meaningful.

    Each claim gets ``"note": QUICK_NOTE`` beside its verdict, and the headline begins with
    a line that says so.

    Parameters
    ----------
    summary
        A protocol's summary.

    Returns
    -------
    dict
        The summary, labelled where it holds verdicts.
    """
    claims = summary.get("claims")
    if not claims:
        return summary
    counts: dict[str, int] = {}
    for c in claims:
        counts[c["verdict"]] = counts.get(c["verdict"], 0) + 1
    told = ", ".join(f"{n} {verdict}" for verdict, n in counts.items())
    return {**summary, "claims": [{**c, "note": QUICK_NOTE} for c in claims],
            "headline": [f"{QUICK_NOTE} ({told}): the tiny budget only checks that the "
                         "protocol runs", *summary.get("headline", [])]}


def reproduce(name: str, options: ReproduceOptions, variant: str = "thesis"
              ) -> dict[str, Any]:
    """Run protocol ``name`` with the method ``variant`` and write its ``summary.json``;
    returns the summary."""
    run = protocol(name)
    if variant not in METHODS:
        raise UwlInputError(f"variant must be one of {', '.join(METHODS)}, got {variant!r}")
    if variant != "thesis" and name not in VARIANT_PROTOCOLS:
        raise UwlInputError(f"{name} runs one method only; variant {variant!r} applies to "
                            f"{', '.join(VARIANT_PROTOCOLS)}")
    options.out.mkdir(parents=True, exist_ok=True)
    call: Callable[..., dict[str, Any]] = run  # the variant protocols take variant=
    summary = call(options) if variant == "thesis" else call(options, variant=variant)
    if options.quick:
        summary = quick_labelled(summary)
    summary = {"protocol": name, "seeds": options.seed_list, "quick": options.quick,
               **summary}
    text = json.dumps(summary, indent=1) + "\n"
    atomic_write_bytes(options.out / "summary.json", text.encode())
    return summary
