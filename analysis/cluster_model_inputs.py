"""The model's inputs (analysis/cluster_model.py) from the cluster stage's jobs (analysis/cluster.py):
what one process measured of each (dataset, size, renderer, division) frame, and the measured points
the model is checked against.

Read from the one-process frames (both balances and every round: one process renders every item in
the same order whatever the balance, so each is a sample of the same costs):
  item_seconds          each item's median seconds over those frames
  setup_s               the set-up every process repeats: busy time outside the items and the queue
  runs                  the runs the frame makes (each goes to its pixel's owner in visible-faces)
  composite_s_per_run   the one-process frame's exchange phase (compositing every run, writing the
                        image) less the same phase of image tiles (writing the image only), a run
assemble_s            rank 0 writing the gathered tiles into the image (image tiles' exchange phase)
and from the frames on several processes:
  image_bytes           the bytes of the tiles that are not all zero: what image tiles' static
                        balance sent to rank 0, scaled by P / (P - 1) for rank 0's own share
  first_item_extra_s    what a process's first item cost beyond its one-process cost (the median
                        over ranks but 0, on frames whose processes had a core each)
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from analysis.cluster_model import PIXEL_BYTES, FrameInputs


MODELLED_MODES = ("visible-faces", "image-tiles")


class ModelInputError(ValueError):
    """A cluster job's record lacks what the model needs."""


@dataclass(frozen=True)
class MeasuredPoint:
    processes: int
    balance: str
    frame_s: float
    bytes_sent: float
    load_imbalance: float
    cores_shared: bool


@dataclass(frozen=True)
class MemoryInputs:
    """One renderer's memory on one dataset, one process."""
    tets: int
    mesh_bytes: int  # the renderer's structures that do not depend on the frame (mesh, connectivity)
    per_frame_bytes: int  # those of the frame (visible faces, ray flags, ...)
    framebuffer_bytes: int
    peak_rss_bytes: int
    pixels: int


@dataclass(frozen=True)
class FrameCase:
    dataset: str
    size: int
    algorithm: str
    mode: str
    inputs: FrameInputs | None  # None: no one-process frame completed (missing_reason says why)
    measured: tuple[MeasuredPoint, ...] = ()
    memory: MemoryInputs | None = None
    image_bytes_source: str = ""
    missing_reason: str | None = None
    mesh_sha256: str = ""
    git_commit: str = ""
    git_dirty: str = ""
    cores: int | None = None


def _median(xs: Sequence[float]) -> float:
    return float(statistics.median(xs))


def _ok(frames: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    return [f for f in frames if "missing_reason" not in f and f.get("ranks")]


def _setup(rank: Mapping[str, Any]) -> float:
    return max(0.0, float(rank["busy_s"]) - float(rank["items_s"]) - float(rank.get("queue_s", 0.0)))


def _item_medians(path: str, ones: Sequence[Mapping[str, Any]]) -> tuple[float, ...]:
    per_item: dict[int, list[float]] = {}
    counts = set()
    for f in ones:
        r = f["ranks"][0]
        if "item_seconds" not in r or "item_ids" not in r:
            raise ModelInputError(f"{path}: a one-process frame without item_ids and item_seconds (a record of an "
                                  "older analysis/cluster.py: rerun the cluster stage's jobs)")
        ids = [int(i) for i in r["item_ids"]]
        if sorted(ids) != list(range(len(ids))) or len(ids) != len(r["item_seconds"]):
            raise ModelInputError(f"{path}: a one-process frame ({f['mode']}, {f['balance']}) does not render items "
                                  f"0 to {len(ids) - 1} once each with a cost each")
        counts.add(len(ids))
        for i, s in zip(ids, r["item_seconds"]):
            per_item.setdefault(i, []).append(float(s))
    if len(counts) != 1:
        raise ModelInputError(f"{path}: the one-process frames have different numbers of items: {sorted(counts)}")
    return tuple(_median(per_item[i]) for i in range(len(per_item)))


def _image_bytes(frames: Sequence[Mapping[str, Any]], size: int) -> tuple[float, str]:
    """Bytes of the tiles that are not all zero, from the largest measured P of image tiles, static."""
    best: dict[int, list[float]] = {}
    for f in frames:
        n = int(f["processes"])
        if f["mode"] == "image-tiles" and f["balance"] == "static" and n > 1:
            others = sum(float(r["bytes_sent"]) for r in f["ranks"][1:])
            best.setdefault(n, []).append(others * n / (n - 1))
    if best:
        n = max(best)
        return _median(best[n]), f"measured: image tiles, static, {n} processes"
    return float(PIXEL_BYTES * size * size), "not measured: every pixel's 16 bytes (an upper bound)"


def _first_item_extra(items: Sequence[float], frames: Sequence[Mapping[str, Any]], cores: int | None) -> float:
    """Median over the frames on several processes that had a core each, and over their ranks but 0,
    of a rank's first item's seconds less that item's one-process seconds, scaled by how much
    slower the rank's later items ran than on one process (a machine busy with other work slows
    every item; the first item's extra is what is left). 0 if none, or if less."""
    extra = []
    for f in frames:
        n = int(f["processes"])
        if n < 2 or (cores and n > cores):
            continue
        for r in f["ranks"][1:]:
            ids, secs = [int(i) for i in r.get("item_ids") or []], [float(x) for x in r.get("item_seconds") or []]
            if not ids or len(ids) != len(secs) or not all(0 <= i < len(items) for i in ids):
                continue
            later = sum(items[i] for i in ids[1:])
            slower = sum(secs[1:]) / later if later > 0 else 1.0
            extra.append(secs[0] - items[ids[0]] * slower)
    return max(0.0, _median(extra)) if extra else 0.0


def cases_of_job(path: str, tile_size: int) -> list[FrameCase]:
    job = json.loads(Path(path).read_text(encoding="utf-8"))
    try:
        dataset, size, algorithm = job["dataset"], int(job["size"]), job["algorithm"]
        frames = list(job["frames"])
    except (KeyError, TypeError, ValueError) as e:
        raise ModelInputError(f"{path}: not a cluster job's record ({e})") from None
    cores = job.get("cores")
    ok = _ok(frames)
    image_bytes, image_source = _image_bytes(ok, size)
    exchange_one = {m: [float(f["ranks"][0]["exchange_s"]) for f in ok if f["mode"] == m and int(f["processes"]) == 1]
                    for m in ("visible-faces", "image-tiles")}
    assemble = _median(exchange_one["image-tiles"]) if exchange_one["image-tiles"] else 0.0
    out = []
    # The image-space divisions; mesh-parts frames (the object-space division) are not modelled:
    # their items are whole parts, and what the model says of them is the largest mesh they hold.
    for mode in sorted({f["mode"] for f in frames} & set(MODELLED_MODES)):
        mine = [f for f in ok if f["mode"] == mode]
        ones = [f for f in mine if int(f["processes"]) == 1]
        base = {"dataset": dataset, "size": size, "algorithm": algorithm, "mode": mode, "cores": cores}
        if not ones:
            reasons = sorted({f["missing_reason"] for f in frames if f["mode"] == mode and "missing_reason" in f})
            out.append(FrameCase(**base, inputs=None, missing_reason="no one-process frame completed" +
                                 (f": {'; '.join(reasons)}" if reasons else "")))
            continue
        items = _item_medians(path, ones)
        runs = int(_median([float(f["ranks"][0].get("runs_made", 0)) for f in ones]))
        own_exchange = _median(exchange_one[mode])
        if mode == "visible-faces":
            composite = max(0.0, own_exchange - assemble) / runs if runs else 0.0
        else:
            composite = 0.0
        tiles = len(items) if mode == "image-tiles" else math.ceil(size / tile_size) ** 2
        setup = _median([_setup(f["ranks"][0]) for f in ones])
        other = _median([max(0.0, float(f["frame_s"]) - float(f["ranks"][0]["busy_s"]) - float(f["ranks"][0]["exchange_s"])
                              - float(f["ranks"][0].get("idle_s", 0.0))) for f in ones])
        inputs = FrameInputs(mode=mode, item_seconds=items, setup_s=setup, runs=runs, composite_s_per_run=composite,
                             image_bytes=image_bytes, tiles=tiles, assemble_s=assemble if mode == "image-tiles" else
                             0.0, other_s=other, first_item_extra_s=_first_item_extra(items, mine, cores))
        groups: dict[tuple[int, str], list[Mapping[str, Any]]] = {}
        for f in mine:
            groups.setdefault((int(f["processes"]), f["balance"]), []).append(f)
        measured = tuple(MeasuredPoint(n, b, _median([float(f["frame_s"]) for f in fs]),
                                       _median([float(f["bytes_sent"]) for f in fs]),
                                       _median([float(f["load_imbalance"]) for f in fs]), bool(cores and n > cores))
                         for (n, b), fs in sorted(groups.items()))
        first = ones[0]
        memory = None
        if first.get("tets") is not None and first.get("mesh_bytes") is not None:
            memory = MemoryInputs(tets=int(first["tets"]), mesh_bytes=int(first["mesh_bytes"]),
                                  per_frame_bytes=int(first.get("per_frame_bytes") or 0),
                                  framebuffer_bytes=int(first.get("framebuffer_bytes") or 0),
                                  peak_rss_bytes=int(max(f["peak_rss_bytes_per_process"] for f in ones)),
                                  pixels=size * size)
        out.append(FrameCase(**base, inputs=inputs, measured=measured, memory=memory,
                             image_bytes_source=image_source, mesh_sha256=first.get("mesh_sha256", ""),
                             git_commit=str(first.get("git_commit", "")),
                             git_dirty=str(first.get("git_dirty", "")).lower()))
    return out

