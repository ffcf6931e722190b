"""The workflow's side of the scaling stage: which files a config asks for, the inputs of each job,
and the jobs as rules/scaling.smk calls them (one line each)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from analysis.registry import DatasetError
from analysis.scaling import figure, jobs, table
from analysis.scaling.settings import ScalingSettings
from analysis.stages import prepare, render
from analysis.workflow import Context


def check(ctx: Context, p: ScalingSettings) -> None:
    """The stage's meshes must be meshes the prepare stage makes (the config's ``datasets``)."""
    bad = [m for m in p.all_meshes() if m not in ctx.settings.datasets and not m.startswith("synth-")]
    if bad:
        raise DatasetError(f"config {ctx.settings.name}: scaling has {', '.join(bad)}, which `datasets` does not list")


def run_cases(ctx: Context, p: ScalingSettings) -> list[tuple[str, str, int]]:
    available = set(ctx.plan.available)
    return [c for c in p.cases(available) if p.skip_reason(c[1], c[2]) is None]


def frame_inputs(ctx: Context, p: ScalingSettings) -> dict[tuple[str, str, int], str]:
    return {c: jobs.frame_path(ctx.settings.results, *c) for c in run_cases(ctx, p)}


def callgrind_inputs(ctx: Context, p: ScalingSettings) -> list[str]:
    return [jobs.callgrind_path(ctx.settings.results, *c) for c in p.callgrind_cases(set(ctx.plan.available))]


def table_paths(ctx: Context) -> dict[str, str]:
    r = ctx.settings.result
    return {"csv": r("tables", "scaling.csv"), "fits": r("tables", "scaling_fits.csv"),
            "figure": r("figures", "scaling.pdf")}


def targets(ctx: Context, p: ScalingSettings) -> list[str]:
    return list(table_paths(ctx).values()) if p.enabled and p.cases(set(ctx.plan.available)) else []


def info_inputs(ctx: Context, p: ScalingSettings) -> list[str]:
    """The meshes' descriptions: the tet count of a case's row when the case did not run."""
    return [prepare.info_path(ctx, m) for m in p.all_meshes() if m in ctx.plan.available or m.startswith("synth-")]


def job_inputs(ctx: Context, wildcards: Any) -> dict[str, str]:
    return prepare.tool_and_mesh_inputs(ctx, ctx.settings.tetcast, wildcards.mesh)


def _provenance(ctx: Context, inputs: Any) -> dict[str, Any]:
    return ctx.provenance(render.dataset_sha(inputs)).as_dict()


def frame_job(ctx: Context, p: ScalingSettings, wildcards: Any, inputs: Any, output: Any, log: Any) -> None:
    jobs.frame_job(str(inputs.tool), p, inputs.mesh, wildcards.mesh, wildcards.algorithm, int(wildcards.size),
                   output[0], log[0], _provenance(ctx, inputs))


def callgrind_job(ctx: Context, p: ScalingSettings, wildcards: Any, inputs: Any, output: Any, log: Any) -> None:
    jobs.callgrind_job(str(inputs.tool), p, inputs.mesh, wildcards.mesh, wildcards.algorithm, int(wildcards.size),
                       output[0], log[0], _provenance(ctx, inputs))


def table_job(ctx: Context, p: ScalingSettings, inputs: Any, output: Any, log: Any) -> None:
    tets_of = {}
    for f in inputs.info:
        info = json.loads(Path(f).read_text(encoding="utf-8"))
        tets_of[os.path.basename(f)[: -len(".info.json")]] = int(info.get("tets", 0)) or None
    frames = frame_inputs(ctx, p)
    df = table.build_table(p, p.cases(set(ctx.plan.available)), frames, list(inputs.callgrind), tets_of)
    base_of = {n: ctx.registry[n].build.get("from", n) for n in p.all_meshes() if n in ctx.registry}
    fit_df = table.fits(p, df, base_of)
    table.write(df, fit_df, output.csv[: -len(".csv")], output.fits[: -len(".csv")])
    figure.draw(p, df, base_of, output.figure[: -len(".pdf")])
    with open(log[0], "w", encoding="utf-8") as f:
        f.write(df.to_string() + "\n\n" + fit_df.to_string() + "\n")
