"""cpp/cmake/mesh_code_stamp.cmake: the stamp the mesh jobs depend on changes with the code that
writes meshes and only with it, and is not rewritten (its time stamp kept) when nothing changed."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "cpp" / "cmake" / "mesh_code_stamp.cmake"


def _stamp(src: Path, out: Path, flags: str = "-O3") -> str:
    subprocess.run(
        ["cmake", f"-DSOURCE_DIR={src}", f"-DOUTPUT={out}", f"-DFLAGS={flags}", "-DCOMPILER=GNU 12", "-P", str(SCRIPT)],
        check=True,
        capture_output=True,
    )
    return out.read_text()


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")
def test_the_stamp_follows_the_mesh_code_only(tmp_path: Path) -> None:
    src = tmp_path / "cpp"
    for d in ("src/mesh", "src/io", "src/core", "src/render/vf", "apps/tetcast"):
        (src / d).mkdir(parents=True)
    (src / "src/mesh/refine.cpp").write_text("int refine;\n")
    (src / "src/io/binary_mesh.cpp").write_text("int format;\n")
    (src / "src/io/image_io.cpp").write_text("int png;\n")
    (src / "src/core/build_info.cpp").write_text("int commit;\n")
    (src / "src/render/vf/evfray.cpp").write_text("int render;\n")
    (src / "apps/tetcast/cmd_mesh.cpp").write_text("int cmd;\n")
    out = tmp_path / "tetcast.mesh-code"
    first = _stamp(src, out)
    assert first.startswith("mesh code ") and "src/mesh/refine.cpp" in first and "apps/tetcast/cmd_mesh.cpp" in first
    assert "image_io" not in first and "build_info" not in first and "evfray" not in first

    # nothing changed: not rewritten
    os.utime(out, (1_000_000, 1_000_000))
    assert _stamp(src, out) == first and out.stat().st_mtime == 1_000_000
    # a renderer, an image writer or the commit: the meshes stand
    (src / "src/render/vf/evfray.cpp").write_text("int render2;\n")
    (src / "src/io/image_io.cpp").write_text("int png2;\n")
    (src / "src/core/build_info.cpp").write_text("int commit2;\n")
    assert _stamp(src, out) == first and out.stat().st_mtime == 1_000_000
    # the mesh code or the flags: a new stamp
    (src / "src/mesh/refine.cpp").write_text("int refine2;\n")
    second = _stamp(src, out)
    assert second.splitlines()[0] != first.splitlines()[0] and out.stat().st_mtime != 1_000_000
    assert _stamp(src, out, flags="-O2").splitlines()[1:3] != second.splitlines()[1:3]
