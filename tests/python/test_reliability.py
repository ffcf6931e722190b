"""The fuzzing table (analysis/fuzz_table.py), the reliability table (analysis/reliability.py) and
the kill-and-resume driver (analysis/kill_resume.py)."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from analysis import fuzz_table, kill_resume, reliability
from analysis.provenance import FIELDS, Provenance

PROV = Provenance("abc", "false", "t", "n/a: generated", "Clang 14", "cpu", "2026-01-01T00:00:00Z")
SUMMARY = "target\texecuted\tseconds\tfindings\tcoverage\tfeatures\n"


def test_the_fuzz_table_has_a_row_per_target_and_marks_a_run_without_coverage(tmp_path: Path) -> None:
    s = tmp_path / "summary.tsv"
    s.write_text(SUMMARY + "fuzz_off\t123456\t10.0\t0\t812\t2301\nfuzz_renderers\t\t0.4\t1\t\t\n")
    df = fuzz_table.build_table(fuzz_table.read_summary(s), PROV)
    assert list(df["target"]) == ["fuzz_off", "fuzz_renderers"]
    assert df["inputs_executed"].iloc[0] == 123456 and pd.isna(df["inputs_executed"].iloc[1])
    assert df["findings"].tolist() == [0, 1]
    assert df["coverage_edges"].iloc[0] == 812 and pd.isna(df["coverage_edges"].iloc[1])
    assert df["note"].iloc[0] == "" and "first finding" in df["note"].iloc[1]
    assert list(df.columns[-len(FIELDS):]) == list(FIELDS)
    fuzz_table.write_fuzz_table(df, tmp_path / "fuzz")
    assert "812" in (tmp_path / "fuzz.md").read_text()


def test_a_summary_without_the_columns_is_refused(tmp_path: Path) -> None:
    s = tmp_path / "bad.tsv"
    s.write_text("target\tseconds\nfuzz_off\t1\n")
    with pytest.raises(fuzz_table.FuzzSummaryError, match="executed"):
        fuzz_table.read_summary(s)


def gtest_report(path: Path, failed: bool = False) -> str:
    case = {"name": "EstimateIsNeverBelowTheLedgerPeakOrTheRssGrowth",
            "evfray_frames": "48", "evfray_estimate_over_ledger_min": "1.020000",
            "evfray_estimate_over_ledger_median": "1.400000", "evfray_rss_frames": "6",
            "evfray_estimate_over_rss_min": "1.100000", "evfray_estimate_over_rss_median": "2.500000",
            "bunyk_frames": "48", "bunyk_estimate_over_ledger_min": "1.000000",
            "bunyk_estimate_over_ledger_median": "1.200000", "bunyk_rss_frames": "0",
            "bunyk_estimate_over_rss_min": "0.000000", "bunyk_estimate_over_rss_median": "0.000000"}
    if failed:
        case["failures"] = [{"failure": "estimate below the ledger peak"}]
    path.write_text(json.dumps({"testsuites": [{"name": "MemoryEstimatePeak", "testsuite": [case]}]}))
    return str(path)


def test_the_reliability_table_joins_fuzz_kill_and_memory_rows(tmp_path: Path) -> None:
    s = tmp_path / "fuzz.tsv"
    s.write_text(SUMMARY + "fuzz_scene_yaml\t5000\t10.1\t0\t300\t900\n")
    k = tmp_path / "kill.json"
    k.write_text(json.dumps({"config": "configs/ci.yaml", "final_returncode": 0, "equal": True, "differences": [],
                             "points": [{"name": "early", "reached": True, "killed_after_s": 4.1},
                                        {"name": "tables", "reached": False, "killed_after_s": None}]}))
    df = reliability.build_table(str(s), str(k), gtest_report(tmp_path / "m.json"), PROV)
    assert df["part"].tolist() == ["fuzz", "kill", "kill", "memory", "memory"]
    assert df["inputs_executed"].iloc[0] == 5000
    kill = df[df["part"] == "kill"]
    assert kill["kill_reached"].tolist() == [True, False] and kill["results_equal"].all()
    assert "finished before" in kill["note"].iloc[1]
    mem = df[df["part"] == "memory"].set_index("subject")
    assert mem.loc["evfray", "estimate_over_ledger_min"] == pytest.approx(1.02)
    assert mem.loc["evfray", "estimate_over_rss_median"] == pytest.approx(2.5)
    # A renderer no frame of which grew the RSS has no RSS ratio (missing, not 0), and says why.
    assert pd.isna(mem.loc["bunyk", "estimate_over_rss_min"]) and "RSS" in mem.loc["bunyk", "note"]
    reliability.write_reliability_table(df, str(tmp_path / "reliability"))
    assert (tmp_path / "reliability.csv").is_file()


def test_parts_left_out_are_rows_marked_not_run_and_a_failed_memory_test_is_said(tmp_path: Path) -> None:
    df = reliability.build_table(None, None, gtest_report(tmp_path / "m.json", failed=True), PROV)
    assert df["note"].iloc[0].startswith("not run: reliability.fuzz_seconds")
    assert df["note"].iloc[1].startswith("not run: reliability.kill_config")
    assert "an estimate below a measured peak" in df[df["part"] == "memory"]["note"].iloc[0]
    assert reliability.targets(reliability.parse_settings({}), "r") == []
    s = reliability.parse_settings({"memory": True})
    assert reliability.inputs(s, "r") == ["r/reliability/memory_estimate.json"]


# A stand-in for a workflow: each step writes one result atomically (a temporary renamed into
# place, stale temporaries of killed runs removed first) and skips the results that exist.
FAKE_WORKFLOW = r'''
import os, sys, time, glob
out = sys.argv[1]
for step in ("meshes/a.txt", "valgrind/b.txt", "tables/c.txt"):
    final = os.path.join(out, step)
    if os.path.exists(final):
        continue
    os.makedirs(os.path.dirname(final), exist_ok=True)
    for stale in glob.glob(os.path.join(os.path.dirname(final), ".*.partial-*")):
        os.remove(stale)
    tmp = os.path.join(os.path.dirname(final), "." + os.path.basename(final) + ".partial-%d" % os.getpid())
    with open(tmp, "w") as f:
        f.write(step + "\n")
    time.sleep(1.5)
    os.replace(tmp, final)
'''


def test_a_run_killed_at_each_moment_and_resumed_equals_a_clean_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    script = tmp_path / "workflow.py"
    script.write_text(FAKE_WORKFLOW)
    clean, killed = tmp_path / "clean", tmp_path / "killed"
    assert kill_resume.run_until([sys.executable, str(script), str(clean)], tmp_path / "clean.log", None) == (0, None)
    monkeypatch.setattr(kill_resume, "EARLY_SECONDS", 0.5)
    # "valgrind" here: the moment the second step's temporary exists.
    monkeypatch.setattr(kill_resume, "trigger", lambda point, results: (
        (lambda p, e: e >= kill_resume.EARLY_SECONDS) if point == "early"
        else (lambda p, e: bool(list((results / "valgrind").glob(".*partial-*")))) if point == "valgrind"
        else (lambda p, e: (results / "tables").is_dir())))
    r = kill_resume.kill_and_resume([sys.executable, str(script), str(killed)], killed, clean, tmp_path / "k.log", "fake")
    assert [p.reached for p in r.points] == [True, True, True]
    assert r.final_returncode == 0 and r.equal and r.ok(), r.differences


def test_a_kill_ends_the_whole_session_and_a_left_temporary_is_a_difference(tmp_path: Path) -> None:
    start = time.monotonic()
    rc, after = kill_resume.run_until(["bash", "-c", "sleep 30 & sleep 30"], tmp_path / "log",
                                      lambda p, e: e > 0.3)
    assert rc is None and after is not None and time.monotonic() - start < 10
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / ".x.partial-12").write_text("half")
    r = kill_resume.KillResumeResult("c", differences=kill_resume.compare_dirs(tmp_path / "a", tmp_path / "b"))
    assert any("left behind" in d for d in r.differences)
