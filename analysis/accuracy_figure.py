"""The accuracy figure: image error against frame time, one marker per renderer and option, one panel
per dataset, the Pareto front (the runs no other run beats in both time and error) drawn as a step
line and its points labelled where the label does not cover another. Black and white: renderers
differ by marker shape, the scene-default option is filled and the other options hollow."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import pandas as pd
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.lines import Line2D

from analysis import atomic
from analysis.figures import LAYOUT, PAGE_WIDTH_IN, grid_shape, plain_log_axis, subplots

MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*", "<", ">")
# RMSE 0 (an image identical to the reference) cannot be drawn on a log axis: it is drawn at this
# floor, and the legend says so.
RMSE_FLOOR_255 = 1e-3
# Where a front label may go relative to its point (offset in points, alignment), tried in order:
# the first that stays inside the panel and covers no other label or front point is taken.
LABEL_PLACES = (
    (4, 3, "left", "bottom"), (4, -3, "left", "top"), (-4, 3, "right", "bottom"), (-4, -3, "right", "top"),
    (4, 11, "left", "bottom"), (4, -11, "left", "top"), (-4, 11, "right", "bottom"), (-4, -11, "right", "top"),
)  # fmt: skip


def pareto_front(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the points not dominated in (time, error), both minimised, ordered by time. A point
    is dominated when another is no worse in both and better in one."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def label_points(ax: Axes, points: Sequence[tuple[float, float]], texts: Sequence[str],
                 others: Sequence[tuple[float, float]], renderer: Any) -> None:
    """Labels each of ``points`` at the first of LABEL_PLACES where the label stays in the panel and
    covers no earlier label and no marker (of ``points`` or ``others``); a point with no free place
    is left unlabelled (its marker and the legend still say which renderer it is)."""
    panel = ax.get_window_extent(renderer)
    dots = [ax.transData.transform(p) for p in list(points) + list(others)]
    taken: list[Any] = []
    for k, ((x, y), text) in enumerate(zip(points, texts)):
        for dx, dy, ha, va in LABEL_PLACES:
            note = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", ha=ha, va=va, fontsize=6)
            note.set_in_layout(False)
            box = note.get_window_extent(renderer)
            inside = panel.x0 <= box.x0 and box.x1 <= panel.x1 and panel.y0 <= box.y0 and box.y1 <= panel.y1
            covers_dot = any(box.x0 - 3 <= px <= box.x1 + 3 and box.y0 - 3 <= py <= box.y1 + 3
                             for j, (px, py) in enumerate(dots) if j != k)  # fmt: skip
            if inside and not covers_dot and not any(box.overlaps(t) for t in taken):
                taken.append(box)
                break
            note.remove()


def plot_pareto(df: pd.DataFrame, out_pdf: str, out_png: str, default_option: str = "default") -> None:
    # CPU time where tetcast reports it: on a shared machine the wall time includes waiting for a core.
    tcol = "frame_cpu_s" if "frame_cpu_s" in df and df["frame_cpu_s"].notna().any() else "frame_s"
    ok = df[(df["status"] == "ok") & df[tcol].notna() & df["rmse_255"].notna()]
    datasets = list(dict.fromkeys(df["dataset"]))
    algorithms = list(dict.fromkeys(df["algorithm"]))
    marker = {a: MARKERS[i % len(MARKERS)] for i, a in enumerate(algorithms)}
    rows, cols = grid_shape(max(len(datasets), 1), 3)
    fig, axes = subplots(rows, cols, figsize=(PAGE_WIDTH_IN, 1.0 + 2.8 * rows), squeeze=False,
                         layout=LAYOUT)
    FigureCanvasAgg(fig)
    for ax in axes.flat[len(datasets):]:
        ax.set_visible(False)
    fronts = []
    for ax, dataset in zip(axes.flat, datasets):
        d = ok[ok["dataset"] == dataset].reset_index(drop=True)
        missing = int((df["dataset"] == dataset).sum()) - len(d)
        ax.set_title(f"{dataset}" + (f" ({missing} runs missing)" if missing else ""), loc="left", fontsize=9)
        if d.empty:
            ax.text(0.5, 0.5, "no measurements", ha="center", va="center", transform=ax.transAxes, fontsize=8)
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        err = [max(float(v), RMSE_FLOOR_255) for v in d["rmse_255"]]
        t = [float(v) for v in d[tcol]]
        for i, row in d.iterrows():
            filled = row["option"] == default_option
            ax.scatter(t[i], err[i], marker=marker[row["algorithm"]], s=22, linewidths=0.7,
                       facecolors="black" if filled else "none", edgecolors="black", zorder=3)
        front = pareto_front(list(zip(t, err)))
        ax.step([t[i] for i in front], [err[i] for i in front], where="post", color="0.45", linestyle="--", linewidth=1,
                zorder=2)  # fmt: skip
        # the marker says the renderer; the label adds the option unless it is the scene's default
        texts = [f"{d.at[i, 'algorithm']}" + ("" if d.at[i, "option"] == default_option else f" {d.at[i, 'option']}")
                 for i in front]  # fmt: skip
        rest = [(t[i], err[i]) for i in range(len(t)) if i not in front]
        fronts.append((ax, [(t[i], err[i]) for i in front], texts, rest))
        ax.set_xscale("log")
        ax.set_yscale("log")
        plain_log_axis(ax.xaxis)
        plain_log_axis(ax.yaxis)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", color="0.85", linewidth=0.5)
    fig.supxlabel(("frame CPU time" if tcol == "frame_cpu_s" else "frame time") + " (s, median, one thread)", fontsize=9)
    fig.supylabel("RMSE against the exact reference (1/255)", fontsize=9)
    handles = [Line2D([], [], marker=marker[a], linestyle="none", markerfacecolor="none", markeredgecolor="black",
                      label=a) for a in algorithms]  # fmt: skip
    handles.append(Line2D([], [], marker="o", linestyle="none", color="black", label=f"filled: option {default_option}"))
    handles.append(Line2D([], [], color="0.45", linestyle="--", label="Pareto front"))
    handles.append(Line2D([], [], linestyle="none", label=f"RMSE 0 drawn at {RMSE_FLOOR_255:g}"))
    fig.legend(handles=handles, loc="outside upper center", ncol=5, fontsize=7, frameon=False)
    # lay the panels out once, then place the labels in the final coordinates and keep that layout
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax, points, texts, rest in fronts:
        label_points(ax, points, texts, rest, renderer)
    fig.set_layout_engine("none")
    for path, kw in ((out_pdf, {}), (out_png, {"dpi": 150})):
        with atomic.atomic_path(path) as tmp:
            fig.savefig(tmp, format=path.rsplit(".", 1)[1], **kw)


def figure_job(input: Any, output: Any, log: Any) -> None:
    """rules/accuracy.smk: the figure from the accuracy table."""
    plot_pareto(pd.read_csv(input[0]), output.pdf, output.png)
    atomic.write_text(log[0], f"{output.pdf}\n{output.png}\n")
