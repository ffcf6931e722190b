"""The workflow's settings, resolved from the validated config (see configs/schema/config.schema.yaml).

Paths in the config that name inputs (``data_dir``, ``thesis_dir``, ``registry``, ``tetcast``) are
relative to the repository; ``results_dir`` is relative to Snakemake's working directory (the
repository, when run through the Makefile) and is kept relative so that outputs are ordinary
workflow paths.

The data directory is, first found: ``--config data_dir=...`` on the command line, the
``TETCAST_DATA_DIR`` environment variable, the config file's ``data_dir``, ``../shared/datasets``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from analysis import provenance
from analysis.provenance import Provenance
from analysis.registry import Plan, Registry, load_registry, plan_datasets

DATA_DIR_ENV = "TETCAST_DATA_DIR"


@dataclass(frozen=True)
class RenderSettings:
    """Stage "render" (config key ``render``)."""

    datasets: tuple[str, ...] = ()
    synthetic: bool = False
    sizes: tuple[int, ...] = ()
    scene: str = "own"
    threads: int = 1
    memory_limit: str = ""  # tetcast render --memory-limit; empty: tetcast's own default
    figure_algorithm: str = "evfray"
    figure_size: int = 1024
    figure_datasets: tuple[str, ...] = ()


@dataclass(frozen=True)
class BenchSettings:
    """Stage "bench" (config key ``bench``)."""

    binary: Path = Path("build/bin/tetcast-bench")
    repetitions: int = 5
    algorithms: tuple[str, ...] = ()
    datasets: tuple[str, ...] = ()
    sizes: tuple[int, ...] = ()
    subsets: tuple[str, ...] = ("whole",)
    max_size: Mapping[str, int] = field(default_factory=dict)


@dataclass(frozen=True)
class ValgrindSettings:
    """Stage "valgrind" (config key ``valgrind``)."""

    binary: Path = Path("build-cachestudy/bin/tetcast")
    dataset: str = "spx2"
    sizes: tuple[int, ...] = ()
    algorithms: tuple[str, ...] = ("evfray", "evfray-teste")
    subsets: tuple[str, ...] = ("whole", "faces32")
    geometries: tuple[str, ...] = ("thesis", "host")
    skip: tuple[str, ...] = ()
    crosscheck_size: int = 0


@dataclass(frozen=True)
class Settings:
    name: str
    repo: Path
    data_dir: Path
    data_dir_from: str  # which of the sources above chose it
    thesis_dir: Path
    registry: Path
    tetcast: Path
    results: str
    strict: bool
    datasets: tuple[str, ...]
    synthetic: tuple[str, ...]
    tables: tuple[str, ...]
    figures: tuple[str, ...] = ()
    algorithms: tuple[str, ...] = ()
    render: RenderSettings = field(default_factory=lambda: RenderSettings())
    bench: BenchSettings = field(default_factory=lambda: BenchSettings())
    valgrind: ValgrindSettings = field(default_factory=lambda: ValgrindSettings())
    synthetic_rows: bool = False
    budget_note: str = ""

    def result(self, *parts: str) -> str:
        """A path under the results directory, e.g. result("meshes", "blunt.tcm")."""
        return os.path.join(self.results, *parts)

    def log(self, stage: str, rule: str, name: str) -> str:
        return self.result("logs", stage, rule, f"{name}.log")


def _in_repo(repo: Path, value: str) -> Path:
    p = Path(os.path.expanduser(value))
    return p if p.is_absolute() else (repo / p)


def resolve(
    config: Mapping[str, Any],
    repo: str | os.PathLike[str],
    command_line: Mapping[str, Any] | None = None,
    environ: Mapping[str, str] | None = None,
) -> Settings:
    """``config``: validated, with the schema's defaults filled in; ``command_line``: the values given
    with ``--config`` (they win over the environment); ``environ``: default ``os.environ``."""
    repo = Path(repo).resolve()
    command_line = command_line or {}
    environ = os.environ if environ is None else environ
    if "data_dir" in command_line:
        data_dir, source = str(command_line["data_dir"]), "--config data_dir"
    elif environ.get(DATA_DIR_ENV):
        data_dir, source = environ[DATA_DIR_ENV], f"${DATA_DIR_ENV}"
    else:
        data_dir, source = config["data_dir"], "config data_dir"
    return Settings(
        name=config["name"],
        repo=repo,
        data_dir=_in_repo(repo, data_dir).resolve(),
        data_dir_from=source,
        thesis_dir=_in_repo(repo, config["thesis_dir"]).resolve(),
        registry=_in_repo(repo, config["registry"]),
        tetcast=_in_repo(repo, config["tetcast"]),
        results=os.path.normpath(config["results_dir"]),
        strict=bool(config["strict"]),
        datasets=tuple(config["datasets"]),
        synthetic=tuple(config["synthetic"]),
        tables=tuple(config["tables"]),
        **_stage_settings(config, repo),
    )


def _stage_settings(config: Mapping[str, Any], repo: Path) -> dict[str, Any]:
    """The settings of the render, bench, valgrind and analysis stages. The schema fills in their
    defaults; keys absent here (a config that was not validated, as in tests) get the same ones."""
    algorithms = tuple(config.get("algorithms", ()))
    r = config.get("render", {}) or {}
    r_datasets = tuple(r.get("datasets", config.get("datasets", ())))
    fig = r.get("figure", {}) or {}
    render = RenderSettings(
        datasets=r_datasets,
        synthetic=bool(r.get("synthetic", False)),
        sizes=tuple(int(x) for x in r.get("sizes", ())),
        scene=str(r.get("scene", "own")),
        threads=int(r.get("threads", 1)),
        memory_limit=str(r.get("memory_limit", "")),
        figure_algorithm=str(fig.get("algorithm", "evfray")),
        figure_size=int(fig.get("size", 1024)),
        figure_datasets=tuple(fig["datasets"]) if "datasets" in fig else r_datasets,
    )
    b = config.get("bench", {}) or {}
    bench = BenchSettings(
        binary=_in_repo(repo, b.get("binary", "build/bin/tetcast-bench")),
        repetitions=int(b.get("repetitions", 5)),
        algorithms=tuple(b["algorithms"]) if "algorithms" in b else tuple(a for a in algorithms if a != "reference"),
        datasets=tuple(b["datasets"]) if "datasets" in b else r_datasets,
        sizes=tuple(int(x) for x in b["sizes"]) if "sizes" in b else render.sizes,
        subsets=tuple(b.get("subsets", ("whole",))),
        max_size={k: int(v) for k, v in (b.get("max_size") or {}).items()},
    )
    v = config.get("valgrind", {}) or {}
    valgrind = ValgrindSettings(
        binary=_in_repo(repo, v.get("binary", "build-cachestudy/bin/tetcast")),
        dataset=str(v.get("dataset", "spx2")),
        sizes=tuple(int(x) for x in v.get("sizes", ())),
        algorithms=tuple(v.get("algorithms", ("evfray", "evfray-teste"))),
        subsets=tuple(v.get("subsets", ("whole", "faces32"))),
        geometries=tuple(v.get("geometries", ("thesis", "host"))),
        skip=tuple(v.get("skip", ())),
        crosscheck_size=int(v.get("crosscheck_size", 0)),
    )
    a = config.get("analysis", {}) or {}
    return {
        "figures": tuple(config.get("figures", ())),
        "algorithms": algorithms,
        "render": render,
        "bench": bench,
        "valgrind": valgrind,
        "synthetic_rows": bool(a.get("synthetic_rows", False)),
        "budget_note": " ".join(str(a.get("budget_note", "")).split()),
    }


@dataclass(frozen=True)
class Context:
    """Everything a stage's rules need: the settings, the dataset registry and the dataset plan.
    Made once per Snakemake run (rules/common.smk) and passed to the stage modules' functions."""

    settings: Settings
    registry: Registry
    plan: Plan

    def provenance(self, dataset_sha256: str) -> Provenance:
        """Provenance of a result made now by this run."""
        s = self.settings
        return provenance.collect(s.repo, s.name, s.tetcast, dataset_sha256)

    def notices(self) -> list[str]:
        """What the run should tell its user before it starts."""
        s = self.settings
        out = [f"data directory {s.data_dir} (from {s.data_dir_from})"] if s.datasets else []
        return out + [f"skipping {n}" for n in self.plan.skipped.values()]


def load_context(
    config: Mapping[str, Any],
    repo: str | os.PathLike[str],
    command_line: Mapping[str, Any] | None = None,
    environ: Mapping[str, str] | None = None,
) -> Context:
    """Raises registry.DatasetError for an unknown dataset, a bad registry, or (strict mode) a
    dataset whose raw files are absent."""
    s = resolve(config, repo, command_line, environ)
    reg = load_registry(s.registry)
    for name in s.datasets:
        reg[name]
    _check_stage_datasets(s)
    return Context(settings=s, registry=reg, plan=plan_datasets(reg, s.datasets, s.data_dir, s.strict))


def _check_stage_datasets(s: Settings) -> None:
    """A stage can only use meshes the prepare stage makes: datasets of ``datasets`` and synthetic
    meshes of ``synthetic``."""
    from analysis.registry import DatasetError

    known = set(s.datasets)
    for key, names in (
        ("render.datasets", s.render.datasets),
        ("render.figure.datasets", s.render.figure_datasets),
        ("bench.datasets", s.bench.datasets),
    ):
        bad = [n for n in names if n not in known]
        if bad:
            raise DatasetError(f"config {s.name}: {key} has {', '.join(bad)}, which `datasets` does not list")
    v = s.valgrind
    if v.sizes:
        synth = v.dataset.removeprefix("synth-")
        if not (v.dataset in known or (v.dataset.startswith("synth-") and synth in s.synthetic)):
            raise DatasetError(
                f"config {s.name}: valgrind.dataset {v.dataset} is neither in `datasets` nor a synthetic mesh of `synthetic`"
            )
