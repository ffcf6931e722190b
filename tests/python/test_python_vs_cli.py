"""The Python package and the CLI make the same frame bit for bit: the same mesh, scene and renderer
through tetcast.render and through `tetcast render`, on the real blunt and spx meshes. The meshes are
built from the raw files in the data directory (TETCAST_DATA_DIR, as the perf gate finds them);
absent data skips, unless TETCAST_REQUIRE_DATA=1 (CI), which makes it a failure."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from analysis.perf_gate import data_dir, data_required
from python_package import TETCAST, import_package

tetcast = import_package()

RAW = {
    "blunt": ("bluntfin/bluntfinxyz.bin", "bluntfin/bluntfinq.bin"),
    "spx": ("spx/spx.vtk",),
}
ALGORITHMS = ["evfray", "bunyk", "zsweep", "evfray-fast"]


def raw_files(name: str) -> list[Path]:
    files = [data_dir() / f for f in RAW[name]]
    missing = [str(f) for f in files if not f.exists()]
    if missing:
        if data_required():
            pytest.fail(f"TETCAST_REQUIRE_DATA is set and {', '.join(missing)} is missing")
        pytest.skip(f"{', '.join(missing)} not found (set TETCAST_DATA_DIR)")
    return files


@pytest.fixture(scope="module")
def meshes(tmp_path_factory) -> dict[str, tuple[object, Path]]:
    """Each dataset as the package makes it in memory, and the same mesh saved to a .tcm for the CLI."""
    if not TETCAST.exists():
        pytest.fail(f"{TETCAST} is not built (make build)") if data_required() else pytest.skip(f"{TETCAST} not built")
    out = tmp_path_factory.mktemp("meshes")
    made = {}
    for name in RAW:
        files = raw_files(name)
        mesh = tetcast.read_plot3d(*files, scalar="density") if name == "blunt" else tetcast.read(files[0])
        path = out / f"{name}.tcm"
        mesh.save(path)
        made[name] = (mesh, path)
    return made


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("name", sorted(RAW))
def test_python_and_cli_images_are_identical(name: str, algorithm: str, meshes, tmp_path: Path) -> None:
    mesh, path = meshes[name]
    npy, png = tmp_path / "cli.npy", tmp_path / "cli.png"
    subprocess.run([str(TETCAST), "render", "--mesh", str(path), "--algorithm", algorithm, "--scene", name,
                    "--size", "96", "--threads", "1", "--npy", str(npy), "--image", str(png), "--quiet"],
                   check=True, capture_output=True)
    cli = np.load(npy)
    frame = tetcast.render(mesh, algorithm, scene=name, size=96, threads=1)
    assert frame.image.dtype == cli.dtype and frame.image.shape == cli.shape
    assert frame.image.tobytes() == cli.tobytes(), f"{algorithm} on {name}: Python's image differs from the CLI's"
    assert cli[..., 3].max() > 0.1, "an empty frame would prove nothing"
    frame.save_png(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == png.read_bytes()


def test_a_mesh_read_from_the_file_renders_as_the_one_in_memory(meshes) -> None:
    mesh, path = meshes["blunt"]
    a = tetcast.render(mesh, "evfray", scene="blunt", size=64)
    b = tetcast.render(tetcast.read(path), "evfray", size=64)  # blunt.tcm: the blunt scene by default
    assert a.image.tobytes() == b.image.tobytes()
    assert b.metrics["scene"]["name"] == "blunt"
