"""The timing job of the peers stage: for one (dataset, size, threads), the peers and tetcast's
renderers run in alternation, round after round, so that the load of a shared machine falls on all
of them alike; a ratio is then the median of the per-round ratios (``analysis/peers/table.py``).

In each round every participant runs once, in one order in even rounds and in the reverse order in
odd ones: the authors' program (one process: its seven phases, in CPU time), the original ZSweep
(one process of tetcast's driver: its frame in CPU and wall time), each VTK mapper (one
process rendering ``vtk.frames`` frames: the first, and the median of the later ones, in wall and
CPU time), and each tetcast renderer (one ``tetcast render`` process: the frame's wall and CPU time
from its metrics). A participant that is unavailable, crashes, hangs past the time limit or writes
no image is recorded with the reason and left out of the later rounds; the others go on.

The job's output (written atomically) is one JSON file with every run's numbers and, beside it in
``<stem>/``, the first image of every participant (8-bit RGB PNG, row 0 at the top), which the
table compares.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from analysis.atomic import atomic_path, write_text
from analysis.peers import authors, source, zsweep_orig
from analysis.peers.process import run_measured
from analysis.peers.settings import AUTHORS, ZSWEEP_ORIG, PeerSettings, vtk_peer

VTK_UNAVAILABLE_EXIT = 4  # analysis/peers/vtk_runner.py: the vtk wheel is not installed


@dataclass(frozen=True)
class JobInputs:
    dataset: str
    size: int
    threads: int
    tetcast: str  # build/bin/tetcast
    mesh: str  # results/meshes/<dataset>.tcm
    authors_status: str  # results/peers/builds/authors-<size>.json
    authors_inputs: str  # folder with <dataset>.{off,con,extf,tf,lmt}
    vtk_mesh: str  # results/peers/inputs/<dataset>/<dataset>.vtk
    python: str = sys.executable
    # The original ZSweep's build record and inputs; empty: beside the authors' (builds/zsweep-orig.json,
    # the same inputs folder), where the stage's rules put them.
    zsweep_status: str = ""
    zsweep_inputs: str = ""

    def zsweep_status_file(self) -> str:
        return self.zsweep_status or str(Path(self.authors_status).with_name("zsweep-orig.json"))

    def zsweep_input_paths(self) -> dict[str, str]:
        return zsweep_orig.input_paths(self.zsweep_inputs or self.authors_inputs, self.dataset)


def write_png(path: str | os.PathLike[str], rgb: np.ndarray) -> None:
    from PIL import Image

    with atomic_path(path) as tmp:
        Image.fromarray(np.ascontiguousarray(rgb, dtype=np.uint8), mode="RGB").save(tmp, format="PNG")


def read_png_rgb(path: str | os.PathLike[str]) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=np.uint8)


class Participant:
    """One peer or tetcast renderer of a job: ``run_once`` measures one round."""

    name: str
    kind: str  # "peer" or "tetcast"

    def run_once(self, work: Path, log: str) -> dict[str, Any]:
        raise NotImplementedError


class AuthorsParticipant(Participant):
    kind = "peer"

    def __init__(self, binary: Path, inputs_dir: str, dataset: str, time_limit_s: float):
        self.name, self.binary, self.inputs_dir, self.dataset, self.limit = AUTHORS, binary, inputs_dir, dataset, time_limit_s

    def run_once(self, work: Path, log: str) -> dict[str, Any]:
        r = authors.run(self.binary, self.inputs_dir, self.dataset, work / "authors", self.limit, log)
        return {"frame_cpu_s": r.frame_cpu_s, "raycast_cpu_s": r.raycast_cpu_s, "phases_ms": list(r.phases_ms),
                "process_wall_s": r.wall_s, "process_cpu_s": r.cpu_s, "peak_rss_bytes": r.peak_rss_bytes,
                "visible_faces": r.visible_faces, "_image": r.image}


class ZsweepOrigParticipant(Participant):
    kind = "peer"

    def __init__(self, binary: Path, toff: str, tf: str, size: int, time_limit_s: float):
        self.name, self.binary, self.toff, self.tf, self.size, self.limit = ZSWEEP_ORIG, binary, toff, tf, size, time_limit_s

    def run_once(self, work: Path, log: str) -> dict[str, Any]:
        for f in (self.toff, self.tf):
            if not os.path.exists(f):
                raise authors.PeerUnavailable(f"no input {f} (the stage's input job did not write it)")
        r = zsweep_orig.run(self.binary, self.toff, self.tf, self.size, work / "zsweep-orig", self.limit, log)
        return {"frame_cpu_s": r.frame_cpu_s, "frame_wall_s": r.frame_wall_s, "process_wall_s": r.wall_s,
                "process_cpu_s": r.cpu_s, "peak_rss_bytes": r.peak_rss_bytes, "_image": r.image}


class VtkParticipant(Participant):
    kind = "peer"

    def __init__(self, mapper: str, python: str, mesh: str, size: int, threads: int, frames: int, time_limit_s: float):
        self.mapper, self.python, self.mesh, self.size, self.threads = mapper, python, mesh, size, threads
        self.frames, self.limit, self.name = frames, time_limit_s, vtk_peer(mapper)
        self.image_kept = False

    def run_once(self, work: Path, log: str) -> dict[str, Any]:
        out, png = work / f"{self.name}.json", work / f"{self.name}.png"
        cmd = [self.python, "-m", "analysis.peers.vtk_runner", "--mesh", self.mesh, "--mapper", self.mapper,
               "--size", str(self.size), "--threads", str(self.threads), "--frames", str(self.frames),
               "--out", str(out), "--png", str(png)]
        # The table compares the first round's image; later rounds take the one VTK drew instead of
        # re-casting every ray for its float values (about one more frame, after the timed ones).
        if self.image_kept:
            cmd += ["--image-source", "window"]
        repo = str(Path(__file__).resolve().parents[2])
        env = {**os.environ, "PYTHONPATH": repo + os.pathsep + os.environ.get("PYTHONPATH", "")}
        m = run_measured(cmd, cwd=repo, time_limit_s=self.limit, env=env)
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"$ {' '.join(cmd)}\n{m.output}(exit status {m.returncode}, {m.wall_s:.3f} s wall)\n")
        if m.returncode == VTK_UNAVAILABLE_EXIT:
            raise authors.PeerUnavailable(m.last_line("vtk is not installed"))
        failure = m.failure(f"VTK's {self.mapper} on {Path(self.mesh).name}", self.limit)
        if failure:
            raise authors.PeerRunFailed(f"{failure}: {m.last_line()}")
        if not out.exists() or not png.exists():
            raise authors.PeerRunFailed(f"VTK's {self.mapper} wrote no result or no image; see {log}")
        r = json.loads(out.read_text(encoding="utf-8"))
        image = read_png_rgb(png)
        self.image_kept = True
        keep = {k: r.get(k) for k in ("first_wall_s", "first_cpu_s", "median_wall_s", "median_cpu_s", "vtk_version",
                                      "opengl_window", "nan_pixels", "nan_rays", "image_source", "differences",
                                      "longest_edge")}
        keep.update(frame_wall_s=r.get("median_wall_s"), frame_cpu_s=r.get("median_cpu_s"),
                    peak_rss_bytes=m.peak_rss_bytes, _image=image)
        return keep


# A tetcast renderer named RENDERER@VARIANT runs with the variant's scene overrides:
# evfray-fast@scalar is evfray-fast's one-ray-at-a-time walk beside its AVX2 lanes (scene key simd).
TETCAST_VARIANTS = {"": [], "scalar": ["--set", "simd=off"]}


class TetcastParticipant(Participant):
    kind = "tetcast"

    def __init__(self, renderer: str, tetcast: str, mesh: str, scene: str, size: int, threads: int, time_limit_s: float):
        self.name, self.tetcast, self.mesh, self.scene = renderer, tetcast, mesh, scene
        self.size, self.threads, self.limit = size, threads, time_limit_s

    def run_once(self, work: Path, log: str) -> dict[str, Any]:
        png, metrics = work / f"{self.name}.png", work / f"{self.name}.json"
        cmd = [self.tetcast, "render", "--mesh", self.mesh, "--algorithm", self.name.partition("@")[0],
               "--scene", self.scene, "--size", str(self.size), "--threads", str(self.threads), "--image", str(png),
               "--metrics", str(metrics), "--quiet"] + TETCAST_VARIANTS.get(self.name.partition("@")[2], [])
        m = run_measured(cmd, cwd=None, time_limit_s=self.limit)
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"$ {' '.join(cmd)}\n{m.output}(exit status {m.returncode})\n")
        failure = m.failure(f"tetcast render {self.name}", self.limit)
        if failure:
            raise authors.PeerRunFailed(f"{failure}: {m.last_line()}")
        j = json.loads(metrics.read_text(encoding="utf-8"))
        counts = j.get("counts", {})
        return {"frame_wall_s": j["time_s"]["frame"], "frame_cpu_s": j["time_s"].get("frame_cpu"),
                "rays": counts.get("rays"), "tet_steps": counts.get("face_crossings"),
                "rays_lost": counts.get("rays_lost"), "bytes_total": j.get("bytes_total"),
                "peak_rss_bytes": j.get("peak_rss_bytes", {}).get("frame"), "_image": read_png_rgb(png)}


def authors_binary(status_file: str) -> Path:
    """The built program named by the build job's status file; PeerUnavailable with its reason."""
    return source.binary_from_status(status_file, "the authors' code")


def participants(p: PeerSettings, j: JobInputs) -> tuple[list[Participant], dict[str, str]]:
    """Who takes part, and why each peer that does not is left out."""
    out: list[Participant] = []
    absent: dict[str, str] = {}
    if p.authors.enabled:
        try:
            out.append(AuthorsParticipant(authors_binary(j.authors_status), j.authors_inputs, j.dataset, p.time_limit_s))
        except authors.PeerUnavailable as e:
            absent[AUTHORS] = str(e)
    for mapper in p.vtk_mappers_for(j.dataset, j.size, j.threads):
        out.append(VtkParticipant(mapper, j.python, j.vtk_mesh, j.size, j.threads, p.vtk_frames(mapper), p.time_limit_s))
    try:
        zs = j.zsweep_input_paths()
        out.append(ZsweepOrigParticipant(zsweep_orig.binary_from_status(j.zsweep_status_file()), zs["toff"], zs["tf"],
                                         j.size, p.time_limit_s))
    except authors.PeerUnavailable as e:
        absent[ZSWEEP_ORIG] = str(e)
    for r in p.renderers:
        out.append(TetcastParticipant(r, j.tetcast, j.mesh, p.scene, j.size, j.threads, p.time_limit_s))
    return out, absent


def run_job(p: PeerSettings, j: JobInputs, out: str, log: str,
            progress: Callable[[str], None] = lambda msg: print(msg, file=sys.stderr, flush=True)) -> None:
    """Runs ``p.rounds`` rounds and writes ``out`` (JSON) and the first images into ``out``'s stem folder."""
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    who, absent = participants(p, j)
    runs: dict[str, list[dict[str, Any]]] = {x.name: [] for x in who}
    failed: dict[str, str] = {}
    images: dict[str, np.ndarray] = {}
    with tempfile.TemporaryDirectory(prefix="tetcast-peers-") as tmp:
        work = Path(tmp)
        for rnd in range(p.rounds):
            order = who if rnd % 2 == 0 else list(reversed(who))
            for x in order:
                if x.name in failed or x.name in absent:
                    continue
                progress(f"peers {j.dataset} {j.size} t{j.threads}: round {rnd + 1}/{p.rounds}, {x.name}")
                try:
                    r = x.run_once(work, log)
                except authors.PeerUnavailable as e:
                    absent[x.name] = str(e)
                    if p.strict:
                        raise
                    continue
                except authors.PeerRunFailed as e:
                    failed[x.name] = f"round {rnd + 1}: {e}"
                    if p.strict:
                        raise
                    continue
                image = r.pop("_image")
                images.setdefault(x.name, image)
                r["round"] = rnd
                runs[x.name].append(r)
        stem = Path(out).with_suffix("")
        image_files = {}
        for name, image in images.items():
            path = stem / f"{name}.png"
            write_png(path, image)
            image_files[name] = str(path)
    record = {"dataset": j.dataset, "size": j.size, "threads": j.threads, "rounds": p.rounds, "scene": p.scene,
              "participants": [{"name": x.name, "kind": x.kind} for x in who],
              "runs": {k: v for k, v in runs.items() if v}, "absent": absent, "failed": failed,
              "images": image_files, "authors_commit": authors.PINNED_COMMIT,
              "authors_edits": authors.edits_digest(), "zsweep_orig_commit": zsweep_orig.PINNED_COMMIT,
              "zsweep_orig_edits": zsweep_orig.edits_digest(), "zsweep_orig_differences": list(zsweep_orig.DIFFERENCES)}
    write_text(out, json.dumps(record, indent=2) + "\n")


# --- the build job ----------------------------------------------------------------------------------

def build_authors(p: PeerSettings, size: int, build_root: str, source_dir_for_clone: str, status_out: str,
                  log: str) -> None:
    """Builds the authors' program for ``size`` or records why it cannot be; never fails unless
    ``strict`` (then the stage's jobs stop with the reason)."""
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    Path(log).write_text("", encoding="utf-8")
    status: dict[str, Any] = {"peer": AUTHORS, "size": size, "commit": authors.PINNED_COMMIT,
                              "edits": authors.edits_digest()}
    try:
        if not p.authors.enabled:
            raise authors.PeerUnavailable("disabled in the config (peers.authors.enabled: false)")
        configured = authors.source_from(p.authors.source)
        src = authors.check_source(configured) if configured else authors.clone_public(source_dir_for_clone)
        if not configured:
            authors.check_source(src)
        binary = authors.build(src, build_root, size, log, step_cap=p.authors.step_cap)
        status.update(status="built", binary=str(binary.resolve()), source=str(src))
    except authors.PeerUnavailable as e:
        if p.strict:
            raise
        print(f"tetcast: peers: skipping the authors' code: {e}", file=sys.stderr)
        status.update(status="unavailable", reason=str(e))
    write_text(status_out, json.dumps(status, indent=2) + "\n")

