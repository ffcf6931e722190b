"""What produced a result: git commit and dirty flag, config name, dataset checksum, compiler, CPU,
date. Every result row carries these (see ``FIELDS``); a value that cannot be found is the string
``unknown: <reason>`` (or ``n/a: <reason>`` where the field does not apply), never an empty or
made-up one."""

from __future__ import annotations

import datetime as _dt
import os
import re
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

FIELDS = ("git_commit", "git_dirty", "config", "dataset_sha256", "compiler", "cpu", "date")


@dataclass(frozen=True)
class Provenance:
    git_commit: str
    git_dirty: str  # "true", "false" or "unknown: ..."
    config: str
    dataset_sha256: str
    compiler: str
    cpu: str
    date: str

    def as_dict(self) -> dict[str, str]:
        return asdict(self)


def unknown(reason: str) -> str:
    return f"unknown: {reason}"


def not_applicable(reason: str) -> str:
    return f"n/a: {reason}"


def git_state(repo: str | os.PathLike[str]) -> tuple[str, str]:
    """(commit, dirty) of the checkout at ``repo``. Dirty means tracked files differ from the commit
    (results/ and other ignored or untracked files do not count)."""
    try:
        commit = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True, text=True, check=True
        ).stdout.strip()
        status = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    except FileNotFoundError:
        return unknown("git is not installed"), unknown("git is not installed")
    except subprocess.CalledProcessError as e:
        reason = f"not a git checkout ({(e.stderr or '').strip().splitlines()[-1:] or ['git failed']})"
        return unknown(reason), unknown(reason)
    return commit, "true" if status.strip() else "false"


def _cmake_cache(build_dir: Path) -> dict[str, str]:
    values: dict[str, str] = {}
    with open(build_dir / "CMakeCache.txt", encoding="utf-8", errors="replace") as f:
        for line in f:
            m = re.match(r"^([A-Za-z_][A-Za-z0-9_]*):[A-Z]+=(.*)$", line.rstrip("\n"))
            if m:
                values[m.group(1)] = m.group(2)
    return values


def compiler_of_build(build_dir: str | os.PathLike[str]) -> str:
    """"GNU 12.2.0 (/usr/bin/c++), Release, x86-64-v3" from a CMake build directory: the compiler's id
    and version from CMakeFiles/<cmake version>/CMakeCXXCompiler.cmake, its path, the build type and
    the ISA level (when the cache records one) from CMakeCache.txt."""
    build_dir = Path(build_dir)
    try:
        cache = _cmake_cache(build_dir)
    except OSError:
        return unknown(f"no CMakeCache.txt in {build_dir}")
    compiler_id = version = None
    for f in sorted(build_dir.glob("CMakeFiles/*/CMakeCXXCompiler.cmake")):
        text = f.read_text(encoding="utf-8", errors="replace")
        mid = re.search(r'set\(CMAKE_CXX_COMPILER_ID "([^"]*)"\)', text)
        mver = re.search(r'set\(CMAKE_CXX_COMPILER_VERSION "([^"]*)"\)', text)
        compiler_id = mid.group(1) if mid else compiler_id
        version = mver.group(1) if mver else version
    path = cache.get("CMAKE_CXX_COMPILER", "")
    build_type = cache.get("CMAKE_BUILD_TYPE") or "no build type"
    if cache.get("TETCAST_ISA_LEVEL"):  # cpp/cmake/isa_level.cmake: it moves timings and counts
        build_type += f", {cache['TETCAST_ISA_LEVEL']}"
    if not compiler_id:
        if not path:
            return unknown(f"{build_dir}/CMakeCache.txt names no C++ compiler")
        return f"{path}, {build_type}"
    return f"{compiler_id} {version or '(version unknown)'} ({path}), {build_type}"


def build_dir_of(tetcast: str | os.PathLike[str]) -> Path:
    """The CMake build directory of a tetcast binary at <build>/bin/tetcast."""
    return Path(tetcast).resolve().parent.parent


def cpu_model(cpuinfo: str | os.PathLike[str] = "/proc/cpuinfo") -> str:
    try:
        with open(cpuinfo, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError as e:
        return unknown(f"cannot read {cpuinfo}: {e.strerror}")
    return unknown(f"no 'model name' in {cpuinfo}")


def now_utc() -> str:
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def collect(
    repo: str | os.PathLike[str],
    config: str,
    tetcast: str | os.PathLike[str],
    dataset_sha256: str,
) -> Provenance:
    """``dataset_sha256``: the dataset's checksum (``registry.dataset_digest``), or a reason string
    such as ``not_applicable("synthetic mesh")``."""
    commit, dirty = git_state(repo)
    return Provenance(
        git_commit=commit,
        git_dirty=dirty,
        config=config,
        dataset_sha256=dataset_sha256,
        compiler=compiler_of_build(build_dir_of(tetcast)),
        cpu=cpu_model(),
        date=now_utc(),
    )
