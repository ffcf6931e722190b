"""Stage "prepare" (rules/prepare.smk): verify the raw datasets, build their meshes and the synthetic
ones, and describe every mesh.

Outputs, under the results directory:
  prepare/checksums/<dataset>.json   the raw files' sizes and sha256 as found, the dataset's checksum, provenance
  meshes/<dataset>.tcm               the dataset's tetrahedral mesh
  meshes/synth-<name>.tcm            a synthetic mesh (``tetcast mesh synth NAME``)
  meshes/<mesh>.info.json            ``tetcast info --json`` of a mesh, plus ``mesh`` and ``provenance``
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from analysis import atomic, meshes, registry
from analysis.provenance import not_applicable
from analysis.workflow import Context

SYNTH_PREFIX = "synth-"


def checksum_path(ctx: Context, dataset: str) -> str:
    return ctx.settings.result("prepare", "checksums", f"{dataset}.json")


def mesh_path(ctx: Context, mesh: str) -> str:
    return ctx.settings.result("meshes", f"{mesh}.tcm")


def info_path(ctx: Context, mesh: str) -> str:
    return ctx.settings.result("meshes", f"{mesh}.info.json")


def mesh_names(ctx: Context) -> list[str]:
    """The meshes this run makes: the available configured datasets, then the synthetic meshes."""
    return list(ctx.plan.available) + [SYNTH_PREFIX + s for s in ctx.settings.synthetic]


def targets(ctx: Context) -> list[str]:
    return [p for m in mesh_names(ctx) for p in (mesh_path(ctx, m), info_path(ctx, m))]


# --- input functions ------------------------------------------------------------------------------


def raw_files(ctx: Context, wildcards: Any) -> list[str]:
    d = ctx.registry[wildcards.dataset]
    return [str(ctx.settings.data_dir / f.path) for f in d.files]


def mesh_code(ctx: Context) -> str:
    """What a mesh job depends on for its code: the build's mesh-code stamp beside the binary
    (``bin/tetcast.mesh-code``, cpp/cmake/mesh_code_stamp.cmake), which changes only when the
    code that writes mesh files does, or the binary itself when there is no stamp (a tool built
    elsewhere), which rebuilds the meshes at every relink."""
    tool = Path(ctx.settings.tetcast)
    stamp = tool.with_name(tool.name + ".mesh-code")
    return str(stamp if stamp.is_file() else tool)


def mesh_inputs(ctx: Context, wildcards: Any) -> dict[str, Any]:
    d = ctx.registry[wildcards.dataset]
    inputs: dict[str, Any] = {"mesh_code": mesh_code(ctx), "checksums": checksum_path(ctx, d.name)}
    if d.build["method"] == "refine":
        inputs["base"] = mesh_path(ctx, d.build["from"])
    else:
        inputs["raw"] = raw_files(ctx, wildcards)
    return inputs


def tool_and_mesh_inputs(ctx: Context, tool: Any, mesh: str) -> dict[str, str]:
    """A job that runs `tool` on a prepared mesh: the tool, the mesh and, for a registry dataset,
    its checksum record (the provenance of every row made from it)."""
    inputs = {"tool": str(tool), "mesh": mesh_path(ctx, mesh)}
    if mesh in ctx.registry:
        inputs["checksums"] = checksum_path(ctx, mesh)
    return inputs


def info_inputs(ctx: Context, wildcards: Any) -> dict[str, str]:
    return tool_and_mesh_inputs(ctx, ctx.settings.tetcast, wildcards.mesh)


# --- jobs -----------------------------------------------------------------------------------------


def verify_dataset(ctx: Context, wildcards: Any, output: Any, log: Any) -> None:
    """Checks the raw files' sizes and checksums (ChecksumMismatch on a wrong one) and records them."""
    record = registry.verify_dataset(ctx.registry[wildcards.dataset], ctx.settings.data_dir)
    lines = [f"{r['path']}: {r['bytes']} bytes, sha256 {r['sha256']} ({r['verified']})" for r in record["files"]]
    lines.append(f"dataset_sha256 {record['dataset_sha256']}")
    record["provenance"] = ctx.provenance(record["dataset_sha256"]).as_dict()
    atomic.write_text(log[0], "\n".join(lines) + "\n")
    atomic.write_text(output[0], json.dumps(record, indent=2) + "\n")


def mesh_dataset(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    open(log[0], "w").close()
    d = ctx.registry[wildcards.dataset]
    base = input.base if d.build["method"] == "refine" else None
    meshes.build_dataset_mesh(ctx.settings.tetcast, d, ctx.settings.data_dir, output[0], log[0], base_mesh=base)


def mesh_synthetic(ctx: Context, wildcards: Any, output: Any, log: Any) -> None:
    open(log[0], "w").close()
    meshes.build_synthetic_mesh(ctx.settings.tetcast, wildcards.synth, output[0], log[0])


def mesh_info(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    """A dataset's mesh must have the registry's counts; its provenance carries the dataset checksum."""
    open(log[0], "w").close()
    name = wildcards.mesh
    if name in ctx.registry:
        with open(input.checksums, encoding="utf-8") as f:
            sha = json.load(f)["dataset_sha256"]
        expected = ctx.registry[name].expected
    else:
        sha, expected = not_applicable("synthetic mesh"), None
    meshes.describe_mesh(
        ctx.settings.tetcast, input.mesh, output[0], log[0], name, ctx.provenance(sha), expected=expected
    )
