"""Stage "bench" (rules/bench.smk): frame times by ``tetcast-bench`` (Google Benchmark, manual
time = the frame only), one process per (algorithm, mesh, size, subset), ``bench.repetitions``
frames each; the tables and time figures take the median. One frame per repetition
(``--benchmark_min_time=0``): otherwise Google Benchmark repeats a short frame until 0.5 s of frame
time add up, and every iteration also runs the untimed PrepareFrame, which for the 32-face subset
traces every visible face to choose the subset.

Outputs, under the results directory:
  bench/<scene>/<mesh>/<algorithm>-<size>-<subset>.json   Google Benchmark's JSON, plus the run's
                                                          provenance under ``workflow_provenance``

Cases beyond ``bench.max_size`` of their algorithm are not run; the tables mark them missing with
that reason.
"""

from __future__ import annotations

import json
from typing import Any

from analysis import atomic
from analysis.stages import prepare, render
from analysis.workflow import Context


def subsets_of(ctx: Context, algorithm: str) -> list[str]:
    """faces32 only applies to the EVF-Ray kernel (the scene key is for the VF family's cache study)."""
    subs = ctx.settings.bench.subsets
    return [x for x in subs if x == "whole" or algorithm in render.SUBSET_ALGORITHMS]


def left_out(ctx: Context, algorithm: str, size: int) -> str | None:
    """Why a case is not benchmarked, or None."""
    limit = ctx.settings.bench.max_size.get(algorithm)
    if limit is not None and size > limit:
        return f"not benchmarked: bench.max_size {algorithm} = {limit} in config {ctx.settings.name} (time budget)"
    return None


def cases(ctx: Context) -> list[tuple[str, str, int, str]]:
    b = ctx.settings.bench
    meshes = [d for d in b.datasets if d in ctx.plan.available]
    if ctx.settings.render.synthetic and not b.datasets:
        meshes = render.render_meshes(ctx)
    return [
        (m, a, z, sub)
        for m in meshes
        for a in b.algorithms
        for z in b.sizes
        if left_out(ctx, a, z) is None
        for sub in subsets_of(ctx, a)
    ]


def result_path(ctx: Context, mesh: str, algorithm: str, size: int, subset: str) -> str:
    return ctx.settings.result("bench", ctx.settings.render.scene, mesh, f"{algorithm}-{size}-{subset}.json")


def targets(ctx: Context) -> list[str]:
    return [result_path(ctx, *c) for c in cases(ctx)]


def bench_inputs(ctx: Context, wildcards: Any) -> dict[str, str]:
    return prepare.tool_and_mesh_inputs(ctx, ctx.settings.bench.binary, wildcards.mesh)


def bench_job(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    s = ctx.settings
    open(log[0], "w").close()
    with atomic.atomic_path(output[0]) as tmp:
        cmd = [str(s.bench.binary), "--case", f"{wildcards.algorithm}:{input.mesh}:{wildcards.size}",
               f"--benchmark_repetitions={s.bench.repetitions}", "--benchmark_min_time=0",
               "--benchmark_format=console", f"--benchmark_out={tmp}", "--benchmark_out_format=json",
               *render.scene_args(s.render.scene), "--set", f"threads={s.render.threads}"]  # fmt: skip
        if wildcards.subset == "faces32":
            cmd += ["--set", render.FACES32]
        render.run_logged(cmd, log[0])
        with open(tmp, encoding="utf-8") as f:
            data = json.load(f)
        data["workflow_provenance"] = ctx.provenance(render.dataset_sha(input)).as_dict()
        data["workflow_case"] = {"mesh": wildcards.mesh, "algorithm": wildcards.algorithm,
                                 "size": int(wildcards.size), "subset": wildcards.subset}  # fmt: skip
        atomic.write_text(tmp, json.dumps(data, indent=2) + "\n")


def median_frame_seconds(data: dict[str, Any]) -> tuple[float, float, float, int]:
    """(median, first quartile, third quartile, repetitions) of the frame time in seconds, from the
    individual repetitions of a Google Benchmark JSON."""
    import numpy as np

    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    times = [b["real_time"] * scale[b["time_unit"]] for b in data["benchmarks"] if b.get("run_type") == "iteration"]
    if not times:
        raise ValueError("no iteration rows in the benchmark JSON")
    q1, med, q3 = np.percentile(times, [25, 50, 75])
    return float(med), float(q1), float(q3), len(times)
