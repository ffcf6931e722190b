"""Our measurements as one tidy frame: one row per (mesh, algorithm, size) with the frame's memory
and time, from the render stage's metrics JSON and, when there is one, the bench stage's median.

Columns: ``mesh algorithm size memory_bytes peak_rss_bytes time_s time_source time_q1_s time_q3_s
repetitions face_crossings rays`` plus the provenance fields (``analysis.provenance.FIELDS``).

- ``memory_bytes`` is ``bytes_total`` of the metrics JSON: the exact logical bytes of the
  algorithm's data structures at their peaks (docs/metrics.md), without tetcast's float frame buffer.
- ``refused`` is tetcast's message for a frame it refused under the render stage's memory limit
  (its measurements are then empty; the estimate is in the memory table), else empty.
- ``time_s`` is the median frame time of ``tetcast-bench`` where the bench stage ran the case
  (``time_source`` "bench median of N"), else the single frame of ``tetcast render``; both are also
  kept apart (``bench_time_s``, ``render_time_s``) so that a table can compare like with like.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping
from typing import Any

import pandas as pd

from analysis import provenance as prov

COLUMNS = ["mesh", "algorithm", "size", "memory_bytes", "peak_rss_bytes", "time_s", "time_source", "time_q1_s",
           "time_q3_s", "repetitions", "render_time_s", "bench_time_s", "face_crossings", "rays", "refused",
           *prov.FIELDS]  # fmt: skip
MIB = 1024 * 1024


def load_json(path: str | os.PathLike[str]) -> dict[str, Any]:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON ({e})") from None


def row_provenance(m: Mapping[str, Any]) -> dict[str, str]:
    """The workflow's provenance of a metrics JSON; the mesh checksum stands in for the dataset's
    when the workflow did not record one (a synthetic mesh)."""
    p = dict(m.get("workflow_provenance") or {})
    out = {k: p.get(k, prov.unknown("not recorded")) for k in prov.FIELDS}
    if str(out["dataset_sha256"]).startswith(("n/a", "unknown")) and m.get("mesh", {}).get("sha256"):
        out["dataset_sha256"] = f"{out['dataset_sha256']}; mesh sha256 {m['mesh']['sha256']}"
    return out


def refused_row(record: Mapping[str, Any]) -> dict[str, Any]:
    """A frame the render stage's memory limit refused: no measurement, the refusal as the reason."""
    row: dict[str, Any] = dict.fromkeys(COLUMNS, pd.NA)
    row.update(mesh=record["dataset"], algorithm=record["algorithm"], size=int(record["image"]["width"]),
               refused=str(record["refused"]["message"]), **row_provenance(record))  # fmt: skip
    return row


def frame_row(metrics: Mapping[str, Any], path: str = "") -> dict[str, Any]:
    from analysis.stages.render import is_refusal

    if is_refusal(metrics):
        return refused_row(metrics)
    try:
        return {
            "mesh": metrics["dataset"],
            "algorithm": metrics["algorithm"],
            "size": int(metrics["image"]["width"]),
            "memory_bytes": int(metrics["bytes_total"]),
            "peak_rss_bytes": int(metrics["peak_rss_bytes"]["frame"]),
            "time_s": float(metrics["time_s"]["frame"]),
            "time_source": "render: one frame",
            "time_q1_s": pd.NA,
            "time_q3_s": pd.NA,
            "repetitions": 1,
            "render_time_s": float(metrics["time_s"]["frame"]),
            "bench_time_s": pd.NA,
            "face_crossings": int(metrics["counts"]["face_crossings"]),
            "rays": int(metrics["counts"]["rays"]),
            "refused": pd.NA,
            **row_provenance(metrics),
        }
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"{path or 'metrics JSON'}: not a tetcast-metrics/1 record (missing or bad {e})") from None


def bench_median(data: Mapping[str, Any], path: str = "") -> tuple[float, float, float, int]:
    from analysis.stages.bench import median_frame_seconds

    try:
        return median_frame_seconds(dict(data))
    except (KeyError, ValueError) as e:
        raise ValueError(f"{path or 'bench JSON'}: no frame times ({e})") from None


def load(metric_files: Iterable[str], bench_files: Iterable[str] = ()) -> pd.DataFrame:
    """The tidy frame of the given render metrics, with bench medians (whole-volume cases) replacing
    the single-frame times where present."""
    rows = {}
    for p in metric_files:
        r = frame_row(load_json(p), str(p))
        rows[(r["mesh"], r["algorithm"], r["size"])] = r
    for p in bench_files:
        data = load_json(p)
        case = data.get("workflow_case", {})
        if case.get("subset", "whole") != "whole":
            continue
        key = (case.get("mesh"), case.get("algorithm"), int(case.get("size", -1)))
        if key not in rows:
            continue
        med, q1, q3, n = bench_median(data, str(p))
        rows[key].update(time_s=med, time_q1_s=q1, time_q3_s=q3, repetitions=n, time_source=f"bench median of {n}",
                         bench_time_s=med)  # fmt: skip
    df = pd.DataFrame(list(rows.values()), columns=COLUMNS)
    for c in ("size", "memory_bytes", "peak_rss_bytes", "repetitions", "face_crossings", "rays"):
        df[c] = df[c].astype("Int64")
    for c in ("time_s", "time_q1_s", "time_q3_s", "render_time_s", "bench_time_s"):
        df[c] = pd.to_numeric(df[c], errors="coerce").astype("Float64")
    return df


def bench_times(bench_files: Iterable[str]) -> pd.DataFrame:
    """Every bench case (both subsets): mesh, algorithm, size, subset, time_s (median), q1, q3, n."""
    rows = []
    for p in bench_files:
        data = load_json(p)
        case = data.get("workflow_case", {})
        med, q1, q3, n = bench_median(data, str(p))
        rows.append({"mesh": case.get("mesh"), "algorithm": case.get("algorithm"), "size": int(case.get("size", -1)),
                     "subset": case.get("subset", "whole"), "time_s": med, "time_q1_s": q1, "time_q3_s": q3,
                     "repetitions": n})  # fmt: skip
    return pd.DataFrame(rows, columns=["mesh", "algorithm", "size", "subset", "time_s", "time_q1_s", "time_q3_s", "repetitions"])
