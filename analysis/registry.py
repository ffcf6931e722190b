"""The dataset registry (configs/datasets.yaml) and the checks on raw files.

Two kinds of trouble with a raw file are told apart:

- it is absent: in non-strict mode the dataset is skipped with a notice naming the file, its expected
  checksum and where to get it (``MissingRawFile`` in strict mode);
- it is present but has the wrong size or checksum: always an error (``ChecksumMismatch``), because a
  result built from it would be silently wrong.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jsonschema
import yaml

SCHEMA = Path(__file__).resolve().parent.parent / "configs" / "schema" / "datasets.schema.yaml"
COUNT_KEYS = ("vertices", "faces", "tets", "boundary_faces")


class DatasetError(Exception):
    """A problem with a dataset's raw files or its registry entry."""


class MissingRawFile(DatasetError):
    """A raw file is not in the data directory."""


class ChecksumMismatch(DatasetError):
    """A raw file is present but its size or sha256 is not the registered one."""


@dataclass(frozen=True)
class RawFile:
    role: str
    path: str  # relative to the data directory
    bytes: int
    sha256: str | None  # None: no reference copy known, only the size is checked


@dataclass(frozen=True)
class Dataset:
    name: str
    thesis_name: str | None
    thesis_table_7_1: str | None
    description: str
    files: tuple[RawFile, ...]
    build: Mapping[str, Any]
    expected: Mapping[str, int]
    get: tuple[str, ...]
    status: str | None = None

    def file(self, role: str) -> RawFile:
        for f in self.files:
            if f.role == role:
                return f
        raise DatasetError(f"dataset {self.name}: no raw file with role '{role}' in the registry")

    def where_to_get(self) -> str:
        return "; ".join(self.get)


@dataclass(frozen=True)
class Registry:
    path: Path
    datasets: Mapping[str, Dataset] = field(default_factory=dict)

    def __getitem__(self, name: str) -> Dataset:
        try:
            return self.datasets[name]
        except KeyError:
            known = ", ".join(self.datasets)
            raise DatasetError(f"unknown dataset '{name}' (the registry {self.path} has: {known})") from None

    def __contains__(self, name: object) -> bool:
        return name in self.datasets

    def names(self) -> list[str]:
        return list(self.datasets)


def load_registry(path: str | os.PathLike[str]) -> Registry:
    """Reads and validates the registry; raises DatasetError on a malformed one."""
    path = Path(path)
    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    with open(SCHEMA, encoding="utf-8") as f:
        schema = yaml.safe_load(f)
    try:
        jsonschema.validate(data, schema)
    except jsonschema.ValidationError as e:
        where = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        raise DatasetError(f"{path}: invalid registry at {where}: {e.message}") from None
    datasets: dict[str, Dataset] = {}
    for name, entry in data["datasets"].items():
        datasets[name] = Dataset(
            name=name,
            thesis_name=entry["thesis_name"],
            thesis_table_7_1=entry["thesis_table_7_1"],
            description=" ".join(entry["description"].split()),
            files=tuple(RawFile(**f) for f in entry["files"]),
            build=dict(entry["build"]),
            expected=dict(entry["expected"]),
            get=tuple(entry["get"]),
            status=" ".join(entry["status"].split()) if entry.get("status") else None,
        )
    registry = Registry(path=path, datasets=datasets)
    for d in datasets.values():
        _check_entry(registry, d)
    return registry


def _check_entry(registry: Registry, d: Dataset) -> None:
    method = d.build["method"]
    roles = [f.role for f in d.files]
    if len(set(roles)) != len(roles):
        raise DatasetError(f"{registry.path}: dataset {d.name} has two raw files with one role")
    if method == "plot3d":
        d.file(d.build["grid"])
        d.file(d.build["solution"])
    elif method in ("convert", "import"):
        d.file(d.build["input"])
    elif method == "refine":
        base = d.build["from"]
        if base not in registry or base == d.name:
            raise DatasetError(f"{registry.path}: dataset {d.name} refines unknown dataset '{base}'")
        if registry[base].files != d.files:
            raise DatasetError(
                f"{registry.path}: dataset {d.name} must list the same raw files as {base}, which it refines"
            )


# --- checksums ------------------------------------------------------------------------------------


def sha256_file(path: str | os.PathLike[str]) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def dataset_digest(files: Iterable[tuple[str, str]]) -> str:
    """sha256 of the ``sha256sum`` listing (``<sha256>  <path>\\n`` lines) of (path, sha256) pairs."""
    listing = "".join(f"{sha}  {path}\n" for path, sha in files)
    return hashlib.sha256(listing.encode()).hexdigest()


def missing_files(dataset: Dataset, data_dir: str | os.PathLike[str]) -> list[RawFile]:
    return [f for f in dataset.files if not (Path(data_dir) / f.path).is_file()]


def missing_notice(dataset: Dataset, data_dir: str | os.PathLike[str], missing: Sequence[RawFile]) -> str:
    """One paragraph for a user: which file is absent, what it should be, where to get it."""
    parts = []
    for f in missing:
        sha = f"sha256 {f.sha256}" if f.sha256 else "sha256 unknown (no reference copy was ever seen)"
        parts.append(f"{f.path} ({f.bytes:,} bytes, {sha})")
    text = (
        f"dataset {dataset.name}: raw file{'s' if len(parts) > 1 else ''} not found in the data directory "
        f"{Path(data_dir)}: {'; '.join(parts)}. Get {'them' if len(parts) > 1 else 'it'} from: "
        f"{dataset.where_to_get()}."
    )
    if dataset.status:
        text += f" Note: {dataset.status}."
    return text


def missing_reason(dataset: Dataset) -> str:
    """Why a dataset is missing, as a table or figure of the paper says it: its name and that its raw
    files are not there. The notice with the data directory's path and where to get the files is for
    the user running the workflow (its log), not for a reader of the results."""
    name = f"{dataset.name} ({dataset.thesis_name})" if dataset.thesis_name else dataset.name
    return f"{name}: raw files not in the data directory"


@dataclass(frozen=True)
class Plan:
    """Which of the requested datasets can be built, and why the others are skipped."""

    available: list[str]
    skipped: dict[str, str]  # dataset -> the notice for the user (files, data directory, where to get them)
    reasons: dict[str, str] = field(default_factory=dict)  # dataset -> the reason the results print


def plan_datasets(
    registry: Registry, names: Sequence[str], data_dir: str | os.PathLike[str], strict: bool
) -> Plan:
    """Splits the requested datasets by whether their raw files are present.

    Only presence is checked here (cheap, at workflow start); sizes and checksums are checked by
    ``verify_dataset`` before anything is built. Raises MissingRawFile in strict mode."""
    available: list[str] = []
    skipped: dict[str, str] = {}
    reasons: dict[str, str] = {}
    for name in names:
        d = registry[name]
        missing = missing_files(d, data_dir)
        if not missing:
            available.append(name)
            continue
        notice = missing_notice(d, data_dir, missing)
        if strict:
            raise MissingRawFile(notice + " (strict mode: a missing dataset is an error)")
        skipped[name] = notice
        reasons[name] = missing_reason(d)
    return Plan(available=available, skipped=skipped, reasons=reasons)


def verify_dataset(dataset: Dataset, data_dir: str | os.PathLike[str]) -> dict[str, Any]:
    """Checks every raw file's size and sha256; returns a record of what was found.

    Raises MissingRawFile for an absent file and ChecksumMismatch for a wrong size or checksum."""
    data_dir = Path(data_dir)
    missing = missing_files(dataset, data_dir)
    if missing:
        raise MissingRawFile(missing_notice(dataset, data_dir, missing))
    records = []
    for f in dataset.files:
        path = data_dir / f.path
        size = path.stat().st_size
        actual = sha256_file(path)
        if f.sha256 is not None and actual != f.sha256:
            raise ChecksumMismatch(
                f"dataset {dataset.name}: checksum mismatch for {path}: expected sha256 {f.sha256}, "
                f"actual {actual} ({size:,} bytes, expected {f.bytes:,}). The file is damaged or a different "
                f"version; get a good copy from: {dataset.where_to_get()}."
            )
        if size != f.bytes:
            raise ChecksumMismatch(
                f"dataset {dataset.name}: size mismatch for {path}: expected {f.bytes:,} bytes, actual "
                f"{size:,} (sha256 {actual}). Get a good copy from: {dataset.where_to_get()}."
            )
        records.append(
            {
                "role": f.role,
                "path": f.path,
                "bytes": size,
                "sha256": actual,
                "verified": "sha256" if f.sha256 is not None else "size only (no reference sha256)",
            }
        )
    return {
        "dataset": dataset.name,
        "data_dir": str(data_dir),
        "files": records,
        "dataset_sha256": dataset_digest((r["path"], r["sha256"]) for r in records),
    }
