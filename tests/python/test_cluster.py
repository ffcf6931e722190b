"""The cluster table (analysis/cluster.py) from its jobs' records: medians over rounds, the speedup
and efficiency over one process of the same division, shared cores marked, failed frames and a
machine without MPI marked missing with their reason, and a frame's record taken from tetcast-mpi's
metrics."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from analysis import cluster
from analysis.provenance import Provenance

PROV = Provenance("abc", "false", "cluster", "n/a: test", "GNU 12", "cpu", "2026-01-01T00:00:00Z")


def frame(n: int, mode: str, balance: str, rep: int, seconds: float, **extra) -> dict:
    return {"processes": n, "mode": mode, "balance": balance, "repetition": rep, "frame_s": seconds,
            "load_imbalance": 1.0 + 0.1 * (n - 1), "idle_s": 0.01 * (n - 1), "bytes_sent": 1000 * (n - 1),
            "items": 40, "peak_rss_bytes_per_process": 5_000_000 + rep, "frame_bytes_per_process": 1_000_000,
            "mesh_sha256": "d" * 64, "git_commit": "feed", "git_dirty": False, **extra}


def write_job(path: Path, frames: list[dict], cores: int = 2) -> str:
    path.write_text(json.dumps({"dataset": "blunt", "size": 512, "algorithm": "evfray", "cores": cores,
                                "frames": frames}))
    return str(path)


def test_speedup_and_efficiency_are_over_one_process_of_the_same_division(tmp_path: Path) -> None:
    frames = []
    for rep, jitter in enumerate((0.0, 0.3, -0.1)):  # medians: 1.0 s on one process, 0.5 s on 2, 0.4 s on 4
        frames += [frame(1, "image-tiles", "dynamic", rep, 1.0 + jitter), frame(2, "image-tiles", "dynamic", rep, 0.5),
                   frame(4, "image-tiles", "dynamic", rep, 0.4 + jitter / 10),
                   frame(1, "visible-faces", "static", rep, 2.0), frame(2, "visible-faces", "static", rep, 1.6)]
    df = cluster.build_table([write_job(tmp_path / "j.json", frames)], lambda sha: PROV)
    row = {(r["mode"], r["balance"], r["processes"]): r for r in df.to_dict("records")}
    assert len(row) == 5
    t4 = row[("image-tiles", "dynamic", 4)]
    assert t4["frame_s"] == pytest.approx(0.4) and t4["speedup"] == pytest.approx(2.5)
    assert t4["efficiency"] == pytest.approx(2.5 / 4) and t4["cores_shared"] and t4["repetitions"] == 3
    assert t4["load_imbalance"] == pytest.approx(1.3) and t4["bytes_sent"] == 3000
    assert t4["peak_rss_bytes_per_process"] == 5_000_002  # the largest of the rounds
    assert not row[("image-tiles", "dynamic", 2)]["cores_shared"]
    # Each division against its own one-process time, not another's.
    assert row[("visible-faces", "static", 2)]["speedup"] == pytest.approx(2.0 / 1.6)
    assert row[("visible-faces", "static", 1)]["speedup"] == pytest.approx(1.0)
    assert t4["git_commit"] == "feed" and t4["git_dirty"] == "false" and t4["config"] == "cluster"
    assert df["missing_reason"].isna().all()


def test_failed_frames_and_a_machine_without_mpi_are_marked_missing(tmp_path: Path) -> None:
    frames = [frame(1, "image-tiles", "static", 0, 1.0),
              {"processes": 2, "mode": "image-tiles", "balance": "static", "repetition": 0,
               "missing_reason": "tetcast-mpi exited 3: refused"}]
    df = cluster.build_table([write_job(tmp_path / "j.json", frames)], lambda sha: PROV)
    bad = df[df.processes == 2].iloc[0]
    assert bad["missing_reason"] == "tetcast-mpi exited 3: refused"
    assert bad[["frame_s", "speedup", "efficiency", "bytes_sent"]].isna().all()

    # No mpirun: the job records every frame as missing instead of failing.
    out = tmp_path / "none.json"
    p = replace(cluster.parse_settings({"datasets": ["blunt"], "sizes": [512], "algorithms": ["evfray"]}),
                processes=(1, 2), repetitions=2)
    cluster.run_job(str(tmp_path / "no-such-tetcast-mpi"), p, "mesh.tcm", "blunt", 512, "evfray", str(out),
                    str(tmp_path / "log"))
    job = json.loads(out.read_text())
    assert len(job["frames"]) == 2 * 2 * 2 and all("missing_reason" in f for f in job["frames"])
    assert "no-such-tetcast-mpi" in job["frames"][0]["missing_reason"] or "mpirun" in job["frames"][0]["missing_reason"]


def test_a_frame_record_comes_from_the_metrics() -> None:
    metrics = {"time_s": {"frame": 0.25}, "mesh": {"sha256": "e" * 64},
               "provenance": {"git_commit": "c1", "git_dirty": True},
               "distributed": {"load_imbalance": 1.2, "idle_s_total": 0.03, "bytes_sent_total": 4096,
                               "peak_rss_bytes_max": 9_000_000,
                               "ranks": [{"frame_bytes": 10, "items": 3}, {"frame_bytes": 12, "items": 4}]}}
    r = cluster.frame_record(metrics)
    assert (r["frame_s"], r["load_imbalance"], r["bytes_sent"], r["items"]) == (0.25, 1.2, 4096, 7)
    assert r["frame_bytes_per_process"] == 12 and r["peak_rss_bytes_per_process"] == 9_000_000


def test_the_stage_is_off_without_datasets_and_its_targets_are_the_table(tmp_path: Path) -> None:
    assert cluster.targets(cluster.parse_settings(None), "results") == []
    on = cluster.parse_settings({"datasets": ["blunt"], "sizes": [512], "algorithms": ["vfray"]})
    assert cluster.targets(on, "results") == ["results/tables/cluster.csv", "results/tables/cluster.md",
                                              "results/tables/cluster.tex"]
    cmd = cluster.frame_command("mpirun", "tetcast-mpi", on, "m.tcm", "vfray", 512, 4, "image-tiles", "static", "m.json")
    assert cmd[:6] == ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np"]
    assert "work_split.mode=image-tiles" in cmd and "work_split.balance=static" in cmd and cmd[-1] == "m.json"


def test_mesh_parts_frames_have_no_balance_and_render_a_partition() -> None:
    p = replace(cluster.parse_settings({"datasets": ["blunt"], "sizes": [512], "algorithms": ["vfray"]}),
                processes=(1, 2), modes=("image-tiles", "mesh-parts"))
    assert cluster.cases_of(p) == [(1, "image-tiles", "static"), (1, "image-tiles", "dynamic"),
                                   (1, "mesh-parts", "none"), (2, "image-tiles", "static"),
                                   (2, "image-tiles", "dynamic"), (2, "mesh-parts", "none")]
    cmd = cluster.frame_command("mpirun", "tetcast-mpi", p, "parts-2", "vfray", 512, 2, "mesh-parts", "none", "m.json")
    assert cmd[cmd.index("--mesh") + 1] == "parts-2" and "work_split.mode=mesh-parts" in cmd
    assert not any(a.startswith("work_split.balance") for a in cmd)
