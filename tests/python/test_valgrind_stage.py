"""The valgrind stage: the thesis's functions from Callgrind output, the frame's part of a run
with dumps, and the one-run method's cross-check."""

from __future__ import annotations

import textwrap

import pytest

from analysis import callgrind
from analysis.stages import valgrind

RENDER = "tetcast::(anonymous namespace)::EvfRayRenderer<float>::Render(tetcast::FrameInput const&, tetcast::Image&, tetcast::FrameStats&)"
VF = "void tetcast::evf::Kernel<float>::VF<false, X>(unsigned long, tetcast::evf::Worker<float>&)"
CMP = "tetcast::evf::ExitChoice tetcast::evf::CmpNxFc<float>(tetcast::evf::TetRecord const&)"
WALK = "tetcast::evf::RunResult tetcast::evf::Kernel<float>::Walk<false, Y>(int)"


def part(tmp_path, name, body):
    p = tmp_path / name
    p.write_text("events: Ir Dr D1mr DLmr\n" + textwrap.dedent(body))
    return p


FRAME = f"""\
fn=(1) {RENDER}
1 10 2 1 0
cfn=(2) {VF}
calls=1 0
1 100 40 8 2
fn=(2)
1 20 10 2 1
cfn=(3) {WALK}
calls=3 0
1 80 30 6 1
fn=(3)
1 30 10 1 0
cfn=(4) {CMP}
calls=5 0
1 50 20 5 1
fn=(4)
1 50 20 5 1
"""


def test_summarize_maps_the_thesis_functions(tmp_path):
    data = callgrind.parse(part(tmp_path, "frame", FRAME))
    s = valgrind.summarize(data, {"Ir": 1000, "Dr": 400, "D1mr": 50, "DLmr": 9})
    assert s["Frame"]["incl"] == {"Ir": 110, "Dr": 42, "D1mr": 9, "DLmr": 2}
    assert s["VFincl"]["incl"]["Dr"] == 40 and s["VFincl"]["incl"]["D1mr"] == 8
    # VFSelf is VF's own code plus the walk's own (both are the thesis's vfRay)
    assert s["VFSelf"]["incl"]["D1mr"] == 2 + 1 and s["VFSelf"]["incl"]["Ir"] == 20 + 30
    assert s["CmpNxFc"]["incl"]["D1mr"] == 5 and s["CmpNxFc"]["calls"] == 5
    assert s["CmT"]["incl"]["D1mr"] == 0 and s["CmT"]["matched"] == []
    assert s["Main"]["incl"]["Dr"] == 400


def test_vf_outside_the_frame_is_refused(tmp_path):
    # VF called again outside Render (the subset choice): the whole file is not the frame's part
    extra = FRAME + "fn=(9) prepare\n1 1 0 0 0\ncfn=(2)\ncalls=1 0\n1 500 100 10 1\nfn=(2)\n1 500 100 10 1\n"
    with pytest.raises(ValueError, match="outside Render"):
        valgrind.summarize(callgrind.parse(part(tmp_path, "all", extra)))


def test_frame_part_and_parts_order(tmp_path):
    out = tmp_path / "cg.out"
    before = f"fn=(9) prepare\n1 900 300 30 5\ncfn=(2) {VF}\ncalls=1 0\n1 500 100 10 1\nfn=(2)\n1 500 100 10 1\n"
    part(tmp_path, "cg.out.1", before)
    part(tmp_path, "cg.out.2", FRAME)
    part(tmp_path, "cg.out", "fn=(8) exit\n1 5 1 0 0\n")
    files = valgrind.parts(out)
    assert [p.name for p in files] == ["cg.out.1", "cg.out.2", "cg.out"]
    datas = [callgrind.parse(p) for p in files]
    assert valgrind.frame_part(datas) is datas[1]
    with pytest.raises(ValueError, match="Render"):
        valgrind.frame_part([datas[0], datas[2]])


def test_compare_frames_allows_only_the_toggles_few_events():
    rows = {r["event"]: r for r in valgrind.compare_frames({"Ir": 1000, "Dr": 500}, {"Ir": 1019, "Dr": 500})}
    assert rows["Ir"]["agrees"] and rows["Ir"]["difference"] == -19
    assert not valgrind.compare_frames({"Ir": 1000}, {"Ir": 2000})[0]["agrees"]


def test_command_uses_the_thesis_geometry_and_the_subset():
    cmd = valgrind.command("tc", "m.tcm", "evfray", 512, "faces32", "thesis", "o", "own")
    assert "--D1=32768,8,64" in cmd and "--LL=4194304,16,64" in cmd
    assert cmd[-2:] == ["--set", "visible_face_subset={count: 32, max_crossings: 200}"]
    assert f"--dump-before={valgrind.FRAME_START}" in cmd and f"--dump-before={valgrind.FRAME_END}" in cmd
    host = valgrind.command("tc", "m.tcm", "evfray", 512, "whole", "host", "o", "peer-vfray")
    assert not any(a.startswith("--D1=") for a in host) and host[-2:] == ["--scene", "peer-vfray"]


VFRAY_RENDER = "tetcast::(anonymous namespace)::VfRayRenderer<float>::Render(tetcast::FrameInput const&, tetcast::Image&, tetcast::FrameStats&)"


def test_summarize_without_the_thesis_functions_keeps_the_frame_and_main(tmp_path):
    body = f"fn=(1) {VFRAY_RENDER}\n1 10 4 1 0\ncfn=(2) helper\ncalls=2 0\n1 90 36 3 1\nfn=(2)\n1 90 36 3 1\n"
    data = callgrind.parse(part(tmp_path, "vfray", body))
    s = valgrind.summarize(data, {"Ir": 500, "Dr": 200, "D1mr": 9, "DLmr": 2}, functions=False)
    assert set(s) == {"Frame", "Main"}
    assert s["Frame"]["incl"] == {"Ir": 100, "Dr": 40, "D1mr": 4, "DLmr": 1}
    with pytest.raises(ValueError, match="cache-study build"):
        valgrind.summarize(data, functions=True)  # EVF-Ray's functions are required when asked for


def test_the_frame_of_a_renderer_with_nested_template_arguments_is_found():
    meray = ("tetcast::MeRayFamilyRenderer<float, tetcast::(anonymous namespace)::CreatedFaces<float> >::Render("
             "tetcast::FrameInput const&, tetcast::Image&, tetcast::FrameStats&)")  # fmt: skip
    assert valgrind.RENDER_RE.search(meray)
    assert not valgrind.RENDER_RE.search(meray + "::{lambda(unsigned long, int)#1}::operator()(unsigned long, int) const")
