"""The cluster stage's model of many nodes (rules/cluster.smk, rule cluster_model): the frame time and
efficiency of every division and balance predicted for 1 to ``max_processes`` processes (powers of
two, one a node) on each network of analysis/cluster_model.NETWORKS, from the one-process costs the
stage's jobs measured (analysis/cluster_model_inputs.py), checked against the measured points.

Outputs, under the results directory:
  tables/cluster_model.{csv,md,tex}     one row per (dataset, size, renderer, division, balance,
      network, processes). The network ``shared-memory`` rows are the model of this machine at the
      measured process counts (processes beyond its cores share one), beside the measured median
      frame time and the model's error (``error_pct``, model over measured less one); the other
      networks' rows are the prediction. ``slurm_frame_s`` is empty with the reason where no SLURM
      job timed the frame. The LaTeX keeps the checked points and the largest P.
  tables/cluster_capacity.{csv,md,tex}  the object-space division's largest mesh on ``max_processes``
      nodes of ``node_memory_gib``: per renderer, bytes a tet and the bytes every process holds
      whatever its share, from the renderer's ledger and from the measured peak RSS
  figures/cluster_model.{pdf,png}       predicted efficiency against P (log2), a panel per dataset and
      network, a line per division and balance, the measured efficiencies as points
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from analysis import figures, tables
from analysis.atomic import write_text
from analysis.cluster_model import NETWORKS, SHARED_MEMORY, Network, largest_mesh_tets, powers_of_two, predict
from analysis.cluster_model_inputs import FrameCase, cases_of_job
from analysis.provenance import Provenance

GIB = 1024.0**3
SLURM_MISSING = ("no SLURM job of the cluster stage in this run (its jobs ran mpirun locally; "
                 "make test-slurm times one srun frame of the CI config, which has no cluster stage)")
LATEX_COLUMNS = ("dataset", "size", "algorithm", "mode", "balance", "network", "processes", "predicted_frame_s",
                 "predicted_efficiency", "communication_share", "measured_frame_s", "error_pct", "speedup_error_pct",
                 "bytes_error_pct")
CAPACITY_LATEX = ("algorithm", "basis", "bytes_per_tet", "replicated_mib", "nodes", "node_gib", "largest_tets")


@dataclass(frozen=True)
class ModelSettings:
    enabled: bool = True
    max_processes: int = 1024
    node_memory_gib: float = 24.0


def parse_settings(section: Mapping[str, Any] | None) -> ModelSettings:
    s = dict(section or {})
    d = ModelSettings()
    return ModelSettings(enabled=bool(s.get("enabled", d.enabled)),
                         max_processes=int(s.get("max_processes", d.max_processes)),
                         node_memory_gib=float(s.get("node_memory_gib", d.node_memory_gib)))


def output_paths(results: str) -> dict[str, str]:
    t, f = os.path.join(results, "tables"), os.path.join(results, "figures")
    return {"csv": os.path.join(t, "cluster_model.csv"), "md": os.path.join(t, "cluster_model.md"),
            "tex": os.path.join(t, "cluster_model.tex"), "capacity_csv": os.path.join(t, "cluster_capacity.csv"),
            "capacity_md": os.path.join(t, "cluster_capacity.md"),
            "capacity_tex": os.path.join(t, "cluster_capacity.tex"),
            "pdf": os.path.join(f, "cluster_model.pdf"), "png": os.path.join(f, "cluster_model.png")}


def targets(enabled: bool, m: ModelSettings, results: str) -> list[str]:
    return list(output_paths(results).values()) if enabled and m.enabled else []


def _network_columns(key: str, net: Network) -> dict[str, Any]:
    return {"network": key, "latency_us": net.latency_s * 1e6, "overhead_us": net.overhead_s * 1e6,
            "bandwidth_gbyte_s": net.bandwidth_bytes_per_s / 1e9}


def _rows_of_case(c: FrameCase, balances: Sequence[str], m: ModelSettings, prov: dict[str, Any]) -> list[dict]:
    key = {"dataset": c.dataset, "size": c.size, "algorithm": c.algorithm, "mode": c.mode}
    rows = []
    if c.inputs is None:
        for b in balances:
            rows.append({**key, "balance": b, "missing_reason": c.missing_reason, **prov})
        return rows
    f = c.inputs
    items = len(f.item_seconds)
    measured = {(p.processes, p.balance): p for p in c.measured}
    for b in balances:
        one = {k: predict(f, 1, b, net) for k, net in [("shared-memory", SHARED_MEMORY), *NETWORKS.items()]}
        m1 = measured.get((1, b))
        series = [("shared-memory", SHARED_MEMORY, sorted(n for n, bb in measured if bb == b), c.cores)]
        series += [(k, net, powers_of_two(m.max_processes), None) for k, net in NETWORKS.items()]
        for name, net, counts, cores in series:
            for n in counts:
                pr = predict(f, n, b, net, cores=cores)
                row = {**key, "balance": b, **_network_columns(name, net), "processes": n, "items": items,
                       "item_seconds_total": float(sum(f.item_seconds)), "largest_item_s": float(max(f.item_seconds)),
                       "setup_s": f.setup_s, "first_item_extra_s": f.first_item_extra_s,
                       "processes_exceed_items": n > items, "predicted_frame_s": pr.frame_s,
                       "predicted_speedup": one[name].frame_s / pr.frame_s,
                       "predicted_efficiency": one[name].frame_s / pr.frame_s / n,
                       "compute_s": pr.compute_s, "queue_s": pr.queue_s, "exchange_s": pr.exchange_s,
                       "composite_s": pr.composite_s, "gather_s": pr.gather_s, "sync_s": pr.sync_s,
                       "communication_share": pr.communication_s / pr.frame_s,
                       "compositing_share": pr.composite_s / pr.frame_s,
                       "predicted_bytes_sent": pr.bytes_sent, "predicted_load_imbalance": pr.load_imbalance}
                point = measured.get((n, b)) if name == "shared-memory" else None
                if point is not None and m1 is not None:
                    # The items' costs are per-item medians over the one-process frames: close to their
                    # cost on an idle machine. A machine busy with other work stretches every measured
                    # frame; the speedup over the same run's one process divides that stretch out.
                    row.update({"machine_stretch": m1.frame_s / one[name].frame_s,
                                "measured_speedup": m1.frame_s / point.frame_s,
                                "speedup_error_pct": 100.0 * ((one[name].frame_s / pr.frame_s)
                                                              / (m1.frame_s / point.frame_s) - 1.0)})
                if point is not None:
                    row.update({"measured_frame_s": point.frame_s, "measured_bytes_sent": point.bytes_sent,
                                "measured_efficiency": (m1.frame_s / point.frame_s / n) if m1 else None,
                                "measured_load_imbalance": point.load_imbalance,
                                "error_pct": 100.0 * (pr.frame_s / point.frame_s - 1.0),
                                "bytes_error_pct": 100.0 * (pr.bytes_sent / point.bytes_sent - 1.0)
                                if point.bytes_sent > 0 else None,
                                "cores_shared": point.cores_shared, "slurm_frame_s": None,
                                "slurm_missing_reason": SLURM_MISSING})
                row["image_bytes_source"] = c.image_bytes_source
                row["missing_reason"] = (f"tetcast-mpi refuses {n} processes for {items} items; the model idles "
                                         f"{n - items} of them" if n > items else None)
                rows.append({**row, **prov})
    return rows


def _provenance(c: FrameCase, provenance_of: Callable[[str], Provenance]) -> dict[str, Any]:
    prov = provenance_of(c.mesh_sha256 or "unknown: no frame completed").as_dict()
    if c.git_commit:
        prov.update({"git_commit": c.git_commit, "git_dirty": c.git_dirty})
    return prov


def build_tables(job_files: Sequence[str], tile_size: int, balances: Sequence[str], m: ModelSettings,
                 provenance_of: Callable[[str], Provenance]) -> tuple[pd.DataFrame, pd.DataFrame, list[FrameCase]]:
    cases = [c for f in job_files for c in cases_of_job(f, tile_size)]
    rows = [r for c in cases for r in _rows_of_case(c, balances, m, _provenance(c, provenance_of))]
    df = pd.DataFrame(rows)
    if not df.empty:
        df = df.sort_values(["dataset", "size", "algorithm", "mode", "balance", "network", "processes"],
                            kind="stable").reset_index(drop=True)
    return df, capacity_table(cases, m, provenance_of), cases


def capacity_table(cases: Sequence[FrameCase], m: ModelSettings,
                   provenance_of: Callable[[str], Provenance]) -> pd.DataFrame:
    """Per renderer, at the largest measured image: the largest mesh ``max_processes`` nodes hold
    in the object-space division, from the ledger (the renderer's structures a tet, the largest over
    the datasets; the frame's structures and the program's own bytes held by every process) and from
    the peak RSS (a line through the datasets' peak RSS against their tets: its slope a tet, its
    intercept held by every process)."""
    rows = []
    node = m.node_memory_gib * GIB
    for alg in sorted({c.algorithm for c in cases}):
        mine = [c for c in cases if c.algorithm == alg and c.memory is not None]
        if not mine:
            continue
        size = max(c.size for c in mine)
        at = {c.dataset: c.memory for c in mine if c.size == size}  # one per dataset (both modes hold the same)
        names = sorted(at)
        prov = _provenance(next(c for c in mine if c.size == size), provenance_of)
        base = {"algorithm": alg, "size": size, "datasets": ", ".join(names), "nodes": m.max_processes,
                "node_gib": m.node_memory_gib}
        per_tet = max(at[d].mesh_bytes / at[d].tets for d in names)
        program = min(at[d].peak_rss_bytes - at[d].mesh_bytes - at[d].per_frame_bytes - at[d].framebuffer_bytes
                      for d in names)
        frame = max(at[d].per_frame_bytes + at[d].framebuffer_bytes for d in names)
        replicated = max(0, program) + frame
        rows.append({**base, "basis": "ledger", "bytes_per_tet": per_tet, "replicated_mib": replicated / 2**20,
                     "largest_tets": largest_mesh_tets(m.max_processes, node, per_tet, replicated),
                     "missing_reason": None, **prov})
        tets = np.array([at[d].tets for d in names], dtype=float)
        rss = np.array([at[d].peak_rss_bytes for d in names], dtype=float)
        if len(set(tets)) >= 2:
            slope, intercept = np.polyfit(tets, rss, 1)
            ok = slope > 0
            rows.append({**base, "basis": "peak RSS", "bytes_per_tet": float(slope) if ok else None,
                         "replicated_mib": float(intercept) / 2**20 if ok else None,
                         "largest_tets": largest_mesh_tets(m.max_processes, node, float(slope), max(0.0, intercept))
                         if ok else None,
                         "missing_reason": None if ok else "peak RSS does not grow with the tets over these datasets",
                         **prov})
        else:
            rows.append({**base, "basis": "peak RSS", "missing_reason": "a line needs two datasets of different "
                         "sizes", **prov})
    return pd.DataFrame(rows)


# The figure: one renderer at one size (the configured ones most likely to show the differences).
SERIES = [("visible-faces", "static"), ("visible-faces", "dynamic"), ("image-tiles", "static"),
          ("image-tiles", "dynamic")]


def _pick(df: pd.DataFrame) -> tuple[str, int]:
    algs = list(dict.fromkeys(df["algorithm"]))
    alg = "evfray" if "evfray" in algs else algs[0]
    return alg, int(df[df["algorithm"] == alg]["size"].max())


SHORT = {"visible-faces": "faces", "image-tiles": "tiles"}


def draw(df: pd.DataFrame, stem: str) -> list[str]:
    """Predicted efficiency against P, a row per network and a column per dataset; the measured
    efficiencies (grey, the marker of their line) and the model of this machine at them (crosses)."""
    ok = df.dropna(subset=["predicted_efficiency"]) if "predicted_efficiency" in df.columns else df.iloc[0:0]
    nets = list(NETWORKS)
    datasets = sorted(set(ok["dataset"])) if not ok.empty else ["(none)"]
    fig, axes = figures.subplots(len(nets), len(datasets), figsize=(figures.PAGE_WIDTH_IN, 1.2 + 2.0 * len(nets)),
                                 squeeze=False, layout=figures.LAYOUT)
    alg, size = _pick(ok) if not ok.empty else ("", 0)
    for i, net in enumerate(nets):
        for j, d in enumerate(datasets):
            ax = axes[i][j]
            sel = ok[(ok["dataset"] == d) & (ok["algorithm"] == alg) & (ok["size"] == size)] if not ok.empty else ok
            drawn = False
            for k, (mode, bal) in enumerate(SERIES):
                g = sel[(sel["mode"] == mode) & (sel["balance"] == bal)]
                pred = g[g["network"] == net].sort_values("processes")
                if pred.empty:
                    continue
                ax.plot(pred["processes"], pred["predicted_efficiency"], color="black", linestyle=figures.STYLES[k],
                        linewidth=1, marker=figures.MARKERS[k], markersize=3, fillstyle="none",
                        label=f"{SHORT[mode]}, {bal}")
                here = g[g["network"] == "shared-memory"].dropna(subset=["measured_efficiency"])
                ax.plot(here["processes"], here["measured_efficiency"], linestyle="none", marker=figures.MARKERS[k],
                        markersize=6, color=figures.GREYS[1], label="measured here")
                ax.plot(here["processes"], here["predicted_efficiency"], linestyle="none", marker="x", markersize=5,
                        color="black", label="model of this machine")
                drawn = True
            if not drawn:
                figures._gap(ax, f"no prediction for {d}")
            ax.set_xscale("log", base=2)
            ax.set_ylim(0, 1.15)
            ax.tick_params(labelsize=7)
            ax.grid(True, color="0.85", linewidth=0.5)
            figures.panel_label(ax, f"{d}, {alg} {size}\u00b2, {net}")
            if i == len(nets) - 1:
                ax.set_xlabel("processes (one a node)", fontsize=8)
            if j == 0:
                ax.set_ylabel("efficiency", fontsize=8)
    figures._legend_above(fig, [a for row in axes for a in row], columns=3)
    return figures.save(fig, stem, tight=False)


def latex_rows(df: pd.DataFrame, max_processes: int) -> pd.DataFrame:
    """The rows the paper shows, of the figure's renderer (a page holds no more): the checked points
    and the prediction at the largest P."""
    if df.empty or "network" not in df.columns or "predicted_efficiency" not in df.columns:
        return df
    ok = df.dropna(subset=["predicted_efficiency"])
    if ok.empty:
        return df
    alg, _ = _pick(ok)
    keep = df["error_pct"].notna() if "error_pct" in df.columns else pd.Series(False, index=df.index)
    keep |= (df["network"] != "shared-memory") & (df["processes"] == max_processes)
    keep &= df["algorithm"] == alg
    out = df[keep].copy()
    # Three significant figures in print: the CSV and Markdown keep every digit.
    for col in ("predicted_frame_s", "measured_frame_s"):
        if col in out.columns:
            out[col] = out[col].map(lambda v: float(f"{v:.3g}") if pd.notna(v) else v)
    for col, digits in (("predicted_efficiency", 3), ("communication_share", 3), ("error_pct", 0),
                        ("speedup_error_pct", 0), ("bytes_error_pct", 1)):
        if col in out.columns:
            out[col] = out[col].round(digits)
    return out


def make_outputs(job_files: Sequence[str], tile_size: int, balances: Sequence[str], m: ModelSettings,
                 provenance_of: Callable[[str], Provenance], results: str, log: str) -> None:
    out = output_paths(results)
    df, cap, _ = build_tables(job_files, tile_size, balances, m, provenance_of)
    paper = latex_rows(df, m.max_processes)
    tables.write_table(df, out["csv"][: -len(".csv")],
                       caption="The distributed frame on up to "
                       f"{m.max_processes} nodes, predicted (LogGP model, analysis/cluster_model.py) from the "
                       "measured one-process item costs; shared-memory rows are this machine's measured points "
                       "with the model's error", label="tab:cluster_model",
                       latex_columns=[c for c in LATEX_COLUMNS if c in df.columns])
    # The paper's LaTeX holds only the checked points and the largest P (the CSV and Markdown hold all).
    shown = ", ".join(sorted(set(paper["algorithm"]))) if "algorithm" in paper.columns else ""
    write_text(out["tex"], tables.to_latex(paper, f"The model of {shown} checked against the measured points "
                                           f"(shared-memory rows) and its prediction on {m.max_processes} nodes "
                                           "(every renderer and P: results/tables/cluster_model.md)",
                                           "tab:cluster_model", [c for c in LATEX_COLUMNS if c in paper.columns]))
    if not cap.empty:  # as precise as the estimate is: a tenth of a byte, three figures of tets
        for col in ("bytes_per_tet", "replicated_mib"):
            if col in cap.columns:
                cap[col] = cap[col].round(1)
        if "largest_tets" in cap.columns:
            cap["largest_tets"] = cap["largest_tets"].map(lambda v: float(f"{v:.3g}") if pd.notna(v) else v)
    tables.write_table(cap, out["capacity_csv"][: -len(".csv")],
                       caption=f"The largest mesh {m.max_processes} nodes of {m.node_memory_gib:g} GiB hold with the "
                       "mesh divided between them (object space), per renderer", label="tab:cluster_capacity",
                       latex_columns=[c for c in CAPACITY_LATEX if c in cap.columns])
    draw(df, out["pdf"][: -len(".pdf")])
    with open(log, "w", encoding="utf-8") as f:
        f.write(df.to_string() + "\n\n" + cap.to_string() + "\n")
