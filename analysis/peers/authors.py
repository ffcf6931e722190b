"""The peer ``authors``: the public CPU EVF-Ray of Maximo and Ribeiro (the program ``vfRayCPU``),
built from a source the user provides and run on tetcast's own meshes.

Its source is GPL-3 and is never part of tetcast. Where it comes from (``source_from``): the config
key ``peers.authors.source``, else the environment variable ``PEERS_AUTHORS_SOURCE``, each a
checkout or a bare git mirror at ``PINNED_COMMIT``; else, where the network allows, a clone of the
public repository into an ignored folder. Anything else makes the peer unavailable, with the
reason, and the stage marks its rows instead of failing (unless ``strict``).

How it is built (``build``): the pinned commit's files are exported into a build folder, three
edits (``EDITS``) are applied, and the authors' own makefile builds it with their own flags
(``-O3 -ffast-math``, no ``-march``), one build per image size because the resolution is a
compile-time constant. The edits:

1. the resolution macros are made overridable, so that ``-DWIDTH_RES=N -DHEIGHT_RES=N`` set them;
2. the face-cache index is clamped to the cache: the centroid depth of a face at the top of the
   mesh gives index ``MAXBUFFER``, one past the 512-slot stack array, and an optimised build then
   lights two pixels of blunt that no ray reaches;
3. an optional step cap per ray (``TETCAST_PEER_STEP_CAP``), off in timed builds: one ray of spx2
   at 2048 x 2048 loops forever around four tets that share an edge.

Each edit names a line of the pinned source that must occur exactly once; if it does not, the
patch does not apply and the peer is unavailable with the file and the line named.

How it is run (``run``): ``vfRayCPU NAME`` in a run folder beside ``tet_offs/``, where it reads
``../tet_offs/NAME.off`` and the files it would otherwise precompute with an O(V x T) loop, which
tetcast writes for it (analysis/peers/authors_inputs.py). It prints "Processing time: N (ms)"
(``clock()``, process CPU time) for each of its seven phases and writes ``NAME_cpu_img.ppm``.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analysis.peers import source
from analysis.peers.process import run_measured
from analysis.peers.source import Edit, PeerSourceError, PeerUnavailable  # noqa: F401  (the peers' errors)

PINNED_COMMIT = "3c2821023fda4c6189a09f2648fcb962c110e7ec"
PUBLIC_REPOSITORY = "https://github.com/idvr/vfray"
SOURCE_ENV = "PEERS_AUTHORS_SOURCE"
PROGRAM = "vfRayCPU"
MAKEFILE = "MakefileCPU"
PHASES = 7  # "Processing time" lines the program prints; the last is the ray-cast kernel


class PeerRunFailed(RuntimeError):
    """One run of the peer crashed, hung past its time limit or wrote no image."""


EDITS = (
    Edit("main.cc", "#define HEIGHT_RES  512",
         "#ifndef HEIGHT_RES\n#define HEIGHT_RES 512\n#endif",
         "image height settable with -DHEIGHT_RES=N"),
    Edit("main.cc", "#define WIDTH_RES   512",
         "#ifndef WIDTH_RES\n#define WIDTH_RES 512\n#endif",
         "image width settable with -DWIDTH_RES=N"),
    Edit("vfRayKernelCPU.cc", "bufId = (uint) ( (centroidZ - minZ) / stepZ );",
         "bufId = (uint) ( (centroidZ - minZ) / stepZ );\n"
         "if (bufId >= MAXBUFFER) bufId = MAXBUFFER - 1; /* tetcast: the top depth indexes one past the cache */",
         "face-cache index clamped to its 512 slots"),
    Edit("vfRayKernelCPU.cc", "while (1) {",
         "#ifdef TETCAST_PEER_STEP_CAP\nunsigned tetcastPeerSteps = 0;\n#endif\nwhile (1) {\n"
         "#ifdef TETCAST_PEER_STEP_CAP\nif (++tetcastPeerSteps > TETCAST_PEER_STEP_CAP) break;\n#endif",
         "optional step cap per ray (a ray of spx2 at 2048 loops forever)"),
)


def edits_digest() -> str:
    """Identifies the edits, so that a build made with other edits is rebuilt."""
    return source.edits_digest(EDITS)


# --- where the source comes from ------------------------------------------------------------------

SOURCE = source.PinnedSource(what="authors' source", commit=PINNED_COMMIT, env=SOURCE_ENV,
                             config_key="peers.authors.source", repository=PUBLIC_REPOSITORY)


def source_from(configured: str | None, environ: Mapping[str, str] = os.environ) -> str | None:
    """The configured source wins over the environment variable; None when neither is set."""
    return SOURCE.from_settings(configured, environ)


def check_source(src: str | os.PathLike[str]) -> Path:
    """The source folder if it is at the pinned commit; PeerSourceError naming what is wrong otherwise."""
    return SOURCE.check(src)


def clone_public(dest: str | os.PathLike[str], timeout_s: float = 300) -> Path:
    """Clones the public repository into ``dest`` (an ignored folder) and checks out the pinned
    commit; PeerUnavailable if that is not possible here (no network)."""
    dest = Path(dest)
    if (dest / ".git").exists():
        return dest
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(dest.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        proc = subprocess.run(["git", "clone", "--quiet", PUBLIC_REPOSITORY, str(tmp)], capture_output=True,
                              text=True, timeout=timeout_s)
        if proc.returncode == 0:
            proc = subprocess.run(["git", "-C", str(tmp), "checkout", "--quiet", PINNED_COMMIT],
                                  capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        shutil.rmtree(tmp, ignore_errors=True)
        raise PeerUnavailable(f"cloning {PUBLIC_REPOSITORY} timed out after {timeout_s:.0f} s; set "
                              f"{SOURCE_ENV} to a local checkout or mirror") from None
    if proc.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        raise PeerUnavailable(f"no authors' source given and cloning {PUBLIC_REPOSITORY} failed "
                              f"({(proc.stderr.strip().splitlines() or ['no message'])[-1]}); set "
                              f"{SOURCE_ENV} to a checkout or mirror at {PINNED_COMMIT}")
    os.replace(tmp, dest)
    return dest


# --- building ---------------------------------------------------------------------------------------

def export_source(src: Path, dest: Path) -> None:
    SOURCE.export(src, dest)


def apply_edits(src_dir: str | os.PathLike[str]) -> None:
    """Applies ``EDITS`` in place (source.apply_edits)."""
    source.apply_edits(src_dir, EDITS)


def build(src: Path, build_root: str | os.PathLike[str], size: int, log: str | os.PathLike[str],
          step_cap: int = 0, jobs: int = 2) -> Path:
    """The program for ``size`` x ``size`` images, built once into ``build_root/<commit>-<edits>-<size>[-capN]``
    (a folder that already holds a finished build is reused); PeerUnavailable if it does not build."""
    tag = f"{PINNED_COMMIT[:12]}-{edits_digest()}-{size}" + (f"-cap{step_cap}" if step_cap else "")
    folder = Path(build_root) / tag
    binary = folder / PROGRAM
    if binary.exists():
        return binary
    tmp = folder.with_name(folder.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    export_source(src, tmp)
    apply_edits(tmp)
    defines = f"-DWIDTH_RES={size} -DHEIGHT_RES={size}" + (f" -DTETCAST_PEER_STEP_CAP={step_cap}" if step_cap else "")
    # INCLUDES is part of the makefile's FLAGS: the defines ride on it, the authors' flags stay.
    cmd = ["make", "-f", MAKEFILE, f"-j{jobs}", f"INCLUDES={defines}", PROGRAM]
    with open(log, "a", encoding="utf-8") as f:
        f.write(f"$ (cd {tmp} && {' '.join(cmd)})\n")
        f.flush()
        proc = subprocess.run(cmd, cwd=tmp, stdout=f, stderr=subprocess.STDOUT)
    if proc.returncode != 0 or not (tmp / PROGRAM).exists():
        raise PeerUnavailable(f"the authors' code did not build (make exited {proc.returncode}); see {log}")
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(tmp, folder)
    return binary


# --- running ----------------------------------------------------------------------------------------

PROCESSING_TIME = re.compile(r"Processing time:\s*(\d+)\s*\(ms\)")


@dataclass(frozen=True)
class AuthorsRun:
    phases_ms: tuple[int, ...]  # the seven printed phases, process CPU milliseconds
    wall_s: float  # the whole process
    cpu_s: float  # the whole process (user + system)
    peak_rss_bytes: int
    image: np.ndarray  # H x W x 3 uint8, row 0 first in the file
    visible_faces: int | None

    @property
    def frame_cpu_s(self) -> float:
        """The frame: the seven phases (finding, reducing and projecting the visible faces, the ray
        cast), as tetcast's frame holds all of its per-frame work."""
        return sum(self.phases_ms) / 1000.0

    @property
    def raycast_cpu_s(self) -> float:
        return self.phases_ms[-1] / 1000.0


def parse_phases(stdout: str) -> tuple[int, ...]:
    phases = tuple(int(m) for m in PROCESSING_TIME.findall(stdout))
    if len(phases) != PHASES:
        raise PeerRunFailed(f"expected {PHASES} 'Processing time' lines from {PROGRAM}, found {len(phases)}")
    return phases


def read_ppm(path: str | os.PathLike[str]) -> np.ndarray:
    """A binary P6 PPM with maxval 255 as an H x W x 3 uint8 array; PeerRunFailed naming the file
    when it is not one or is truncated."""
    data = Path(path).read_bytes()
    tokens: list[bytes] = []
    pos = 0
    while len(tokens) < 4:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while pos < len(data) and data[pos:pos + 1] != b"\n":
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        if start == pos:
            raise PeerRunFailed(f"{path}: truncated PPM header")
        tokens.append(data[start:pos])
    pos += 1  # the single whitespace byte after maxval
    if tokens[0] != b"P6":
        raise PeerRunFailed(f"{path}: not a binary PPM (magic {tokens[0]!r})")
    try:
        w, h, maxval = (int(t) for t in tokens[1:])
    except ValueError:
        raise PeerRunFailed(f"{path}: PPM header has a non-integer size") from None
    if maxval != 255 or w <= 0 or h <= 0:
        raise PeerRunFailed(f"{path}: PPM of {w} x {h} with maxval {maxval}, expected 8-bit")
    pixels = np.frombuffer(data, dtype=np.uint8, count=min(len(data) - pos, w * h * 3), offset=pos)
    if pixels.size != w * h * 3:
        raise PeerRunFailed(f"{path}: PPM truncated ({pixels.size} of {w * h * 3} bytes)")
    return pixels.reshape(h, w, 3).copy()


def run_folder(inputs_dir: str | os.PathLike[str], work_dir: str | os.PathLike[str]) -> Path:
    """``work_dir`` made anew with ``run/`` to run in and ``tet_offs/`` beside it pointing at the
    inputs: the program reads ../tet_offs/NAME.* relative to where it runs."""
    work = Path(work_dir)
    shutil.rmtree(work, ignore_errors=True)
    (work / "run").mkdir(parents=True)
    os.symlink(Path(inputs_dir).resolve(), work / "tet_offs")
    return work


def run(binary: Path, inputs_dir: str | os.PathLike[str], name: str, work_dir: str | os.PathLike[str],
        time_limit_s: float, log: str | os.PathLike[str]) -> AuthorsRun:
    """One run of the program on ``inputs_dir/NAME.*`` in ``work_dir`` (made anew), within
    ``time_limit_s`` of wall time; PeerRunFailed with the reason if it crashes, hangs or writes no image."""
    work = run_folder(inputs_dir, work_dir)
    m = run_measured([str(binary.resolve()), name], cwd=work / "run", time_limit_s=time_limit_s)
    with open(log, "a", encoding="utf-8") as f:
        f.write(f"$ (cd {work / 'run'} && {binary} {name})\n{m.output}(exit status {m.returncode}, "
                f"{m.wall_s:.3f} s wall, {m.cpu_s:.3f} s CPU, {m.peak_rss_bytes} B peak RSS)\n")
    failure = m.failure(f"{PROGRAM} on {name}", time_limit_s)
    if failure:
        raise PeerRunFailed(f"{failure}; see {log}")
    image_path = work / "run" / f"{name}_cpu_img.ppm"
    if not image_path.exists():
        raise PeerRunFailed(f"{PROGRAM} on {name} wrote no image {image_path.name}; see {log}")
    visible = re.search(r"# VisFaces:\s*(\d+)", m.output)
    image = read_ppm(image_path)
    shutil.rmtree(work, ignore_errors=True)
    return AuthorsRun(phases_ms=parse_phases(m.output), wall_s=m.wall_s, cpu_s=m.cpu_s,
                      peak_rss_bytes=m.peak_rss_bytes, image=image,
                      visible_faces=int(visible.group(1)) if visible else None)


# The ray-cast kernel: one call per visible face, in its own translation unit (so never inlined
# into main), the seventh of the program's phases and all but a few milliseconds of its frame.
KERNEL_FUNCTION = "vfRay(*"


def callgrind_kernel(binary: Path, inputs_dir: str | os.PathLike[str], name: str, work_dir: str | os.PathLike[str],
                     time_limit_s: float, log: str | os.PathLike[str]) -> dict[str, int]:
    """The events Callgrind counts inside the ray-cast kernel of one run (``--toggle-collect``), as
    {event: count}; PeerRunFailed if the run fails."""
    from analysis import callgrind

    work = run_folder(inputs_dir, work_dir)
    out = work / "callgrind.out"
    cmd = ["valgrind", "--tool=callgrind", f"--toggle-collect={KERNEL_FUNCTION}", f"--callgrind-out-file={out}",
           str(binary.resolve()), name]
    m = run_measured(cmd, cwd=work / "run", time_limit_s=time_limit_s)
    with open(log, "a", encoding="utf-8") as f:
        f.write(f"$ (cd {work / 'run'} && {' '.join(cmd)})\n{m.output}(exit status {m.returncode})\n")
    failure = m.failure(f"{PROGRAM} on {name} under Callgrind", time_limit_s)
    if failure or not out.exists():
        raise PeerRunFailed(f"{failure or 'Callgrind wrote no output'}; see {log}")
    totals = callgrind.totals(callgrind.parse(out))
    shutil.rmtree(work, ignore_errors=True)
    return totals
