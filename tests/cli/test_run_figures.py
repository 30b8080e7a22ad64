"""``uwl run``'s figures: ``measurements_first.png`` draws the first five walks, all of them."""

from __future__ import annotations

from pathlib import Path

import pytest
from matplotlib.figure import Figure

from uwl.analysis import figures
from uwl.cli.run import run_social, write_run


def test_measurements_first_draws_walks_1_to_5(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    kept: dict[str, Figure] = {}

    def keep(fig: Figure, path: str | Path, dpi: float = figures.DPI) -> Path:
        kept[Path(path).name] = fig
        return Path(path)

    monkeypatch.setattr(figures, "save_figure", keep)
    outcome = run_social("one-peak", walks=6, steps=12, hold=4, seed=0, show_progress=False)
    write_run(outcome, tmp_path)
    top = kept["measurements_first.png"].axes[0]
    named = sorted(t.get_text() for t in top.texts if t.get_text().startswith("walk "))
    assert named == [f"walk {w}" for w in range(1, 6)]
    assert set(kept) == {"walks.png", "output_surface.png", "measurements.png",
                         "measurements_first.png", "learning_curve.png"}
