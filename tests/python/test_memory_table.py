"""The memory table: ledger and peak RSS of rendered frames, the estimate of refused ones (marked),
the 32-face subset's computed-faces list from the bench stage, and marked rows for what is absent."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from analysis import memory_table
from analysis.provenance import Provenance

RUN = Provenance("c0ffee", "false", "test", "n/a", "gcc", "cpu", "2026-01-01T00:00:00Z")
RECORDED = Path(__file__).parent / "data" / "recorded"
MIB = 2**20


def refusal(tmp_path):
    rec = {"schema": "tetcast-refusal/1", "dataset": "spx2", "algorithm": "zsweep", "image": {"width": 8192, "height": 8192},
           "refused": {"message": "tetcast: refused: ...", "memory_estimate_bytes": 3 * 2**30,
                       "estimate_precision": "as printed by tetcast, in GiB", "memory_limit_bytes": 2**31},
           "workflow_provenance": {"git_commit": "abc"}}  # fmt: skip
    p = tmp_path / "zsweep-8192.json"
    p.write_text(json.dumps(rec))
    return str(p)


def test_rows_from_ledgers_estimates_and_the_subset(tmp_path):
    frame = str(RECORDED / "render" / "evfray-32.json")
    subset = str(RECORDED / "bench" / "evfray-32-faces32.json")
    expected = [("synth-delaunay", "evfray", 32), ("spx2", "zsweep", 8192), ("delta", "zsweep", 8192)]
    df = memory_table.build([frame, refusal(tmp_path)], [subset], expected, {"delta": "raw files absent"}, RUN)
    rec = json.loads(Path(frame).read_text())
    ev = df[(df["algorithm"] == "evfray") & (df["subset"] == "whole")].iloc[0]
    assert ev["memory_mb"] == rec["bytes_total"] / MIB and ev["memory_basis"] == memory_table.LEDGER
    assert ev["peak_rss_mb"] == rec["peak_rss_bytes"]["frame"] / MIB
    z = df[df["dataset"] == "spx2"].iloc[0]
    assert z["memory_mb"] == 3 * 1024 and z["memory_basis"] == memory_table.ESTIMATE and pd.isna(z["ledger_mb"])
    assert "refused" in z["missing_reason"] and z["git_commit"] == "abc"
    d = df[df["dataset"] == "delta"].iloc[0]
    assert pd.isna(d["memory_mb"]) and "raw files absent" in d["missing_reason"]
    s = df[df["subset"] == "faces32"].iloc[0]
    assert s["computed_faces_bytes"] == 58212 and pd.isna(s["peak_rss_mb"])
