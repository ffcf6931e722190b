"""The performance gate: its comparison rules, and (with Valgrind and the self-test build) that it
fails on an injected slowdown in a renderer's inner loop and passes on unchanged code."""

import os
import shutil
from pathlib import Path

import pytest

from analysis import perf_gate

REPO = Path(__file__).resolve().parents[2]
INJECT_BIN = Path(os.environ.get("TETCAST_PERFINJECT_BIN", REPO / "build" / "bin" / "tetcast-perfinject"))
REQUIRED = os.environ.get("TETCAST_REQUIRE_PERF_SELFTEST") == "1"


def counts(ir: int, dr: int = 100, cycles: int = 1000) -> dict:
    return {"Ir": ir, "Dr": dr, "est_cycles": cycles}


def test_rise_beyond_threshold_fails_with_a_table():
    passed, table, _ = perf_gate.compare({"bunyk/spx/128": counts(1030)}, {"bunyk/spx/128": counts(1000)}, 2.0)
    assert not passed
    assert "FAIL" in table and "+3.00%" in table and "1,000" in table and "1,030" in table


def test_small_changes_pass_and_drops_ask_for_a_refresh():
    passed, _, advice = perf_gate.compare({"a/x/1": counts(1015), "b/x/1": counts(900)},
                                          {"a/x/1": counts(1000), "b/x/1": counts(1000)}, 2.0)
    assert passed
    assert any("b/x/1" in a and "refresh" in a for a in advice)


def test_new_cases_are_reported_not_gated():
    passed, table, advice = perf_gate.compare({"new/x/1": counts(5)}, {}, 2.0)
    assert passed and "not gated" in table and advice


def test_estimated_cycles_formula():
    t = {"Ir": 100, "Dr": 50, "Dw": 10, "I1mr": 2, "D1mr": 6, "D1mw": 2, "ILmr": 1, "DLmr": 2, "DLmw": 0}
    # accesses 160, L1 misses 10, LL misses 3: 150 + 5 * 7 + 35 * 3
    assert perf_gate.estimated_cycles(t) == 150 + 35 + 105


def test_a_missing_dataset_skips_its_cases_unless_data_is_required(tmp_path, monkeypatch):
    workloads = tmp_path / "w.yaml"
    workloads.write_text("size: 8\nmeshes: {absent: absent/mesh.vtk, synth-cavity: 'synth:cavity'}\n"
                         "algorithms: [bunyk]\nthreshold_percent: 2.0\ncache: {}\n")
    monkeypatch.setenv("TETCAST_DATA_DIR", str(tmp_path / "no-data"))
    cases, notices, _ = perf_gate.load_cases(workloads)
    assert [c.dataset for c in cases] == ["synth-cavity"] and len(notices) == 1 and "absent" in notices[0]
    # Without the flag the gate would go on to measure the synthetic case; with it, it stops first,
    # before running anything (no tetcast binary is needed to see that).
    monkeypatch.setenv("TETCAST_REQUIRE_DATA", "1")
    assert perf_gate.data_required()
    assert perf_gate.main(["check", "--workloads", str(workloads), "--tetcast", str(tmp_path / "none")]) == 1
    monkeypatch.setenv("TETCAST_REQUIRE_DATA", "0")
    assert not perf_gate.data_required()
    monkeypatch.delenv("TETCAST_REQUIRE_DATA")
    assert not perf_gate.data_required()


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_gate_fails_on_injected_slowdown_and_passes_unchanged(tmp_path, monkeypatch):
    if not INJECT_BIN.exists():
        if REQUIRED:
            pytest.fail(f"{INJECT_BIN} was not built (make build-perfinject)")
        pytest.skip(f"{INJECT_BIN} not built; `make build-perfinject` builds it")
    workloads = tmp_path / "w.yaml"
    workloads.write_text("size: 48\nmeshes: {synth-cavity: 'synth:cavity'}\nalgorithms: [bunyk, reference]\n"
                         "threshold_percent: 2.0\ncache: {I1: '32768,8,64', D1: '32768,8,64', LL: '4194304,16,64'}\n")
    baseline = tmp_path / "baseline.json"
    common = ["--tetcast", str(INJECT_BIN), "--workloads", str(workloads), "--baseline", str(baseline)]
    monkeypatch.delenv("TETCAST_INJECT_SLOWDOWN", raising=False)
    assert perf_gate.main(["baseline", *common]) == 0
    assert perf_gate.main(["check", *common]) == 0  # unchanged code: identical counts
    monkeypatch.setenv("TETCAST_INJECT_SLOWDOWN", "40")
    report = tmp_path / "report.md"
    assert perf_gate.main(["check", *common, "--report", str(report)]) == 1
    assert "FAIL" in report.read_text()
