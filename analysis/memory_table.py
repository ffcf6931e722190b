"""The memory of every measured frame, one row per (dataset, algorithm, size, subset): the memory
ledger's bytes (the thesis's memory figures), the process's peak RSS during the frame, tetcast's
estimate made before the frame, and, for the VF family, the peak of the computed-faces list.

This is where the memory claims read their numbers, including those of frames this machine did not
render: a frame refused by the render stage's memory limit has no ledger, and its row carries the
estimate instead, with ``memory_basis`` saying so; ``memory_mb`` is the ledger's MiB where there is
one, else that estimate. The 32-face subset (scene key ``visible_face_subset``) comes from the bench
stage's ``faces32`` cases, whose counters carry the same ledger (``bytes/<structure>``) but no RSS.

Columns: dataset size algorithm subset memory_mb memory_basis ledger_mb estimate_mb peak_rss_mb
computed_faces_bytes source missing_reason, provenance.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import pandas as pd

from analysis import measured, provenance as prov, tables
from analysis.measured import MIB

COLUMNS = ["dataset", "size", "algorithm", "subset", "memory_mb", "memory_basis", "ledger_mb", "estimate_mb",
           "peak_rss_mb", "computed_faces_bytes", "source", "missing_reason", *prov.FIELDS]  # fmt: skip
LEDGER, ESTIMATE = "ledger", "estimate (frame refused by the memory limit)"
COMPUTED_FACES = "computed_faces"  # the ledger's name of EVF-Ray's and VF-Ray's computedFaces


def _mb(b: Any) -> Any:
    return pd.NA if b is None or tables.is_missing(b) else float(b) / MIB


def render_row(record: Mapping[str, Any]) -> dict[str, Any]:
    """A row from a render metrics JSON or a refusal record (analysis.stages.render)."""
    from analysis.stages.render import is_refusal

    row: dict[str, Any] = dict.fromkeys(COLUMNS, pd.NA)
    row.update(dataset=record["dataset"], algorithm=record["algorithm"], size=int(record["image"]["width"]),
               subset="whole", **measured.row_provenance(record))  # fmt: skip
    if is_refusal(record):
        r = record["refused"]
        row.update(estimate_mb=_mb(r.get("memory_estimate_bytes")), memory_basis=ESTIMATE,
                   source=f"render: refused ({r.get('estimate_precision', 'estimate')})",
                   missing_reason=f"no ledger or RSS: {r['message']}")  # fmt: skip
        row["memory_mb"] = row["estimate_mb"]
        return row
    faces = (record.get("bytes") or {}).get(COMPUTED_FACES, {}).get("peak")
    row.update(ledger_mb=_mb(record["bytes_total"]), estimate_mb=_mb(record.get("memory_estimate_bytes")),
               peak_rss_mb=_mb(record["peak_rss_bytes"]["frame"]), memory_basis=LEDGER,
               computed_faces_bytes=faces if faces is not None else pd.NA,
               source="render: memory ledger bytes_total, VmHWM of the frame")  # fmt: skip
    row["memory_mb"] = row["ledger_mb"]
    if record.get("memory_estimate_bytes") is None:
        row["missing_reason"] = "estimate not recorded by this tetcast"
    return row


def bench_row(data: Mapping[str, Any]) -> dict[str, Any] | None:
    """A row from a bench JSON of the 32-face subset (the whole volume's memory is the render
    stage's): the ledger of its first repetition, which every repetition repeats."""
    case = data.get("workflow_case", {})
    if case.get("subset", "whole") == "whole":
        return None
    runs = [b for b in data.get("benchmarks", []) if b.get("run_type", "iteration") == "iteration"]
    if not runs:
        return None
    b = runs[0]
    row: dict[str, Any] = dict.fromkeys(COLUMNS, pd.NA)
    p = measured.row_provenance(data)
    row.update(dataset=case.get("mesh"), algorithm=case.get("algorithm"), size=int(case.get("size", -1)),
               subset=case.get("subset"), ledger_mb=_mb(b.get("bytes_total")), memory_basis=LEDGER,
               computed_faces_bytes=b.get(f"bytes/{COMPUTED_FACES}", pd.NA),
               source="bench: memory ledger of the first repetition (counters bytes/<structure>)",
               missing_reason="bench records no peak RSS or estimate", **p)  # fmt: skip
    row["memory_mb"] = row["ledger_mb"]
    return row


def build(
    metric_files: Iterable[str],
    bench_files: Iterable[str],
    expected: Sequence[tuple[str, str, int]],
    missing: Mapping[str, str],
    run_provenance: prov.Provenance,
) -> pd.DataFrame:
    """``expected``: the render stage's (dataset, algorithm, size) cases in order, including those
    of datasets not measured (``missing``: dataset -> why), which get a marked row."""
    rows: dict[tuple[str, str, int, str], dict[str, Any]] = {}
    for p in metric_files:
        r = render_row(measured.load_json(p))
        rows[(r["dataset"], r["algorithm"], r["size"], "whole")] = r
    for p in bench_files:
        r = bench_row(measured.load_json(p))
        if r is not None:
            rows[(r["dataset"], r["algorithm"], r["size"], r["subset"])] = r
    out = []
    for d, a, z in expected:
        key = (d, a, z, "whole")
        if key in rows:
            out.append(rows.pop(key))
            continue
        row: dict[str, Any] = dict.fromkeys(COLUMNS, pd.NA)
        row.update(dataset=d, algorithm=a, size=z, subset="whole", **run_provenance.as_dict())
        row["missing_reason"] = f"{d} not measured: {missing[d]}" if d in missing else f"{a} {d} {z}: no measurement"
        out.append(row)
    out += [rows[k] for k in sorted(rows, key=lambda k: (k[3], k[0], k[1], k[2]))]
    df = pd.DataFrame(out, columns=COLUMNS)
    df["size"] = df["size"].astype("Int64")
    for c in ("memory_mb", "ledger_mb", "estimate_mb", "peak_rss_mb", "computed_faces_bytes"):
        df[c] = pd.to_numeric(df[c], errors="coerce").astype("Float64")
    return df


def write(df: pd.DataFrame, stem: str | os.PathLike[str]) -> None:
    out = df.copy()
    for c in ("memory_mb", "ledger_mb", "estimate_mb", "peak_rss_mb"):
        out[c] = out[c].round(3)
    tables.write_table(out, stem, caption="Memory of every measured frame: ledger, estimate, peak RSS (MiB)",
                       label="tab:memory",
                       latex_columns=["dataset", "size", "algorithm", "subset", "memory_mb", "memory_basis", "peak_rss_mb"])  # fmt: skip
