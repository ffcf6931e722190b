"""Cache miss rates of whole frames under Callgrind, one row per (algorithm, size, geometry): the
frame's data reads and their misses in D1 and in the last level, as a share of the frame's data
reads. Section 7.4 of the thesis compares VF-Ray's miss rate ("near 0%") with ME-Ray's ("about
1.9%") without saying which cache level it means, so both levels are given.

The frame is the renderer's Render, inclusive (the valgrind stage's ``Frame``), over the whole
volume: the preprocessing and the program around the frame are left out, as the thesis's
per-function tables leave them out of VF.

Columns: algorithm size geometry dr d1mr dlmr d1_read_miss_pct ll_read_miss_pct source
missing_reason, provenance.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from analysis import provenance as prov
from analysis import tables

COLUMNS = ["algorithm", "size", "geometry", "dr", "d1mr", "dlmr", "d1_read_miss_pct", "ll_read_miss_pct", "source",
           "missing_reason", *prov.FIELDS]  # fmt: skip


def build(
    runs: Mapping[tuple[str, int, str, str], Mapping[str, Any]],
    algorithms: Sequence[str],
    sizes: Sequence[int],
    geometries: Sequence[str],
    missing: Mapping[str, str],
    run_provenance: prov.Provenance,
) -> pd.DataFrame:
    """``runs``: {(algorithm, size, subset, geometry): valgrind JSON}; ``missing``:
    "algorithm/subset/geometry" -> why it was not run."""
    rows = []
    for a in algorithms:
        for g in geometries:
            for z in sizes:
                row: dict[str, Any] = dict.fromkeys(COLUMNS, pd.NA)
                row.update(algorithm=a, size=z, geometry=g)
                run = runs.get((a, z, "whole", g))
                if run is None:
                    row["missing_reason"] = missing.get(f"{a}/whole/{g}", f"no Callgrind run of {a} at {z} ({g} geometry)")
                    row.update(run_provenance.as_dict())
                    rows.append(row)
                    continue
                frame = run["functions"]["Frame"]["incl"]
                dr, d1, ll = (frame.get(e) for e in ("Dr", "D1mr", "DLmr"))
                row.update(dr=dr, d1mr=d1, dlmr=ll, source=f"Callgrind, {run.get('mesh', '?')}: Render inclusive")
                if dr:
                    row["d1_read_miss_pct"] = round(100.0 * d1 / dr, 4) if d1 is not None else pd.NA
                    row["ll_read_miss_pct"] = round(100.0 * ll / dr, 4) if ll is not None else pd.NA
                else:
                    row["missing_reason"] = "the frame recorded no data reads"
                p = run.get("provenance", {})
                for k in prov.FIELDS:
                    row[k] = p.get(k, prov.unknown("not recorded"))
                rows.append(row)
    df = pd.DataFrame(rows, columns=COLUMNS)
    df["size"] = df["size"].astype("Int64")
    for c in ("dr", "d1mr", "dlmr"):
        df[c] = pd.to_numeric(df[c], errors="coerce").astype("Int64")
    for c in ("d1_read_miss_pct", "ll_read_miss_pct"):
        df[c] = pd.to_numeric(df[c], errors="coerce").astype("Float64")
    return df


def write(df: pd.DataFrame, stem: str | os.PathLike[str]) -> None:
    tables.write_table(df, stem, caption="Frame miss rates under Callgrind: D1 and last-level data read misses, % of data reads",
                       label="tab:miss_rates",
                       latex_columns=["algorithm", "size", "geometry", "d1_read_miss_pct", "ll_read_miss_pct"])  # fmt: skip
