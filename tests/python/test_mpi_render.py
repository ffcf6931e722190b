"""`tetcast-mpi render` (docs/cluster.md): a frame of the VF family divided between MPI processes
gives the one-process image of `tetcast render` bit for bit, for every division (groups of visible
faces, image tiles), balance (static, dynamic), renderer (vfray, evfray, evfray-fast) and 1 to 4
processes, oversubscribed on this machine's cores; its metrics account for every process; and a
failing process ends the frame on all of them with no image.

Skipped where tetcast-mpi or mpirun is missing (a machine without Open MPI), unless
TETCAST_REQUIRE_MPI=1, TETCAST_REQUIRE_DATA=1 (as .ci/run sets) or CI is set, which make that a
failure: CI installs Open MPI (scripts/debian-packages.txt)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

BIN = Path(os.environ.get("TETCAST_BIN_DIR", Path(__file__).resolve().parents[2] / "build" / "bin"))
TETCAST = BIN / "tetcast"
TETCAST_MPI = BIN / "tetcast-mpi"
MPIRUN = shutil.which("mpirun")
REQUIRED = ("1" in (os.environ.get("TETCAST_REQUIRE_MPI"), os.environ.get("TETCAST_REQUIRE_DATA"))
            or bool(os.environ.get("CI")))

if not (TETCAST_MPI.exists() and TETCAST.exists() and MPIRUN):
    missing = [str(p) for p in (TETCAST, TETCAST_MPI) if not p.exists()] + ([] if MPIRUN else ["mpirun"])
    if REQUIRED:
        raise RuntimeError("tetcast-mpi tests are required here (CI or TETCAST_REQUIRE_MPI=1) but "
                           + ", ".join(missing) + " is missing")
    pytest.skip("no " + ", ".join(missing) + " (Open MPI: libopenmpi-dev openmpi-bin)", allow_module_level=True)

RENDERERS = ["vfray", "evfray", "evfray-fast"]
DIVISIONS = [("visible-faces", "static"), ("visible-faces", "dynamic"), ("image-tiles", "static"),
             ("image-tiles", "dynamic")]
# The cavity: every ray through its middle leaves the mesh and enters again, so a pixel's runs
# come from two visible faces, often made by two processes and composited by a third.
MESH = "synth:cavity"
SIZE = 72
TILE = 16  # 25 tiles at 72 pixels: enough items for 4 processes, and pixel owners all differ


def mpirun(np: int, *args: str, env: dict[str, str] | None = None, timeout: float = 120):
    # As root Open MPI wants --allow-run-as-root; more processes than cores want --oversubscribe.
    # Shared memory is the only transport needed on one node, and starts faster than probing the rest.
    cmd = [MPIRUN, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "--mca", "btl", "self,vader",
           "--mca", "pml", "ob1", "-np", str(np), str(TETCAST_MPI), "render", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, **(env or {})})


def scene_args(mode: str, balance: str) -> list[str]:
    return ["--mesh", MESH, "--size", str(SIZE), "--quiet", "--set", f"work_split.mode={mode}",
            "--set", f"work_split.balance={balance}", "--set", f"work_split.tile_size={TILE}"]


@pytest.fixture(scope="module")
def one_process(tmp_path_factory) -> dict[tuple[str, str], bytes]:
    """tetcast render's image (the .npy's bytes) for each renderer and division mode."""
    out = tmp_path_factory.mktemp("one")
    images = {}
    for algorithm in RENDERERS:
        for mode in ("visible-faces", "image-tiles"):
            npy = out / f"{algorithm}-{mode}.npy"
            r = subprocess.run([str(TETCAST), "render", "--algorithm", algorithm, *scene_args(mode, "dynamic"),
                                "--npy", str(npy)], capture_output=True, text=True, timeout=120)
            assert r.returncode == 0, r.stderr
            images[(algorithm, mode)] = npy.read_bytes()
    return images


@pytest.mark.parametrize("processes", [1, 2, 3, 4])
@pytest.mark.parametrize("mode,balance", DIVISIONS)
@pytest.mark.parametrize("algorithm", RENDERERS)
def test_divided_frame_is_the_one_process_image(one_process, tmp_path, algorithm, mode, balance, processes):
    npy, metrics = tmp_path / "image.npy", tmp_path / "metrics.json"
    r = mpirun(processes, "--algorithm", algorithm, *scene_args(mode, balance), "--npy", str(npy),
               "--metrics", str(metrics))
    assert r.returncode == 0, r.stderr
    assert npy.read_bytes() == one_process[(algorithm, mode)], "the divided frame's image differs"

    m = json.loads(metrics.read_text())
    d = m["distributed"]
    assert (m["program"], d["processes"], d["mode"], d["balance"]) == ("tetcast-mpi", processes, mode, balance)
    ranks = d["ranks"]
    assert [x["rank"] for x in ranks] == list(range(processes))
    # Every item rendered once, by one process, each process's in increasing order.
    items = sorted(i for x in ranks for i in x["item_ids"])
    assert items == list(range(len(items))) and len(items) >= processes
    for x in ranks:
        assert x["item_ids"] == sorted(x["item_ids"]) and len(x["item_seconds"]) == x["items"] == len(x["item_ids"])
        assert x["busy_s"] >= x["items_s"] >= 0 and x["idle_s"] >= 0 and x["peak_rss_bytes"] > 0
    if balance == "static":
        assert all(x["item_ids"] == items[x["rank"]::processes] for x in ranks)
    assert d["load_imbalance"] >= 1.0
    assert d["load_imbalance"] == pytest.approx(d["busy_s_max"] / d["busy_s_mean"])
    if processes > 1:
        assert d["bytes_sent_total"] > 0
    else:
        assert d["bytes_sent_total"] == 0
    if mode == "visible-faces":
        # Every run made reached its owner, and the ones owned elsewhere were counted as sent.
        assert sum(x["runs_made"] for x in ranks) == sum(x["runs_received"] for x in ranks) > 0
        assert sum(x["runs_sent"] for x in ranks) <= sum(x["runs_made"] for x in ranks)
        assert (sum(x["runs_sent"] for x in ranks) > 0) == (processes > 1)
    assert m["counts"]["face_crossings"] > 0 and m["time_s"]["frame"] > 0


def test_png_and_metrics_are_written_by_rank_0_only(tmp_path):
    png, metrics = tmp_path / "image.png", tmp_path / "metrics.json"
    r = mpirun(3, "--algorithm", "evfray", *scene_args("visible-faces", "dynamic"), "--image", str(png),
               "--metrics", str(metrics))
    assert r.returncode == 0, r.stderr
    one = tmp_path / "one.png"
    r1 = subprocess.run([str(TETCAST), "render", "--algorithm", "evfray", *scene_args("visible-faces", "dynamic"),
                         "--image", str(one)], capture_output=True, text=True, timeout=120)
    assert r1.returncode == 0, r1.stderr
    assert png.read_bytes() == one.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["image.png", "metrics.json", "one.png"]


@pytest.mark.parametrize("fault", ["1", "1:kill"])
def test_a_failing_process_ends_the_frame_with_no_image(tmp_path, fault):
    npy, metrics = tmp_path / "image.npy", tmp_path / "metrics.json"
    # Static balance: rank 1 surely gets an item (with dynamic balance the others may take them all).
    r = mpirun(3, "--algorithm", "vfray", *scene_args("visible-faces", "static"), "--npy", str(npy),
               "--metrics", str(metrics), env={"TETCAST_MPI_FAIL_RANK": fault})
    assert r.returncode != 0
    assert not npy.exists() and not metrics.exists() and list(tmp_path.iterdir()) == []
    if fault == "1":
        assert "rank 1 of 3" in r.stderr and "fault injected" in r.stderr
        assert "1 of 3 processes failed (rank 1); no image written" in r.stderr


def test_more_processes_than_work_items_is_refused(tmp_path):
    # 16 x 16 pixels in tiles of 16: one tile, so a second process would have nothing to do.
    npy = tmp_path / "image.npy"
    r = mpirun(2, "--algorithm", "evfray-fast", "--mesh", MESH, "--size", "16", "--set", "work_split.mode=image-tiles",
               "--set", "work_split.tile_size=16", "--npy", str(npy))
    assert r.returncode == 3, r.stderr
    assert "2 processes, but the frame has only 1 work items (image tiles): use at most 1 processes" in r.stderr
    assert r.stderr.count("refused:") == 1, "a refusal every process shares is printed once"
    assert not npy.exists()


@pytest.mark.parametrize("args,code,message", [
    (["--algorithm", "bunyk"], 3, "tetcast-mpi divides the frames of vfray, evfray and evfray-fast only"),
    (["--algorithm", "vfray", "--threads", "2"], 3, "tetcast-mpi runs one thread per process"),
    # mesh-parts renders a partition directory (tests/python/test_mpi_mesh_parts.py), not a mesh.
    (["--algorithm", "vfray", "--set", "work_split.mode=mesh-parts"], 2, "no partition manifest here"),
    (["--algorithm", "vfray", "--set", "work_split.balance=greedy"], 2, "work_split.balance"),
])
def test_bad_requests_are_refused_before_the_frame(tmp_path, args, code, message):
    npy = tmp_path / "image.npy"
    r = mpirun(2, "--mesh", MESH, "--size", "32", *args, "--npy", str(npy))
    assert r.returncode == code, r.stderr
    assert message in r.stderr
    assert not npy.exists()


def test_a_mesh_that_fails_to_load_is_named(tmp_path):
    bad = tmp_path / "broken.tcm"
    bad.write_bytes(b"not a mesh")
    r = mpirun(2, "--algorithm", "vfray", "--mesh", str(bad), "--size", "32")
    assert r.returncode == 2, r.stderr
    assert str(bad) in r.stderr and "could not load it" in r.stderr
