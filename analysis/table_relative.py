"""Tables 7.2 to 7.5 of the thesis, ours beside the thesis's, in the thesis's layout: one row per
(dataset, image size); the base algorithm in absolute units (MiB or seconds), every other algorithm
as a percentage of the base (other / base x 100).

Columns, for base B and each other algorithm A:
  dataset size thesis_dataset | B_mb (or B_s) B_mb_thesis | A_pct A_pct_thesis ... |
  thesis_ocr (the thesis values of the row whose transcription is not clean: flag, OCR token, note) |
  source (what was measured: the memory ledger's bytes_total, or the time's source) |
  missing_reason (why any of our cells is empty) | provenance (of the base algorithm's frame)

Thesis values come from ``../shared/thesis/table_7_*.csv`` (the `value` column, the best reading;
OCR-suspect ones are listed in ``thesis_ocr``). Our datasets map to the thesis's rows through the
registry (``thesis_table_7_1``: our spx2 is the thesis's SPX). A dataset we could not measure (Delta
Wing: no files here) keeps its thesis values and gets the reason for our empty cells.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from analysis import provenance as prov
from analysis import tables
from analysis.measured import MIB

THESIS_ALGORITHM = {"VF-Ray": "vfray", "EVF-Ray": "evfray", "ME-Ray": "meray", "EME-Ray": "emeray",
                    "Bunyk": "bunyk", "ZSweep": "zsweep"}  # fmt: skip


@dataclass(frozen=True)
class Spec:
    table: str
    caption: str
    quantity: str  # "memory" or "time"
    base: str
    others: tuple[str, ...]
    thesis_file: str
    machine: str


SPECS = {
    "table_7_2": Spec("table_7_2", "Table 7.2: memory of VF-Ray (MiB) and of the others as % of VF-Ray", "memory",
                      "vfray", ("meray", "emeray", "bunyk", "zsweep"), "table_7_2_memory_vfray.csv", "Pentium IV"),
    "table_7_3": Spec("table_7_3", "Table 7.3: frame time of VF-Ray (s) and of the others as % of VF-Ray", "time",
                      "vfray", ("meray", "emeray", "bunyk", "zsweep"), "table_7_3_time_vfray.csv", "Pentium IV"),
    "table_7_4": Spec("table_7_4", "Table 7.4: memory of EVF-Ray (MiB) and of the others as % of EVF-Ray", "memory",
                      "evfray", ("vfray", "meray", "emeray", "bunyk"), "table_7_4_memory_evfray.csv", "Core 2 Duo"),
    "table_7_5": Spec("table_7_5", "Table 7.5: frame time of EVF-Ray (s) and of the others as % of EVF-Ray", "time",
                      "evfray", ("vfray", "meray", "emeray", "bunyk"), "table_7_5_time_evfray.csv", "Core 2 Duo"),
}  # fmt: skip


def base_column(spec: Spec) -> str:
    return f"{spec.base}_{'mb' if spec.quantity == 'memory' else 's'}"


def columns(spec: Spec) -> list[str]:
    cols = ["dataset", "size", "thesis_dataset", base_column(spec), base_column(spec) + "_thesis"]
    for a in spec.others:
        cols += [f"{a}_pct", f"{a}_pct_thesis"]
    return cols + ["thesis_ocr", "source", "missing_reason", *prov.FIELDS]


def load_thesis(path: str | os.PathLike[str]) -> pd.DataFrame:
    """The thesis CSV with our algorithm names (column ``alg``)."""
    df = pd.read_csv(path, dtype={"raw": str, "note": str, "ocr_flag": str})
    unknown = sorted(set(df["algorithm"]) - set(THESIS_ALGORITHM))
    if unknown:
        raise ValueError(f"{path}: unknown algorithm names {unknown}")
    df["alg"] = df["algorithm"].map(THESIS_ALGORITHM)
    return df


def _value(m: pd.DataFrame, alg: str, column: str) -> float | None:
    r = m[m["algorithm"] == alg]
    if r.empty:
        return None
    v = r.iloc[0][column]
    return None if tables.is_missing(v) else float(v)


def value_column(spec: Spec, m: pd.DataFrame) -> tuple[str, str]:
    """(column, source) of a row: memory, or the bench medians when every algorithm of the row that
    was measured has one, else every algorithm's single render frame, so that a row's ratios
    compare like with like (a warm median against a cold single frame would not)."""
    if spec.quantity == "memory":
        return "memory_bytes", "memory ledger bytes_total, MiB"
    algs = m[m["algorithm"].isin([spec.base, *spec.others])]
    if not algs.empty and algs["bench_time_s"].notna().all():
        n = int(algs["repetitions"].min())
        return "bench_time_s", f"bench median of {n} (every algorithm)"
    if algs["bench_time_s"].notna().any():
        return "render_time_s", "render: one frame each (bench medians not available for every algorithm of the row)"
    return "render_time_s", "render: one frame each"


def build(
    spec: Spec,
    measured: pd.DataFrame,
    rows: Sequence[tuple[str, int]],
    thesis_names: Mapping[str, str | None],
    missing: Mapping[str, str],
    thesis_csv: str | os.PathLike[str] | None,
    run_provenance: prov.Provenance,
    configured_algorithms: Sequence[str],
) -> pd.DataFrame:
    """``measured``: analysis.measured.load(); ``rows``: (dataset, size) in order; ``thesis_names``:
    our dataset -> the thesis's row label (None: not in the thesis); ``missing``: datasets not
    measured and why; ``configured_algorithms``: the config's, to say why an algorithm is absent."""
    thesis = None
    thesis_note = None
    if thesis_csv is not None and Path(thesis_csv).is_file():
        thesis = load_thesis(thesis_csv)
    else:
        thesis_note = f"thesis table not found at {thesis_csv}"
    out = []
    bcol = base_column(spec)
    for dataset, size in rows:
        row: dict[str, object] = {c: pd.NA for c in columns(spec)}
        row.update(dataset=dataset, size=size)
        label = thesis_names.get(dataset)
        row["thesis_dataset"] = label if label else pd.NA
        reasons: list[str] = []
        ocr: list[str] = []
        m = measured[(measured["mesh"] == dataset) & (measured["size"] == size)]
        if dataset in missing:
            reasons.append(f"{dataset} not measured: {missing[dataset]}")
        column, source = value_column(spec, m)
        base = _value(m, spec.base, column)
        if base is not None:
            row[bcol] = base / MIB if spec.quantity == "memory" else base
            b = m[m["algorithm"] == spec.base].iloc[0]
            for k in prov.FIELDS:
                row[k] = b[k]
            row["source"] = source
        else:
            for k, v in run_provenance.as_dict().items():
                row[k] = v
            if dataset not in missing:
                reasons.append(_why_absent(spec.base, configured_algorithms, dataset, size, m))
        for a in spec.others:
            v = _value(m, a, column)
            if v is not None and base:
                row[f"{a}_pct"] = round(100.0 * v / base, 1)
            elif dataset not in missing and base is not None:
                reasons.append(_why_absent(a, configured_algorithms, dataset, size, m))
        if thesis is not None and label:
            t = thesis[(thesis["dataset"] == label) & (thesis["resolution"] == size)]
            for r in t.itertuples():
                col = bcol if r.alg == spec.base else f"{r.alg}_pct"
                if col + "_thesis" in row and not pd.isna(r.value):
                    row[col + "_thesis"] = float(r.value)
                if r.ocr_flag != "ok":
                    ocr.append(f"{r.algorithm}: {r.ocr_flag} (OCR '{r.raw}'; {r.note})")
            if t.empty:
                reasons.append(f"no thesis row {label} {size}")
        elif not label:
            reasons.append("not in the thesis")
        elif thesis_note:
            reasons.append(thesis_note)
        row["thesis_ocr"] = "; ".join(ocr) if ocr else ("ok" if label and thesis is not None else pd.NA)
        row["missing_reason"] = "; ".join(dict.fromkeys(reasons)) if reasons else pd.NA
        out.append(row)
    df = pd.DataFrame(out, columns=columns(spec))
    df["size"] = df["size"].astype("Int64")
    for c in df.columns:
        if c == bcol or c.endswith("_pct") or c.endswith("_thesis"):
            if c != "thesis_ocr":
                df[c] = pd.to_numeric(df[c], errors="coerce").astype("Float64")
    return df


def _why_absent(alg: str, configured: Sequence[str], dataset: str, size: int, m: pd.DataFrame | None = None) -> str:
    if alg not in configured:
        return f"{alg} not measured: not in the config's algorithms"
    refused = m[(m["algorithm"] == alg) & m["refused"].notna()] if m is not None and "refused" in m else None
    if refused is not None and not refused.empty:
        return f"{alg} {dataset} {size}: refused by the memory limit (estimate in the memory table)"
    return f"{alg} {dataset} {size}: no measurement"


def write(spec: Spec, df: pd.DataFrame, stem: str | os.PathLike[str]) -> None:
    bcol = base_column(spec)
    latex = ["dataset", "size", bcol, bcol + "_thesis"] + [c for a in spec.others for c in (f"{a}_pct", f"{a}_pct_thesis")]
    note = f" (thesis: {spec.machine}; ours: this host; columns marked thesis are the thesis's)"
    out = df.copy()
    if spec.quantity == "memory":
        out[bcol] = out[bcol].round(3)
    tables.write_table(out, stem, caption=spec.caption + note, label=f"tab:{spec.table}", latex_columns=latex)
