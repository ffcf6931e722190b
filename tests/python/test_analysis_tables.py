"""Tables 7.2-7.5, 8.2/8.3 and EVF-Ray against Teste from small recorded results
(tests/python/data/recorded: configs/ci.yaml on synth-delaunay) and fixture thesis CSVs."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from analysis import evf_vs_teste, measured, table_8_x, table_relative
from analysis.provenance import Provenance

from conftest import DATA, REPO

# The thesis's own list of recorded events (Table 8.1), read from ../shared beside the repository, as
# the workflow reads it (never a committed copy of the shared data).
THESIS_EVENTS = REPO.parent / "shared" / "thesis" / "table_8_1_events.csv"

REC = DATA / "recorded"
RUN = Provenance("c0ffee", "false", "test", "n/a: test", "gcc", "cpu", "2026-01-01T00:00:00Z")
ALGS = ["vfray", "evfray", "evfray-teste", "meray", "emeray", "bunyk", "zsweep"]


def metric_files():
    return sorted(str(p) for p in (REC / "render").glob("*.json"))


def bench_files():
    return sorted(str(p) for p in (REC / "bench").glob("*.json"))


def valgrind_runs():
    runs = {}
    for p in (REC / "valgrind").glob("*.json"):
        r = json.loads(p.read_text())
        runs[(r["algorithm"], r["size"], r["subset"], r["geometry"])] = r
    return runs


def test_measured_takes_bench_medians_for_whole_volume_cases():
    m = measured.load(metric_files(), bench_files())
    assert len(m) == 14
    e32 = m[(m.algorithm == "evfray") & (m["size"] == 32)].iloc[0]
    bench = json.loads((REC / "bench" / "evfray-32-whole.json").read_text())
    times = sorted(b["real_time"] * 1e-3 for b in bench["benchmarks"] if b["run_type"] == "iteration")
    assert bench["benchmarks"][0]["time_unit"] == "ms"
    assert e32["time_s"] == pytest.approx(sum(times) / 2)  # median of two repetitions
    assert e32["time_source"] == "bench median of 2"
    v64 = m[(m.algorithm == "vfray") & (m["size"] == 64)].iloc[0]
    raw = json.loads((REC / "render" / "vfray-64.json").read_text())
    assert v64["time_s"] == pytest.approx(raw["time_s"]["frame"])
    assert v64["memory_bytes"] == raw["bytes_total"]
    assert v64["time_source"] == "render: one frame"


def test_measured_names_the_bad_file(tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text('{"algorithm": "vfray"}')
    with pytest.raises(ValueError, match="broken.json"):
        measured.load([str(bad)])
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="broken.json: not valid JSON"):
        measured.load([str(bad)])


def build_7_2(rows, names, missing=None):
    spec = table_relative.SPECS["table_7_2"]
    return table_relative.build(spec, measured.load(metric_files()), rows, names, missing or {},
                                DATA / "thesis" / spec.thesis_file, RUN, ALGS)  # fmt: skip


def test_table_7_2_base_absolute_others_percent_with_thesis_beside():
    df = build_7_2([("synth-delaunay", 32), ("synth-delaunay", 64)], {"synth-delaunay": "Syn"})
    raw = {a: json.loads((REC / "render" / f"{a}-32.json").read_text())["bytes_total"] for a in ALGS}
    r = df.iloc[0]
    assert r["vfray_mb"] == pytest.approx(raw["vfray"] / 2**20)
    for a in ("meray", "emeray", "bunyk", "zsweep"):
        assert r[f"{a}_pct"] == pytest.approx(100 * raw[a] / raw["vfray"], abs=0.05)
    assert r["vfray_mb_thesis"] == 0.25 and r["meray_pct_thesis"] == 130 and r["zsweep_pct_thesis"] == 210
    assert "ME-Ray: suspect (OCR '13O%'" in r["thesis_ocr"]
    assert r["git_commit"] == json.loads((REC / "render" / "vfray-32.json").read_text())["workflow_provenance"]["git_commit"]
    r64 = df.iloc[1]
    assert pd.isna(r64["vfray_mb_thesis"]) and "no thesis row Syn 64" in r64["missing_reason"]


def test_table_7_2_missing_dataset_is_a_marked_gap_not_zero(tmp_path):
    df = build_7_2([("delta", 32)], {"delta": "Syn"}, {"delta": "raw files absent: delta/x.vtk"})
    r = df.iloc[0]
    assert pd.isna(r["vfray_mb"]) and pd.isna(r["meray_pct"])
    assert r["vfray_mb_thesis"] == 0.25  # the thesis's value is still shown
    assert "delta not measured: raw files absent" in r["missing_reason"]
    stem = tmp_path / "t72"
    table_relative.write(table_relative.SPECS["table_7_2"], df, stem)
    csv = (tmp_path / "t72.csv").read_text().splitlines()
    assert csv[0].startswith("dataset,size,thesis_dataset,vfray_mb,vfray_mb_thesis,meray_pct")
    assert csv[1].startswith("delta,32,Syn,,0.25,,130")
    assert "| delta | 32 | Syn | — | 0.25 |" in (tmp_path / "t72.md").read_text()
    assert (tmp_path / "t72.tex").read_text().count("--") >= 4


def test_table_7_5_uses_evfray_as_base_and_says_when_an_algorithm_is_not_configured():
    spec = table_relative.SPECS["table_7_5"]
    m = measured.load([f for f in metric_files() if "bunyk" not in f], bench_files())
    df = table_relative.build(spec, m, [("synth-delaunay", 32)], {"synth-delaunay": None}, {}, None, RUN,
                              ["evfray", "vfray", "meray", "emeray"])  # fmt: skip
    r = df.iloc[0]
    # evfray has a bench median, vfray only a render frame: the row compares render frames
    e = m[(m.algorithm == "evfray") & (m["size"] == 32)].iloc[0]["render_time_s"]
    v = m[(m.algorithm == "vfray") & (m["size"] == 32)].iloc[0]["render_time_s"]
    assert m[(m.algorithm == "evfray") & (m["size"] == 32)].iloc[0]["time_s"] != e
    assert r["evfray_s"] == pytest.approx(e)
    assert r["vfray_pct"] == pytest.approx(round(100 * v / e, 1))
    assert r["source"].startswith("render: one frame each (bench medians not available")
    assert pd.isna(r["bunyk_pct"]) and "bunyk not measured: not in the config's algorithms" in r["missing_reason"]
    assert "not in the thesis" in r["missing_reason"]


def test_table_8_2_percentages_of_vf_and_main_data_reads_and_thesis_flags():
    runs = {(z, g): r for (a, z, sub, g), r in valgrind_runs().items() if a == "evfray" and sub == "whole"}
    df = table_8_x.build("table_8_2", runs, [32], ["thesis", "host"], DATA / "thesis" / "table_8_2_d1mr.csv",
                         {(32, "host"): "left out by valgrind.skip"}, RUN)  # fmt: skip
    f = runs[(32, "thesis")]["functions"]
    row = df.set_index("function")
    vf_dr, main_dr = f["VFincl"]["incl"]["Dr"], f["Main"]["incl"]["Dr"]
    assert row.loc["VF", "count"] == vf_dr and row.loc["Main", "count"] == main_dr
    cmp = row.loc["CmpNxFc"]
    assert cmp["count"] == f["CmpNxFc"]["incl"]["D1mr"]
    assert cmp["pct_vf_dr"] == pytest.approx(round(100 * cmp["count"] / vf_dr, 2))
    assert cmp["pct_main_dr"] == pytest.approx(round(100 * cmp["count"] / main_dr, 2))
    assert cmp["count_thesis"] == 17763412 and cmp["pct_vf_dr_thesis"] == 0.73 and cmp["pct_main_dr_thesis"] == 0.39
    assert cmp["thesis_ocr"] == "ok"  # label_fixed only damaged the row label
    assert "suspect" in row.loc["CmT", "thesis_ocr"]
    assert pd.isna(cmp["count_host"]) and "host geometry: left out by valgrind.skip" in cmp["missing_reason"]
    assert "thesis has no RGB row at 32" in row.loc["RGB", "missing_reason"]
    assert list(df["function"][:4]) == ["VF", "Main", "VFincl", "VFSelf"]


def test_table_8_3_reads_valgrinds_last_level_misses():
    runs = {(z, g): r for (a, z, sub, g), r in valgrind_runs().items() if a == "evfray" and sub == "whole"}
    df = table_8_x.build("table_8_3", runs, [32], ["thesis"], None, {}, RUN)
    assert df.set_index("function").loc["VFincl", "count"] == runs[(32, "thesis")]["functions"]["VFincl"]["incl"]["DLmr"]


def test_evf_vs_teste_difference_and_share():
    runs = valgrind_runs()
    times = measured.bench_times(bench_files()).assign(source="bench")
    df = evf_vs_teste.build(runs, times, "synth-delaunay", [32], ["whole", "faces32"], ["thesis"], [32, 64],
                            {}, RUN)  # fmt: skip
    d = df[(df.subset == "faces32") & (df.quantity == "D1mr")].iloc[0]
    e = runs[("evfray", 32, "faces32", "thesis")]["functions"]["VFincl"]["incl"]["D1mr"]
    t = runs[("evfray-teste", 32, "faces32", "thesis")]["functions"]["VFincl"]["incl"]["D1mr"]
    assert (d["evfray"], d["teste"], d["difference"]) == (e, t, e - t)
    assert d["difference_pct"] == pytest.approx(round(100 * (e - t) / e, 2))
    assert d["thesis_pct"] == 99.44
    tw = df[(df.subset == "whole") & (df.quantity == "time") & (df["size"] == 32)].iloc[0]
    assert tw["thesis_pct"] == 68.43 and tw["evfray"] > 0 and tw["teste"] > 0
    gap = df[(df.subset == "whole") & (df.quantity == "time") & (df["size"] == 64)].iloc[0]
    assert pd.isna(gap["difference"]) and "no frame time" in gap["missing_reason"]


def test_evf_vs_teste_missing_run_carries_the_reason():
    runs = {k: v for k, v in valgrind_runs().items() if k[0] == "evfray"}
    df = evf_vs_teste.build(runs, measured.bench_times([]).assign(source=[]), "synth-delaunay", [32], ["whole"],
                            ["thesis"], [], {"evfray-teste/whole/thesis": "left out by valgrind.skip"}, RUN)  # fmt: skip
    r = df.iloc[0]
    assert pd.isna(r["difference"]) and r["missing_reason"] == "left out by valgrind.skip"


def test_table_8_1_maps_the_thesis_events_to_valgrinds(tmp_path):
    from analysis import table_8_1

    run = valgrind_runs()[("evfray", 32, "whole", "thesis")]
    df = table_8_1.build(THESIS_EVENTS, run, "evfray 32", "", RUN).set_index("event")
    assert df.loc["D2mr", "valgrind_event"] == "DLmr"
    assert df.loc["D2mr", "frame_total"] == run["functions"]["Frame"]["incl"]["DLmr"]
    assert df.loc["Bim", "recorded"] == "yes" and "source_suspect" in df.loc["Bim", "thesis_ocr"]
    gap = table_8_1.build(THESIS_EVENTS, None, "", "config runs no Valgrind", RUN)
    assert gap["frame_total"].isna().all() and (gap["missing_reason"] == "config runs no Valgrind").all()
    with pytest.raises(FileNotFoundError, match="nowhere.csv"):
        table_8_1.build(tmp_path / "nowhere.csv", None, "", "", RUN)


def test_time_table_uses_bench_medians_when_every_algorithm_has_one():
    spec = table_relative.SPECS["table_7_5"]
    m = measured.load(metric_files(), bench_files())
    m = m[m["algorithm"].isin(["evfray", "evfray-teste"])]
    spec2 = table_relative.Spec(spec.table, spec.caption, "time", "evfray", ("evfray-teste",), spec.thesis_file, spec.machine)
    r = table_relative.build(spec2, m, [("synth-delaunay", 32)], {}, {}, None, RUN, ALGS).iloc[0]
    e = m[(m.algorithm == "evfray") & (m["size"] == 32)].iloc[0]["bench_time_s"]
    t = m[(m.algorithm == "evfray-teste") & (m["size"] == 32)].iloc[0]["bench_time_s"]
    assert r["evfray_s"] == pytest.approx(e) and r["source"] == "bench median of 2 (every algorithm)"
    assert r["evfray-teste_pct"] == pytest.approx(round(100 * t / e, 1))


def test_a_refused_frame_is_a_marked_gap_in_table_7_2(tmp_path):
    refusal = {"schema": "tetcast-refusal/1", "dataset": "synth-delaunay", "algorithm": "zsweep",
               "image": {"width": 32, "height": 32}, "refused": {"message": "tetcast: refused: zsweep: ..."}}  # fmt: skip
    p = tmp_path / "zsweep-32.json"
    p.write_text(json.dumps(refusal))
    files = [f for f in metric_files() if not f.endswith("zsweep-32.json")] + [str(p)]
    spec = table_relative.SPECS["table_7_2"]
    df = table_relative.build(spec, measured.load(files), [("synth-delaunay", 32)], {"synth-delaunay": None}, {}, None,
                              RUN, ALGS)  # fmt: skip
    r = df.iloc[0]
    assert pd.isna(r["zsweep_pct"]) and "zsweep synth-delaunay 32: refused by the memory limit" in r["missing_reason"]
    assert not pd.isna(r["bunyk_pct"])
