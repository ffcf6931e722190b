"""Figures are written as PDF and PNG; a figure without data shows the reason instead of bars."""

from __future__ import annotations

import pandas as pd

from analysis import figures, measured

from conftest import DATA


def test_memory_figure_from_recorded_runs(tmp_path):
    m = measured.load(sorted(str(p) for p in (DATA / "recorded" / "render").glob("*.json")))
    out = figures.fig_7_1(m, "synth-delaunay", ["vfray", "evfray", "bunyk"], str(tmp_path / "f71"))
    assert [p[-3:] for p in out] == ["pdf", "png"]
    assert (tmp_path / "f71.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "f71.pdf").read_bytes()[:5] == b"%PDF-"


def test_difference_figure_without_data_is_a_marked_gap(tmp_path):
    df = pd.DataFrame([{"subset": "whole", "geometry": "thesis", "size": 512, "quantity": "D1mr", "evfray": None,
                        "teste": None, "difference": None, "difference_pct": None, "missing_reason": "not run"}])  # fmt: skip
    figures.fig_difference(df, "whole", "D1mr", "synth-delaunay", str(tmp_path / "f83"))
    assert (tmp_path / "f83.pdf").stat().st_size > 0 and (tmp_path / "f83.png").stat().st_size > 0


def test_short_reason_fits_a_panel():
    text = "dataset delta: raw files not found in the data directory /data: delta_wing/delta-40.x; more. Get them"
    r = figures.short_reason(text, 20, 3)
    assert len(r.splitlines()) <= 3 and all(len(line) <= 20 for line in r.splitlines())
    assert r.startswith("dataset delta: raw") and "Get them" not in r


def test_log_ticks_read_as_plain_numbers():
    assert [figures.plain_number(v) for v in (0.05, 2.0, 300.0, 1024.0)] == ["0.05", "2", "300", "1024"]


def test_many_datasets_wrap_into_rows_that_fit_the_page():
    assert figures.grid_shape(11) == (3, 4)
    assert figures.grid_shape(2) == (1, 2)
    assert figures.grid_shape(0) == (1, 1)


def test_no_figure_repeats_its_caption_as_a_title(tmp_path, monkeypatch):
    """The paper's caption says what a figure shows; a title saying it again only takes room."""
    import matplotlib.figure

    m = measured.load(sorted(str(p) for p in (DATA / "recorded" / "render").glob("*.json")))
    drawn = []
    original = matplotlib.figure.Figure.savefig

    def record(self, *args, **kwargs):
        drawn.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", record)
    figures.fig_7_1(m, "synth-delaunay", ["vfray", "evfray"], str(tmp_path / "f71"))
    figures.fig_time(m, ["synth-delaunay", "synth-none"], ["vfray", "evfray"], str(tmp_path / "ft"))
    assert drawn
    for fig in drawn:
        assert fig.get_layout_engine() is not None  # constrained layout keeps labels and legends apart
        assert fig.get_suptitle() == ""
        assert not any(ax.get_title(loc).startswith("Figure") for ax in fig.axes for loc in ("center", "left"))
