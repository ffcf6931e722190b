"""A workflow run killed with SIGKILL at chosen moments, snakemake and every job it runs at once,
and started again each time with the same command; the results must equal a clean run's
(``analysis.results_equal``: the same files, no temporary left behind).

The moments, in order, each in a run resumed from the previous kill:

* ``early``: a few seconds after the start (the first jobs: meshes, renders);
* ``valgrind``: while a Valgrind process is running (a Callgrind job mid-way), one second in;
* ``tables``: as soon as the first table appears under ``tables/``.

The runs go in a session of their own, so that one ``killpg`` kills snakemake and all its jobs
with it, as a power loss or the OOM killer of a batch system would. Before each restart the lock
the killed snakemake left is removed (``snakemake --unlock``, the step snakemake's own message
asks for: it cannot tell a killed run's lock from a live one's); the restart is then the same
command. A moment the run finishes
before is recorded as not reached (the test that uses this module fails on it: its kill would
have tried nothing).

  python -m analysis.kill_resume --config configs/ci.yaml --clean RESULTS_OF_A_CLEAN_RUN \\
      --results SCRATCH --cores 2 --out kill.json
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

from analysis import atomic
from analysis.results_equal import compare_dirs

POINTS = ("early", "valgrind", "tables")
EARLY_SECONDS = 4.0


@dataclass
class KillPoint:
    name: str
    reached: bool = False
    killed_after_s: float | None = None  # seconds after that run's start


@dataclass
class KillResumeResult:
    config: str
    points: list[KillPoint] = field(default_factory=list)
    final_returncode: int | None = None
    equal: bool = False
    differences: list[str] = field(default_factory=list)

    def ok(self) -> bool:
        return self.equal and self.final_returncode == 0 and all(p.reached for p in self.points)


def session_commands(session: int) -> list[str]:
    """The command lines of the processes of session ``session`` (Linux /proc)."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
            # Field 6 (session id), after the command name in parentheses, which may hold spaces.
            if int(stat[stat.rindex(")") + 2 :].split()[3]) != session:
                continue
            out.append((d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace"))
        except (OSError, ValueError, IndexError):
            continue
    return out


def trigger(point: str, results: Path) -> Callable[[subprocess.Popen, float], bool]:
    """Whether run ``proc``, started ``elapsed`` seconds ago, is at the moment ``point``."""
    if point == "early":
        return lambda proc, elapsed: elapsed >= EARLY_SECONDS
    if point == "valgrind":
        seen: dict[str, float] = {}

        def in_valgrind(proc: subprocess.Popen, elapsed: float) -> bool:
            if any("valgrind" in c for c in session_commands(proc.pid)):
                seen.setdefault("at", elapsed)
                return elapsed - seen["at"] >= 1.0
            return False

        return in_valgrind
    if point == "tables":
        tables = results / "tables"
        return lambda proc, elapsed: tables.is_dir() and any(tables.iterdir())
    raise ValueError(f"unknown kill point {point!r} (known: {', '.join(POINTS)})")


def run_until(cmd: Sequence[str], log: Path, when: Callable[[subprocess.Popen, float], bool] | None) -> tuple[int | None, float | None]:
    """Runs ``cmd`` in a session of its own; kills the session with SIGKILL once ``when`` says so.
    Returns (return code, None) for a run that ended by itself, (None, seconds) for a killed one."""
    with open(log, "ab") as out:
        start = time.monotonic()
        proc = subprocess.Popen(list(cmd), stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        while True:
            rc = proc.poll()
            if rc is not None:
                return rc, None
            elapsed = time.monotonic() - start
            if when is not None and when(proc, elapsed):
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                return None, elapsed
            time.sleep(0.2)


def kill_and_resume(cmd: Sequence[str], results: Path, clean: Path, log: Path, config: str,
                    points: Sequence[str] = POINTS, unlock: Sequence[str] | None = None) -> KillResumeResult:
    """``unlock``: a command run before each restart (snakemake --unlock): the lock a killed
    snakemake leaves cannot be told from a live run's, and the same command would refuse to start."""
    result = KillResumeResult(config=config)
    for i, name in enumerate(points):
        point = KillPoint(name)
        if i and unlock:
            run_until(unlock, log, None)
        rc, killed_after = run_until(cmd, log, trigger(name, results))
        point.reached = killed_after is not None
        point.killed_after_s = None if killed_after is None else round(killed_after, 1)
        result.points.append(point)
        if rc is not None:  # finished before the moment came: nothing left to kill
            result.final_returncode = rc
            break
    if result.final_returncode is None:
        if unlock:
            run_until(unlock, log, None)
        result.final_returncode, _ = run_until(cmd, log, None)
    result.differences = compare_dirs(clean, results)
    result.equal = not result.differences
    return result


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="the workflow config to run")
    ap.add_argument("--clean", required=True, type=Path, help="results directory of a clean run of that config")
    ap.add_argument("--results", required=True, type=Path, help="results directory for the killed runs (made empty)")
    ap.add_argument("--cores", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--snakemake", default=str(Path(sys.executable).with_name("snakemake")))
    ap.add_argument("--points", default=",".join(POINTS), help=f"comma-separated, in order (default {','.join(POINTS)})")
    ap.add_argument("--out", type=Path, help="JSON record of the kill points and the comparison")
    ap.add_argument("--directory", type=Path,
                    help="snakemake's working directory (its .snakemake/ and locks) for the runs; default the "
                         "current one. A run nested in a workflow job gives its own, so that --unlock leaves the "
                         "outer run's lock alone")
    a = ap.parse_args(argv)
    if a.results.exists() and any(a.results.iterdir()):
        ap.error(f"--results {a.results} must be empty or absent: the comparison needs a fresh run")
    a.results.mkdir(parents=True, exist_ok=True)
    where = ["--snakefile", str(Path(__file__).resolve().parent.parent / "Snakefile"), "--directory",
             str(a.directory)] if a.directory else []
    cmd = [a.snakemake, *where, "--quiet", "rules", "--configfile", a.config, "--config",
           f"results_dir={a.results}", "--cores", str(a.cores)]
    log = a.results.with_name(a.results.name + ".kill-resume.log")
    log.unlink(missing_ok=True)
    unlock = [a.snakemake, *where, "--unlock", "--configfile", a.config, "--config", f"results_dir={a.results}",
              "--cores", str(a.cores)]
    r = kill_and_resume(cmd, a.results, a.clean, log, a.config, [p for p in a.points.split(",") if p], unlock)
    for p in r.points:
        print(f"kill_resume: {p.name}: " + (f"killed after {p.killed_after_s} s" if p.reached else "not reached: the run finished first"))
    print(f"kill_resume: the last run exited with {r.final_returncode} (log {log})")
    for d in r.differences:
        print(f"kill_resume: {d}", file=sys.stderr)
    print(f"kill_resume: results {'equal' if r.equal else 'differ from'} the clean run's ({len(r.differences)} differences)")
    if a.out:
        atomic.write_text(a.out, json.dumps(asdict(r), indent=2) + "\n")
    return 0 if r.ok() else 1


if __name__ == "__main__":
    raise SystemExit(main())
