"""Running ``tetcast`` for the workflow: build a dataset's or a synthetic mesh, and describe a mesh
(``tetcast info --json`` plus provenance). Every output is written atomically and every command line
with its messages goes to the job's log."""

from __future__ import annotations

import json
import os
import shlex
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from analysis import atomic
from analysis.provenance import Provenance
from analysis.registry import COUNT_KEYS, Dataset, DatasetError


class ToolError(RuntimeError):
    """A tetcast command failed."""


class MeshCountMismatch(DatasetError):
    """A built mesh does not have the counts registered for its dataset."""


def run_logged(cmd: Sequence[str | os.PathLike[str]], log: str | os.PathLike[str], capture: bool = False) -> str:
    """Runs ``cmd``, appending the command line and its stderr (and its stdout unless ``capture``)
    to ``log``; returns the stdout when ``capture``. Raises ToolError with the log's tail on failure."""
    argv = [str(a) for a in cmd]
    log = Path(log)
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "a", encoding="utf-8") as f:
        f.write(f"$ {shlex.join(argv)}\n")
        f.flush()
        proc = subprocess.run(
            argv, stdout=subprocess.PIPE if capture else f, stderr=f, text=True, check=False
        )
        f.write(f"(exit status {proc.returncode})\n")
    if proc.returncode != 0:
        tail = "".join(log.read_text(encoding="utf-8", errors="replace").splitlines(True)[-15:])
        raise ToolError(f"command failed with exit status {proc.returncode}: {shlex.join(argv)}\n"
                        f"last lines of {log}:\n{tail}")
    return proc.stdout if capture else ""


def build_command(
    tetcast: str | os.PathLike[str],
    dataset: Dataset,
    data_dir: str | os.PathLike[str],
    output: str | os.PathLike[str],
    base_mesh: str | os.PathLike[str] | None = None,
) -> list[str]:
    """The tetcast command line that turns ``dataset``'s raw files (or, for ``refine``, the mesh of
    the dataset it refines, ``base_mesh``) into the mesh ``output``."""
    data_dir = Path(data_dir)
    b = dataset.build
    method = b["method"]
    if method == "plot3d":
        grid = data_dir / dataset.file(b["grid"]).path
        solution = data_dir / dataset.file(b["solution"]).path
        return [str(tetcast), "mesh", "plot3d", str(grid), str(solution), "--scalar", b["scalar"], "-o", str(output)]
    if method in ("convert", "import"):
        # convert: the formats the C++ reads; import: any that meshio reads, through the Python package
        cmd = [str(tetcast), "mesh", method, str(data_dir / dataset.file(b["input"]).path)]
        if b.get("scalar"):
            cmd += ["--scalar", b["scalar"]]
        return cmd + ["-o", str(output)]
    if method == "refine":
        if base_mesh is None:
            raise DatasetError(f"dataset {dataset.name}: refine needs the mesh of {b['from']}")
        return [str(tetcast), "mesh", "refine", str(base_mesh), "--levels", str(b["levels"]), "-o", str(output)]
    raise DatasetError(f"dataset {dataset.name}: unknown build method '{method}'")


def build_dataset_mesh(
    tetcast: str | os.PathLike[str],
    dataset: Dataset,
    data_dir: str | os.PathLike[str],
    output: str | os.PathLike[str],
    log: str | os.PathLike[str],
    base_mesh: str | os.PathLike[str] | None = None,
) -> None:
    with atomic.atomic_path(output) as tmp:
        run_logged(build_command(tetcast, dataset, data_dir, tmp, base_mesh), log)


def build_synthetic_mesh(
    tetcast: str | os.PathLike[str], name: str, output: str | os.PathLike[str], log: str | os.PathLike[str]
) -> None:
    with atomic.atomic_path(output) as tmp:
        run_logged([tetcast, "mesh", "synth", name, "-o", tmp], log)


def check_counts(label: str, info: Mapping[str, Any], expected: Mapping[str, int]) -> None:
    wrong = [f"{k} {info.get(k)} (expected {v})" for k, v in expected.items() if info.get(k) != v]
    if wrong:
        raise MeshCountMismatch(
            f"mesh {label} does not have its registered counts: {', '.join(wrong)}. Either the raw files "
            f"or tetcast's mesh building changed; the registry's counts are the verified ones."
        )


def describe_mesh(
    tetcast: str | os.PathLike[str],
    mesh: str | os.PathLike[str],
    output: str | os.PathLike[str],
    log: str | os.PathLike[str],
    label: str,
    provenance: Provenance,
    expected: Mapping[str, int] | None = None,
) -> dict[str, Any]:
    """Writes ``tetcast info MESH --json`` with two keys added: ``mesh`` (the label) and
    ``provenance``. With ``expected``, the counts must equal it (MeshCountMismatch otherwise)."""
    info = json.loads(run_logged([tetcast, "info", mesh, "--json"], log, capture=True))
    missing = [k for k in COUNT_KEYS if k not in info]
    if missing:
        raise ToolError(f"tetcast info {mesh} --json has no {', '.join(missing)}")
    if expected is not None:
        check_counts(label, info, expected)
    info["mesh"] = label
    info["provenance"] = provenance.as_dict()
    atomic.write_text(output, json.dumps(info, indent=2, sort_keys=True) + "\n")
    return info
