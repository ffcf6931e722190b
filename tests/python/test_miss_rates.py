"""The miss-rate table: the frame's D1 and last-level read misses as a share of its data reads,
and a marked row for a run that was not made."""

from __future__ import annotations

import pandas as pd

from analysis import miss_rates
from analysis.provenance import Provenance

RUN = Provenance("c0ffee", "false", "test", "n/a", "gcc", "cpu", "2026-01-01T00:00:00Z")


def run(dr, d1, ll):
    return {"mesh": "spx2", "functions": {"Frame": {"incl": {"Dr": dr, "D1mr": d1, "DLmr": ll}}},
            "provenance": {"git_commit": "abc"}}  # fmt: skip


def test_rates_are_shares_of_the_frames_data_reads():
    runs = {("vfray", 512, "whole", "thesis"): run(10_000, 150, 3)}
    df = miss_rates.build(runs, ["vfray", "meray"], [512], ["thesis"], {"meray/whole/thesis": "left out"}, RUN)
    vf = df[df["algorithm"] == "vfray"].iloc[0]
    assert vf["d1_read_miss_pct"] == 1.5 and vf["ll_read_miss_pct"] == 0.03 and vf["git_commit"] == "abc"
    me = df[df["algorithm"] == "meray"].iloc[0]
    assert pd.isna(me["d1_read_miss_pct"]) and me["missing_reason"] == "left out" and me["git_commit"] == "c0ffee"


def test_a_frame_without_data_reads_is_marked_not_zero():
    df = miss_rates.build({("meray", 64, "whole", "thesis"): run(0, 0, 0)}, ["meray"], [64], ["thesis"], {}, RUN)
    assert pd.isna(df.iloc[0]["d1_read_miss_pct"]) and "no data reads" in df.iloc[0]["missing_reason"]
