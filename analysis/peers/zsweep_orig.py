"""The peer ``zsweep-orig``: the original ZSweep research code of Farias, Mitchell and Silva (the
interactive OpenGL/GLUT demo of GitHub ctsilva/demo-zsweep), built headless from a source the user
provides, with a batch driver of tetcast's, and run on tetcast's own meshes.

Its source is never part of tetcast. Where it comes from (``source_from``): the config key
``peers.zsweep_orig.source``, else the environment variable ``PEERS_ZSWEEP_SOURCE``, each a
checkout or a bare git mirror at ``PINNED_COMMIT``. Neither: the peer is unavailable and its rows
say so. A source that is given but missing, not git, or at another commit is an error
(``authors.PeerSourceError``), as for the authors' code: the user asked for this peer.

How it is built (``build``): the pinned commit's files are exported into a build folder under
``build-peers/zsweep-orig/``; only the translation units of the renderer (``RENDERER_SOURCES``:
the scene, its reading, boundary and sweep structures, the compositing) are compiled, with the
demo makefile's own flags (``CXXFLAGS``: ``-O3 -Wall -D_BSD_SOURCE -DLINUX``; its include and
library folders for IRIX's and X11's GL are not needed), together with tetcast's driver
``zsweep_orig_driver.cpp``, which replaces the demo's GLUT main, defines the few GL calls of the
progress drawing as no-ops and so links no OpenGL. The image size is a run-time argument: one build.

Two edits (``EDITS``), both in ``zs_light.hh``, the compositing state:

1. a per-pixel opacity store beside the single accumulator ``_currOpacity``;
2. ``SetCurrPixel`` saves the accumulator of the pixel it leaves and loads the one of the pixel it
   enters. Without them one accumulator, never reset (nor initialised), is carried from pixel to
   pixel and from one partial compositing pass to the next: with a non-zero opacity it reaches 1
   within the first pixels, after which every pixel's colour update goes negative and wraps to
   white (the whole image of a small mesh is white). The demo was only ever shown with emission
   only, where the accumulator stays 0.

Each edit names a line of the pinned source that must occur exactly once; if it does not, the
patch does not apply and the peer is unavailable with the file and the line named.

How it is run (``run``): ``zsweep-orig-driver NAME.toff NAME.zsweep.TF N OUT.ppm``; it prints
``zsweep-orig frame cpu_s=... wall_s=...`` (process CPU time and wall time of ``Scene::render``,
after reading and the scene's preprocessing) and writes a binary PPM, row 0 at y = -1.

Its inputs (``write_inputs``), from tetcast's OFF export: the TOFF mesh (``nverts ntets``, then
``x y z s`` per vertex, then 4 vertex indices per tet, one record a line) and a transfer function
in the demo's ``%opacity`` / ``%voxel`` format, with the authors' four flat bands: colour C and
opacity 0.2 per longest tet edge of the normalised mesh (``longest_edge``), so that a segment of
length dz in the normalised mesh has optical depth 0.2 dz / L_max, as in the peer-vfray scene.

What differs from tetcast's peer-vfray scene (``DIFFERENCES``, kept in each run's record) is
the demo's integration model, which no input can change.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from analysis.atomic import write_text
from analysis.peers import authors, authors_inputs, source
from analysis.peers.authors import PeerRunFailed
from analysis.peers.source import Edit, PeerSourceError, PeerUnavailable  # noqa: F401  (the peers' errors)
from analysis.peers.process import run_measured

PINNED_COMMIT = "39feaf055836997009049b95cc6d54cb85c15e73"
PUBLIC_REPOSITORY = "https://github.com/ctsilva/demo-zsweep"
SOURCE_ENV = "PEERS_ZSWEEP_SOURCE"
PROGRAM = "zsweep-orig-driver"
DRIVER = Path(__file__).with_name("zsweep_orig_driver.cpp")

# The demo's Makefile: CXXFLAGS = -O3 -Wall $(INCLUDES) -D_BSD_SOURCE -DLINUX, where INCLUDES is
# IRIX's /usr/freeware/include (absent here, and GL's headers are in the default path).
CXX = "g++"
CXXFLAGS = ("-O3", "-Wall", "-D_BSD_SOURCE", "-DLINUX")

# The renderer: the makefile's objects less the GLUT front end (zs_OpenGL, zs_mainOriginal,
# zs_ZSweepDemo) and the SGI-only parallel renderer and its stand-in (zs_renderPAR, zs_fakeSMP).
RENDERER_SOURCES = ("zs_general.cpp", "zs_basic.cpp", "zs_cell.cpp", "zs_heap.cpp", "zs_screenLists.cpp",
                    "zs_hash.cpp", "zs_debugFuncs.cpp", "zs_readToff.cpp", "zs_boundary.cpp", "zs_sparse.cpp",
                    "zs_scene.cpp", "zs_render.cpp")

EDITS = (
    Edit("zs_light.hh", "float _currOpacity;",
         "float _currOpacity;\n"
         "public: float *tetcastOpacity = 0; struct rgb *tetcastRaster = 0; float *tetcastSlot = 0; private: "
         "/* tetcast: one opacity per pixel, set by the driver */",
         "a per-pixel opacity store (the single accumulator is shared by all pixels)"),
    Edit("zs_light.hh", "void SetCurrPixel(struct rgb *pixel) {",
         "void SetCurrPixel(struct rgb *pixel) {\n"
         "if (tetcastSlot) *tetcastSlot = _currOpacity; tetcastSlot = &tetcastOpacity[pixel - tetcastRaster]; "
         "_currOpacity = *tetcastSlot; /* tetcast: this pixel's own opacity */",
         "the accumulator saved and loaded per pixel"),
)

DIFFERENCES = (
    "opacity accumulates linearly (sum of 0.2 dz / L_max, colour weighted by 1 - that sum, a pixel stops "
    "once it exceeds 1) instead of exp(-sum); colour per segment by the demo's second-order formula",
    "each segment's colour is added to the 8-bit pixel and truncated, per segment and per scalar step "
    "(a segment crossing k transfer-function entries is split into k parts): small contributions are lost, "
    "so the image is darker than the exact one",
    "a segment whose two ends fall in the same transfer-function entry adds colour but no opacity",
    "a pixel is covered when its centre passes the demo's own inside test of the projected faces "
    "(pixels on the silhouette differ)",
)


def edits_digest() -> str:
    """Identifies the edits, the flags, the compiled sources and the driver, so that a build made
    with any other is rebuilt."""
    return source.edits_digest(EDITS, "\0".join((CXX, *CXXFLAGS, *RENDERER_SOURCES)).encode(), DRIVER.read_bytes())


# --- where the source comes from ------------------------------------------------------------------

SOURCE = source.PinnedSource(what="ZSweep source", commit=PINNED_COMMIT, env=SOURCE_ENV,
                             config_key="peers.zsweep_orig.source", repository=PUBLIC_REPOSITORY,
                             written_for="edits and driver")


def source_from(configured: str | None, environ: Mapping[str, str] = os.environ) -> str | None:
    """The configured source wins over the environment variable; None when neither is set."""
    return SOURCE.from_settings(configured, environ)


def check_source(src: str | os.PathLike[str]) -> Path:
    """The source folder if it is at the pinned commit; PeerSourceError naming what is wrong otherwise."""
    return SOURCE.check(src)


# --- building ---------------------------------------------------------------------------------------

def export_source(src: Path, dest: Path) -> None:
    SOURCE.export(src, dest)


def apply_edits(src_dir: str | os.PathLike[str], edits: Sequence[Edit] = EDITS) -> None:
    """Applies ``edits`` in place (source.apply_edits)."""
    source.apply_edits(src_dir, edits)


def _compile(cmd: list[str], cwd: Path) -> tuple[list[str], int, str]:
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace")
    return cmd, proc.returncode, proc.stdout + proc.stderr


def build(src: Path, build_root: str | os.PathLike[str], log: str | os.PathLike[str], jobs: int = 2) -> Path:
    """The driver linked with the renderer, built once into ``build_root/<commit>-<digest>`` (a
    folder that already holds a finished build is reused); PeerUnavailable if it does not build."""
    folder = Path(build_root) / f"{PINNED_COMMIT[:12]}-{edits_digest()}"
    binary = folder / PROGRAM
    if binary.exists():
        return binary
    tmp = folder.with_name(folder.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    export_source(src, tmp / "src")
    apply_edits(tmp / "src")
    obj = tmp / "obj"
    obj.mkdir()
    units = [tmp / "src" / s for s in RENDERER_SOURCES] + [DRIVER.resolve()]
    cmds = [[CXX, *CXXFLAGS, "-I", str(tmp / "src"), "-c", str(u), "-o", str(obj / (u.stem + ".o"))]
            for u in units]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        results = list(pool.map(lambda c: _compile(c, tmp), cmds))
    link = [CXX, *CXXFLAGS, "-o", str(tmp / PROGRAM), *[c[-1] for c in cmds]]
    results.append(_compile(link, tmp) if all(rc == 0 for _, rc, _ in results) else (link, -1, "(not linked)\n"))
    with open(log, "a", encoding="utf-8") as f:
        for cmd, rc, out in results:
            f.write(f"$ {' '.join(cmd)}\n{out}(exit status {rc})\n")
    failed = [Path(cmd[-1]).name for cmd, rc, _ in results if rc != 0]
    if failed or not (tmp / PROGRAM).exists():
        raise PeerUnavailable(f"the ZSweep code did not build ({', '.join(failed) or PROGRAM} failed); see {log}")
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(tmp, folder)
    return binary


# --- inputs -----------------------------------------------------------------------------------------

def input_paths(out_dir: str | os.PathLike[str], name: str) -> dict[str, str]:
    """The mesh and the transfer function beside the authors' inputs of the same dataset (the
    ``.TF`` is named apart from the authors' ``.tf``, which a case-insensitive file system would mix up)."""
    return {"toff": os.path.join(out_dir, f"{name}.toff"), "tf": os.path.join(out_dir, f"{name}.zsweep.TF")}


def longest_edge(verts: np.ndarray, tets: np.ndarray) -> float:
    """The longest tet edge of the mesh after the authors' normalisation (the peer-vfray scene's L_max)."""
    return authors_inputs.limits(verts, tets)[0]


def toff_text(verts: np.ndarray, tets: np.ndarray) -> str:
    """The demo's TOFF: ``nverts ntets``, then ``x y z s`` per vertex and 4 indices per tet, one
    record a line (its reader takes one line per record and needs every line ended)."""
    lines = [f"{len(verts)} {len(tets)}"]
    lines += [" ".join(f"{x:.9g}" for x in row) for row in verts.tolist()]
    lines += [" ".join(str(i) for i in row) for row in tets.tolist()]
    return "\n".join(lines) + "\n"


def tf_text(l_max: float) -> str:
    """The transfer function in the demo's format: ``%opacity`` then ``%voxel`` lines ``index r g b``,
    linearly interpolated by the demo between listed entries, so every entry is listed to keep the
    bands flat. Colours and opacity are per unit length of the normalised mesh (the demo multiplies
    colours by 255): colour C times k and opacity k, k = 0.2 / L_max."""
    k = authors_inputs.TAU / l_max
    lines = ["# tetcast: the peer-vfray scene's four flat bands, extinction 0.2 per longest edge",
             f"# L_max {l_max:.9g}, per unit length {k:.9g}", "%opacity", f"0 {k:.9g}", f"255 {k:.9g}", "%voxel"]
    for i in range(256):
        r, g, b = authors_inputs.BANDS[i // 64]
        lines.append(f"{i} {r * k:.9g} {g * k:.9g} {b * k:.9g}")
    return "\n".join(lines) + "\n"


def write_inputs(off: str | os.PathLike[str], out_dir: str | os.PathLike[str], name: str) -> dict[str, str]:
    """NAME.toff and NAME.zsweep.TF in ``out_dir`` from tetcast's tetrahedral OFF export (each atomically)."""
    verts, tets = authors_inputs.read_off(off)
    if len(tets) == 0:
        raise authors_inputs.OffError(f"{off}: no tets")
    paths = input_paths(out_dir, name)
    write_text(paths["toff"], toff_text(verts, tets))
    write_text(paths["tf"], tf_text(longest_edge(verts, tets)))
    return paths


# --- running ----------------------------------------------------------------------------------------

FRAME_LINE = re.compile(r"^zsweep-orig frame cpu_s=([0-9.eE+-]+) wall_s=([0-9.eE+-]+)", re.MULTILINE)


@dataclass(frozen=True)
class ZsweepRun:
    frame_cpu_s: float  # Scene::render: the per-view set-up of the sweep, the sweep, the compositing
    frame_wall_s: float
    wall_s: float  # the whole process, reading and preprocessing included
    cpu_s: float
    peak_rss_bytes: int
    image: np.ndarray  # N x N x 3 uint8, row 0 at y = -1


def parse_frame(stdout: str) -> tuple[float, float]:
    m = FRAME_LINE.search(stdout)
    if not m:
        raise PeerRunFailed(f"{PROGRAM} printed no 'zsweep-orig frame cpu_s=... wall_s=...' line")
    return float(m.group(1)), float(m.group(2))


def run(binary: Path, toff: str, tf: str, size: int, work_dir: str | os.PathLike[str], time_limit_s: float,
        log: str | os.PathLike[str]) -> ZsweepRun:
    """One frame in ``work_dir`` (made anew; the demo writes a file of its own there), within
    ``time_limit_s`` of wall time; PeerRunFailed with the reason if it crashes, hangs or writes no image."""
    work = Path(work_dir)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    image_path = work / "frame.ppm"
    cmd = [str(Path(binary).resolve()), str(Path(toff).resolve()), str(Path(tf).resolve()), str(size), str(image_path)]
    m = run_measured(cmd, cwd=work, time_limit_s=time_limit_s)
    with open(log, "a", encoding="utf-8") as f:
        # The demo prints a progress line every 10,000 vertices; the log keeps the rest.
        kept = "".join(line for line in m.output.splitlines(keepends=True) if not line.startswith("# Point :"))
        f.write(f"$ (cd {work} && {' '.join(cmd)})\n{kept}(exit status {m.returncode}, {m.wall_s:.3f} s wall, "
                f"{m.cpu_s:.3f} s CPU, {m.peak_rss_bytes} B peak RSS)\n")
    failure = m.failure(f"{PROGRAM} on {Path(toff).name}", time_limit_s)
    if failure:
        raise PeerRunFailed(f"{failure}: {m.last_line()}")
    if not image_path.exists():
        raise PeerRunFailed(f"{PROGRAM} on {Path(toff).name} wrote no image; see {log}")
    cpu, wall = parse_frame(m.output)
    image = authors.read_ppm(image_path)
    shutil.rmtree(work, ignore_errors=True)
    return ZsweepRun(frame_cpu_s=cpu, frame_wall_s=wall, wall_s=m.wall_s, cpu_s=m.cpu_s,
                     peak_rss_bytes=m.peak_rss_bytes, image=image)


# --- the workflow's jobs (rules/peers.smk) ----------------------------------------------------------

def build_status_path(results: str) -> str:
    return os.path.join(results, "peers", "builds", "zsweep-orig.json")


def build_job(p: Any, repo: str, status_out: str, log: str) -> None:
    """Builds the peer or records why it cannot be (a source that is given but wrong is an error;
    with ``strict`` any reason is)."""
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    status: dict[str, Any] = {"peer": "zsweep-orig", "commit": PINNED_COMMIT, "edits": edits_digest()}
    try:
        configured = source_from(p.zsweep_orig.source)
        if not configured:
            raise PeerUnavailable(f"no source given (peers.zsweep_orig.source or {SOURCE_ENV}: a checkout or "
                                  f"mirror of {PUBLIC_REPOSITORY} at {PINNED_COMMIT})")
        src = check_source(configured)
        binary = build(src, os.path.join(repo, "build-peers", "zsweep-orig"), log)
        status.update(status="built", binary=str(binary.resolve()), source=str(src))
    except PeerUnavailable as e:
        if p.strict:
            raise
        print(f"tetcast: peers: skipping the original ZSweep: {e}", file=sys.stderr)
        status.update(status="unavailable", reason=str(e))
    write_text(status_out, json.dumps(status, indent=2) + "\n")


def inputs_job(off: str, out_dir: str, name: str, log: str) -> None:
    """The peer's inputs from the OFF the authors' input job copied beside its own files."""
    paths = write_inputs(off, out_dir, name)
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    write_text(log, "".join(f"wrote {p}\n" for p in paths.values()))


def binary_from_status(status_file: str) -> Path:
    """The built driver named by the build job's status file; PeerUnavailable with its reason."""
    return source.binary_from_status(status_file, "the original ZSweep")
