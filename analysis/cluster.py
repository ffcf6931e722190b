"""Stage "cluster" (rules/cluster.smk, `make cluster`): the VF family's frame divided between MPI
processes (``tetcast-mpi render``, docs/cluster.md), each division (groups of visible faces, image
tiles) with each balance (static, dynamic) on 1 to P processes, the mesh replicated on each; and
the object-space division (mesh-parts: the mesh partitioned into P parts by ``tetcast mesh
partition`` in the job, each process holding its part only; no balance, recorded as ``none``).

One job per (dataset, size, algorithm) runs every (processes, mode, balance) frame of it, round after
round (``repetitions``), so that the speedup over one process is a ratio of two medians measured in
the same job, under the same load. Per row: the median frame time, the speedup over one process and
the efficiency (speedup over processes), the load imbalance (largest busy time over the mean), the
processes' idle time, the bytes they sent each other, and the largest peak RSS of a process (its
memory: every process holds the whole mesh and a whole renderer). Processes beyond the machine's
cores share a core (``cores_shared``): their times measure the scheduler, not the scaling.

Outputs, under the results directory:
  cluster/<dataset>-<size>-<algorithm>.json   every frame's metrics of one job
  tables/cluster.{csv,md,tex}
A frame that failed, or a machine without ``tetcast-mpi`` or ``mpirun``, leaves empty cells with the
reason in ``missing_reason``, never 0.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from analysis import tables
from analysis.atomic import write_text
from analysis.provenance import Provenance

MODES = ("visible-faces", "image-tiles")
MESH_PARTS = "mesh-parts"  # a mode whose processes render their own parts: no balance
NO_BALANCE = "none"
BALANCES = ("static", "dynamic")
LATEX_COLUMNS = ("dataset", "size", "algorithm", "mode", "balance", "processes", "frame_s", "speedup", "efficiency",
                 "load_imbalance", "bytes_sent", "peak_rss_bytes_per_process")


class ClusterInputError(ValueError):
    """A job's file does not have what the table needs."""


@dataclass(frozen=True)
class ClusterSettings:
    datasets: tuple[str, ...] = ()
    sizes: tuple[int, ...] = ()
    algorithms: tuple[str, ...] = ()
    processes: tuple[int, ...] = (1, 2, 4)
    modes: tuple[str, ...] = MODES
    balances: tuple[str, ...] = BALANCES
    repetitions: int = 3
    tile_size: int = 32
    binary: str = "build/bin/tetcast-mpi"  # relative to the repository
    # What mpirun needs on this kind of machine: root, and more processes than cores.
    mpirun_args: tuple[str, ...] = ("--allow-run-as-root", "--oversubscribe", "--bind-to", "none")

    @property
    def enabled(self) -> bool:
        return bool(self.datasets and self.sizes and self.algorithms)


def parse_settings(section: Mapping[str, Any] | None) -> ClusterSettings:
    s = dict(section or {})
    d = ClusterSettings()
    return ClusterSettings(
        datasets=tuple(s.get("datasets", ())),
        sizes=tuple(int(x) for x in s.get("sizes", ())),
        algorithms=tuple(s.get("algorithms", ())),
        processes=tuple(int(x) for x in s.get("processes", d.processes)),
        modes=tuple(s.get("modes", d.modes)),
        balances=tuple(s.get("balances", d.balances)),
        repetitions=int(s.get("repetitions", d.repetitions)),
        tile_size=int(s.get("tile_size", d.tile_size)),
        binary=str(s.get("binary", d.binary)),
        mpirun_args=tuple(s.get("mpirun_args", d.mpirun_args)),
    )


def job_path(results: str, dataset: str, size: int, algorithm: str) -> str:
    return os.path.join(results, "cluster", f"{dataset}-{size}-{algorithm}.json")


def table_paths(results: str) -> list[str]:
    return [os.path.join(results, "tables", f"cluster.{ext}") for ext in ("csv", "md", "tex")]


def targets(p: ClusterSettings, results: str) -> list[str]:
    return table_paths(results) if p.enabled else []


def job_inputs(p: ClusterSettings, results: str, datasets: Sequence[str]) -> list[str]:
    return [job_path(results, d, s, a) for d in datasets for s in p.sizes for a in p.algorithms]


def frame_command(mpirun: str, binary: str, p: ClusterSettings, mesh: str, algorithm: str, size: int, processes: int,
                  mode: str, balance: str, metrics: str) -> list[str]:
    """``mesh`` is the partition directory for mesh-parts."""
    split = ["--set", f"work_split.mode={mode}"]
    if mode != MESH_PARTS:
        split += ["--set", f"work_split.balance={balance}"]
    return [mpirun, *p.mpirun_args, "-np", str(processes), binary, "render", "--mesh", mesh, "--algorithm", algorithm,
            "--size", str(size), "--quiet", *split, "--set", f"work_split.tile_size={p.tile_size}", "--metrics", metrics]


def cases_of(p: ClusterSettings) -> list[tuple[int, str, str]]:
    """Every (processes, mode, balance) frame of a job; mesh-parts once per process count."""
    return [(n, m, b) for n in p.processes for m in p.modes
            for b in ((NO_BALANCE,) if m == MESH_PARTS else p.balances)]


# Per process, what the model of many nodes (analysis/cluster_model_inputs.py) reads of a frame: where
# its time went, what it sent, and each item it rendered with its seconds (on one process the
# per-item costs the model deals out; on several, what an item cost there).
RANK_KEYS = ("busy_s", "items_s", "queue_s", "idle_s", "exchange_s", "items", "runs_made", "runs_sent",
             "runs_received", "bytes_sent", "peak_rss_bytes", "item_ids", "item_seconds")


def _rank_record(r: Mapping[str, Any]) -> dict[str, Any]:
    return {k: r[k] for k in RANK_KEYS if k in r}


def _ledger_bytes(m: Mapping[str, Any], per_frame: bool) -> int:
    return sum(int(v.get("peak", 0)) for v in (m.get("bytes") or {}).values() if bool(v.get("per_frame")) == per_frame)


# What the table keeps of a frame's metrics.
def frame_record(m: Mapping[str, Any]) -> dict[str, Any]:
    d = m["distributed"]
    ranks = d["ranks"]
    counts = m.get("counts") or {}
    return {"frame_s": m["time_s"]["frame"], "load_imbalance": d["load_imbalance"], "idle_s": d["idle_s_total"],
            "bytes_sent": d["bytes_sent_total"], "peak_rss_bytes_per_process": d["peak_rss_bytes_max"],
            "frame_bytes_per_process": max(r["frame_bytes"] for r in ranks),
            "mesh_bytes_per_process": d.get("mesh_bytes_max"),
            "items": sum(r["items"] for r in ranks), "mesh_sha256": m["mesh"]["sha256"],
            "tets": m["mesh"].get("tets"), "vertices": m["mesh"].get("vertices"),
            "mesh_bytes": _ledger_bytes(m, False), "per_frame_bytes": _ledger_bytes(m, True),
            "framebuffer_bytes": m.get("framebuffer_bytes"), "boundary_entries": counts.get("boundary_entries"),
            "ranks": [_rank_record(r) for r in ranks],
            "git_commit": m["provenance"]["git_commit"], "git_dirty": m["provenance"]["git_dirty"]}


def run_job(binary: str, p: ClusterSettings, mesh: str, dataset: str, size: int, algorithm: str, out: str,
            log: str, tetcast: str | None = None) -> None:
    """Every (processes, mode, balance) frame, ``repetitions`` rounds, into one JSON. A frame that
    fails is recorded with its reason and the job goes on. mesh-parts frames render partitions
    that ``tetcast`` (``tetcast mesh partition``) writes into the job's scratch directory first."""
    mpirun = shutil.which("mpirun")
    cases = cases_of(p)
    record: dict[str, Any] = {"dataset": dataset, "size": size, "algorithm": algorithm, "cores": os.cpu_count(),
                              "frames": []}
    missing = None
    if not mpirun:
        missing = "no mpirun on this machine (Open MPI: openmpi-bin)"
    elif not os.path.exists(binary):
        missing = f"no {binary} (built when CMake finds MPI: libopenmpi-dev)"
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w", encoding="utf-8") as lf, tempfile.TemporaryDirectory() as tmp:
        partitions: dict[int, str] = {}  # processes -> partition directory
        unpartitioned: dict[int, str] = {}  # processes -> why there is none
        for n in sorted({n for n, m, _ in cases if m == MESH_PARTS and not missing}):
            d = os.path.join(tmp, f"parts-{n}")
            cmd = [tetcast or os.path.join(os.path.dirname(binary), "tetcast"), "mesh", "partition", mesh,
                   "--parts", str(n), "-o", d]
            lf.write("$ " + " ".join(cmd) + "\n")
            lf.flush()
            proc = subprocess.run(cmd, stdout=lf, stderr=subprocess.PIPE, text=True, check=False)
            lf.write(proc.stderr + f"(exit status {proc.returncode})\n")
            if proc.returncode == 0:
                partitions[n] = d
            else:
                last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
                unpartitioned[n] = f"tetcast mesh partition exited {proc.returncode}: {last}"
        for rep in range(p.repetitions if not missing else 1):
            for n, m, b in cases:
                frame: dict[str, Any] = {"processes": n, "mode": m, "balance": b, "repetition": rep}
                if missing or n in unpartitioned and m == MESH_PARTS:
                    frame["missing_reason"] = missing or unpartitioned[n]
                    record["frames"].append(frame)
                    continue
                metrics = os.path.join(tmp, "m.json")
                source = partitions[n] if m == MESH_PARTS else mesh
                cmd = frame_command(mpirun, binary, p, source, algorithm, size, n, m, b, metrics)
                lf.write("$ " + " ".join(cmd) + "\n")
                lf.flush()
                proc = subprocess.run(cmd, stdout=lf, stderr=subprocess.PIPE, text=True, check=False)
                lf.write(proc.stderr + f"(exit status {proc.returncode})\n")
                if proc.returncode != 0:
                    last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
                    frame["missing_reason"] = f"tetcast-mpi exited {proc.returncode}: {last}"
                else:
                    frame.update(frame_record(json.loads(Path(metrics).read_text(encoding="utf-8"))))
                    os.remove(metrics)
                record["frames"].append(frame)
    write_text(out, json.dumps(record, indent=1) + "\n")


def frames_job(p: ClusterSettings, repo: Any, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    """The cluster_frames rule's job (rules/cluster.smk)."""
    run_job(os.path.join(str(repo), p.binary), p, input.mesh, wildcards.clus_dataset, int(wildcards.clus_size),
            wildcards.clus_algorithm, output[0], log[0], tetcast=str(input.tool))


MEDIAN_OF = ("frame_s", "load_imbalance", "idle_s")
SAME_IN_EVERY_ROUND = ("bytes_sent", "items")  # the runs and tiles of a frame; dynamic balance moves them a little
LARGEST_OF = ("peak_rss_bytes_per_process", "frame_bytes_per_process", "mesh_bytes_per_process")


def build_table(job_files: Sequence[str], provenance_of: Callable[[str], Provenance]) -> pd.DataFrame:
    """``provenance_of(dataset_sha256)`` gives a row's provenance; the commit and tree state the
    frames' metrics recorded replace the checkout's."""
    rows = []
    for f in job_files:
        job = json.loads(Path(f).read_text(encoding="utf-8"))
        try:
            key = (job["dataset"], int(job["size"]), job["algorithm"])
            frames, cores = job["frames"], job.get("cores")
        except (KeyError, TypeError, ValueError) as e:
            raise ClusterInputError(f"{f}: not a cluster job's record ({e})") from None
        cases: dict[tuple[int, str, str], list[dict[str, Any]]] = {}
        for fr in frames:
            cases.setdefault((int(fr["processes"]), fr["mode"], fr["balance"]), []).append(fr)
        for (n, mode, balance), runs in sorted(cases.items()):
            ok = [r for r in runs if "missing_reason" not in r]
            row: dict[str, Any] = {"dataset": key[0], "size": key[1], "algorithm": key[2], "mode": mode,
                                   "balance": balance, "processes": n, "cores": cores,
                                   "cores_shared": bool(cores and n > cores), "repetitions": len(ok)}
            if ok:
                for col in MEDIAN_OF:
                    row[col] = statistics.median(r[col] for r in ok)
                for col in SAME_IN_EVERY_ROUND:
                    row[col] = statistics.median(r[col] for r in ok)
                for col in LARGEST_OF:
                    values = [r[col] for r in ok if r.get(col) is not None]  # older records lack the mesh's
                    row[col] = max(values) if values else None
            reasons = sorted({r["missing_reason"] for r in runs if "missing_reason" in r})
            row["missing_reason"] = "; ".join(reasons) if not ok else None
            prov = provenance_of(ok[0]["mesh_sha256"] if ok else "unknown: no frame completed").as_dict()
            if ok:
                prov.update({"git_commit": ok[0]["git_commit"], "git_dirty": str(ok[0]["git_dirty"]).lower()})
            row.update(prov)
            rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    one = {(r["dataset"], r["size"], r["algorithm"], r["mode"], r["balance"]): r.get("frame_s")
           for r in rows if r["processes"] == 1}

    def speedup(r: Mapping[str, Any]) -> float | None:
        t1 = one.get((r["dataset"], r["size"], r["algorithm"], r["mode"], r["balance"]))
        t = r.get("frame_s")
        ok = t1 is not None and t is not None and not pd.isna(t1) and not pd.isna(t) and t > 0
        return float(t1) / float(t) if ok else None

    df["speedup"] = [speedup(r) for r in df.to_dict("records")]
    df["efficiency"] = [s / n if s is not None and not pd.isna(s) else None
                        for s, n in zip(df["speedup"], df["processes"])]
    first = ["dataset", "size", "algorithm", "mode", "balance", "processes", "cores", "cores_shared", "repetitions",
             "frame_s", "speedup", "efficiency", "load_imbalance", "idle_s", "bytes_sent", "items",
             "peak_rss_bytes_per_process", "frame_bytes_per_process", "mesh_bytes_per_process", "missing_reason"]
    df = df[[c for c in first if c in df.columns] + [c for c in df.columns if c not in first]]
    return df.sort_values(["dataset", "size", "algorithm", "mode", "balance", "processes"]).reset_index(drop=True)


def make_table(job_files: Sequence[str], provenance_of: Callable[[str], Provenance], csv: str, log: str) -> None:
    """The cluster_table job: the table's CSV, Markdown and LaTeX (stem of ``csv``), and the whole
    table in the log."""
    df = build_table(list(job_files), provenance_of)
    tables.write_table(df, csv[: -len(".csv")],
                       caption="A frame divided between MPI processes (tetcast-mpi; the mesh replicated, or "
                       "partitioned with mesh-parts): median "
                       "frame seconds, speedup and efficiency over one process, load imbalance, bytes sent and "
                       "peak memory per process; cores_shared marks processes beyond the machine's cores",
                       label="tab:cluster", latex_columns=[c for c in LATEX_COLUMNS if c in df.columns])
    with open(log, "w", encoding="utf-8") as f:
        f.write(df.to_string() + "\n")
