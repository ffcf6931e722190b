"""The thesis's figures, redrawn from our data, each as PDF and PNG, readable in black and white
(every series has its own marker, line style or hatch, not only its own colour):

  fig_7_1   memory against image size on spx2, every algorithm (log-log)
  fig_7_2   renderings of the datasets (their own scenes)
  fig_8_1   D1mr per function, % of VF inclusive, per image size (Callgrind, thesis geometry)
  fig_8_2   D2mr (last-level data read misses) per function, likewise
  fig_8_3   D1mr of EVF-Ray, Teste and their difference, whole volume
  fig_8_4   D2mr, whole volume
  fig_8_5   D1mr, 32 faces
  fig_8_6   frame time of EVF-Ray, Teste and their difference, whole volume
  fig_8_7   D2mr, 32 faces
  fig_time  frame time against image size, every dataset and algorithm

A figure without data draws the reason in its panel, so a gap is visible and never a zero bar.
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.image as mpimg
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from analysis import atomic
from analysis.measured import MIB

MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]
STYLES = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 3)), (0, (8, 2, 2, 2))]
HATCHES = ["", "///", "...", "xxx", "\\\\\\", "ooo"]
GREYS = ["0.15", "0.45", "0.75", "0.3", "0.6", "0.9"]
LABEL = {"vfray": "VF-Ray", "evfray": "EVF-Ray", "evfray-teste": "Teste", "meray": "ME-Ray", "emeray": "EME-Ray",
         "bunyk": "Bunyk", "zsweep": "ZSweep", "reference": "reference", "evfray-fast": "evfray-fast"}  # fmt: skip
# The paper's text is about 6.7 inches wide and \tcfigure scales every figure to it: a figure drawn at
# that width keeps its own size on the page, so its 8-point text stays 8-point.
PAGE_WIDTH_IN = 6.7
# matplotlib's constrained layout: labels, panel names and a legend outside the axes never overlap
LAYOUT = "constrained"
# At most this many panels a row: more make each panel too narrow to read at page width.
MAX_COLUMNS = 4


def subplots(nrows: int = 1, ncols: int = 1, figsize: tuple[float, float] = (6, 4), squeeze: bool = True,
             layout: str | None = None):
    """A figure without pyplot's global state: the workflow runs jobs in threads of one process, and
    pyplot is not thread-safe. The figures of this module pass ``layout=LAYOUT``."""
    fig = Figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(nrows, ncols, squeeze=squeeze)


def save(fig: Figure, stem: str | os.PathLike[str], tight: bool = True) -> list[str]:
    """Writes <stem>.pdf and <stem>.png atomically. ``tight`` crops to what is drawn; without it the
    page is the figure's own size, so that a figure of measured times (whose tick labels change
    width from run to run) keeps its pixel size (analysis/results_equal.py compares it)."""
    out = []
    for ext in ("pdf", "png"):
        path = f"{stem}.{ext}"
        with atomic.atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=150, bbox_inches="tight" if tight else None)
        out.append(path)
    return out


def short_reason(text: str, width: int = 38, lines: int = 4) -> str:
    """A reason that fits a panel: its first sentence, wrapped, cut to ``lines`` lines (the whole
    reason is in the tables' ``missing_reason``)."""
    first = text.split("; ")[0].split(". ")[0]
    return "\n".join(textwrap.wrap(first, width, max_lines=lines, placeholder=" ..."))


def plain_number(value: float, _pos: int | None = None) -> str:
    """A tick label as a reader writes the number (0.05, 2, 300), not as 5 x 10^-2."""
    return f"{value:g}"


def plain_log_axis(axis: Axis) -> None:
    """Log-axis ticks at 1, 2 and 5 of each decade, labelled as plain numbers: the default labels
    only powers of ten, or prints "2 x 10^0" when the data span less than a decade."""
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0), numticks=12))
    axis.set_major_formatter(FuncFormatter(plain_number))
    axis.set_minor_formatter(NullFormatter())


def panel_label(ax: Axes, text: str) -> None:
    """The dataset a panel shows, small at its top left: information the caption does not give."""
    ax.set_title(text, loc="left", fontsize=9)


def grid_shape(n: int, max_columns: int = MAX_COLUMNS) -> tuple[int, int]:
    """(rows, columns) for ``n`` panels, never more than ``max_columns`` a row."""
    cols = max(1, min(n, max_columns))
    return (max(1, n) + cols - 1) // cols, cols


def _gap(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, short_reason("no data: " + text), ha="center", va="center", transform=ax.transAxes, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def _lines(ax: Axes, df: pd.DataFrame, value: str, scale: float, algorithms: Sequence[str]) -> None:
    for i, a in enumerate(algorithms):
        g = df[df["algorithm"] == a].dropna(subset=[value]).sort_values("size")
        if g.empty:
            continue
        ax.plot(g["size"].astype(float), g[value].astype(float) / scale, color="black", marker=MARKERS[i % len(MARKERS)],
                linestyle=STYLES[i % len(STYLES)], fillstyle="none" if i % 2 else "full", markersize=5, linewidth=1,
                label=LABEL.get(a, a))  # fmt: skip
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    plain_log_axis(ax.yaxis)
    sizes = sorted(df["size"].dropna().unique())
    # image sizes are the side of a square image: 512 means 512 x 512 pixels
    ax.set_xticks([float(s) for s in sizes], [f"{int(s)}" for s in sizes])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.tick_params(labelsize=8)
    ax.grid(True, which="major", color="0.85", linewidth=0.5)


def _legend_above(fig: Figure, axes: Sequence[Axes], columns: int = 4) -> None:
    """One legend for the whole figure, above the panels (the shared axis label is below them),
    with each series once."""
    entries: dict[str, Any] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    if entries:
        fig.legend(list(entries.values()), list(entries), loc="outside upper center", ncol=min(columns, len(entries)),
                   frameon=False, fontsize=8)  # fmt: skip


def fig_7_1(measured: pd.DataFrame, mesh: str, algorithms: Sequence[str], stem: str) -> list[str]:
    fig, ax = subplots(figsize=(PAGE_WIDTH_IN, 3.4), layout=LAYOUT)
    df = measured[measured["mesh"] == mesh]
    panel_label(ax, mesh)
    if df.empty:
        _gap(ax, f"{mesh} was not measured")
    else:
        _lines(ax, df, "memory_bytes", MIB, algorithms)
        ax.set_xlabel("image size (pixels per side)", fontsize=9)
        ax.set_ylabel("memory of the data structures (MiB)", fontsize=9)
        # beside the axes, not on the lines: the lines of several algorithms cross the whole plot
        fig.legend(loc="outside right upper", frameon=False, fontsize=8)
    return save(fig, stem)


def fig_time(measured: pd.DataFrame, meshes: Sequence[str], algorithms: Sequence[str], stem: str) -> list[str]:
    names = list(meshes) or ["(none)"]
    rows, cols = grid_shape(len(names))
    fig, axes = subplots(rows, cols, figsize=(PAGE_WIDTH_IN, 0.8 + 1.9 * rows), squeeze=False, layout=LAYOUT)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    for ax, mesh in zip(axes.flat, names):
        panel_label(ax, mesh)
        df = measured[measured["mesh"] == mesh]
        if df.empty:
            _gap(ax, f"{mesh} was not measured")
            continue
        _lines(ax, df, "time_s", 1.0, algorithms)
    fig.supxlabel("image size (pixels per side)", fontsize=9)
    fig.supylabel("frame time (s)", fontsize=9)
    _legend_above(fig, list(axes.flat))
    return save(fig, stem)


def fig_7_2(images: Mapping[str, str], missing: Mapping[str, str], stem: str) -> list[str]:
    names = list(images) + list(missing)
    rows, cols = grid_shape(len(names))
    side = PAGE_WIDTH_IN / cols
    fig, axes = subplots(rows, cols, figsize=(PAGE_WIDTH_IN, side * rows), squeeze=False, layout=LAYOUT)
    for ax in axes.flat:
        ax.axis("off")
    for ax, name in zip(axes.flat, names):
        if name in images:
            ax.imshow(mpimg.imread(images[name]))
        else:
            ax.text(0.5, 0.5, short_reason(f"not rendered: {missing[name]}", 30), ha="center", va="center", fontsize=8,
                    transform=ax.transAxes)  # fmt: skip
        ax.set_title(name, fontsize=9)
    return save(fig, stem)


def fig_functions(table: pd.DataFrame, metric: str, dataset: str, stem: str) -> list[str]:
    """Per-function misses as % of VF inclusive (the thesis's Figures 8.1 and 8.2), one bar group
    per function, one bar per image size."""
    fig, ax = subplots(figsize=(PAGE_WIDTH_IN, 3.4), layout=LAYOUT)
    panel_label(ax, dataset)
    df = table[~table["function"].isin(["VF", "Main"])].dropna(subset=["count"])
    if df.empty:
        _gap(ax, "no Callgrind run of EVF-Ray (thesis geometry, whole volume)")
        return save(fig, stem)
    functions = [f for f in dict.fromkeys(df["function"])]
    sizes = sorted(df["size"].unique())
    width = 0.8 / len(sizes)
    for i, size in enumerate(sizes):
        g = df[df["size"] == size].set_index("function")
        vf = float(g.loc["VFincl", "count"]) if "VFincl" in g.index else float("nan")
        vals = [100.0 * float(g.loc[f, "count"]) / vf if f in g.index and vf else float("nan") for f in functions]
        ax.bar([k + i * width for k in range(len(functions))], vals, width, color=GREYS[i % len(GREYS)],
               edgecolor="black", linewidth=0.6, hatch=HATCHES[i % len(HATCHES)], label=f"{size} x {size}")  # fmt: skip
    ax.set_xticks([k + 0.4 - width / 2 for k in range(len(functions))], functions, rotation=45, ha="right", fontsize=8)
    ax.tick_params(axis="y", labelsize=8)
    ax.set_ylabel(f"{metric} (% of VF inclusive)", fontsize=9)
    ax.grid(True, axis="y", color="0.85", linewidth=0.5)
    ax.set_axisbelow(True)
    fig.legend(title="image size", loc="outside right upper", frameon=False, fontsize=8, title_fontsize=8)
    return save(fig, stem)


def fig_difference(df: pd.DataFrame, subset: str, quantity: str, dataset: str, stem: str) -> list[str]:
    """EVF-Ray, Teste and EVF-Ray - Teste per image size (the thesis's Figures 8.3 to 8.7)."""
    fig, ax = subplots(figsize=(PAGE_WIDTH_IN, 3.2), layout=LAYOUT)
    panel_label(ax, dataset)
    g = df[(df["subset"] == subset) & (df["quantity"] == quantity) & (df["geometry"].isin(["thesis", "-"]))]
    g = g[pd.to_numeric(g["difference"], errors="coerce").notna()].sort_values("size")
    if g.empty:
        reasons = "; ".join(sorted(set(df[(df["subset"] == subset) & (df["quantity"] == quantity)]["missing_reason"].dropna())))
        _gap(ax, reasons or f"{quantity} {subset} not measured")
        return save(fig, stem)
    width = 0.27
    x = list(range(len(g)))
    for i, (col, label) in enumerate((("evfray", "EVF-Ray"), ("teste", "Teste"), ("difference", "EVF-Ray − Teste"))):
        ax.bar([k + i * width for k in x], pd.to_numeric(g[col]).astype(float), width, color=GREYS[i], edgecolor="black",
               linewidth=0.6, hatch=HATCHES[i], label=label)  # fmt: skip
    top = float(pd.to_numeric(g["evfray"]).max())
    for k, pct, diff in zip(x, g["difference_pct"], pd.to_numeric(g["difference"])):
        # the difference's share of EVF-Ray's cost, above its bar
        ax.annotate(f"{float(pct):.2f}%", (k + 2 * width, float(diff)), xytext=(0, 2), textcoords="offset points",
                    ha="center", va="bottom", fontsize=8)  # fmt: skip
    ax.set_ylim(0, top * 1.15)
    ax.set_xticks([k + width for k in x], [f"{s} x {s}" for s in g["size"]], fontsize=8)
    ax.set_xlabel("image size (pixels)", fontsize=9)
    ax.tick_params(axis="y", labelsize=8)
    ax.set_ylabel("frame time (s)" if quantity == "time" else f"{quantity} (VF inclusive)", fontsize=9)
    ax.grid(True, axis="y", color="0.85", linewidth=0.5)
    ax.set_axisbelow(True)
    fig.legend(loc="outside right upper", frameon=False, fontsize=8)
    return save(fig, stem)


# figure -> (subset, quantity); the paper's caption says what each one shows
DIFFERENCE_FIGURES = {
    "fig_8_3": ("whole", "D1mr"),
    "fig_8_4": ("whole", "D2mr"),
    "fig_8_5": ("faces32", "D1mr"),
    "fig_8_6": ("whole", "time"),
    "fig_8_7": ("faces32", "D2mr"),
}
