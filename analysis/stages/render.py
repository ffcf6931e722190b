"""Stage "render" (rules/render.smk): one ``tetcast render`` process per (algorithm, mesh, size), and
the renderings of Figure 7.2.

Outputs, under the results directory:
  render/<scene>/<mesh>/<algorithm>-<size>.json   the metrics JSON (docs/metrics.md): frame time,
                                                 memory ledger, peak RSS, counts, PAPI, provenance
  render/<scene>/<mesh>/<algorithm>-<size>.png    the image
  render/figure/<mesh>.png                       Figure 7.2's rendering of a dataset (its own scene)

``<scene>`` is ``own`` (each mesh with its own scene) or the name of the one scene of the config.
A frame whose estimated bytes exceed ``render.memory_limit`` is refused by tetcast before it
allocates (exit 3): its JSON is then a refusal record (``refused``: tetcast's message, the estimate
and the limit in bytes) and it has no image, so that the tables mark it and the claims can use the
estimate, marked as one, instead of the run failing. The image is therefore not a declared output.
Every file is written under a temporary name and renamed when complete, so an interrupted sweep
leaves no half-written result and resumes with only the unfinished cases.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path
from typing import Any

from analysis import atomic
from analysis.stages import prepare
from analysis.workflow import Context

OWN_SCENE = "own"
FACES32 = "visible_face_subset={count: 32, max_crossings: 200}"
SUBSET_ALGORITHMS = ("evfray", "evfray-teste")
# `tetcast render` exits with this code when it refuses a frame (cpp/apps/tetcast/main.cpp).
EXIT_REFUSED = 3
REFUSAL_SCHEMA = "tetcast-refusal/1"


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


def render_command(ctx: Context, mesh: str, algorithm: str, size: str, metrics: str, image: str) -> list[str]:
    s = ctx.settings
    cmd = [str(s.tetcast), "render", "--mesh", mesh, "--algorithm", algorithm, "--size", str(size),
           "--threads", str(s.render.threads), "--quiet", "--metrics", metrics, "--image", image,
           *scene_args(s.render.scene)]  # fmt: skip
    return cmd + (["--memory-limit", s.render.memory_limit] if s.render.memory_limit else [])


def render_job(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    """One measured frame, single process; the metrics JSON gets the config's provenance beside
    tetcast's own (which knows the binary, not the config or the dataset checksum). A refused frame
    leaves a refusal record instead (see the module's docstring)."""
    open(log[0], "w").close()
    image = Path(str(output.metrics)[: -len(".json")] + ".png")  # image_path() of the same case
    tmp_image = atomic.temporary_sibling(image)
    try:
        with atomic.atomic_path(output.metrics) as tmp_metrics:
            cmd = render_command(ctx, input.mesh, wildcards.algorithm, wildcards.size, str(tmp_metrics), str(tmp_image))
            refusal = run_refusable(cmd, log[0])
            provenance = ctx.provenance(dataset_sha(input)).as_dict()
            if refusal is not None:
                record = refusal_record(refusal, wildcards.mesh, wildcards.algorithm, int(wildcards.size))
                record["workflow_provenance"] = provenance
            else:
                with open(tmp_metrics, encoding="utf-8") as f:
                    record = json.load(f)
                record["workflow_provenance"] = provenance
            atomic.write_text(tmp_metrics, json.dumps(record, indent=2) + "\n")
        # The image replaces an older one only with the frame it belongs to; a refused frame has none.
        if refusal is None:
            os.replace(tmp_image, image)
        else:
            image.unlink(missing_ok=True)
    finally:
        tmp_image.unlink(missing_ok=True)


def run_refusable(cmd: list[str], log_path: str) -> str | None:
    """Runs ``cmd`` logged; returns tetcast's refusal message if it refused the frame (exit 3),
    None if it succeeded; any other failure raises, naming the log."""
    with open(log_path, "a", encoding="utf-8") as log:
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        log.write(proc.stdout)
    if proc.returncode == EXIT_REFUSED:
        lines = [ln for ln in proc.stdout.splitlines() if "refused" in ln] or proc.stdout.strip().splitlines()[-1:]
        return lines[-1].strip() if lines else "refused (no message)"
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[0]} failed (exit {proc.returncode}); see {log_path}")
    return None


_UNIT = {"B": 1, "KiB": 1024, "MiB": 1024**2, "GiB": 1024**3, "TiB": 1024**4}
_ESTIMATE_RE = re.compile(r"needs an estimated ([0-9.]+) (B|KiB|MiB|GiB|TiB)")
_LIMIT_RE = re.compile(r"memory limit of [^(]*\((\d+) B\)")


def refusal_record(message: str, mesh: str, algorithm: str, size: int) -> dict[str, Any]:
    """The record of a refused frame from tetcast's message: the estimate as printed (to the
    printed precision: two decimals of GiB, one of MiB), the limit in bytes."""
    est = _ESTIMATE_RE.search(message)
    lim = _LIMIT_RE.search(message)
    return {
        "schema": REFUSAL_SCHEMA,
        "dataset": mesh,
        "algorithm": algorithm,
        "image": {"width": size, "height": size},
        "refused": {
            "message": message,
            "memory_estimate_bytes": int(float(est.group(1)) * _UNIT[est.group(2)]) if est else None,
            "estimate_precision": f"as printed by tetcast, in {est.group(2)}" if est else "no estimate in the message",
            "memory_limit_bytes": int(lim.group(1)) if lim else None,
        },
    }


def is_refusal(record: dict[str, Any]) -> bool:
    return record.get("schema") == REFUSAL_SCHEMA


def dataset_sha(input: Any) -> str:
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
