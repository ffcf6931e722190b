"""Stage "tables" (rules/tables.smk): the thesis's tables next to ours, from the other stages'
tidy results.

Outputs, under the results directory:
  tables/table_7_1.{csv,md,tex}   dataset sizes (analysis/table_7_1.py)
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from analysis import table_7_1
from analysis.provenance import not_applicable
from analysis.stages import prepare
from analysis.workflow import Context

EXTENSIONS = ("csv", "md", "tex")


def table_path(ctx: Context, table: str, ext: str) -> str:
    return ctx.settings.result("tables", f"{table}.{ext}")


def targets(ctx: Context) -> list[str]:
    return [table_path(ctx, t, ext) for t in ctx.settings.tables for ext in EXTENSIONS]


def thesis_table_7_1(ctx: Context) -> Path:
    return ctx.settings.thesis_dir / "table_7_1_datasets.csv"


def table_7_1_inputs(ctx: Context) -> dict[str, list[str]]:
    """The info JSON of every available dataset, and the thesis table when it is there (without it
    the thesis columns are empty, with the reason)."""
    thesis = thesis_table_7_1(ctx)
    return {
        "infos": [prepare.info_path(ctx, d) for d in ctx.plan.available],
        "thesis": [str(thesis)] if thesis.is_file() else [],
    }


def table_7_1_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    df = table_7_1.write_table_7_1(
        ctx.registry,
        ctx.settings.datasets,
        dict(zip(ctx.plan.available, input.infos)),
        ctx.plan.reasons,
        thesis_table_7_1(ctx),
        ctx.provenance(not_applicable("one row per dataset; see each row")),
        str(output.csv)[: -len(".csv")],
    )
    with open(log[0], "w", encoding="utf-8") as f:
        f.write(df.to_string() + "\n")
