"""analysis.results_equal: what make test-slurm calls equal results, and that it finds differences."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from analysis.results_equal import compare_dirs, main, volatile


def _run(root: Path, *, frame_s: float, date: str, commit: str) -> Path:
    """A small results directory as a run of the workflow leaves it."""
    (root / "meshes").mkdir(parents=True)
    (root / "meshes" / "synth-cube.tcm").write_bytes(bytes(range(64)))
    info = {
        "file": f"{root}/meshes/synth-cube.tcm",
        "tets": 48,
        "provenance": {"config": "ci", "date": date, "git_commit": commit, "git_dirty": "false"},
    }
    (root / "meshes" / "synth-cube.info.json").write_text(json.dumps(info))
    metrics = {"algorithm": "vfray", "time_s": {"frame": frame_s}, "bytes_total": 1234, "peak_rss_bytes": {"frame": 9}}
    (root / "render" / "own" / "synth-cube").mkdir(parents=True)
    (root / "render" / "own" / "synth-cube" / "vfray-64.json").write_text(json.dumps(metrics))
    (root / "tables").mkdir()
    (root / "tables" / "table_7_2.csv").write_text(f"dataset,bytes,frame_s,date\ncube,1234,{frame_s},{date}\n")
    (root / "tables" / "table_7_2.md").write_text(f"| dataset | bytes | frame_s |\n| cube | 1,234 | {frame_s} |\n")
    (root / "tables" / "table_7_3.csv").write_text(f"dataset,vfray,meray_pct\ncube,{frame_s},{frame_s * 50}\n")
    (root / "logs").mkdir()
    (root / "logs" / "mesh.log").write_text(f"$ tetcast mesh {root} at {date}\n")
    return root


@pytest.fixture
def pair(tmp_path: Path) -> tuple[Path, Path]:
    a = _run(tmp_path / "a", frame_s=0.25, date="2026-12-13T05:00:00Z", commit="a" * 40)
    b = _run(tmp_path / "b", frame_s=0.31, date="2026-12-13T06:10:00Z", commit="b" * 40)
    return a, b


def test_runs_that_differ_only_in_times_dates_and_paths_are_equal(pair):
    assert compare_dirs(*pair) == []
    assert main([str(pair[0]), str(pair[1])]) == 0


def test_a_changed_mesh_byte_is_a_difference(pair):
    a, b = pair
    data = bytearray((b / "meshes" / "synth-cube.tcm").read_bytes())
    data[10] ^= 1
    (b / "meshes" / "synth-cube.tcm").write_bytes(bytes(data))
    assert compare_dirs(a, b) == ["meshes/synth-cube.tcm: bytes differ"]
    assert main([str(a), str(b)]) == 1


def test_a_changed_deterministic_json_value_is_a_difference(pair):
    a, b = pair
    path = b / "render" / "own" / "synth-cube" / "vfray-64.json"
    metrics = json.loads(path.read_text())
    metrics["bytes_total"] = 1235
    path.write_text(json.dumps(metrics))
    (diff,) = compare_dirs(a, b)
    assert "vfray-64.json" in diff and "bytes_total" in diff


def test_a_changed_table_cell_is_a_difference_but_not_in_a_time_column(pair):
    a, b = pair
    (b / "tables" / "table_7_2.csv").write_text("dataset,bytes,frame_s,date\ncube,999,7.0,x\n")
    (diff,) = compare_dirs(a, b)
    assert diff.startswith("tables/table_7_2.csv:2: column 'bytes'")


def test_time_tables_compare_their_layout_not_their_numbers(pair):
    a, b = pair
    (b / "tables" / "table_7_3.csv").write_text("dataset,vfray,meray_pct\nslab,0.1,40\n")
    (diff,) = compare_dirs(a, b)
    assert "'dataset'" in diff


def test_missing_and_extra_files_and_leftover_partials_are_differences(pair):
    a, b = pair
    (b / "meshes" / "synth-cube.info.json").unlink()
    shutil.copy(a / "meshes" / "synth-cube.tcm", b / "meshes" / ".synth-slab.partial-0a1b2c3d.tcm")
    diffs = compare_dirs(a, b)
    assert any(d.startswith("meshes/synth-cube.info.json: only in") for d in diffs)
    assert any("temporary file" in d for d in diffs)


def test_markdown_numbers_count_unless_the_table_has_time_columns(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for root, n in ((a, "1,234"), (b, "1,235")):
        (root / "tables").mkdir(parents=True)
        (root / "tables" / "t.csv").write_text("dataset,bytes\ncube,1\n")
        (root / "tables" / "t.md").write_text(f"| cube | {n} |\n")
    (diff,) = compare_dirs(a, b)
    assert diff.startswith("tables/t.md:1:")


def test_volatile_names():
    assert volatile("time_s") and volatile("frame_s") and volatile("median_ms") and volatile("date")
    assert volatile("papi") and volatile("git_commit") and volatile("ours_time_pct")
    assert not volatile("bytes_total") and not volatile("tets") and not volatile("dataset_sha256")
    assert not volatile("faces") and not volatile("ours_pct")


def test_callgrind_counts_are_equal_within_the_layout_tolerance(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for root, d1mr, cmd in ((a, 12441, ".x.partial-3ccbccdd.gz"), (b, 12178, ".x.partial-d2778351.gz")):
        (root / "valgrind" / "m").mkdir(parents=True)
        (root / "valgrind" / "m" / "r.json").write_text(json.dumps({"events": {"Ir": 1000, "D1mr": d1mr}, "command": cmd}))
        (root / "tables").mkdir()
        (root / "tables" / "table_8_2.csv").write_text(f"function,count\nCmpNxFc,{d1mr}\n")
    assert compare_dirs(a, b) == []
    (b / "tables" / "table_8_2.csv").write_text("function,count\nCmpNxFc,20000\n")
    (diff,) = compare_dirs(a, b)
    assert diff.startswith("tables/table_8_2.csv:2: column 'count'")
    # outside the cache study the same difference is a difference
    (a / "tables" / "table_7_4.csv").write_text("dataset,evfray_mb\ncube,12441\n")
    (b / "tables" / "table_7_4.csv").write_text("dataset,evfray_mb\ncube,12178\n")
    assert len(compare_dirs(a, b)) == 2


def test_markdown_provenance_columns_and_quoted_evidence_numbers_do_not_count(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for root, dirty, pct in ((a, "true", "99.14"), (b, "false", "99.10")):
        (root / "tables").mkdir(parents=True)
        (root / "tables" / "t.csv").write_text("dataset,bytes\ncube,1\n")
        (root / "tables" / "t.md").write_text(f"| dataset | bytes | git_dirty |\n|---|---:|---|\n| cube | 1 | {dirty} |\n")
        (root / "tables" / "claims.csv").write_text(f"claim,verdict,evidence\n16,holds,D1mr share {pct}%\n")
    assert compare_dirs(a, b) == []
    # A verdict is a threshold on measured values: two runs may fall either side; not a difference.
    (b / "tables" / "claims.csv").write_text("claim,verdict,evidence\n16,holds partly,D1mr share 99.10%\n")
    (b / "tables" / "claims.md").write_text("| claim | verdict |\n|---|---|\n| 16 | holds partly |\n")
    (a / "tables" / "claims.md").write_text("| claim | verdict |\n|---|---|\n| 16 | holds |\n")
    assert compare_dirs(a, b) == []
    # ... but a different claim or evidence text is.
    (b / "tables" / "claims.csv").write_text("claim,verdict,evidence\n16,fails,time share 99.10%\n")
    (diff,) = compare_dirs(a, b)
    assert "'evidence'" in diff


def test_cache_table_counts_either_side_of_a_thousand_are_equal_in_latex(tmp_path):
    # One run's 1,012 misses are written 1{,}012 and the other's 987 as 987: both are one number.
    a, b = tmp_path / "a", tmp_path / "b"
    for root, count in ((a, "1{,}012"), (b, "987")):
        (root / "tables").mkdir(parents=True)
        (root / "tables" / "table_8_2.tex").write_text(f"    3 & CmpFc & {count} & 4 & -- \\\\\n")
    assert compare_dirs(a, b) == []
    # a word in place of a number still counts
    (b / "tables" / "table_8_2.tex").write_text("    3 & CmpFc & many & 4 & -- \\\\\n")
    (diff,) = compare_dirs(a, b)
    assert diff.startswith("tables/table_8_2.tex:1:")


def test_the_miss_rate_table_is_compared_within_the_layout_tolerance(tmp_path):
    """Its misses come from Callgrind's simulated caches, which move a few percent between a local
    and a SLURM job (other environment, other addresses)."""
    a, b = tmp_path / "a", tmp_path / "b"
    for root, d1mr in ((a, "12444"), (b, "12659")):
        (root / "tables").mkdir(parents=True)
        (root / "tables" / "miss_rates.csv").write_text(f"algorithm,d1mr\nvfray,{d1mr}\n")
    assert compare_dirs(a, b) == []
    (b / "tables" / "miss_rates.csv").write_text("algorithm,d1mr\nvfray,20000\n")
    assert compare_dirs(a, b)


def test_words_headers_time_ratios_and_layout_percentages_are_not_differences(tmp_path: Path) -> None:
    """What a killed and resumed run (analysis/kill_resume.py) differs in from a clean one without
    a different result: the uncommitted-changes column of a Markdown table whose header is in words
    (its CSV names it git_dirty), the peers' ratios of frame times, and the percentage of the
    small difference between two layout-dependent Callgrind counts."""
    from analysis.results_equal import compare_dirs

    for side, dirty, ratio, pct in (("a", "false", "11.9", "-271.43"), ("b", "true", "10.1", "59.27")):
        t = tmp_path / side / "tables"
        t.mkdir(parents=True)
        (t / "peers.csv").write_text(f"dataset,ratio_median,git_dirty\nsynth,{ratio},{dirty}\n")
        (t / "peers.md").write_text(f"| dataset | ratio (median) | uncommitted changes |\n|---|---|---|\n"
                                    f"| synth | {ratio} | {dirty} |\n")
        (t / "evf_vs_teste.csv").write_text(f"quantity,evfray,teste,difference_pct\nD1mr,1000,1100,{pct}\n")
    assert compare_dirs(tmp_path / "a", tmp_path / "b") == []
    (tmp_path / "b" / "tables" / "evf_vs_teste.csv").write_text("quantity,evfray,teste,difference_pct\nD1mr,1000,2100,59.27\n")
    assert any("teste" in d for d in compare_dirs(tmp_path / "a", tmp_path / "b"))


def test_the_claims_evidence_beside_a_verdict_is_masked_with_it(tmp_path: Path) -> None:
    from analysis.results_equal import compare_dirs

    for side, tail in (("a", "2 rows outside the range, direction holds everywhere"),
                       ("b", "1 rows on the other side of 100%")):
        t = tmp_path / side / "tables"
        t.mkdir(parents=True)
        (t / "claims.csv").write_text(f"claim,verdict,evidence\n1,holds,\"VF-Ray time as % of EVF-Ray: 93% over 6 rows; {tail}\"\n")
    assert compare_dirs(tmp_path / "a", tmp_path / "b") == []


def test_the_scaling_fits_compare_their_layout_not_their_fitted_exponents(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for root, k in ((a, "0.926"), (b, "0.918")):
        (root / "tables").mkdir(parents=True)
        (root / "tables" / "scaling_fits.csv").write_text(
            f"algorithm,against,dataset,time,points,exponent,missing_reason\nevfray-fast,pixels,synth-delaunay,frame_cpu_s,3,{k},\n")
    assert compare_dirs(a, b) == []
    (b / "tables" / "scaling_fits.csv").write_text(
        "algorithm,against,dataset,time,points,exponent,missing_reason\nevfray,pixels,synth-delaunay,frame_cpu_s,3,0.9,\n")
    (diff,) = compare_dirs(a, b)
    assert "'algorithm'" in diff


def test_a_claim_whose_verdict_changes_between_runs_is_equal_with_or_without_its_rows_account(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    evidence = {a: "VF-Ray time as % of EVF-Ray: 91% over 4 rows; claimed 80%",
                b: "VF-Ray time as % of EVF-Ray: 71% over 4 rows; claimed 80%; 3 rows outside the range, direction holds everywhere"}
    for root in (a, b):
        (root / "tables").mkdir(parents=True)
        (root / "tables" / "claims.csv").write_text(f'claim,statement,verdict,evidence\n20,VF-Ray is faster,holds,"{evidence[root]}"\n')
        (root / "tables" / "claims.md").write_text(f"| 20 | VF-Ray is faster | holds | {evidence[root]} |\n")
    assert compare_dirs(a, b) == []
    (b / "tables" / "claims.csv").write_text('claim,statement,verdict,evidence\n20,VF-Ray is slower,holds,"x"\n')
    assert any("claims.csv" in d for d in compare_dirs(a, b))
