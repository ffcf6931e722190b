"""Writing outputs atomically: to a temporary file beside the target, renamed over it when complete.

An interrupted run then leaves either the old file or no file, never a truncated one, and Snakemake
(which reruns jobs whose outputs are missing) resumes cleanly.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
from collections.abc import Iterator
from pathlib import Path


def temporary_sibling(path: Path) -> Path:
    """A fresh temporary name in the same directory that keeps the extension (tetcast picks the mesh
    format from it): ``results/meshes/blunt.tcm`` -> ``results/meshes/.blunt.partial-1f2e3d4c.tcm``."""
    return path.with_name(f".{path.stem}.partial-{secrets.token_hex(4)}{path.suffix}")


def stale_temporaries(path: Path) -> list[Path]:
    """Temporaries of ``path`` that a killed job left behind: ``temporary_sibling`` names, and the
    files a tool derived from one (``.<stem>.partial-<hex><suffix>.out``, Callgrind's ``.out.1``).
    No other target's temporaries match: the name must continue with ``.partial-`` right after the stem."""
    pattern = re.compile(rf"^\.{re.escape(path.stem)}\.partial-[0-9a-f]{{8}}{re.escape(path.suffix)}(\..*)?$")
    if not path.parent.is_dir():
        return []
    return sorted(p for p in path.parent.iterdir() if pattern.match(p.name))


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yields a temporary path to write; renames it to ``path`` if the block succeeds, removes it
    if the block raises or leaves no file. Temporaries of the same target left by a job that was
    killed (SIGKILL runs no cleanup) are removed first, so a rerun leaves none behind."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    for stale in stale_temporaries(target):
        stale.unlink(missing_ok=True)
    tmp = temporary_sibling(target)
    try:
        yield tmp
        if not tmp.exists():
            raise FileNotFoundError(f"{tmp} was not written, so {target} cannot be made")
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Writes ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
