from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from analysis import registry, workflow
from analysis.stages import prepare

CONFIG = {
    "name": "t",
    "data_dir": "unused",
    "thesis_dir": "unused",
    "registry": "configs/datasets.yaml",
    "results_dir": "results",
    "tetcast": "build/bin/tetcast",
    "strict": False,
    "datasets": ["good"],
    "synthetic": [],
    "tables": [],
}


@pytest.fixture
def ctx(repo: Path, tiny: dict[str, Path]) -> workflow.Context:
    config = {**CONFIG, "registry": str(tiny["registry"])}
    return workflow.load_context(config, repo, environ={"TETCAST_DATA_DIR": str(tiny["data"])})


def test_verify_dataset_job_records_checksums_and_provenance(ctx: workflow.Context, tmp_path: Path) -> None:
    out, log = tmp_path / "out" / "good.json", tmp_path / "log" / "good.log"
    prepare.verify_dataset(ctx, SimpleNamespace(dataset="good"), [str(out)], [str(log)])
    record = json.loads(out.read_text())
    assert record["dataset"] == "good" and len(record["files"]) == 2
    assert record["provenance"]["dataset_sha256"] == record["dataset_sha256"]
    assert record["provenance"]["config"] == "t"
    assert "dataset_sha256" in log.read_text()


def test_verify_dataset_job_fails_on_a_damaged_file_and_writes_nothing(
    ctx: workflow.Context, tiny: dict[str, Path], tmp_path: Path
) -> None:
    (tiny["data"] / "good" / "g.x").write_bytes(b"X" * 110)
    out = tmp_path / "good.json"
    with pytest.raises(registry.ChecksumMismatch):
        prepare.verify_dataset(ctx, SimpleNamespace(dataset="good"), [str(out)], [str(tmp_path / "l.log")])
    assert not out.exists()


def test_mesh_inputs_of_a_refined_dataset_is_the_base_mesh(repo: Path) -> None:
    config = {**CONFIG, "datasets": []}
    ctx = workflow.load_context(config, repo, environ={"TETCAST_DATA_DIR": "/nonexistent"})
    inputs = prepare.mesh_inputs(ctx, SimpleNamespace(dataset="spx2"))
    assert inputs["base"] == "results/meshes/spx.tcm" and "raw" not in inputs
    assert prepare.mesh_inputs(ctx, SimpleNamespace(dataset="spx"))["raw"] == ["/nonexistent/spx/spx.vtk"]
    assert "checksums" not in prepare.info_inputs(ctx, SimpleNamespace(mesh="synth-cube"))


def test_mesh_jobs_depend_on_the_mesh_code_stamp_when_the_build_wrote_one(repo: Path, tmp_path: Path) -> None:
    tool = tmp_path / "bin" / "tetcast"
    tool.parent.mkdir()
    tool.write_text("binary")
    config = {**CONFIG, "datasets": [], "tetcast": str(tool)}
    ctx = workflow.load_context(config, repo, environ={"TETCAST_DATA_DIR": "/nonexistent"})
    # a tool built elsewhere, without the stamp: the binary itself
    assert prepare.mesh_inputs(ctx, SimpleNamespace(dataset="spx"))["mesh_code"] == str(tool)
    (tmp_path / "bin" / "tetcast.mesh-code").write_text("mesh code abc\n")
    assert prepare.mesh_code(ctx) == str(tmp_path / "bin" / "tetcast.mesh-code")
    assert prepare.mesh_inputs(ctx, SimpleNamespace(dataset="spx"))["mesh_code"] == prepare.mesh_code(ctx)
    # mesh_info still runs the tool on the mesh, and reruns with it (it is cheap)
    assert prepare.info_inputs(ctx, SimpleNamespace(mesh="synth-cube"))["tool"] == str(tool)
