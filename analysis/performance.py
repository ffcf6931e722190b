"""Stage "performance" (rules/performance.smk, `make performance`): every renderer on
the authors' own scene (``--scene peer-vfray``), single and multi-thread:

- frame time: one ``tetcast-bench`` process per (dataset, size) holding a case for every algorithm
  on every thread count (``ALGORITHM@tN``; the VF family's default work split, groups of visible
  faces), plus, above one thread, ``tile_algorithms`` with ``work_split: image-tiles``
  (``ALGORITHM@tN-tiles``); repetitions interleaved at random (Google Benchmark's ``--benchmark_enable_random_interleaving``)
  so that a shared machine's load falls on all of them alike, and a speedup is the ratio of two
  medians from one run; the median over repetitions;
- instructions per tet step: ``tetcast render`` under Callgrind with collection limited to the frame
  (``--collect-atstart=no``; cpp/src/measure/callgrind_region.h), single thread, at one size;
- bytes: the renderer's own structures at their peak (its memory ledger), against the bytes of the
  mesh (16 B a vertex, 16 B a tet), its connectivity (16 B a tet) and the float RGBA image;
- ratios: to the faithful ``evfray`` in the same run, the thread speedup, and to the peers (the
  authors' EVF-Ray code, VTK's Bunyk with its default pre-integrated integrator) as the peers stage
  measured them in the same config's run, peer and renderer timed in alternating rounds
  (``vs_authors``, ``vs_vtk_bunyk``: the median of the per-round ratios, from tables/peers.csv;
  analysis/peers/table.py). No ratio divides by a time measured in another run;
- instructions against the authors' code (``ir_vs_authors``: its instructions per tet step over
  ours, above 1 when tetcast executes fewer), both counted by Callgrind on the same frame at
  ``callgrind_size``: the authors' program built by the peers stage, with collection limited to its
  ray-cast kernel, and its instructions divided by the tet steps tetcast's ``evfray`` takes on that
  frame (the authors' code does not count its steps; on spx2 at 512 the two counts were seen to
  differ by 31 in 12.5 million). Unlike a ratio of times, it does not move with the load of a shared
  machine.

Outputs, under the results directory:
  performance/time/<dataset>-<size>.json            Google Benchmark's JSON of one process
  performance/ir/<dataset>-<algorithm>.json           Ir, steps and the metrics of one Callgrind run
  tables/performance.{csv,md,tex}
  tables/performance_summary.{csv,md,tex}   the paper's view: evfray and evfray-fast per dataset and size
A measurement that is absent (a renderer that refused, a run that failed) is an empty cell with
the reason in ``missing_reason``, never 0.
"""

from __future__ import annotations

import json
import os
import re
import statistics
import subprocess
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from analysis import callgrind, tables
from analysis.atomic import write_text
from analysis.provenance import Provenance

# Bytes per item of the memory yardstick "mesh + connectivity + image".
VERTEX_BYTES = 16  # x, y, z, scalar in float
TET_BYTES = 16  # four vertex ids
CONNECTIVITY_BYTES = 16  # four neighbours
PIXEL_BYTES = 16  # RGBA in float

LATEX_COLUMNS = ("dataset", "size", "algorithm", "threads", "work_split", "frame_s", "msteps_per_s", "ir_per_step",
                 "bytes_ratio", "vs_evfray", "vs_authors", "ir_vs_authors", "speedup")


class PerformanceInputError(ValueError):
    """A measurement file does not have what the table needs."""


@dataclass(frozen=True)
class PerformanceSettings:
    datasets: tuple[str, ...] = ()
    sizes: tuple[int, ...] = ()
    algorithms: tuple[str, ...] = ()
    threads: tuple[int, ...] = (1,)
    # Renderers also timed with the image-tile split on every thread count above 1 (the VF family).
    tile_algorithms: tuple[str, ...] = ()
    repetitions: int = 5
    scene: str = "peer-vfray"
    binary: str = "build/bin/tetcast-bench"  # relative to the repository
    callgrind_size: int = 256

    @property
    def enabled(self) -> bool:
        return bool(self.datasets and self.sizes and self.algorithms)


def parse_settings(section: Mapping[str, Any] | None) -> PerformanceSettings:
    s = dict(section or {})
    return PerformanceSettings(
        datasets=tuple(s.get("datasets", ())),
        sizes=tuple(int(x) for x in s.get("sizes", ())),
        algorithms=tuple(s.get("algorithms", ())),
        threads=tuple(int(x) for x in s.get("threads", (1,))),
        tile_algorithms=tuple(s.get("tile_algorithms", ())),
        repetitions=int(s.get("repetitions", 5)),
        scene=str(s.get("scene", "peer-vfray")),
        binary=str(s.get("binary", "build/bin/tetcast-bench")),
        callgrind_size=int(s.get("callgrind_size", 256)),
    )


# Work splits as the scene key work_split.mode names them; a case variant "tN-tiles" is the tile split,
# "tN-faces" the visible-face split named, "tN" the renderer's default (visible faces). "-scalar" after
# any (evfray-fast's scalar walk, simd=off) is a renderer of its own, ALGORITHM@scalar, as the peers
# stage names it.
FACES, TILES = "visible-faces", "image-tiles"
TIME_STEM = re.compile(r"^(?P<dataset>.+)-(?P<size>\d+)$")
VARIANT = re.compile(r"^t(?P<threads>\d+)(?:(?P<tiles>-tiles)|-faces)?(?P<scalar>-scalar)?$")


def time_path(results: str, dataset: str, size: int) -> str:
    return os.path.join(results, "performance", "time", f"{dataset}-{size}.json")


def variants(p: PerformanceSettings) -> list[tuple[str, int, str]]:
    """(algorithm, threads, split) of every timed case of one process."""
    out = [(a, t, FACES) for t in p.threads for a in p.algorithms]
    return out + [(a, t, TILES) for t in p.threads if t > 1 for a in p.tile_algorithms]


def case_variant(threads: int, split: str) -> str:
    return f"t{threads}" + ("-tiles" if split == TILES else "")


def ir_path(results: str, dataset: str, algorithm: str) -> str:
    return os.path.join(results, "performance", "ir", f"{dataset}-{algorithm}.json")


def table_paths(results: str) -> list[str]:
    return [os.path.join(results, "tables", f"{stem}.{ext}") for stem in ("performance", "performance_summary")
            for ext in ("csv", "md", "tex")]


def targets(p: PerformanceSettings, results: str) -> list[str]:
    return table_paths(results) if p.enabled else []


def time_inputs(p: PerformanceSettings, results: str) -> list[str]:
    return [time_path(results, d, s) for d in p.datasets for s in p.sizes]


def ir_inputs(p: PerformanceSettings, results: str) -> list[str]:
    return [ir_path(results, d, a) for d in p.datasets for a in p.algorithms]


AUTHORS_IR = "authors"  # the authors' kernel's record sits beside ours: performance/ir/<dataset>-authors.json
STEPS_FROM = "evfray"  # whose tet steps the authors' instructions are divided by


def authors_ir_inputs(p: PerformanceSettings, results: str, peers_enabled: bool) -> list[str]:
    """The authors' kernel's Callgrind records, where the config runs the authors' peer and evfray."""
    if not (peers_enabled and STEPS_FROM in p.algorithms):
        return []
    return [ir_path(results, d, AUTHORS_IR) for d in p.datasets]


def run_authors_callgrind(build_status: str, inputs_dir: str, dataset: str, size: int, ours: str, out: str,
                          log: str, time_limit_s: float = 3600) -> None:
    """The authors' kernel under Callgrind on the frame ``ours`` (evfray's record) measured; a peer
    that is unavailable or fails is recorded as missing with its reason."""
    from analysis.peers import authors, rounds

    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    record: dict[str, Any] = {"dataset": dataset, "algorithm": AUTHORS_IR, "size": size,
                              "commit": authors.PINNED_COMMIT, "edits": authors.edits_digest()}
    try:
        binary = rounds.authors_binary(build_status)
        with tempfile.TemporaryDirectory(prefix="tetcast-perf-authors-") as tmp:
            t = authors.callgrind_kernel(binary, inputs_dir, dataset, tmp, time_limit_s, log)
        steps = json.loads(Path(ours).read_text(encoding="utf-8")).get("tet_steps")
        record.update(ir=int(t.get("Ir", 0)), tet_steps=steps, tet_steps_from=STEPS_FROM)
        if steps and record["ir"] > 0:
            record["ir_per_step"] = record["ir"] / steps
        else:
            record["missing_reason"] = f"no instructions collected, or {STEPS_FROM} has no tet steps for this frame"
    except (authors.PeerUnavailable, authors.PeerRunFailed) as e:
        record["missing_reason"] = str(e)
    write_text(out, json.dumps(record, indent=2) + "\n")


def bench_command(bench: str, p: PerformanceSettings, mesh: str, size: int, out: str) -> list[str]:
    cmd = [bench, "--scene", p.scene]
    for a, t, split in variants(p):
        cmd += ["--case", f"{a}@{case_variant(t, split)}:{mesh}:{size}"]
    return cmd + [
        f"--benchmark_repetitions={p.repetitions}", "--benchmark_enable_random_interleaving=true",
        "--benchmark_format=json", f"--benchmark_out={out}", "--benchmark_out_format=json",
    ]  # fmt: skip


def run_bench(bench: str, p: PerformanceSettings, mesh: str, size: int, out: str, log: str) -> None:
    """Runs one tetcast-bench process; a case that fails or refuses leaves the others measured
    (Google Benchmark reports it with an error), the JSON is written atomically."""
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="tetcast-perf-") as tmp:
        raw = os.path.join(tmp, "bench.json")
        cmd = bench_command(bench, p, mesh, size, raw)
        with open(log, "w", encoding="utf-8") as f:
            f.write(" ".join(cmd) + "\n")
            f.flush()
            proc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
        if proc.returncode != 0 or not os.path.exists(raw):
            raise RuntimeError(f"tetcast-bench failed (exit {proc.returncode}) for {mesh} at {size}; see {log}")
        write_text(out, Path(raw).read_text(encoding="utf-8"))


def run_callgrind(tetcast: str, mesh: str, dataset: str, algorithm: str, size: int, scene: str, out: str,
                  log: str) -> None:
    """Ir of one frame (single thread) under Callgrind, with the run's metrics; a refusal or failure
    is recorded as missing with its reason."""
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="tetcast-perf-") as tmp:
        cg, metrics = os.path.join(tmp, "callgrind.out"), os.path.join(tmp, "metrics.json")
        cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no", f"--callgrind-out-file={cg}",
               tetcast, "render", "--mesh", mesh, "--algorithm", algorithm, "--scene", scene, "--size", str(size),
               "--threads", "1", "--quiet", "--metrics", metrics]  # fmt: skip
        proc = subprocess.run(cmd, capture_output=True, text=True)
        with open(log, "w", encoding="utf-8") as f:
            f.write(" ".join(cmd) + "\n" + proc.stdout + proc.stderr)
        record: dict[str, Any] = {"dataset": dataset, "algorithm": algorithm, "size": size, "scene": scene}
        if proc.returncode != 0 or not os.path.exists(cg) or not os.path.exists(metrics):
            record["missing_reason"] = f"tetcast under callgrind exited {proc.returncode}: " + (
                proc.stderr.strip().splitlines() or ["no message"])[-1]
        else:
            m = json.loads(Path(metrics).read_text(encoding="utf-8"))
            t = callgrind.totals(callgrind.parse(cg))
            steps = int(m["counts"]["face_crossings"])
            record.update(ir=int(t.get("Ir", 0)), tet_steps=steps, vertices=int(m["mesh"]["vertices"]),
                          tets=int(m["mesh"]["tets"]))
            if steps > 0 and record["ir"] > 0:
                record["ir_per_step"] = record["ir"] / steps
            else:
                record["missing_reason"] = "no tet steps or no instructions collected"
        write_text(out, json.dumps(record, indent=2) + "\n")


def authors_callgrind_job(p: PerformanceSettings, results: str, wildcards: Any, inputs: Any, out: str, log: str) -> None:
    from analysis.peers import stage

    dataset = wildcards.perf_dataset
    run_authors_callgrind(inputs.build, stage.inputs_dir(results, dataset), dataset, p.callgrind_size, inputs.ours,
                          out, log)


def bench_rows(path: str) -> dict[tuple[str, int, str], dict[str, Any]]:
    """Per (algorithm, threads, split): median frame time over repetitions and the counters of a
    bench JSON. A case without a variant (render/<algorithm>/<dataset>/<size>) is one thread."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    if "benchmarks" not in data:
        raise PerformanceInputError(f"{path}: no 'benchmarks' list (not Google Benchmark JSON)")
    times: dict[tuple[str, int, str], list[float]] = {}
    counters: dict[tuple[str, int, str], dict[str, Any]] = {}
    errors: dict[tuple[str, int, str], str] = {}
    for b in data["benchmarks"]:
        name = b.get("run_name", b.get("name", ""))
        parts = name.split("/")
        if len(parts) < 4 or parts[0] != "render":
            raise PerformanceInputError(f"{path}: unexpected benchmark name {name!r}")
        variant = VARIANT.match(parts[4]) if len(parts) > 4 else None
        if len(parts) > 4 and not variant:
            raise PerformanceInputError(f"{path}: benchmark {name!r} has a variant {parts[4]!r} this table does not "
                                        "know (tN, tN-tiles or tN-faces, optionally followed by -scalar)")
        if variant:
            algorithm = parts[1] + ("@scalar" if variant["scalar"] else "")
            key = (algorithm, int(variant["threads"]), TILES if variant["tiles"] else FACES)
        else:
            key = (parts[1], 1, FACES)
        if b.get("error_occurred"):
            errors[key] = str(b.get("error_message", "error"))
            continue
        if b.get("run_type", "iteration") != "iteration":
            continue
        unit = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b.get("time_unit", "ms")]
        times.setdefault(key, []).append(float(b["real_time"]) * unit)
        counters[key] = b
    out: dict[tuple[str, int, str], dict[str, Any]] = {}
    for key, ts in times.items():
        c = counters[key]
        out[key] = {"frame_s": statistics.median(ts), "frame_s_min": min(ts), "repetitions": len(ts),
                     "tet_steps": c.get("tet_steps"), "rays": c.get("rays"), "rays_lost": c.get("rays_lost"),
                     "bytes_total": c.get("bytes_total"), "framebuffer_bytes": c.get("framebuffer_bytes")}
    for key, msg in errors.items():
        out.setdefault(key, {"missing_reason": msg})
    return out


def bench_context(path: str) -> dict[str, Any]:
    """The context tetcast-bench put in its JSON (the run's and the binary's own description)."""
    return json.loads(Path(path).read_text(encoding="utf-8")).get("context", {})


def bench_sha256(ctx: Mapping[str, Any]) -> str | None:
    """The mesh checksum in a bench context (sha256/<mesh name>)."""
    shas = [v for k, v in ctx.items() if k.startswith("sha256/")]
    return shas[0] if len(shas) == 1 else None


# What the benchmark binary recorded about itself and the run, which describe a measurement
# better than the checkout does when the table is built (it may have moved on, or be edited).
BENCH_PROVENANCE = ("git_commit", "git_dirty", "date")


def bench_provenance(ctx: Mapping[str, Any]) -> dict[str, str]:
    return {k: str(ctx[k]) for k in BENCH_PROVENANCE if ctx.get(k) not in (None, "")}


# The peers table's rows that give the performance table its peer columns: (column, peer).
PEER_COLUMNS = (("vs_authors", "authors"), ("vs_vtk_bunyk", "vtk-bunyk-preint"))


def peer_ratios(peers_csv: str | None) -> dict[tuple[str, int, int, str, str], dict[str, Any]]:
    """(dataset, size, threads, renderer, peer) -> the peers table's row (its ratio_median is the
    peer's time over the renderer's, measured in the same rounds); empty without a peers table."""
    if not peers_csv or not os.path.exists(peers_csv):
        return {}
    df = pd.read_csv(peers_csv)
    out = {}
    for r in df.to_dict("records"):
        out[(str(r["dataset"]), int(r["size"]), int(r["threads"]), str(r["renderer"]), str(r["peer"]))] = r
    return out


def build_table(p: PerformanceSettings, time_files: Sequence[str], ir_files: Sequence[str],
                provenance_of: Callable[[str], Provenance], peers_csv: str | None = None) -> pd.DataFrame:
    """``provenance_of(dataset_sha256)`` gives the provenance of a row; the git commit, tree state and
    date that the benchmark binary put in its JSON context replace the checkout's. ``peers_csv``:
    the peers stage's table of the same run, for the columns against the peers."""
    peers = peer_ratios(peers_csv)
    ir: dict[tuple[str, str], dict[str, Any]] = {}
    for f in ir_files:
        r = json.loads(Path(f).read_text(encoding="utf-8"))
        ir[(r["dataset"], r["algorithm"])] = r
    authors_ir = {ds: r.get("ir_per_step") for (ds, a), r in ir.items() if a == AUTHORS_IR}
    rows = []
    for f in time_files:
        stem = TIME_STEM.match(Path(f).stem)  # <dataset>-<size>
        if not stem:
            raise PerformanceInputError(f"{f}: not named <dataset>-<size>.json")
        dataset, size_i = stem["dataset"], int(stem["size"])
        measured = bench_rows(f)
        ctx = bench_context(f)
        prov = provenance_of(bench_sha256(ctx) or "unknown: not in the benchmark context").as_dict()
        prov.update(bench_provenance(ctx))
        for algo, threads_i, split in variants(p):
            m = measured.get((algo, threads_i, split), {"missing_reason": "not in the benchmark output"})
            cg = ir.get((dataset, algo), {})
            row: dict[str, Any] = {"dataset": dataset, "size": size_i, "algorithm": algo, "threads": threads_i,
                                   "work_split": split}
            row.update({k: m.get(k) for k in ("frame_s", "frame_s_min", "repetitions", "tet_steps", "rays",
                                              "rays_lost", "bytes_total")})
            if m.get("frame_s") and m.get("tet_steps"):
                row["msteps_per_s"] = m["tet_steps"] / m["frame_s"] / 1e6
            row["ir_per_step"] = cg.get("ir_per_step")
            row["ir_size"] = p.callgrind_size if cg.get("ir_per_step") is not None else None
            if cg.get("vertices") is not None and m.get("framebuffer_bytes") is not None and m.get("bytes_total"):
                yard = (cg["vertices"] * VERTEX_BYTES + cg["tets"] * (TET_BYTES + CONNECTIVITY_BYTES)
                        + int(m["framebuffer_bytes"]))
                row["yardstick_bytes"] = yard
                # The renderer's structures plus the image it writes, over the yardstick.
                row["bytes_ratio"] = (m["bytes_total"] + int(m["framebuffer_bytes"])) / yard
            reasons = [r for r in (m.get("missing_reason"), cg.get("missing_reason")) if r]
            row["missing_reason"] = "; ".join(reasons) if reasons else None
            row.update(prov)
            rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    recs = df.to_dict("records")
    # Ratios within a split: evfray on tiles against evfray-fast on tiles; one thread has one split.
    time_of = {(r["dataset"], r["size"], r["threads"], r["algorithm"], r["work_split"]): r.get("frame_s") for r in recs}

    def ratio(num: Any, den: Any) -> float | None:
        ok = num is not None and den is not None and not pd.isna(num) and not pd.isna(den) and den > 0
        return float(num) / float(den) if ok else None

    smallest = {}
    for r in recs:
        k = (r["dataset"], r["algorithm"], r["threads"], r["work_split"])
        smallest[k] = min(smallest.get(k, r["size"]), r["size"])
    for r in recs:
        t, split = r.get("frame_s"), r["work_split"]
        r["vs_evfray"] = ratio(time_of.get((r["dataset"], r["size"], r["threads"], "evfray", split)), t)
        r["speedup"] = ratio(time_of.get((r["dataset"], r["size"], 1, r["algorithm"], FACES)), t)
        for col, peer in PEER_COLUMNS:
            pr = peers.get((r["dataset"], int(r["size"]), int(r["threads"]), r["algorithm"], peer), {})
            v = pr.get("ratio_median")
            r[col] = float(v) if split == FACES and v is not None and not pd.isna(v) else None
            if col == "vs_authors":
                r["authors_s"] = pr.get("peer_frame_s") if split == FACES else None
        # Both counted on the same frame at callgrind_size, so the same ratio stands on every size's row.
        r["ir_vs_authors"] = ratio(authors_ir.get(r["dataset"]), r.get("ir_per_step")) if r["threads"] == 1 else None
        # Frame time over the same renderer's at the smallest size (1024 over 512: 4 if time
        # follows the pixel count).
        s0 = smallest[(r["dataset"], r["algorithm"], r["threads"], split)]
        r["time_over_smallest"] = (ratio(t, time_of.get((r["dataset"], s0, r["threads"], r["algorithm"], split)))
                                   if s0 != r["size"] else None)
    df = pd.DataFrame(recs)
    first = ["dataset", "size", "algorithm", "threads", "work_split", "frame_s", "frame_s_min", "repetitions", "tet_steps",
             "msteps_per_s", "ir_per_step", "ir_size", "bytes_total", "yardstick_bytes", "bytes_ratio", "vs_evfray",
             "vs_authors", "vs_vtk_bunyk", "ir_vs_authors", "speedup", "time_over_smallest", "rays", "rays_lost", "missing_reason"]
    df = df[[c for c in first if c in df.columns] + [c for c in df.columns if c not in first]]
    return df.sort_values(["dataset", "size", "threads", "algorithm", "work_split"]).reset_index(drop=True)


# The paper's view: the faithful and the tuned EVF-Ray against the authors' code.
SUMMARY_FAITHFUL, SUMMARY_TUNED = "evfray", "evfray-fast"


def summary_table(p: PerformanceSettings, df: pd.DataFrame) -> pd.DataFrame:
    """One row per (dataset, size): the authors' time, then ``evfray`` and ``evfray-fast`` on one
    thread (seconds and the ratio to the authors' code; evfray also to VTK's Bunyk), evfray-fast's
    tet steps per second, instructions per step, bytes over the yardstick, both renderers'
    instructions against the authors' code's (where its count is given), evfray-fast's two-thread
    time and speedup with each work split. The highest thread count measured stands for "two threads". Empty
    where not measured."""
    if df.empty:
        return pd.DataFrame()
    top = max(p.threads)

    def cell(g: pd.DataFrame, algo: str, threads: int, col: str, split: str = FACES) -> Any:
        r = g[(g["algorithm"] == algo) & (g["threads"] == threads) & (g["work_split"] == split)]
        if r.empty or col not in r.columns or pd.isna(r.iloc[0][col]):
            return None
        return r.iloc[0][col]

    rows = []
    for (dataset, size), g in df.groupby(["dataset", "size"], sort=True):
        f, t = SUMMARY_FAITHFUL, SUMMARY_TUNED
        rows.append({
            "dataset": dataset, "size": int(size),
            "authors_s": cell(g, f, 1, "authors_s"),
            f"{f}_s": cell(g, f, 1, "frame_s"), f"{f}_vs_authors": cell(g, f, 1, "vs_authors"),
            f"{f}_vs_vtk_bunyk": cell(g, f, 1, "vs_vtk_bunyk"),
            f"{t}_s": cell(g, t, 1, "frame_s"), f"{t}_vs_authors": cell(g, t, 1, "vs_authors"),
            f"{t}_msteps_per_s": cell(g, t, 1, "msteps_per_s"), f"{t}_ir_per_step": cell(g, t, 1, "ir_per_step"),
            f"{t}_bytes_ratio": cell(g, t, 1, "bytes_ratio"),
            f"{f}_ir_vs_authors": cell(g, f, 1, "ir_vs_authors"), f"{t}_ir_vs_authors": cell(g, t, 1, "ir_vs_authors"),
            f"{t}_t{top}_s": cell(g, t, top, "frame_s"), f"{t}_t{top}_speedup": cell(g, t, top, "speedup"),
            f"{t}_t{top}_tiles_speedup": cell(g, t, top, "speedup", TILES),
            f"{f}_t{top}_speedup": cell(g, f, top, "speedup"),
            f"{f}_t{top}_tiles_speedup": cell(g, f, top, "speedup", TILES),
        })
    out = pd.DataFrame(rows)
    # Rounded for reading: these are medians of a few noisy repetitions (the full table keeps all digits).
    digits = {c: (3 if c.endswith("_s") else 1 if c.endswith(("msteps_per_s", "ir_per_step")) else 2)
              for c in out.columns if c not in ("dataset", "size")}
    return out.round(digits)


def write_performance_table(df: pd.DataFrame, stem: str) -> None:
    tables.write_table(df, stem, caption="Frame time, tet steps per second, instructions per step and bytes on the "
                       "authors' scene (peer-vfray); ratios to evfray, to the authors' code and to one thread",
                       label="tab:performance", latex_columns=[c for c in LATEX_COLUMNS if c in df.columns])


def make_table(p: PerformanceSettings, time_files: Sequence[str], ir_files: Sequence[str], provenance: Any,
               csv: str, log: str, peers_csv: str | None = None) -> None:
    """The performance_table job: build the table, write its CSV/Markdown/LaTeX (stem of `csv`) and
    log the whole table."""
    df = build_table(p, list(time_files), list(ir_files), provenance, peers_csv)
    write_performance_table(df, csv[: -len(".csv")])
    summary = summary_table(p, df)
    tables.write_table(summary, os.path.join(os.path.dirname(csv), "performance_summary"),
                       caption="EVF-Ray as published (evfray) and tuned (evfray-fast) on the authors' scene "
                       "(peer-vfray) against the authors' own code: one-thread frame seconds and ratios "
                       "(above 1: tetcast is faster), tet steps per second, instructions per step, bytes over "
                       "mesh + connectivity + image, and the speedup on more threads",
                       label="tab:performance_summary")
    with open(log, "w", encoding="utf-8") as f:
        f.write(df.to_string() + "\n")
