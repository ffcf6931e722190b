"""Writing one pandas DataFrame as CSV (the record), Markdown (for reading) and LaTeX (for the paper).

Headers: the CSV keeps the columns' machine names; Markdown and LaTeX print the words of
analysis/column_headers.py (a column without words keeps its name).

Missing values (None / NaN / pd.NA) are never written as 0: the CSV leaves the cell empty, Markdown
shows an em dash and LaTeX ``--``; a table that has missing values should carry a column that says
why. Integers are written exactly in the CSV and with thousands separators in Markdown and LaTeX.
"""

from __future__ import annotations

import math
import textwrap
import os
from collections.abc import Sequence
from numbers import Integral, Real
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from analysis import atomic
from analysis.column_headers import header

MISSING_MARKDOWN = "—"
MISSING_LATEX = "--"
LATEX_HEADER_WIDTH = 12

_LATEX_SPECIALS = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}


def is_missing(value: Any) -> bool:
    if value is None or value is pd.NA or value is pd.NaT:
        return True
    if isinstance(value, float) and math.isnan(value):
        return True
    return False


def format_value(value: Any, thousands: str) -> str:
    """The text of one cell: integers with ``thousands`` separators, floats to 6 significant digits,
    booleans as yes/no. Missing values are handled by the callers."""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, Integral):
        return f"{int(value):,}".replace(",", thousands)
    if isinstance(value, Real):
        v = float(value)
        if v.is_integer() and abs(v) < 1e15:
            return f"{int(v):,}".replace(",", thousands)
        return f"{v:.6g}"
    return str(value)


def latex_escape(text: str) -> str:
    return "".join(_LATEX_SPECIALS.get(c, c) for c in text)


def latex_header(words: str, width: int = LATEX_HEADER_WIDTH) -> str:
    """A header cell broken into lines of about ``width`` characters: a wide table is scaled to the
    page, and long one-line headers would make it, and all its numbers, smaller. \\shortstack, not a
    nested tabular, because the paper boxes each table's tabular to scale it."""
    lines = textwrap.wrap(words, width, break_long_words=False) or [words]
    if len(lines) == 1:
        return latex_escape(words)
    return r"\shortstack{" + r"\\".join(latex_escape(line) for line in lines) + "}"


def to_csv(df: pd.DataFrame) -> str:
    return df.to_csv(index=False, na_rep="", lineterminator="\n")


def to_markdown(df: pd.DataFrame, caption: str | None = None) -> str:
    def cell(v: Any) -> str:
        text = MISSING_MARKDOWN if is_missing(v) else format_value(v, ",")
        return text.replace("|", r"\|").replace("\n", " ")

    numeric = [pd.api.types.is_numeric_dtype(df[c]) and not pd.api.types.is_bool_dtype(df[c]) for c in df]
    lines = []
    if caption:
        lines += [caption, ""]
    lines.append("| " + " | ".join(header(c) for c in df.columns) + " |")
    lines.append("|" + "|".join("---:" if n else "---" for n in numeric) + "|")
    for row in df.itertuples(index=False, name=None):
        lines.append("| " + " | ".join(cell(v) for v in row) + " |")
    return "\n".join(lines) + "\n"


def to_latex(
    df: pd.DataFrame, caption: str | None = None, label: str | None = None, columns: Sequence[str] | None = None
) -> str:
    """A booktabs ``table`` environment. ``columns``: the subset to show (default: all)."""
    if columns is not None:
        df = df.loc[:, list(columns)]

    def cell(v: Any) -> str:
        return MISSING_LATEX if is_missing(v) else latex_escape(format_value(v, "{,}"))

    # format_value puts "{,}" in numbers; escape the text first so those braces survive.
    def numeric_cell(v: Any) -> str:
        return MISSING_LATEX if is_missing(v) else format_value(v, "{,}")

    numeric = [pd.api.types.is_numeric_dtype(df[c]) and not pd.api.types.is_bool_dtype(df[c]) for c in df]
    spec = "".join("r" if n else "l" for n in numeric)
    lines = [r"\begin{table}", r"  \centering"]
    if caption:
        lines.append(rf"  \caption{{{latex_escape(caption)}}}")
    if label:
        lines.append(rf"  \label{{{label}}}")
    lines += [rf"  \begin{{tabular}}{{{spec}}}", r"    \toprule"]
    lines.append("    " + " & ".join(latex_header(header(c)) for c in df.columns) + r" \\")
    lines.append(r"    \midrule")
    for row in df.itertuples(index=False, name=None):
        cells = [numeric_cell(v) if n else cell(v) for v, n in zip(row, numeric)]
        lines.append("    " + " & ".join(cells) + r" \\")
    lines += [r"    \bottomrule", r"  \end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def write_table(
    df: pd.DataFrame,
    stem: str | os.PathLike[str],
    caption: str | None = None,
    label: str | None = None,
    latex_columns: Sequence[str] | None = None,
) -> list[Path]:
    """Writes ``<stem>.csv``, ``<stem>.md`` and ``<stem>.tex``, each atomically. The CSV and the
    Markdown hold every column; the LaTeX holds ``latex_columns`` (default: all) so that a paper table
    can leave out long provenance columns that the CSV keeps."""
    stem = Path(stem)
    outputs = {
        stem.with_name(stem.name + ".csv"): to_csv(df),
        stem.with_name(stem.name + ".md"): to_markdown(df, caption),
        stem.with_name(stem.name + ".tex"): to_latex(df, caption, label, latex_columns),
    }
    for path, text in outputs.items():
        atomic.write_text(path, text)
    return list(outputs)
