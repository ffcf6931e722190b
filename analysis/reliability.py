"""Stage "reliability" (rules/reliability.smk): the measurements that say how far the results can be
trusted, made by the workflow itself as jobs and joined into ``tables/reliability.{csv,md,tex}``:

* ``fuzz``: a short run of every libFuzzer target (``scripts/fuzz.sh`` with ``FUZZ_SECONDS`` =
  ``reliability.fuzz_seconds``): inputs executed and findings per target. ``make fuzz-long`` makes
  the long run's table, ``tables/fuzz.*``, outside the workflow;
* ``kill``: ``reliability.kill_config`` run clean, then killed with SIGKILL at each moment of
  ``analysis.kill_resume`` and resumed, the two results compared (``analysis.results_equal``);
* ``memory``: the unit test ``MemoryEstimatePeak`` (the memory estimate is never below the peak
  measured, ledger and RSS, on the synthetic meshes and the stability cases), run from the Release
  build with ``--gtest_output=json``: estimate over peak per renderer, minimum and median.

A part the config leaves out is one row marked not run, with the setting that would run it.

Outputs, under the results directory:
  reliability/fuzz.tsv               scripts/fuzz.sh's summary of the short run
  reliability/kill_resume.json       analysis.kill_resume's record
  reliability/memory_estimate.json   the test's JSON report
  tables/reliability.{csv,md,tex}
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from analysis import fuzz_table, tables
from analysis.provenance import FIELDS as PROVENANCE_FIELDS
from analysis.provenance import Provenance

MEMORY_TEST = "MemoryEstimatePeak.EstimateIsNeverBelowTheLedgerPeakOrTheRssGrowth"
COLUMNS = ("part", "subject", "inputs_executed", "findings", "seconds", "kill_reached", "killed_after_s",
           "results_equal", "frames", "estimate_over_ledger_min", "estimate_over_ledger_median", "rss_frames",
           "estimate_over_rss_min", "estimate_over_rss_median", "note")


@dataclass(frozen=True)
class ReliabilitySettings:
    fuzz_seconds: int = 0
    kill_config: str = ""
    memory: bool = False

    def enabled(self) -> bool:
        return bool(self.fuzz_seconds or self.kill_config or self.memory)


def parse_settings(section: Mapping[str, Any] | None) -> ReliabilitySettings:
    s = dict(section or {})
    return ReliabilitySettings(fuzz_seconds=int(s.get("fuzz_seconds", 0)), kill_config=str(s.get("kill_config", "")),
                               memory=bool(s.get("memory", False)))


def path(results: str, name: str) -> str:
    return os.path.join(results, "reliability", name)


def inputs(s: ReliabilitySettings, results: str) -> list[str]:
    out = []
    if s.fuzz_seconds:
        out.append(path(results, "fuzz.tsv"))
    if s.kill_config:
        out.append(path(results, "kill_resume.json"))
    if s.memory:
        out.append(path(results, "memory_estimate.json"))
    return out


def targets(s: ReliabilitySettings, results: str) -> list[str]:
    stem = os.path.join(results, "tables", "reliability")
    return [f"{stem}.{e}" for e in ("csv", "md", "tex")] if s.enabled() else []


# --- the rows -----------------------------------------------------------------------------------


def _row(part: str, subject: str, **values: Any) -> dict[str, Any]:
    row: dict[str, Any] = {c: None for c in COLUMNS}
    row.update(part=part, subject=subject, note="")
    row.update(values)
    return row


def fuzz_rows(summary: str | os.PathLike[str] | None) -> list[dict[str, Any]]:
    if summary is None:
        return [_row("fuzz", "every target", note="not run: reliability.fuzz_seconds is 0")]
    df = fuzz_table.read_summary(summary)
    return [_row("fuzz", r["target"], inputs_executed=r["executed"], findings=r["findings"], seconds=r["seconds"],
                 note="" if not pd.isna(r["coverage"]) else "stopped at its first finding before a status line")
            for r in df.to_dict("records")]


def kill_rows(record: str | os.PathLike[str] | None) -> list[dict[str, Any]]:
    if record is None:
        return [_row("kill", "every moment", note="not run: reliability.kill_config is empty")]
    with open(record, encoding="utf-8") as f:
        r = json.load(f)
    rows = [_row("kill", p["name"], kill_reached=p["reached"], killed_after_s=p["killed_after_s"],
                 results_equal=r["equal"],
                 note=f"{r['config']}; the resumed run exited with {r['final_returncode']}"
                 + ("" if p["reached"] else "; the run finished before this moment"))
            for p in r["points"]]
    return rows


def memory_rows(report: str | os.PathLike[str] | None) -> list[dict[str, Any]]:
    if report is None:
        return [_row("memory", "every renderer", note="not run: reliability.memory is false")]
    with open(report, encoding="utf-8") as f:
        data = json.load(f)
    props: dict[str, str] = {}
    failures: list[str] = []
    for suite in data.get("testsuites", []):
        for case in suite.get("testsuite", []):
            props.update({k: v for k, v in case.items() if isinstance(v, str)})
            failures += [fl.get("failure", "") for fl in case.get("failures", [])]
    renderers = sorted({k[: -len("_frames")] for k in props if k.endswith("_frames") and not k.endswith("_rss_frames")})
    if not renderers:
        return [_row("memory", "every renderer", note=f"the test reported no renderer ({MEMORY_TEST})")]
    note = "the test failed: an estimate below a measured peak" if failures else ""
    rows = []
    for a in renderers:
        rss_frames = int(props.get(f"{a}_rss_frames", "0"))
        rows.append(_row(
            "memory", a, frames=int(props[f"{a}_frames"]),
            estimate_over_ledger_min=float(props[f"{a}_estimate_over_ledger_min"]),
            estimate_over_ledger_median=float(props[f"{a}_estimate_over_ledger_median"]),
            rss_frames=rss_frames,
            estimate_over_rss_min=float(props[f"{a}_estimate_over_rss_min"]) if rss_frames else None,
            estimate_over_rss_median=float(props[f"{a}_estimate_over_rss_median"]) if rss_frames else None,
            note=note or ("" if rss_frames else "no frame grew the RSS measurably")))
    return rows


def build_table(fuzz: str | None, kill: str | None, memory: str | None, provenance: Provenance) -> pd.DataFrame:
    df = pd.DataFrame(fuzz_rows(fuzz) + kill_rows(kill) + memory_rows(memory), columns=list(COLUMNS))
    for c in ("inputs_executed", "findings", "frames", "rss_frames"):
        df[c] = pd.to_numeric(df[c]).astype("Int64")
    for c in ("seconds", "killed_after_s", "estimate_over_ledger_min", "estimate_over_ledger_median",
              "estimate_over_rss_min", "estimate_over_rss_median"):
        df[c] = pd.to_numeric(df[c])
    for c in ("kill_reached", "results_equal"):
        df[c] = df[c].astype("boolean")
    for k, v in provenance.as_dict().items():
        df[k] = v
    return df


def write_reliability_table(df: pd.DataFrame, stem: str) -> None:
    caption = ("Reliability: inputs executed and findings of a short run of each fuzz target; each moment a "
               "workflow run was killed with SIGKILL and resumed, and whether the results equal a clean run's; "
               "the memory estimate over the peak measured (ledger and RSS) per renderer, minimum and median "
               "over the synthetic meshes and the stability cases (below 1 would mean an OOM kill the refusal "
               "did not prevent).")
    tables.write_table(df, stem, caption=caption, label="tab:reliability",
                       latex_columns=("part", "subject", "inputs_executed", "findings", "kill_reached",
                                      "results_equal", "estimate_over_ledger_min", "estimate_over_ledger_median",
                                      "estimate_over_rss_min", "estimate_over_rss_median"))


# --- the workflow's jobs (rules/reliability.smk) --------------------------------------------------


def fuzz_job(repo: str, seconds: int, output: str, log: str) -> None:
    """The short fuzz run; a finding is recorded in the summary, not a failed job (a build that
    fails is: no summary)."""
    env = dict(os.environ, FUZZ_SECONDS=str(seconds), FUZZ_SUMMARY=str(Path(output).resolve()))
    with open(log, "w", encoding="utf-8") as f:
        subprocess.run(["bash", os.path.join(repo, "scripts", "fuzz.sh")], env=env, stdout=f, stderr=subprocess.STDOUT,
                       check=False)
    if not Path(output).is_file():
        raise RuntimeError(f"scripts/fuzz.sh wrote no summary (see {log})")


def kill_job(repo: str, config: str, cores: int, output: str, log: str) -> None:
    """A clean run of ``config`` and a killed and resumed one, in a scratch directory."""
    snakemake = str(Path(sys.executable).with_name("snakemake"))
    scratch = Path(tempfile.mkdtemp(prefix="tetcast-kill-resume."))
    # The nested runs keep their .snakemake/ (metadata, locks) in a working directory of their own:
    # the unlock before each restart must not remove this workflow's own lock.
    work = scratch / "work"
    work.mkdir()
    config = str(Path(repo, config).resolve())
    try:
        with open(log, "w", encoding="utf-8") as f:
            clean = scratch / "clean"
            subprocess.run([snakemake, "--snakefile", str(Path(repo, "Snakefile")), "--directory", str(work), "--quiet",
                            "rules", "--configfile", config, "--config", f"results_dir={clean}", "--cores", str(cores)],
                           cwd=repo, stdout=f, stderr=subprocess.STDOUT, check=True)
            subprocess.run([sys.executable, "-m", "analysis.kill_resume", "--config", config, "--clean", str(clean),
                            "--results", str(scratch / "killed"), "--cores", str(cores), "--directory", str(work),
                            "--snakemake", snakemake, "--out", str(Path(output).resolve())],
                           cwd=repo, stdout=f, stderr=subprocess.STDOUT, check=False)
        if not Path(output).is_file():
            raise RuntimeError(f"analysis.kill_resume wrote no record (see {log})")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def memory_job(tetcast: str, output: str, log: str) -> None:
    tests = Path(tetcast).with_name("tetcast_tests")
    with open(log, "w", encoding="utf-8") as f:
        subprocess.run([str(tests), f"--gtest_filter={MEMORY_TEST}", f"--gtest_output=json:{output}"], stdout=f,
                       stderr=subprocess.STDOUT, check=False)
    if not Path(output).is_file():
        raise RuntimeError(f"{tests} wrote no report (see {log})")


def table_job(ctx: Any, s: ReliabilitySettings, input: Any, output: Any, log: Any) -> None:
    from analysis.provenance import not_applicable

    results = ctx.settings.results
    df = build_table(path(results, "fuzz.tsv") if s.fuzz_seconds else None,
                     path(results, "kill_resume.json") if s.kill_config else None,
                     path(results, "memory_estimate.json") if s.memory else None,
                     ctx.provenance(not_applicable("generated inputs, synthetic meshes and the config's own run")))
    write_reliability_table(df, str(output.csv)[: -len(".csv")])
    with open(log[0], "w", encoding="utf-8") as f:
        f.write(df.drop(columns=list(PROVENANCE_FIELDS)).to_string() + "\n")
