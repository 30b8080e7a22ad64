"""Preferences: a person's reward surface over the human frame (3.1).

A preference is built from peaks. Around each peak lies its *reward slope*, an ellipse
(``radius_mm`` along its own axes, turned by ``angle_deg``); outside every slope the surface
is flat at 0 (3.1: "a human is not willing to comment on all the positions"). Inside, the
reward climbs in ``steps`` levels, ``0, 1/(steps-1), ..., 1``: the top level covers the
inner ``plateau`` share of the slope's radius, the rest of the slope is split into
``steps - 2`` rings of equal width. Where slopes overlap, the higher level counts.

Preferences load from TOML::

    steps = 10                  # reward steps; 2 is the fewest
    [[peak]]
    center_mm = [-900, 600]     # where the person wants the robot
    radius_mm = [700, 400]      # extent of the reward slope along x and y
    angle_deg = 0               # optional rotation of the slope
    plateau = 0.25              # optional: share of the slope at the top reward step
    [region]                    # optional: where the robot may be
    y_min_mm = 0                # also x_min_mm, x_max_mm, y_max_mm

A missing ``plateau`` makes the top level as wide as every ring, ``1 / (steps - 1)``.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from uwl.checks import FloatArray
from uwl.errors import UwlInputError

BUILTIN = ("one-peak", "corridor", "corridor-lower")


@dataclass(frozen=True)
class Peak:
    """One reward peak: where the person wants the robot, and the slope around it."""

    center: tuple[float, float]
    radius: tuple[float, float]
    angle_deg: float = 0.0
    plateau: float | None = None

    def distance(self, x: FloatArray) -> FloatArray:
        """Normalised elliptical distance from the centre: 0 there, 1 on the slope's edge."""
        pts = np.asarray(x, dtype=np.float64)
        d = pts - np.asarray(self.center)
        a = math.radians(self.angle_deg)
        c, s = math.cos(a), math.sin(a)
        u = c * d[..., 0] + s * d[..., 1]
        v = -s * d[..., 0] + c * d[..., 1]
        dist: FloatArray = np.sqrt((u / self.radius[0]) ** 2 + (v / self.radius[1]) ** 2)
        return dist


@dataclass(frozen=True)
class Region:
    """Where the robot may be, inside the map; ``None`` leaves a side at the map's edge."""

    x_min: float | None = None
    x_max: float | None = None
    y_min: float | None = None
    y_max: float | None = None

    def clip(self, low: FloatArray, high: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The region's box within the map box ``[low, high]``."""
        lo = np.array([_pick(self.x_min, low[0], max), _pick(self.y_min, low[1], max)])
        hi = np.array([_pick(self.x_max, high[0], min), _pick(self.y_max, high[1], min)])
        if np.any(lo >= hi):
            raise UwlInputError(f"region {self} leaves no room inside the map "
                                f"[{low.tolist()}, {high.tolist()}]")
        return lo, hi


def _pick(value: float | None, edge: float, keep: Any) -> float:
    return float(edge) if value is None else float(keep(value, edge))


@dataclass(frozen=True)
class Preference:
    """A reward surface in [0, 1], quantised to ``steps`` levels, built from peaks."""

    steps: int
    peaks: tuple[Peak, ...]
    region: Region = field(default_factory=Region)
    name: str = "custom"

    def __post_init__(self) -> None:
        if not isinstance(self.steps, int) or isinstance(self.steps, bool) or self.steps < 2:
            raise UwlInputError(f"steps must be an integer >= 2, got {self.steps!r}")
        if not self.peaks:
            raise UwlInputError("a preference needs at least one [[peak]]")
        for p in self.peaks:
            if p.plateau is not None and not 0.0 < p.plateau <= 1.0:
                raise UwlInputError(f"plateau must be in (0, 1], got {p.plateau}")
            if min(p.radius) <= 0:
                raise UwlInputError(f"radius_mm must be positive, got {list(p.radius)}")

    def level(self, x: ArrayLike) -> np.ndarray:
        """The reward level, 0 to ``steps - 1``, of one state (2,) or many (..., 2)."""
        pts = np.asarray(x, dtype=np.float64)
        if pts.shape == (2,):  # one state, every step: plain floats cost a tenth of arrays
            return np.asarray(self._level_one(float(pts[0]), float(pts[1])))
        top = self.steps - 1
        best = np.zeros(pts.shape[:-1], dtype=np.int64)
        for peak in self.peaks:
            d = peak.distance(pts)
            p = peak.plateau if peak.plateau is not None else 1.0 / top
            lvl = np.zeros(d.shape, dtype=np.int64)
            if top > 1:
                rings = self.steps - 2
                ring = np.floor((1.0 - d) / (1.0 - p) * rings).astype(np.int64) + 1 if p < 1 \
                    else np.zeros(d.shape, dtype=np.int64)
                lvl = np.where(d < 1.0, np.clip(ring, 1, rings), 0)
            lvl = np.where(d < p, top, lvl)
            best = np.maximum(best, lvl)
        return best

    def _level_one(self, x: float, y: float) -> int:
        # the same arithmetic as the array path above, for one state
        top = self.steps - 1
        best = 0
        for peak in self.peaks:
            dx, dy = x - peak.center[0], y - peak.center[1]
            a = math.radians(peak.angle_deg)
            c, s = math.cos(a), math.sin(a)
            u = c * dx + s * dy
            v = -s * dx + c * dy
            d = math.sqrt((u / peak.radius[0]) ** 2 + (v / peak.radius[1]) ** 2)
            p = peak.plateau if peak.plateau is not None else 1.0 / top
            lvl = 0
            if top > 1 and d < 1.0:
                rings = self.steps - 2
                ring = math.floor((1.0 - d) / (1.0 - p) * rings) + 1 if p < 1 else 0
                lvl = min(max(ring, 1), rings)
            if d < p:
                lvl = top
            best = max(best, lvl)
        return best

    def reward(self, x: ArrayLike) -> Any:
        """r(x) in [0, 1] (3-1): the level over ``steps - 1``."""
        return self.level(x) / (self.steps - 1)

    def with_region(self, region: Region, name: str | None = None) -> Preference:
        """The same surface with another allowed region."""
        return replace(self, region=region, name=name or self.name)


# -- loading ----------------------------------------------------------------------------------
_TOP_KEYS = {"steps", "peak", "region", "name", "description"}
_PEAK_KEYS = {"center_mm", "radius_mm", "angle_deg", "plateau"}
_REGION_KEYS = {"x_min_mm", "x_max_mm", "y_min_mm", "y_max_mm"}


def _pair(where: str, key: str, value: object) -> tuple[float, float]:
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)):
        raise UwlInputError(f"{where}: {key} must be a list of two numbers, got {value!r}")
    pair = (float(value[0]), float(value[1]))
    if not all(math.isfinite(v) for v in pair):
        raise UwlInputError(f"{where}: {key} must be finite, got {value!r}")
    return pair


def _number(where: str, key: str, value: object) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
        raise UwlInputError(f"{where}: {key} must be a finite number, got {value!r}")
    return float(value)


def _unknown(where: str, got: set[str], known: set[str]) -> None:
    extra = sorted(got - known)
    if extra:
        raise UwlInputError(f"{where}: unknown key(s) {', '.join(extra)}; "
                            f"expected {', '.join(sorted(known))}")


def preference_from_dict(data: dict[str, Any], name: str = "custom") -> Preference:
    """Build a preference from parsed TOML, checking every key."""
    _unknown(name, set(data), _TOP_KEYS)
    if "steps" not in data:
        raise UwlInputError(f"{name}: missing 'steps' (the number of reward steps, >= 2)")
    steps = data["steps"]
    if not isinstance(steps, int) or isinstance(steps, bool) or steps < 2:
        raise UwlInputError(f"{name}: steps must be an integer >= 2, got {steps!r}")
    raw_peaks = data.get("peak")
    if not isinstance(raw_peaks, list) or not raw_peaks:
        raise UwlInputError(f"{name}: needs at least one [[peak]] table")
    peaks = []
    for i, raw in enumerate(raw_peaks, start=1):
        where = f"{name}: peak {i}"
        if not isinstance(raw, dict):
            raise UwlInputError(f"{where} must be a table")
        _unknown(where, set(raw), _PEAK_KEYS)
        for key in ("center_mm", "radius_mm"):
            if key not in raw:
                raise UwlInputError(f"{where}: missing {key}")
        center = _pair(where, "center_mm", raw["center_mm"])
        radius = _pair(where, "radius_mm", raw["radius_mm"])
        if min(radius) <= 0:
            raise UwlInputError(f"{where}: radius_mm must be positive, got {list(radius)}")
        angle = _number(where, "angle_deg", raw.get("angle_deg", 0.0))
        plateau = raw.get("plateau")
        if plateau is not None:
            plateau = _number(where, "plateau", plateau)
            if not 0.0 < plateau <= 1.0:
                raise UwlInputError(f"{where}: plateau must be in (0, 1], got {plateau}")
        peaks.append(Peak(center, radius, angle, plateau))
    raw_region = data.get("region", {})
    if not isinstance(raw_region, dict):
        raise UwlInputError(f"{name}: [region] must be a table")
    _unknown(f"{name}: region", set(raw_region), _REGION_KEYS)
    region = Region(**{k[:-3]: _number(f"{name}: region", k, v) for k, v in raw_region.items()})
    return Preference(steps, tuple(peaks), region, str(data.get("name", name)))


def load_preference(source: str | Path) -> Preference:
    """A built-in preference by name (``one-peak``, ``corridor``, ``corridor-lower``) or a
    TOML file by path."""
    text: str
    name = str(source)
    if name in BUILTIN:
        text = resources.files("plants").joinpath(f"preferences/{name}.toml").read_text()
    else:
        path = Path(source)
        if not path.is_file():
            raise UwlInputError(f"unknown preference {name!r}: not a built-in "
                                f"({', '.join(BUILTIN)}) and no such file")
        text = path.read_text()
        name = path.stem
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UwlInputError(f"{name}: malformed TOML: {exc}") from exc
    data.setdefault("name", name)
    return preference_from_dict(data, name)
