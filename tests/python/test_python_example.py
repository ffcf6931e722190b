"""examples/speed_accuracy.py runs on a .vtu and writes its figure (small, so that it is cheap)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from python_package import REPO, import_package

tetcast = import_package()
meshio = pytest.importorskip("meshio")


def test_speed_accuracy_example(tmp_path: Path) -> None:
    box = tetcast.read("synth:box")
    vtu = tmp_path / "box.vtu"
    meshio.write(vtu, meshio.Mesh(np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))],
                                  point_data={"density": np.array(box.point_scalars)}))
    out = tmp_path / "figure.png"
    r = subprocess.run([sys.executable, str(REPO / "examples" / "speed_accuracy.py"), str(vtu), "--size", "24",
                        "-o", str(out)], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {out}" in r.stdout


def test_the_notebook_runs(tmp_path: Path, monkeypatch) -> None:
    """Its code cells, in order, with the mesh path set to a small synthetic mesh."""
    nbformat = pytest.importorskip("nbformat")
    import matplotlib

    matplotlib.use("Agg")
    nb = nbformat.read(REPO / "examples" / "speed_accuracy.ipynb", as_version=4)
    nbformat.validate(nb)
    monkeypatch.syspath_prepend(str(REPO / "examples"))
    namespace: dict = {}
    for cell in nb.cells:
        if cell.cell_type == "code":
            exec(cell.source.replace("size=256", "size=16"), namespace)
    assert namespace["fig"].axes and any(r[1] is not None for r in namespace["rows"])
