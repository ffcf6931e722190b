"""Stage "peers" (rules/peers.smk, `make peers`): the workflow's side of the peers. Where each file
goes, which jobs a config asks for, and the jobs that prepare the peers' inputs.

Outputs, under the results directory:
  peers/builds/authors-<size>.json          the authors' program built for that size, or why not
  peers/inputs/<dataset>/<dataset>.{off,con,extf,tf,lmt}   the authors' program's input files
  peers/inputs/<dataset>/<dataset>.vtk      the mesh for VTK (legacy VTK, written by tetcast)
  peers/reference/<dataset>-<size>.png      tetcast's exact reference renderer on the same scene
  peers/time/<dataset>-<size>-t<threads>.json  and  peers/time/<dataset>-<size>-t<threads>/*.png
                                            one timing job: every round of every participant, first images
  tables/peers.{csv,md,tex}, figures/peers.{pdf,png}
The programs it builds go to build-peers/ in the repository (ignored by git), never into results/.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from analysis.meshes import run_logged
from analysis.peers import authors_inputs, rounds, table
from analysis.peers.settings import PeerSettings
from analysis.provenance import not_applicable, unknown


def time_path(results: str, dataset: str, size: int, threads: int) -> str:
    return os.path.join(results, "peers", "time", f"{dataset}-{size}-t{threads}.json")


def build_status_path(results: str, size: int) -> str:
    return os.path.join(results, "peers", "builds", f"authors-{size}.json")


def inputs_dir(results: str, dataset: str) -> str:
    return os.path.join(results, "peers", "inputs", dataset)


def vtk_mesh_path(results: str, dataset: str) -> str:
    return os.path.join(inputs_dir(results, dataset), f"{dataset}.vtk")


def reference_path(results: str, dataset: str, size: int) -> str:
    return os.path.join(results, "peers", "reference", f"{dataset}-{size}.png")


def table_paths(results: str) -> list[str]:
    return ([os.path.join(results, "tables", f"peers.{e}") for e in ("csv", "md", "tex")]
            + [os.path.join(results, "figures", f"peers.{e}") for e in ("pdf", "png")])


def datasets(p: PeerSettings, available: set[str]) -> list[str]:
    """The stage's datasets whose meshes this run can make (a dataset without its raw files is skipped
    by the prepare stage with a notice)."""
    return [d for d in p.datasets if d in available or d.startswith("synth-")]


def time_inputs(p: PeerSettings, results: str, available: set[str]) -> list[str]:
    return [time_path(results, d, s, t) for d in datasets(p, available) for s in p.sizes for t in p.threads]


def reference_inputs(p: PeerSettings, results: str, available: set[str]) -> dict[tuple[str, int], str]:
    return {(d, s): reference_path(results, d, s) for d in datasets(p, available) for s in p.sizes}


def targets(p: PeerSettings, results: str, available: set[str]) -> list[str]:
    return table_paths(results) if p.enabled and datasets(p, available) else []


def write_inputs(tetcast: str, mesh: str, dataset: str, out_dir: str, log: str) -> None:
    """The authors' input files and the VTK mesh, from tetcast's mesh of ``dataset``."""
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    off = out / f".{dataset}.export.off"
    try:
        run_logged([tetcast, "mesh", "convert", mesh, "-o", str(off)], log)
        authors_inputs.write_inputs(off, out, dataset)
    finally:
        off.unlink(missing_ok=True)
    run_logged([tetcast, "mesh", "convert", mesh, "-o", str(out / f"{dataset}.vtk")], log)


def render_reference(tetcast: str, mesh: str, scene: str, size: int, threads: int, out: str, log: str) -> None:
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    run_logged([tetcast, "render", "--mesh", mesh, "--algorithm", "reference", "--scene", scene, "--size", str(size),
                "--threads", str(threads), "--image", out, "--quiet"], log)


def dataset_sha256(results: str, dataset: str) -> str:
    """The dataset's checksum recorded by the prepare stage."""
    if dataset.startswith("synth-"):
        return not_applicable("synthetic mesh")
    path = os.path.join(results, "prepare", "checksums", f"{dataset}.json")
    try:
        return str(json.loads(Path(path).read_text(encoding="utf-8"))["dataset_sha256"])
    except (OSError, KeyError, ValueError):
        return unknown(f"no checksum record {path}")


# --- the jobs, as rules/peers.smk calls them ----------------------------------------------------------

def build_job(p: PeerSettings, repo: str, size: int, output: str, log: str) -> None:
    rounds.build_authors(p, size, os.path.join(repo, "build-peers", "authors"),
                         os.path.join(repo, "build-peers", "authors-source"), output, log)


def time_job(p: PeerSettings, results: str, wildcards: Any, inputs: Any, output: str, log: str) -> None:
    dataset = wildcards.peer_dataset
    job = rounds.JobInputs(dataset=dataset, size=int(wildcards.peer_size), threads=int(wildcards.peer_threads),
                           tetcast=inputs.tool, mesh=inputs.mesh, authors_status=inputs.build,
                           authors_inputs=inputs_dir(results, dataset), vtk_mesh=vtk_mesh_path(results, dataset))
    rounds.run_job(p, job, output, log)


def table_job(p: PeerSettings, results: str, available: set[str], records: list[str], provenance_of: Any,
              output: Any, log: str) -> None:
    df = table.build_table(records, reference_inputs(p, results, available), provenance_of,
                           lambda d: dataset_sha256(results, d))
    table.write(df, output.csv[: -len(".csv")])
    table.figure(df, output.pdf[: -len(".pdf")])
    with open(log, "w", encoding="utf-8") as f:
        f.write(df.to_string() + "\n")
