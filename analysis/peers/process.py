"""Running a peer's process with a time limit and measuring it: wall time, CPU time and peak
resident memory of that process alone (``os.wait4``; ``RUSAGE_CHILDREN`` would mix every child the
workflow ever waited for)."""

from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Measured:
    returncode: int  # negative: killed by that signal
    output: str  # stdout and stderr, interleaved
    wall_s: float
    cpu_s: float  # user + system
    peak_rss_bytes: int
    timed_out: bool

    def last_line(self, default: str = "no message") -> str:
        """The last line the process printed (where a failing program says why)."""
        return (self.output.strip().splitlines() or [default])[-1]

    def failure(self, what: str, time_limit_s: float) -> str | None:
        """Why the run failed, in words, or None."""
        if self.timed_out:
            return f"{what} exceeded its time limit of {time_limit_s:.0f} s and was killed"
        if self.returncode < 0:
            return f"{what} was killed by signal {-self.returncode}"
        if self.returncode != 0:
            return f"{what} exited {self.returncode}"
        return None


def run_measured(argv: Sequence[str], cwd: str | os.PathLike[str] | None, time_limit_s: float,
                 env: Mapping[str, str] | None = None) -> Measured:
    """Runs ``argv`` in its own process group; past ``time_limit_s`` of wall time the whole group is
    killed (a peer may start helpers of its own)."""
    proc = subprocess.Popen([str(a) for a in argv], cwd=cwd, env=dict(env) if env is not None else None,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    chunks: list[bytes] = []
    reader = threading.Thread(target=lambda: chunks.append(proc.stdout.read()), daemon=True)
    reader.start()
    timed_out = threading.Event()

    def kill() -> None:
        timed_out.set()
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass

    timer = threading.Timer(time_limit_s, kill)
    start = time.perf_counter()
    timer.start()
    try:
        _, status, usage = os.wait4(proc.pid, 0)
    finally:
        timer.cancel()
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)  # reaped here: Popen must not wait again
    reader.join()
    proc.stdout.close()
    return Measured(returncode=proc.returncode, output=b"".join(chunks).decode(errors="replace"), wall_s=wall,
                    cpu_s=usage.ru_utime + usage.ru_stime, peak_rss_bytes=int(usage.ru_maxrss) * 1024,
                    timed_out=timed_out.is_set())
