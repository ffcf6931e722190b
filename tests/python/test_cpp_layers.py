"""The folders of cpp/src are layers: a folder includes only folders below it. Checked on the
include lines, so that a header of a lower layer that starts to include an upper one (as
measure/metrics.h once included the renderers' frame statistics, and scene/scene.h the
integrators) fails here rather than in a review."""

from __future__ import annotations

import re
from collections import defaultdict
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "cpp" / "src"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/', re.MULTILINE)


def folder_includes() -> dict[str, set[str]]:
    """For each top folder of cpp/src, the other top folders its files include."""
    deps: dict[str, set[str]] = defaultdict(set)
    for path in SRC.rglob("*"):
        if path.suffix not in (".h", ".cpp"):
            continue
        folder = path.relative_to(SRC).parts[0]
        for included in INCLUDE.findall(path.read_text()):
            if included != folder and (SRC / included).is_dir():
                deps[folder].add(included)
    return deps


def test_folders_include_each_other_without_cycles():
    deps = folder_includes()
    done: set[str] = set()

    def visit(folder: str, path: list[str]) -> None:
        assert folder not in path, "include cycle between folders: " + " -> ".join(path + [folder])
        if folder in done:
            return
        for d in sorted(deps.get(folder, ())):
            visit(d, path + [folder])
        done.add(folder)

    for folder in sorted(deps):
        visit(folder, [])


def test_scene_and_measure_are_below_the_integrators_and_renderers():
    deps = folder_includes()
    for lower in ("scene", "measure"):
        assert not deps[lower] & {"integrate", "render"}, f"{lower}/ includes {sorted(deps[lower])}"


def test_io_is_below_the_renderers():
    # io/ reads meshes and writes images for every layer above it; the image buffer it writes
    # (core/image.h) is below both, so a reader or writer never needs the renderers.
    deps = folder_includes()
    assert "render" not in deps["io"], f"io/ includes {sorted(deps['io'])}"
