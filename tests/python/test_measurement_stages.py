"""Targets of the render, bench, valgrind and analysis stages, from a config: one output per case,
limits and skips honoured, absent datasets left out (and reported as gaps), the render job atomic."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from analysis import workflow
from analysis.stages import analysis, bench, render, valgrind

BASE = {
    "name": "t", "data_dir": "unused", "thesis_dir": "unused", "registry": "configs/datasets.yaml",
    "results_dir": "res", "tetcast": "build/bin/tetcast", "strict": False, "datasets": ["good", "absent"],
    "synthetic": ["cube"], "tables": ["table_7_2", "claims"], "figures": ["fig_7_1"],
    "algorithms": ["vfray", "evfray", "evfray-teste"],
    "render": {"sizes": [8, 16], "synthetic": True},
    "bench": {"algorithms": ["evfray", "evfray-teste"], "datasets": ["good"], "sizes": [8, 16],
              "subsets": ["whole", "faces32"], "max_size": {"evfray-teste": 8}},
    "valgrind": {"dataset": "good", "sizes": [8], "geometries": ["thesis", "host"], "skip": ["evfray-teste/whole/host"]},
}  # fmt: skip


def context(repo: Path, tiny: dict[str, Path], **changes) -> workflow.Context:
    config = {**BASE, "registry": str(tiny["registry"]), **changes}
    return workflow.load_context(config, repo, environ={"TETCAST_DATA_DIR": str(tiny["data"])})


def test_render_cases_cover_available_meshes_only(repo, tiny):
    ctx = context(repo, tiny)
    cases = render.cases(ctx)
    assert {m for m, _, _ in cases} == {"good", "synth-cube"}
    assert len(cases) == 2 * 3 * 2
    assert render.metrics_path(ctx, "good", "vfray", 8) == "res/render/own/good/vfray-8.json"
    assert "absent" in render.missing_datasets(ctx)


def test_bench_limits_and_subsets(repo, tiny):
    ctx = context(repo, tiny)
    cases = bench.cases(ctx)
    assert ("good", "evfray-teste", 16, "whole") not in cases  # beyond max_size
    assert ("good", "evfray", 16, "faces32") in cases
    assert len(cases) == 2 * 2 + 1 * 2
    assert "max_size evfray-teste = 8" in bench.left_out(ctx, "evfray-teste", 16)


def test_valgrind_cases_honour_skip(repo, tiny):
    ctx = context(repo, tiny)
    cases = valgrind.cases(ctx)
    assert len(cases) == 2 * 1 * 2 * 2 - 1
    assert ("good", "evfray-teste", 8, "whole", "host") not in cases
    assert valgrind.targets(ctx)[0].startswith("res/valgrind/good/")
    ctx2 = context(repo, tiny, valgrind={"dataset": "absent", "sizes": [8]})
    assert valgrind.targets(ctx2) == []  # the dataset is absent: marked gaps in the tables instead
    assert "absent not prepared" in analysis._valgrind_missing(ctx2)["evfray/whole/thesis"]


def test_analysis_targets_and_claims_inputs(repo, tiny):
    ctx = context(repo, tiny)
    t = analysis.targets(ctx)
    assert "res/tables/table_7_2.tex" in t and "res/tables/claims.csv" in t and "res/figures/fig_7_1.png" in t
    assert analysis.claims_inputs(ctx) == {"table_7_2": "res/tables/table_7_2.csv"}


def test_a_stage_dataset_must_be_prepared(repo, tiny):
    from analysis.registry import DatasetError

    with pytest.raises(DatasetError, match="render.datasets has spx2"):
        context(repo, tiny, render={"datasets": ["spx2"], "sizes": [8]})


def test_render_job_fails_cleanly_and_leaves_no_output(repo, tiny, tmp_path):
    ctx = context(repo, tiny, tetcast="/bin/false")
    out = SimpleNamespace(metrics=str(tmp_path / "m.json"), image=str(tmp_path / "i.png"))
    inp = SimpleNamespace(mesh="nonexistent.tcm", tool="/bin/false")
    log = [str(tmp_path / "r.log")]
    with pytest.raises(RuntimeError, match="failed .* see .*r.log"):
        render.render_job(ctx, SimpleNamespace(algorithm="vfray", size="8"), inp, out, log)
    assert not list(tmp_path.glob("*.json")) and not list(tmp_path.glob("*.png")) and not list(tmp_path.glob(".*"))
    assert "/bin/false render --mesh nonexistent.tcm" in Path(log[0]).read_text()


REFUSAL = ("tetcast: refused: zsweep: this frame needs an estimated 20.41 GiB (prepared 30.0 MiB, per-frame mesh 60.0 MiB, "
           "per-pixel 19.30 GiB, frame buffer 1.00 GiB), above the memory limit of 16.00 GiB (17179869184 B); raise it "
           "with --memory-limit or render a smaller image")  # fmt: skip


def test_a_refused_frame_leaves_a_refusal_record_with_the_estimate(repo, tiny, tmp_path):
    tool = tmp_path / "refusing-tetcast"
    tool.write_text(f"#!/bin/sh\necho '{REFUSAL}' >&2\nexit 3\n")
    tool.chmod(0o755)
    ctx = context(repo, tiny, tetcast=str(tool), render={"sizes": [8], "memory_limit": "16G"})
    (tmp_path / "zsweep-8.png").write_bytes(b"an older frame's image")
    out = SimpleNamespace(metrics=str(tmp_path / "zsweep-8.json"))
    inp = SimpleNamespace(mesh="good.tcm", tool=str(tool))
    log = [str(tmp_path / "r.log")]
    render.render_job(ctx, SimpleNamespace(mesh="good", algorithm="zsweep", size="8"), inp, out, log)
    import json

    rec = json.loads(Path(out.metrics).read_text())
    assert render.is_refusal(rec) and rec["dataset"] == "good" and rec["image"]["width"] == 8
    assert rec["refused"]["memory_estimate_bytes"] == int(20.41 * 2**30)
    assert rec["refused"]["memory_limit_bytes"] == 17179869184
    assert "workflow_provenance" in rec
    assert "--memory-limit 16G" in Path(log[0]).read_text()
    assert not (tmp_path / "zsweep-8.png").exists()  # the older image is not this frame's
    from analysis import measured

    row = measured.frame_row(rec)
    assert row["refused"].startswith("tetcast: refused") and pd_missing(row["memory_bytes"])


def pd_missing(v) -> bool:
    import pandas as pd

    return v is pd.NA


def test_valgrind_runs_other_renderers_over_the_whole_volume_only(repo, tiny):
    ctx = context(repo, tiny, valgrind={"dataset": "good", "sizes": [8], "algorithms": ["evfray", "vfray", "meray"],
                                        "subsets": ["whole", "faces32"], "geometries": ["thesis"]})  # fmt: skip
    cases = valgrind.cases(ctx)
    assert ("good", "vfray", 8, "whole", "thesis") in cases and ("good", "meray", 8, "whole", "thesis") in cases
    assert ("good", "vfray", 8, "faces32", "thesis") not in cases
    assert ("good", "evfray", 8, "faces32", "thesis") in cases
