"""The claims table: verdicts follow the numbers, and a claim without data says why."""

from __future__ import annotations

import pandas as pd

from analysis import claims
from analysis.provenance import Provenance

RUN = Provenance("c0ffee", "false", "test", "n/a", "gcc", "cpu", "2026-01-01T00:00:00Z")


def t72(bunyk, meray=(200, 300), emeray=(80, 120), zsweep=(150, 200), vf=(10.0, 12.0), sizes=(512, 1024)):
    return pd.DataFrame({"dataset": ["d"] * len(sizes), "size": list(sizes), "vfray_mb": list(vf),
                         "bunyk_pct": list(bunyk), "meray_pct": list(meray), "emeray_pct": list(emeray),
                         "zsweep_pct": list(zsweep)})  # fmt: skip


def verdict(cid, tables):
    return claims.CLAIMS[cid][2](tables)


def test_range_claim_holds_partly_and_fails():
    assert verdict("2", {"table_7_2": t72((310, 590))}).verdict == claims.HOLDS
    partly = verdict("2", {"table_7_2": t72((150, 590))})
    assert partly.verdict == claims.PARTLY and "1 rows outside the range" in partly.evidence
    assert verdict("2", {"table_7_2": t72((90, 590))}).verdict == claims.FAILS
    assert verdict("2", {}).verdict == claims.NOT_CHECKABLE


def test_claim_4_needs_images_above_1024():
    v = verdict("4", {"table_7_2": t72((300, 300))})
    assert v.verdict == claims.NOT_CHECKABLE and "above 1024" in v.evidence
    big = t72((300, 300), emeray=(90, 130), sizes=(1024, 2048))
    assert verdict("4", {"table_7_2": big}).verdict == claims.HOLDS


def test_claim_11_compares_growth_with_vfray():
    # VF-Ray x1.2; Bunyk 300 -> 600 % means x2.4: faster growth, as claimed
    df = t72((300, 600), meray=(200, 400), emeray=(80, 160), zsweep=(150, 300))
    assert verdict("11", {"table_7_2": df}).verdict == claims.HOLDS
    shrink = t72((300, 100), meray=(200, 50), emeray=(80, 20), zsweep=(150, 40))
    assert verdict("11", {"table_7_2": shrink}).verdict == claims.FAILS


def test_cache_claims_read_the_function_order():
    rows = [("VF", 1000, None), ("Main", 2000, None), ("VFincl", 30, 3.0), ("VFSelf", 9, 0.9),
            ("CmpNxFc", 8, 0.8), ("CmT", 4, 0.4), ("FCBT", 3, 0.3), ("RdFc", 1, 0.1)]  # fmt: skip
    df = pd.DataFrame([{"size": 512, "function": f, "count": c, "pct_vf_dr": p} for f, c, p in rows])
    assert verdict("24", {"table_8_2": df}).verdict == claims.HOLDS
    assert verdict("25", {"table_8_2": df}).verdict == claims.HOLDS
    swapped = df.assign(count=df["count"].where(df["function"] != "RdFc", 9))
    v = verdict("24", {"table_8_2": swapped})
    assert v.verdict == claims.PARTLY and "largest RdFc" in v.evidence


def test_difference_claims_and_missing_runs():
    df = pd.DataFrame([
        {"subset": "whole", "geometry": "thesis", "size": 512, "quantity": "D1mr", "difference_pct": 99.9, "missing_reason": None},
        {"subset": "whole", "geometry": "-", "size": 512, "quantity": "time", "difference_pct": 20.0, "missing_reason": None},
        {"subset": "faces32", "geometry": "thesis", "size": 512, "quantity": "D1mr", "difference_pct": None,
         "missing_reason": "left out by valgrind.skip"},
    ])  # fmt: skip
    t = {"evf_vs_teste": df}
    assert verdict("27a", t).verdict == claims.HOLDS
    assert verdict("29", t).verdict == claims.FAILS
    v = verdict("28a", t)
    assert v.verdict == claims.NOT_CHECKABLE and "left out by valgrind.skip" in v.evidence


def test_build_has_every_claim_with_provenance():
    df = claims.build({}, RUN)
    assert list(df["claim"]) == list(claims.CLAIMS)
    assert {c.rstrip("ab") for c in df["claim"]} == {str(n) for n in range(1, 34)}
    assert {claims.category(v) for v in df["verdict"]} == {claims.NOT_IN_RUN, claims.NOT_CHECKABLE}
    assert (df["git_commit"] == "c0ffee").all()


# --- the claims evaluated from the memory table, Table 7.3 per dataset, the miss rates ----------------


def memory(rows):
    """rows: (dataset, algorithm, size, MiB[, basis]) of the memory table."""
    out = []
    for r in rows:
        d, a, z, mb = r[:4]
        basis = r[4] if len(r) > 4 else "ledger"
        out.append({"dataset": d, "algorithm": a, "size": z, "subset": "whole", "memory_mb": mb, "memory_basis": basis,
                    "computed_faces_bytes": None})  # fmt: skip
    return pd.DataFrame(out)


def test_claim_5_compares_blunt_vfray_4096_with_bunyk_512():
    t = {"memory": memory([("blunt", "vfray", 4096, 75.0), ("blunt", "bunyk", 512, 73.9)])}
    assert verdict("5", t).verdict == claims.HOLDS
    t = {"memory": memory([("blunt", "vfray", 4096, 40.0), ("blunt", "bunyk", 512, 100.0)])}
    v = verdict("5", t)
    assert v.verdict == claims.FAILS and "ratio 0.40" in v.evidence
    assert verdict("5", {}).verdict == claims.NOT_CHECKABLE


def test_claim_6_and_18_need_delta_but_report_the_others():
    t = {"memory": memory([("blunt", "bunyk", 512, 100.0), ("blunt", "vfray", 8192, 60.0),
                           ("blunt", "zsweep", 8192, 480.0)])}  # fmt: skip
    v6, v18 = verdict("6", t), verdict("18", t)
    assert v6.verdict == v18.verdict == claims.NOT_CHECKABLE
    assert "Delta Wing" in v6.evidence and "blunt: Bunyk at 512 100.0 MiB > VF-Ray at 8192" in v6.evidence
    assert "blunt 800%" in v18.evidence


def test_claim_8_uses_estimates_and_marks_them():
    rows = [("blunt", "vfray", 8192, 100.0), ("blunt", "zsweep", 8192, 850.0),
            ("spx2", "vfray", 8192, 300.0), ("spx2", "zsweep", 8192, 2600.0, "estimate (frame refused by the memory limit)")]  # fmt: skip
    v = verdict("8", {"memory": memory(rows)})
    assert v.verdict == claims.HOLDS and "estimate, frame refused" in v.evidence
    rows[1] = ("blunt", "zsweep", 8192, 400.0)
    assert verdict("8", {"memory": memory(rows)}).verdict == claims.PARTLY
    rows[1] = ("blunt", "zsweep", 8192, 90.0)
    assert verdict("8", {"memory": memory(rows)}).verdict == claims.FAILS


def test_claim_9_is_about_2_gib():
    assert verdict("9", {"memory": memory([("spx2", "zsweep", 8192, 2000.0)])}).verdict == claims.HOLDS
    assert verdict("9", {"memory": memory([("spx2", "zsweep", 8192, 3000.0)])}).verdict == claims.PARTLY
    assert verdict("9", {"memory": memory([("spx2", "zsweep", 8192, 500.0)])}).verdict == claims.FAILS


def test_claim_10_needs_constant_bytes_per_added_pixel():
    def z(mib_per_size):
        return {"memory": memory([("post", "zsweep", s, m) for s, m in mib_per_size.items()])}

    px = {512: 512**2, 1024: 1024**2, 4096: 4096**2}
    linear = {s: 10 + 31 * p / 2**20 for s, p in px.items()}  # 31 B a pixel over a fixed 10 MiB
    v = verdict("10", z(linear))
    assert v.verdict == claims.HOLDS and "31.0, 31.0 B per added pixel" in v.evidence
    bent = {**linear, 4096: 10 + 5 * px[4096] / 2**20}
    assert verdict("10", z(bent)).verdict == claims.FAILS
    assert verdict("10", z({512: 20.0, 1024: 50.0})).verdict == claims.NOT_CHECKABLE


def t73(rows):
    """rows: dataset -> (meray, emeray, bunyk, zsweep) % of VF-Ray, one size each."""
    return pd.DataFrame([{"dataset": d, "size": 512, "meray_pct": m, "emeray_pct": e, "bunyk_pct": b, "zsweep_pct": z}
                         for d, (m, e, b, z) in rows.items()])  # fmt: skip


def test_claim_13_about_3x_and_3_4():
    good = t73({"blunt": (140, 300, 90, 310), "post": (130, 280, 78, 290)})
    assert verdict("13", {"table_7_3": good}).verdict == claims.HOLDS
    slow = t73({"blunt": (140, 180, 90, 310), "post": (130, 280, 78, 290)})
    assert verdict("13", {"table_7_3": slow}).verdict == claims.PARTLY
    worse = t73({"blunt": (90, 300, 90, 310), "post": (130, 280, 78, 290)})
    assert verdict("13", {"table_7_3": worse}).verdict == claims.FAILS


def test_claim_14_smaller_but_still_large_on_spx2():
    base = {"blunt": (140, 300, 90, 400), "post": (130, 280, 78, 300)}
    assert verdict("14", {"table_7_3": t73({**base, "spx2": (120, 200, 80, 220)})}).verdict == claims.HOLDS
    assert verdict("14", {"table_7_3": t73({**base, "spx2": (120, 320, 80, 220)})}).verdict == claims.PARTLY
    assert verdict("14", {"table_7_3": t73({**base, "spx2": (120, 90, 80, 220)})}).verdict == claims.FAILS


def test_claim_15_bunyk_share_per_dataset():
    good = t73({"blunt": (140, 300, 92, 310), "post": (130, 280, 76, 290), "spx2": (130, 200, 80, 220)})
    assert verdict("15", {"table_7_3": good}).verdict == claims.HOLDS
    off = t73({"blunt": (140, 300, 60, 310), "post": (130, 280, 76, 290), "spx2": (130, 200, 80, 220)})
    assert verdict("15", {"table_7_3": off}).verdict == claims.PARTLY
    slower = t73({"blunt": (140, 300, 120, 310), "post": (130, 280, 76, 290), "spx2": (130, 200, 80, 220)})
    assert verdict("15", {"table_7_3": slower}).verdict == claims.FAILS


def miss(rows):
    return pd.DataFrame([{"algorithm": a, "size": z, "geometry": "thesis", "d1_read_miss_pct": d1, "ll_read_miss_pct": ll}
                         for a, z, d1, ll in rows])  # fmt: skip


def test_claim_19_miss_rates_at_one_level():
    holds = miss([("vfray", 512, 1.2, 0.02), ("meray", 512, 4.0, 1.8)])
    v = verdict("19", {"miss_rates": holds})
    assert v.verdict == claims.HOLDS and "last level: 512 VF-Ray 0.020% ME-Ray 1.800%" in v.evidence
    below = miss([("vfray", 512, 1.2, 0.5), ("meray", 512, 4.0, 0.9)])
    assert verdict("19", {"miss_rates": below}).verdict == claims.PARTLY
    above = miss([("vfray", 512, 5.0, 0.5), ("meray", 512, 4.0, 0.9)])
    assert verdict("19", {"miss_rates": above}).verdict == claims.FAILS
    only_evf = miss([("evfray", 512, 1.0, 0.01)])
    assert verdict("19", {"miss_rates": only_evf}).verdict == claims.NOT_CHECKABLE


def test_claim_20_fewest_faces_best():
    faces = pd.DataFrame({"dataset": ["blunt", "post", "spx2"], "faces": [381_000, 1_000_000, 2_000_000]})
    best = t73({"blunt": (150, 320, 95, 400), "post": (130, 250, 75, 200), "spx2": (120, 200, 80, 250)})
    assert verdict("20", {"table_7_3": best, "table_7_1": faces}).verdict == claims.HOLDS
    worst = t73({"blunt": (110, 150, 70, 150), "post": (130, 250, 75, 200), "spx2": (120, 200, 80, 250)})
    v = verdict("20", {"table_7_3": worst, "table_7_1": faces})
    assert v.verdict == claims.FAILS and "best against 0 of 4" in v.evidence


def test_claim_23_the_derived_ranges():
    t74 = pd.DataFrame({"size": [512], "bunyk_pct": [680.0], "meray_pct": [400.0], "emeray_pct": [300.0]})
    t75 = pd.DataFrame({"size": [512], "vfray_pct": [150.0]})
    assert verdict("23", {"table_7_4": t74, "table_7_5": t75}).verdict == claims.HOLDS
    assert verdict("23", {"table_7_4": t74, "table_7_5": t75.assign(vfray_pct=[300.0])}).verdict == claims.PARTLY
    assert verdict("23", {"table_7_4": t74, "table_7_5": t75.assign(vfray_pct=[80.0])}).verdict == claims.FAILS


def vfincl(d1, d2):
    def table(p):
        return pd.DataFrame([{"size": 512, "function": "VFincl", "count": 1, "pct_vf_dr": p},
                             {"size": 512, "function": "CmT", "count": 1, "pct_vf_dr": 0.001}])  # fmt: skip

    return {"table_8_2": table(d1), "table_8_3": table(d2)}


def test_claim_30_tests_the_miss_counts():
    v = verdict("30", vfincl(1.9, 0.02))
    assert v.verdict == claims.HOLDS and "low miss counts" in v.evidence
    assert verdict("30", vfincl(5.0, 0.02)).verdict == claims.PARTLY
    assert verdict("30", vfincl(5.0, 0.5)).verdict == claims.FAILS


def test_claim_31_reads_the_subset_list_peak():
    def t(b):
        return {"memory": pd.DataFrame([{"dataset": "spx2", "algorithm": "evfray", "size": 512, "subset": "faces32",
                                         "memory_mb": 1.0, "memory_basis": "ledger", "computed_faces_bytes": b}])}  # fmt: skip

    assert verdict("31", t(6000)).verdict == claims.HOLDS
    assert verdict("31", t(20000)).verdict == claims.PARTLY
    v = verdict("31", t(60000))
    assert v.verdict == claims.FAILS and "60,000 B" in v.evidence


def t72_73(mem_pct, time_pct):
    """ME-Ray or EME-Ray and Bunyk as % of VF-Ray: memory (a, bunyk), time (a, bunyk)."""
    (ma, mb), (ta, tb) = mem_pct, time_pct
    m = pd.DataFrame({"dataset": ["d"], "size": [512], "meray_pct": [ma], "emeray_pct": [ma], "bunyk_pct": [mb]})
    s = pd.DataFrame({"dataset": ["d"], "size": [512], "meray_pct": [ta], "emeray_pct": [ta], "bunyk_pct": [tb]})
    return {"table_7_2": m, "table_7_3": s}


def test_claim_32_meray_saves_40_percent_and_is_slower():
    assert verdict("32", t72_73((300, 500), (150, 100))).verdict == claims.HOLDS
    assert verdict("32", t72_73((450, 500), (150, 100))).verdict == claims.PARTLY
    assert verdict("32", t72_73((300, 500), (90, 100))).verdict == claims.FAILS


def test_claim_33_emeray_quarter_memory_double_time():
    assert verdict("33", t72_73((125, 500), (200, 100))).verdict == claims.HOLDS
    assert verdict("33", t72_73((400, 500), (200, 100))).verdict == claims.PARTLY
    assert verdict("33", t72_73((600, 500), (200, 100))).verdict == claims.FAILS


def test_a_run_without_the_data_names_the_config_that_checks_the_claim():
    df = claims.build({}, RUN, "default").set_index("claim")
    assert df.loc["5", "verdict"] == "not checked in this run: needs configs/claims.yaml"
    assert df.loc["4", "verdict"] == "not checked in this run: needs configs/thesis.yaml"
    assert df.loc["6", "verdict"] == df.loc["18", "verdict"] == claims.NOT_CHECKABLE
    assert df.loc["12", "verdict"] == claims.NOT_CHECKABLE  # default should have measured it: the reason stays
    other = claims.build({}, RUN, "claims").set_index("claim")
    assert other.loc["12", "verdict"] == "not checked in this run: needs configs/default.yaml"
    assert other.loc["5", "verdict"] == claims.NOT_CHECKABLE
    assert {claims.category(v) for v in other["verdict"]} == {claims.NOT_IN_RUN, claims.NOT_CHECKABLE}


def test_an_estimate_used_by_a_claim_says_how_far_it_overstated_the_ledger():
    df = pd.DataFrame([
        {"dataset": "spx2", "algorithm": "zsweep", "size": 4096, "subset": "whole", "memory_mb": 1000.0,
         "memory_basis": "ledger", "ledger_mb": 1000.0, "estimate_mb": 3500.0},
        {"dataset": "spx2", "algorithm": "zsweep", "size": 8192, "subset": "whole", "memory_mb": 14000.0,
         "memory_basis": "estimate (frame refused by the memory limit)", "ledger_mb": None, "estimate_mb": 14000.0},
    ])  # fmt: skip
    v = verdict("9", {"memory": df})
    assert v.verdict == claims.FAILS and "estimate, frame refused" in v.evidence
    assert "spx2 zsweep's estimate was 3.5x its ledger at 4096" in v.evidence


def test_claim_10_takes_increments_between_ledgers_when_there_are_three():
    px = {512: 512**2, 1024: 1024**2, 4096: 4096**2}
    rows = [("blunt", "zsweep", s, 10 + 148 * p / 2**20) for s, p in px.items()]
    rows.append(("blunt", "zsweep", 8192, 35000.0, "estimate (frame refused by the memory limit)"))
    v = verdict("10", {"memory": memory(rows)})
    assert v.verdict == claims.HOLDS and "8192 left out: estimated" in v.evidence
    few = rows[:2] + rows[3:]  # two ledgers and the estimate: all three are used, and marked
    v = verdict("10", {"memory": memory(few)})
    assert v.verdict == claims.FAILS and "some sizes estimated" in v.evidence
