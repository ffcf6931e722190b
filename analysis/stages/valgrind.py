"""Stage "valgrind" (rules/valgrind.smk): the cache study of thesis chapter 8. Callgrind with cache
simulation runs the cache-study build (EVF-Ray's steps as separate functions, -O2 -g1) once per
(algorithm, size, subset, cache geometry).

One run gives both references of the thesis's tables: collection is switched on by entering
``main`` and by the renderer's ``Render`` (``--toggle-collect`` twice). tetcast itself toggles
collection around the frame (so that ``--collect-atstart=no`` alone measures the frame), and the
three toggles nest to "on" for the whole of ``main``. Callgrind also dumps its counts on entering
the PAPI start and stop that tetcast calls right around the frame (Callgrind applies one option per
function, so Render itself keeps its toggle), so the run's parts are: before the frame, the frame
(with PAPI's start), after it. The sum
of the parts' totals is the program's ("Main"); the per-function costs come from the frame's part
only, because the 32-face subset is chosen before the frame by tracing every visible face with the
same functions (VF, CmpNxFc, ...), which must not count as the frame's.

Outputs, under the results directory:
  valgrind/<mesh>/<algorithm>-<size>-<subset>-<geometry>.json          per-function costs of the thesis's
                                                                       functions, totals, the simulated
                                                                       geometry, provenance
  valgrind/<mesh>/<algorithm>-<size>-<subset>-<geometry>.callgrind.gz  Callgrind's own output
"""

from __future__ import annotations

import gzip
import json
import re
import shutil
from pathlib import Path
from typing import Any

from analysis import atomic, callgrind
from analysis.stages import prepare, render
from analysis.workflow import Context

# Chapter 8's Core 2 Duo (../shared/thesis/hardware.md): size, associativity, line.
THESIS_GEOMETRY = {"I1": "32768,8,64", "D1": "32768,8,64", "LL": "4194304,16,64"}
# Callgrind's function patterns: a leading "*" (its matching of "(anonymous namespace)" in
# --dump-before fails otherwise); the full signature, so that Render's lambdas do not match.
RENDER_FUNCTION = "*Renderer<*>::Render(tetcast::FrameInput const&, tetcast::Image&, tetcast::FrameStats&)"
# tetcast render calls these just before and just after the frame (cpp/src/run/measured_frame.cpp).
FRAME_START = "tetcast::PapiCounters::Start()"
FRAME_END = "tetcast::PapiCounters::Stop()"
# Template arguments may nest (ME-Ray's is MeRayFamilyRenderer<float, ...CreatedFaces<float> >).
RENDER_RE = re.compile(r"::\w*Renderer<.*>::Render\(tetcast::FrameInput const&, tetcast::Image&, tetcast::FrameStats&\)$")
# VF (the rendering core) and the ray walk it runs are the thesis's vfRay; their self costs are VFSelf.
VF_RE = re.compile(r"^void tetcast::evf::Kernel<[^>]*>::VF<")
WALK_RE = re.compile(r"tetcast::evf::Kernel<[^>]*>::Walk<")
# The thesis's steps, in the order of its Tables 8.2 and 8.3 (then the two it does not print).
STEPS = ("TFIZ", "CVFC", "CmpNxFc", "FCBT", "CmpFc", "RdFc", "CPxInF", "BBox", "CmT", "RGB", "ClnBf", "PVF", "CZS")
TABLE_FUNCTIONS = ("VFincl", "VFSelf", *STEPS[:11])
EVENTS = ("Ir", "Dr", "Dw", "I1mr", "D1mr", "D1mw", "ILmr", "DLmr", "DLmw", "Bc", "Bcm", "Bi", "Bim")


def step_re(name: str) -> re.Pattern[str]:
    return re.compile(rf"(?:^|[ :])tetcast::(?:evf::)?{name}(?:<[^>]*>)?\(")


# The thesis's functions exist only in EVF-Ray's kernel (and Teste's); the other renderers a run may
# add (VF-Ray and ME-Ray, for the miss rates the thesis compares in section 7.4) give the frame's and
# the program's totals, over the whole volume (the 32-face subset is the VF family's scene key).
FUNCTION_ALGORITHMS = ("evfray", "evfray-teste")
ALGORITHMS = (*FUNCTION_ALGORITHMS, "vfray", "meray")


def subsets_of(ctx: Context, algorithm: str) -> list[str]:
    subs = ctx.settings.valgrind.subsets
    return list(subs) if algorithm in FUNCTION_ALGORITHMS else [x for x in subs if x == "whole"]


def cases(ctx: Context) -> list[tuple[str, str, int, str, str]]:
    v = ctx.settings.valgrind
    return [
        (v.dataset, a, z, sub, g)
        for a in v.algorithms
        for z in v.sizes
        for sub in subsets_of(ctx, a)
        for g in v.geometries
        if f"{a}/{sub}/{g}" not in v.skip
    ]


def skipped_cases(ctx: Context) -> dict[str, str]:
    v = ctx.settings.valgrind
    return {k: f"left out by valgrind.skip in config {ctx.settings.name} (time budget)" for k in v.skip}


def stem(ctx: Context, mesh: str, algorithm: str, size: int, subset: str, geometry: str) -> str:
    return ctx.settings.result("valgrind", mesh, f"{algorithm}-{size}-{subset}-{geometry}")


def targets(ctx: Context) -> list[str]:
    if ctx.settings.valgrind.dataset in ctx.plan.skipped:
        return []
    return [stem(ctx, *c) + ".json" for c in cases(ctx)]


def valgrind_inputs(ctx: Context, wildcards: Any) -> dict[str, str]:
    return mesh_inputs(ctx, wildcards.mesh)


def mesh_inputs(ctx: Context, mesh: str) -> dict[str, str]:
    return prepare.tool_and_mesh_inputs(ctx, ctx.settings.valgrind.binary, mesh)


def command(binary: str, mesh: str, algorithm: str, size: int, subset: str, geometry: str, out: str, scene: str) -> list[str]:
    cmd = ["valgrind", "--tool=callgrind", "--cache-sim=yes", "--branch-sim=yes",
           "--toggle-collect=main", f"--toggle-collect={RENDER_FUNCTION}", f"--dump-before={FRAME_START}",
           f"--dump-before={FRAME_END}", f"--callgrind-out-file={out}"]  # fmt: skip
    if geometry == "thesis":
        cmd += [f"--{k}={v}" for k, v in THESIS_GEOMETRY.items()]
    cmd += [binary, "render", "--mesh", mesh, "--algorithm", algorithm, "--size", str(size), "--threads", "1",
            "--quiet", *render.scene_args(scene)]  # fmt: skip
    if subset == "faces32":
        cmd += ["--set", render.FACES32]
    return cmd


def parts(out: Path) -> list[Path]:
    """The files of one run with dumps: ``out.1``, ``out.2``, ... and the final ``out``."""
    numbered = sorted(out.parent.glob(out.name + ".*"), key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else -1)
    return [p for p in numbered if p.suffix[1:].isdigit()] + ([out] if out.exists() else [])


def frame_part(datas: list[callgrind.ProfileData]) -> callgrind.ProfileData:
    """The part that holds the frame: the one where Render's inclusive instruction count is largest."""
    best, best_ir = None, -1
    for d in datas:
        t = callgrind.function_table(d)
        if t.empty:
            continue
        ir = int(t[t["function"].str.contains(RENDER_RE)]["incl_Ir"].sum())
        if ir > best_ir:
            best, best_ir = d, ir
    if best is None or best_ir <= 0:
        raise ValueError("no part of the Callgrind output holds the renderer's Render")
    return best


def summarize(data: callgrind.ProfileData, main_totals: dict[str, int] | None = None, functions: bool = True) -> dict[str, Any]:
    """The thesis's functions from a parsed run (or its frame part): {label: {"incl": {event: n},
    "self": {...}, "calls": n}} for VFincl, VFSelf, every step, Frame (the renderer's Render) and Main
    (``main_totals``, default the data's own totals). ``functions`` false (a renderer other than
    EVF-Ray's kernel): Frame and Main only."""
    table = callgrind.function_table(data)
    events = [e for e in data.events]

    def pick(mask: Any) -> dict[str, Any]:
        rows = table[mask]
        return {
            "incl": {e: int(rows[f"incl_{e}"].sum()) for e in events},
            "self": {e: int(rows[f"self_{e}"].sum()) for e in events},
            "calls": int(rows["calls"].sum()),
            "matched": sorted(rows["function"].str.slice(0, 120).tolist()),
        }

    names = table["function"]
    out: dict[str, Any] = {}
    tot = callgrind.totals(data) if main_totals is None else main_totals
    main = {"incl": {e: int(tot.get(e, 0)) for e in events}, "self": {}, "calls": 1, "matched": ["totals"]}
    if not functions:
        out["Frame"] = pick(names.str.contains(RENDER_RE))
        if out["Frame"]["calls"] == 0 and not out["Frame"]["matched"]:
            raise ValueError("no renderer's Render in the Callgrind output")
        out["Main"] = main
        return out
    vf = pick(names.str.contains(VF_RE))
    walk = pick(names.str.contains(WALK_RE))
    if vf["calls"] == 0 and not vf["matched"]:
        raise ValueError("no EVF-Ray VF function in the Callgrind output: is this the cache-study build?")
    out["VFincl"] = {"incl": vf["incl"], "self": vf["self"], "calls": vf["calls"], "matched": vf["matched"]}
    vf_self = {e: vf["self"][e] + walk["self"][e] for e in events}
    out["VFSelf"] = {"incl": vf_self, "self": vf_self, "calls": vf["calls"], "matched": vf["matched"] + walk["matched"]}
    for s in STEPS:
        out[s] = pick(names.str.contains(step_re(s)))
    out["Frame"] = pick(names.str.contains(RENDER_RE))
    if out["Frame"]["incl"].get("Ir", 0) < vf["incl"].get("Ir", 0):
        raise ValueError("VF costs more than the frame: the data holds VF calls from outside Render "
                         "(pass the frame's part of a run with dumps)")  # fmt: skip
    out["Main"] = main
    return out


def valgrind_job(ctx: Context, wildcards: Any, input: Any, output: Any, log: Any) -> None:
    s = ctx.settings
    open(log[0], "w").close()
    with atomic.atomic_path(output.raw) as tmp_raw, atomic.atomic_path(output.json) as tmp_json:
        plain = tmp_raw.with_name(tmp_raw.name + ".out")
        try:
            cmd = command(str(s.valgrind.binary), input.mesh, wildcards.algorithm, int(wildcards.size),
                          wildcards.subset, wildcards.geometry, str(plain), s.render.scene)  # fmt: skip
            render.run_logged(cmd, log[0])
            files = parts(plain)
            datas = [callgrind.parse(p) for p in files]
            main_totals: dict[str, int] = {}
            for d in datas:
                for e, n in callgrind.totals(d).items():
                    main_totals[e] = main_totals.get(e, 0) + int(n)
            data = frame_part(datas)
            record = {
                "schema": "tetcast-valgrind/1",
                "mesh": wildcards.mesh,
                "algorithm": wildcards.algorithm,
                "size": int(wildcards.size),
                "subset": wildcards.subset,
                "geometry": wildcards.geometry,
                "simulated": callgrind.simulated_geometry(data),
                "events": data.events,
                "functions": summarize(data, main_totals, wildcards.algorithm in FUNCTION_ALGORITHMS),
                "parts": len(files),
                "command": " ".join(cmd),
                "provenance": ctx.provenance(render.dataset_sha(input)).as_dict(),
            }
            with gzip.open(tmp_raw, "wb") as dst:
                for p in files:  # the parts one after the other, as callgrind_annotate reads them
                    with open(p, "rb") as src:
                        shutil.copyfileobj(src, dst)
        finally:
            for p in parts(plain):
                p.unlink(missing_ok=True)
        atomic.write_text(tmp_json, json.dumps(record, indent=2) + "\n")


# --- cross-check of the one-run method -------------------------------------------------------------

# The frame's costs by the two methods differ by the few instructions of the toggles themselves.
CROSSCHECK_SLACK = 64


def crosscheck_path(ctx: Context) -> str:
    v = ctx.settings.valgrind
    return ctx.settings.result("valgrind", v.dataset, f"crosscheck-{v.crosscheck_size}.csv")


def crosscheck_targets(ctx: Context) -> list[str]:
    v = ctx.settings.valgrind
    if not v.crosscheck_size or v.dataset in ctx.plan.skipped:
        return []
    return [crosscheck_path(ctx)]


def crosscheck_inputs(ctx: Context) -> dict[str, str]:
    v = ctx.settings.valgrind
    inputs = mesh_inputs(ctx, v.dataset)
    inputs["one_run"] = stem(ctx, v.dataset, "evfray", v.crosscheck_size, "whole", "thesis") + ".json"
    return inputs


def compare_frames(one_run: dict[str, int], frame_only: dict[str, int], slack: int = CROSSCHECK_SLACK) -> list[dict[str, Any]]:
    """Per event: the frame's cost by the one-run method (Render inclusive) and by collection limited
    to the frame (--collect-atstart=no), and whether they agree within ``slack`` events."""
    rows = []
    for e in sorted(set(one_run) | set(frame_only)):
        a, b = int(one_run.get(e, 0)), int(frame_only.get(e, 0))
        rows.append({"event": e, "one_run_frame": a, "frame_only": b, "difference": a - b, "agrees": abs(a - b) <= slack})
    return rows


def crosscheck_job(ctx: Context, input: Any, output: Any, log: Any) -> None:
    import pandas as pd

    v = ctx.settings.valgrind
    open(log[0], "w").close()
    with open(input.one_run, encoding="utf-8") as f:
        one = json.load(f)["functions"]["Frame"]["incl"]
    with atomic.atomic_path(output[0]) as tmp:
        out = tmp.with_name(tmp.name + ".out")
        try:
            cmd = ["valgrind", "--tool=callgrind", "--cache-sim=yes", "--branch-sim=yes", "--collect-atstart=no",
                   *[f"--{k}={x}" for k, x in THESIS_GEOMETRY.items()], f"--callgrind-out-file={out}",
                   str(v.binary), "render", "--mesh", input.mesh, "--algorithm", "evfray", "--size",
                   str(v.crosscheck_size), "--threads", "1", "--quiet", *render.scene_args(ctx.settings.render.scene)]  # fmt: skip
            render.run_logged(cmd, log[0])
            frame_only = callgrind.totals(callgrind.parse(out))
        finally:
            out.unlink(missing_ok=True)
        df = pd.DataFrame(compare_frames(one, frame_only))
        df.to_csv(tmp, index=False)
    bad = df[~df["agrees"]]
    with open(log[0], "a", encoding="utf-8") as f:
        f.write(df.to_string() + "\n")
    if not bad.empty:
        raise RuntimeError(f"{output[0]}: the one-run method's frame differs from the frame-only run in "
                           f"{', '.join(bad['event'])} (see {log[0]})")  # fmt: skip
