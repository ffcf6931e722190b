"""The authors' peer: where its source comes from, the edits, its input files, running it and reading
what it prints and writes. The tests that need the authors' source run where PEERS_AUTHORS_SOURCE
names a checkout or mirror at the pinned commit; the rest use stand-ins written here."""

from __future__ import annotations

import os
import stat
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

from analysis.peers import authors, authors_inputs

SOURCE = os.environ.get(authors.SOURCE_ENV)
needs_source = pytest.mark.skipif(not SOURCE, reason=f"{authors.SOURCE_ENV} is not set (the authors' code is optional)")


# --- source ------------------------------------------------------------------------------------------

def test_configured_source_wins_over_the_environment():
    env = {authors.SOURCE_ENV: "/from/env"}
    assert authors.source_from("/from/config", env) == "/from/config"
    assert authors.source_from(None, env) == "/from/env"
    assert authors.source_from("", {}) is None


def test_a_given_source_that_does_not_exist_is_an_error_with_what_to_do(tmp_path):
    with pytest.raises(authors.PeerSourceError, match="does not exist.*PEERS_AUTHORS_SOURCE"):
        authors.check_source(tmp_path / "nowhere")


def test_a_folder_that_is_not_git_cannot_have_its_commit_checked(tmp_path):
    with pytest.raises(authors.PeerSourceError, match="not a git checkout"):
        authors.check_source(tmp_path)


def test_a_source_at_another_commit_names_both_commits(tmp_path):
    run = lambda *a: subprocess.run(["git", "-C", str(tmp_path), *a], check=True, capture_output=True)  # noqa: E731
    run("init", "-q")
    (tmp_path / "main.cc").write_text("int main() {}\n")
    run("add", "main.cc")
    run("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "x")
    head = subprocess.run(["git", "-C", str(tmp_path), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    with pytest.raises(authors.PeerSourceError) as e:
        authors.check_source(tmp_path)
    assert head in str(e.value) and authors.PINNED_COMMIT in str(e.value)


# --- edits -------------------------------------------------------------------------------------------

def fake_tree(root: Path, drop: str | None = None, twice: str | None = None) -> Path:
    """Files holding each edit's anchor line once (less ``drop``, ``twice`` doubled)."""
    by_file: dict[str, list[str]] = {}
    for e in authors.EDITS:
        if e.anchor != drop:
            by_file.setdefault(e.file, []).extend(["  " + e.anchor] * (2 if e.anchor == twice else 1))
    for name, lines in by_file.items():
        (root / name).write_text("// before\n" + "\n".join(lines) + "\n// after\n", encoding="latin-1")
    return root


def test_edits_replace_each_anchor_keeping_its_indent(tmp_path):
    authors.apply_edits(fake_tree(tmp_path))
    main = (tmp_path / "main.cc").read_text()
    assert "  #ifndef WIDTH_RES" in main and "#define HEIGHT_RES  512" not in main
    kernel = (tmp_path / "vfRayKernelCPU.cc").read_text()
    assert "if (bufId >= MAXBUFFER) bufId = MAXBUFFER - 1;" in kernel
    assert kernel.count("TETCAST_PEER_STEP_CAP") == 3 and "// after" in kernel


@pytest.mark.parametrize("how", ["drop", "twice"])
def test_a_patch_that_does_not_apply_names_the_file_and_line(tmp_path, how):
    anchor = authors.EDITS[2].anchor
    fake_tree(tmp_path, **{how: anchor})
    with pytest.raises(authors.PeerUnavailable, match=r"does not apply: .*vfRayKernelCPU.cc has (0|2) lines"):
        authors.apply_edits(tmp_path)


@needs_source
def test_the_edits_apply_to_the_pinned_commit(tmp_path):
    src = authors.check_source(SOURCE)
    authors.export_source(src, tmp_path)
    authors.apply_edits(tmp_path)
    assert "#ifndef WIDTH_RES" in (tmp_path / "main.cc").read_text(encoding="latin-1")


# --- input files -------------------------------------------------------------------------------------

def write_off(path: Path, verts, tets) -> Path:
    lines = [str(len(verts)), str(len(tets))] + [" ".join(map(repr, v)) for v in verts] + [
        " ".join(map(str, t)) for t in tets]
    path.write_text("\n".join(lines) + "\n")
    return path


TWO_TETS = ([(0.0, 0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 2.0), (0.0, 0.0, 1.0, 3.0), (1.0, 1.0, 1.0, 4.0)],
            [(0, 1, 2, 3), (1, 2, 3, 4)])


def test_neighbours_follow_the_programs_face_numbering():
    con = authors_inputs.neighbours(np.array(TWO_TETS[1]))
    # Face f of a tet is its vertices (f, f+1, f+2) mod 4: tet 0's face 1 is (1, 2, 3), tet 1's face 0.
    assert con.tolist() == [[0, 1, 0, 0], [0, 1, 1, 1]]


def test_where_three_tets_share_a_face_the_lowest_other_is_taken():
    con = authors_inputs.neighbours(np.array([(0, 1, 2, 3), (1, 2, 3, 4), (3, 2, 1, 5)]))
    assert con[0, 1] == 1 and con[1, 0] == 0 and con[2, 0] == 0


def test_written_files_have_the_programs_layout(tmp_path):
    off = write_off(tmp_path / "two.off", *TWO_TETS)
    paths = authors_inputs.write_inputs(off, tmp_path / "out", "two")
    con = Path(paths["con"]).read_text().split("\n")
    assert con[:2] == ["6", "2"] and con[2] == "0 1 0 0"
    extf = Path(paths["extf"]).read_text().split("\n")
    assert extf[:3] == ["6", "0 0", "0 2"]
    tf = Path(paths["tf"]).read_text().split("\n")
    assert tf[0] == "256" and tf[1] == "1 0 0 0.2" and tf[65] == "1 1 0 0.2" and tf[256] == "0 0 1 0.2"
    # Centred on (0.5, 0.5, 0.5) and scaled by 2 (the half-extent is 0.5); the longest edges are the
    # face diagonals of length sqrt(2).
    longest, zmax, zmin = map(float, Path(paths["lmt"]).read_text().split())
    assert (zmax, zmin) == (1.0, -1.0)
    assert longest == pytest.approx(2 * np.sqrt(2), rel=1e-5)


def test_an_off_with_hexahedra_or_a_bad_index_is_refused(tmp_path):
    bad = tmp_path / "bad.off"
    bad.write_text("4\n1\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 1 2 7\n")
    with pytest.raises(authors_inputs.OffError, match="bad.off: a tet index"):
        authors_inputs.read_off(bad)
    short = tmp_path / "short.off"
    short.write_text("4\n1\n0 0 0 0\n")
    with pytest.raises(authors_inputs.OffError, match="short.off: 6 numbers"):
        authors_inputs.read_off(short)


# --- running -----------------------------------------------------------------------------------------

PPM_HEADER = b"P6\n2 1\n255\n"


def test_read_ppm_good_truncated_and_wrong(tmp_path):
    good = tmp_path / "g.ppm"
    good.write_bytes(PPM_HEADER + bytes([1, 2, 3, 4, 5, 6]))
    assert authors.read_ppm(good).tolist() == [[[1, 2, 3], [4, 5, 6]]]
    (tmp_path / "t.ppm").write_bytes(PPM_HEADER + bytes([1, 2, 3]))
    with pytest.raises(authors.PeerRunFailed, match="t.ppm: PPM truncated"):
        authors.read_ppm(tmp_path / "t.ppm")
    (tmp_path / "w.ppm").write_bytes(b"P3\n2 1\n255\n1 2 3 4 5 6\n")
    with pytest.raises(authors.PeerRunFailed, match="not a binary PPM"):
        authors.read_ppm(tmp_path / "w.ppm")


def stand_in(tmp_path: Path, body: str) -> Path:
    """An executable that plays the authors' program: a shell script run as ``PROGRAM NAME``."""
    exe = tmp_path / "bin" / authors.PROGRAM
    exe.parent.mkdir(parents=True, exist_ok=True)
    exe.write_text("#!/bin/sh\n" + textwrap.dedent(body))
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    return exe


SEVEN = "".join(f'echo "Processing time: {ms} (ms) "\n' for ms in (1, 0, 2, 0, 3, 0, 400))


def test_a_run_parses_the_seven_phases_and_reads_the_image(tmp_path):
    exe = stand_in(tmp_path, f"""
        test -f ../tet_offs/$1.off || exit 9
        {SEVEN}
        printf 'P6\\n2 1\\n255\\n' > $1_cpu_img.ppm; printf 'abcdef' >> $1_cpu_img.ppm
        """)
    inputs = tmp_path / "inputs"
    inputs.mkdir()
    (inputs / "m.off").write_text("0 0\n")
    r = authors.run(exe, inputs, "m", tmp_path / "work", 30, tmp_path / "log")
    assert r.phases_ms == (1, 0, 2, 0, 3, 0, 400)
    assert r.frame_cpu_s == pytest.approx(0.406) and r.raycast_cpu_s == pytest.approx(0.4)
    assert r.image.shape == (1, 2, 3) and r.peak_rss_bytes > 0
    assert not (tmp_path / "work").exists()  # the run folder goes with the run


@pytest.mark.parametrize("body, match", [
    ("exit 3\n", "exited 3"),
    ("kill -SEGV $$\n", "killed by signal 11"),
    ("sleep 30\n", "exceeded its time limit of 1 s"),
    (SEVEN, "wrote no image"),
    ('echo "Processing time: 5 (ms)"\nprintf "P6\\n1 1\\n255\\nabc" > $1_cpu_img.ppm\n', "expected 7 'Processing time'"),
])
def test_a_run_that_crashes_hangs_or_writes_no_image_fails_with_the_reason(tmp_path, body, match):
    exe = stand_in(tmp_path, body)
    (tmp_path / "inputs").mkdir()
    with pytest.raises(authors.PeerRunFailed, match=match):
        authors.run(exe, tmp_path / "inputs", "m", tmp_path / "work", 1, tmp_path / "log")


@needs_source
def test_written_inputs_equal_the_programs_own(tmp_path):
    """On a small mesh: the program computes its files where they are absent; ours must equal them."""
    src = authors.check_source(SOURCE)
    binary = authors.build(src, tmp_path / "builds", 16, tmp_path / "build.log", step_cap=100000)
    theirs = tmp_path / "w" / "tet_offs"
    theirs.mkdir(parents=True)
    off = write_off(theirs / "two.off", *TWO_TETS)
    ours = tmp_path / "ours"
    authors_inputs.write_inputs(off, ours, "two")
    (tmp_path / "w" / "run").mkdir()
    subprocess.run([str(binary), "two"], cwd=tmp_path / "w" / "run", capture_output=True, timeout=120)
    for ext in ("con", "extf", "tf", "lmt"):
        assert (ours / f"two.{ext}").read_text() == (theirs / f"two.{ext}").read_text(), ext
