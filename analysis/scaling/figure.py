"""The scaling figure: frame time and bytes (the renderer's structures) against the tets at a fixed
image (top) and against the pixels at a fixed mesh (bottom), log-log, one line per renderer."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd
from matplotlib.axes import Axes

from analysis import figures
from analysis.figures import LABEL, MARKERS, STYLES
from analysis.scaling.settings import ScalingSettings
from analysis.scaling.table import mesh_families

MIB = 1024.0**2


def _series(ax: Axes, df: pd.DataFrame, x: str, value: str, scale: float, algorithms: Sequence[str],
            style_of: Mapping[str, int]) -> bool:
    drawn = False
    for a in algorithms:
        g = df[df["algorithm"] == a].dropna(subset=[value]).sort_values(x)
        if g.empty:
            continue
        i = style_of[a]
        ax.plot(g[x].astype(float), g[value].astype(float) / scale, color="black", marker=MARKERS[i % len(MARKERS)],
                linestyle=STYLES[i % len(STYLES)], fillstyle="none" if i % 2 else "full", markersize=4,
                linewidth=1, label=LABEL.get(a, a))  # fmt: skip
        drawn = True
    ax.set_xscale("log")
    ax.set_yscale("log")
    figures.plain_log_axis(ax.yaxis)
    ax.tick_params(labelsize=8)
    ax.grid(True, which="major", color="0.85", linewidth=0.5)
    return drawn


def draw(p: ScalingSettings, df: pd.DataFrame, base_of: Mapping[str, str], stem: str) -> list[str]:
    measured = df[df["status"] == "measured"].copy() if "status" in df.columns else df.iloc[0:0].copy()
    measured["pixels"] = measured["size"].astype(float) ** 2
    families = list(mesh_families(p.meshes, base_of).items())
    panels = [("tets", f, m) for f, m in families] + [("pixels", m, [m]) for m in p.image_meshes]
    style_of = {a: i for i, a in enumerate(p.algorithms)}
    cols = max(1, len(panels))
    fig, axes = figures.subplots(2, cols, figsize=(figures.PAGE_WIDTH_IN, 4.6), squeeze=False, layout=figures.LAYOUT)
    for j, (against, name, members) in enumerate(panels):
        if against == "tets":
            sel = measured[measured["dataset"].isin(members) & (measured["size"] == p.mesh_size)]
            where = f"{name} refined, {p.mesh_size}\u00b2 pixels"
        else:
            sel = measured[(measured["dataset"] == name) & measured["size"].isin(p.sizes)]
            where = f"{name}, image sizes"
        for i, (value, scale, unit) in enumerate((("frame_s", 1.0, "frame (s)"), ("bytes_total", MIB, "MiB"))):
            ax = axes[i][j]
            if not _series(ax, sel, against, value, scale, p.algorithms, style_of):
                figures._gap(ax, f"no measured frame for {where}")
            if i == 0:
                figures.panel_label(ax, where)
            else:
                ax.set_xlabel(against, fontsize=8)
            if j == 0:
                ax.set_ylabel(unit, fontsize=8)
    figures._legend_above(fig, [a for row in axes for a in row])
    # Constrained layout keeps every label inside the page, so it need not be cropped to them.
    return figures.save(fig, stem, tight=False)
