"""Checkpoints: a learner's whole state in one NPZ file, written atomically, no pickle.

The file holds arrays and a JSON header (:data:`META_KEY`). For a learner, the header says
what it controls (the plant's name, box and limits), how it learns (its configuration,
seed and memory resolution) and where it is (the step, the probe counters, the random
generator's state, the steps of the reactive window); the arrays hold the weights, the
momentum velocities, the memory, the window's states and the torch generator's state.
Loading checks the file against the plant it is to control, then rebuilds the learner so
that it continues as if it had never stopped.
"""

from __future__ import annotations

import io
import json
import math
import os
import socket
import tempfile
import time
from collections import deque
from collections.abc import Callable
from itertools import pairwise
from pathlib import Path
from typing import Any, Protocol, TypeVar

import numpy as np
import torch

from uwl.archive import read_archive
from uwl.config import LearnerConfig, upgrade_config
from uwl.errors import UwlInputError
from uwl.hindsight import Hindsight
from uwl.level import WalkLevel
from uwl.memory import TrainingMemory
from uwl.network import AxisNetworks
from uwl.plant import Plant
from uwl.probing import Prober, below_best
from uwl.recipes import RECIPES, Recipe
from uwl.scaling import InputScaling
from uwl.selection import ContinuousSelection
from uwl.teacher import Teacher
from uwl.threads import Visit

META_KEY = "__meta_json__"
CHECKPOINT_FORMAT = 4
"""The version of the learner's checkpoint: its header keys and array names. Format 3
added the plant's reward fingerprint and the teacher's state; format 4 keeps the prober's
state as the prober gives it (:meth:`uwl.probing.Prober.state`) and the configuration in
its current format. Older files are brought up to date on loading by :data:`UPGRADES`."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


STALE_UNTAGGED_S = 3600.0
"""Age in seconds after which a temporary file that names no writer (as uwl named them
before :func:`atomic_write_bytes` tagged them) is taken for a killed save's."""


_RANDOM_LETTERS = set("abcdefghijklmnopqrstuvwxyz0123456789_")  # of tempfile.mkstemp's names


def _host() -> str:
    return "".join(c if c.isalnum() or c == "-" else "-" for c in socket.gethostname())


def _alive(pid: int) -> bool:
    if os.name != "posix":  # no harmless probe of a process: keep its files
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def clear_stale_temporaries(target: str | Path) -> list[Path]:
    """Remove the temporary files that saves to ``target`` by processes of this machine
    that no longer run left beside it (a save killed between writing and renaming).

    :func:`atomic_write_bytes` names its temporary file ``.NAME.HOST-PID.XXXXXXXX.tmp``;
    a file whose process still runs (a save under way, in this process or another) is
    kept, and so is one of another machine that shares the folder. A file named as uwl
    named them before, ``.NAME.XXXXXXXX.tmp``, is removed once it is older than
    :data:`STALE_UNTAGGED_S`.

    Parameters
    ----------
    target
        The file the saves write.

    Returns
    -------
    list of Path
        The files removed. One that cannot be removed is left, without an error.
    """
    target = Path(target)
    prefix = f".{target.name}."
    host = _host()
    removed: list[Path] = []
    try:
        names = [e.name for e in os.scandir(target.parent)]
    except OSError:
        return removed
    for name in names:
        if not (name.startswith(prefix) and name.endswith(".tmp")):
            continue
        middle = name[len(prefix):-len(".tmp")]
        tag, dot, _ = middle.rpartition(".")
        path = target.parent / name
        try:
            if dot:
                writer, dash, pid = tag.rpartition("-")
                if not (dash and writer == host and pid.isdigit()) or _alive(int(pid)):
                    continue
            elif len(middle) != 8 or not set(middle) <= _RANDOM_LETTERS \
                    or time.time() - path.stat().st_mtime < STALE_UNTAGGED_S:
                continue
            path.unlink()
        except OSError:
            continue
        removed.append(path)
    return removed


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename,
    so a crash leaves either the old file or the new one, never half of one.

    A process killed inside a write leaves its temporary file; the next write to ``path``
    removes it (:func:`clear_stale_temporaries`)."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    clear_stale_temporaries(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{_host()}-{os.getpid()}.",
                               suffix=".tmp", dir=target.parent)
    try:
        # mkstemp makes the file 0600; a result file takes the mode any new file would
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_checkpoint(path: str | Path, meta: dict[str, Any], arrays: dict[str, np.ndarray]
                     ) -> None:
    """Write ``meta`` (JSON values) and ``arrays`` into one NPZ file, atomically."""
    if META_KEY in arrays:
        raise ValueError(f"array name {META_KEY} is reserved")
    buf = io.BytesIO()
    try:
        header = np.array(json.dumps(meta, sort_keys=True))
    except (TypeError, ValueError) as exc:
        raise UwlInputError(f"a checkpoint's header must be JSON values: {exc}") from exc
    payload: dict[str, Any] = {META_KEY: header, **arrays}
    np.savez_compressed(buf, **payload)
    atomic_write_bytes(path, buf.getvalue())


def read_checkpoint(path: str | Path) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Read a file written by :func:`write_checkpoint`, refusing hostile or broken files.

    Every member is checked before it is read (:func:`uwl.archive.read_archive`): nothing
    is unpickled and no array larger than the file declares is allocated.

    Parameters
    ----------
    path
        The file.

    Returns
    -------
    State
        The JSON header (a dict) and the arrays by name.

    Raises
    ------
    UwlInputError
        Naming the file and what is wrong with it.
    """
    arrays = read_archive(path)
    if META_KEY not in arrays:
        raise UwlInputError(f"{path}: not a uwl checkpoint (no header)")
    header = arrays.pop(META_KEY)
    if header.shape != () or header.dtype.kind != "U":
        raise UwlInputError(f"{path}: not a uwl checkpoint (the header is not one text)")
    try:
        meta = json.loads(str(header))
    except json.JSONDecodeError as exc:
        raise UwlInputError(f"{path}: not a uwl checkpoint (bad header: {exc})") from exc
    if not isinstance(meta, dict):
        raise UwlInputError(f"{path}: not a uwl checkpoint (the header is not a table)")
    return meta, arrays


# -- the learner's state ------------------------------------------------------------------------
State = tuple[dict[str, Any], dict[str, np.ndarray]]
"""A checkpoint's content: the JSON header and the arrays."""


class Checkpointed(Protocol):
    """What a checkpoint reads from a learner and restores into a fresh one."""

    plant: Plant
    config: LearnerConfig
    seed: int
    step: int
    memory: TrainingMemory
    networks: AxisNetworks
    prober: Prober
    generator: torch.Generator
    scaling: InputScaling
    window: deque[Visit]
    hindsight: Hindsight
    selection: ContinuousSelection | None
    recipe: Recipe | None
    walk: WalkLevel


L = TypeVar("L", bound=Checkpointed)
Build = Callable[..., L]
"""Builds a fresh learner: ``build(plant, config, seed=..., resolution=...)``."""

REWARD_POINTS = 16
"""States of the box at which a checkpoint keeps the plant's reward, to tell preferences
apart: a learner loaded for a plant whose reward differs there was taught another one."""


def reward_fingerprint(plant: Plant) -> list[float] | None:
    """The plant's reward at :data:`REWARD_POINTS` fixed states of its box.

    Parameters
    ----------
    plant
        The plant.

    Returns
    -------
    list of float or None
        The rewards, or ``None`` where the plant has no reward to tell (it raises, or
        gives a value that is not a finite number).
    """
    rng = np.random.default_rng(20240518)  # fixed: the same states for every checkpoint
    states = rng.uniform(plant.state_low, plant.state_high, size=(REWARD_POINTS, plant.n))
    try:
        values = [float(plant.reward(x)) for x in states]
    except Exception:  # a plant without a reward surface: nothing to compare
        return None
    return values if all(np.isfinite(values)) else None


def learner_state(learner: Checkpointed, teacher: Teacher | None = None) -> State:
    """The learner's whole state, as a checkpoint file holds it (:data:`CHECKPOINT_FORMAT`).

    Parameters
    ----------
    learner
        The learner.
    teacher
        A teacher whose own state (its random generator, the clicks it holds back) is kept
        beside the learner's, so that a run with it resumes identically.

    Returns
    -------
    State
        The JSON header and the arrays; the learner's own arrays are copied.
    """
    plant = learner.plant
    path_meta, path_arrays = learner.hindsight.state()
    meta: dict[str, Any] = {
        "format": CHECKPOINT_FORMAT,
        "plant": type(plant).__name__,
        "plant_reward": reward_fingerprint(plant),
        "n": plant.n,
        "m": plant.m,
        "state_low": plant.state_low.tolist(),
        "state_high": plant.state_high.tolist(),
        "control_limit": plant.control_limit.tolist(),
        **({"control_centre": plant.control_centre.tolist()}
           if np.any(plant.control_centre) else {}),
        "resolution": learner.memory.resolution.tolist(),
        "config": learner.config.to_dict(),
        "seed": learner.seed,
        **({"recipe": learner.recipe.name} if learner.recipe is not None else {}),
        "step": learner.step,
        "prober": learner.prober.state(),
        **{f"walk_{k}": v for k, v in learner.walk.state().items()},
        "window_steps": [visit.step for visit in learner.window],
        **path_meta,
        "teacher": None if teacher is None else teacher.state(),
    }
    if learner.selection is not None:
        meta["selection"] = learner.selection.state()
    arrays: dict[str, np.ndarray] = {
        f"net_{k}": v.numpy().copy() for k, v in learner.networks.parameters().items()
    }
    if learner.config.momentum > 0:
        arrays.update({f"vel_{k}": v.copy() for k, v in learner.networks.velocity.items()})
    arrays.update({f"mem_{k}": v for k, v in learner.memory.to_arrays().items()})
    arrays["window_states"] = np.array([visit.state for visit in learner.window]).reshape(
        -1, plant.n)
    arrays.update(path_arrays)
    arrays["torch_rng"] = learner.generator.get_state().numpy().copy()
    return meta, arrays


# -- versions -----------------------------------------------------------------------------------
def _upgrade_2(meta: dict[str, Any], arrays: dict[str, np.ndarray]) -> State:
    # format 2 kept no reward fingerprint and no teacher: nothing to compare, none to restore
    return {**meta, "format": 3, "plant_reward": None, "teacher": None}, arrays


PROBER_KEYS_3 = {"quiet": "quiet", "probing": "probing", "probe_turn": "turn",
                 "probe_held": "held", "probe_remaining": "remaining",
                 "probe_origin": "origin", "probe_walled": "walled", "probe_lost": "lost",
                 "probe_from_below": "from_below", "probe_fails": "fails",
                 "probe_content": "content", "rng": "rng"}
"""Format 3's header keys of the prober's state, and their names in the prober's own."""
PROBER_ABSENT_3: dict[str, Any] = {
    "probe_held": None, "probe_remaining": 0, "probe_origin": None, "probe_walled": None,
    "probe_lost": True, "probe_from_below": False, "probe_content": []}
"""What a format-3 key of the prober's state that a file lacks meant: the file was
written before the prober kept it (excursions, wall probes, loss probes, praise)."""


def _upgrade_3(meta: dict[str, Any], arrays: dict[str, np.ndarray]) -> State:
    # format 3 kept the prober's fields flat in the header, without "below", which the
    # prober took from the walk's level and best; a key it lacks was not kept yet
    old = {**PROBER_ABSENT_3, **meta}
    prober = {new: old[key] for key, new in PROBER_KEYS_3.items() if key in old}
    level, best = old.get("walk_level", 0.0), old.get("walk_best", 0.0)
    if _number(level) and _number(best):
        prober["below"] = below_best(float(level), float(best))
    rest = {k: v for k, v in meta.items() if k not in PROBER_KEYS_3}
    config = meta.get("config")
    if isinstance(config, dict):  # format 1's, each field it left out named as it meant
        config = upgrade_config(config, 1)
    return {**rest, "format": 4, "prober": prober, "config": config}, arrays


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


UPGRADES: dict[int, Callable[[dict[str, Any], dict[str, np.ndarray]], State]] = {
    2: _upgrade_2,
    3: _upgrade_3,
}
"""How a checkpoint of an older format is brought to the next one: ``UPGRADES[v]`` takes a
format-``v`` content to format ``v + 1``. A change of the format adds one entry here, so
every file ever written keeps loading."""


def upgrade(meta: dict[str, Any], arrays: dict[str, np.ndarray], source: str) -> State:
    """A checkpoint's content brought to :data:`CHECKPOINT_FORMAT` through :data:`UPGRADES`.

    Parameters
    ----------
    meta, arrays
        The content, of any format that was ever written.
    source
        Where it came from, for the messages.

    Returns
    -------
    State
        The content in the current format.

    Raises
    ------
    UwlInputError
        If the format is unknown (a newer uwl's, or none).
    """
    version = meta.get("format")
    while version != CHECKPOINT_FORMAT:
        if not isinstance(version, int) or isinstance(version, bool) or version not in UPGRADES:
            raise UwlInputError(f"{source}: checkpoint format {version!r}, expected one of "
                                f"{sorted(UPGRADES)} or {CHECKPOINT_FORMAT}")
        try:
            meta, arrays = UPGRADES[version](meta, arrays)
        except UwlInputError as exc:
            raise UwlInputError(f"{source}: {exc}") from exc
        version = meta["format"]
    return meta, arrays


# -- checks -------------------------------------------------------------------------------------
def check_against_plant(meta: dict[str, Any], plant: Plant, source: str,
                        same_class: bool = False, same_reward: bool = False) -> None:
    """Raise unless ``meta`` is a learner header for a plant with ``plant``'s dimensions,
    box and limits (and, if asked, its class and reward).

    Parameters
    ----------
    meta
        A checkpoint's header, in the current format.
    plant
        The plant the learner is to control.
    source
        Where the header came from, for the messages.
    same_class
        Also refuse a plant of another class.
    same_reward
        Also refuse a plant whose reward differs at the fingerprint's states (another
        preference on the same map), where the header keeps one.

    Raises
    ------
    UwlInputError
        Naming ``source`` (the file) and what differs.
    """
    if meta.get("format") != CHECKPOINT_FORMAT:
        raise UwlInputError(f"{source}: checkpoint format {meta.get('format')!r}, "
                            f"expected {CHECKPOINT_FORMAT}")
    # a symmetric plant's file names no centre: zeros
    meta = {"control_centre": [0.0] * plant.m, **meta}
    for key, value in (("state_low", plant.state_low), ("state_high", plant.state_high),
                       ("control_limit", plant.control_limit),
                       ("control_centre", plant.control_centre)):
        if key not in meta:
            raise UwlInputError(f"{source}: the checkpoint has no {key}")
        try:
            saved = np.asarray(meta[key], dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise UwlInputError(f"{source}: saved {key} {meta[key]!r} is not a vector of "
                                "numbers") from exc
        if saved.shape != value.shape or not np.allclose(saved, value):
            raise UwlInputError(f"{source}: saved {key} {meta[key]} differs from the plant's "
                                f"{value.tolist()}")
    if same_class and meta.get("plant") != type(plant).__name__:
        raise UwlInputError(f"{source}: saved for a {meta.get('plant')!r} plant, not a "
                            f"{type(plant).__name__!r}")
    saved_reward = meta.get("plant_reward")
    if same_reward and saved_reward is not None:
        now = reward_fingerprint(plant)
        try:
            same = now is not None and np.allclose(np.asarray(saved_reward, dtype=np.float64),
                                                   now, rtol=0.0, atol=1e-9)
        except (TypeError, ValueError):
            same = False
        if not same:
            raise UwlInputError(f"{source}: saved for another preference: the plant's reward "
                                "differs from the saved one (load with any_reward=True to "
                                "learn on from it)")


def _whole(name: str, value: Any, low: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise UwlInputError(f"{name} is {value!r}, expected a whole number >= {low}")
    return value


def _array(arrays: dict[str, np.ndarray], name: str, shape: tuple[int | None, ...],
           kind: str, finite: bool = True) -> np.ndarray:
    """The array ``name``, checked: its shape (None: any length), dtype kind, finiteness."""
    if name not in arrays:
        raise UwlInputError(f"the array {name} is missing")
    a = arrays[name]
    if a.dtype.kind not in kind:
        raise UwlInputError(f"the array {name} has dtype {a.dtype}, expected kind {kind!r}")
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape,
                                                                            strict=True)):
        want = tuple("N" if s is None else s for s in shape)
        raise UwlInputError(f"the array {name} has shape {a.shape}, expected {want}")
    if finite and a.dtype.kind == "f" and not np.all(np.isfinite(a)):
        raise UwlInputError(f"the array {name} holds non-finite values (NaN or inf)")
    return a


MEMORY_ARRAYS = ("cells", "targets", "gains", "update_step", "update_cell", "update_rule",
                 "update_old", "update_new", "update_gain")
RECENT_ARRAYS = ("recent_step", "recent_x", "recent_y", "recent_x_next")


def check_content(meta: dict[str, Any], arrays: dict[str, np.ndarray],
                  config: LearnerConfig) -> None:
    """Raise unless the header and arrays are a whole, consistent learner for ``config``.

    Checked: the counters are whole numbers (no negative step), every array is there with
    its shape and dtype and no other is, the weights, velocities and targets are finite,
    and the reactive window fits the configuration's width and lies before the step.

    Parameters
    ----------
    meta, arrays
        A checkpoint's content, in the current format.
    config
        The learner's configuration, as the header gives it.

    Raises
    ------
    UwlInputError
        Saying what is wrong (without the file's name, which the caller adds).
    """
    n = _whole("n", meta.get("n"), 1)
    m = _whole("m", meta.get("m"), 1)
    step = _whole("step", meta.get("step"))
    _whole("seed", meta.get("seed"))
    if not isinstance(meta.get("prober"), dict):
        raise UwlInputError(f"prober is {meta.get('prober')!r}, expected the prober's state")
    for key in ("walk_level", "walk_best"):
        v = meta.get(key, 0.0)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise UwlInputError(f"{key} is {v!r}, expected a finite number")
    last = meta.get("walk_last")
    if last is not None and (not isinstance(last, list) or len(last) != n or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in last)):
        raise UwlInputError(f"walk_last is {last!r}, expected null or a state of {n} numbers")
    h = config.hidden
    shapes = {"W1": (m, h, n), "b1": (m, h), "W2": (m, h), "b2": (m,)}
    expected = {f"net_{k}" for k in shapes} | {"window_states", "torch_rng"}
    expected |= {f"mem_{k}" for k in MEMORY_ARRAYS}
    for k, shape in shapes.items():
        _array(arrays, f"net_{k}", shape, "f")
        if f"vel_{k}" in arrays:
            _array(arrays, f"vel_{k}", shape, "f")
            expected.add(f"vel_{k}")
    p = len(_array(arrays, "mem_cells", (None, n), "iu"))
    _array(arrays, "mem_targets", (p, m), "f")
    _array(arrays, "mem_gains", (p,), "f")
    if "mem_evidence" in arrays:  # a checkpoint from before uwl.credit weighs no clicks
        if np.any(_array(arrays, "mem_evidence", (p,), "f") < 0):
            raise UwlInputError("the array mem_evidence holds negative credit")
        expected.add("mem_evidence")
    u = len(_array(arrays, "mem_update_step", (None,), "iu"))
    _array(arrays, "mem_update_cell", (u, n), "iu")
    _array(arrays, "mem_update_rule", (u,), "iu")
    old = _array(arrays, "mem_update_old", (u, m), "f", finite=False)
    if np.any(np.isinf(old)):  # NaN marks a cell that had no target before; inf is nothing
        raise UwlInputError("the array mem_update_old holds infinite values")
    _array(arrays, "mem_update_new", (u, m), "f")
    _array(arrays, "mem_update_gain", (u,), "f")
    if "mem_recent_step" in arrays:
        r = len(_array(arrays, "mem_recent_step", (None,), "iu"))
        _array(arrays, "mem_recent_x", (r, n), "f")
        _array(arrays, "mem_recent_y", (r, m), "f")
        _array(arrays, "mem_recent_x_next", (r, n), "f")
        expected |= {f"mem_{k}" for k in RECENT_ARRAYS}
    path = meta.get("path_steps", [])
    feedback = meta.get("path_feedback", [])
    if not isinstance(path, list) or not isinstance(feedback, list) \
            or len(path) != len(feedback):
        raise UwlInputError(f"path_steps and path_feedback are {path!r} and {feedback!r}, "
                            "expected two lists of one length")
    path = [_whole("a path step", t) for t in path]
    if not all(isinstance(d, (int, float)) and math.isfinite(d) for d in feedback):
        raise UwlInputError(f"path_feedback is {feedback!r}, expected finite numbers")
    if len(path) > config.hindsight:
        raise UwlInputError(f"the path holds {len(path)} moves, more than the hindsight of "
                            f"{config.hindsight}")
    if "path_x" in arrays or path:
        for name, width in (("path_x", n), ("path_y", m), ("path_x_next", n)):
            _array(arrays, name, (len(path), width), "f")
        expected |= {"path_x", "path_y", "path_x_next"}
    extra = sorted(set(arrays) - expected)
    if extra:
        raise UwlInputError(f"unexpected arrays {', '.join(extra)}")
    steps = meta.get("window_steps")
    if not isinstance(steps, list):
        raise UwlInputError(f"window_steps is {steps!r}, expected a list")
    steps = [_whole("a window step", t) for t in steps]
    _array(arrays, "window_states", (len(steps), n), "f")
    width = config.reactive_window + 1
    if len(steps) > width:
        raise UwlInputError(f"the reactive window holds {len(steps)} steps, more than the "
                            f"{width} of a window of width {config.reactive_window}")
    if any(b <= a for a, b in pairwise(steps)) or (steps and steps[-1] >= step):
        raise UwlInputError(f"the window's steps {steps} are not increasing and before "
                            f"step {step}")
    _array(arrays, "torch_rng", (None,), "u")


def restore_learner(meta: dict[str, Any], arrays: dict[str, np.ndarray], plant: Plant,
                    source: str, build: Build[L], same_class: bool = False,
                    same_reward: bool = False) -> L:
    """A learner rebuilt from a checkpoint's content, for ``plant``.

    Parameters
    ----------
    meta, arrays
        What :func:`learner_state` gave (or :func:`read_checkpoint` read), of any format
        :func:`upgrade` knows.
    plant
        The plant the learner is to control: the same dimensions, box and limits.
    source
        Where the state came from, for the messages.
    build
        Builds the fresh learner that the state is restored into (the learner's class).
    same_class, same_reward
        Also refuse a plant of another class, or with another reward
        (:func:`check_against_plant`).

    Returns
    -------
    Checkpointed
        The learner, as it was when the state was taken.

    Raises
    ------
    UwlInputError
        If the state does not fit the plant, or is not a whole learner's state.
    """
    meta, arrays = upgrade(meta, arrays, source)
    check_against_plant(meta, plant, source, same_class, same_reward)
    try:
        config = LearnerConfig.from_dict(meta["config"])
        check_content(meta, arrays, config)
        return _restore(meta, arrays, plant, config, build)
    except UwlInputError as exc:
        raise UwlInputError(f"{source}: {exc}") from exc
    except (KeyError, IndexError, TypeError, ValueError, RuntimeError, AttributeError,
            OverflowError) as exc:
        what = f"no {exc}" if isinstance(exc, KeyError) else str(exc)
        raise UwlInputError(f"{source}: not a whole learner checkpoint ({what})") from exc


def _restore(meta: dict[str, Any], arrays: dict[str, np.ndarray], plant: Plant,
             config: LearnerConfig, build: Build[L]) -> L:
    learner = build(plant, config, seed=int(meta["seed"]), resolution=meta["resolution"])
    memory, networks = learner.memory, learner.networks
    names = ("W1", "b1", "W2", "b2")
    networks.load({k: arrays[f"net_{k}"] for k in names},
                  {k: arrays[f"vel_{k}"] for k in names if f"vel_{k}" in arrays})
    memory.load_arrays({k[4:]: v for k, v in arrays.items() if k.startswith("mem_")})
    cells = memory.cells()
    if len(cells) and (np.any(cells < 0) or np.any(cells >= memory.resolution)):
        raise ValueError("memory cells outside the grid")
    learner.step = int(meta["step"])
    name = meta.get("recipe")  # the recipe the configuration came from, where one did
    if name is not None:
        if not isinstance(name, str) or name not in RECIPES:
            raise ValueError(f"an unknown recipe {name!r}")
        learner.recipe = RECIPES[name]
    learner.walk.load({k[5:]: v for k, v in meta.items() if k.startswith("walk_")}, plant.n)
    learner.prober.load(meta["prober"])
    if learner.selection is not None and "selection" in meta:
        learner.selection.load(meta["selection"])
    learner.generator.set_state(torch.from_numpy(arrays["torch_rng"].astype(np.uint8)))
    learner.window.clear()
    low, high = plant.state_low, plant.state_high
    for t, x in zip(meta["window_steps"], arrays["window_states"], strict=True):
        xv = np.array(x, dtype=np.float64)
        if np.any(xv < low) or np.any(xv > high):
            raise ValueError(f"a window state {xv.tolist()} lies outside the box")
        learner.window.append(Visit(int(t), xv, learner.scaling(xv), memory.cell(xv)))
    learner.hindsight.load(meta, arrays)
    return learner


def save_learner(learner: Checkpointed, path: str | Path, teacher: Teacher | None = None
                 ) -> None:
    """Write the learner's whole state to one NPZ file, atomically.

    The file is written to a temporary file in the same folder, flushed to the disk and
    renamed over ``path``: a process killed at any moment leaves the last whole file.

    Parameters
    ----------
    learner
        The learner.
    path
        The file; missing folders are made.
    teacher
        A teacher whose own state is saved with the learner (:meth:`Teacher.state`).
    """
    meta, arrays = learner_state(learner, teacher)
    write_checkpoint(path, meta, arrays)


def load_learner(path: str | Path, plant: Plant, build: Build[L],
                 teacher: Teacher | None = None, any_reward: bool = False) -> L:
    """Read a learner written by :func:`save_learner`, to control ``plant``.

    Parameters
    ----------
    path
        The file.
    plant
        The plant to control: of the saved one's class, with its dimensions, box, limits
        and reward.
    build
        Builds the fresh learner that the state is restored into (the learner's class).
    teacher
        A teacher built as the saved one was; the state saved with the learner is
        restored into it (:meth:`Teacher.restore`), so the run resumes identically.
    any_reward
        Allow a plant whose reward differs from the saved one's (another preference on
        the same map), to learn the new one on from what was learnt.

    Returns
    -------
    Checkpointed
        The learner as it was saved.

    Raises
    ------
    UwlInputError
        If the file is not a whole learner checkpoint, was saved for another plant, or
        holds no state for ``teacher``; naming the file and the problem. Neither the
        teacher nor anything else is changed then.
    """
    meta, arrays = read_checkpoint(path)
    learner = restore_learner(meta, arrays, plant, str(path), build, same_class=True,
                              same_reward=not any_reward)
    if teacher is not None:
        restore_teacher(meta, teacher, path)
    return learner


def restore_teacher(meta: dict[str, Any], teacher: Teacher, path: str | Path) -> None:
    """Restore the teacher's state a checkpoint's header keeps into ``teacher``.

    Raises
    ------
    UwlInputError
        Naming ``path``, if the header keeps no teacher's state or not one ``teacher``
        takes; the teacher is then left as it was.
    """
    saved = meta.get("teacher")
    if saved is None:
        raise UwlInputError(f"{path}: the checkpoint keeps no teacher's state")
    try:
        teacher.restore(saved)
    except UwlInputError as exc:
        raise UwlInputError(f"{path}: {exc}") from exc


def clone_learner(learner: L, build: Build[L], config: LearnerConfig | None = None,
                  plant: Plant | None = None) -> L:
    """An independent copy of ``learner`` in the identical state, through exactly what a
    checkpoint would hold.

    Parameters
    ----------
    learner
        The learner to copy.
    build
        Builds the fresh learner (the learner's class).
    config
        Learn on with this configuration instead; the state is kept as it is.
    plant
        Control this plant instead: one with the same dimensions, box and limits.

    Returns
    -------
    Checkpointed
        The copy.
    """
    meta, arrays = learner_state(learner)
    meta = json.loads(json.dumps(meta))  # a deep copy, exactly as a file's header holds it
    if config is not None:
        meta["config"] = config.to_dict()
    arrays = {k: np.array(v, copy=True) for k, v in arrays.items()}
    return restore_learner(meta, arrays, learner.plant if plant is None else plant,
                           "the learner's state", build)
