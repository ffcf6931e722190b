"""The numbers of the paper (paper/tetcast.tex), as LaTeX macros read from the results directory.

The paper prints no number of its own: each number in its prose is ``\\tcnum{KEY}``, and this module
writes ``numbers.tex`` with one ``\\tcset{KEY}{VALUE}`` per number it found in the results, or
``\\tcunset{KEY}{REASON}`` where the result is not there (the PDF then shows a marked gap with the
reason). It also says which tables and figures exist (``\\tcsettable``/``\\tcsetfigure`` with the
file, or ``\\tcunsettable``/``\\tcunsetfigure`` with the reason), so that the paper shows every
table and figure the config produced and a marked gap for the others.

Sources (all under the results directory; each optional):
  tables/table_7_1.csv      dataset sizes
  tables/evf_vs_teste.csv   EVF-Ray against Teste: share of misses and time due to the memory hierarchy
  tables/claims.csv         the verdict on each claim of the thesis
  tables/*.csv              provenance (commit, config, compiler, CPU, date) of the run
  meshes/*.info.json        the meshes that were prepared

Usage: python -m analysis.paper_numbers --results DIR --tables T... --figures F... --out FILE
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import statistics
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from analysis import atomic
from analysis.tables import latex_escape

NOT_IN_CONFIG = "not measured in this config"

# Every table and figure the paper has a place for, with the name it is shown under.
PAPER_TABLES = {
    "table_7_1": "Table 7.1",
    "table_7_2": "Table 7.2",
    "table_7_3": "Table 7.3",
    "table_7_4": "Table 7.4",
    "table_7_5": "Table 7.5",
    "table_8_1": "Table 8.1",
    "table_8_2": "Table 8.2",
    "table_8_3": "Table 8.3",
    "evf_vs_teste": "EVF-Ray against Teste",
    "papi": "PAPI counters",
    "claims": "Claims",
    "performance_summary": "Performance on the authors' scene",
    "scaling_fits": "Cost as the work grows",
    "cluster_model": "The cluster model against the measured points",
    "cluster_capacity": "The largest mesh of the object-space division",
}
# Tables of stages that run from a config of their own (`make performance`): shown when the results
# directory has them, whatever the config of the paper's run (their rows carry their own provenance),
# else a gap saying what makes them.
OPTIONAL_TABLES = {"performance_summary": "run `make performance` (configs/performance.yaml)",
                   "peers": "run `make peers` (the peers stage of configs/performance.yaml)",
                   "scaling_fits": "run `make scaling` (configs/scaling.yaml)",
                   "cluster_model": "run `make cluster` (configs/cluster.yaml)",
                   "cluster_capacity": "run `make cluster` (configs/cluster.yaml)"}
# Figures of such stages, likewise.
OPTIONAL_FIGURES = {"scaling": "run `make scaling` (configs/scaling.yaml)",
                    "cluster_model_figure": "run `make cluster` (configs/cluster.yaml)"}
# A figure whose key differs from its file's name: tables and figures share the paper's names, and
# the cluster model's table and figure are both cluster_model.*.
FIGURE_FILES = {"cluster_model_figure": "cluster_model"}
PAPER_FIGURES = {
    "fig_7_1": "Figure 7.1",
    "fig_7_2": "Figure 7.2",
    "fig_8_1": "Figure 8.1",
    "fig_8_2": "Figure 8.2",
    "fig_8_3": "Figure 8.3",
    "fig_8_4": "Figure 8.4",
    "fig_8_5": "Figure 8.5",
    "fig_8_6": "Figure 8.6",
    "fig_8_7": "Figure 8.7",
    "fig_time": "time figure, not in the thesis",
    "scaling": "scaling figure, not in the thesis",
    "cluster_model_figure": "cluster model figure, not in the thesis",
}
PROVENANCE = ("git_commit", "git_dirty", "config", "compiler", "cpu", "date")


@dataclass(frozen=True)
class Missing:
    reason: str


Value = str | Missing


def _read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def _fmt(x: float, digits: int = 2) -> str:
    return f"{x:.{digits}f}"


def _float(cell: str | None) -> float | None:
    if cell is None or cell.strip() == "":
        return None
    try:
        v = float(cell)
    except ValueError:
        return None
    return None if math.isnan(v) else v


def provenance_numbers(tables_dir: Path, tables: Iterable[str]) -> dict[str, Value]:
    """The run's provenance from the first table that records it; the date is the latest row's."""
    out: dict[str, Value] = {}
    dates = []
    for t in tables:
        path = tables_dir / f"{t}.csv"
        if not path.is_file():
            continue
        for row in _read_csv(path):
            if row.get("git_commit"):
                for key in PROVENANCE:
                    if key != "date" and f"run.{key}" not in out and row.get(key):
                        out[f"run.{key}"] = row[key]
                if row.get("date"):
                    dates.append(row["date"])
    if "run.git_commit" in out and isinstance(out["run.git_commit"], str):
        out["run.commit_short"] = out["run.git_commit"][:12]
    if dates:
        out["run.date"] = max(dates)
    for key in (*(f"run.{k}" for k in PROVENANCE), "run.commit_short"):
        out.setdefault(key, Missing("no table of this run records it"))
    return out


def dataset_numbers(tables_dir: Path, configured: bool) -> dict[str, Value]:
    path = tables_dir / "table_7_1.csv"
    if not configured or not path.is_file():
        return {"datasets.count": Missing(NOT_IN_CONFIG if not configured else "table_7_1.csv is missing")}
    rows = _read_csv(path)
    measured = [r for r in rows if _float(r.get("tets")) is not None]
    out: dict[str, Value] = {
        "datasets.count": str(len(measured)),
        "datasets.listed": str(len(rows)),
        "datasets.absent": ", ".join(r["dataset"] for r in rows if r not in measured) or "none",
    }
    for r in rows:
        for col in ("vertices", "tets", "faces", "boundary_faces"):
            v = _float(r.get(col))
            out[f"datasets.{r['dataset']}.{col}"] = (
                f"{int(v):,}".replace(",", "{,}") if v is not None else Missing(f"{r['dataset']} was not prepared")
            )
    return out


def evf_vs_teste_numbers(tables_dir: Path, configured: bool) -> dict[str, Value]:
    """The share of EVF-Ray's cost that the difference to Teste (the memory hierarchy) accounts for,
    averaged over the measured sizes, per subset, cache geometry and quantity; the thesis's value
    beside it."""
    keys = [f"evfteste.{s}.{q}" for s in ("whole", "faces32") for q in ("thesis.D1mr", "thesis.D2mr", "time")]
    path = tables_dir / "evf_vs_teste.csv"
    if not configured or not path.is_file():
        reason = NOT_IN_CONFIG if not configured else "evf_vs_teste.csv is missing"
        return {k: Missing(reason) for k in keys} | {"evfteste.sizes": Missing(reason)}
    groups: dict[str, list[float]] = {}
    thesis: dict[str, str] = {}
    sizes = set()
    for r in _read_csv(path):
        geometry = (r.get("geometry") or "").strip()
        parts = [r.get("subset"), geometry if geometry not in ("", "-") else None, r.get("quantity")]
        key = "evfteste." + ".".join(p for p in parts if p)
        v = _float(r.get("difference_pct"))
        if v is not None:
            groups.setdefault(key, []).append(v)
            sizes.add(int(float(r["size"])))
        t = _float(r.get("thesis_pct"))
        if t is not None:
            thesis[key] = _fmt(t)
    out: dict[str, Value] = {}
    for key, values in groups.items():
        out[key] = _fmt(statistics.fmean(values))
        out[key + ".n"] = str(len(values))
    for key, t in thesis.items():
        out[key + ".thesis"] = t
    for k in keys:
        out.setdefault(k, Missing("no measured pair of EVF-Ray and Teste in this run"))
        out.setdefault(k + ".thesis", Missing("the thesis table gives no value here"))
    out["evfteste.sizes"] = ", ".join(str(s) for s in sorted(sizes)) if sizes else Missing("no measured size")
    return out


def claims_numbers(tables_dir: Path, configured: bool) -> dict[str, Value]:
    """Counts of the claims table's verdicts, by row (a check); ``claims.claims`` is the number of
    the thesis's claims they check (27a and 27b are one claim). A verdict's detail ("not checked in
    this run: needs configs/claims.yaml") is left out of its count's name."""
    path = tables_dir / "claims.csv"
    if not configured or not path.is_file():
        reason = NOT_IN_CONFIG if not configured else "claims.csv is missing"
        return {"claims.total": Missing(reason), "claims.claims": Missing(reason)}
    rows = _read_csv(path)
    out: dict[str, Value] = {"claims.total": str(len(rows))}
    out["claims.claims"] = str(len({(r.get("claim") or "").rstrip("abcdefgh") for r in rows}))
    counts: dict[str, int] = {}
    for r in rows:
        verdict = (r.get("verdict") or "").split(":", 1)[0].strip() or "no verdict"
        counts[verdict] = counts.get(verdict, 0) + 1
    for verdict, n in counts.items():
        out["claims." + verdict.replace(" ", "_")] = str(n)
    out["claims.summary"] = "; ".join(f"{v}: {n}" for v, n in sorted(counts.items(), key=lambda kv: -kv[1]))
    for v in ("holds", "holds_partly", "fails", "not_checkable_here", "not_checked_in_this_run"):
        out.setdefault(f"claims.{v}", "0")
    return out


def cache_numbers(valgrind_dir: Path) -> dict[str, Value]:
    """The cache geometries Callgrind simulated, as its runs record them."""
    out: dict[str, Value] = {}
    for geometry in ("thesis", "host"):
        for p in sorted(valgrind_dir.glob(f"*/*-{geometry}.json")) if valgrind_dir.is_dir() else []:
            with p.open(encoding="utf-8") as f:
                simulated = json.load(f).get("simulated")
            if simulated:
                if isinstance(simulated, Mapping):
                    simulated = "; ".join(f"{k}: {v}" for k, v in simulated.items())
                out[f"cache.{geometry}"] = str(simulated)
                break
        out.setdefault(f"cache.{geometry}", Missing(f"no Callgrind run with the {geometry} geometry in this config"))
    return out


def size_numbers(tables_dir: Path, tables: Iterable[str]) -> dict[str, Value]:
    """The image sizes (pixels on a side) the run's tables hold."""
    sizes = set()
    for t in tables:
        path = tables_dir / f"{t}.csv"
        if path.is_file():
            for row in _read_csv(path):
                v = _float(row.get("size"))
                if v is not None:
                    sizes.add(int(v))
    if not sizes:
        return {"run.sizes": Missing("no table of this run has image sizes")}
    return {"run.sizes": ", ".join(str(s) for s in sorted(sizes))}


PERFORMANCE_KEYS = {  # key: column of tables/performance_summary.csv
    "fast.vs_authors": "evfray-fast_vs_authors",
    "fast.msteps": "evfray-fast_msteps_per_s",
    "fast.ir_per_step": "evfray-fast_ir_per_step",
    "fast.bytes_ratio": "evfray-fast_bytes_ratio",
    "fast.ir_vs_authors": "evfray-fast_ir_vs_authors",
    "fast.speedup": "evfray-fast_t2_speedup",
    "fast.tiles_speedup": "evfray-fast_t2_tiles_speedup",
    "evfray.vs_authors": "evfray_vs_authors",
    "evfray.vs_vtk_bunyk": "evfray_vs_vtk_bunyk",
    "evfray.ir_vs_authors": "evfray_ir_vs_authors",
    "evfray.speedup": "evfray_t2_speedup",
    "evfray.tiles_speedup": "evfray_t2_tiles_speedup",
}


def performance_numbers(tables_dir: Path) -> dict[str, Value]:
    """``perf.<key>.min`` and ``.max`` over the datasets and sizes of the performance summary."""
    path = tables_dir / "performance_summary.csv"
    out: dict[str, Value] = {}
    rows = _read_csv(path) if path.is_file() else []
    for key, col in PERFORMANCE_KEYS.items():
        vals = [v for v in (_float(r.get(col)) for r in rows) if v is not None]
        for end, pick in (("min", min), ("max", max)):
            if vals:
                out[f"perf.{key}.{end}"] = _fmt(pick(vals), 1 if key.endswith(("msteps", "ir_per_step")) else 2)
            else:
                out[f"perf.{key}.{end}"] = Missing(f"not in the results: {OPTIONAL_TABLES['performance_summary']}"
                                                   if not rows else f"no {col} in {path.name}")
    return out


# peers.<renderer>.vs_<peer>.min/.max: the peers table's same-run ratios (peer time over tetcast's,
# median of the rounds) over its datasets and sizes, one thread.
PEER_NUMBERS = (("evfray-fast", "authors"), ("evfray", "authors"), ("evfray-fast", "vtk-bunyk-preint"),
                ("evfray", "vtk-bunyk-preint"), ("evfray-fast", "vtk-bunyk-linear"), ("evfray", "vtk-bunyk-linear"),
                ("zsweep", "vtk-zsweep"), ("bunyk", "vtk-bunyk-linear"))


def peer_numbers(tables_dir: Path) -> dict[str, Value]:
    """``peers.<renderer>.vs_<peer>.{min,max}`` and the share of pixels within 2/255 of the authors'
    image (``peers.<renderer>.authors_within2.{min,max}``, percent), one thread."""
    path = tables_dir / "peers.csv"
    rows = [r for r in _read_csv(path) if r.get("threads") == "1"] if path.is_file() else []
    out: dict[str, Value] = {}
    why = f"not in the results: {OPTIONAL_TABLES['peers']}" if not path.is_file() else None
    for renderer, peer in PEER_NUMBERS:
        sel = [r for r in rows if r.get("renderer") == renderer and r.get("peer") == peer]
        keys = {f"peers.{renderer}.vs_{peer}": [_float(r.get("ratio_median")) for r in sel]}
        if peer == "authors":
            keys[f"peers.{renderer}.authors_within2"] = [
                None if _float(r.get("share_within_2")) is None else 100 * _float(r.get("share_within_2")) for r in sel]
        for key, raw in keys.items():
            vals = [v for v in raw if v is not None]
            for end, pick in (("min", min), ("max", max)):
                if vals:
                    out[f"{key}.{end}"] = _fmt(pick(vals), 2)
                else:
                    out[f"{key}.{end}"] = Missing(why or f"{peer} was not measured against {renderer} in this run "
                                                  f"(tables/peers.csv says why)")
    return out


# scaling.<key>: evfray-fast's growth from the scaling stage's tables (``make scaling``).
SCALING_RENDERER = "evfray-fast"


def scaling_numbers(tables_dir: Path) -> dict[str, Value]:
    """``scaling.fast.*``: evfray-fast's exponents against pixels and tets and its spread of tet steps a
    second (the first family and image mesh of the fits table), and its largest measured frame (tets,
    size, seconds, bytes a tet); each Missing with the reason where the stage has not run."""
    fits_path, rows_path = tables_dir / "scaling_fits.csv", tables_dir / "scaling.csv"
    why = Missing(f"not in the results: {OPTIONAL_TABLES['scaling_fits']}")
    keys = ("tets_exponent", "pixels_exponent", "steps_spread", "largest_tets", "largest_size", "largest_frame_s",
            "largest_bytes_per_tet")
    out: dict[str, Value] = {f"scaling.fast.{k}": why for k in keys}
    if not fits_path.is_file() or not rows_path.is_file():
        return out
    fits = [r for r in _read_csv(fits_path) if r.get("algorithm") == SCALING_RENDERER and _float(r.get("exponent")) is not None]
    for against, key in (("tets", "tets_exponent"), ("pixels", "pixels_exponent")):
        sel = [r for r in fits if r.get("against") == against]
        if sel:
            out[f"scaling.fast.{key}"] = _fmt(_float(sel[0]["exponent"]), 2)
            if against == "tets" and _float(sel[0].get("steps_per_s_max_over_min")) is not None:
                out["scaling.fast.steps_spread"] = _fmt(_float(sel[0]["steps_per_s_max_over_min"]), 2)
    measured = [r for r in _read_csv(rows_path) if r.get("algorithm") == SCALING_RENDERER and r.get("status") == "measured"]
    if measured:
        big = max(measured, key=lambda r: (int(r["tets"]), int(r["size"])))
        out["scaling.fast.largest_tets"] = f"{int(big['tets']):,}".replace(",", "{,}")
        out["scaling.fast.largest_size"] = big["size"]
        out["scaling.fast.largest_frame_s"] = _fmt(_float(big["frame_s"]), 1)
        out["scaling.fast.largest_bytes_per_tet"] = _fmt(_float(big["bytes_per_tet"]), 1)
    return out


# cluster.*: the cluster stage's measured points and its model of many nodes (``make cluster``).
CLUSTER_NETWORKS = ("10GbE", "100Gb")
CLUSTER_MODES = {"visible-faces": "faces", "image-tiles": "tiles"}
CLUSTER_BALANCES = ("static", "dynamic")


def _big(n: float) -> str:
    """A count too large to read in digits: millions or billions, two significant digits and more."""
    for unit, scale in (("trillion", 1e12), ("billion", 1e9), ("million", 1e6)):
        if n >= scale:
            return f"{n / scale:,.0f} {unit}".replace(",", "{,}") if n >= 100 * scale else f"{n / scale:.1f} {unit}"
    return f"{n:,.0f}".replace(",", "{,}")


def _span(out: dict[str, Value], key: str, vals: list[float], digits: int, why: str) -> None:
    for end, pick in (("min", min), ("max", max)):
        out[f"{key}.{end}"] = _fmt(pick(vals), digits) if vals else Missing(why)


def cluster_numbers(tables_dir: Path) -> dict[str, Value]:
    """The measured points (tables/cluster.csv), the model's error at them and its answers
    (tables/cluster_model.csv: each key's min and max over the datasets, sizes and renderers), and
    the object-space division's largest mesh (tables/cluster_capacity.csv)."""
    why = f"not in the results: {OPTIONAL_TABLES['cluster_model']}"
    out: dict[str, Value] = {}
    measured_path, model_path, cap_path = (tables_dir / f"{t}.csv" for t in ("cluster", "cluster_model",
                                                                                "cluster_capacity"))
    measured = _read_csv(measured_path) if measured_path.is_file() else []
    rows = _read_csv(model_path) if model_path.is_file() else []
    for n in (2, 4):
        sel = [r for r in measured if r.get("processes") == str(n)]
        _span(out, f"cluster.measured.p{n}.efficiency", [v for v in (_float(r.get("efficiency")) for r in sel)
                                                          if v is not None], 2, why)
        out[f"cluster.measured.p{n}.shared"] = (("yes" if any(r.get("cores_shared") == "True" for r in sel) else "no")
                                                if sel else Missing(why))
    cores = {r.get("cores") for r in measured if r.get("cores")}
    out["cluster.measured.cores"] = ", ".join(sorted(cores)) if cores else Missing(why)
    out["cluster.measured.cases"] = (", ".join(sorted({f"{r['dataset']} at {r['size']}" for r in measured}))
                                     if measured else Missing(why))
    out["cluster.measured.algorithms"] = (", ".join(sorted({r["algorithm"] for r in measured})) if measured
                                          else Missing(why))
    checked = [r for r in rows if r.get("network") == "shared-memory" and _float(r.get("error_pct")) is not None]
    for n in (1, 2, 4):
        errs = [abs(_float(r["error_pct"])) for r in checked if r.get("processes") == str(n)]
        out[f"cluster.error.p{n}.median"] = _fmt(statistics.median(errs), 0) if errs else Missing(why)
        out[f"cluster.error.p{n}.max"] = _fmt(max(errs), 0) if errs else Missing(why)
    for n in (2, 4):
        errs = [abs(v) for v in (_float(r.get("speedup_error_pct")) for r in checked if r.get("processes") == str(n))
                if v is not None]
        out[f"cluster.speedup_error.p{n}.median"] = _fmt(statistics.median(errs), 0) if errs else Missing(why)
        out[f"cluster.speedup_error.p{n}.max"] = _fmt(max(errs), 0) if errs else Missing(why)
    stretch = [v for v in (_float(r.get("machine_stretch")) for r in checked if r.get("processes") == "1")
               if v is not None]
    _span(out, "cluster.machine_stretch", stretch, 2, why)
    imb = [abs(_float(r["predicted_load_imbalance"]) - _float(r["measured_load_imbalance"])) for r in checked
           if _float(r.get("predicted_load_imbalance")) is not None and _float(r.get("measured_load_imbalance")) is not None]
    out["cluster.imbalance_error.max"] = _fmt(max(imb), 2) if imb else Missing(why)
    berrs = [abs(v) for v in (_float(r.get("bytes_error_pct")) for r in checked) if v is not None]
    out["cluster.bytes_error.max"] = _fmt(max(berrs), 1) if berrs else Missing(why)
    if rows:
        out["cluster.model.max_processes"] = str(max(int(r["processes"]) for r in rows))
    else:
        out["cluster.model.max_processes"] = Missing(why)
    comp = [_float(r.get("compositing_share")) for r in rows if r.get("network") in CLUSTER_NETWORKS]
    comp = [100 * v for v in comp if v is not None]
    out["cluster.compositing_share.max"] = _fmt(max(comp), 1) if comp else Missing(why)
    top = max((int(r["processes"]) for r in rows), default=0)
    groups: dict[tuple[str, ...], list[dict[str, str]]] = {}
    for r in rows:
        if r.get("network") in CLUSTER_NETWORKS and _float(r.get("predicted_frame_s")) is not None:
            groups.setdefault((r["network"], r["mode"], r["balance"], r["dataset"], r["size"], r["algorithm"]),
                              []).append(r)
    for net in CLUSTER_NETWORKS:
        for mode, short in CLUSTER_MODES.items():
            base = f"cluster.{net}.{short}"
            p_half, eff_top, comm_p, share_top, gain, best_items = [], [], [], [], [], []
            for bal in CLUSTER_BALANCES:
                for key, g in groups.items():
                    if key[:3] != (net, mode, bal):
                        continue
                    g = sorted(g, key=lambda r: int(r["processes"]))
                    eff = [(int(r["processes"]), _float(r["predicted_efficiency"])) for r in g]
                    p_half.append(max(n for n, e in eff if e is not None and e >= 0.5))
                    last = g[-1]
                    if int(last["processes"]) == top:
                        eff_top.append(_float(last["predicted_efficiency"]))
                        share_top.append(100 * _float(last["communication_share"]))
                    dom = [int(r["processes"]) for r in g if (_float(r.get("communication_share")) or 0) > 0.5]
                    comm_p.append(min(dom) if dom else None)
                    if bal == "dynamic":
                        stat = groups.get((net, mode, "static", *key[3:]), [])
                        st = {int(r["processes"]): _float(r["predicted_frame_s"]) for r in stat}
                        gain += [st[int(r["processes"])] / _float(r["predicted_frame_s"]) for r in g
                                 if int(r["processes"]) in st and int(r["processes"]) <= int(r["items"])]
                        best_items.append(_float(last["item_seconds_total"]) / _float(last["largest_item_s"]))
            _span(out, f"{base}.p_half", [float(v) for v in p_half], 0, why)
            _span(out, f"{base}.eff_top", [v for v in eff_top if v is not None], 3, why)
            _span(out, f"{base}.comm_share_top", share_top, 0, why)
            doms = [v for v in comm_p if v is not None]
            out[f"{base}.comm_dominates_p"] = (str(min(doms)) if doms else f"none up to {top}") if comm_p else Missing(why)
            _span(out, f"{base}.dynamic_gain", gain, 2, why)
            _span(out, f"{base}.item_bound", best_items, 0, why)
    # Which division keeps an efficiency of one half to more processes: per case (dataset, size,
    # renderer) the better balance of each division, then the division that wins more cases.
    for net in CLUSTER_NETWORKS:
        wins = {"visible-faces": 0, "image-tiles": 0}
        cases = {k[3:] for k in groups if k[0] == net}
        for case in cases:
            best = {}
            for mode in CLUSTER_MODES:
                reach = [max((int(r["processes"]) for r in groups.get((net, mode, b, *case), [])
                              if (_float(r["predicted_efficiency"]) or 0) >= 0.5), default=0) for b in CLUSTER_BALANCES]
                best[mode] = max(reach)
            if best["visible-faces"] != best["image-tiles"]:
                wins[max(best, key=best.get)] += 1
        if not cases:
            out[f"cluster.{net}.further"] = Missing(why)
        elif wins["visible-faces"] == wins["image-tiles"]:
            out[f"cluster.{net}.further"] = "neither division"
        else:
            winner = max(wins, key=wins.get)
            out[f"cluster.{net}.further"] = (f"{'groups of visible faces' if winner == 'visible-faces' else 'image tiles'}"
                                             f" (in {wins[winner]} of {len(cases)} cases)")
    items = {}
    for r in rows:
        if r.get("network") == "10GbE" and r.get("processes") == "1":
            items.setdefault(r["mode"], []).append(int(r["items"]))
    for mode, short in CLUSTER_MODES.items():
        _span(out, f"cluster.items.{short}", [float(v) for v in items.get(mode, [])], 0, why)
    cap = _read_csv(cap_path) if cap_path.is_file() else []
    for alg in ("vfray", "evfray", "evfray-fast"):
        for basis, short in (("ledger", "ledger"), ("peak RSS", "rss")):
            sel = [r for r in cap if r.get("algorithm") == alg and r.get("basis") == basis
                   and _float(r.get("largest_tets")) is not None]
            key = f"cluster.capacity.{alg}.{short}"
            reason = why if not cap else f"{alg} ({basis}) not in {cap_path.name}"
            out[f"{key}.tets"] = _big(_float(sel[0]["largest_tets"])) if sel else Missing(reason)
            out[f"{key}.bytes_per_tet"] = _fmt(_float(sel[0]["bytes_per_tet"]), 0) if sel else Missing(reason)
            out[f"{key}.replicated_mib"] = _fmt(_float(sel[0]["replicated_mib"]), 0) if sel else Missing(reason)
    out["cluster.capacity.nodes"] = cap[0]["nodes"] if cap else Missing(why)
    out["cluster.capacity.node_gib"] = cap[0]["node_gib"] if cap else Missing(why)
    return out


def mesh_numbers(meshes_dir: Path) -> dict[str, Value]:
    infos = sorted(meshes_dir.glob("*.info.json")) if meshes_dir.is_dir() else []
    if not infos:
        return {"meshes.count": Missing("no mesh was prepared")}
    names, tets = [], 0
    for p in infos:
        with p.open(encoding="utf-8") as f:
            info = json.load(f)
        names.append(info.get("mesh", p.name.removesuffix(".info.json")))
        tets += int(info.get("tets", 0))
    return {"meshes.count": str(len(names)), "meshes.names": ", ".join(names), "meshes.tets_total": f"{tets:,}".replace(",", "{,}")}


def collect(results: Path, tables: Iterable[str], figures: Iterable[str]) -> tuple[dict[str, Value], dict[str, Value], dict[str, Value]]:
    """(numbers, tables, figures): each name mapped to its value or file, or to Missing(reason)."""
    results = Path(results)
    tables, figures = list(tables), list(figures)
    tables_dir = results / "tables"
    numbers: dict[str, Value] = {}
    numbers |= provenance_numbers(tables_dir, tables)
    numbers |= dataset_numbers(tables_dir, "table_7_1" in tables)
    numbers |= evf_vs_teste_numbers(tables_dir, "evf_vs_teste" in tables)
    numbers |= claims_numbers(tables_dir, "claims" in tables)
    numbers |= mesh_numbers(results / "meshes")
    numbers |= cache_numbers(results / "valgrind")
    numbers |= size_numbers(tables_dir, tables)
    numbers |= performance_numbers(tables_dir)
    numbers |= peer_numbers(tables_dir)
    numbers |= scaling_numbers(tables_dir)
    numbers |= cluster_numbers(tables_dir)
    numbers["run.tables"] = str(len(tables))
    numbers["run.figures"] = str(len(figures))

    table_files: dict[str, Value] = {}
    for t in PAPER_TABLES:
        path = tables_dir / f"{t}.tex"
        if t in OPTIONAL_TABLES and t not in tables:
            table_files[t] = str(path.resolve()) if path.is_file() else Missing(f"not in the results: {OPTIONAL_TABLES[t]}")
        elif t not in tables:
            table_files[t] = Missing(NOT_IN_CONFIG)
        elif not path.is_file():
            table_files[t] = Missing(f"the config asks for it, but {path} is missing")
        else:
            table_files[t] = str(path.resolve())
    figure_files: dict[str, Value] = {}
    for f in PAPER_FIGURES:
        path = results / "figures" / f"{FIGURE_FILES.get(f, f)}.pdf"
        if f in OPTIONAL_FIGURES and f not in figures:
            figure_files[f] = str(path.resolve()) if path.is_file() else Missing(f"not in the results: {OPTIONAL_FIGURES[f]}")
        elif f not in figures:
            figure_files[f] = Missing(NOT_IN_CONFIG)
        elif not path.is_file():
            figure_files[f] = Missing(f"the config asks for it, but {path} is missing")
        else:
            figure_files[f] = str(path.resolve())
    return numbers, table_files, figure_files


def _check_path(path: str) -> str:
    bad = set(path) & set(" %#{}\\$&^~")
    if bad:
        raise ValueError(f"{path}: LaTeX cannot \\input a path with {''.join(sorted(bad))!r}; move the results directory")
    return path


def to_tex(numbers: Mapping[str, Value], tables: Mapping[str, Value], figures: Mapping[str, Value], source: str) -> str:
    lines = [
        f"% Written by analysis/paper_numbers.py from {latex_escape(source)}; do not edit.",
        "% \\tcset{key}{value}: a number of the results; \\tcunset{key}{reason}: not in the results.",
    ]
    for key in sorted(numbers):
        v = numbers[key]
        if isinstance(v, Missing):
            lines.append(f"\\tcunset{{{key}}}{{{latex_escape(v.reason)}}}")
        else:
            # Values are plain text except the {,} thousands separators written above.
            text = v if "{,}" in v else latex_escape(v)
            lines.append(f"\\tcset{{{key}}}{{{text}}}")
    for kind, entries, names in (("table", tables, PAPER_TABLES), ("figure", figures, PAPER_FIGURES)):
        for key, v in entries.items():
            label = latex_escape(names[key])
            if isinstance(v, Missing):
                lines.append(f"\\tcunset{kind}{{{key}}}{{{label}}}{{{latex_escape(v.reason)}}}")
            else:
                lines.append(f"\\tcset{kind}{{{key}}}{{{label}}}{{{_check_path(v)}}}")
    return "\n".join(lines) + "\n"


def write(results: Path, tables: Iterable[str], figures: Iterable[str], out: Path) -> Path:
    numbers, table_files, figure_files = collect(results, tables, figures)
    atomic.write_text(out, to_tex(numbers, table_files, figure_files, str(results)))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Write the paper's numbers.tex from a results directory.")
    p.add_argument("--results", type=Path, required=True)
    p.add_argument("--tables", nargs="*", default=[], help="tables the config produces")
    p.add_argument("--figures", nargs="*", default=[], help="figures the config produces")
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)
    if not args.results.is_dir():
        print(f"paper_numbers: {args.results}: not a directory", file=sys.stderr)
        return 1
    try:
        write(args.results, args.tables, args.figures, args.out)
    except (OSError, ValueError, KeyError, csv.Error, json.JSONDecodeError) as e:
        print(f"paper_numbers: {e}", file=sys.stderr)
        return 1
    print(f"paper_numbers: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
