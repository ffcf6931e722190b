"""The paper refers to a generated table through \\tctableref, so that a table the config does not make
shows as a marked gap (\\tcgap) with its reason, never as the "??" of a \\ref to a missing label."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from analysis import paper_numbers

PAPER = Path(__file__).resolve().parents[2] / "paper"


def _sources() -> list[Path]:
    return [PAPER / "tetcast.tex", *sorted((PAPER / "sections").glob("*.tex"))]


def test_no_section_refers_to_a_table_label_directly():
    direct = [f"{p.name}: {m.group(0)}" for p in _sources() for m in re.finditer(r"\\ref\{tab:[^}]*\}", p.read_text())]
    assert direct == [], "use \\tctableref{<table>} so that a table the run did not make is a marked gap"


def test_the_performance_section_refers_to_its_table_through_the_gap_aware_macro():
    assert r"\tctableref{performance_summary}" in (PAPER / "sections" / "performance.tex").read_text()


def _numbers_without_performance(tmp_path: Path) -> Path:
    results = tmp_path / "results"
    (results / "tables").mkdir(parents=True)
    out = tmp_path / "build" / "numbers.tex"
    paper_numbers.write(results, [], [], out)
    return out


def test_numbers_of_a_config_without_performance_stage_mark_its_table_missing(tmp_path):
    text = _numbers_without_performance(tmp_path).read_text()
    assert r"\tcunsettable{performance_summary}{Performance on the authors' scene}{not in the results: run" in text
    assert r"\tcsettable{performance_summary}" not in text


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="TeX Live is not installed (make bootstrap-paper)")
def test_a_reference_to_a_missing_table_typesets_as_a_gap_not_as_question_marks(tmp_path):
    numbers = _numbers_without_performance(tmp_path)
    doc = tmp_path / "build" / "probe.tex"
    doc.write_text(
        "\\documentclass{article}\\usepackage{xcolor}\\usepackage{graphicx}\n"
        "\\input{tetcast-macros}\\input{numbers}\n"
        "\\begin{document}\n"
        "\\makeatletter\\typeout{PROBE:\\ifcsname tc@r@performance_summary\\endcsname gap\\else table\\fi}\\makeatother\n"
        "See \\tctableref{performance_summary}.\n"
        "\\end{document}\n"
    )
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", doc.name], cwd=numbers.parent,
                          env={"PATH": "/usr/bin:/bin", "TEXINPUTS": f"{numbers.parent}:{PAPER}:"},
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    log = (numbers.parent / "probe.log").read_text(errors="replace")
    assert proc.returncode == 0, log[-2000:]
    assert "PROBE:gap" in log
    assert "undefined" not in log.lower()
