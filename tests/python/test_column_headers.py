"""Tables print words a reader understands as headers (analysis/column_headers.py); the CSV keeps the
machine names that scripts read."""

from __future__ import annotations

import pandas as pd
import pytest

from analysis import tables
from analysis.column_headers import header


@pytest.mark.parametrize(
    "column, words",
    [
        ("pct_vf_dr_thesis", "% of VF data reads (thesis)"),
        ("count_thesis", "count (thesis)"),
        ("pct_main_dr_host", "% of program data reads (host geometry)"),
        ("vfray_mb", "VF-Ray memory (MiB)"),
        ("vfray_mb_thesis", "VF-Ray memory (MiB, thesis)"),
        ("meray_pct_thesis", "ME-Ray (%, thesis)"),
        ("evfray_s", "EVF-Ray time (s)"),
        ("evfray-fast_t2_speedup", "evfray-fast speedup, 2 threads"),
        ("thesis_vertices", "vertices (thesis)"),
        ("missing_reason", "why missing"),
    ],
)
def test_a_known_column_gets_its_words(column, words):
    assert header(column) == words


@pytest.mark.parametrize("column", ["PAPI_TOT_INS", "a_column_nobody_named", "vfray_unknown_quantity", "x_thesis"])
def test_an_unknown_column_keeps_its_name(column):
    assert header(column) == column


def test_markdown_and_latex_print_the_words_and_the_csv_keeps_the_names():
    df = pd.DataFrame({"size": [512], "pct_vf_dr_thesis": [12.5], "PAPI_TOT_INS": [7]})
    md_header = tables.to_markdown(df).splitlines()[0]
    assert md_header == "| image size | % of VF data reads (thesis) | PAPI_TOT_INS |"
    # long headers are stacked on lines so that a wide table is not scaled down for one-line headers
    assert r"image size & \shortstack{\% of VF data\\reads\\(thesis)} & PAPI\_TOT\_INS \\" in tables.to_latex(df)
    assert tables.to_csv(df).splitlines()[0] == "size,pct_vf_dr_thesis,PAPI_TOT_INS"
