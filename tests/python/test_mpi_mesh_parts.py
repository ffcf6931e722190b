"""tetcast-mpi's object-space division (docs/cluster.md, work_split.mode: mesh-parts): `tetcast mesh
partition` divides a mesh with METIS, each process loads and renders its own part only, and the
runs of all parts composited by depth give the one-process image of `tetcast render` within float
rounding, for vfray, evfray and evfray-fast on 1 to 4 processes (oversubscribed on this machine's
cores), on meshes with a cavity and non-convex parts, and on the small SPX where the data
directory has it.

The tolerance: a ray that crosses an interface is one run in one process but two in the divided
frame (one per part), joined by the compositor's `over` in float instead of being accumulated
along the walk, and the part behind starts its run from the interface face's own interpolation.
Both are float roundings: measured here, at most 5.4e-7 in a channel (values below 1; a few units
in the last place), on up to a quarter of the covered pixels; TOLERANCE leaves a margin over that. Early ray termination is switched off for this comparison
(termination_opacity: 1): with it the part behind cannot know how opaque the front already is and
integrates past the point where one process stops, which changes a pixel by at most
1 - termination_opacity (checked separately, with the default 0.998).

Skipped as tests/python/test_mpi_render.py is, where tetcast-mpi, mpirun or METIS is missing."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from test_mpi_render import MPIRUN, REQUIRED, TETCAST, TETCAST_MPI  # noqa: F401  (skips the module without MPI)

RENDERERS = ["vfray", "evfray", "evfray-fast"]
# Float rounding of joining runs in the compositor instead of along the walk (see above).
TOLERANCE = 2e-6
SIZE = 64
DATA = Path(os.environ.get("TETCAST_DATA_DIR", Path(__file__).resolve().parents[3] / "shared" / "datasets"))
SPX = DATA / "spx" / "spx.vtk"
# A cavity (rays leave and re-enter) and a C-shape (non-convex parts, rays cross it twice); METIS
# cuts both into parts that are non-convex themselves.
MESHES = ["synth:cavity", "synth:cshape"]
NO_TERMINATION = ["--set", "termination_opacity=1"]


def mpirun(np_: int, *args: str, env: dict[str, str] | None = None, timeout: float = 120):
    cmd = [MPIRUN, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "--mca", "btl", "self,vader",
           "--mca", "pml", "ob1", "-np", str(np_), str(TETCAST_MPI), "render", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env={**os.environ, **(env or {})})


def partition(mesh: str, parts: int, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(TETCAST), "mesh", "partition", mesh, "--parts", str(parts), "-o", str(out)],
                          capture_output=True, text=True, timeout=60)


probe = subprocess.run([str(TETCAST), "mesh", "partition", "synth:onetet", "--parts", "1", "-o", "/nonexistent/x"],
                       capture_output=True, text=True, timeout=60)
if "no METIS" in probe.stderr:
    if REQUIRED:
        raise RuntimeError("mesh-parts tests are required here but tetcast was built without METIS")
    pytest.skip("tetcast built without METIS (Debian: libmetis-dev)", allow_module_level=True)


def load_npy(path: Path) -> np.ndarray:
    return np.load(path).astype(np.float64)


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    """Per mesh: its one-process images (with and without early termination) and its partitions."""
    root = tmp_path_factory.mktemp("parts")
    meshes = MESHES + ([str(SPX)] if SPX.exists() else [])
    if not SPX.exists() and REQUIRED:
        raise RuntimeError(f"{SPX} is missing (TETCAST_REQUIRE_DATA or CI is set)")
    out = {}
    for i, mesh in enumerate(meshes):
        one = {}
        for algorithm in RENDERERS:
            # With early termination only for the cavity (its own test).
            for termination, extra in (("off", NO_TERMINATION), ("default", []))[: 2 if i == 0 else 1]:
                npy = root / f"{i}-{algorithm}-{termination}.npy"
                r = subprocess.run([str(TETCAST), "render", "--mesh", mesh, "--algorithm", algorithm, "--size",
                                    str(SIZE), "--quiet", *extra, "--npy", str(npy)],
                                   capture_output=True, text=True, timeout=120)
                assert r.returncode == 0, r.stderr
                one[(algorithm, termination)] = load_npy(npy)
        dirs = {}
        for parts in (1, 2, 3, 4):
            d = root / f"{i}-parts{parts}"
            r = partition(mesh, parts, d)
            assert r.returncode == 0, r.stderr
            dirs[parts] = d
        out[mesh] = (one, dirs)
    return out


def render_parts(directory: Path, parts: int, algorithm: str, out: Path, *extra: str):
    npy, metrics = out / "image.npy", out / "metrics.json"
    r = mpirun(parts, "--mesh", str(directory), "--algorithm", algorithm, "--size", str(SIZE), "--quiet",
               "--set", "work_split.mode=mesh-parts", *extra, "--npy", str(npy), "--metrics", str(metrics))
    return r, npy, metrics


def mesh_ids():
    return MESHES + ["spx"]


@pytest.mark.parametrize("mesh", mesh_ids())
@pytest.mark.parametrize("algorithm", RENDERERS)
def test_parts_composite_to_the_one_process_image(cases, tmp_path, mesh, algorithm):
    if mesh == "spx":
        if not SPX.exists():
            pytest.skip(f"no {SPX}")
        mesh = str(SPX)
    one, dirs = cases[mesh]
    for parts in (1, 2, 3, 4):
        out = tmp_path / str(parts)
        out.mkdir()
        r, npy, metrics = render_parts(dirs[parts], parts, algorithm, out, *NO_TERMINATION)
        assert r.returncode == 0, r.stderr
        image, expected = load_npy(npy), one[(algorithm, "off")]
        diff = np.abs(image - expected)
        beyond = int((diff.max(axis=2) > 0).sum())
        # What the comparison found, for docs/cluster.md's account (pytest -s shows it).
        print(f"{mesh} {algorithm} P={parts}: {beyond} of {SIZE * SIZE} pixels not bit-identical, "
              f"max |difference| {diff.max():.3g}")
        assert diff.max() <= TOLERANCE, f"P={parts}: max difference {diff.max()} over {TOLERANCE}"
        if parts == 1:
            assert beyond == 0, "one part is the whole mesh: the image must be bit-identical"

        m = json.loads(metrics.read_text())
        d = m["distributed"]
        assert (d["processes"], d["mode"], d["balance"]) == (parts, "mesh-parts", "none")
        assert m["mesh"]["tets"] == d["partition"]["tets"]
        assert d["partition"]["tets"] == sum(json.loads((dirs[parts] / "manifest.json").read_text())["parts"][k]["tets"]
                                             for k in range(parts))
        ranks = d["ranks"]
        assert all(x["mesh_bytes"] > 0 for x in ranks)
        assert d["mesh_bytes_max"] == max(x["mesh_bytes"] for x in ranks)
        assert sum(x["runs_made"] for x in ranks) == sum(x["runs_received"] for x in ranks) > 0
        if parts > 1:
            # No process holds the whole mesh: each part is smaller than the whole.
            assert d["mesh_bytes_max"] < d["mesh_bytes_total"]


@pytest.mark.parametrize("algorithm", RENDERERS)
def test_early_termination_changes_a_pixel_by_at_most_its_threshold(cases, tmp_path, algorithm):
    one, dirs = cases["synth:cavity"]
    r, npy, _ = render_parts(dirs[3], 3, algorithm, tmp_path)
    assert r.returncode == 0, r.stderr
    diff = np.abs(load_npy(npy) - one[(algorithm, "default")])
    assert diff.max() <= (1 - 0.998) + TOLERANCE


def test_manifest_names_the_source_and_checksums_of_its_parts(cases):
    _, dirs = cases["synth:cavity"]
    m = json.loads((dirs[3] / "manifest.json").read_text())
    assert m["format"] == "tetcast-mesh-partition" and m["source"] == "synth:cavity" and len(m["source_sha256"]) == 64
    assert [p["file"] for p in m["parts"]] == ["part-0.tcpart", "part-1.tcpart", "part-2.tcpart"]
    assert sum(p["tets"] for p in m["parts"]) == m["tets"] and m["interface_faces"] > 0
    assert "METIS" in m["partitioner"]
    assert sorted(p.name for p in dirs[3].iterdir()) == ["manifest.json", "part-0.tcpart", "part-1.tcpart",
                                                           "part-2.tcpart"]
    # Deterministic: the same parts again.
    again = dirs[3].parent / "again"
    assert partition("synth:cavity", 3, again).returncode == 0
    assert json.loads((again / "manifest.json").read_text())["parts"] == m["parts"]


@pytest.mark.parametrize("args,message", [
    (["--parts", "0"], "--parts: must be at least 1, not 0"),
    (["--parts", "41"], "41 parts, but the mesh has only 40 tets"),
])
def test_bad_partition_requests_are_errors(tmp_path, args, message):
    out = tmp_path / "parts"
    r = subprocess.run([str(TETCAST), "mesh", "partition", "synth:cube", *args, "-o", str(out)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr and "synth:cube" in r.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_an_unreadable_mesh_is_named(tmp_path):
    bad = tmp_path / "broken.tcm"
    bad.write_bytes(b"not a mesh")
    r = partition(str(bad), 2, tmp_path / "parts")
    assert r.returncode == 2 and str(bad) in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.tcm"]


def test_a_part_that_does_not_match_the_manifest_is_named_with_its_rank(cases, tmp_path):
    _, dirs = cases["synth:cavity"]
    broken = tmp_path / "broken"
    subprocess.run(["cp", "-r", str(dirs[3]), str(broken)], check=True)
    (broken / "part-2.tcpart").write_bytes((broken / "part-2.tcpart").read_bytes()[:-40])
    r, npy, metrics = render_parts(broken, 3, "vfray", tmp_path)
    assert r.returncode == 2, r.stderr
    assert "rank 2 could not load its part" in r.stderr and str(broken / "part-2.tcpart") in r.stderr
    assert "does not match the manifest" in r.stderr
    assert not npy.exists() and not metrics.exists()


def test_parts_and_processes_must_agree(cases, tmp_path):
    _, dirs = cases["synth:cavity"]
    r, npy, _ = render_parts(dirs[3], 2, "vfray", tmp_path)
    assert r.returncode == 3, r.stderr
    assert "divided into 3 parts, but the job has 2 processes" in r.stderr and r.stderr.count("refused:") == 1
    assert not npy.exists()
    r = mpirun(2, "--mesh", str(dirs[2]), "--algorithm", "vfray", "--size", "32", "--npy", str(npy))
    assert r.returncode == 3 and "render it with --set work_split.mode=mesh-parts" in r.stderr
    r = subprocess.run([str(TETCAST), "render", "--mesh", "synth:cavity", "--algorithm", "vfray", "--size", "16",
                        "--set", "work_split.mode=mesh-parts", "--npy", str(npy)], capture_output=True, text=True)
    assert r.returncode == 3 and "tetcast-mpi" in r.stderr
    assert not npy.exists()


@pytest.mark.parametrize("hung", [1, 0])
def test_a_hung_process_ends_the_frame_after_the_timeout(cases, tmp_path, hung):
    _, dirs = cases["synth:cavity"]
    npy, metrics = tmp_path / "image.npy", tmp_path / "metrics.json"
    r = mpirun(3, "--mesh", str(dirs[3]), "--algorithm", "evfray", "--size", str(SIZE), "--quiet", "--set",
               "work_split.mode=mesh-parts", "--timeout", "2", "--npy", str(npy), "--metrics", str(metrics),
               env={"TETCAST_MPI_FAIL_RANK": f"{hung}:hang"}, timeout=60)
    assert r.returncode != 0
    assert f"(rank {hung}) did not finish its share of the frame within the timeout of 2 s" in r.stderr or (
        hung == 0 and "rank 0 did not finish its share of the frame within the timeout of 2 s" in r.stderr), r.stderr
    assert "no image written" in r.stderr
    assert not npy.exists() and not metrics.exists()


def test_the_timeout_ends_an_image_space_frame_too(tmp_path):
    # Static balance: rank 2 surely gets an item.
    npy = tmp_path / "image.npy"
    r = mpirun(3, "--mesh", "synth:cavity", "--algorithm", "vfray", "--size", "72", "--quiet", "--set",
               "work_split.balance=static", "--set", "work_split.tile_size=16", "--timeout", "2", "--npy", str(npy),
               env={"TETCAST_MPI_FAIL_RANK": "2:hang"}, timeout=60)
    assert r.returncode != 0
    assert "(rank 2) did not finish its share of the frame within the timeout of 2 s" in r.stderr, r.stderr
    assert not npy.exists()
