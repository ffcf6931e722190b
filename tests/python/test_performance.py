"""The performance stage's table (analysis/performance.py) from hand-made measurement files: medians
over repetitions, steps per second, the ratios to evfray, to the peers (from the peers table of the
same run) and to one thread,
the size ratio, the bytes yardstick, and missing measurements left empty with their reason."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from analysis import performance
from analysis.provenance import Provenance

PROV = Provenance("c0ffee", "false", "test", "n/a", "gcc", "cpu", "2026-01-01T00:00:00Z")
SETTINGS_SECTION = {
    "datasets": ["blunt"], "sizes": [512, 1024], "threads": [1, 2], "algorithms": ["evfray", "evfray-fast"],
    "repetitions": 3,
}
SETTINGS = performance.parse_settings(SETTINGS_SECTION)


def bench_json(path: Path, size: int, times: dict[str, list[float]], steps: int, error: str | None = None) -> str:
    """``times`` by case, "ALGORITHM@VARIANT" as tetcast-bench names it (no "@": one thread, no variant)."""
    benchmarks = []
    for case, ts in times.items():
        algo, _, variant = case.partition("@")
        run = f"render/{algo}/blunt/{size}" + (f"/{variant}" if variant else "")
        for t in ts:
            benchmarks.append({"name": f"{run}/manual_time", "run_name": run,
                               "run_type": "iteration", "real_time": t * 1e3, "time_unit": "ms", "tet_steps": steps,
                               "rays": 100, "rays_lost": 0, "bytes_total": 1000, "framebuffer_bytes": 16 * size * size})
        benchmarks.append({"name": f"{run}_median", "run_name": run,
                           "run_type": "aggregate", "real_time": 1.0, "time_unit": "ms"})
    if error:
        benchmarks.append({"name": f"render/zsweep/blunt/{size}", "run_name": f"render/zsweep/blunt/{size}",
                           "error_occurred": True, "error_message": error})
    path.write_text(json.dumps({"context": {"sha256/blunt": "beef"}, "benchmarks": benchmarks}))
    return str(path)


def ir_json(path: Path, algo: str, ir_per_step: float | None) -> str:
    rec = {"dataset": "blunt", "algorithm": algo, "size": 256, "vertices": 10, "tets": 20}
    if ir_per_step is None:
        rec["missing_reason"] = "tetcast under callgrind exited 3: refused"
    else:
        rec.update(ir=int(ir_per_step * 1000), tet_steps=1000, ir_per_step=ir_per_step)
    path.write_text(json.dumps(rec))
    return str(path)


def make_table(tmp_path: Path) -> pd.DataFrame:
    t = [
        bench_json(tmp_path / "blunt-512.json", 512, {"evfray@t1": [0.5, 0.4, 9.0], "evfray-fast@t1": [0.1, 0.2, 0.1],
                                                      "evfray@t2": [0.25, 0.25, 0.3], "evfray-fast@t2": [0.05, 0.06, 0.05]},
                   1000),
        # A case without a variant is one thread (tetcast-bench's plain names).
        bench_json(tmp_path / "blunt-1024.json", 1024, {"evfray": [1.6, 1.6, 1.6], "evfray-fast": [0.4, 0.4, 0.4],
                                                        "evfray@t2": [0.8, 0.8, 0.8]}, 4000),
    ]
    ir = [ir_json(tmp_path / "ir-evfray.json", "evfray", 470.0), ir_json(tmp_path / "ir-fast.json", "evfray-fast", None),
          ir_json(tmp_path / "ir-authors.json", performance.AUTHORS_IR, 940.0)]
    return performance.build_table(SETTINGS, t, ir, lambda sha: PROV, peers_csv(tmp_path))


def peers_csv(tmp_path: Path) -> str:
    """The peers stage's table of the same run: the authors' code against two renderers at 512 on one
    thread (its ratios are medians of per-round ratios, so not the ratio of the two medians)."""
    rows = [
        {"dataset": "blunt", "size": 512, "threads": 1, "peer": "authors", "peer_frame_s": 0.46,
         "renderer": "evfray-fast", "frame_s": 0.1, "ratio_median": 4.6},
        {"dataset": "blunt", "size": 512, "threads": 1, "peer": "authors", "peer_frame_s": 0.46,
         "renderer": "evfray", "frame_s": 0.5, "ratio_median": 0.92},
        {"dataset": "blunt", "size": 512, "threads": 1, "peer": "vtk-bunyk-preint", "peer_frame_s": 2.0,
         "renderer": "evfray", "frame_s": 0.5, "ratio_median": 4.1},
        {"dataset": "blunt", "size": 512, "threads": 1, "peer": "vtk-bunyk-linear", "peer_frame_s": 3.0,
         "renderer": "evfray", "frame_s": 0.5, "ratio_median": 6.0},
    ]
    path = tmp_path / "peers.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return str(path)


def row(df: pd.DataFrame, size: int, algo: str, threads: int) -> pd.Series:
    sel = df[(df["size"] == size) & (df.algorithm == algo) & (df.threads == threads)]
    assert len(sel) == 1
    return sel.iloc[0]


def test_medians_rates_and_ratios(tmp_path: Path) -> None:
    df = make_table(tmp_path)
    fast = row(df, 512, "evfray-fast", 1)
    assert fast.frame_s == pytest.approx(0.1)  # median, the outlier does not count
    assert row(df, 512, "evfray", 1).frame_s == pytest.approx(0.5)
    assert fast.msteps_per_s == pytest.approx(1000 / 0.1 / 1e6)
    assert fast.vs_evfray == pytest.approx(5.0)
    assert fast.vs_authors == pytest.approx(4.6)
    assert row(df, 512, "evfray-fast", 2).speedup == pytest.approx(2.0)
    assert pd.isna(row(df, 512, "evfray-fast", 2).vs_authors)  # the peers table has no two-thread row
    # VTK's Bunyk is its default integrator (pre-integrated), not the linear one.
    assert row(df, 512, "evfray", 1).vs_vtk_bunyk == pytest.approx(4.1)
    assert pd.isna(row(df, 512, "evfray-fast", 1).vs_vtk_bunyk)
    assert row(df, 1024, "evfray", 1).time_over_smallest == pytest.approx(3.2)
    assert row(df, 512, "evfray", 1).ir_per_step == pytest.approx(470.0)
    assert set(df.algorithm) == {"evfray", "evfray-fast"}  # the authors' record makes no row of its own
    # The authors' instructions per step over ours: where both are known, one thread; both are
    # counted on the same frame (callgrind_size), so every size's row has the same ratio.
    assert row(df, 512, "evfray", 1).ir_vs_authors == pytest.approx(2.0)
    assert row(df, 1024, "evfray", 1).ir_vs_authors == pytest.approx(2.0)
    assert pd.isna(row(df, 512, "evfray", 2).ir_vs_authors)
    assert pd.isna(row(df, 512, "evfray-fast", 1).ir_vs_authors)  # ours is missing, with its reason
    yard = 10 * 16 + 20 * 32 + 16 * 512 * 512
    assert row(df, 512, "evfray", 1).yardstick_bytes == yard
    assert row(df, 512, "evfray", 1).bytes_ratio == pytest.approx((1000 + 16 * 512 * 512) / yard)
    assert row(df, 512, "evfray", 1).dataset_sha256 == "n/a"  # from provenance_of


def test_a_row_carries_the_commit_and_date_of_the_binary_that_measured_it(tmp_path: Path) -> None:
    # The checkout can have moved on (or be edited) by the time the table is built.
    f = bench_json(tmp_path / "blunt-512.json", 512, {"evfray@t1": [0.5]}, 1000)
    doc = json.loads(Path(f).read_text())
    doc["context"].update(git_commit="0123abc", git_dirty="false", date="2026-12-14T00:17:19+00:00")
    Path(f).write_text(json.dumps(doc))
    df = performance.build_table(SETTINGS, [f], [], lambda sha: PROV)
    r = row(df, 512, "evfray", 1)
    assert (r.git_commit, r.git_dirty, r.date) == ("0123abc", "false", "2026-12-14T00:17:19+00:00")
    assert r.compiler == PROV.compiler  # what the context does not say comes from provenance_of
    # Without them in the context, the checkout's provenance stands.
    assert row(make_table(tmp_path), 512, "evfray", 1).git_commit == PROV.git_commit


def test_missing_measurements_are_empty_with_a_reason(tmp_path: Path) -> None:
    df = make_table(tmp_path)
    fast = row(df, 512, "evfray-fast", 1)
    assert pd.isna(fast.ir_per_step) and "refused" in fast.missing_reason
    absent = row(df, 1024, "evfray-fast", 2)
    assert pd.isna(absent.frame_s) and pd.isna(absent.speedup)
    assert "not in the benchmark output" in absent.missing_reason


def test_a_failed_case_keeps_its_error_message(tmp_path: Path) -> None:
    f = bench_json(tmp_path / "blunt-512.json", 512, {"evfray": [0.5]}, 1000, error="refused: too large")
    rows = performance.bench_rows(f)
    assert rows[("zsweep", 1, "visible-faces")] == {"missing_reason": "refused: too large"}
    assert rows[("evfray", 1, "visible-faces")]["frame_s"] == pytest.approx(0.5)


def test_not_benchmark_json_is_an_error_naming_the_file(tmp_path: Path) -> None:
    f = tmp_path / "x.json"
    f.write_text("{}")
    with pytest.raises(performance.PerformanceInputError, match="x.json"):
        performance.bench_rows(str(f))


def test_every_case_variant_is_its_own_row_and_an_unknown_one_is_an_error(tmp_path: Path) -> None:
    def case(variant: str, seconds: float) -> dict:
        run = f"render/evfray-fast/blunt/512/{variant}"
        return {"name": run, "run_name": run, "run_type": "iteration", "real_time": seconds * 1e3, "time_unit": "ms"}

    f = tmp_path / "blunt-512.json"
    f.write_text(json.dumps({"benchmarks": [case("t1", 0.1), case("t1-scalar", 0.2), case("t2-faces", 0.3),
                                            case("t2-tiles", 0.4), case("t2-tiles-scalar", 0.5)]}))
    rows = performance.bench_rows(str(f))
    assert rows[("evfray-fast", 1, "visible-faces")]["frame_s"] == pytest.approx(0.1)
    assert rows[("evfray-fast@scalar", 1, "visible-faces")]["frame_s"] == pytest.approx(0.2)
    assert rows[("evfray-fast", 2, "visible-faces")]["frame_s"] == pytest.approx(0.3)
    assert rows[("evfray-fast", 2, "image-tiles")]["frame_s"] == pytest.approx(0.4)
    assert rows[("evfray-fast@scalar", 2, "image-tiles")]["frame_s"] == pytest.approx(0.5)

    f.write_text(json.dumps({"benchmarks": [case("t2-bands", 0.1)]}))
    with pytest.raises(performance.PerformanceInputError, match="blunt-512.json.*'t2-bands'"):
        performance.bench_rows(str(f))


def test_bench_command_holds_every_algorithm_and_interleaves() -> None:
    cmd = performance.bench_command("tb", SETTINGS, "m.tcm", 512, "out.json")
    # Every thread count in one process, so a speedup is a ratio from one run.
    assert cmd.count("--case") == 4 and "evfray-fast@t1:m.tcm:512" in cmd and "evfray@t2:m.tcm:512" in cmd
    assert "--benchmark_enable_random_interleaving=true" in cmd
    assert "--benchmark_repetitions=3" in cmd


def tiled(tmp_path: Path) -> tuple[performance.PerformanceSettings, pd.DataFrame]:
    """The same measurements with evfray-fast also timed with the image-tile split on 2 threads."""
    settings = performance.parse_settings({**SETTINGS_SECTION, "tile_algorithms": ["evfray-fast"]})
    t = [
        bench_json(tmp_path / "blunt-512.json", 512, {"evfray@t1": [0.5], "evfray-fast@t1": [0.1], "evfray@t2": [0.25],
                                                      "evfray-fast@t2": [0.06], "evfray-fast@t2-tiles": [0.05]}, 1000),
    ]
    return settings, performance.build_table(settings, t, [], lambda sha: PROV)


def test_the_tile_split_is_its_own_row_with_its_speedup(tmp_path: Path) -> None:
    settings, df = tiled(tmp_path)
    tiles = df[df.work_split == "image-tiles"]
    assert list(tiles.algorithm) == ["evfray-fast"] and list(tiles.threads) == [2]
    assert tiles.iloc[0].speedup == pytest.approx(2.0)  # over the one-thread time
    faces = df[(df.work_split == "visible-faces") & (df.algorithm == "evfray-fast") & (df.threads == 2)]
    assert faces.iloc[0].speedup == pytest.approx(0.1 / 0.06)
    assert pd.isna(tiles.iloc[0].vs_evfray)  # evfray was not timed on tiles: no ratio across splits
    s = performance.summary_table(settings, df).iloc[0]
    assert s["evfray-fast_t2_tiles_speedup"] == pytest.approx(2.0) and pd.isna(s["evfray_t2_tiles_speedup"])


def test_tile_inputs_and_command(tmp_path: Path) -> None:
    settings, _ = tiled(tmp_path)
    assert performance.time_inputs(settings, "r") == ["r/performance/time/blunt-512.json",
                                                       "r/performance/time/blunt-1024.json"]
    cmd = performance.bench_command("tb", settings, "m.tcm", 512, "out.json")
    assert "evfray-fast@t2-tiles:m.tcm:512" in cmd
    assert not any("t1-tiles" in c for c in cmd)  # one thread has one split
    bad = tmp_path / "blunt.json"
    bad.write_text("{}")
    with pytest.raises(performance.PerformanceInputError, match="blunt.json"):
        performance.build_table(settings, [str(bad)], [], lambda sha: PROV)


def test_targets_only_when_configured() -> None:
    assert performance.targets(performance.parse_settings({}), "r") == []
    assert performance.targets(SETTINGS, "r")[0].endswith("tables/performance.csv")


def test_summary_has_one_row_per_dataset_and_size_with_the_peer_ratios(tmp_path: Path) -> None:
    s = performance.summary_table(SETTINGS, make_table(tmp_path))
    assert list(zip(s.dataset, s["size"])) == [("blunt", 512), ("blunt", 1024)]
    r512 = s[s["size"] == 512].iloc[0]
    assert r512.authors_s == pytest.approx(0.46)
    assert r512.evfray_s == pytest.approx(0.5) and r512.evfray_vs_authors == pytest.approx(0.92)
    assert r512["evfray-fast_s"] == pytest.approx(0.1) and r512["evfray-fast_vs_authors"] == pytest.approx(4.6)
    assert r512["evfray-fast_t2_speedup"] == pytest.approx(2.0) and r512.evfray_t2_speedup == pytest.approx(2.0)
    assert r512["evfray-fast_msteps_per_s"] == pytest.approx(0.01)
    assert r512.evfray_ir_vs_authors == pytest.approx(2.0) and pd.isna(r512["evfray-fast_ir_vs_authors"])
    r1024 = s[s["size"] == 1024].iloc[0]
    assert pd.isna(r1024.authors_s) and pd.isna(r1024.evfray_vs_authors)  # no peer measured at 1024
    assert pd.isna(r1024["evfray-fast_t2_s"])  # not measured: empty, not 0


def test_tetcast_bench_runs_case_variants_in_one_process(tmp_path: Path) -> None:
    """The real binary: ALGORITHM@tN[-tiles] cases are named render/<algo>/<mesh>/<size>/<variant>
    and read back by thread count and split; a malformed variant is an error naming the case."""
    import subprocess

    from conftest import REPO

    bench = REPO / "build" / "bin" / "tetcast-bench"
    if not bench.exists():
        pytest.skip("build/bin/tetcast-bench is not built (make build)")
    out = tmp_path / "b.json"
    cases = ["evfray@t1:synth:cavity:24", "evfray@t2:synth:cavity:24", "evfray@t2-tiles:synth:cavity:24"]
    cmd = [str(bench), "--scene", "default", "--benchmark_min_time=0", f"--benchmark_out={out}",
           "--benchmark_out_format=json"] + [x for c in cases for x in ("--case", c)]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    assert proc.returncode == 0, proc.stderr
    rows = performance.bench_rows(str(out))
    assert set(rows) == {("evfray", 1, "visible-faces"), ("evfray", 2, "visible-faces"), ("evfray", 2, "image-tiles")}
    steps = {r["tet_steps"] for r in rows.values()}
    assert len(steps) == 1 and steps.pop() > 0  # the same rays whatever the threads and split
    bad = subprocess.run([str(bench), "--case", "evfray@2:synth:cavity:24"], capture_output=True, text=True, cwd=REPO)
    assert bad.returncode != 0 and "evfray@2" in bad.stderr and "tN" in bad.stderr


def test_the_authors_kernel_count_is_missing_with_the_reason_when_their_code_is_not_built(tmp_path: Path) -> None:
    status = tmp_path / "authors-256.json"
    status.write_text(json.dumps({"status": "unavailable", "reason": "no authors' source given"}))
    ours = ir_json(tmp_path / "ir-evfray.json", "evfray", 470.0)
    out = tmp_path / "blunt-authors.json"
    performance.run_authors_callgrind(str(status), str(tmp_path), "blunt", 256, ours, str(out), str(tmp_path / "log"))
    rec = json.loads(out.read_text())
    assert rec["missing_reason"] == "no authors' source given" and "ir_per_step" not in rec
    df = performance.build_table(SETTINGS, [bench_json(tmp_path / "blunt-512.json", 512, {"evfray@t1": [0.5]}, 1000)],
                                 [ours, str(out)], lambda sha: PROV)
    assert pd.isna(row(df, 512, "evfray", 1).ir_vs_authors)
