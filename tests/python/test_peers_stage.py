"""The peers stage's rounds and table (analysis/peers/rounds.py, table.py): who takes part, the ratio
arithmetic (per-round ratios, then median and range; CPU against CPU for the authors' code on one
thread), the image agreement, and a peer that is absent or fails leaving a marked row, not a crash."""

from __future__ import annotations

import json
import stat
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.peers import process, rounds, settings, table
from analysis.provenance import Provenance

PROV = Provenance("c0ffee", "false", "test", "n/a", "gcc", "cpu", "2026-01-01T00:00:00Z")


def test_ratio_basis_compares_like_with_like():
    assert table.ratio_basis("authors", 1) == "cpu"
    assert table.frame_key("cpu", "tetcast") == "frame_cpu_s"
    assert table.ratio_basis("authors", 2) == "peer cpu / wall"
    assert table.frame_key("peer cpu / wall", "peer") == "frame_cpu_s"
    assert table.frame_key("peer cpu / wall", "tetcast") == "frame_wall_s"
    assert table.ratio_basis("vtk-bunyk-preint", 1) == "wall"


def test_per_round_ratios_pair_rounds_and_skip_the_ones_missing_on_a_side():
    peer = [{"round": 0, "t": 1.0}, {"round": 1, "t": 3.0}, {"round": 2, "t": 2.0}]
    ours = [{"round": 0, "t": 0.5}, {"round": 2, "t": 0.25}]
    assert table.per_round_ratios(peer, ours, "t", "t") == [2.0, 8.0]


def test_agreement_counts_pixels_within_two_levels_and_lit_by_one_only():
    a = np.zeros((2, 2, 3), dtype=np.uint8)
    b = a.copy()
    a[0, 0] = (10, 10, 10)  # lit by the peer only, off by 10
    b[1, 1] = (2, 0, 0)  # lit by tetcast only, within 2
    g = table.agreement(a, b)
    assert g["share_within_2"] == 0.75
    assert g["lit_peer_only"] == 1 and g["lit_tetcast_only"] == 1
    assert g["rmse"] == pytest.approx(np.sqrt((3 * 100 + 4) / 12) / 255)
    assert table.off_by_more(a, b) == 1 and table.off_by_more(a, None) is None


def write_record(tmp_path: Path, absent=None, failed=None) -> str:
    img = np.zeros((4, 4, 3), dtype=np.uint8)
    img[1:3, 1:3] = 200
    other = img.copy()
    other[1, 1] = 0  # the peer lost one pixel
    images = {}
    for name, im in (("authors", other), ("evfray", img), ("evfray-fast", img)):
        images[name] = str(tmp_path / f"{name}.png")
        rounds.write_png(images[name], im)
    ref = tmp_path / "ref.png"
    rounds.write_png(ref, img)
    runs = {
        "authors": [{"round": r, "frame_cpu_s": t} for r, t in enumerate([1.0, 1.2, 0.9])],
        "evfray": [{"round": r, "frame_cpu_s": t, "frame_wall_s": t, "rays": 4, "tet_steps": 40}
                   for r, t in enumerate([0.5, 0.4, 0.9])],
        "evfray-fast": [{"round": r, "frame_cpu_s": 0.1, "frame_wall_s": 0.1} for r in range(3)],
    }
    rec = {"dataset": "blunt", "size": 4, "threads": 1, "rounds": 3,
           "participants": [{"name": "authors", "kind": "peer"}, {"name": "evfray", "kind": "tetcast"},
                            {"name": "evfray-fast", "kind": "tetcast"}],
           "runs": runs, "absent": absent or {}, "failed": failed or {}, "images": images,
           "authors_commit": "3c2821023fda", "authors_edits": "e"}
    path = tmp_path / "blunt-4-t1.json"
    path.write_text(json.dumps(rec))
    return str(path), str(ref)


def build(tmp_path: Path, **kw) -> pd.DataFrame:
    rec, ref = write_record(tmp_path, **kw)
    return table.build_table([rec], {("blunt", 4): ref}, lambda sha: PROV, lambda d: "beef")


def test_table_rows_ratios_and_images(tmp_path):
    df = build(tmp_path, absent={"vtk-bunyk-preint": "vtk is not installed: run `make peers`"})
    ev = df[(df.peer == "authors") & (df.renderer == "evfray")].iloc[0]
    # Per round 2.0, 3.0, 1.0: the median of the ratios, not the ratio of the medians (1.0 / 0.5).
    assert ev.ratio_median == pytest.approx(2.0) and ev.ratio_min == pytest.approx(1.0)
    assert ev.ratio_max == pytest.approx(3.0) and ev.rounds == 3
    assert ev.peer_frame_s == pytest.approx(1.0) and ev.frame_s == pytest.approx(0.5)
    assert ev.ratio_basis == "cpu" and ev.status == "measured"
    assert ev.share_within_2 == pytest.approx(15 / 16) and ev.lit_tetcast_only == 1
    assert ev.peer_off_reference == 1 and ev.off_reference == 0  # the peer is the one that is wrong
    assert ev.tet_steps == 40 and ev.git_commit == "c0ffee"
    # An absent peer leaves marked rows with its reason, one per renderer, no numbers.
    vt = df[df.peer == "vtk-bunyk-preint"]
    assert len(vt) == 2 and set(vt.status) == {"vtk is not installed: run `make peers`"}
    assert vt.ratio_median.isna().all()


def test_a_failed_participant_is_marked(tmp_path):
    df = build(tmp_path, failed={"evfray-fast": "round 2: tetcast render evfray-fast exited 3"})
    r = df[(df.peer == "authors") & (df.renderer == "evfray-fast")].iloc[0]
    assert "evfray-fast: round 2" in r.status


def test_figure_and_files_are_written(tmp_path):
    df = build(tmp_path)
    table.write(df, str(tmp_path / "peers"))
    table.figure(df, str(tmp_path / "fig"))
    assert (tmp_path / "peers.md").read_text().count("\n") > 3
    assert (tmp_path / "fig.png").stat().st_size > 0
    table.figure(pd.DataFrame(), str(tmp_path / "empty"))  # a run without peers still draws its gap
    assert (tmp_path / "empty.pdf").exists()


def test_participants_skip_the_authors_with_the_build_jobs_reason(tmp_path):
    status = tmp_path / "authors-64.json"
    status.write_text(json.dumps({"status": "unavailable", "reason": "no source given"}))
    p = settings.parse({"datasets": ["blunt"], "sizes": [64], "renderers": ["evfray"],
                        "vtk": {"mappers": ["bunyk-linear", "zsweep"], "threads": {"zsweep": [1]}}})
    j = rounds.JobInputs("blunt", 64, 2, "tetcast", "m.tcm", str(status), str(tmp_path), "m.vtk")
    who, absent = rounds.participants(p, j)
    assert absent["authors"] == "no source given"
    assert [x.name for x in who] == ["vtk-bunyk-linear", "evfray"]  # VTK's ZSweep runs on one thread only
    one = settings.parse({"datasets": ["blunt", "post"], "sizes": [64], "renderers": ["evfray"],
                          "vtk": {"mappers": ["zsweep"], "frames": 3, "frames_per_mapper": {"zsweep": 1},
                                  "datasets": {"zsweep": ["post"]}}})
    assert one.vtk_mappers_for("blunt", 64, 1) == () and one.vtk_mappers_for("post", 64, 1) == ("zsweep",)
    assert one.vtk_frames("zsweep") == 1 and one.vtk_frames("bunyk-linear") == 3


def test_run_job_goes_on_when_a_participant_fails_and_writes_images(tmp_path, monkeypatch):
    """A stand-in for tetcast that fails for one renderer: the other is measured in every round."""
    exe = tmp_path / "tetcast"
    exe.write_text(f"#!{sys.executable}\n" + textwrap.dedent("""\
        import json, sys
        a = sys.argv
        algo = a[a.index("--algorithm") + 1]
        if algo == "bad":
            sys.exit("bad: refused")
        from PIL import Image
        Image.new("RGB", (4, 4), (9, 9, 9)).save(a[a.index("--image") + 1])
        json.dump({"time_s": {"frame": 0.5, "frame_cpu": 0.4}, "counts": {"rays": 16, "face_crossings": 99}},
                  open(a[a.index("--metrics") + 1], "w"))
        """))
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    status = tmp_path / "authors.json"
    status.write_text(json.dumps({"status": "unavailable", "reason": "no source"}))
    p = settings.parse({"datasets": ["m"], "sizes": [4], "renderers": ["good", "bad"], "rounds": 3,
                        "vtk": {"enabled": False}})
    j = rounds.JobInputs("m", 4, 1, str(exe), "m.tcm", str(status), str(tmp_path), "m.vtk")
    out = tmp_path / "t" / "m-4-t1.json"
    rounds.run_job(p, j, str(out), str(tmp_path / "log"), progress=lambda m: None)
    rec = json.loads(out.read_text())
    assert [r["round"] for r in rec["runs"]["good"]] == [0, 1, 2]
    assert rec["runs"]["good"][0]["tet_steps"] == 99
    assert "bad" not in rec["runs"] and "exited 1" in rec["failed"]["bad"]
    assert Path(rec["images"]["good"]).exists() and "bad" not in rec["images"]
    assert not list(out.parent.glob(".*partial*"))


def test_run_measured_kills_a_hung_process_group(tmp_path):
    m = process.run_measured(["sh", "-c", "sleep 30 & sleep 30"], cwd=None, time_limit_s=0.5)
    assert m.timed_out and m.wall_s < 10
    assert m.failure("x", 0.5) == "x exceeded its time limit of 0 s and was killed"
    ok = process.run_measured(["sh", "-c", "echo hi; exit 2"], cwd=None, time_limit_s=10)
    assert ok.output == "hi\n" and ok.returncode == 2 and not ok.timed_out
    assert ok.failure("x", 10) == "x exited 2"


TETCAST = Path(__file__).resolve().parents[2] / "build" / "bin" / "tetcast"


def test_the_vtk_file_tetcast_writes_is_what_vtks_reader_reads(tmp_path):
    """VTK's peers render tetcast's meshes through this file: VTK must read the same points, tets
    and scalars (tetcast's own reader reads it back bit for bit: cpp/tests/io_test.cpp)."""
    vtk = pytest.importorskip("vtk")
    if not TETCAST.exists():
        pytest.skip("build/bin/tetcast is not built (make build)")
    import subprocess

    off, vtk_file = tmp_path / "d.off", tmp_path / "d.vtk"
    subprocess.run([str(TETCAST), "mesh", "synth", "delaunay", "-o", str(off)], check=True, capture_output=True)
    subprocess.run([str(TETCAST), "mesh", "convert", str(off), "-o", str(vtk_file)], check=True, capture_output=True)
    from analysis.peers import authors_inputs
    from vtk.util.numpy_support import vtk_to_numpy

    verts, tets = authors_inputs.read_off(off)
    reader = vtk.vtkUnstructuredGridReader()
    reader.SetFileName(str(vtk_file))
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfPoints() == len(verts) and grid.GetNumberOfCells() == len(tets)
    assert np.array_equal(vtk_to_numpy(grid.GetPoints().GetData()), verts[:, :3])
    assert np.array_equal(vtk_to_numpy(grid.GetPointData().GetScalars()), verts[:, 3])
    cells = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    assert np.array_equal(cells, tets)
    assert set(vtk_to_numpy(grid.GetCellTypes()).tolist()) == {vtk.VTK_TETRA}


def test_build_job_skips_an_absent_source_but_refuses_a_wrong_one(tmp_path, monkeypatch):
    from analysis.peers import authors

    monkeypatch.delenv(authors.SOURCE_ENV, raising=False)

    def no_network(dest):
        raise authors.PeerUnavailable("no authors' source given and cloning failed (no network)")

    monkeypatch.setattr(authors, "clone_public", no_network)
    out = tmp_path / "authors-64.json"
    rounds.build_authors(settings.parse({}), 64, str(tmp_path / "b"), str(tmp_path / "s"), str(out), str(tmp_path / "log"))
    st = json.loads(out.read_text())
    assert st["status"] == "unavailable" and "no network" in st["reason"]
    # Strict: the absent peer is an error.
    with pytest.raises(authors.PeerUnavailable):
        rounds.build_authors(settings.parse({"strict": True}), 64, str(tmp_path / "b"), str(tmp_path / "s"),
                             str(tmp_path / "strict.json"), str(tmp_path / "log"))
    assert not (tmp_path / "strict.json").exists()
    # A source that was given but is wrong is an error even when not strict, and writes nothing.
    wrong = settings.parse({"authors": {"source": str(tmp_path / "typo")}})
    with pytest.raises(authors.PeerSourceError, match="typo does not exist"):
        rounds.build_authors(wrong, 64, str(tmp_path / "b"), str(tmp_path / "s"), str(tmp_path / "w.json"),
                             str(tmp_path / "log"))
    assert not (tmp_path / "w.json").exists()


def test_a_tetcast_variant_runs_its_renderer_with_the_variants_overrides(monkeypatch, tmp_path):
    """evfray-fast@scalar is evfray-fast with simd off; a plain name adds nothing."""
    seen: list[list[str]] = []

    class Stop(Exception):
        pass

    def fake_run(cmd, **_):
        seen.append(cmd)
        raise Stop

    monkeypatch.setattr(rounds, "run_measured", fake_run)
    for name in ("evfray-fast@scalar", "evfray-fast"):
        with pytest.raises(Stop):
            rounds.TetcastParticipant(name, "tetcast", "m.tcm", "peer-vfray", 64, 1, 10).run_once(tmp_path, str(tmp_path / "log"))
    scalar, lanes = seen
    assert scalar[scalar.index("--algorithm") + 1] == "evfray-fast" and scalar[-2:] == ["--set", "simd=off"]
    assert lanes[lanes.index("--algorithm") + 1] == "evfray-fast" and "--set" not in lanes
