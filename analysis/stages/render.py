"""Stage "render" (rules/render.smk): one ``tetcast render`` process per (algorithm, mesh, size), and
the renderings of Figure 7.2.

Outputs, under the results directory:
  render/<scene>/<mesh>/<algorithm>-<size>.json   the metrics JSON (docs/metrics.md): frame time,
                                                 memory ledger, peak RSS, counts, PAPI, provenance
  render/<scene>/<mesh>/<algorithm>-<size>.png    the image
  render/figure/<mesh>.png                       Figure 7.2's rendering of a dataset (its own scene)

``<scene>`` is ``own`` (each mesh with its own scene) or the name of the one scene of the config.
Every file is written under a temporary name and renamed when complete, so an interrupted sweep
leaves no half-written result and resumes with only the unfinished cases.
"""

from __future__ import annotations

import json
import subprocess
from typing import Any

from analysis import atomic
from analysis.stages import prepare
from analysis.workflow import Context

OWN_SCENE = "own"
FACES32 = "visible_face_subset={count: 32, max_crossings: 200}"
SUBSET_ALGORITHMS = ("evfray", "evfray-teste")


def render_meshes(ctx: Context) -> list[str]:
    """The meshes the render stage measures: the configured datasets whose raw files are here, in
    config order, then the synthetic meshes if ``render.synthetic``."""
    r = ctx.settings.render
    out = [d for d in r.datasets if d in ctx.plan.available]
    if r.synthetic:
        out += [prepare.SYNTH_PREFIX + s for s in ctx.settings.synthetic]
    return out


def figure_meshes(ctx: Context) -> list[str]:
    return [d for d in ctx.settings.render.figure_datasets if d in ctx.plan.available]


def missing_datasets(ctx: Context) -> dict[str, str]:
    """Configured render datasets that are not measured, and why (for the tables' marked gaps)."""
    return {d: ctx.plan.reasons.get(d, "not prepared") for d in ctx.settings.render.datasets if d not in ctx.plan.available}


def cases(ctx: Context) -> list[tuple[str, str, int]]:
    """(mesh, algorithm, size) of every measured frame."""
    s = ctx.settings
    return [(m, a, z) for m in render_meshes(ctx) for a in s.algorithms for z in s.render.sizes]


def metrics_path(ctx: Context, mesh: str, algorithm: str, size: int) -> str:
    return ctx.settings.result("render", ctx.settings.render.scene, mesh, f"{algorithm}-{size}.json")


def image_path(ctx: Context, mesh: str, algorithm: str, size: int) -> str:
    return ctx.settings.result("render", ctx.settings.render.scene, mesh, f"{algorithm}-{size}.png")


def figure_path(ctx: Context, mesh: str) -> str:
    return ctx.settings.result("render", "figure", f"{mesh}.png")


def targets(ctx: Context) -> list[str]:
    out = [metrics_path(ctx, m, a, z) for m, a, z in cases(ctx)]
    out += [figure_path(ctx, m) for m in figure_meshes(ctx)] if "fig_7_2" in ctx.settings.figures else []
    return out


def scene_args(scene: str) -> list[str]:
    return [] if scene == OWN_SCENE else ["--scene", scene]


def run_logged(cmd: list[str], log_path: str) -> None:
    """Runs ``cmd`` with its output appended to the log; a failure names the command and the log."""
    with open(log_path, "a", encoding="utf-8") as log:
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        proc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[0]} failed (exit {proc.returncode}); see {log_path}")


def render_job(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    """One measured frame, single process; the metrics JSON gets the config's provenance beside
    tetcast's own (which knows the binary, not the config or the dataset checksum)."""
    s = ctx.settings
    open(log[0], "w").close()
    with atomic.atomic_path(output.metrics) as tmp_metrics, atomic.atomic_path(output.image) as tmp_image:
        cmd = [str(s.tetcast), "render", "--mesh", input.mesh, "--algorithm", wildcards.algorithm,
               "--size", wildcards.size, "--threads", str(s.render.threads), "--quiet",
               "--metrics", str(tmp_metrics), "--image", str(tmp_image), *scene_args(s.render.scene)]  # fmt: skip
        run_logged(cmd, log[0])
        with open(tmp_metrics, encoding="utf-8") as f:
            metrics = json.load(f)
        metrics["workflow_provenance"] = ctx.provenance(_dataset_sha(input)).as_dict()
        atomic.write_text(tmp_metrics, json.dumps(metrics, indent=2) + "\n")


def _dataset_sha(input: Any) -> str:
    from analysis.provenance import not_applicable

    if hasattr(input, "checksums") and input.checksums:
        with open(input.checksums, encoding="utf-8") as f:
            return json.load(f)["dataset_sha256"]
    return not_applicable("synthetic mesh")


def render_inputs(ctx: Context, wildcards: Any) -> dict[str, str]:
    return prepare.tool_and_mesh_inputs(ctx, ctx.settings.tetcast, wildcards.mesh)


def figure_job(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    """Figure 7.2's rendering: the dataset's own scene, not timed."""
    s = ctx.settings
    open(log[0], "w").close()
    with atomic.atomic_path(output[0]) as tmp:
        cmd = [str(s.tetcast), "render", "--mesh", input.mesh, "--algorithm", s.render.figure_algorithm,
               "--size", str(s.render.figure_size), "--threads", "1", "--quiet", "--image", str(tmp)]  # fmt: skip
        run_logged(cmd, log[0])
