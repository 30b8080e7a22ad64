"""Tests for :mod:`uwl.kernels` where numba's cache cannot be written.

A user who cannot write numba's cache (a read-only install, a package installed by another
user) gets numba's ``RuntimeError: cannot cache function ...`` from every ``cache=True``
loop, at import. The test builds that case in a fresh process: a copy of the package whose
``__pycache__`` cannot be made (a file stands where the folder would be, which stops root
as well as any other user), and a ``NUMBA_CACHE_DIR`` and user cache folder below a file,
which cannot be made either.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

import uwl
from uwl import kernels

PROBE = """
import warnings
warnings.simplefilter("always")
import numpy as np
import uwl
from uwl import kernels
assert uwl.__file__.startswith({root!r}), uwl.__file__
w1, c1, w2, c2 = np.full((1, 2, 1), 0.5), np.zeros((1, 2)), np.ones((1, 2)), np.zeros(1)
print(repr(float(kernels.output(w1, c1, w2, c2, np.array([0.2]), 1.0)[0])))
print(kernels.cached)
"""


def test_import_without_a_writable_cache_compiles_uncached_with_one_warning(tmp_path: Path
                                                                             ) -> None:
    site = tmp_path / "site"
    shutil.copytree(Path(uwl.__file__).parent, site / "uwl",
                    ignore=shutil.ignore_patterns("__pycache__"))
    for folder in (site / "uwl").rglob("*"):
        if folder.is_dir():
            (folder / "__pycache__").write_text("")
    (site / "uwl" / "__pycache__").write_text("")
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    env = {**os.environ, "PYTHONPATH": str(site), "PYTHONDONTWRITEBYTECODE": "1",
           "NUMBA_CACHE_DIR": str(blocker / "numba"), "XDG_CACHE_HOME": str(blocker / "cache")}
    done = subprocess.run([sys.executable, "-c", PROBE.format(root=str(site))], env=env,
                          cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    value, cached = done.stdout.split()
    expected = float(kernels.output(np.full((1, 2, 1), 0.5), np.zeros((1, 2)),
                                        np.ones((1, 2)), np.zeros(1), np.array([0.2]), 1.0)[0])
    assert float(value) == expected
    assert cached == "False"
    assert done.stderr.count("cannot be cached") == 1, done.stderr
