"""Figures of a run, after Chapter 5.4: walks, the output surface and the measurements.

Every function draws on its own :class:`matplotlib.figure.Figure` with the Agg canvas and
writes a PNG; none touches pyplot's global state, so importing this module changes nothing
for other users of matplotlib. Each creates the parent folder of ``path``, saves at
:data:`DPI`, closes the figure and returns the path it wrote.

- :func:`plot_walks`: the reward surface and the paths of some walks (Fig. 5-2).
- :func:`plot_output_surface`: the learner's output over the state plane (Fig. 5-3).
- :func:`plot_measurements`: outputs, reward, errors, rates and training data (Fig. 5-6).
- :func:`plot_learning_curve`: success and steps to the top reward step, per walk.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray

from uwl.checks import FloatArray
from uwl.learner import Learner
from uwl.measurements import Record
from uwl.plant import Plant
from uwl.walk import WalkResult

DPI = 150
"""Resolution of the written PNGs (dots per inch)."""
REWARD_GRID = 301
"""Points per state axis at which the reward surface is evaluated."""
DEFAULT_WALKS = (1, 2, 3, 5, 10, 20)
"""Walks that :func:`plot_walks` draws by default, with the last walk of the record."""
MAX_STEP_LEVELS = 30
"""A reward with at most this many distinct values on the grid is drawn as steps."""
MIN_BAR_SHARE = 400
"""An update bar in :func:`plot_measurements` is at least 1/MIN_BAR_SHARE of the steps wide."""
_SURFACE_CMAP = "Greys"
_PRIMARY_SHADE = "0.45"
_SECONDARY_SHADE = "0.78"
_UNREACHABLE_FILL = (1.0, 1.0, 1.0, 0.6)
_UNREACHABLE_HATCH = "0.55"


# -- shared helpers ---------------------------------------------------------------------------
def new_figure(width: float, height: float) -> Figure:
    """A figure of its own on an Agg canvas (no pyplot state), laid out to fit."""
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | Path, dpi: float = DPI) -> Path:
    """Write ``fig`` as a PNG at ``path`` (folders made as needed), clear it, return the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    fig.clear()
    return out


def _require_plane(plant: Plant, what: str) -> None:
    if plant.n != 2:
        raise ValueError(f"{what} draws the 2-D state plane, but {type(plant).__name__} has "
                         f"{plant.n} state dimension(s)")


def _state_labels(labels: tuple[str, str] | None, plant: Plant) -> tuple[str, str]:
    """The axis labels given, else the plant's own (``Plant.state_labels``), else neutral."""
    if labels is not None:
        return labels
    if plant.state_labels is not None:
        return plant.state_labels[0], plant.state_labels[1]
    return "state $x_1$", "state $x_2$"


def _state_marks(ax: Axes, plant: Plant) -> None:
    """Mark and name the plant's points of note (``Plant.state_marks``) on the plane."""
    for mark in plant.state_marks:
        point = (float(mark.point[0]), float(mark.point[1]))
        ax.plot(*point, marker=mark.marker, linestyle="", color="k", markerfacecolor="white",
                markersize=11, markeredgewidth=1.6, zorder=5)
        ax.annotate(mark.label, point, xytext=(0, -16), textcoords="offset points",
                    ha="center", va="top", fontsize=8, zorder=5,
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.8})


def _reward_grid(plant: Plant, points: int = REWARD_GRID
                 ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The plant's reward on a ``points`` x ``points`` grid over its state box."""
    xs = np.linspace(plant.state_low[0], plant.state_high[0], points)
    ys = np.linspace(plant.state_low[1], plant.state_high[1], points)
    X, Y = np.meshgrid(xs, ys)
    flat = np.column_stack([X.ravel(), Y.ravel()])
    R = np.fromiter((float(plant.reward(x)) for x in flat), dtype=np.float64, count=len(flat))
    return X, Y, R.reshape(X.shape)


def _reward_levels(R: FloatArray) -> tuple[FloatArray, FloatArray | None]:
    """Contour levels for a reward grid, and the reward steps when it is quantised.

    A quantised reward gets one band per step: the levels lie halfway between steps.
    A continuous one gets bands of 0.1 over [0, 1].
    """
    steps = np.unique(np.round(R, 9))
    if len(steps) <= MAX_STEP_LEVELS:
        if len(steps) == 1:
            return np.array([steps[0] - 0.5, steps[0] + 0.5]), steps
        mids = (steps[1:] + steps[:-1]) / 2.0
        edges = np.concatenate([[steps[0] - (mids[0] - steps[0])], mids,
                                [steps[-1] + (steps[-1] - mids[-1])]])
        return edges, steps
    return np.linspace(0.0, 1.0, 11), None


def _region(ax: Axes, plant: Plant) -> list[Line2D | Patch]:
    """Draw the walls of the region the state may be in, and hatch the box beyond them.

    Where the plant narrows its box (:meth:`~uwl.plant.Plant.bounds`), each edge of the
    region inside the box is a wall the state stops at, a dashed line; the box beyond it
    cannot be reached, so it is lightened, hatched and named, and a reward peak there is
    not read as one to climb. Returns the legend's entries for them (none for a region
    that is the whole box).
    """
    low, high = (np.asarray(b, dtype=np.float64) for b in plant.bounds())
    box_low, box_high = plant.state_low, plant.state_high
    strips: list[tuple[FloatArray, FloatArray]] = []  # (low corner, high corner) of each
    for i in range(2):
        j = 1 - i
        for edge, beyond in ((low[i], box_low[i]), (high[i], box_high[i])):
            if np.isclose(edge, beyond):
                continue
            wall = np.empty((2, 2))
            wall[:, i], wall[:, j] = edge, (low[j], high[j])
            ax.plot(wall[:, 0], wall[:, 1], color="0.2", linestyle="--", linewidth=1.1,
                    zorder=2)
            corner_a, corner_b = box_low.copy(), box_high.copy()
            corner_a[i], corner_b[i] = min(edge, beyond), max(edge, beyond)
            strips.append((corner_a, corner_b))
    if not strips:
        return []
    for a, b in strips:
        ax.add_patch(Rectangle((float(a[0]), float(a[1])), float(b[0] - a[0]),
                               float(b[1] - a[1]), facecolor=_UNREACHABLE_FILL,
                               edgecolor=_UNREACHABLE_HATCH, hatch="//", linewidth=0.0,
                               zorder=1.5))
    a, b = max(strips, key=lambda s: float(np.prod(s[1] - s[0])))
    ax.text(float(a[0] + b[0]) / 2.0, float(a[1] + b[1]) / 2.0, "not reachable",
            ha="center", va="center", fontsize=9, color="0.2", zorder=4,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.85})
    return [Line2D([], [], color="0.2", linestyle="--", linewidth=1.1,
                   label="wall: the region's edge"),
            Patch(facecolor=_UNREACHABLE_FILL, edgecolor=_UNREACHABLE_HATCH, hatch="//",
                  linewidth=0.0, label="not reachable")]


def _frame(ax: Axes, plant: Plant, labels: tuple[str, str] | None) -> None:
    xl, yl = _state_labels(labels, plant)
    ax.set_xlim(float(plant.state_low[0]), float(plant.state_high[0]))
    ax.set_ylim(float(plant.state_low[1]), float(plant.state_high[1]))
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_box_aspect(1.0)


def _column(columns: dict[str, NDArray[np.generic]], name: str, rows: NDArray[np.bool_]
            ) -> FloatArray:
    """One record column as floats, rows selected, vectors as (N, m)."""
    arr = np.asarray(columns[name], dtype=np.float64)[rows]
    return arr.reshape(len(arr), -1) if arr.ndim > 1 else arr


def _walk_indices(record: Record) -> NDArray[np.int64]:
    if len(record) == 0:
        raise ValueError("the record is empty: run some steps with record=... first")
    return np.asarray(record.columns["walk"], dtype=np.int64)


# -- Fig. 5-2 ---------------------------------------------------------------------------------
def _default_walks(available: Sequence[int]) -> list[int]:
    chosen = [w for w in available if w in DEFAULT_WALKS or w == available[-1]]
    if len(chosen) < 2 and len(available) > 1:  # a record that starts late: spread evenly
        picks = np.linspace(0, len(available) - 1, min(7, len(available)))
        chosen = sorted({available[round(i)] for i in picks})
    return chosen


def plot_walks(record: Record, plant: Plant, path: str | Path,
               walks: Iterable[int] | None = None, *,
               labels: tuple[str, str] | None = None) -> Path:
    """Draw the reward surface and the paths of some walks over it (Fig. 5-2).

    The surface is ``plant.reward`` on a grid over the state box, filled by reward step;
    each walk's path starts at a ● and ends at a ◆, labelled with the walk's index. The
    plant's :attr:`~uwl.plant.Plant.state_marks` are marked and named.

    Parameters
    ----------
    record
        The measurements of the run; its ``x`` and ``x_next`` columns give the paths.
    plant
        The plant that was run; it must have a 2-D state.
    path
        Where to write the PNG.
    walks
        Walk indices to draw; by default walks 1, 2, 3, 5, 10 and 20 and the last, of
        those in the record.
    labels
        Axis labels for the two state dimensions; the plant's
        :attr:`~uwl.plant.Plant.state_labels` by default.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If the plant's state is not 2-D, the record is empty, or a requested walk is not
        in the record.
    """
    _require_plane(plant, "plot_walks")
    walk_col = _walk_indices(record)
    available = [int(w) for w in np.unique(walk_col)]
    chosen = _default_walks(available) if walks is None else [int(w) for w in walks]
    missing = sorted(set(chosen) - set(available))
    if missing:
        raise ValueError(f"walk(s) {missing} are not in the record, which holds walks "
                         f"{available[0]} to {available[-1]}")
    X, Y, R = _reward_grid(plant)
    levels, steps = _reward_levels(R)

    fig = new_figure(7.2, 6.2)
    ax = fig.subplots()
    filled = ax.contourf(X, Y, R, levels=levels, cmap=_SURFACE_CMAP, vmin=float(levels[0]),
                         vmax=float(levels[-1]) + 0.6 * float(levels[-1] - levels[0]))
    bar = fig.colorbar(filled, ax=ax, shrink=0.85, label="reward $r(x)$")
    if steps is not None:
        bar.set_ticks(list(steps))
        bar.set_ticklabels([f"{s:.2f}" for s in steps])
    region = _region(ax, plant)
    cols = record.columns
    xs = np.asarray(cols["x"], dtype=np.float64)
    xn = np.asarray(cols["x_next"], dtype=np.float64)
    colours = [f"C{i % 10}" for i in range(len(chosen))]
    for w, colour in zip(chosen, colours, strict=True):
        rows = walk_col == w
        pts = np.vstack([xs[rows], xn[rows][-1:]])
        ax.plot(pts[:, 0], pts[:, 1], color=colour, linewidth=1.4)
        ax.plot(*pts[0], marker="o", color=colour, markersize=7, markeredgecolor="k",
                clip_on=False, zorder=4)
        ax.plot(*pts[-1], marker="D", color=colour, markersize=6, markeredgecolor="k",
                clip_on=False, zorder=4)
        ax.annotate(str(w), pts[0], xytext=(6, 5), textcoords="offset points", color="k",
                    fontsize=10, fontweight="bold",
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": colour,
                          "alpha": 0.85})
    _state_marks(ax, plant)
    _frame(ax, plant, labels)
    handles = [Line2D([], [], marker="o", linestyle="", color="0.5", markeredgecolor="k",
                      label="start"),
               Line2D([], [], marker="D", linestyle="", color="0.5", markeredgecolor="k",
                      label="end"), *region]
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=9,
               frameon=False)
    ax.set_title(f"{type(plant).__name__}: walks {', '.join(map(str, chosen))}")
    return save_figure(fig, path)


# -- Fig. 5-3 ---------------------------------------------------------------------------------
def _lattice(plant: Plant, grid: int) -> tuple[FloatArray, FloatArray]:
    """Cell centres of a grid x grid lattice over the box, and the spacing per axis."""
    spacing = (plant.state_high - plant.state_low) / grid
    axes = [plant.state_low[i] + (np.arange(grid) + 0.5) * spacing[i] for i in range(2)]
    X, Y = np.meshgrid(*axes)
    return np.column_stack([X.ravel(), Y.ravel()]), spacing


def _longest(vectors: FloatArray) -> float:
    """The largest Euclidean length among the rows of ``vectors`` (0 for none)."""
    return float(np.max(np.linalg.norm(vectors, axis=1))) if len(vectors) else 0.0


def _nice_below(value: float) -> float:
    """The largest of 1, 2 or 5 times a power of ten that is at most ``value``."""
    power = 10.0 ** np.floor(np.log10(value))
    return float(max(f for f in (1.0, 2.0, 5.0, 10.0) if f * power <= value * (1 + 1e-9))
                 * power)


def plot_output_surface(learner: Learner, path: str | Path, grid: int = 20,
                        plant: Plant | None = None, *,
                        labels: tuple[str, str] | None = None) -> Path:
    """Draw the learner's output over the state plane (Fig. 5-3).

    With two control axes the output ``μ̃(x)`` is an arrow at each point of a
    ``grid`` x ``grid`` lattice and the training memory's targets are faint arrows at their
    cells' centres, both on one scale, in units of the control limit ``K`` per axis, that
    makes the longest arrow 0.9 of the lattice spacing; a key gives the scale. With one
    control axis the output is a colour map instead, and the targets are dots coloured the
    same way. Under the arrows the reward is filled in light greys by reward step, its
    colour bar beside the plot; under the colour map (one control axis) its steps are
    contour lines. The plant's :attr:`~uwl.plant.Plant.state_marks` are marked.

    Parameters
    ----------
    learner
        The learner whose output is drawn.
    path
        Where to write the PNG.
    grid
        Lattice points per state axis.
    plant
        The plant for the reward and the box; the learner's plant by default.
    labels
        Axis labels for the two state dimensions; the plant's
        :attr:`~uwl.plant.Plant.state_labels` by default.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If the plant's state is not 2-D, it has more than two control axes, or ``grid``
        is below 2.
    """
    plant = learner.plant if plant is None else plant
    _require_plane(plant, "plot_output_surface")
    if plant.m not in (1, 2):
        raise ValueError(f"plot_output_surface draws one or two control axes, but "
                         f"{type(plant).__name__} has {plant.m}")
    if grid < 2:
        raise ValueError(f"grid must be at least 2, got {grid}")
    states, spacing = _lattice(plant, grid)
    outputs = learner.output(states)
    centres, targets = learner.memory.patterns()
    X, Y, R = _reward_grid(plant)
    levels, steps = _reward_levels(R)
    limit = plant.control_limit

    fig = new_figure(7.2, 6.2)
    ax = fig.subplots()
    handles: list[Line2D | Patch] = []
    if plant.m == 2:
        # Filled bands, kept light (the darkest a mid grey) so that black arrows stay legible;
        # a colour bar of contour lines alone would be an empty box.
        span = float(levels[-1] - levels[0])
        filled = ax.contourf(X, Y, R, levels=levels, cmap=_SURFACE_CMAP,
                             vmin=float(levels[0]), vmax=float(levels[-1]) + 1.2 * span,
                             zorder=0)
        bar = fig.colorbar(filled, ax=ax, shrink=0.85, label="reward $r(x)$")
        if steps is not None:
            bar.set_ticks(list(steps))
            bar.set_ticklabels([f"{v:.2f}" for v in steps])
    else:
        # The output's colour map fills the plane: the reward's steps are lines over it.
        lines = levels[1:-1] if len(levels) > 2 else levels
        ax.contour(X, Y, R, levels=lines, colors="k", linewidths=0.7, alpha=0.6, zorder=2)
        handles.append(Line2D([], [], color="k", alpha=0.6, linewidth=0.7,
                              label="reward steps"))
    if plant.m == 2:
        # The longest arrow, output or target, is 0.9 of the lattice spacing.
        size = max(_longest(outputs / limit), _longest(targets / limit))
        size = size if size > 0 else 1.0
        scale = 0.9 * spacing / (limit * size)
        if len(centres):
            ax.scatter(centres[:, 0], centres[:, 1], s=5, color="tab:red", alpha=0.5,
                       linewidths=0, zorder=2)
            ax.quiver(centres[:, 0], centres[:, 1], targets[:, 0] * scale[0],
                      targets[:, 1] * scale[1], angles="xy", scale_units="xy", scale=1.0,
                      color="tab:red", alpha=0.5, width=0.0025, headwidth=3.5,
                      headlength=4.0, headaxislength=3.5, zorder=2)
            handles.append(Line2D([], [], color="tab:red", alpha=0.6, marker=".",
                                  label=f"training targets ({len(centres)})"))
        arrows = ax.quiver(states[:, 0], states[:, 1], outputs[:, 0] * scale[0],
                           outputs[:, 1] * scale[1], angles="xy", scale_units="xy",
                           scale=1.0, color="k", width=0.003, headwidth=3.5, headlength=4.0,
                           headaxislength=3.5, zorder=3)
        handles.append(Line2D([], [], color="k", label="output $\\tilde\\mu(x)$"))
        key = _nice_below(size)
        ax.quiverkey(arrows, 0.80, -0.14, key * float(limit[0] * scale[0]),
                     f"{key:g} K along axis 1", labelpos="E", coordinates="axes",
                     fontproperties={"size": 8})
    else:
        # One colour scale, symmetric about 0, spans every output and target.
        k = max(float(np.max(np.abs(outputs))), float(np.max(np.abs(targets), initial=0.0)))
        k = k if k > 0 else float(limit[0])
        shape = (grid, grid)
        mesh = ax.pcolormesh(states[:, 0].reshape(shape), states[:, 1].reshape(shape),
                             outputs[:, 0].reshape(shape), cmap="coolwarm", vmin=-k, vmax=k,
                             shading="nearest", alpha=0.85, zorder=1)
        fig.colorbar(mesh, ax=ax, location="bottom", shrink=0.7, aspect=35, pad=0.02,
                     label="output $\\tilde\\mu(x)$ (background) and training targets (dots)")
        if len(centres):
            ax.scatter(centres[:, 0], centres[:, 1], c=targets[:, 0], cmap="coolwarm",
                       vmin=-k, vmax=k, s=14, edgecolors="k", linewidths=0.4, zorder=3)
    handles += _region(ax, plant)
    _state_marks(ax, plant)
    _frame(ax, plant, labels)
    if handles:  # beside the arrows' key, in rows of two
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.0, -0.115),
                  ncols=min(2, len(handles)), fontsize=8, frameon=False)
    ax.set_title(f"Output after {learner.step} steps, {len(centres)} training patterns "
                 f"(K = {', '.join(f'{v:g}' for v in limit)})", fontsize=11)
    return save_figure(fig, path)


# -- Fig. 5-6 ---------------------------------------------------------------------------------
def _runs(steps: FloatArray, mask: NDArray[np.bool_]) -> list[tuple[float, float]]:
    """The spans of consecutive steps where ``mask`` holds, as (first, last) step."""
    chosen = steps[mask]
    if not len(chosen):
        return []
    breaks = np.flatnonzero(np.diff(chosen) != 1.0)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(chosen) - 1]])
    return [(float(chosen[s]), float(chosen[e])) for s, e in zip(starts, ends, strict=True)]


def _bars(ax: Axes, spans: list[tuple[float, float]], colour: str, least: float) -> None:
    """Full-height bars over the given step spans, at least ``least`` steps wide."""
    if not spans:
        return
    half = [max(0.5 * (b - a + 1.0), 0.5 * least) for a, b in spans]
    mids = [0.5 * (a + b) for a, b in spans]
    verts = [[(c - w, 0.0), (c + w, 0.0), (c + w, 1.0), (c - w, 1.0)]
             for c, w in zip(mids, half, strict=True)]
    ax.add_collection(PolyCollection(verts, transform=ax.get_xaxis_transform(),
                                     facecolors=colour, edgecolors="none", zorder=0),
                      autolim=False)


def _axis_lines(ax: Axes, steps: FloatArray, values: FloatArray, name: str,
                style: str = "-", positive: bool = False) -> int:
    """One line per column of ``values``, skipping columns with nothing to draw."""
    drawn = 0
    for i in range(values.shape[1]):
        col = values[:, i].copy()
        if positive:
            col[col <= 0] = np.nan
        if np.all(np.isnan(col)):
            continue
        ax.plot(steps, col, style, color=f"C{i % 10}", linewidth=0.9,
                label=f"{name}, axis {i + 1}" if values.shape[1] > 1 else name)
        drawn += 1
    return drawn


def _walk_gaps(walk: NDArray[np.int64], *columns: FloatArray) -> list[FloatArray]:
    """The columns with a NaN row between walks, so that no line joins one walk to the next.

    The last step of a walk and the first of the next are different starts, not a move:
    a line between them (or across walks left out) would draw a ramp that never happened.
    """
    cut = np.flatnonzero(np.diff(walk) != 0) + 1
    return [np.insert(np.asarray(c, dtype=np.float64), cut, np.nan, axis=0) for c in columns]


def _empty(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def plot_measurements(record: Record, path: str | Path,
                      walks: Iterable[int] | None = None, *, unit: str | None = None) -> Path:
    """Draw the system measurements of a run on stacked panels over the step (Fig. 5-6).

    Panels: (a) each axis network's output; (b) the reward; (c) the adaptive thread's MSE
    per axis and the reactive thread's weighted error, on a log scale; (d) the adaptive
    and reactive learning rates; (e) the training set's size, over grey bars at the steps
    whose training data were updated, dark for the primary rule (8-6, 6-3) and light for
    the secondary rule (8-7, 6-4). Dotted lines mark where walks begin, and every line
    breaks there; the reward panel notes that the reward jumps where a walk starts, often
    down to 0, since each walk starts at a new point. A thread that did not run (its columns are
    NaN) is left out.

    Parameters
    ----------
    record
        The measurements of the run.
    path
        Where to write the PNG.
    walks
        Walk indices to draw, e.g. ``range(1, 6)`` for the first five; all by default.
    unit
        The unit of the outputs, for their axis: the plant's
        :attr:`~uwl.plant.Plant.control_unit`. ``None`` draws the axis without one.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If the record is empty or holds none of the requested walks.
    """
    walk_col = _walk_indices(record)
    rows = np.ones(len(walk_col), dtype=bool) if walks is None \
        else np.isin(walk_col, np.fromiter(walks, dtype=np.int64))
    if not rows.any():
        raise ValueError(f"the record holds none of the requested walks; it holds walks "
                         f"{int(walk_col.min())} to {int(walk_col.max())}")
    c = record.arrays()
    steps = _column(c, "step", rows)
    walk = walk_col[rows]
    y = _column(c, "y", rows)
    reward = _column(c, "reward", rows)
    mse = _column(c, "adaptive_mse", rows)
    r_err = _column(c, "reactive_error", rows)
    a_rate = _column(c, "adaptive_rate", rows)
    r_rate = _column(c, "reactive_rate", rows)
    size = _column(c, "memory_size", rows)
    primary = _column(c, "updates_primary", rows) > 0
    secondary = _column(c, "updates_secondary", rows) > 0
    # the lines break between walks; the update bars keep the true steps
    line_steps, y, reward, mse, r_err, a_rate, r_rate, line_size = _walk_gaps(
        walk, steps, y, reward, mse, r_err, a_rate, r_rate, size)

    fig = new_figure(9.0, 11.0)
    axes = fig.subplots(5, 1, sharex=True, height_ratios=[1.0, 0.8, 1.1, 1.0, 0.9])
    ax_y, ax_r, ax_e, ax_rate, ax_d = axes

    _axis_lines(ax_y, line_steps, y, "output")
    ax_y.axhline(0.0, color="0.6", linewidth=0.6)
    ax_y.set_ylabel("output $y$" if unit is None else f"output $y$ ({unit})")
    ax_y.legend(loc="upper right", fontsize=8, ncols=y.shape[1])

    ax_r.plot(line_steps, reward, color="k", linewidth=0.9)
    ax_r.set_ylim(-0.05, 1.05)
    ax_r.set_ylabel("reward $r$")
    ax_r.set_title("each walk starts at a new point (dotted lines), so $r$ jumps there, "
                   "often down to 0", loc="left", fontsize=8, color="0.3")

    drawn = _axis_lines(ax_e, line_steps, mse, "adaptive MSE", positive=True)
    drawn += _axis_lines(ax_e, line_steps, r_err, "reactive error", style="--", positive=True)
    if drawn:
        ax_e.set_yscale("log")
        ax_e.legend(loc="upper right", fontsize=8, ncols=2)
    else:
        _empty(ax_e, "no error measured")
    ax_e.set_ylabel("error")

    drawn = _axis_lines(ax_rate, line_steps, a_rate, "adaptive $\\eta_a$")
    drawn += _axis_lines(ax_rate, line_steps, r_rate, "reactive $\\eta_r$", style="--")
    if drawn:
        ax_rate.legend(loc="upper right", fontsize=8, ncols=2)
    else:
        _empty(ax_rate, "no thread ran")
    ax_rate.set_ylabel("learning rate")

    least = (float(steps[-1]) - float(steps[0]) + 1.0) / MIN_BAR_SHARE
    _bars(ax_d, _runs(steps, secondary), _SECONDARY_SHADE, least)
    _bars(ax_d, _runs(steps, primary), _PRIMARY_SHADE, least)
    ax_d.plot(line_steps, line_size, color="k", linewidth=1.1, zorder=3)
    ax_d.set_ylim(0.0, max(1.0, float(size.max())) * 1.08)
    ax_d.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax_d.set_ylabel("training set size")
    ax_d.set_xlabel("step $k$")
    ax_d.legend(handles=[Line2D([], [], color="k", label="patterns in memory"),
                         Patch(color=_PRIMARY_SHADE, label="update, primary rule"),
                         Patch(color=_SECONDARY_SHADE, label="update, secondary rule")],
                loc="lower right", fontsize=8, framealpha=0.9)

    first = np.concatenate([[0], np.flatnonzero(np.diff(walk) != 0) + 1])
    starts = steps[first]
    ends = np.concatenate([steps[first[1:] - 1], steps[-1:]])
    for ax, letter in zip(axes, "abcde", strict=True):
        for s in starts[1:]:
            ax.axvline(float(s) - 0.5, color="0.3", linestyle=":", linewidth=0.9)
        ax.set_ylabel(f"({letter}) {ax.get_ylabel()}")
        ax.grid(True, axis="y", color="0.9", linewidth=0.6)
    ax_y.set_xlim(float(steps[0]) - 0.5, float(steps[-1]) + 0.5)
    every = max(1, int(np.ceil(len(first) / 12)))
    for j in range(0, len(first), every):
        ax_y.text((float(starts[j]) + float(ends[j])) / 2.0, 1.02, f"walk {walk[first[j]]}",
                  transform=ax_y.get_xaxis_transform(), ha="center", va="bottom", fontsize=8)
    return save_figure(fig, path)


# -- learning curve ---------------------------------------------------------------------------
def plot_learning_curve(results: Sequence[WalkResult], path: str | Path) -> Path:
    """Draw success and the steps taken to reach the top reward step, per walk.

    The upper panel marks each walk's success (● succeeded, × failed) with the running
    share of successful walks; the lower one gives ``steps_to_top``, with walks that never
    reached the top step marked along the panel's upper edge.

    Parameters
    ----------
    results
        The walks' outcomes, as :func:`uwl.walk.run_walks` returns them.
    path
        Where to write the PNG.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If ``results`` is empty.
    """
    if not results:
        raise ValueError("results is empty: there are no walks to draw")
    index = np.array([r.index for r in results], dtype=np.float64)
    success = np.array([r.success for r in results], dtype=bool)
    to_top = np.array([np.nan if r.steps_to_top is None else r.steps_to_top for r in results],
                      dtype=np.float64)
    running = np.cumsum(success) / np.arange(1, len(success) + 1)

    fig = new_figure(8.0, 5.6)
    ax_s, ax_t = fig.subplots(2, 1, sharex=True, height_ratios=[1.0, 1.3])
    ax_s.plot(index, running, color="0.4", linewidth=1.0, label="success rate so far")
    ax_s.plot(index[success], np.ones(success.sum()), "o", color="tab:green",
              label="succeeded")
    ax_s.plot(index[~success], np.zeros((~success).sum()), "x", color="tab:red",
              markersize=7, label="failed")
    ax_s.set_ylim(-0.12, 1.12)
    ax_s.set_yticks([0.0, 0.5, 1.0])
    ax_s.set_ylabel("success")
    ax_s.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax_s.set_title(f"{int(success.sum())} of {len(results)} walks succeeded")

    reached = ~np.isnan(to_top)
    ax_t.plot(index, to_top, "o-", color="k", markersize=4, linewidth=0.8,
              label="steps to the\ntop reward step")
    if (~reached).any():
        ax_t.plot(index[~reached], np.full((~reached).sum(), 0.94), "v", color="tab:red",
                  transform=ax_t.get_xaxis_transform(), label="top step\nnever reached")
    highest = float(np.nanmax(to_top)) if reached.any() else 1.0
    ax_t.set_ylim(bottom=-0.05 * max(1.0, highest), top=max(1.0, highest) * 1.2)
    ax_t.set_ylabel("steps to top")
    ax_t.set_xlabel("walk")
    ax_t.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    if len(index) <= 20:
        ax_t.set_xticks(index)
    for ax in (ax_s, ax_t):
        ax.grid(True, color="0.92", linewidth=0.6)
    return save_figure(fig, path)
