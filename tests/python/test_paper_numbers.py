"""analysis.paper_numbers: the paper's numbers.tex from small recorded results."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from analysis.paper_numbers import NOT_IN_CONFIG, Missing, collect, main, to_tex

PROV = "git_commit,git_dirty,config,dataset_sha256,compiler,cpu,date"
PROV_ROW = "{commit},false,default,n/a: x,GNU 12.2.0,Test CPU,{date}"


def _results(root: Path) -> Path:
    t = root / "tables"
    t.mkdir(parents=True)
    commit = "0123456789abcdef0123456789abcdef01234567"
    (t / "evf_vs_teste.csv").write_text(
        f"subset,geometry,size,quantity,evfray,teste,difference,difference_pct,thesis_pct,{PROV}\n"
        f"whole,thesis,512,D1mr,100,2,98,98.0,99.97,{PROV_ROW.format(commit=commit, date='2026-01-01T00:00:00Z')}\n"
        f"whole,thesis,1024,D1mr,100,1,99,99.0,99.97,{PROV_ROW.format(commit=commit, date='2026-01-02T00:00:00Z')}\n"
        f"whole,-,512,time,1.0,0.4,0.6,60.0,68.43,{PROV_ROW.format(commit=commit, date='2026-01-01T00:00:00Z')}\n"
        f"whole,-,1024,time,,,,,68.43,{PROV_ROW.format(commit=commit, date='2026-01-01T00:00:00Z')}\n"
    )
    (t / "evf_vs_teste.tex").write_text("\\begin{table}\\end{table}\n")
    (t / "claims.csv").write_text(
        "claim,statement,verdict\n1,a,holds\n2,b,holds partly\n3,c,holds\n4,d,not checkable here\n"
    )
    (t / "claims.tex").write_text("\\begin{table}\\end{table}\n")
    (root / "meshes").mkdir()
    (root / "meshes" / "blunt.info.json").write_text(json.dumps({"mesh": "blunt", "tets": 1000}))
    (root / "meshes" / "post.info.json").write_text(json.dumps({"mesh": "post", "tets": 2500}))
    (root / "figures").mkdir()
    (root / "figures" / "fig_8_3.pdf").write_bytes(b"%PDF-1.4\n")
    return root


def test_numbers_come_from_the_results(tmp_path):
    numbers, tables, figures = collect(_results(tmp_path / "r"), ["evf_vs_teste", "claims"], ["fig_8_3"])
    # the mean over the sizes that were measured; the size without a time is left out, not zero
    assert numbers["evfteste.whole.thesis.D1mr"] == "98.50"
    assert numbers["evfteste.whole.thesis.D1mr.thesis"] == "99.97"
    assert numbers["evfteste.whole.time"] == "60.00"
    assert numbers["evfteste.whole.time.n"] == "1"
    assert numbers["evfteste.sizes"] == "512, 1024"
    assert numbers["claims.total"] == "4"
    assert numbers["claims.holds"] == "2" and numbers["claims.holds_partly"] == "1" and numbers["claims.fails"] == "0"
    assert numbers["run.commit_short"] == "0123456789ab"
    assert numbers["run.date"] == "2026-01-02T00:00:00Z"
    assert numbers["meshes.count"] == "2" and numbers["meshes.tets_total"] == "3{,}500"
    assert tables["evf_vs_teste"].endswith("tables/evf_vs_teste.tex")
    assert figures["fig_8_3"].endswith("figures/fig_8_3.pdf")


def test_what_the_config_does_not_produce_is_a_marked_gap(tmp_path):
    numbers, tables, figures = collect(_results(tmp_path / "r"), ["claims"], [])
    assert numbers["evfteste.whole.thesis.D1mr"] == Missing(NOT_IN_CONFIG)
    assert numbers["datasets.count"] == Missing(NOT_IN_CONFIG)
    assert tables["evf_vs_teste"] == Missing(NOT_IN_CONFIG)
    assert tables["table_7_2"] == Missing(NOT_IN_CONFIG)
    assert figures["fig_8_3"] == Missing(NOT_IN_CONFIG)
    assert numbers["cache.thesis"] == Missing("no Callgrind run with the thesis geometry in this config")


def test_a_configured_table_whose_file_is_missing_says_so(tmp_path):
    root = _results(tmp_path / "r")
    (root / "tables" / "claims.tex").unlink()
    _, tables, _ = collect(root, ["claims"], [])
    assert isinstance(tables["claims"], Missing) and "claims.tex is missing" in tables["claims"].reason


def test_tex_output_escapes_values_and_writes_gaps(tmp_path):
    numbers = {"run.cpu": "Intel(R) Xeon(R) 50% & more", "a.b": Missing("not here_yet"), "n": "1{,}000"}
    tex = to_tex(numbers, {"claims": "/r/tables/claims.tex"}, {"fig_7_1": Missing(NOT_IN_CONFIG)}, "/r")
    assert r"\tcset{run.cpu}{Intel(R) Xeon(R) 50\% \& more}" in tex
    assert r"\tcunset{a.b}{not here\_yet}" in tex
    assert r"\tcset{n}{1{,}000}" in tex
    assert r"\tcsettable{claims}{Claims}{/r/tables/claims.tex}" in tex
    assert r"\tcunsetfigure{fig_7_1}{Figure 7.1}{not measured in this config}" in tex


def test_a_path_latex_cannot_read_is_an_error(tmp_path):
    root = _results(tmp_path / "with space")
    assert main(["--results", str(root), "--tables", "claims", "--out", str(tmp_path / "n.tex")]) == 1
    assert not (tmp_path / "n.tex").exists()


def test_cli_writes_the_file(tmp_path):
    root = _results(tmp_path / "r")
    out = tmp_path / "build" / "numbers.tex"
    assert main(["--results", str(root), "--tables", "evf_vs_teste", "claims", "--figures", "fig_8_3", "--out", str(out)]) == 0
    text = out.read_text()
    assert r"\tcset{evfteste.whole.thesis.D1mr}{98.50}" in text
    assert r"\tcunsettable{table_7_1}{Table 7.1}{not measured in this config}" in text


@pytest.mark.parametrize("missing_dir", ["nope"])
def test_a_missing_results_directory_is_an_error(tmp_path, missing_dir):
    assert main(["--results", str(tmp_path / missing_dir), "--out", str(tmp_path / "n.tex")]) == 1


def test_claim_counts_group_verdicts_without_their_detail(tmp_path):
    root = _results(tmp_path / "r")
    (root / "tables" / "claims.csv").write_text(
        "claim,statement,verdict\n27a,a,holds\n27b,b,fails\n5,c,not checked in this run: needs configs/claims.yaml\n"
        "6,d,not checkable here\n"
    )
    numbers, _, _ = collect(root, ["claims"], [])
    assert numbers["claims.total"] == "4" and numbers["claims.claims"] == "3"
    assert numbers["claims.not_checked_in_this_run"] == "1" and numbers["claims.holds_partly"] == "0"
    assert "not checked in this run: 1" in numbers["claims.summary"]
