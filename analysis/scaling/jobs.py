"""The scaling stage's jobs: one measured frame, and one frame under Callgrind's cache simulation.

Every record is written under a temporary name and renamed when complete (analysis.atomic), so an
interrupted sweep resumes with only the unfinished cases, and a killed job leaves nothing under a
final name.
"""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Any

from analysis import atomic, callgrind
from analysis.scaling.settings import ScalingSettings
from analysis.stages import render

CALLGRIND_SCHEMA = "tetcast-scaling-callgrind/1"
# Callgrind's events summed into the table's miss counts (write misses count: a tet step writes
# its segment and the pixel).
D1_EVENTS = ("D1mr", "D1mw")
LL_EVENTS = ("DLmr", "DLmw")


def frame_path(results: str, mesh: str, algorithm: str, size: int) -> str:
    return os.path.join(results, "scaling", "frames", mesh, f"{algorithm}-{size}.json")


def callgrind_path(results: str, mesh: str, algorithm: str, size: int) -> str:
    return os.path.join(results, "scaling", "callgrind", mesh, f"{algorithm}-{size}.json")


def render_command(tetcast: str, p: ScalingSettings, mesh: str, algorithm: str, size: int, metrics: str,
                   threads: int | None = None) -> list[str]:
    """No image is written: at 16,384 pixels a side its PNG is a gigabyte, and the stage measures
    time and memory, which writing it does not enter. ``threads``: the stage's unless given."""
    cmd = [tetcast, "render", "--mesh", mesh, "--algorithm", algorithm, "--size", str(size),
           "--threads", str(threads or p.threads), "--scene", p.scene, "--quiet", "--metrics", metrics]  # fmt: skip
    return cmd + (["--memory-limit", p.memory_limit] if p.memory_limit else [])


def frame_job(tetcast: str, p: ScalingSettings, mesh_file: str, mesh: str, algorithm: str, size: int, out: str,
              log: str, provenance: dict[str, Any]) -> None:
    """One frame's metrics JSON with the workflow's provenance, or the refusal record of a frame
    refused by the memory limit (analysis.stages.render.refusal_record)."""
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    with atomic.atomic_path(out) as tmp:
        refusal = render.run_refusable(render_command(tetcast, p, mesh_file, algorithm, size, str(tmp)), log)
        if refusal is not None:
            record = render.refusal_record(refusal, mesh, algorithm, size)
        else:
            record = json.loads(Path(tmp).read_text(encoding="utf-8"))
        record["workflow_provenance"] = provenance
        atomic.write_text(tmp, json.dumps(record, indent=2) + "\n")


def callgrind_job(tetcast: str, p: ScalingSettings, mesh_file: str, mesh: str, algorithm: str, size: int, out: str,
                  log: str, provenance: dict[str, Any]) -> None:
    """Instructions and simulated D1/LL misses of one single-threaded frame (collection limited to the
    frame, cpp/src/measure/callgrind_region.h; the host's cache geometry). A refusal or failure is
    recorded as missing with its reason."""
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    record: dict[str, Any] = {"schema": CALLGRIND_SCHEMA, "dataset": mesh, "algorithm": algorithm, "size": size,
                              "scene": p.scene, "workflow_provenance": provenance}
    with tempfile.TemporaryDirectory(prefix="tetcast-scaling-") as tmp:
        cg, metrics = os.path.join(tmp, "callgrind.out"), os.path.join(tmp, "metrics.json")
        cmd = ["valgrind", "--tool=callgrind", "--cache-sim=yes", "--collect-atstart=no",
               f"--callgrind-out-file={cg}", *render_command(tetcast, p, mesh_file, algorithm, size, metrics, threads=1)]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        Path(log).parent.mkdir(parents=True, exist_ok=True)
        Path(log).write_text(" ".join(cmd) + "\n" + proc.stdout + proc.stderr, encoding="utf-8")
        if proc.returncode == render.EXIT_REFUSED:
            record["missing_reason"] = "refused by the memory limit: " + (proc.stderr.strip().splitlines() or [""])[-1]
        elif proc.returncode != 0 or not os.path.exists(cg) or not os.path.exists(metrics):
            last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
            record["missing_reason"] = f"tetcast under callgrind exited {proc.returncode}: {last}"
        else:
            m = json.loads(Path(metrics).read_text(encoding="utf-8"))
            data = callgrind.parse(cg)
            t = callgrind.totals(data)
            record.update(
                ir=int(t.get("Ir", 0)),
                d1_misses=sum(int(t.get(e, 0)) for e in D1_EVENTS),
                ll_misses=sum(int(t.get(e, 0)) for e in LL_EVENTS),
                tet_steps=int(m["counts"]["face_crossings"]),
                tets=int(m["mesh"]["tets"]),
                cache_geometry=callgrind.simulated_geometry(data),
            )
            if record["tet_steps"] <= 0 or record["ir"] <= 0:
                record["missing_reason"] = "no tet steps or no instructions collected"
    atomic.write_text(out, json.dumps(record, indent=2) + "\n")
