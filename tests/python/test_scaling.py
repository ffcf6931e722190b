"""The scaling stage (analysis/scaling/): its cases, its table's rows from frame records, refusals
and cases not run, and the fitted exponents."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd
import pytest

from analysis.scaling import settings, table
from analysis.stages import render

SETTINGS = settings.parse({
    "algorithms": ["evfray-fast", "bunyk"],
    "meshes": ["spx", "spx1", "spx2"],
    "mesh_size": 64,
    "image_meshes": ["spx2"],
    "sizes": [32, 64, 128],
    "max_size": {"bunyk": 64},
    "callgrind": {"meshes": ["spx1"], "size": 32},
})


def metrics(tets: int, size: int, frame_s: float, steps: int, bytes_total: int) -> dict:
    return {
        "schema": "tetcast-metrics/1", "mesh": {"tets": tets, "vertices": tets // 5},
        "image": {"width": size, "height": size}, "time_s": {"load": 0.5, "preprocess": 0.25, "frame": frame_s},
        "counts": {"face_crossings": steps}, "bytes_total": bytes_total, "memory_estimate_bytes": 2 * bytes_total,
        "peak_rss_bytes": {"after_load": 100, "preprocess": 300, "frame": 200, "reset_supported": True},
        "workflow_provenance": {"git_commit": "abc", "config": "test"},
    }  # fmt: skip


def write(tmp: Path, name: str, record: dict) -> str:
    path = tmp / name
    path.write_text(json.dumps(record), encoding="utf-8")
    return str(path)


def test_cases_are_each_sweep_once_and_max_size_is_a_reason():
    cases = SETTINGS.cases({"spx", "spx1", "spx2"})
    assert len(cases) == len(set(cases))
    # spx2 at 64 belongs to both sweeps and is measured once
    assert sum(1 for c in cases if c == ("spx2", "evfray-fast", 64)) == 1
    assert len(cases) == 2 * (3 + 2)
    assert SETTINGS.skip_reason("bunyk", 128).startswith("not run: above scaling.max_size of bunyk (64)")
    assert SETTINGS.skip_reason("bunyk", 64) is None
    assert SETTINGS.skip_reason("evfray-fast", 16384) is None
    # a mesh this run cannot make is left out, a synthetic one is kept
    assert all(m != "spx" for m, _, _ in SETTINGS.cases({"spx1", "spx2"}))
    assert settings.parse({"algorithms": ["evfray"], "meshes": ["synth-cube"]}).cases(set()) == [
        ("synth-cube", "evfray", 1024)]


def test_power_fit_recovers_an_exact_power_and_reports_a_change_of_regime():
    xs = [1e3, 1e4, 1e5, 1e6]
    k, lo, hi = table.power_fit(xs, [3.0 * x**1.5 for x in xs])
    assert k == pytest.approx(1.5) and lo == pytest.approx(1.5) and hi == pytest.approx(1.5)
    # linear, then quadratic: the fit lies between and the spread shows both slopes
    k, lo, hi = table.power_fit([1, 10, 100], [1, 10, 1000])
    assert lo == pytest.approx(1.0) and hi == pytest.approx(2.0) and 1.0 < k < 2.0
    with pytest.raises(ValueError):
        table.power_fit([1.0], [1.0])
    with pytest.raises(ValueError):
        table.power_fit([1.0, 2.0], [0.0, 1.0])
    with pytest.raises(ValueError):
        table.power_fit([2.0, 2.0], [1.0, 3.0])


def test_families_follow_the_registry_chain():
    base_of = {"spx2": "spx", "spx1": "spx", "spx": "spx", "blunt1": "blunt"}
    fam = table.mesh_families(["spx", "spx1", "spx2", "blunt", "blunt1", "synth-cube"], base_of)
    assert fam == {"spx": ["spx", "spx1", "spx2"], "blunt": ["blunt", "blunt1"], "synth-cube": ["synth-cube"]}


def test_table_rows_measured_refused_not_run_and_callgrind(tmp_path):
    tets = {"spx": 1000, "spx1": 8000, "spx2": 64000}
    frames = {}
    for m, n in tets.items():
        # time grows as tets^(1/3) at a fixed image
        frames[(m, "evfray-fast", 64)] = write(tmp_path, f"{m}-64.json",
                                               metrics(n, 64, 0.01 * (n / 1000) ** (1 / 3), 4000 * (n // 1000), 25 * n))
        frames[(m, "bunyk", 64)] = write(tmp_path, f"{m}-b64.json", metrics(n, 64, 0.05, 100, 50 * n))
    for z in (32, 128):
        frames[("spx2", "evfray-fast", z)] = write(tmp_path, f"spx2-{z}.json",
                                                   metrics(64000, z, 0.04 * (z / 64) ** 2, 4000 * 64, 25 * 64000))
    refusal = render.refusal_record("tetcast render: refused: bunyk needs an estimated 12.50 GiB, more than the "
                                    "memory limit of 8 GiB (8589934592 B)", "spx2", "bunyk", 32)
    refusal["workflow_provenance"] = {"git_commit": "abc"}
    frames[("spx2", "bunyk", 32)] = write(tmp_path, "refused.json", refusal)
    cg = write(tmp_path, "cg.json", {"dataset": "spx1", "algorithm": "evfray-fast", "size": 32, "ir": 2000,
                                     "d1_misses": 30, "ll_misses": 4, "tet_steps": 10, "tets": 8000})
    df = table.build_table(SETTINGS, SETTINGS.cases(set(tets)), frames, [cg], tets)

    def row(mesh: str, algo: str, size: int) -> pd.Series:
        sel = df[(df["dataset"] == mesh) & (df["algorithm"] == algo) & (df["size"] == size)]
        assert len(sel) == 1
        return sel.iloc[0]

    r = row("spx1", "evfray-fast", 64)
    assert r["status"] == "measured"
    assert r["steps_per_s"] == pytest.approx(32000 / (0.01 * 2))
    assert r["bytes_per_tet"] == pytest.approx(25.0)
    assert r["bytes_per_pixel"] == pytest.approx(25 * 8000 / 64**2)
    assert r["peak_rss_bytes"] == 300  # the greatest phase peak, not the flag
    assert r["git_commit"] == "abc"
    r = row("spx2", "bunyk", 32)
    assert r["status"] == "refused" and r["memory_estimate_bytes"] == int(12.5 * 1024**3)
    assert "refused before it allocated" in r["missing_reason"] and math.isnan(r["frame_s"])
    r = row("spx2", "bunyk", 128)
    assert r["status"] == "not run" and "max_size" in r["missing_reason"] and r["tets"] == 64000
    # the Callgrind frame is at a size no sweep has: its own row
    r = row("spx1", "evfray-fast", 32)
    assert r["status"] == "callgrind only"
    assert (r["ir_per_step"], r["d1_misses_per_step"], r["ll_misses_per_step"]) == (200, 3, 0.4)

    fits = table.fits(SETTINGS, df, {"spx1": "spx", "spx2": "spx"})
    f = fits[(fits["algorithm"] == "evfray-fast") & (fits["against"] == "tets")].iloc[0]
    assert f["exponent"] == pytest.approx(1 / 3) and f["points"] == 3
    assert f["steps_per_s_max_over_min"] == pytest.approx(64 ** (2 / 3) / 1)
    f = fits[(fits["algorithm"] == "evfray-fast") & (fits["against"] == "pixels")].iloc[0]
    assert f["exponent"] == pytest.approx(1.0) and f["x_min"] == 32**2 and f["x_max"] == 128**2
    # bunyk on the image: one refused, one not run, one measured: too few points, said so
    f = fits[(fits["algorithm"] == "bunyk") & (fits["against"] == "pixels")].iloc[0]
    assert f["points"] == 1 and "a fit needs 3" in f["missing_reason"]


def test_an_unreadable_record_names_its_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{", encoding="utf-8")
    with pytest.raises(table.ScalingInputError, match="bad.json"):
        table.build_table(SETTINGS, [("spx", "evfray-fast", 64)], {("spx", "evfray-fast", 64): str(bad)}, [], {})


def test_a_mesh_the_config_does_not_prepare_is_an_error():
    from types import SimpleNamespace

    from analysis.registry import DatasetError
    from analysis.scaling import stage

    ctx = SimpleNamespace(settings=SimpleNamespace(name="t", datasets=("spx", "spx1")))
    stage.check(ctx, settings.parse({"algorithms": ["evfray"], "meshes": ["spx", "synth-cube"]}))
    with pytest.raises(DatasetError, match="scaling has spx2, which `datasets` does not list"):
        stage.check(ctx, SETTINGS)


def test_paper_numbers_come_from_the_tables_or_say_how_to_make_them(tmp_path):
    from analysis import paper_numbers

    missing = paper_numbers.scaling_numbers(tmp_path)
    assert all(isinstance(v, paper_numbers.Missing) and "make scaling" in v.reason for v in missing.values())
    tets = {"spx": 1000, "spx1": 8000, "spx2": 64000}
    frames = {(m, "evfray-fast", 64): write(tmp_path, f"{m}.json", metrics(n, 64, 0.01 * (n / 1000) ** 0.5, 100 * n,
                                                                            20 * n)) for m, n in tets.items()}
    p = settings.parse({"algorithms": ["evfray-fast"], "meshes": list(tets), "mesh_size": 64})
    df = table.build_table(p, p.cases(set(tets)), frames, [], tets)
    fit_df = table.fits(p, df, {"spx1": "spx", "spx2": "spx"})
    table.write(df, fit_df, str(tmp_path / "scaling"), str(tmp_path / "scaling_fits"))
    n = paper_numbers.scaling_numbers(tmp_path)
    assert n["scaling.fast.tets_exponent"] == "0.50"
    assert n["scaling.fast.steps_spread"] == "8.00"  # steps x64, time x8
    assert n["scaling.fast.largest_tets"] == "64{,}000" and n["scaling.fast.largest_size"] == "64"
    assert n["scaling.fast.largest_bytes_per_tet"] == "20.0"
    # no image sweep in this config: said, not invented
    assert isinstance(n["scaling.fast.pixels_exponent"], paper_numbers.Missing)


def test_extra_frames_join_the_cases_and_their_meshes():
    p = settings.parse({"algorithms": ["evfray-fast", "evfray"], "meshes": ["spx"], "mesh_size": 64,
                        "extra": [{"mesh": "spx4", "size": 4096, "algorithms": ["evfray-fast"]},
                                  {"mesh": "spx", "size": 64}]})
    assert p.cases({"spx", "spx4"}) == [("spx", "evfray-fast", 64), ("spx", "evfray", 64), ("spx4", "evfray-fast", 4096)]
    assert "spx4" in p.all_meshes()


def test_one_thread_fits_the_cpu_time_that_load_does_not_stretch(tmp_path):
    tets = {"spx": 1000, "spx1": 8000, "spx2": 64000}
    frames = {}
    for i, (m, n) in enumerate(tets.items()):
        rec = metrics(n, 64, 5.0 * (1 + i % 2), 100 * n, 20 * n)  # wall time disturbed by load
        rec["time_s"]["frame_cpu"] = 0.001 * n  # CPU time linear in the tets
        frames[(m, "evfray-fast", 64)] = write(tmp_path, f"{m}.json", rec)
    p = settings.parse({"algorithms": ["evfray-fast"], "meshes": list(tets), "mesh_size": 64})
    df = table.build_table(p, p.cases(set(tets)), frames, [], tets)
    f = table.fits(p, df, {"spx1": "spx", "spx2": "spx"}).iloc[0]
    assert f["time"] == "frame_cpu_s" and f["exponent"] == pytest.approx(1.0)
