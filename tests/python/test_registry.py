from __future__ import annotations

import hashlib
import os
import subprocess
from pathlib import Path

import pytest

from analysis import registry as reg

SHARED_DATA = Path(os.environ.get("TETCAST_DATA_DIR") or Path(__file__).resolve().parents[3] / "shared" / "datasets")


def test_good_files_verify_and_record_the_dataset_checksum(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    record = reg.verify_dataset(r["good"], tiny["data"])
    assert [f["verified"] for f in record["files"]] == ["sha256", "sha256"]
    # The dataset checksum is the sha256 of the `sha256sum` listing, in registry order.
    listing = subprocess.run(
        ["sha256sum", "good/g.x", "good/g.q"], cwd=tiny["data"], capture_output=True, check=True
    ).stdout
    assert record["dataset_sha256"] == hashlib.sha256(listing).hexdigest()


def test_mismatching_file_is_an_error_naming_file_expected_actual_and_source(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    bad = tiny["data"] / "good" / "g.q"
    content = bytearray(bad.read_bytes())
    content[0] ^= 1  # same size, different bytes
    bad.write_bytes(bytes(content))
    with pytest.raises(reg.ChecksumMismatch) as e:
        reg.verify_dataset(r["good"], tiny["data"])
    msg = str(e.value)
    assert str(bad) in msg
    assert r["good"].file("solution").sha256 in msg
    assert hashlib.sha256(bytes(content)).hexdigest() in msg
    assert "the test fixture" in msg


def test_wrong_size_is_an_error(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    (tiny["data"] / "nosum" / "n.vtk").write_bytes(b"longer mesh")
    with pytest.raises(reg.ChecksumMismatch, match="size mismatch"):
        reg.verify_dataset(r["nosum"], tiny["data"])


def test_file_without_reference_checksum_is_checked_by_size(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    record = reg.verify_dataset(r["nosum"], tiny["data"])
    assert record["files"][0]["verified"].startswith("size only")
    assert record["files"][0]["sha256"] == hashlib.sha256(b"mesh").hexdigest()


def test_absent_file_non_strict_skips_with_a_notice(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    plan = reg.plan_datasets(r, ["good", "absent", "nosum"], tiny["data"], strict=False)
    assert plan.available == ["good", "nosum"]
    notice = plan.skipped["absent"]
    assert "absent/a.vtk" in notice
    assert "ab" * 32 in notice
    assert "https://example.invalid/a.vtk" in notice
    assert "never obtained" in notice


def test_the_reason_the_results_print_names_the_dataset_not_the_data_directory(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    plan = reg.plan_datasets(r, ["good", "absent"], tiny["data"], strict=False)
    reason = plan.reasons["absent"]
    assert reason.startswith("absent") and reason.endswith("raw files not in the data directory")
    assert str(tiny["data"]) not in reason and "good" not in plan.reasons


def test_absent_file_strict_is_an_error(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    with pytest.raises(reg.MissingRawFile, match=r"absent/a\.vtk.*strict"):
        reg.plan_datasets(r, ["good", "absent"], tiny["data"], strict=True)


def test_verifying_an_absent_file_is_an_error(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    with pytest.raises(reg.MissingRawFile, match="absent/a.vtk"):
        reg.verify_dataset(r["absent"], tiny["data"])


def test_unknown_dataset_names_the_known_ones(tiny: dict[str, Path]) -> None:
    r = reg.load_registry(tiny["registry"])
    with pytest.raises(reg.DatasetError, match="unknown dataset 'nope'.*good, absent, nosum"):
        r["nope"]


def test_malformed_registry_is_rejected(tiny: dict[str, Path]) -> None:
    text = tiny["registry"].read_text().replace("bytes: 4,", "bytes: -4,")
    tiny["registry"].write_text(text)
    with pytest.raises(reg.DatasetError, match="invalid registry"):
        reg.load_registry(tiny["registry"])


# --- the real registry -----------------------------------------------------------------------------


def test_project_registry_lists_the_six_datasets_and_the_scaling_refinements(repo: Path) -> None:
    r = reg.load_registry(repo / "configs" / "datasets.yaml")
    assert r.names() == ["blunt", "post", "spx", "spx2", "comb", "delta", "spx1", "spx3", "spx4", "blunt1", "blunt2"]
    assert r["spx2"].build == {"method": "refine", "from": "spx", "levels": 2}
    for name, base, levels in (("spx1", "spx", 1), ("spx3", "spx", 3), ("spx4", "spx", 4), ("blunt1", "blunt", 1),
                               ("blunt2", "blunt", 2)):
        assert r[name].build == {"method": "refine", "from": base, "levels": levels}
        assert r[name].thesis_table_7_1 is None and r[name].files == r[base].files
        # 1:8 per level
        assert r[name].expected["tets"] == r[base].expected["tets"] * 8**levels
    assert r["spx2"].thesis_table_7_1 == "SPX" and r["spx"].thesis_table_7_1 is None
    assert r["post"].build["scalar"] == "velocity_magnitude"
    assert all(f.sha256 is None for f in r["delta"].files)
    assert [f.bytes for f in r["delta"].files] == [2540172, 4233628]
    assert all(f.sha256 for name in ("blunt", "post", "spx", "comb") for f in r[name].files)


@pytest.mark.skipif(not SHARED_DATA.is_dir(), reason=f"no shared datasets at {SHARED_DATA}")
def test_project_registry_matches_the_shared_datasets(repo: Path) -> None:
    r = reg.load_registry(repo / "configs" / "datasets.yaml")
    plan = reg.plan_datasets(r, r.names(), SHARED_DATA, strict=False)
    assert plan.available == ["blunt", "post", "spx", "spx2", "comb", "spx1", "spx3", "spx4", "blunt1", "blunt2"]
    assert list(plan.skipped) == ["delta"]
    for name in plan.available:
        reg.verify_dataset(r[name], SHARED_DATA)
