"""The peers table and figure, from the timing jobs' records (analysis/peers/rounds.py).

One row per (dataset, size, threads, peer, tetcast renderer):

- ``peer_frame_s`` and ``frame_s``: medians over the rounds of the peer's and the renderer's frame
  time, on the basis the ratio uses (``ratio_basis``);
- ``ratio_median``, ``ratio_min``, ``ratio_max``: peer time over tetcast time, per round, then the
  median and range over the rounds (above 1: tetcast is faster). Like is compared with like: the
  authors' program measures its phases with ``clock()``, process CPU time, so on one thread it is
  compared with tetcast's frame CPU time (``cpu``); on more threads with tetcast's frame wall time
  (``peer cpu / wall``: the authors' code is single-threaded, so its CPU time is its wall time).
  The original ZSweep (``zsweep-orig``, single-threaded, its frame timed in process CPU time by
  tetcast's driver) is compared the same way.
  VTK reports wall time on both sides (``wall``);
- image agreement with the renderer's image on the same scene (8-bit RGB): the share of pixels
  within 2/255 in every channel, the RMSE over the channels in [0, 1], the pixels lit (some channel
  above 0) by one and not the other; and, against tetcast's exact ``reference`` renderer, the pixels
  where each is off by more than 2/255 (``peer_off_reference``, ``off_reference``), which says
  which of the two is wrong where they disagree;
- the renderer's rays and tet steps, both sides' peak RSS, then the provenance columns;
- ``status``: ``measured``, or why the peer's row has no measurement (unavailable, failed).
"""

from __future__ import annotations

import json
import math
import os
import statistics
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib import ticker

from analysis import figures, tables
from analysis.peers.rounds import read_png_rgb
from analysis.peers.settings import AUTHORS, ZSWEEP_ORIG
from analysis.provenance import Provenance

LATEX_COLUMNS = ("dataset", "size", "threads", "peer", "peer_frame_s", "renderer", "frame_s", "ratio_median",
                 "ratio_min", "ratio_max", "share_within_2", "peer_off_reference", "off_reference")
WITHIN = 2  # 8-bit levels


def ratio_basis(peer: str, threads: int) -> str:
    if peer in (AUTHORS, ZSWEEP_ORIG):  # both single-threaded, timed in process CPU time
        return "cpu" if threads == 1 else "peer cpu / wall"
    return "wall"


def frame_key(basis: str, side: str) -> str:
    """Which measured time of a run a ratio uses."""
    if basis == "cpu":
        return "frame_cpu_s"
    if basis == "peer cpu / wall":
        return "frame_cpu_s" if side == "peer" else "frame_wall_s"
    return "frame_wall_s"


def per_round_ratios(peer_runs: Sequence[dict[str, Any]], runs: Sequence[dict[str, Any]], peer_key: str,
                     key: str) -> list[float]:
    """Ratios of the rounds both sides completed: peer time over tetcast time."""
    ours = {r["round"]: r.get(key) for r in runs}
    out = []
    for r in peer_runs:
        t, p = ours.get(r["round"]), r.get(peer_key)
        if t is not None and p is not None and t > 0 and p > 0 and math.isfinite(t) and math.isfinite(p):
            out.append(float(p) / float(t))
    return out


def agreement(a: np.ndarray, b: np.ndarray) -> dict[str, Any]:
    """Agreement of two 8-bit RGB images of one size."""
    if a.shape != b.shape:
        return {"agreement_note": f"images of shapes {a.shape} and {b.shape} cannot be compared"}
    d = np.abs(a.astype(np.int16) - b.astype(np.int16))
    worst = d.max(axis=2)
    lit_a, lit_b = a.max(axis=2) > 0, b.max(axis=2) > 0
    return {"share_within_2": float(np.mean(worst <= WITHIN)),
            "rmse": float(np.sqrt(np.mean((d / 255.0) ** 2))),
            "lit_peer_only": int(np.count_nonzero(lit_a & ~lit_b)),
            "lit_tetcast_only": int(np.count_nonzero(lit_b & ~lit_a))}


def off_by_more(a: np.ndarray, ref: np.ndarray | None) -> int | None:
    if ref is None or a.shape != ref.shape:
        return None
    return int(np.count_nonzero(np.abs(a.astype(np.int16) - ref.astype(np.int16)).max(axis=2) > WITHIN))


def build_table(records: Sequence[str], reference_images: dict[tuple[str, int], str],
                provenance_of: Callable[[str], Provenance], sha_of: Callable[[str], str]) -> pd.DataFrame:
    """``records``: the timing jobs' JSON files; ``reference_images``: (dataset, size) -> the
    ``reference`` renderer's PNG; ``sha_of(dataset)``: the dataset checksum for the provenance."""
    rows = []
    for f in records:
        rec = json.loads(Path(f).read_text(encoding="utf-8"))
        ds, size, threads = rec["dataset"], int(rec["size"]), int(rec["threads"])
        prov = provenance_of(sha_of(ds)).as_dict()
        ref_path = reference_images.get((ds, size))
        ref = read_png_rgb(ref_path) if ref_path and os.path.exists(ref_path) else None
        images = {k: read_png_rgb(v) for k, v in rec.get("images", {}).items() if os.path.exists(v)}
        kinds = {p["name"]: p["kind"] for p in rec["participants"]}
        renderers = [n for n, k in kinds.items() if k == "tetcast"]
        peers = [n for n, k in kinds.items() if k == "peer"] + [n for n in rec.get("absent", {}) if n not in kinds]
        for peer in peers:
            peer_runs = rec["runs"].get(peer, [])
            reason = rec.get("absent", {}).get(peer) or rec.get("failed", {}).get(peer)
            basis = ratio_basis(peer, threads)
            pk = frame_key(basis, "peer")
            for renderer in renderers:
                runs = rec["runs"].get(renderer, [])
                key = frame_key(basis, "tetcast")
                row: dict[str, Any] = {"dataset": ds, "size": size, "threads": threads, "peer": peer,
                                       "peer_frame_s": median([r.get(pk) for r in peer_runs]),
                                       "renderer": renderer, "frame_s": median([r.get(key) for r in runs]),
                                       "ratio_basis": basis,
                                       "frame_wall_s": median([r.get("frame_wall_s") for r in runs])}
                ratios = per_round_ratios(peer_runs, runs, pk, key)
                row.update(ratio_median=statistics.median(ratios) if ratios else None,
                           ratio_min=min(ratios) if ratios else None, ratio_max=max(ratios) if ratios else None,
                           rounds=len(ratios))
                if peer in images and renderer in images:
                    row.update(agreement(images[peer], images[renderer]))
                    row["peer_off_reference"] = off_by_more(images[peer], ref)
                    row["off_reference"] = off_by_more(images[renderer], ref)
                last = runs[-1] if runs else {}
                row.update(rays=last.get("rays"), tet_steps=last.get("tet_steps"),
                           peer_peak_rss_bytes=median([r.get("peak_rss_bytes") for r in peer_runs]),
                           peak_rss_bytes=median([r.get("peak_rss_bytes") for r in runs]))
                if peer_runs and peer_runs[0].get("first_wall_s") is not None:
                    row["peer_first_frame_s"] = median([r.get("first_wall_s") for r in peer_runs])
                if peer == AUTHORS:
                    row["peer_version"] = f"{rec.get('authors_commit', '')[:12]} + edits {rec.get('authors_edits', '')}"
                elif peer == ZSWEEP_ORIG:
                    row["peer_version"] = (f"{rec.get('zsweep_orig_commit', '')[:12]} + edits and driver "
                                           f"{rec.get('zsweep_orig_edits', '')}")
                elif peer_runs:
                    row["peer_version"] = f"VTK {peer_runs[0].get('vtk_version')}"
                ours_failed = rec.get("failed", {}).get(renderer)
                if reason or ours_failed or not ratios:
                    why = [x for x in (reason, ours_failed and f"{renderer}: {ours_failed}") if x]
                    row["status"] = "; ".join(why) if why else "no round completed on both sides"
                else:
                    row["status"] = "measured"
                row.update(prov)
                rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    return df.sort_values(["dataset", "size", "threads", "peer", "renderer"]).reset_index(drop=True)


def median(values: Sequence[Any]) -> float | None:
    v = [float(x) for x in values if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return statistics.median(v) if v else None


def write(df: pd.DataFrame, stem: str) -> None:
    cols = [c for c in LATEX_COLUMNS if c in df.columns]
    tables.write_table(df, stem, caption="tetcast against its peers on the same scene (peer-vfray), measured in "
                       "the same run: frame seconds, the median and range of the per-round ratios of the peer's "
                       "time to tetcast's (above 1: tetcast is faster), and the agreement of the two images",
                       label="tab:peers", latex_columns=cols)


def minor_label(v: float, _pos: object = None) -> str:
    """Plain numbers at 2 and 5 times a power of ten, nothing at the other minor ticks."""
    if v <= 0:
        return ""
    lead = round(v / 10 ** math.floor(math.log10(v)), 6)
    return f"{v:g}" if lead in (2.0, 5.0) else ""


def figure(df: pd.DataFrame, stem: str) -> None:
    """Frame time against pixels, log-log: one line per peer and per tetcast renderer, one panel per
    (dataset, threads)."""
    keys = sorted({(r.dataset, int(r.threads)) for r in df.itertuples()}) if not df.empty else []
    n = max(len(keys), 1)
    cols = min(n, 3)
    rows_n = math.ceil(n / cols)
    fig, axes = figures.subplots(rows_n, cols, figsize=(4.2 * cols, 3.2 * rows_n + 0.6), squeeze=False)
    flat = [ax for row in axes for ax in row]
    handles: dict[str, Any] = {}
    for ax, (ds, threads) in zip(flat, keys):
        g = df[(df.dataset == ds) & (df.threads == threads)]
        series: dict[str, dict[int, float]] = {}
        for r in g.itertuples():
            if r.peer_frame_s is not None and not pd.isna(r.peer_frame_s):
                series.setdefault(f"{r.peer}", {})[int(r.size)] = float(r.peer_frame_s)
            if r.frame_wall_s is not None and not pd.isna(r.frame_wall_s):
                series.setdefault(f"tetcast {r.renderer}", {})[int(r.size)] = float(r.frame_wall_s)
        for i, (name, pts) in enumerate(sorted(series.items())):
            xs = sorted(pts)
            (h,) = ax.plot([x * x for x in xs], [pts[x] for x in xs], marker=figures.MARKERS[i % len(figures.MARKERS)],
                           linestyle=figures.STYLES[i % len(figures.STYLES)], label=name)
            handles.setdefault(name, h)
        ax.set_xscale("log")
        ax.set_yscale("log")
        sizes = sorted({int(x) for x in g["size"]})
        ax.set_xticks([x * x for x in sizes], [f"{x}²" for x in sizes])
        ax.xaxis.set_minor_locator(ticker.NullLocator())
        ax.yaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(ticker.FuncFormatter(minor_label))
        ax.set_title(f"{ds}, {threads} thread{'s' if threads > 1 else ''}", fontsize=10)
        ax.set_xlabel("pixels")
        ax.set_ylabel("frame s (wall; authors, zsweep-orig: CPU)")
        if not series:
            ax.text(0.5, 0.5, "no measurement", ha="center", va="center", transform=ax.transAxes)
    for ax in flat[len(keys):]:
        ax.set_axis_off()
    if not keys:
        flat[0].text(0.5, 0.5, "no peer measured in this run", ha="center", va="center")
    if handles:
        fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=min(len(handles), 4), fontsize=8,
                   frameon=False)
    fig.tight_layout(rect=(0, 0.6 / (3.2 * rows_n + 0.6) if handles else 0, 1, 1))
    figures.save(fig, stem)
