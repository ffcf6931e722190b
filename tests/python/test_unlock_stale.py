"""scripts/unlock_stale.py: a run killed with SIGKILL leaves a lock; the next run gets past it, and a
live run's lock is never taken away."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
SCRIPT = REPO / "scripts" / "unlock_stale.py"

SNAKEFILE = """
rule all:
    input: "done.txt"

rule slow:
    output: "done.txt"
    shell: "sleep {config[seconds]} && echo ok > {output}"
"""

pytestmark = pytest.mark.skipif(not SNAKEMAKE.exists(), reason=f"{SNAKEMAKE} not installed")


def start_run(work: Path, seconds: int) -> subprocess.Popen:
    return subprocess.Popen([str(SNAKEMAKE), "--cores", "1", "--config", f"seconds={seconds}"], cwd=work,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)


def wait_for_lock(work: Path, proc: subprocess.Popen) -> None:
    """Until the run's job has started: its output is marked incomplete after the lock is written
    (the lock files exist, still empty, a moment before)."""
    started = work / ".snakemake" / "incomplete"
    for _ in range(1200):
        if started.is_dir() and any(started.iterdir()):
            return
        assert proc.poll() is None, "the run ended before its job started"
        time.sleep(0.05)
    raise AssertionError("the run's job did not start within 60 s")


def unlock(work: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), str(SNAKEMAKE), "--config", "seconds=0"], cwd=work,
                          capture_output=True, text=True, timeout=60)


def test_a_killed_runs_lock_is_removed_and_the_run_resumes(tmp_path):
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    proc = start_run(tmp_path, 30)
    wait_for_lock(tmp_path, proc)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    again = subprocess.run([str(SNAKEMAKE), "--cores", "1", "--config", "seconds=0"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=60)
    assert again.returncode != 0 and "locked" in (again.stdout + again.stderr), again.stdout + again.stderr

    done = unlock(tmp_path)
    assert done.returncode == 0, done.stderr
    assert "removing the lock" in done.stderr
    resumed = subprocess.run([str(SNAKEMAKE), "--cores", "1", "--config", "seconds=0"], cwd=tmp_path,
                             capture_output=True, text=True, timeout=60)
    assert resumed.returncode == 0, resumed.stderr
    assert (tmp_path / "done.txt").read_text() == "ok\n"


def test_a_live_runs_lock_is_left_alone(tmp_path):
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    proc = start_run(tmp_path, 30)
    try:
        wait_for_lock(tmp_path, proc)
        done = unlock(tmp_path)
        assert done.returncode == 0, done.stderr
        assert "left alone" in done.stderr
        assert any((tmp_path / ".snakemake" / "locks").iterdir())
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def test_nothing_to_do_without_a_lock(tmp_path):
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    done = unlock(tmp_path)
    assert done.returncode == 0 and done.stderr == ""
