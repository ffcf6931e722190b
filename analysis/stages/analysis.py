"""Stage "analysis" (rules/analysis.smk): the thesis's tables 7.2-7.5, 8.2, 8.3, the EVF-Ray
against Teste summary, the memory and miss-rate tables, the claims table and the figures, from the
other stages' results.

Outputs, under the results directory:
  tables/<table>.{csv,md,tex}     table_7_2 ... table_7_5, table_8_1 ... table_8_3, evf_vs_teste,
                                  memory, miss_rates, claims
  figures/<figure>.{pdf,png}      fig_7_1, fig_7_2, fig_8_1 ... fig_8_7, fig_time
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from analysis import claims, evf_vs_teste, figures, measured, memory_table, miss_rates, table_8_1, table_8_x, table_relative
from analysis.provenance import not_applicable
from analysis.stages import bench, prepare, render, valgrind
from analysis.workflow import Context

RELATIVE = tuple(table_relative.SPECS)
CACHE = ("table_8_2", "table_8_3")
ANALYSIS_TABLES = (*RELATIVE, "table_8_1", *CACHE, "evf_vs_teste", "memory", "miss_rates", "claims")
FIGURE_EXT = ("pdf", "png")


def table_outputs(ctx: Context, table: str) -> dict[str, str]:
    return {e: ctx.settings.result("tables", f"{table}.{e}") for e in ("csv", "md", "tex")}


def figure_outputs(ctx: Context, figure: str) -> dict[str, str]:
    return {e: ctx.settings.result("figures", f"{figure}.{e}") for e in FIGURE_EXT}


def targets(ctx: Context) -> list[str]:
    s = ctx.settings
    out = [p for t in s.tables if t in ANALYSIS_TABLES for p in table_outputs(ctx, t).values()]
    return out + [p for f in s.figures for p in figure_outputs(ctx, f).values()]


# --- inputs ----------------------------------------------------------------------------------------


def metric_files(ctx: Context) -> list[str]:
    return [render.metrics_path(ctx, *c) for c in render.cases(ctx)]


def bench_files(ctx: Context) -> list[str]:
    return [bench.result_path(ctx, *c) for c in bench.cases(ctx)]


def valgrind_files(ctx: Context) -> list[str]:
    return [valgrind.stem(ctx, *c) + ".json" for c in valgrind.cases(ctx)] if valgrind.targets(ctx) else []


def measurement_inputs(ctx: Context) -> dict[str, list[str]]:
    return {"metrics": metric_files(ctx), "bench": bench_files(ctx)}


def claims_inputs(ctx: Context) -> dict[str, str]:
    """Every table of the run the claims read: the analysis stage's and Table 7.1 (the face counts)."""
    names = (*ANALYSIS_TABLES, "table_7_1")
    return {t: table_outputs(ctx, t)["csv"] for t in ctx.settings.tables if t in names and t != "claims"}


def figure_inputs(ctx: Context, figure: str) -> dict[str, list[str]]:
    if figure in ("fig_7_1", "fig_time"):
        return measurement_inputs(ctx)
    if figure == "fig_7_2":
        return {"images": [render.figure_path(ctx, m) for m in render.figure_meshes(ctx)]}
    if figure in ("fig_8_1", "fig_8_2"):
        return {"valgrind": valgrind_files(ctx)}
    return {**measurement_inputs(ctx), "valgrind": valgrind_files(ctx)}


# --- helpers ---------------------------------------------------------------------------------------


def _load_json(path: str) -> dict[str, Any]:
    return measured.load_json(path)


def _measured(input: Any) -> pd.DataFrame:
    return measured.load(list(input.metrics), list(input.bench))


def _rows(ctx: Context) -> list[tuple[str, int]]:
    s = ctx.settings
    names = list(s.render.datasets)
    if s.synthetic_rows and s.render.synthetic:
        names += [prepare.SYNTH_PREFIX + x for x in s.synthetic]
    return [(d, z) for d in names for z in s.render.sizes]


def _thesis_names(ctx: Context) -> dict[str, str | None]:
    return {n: (ctx.registry[n].thesis_table_7_1 if n in ctx.registry else None) for n in ctx.settings.render.datasets}


def _run_provenance(ctx: Context) -> Any:
    return ctx.provenance(not_applicable("one row per dataset; see each row"))


def _valgrind_runs(ctx: Context, files: list[str]) -> dict[tuple[str, int, str, str], dict[str, Any]]:
    runs = {}
    for p in files:
        r = _load_json(p)
        runs[(r["algorithm"], int(r["size"]), r["subset"], r["geometry"])] = r
    return runs


def _valgrind_missing(ctx: Context) -> dict[str, str]:
    out = dict(valgrind.skipped_cases(ctx))
    v = ctx.settings.valgrind
    if v.dataset in ctx.plan.skipped:
        for a in v.algorithms:
            for sub in v.subsets:
                for g in v.geometries:
                    out[f"{a}/{sub}/{g}"] = f"{v.dataset} not prepared: {ctx.plan.reasons[v.dataset]}"
    if not v.sizes:
        for a in ("evfray", "evfray-teste"):
            for sub in ("whole", "faces32"):
                for g in ("thesis", "host"):
                    out.setdefault(f"{a}/{sub}/{g}", f"config {ctx.settings.name} runs no Valgrind (valgrind.sizes is empty)")
    return out


def _times(ctx: Context, input: Any) -> pd.DataFrame:
    """Frame times of every measured case and subset: bench medians and single render frames."""
    b = measured.bench_times(list(input.bench))
    b["source"] = [f"bench median of {n}" for n in b["repetitions"]]
    m = measured.load(list(input.metrics))
    m = m.assign(subset="whole", source="render: one frame")[["mesh", "algorithm", "size", "subset", "time_s", "source"]]
    b = b[["mesh", "algorithm", "size", "subset", "time_s", "source"]]
    return pd.concat([b, m], ignore_index=True)


def _log(log: Any, df: pd.DataFrame) -> None:
    from analysis import atomic

    atomic.write_text(log[0], df.to_string() + "\n")


# --- jobs ------------------------------------------------------------------------------------------


def relative_table_job(ctx: Context, table: str, input: Any, output: Any, log: Any) -> None:
    spec = table_relative.SPECS[table]
    df = table_relative.build(
        spec, _measured(input), _rows(ctx), _thesis_names(ctx), render.missing_datasets(ctx),
        ctx.settings.thesis_dir / spec.thesis_file, _run_provenance(ctx), ctx.settings.algorithms,
    )  # fmt: skip
    table_relative.write(spec, df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def cache_table_job(ctx: Context, table: str, input: Any, output: Any, log: Any) -> None:
    v = ctx.settings.valgrind
    runs = {(z, g): r for (a, z, sub, g), r in _valgrind_runs(ctx, list(input.valgrind)).items() if a == "evfray" and sub == "whole"}
    miss = _valgrind_missing(ctx)
    missing = {(z, g): miss.get(f"evfray/whole/{g}", "no run") for z in v.sizes for g in ("thesis", "host")}
    sizes = list(v.sizes) or [512]
    df = table_8_x.build(table, runs, sizes, v.geometries, ctx.settings.thesis_dir / table_8_x.THESIS_FILE[table],
                         missing, _run_provenance(ctx))  # fmt: skip
    table_8_x.write(table, df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def table_8_1_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    v = ctx.settings.valgrind
    runs = _valgrind_runs(ctx, list(input.valgrind))
    key = next((k for k in sorted(runs, key=lambda k: k[1]) if k[0] == "evfray" and k[2] == "whole" and k[3] == "thesis"), None)
    why = _valgrind_missing(ctx).get("evfray/whole/thesis", "no Callgrind run of EVF-Ray, whole volume, thesis geometry")
    label = f"evfray {v.dataset} {key[1]} whole thesis" if key else ""
    df = table_8_1.build(ctx.settings.thesis_dir / "table_8_1_events.csv", runs.get(key) if key else None, label, why,
                         _run_provenance(ctx))  # fmt: skip
    table_8_1.write(df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def evf_vs_teste_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    df = _evf_vs_teste(ctx, input)
    evf_vs_teste.write(df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def _evf_vs_teste(ctx: Context, input: Any) -> pd.DataFrame:
    v = ctx.settings.valgrind
    time_sizes = sorted(set(ctx.settings.bench.sizes) | set(ctx.settings.render.sizes))
    return evf_vs_teste.build(
        _valgrind_runs(ctx, list(input.valgrind)), _times(ctx, input), v.dataset, list(v.sizes), list(v.subsets),
        list(v.geometries), time_sizes, _valgrind_missing(ctx), _run_provenance(ctx),
    )  # fmt: skip


def memory_table_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    expected = [(d, a, z) for d, z in _rows(ctx) for a in ctx.settings.algorithms]
    df = memory_table.build(list(input.metrics), list(input.bench), expected, render.missing_datasets(ctx),
                            _run_provenance(ctx))  # fmt: skip
    memory_table.write(df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def miss_rates_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    v = ctx.settings.valgrind
    algorithms = list(v.algorithms) or list(valgrind.ALGORITHMS)
    df = miss_rates.build(_valgrind_runs(ctx, list(input.valgrind)), algorithms, list(v.sizes), list(v.geometries),
                          _valgrind_missing(ctx), _run_provenance(ctx))  # fmt: skip
    miss_rates.write(df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def claims_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    t = {name: pd.read_csv(path) for name, path in dict(input).items()}
    df = claims.build(t, _run_provenance(ctx), ctx.settings.name)
    claims.write(df, str(output.csv)[: -len(".csv")])
    _log(log, df)


def figure_job(ctx: Context, figure: str, input: Any, output: Any, log: Any) -> None:
    s = ctx.settings
    stem = str(output.pdf)[: -len(".pdf")]
    if figure == "fig_7_1":
        mesh = "spx2" if "spx2" in render.render_meshes(ctx) else (render.render_meshes(ctx) or ["spx2"])[0]
        figures.fig_7_1(_measured(input), mesh, s.algorithms, stem)
    elif figure == "fig_time":
        figures.fig_time(_measured(input), render.render_meshes(ctx), s.algorithms, stem)
    elif figure == "fig_7_2":
        images = dict(zip(render.figure_meshes(ctx), input.images))
        missing = {d: ctx.plan.reasons.get(d, "not prepared") for d in s.render.figure_datasets if d not in images}
        figures.fig_7_2(images, missing, stem)
    elif figure in ("fig_8_1", "fig_8_2"):
        table = "table_8_2" if figure == "fig_8_1" else "table_8_3"
        runs = {(z, g): r for (a, z, sub, g), r in _valgrind_runs(ctx, list(input.valgrind)).items() if a == "evfray" and sub == "whole"}
        df = table_8_x.build(table, runs, list(s.valgrind.sizes) or [512], s.valgrind.geometries, None, {}, _run_provenance(ctx))
        metric = table_8_x.EVENT[table][0]
        figures.fig_functions(df, metric, s.valgrind.dataset, stem)
    else:
        subset, quantity = figures.DIFFERENCE_FIGURES[figure]
        figures.fig_difference(_evf_vs_teste(ctx, input), subset, quantity, s.valgrind.dataset, stem)
    from analysis import atomic

    atomic.write_text(log[0], f"{figure}: wrote {stem}.pdf and .png\n")

