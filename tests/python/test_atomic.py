from __future__ import annotations

from pathlib import Path

import pytest

from analysis import atomic


def test_write_text_replaces_whole_file(tmp_path: Path) -> None:
    p = tmp_path / "a" / "out.json"
    atomic.write_text(p, "one")
    atomic.write_text(p, "two")
    assert p.read_text() == "two"
    assert [q.name for q in p.parent.iterdir()] == ["out.json"]


def test_failed_write_leaves_old_file_and_no_temporary(tmp_path: Path) -> None:
    p = tmp_path / "out.tcm"
    p.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic.atomic_path(p) as tmp:
            assert tmp.suffix == ".tcm" and tmp.parent == tmp_path
            tmp.write_text("half")
            raise RuntimeError("interrupted")
    assert p.read_text() == "old"
    assert [q.name for q in tmp_path.iterdir()] == ["out.tcm"]


def test_unwritten_temporary_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        with atomic.atomic_path(tmp_path / "never.txt"):
            pass
    assert not (tmp_path / "never.txt").exists()


def test_a_rerun_removes_what_a_killed_job_left_and_nothing_else(tmp_path: Path) -> None:
    """SIGKILL runs no cleanup: the temporaries of the killed job (and files a tool made from their
    names, as Valgrind's output beside them) stay until the job runs again."""
    target = tmp_path / "crosscheck-32.csv"
    left = [tmp_path / ".crosscheck-32.partial-1f2e3d4c.csv", tmp_path / ".crosscheck-32.partial-0a0b0c0d.csv.out",
            tmp_path / ".crosscheck-32.partial-0a0b0c0d.csv.out.1"]
    others = [tmp_path / ".crosscheck-32.callgrind.partial-1f2e3d4c.gz",  # another target's
              tmp_path / ".crosscheck-320.partial-1f2e3d4c.csv", tmp_path / "crosscheck-32.json"]
    for p in left + others:
        p.write_text("x")
    assert atomic.stale_temporaries(target) == sorted(left)
    atomic.write_text(target, "done")
    assert sorted(q.name for q in tmp_path.iterdir()) == sorted(["crosscheck-32.csv"] + [p.name for p in others])
