"""`tetcast render` killed with SIGKILL at any moment (ten, spread over a frame) leaves no half-written image, array or metrics
file under its final name (each is written to a temporary and renamed into place), and the next
run removes the temporaries a killed one left."""

from __future__ import annotations

import json
import os
import signal
import struct
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
TETCAST = Path(os.environ.get("TETCAST", REPO / "build" / "bin" / "tetcast"))


def command(out: Path) -> list[str]:
    return [str(TETCAST), "render", "--mesh", "synth:box", "--algorithm", "reference", "--size", "512", "--quiet",
            "--image", str(out / "frame.png"), "--npy", str(out / "frame.npy"), "--metrics", str(out / "frame.json")]


def assert_whole_or_absent(out: Path) -> None:
    png, npy, metrics = out / "frame.png", out / "frame.npy", out / "frame.json"
    if png.exists():
        data = png.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[-12:-4] == struct.pack(">I", 0) + b"IEND", "a cut PNG"
    if npy.exists():
        assert np.load(npy).shape == (512, 512, 4), "a cut array"
    if metrics.exists():
        json.loads(metrics.read_text())


@pytest.mark.skipif(not TETCAST.is_file(), reason=f"tetcast not built at {TETCAST}")
def test_render_killed_while_writing_leaves_no_partial_file_under_a_final_name(tmp_path: Path) -> None:
    out, clean = tmp_path / "out", tmp_path / "clean"
    out.mkdir()
    clean.mkdir()
    start = time.monotonic()
    subprocess.run(command(clean), check=True)
    whole = time.monotonic() - start  # one uninterrupted run: the kills are spread over its length
    kills = 0
    for i in range(1, 11):
        proc = subprocess.Popen(command(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(whole * i / 10)
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
            kills += 1
        proc.wait()
        assert_whole_or_absent(out)
    assert kills >= 5, "the kills must land while the frame is rendered or written"
    subprocess.run(command(out), check=True)
    assert sorted(p.name for p in out.iterdir()) == ["frame.json", "frame.npy", "frame.png"], "a temporary was left"
    assert (out / "frame.npy").read_bytes() == (clean / "frame.npy").read_bytes()
