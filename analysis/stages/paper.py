"""Stage "paper" (rules/paper.smk): paper/tetcast.tex built to PDF with latexmk, its numbers from
the results (analysis/paper_numbers.py).

Config key ``paper`` (configs/schema/config.schema.yaml): ``build`` (default false: the CI config
needs no TeX Live) and ``dir``, the build directory relative to the repository (default
paper/build). Outputs there:
  numbers.tex    the numbers, tables and figures of the run, or the reason each one is missing
  tetcast.pdf    the paper (written when complete; latexmk's own files are in latex/ beside it)

The paper depends only on the tables and figures the config produces; the ones it does not are
marked gaps in the PDF ("not measured in this config").
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from analysis import atomic, paper_numbers
from analysis.stages import prepare, valgrind
from analysis.workflow import Context

MAIN = "tetcast.tex"
PAPER_PACKAGES = "scripts/debian-packages-paper.txt"


@dataclass(frozen=True)
class PaperSettings:
    build: bool
    build_dir: Path
    source_dir: Path

    @property
    def numbers(self) -> str:
        return str(self.build_dir / "numbers.tex")

    @property
    def pdf(self) -> str:
        return str(self.build_dir / "tetcast.pdf")


def settings(config: Mapping[str, Any], repo: str | os.PathLike[str]) -> PaperSettings:
    p = config.get("paper") or {}
    build_dir = Path(p.get("dir", "paper/build"))
    if not build_dir.is_absolute():
        build_dir = Path(repo) / build_dir
    return PaperSettings(build=bool(p.get("build", False)), build_dir=build_dir, source_dir=Path(repo) / "paper")


def targets(ctx: Context, paper: PaperSettings) -> list[str]:
    return [paper.numbers, paper.pdf] if paper.build else []


def sources(paper: PaperSettings) -> list[str]:
    return sorted(str(p) for p in paper.source_dir.rglob("*.tex") if paper.build_dir not in p.parents)


def table_files(ctx: Context, ext: str) -> list[str]:
    """The config's tables, and the optional ones (paper_numbers.OPTIONAL_TABLES) already in the results."""
    own = [ctx.settings.result("tables", f"{t}.{ext}") for t in ctx.settings.tables]
    optional = [ctx.settings.result("tables", f"{t}.{ext}") for t in paper_numbers.OPTIONAL_TABLES
                if t not in ctx.settings.tables]
    return own + [p for p in optional if os.path.isfile(p)]


def figure_files(ctx: Context) -> list[str]:
    return [ctx.settings.result("figures", f"{f}.pdf") for f in ctx.settings.figures]


def numbers_inputs(ctx: Context) -> dict[str, list[str]]:
    # numbers.tex says which figures exist: written before them, it would mark them missing
    return {
        "tables": table_files(ctx, "csv"),
        "figures": figure_files(ctx),
        "infos": [p for p in prepare.targets(ctx) if p.endswith(".info.json")],
        "valgrind": valgrind.targets(ctx),
    }


def paper_inputs(ctx: Context, paper: PaperSettings) -> dict[str, Any]:
    return {
        "numbers": paper.numbers,
        "tables": table_files(ctx, "tex"),
        "figures": figure_files(ctx),
        "sources": sources(paper),
    }


def numbers_job(ctx: Context, output: Any, log: Any) -> None:
    s = ctx.settings
    out = paper_numbers.write(Path(s.results), s.tables, s.figures, Path(output[0]))
    with open(log[0], "w", encoding="utf-8") as f:
        f.write(f"wrote {out} from {s.results} (tables: {', '.join(s.tables) or 'none'}; "
                f"figures: {', '.join(s.figures) or 'none'})\n")


def latexmk_command(paper: PaperSettings) -> list[str]:
    return ["latexmk", "-pdf", "-g", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
            f"-outdir={paper.build_dir / 'latex'}", MAIN]  # fmt: skip


def paper_job(paper: PaperSettings, log: Any) -> None:
    """latexmk in paper/, finding numbers.tex in the build directory; the PDF is copied into place
    only when LaTeX succeeded."""
    if shutil.which("latexmk") is None:
        raise RuntimeError(f"latexmk not found: install TeX Live with `make bootstrap-paper` ({PAPER_PACKAGES})")
    cmd = latexmk_command(paper)
    env = dict(os.environ, TEXINPUTS=f"{paper.build_dir}{os.pathsep}{paper.source_dir}{os.pathsep}")
    with open(log[0], "w", encoding="utf-8") as f:
        f.write("$ " + " ".join(cmd) + f"  (in {paper.source_dir}, TEXINPUTS={env['TEXINPUTS']})\n")
        f.flush()
        proc = subprocess.run(cmd, cwd=paper.source_dir, env=env, stdout=f, stderr=subprocess.STDOUT)
    built = paper.build_dir / "latex" / "tetcast.pdf"
    if proc.returncode != 0 or not built.is_file():
        raise RuntimeError(
            f"latexmk failed (exit {proc.returncode}); see {log[0]} and {paper.build_dir / 'latex' / 'tetcast.log'}"
        )
    with atomic.atomic_path(paper.pdf) as tmp:
        shutil.copyfile(built, tmp)
