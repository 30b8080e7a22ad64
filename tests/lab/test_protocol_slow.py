"""Protocol-scale checks (marked slow; run with ``python -m pytest -m slow``).

These are the figures the issue asks for, measured by the same code as ``uwl run``: about
five minutes on two cores.
"""

from __future__ import annotations

import numpy as np
import pytest

from uwl.cli.run import run_social


@pytest.mark.slow
def test_one_peak_median_success_over_ten_seeds() -> None:
    rates = [run_social("one-peak", seed=s, show_progress=False)
             .report["summary"]["success_rate_from_walk_2"] for s in range(10)]
    assert float(np.median(rates)) >= 0.9, rates
