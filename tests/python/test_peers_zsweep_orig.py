"""The original ZSweep peer: where its source comes from, the edits, its input files, running the
driver and reading what it prints and writes, and its place in the timing job and the table. The
tests that need the ZSweep source run where PEERS_ZSWEEP_SOURCE names a checkout or mirror at the
pinned commit (they build it and render a small mesh beside tetcast); the rest use stand-ins."""

from __future__ import annotations

import json
import os
import re
import stat
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

from analysis.peers import rounds, settings, table, zsweep_orig
from analysis.peers.authors import PeerRunFailed, PeerSourceError, PeerUnavailable

REPO = Path(__file__).resolve().parents[2]
TETCAST = REPO / "build" / "bin" / "tetcast"
SOURCE = os.environ.get(zsweep_orig.SOURCE_ENV)
needs_source = pytest.mark.skipif(not SOURCE, reason=f"{zsweep_orig.SOURCE_ENV} is not set (the ZSweep code is optional)")


# --- source ------------------------------------------------------------------------------------------

def test_configured_source_wins_over_the_environment():
    env = {zsweep_orig.SOURCE_ENV: "/from/env"}
    assert zsweep_orig.source_from("/from/config", env) == "/from/config"
    assert zsweep_orig.source_from(None, env) == "/from/env"
    assert zsweep_orig.source_from("", {}) is None


def test_a_missing_or_non_git_source_is_an_error_with_what_to_do(tmp_path):
    with pytest.raises(PeerSourceError, match="does not exist.*PEERS_ZSWEEP_SOURCE"):
        zsweep_orig.check_source(tmp_path / "nowhere")
    with pytest.raises(PeerSourceError, match="not a git checkout"):
        zsweep_orig.check_source(tmp_path)


def git_repo(path: Path) -> str:
    run = lambda *a: subprocess.run(["git", "-C", str(path), *a], check=True, capture_output=True)  # noqa: E731
    run("init", "-q")
    (path / "zs_light.hh").write_text("// x\n")
    run("add", "zs_light.hh")
    run("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "x")
    return subprocess.run(["git", "-C", str(path), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()


def test_a_source_at_another_commit_names_both_commits(tmp_path):
    head = git_repo(tmp_path)
    with pytest.raises(PeerSourceError) as e:
        zsweep_orig.check_source(tmp_path)
    assert head in str(e.value) and zsweep_orig.PINNED_COMMIT in str(e.value)


def test_a_bare_mirror_is_read_with_git_dir(tmp_path):
    (tmp_path / "work").mkdir()
    git_repo(tmp_path / "work")
    subprocess.run(["git", "clone", "-q", "--mirror", str(tmp_path / "work"), str(tmp_path / "bare")], check=True)
    with pytest.raises(PeerSourceError, match="is at commit"):  # read, so only the commit is wrong
        zsweep_orig.check_source(tmp_path / "bare")


# --- edits -------------------------------------------------------------------------------------------

def fake_tree(root: Path, drop: str | None = None, twice: str | None = None) -> Path:
    """Files holding each edit's anchor line once (less ``drop``, ``twice`` doubled)."""
    by_file: dict[str, list[str]] = {}
    for e in zsweep_orig.EDITS:
        if e.anchor != drop:
            by_file.setdefault(e.file, []).extend(["  " + e.anchor] * (2 if e.anchor == twice else 1))
    for name, lines in by_file.items():
        (root / name).write_text("// before\n" + "\n".join(lines) + "\n// after\n", encoding="latin-1")
    return root


def test_edits_replace_each_anchor_keeping_its_indent(tmp_path):
    zsweep_orig.apply_edits(fake_tree(tmp_path))
    light = (tmp_path / "zs_light.hh").read_text()
    assert "  public: float *tetcastOpacity = 0;" in light
    assert "  if (tetcastSlot) *tetcastSlot = _currOpacity; tetcastSlot = &tetcastOpacity[pixel - tetcastRaster];" in light
    assert light.count("  float _currOpacity;\n") == 1 and light.count("void SetCurrPixel(struct rgb *pixel) {") == 1
    assert light.startswith("// before\n") and light.endswith("// after\n")


@pytest.mark.parametrize("how", ["drop", "twice"])
@pytest.mark.parametrize("which", [0, 1])
def test_a_patch_that_does_not_apply_names_the_file_and_line(tmp_path, how, which):
    anchor = zsweep_orig.EDITS[which].anchor
    fake_tree(tmp_path, **{how: anchor})
    with pytest.raises(PeerUnavailable, match=r"does not apply: .*zs_light.hh has (0|2) lines '" + re.escape(anchor)):
        zsweep_orig.apply_edits(tmp_path)


def test_a_missing_file_does_not_apply(tmp_path):
    with pytest.raises(PeerUnavailable, match="does not apply: .*zs_light.hh does not exist"):
        zsweep_orig.apply_edits(tmp_path)


def test_the_digest_covers_the_driver_and_flags():
    d = zsweep_orig.edits_digest()
    assert len(d) == 12 and d == zsweep_orig.edits_digest()


# --- inputs ------------------------------------------------------------------------------------------

TWO_TETS = (np.array([[0, 0, 0, 1.0], [2, 0, 0, 2.0], [0, 1, 0, 3.0], [0, 0, 1, 4.0], [1, 1, 1, 5.0]]),
            np.array([[0, 1, 2, 3], [1, 2, 3, 4]]))


def write_off(path: Path, verts: np.ndarray, tets: np.ndarray) -> Path:
    lines = [f"{len(verts)} {len(tets)}"] + [" ".join(repr(float(x)) for x in v) for v in verts]
    lines += [" ".join(str(int(i)) for i in t) for t in tets]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_the_toff_has_one_record_a_line(tmp_path):
    paths = zsweep_orig.write_inputs(write_off(tmp_path / "m.off", *TWO_TETS), tmp_path / "out", "m")
    assert paths == zsweep_orig.input_paths(tmp_path / "out", "m")
    lines = Path(paths["toff"]).read_text().split("\n")
    assert lines[0] == "5 2" and lines[-1] == ""  # every line ended: the demo's reader needs it
    assert lines[1:6] == ["0 0 0 1", "2 0 0 2", "0 1 0 3", "0 0 1 4", "1 1 1 5"]
    assert lines[6:8] == ["0 1 2 3", "1 2 3 4"]


def read_demo_tf(text: str) -> tuple[np.ndarray, np.ndarray]:
    """The tables the demo's Lighting builds from a transfer function file (its rules: '#' lines
    skipped, %opacity and %voxel sections, linear between listed entries, colours times 255)."""
    opacity, rgb = np.full(256, np.nan), np.full((256, 3), np.nan)
    section, prev = None, None
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("%"):
            section, prev = line[1], None
            continue
        idx, *vals = line.split()
        i, v = int(idx), np.array([float(x) for x in vals]) * (255 if section == "v" else 1)
        table_ = opacity if section == "o" else rgb
        if prev is None:
            table_[: i + 1] = v if section == "v" else v[0]
        else:
            (pi, pv) = prev
            for k in range(pi, i + 1):
                table_[k] = pv + (v - pv) * (k - pi) / (i - pi) if section == "v" else pv[0] + (v[0] - pv[0]) * (k - pi) / (i - pi)
        prev = (i, v)
    return opacity, rgb


def test_the_transfer_function_is_four_flat_bands_per_longest_edge():
    l_max = 0.32903
    opacity, rgb = read_demo_tf(zsweep_orig.tf_text(l_max))
    k = 0.2 / l_max
    assert np.allclose(opacity, k, rtol=1e-7)
    for band, colour in enumerate([(1, 0, 0), (1, 1, 0), (0, 1, 1), (0, 0, 1)]):
        assert np.allclose(rgb[64 * band: 64 * band + 64], 255 * k * np.array(colour), rtol=1e-7)


def test_the_longest_edge_is_the_authors_normalised_one():
    verts, tets = TWO_TETS
    # The box [0,2] x [0,1] x [0,1] is centred and divided by its largest half-extent, 1: lengths are kept,
    # and the longest edge is 1-2 of the second tet, (2,0,0)-(0,1,0).
    assert zsweep_orig.longest_edge(verts, tets) == pytest.approx(5 ** 0.5)


# --- running -----------------------------------------------------------------------------------------

def stand_in(tmp_path: Path, body: str) -> Path:
    """An executable that plays the driver: a shell script run as ``PROGRAM TOFF TF N OUT``."""
    exe = tmp_path / "bin" / zsweep_orig.PROGRAM
    exe.parent.mkdir(parents=True, exist_ok=True)
    exe.write_text("#!/bin/sh\n" + textwrap.dedent(body))
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    return exe


FRAME = 'echo "# Point :0"; echo "zsweep-orig frame cpu_s=0.250000 wall_s=0.300000 size=$3 lit=1"\n'
IMAGE = "printf 'P6\\n2 1\\n255\\n' > $4; printf 'abcdef' >> $4\n"


def inputs(tmp_path: Path) -> tuple[str, str]:
    (tmp_path / "m.toff").write_text("0 0\n")
    (tmp_path / "m.TF").write_text("%opacity\n")
    return str(tmp_path / "m.toff"), str(tmp_path / "m.TF")


def test_a_run_parses_the_frame_line_and_reads_the_image(tmp_path):
    exe = stand_in(tmp_path, "test -f $1 && test -f $2 || exit 9\n" + FRAME + IMAGE)
    r = zsweep_orig.run(exe, *inputs(tmp_path), 2, tmp_path / "work", 30, tmp_path / "log")
    assert (r.frame_cpu_s, r.frame_wall_s) == (0.25, 0.3)
    assert r.image.tolist() == [[[97, 98, 99], [100, 101, 102]]] and r.peak_rss_bytes > 0
    assert not (tmp_path / "work").exists()
    assert "# Point" not in (tmp_path / "log").read_text()  # progress lines are left out of the log


@pytest.mark.parametrize("body, match", [
    ("exit 3\n", "exited 3"),
    ("kill -SEGV $$\n", "killed by signal 11"),
    ("sleep 30\n", "exceeded its time limit of 1 s"),
    (FRAME, "wrote no image"),
    (IMAGE, "printed no 'zsweep-orig frame"),
])
def test_a_run_that_crashes_hangs_or_writes_no_image_fails_with_the_reason(tmp_path, body, match):
    exe = stand_in(tmp_path, body)
    with pytest.raises(PeerRunFailed, match=match):
        zsweep_orig.run(exe, *inputs(tmp_path), 2, tmp_path / "work", 1, tmp_path / "log")


# --- the stage: build job, participants, table --------------------------------------------------------

def peer_settings(**zs) -> settings.PeerSettings:
    return settings.parse({"datasets": ["blunt"], "sizes": [64], "renderers": ["zsweep"], "zsweep_orig": zs,
                           "authors": {"enabled": False}, "vtk": {"enabled": False}})


def test_the_build_job_records_an_absent_source_and_refuses_a_wrong_one(tmp_path, monkeypatch):
    monkeypatch.delenv(zsweep_orig.SOURCE_ENV, raising=False)
    out = tmp_path / "zsweep-orig.json"
    zsweep_orig.build_job(peer_settings(), str(tmp_path), str(out), str(tmp_path / "log"))
    st = json.loads(out.read_text())
    assert st["status"] == "unavailable" and "no source given" in st["reason"] and st["commit"] == zsweep_orig.PINNED_COMMIT
    with pytest.raises(PeerSourceError, match="does not exist"):
        zsweep_orig.build_job(peer_settings(source=str(tmp_path / "typo")), str(tmp_path), str(out), str(tmp_path / "log"))
    strict = settings.parse({"datasets": ["blunt"], "sizes": [64], "strict": True})
    with pytest.raises(PeerUnavailable, match="no source given"):
        zsweep_orig.build_job(strict, str(tmp_path), str(out), str(tmp_path / "log"))


def job(tmp_path: Path) -> rounds.JobInputs:
    return rounds.JobInputs(dataset="blunt", size=64, threads=1, tetcast="tetcast", mesh="blunt.tcm",
                            authors_status=str(tmp_path / "builds" / "authors-64.json"),
                            authors_inputs=str(tmp_path / "inputs"), vtk_mesh="blunt.vtk")


def test_participants_take_the_build_jobs_record(tmp_path):
    p, j = peer_settings(), job(tmp_path)
    assert j.zsweep_status_file() == str(tmp_path / "builds" / "zsweep-orig.json")
    assert j.zsweep_input_paths()["toff"] == str(tmp_path / "inputs" / "blunt.toff")
    who, absent = rounds.participants(p, j)
    assert "no build record" in absent["zsweep-orig"] and [x.name for x in who] == ["zsweep"]
    (tmp_path / "builds").mkdir()
    status = tmp_path / "builds" / "zsweep-orig.json"
    status.write_text(json.dumps({"status": "unavailable", "reason": "no source given (...)"}))
    assert rounds.participants(p, j)[1]["zsweep-orig"] == "no source given (...)"
    exe = stand_in(tmp_path, FRAME + IMAGE)
    status.write_text(json.dumps({"status": "built", "binary": str(exe)}))
    who, absent = rounds.participants(p, j)
    assert "zsweep-orig" not in absent and [x.name for x in who] == ["zsweep-orig", "zsweep"]
    # Inputs that are missing when it runs make it unavailable, not failed.
    with pytest.raises(PeerUnavailable, match="no input"):
        who[0].run_once(tmp_path, str(tmp_path / "log"))


def test_its_ratio_is_on_cpu_time_like_the_authors():
    assert table.ratio_basis("zsweep-orig", 1) == "cpu"
    assert table.ratio_basis("zsweep-orig", 2) == "peer cpu / wall"
    assert table.frame_key("peer cpu / wall", "peer") == "frame_cpu_s"


# --- with the source: build it and render beside tetcast ---------------------------------------------

@needs_source
@pytest.mark.skipif(not TETCAST.exists(), reason="build/bin/tetcast is not built")
def test_it_builds_headless_and_renders_what_tetcast_renders(tmp_path):
    src = zsweep_orig.check_source(SOURCE)
    binary = zsweep_orig.build(src, tmp_path / "builds", tmp_path / "build.log")
    assert "GL" not in subprocess.run(["ldd", str(binary)], capture_output=True, text=True).stdout
    off = tmp_path / "d.off"
    subprocess.run([str(TETCAST), "mesh", "synth", "delaunay", "-o", str(off)], check=True, capture_output=True)
    paths = zsweep_orig.write_inputs(off, tmp_path, "d")
    n = 48
    r = zsweep_orig.run(binary, paths["toff"], paths["tf"], n, tmp_path / "work", 120, tmp_path / "run.log")
    png = tmp_path / "t.png"
    subprocess.run([str(TETCAST), "render", "--mesh", str(off), "--algorithm", "reference", "--scene", "peer-vfray",
                    "--size", str(n), "--image", str(png), "--quiet"], check=True, capture_output=True)
    ours = rounds.read_png_rgb(png).astype(int)
    theirs = r.image.astype(int)
    assert theirs.shape == ours.shape == (n, n, 3) and r.frame_cpu_s > 0
    # The same framing and orientation: what the demo lights, tetcast lights too.
    assert table.agreement(r.image, rounds.read_png_rgb(png))["lit_peer_only"] <= n
    # Its model (linear opacity, colour truncated to 8 bits per segment) is darker, seldom brighter.
    assert np.mean(theirs <= ours + 2) > 0.97
    # Its colours follow tetcast's image better than any flip or transpose of it: the same orientation.
    corr = lambda a, b: np.corrcoef(a.ravel(), b.ravel())[0, 1]  # noqa: E731
    same = corr(theirs, ours)
    assert all(same > corr(theirs, other) for other in (ours[::-1], ours[:, ::-1], ours.transpose(1, 0, 2)))
