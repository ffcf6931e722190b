from __future__ import annotations

import subprocess
from pathlib import Path

from analysis import provenance


def test_compiler_from_a_cmake_build_dir(tmp_path: Path) -> None:
    (tmp_path / "CMakeFiles" / "3.25.1").mkdir(parents=True)
    (tmp_path / "CMakeCache.txt").write_text(
        "# comment\nCMAKE_CXX_COMPILER:FILEPATH=/usr/bin/c++\nCMAKE_BUILD_TYPE:STRING=Release\n"
    )
    (tmp_path / "CMakeFiles" / "3.25.1" / "CMakeCXXCompiler.cmake").write_text(
        'set(CMAKE_CXX_COMPILER "/usr/bin/c++")\nset(CMAKE_CXX_COMPILER_ID "GNU")\n'
        'set(CMAKE_CXX_COMPILER_VERSION "12.2.0")\n'
    )
    assert provenance.compiler_of_build(tmp_path) == "GNU 12.2.0 (/usr/bin/c++), Release"
    assert provenance.build_dir_of(tmp_path / "bin" / "tetcast") == tmp_path.resolve()
    with (tmp_path / "CMakeCache.txt").open("a") as f:  # cpp/cmake/isa_level.cmake's record
        f.write("TETCAST_ISA_LEVEL:INTERNAL=x86-64-v3\n")
    assert provenance.compiler_of_build(tmp_path) == "GNU 12.2.0 (/usr/bin/c++), Release, x86-64-v3"


def test_missing_build_dir_is_unknown_with_reason(tmp_path: Path) -> None:
    assert provenance.compiler_of_build(tmp_path / "nope").startswith("unknown: no CMakeCache.txt")


def test_git_state_of_a_repo_and_of_a_plain_dir(tmp_path: Path) -> None:
    repo = tmp_path / "r"
    repo.mkdir()
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    (repo / "f").write_text("1")
    subprocess.run([*git, "add", "f"], check=True)
    subprocess.run([*git, "commit", "-qm", "c"], check=True)
    commit, dirty = provenance.git_state(repo)
    assert len(commit) == 40 and dirty == "false"
    (repo / "f").write_text("2")
    assert provenance.git_state(repo)[1] == "true"
    commit, dirty = provenance.git_state(tmp_path / "plain")
    assert commit.startswith("unknown: ") and dirty.startswith("unknown: ")


def test_cpu_model_reads_cpuinfo(tmp_path: Path) -> None:
    f = tmp_path / "cpuinfo"
    f.write_text("processor\t: 0\nmodel name\t: Some CPU @ 2.0GHz\n")
    assert provenance.cpu_model(f) == "Some CPU @ 2.0GHz"
    assert provenance.cpu_model(tmp_path / "none").startswith("unknown: ")


def test_collect_has_every_field(repo: Path) -> None:
    p = provenance.collect(repo, "cfg", repo / "build" / "bin" / "tetcast", "abc")
    d = p.as_dict()
    assert tuple(d) == provenance.FIELDS
    assert d["config"] == "cfg" and d["dataset_sha256"] == "abc"
    assert all(isinstance(v, str) and v for v in d.values())
