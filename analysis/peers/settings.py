"""The config section ``peers`` (configs/schema/config.schema.yaml has every key with its meaning)
and the names of the peers' rows."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

# A peer row's name: the peer and, for VTK, which of its mappers.
AUTHORS = "authors"
VTK_MAPPERS = ("bunyk-preint", "bunyk-linear", "zsweep")
ZSWEEP_ORIG = "zsweep-orig"


def vtk_peer(mapper: str) -> str:
    return f"vtk-{mapper}"


@dataclass(frozen=True)
class AuthorsSettings:
    enabled: bool = True
    source: str | None = None  # else $PEERS_AUTHORS_SOURCE, else a clone where the network allows
    step_cap: int = 0  # 0: no cap (timed builds); the cap is for sizes where a ray loops forever


@dataclass(frozen=True)
class VtkSettings:
    enabled: bool = True
    mappers: tuple[str, ...] = VTK_MAPPERS
    frames: int = 3  # per round: the first (VTK builds its structures then) and the later ones
    frames_per_mapper: Mapping[str, int] = field(default_factory=dict)  # overrides, e.g. {zsweep: 1}
    # A mapper is run only on these datasets, at these sizes and thread counts (absent: all of the
    # stage's); VTK's ZSweep is single-threaded and takes minutes a frame at 512.
    datasets: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    sizes: Mapping[str, tuple[int, ...]] = field(default_factory=dict)
    threads: Mapping[str, tuple[int, ...]] = field(default_factory=dict)


@dataclass(frozen=True)
class ZsweepOrigSettings:
    source: str | None = None


@dataclass(frozen=True)
class PeerSettings:
    datasets: tuple[str, ...] = ()
    sizes: tuple[int, ...] = ()
    threads: tuple[int, ...] = (1,)
    renderers: tuple[str, ...] = ("evfray-fast", "evfray")
    rounds: int = 5
    scene: str = "peer-vfray"
    time_limit_s: float = 900.0  # one run of one peer
    strict: bool = False  # an unavailable peer is an error instead of marked rows
    authors: AuthorsSettings = field(default_factory=AuthorsSettings)
    vtk: VtkSettings = field(default_factory=VtkSettings)
    zsweep_orig: ZsweepOrigSettings = field(default_factory=ZsweepOrigSettings)

    @property
    def enabled(self) -> bool:
        return bool(self.datasets and self.sizes and self.renderers)

    def vtk_mappers_for(self, dataset: str, size: int, threads: int) -> tuple[str, ...]:
        if not self.vtk.enabled:
            return ()
        v = self.vtk
        return tuple(m for m in v.mappers if dataset in v.datasets.get(m, (dataset,))
                     and size in v.sizes.get(m, (size,)) and threads in v.threads.get(m, (threads,)))

    def vtk_frames(self, mapper: str) -> int:
        return int(self.vtk.frames_per_mapper.get(mapper, self.vtk.frames))


def parse(section: Mapping[str, Any] | None, strict: bool = False) -> PeerSettings:
    s = dict(section or {})
    a = dict(s.get("authors") or {})
    v = dict(s.get("vtk") or {})
    z = dict(s.get("zsweep_orig") or {})
    return PeerSettings(
        datasets=tuple(s.get("datasets", ())),
        sizes=tuple(int(x) for x in s.get("sizes", ())),
        threads=tuple(int(x) for x in s.get("threads", (1,))),
        renderers=tuple(s.get("renderers", ("evfray-fast", "evfray"))),
        rounds=int(s.get("rounds", 5)),
        scene=str(s.get("scene", "peer-vfray")),
        time_limit_s=float(s.get("time_limit_s", 900)),
        strict=bool(s.get("strict", strict)),
        authors=AuthorsSettings(enabled=bool(a.get("enabled", True)), source=a.get("source"),
                                step_cap=int(a.get("step_cap", 0))),
        vtk=VtkSettings(enabled=bool(v.get("enabled", True)), mappers=tuple(v.get("mappers", VTK_MAPPERS)),
                        frames=int(v.get("frames", 3)),
                        frames_per_mapper={k: int(n) for k, n in (v.get("frames_per_mapper") or {}).items()},
                        datasets={k: tuple(vals) for k, vals in (v.get("datasets") or {}).items()},
                        sizes={k: tuple(int(x) for x in vals) for k, vals in (v.get("sizes") or {}).items()},
                        threads={k: tuple(int(x) for x in vals) for k, vals in (v.get("threads") or {}).items()}),
        zsweep_orig=ZsweepOrigSettings(source=z.get("source")),
    )
