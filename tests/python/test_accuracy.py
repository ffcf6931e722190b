"""The accuracy stage (analysis/accuracy.py, image_error.py, accuracy_figure.py): metrics, settings,
one run's job against a stand-in tetcast, the table and the figure."""

from __future__ import annotations

import json
import math
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import accuracy, accuracy_figure, image_error
from analysis.provenance import Provenance


def image(h: int = 4, w: int = 5, alpha: float = 1.0) -> np.ndarray:
    a = np.zeros((h, w, 4), dtype=np.float32)
    a[..., :3] = 0.5
    a[..., 3] = alpha
    return a


# --- image error ----------------------------------------------------------------------------------


def test_identical_images_have_no_error_and_infinite_psnr() -> None:
    e = image_error.compare(image(), image())
    assert e.rmse == 0 and e.max_error == 0 and math.isinf(e.psnr)
    assert e.share_over_1 == 0 and e.lost == 0 and e.covered == 20 and e.pixels == 20


def test_one_channel_of_one_pixel_off_by_two_levels() -> None:
    ref, test = image(), image()
    test[1, 2, 0] += 2 / 255
    e = image_error.compare(test, ref)
    assert e.max_error == pytest.approx(2 / 255, rel=1e-5)
    assert e.rmse == pytest.approx(math.sqrt((2 / 255) ** 2 / (3 * 20)), rel=1e-5)
    assert e.share_over_1 == pytest.approx(1 / 20)
    assert e.share_over_2 == 0  # 2/255 is not more than 2/255 (up to float32 rounding of 0.5 + 2/255)
    assert e.psnr == pytest.approx(20 * math.log10(1 / e.rmse))


def test_lost_pixels_are_covered_in_the_reference_and_nearly_empty_in_the_test() -> None:
    ref, test = image(), image()
    test[0, 0, 3] = 0.05  # below a tenth of 1: lost
    test[0, 1, 3] = 0.2   # dimmer, not lost
    ref[3, 4, 3] = 0.0
    test[3, 4, 3] = 0.0   # not covered by the reference: cannot be lost
    e = image_error.compare(test, ref)
    assert (e.covered, e.lost) == (19, 1)


def test_images_of_different_shapes_are_an_error(tmp_path: Path) -> None:
    with pytest.raises(image_error.ImageShapeError):
        image_error.compare(image(4, 5), image(5, 4))
    bad = tmp_path / "bad.npy"
    np.save(bad, np.zeros((4, 5), dtype=np.float32))
    with pytest.raises(image_error.ImageShapeError, match="bad.npy"):
        image_error.load_rgba(bad)


# --- settings -------------------------------------------------------------------------------------

SECTION = {
    "datasets": ["blunt", "synth-box"],
    "algorithms": ["bunyk", "zsweep"],
    "options": [
        {"name": "default", "set": []},
        {"name": "psi", "set": ["integrator=psi"]},
        {"name": "useset", "set": ["degenerate=useset"], "algorithms": ["bunyk"]},
    ],
    "size": 64,
    "repetitions": 2,
}


def test_cases_follow_each_options_algorithms_and_references_are_per_integrator() -> None:
    s = accuracy.parse_settings(SECTION, ["blunt"], ["box"])
    cases = [(m, a, o.name) for m, a, o in s.cases()]
    assert ("blunt", "bunyk", "useset") in cases and ("blunt", "zsweep", "useset") not in cases
    assert len(cases) == 2 * (2 + 2 + 1)
    assert s.reference_integrators() == ["linear", "scene", "psi"]
    assert s.option("psi").integrator() == "psi" and s.option("default").integrator() == "scene"


@pytest.mark.parametrize(
    "change, message",
    [
        ({"datasets": ["post"]}, "post"),
        ({"datasets": ["synth-torus"]}, "synth-torus"),
        ({"options": [{"name": "a"}, {"name": "a"}]}, "unique"),
        ({"options": [{"name": "a", "set": ["precision"]}]}, "KEY=VALUE"),
        ({"algorithms": ["reference"]}, "reference"),
        ({"options": []}, "options is empty"),
    ],
)
def test_inconsistent_settings_are_errors(change: dict, message: str) -> None:
    with pytest.raises(accuracy.AccuracyConfigError, match=message):
        accuracy.parse_settings({**SECTION, **change}, ["blunt"], ["box"])


# --- one run's job, against a stand-in tetcast ----------------------------------------------------

FAKE = textwrap.dedent(
    """\
    #!{python}
    # Stand-in for `tetcast render`: writes a fixed image (brighter with precision=double) and
    # metrics; exits 3 (refused) for --algorithm huge and 1 for --algorithm crash.
    import json, sys
    import numpy as np
    a = sys.argv
    get = lambda k: a[a.index(k) + 1]
    algo = get("--algorithm")
    if algo == "huge":
        sys.stderr.write("tetcast: refused: huge: needs 9 GiB, above the memory limit\\n"); sys.exit(3)
    if algo == "crash":
        sys.stderr.write("tetcast: internal error: boom\\n"); sys.exit(1)
    n = int(get("--size"))
    img = np.zeros((n, n, 4), dtype=np.float32); img[..., 3] = 1; img[..., :3] = 0.5
    if "precision=double" in a:
        img[0, 0, 0] = 1.0
    np.save(get("--npy"), img)
    json.dump({{"time_s": {{"frame": 0.25, "frame_cpu": 0.2, "preprocess": 0.1}}, "bytes_total": 1000,
               "peak_rss_bytes": {{"frame": 5000}}, "counts": {{"rays": n * n, "rays_lost": 0,
               "degenerate": {{"vertex": 2, "perturbed": 2}}}}, "scene": {{}}}}, open(get("--metrics"), "w"))
    """
)


@pytest.fixture
def fake_tetcast(tmp_path: Path) -> str:
    p = tmp_path / "tetcast"
    p.write_text(FAKE.format(python=sys.executable))
    p.chmod(0o755)
    return str(p)


def test_run_job_measures_error_and_median_time(tmp_path: Path, fake_tetcast: str) -> None:
    s = accuracy.parse_settings({**SECTION, "size": 8, "repetitions": 3}, ["blunt"], ["box"])
    ref = tmp_path / "ref.npy"
    np.save(ref, image(8, 8))
    out = tmp_path / "runs" / "r.json"
    log = tmp_path / "log" / "r.log"
    option = accuracy.Option("double", ("precision=double",))
    rec = accuracy.run_job(s, fake_tetcast, "scenes", "m.tcm", "bunyk", option, str(ref), str(ref), str(out), str(log))
    assert rec["status"] == "ok" and rec["frame_s"] == [0.25] * 3 and rec["frame_cpu_s"] == [0.2] * 3
    assert rec["error"]["max_error"] == pytest.approx(0.5)
    assert json.loads(out.read_text())["error"]["share_over_1"] == pytest.approx(1 / 64)
    assert log.read_text().count("$ ") == 3
    assert not list(out.parent.glob(".accuracy-*"))  # the temporary images are gone
    row = accuracy.row_of("blunt", rec, "", PROV.as_dict(), "bunyk", option, 8)
    assert row["rmse_255"] == pytest.approx(255 * math.sqrt(0.25 / (3 * 64)))
    assert row["frame_cpu_s"] == 0.2 and row["degenerate_events"] == 2 and row["pixels_lost"] == 0


@pytest.mark.parametrize("algorithm, status, words", [("huge", "refused", "memory limit"), ("crash", "failed", "boom")])
def test_a_refused_or_failed_run_is_recorded_not_raised(
    tmp_path: Path, fake_tetcast: str, algorithm: str, status: str, words: str
) -> None:
    s = accuracy.parse_settings(SECTION, ["blunt"], ["box"])
    ref = tmp_path / "ref.npy"
    np.save(ref, image(64, 64))
    out = tmp_path / "r.json"
    rec = accuracy.run_job(s, fake_tetcast, "scenes", "m.tcm", algorithm, s.option("default"), str(ref), str(ref),
                           str(out), str(tmp_path / "r.log"))
    assert rec["status"] == status and words in rec["reason"] and rec["frame_s"] == []
    row = accuracy.row_of("blunt", rec, "", PROV.as_dict(), algorithm, s.option("default"), 64)
    assert row["rmse_255"] is None and row["frame_s"] is None and status in row["missing_reason"]


PROV = Provenance("abc", "false", "t", "n/a: synthetic mesh", "GNU 12", "cpu", "2026-01-01T00:00:00Z")


def test_table_has_a_row_per_case_with_missing_meshes_marked(tmp_path: Path) -> None:
    s = accuracy.parse_settings(SECTION, ["blunt"], ["box"])
    ok = {"status": "ok", "reason": "", "frame_s": [0.3, 0.1, 0.2], "frame_cpu_s": [0.1, 0.1, 0.3],
          "error": image_error.compare(image(), image()).as_dict(),
          "error_same_integrator": image_error.compare(image(), image()).as_dict(),
          "metrics": {"preprocess_s": 0.5, "bytes_total": 10, "peak_rss_frame": 20, "rays": 20, "rays_lost": 0,
                      "degenerate": {}}}
    records = {("synth-box", a, o.name): ok for m, a, o in s.cases() if m == "synth-box"}
    df = accuracy.build_table(s, records, {m: PROV for m in s.meshes}, {"blunt": "dataset skipped: absent"})
    assert len(df) == 10
    blunt = df[df["dataset"] == "blunt"]
    assert (blunt["status"] == "missing").all() and blunt["rmse_255"].isna().all()
    assert (blunt["missing_reason"] == "dataset skipped: absent").all()
    box = df[df["dataset"] == "synth-box"].iloc[0]
    assert box["frame_s"] == 0.2 and box["frame_cpu_s"] == 0.1 and box["rmse_255"] == 0
    assert pd.isna(box["psnr_db"]) and "infinite" in box["missing_reason"]
    stem = tmp_path / "tables" / "accuracy"
    accuracy.write_accuracy_table(df, str(stem), "post left out")
    csv = pd.read_csv(f"{stem}.csv")
    assert list(csv.columns) == list(accuracy.COLUMNS) and "post left out" in Path(f"{stem}.md").read_text()


# --- figure ---------------------------------------------------------------------------------------


def test_pareto_front_keeps_the_undominated_points_in_time_order() -> None:
    pts = [(1.0, 5.0), (2.0, 3.0), (3.0, 4.0), (0.5, 10.0), (2.0, 3.0), (4.0, 1.0)]
    assert accuracy_figure.pareto_front(pts) == [3, 0, 1, 5]
    assert accuracy_figure.pareto_front([]) == []


def test_figure_is_written_for_a_table_with_missing_rows(tmp_path: Path) -> None:
    df = pd.DataFrame(
        {
            "dataset": ["a", "a", "a", "b"],
            "algorithm": ["x", "y", "x", "x"],
            "option": ["default", "default", "double", "default"],
            "status": ["ok", "ok", "ok", "failed"],
            "frame_s": [1.0, 2.0, 3.0, None],
            "frame_cpu_s": [0.5, 1.5, 2.0, None],
            "rmse_255": [0.0, 0.5, 0.1, None],
        }
    )
    pdf, png = tmp_path / "f.pdf", tmp_path / "f.png"
    accuracy_figure.plot_pareto(df, str(pdf), str(png))
    assert pdf.read_bytes()[:4] == b"%PDF" and png.read_bytes()[:4] == b"\x89PNG"


def test_the_shipped_study_times_evfray_fast_on_every_option_it_does_not_refuse() -> None:
    """The fastest renderer belongs in the speed-accuracy study; it refuses only the degenerate-ray
    strategies other than its symbolic perturbation, so those options must leave it out."""
    import yaml

    config = yaml.safe_load((Path(__file__).parents[2] / "configs" / "accuracy.yaml").read_text(encoding="utf-8"))
    s = accuracy.parse_settings(config["accuracy"], config["datasets"], config.get("synthetic", []))
    assert "evfray-fast" in s.algorithms
    options = {o for m, a, o in ((m, a, o.name) for m, a, o in s.cases()) if a == "evfray-fast"}
    assert {"default", "double", "linear", "psi"} <= options
    assert not options & {"degenerate-none", "useset"}
