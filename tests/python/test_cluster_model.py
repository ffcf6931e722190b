"""The model of many nodes (analysis/cluster_model.py), its inputs (analysis/cluster_model_inputs.py)
and the cluster_model rule's outputs (analysis/stages/cluster_model.py): each piece on hand-made
inputs whose answer is known, then the outputs of a tiny real tetcast-mpi run where Open MPI is here."""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
from dataclasses import replace
from pathlib import Path

import pytest

from analysis import cluster
from analysis.cluster_model import (NETWORKS, RUN_BYTES, FrameInputs, Network, dynamic_loads, gather_s,
                                    largest_mesh_tets, powers_of_two, predict, run_exchange_s, static_loads)
from analysis.cluster_model_inputs import ModelInputError, cases_of_job
from analysis.provenance import Provenance
from analysis.stages import cluster_model as stage

PROV = Provenance("abc", "false", "cluster", "n/a: test", "GNU 12", "cpu", "2026-01-01T00:00:00Z")
FREE = Network("free", latency_s=0.0, overhead_s=0.0, bandwidth_bytes_per_s=1e30, atomic_gap_s=0.0)


def frame_inputs(costs, mode="image-tiles", runs=0, tiles=16, **kw) -> FrameInputs:
    base = dict(mode=mode, item_seconds=tuple(costs), setup_s=0.0, runs=runs, composite_s_per_run=0.0,
                image_bytes=0.0, tiles=tiles, assemble_s=0.0)
    return FrameInputs(**{**base, **kw})


@pytest.mark.parametrize("balance", ["static", "dynamic"])
def test_equal_items_that_divide_evenly_give_efficiency_one_without_communication(balance: str) -> None:
    f = frame_inputs([0.5] * 64)
    t1 = predict(f, 1, balance, FREE).frame_s
    for n in (2, 4, 8, 16, 32, 64):
        p = predict(f, n, balance, FREE)
        assert t1 / p.frame_s / n == pytest.approx(1.0) and p.load_imbalance == pytest.approx(1.0)


def test_static_round_robin_on_skewed_items_gives_the_expected_largest_load() -> None:
    costs = [5.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]  # process 0 takes items 0, 2, 4, 6; process 1 items 1, 3, 5
    assert list(static_loads(costs, 2)) == [8.0, 3.0]
    assert list(static_loads(costs, 3)) == [7.0, 2.0, 2.0]
    assert list(static_loads(costs, 10)) == [5.0] + [1.0] * 6 + [0.0] * 3  # more processes than items: idle ones
    p = predict(frame_inputs(costs, setup_s=0.5), 2, "static", FREE)
    assert p.compute_s == pytest.approx(8.5) and p.load_imbalance == pytest.approx(8.5 / ((8.5 + 3.5) / 2))


def test_the_dynamic_queue_evens_out_skewed_items_and_pays_a_round_trip_a_request() -> None:
    costs = [5.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    finish, _ = dynamic_loads(costs, 2, FREE)
    assert sorted(finish) == [5.0, 6.0]  # process 1 takes the six short items while process 0 renders the long one
    rtt = Network("slow", latency_s=0.01, overhead_s=0.0, bandwidth_bytes_per_s=1e30, atomic_gap_s=0.0)
    finish, waiting = dynamic_loads([1.0] * 4, 2, rtt)
    # rank 0's requests are local; rank 1 waits a round trip (2 L) for each of its 2 items and the last "none"
    assert waiting[0] == pytest.approx(0.0) and waiting[1] == pytest.approx(3 * 0.02)
    assert finish[1] == pytest.approx(2.0 + 3 * 0.02)
    # the counter serves one request at a time: 4 processes asking at once wait for each other
    queued = Network("queued", latency_s=0.0, overhead_s=0.0, bandwidth_bytes_per_s=1e30, atomic_gap_s=0.1)
    _, waiting = dynamic_loads([10.0] * 4, 4, queued)
    assert sorted(waiting)[:4] == pytest.approx([0.2, 0.3, 0.4, 0.5])  # a first request each, then the final "none"


def test_doubling_the_bandwidth_halves_the_byte_terms_of_the_exchange_and_the_gather() -> None:
    slow = Network("a", latency_s=0.0, overhead_s=0.0, bandwidth_bytes_per_s=1e9, atomic_gap_s=0.0)
    fast = replace(slow, bandwidth_bytes_per_s=2e9)
    for n in (2, 8, 64):
        assert run_exchange_s(100_000, 256, n, slow)[0] == pytest.approx(2 * run_exchange_s(100_000, 256, n, fast)[0])
        assert gather_s(4e6, 256, n, slow)[0] == pytest.approx(2 * gather_s(4e6, 256, n, fast)[0])


def test_the_exchange_sends_the_runs_of_other_owners_and_the_gather_the_others_tiles() -> None:
    seconds, nbytes, owned = run_exchange_s(1000, 16, 4, FREE)
    assert seconds == pytest.approx(0.0, abs=1e-12) and nbytes == pytest.approx(750 * RUN_BYTES) and owned == pytest.approx(250)
    _, _, owned = run_exchange_s(1000, 16, 64, FREE)  # more processes than tiles: an owner has one tile
    assert owned == pytest.approx(1000 / 16)
    assert run_exchange_s(1000, 16, 1, NETWORKS["10GbE"]) == (0.0, 0.0, 1000.0)
    assert gather_s(1600.0, 16, 4, FREE) == (pytest.approx(0.0, abs=1e-12), pytest.approx(1200.0))
    assert gather_s(1600.0, 16, 64, FREE)[1] == pytest.approx(1500.0)  # only 16 owners hold pixels
    net = NETWORKS["10GbE"]  # latency terms: P - 1 steps of Alltoall and of Alltoallv
    assert run_exchange_s(0, 16, 4, net)[0] == pytest.approx(2 * 3 * (net.latency_s + 2 * net.overhead_s))


def test_replicated_setup_bounds_the_speedup() -> None:
    f = frame_inputs([1.0] * 1024, setup_s=1.0, tiles=1024)
    t1 = predict(f, 1, "static", FREE).frame_s
    assert t1 == pytest.approx(1025.0)
    assert predict(f, 1024, "static", FREE).frame_s == pytest.approx(2.0)  # the set-up does not shrink
    assert powers_of_two(1024) == [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024]


def test_shared_cores_stretch_the_computation() -> None:
    f = frame_inputs([1.0] * 8)
    assert predict(f, 4, "static", FREE, cores=2).compute_s == pytest.approx(4.0)  # 2 s of items, 2 processes a core
    assert predict(f, 2, "static", FREE, cores=2).compute_s == pytest.approx(4.0)


def test_the_largest_mesh_of_the_object_space_division() -> None:
    gib = 1024.0**3
    assert largest_mesh_tets(1024, 24 * gib, 100.0, 1 * gib) == pytest.approx(23 * gib * 1024 / 100.0)
    assert largest_mesh_tets(4, 1.0, 1.0, 2.0) == 0.0


def rank(items, seconds, busy_extra=0.1, exchange=0.02, bytes_sent=0, runs=0) -> dict:
    return {"busy_s": sum(seconds) + busy_extra, "items_s": sum(seconds), "queue_s": 0.0, "idle_s": 0.0,
            "exchange_s": exchange, "items": len(items), "runs_made": runs, "runs_sent": 0, "runs_received": runs,
            "bytes_sent": bytes_sent, "item_ids": list(items), "item_seconds": list(seconds)}


def job_frame(n, mode, balance, rep, ranks, frame_s) -> dict:
    return {"processes": n, "mode": mode, "balance": balance, "repetition": rep, "frame_s": frame_s,
            "load_imbalance": 1.0, "idle_s": 0.0, "bytes_sent": sum(r["bytes_sent"] for r in ranks),
            "items": sum(r["items"] for r in ranks), "peak_rss_bytes_per_process": 50_000_000 + 100 * n,
            "frame_bytes_per_process": 1_000_000, "mesh_sha256": "d" * 64, "tets": 10_000, "vertices": 2_000,
            "mesh_bytes": 600_000, "per_frame_bytes": 100_000, "framebuffer_bytes": 1_048_576,
            "ranks": ranks, "git_commit": "feed", "git_dirty": False}


def hand_made_job(path: Path, dataset="blunt", tets=10_000, rss=50_000_000) -> str:
    frames = []
    for rep, jitter in enumerate((0.0, 0.2, -0.1)):
        for bal in ("static", "dynamic"):
            frames.append(job_frame(1, "image-tiles", bal, rep, [rank(range(4), [0.4 + jitter, 0.2, 0.2, 0.2],
                                                                       exchange=0.01)], 1.2))
            frames.append(job_frame(1, "visible-faces", bal, rep, [rank(range(2), [0.6, 0.4], exchange=0.05,
                                                                         runs=1000)], 1.15))
            frames.append(job_frame(2, "image-tiles", bal, rep, [rank([0, 2], [0.4, 0.2]),
                                                               rank([1, 3], [0.2, 0.2], bytes_sent=3000)], 0.7))
            frames.append(job_frame(2, "visible-faces", bal, rep, [rank([0], [0.6], runs=500, bytes_sent=9000),
                                                                 rank([1], [0.4], runs=500, bytes_sent=9000)], 0.7))
    for f in frames:
        f["tets"], f["peak_rss_bytes_per_process"] = tets, rss
    path.write_text(json.dumps({"dataset": dataset, "size": 64, "algorithm": "evfray", "cores": 2, "frames": frames}))
    return str(path)


def test_inputs_are_the_medians_of_the_one_process_frames(tmp_path: Path) -> None:
    cases = {c.mode: c for c in cases_of_job(hand_made_job(tmp_path / "j.json"), 32)}
    tiles, faces = cases["image-tiles"].inputs, cases["visible-faces"].inputs
    assert tiles.item_seconds == pytest.approx((0.4, 0.2, 0.2, 0.2)) and tiles.tiles == 4
    assert tiles.setup_s == pytest.approx(0.1) and tiles.assemble_s == pytest.approx(0.01)
    assert tiles.image_bytes == pytest.approx(6000.0)  # rank 1's 3000 bytes, times P / (P - 1)
    assert faces.runs == 1000 and faces.composite_s_per_run == pytest.approx((0.05 - 0.01) / 1000)
    assert faces.tiles == 4  # a 64-pixel image in tiles of 32
    assert {(p.processes, p.balance) for p in cases["image-tiles"].measured} == {(1, "static"), (1, "dynamic"),
                                                                                 (2, "static"), (2, "dynamic")}
    bad = json.loads((tmp_path / "j.json").read_text())
    for f in bad["frames"]:
        if f["processes"] == 1:
            f["ranks"][0]["item_ids"] = [0] * len(f["ranks"][0]["item_ids"])
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    with pytest.raises(ModelInputError, match="bad.json"):
        cases_of_job(str(tmp_path / "bad.json"), 32)


def read_csv(path: str) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def test_the_rule_writes_tables_and_figure_with_errors_at_the_measured_points(tmp_path: Path) -> None:
    jobs = [hand_made_job(tmp_path / "a.json"), hand_made_job(tmp_path / "b.json", "post", 40_000, 80_000_000)]
    m = stage.ModelSettings(max_processes=8)
    stage.make_outputs(jobs, 32, ("static", "dynamic"), m, lambda sha: PROV, str(tmp_path / "results"),
                       str(tmp_path / "log"))
    out = stage.output_paths(str(tmp_path / "results"))
    assert all(os.path.getsize(p) > 0 for p in out.values())
    rows = read_csv(out["csv"])
    checked = [r for r in rows if r["network"] == "shared-memory"]
    assert len(checked) == 2 * 2 * 2 * 2  # datasets, modes, balances, P = 1 and 2
    assert all(r["error_pct"] and r["measured_frame_s"] for r in checked)
    assert {r["network"] for r in rows} == {"shared-memory", "10GbE", "100Gb"}
    predicted = [r for r in rows if r["network"] == "10GbE"]
    assert sorted({int(r["processes"]) for r in predicted}) == [1, 2, 4, 8]
    assert all(r["git_commit"] == "feed" and r["config"] == "cluster" for r in rows)
    over = [r for r in predicted if int(r["processes"]) > int(r["items"])]
    assert over and all("refuses" in r["missing_reason"] for r in over)
    cap = {r["basis"]: r for r in read_csv(out["capacity_csv"])}
    assert float(cap["ledger"]["bytes_per_tet"]) == pytest.approx(60.0)  # 600,000 bytes over 10,000 tets
    assert float(cap["peak RSS"]["bytes_per_tet"]) == pytest.approx(30_000_000 / 30_000)
    tex = Path(out["tex"]).read_text()
    assert "shared-memory" in tex and tex.count("\\\\") < len(rows)  # the paper's rows only


BIN = Path(__file__).resolve().parents[2] / "build" / "bin"


@pytest.mark.skipif(not ((BIN / "tetcast-mpi").exists() and shutil.which("mpirun")),
                    reason="no build/bin/tetcast-mpi or mpirun (Open MPI)")
def test_the_rule_on_a_tiny_real_run(tmp_path: Path) -> None:
    p = replace(cluster.parse_settings({"datasets": ["cavity"], "sizes": [48], "algorithms": ["evfray"]}),
                processes=(1, 2), repetitions=1, tile_size=16)
    job = str(tmp_path / "cavity-48-evfray.json")
    cluster.run_job(str(BIN / "tetcast-mpi"), p, "synth:cavity", "cavity", 48, "evfray", job, str(tmp_path / "log"))
    frames = json.loads(Path(job).read_text())["frames"]
    assert all("missing_reason" not in f for f in frames), [f.get("missing_reason") for f in frames]
    # The tables from the real record (the figure is drawn by the hand-made test above).
    df, cap, _ = stage.build_tables([job], p.tile_size, p.balances, stage.ModelSettings(max_processes=4),
                                    lambda sha: PROV)
    checked = df[df["network"] == "shared-memory"]
    assert len(checked) == 2 * 2 * 2 and checked["error_pct"].map(math.isfinite).all()
    # On one process the model is the measured parts added up (the frames themselves last milliseconds
    # here, so their error against the model is this machine's noise, not tested).
    one = checked[(checked["processes"] == 1) & (checked["mode"] == "image-tiles")]
    assert (one["predicted_frame_s"] >= one["item_seconds_total"] + one["setup_s"]).all()
    assert (one["exchange_s"] == 0).all() and (one[one["balance"] == "static"]["queue_s"] == 0).all()
    assert set(cap["basis"]) == {"ledger", "peak RSS"} and cap[cap["basis"] == "ledger"]["largest_tets"].iloc[0] > 0


def test_the_paper_numbers_of_the_cluster_section(tmp_path: Path) -> None:
    from analysis import paper_numbers
    absent = paper_numbers.cluster_numbers(tmp_path / "none")
    assert isinstance(absent["cluster.error.p2.median"], paper_numbers.Missing)
    assert "make cluster" in absent["cluster.100Gb.tiles.p_half.max"].reason
    jobs = [hand_made_job(tmp_path / "a.json"), hand_made_job(tmp_path / "b.json", "post", 40_000, 80_000_000)]
    df, cap, _ = stage.build_tables(jobs, 32, ("static", "dynamic"), stage.ModelSettings(max_processes=8),
                                    lambda sha: PROV)
    (tmp_path / "tables").mkdir()
    df.to_csv(tmp_path / "tables" / "cluster_model.csv", index=False)
    cap.to_csv(tmp_path / "tables" / "cluster_capacity.csv", index=False)
    n = paper_numbers.cluster_numbers(tmp_path / "tables")
    assert n["cluster.model.max_processes"] == "8" and n["cluster.items.tiles.max"] == "4"
    # 4 tiles of 0.4, 0.2, 0.2, 0.2 s: no more than 1.0 / 0.4 = 2.5 processes can be used
    assert n["cluster.10GbE.tiles.item_bound.max"] == "2" and n["cluster.10GbE.tiles.p_half.max"] == "2"
    assert n["cluster.capacity.evfray.ledger.bytes_per_tet"] == "60"
    assert isinstance(n["cluster.capacity.vfray.ledger.tets"], paper_numbers.Missing)


def test_every_process_but_rank_0_pays_the_measured_first_item_extra_once() -> None:
    f = frame_inputs([1.0] * 8, first_item_extra_s=0.25)
    assert list(static_loads(f.item_seconds, 4)) == [2.0] * 4
    p = predict(f, 4, "static", FREE)
    assert p.compute_s == pytest.approx(2.25)
    finish, _ = dynamic_loads(f.item_seconds, 2, FREE, 0.25)
    assert sorted(finish) == pytest.approx([4.0, 4.25])  # rank 0 takes 4 items, rank 1 4 items and the extra once



def test_the_first_item_extra_is_measured_where_processes_had_a_core_each(tmp_path: Path) -> None:
    job = json.loads(Path(hand_made_job(tmp_path / "j.json")).read_text())
    for f in job["frames"]:
        if f["processes"] == 2 and f["mode"] == "image-tiles":
            f["ranks"][1]["item_seconds"][0] = 0.3  # item 1: 0.2 s on one process
    (tmp_path / "j.json").write_text(json.dumps(job))
    cases = {c.mode: c for c in cases_of_job(str(tmp_path / "j.json"), 32)}
    assert cases["image-tiles"].inputs.first_item_extra_s == pytest.approx(0.1)
    assert cases["visible-faces"].inputs.first_item_extra_s == pytest.approx(0.0)
    job["cores"] = 1  # two processes on one core: their items' seconds are the scheduler's, not used
    (tmp_path / "j.json").write_text(json.dumps(job))
    assert {c.inputs.first_item_extra_s for c in cases_of_job(str(tmp_path / "j.json"), 32)} == {0.0}


def test_mesh_parts_frames_are_not_modelled(tmp_path: Path) -> None:
    job = json.loads(Path(hand_made_job(tmp_path / "j.json")).read_text())
    extra = [dict(f, mode="mesh-parts", balance="none") for f in job["frames"] if f["mode"] == "visible-faces"]
    job["frames"] += extra
    (tmp_path / "j.json").write_text(json.dumps(job))
    assert {c.mode for c in cases_of_job(str(tmp_path / "j.json"), 32)} == {"visible-faces", "image-tiles"}
