#!/usr/bin/env python3
"""Removes the lock a killed Snakemake left in this repository, and only that one.

A Snakemake run killed by SIGKILL (or a lost terminal, or an out-of-memory kill) cannot remove its
lock (.snakemake/locks/), and the next run stops with "Directory cannot be locked". Its finished
results are safe; only the lock is in the way. The lock records no process id, so a lock is taken
as stale when no Snakemake process is running with this repository as its working directory:
then this runs ``snakemake --unlock`` (which removes the locks and nothing else) and says so. When
another run is alive its lock is left alone, and Snakemake's own message explains it.

Usage (the Makefile runs it before each workflow target):
    python scripts/unlock_stale.py SNAKEMAKE [ARGS ...]   # ARGS: the run's --configfile/--config
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def snakemake_running_in(directory: Path) -> list[int]:
    """The process ids (other than this one and its parents) of Snakemake processes whose working
    directory is ``directory`` (read from Linux's /proc)."""
    own = {os.getpid(), os.getppid()}
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) in own:
            continue
        try:
            argv = (entry / "cmdline").read_bytes().split(b"\0")
            cwd = Path(os.readlink(entry / "cwd"))
        except OSError:  # ended meanwhile, or not ours to read
            continue
        if any(Path(a.decode(errors="replace")).name == "snakemake" for a in argv[:2]) and cwd == directory:
            found.append(int(entry.name))
    return found


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    repo = Path.cwd().resolve()
    locks = repo / ".snakemake" / "locks"
    if not locks.is_dir() or not any(locks.iterdir()):
        return 0
    alive = snakemake_running_in(repo)
    if alive:
        print(f"unlock_stale: {locks} is held by a running Snakemake (pid {', '.join(map(str, alive))}); "
              "left alone", file=sys.stderr)
        return 0
    print(f"unlock_stale: removing the lock a stopped Snakemake run left in {locks} "
          "(no Snakemake is running here; finished results are kept)", file=sys.stderr)
    done = subprocess.run([*argv, "--unlock"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        print(f"unlock_stale: snakemake --unlock failed:\n{done.stderr}", file=sys.stderr)
        return done.returncode
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
