"""The Python package's interface on small meshes: making meshes from arrays, reading and saving,
rendering, and every kind of bad input becoming a clear exception (never a crash)."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from python_package import TETCAST, hex_grid, import_package

tetcast = import_package()


@pytest.fixture(scope="module")
def box():
    return tetcast.read("synth:box")


def test_from_arrays_keeps_the_arrays_and_hands_back_views(box) -> None:
    m = tetcast.Mesh.from_arrays(np.array(box.points), np.array(box.tets, dtype=np.int64),
                                 np.array(box.point_scalars), scalar_name="field")
    assert np.array_equal(m.points, box.points) and np.array_equal(m.tets, box.tets)
    assert np.array_equal(m.point_scalars, box.point_scalars)
    assert m.scalar_name == "field" and m.source == "arrays"
    # Views of the core's arrays: read-only, and alive as long as the mesh is.
    view = m.points
    assert not view.flags.writeable and view.dtype == np.float64 and view.shape == (len(box.points), 3)
    assert m.tets.dtype == np.uint32
    info = m.info()
    assert info["tets"] == len(box.tets) and info["vertices"] == len(box.points)
    assert info["scalar"]["name"] == "field"


def test_float32_and_int32_inputs_are_read(box) -> None:
    m = tetcast.Mesh.from_arrays(np.asarray(box.points, dtype=np.float32), np.asarray(box.tets, dtype=np.int32),
                                 np.asarray(box.point_scalars, dtype=np.float32))
    assert np.array_equal(m.points, np.asarray(box.points, dtype=np.float32).astype(np.float64))
    assert np.array_equal(m.tets, box.tets)


def test_big_endian_arrays_are_read(box) -> None:
    m = tetcast.Mesh.from_arrays(np.asarray(box.points, dtype=">f8"), np.asarray(box.tets, dtype=">i4"),
                                 np.asarray(box.point_scalars, dtype=">f4"))
    assert np.array_equal(m.points, box.points) and np.array_equal(m.tets, box.tets)


def test_hexes_and_mixed_cells() -> None:
    points, hexes, scalars = hex_grid(2)
    m = tetcast.Mesh.from_arrays(points, hexes, scalars)
    assert len(m.hexes) == 8 and len(m.tets) == 0
    assert m.info()["hexes"] == 8
    frame = tetcast.render(m, algorithm="meray", size=16)
    assert frame.image.shape == (16, 16, 4) and frame.image[..., 3].max() > 0
    with pytest.raises(tetcast.RefusedError, match=r"bunyk: mesh 'arrays' has 8 hexahedra"):
        tetcast.render(m, algorithm="bunyk", size=16)
    both = tetcast.Mesh.from_arrays(points, [np.array([[0, 1, 3, 9]]), hexes], scalars)
    assert len(both.tets) == 1 and len(both.hexes) == 8


def test_an_inverted_tet_is_oriented_as_the_cli_does() -> None:
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    m = tetcast.Mesh.from_arrays(points, np.array([[0, 2, 1, 3]]), np.zeros(4))
    t = m.tets[0]
    a, b, c, d = (points[i] for i in t)
    assert np.dot(np.cross(b - a, c - a), d - a) > 0


def test_save_and_read_round_trip(box, tmp_path: Path) -> None:
    out = tmp_path / "box.tcm"
    box.save(out)
    again = tetcast.read(out)
    assert np.array_equal(again.points, box.points) and np.array_equal(again.tets, box.tets)
    assert again.info()["file"] == str(out)
    if TETCAST.exists():  # and the CLI reads what the package wrote
        cli = subprocess.run([str(TETCAST), "info", str(out), "--json"], capture_output=True, text=True, check=True)
        assert json.loads(cli.stdout)["tets"] == len(box.tets)


def test_render_returns_image_stats_and_memory(box) -> None:
    frame = tetcast.render(box, algorithm="evfray", size=32, threads=1)
    img = frame.image
    assert img.shape == (32, 32, 4) and img.dtype == np.float32 and not img.flags.writeable
    assert 0 < img[..., 3].max() <= 1 and img[..., :3].min() >= 0
    assert frame.stats["rays"] > 0 and frame.stats["face_crossings"] > 0
    assert frame.memory["bytes_total"] > 0 and frame.memory["estimate_bytes"] > 0
    assert frame.times["frame"] >= 0
    assert frame.metrics["algorithm"] == "evfray" and frame.metrics["image"] == {"width": 32, "height": 32}


def test_threads_reach_the_renderer(box) -> None:
    one = tetcast.render(box, algorithm="bunyk", size=32, threads=1)
    two = tetcast.render(box, algorithm="bunyk", size=32, threads=2)
    assert one.metrics["scene"]["threads"] == 1 and two.metrics["scene"]["threads"] == 2
    assert np.array_equal(one.image, two.image)  # bunyk splits by rows: the same image


def test_scene_as_dict_name_and_settings(box) -> None:
    by_dict = tetcast.render(box, "evfray", scene={"extends": "default", "camera": {"azimuth": 75}}, size=24)
    by_setting = tetcast.render(box, "evfray", scene="default", size=24, settings={"camera.azimuth": 75})
    default = tetcast.render(box, "evfray", scene="default", size=24)
    assert np.array_equal(by_dict.image, by_setting.image)
    assert not np.array_equal(by_dict.image, default.image)


def test_algorithms_lists_the_cli_renderers() -> None:
    names = [a["name"] for a in tetcast.algorithms()]
    assert {"evfray", "bunyk", "zsweep", "reference"} <= set(names)
    if TETCAST.exists():
        cli = subprocess.run([str(TETCAST), "algorithms"], capture_output=True, text=True, check=True).stdout
        assert names == [line.split()[0] for line in cli.splitlines()]


def test_the_gil_is_released_while_a_frame_renders(box) -> None:
    """Another Python thread counts while render() is in C++. With a switch interval longer than the
    test, the main thread keeps the GIL until it blocks: the counter runs during the call only if
    the call lets go of the GIL."""
    ticks, done, started = [0], threading.Event(), threading.Event()

    def count() -> None:
        started.set()
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.0002)

    old = sys.getswitchinterval()
    t = threading.Thread(target=count)
    t.start()
    started.wait()
    try:
        sys.setswitchinterval(100.0)
        before = ticks[0]
        tetcast.render(box, "reference", size=64)
        during = ticks[0] - before
    finally:
        sys.setswitchinterval(old)
        done.set()
        t.join()
    assert during > 0, "no other Python thread ran while the frame rendered"


# --- bad input -------------------------------------------------------------------------------------

POINTS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
TET = np.array([[0, 1, 2, 3]])
S = np.arange(4, dtype=np.float64)


@pytest.mark.parametrize(
    "points, cells, scalars, message",
    [
        (POINTS.astype(np.complex128), TET, S, r"points has dtype complex128; expected float64 or float32"),
        (POINTS, TET.astype(np.float64), S, r"tets has dtype float64; expected an integer dtype"),
        (POINTS, TET, S.astype(bool), r"point_scalars has dtype bool; expected float64"),
        (POINTS[:, :2], TET, S, r"points has shape \(4, 2\); expected \(N, 3\)"),
        (POINTS, TET, S[:3], r"point_scalars has 3 values but points has 4 rows"),
        (POINTS, np.array([[0, 1, 2]]), S, r"cells has shape \(1, 3\); expected \(M, 4\) tetrahedra or \(M, 8\)"),
        (POINTS, np.array([[0, 1, 2, 4]]), S, r"tets\[0, 3\] = 4 is not a vertex index: points has 4 rows"),
        (POINTS, np.array([[0, -1, 2, 3]]), S, r"tets\[0, 1\] = -1 is not a vertex index"),
        (np.asfortranarray(np.tile(POINTS, (1, 1))), TET, S, r"points is not C-contiguous"),
        (POINTS, TET, np.arange(8, dtype=np.float64)[::2], r"point_scalars is not C-contiguous"),
        (POINTS, np.array([[0, 1, 2, 3, 0, 0], [0, 1, 2, 3, 0, 0]])[:, :4], S, r"tets is not C-contiguous"),
        (POINTS, "tets", S, r"cells must be an \(M, 4\) or \(M, 8\) array"),
        (POINTS, TET, np.array([object()] * 4), r"point_scalars has dtype object"),
    ],
)
def test_bad_arrays_are_value_errors(points, cells, scalars, message) -> None:
    with pytest.raises(ValueError, match=message):
        tetcast.Mesh.from_arrays(points, cells, scalars)


def test_nan_coordinates_and_empty_meshes_are_tetcast_errors() -> None:
    nan = POINTS.copy()
    nan[2, 1] = np.nan
    with pytest.raises(tetcast.TetcastError, match=r"arrays: .*vertex 2"):
        tetcast.Mesh.from_arrays(nan, TET, S)
    with pytest.raises(tetcast.TetcastError, match=r"has no tetrahedra and no hexahedra \(4 vertices\)"):
        tetcast.Mesh.from_arrays(POINTS, np.zeros((0, 4), dtype=np.int64), S)
    with pytest.raises(tetcast.TetcastError, match=r"has no tetrahedra and no hexahedra \(0 vertices\)"):
        tetcast.Mesh.from_arrays(np.zeros((0, 3)), np.zeros((0, 4), dtype=np.int64), np.zeros(0))


def test_bad_scenes_and_renderers(box) -> None:
    with pytest.raises(tetcast.TetcastError, match=r"scene dict: .*colour"):
        tetcast.render(box, "evfray", scene={"colour": "red"}, size=8)
    with pytest.raises(tetcast.TetcastError, match=r"nope: unknown algorithm; known: "):
        tetcast.render(box, "nope", size=8)
    with pytest.raises(tetcast.TetcastError, match=r"scene not found"):
        tetcast.render(box, "evfray", scene="no-such-scene", size=8)
    with pytest.raises(ValueError, match=r"size must be a positive integer"):
        tetcast.render(box, "evfray", size=0)
    with pytest.raises(tetcast.RefusedError, match=r"evfray"):
        tetcast.render(box, "evfray", size=64, memory_limit="1K")
    with pytest.raises(TypeError, match=r"tetcast.Mesh"):
        tetcast.render(np.zeros(3), "evfray")


def test_messages_are_the_clis(box, tmp_path: Path) -> None:
    """The same bad scene key gives the CLI's message after its `tetcast: error: ` prefix."""
    if not TETCAST.exists():
        pytest.skip(f"{TETCAST} not built")
    scene = tmp_path / "bad.yaml"
    scene.write_text("colour: red\n")
    cli = subprocess.run([str(TETCAST), "render", "--mesh", "synth:box", "--algorithm", "evfray", "--scene",
                          str(scene), "--size", "8"], capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(tetcast.TetcastError) as e:
        tetcast.render(box, "evfray", scene=scene, size=8)
    assert cli.stderr.strip() == f"tetcast: error: {e.value}"


def test_bad_files(tmp_path: Path) -> None:
    with pytest.raises(tetcast.TetcastError, match=r"nothing.vtu: no such file"):
        tetcast.read(tmp_path / "nothing.vtu")
    junk = tmp_path / "junk.vtu"
    junk.write_text("not xml")
    with pytest.raises(tetcast.TetcastError, match=r"junk.vtu: meshio cannot read it"):
        tetcast.read(junk)
    bad = tmp_path / "bad.tcm"
    bad.write_bytes(b"\0" * 40)
    with pytest.raises(tetcast.TetcastError, match=r"bad.tcm"):
        tetcast.read(bad)


def test_python_m_tetcast_needs_a_command() -> None:
    r = subprocess.run([sys.executable, "-m", "tetcast"], capture_output=True, text=True)
    assert r.returncode == 2 and "usage: python -m tetcast import" in r.stderr
