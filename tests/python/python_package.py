"""What the tests of the Python package share: the package itself (an absent package skips them,
unless TETCAST_REQUIRE_PYTHON_PACKAGE=1, which `make test-python` sets, makes it a failure), the
CLI beside it, and two small meshes with known arrays."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
TETCAST = Path(os.environ.get("TETCAST", REPO / "build" / "bin" / "tetcast"))


def import_package():
    """The installed tetcast package (`make python` or `pip install .`)."""
    try:
        import tetcast
    except ImportError as e:
        if os.environ.get("TETCAST_REQUIRE_PYTHON_PACKAGE", "") not in ("", "0"):
            raise AssertionError(f"the tetcast Python package is required here and does not import: {e}") from e
        pytest.skip(f"the tetcast Python package is not installed ({e}); `make python` installs it")
    return tetcast


def hex_grid(n: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An n x n x n grid of unit-spaced hexahedra in VTK order, with scalar x + 2y + 3z."""
    ax = np.arange(n + 1, dtype=np.float64)
    z, y, x = np.meshgrid(ax, ax, ax, indexing="ij")
    points = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1) / n
    idx = np.arange((n + 1) ** 3).reshape(n + 1, n + 1, n + 1)  # [z, y, x]
    cells = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                cells.append([idx[k, j, i], idx[k, j, i + 1], idx[k, j + 1, i + 1], idx[k, j + 1, i],
                              idx[k + 1, j, i], idx[k + 1, j, i + 1], idx[k + 1, j + 1, i + 1], idx[k + 1, j + 1, i]])
    scalars = points @ np.array([1.0, 2.0, 3.0])
    return points, np.array(cells, dtype=np.int64), scalars
