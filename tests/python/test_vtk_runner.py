"""Tests of the VTK peer runner (analysis/peers/vtk_runner.py).

The module must load without VTK (it is installed only by `make peers`); the rendering tests skip
when VTK is not importable. They render, at 33 x 33, a box of Kuhn tets (6 per cell) with a
constant scalar, plus two unused vertices at (-1, -1, -1) and (1, 1, 1) so that the runner's
normalisation leaves the coordinates as written. Its faces x and y sit half a pixel between pixel
centres, and its side lengths (16 and 10 pixel spacings) keep every pixel centre off the one kind of
face that is parallel to the rays (Bunyk's traversal returns NaN on rays lying in a face).

Tolerances of the analytic case (opacity 1 - exp(-tau L) of a homogeneous slab of thickness L),
measured on slabs of 1 to 8 layers: the linear integrator is exact to 6e-6 relative (checked at
1e-5); VTK's pre-integration table, nearest entry on a 256-step length axis, is within 4% (checked
at 5%); VTK's ZSweep, read back from the window, was up to 91% low over half of a slab's tets, so
only an upper bound and its coverage are checked.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from analysis.peers import vtk_runner as vr

REPO = Path(__file__).resolve().parents[2]
N = 33
H = 2.0 / (N - 1)  # pixel spacing in normalised coordinates


def grid_x(i: float) -> float:
    """The normalised coordinate of pixel index i (fractional indices lie between centres)."""
    return -1.0 + i * H


def box_mesh(lo, hi, layers: int = 1, corners: bool = True):
    """A box split into `layers` cells along z, each cell into 6 tets around its main diagonal."""
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    zs = np.linspace(lo[2], hi[2], layers + 1)
    points = []
    for k, z in enumerate(zs):
        for j, y in enumerate((lo[1], hi[1])):
            for i, x in enumerate((lo[0], hi[0])):
                points.append((x, y, z))

    def index(i, j, k):
        return (k * 2 + j) * 2 + i

    tets = []
    for k in range(layers):
        for order in itertools.permutations(range(3)):
            c = [0, 0, 0]
            path = [index(0, 0, k)]
            for axis in order:
                c[axis] += 1
                path.append(index(c[0], c[1], k + c[2]))
            tets.append(path)
    if corners:
        points += [(-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)]
    return np.array(points), np.array(tets)


def write_vtk(path: Path, points, tets, scalar=True, cell_type: int = 10, nodes: int = 4) -> Path:
    """A legacy ASCII VTK unstructured grid; `scalar` False leaves out the point data."""
    lines = ["# vtk DataFile Version 3.0", "test mesh", "ASCII", "DATASET UNSTRUCTURED_GRID"]
    lines.append(f"POINTS {len(points)} double")
    lines += [" ".join(repr(float(v)) for v in p) for p in points]
    lines.append(f"CELLS {len(tets)} {(nodes + 1) * len(tets)}")
    lines += [" ".join(str(int(v)) for v in [nodes, *t]) for t in tets]
    lines.append(f"CELL_TYPES {len(tets)}")
    lines += [str(cell_type)] * len(tets)
    if scalar:
        lines += [f"POINT_DATA {len(points)}", "SCALARS s double 1", "LOOKUP_TABLE default"]
        lines += ["0.5"] * len(points)
    path.write_text("\n".join(lines) + "\n")
    return path


# ---------------------------------------------------------------------------------------------
# Without VTK


def test_import_does_not_load_vtk():
    code = (
        "import sys, analysis.peers.vtk_runner; "
        "loaded = [m for m in sys.modules if m == 'vtk' or m.startswith('vtkmodules')]; "
        "assert not loaded, loaded"
    )
    subprocess.run([sys.executable, "-c", code], cwd=REPO, check=True)


def test_without_vtk_exits_4_with_the_install_hint(tmp_path):
    out = tmp_path / "r.json"
    code = (
        "import sys; sys.modules['vtk'] = None; sys.modules['vtkmodules'] = None; "
        "from analysis.peers import vtk_runner; "
        "sys.exit(vtk_runner.main("
        f"['--mesh', 'x.vtk', '--mapper', 'zsweep', '--out', {str(out)!r}]))"
    )
    p = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True)
    assert p.returncode == vr.EXIT_NO_VTK
    assert vr.NO_VTK_MESSAGE in p.stderr
    assert not out.exists()


def test_camera_puts_rays_on_the_scene_pixel_centres():
    # VTK casts the ray of image column x through device coordinate 2x/N - 1 (bottom-up rows).
    for n in (2, N, 512):
        cam = vr.camera_setup(n)
        half = cam["parallel_scale"]
        fx, fy, _ = cam["focal_point"]
        assert cam["view_up"] == (0.0, -1.0, 0.0)
        for i in range(n):
            device = 2.0 * i / n - 1.0
            assert fx + device * half == pytest.approx(2.0 * i / (n - 1) - 1.0, abs=1e-12)
            # VTK row i counts from the bottom; screen up is world -y; output row n-1-i.
            y = -(-fy + device * half)
            r = n - 1 - i
            assert y == pytest.approx(2.0 * r / (n - 1) - 1.0, abs=1e-12)


def test_colour_nodes_are_four_flat_bands():
    edges = vr.band_edges()
    assert edges == pytest.approx([64 / 255, 128 / 255, 192 / 255])
    nodes = vr.colour_nodes()
    xs = [s for s, _ in nodes]
    assert xs == sorted(xs) and xs[0] == 0.0 and xs[-1] == 1.0
    for k, edge in enumerate(edges):
        assert (edge - vr.BAND_EDGE_WIDTH, vr.BAND_COLOURS[k]) in nodes
        assert (edge, vr.BAND_COLOURS[k + 1]) in nodes


def test_medians_leave_out_the_first_frame():
    frames = [
        {"wall_s": 9.0, "cpu_s": 8.0},
        {"wall_s": 1.0, "cpu_s": 0.5},
        {"wall_s": 3.0, "cpu_s": 2.5},
    ]
    assert vr.medians(frames) == (2.0, 1.5)
    assert vr.medians(frames[:1]) == (9.0, 8.0)


def test_8bit_conversion_truncates_like_vtk():
    got = vr.to_8bit(np.array([0.0, 1.0 / 255 - 1e-7, 0.5, 1.0, 1.5, -0.1, np.nan]))
    assert got.tolist() == [0, 0, 127, 255, 255, 0, 0]


def test_png_is_readable(tmp_path):
    from PIL import Image

    rgb = np.zeros((3, 5, 3), np.uint8)
    rgb[0, 1] = (255, 10, 20)
    rgb[2, 4] = (1, 2, 3)
    path = tmp_path / "x.png"
    path.write_bytes(vr.png_bytes(rgb))
    assert np.array_equal(np.asarray(Image.open(path).convert("RGB")), rgb)


# ---------------------------------------------------------------------------------------------
# With VTK


@pytest.fixture(scope="module")
def vtk_available():
    pytest.importorskip("vtkmodules.vtkRenderingVolume")


def run_main(argv, monkeypatch):
    # main picks the OpenGL window and llvmpipe's threads through the environment.
    monkeypatch.setenv("LP_NUM_THREADS", os.environ.get("LP_NUM_THREADS", "0"))
    if "VTK_DEFAULT_OPENGL_WINDOW" in os.environ:
        monkeypatch.setenv("VTK_DEFAULT_OPENGL_WINDOW", os.environ["VTK_DEFAULT_OPENGL_WINDOW"])
    else:
        monkeypatch.delenv("VTK_DEFAULT_OPENGL_WINDOW", raising=False)
    return vr.main([str(a) for a in argv])


SLAB_L = 0.5
# Columns 1..16 (x from index 0.5 to 16.5) and rows 1..10 (y from 0.5 to 10.5), z in [-L/2, L/2].
SLAB = ((grid_x(0.5), grid_x(0.5), -SLAB_L / 2), (grid_x(16.5), grid_x(10.5), SLAB_L / 2))


@pytest.fixture(scope="module")
def slab_renders(vtk_available, tmp_path_factory):
    d = tmp_path_factory.mktemp("vtkpeer")
    points, tets = box_mesh(*SLAB)
    mesh = write_vtk(d / "slab.vtk", points, tets)
    renders = {}
    with pytest.MonkeyPatch.context() as mp:
        for mapper in vr.MAPPERS:
            out, image, png = d / f"{mapper}.json", d / f"{mapper}.npy", d / f"{mapper}.png"
            rc = run_main(
                ["--mesh", mesh, "--mapper", mapper, "--size", N, "--frames", 2,
                 "--out", out, "--image", image, "--png", png],
                mp,
            )
            assert rc == 0, mapper
            renders[mapper] = (json.loads(out.read_text()), np.load(image), png)
    return renders


@pytest.mark.parametrize("mapper", vr.MAPPERS)
def test_result_json_and_image(slab_renders, mapper):
    result, image, png = slab_renders[mapper]
    assert image.shape == (N, N, 4) and image.dtype == np.float32
    assert png.read_bytes().startswith(b"\x89PNG")
    assert result["mapper"] == mapper and result["size"] == N
    assert len(result["frames"]) == 2
    assert result["first_wall_s"] == result["frames"][0]["wall_s"]
    assert result["median_wall_s"] == result["frames"][1]["wall_s"]
    assert result["mesh_tets"] == 6 and result["mesh_points"] == 10
    assert result["opengl_window"].startswith("vtk")
    assert result["peak_rss_bytes"] > 0
    assert result["rss_before_frames_bytes"] is None or result["rss_before_frames_bytes"] > 0
    assert result["differences"] and all(isinstance(s, str) for s in result["differences"])
    d = np.array(SLAB[1]) - np.array(SLAB[0])
    assert result["longest_edge"] == pytest.approx(float(np.linalg.norm(d)))
    assert np.all(image >= 0.0) and np.all(image <= 1.0)


@pytest.mark.parametrize("mapper", vr.MAPPERS)
def test_png_is_the_image_in_8_bits(slab_renders, mapper):
    from PIL import Image

    _, image, png = slab_renders[mapper]
    rgb8 = np.asarray(Image.open(png).convert("RGB")).astype(int)
    if mapper == "zsweep":  # the window's bytes
        assert np.array_equal(rgb8, np.rint(image[..., :3] * 255.0).astype(int))
    else:  # VTK's truncation of the re-cast rays
        assert np.array_equal(rgb8, vr.to_8bit(image[..., :3]).astype(int))


@pytest.mark.parametrize("mapper", ["bunyk-preint", "bunyk-linear"])
def test_bunyk_rays_fall_on_the_scene_pixel_centres(slab_renders, mapper):
    _, image, _ = slab_renders[mapper]
    lit = image[..., 3] > 0
    expected = np.zeros((N, N), bool)
    expected[1:11, 1:17] = True  # row 0 is y = -1, column 0 is x = -1
    assert np.array_equal(lit, expected)


def test_zsweep_covers_the_slab_within_one_pixel(slab_renders):
    # ZSweep truncates projected vertices to whole pixels, and its window shows the ray image
    # through a linearly filtered texture.
    _, image, _ = slab_renders["zsweep"]
    lit = image[..., 3] > 0
    assert lit[2:10, 2:16].all()
    grown = np.zeros((N, N), bool)
    grown[0:12, 0:18] = True
    assert not (lit & ~grown).any()


def slab_expected_alpha(result) -> float:
    return 1.0 - math.exp(-vr.EXTINCTION / result["longest_edge"] * SLAB_L)


@pytest.mark.parametrize("mapper,rel", [("bunyk-linear", 1e-5), ("bunyk-preint", 5e-2)])
def test_homogeneous_slab_opacity(slab_renders, mapper, rel):
    result, image, _ = slab_renders[mapper]
    alpha = slab_expected_alpha(result)
    inside = image[1:11, 1:17]
    assert inside[..., 3] == pytest.approx(np.full(inside.shape[:2], alpha), rel=rel)
    # constant scalar 0.5 normalises to 0: the red band, colour premultiplied by opacity
    assert inside[..., 0] == pytest.approx(inside[..., 3], abs=1e-6)
    assert np.all(inside[..., 1:3] == 0.0)
    assert result["nan_pixels"] == 0 and result["nan_rays"] == 0
    assert result["window_check_max_levels"] <= 1.5


def test_rays_along_a_side_face_are_counted(vtk_available, tmp_path, monkeypatch):
    # A box spanning x in [-1, 1]: the rays of columns 0 and 32 lie in its side faces, where VTK's
    # Bunyk traversal returns NaN. The linear integrator turns that into a NaN colour (the mapper
    # leaves the pixel empty); the pre-integration table's clamped lookup hides it.
    # Its height 0.87 keeps every pixel centre off the one face parallel to the rays inside.
    points, tets = box_mesh((-1.0, grid_x(3.5), -0.3), (1.0, grid_x(3.5) + 0.87, 0.3))
    mesh = write_vtk(tmp_path / "wide.vtk", points, tets)
    rows = slice(4, 18)  # y from index 3.5 to 17.42
    for mapper in ("bunyk-linear", "bunyk-preint"):
        out, image = tmp_path / f"{mapper}.json", tmp_path / f"{mapper}.npy"
        args = ["--mesh", mesh, "--mapper", mapper, "--size", N, "--frames", 1]
        assert run_main([*args, "--out", out, "--image", image], monkeypatch) == 0
        result, img = json.loads(out.read_text()), np.load(image)
        assert result["nan_rays"] >= 2 * 14
        assert np.all(img[rows, 1:32, 3] > 0)
        if mapper == "bunyk-linear":
            assert result["nan_pixels"] >= 2 * 14
            assert np.all(img[rows, 0, 3] == 0) and np.all(img[rows, 32, 3] == 0)
        else:
            assert result["nan_pixels"] == 0


def test_zsweep_slab_opacity_upper_bound(slab_renders):
    result, image, _ = slab_renders["zsweep"]
    alpha = slab_expected_alpha(result)
    assert image[..., 3].max() <= alpha + 1.5 / 255
    assert result["nan_pixels"] is None


def test_threads_reported(vtk_available, tmp_path, monkeypatch):
    points, tets = box_mesh(*SLAB)
    mesh = write_vtk(tmp_path / "slab.vtk", points, tets)
    out = tmp_path / "r.json"
    args = ["--mesh", mesh, "--size", 8, "--frames", 1, "--threads", 2, "--out", out]
    assert run_main([*args, "--mapper", "bunyk-linear"], monkeypatch) == 0
    assert json.loads(out.read_text())["threads"] == 2
    assert run_main([*args, "--mapper", "zsweep"], monkeypatch) == 0
    assert json.loads(out.read_text())["threads"] == 1


def test_bunyk_window_image_source(vtk_available, tmp_path, monkeypatch):
    # The window is the ray image in 8 bits through VTK's linearly filtered texture, which may
    # blend a pixel with its neighbour: the slab's pixels are lit, and nothing a pixel beyond.
    points, tets = box_mesh(*SLAB)
    mesh = write_vtk(tmp_path / "slab.vtk", points, tets)
    out, image = tmp_path / "r.json", tmp_path / "r.npy"
    args = ["--mesh", mesh, "--mapper", "bunyk-linear", "--size", N, "--frames", 1]
    args += ["--image-source", "window", "--out", out, "--image", image]
    assert run_main(args, monkeypatch) == 0
    result, img = json.loads(out.read_text()), np.load(image)
    assert result["image_source"] == "window"
    assert result["nan_pixels"] is None and result["nan_rays"] is None
    lit = img[..., 3] > 0
    assert lit[1:11, 1:17].all() and not lit[12:, :].any() and not lit[:, 18:].any()


def bad_meshes(d: Path) -> dict[str, Path]:
    points, tets = box_mesh(*SLAB)
    hexes = np.arange(8).reshape(1, 8)
    return {
        "missing": d / "absent.vtk",
        "no tets": write_vtk(d / "empty.vtk", points, np.zeros((0, 4), int)),
        "no scalar": write_vtk(d / "noscalar.vtk", points, tets, scalar=False),
        "hexahedron": write_vtk(d / "hex.vtk", points, hexes, cell_type=12, nodes=8),
        "not vtk": d / "text.vtk",
    }


@pytest.mark.parametrize("case", ["missing", "no tets", "no scalar", "hexahedron", "not vtk"])
def test_bad_mesh_exits_3_naming_the_file(vtk_available, tmp_path, capsys, monkeypatch, case):
    meshes = bad_meshes(tmp_path)
    (tmp_path / "text.vtk").write_text("hello\n")
    out = tmp_path / "r.json"
    args = ["--mesh", meshes[case], "--mapper", "bunyk-linear", "--size", 8, "--out", out]
    rc = run_main(args, monkeypatch)
    assert rc == vr.EXIT_BAD_MESH
    assert str(meshes[case]) in capsys.readouterr().err
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".r.partial")]


def test_command_line_exit_code(vtk_available, tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "analysis.peers.vtk_runner", "--mesh", str(tmp_path / "absent.vtk"),
         "--mapper", "zsweep", "--out", str(tmp_path / "r.json")],
        cwd=REPO, capture_output=True, text=True,
    )
    assert p.returncode == vr.EXIT_BAD_MESH
    assert "absent.vtk" in p.stderr
