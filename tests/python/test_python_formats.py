"""Meshes from other programs: each format meshio writes, read back by tetcast.read, by
`python -m tetcast import` and by the CLI's `tetcast mesh import`, with the same arrays and the
same image as the mesh they were written from; pyvista grids; and the cells tetcast refuses."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from python_package import TETCAST, hex_grid, import_package

tetcast = import_package()
meshio = pytest.importorskip("meshio")

# Extension and meshio's file_format for each format of the list.
FORMATS = {
    "vtu": (".vtu", "vtu"),
    "vtk-legacy": (".vtk", "vtk"),        # read back by the C++ reader, not by meshio
    "gmsh2": (".msh", "gmsh22"),
    "gmsh4": (".msh", "gmsh"),
    "xdmf": (".xdmf", "xdmf"),
    "exodus": (".e", "exodus"),
}


@pytest.fixture(scope="module")
def box():
    return tetcast.read("synth:box")


def write(path: Path, fmt: str, points, cells: list[tuple[str, np.ndarray]], scalars) -> None:
    m = meshio.Mesh(points, cells, point_data={"density": scalars})
    if fmt.startswith("gmsh"):
        # Gmsh files tag every cell with its physical and elementary entity.
        m.cell_data = {"gmsh:physical": [np.ones(len(c), dtype=np.int32) for _, c in cells],
                       "gmsh:geometrical": [np.ones(len(c), dtype=np.int32) for _, c in cells]}
    # Legacy VTK in ASCII, the C++ reader's; binary legacy files go through meshio (test below).
    meshio.write(path, m, file_format=FORMATS[fmt][1], **({"binary": False} if fmt == "vtk-legacy" else {}))


@pytest.mark.parametrize("fmt", sorted(FORMATS))
def test_tets_round_trip_through_each_format(fmt: str, box, tmp_path: Path) -> None:
    path = tmp_path / f"box{FORMATS[fmt][0]}"
    write(path, fmt, np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))],
          np.array(box.point_scalars))
    m = tetcast.read(path)
    assert m.scalar_name == "density"
    assert np.array_equal(m.points, box.points) and np.array_equal(m.tets, box.tets)
    assert np.array_equal(m.point_scalars, box.point_scalars)
    a = tetcast.render(box, "evfray", scene="default", size=32)
    b = tetcast.render(m, "evfray", scene="default", size=32)
    assert np.array_equal(a.image, b.image)


@pytest.mark.parametrize("fmt", ["vtu", "gmsh4", "exodus"])
def test_hexes_round_trip(fmt: str, tmp_path: Path) -> None:
    points, hexes, scalars = hex_grid(3)
    path = tmp_path / f"grid{FORMATS[fmt][0]}"
    write(path, fmt, points, [("hexahedron", hexes)], scalars)
    m = tetcast.read(path)
    assert np.array_equal(m.points, points) and np.array_equal(m.hexes, hexes) and len(m.tets) == 0


def test_boundary_cells_are_dropped_and_said(box, tmp_path: Path, capfd) -> None:
    path = tmp_path / "with_boundary.msh"
    tris = np.array([[0, 1, 2], [1, 2, 3]])
    write(path, "gmsh2", np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64)), ("triangle", tris)],
          np.array(box.point_scalars))
    m = tetcast.read(path)
    assert np.array_equal(m.tets, box.tets)
    assert "dropped 2 triangle cells" in capfd.readouterr().err


def test_binary_legacy_vtk_goes_through_meshio(box, tmp_path: Path) -> None:
    path = tmp_path / "binary.vtk"
    meshio.write(path, meshio.Mesh(np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))],
                                   point_data={"density": np.array(box.point_scalars)}), binary=True)
    m = tetcast.read(path)
    assert np.array_equal(m.tets, box.tets) and np.array_equal(m.points, box.points)


def test_wedges_pyramids_and_quadratic_cells_are_refused_with_type_and_count(tmp_path: Path) -> None:
    points = np.random.default_rng(1).random((10, 3))
    cells = [("tetra", np.array([[0, 1, 2, 3]])), ("wedge", np.array([[0, 1, 2, 3, 4, 5]] * 2)),
             ("pyramid", np.array([[0, 1, 2, 3, 4]])), ("tetra10", np.array([list(range(10))] * 3))]
    path = tmp_path / "mixed.vtu"
    meshio.write(path, meshio.Mesh(points, cells, point_data={"s": np.zeros(10)}))
    with pytest.raises(tetcast.TetcastError, match=r"mixed.vtu: has cells tetcast cannot render: 1 pyramid, "
                                                   r"3 tetra10, 2 wedge"):
        tetcast.read(path)


def test_named_and_missing_scalars(box, tmp_path: Path) -> None:
    path = tmp_path / "two.vtu"
    meshio.write(path, meshio.Mesh(np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))],
                                   point_data={"velocity": np.zeros((len(box.points), 3)),
                                               "a": np.array(box.point_scalars), "b": np.ones(len(box.points))}))
    assert tetcast.read(path).scalar_name == "a"  # the first one-component array
    assert np.array_equal(tetcast.read(path, scalar="b").point_scalars, np.ones(len(box.points)))
    with pytest.raises(tetcast.TetcastError, match=r"no point array 'c' \(point arrays: velocity, a, b\)"):
        tetcast.read(path, scalar="c")
    with pytest.raises(tetcast.TetcastError, match=r"point array 'velocity' has shape"):
        tetcast.read(path, scalar="velocity")
    bare = tmp_path / "bare.vtu"
    meshio.write(bare, meshio.Mesh(np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))]))
    with pytest.raises(tetcast.TetcastError, match=r"has no point array with one value per point"):
        tetcast.read(bare)


def test_from_meshio_directly(box) -> None:
    m = meshio.Mesh(np.array(box.points), [("tetra", np.array(box.tets))], point_data={"s": np.array(box.point_scalars)})
    mesh = tetcast.Mesh.from_meshio(m, scalar="s")
    assert np.array_equal(mesh.tets, box.tets) and mesh.source == "meshio mesh"


def test_python_m_tetcast_import(box, tmp_path: Path) -> None:
    src = tmp_path / "box.vtu"
    write(src, "vtu", np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))], np.array(box.point_scalars))
    out = tmp_path / "box.tcm"
    r = subprocess.run([sys.executable, "-m", "tetcast", "import", str(src), "-o", str(out)], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stderr and np.array_equal(tetcast.read(out).tets, box.tets)
    bad = subprocess.run([sys.executable, "-m", "tetcast", "import", str(tmp_path / "none.vtu"), "-o",
                          str(tmp_path / "none.tcm")], capture_output=True, text=True)
    assert bad.returncode == 2 and "none.vtu: no such file" in bad.stderr
    assert not (tmp_path / "none.tcm").exists()


def test_cli_mesh_import_runs_the_package(box, tmp_path: Path) -> None:
    if not TETCAST.exists():
        pytest.skip(f"{TETCAST} not built")
    src = tmp_path / "box.msh"
    write(src, "gmsh4", np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))], np.array(box.point_scalars))
    out = tmp_path / "box.tcm"
    env = {"TETCAST_PYTHON": sys.executable, "PATH": "/usr/bin:/bin"}
    r = subprocess.run([str(TETCAST), "mesh", "import", str(src), "-o", str(out)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    info = subprocess.run([str(TETCAST), "info", str(out), "--json"], capture_output=True, text=True, check=True)
    assert json.loads(info.stdout)["tets"] == len(box.tets)
    # Without the package: the command says how to install it.
    no = subprocess.run([str(TETCAST), "mesh", "import", str(src), "-o", str(tmp_path / "x.tcm")],
                        capture_output=True, text=True, env={**env, "TETCAST_PYTHON": "/usr/bin/python3"})
    assert no.returncode == 2 and "make python" in no.stderr and "pip install ." in no.stderr
    assert not (tmp_path / "x.tcm").exists()


def test_pyvista_grids(box) -> None:
    pv = pytest.importorskip("pyvista", reason="pyvista is in requirements-peers.txt (it needs the vtk wheel)")
    grid = pv.UnstructuredGrid({pv.CellType.TETRA: np.array(box.tets)}, np.array(box.points))
    grid.point_data["density"] = np.array(box.point_scalars)
    m = tetcast.Mesh.from_pyvista(grid)
    assert m.scalar_name == "density" and np.array_equal(m.tets, box.tets)
    image = pv.ImageData(dimensions=(4, 4, 4))
    image.point_data["f"] = np.arange(64, dtype=np.float64)
    voxels = tetcast.Mesh.from_pyvista(image)  # voxels, reordered to hexahedra
    assert len(voxels.hexes) == 27 and voxels.info()["inverted_hexes_fixed"] == 0


def test_the_dataset_registry_builds_a_meshio_file(box, tmp_path: Path) -> None:
    """A registry entry with `build: {method: import}` (a .vtu raw file) is checked and built by
    the workflow's mesh step, through `tetcast mesh import`, to the counts it registers."""
    if not TETCAST.exists():
        pytest.skip(f"{TETCAST} not built")
    from analysis import meshes, registry

    data = tmp_path / "data"
    (data / "mine").mkdir(parents=True)
    raw = data / "mine" / "box.vtu"
    write(raw, "vtu", np.array(box.points), [("tetra", np.array(box.tets, dtype=np.int64))], np.array(box.point_scalars))
    counts = {k: box.info()[k] for k in ("vertices", "faces", "tets", "boundary_faces")}
    reg_file = tmp_path / "datasets.yaml"
    reg_file.write_text(
        "datasets:\n  mine:\n    thesis_name: null\n    thesis_table_7_1: null\n    description: a .vtu of her own\n"
        f"    files:\n      - {{role: mesh, path: mine/box.vtu, bytes: {raw.stat().st_size}, "
        f"sha256: {registry.sha256_file(raw)}}}\n"
        "    build: {method: import, input: mesh, scalar: density}\n"
        f"    expected: {json.dumps(counts)}\n    get: [\"made by the test\"]\n")
    reg = registry.load_registry(reg_file)
    d = reg["mine"]
    registry.verify_dataset(d, data)
    assert meshes.build_command("tc", d, data, "o.tcm") == ["tc", "mesh", "import", str(raw), "--scalar", "density",
                                                            "-o", "o.tcm"]
    out = tmp_path / "mine.tcm"
    meshes.build_dataset_mesh(TETCAST, d, data, out, tmp_path / "build.log")
    info = meshes.describe_mesh(TETCAST, out, tmp_path / "mine.info.json", tmp_path / "info.log", "mine",
                                _provenance(), expected=d.expected)
    assert info["tets"] == len(box.tets)


def _provenance():
    from analysis import provenance

    return provenance.Provenance(**{f: "test" for f in provenance.Provenance.__dataclass_fields__})
