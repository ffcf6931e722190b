"""The scaling tables: one row per (mesh, algorithm, size), and the exponents fitted to them.

Frame time grows as a power of the work, ``time ~ c * x**k`` (the frame's CPU time on one thread,
which the load of a shared machine does not stretch; its wall time on more), with ``x`` the pixels (at a fixed
mesh) or the tets (at a fixed image). ``k`` is the least-squares slope of log time on log ``x``
over the sweep's points; its spread is the range of the slopes between neighbouring points, which
says whether one exponent describes the sweep at all (a renderer whose cost changes regime as the
mesh outgrows the cache has a wide one).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from analysis import tables
from analysis.provenance import FIELDS
from analysis.scaling import jobs
from analysis.scaling.settings import ScalingSettings
from analysis.stages import render

COLUMNS = ("dataset", "tets", "size", "algorithm", "threads", "frame_s", "frame_cpu_s", "steps", "steps_per_s", "bytes_total",
           "bytes_per_tet", "bytes_per_pixel", "peak_rss_bytes", "ir_per_step", "d1_misses_per_step",
           "ll_misses_per_step", "load_s", "preprocess_s", "memory_estimate_bytes", "status", "missing_reason")
LATEX_COLUMNS = ("dataset", "tets", "size", "algorithm", "frame_s", "steps_per_s", "bytes_per_tet", "peak_rss_bytes",
                 "status")
FIT_COLUMNS = ("algorithm", "against", "dataset", "fixed", "time", "points", "x_min", "x_max", "exponent", "spread_min",
               "spread_max", "steps_per_s_max_over_min", "missing_reason")
MIN_FIT_POINTS = 3


class ScalingInputError(ValueError):
    """A measurement file does not have what the table needs."""


def _read(path: str) -> dict[str, Any]:
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as e:
        raise ScalingInputError(f"{path}: cannot read the record ({e})") from None


def _frame_row(rec: dict[str, Any]) -> dict[str, Any]:
    if render.is_refusal(rec):
        est = rec["refused"].get("memory_estimate_bytes")
        return {"status": "refused", "memory_estimate_bytes": est,
                "missing_reason": "refused before it allocated: " + rec["refused"]["message"]}
    counts, times, rss = rec["counts"], rec["time_s"], rec.get("peak_rss_bytes", {})
    size = int(rec["image"]["width"])
    frame_s, steps = float(times["frame"]), int(counts["face_crossings"])
    tets = int(rec["mesh"]["tets"])
    peaks = [int(v) for k, v in rss.items() if k != "reset_supported" and isinstance(v, (int, float))]
    bytes_total = int(rec["bytes_total"])
    return {
        "tets": tets, "frame_s": frame_s, "frame_cpu_s": times.get("frame_cpu"), "steps": steps,
        "steps_per_s": steps / frame_s if frame_s > 0 else None,
        "bytes_total": bytes_total,
        "bytes_per_tet": bytes_total / tets if tets else None,
        "bytes_per_pixel": bytes_total / (size * size),
        "peak_rss_bytes": max(peaks) if peaks else None,
        "load_s": times.get("load"), "preprocess_s": times.get("preprocess"),
        "memory_estimate_bytes": rec.get("memory_estimate_bytes"), "status": "measured", "missing_reason": None,
    }


def build_table(p: ScalingSettings, cases: Iterable[tuple[str, str, int]], frame_files: dict[tuple[str, str, int], str],
                callgrind_files: Sequence[str], tets_of: dict[str, int]) -> pd.DataFrame:
    """``cases``: every (mesh, algorithm, size) of the sweep, run or not; ``frame_files`` the records of
    those that ran; ``tets_of`` each mesh's tet count (for the rows of cases not run)."""
    cg: dict[tuple[str, str, int], dict[str, Any]] = {}
    for f in callgrind_files:
        r = _read(f)
        cg[(r["dataset"], r["algorithm"], int(r["size"]))] = r
    rows = []
    cases = list(cases)
    case_set = set(cases)
    for mesh, algo, size in cases:
        row: dict[str, Any] = {"dataset": mesh, "tets": tets_of.get(mesh), "size": size, "algorithm": algo,
                               "threads": p.threads}
        path = frame_files.get((mesh, algo, size))
        if path is None:
            row.update(status="not run", missing_reason=p.skip_reason(algo, size) or "not run")
        else:
            rec = _read(path)
            row.update(_frame_row(rec))
            row.update({k: rec.get("workflow_provenance", {}).get(k) for k in FIELDS})
        _add_callgrind(row, cg.get((mesh, algo, size)))
        rows.append(row)
    for (mesh, algo, size), r in cg.items():
        if (mesh, algo, size) not in case_set:
            row = {"dataset": mesh, "tets": r.get("tets", tets_of.get(mesh)), "size": size, "algorithm": algo,
                   "threads": 1, "status": "callgrind only"}
            _add_callgrind(row, r)
            row.update({k: r.get("workflow_provenance", {}).get(k) for k in FIELDS})
            rows.append(row)
    df = pd.DataFrame(rows)
    cols = [c for c in COLUMNS if c in df.columns] + [c for c in FIELDS if c in df.columns]
    df = df.reindex(columns=cols + [c for c in df.columns if c not in cols])
    return df.sort_values(["algorithm", "dataset", "size"], kind="stable").reset_index(drop=True)


def _add_callgrind(row: dict[str, Any], r: dict[str, Any] | None) -> None:
    if r is None:
        return
    if r.get("missing_reason"):
        extra = f"callgrind: {r['missing_reason']}"
        row["missing_reason"] = f"{row['missing_reason']}; {extra}" if row.get("missing_reason") else extra
        return
    steps = r["tet_steps"]
    row["ir_per_step"] = r["ir"] / steps
    row["d1_misses_per_step"] = r["d1_misses"] / steps
    row["ll_misses_per_step"] = r["ll_misses"] / steps


def power_fit(xs: Sequence[float], ys: Sequence[float]) -> tuple[float, float, float]:
    """(exponent, least and greatest slope between neighbouring points) of ``y ~ c x**k``; the
    points are sorted by ``x`` and must be positive and at least two."""
    pts = sorted(zip(xs, ys))
    if len(pts) < 2 or any(x <= 0 or y <= 0 for x, y in pts):
        raise ValueError("a power fit needs at least two points with positive values")
    lx = [math.log(x) for x, _ in pts]
    ly = [math.log(y) for _, y in pts]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    if sxx == 0:
        raise ValueError("a power fit needs at least two distinct x values")
    k = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx
    local = [(ly[i + 1] - ly[i]) / (lx[i + 1] - lx[i]) for i in range(len(pts) - 1) if lx[i + 1] != lx[i]]
    return k, min(local), max(local)


def fits(p: ScalingSettings, df: pd.DataFrame, base_of: Mapping[str, str]) -> pd.DataFrame:
    """Per algorithm: time against pixels for each mesh of ``image_meshes``, and time against tets for
    each family of ``meshes`` (a dataset and the meshes refined from it; ``base_of`` maps a mesh to
    the dataset it refines, from the registry), at ``mesh_size``."""
    measured = df[df["status"] == "measured"] if "status" in df.columns else df.iloc[0:0]
    out = []
    families = mesh_families(p.meshes, base_of)
    for algo in p.algorithms:
        for mesh in p.image_meshes:
            pts = measured[(measured["algorithm"] == algo) & (measured["dataset"] == mesh) & measured["size"].isin(p.sizes)]
            out.append(_fit_row(algo, "pixels", mesh, f"mesh {mesh}", pts, pts["size"].astype(float) ** 2, p.threads))
        for family, members in families.items():
            pts = measured[(measured["algorithm"] == algo) & measured["dataset"].isin(members) & (measured["size"] == p.mesh_size)]
            out.append(_fit_row(algo, "tets", family, f"{p.mesh_size} pixels a side", pts, pts["tets"].astype(float),
                                p.threads))
    return pd.DataFrame(out, columns=list(FIT_COLUMNS))


def _fit_row(algo: str, against: str, dataset: str, fixed: str, pts: pd.DataFrame, xs: pd.Series,
             threads: int) -> dict[str, Any]:
    row: dict[str, Any] = {"algorithm": algo, "against": against, "dataset": dataset, "fixed": fixed,
                           "points": len(pts)}
    if len(pts) < MIN_FIT_POINTS:
        row["missing_reason"] = f"{len(pts)} measured points, a fit needs {MIN_FIT_POINTS}"
        return row
    # One thread: the frame's CPU time, which the load of a shared machine does not stretch as it
    # stretches the wall time (a frame waiting for a core); more threads: the wall time.
    col = "frame_cpu_s" if threads == 1 and "frame_cpu_s" in pts and pts["frame_cpu_s"].notna().all() else "frame_s"
    row["time"] = col
    k, lo, hi = power_fit(list(xs), list(pts[col].astype(float)))
    rates = pts["steps_per_s"].astype(float)
    row.update(x_min=float(xs.min()), x_max=float(xs.max()), exponent=k, spread_min=lo, spread_max=hi,
               steps_per_s_max_over_min=float(rates.max() / rates.min()) if rates.min() > 0 else None)
    return row


def mesh_families(meshes: Sequence[str], base_of: Mapping[str, str]) -> dict[str, list[str]]:
    """Meshes grouped by the dataset they are refined from (``spx``, ``spx-r1`` and ``spx2`` are the
    family ``spx``); a mesh that refines nothing is its own family's root."""
    out: dict[str, list[str]] = {}
    for m in meshes:
        root = m
        while root in base_of and base_of[root] != root:
            root = base_of[root]
        out.setdefault(root, []).append(m)
    return out


def write(df: pd.DataFrame, fit_df: pd.DataFrame, stem: str, fit_stem: str) -> None:
    tables.write_table(df, stem, caption="Frame time and memory as the mesh and the image grow: one frame per "
                       "(mesh, renderer, size), tet steps a second, bytes of the renderer's structures a tet and a "
                       "pixel, peak RSS, and Callgrind's instructions and simulated misses a tet step",
                       label="tab:scaling", latex_columns=[c for c in LATEX_COLUMNS if c in df.columns])
    tables.write_table(fit_df, fit_stem, caption="Exponent k of frame time ~ x^k against pixels (fixed mesh) and "
                       "against tets (fixed image), with the least and greatest slope between neighbouring "
                       "points, and the spread of tet steps a second (greatest over least)",
                       label="tab:scaling_fits")
