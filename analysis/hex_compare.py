"""The hexahedral grids as they are against their 5-tet split: results/tables/hex.{csv,md,tex}.

For each PLOT3D dataset (blunt, post, comb by default) the grid is loaded twice, as hexes
(``tetcast mesh plot3d --cells hex``) and split into 5 tets per hex (``--cells tets``, the thesis's
meshes), and each hex-capable renderer renders both with the dataset's own scene. Every image is
compared with ``reference`` on the hex mesh (the ground truth of the model that keeps the grid),
and with the reference on the same model (the renderer's own error). One row per (dataset,
renderer, model): cells, frame time (median of ``--repeats`` runs, wall and CPU), bytes (the
renderer's structures from ``--metrics``: all of them, and the view-independent ones), image error,
and for the split the ratios to the hex row. A run that fails is kept as a row with its reason.

    .venv/bin/python -m analysis.hex_compare --tetcast build/bin/tetcast --size 256

Runs are short but the reference is slow on post (one run per model). Timings on a shared machine
are noisy: compare the ratios within one run of this script.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Any

import pandas as pd

from analysis import atomic, image_error, provenance, registry, tables

REPO = Path(__file__).resolve().parent.parent
DEFAULT_RENDERERS = ("meray", "emeray", "vfray", "zsweep")
DEFAULT_DATASETS = ("blunt", "post", "comb")
MODELS = ("hex", "tets")  # tets: 5 per hex
MODEL_LABEL = {"hex": "hex grid", "tets": "5-tet split"}
# Reference renderings: label -> scene overrides.
REFERENCES = {"reference": [], "reference/linear": ["--set", "integrator=linear"]}


class RunFailed(Exception):
    pass


def run(cmd: list[str]) -> None:
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        tail = (p.stderr.strip().splitlines() or ["no message"])[-1]
        raise RunFailed(f"exit {p.returncode}: {tail}")


def build_mesh(tetcast: str, data_dir: Path, ds: registry.Dataset, model: str, out: Path) -> None:
    if out.exists():
        return
    b = ds.build
    if b["method"] != "plot3d":
        raise RunFailed(f"dataset {ds.name} is not a PLOT3D grid (build method {b['method']})")
    out.parent.mkdir(parents=True, exist_ok=True)
    cells = "hex" if model == "hex" else "tets"
    run([tetcast, "mesh", "plot3d", str(data_dir / ds.file(b["grid"]).path), str(data_dir / ds.file(b["solution"]).path),
         "--scalar", b["scalar"], "--cells", cells, "-o", str(out)])


def render(tetcast: str, mesh: Path, algorithm: str, scene: str, size: int, npy: Path, metrics: Path,
           extra: list[str]) -> dict[str, Any]:
    run([tetcast, "render", "--mesh", str(mesh), "--algorithm", algorithm, "--scene", scene, "--size", str(size),
         "--threads", "1", "--npy", str(npy), "--metrics", str(metrics), "--quiet", *extra])
    with open(metrics, encoding="utf-8") as f:
        return json.load(f)


def prepared_bytes(m: dict[str, Any]) -> int:
    """Bytes of the view-independent structures (built by Prepare, kept across frames)."""
    return sum(int(e["peak"]) for e in m["bytes"].values() if isinstance(e, dict) and not e.get("per_frame"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tetcast", default=str(REPO / "build" / "bin" / "tetcast"))
    ap.add_argument("--data-dir", default=os.environ.get("TETCAST_DATA_DIR", str(REPO.parent / "shared" / "datasets")))
    ap.add_argument("--registry", default=str(REPO / "configs" / "datasets.yaml"))
    ap.add_argument("--datasets", default=",".join(DEFAULT_DATASETS))
    ap.add_argument("--renderers", default=",".join(DEFAULT_RENDERERS))
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=3, help="runs per renderer and model (median frame time)")
    ap.add_argument("--work", default=str(REPO / "results" / "hex"), help="meshes, images and metrics")
    ap.add_argument("--out", default=str(REPO / "results" / "tables" / "hex"), help="table stem")
    a = ap.parse_args(argv)

    tetcast = str(Path(a.tetcast).resolve())
    data_dir = Path(a.data_dir)
    reg = registry.load_registry(a.registry)
    work = Path(a.work)
    renderers = [r for r in a.renderers.split(",") if r]
    rows: list[dict[str, Any]] = []
    for name in [d for d in a.datasets.split(",") if d]:
        ds = reg[name]
        digest = registry.dataset_digest((f.path, f.sha256 or "") for f in ds.files)
        prov = provenance.collect(REPO, f"analysis/hex_compare.py --size {a.size}", tetcast, digest).as_dict()
        meshes = {m: work / "meshes" / f"{name}-{m}.tcm" for m in MODELS}
        mesh_error: dict[str, str] = {}
        for model in MODELS:
            try:
                build_mesh(tetcast, data_dir, ds, model, meshes[model])
            except RunFailed as e:
                mesh_error[model] = f"mesh: {e}"
        # The references: the scene's own integrator, and the exact one (`linear`), with which the
        # two models' difference is their interpolation and geometry alone (the thesis's and Psi's
        # approximations depend on the segment lengths, which the split shortens).
        refs: dict[tuple[str, str], Path | None] = {}
        for label, extra in REFERENCES.items():
            for model in MODELS:
                refs[label, model] = None
                if model in mesh_error:
                    continue
                npy = work / "runs" / f"{name}-{model}-{label.replace('/', '-')}-{a.size}.npy"
                npy.parent.mkdir(parents=True, exist_ok=True)
                try:
                    render(tetcast, meshes[model], "reference", name, a.size, npy, npy.with_suffix(".json"), extra)
                    refs[label, model] = npy
                except RunFailed as e:
                    if label == "reference":
                        mesh_error.setdefault(model, f"reference: {e}")
        for label in list(REFERENCES) + renderers:
            algorithm = "reference" if label in REFERENCES else label
            extra = REFERENCES.get(label, [])
            ref_label = label if label in REFERENCES else "reference"
            hex_row: dict[str, Any] | None = None
            for model in MODELS:
                row: dict[str, Any] = {"dataset": name, "renderer": label, "model": MODEL_LABEL[model],
                                       "size": a.size}
                npy = work / "runs" / f"{name}-{model}-{label.replace('/', '-')}-{a.size}.npy"
                try:
                    if model in mesh_error:
                        raise RunFailed(mesh_error[model])
                    repeats = 1 if algorithm == "reference" else a.repeats
                    frames, cpus = [], []
                    for _ in range(repeats):
                        m = render(tetcast, meshes[model], algorithm, name, a.size, npy, npy.with_suffix(".json"),
                                   extra)
                        frames.append(float(m["time_s"]["frame"]))
                        cpus.append(float(m["time_s"].get("frame_cpu", float("nan"))))
                    row.update(
                        integrator=str(m["scene"].get("integrator", "")),
                        cells=int(m["mesh"].get("hexes", 0) or 0) + int(m["mesh"]["tets"]),
                        frame_s=statistics.median(frames),
                        frame_cpu_s=statistics.median(cpus),
                        runs=repeats,
                        bytes_total=int(m["bytes_total"]),
                        bytes_prepared=prepared_bytes(m),
                        segments=int(m["counts"]["face_crossings"]),
                        rays_lost=int(m["counts"]["rays_lost"]),
                    )
                    for ref_model, col in (("hex", "vs_ref_hex"), (model, "vs_ref_same")):
                        ref = refs.get((ref_label, ref_model))
                        if ref is None:
                            row[f"rmse_{col}_255"] = None
                            continue
                        e = image_error.compare_files(npy, ref)
                        row[f"rmse_{col}_255"] = e.rmse * 255
                        row[f"share_over_2_{col}"] = e.share_over_2
                        row[f"lost_{col}"] = e.lost
                    row["missing_reason"] = ""
                except RunFailed as e:
                    row["missing_reason"] = str(e)
                if model == "hex":
                    hex_row = row
                elif hex_row is not None and "bytes_total" in hex_row and "bytes_total" in row:
                    row["bytes_vs_hex"] = row["bytes_total"] / hex_row["bytes_total"]
                    row["prepared_vs_hex"] = row["bytes_prepared"] / max(hex_row["bytes_prepared"], 1)
                    row["time_vs_hex"] = row["frame_s"] / hex_row["frame_s"]
                    row["cpu_vs_hex"] = row["frame_cpu_s"] / hex_row["frame_cpu_s"]
                row.update(prov)
                rows.append(row)
                print(f"{name:6s} {algorithm:10s} {model:5s} "
                      + (f"{row['frame_s']:.3f} s  {row['bytes_total']:>11,d} B  rmse {row.get('rmse_vs_ref_hex_255')}"
                         if "frame_s" in row else row["missing_reason"]), file=sys.stderr)
    columns = ["dataset", "renderer", "model", "integrator", "size", "cells", "frame_s", "frame_cpu_s", "runs", "bytes_total",
               "bytes_prepared", "segments", "rays_lost", "rmse_vs_ref_hex_255", "share_over_2_vs_ref_hex",
               "lost_vs_ref_hex", "rmse_vs_ref_same_255", "share_over_2_vs_ref_same", "lost_vs_ref_same",
               "bytes_vs_hex", "prepared_vs_hex", "time_vs_hex", "cpu_vs_hex", "missing_reason", *provenance.FIELDS]
    df = pd.DataFrame(rows)
    for c in columns:
        if c not in df:
            df[c] = None
    df = df[columns]
    int_cols = ["size", "cells", "runs", "bytes_total", "bytes_prepared", "segments", "rays_lost", "lost_vs_ref_hex",
                "lost_vs_ref_same"]
    for c in int_cols:
        df[c] = df[c].astype("Int64")
    # The CSV keeps every column; the Markdown and LaTeX the ones a reader compares.
    short = ["dataset", "renderer", "model", "integrator", "cells", "frame_cpu_s", "bytes_total", "segments",
             "rmse_vs_ref_hex_255", "share_over_2_vs_ref_hex", "bytes_vs_hex", "cpu_vs_hex", "missing_reason"]
    caption = (f"Hexahedral grids as they are vs their 5-tet split ({a.size} x {a.size} pixels, one thread): "
               "median frame CPU time, renderer bytes (all structures, --metrics bytes_total), segments, and image "
               "error against the reference on the hex mesh (RMSE x 255, share of pixels over 2/255); "
               "reference/linear: the exact integrator, so that the split's error is the model's alone")
    stem = Path(a.out)
    commit = df["git_commit"].iloc[0] if len(df) else "unknown: no rows"
    note = (f"\n\nCommit {commit}, CPU {provenance.cpu_model()}, {provenance.now_utc()}; the CSV has every column "
            "and the provenance of each row.\n")
    atomic.write_text(stem.with_name(stem.name + ".csv"), tables.to_csv(df))
    atomic.write_text(stem.with_name(stem.name + ".md"), tables.to_markdown(df[short], caption).rstrip("\n") + note)
    atomic.write_text(stem.with_name(stem.name + ".tex"),
                      tables.to_latex(df, caption, "tab:hex", short[:-1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
