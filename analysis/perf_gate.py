"""The CI performance-regression gate on deterministic instruction counts.

Wall time on shared CI machines varies by tens of percent; Valgrind's counts for the same binary
and input repeat exactly. So the gate runs every renderer on a small fixed workload
(``tests/perf/workloads.yaml``) under Callgrind with a fixed simulated cache geometry, with
collection limited to the frame (``tetcast render`` switches Callgrind's collection on around
``Renderer::Render``), and compares with a committed baseline (``tests/perf/baseline.json``):

- instructions (Ir): a rise of more than the threshold (2%) fails the gate;
- data reads (Dr) and estimated cycles, L1 hits + 5 x LL hits + 35 x memory accesses, are shown
  beside it (they move with Ir, and the cache figure shows locality changes).

A drop of more than the threshold passes and says the baseline should be refreshed
(``make perf-baseline``). Usage::

    python -m analysis.perf_gate check    [--tetcast build/bin/tetcast] [--baseline F] [--only ALGO ...]
    python -m analysis.perf_gate baseline [--tetcast build/bin/tetcast] [--baseline F]
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import yaml

from analysis import callgrind, provenance
from analysis.atomic import write_text

REPO = Path(__file__).resolve().parent.parent
DEFAULT_WORKLOADS = REPO / "tests" / "perf" / "workloads.yaml"
DEFAULT_BASELINE = REPO / "tests" / "perf" / "baseline.json"


@dataclass(frozen=True)
class Case:
    algorithm: str
    dataset: str
    mesh: str
    size: int

    @property
    def key(self) -> str:
        return f"{self.algorithm}/{self.dataset}/{self.size}"


def data_dir() -> Path:
    env = os.environ.get("TETCAST_DATA_DIR")
    return Path(env) if env else (REPO.parent / "shared" / "datasets")


def data_required() -> bool:
    """True when a missing dataset must fail the gate (TETCAST_REQUIRE_DATA=1, set by CI, which has
    the data): there a skipped case would let a slowdown on the real mesh through unnoticed."""
    return os.environ.get("TETCAST_REQUIRE_DATA", "") not in ("", "0")


def load_cases(workloads: Path, only: list[str] | None = None) -> tuple[list[Case], list[str], dict]:
    """The cases of the workload file and notices for meshes that are not available here."""
    spec = yaml.safe_load(workloads.read_text())
    cases, notices = [], []
    for dataset, rel in spec["meshes"].items():
        if rel.startswith("synth:"):
            mesh = rel
        else:
            path = data_dir() / rel
            if not path.exists():
                notices.append(f"{dataset}: {path} not found, its cases are skipped (set TETCAST_DATA_DIR)")
                continue
            mesh = str(path)
        for algorithm in spec["algorithms"]:
            if only and algorithm not in only:
                continue
            cases.append(Case(algorithm, dataset, mesh, int(spec["size"])))
    return cases, notices, spec


def estimated_cycles(t: dict[str, int]) -> int:
    """L1 hits + 5 x LL hits + 35 x memory accesses, from Callgrind's cache-simulation totals."""
    accesses = t.get("Ir", 0) + t.get("Dr", 0) + t.get("Dw", 0)
    l1_miss = t.get("I1mr", 0) + t.get("D1mr", 0) + t.get("D1mw", 0)
    ll_miss = t.get("ILmr", 0) + t.get("DLmr", 0) + t.get("DLmw", 0)
    return (accesses - l1_miss) + 5 * (l1_miss - ll_miss) + 35 * ll_miss


def run_case(case: Case, tetcast: str, cache: dict[str, str], env: dict[str, str] | None = None) -> dict:
    """Runs one case under Callgrind and returns its counts."""
    with tempfile.TemporaryDirectory(prefix="tetcast-perf-") as tmp:
        out = Path(tmp) / "callgrind.out"
        cmd = [
            "valgrind", "--tool=callgrind", "--collect-atstart=no", "--cache-sim=yes",
            f"--I1={cache['I1']}", f"--D1={cache['D1']}", f"--LL={cache['LL']}",
            f"--callgrind-out-file={out}",
            tetcast, "render", "--mesh", case.mesh, "--algorithm", case.algorithm,
            "--size", str(case.size), "--threads", "1", "--quiet",
        ]  # fmt: skip
        proc = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, **(env or {})})
        if proc.returncode != 0 or not out.exists():
            raise RuntimeError(f"{case.key}: tetcast under callgrind failed (exit {proc.returncode}):\n"
                               + proc.stderr[-2000:])
        t = callgrind.totals(callgrind.parse(out))
    return {"Ir": t.get("Ir", 0), "Dr": t.get("Dr", 0), "est_cycles": estimated_cycles(t),
            "D1mr": t.get("D1mr", 0), "DLmr": t.get("DLmr", 0)}


def measure(cases: list[Case], tetcast: str, cache: dict[str, str], jobs: int,
            env: dict[str, str] | None = None) -> dict[str, dict]:
    results: dict[str, dict] = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {pool.submit(run_case, c, tetcast, cache, env): c for c in cases}
        for n, fut in enumerate(cf.as_completed(futures), 1):
            c = futures[fut]
            results[c.key] = fut.result()
            print(f"perf-gate: [{n}/{len(cases)}] {c.key}: Ir {results[c.key]['Ir']:,}", file=sys.stderr)
    return dict(sorted(results.items()))


def tool_versions(tetcast: str) -> dict[str, str]:
    def first_line(cmd: list[str]) -> str:
        try:
            return subprocess.run(cmd, capture_output=True, text=True).stdout.strip().splitlines()[0]
        except (OSError, IndexError):
            return "unknown"
    # The build's type and ISA level (cpp/cmake/isa_level.cmake) move every count, as a compiler change does.
    return {"valgrind": first_line(["valgrind", "--version"]), "compiler": first_line(["c++", "--version"]),
            "build": provenance.compiler_of_build(provenance.build_dir_of(tetcast))}


def compare(current: dict[str, dict], baseline: dict[str, dict], threshold: float) -> tuple[bool, str, list[str]]:
    """(passed, table, advice). Fails when any case's Ir rose by more than `threshold` percent."""
    lines = [
        "| case | Ir before | Ir after | change | Dr change | est. cycles change | verdict |",
        "|---|---:|---:|---:|---:|---:|---|",
    ]
    passed, advice = True, []

    def pct(a: int, b: int) -> float:
        return 100.0 * (b - a) / a if a else float("inf")

    for key, cur in current.items():
        base = baseline.get(key)
        if base is None:
            lines.append(f"| {key} | (none) | {cur['Ir']:,} | | | | new: not gated |")
            advice.append(f"{key} has no baseline; run `make perf-baseline` to add it")
            continue
        d_ir, d_dr, d_cy = pct(base["Ir"], cur["Ir"]), pct(base["Dr"], cur["Dr"]), pct(base["est_cycles"], cur["est_cycles"])
        if d_ir > threshold:
            verdict, passed = "FAIL: slower", False
        elif d_ir < -threshold:
            verdict = "faster: refresh the baseline"
            advice.append(f"{key} dropped {-d_ir:.2f}% in Ir; refresh the baseline with `make perf-baseline`")
        else:
            verdict = "ok"
        lines.append(f"| {key} | {base['Ir']:,} | {cur['Ir']:,} | {d_ir:+.2f}% | {d_dr:+.2f}% | {d_cy:+.2f}% | {verdict} |")
    for key in baseline:
        if key not in current:
            lines.append(f"| {key} | {baseline[key]['Ir']:,} | (not run) | | | | skipped |")
    return passed, "\n".join(lines), advice


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mode", choices=["check", "baseline"])
    ap.add_argument("--tetcast", default=str(REPO / "build" / "bin" / "tetcast"))
    ap.add_argument("--workloads", type=Path, default=DEFAULT_WORKLOADS)
    ap.add_argument("--baseline", type=Path, default=DEFAULT_BASELINE)
    ap.add_argument("--only", nargs="*", help="only these algorithms")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--report", type=Path, help="also write the comparison table (Markdown) here")
    args = ap.parse_args(argv)

    cases, notices, spec = load_cases(args.workloads, args.only)
    for n in notices:
        print(f"perf-gate: {'error' if data_required() else 'notice'}: {n}", file=sys.stderr)
    if notices and data_required():
        print("perf-gate: FAILED: TETCAST_REQUIRE_DATA is set and a workload's dataset is missing", file=sys.stderr)
        return 1
    if not cases:
        print("perf-gate: no case to run", file=sys.stderr)
        return 1
    current = measure(cases, args.tetcast, spec["cache"], args.jobs)
    if args.mode == "baseline":
        payload = {"meta": {**tool_versions(args.tetcast), "workloads": str(args.workloads.relative_to(REPO))
                            if args.workloads.is_relative_to(REPO) else str(args.workloads)},
                   "cases": current}
        if args.baseline.exists() and args.only:
            old = json.loads(args.baseline.read_text()).get("cases", {})
            payload["cases"] = dict(sorted({**old, **current}.items()))
        write_text(args.baseline, json.dumps(payload, indent=2) + "\n")
        print(f"perf-gate: baseline written to {args.baseline} ({len(current)} cases)", file=sys.stderr)
        return 0
    if not args.baseline.exists():
        print(f"perf-gate: no baseline at {args.baseline}; create it with `make perf-baseline`", file=sys.stderr)
        return 1
    base = json.loads(args.baseline.read_text())
    versions = tool_versions(args.tetcast)
    for tool, v in versions.items():
        if base.get("meta", {}).get(tool) not in (None, v):
            print(f"perf-gate: warning: baseline {tool} was '{base['meta'][tool]}', now '{v}'", file=sys.stderr)
    passed, table, advice = compare(current, base.get("cases", {}), float(spec["threshold_percent"]))
    print(table)
    for a in advice:
        print(f"perf-gate: {a}")
    if args.report:
        write_text(args.report, table + "\n")
    print(f"perf-gate: {'PASSED' if passed else 'FAILED'} (threshold {spec['threshold_percent']}% in Ir)")
    return 0 if passed else 1


if __name__ == "__main__":
    raise SystemExit(main())
