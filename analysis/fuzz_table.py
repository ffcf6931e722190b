"""The fuzzing table: one row per libFuzzer target of cpp/fuzz/ from the summary that
``scripts/fuzz.sh`` writes with ``FUZZ_SUMMARY`` (``make fuzz-long FUZZ_SECONDS=N``, and the
workflow's reliability stage): inputs executed, seconds, findings, and coverage as libFuzzer's last
status line gives it (``cov:`` edges, ``ft:`` features), with provenance.

Outputs: ``<stem>.csv``, ``<stem>.md`` and ``<stem>.tex`` (``analysis.tables.write_table``).
A target that stopped at a finding before its first status line has no coverage: the cells are
left missing and ``note`` says why.

  python -m analysis.fuzz_table --summary build-fuzz/summary.tsv --build build-fuzz \\
      --config fuzz-long --out results/tables/fuzz
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import pandas as pd

from analysis import tables
from analysis.provenance import FIELDS as PROVENANCE_FIELDS
from analysis.provenance import Provenance, compiler_of_build, cpu_model, git_state, not_applicable, now_utc

SUMMARY_COLUMNS = ("target", "executed", "seconds", "findings", "coverage", "features")

# What each target turns its bytes into (cpp/fuzz/<target>.cpp).
INPUTS = {
    "fuzz_off": "OFF mesh files",
    "fuzz_vtk_legacy": "legacy VTK mesh files",
    "fuzz_plot3d": "PLOT3D grids and solutions",
    "fuzz_binary_mesh": "tetcast's binary meshes",
    "fuzz_renderers": "scenes rendered by every renderer against the reference",
    "fuzz_scene_yaml": "scene files and --set overrides",
}


class FuzzSummaryError(ValueError):
    """The summary file does not have the columns scripts/fuzz.sh writes."""


def read_summary(path: str | os.PathLike[str]) -> pd.DataFrame:
    df = pd.read_csv(path, sep="\t", keep_default_na=False, na_values=[""], dtype={"target": str})
    missing = [c for c in SUMMARY_COLUMNS if c not in df.columns]
    if missing:
        raise FuzzSummaryError(f"{path}: missing columns {', '.join(missing)} (not written by scripts/fuzz.sh?)")
    return df


def build_table(summary: pd.DataFrame, provenance: Provenance) -> pd.DataFrame:
    df = pd.DataFrame(
        {
            "target": summary["target"],
            "inputs": [INPUTS.get(t, "") for t in summary["target"]],
            "inputs_executed": pd.to_numeric(summary["executed"]).astype("Int64"),
            "seconds": pd.to_numeric(summary["seconds"]),
            "findings": pd.to_numeric(summary["findings"]).astype("Int64"),
            "coverage_edges": pd.to_numeric(summary["coverage"]).astype("Int64"),
            "coverage_features": pd.to_numeric(summary["features"]).astype("Int64"),
        }
    )
    df["note"] = [
        "stopped at its first finding before a status line" if pd.isna(c) else ""
        for c in df["coverage_edges"]
    ]
    for k, v in provenance.as_dict().items():
        df[k] = v
    return df[[c for c in df.columns if c not in PROVENANCE_FIELDS] + list(PROVENANCE_FIELDS)]


def write_fuzz_table(df: pd.DataFrame, stem: str | os.PathLike[str]) -> None:
    caption = ("Fuzzing: each libFuzzer target of cpp/fuzz/ (ASan and UBSan), the inputs it executed in the "
               "seconds given, the findings it kept (crashes, sanitizer reports, failed checks; libFuzzer stops "
               "at the first), and the coverage of its last status line (edges and features).")
    tables.write_table(df, stem, caption=caption, label="tab:fuzz",
                       latex_columns=("target", "inputs_executed", "seconds", "findings", "coverage_edges"))


def provenance_of(repo: str | os.PathLike[str], config: str, build: str | os.PathLike[str]) -> Provenance:
    commit, dirty = git_state(repo)
    return Provenance(git_commit=commit, git_dirty=dirty, config=config,
                      dataset_sha256=not_applicable("fuzz inputs are generated"),
                      compiler=compiler_of_build(build), cpu=cpu_model(), date=now_utc())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--summary", required=True, help="the FUZZ_SUMMARY file of scripts/fuzz.sh")
    ap.add_argument("--build", required=True, help="the fuzz build directory (for the compiler)")
    ap.add_argument("--config", required=True, help="what ran the targets (e.g. fuzz-long), for provenance")
    ap.add_argument("--out", required=True, help="output stem: writes STEM.csv, STEM.md, STEM.tex")
    a = ap.parse_args(argv)
    repo = Path(__file__).resolve().parent.parent
    df = build_table(read_summary(a.summary), provenance_of(repo, a.config, a.build))
    write_fuzz_table(df, a.out)
    print(df.drop(columns=list(PROVENANCE_FIELDS)).to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
