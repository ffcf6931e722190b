"""The config section ``scaling`` (configs/schema/config.schema.yaml has every key with its meaning)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class CallgrindSettings:
    meshes: tuple[str, ...] = ()
    size: int = 256
    algorithms: tuple[str, ...] = ()  # empty: the stage's algorithms


@dataclass(frozen=True)
class ScalingSettings:
    algorithms: tuple[str, ...] = ()
    meshes: tuple[str, ...] = ()  # the sweep against the mesh, at mesh_size
    mesh_size: int = 1024
    image_meshes: tuple[str, ...] = ()  # the sweep against the image, at every size of sizes
    sizes: tuple[int, ...] = ()
    threads: int = 1
    scene: str = "peer-vfray"
    memory_limit: str = "16G"
    # Per renderer, the largest image side run (its frames above it would take hours).
    max_size: Mapping[str, int] = field(default_factory=dict)
    callgrind: CallgrindSettings = field(default_factory=CallgrindSettings)
    # Single frames beyond the sweeps: (mesh, size, renderers), e.g. the largest mesh at 4096.
    extra: tuple[tuple[str, int, tuple[str, ...]], ...] = ()

    @property
    def enabled(self) -> bool:
        return bool(self.algorithms and (self.meshes or (self.image_meshes and self.sizes)))

    def all_meshes(self) -> tuple[str, ...]:
        seen: dict[str, None] = {}
        for m in (*self.meshes, *self.image_meshes, *self.callgrind.meshes, *(e[0] for e in self.extra)):
            seen.setdefault(m, None)
        return tuple(seen)

    def cases(self, available: set[str]) -> list[tuple[str, str, int]]:
        """(mesh, algorithm, size) of every frame, each once, meshes this run cannot make left out."""
        out: dict[tuple[str, str, int], None] = {}
        for a in self.algorithms:
            for m in self.meshes:
                out.setdefault((m, a, self.mesh_size), None)
            for m in self.image_meshes:
                for z in self.sizes:
                    out.setdefault((m, a, z), None)
        for m, z, algorithms in self.extra:
            for a in algorithms:
                out.setdefault((m, a, z), None)
        return [c for c in out if _makeable(c[0], available)]

    def callgrind_cases(self, available: set[str]) -> list[tuple[str, str, int]]:
        algorithms = self.callgrind.algorithms or self.algorithms
        return [(m, a, self.callgrind.size) for m in self.callgrind.meshes for a in algorithms if _makeable(m, available)]

    def skip_reason(self, algorithm: str, size: int) -> str | None:
        """Why a case is not run, or None: above its renderer's max_size."""
        limit = self.max_size.get(algorithm)
        if limit is not None and size > limit:
            return f"not run: above scaling.max_size of {algorithm} ({limit}), the time budget"
        return None


def _makeable(mesh: str, available: set[str]) -> bool:
    return mesh in available or mesh.startswith("synth-")


def parse(section: Mapping[str, Any] | None) -> ScalingSettings:
    s = dict(section or {})
    c = dict(s.get("callgrind") or {})
    return ScalingSettings(
        algorithms=tuple(s.get("algorithms", ())),
        meshes=tuple(s.get("meshes", ())),
        mesh_size=int(s.get("mesh_size", 1024)),
        image_meshes=tuple(s.get("image_meshes", ())),
        sizes=tuple(int(x) for x in s.get("sizes", ())),
        threads=int(s.get("threads", 1)),
        scene=str(s.get("scene", "peer-vfray")),
        memory_limit=str(s.get("memory_limit", "16G")),
        max_size={str(k): int(v) for k, v in (s.get("max_size") or {}).items()},
        extra=tuple((str(e["mesh"]), int(e["size"]), tuple(e.get("algorithms") or s.get("algorithms", ())))
                    for e in (s.get("extra") or ())),
        callgrind=CallgrindSettings(
            meshes=tuple(c.get("meshes", ())),
            size=int(c.get("size", 256)),
            algorithms=tuple(c.get("algorithms", ())),
        ),
    )
