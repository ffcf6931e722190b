"""tetcast.render: one frame of a mesh with one of the CLI's renderers, as `tetcast render` makes
it (the same C++ path, run/measured_frame.h), with Python's GIL released while it renders."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from tetcast import _core
from tetcast.mesh import Mesh
from tetcast.scenes import scene_dir as default_scene_dir


class Frame:
    """A rendered frame.

    ``image``: (H, W, 4) float32, read-only: RGB composited over the scene's background, in [0, 1]
    up to rounding (not clamped, not quantized: what ``tetcast render --npy`` writes), and the
    ray's accumulated opacity. ``stats``: the renderer's counts (rays, face crossings, lost rays,
    ...). ``times``: seconds of preprocessing and of the frame (``frame_cpu``: CPU seconds, all
    threads). ``memory``: bytes by structure, the estimate checked before the frame and peak
    resident sizes. ``metrics``: all of it, as ``tetcast render --metrics`` writes it."""

    def __init__(self, core: _core.Frame) -> None:
        self._core = core
        self.metrics: dict[str, Any] = json.loads(core.metrics_json)

    @property
    def image(self) -> np.ndarray:
        return self._core.image

    @property
    def stats(self) -> dict[str, Any]:
        return self.metrics["counts"]

    @property
    def times(self) -> dict[str, float]:
        return {k: v for k, v in self.metrics["time_s"].items() if k != "load"}

    @property
    def memory(self) -> dict[str, Any]:
        m = self.metrics
        return {"bytes": m.get("bytes", {}), "bytes_total": m.get("bytes_total"),
                "framebuffer_bytes": m["framebuffer_bytes"], "integrator_bytes": m["integrator_bytes"],
                "estimate_bytes": m["memory_estimate_bytes"], "limit_bytes": m["memory_limit_bytes"],
                "peak_rss_bytes": m["peak_rss_bytes"]}

    def save_png(self, path: str | os.PathLike[str]) -> None:
        """8-bit RGB over the background, byte for byte what ``tetcast render --image`` writes."""
        self._core.save_png(os.fspath(path))

    def save_npy(self, path: str | os.PathLike[str]) -> None:
        """The float image as ``tetcast render --npy`` writes it."""
        self._core.save_npy(os.fspath(path))

    def __repr__(self) -> str:
        h, w, _ = self.image.shape
        return f"<tetcast.Frame {self.metrics['algorithm']} {w}x{h}, frame {self.metrics['time_s']['frame']:.3f} s>"


def render(
    mesh: Mesh,
    algorithm: str = "evfray",
    scene: Mapping[str, Any] | str | os.PathLike[str] | None = None,
    size: int | None = None,
    threads: int | None = None,
    settings: Mapping[str, Any] | None = None,
    scene_dir: str | os.PathLike[str] | None = None,
    memory_limit: str | int | None = None,
) -> Frame:
    """Renders one frame of ``mesh`` with ``algorithm`` (see :func:`algorithms`).

    ``scene``: a dict with the keys of a scene file (docs/scenes.md; an unknown key is a
    TetcastError, as in a file), a scene file, a scene name in the scene directory, or None for
    the mesh's own scene (``<mesh file stem>.yaml``) else ``default``. ``size``: image width and
    height; ``threads``: the renderer's threads; ``settings``: further overrides, as the CLI's
    ``--set KEY=VALUE`` ({"precision": "double", "camera.azimuth": 30}). ``memory_limit``: bytes
    or "4G"; a frame estimated above it is refused (RefusedError) before it allocates."""
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh must be a tetcast.Mesh, not {type(mesh).__name__}")
    for name, value in (("size", size), ("threads", threads)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1):
            raise ValueError(f"{name} must be a positive integer, got {value!r}")
    scene_yaml = scene_file = None
    if isinstance(scene, Mapping):
        scene_yaml = json.dumps(_plain(scene))  # JSON is YAML: the core reads it as it reads a file
    elif scene is not None:
        scene_file = os.fspath(scene)
    overrides = [f"{k}={json.dumps(_plain(v))}" for k, v in (settings or {}).items()]
    core = _core.render(mesh._core, algorithm, scene_yaml, scene_file,
                        os.fspath(scene_dir) if scene_dir else default_scene_dir(),
                        int(size or 0), int(threads or 0), overrides,
                        "" if memory_limit is None else str(memory_limit))
    return Frame(core)


def image_error(test: Frame, reference: Frame) -> dict[str, float]:
    """The error of ``test`` against ``reference`` (usually the ``reference`` renderer's frame of
    the same scene) as the accuracy tables measure it: rmse and max_error over the colour channels
    in [0, 1], psnr (dB), share_over_1 and share_over_2 (pixels off by more than 1/255 and 2/255),
    pixels, covered (reference opacity above 0.01) and lost (covered, nearly empty in ``test``)."""
    return _core.image_error(test._core, reference._core)


def algorithms() -> list[dict[str, Any]]:
    """The renderers: name, description, from_thesis, available (in this build), renders_hexahedra."""
    return _core.algorithms()


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as plain numbers and lists, for the scene's JSON."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Sequence) and not isinstance(value, str):
        return [_plain(v) for v in value]
    return value
