"""The thesis's checkable claims (../shared/thesis/claims.md, by its numbers) evaluated on our data.

Each claim is a function of the regenerated tables that returns a verdict and the numbers behind
it. Verdicts: ``holds``; ``holds partly`` (true with exceptions, or the direction holds but not the
thesis's magnitude); ``fails``; ``not checkable here`` (nothing this project can run measures it:
the Delta Wing claims, whose raw files were never obtained); ``not checked in this run: needs
<config>`` (this run's config did not measure what the claim needs; the named config does).
Where a claim gives a range ("1/3 to 1/6"), it holds if every value lies in the range widened by
10% either side, holds partly if the direction holds (every value on the claimed side of 100%).
Where it says "about" a value, it holds within 10% of it (``SLACK``), unless the claim's function
says otherwise.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import pandas as pd

from analysis import provenance as prov
from analysis import tables

HOLDS, PARTLY, FAILS, NOT_CHECKABLE = "holds", "holds partly", "fails", "not checkable here"
NOT_IN_RUN = "not checked in this run"
COLUMNS = ["claim", "statement", "source", "verdict", "evidence", *prov.FIELDS]
SLACK = 0.10
DELTA_ABSENT = "the Delta Wing's raw files were never obtained, so no run here can measure it"


@dataclass(frozen=True)
class Verdict:
    verdict: str
    evidence: str


Tables = Mapping[str, pd.DataFrame]


def category(verdict: str) -> str:
    """The verdict without its detail: "not checked in this run: needs X" -> "not checked in this run"."""
    return verdict.split(":", 1)[0].strip()


def _values(t: Tables, table: str, column: str, min_size: int = 0) -> pd.Series:
    df = t.get(table)
    if df is None or column not in df:
        return pd.Series(dtype="float64")
    df = df[df["size"] >= min_size]
    return pd.to_numeric(df[column], errors="coerce").dropna()


def _span(v: pd.Series) -> str:
    return f"{v.min():.1f}-{v.max():.1f}% over {len(v)} rows"


def _in_range(v: pd.Series, lo: float, hi: float, side_above_100: bool, what: str) -> Verdict:
    if v.empty:
        return Verdict(NOT_CHECKABLE, f"no measured {what} in this run")
    inside = v.between(lo * (1 - SLACK), hi * (1 + SLACK))
    direction = (v > 100) if side_above_100 else (v < 100)
    ev = f"{what}: {_span(v)}; claimed {lo:g}-{hi:g}%"
    if inside.all():
        return Verdict(HOLDS, ev)
    if direction.all():
        return Verdict(PARTLY, ev + f"; {int((~inside).sum())} rows outside the range, direction holds everywhere")
    return Verdict(FAILS, ev + f"; {int((~direction).sum())} rows on the other side of 100%")


def _all_above(v: Mapping[str, pd.Series], what: str, majority_is_partly: bool = True) -> Verdict:
    parts, n, above = [], 0, 0
    for name, s in v.items():
        if s.empty:
            continue
        n += len(s)
        above += int((s > 100).sum())
        parts.append(f"{name} {_span(s)}")
    if n == 0:
        return Verdict(NOT_CHECKABLE, f"no measured {what} in this run")
    ev = f"{above} of {n} values above 100%: " + "; ".join(parts)
    if above == n:
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if (majority_is_partly and above * 2 > n) else FAILS, ev)


def claim_1(t: Tables) -> Verdict:
    return _all_above({a: _values(t, "table_7_2", f"{a}_pct") for a in ("meray", "emeray", "bunyk")}, "memory vs VF-Ray")


def claim_2(t: Tables) -> Verdict:
    return _in_range(_values(t, "table_7_2", "bunyk_pct"), 300, 600, True, "Bunyk memory as % of VF-Ray")


def claim_3(t: Tables) -> Verdict:
    return _in_range(_values(t, "table_7_2", "meray_pct"), 150, 600, True, "ME-Ray memory as % of VF-Ray")


def claim_4(t: Tables) -> Verdict:
    v = _values(t, "table_7_2", "emeray_pct", min_size=2048)
    if v.empty:
        return Verdict(NOT_CHECKABLE, "no image above 1024 x 1024 in this run")
    return _all_above({"EME-Ray (2048 and up)": v}, "EME-Ray memory above 1024")


def claim_7(t: Tables) -> Verdict:
    return _all_above({"ZSweep": _values(t, "table_7_2", "zsweep_pct")}, "ZSweep memory vs VF-Ray")


def claim_11(t: Tables) -> Verdict:
    """VF-Ray's memory grows more slowly with the image than the others' (smallest to largest size)."""
    df = t.get("table_7_2")
    if df is None or df["size"].nunique() < 2:
        return Verdict(NOT_CHECKABLE, "needs at least two image sizes")
    parts, ok, n = [], 0, 0
    for d, g in df.groupby("dataset", sort=False):
        g = g.dropna(subset=["vfray_mb"]).sort_values("size")
        if len(g) < 2 or not float(g.iloc[0]["vfray_mb"]) > 0:
            continue
        lo, hi = g.iloc[0], g.iloc[-1]
        vf = float(hi["vfray_mb"]) / float(lo["vfray_mb"])
        growth = {}
        for a in ("meray", "emeray", "bunyk", "zsweep"):
            c = f"{a}_pct"
            if not (tables.is_missing(lo[c]) or tables.is_missing(hi[c])):
                growth[a] = vf * float(hi[c]) / float(lo[c])
        n += len(growth)
        ok += sum(1 for x in growth.values() if x > vf)
        parts.append(f"{d} {lo['size']}->{hi['size']}: VF-Ray x{vf:.2f}, " + ", ".join(f"{a} x{x:.2f}" for a, x in growth.items()))
    if n == 0:
        return Verdict(NOT_CHECKABLE, "no dataset with two measured sizes")
    return Verdict(HOLDS if ok == n else PARTLY if ok * 2 > n else FAILS, f"{ok} of {n} grow faster than VF-Ray; " + "; ".join(parts))


def claim_12(t: Tables) -> Verdict:
    return _all_above({a: _values(t, "table_7_3", f"{a}_pct") for a in ("meray", "emeray", "zsweep")}, "time vs VF-Ray")


def claim_17(t: Tables) -> Verdict:
    """VF-Ray within about 16% of Bunyk's time (the thesis: Bunyk's time is 83.9% of VF-Ray's on average)."""
    v = _values(t, "table_7_3", "bunyk_pct")
    if v.empty:
        return Verdict(NOT_CHECKABLE, "no Bunyk time in this run")
    mean = float(v.mean())
    ev = f"Bunyk time as % of VF-Ray: mean {mean:.1f}%, {_span(v)}; thesis mean 83.9%"
    if 84 * (1 - SLACK) <= mean <= 100:
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if abs(mean - 100) <= 30 else FAILS, ev)


def claim_16(t: Tables) -> Verdict:
    """VF-Ray's time grows in proportion to the pixel count (x4 per doubling of the side)."""
    df = t.get("table_7_3")
    if df is None or df["size"].nunique() < 2:
        return Verdict(NOT_CHECKABLE, "needs at least two image sizes")
    factors = []
    for d, g in df.groupby("dataset", sort=False):
        g = g.dropna(subset=["vfray_s"]).sort_values("size")
        for (s0, t0), (s1, t1) in zip(g[["size", "vfray_s"]].values[:-1], g[["size", "vfray_s"]].values[1:]):
            if not float(t0) > 0:
                continue
            doublings = float(s1) / float(s0)
            factors.append((d, float(t1) / float(t0) / (doublings * doublings) * 4))
    if not factors:
        return Verdict(NOT_CHECKABLE, "no dataset with two measured sizes")
    ev = "VF-Ray time factor per side doubling: " + ", ".join(f"{d} x{f:.2f}" for d, f in factors) + "; claimed x4 (thesis x3.2-4.0)"
    inside = [3.0 <= f <= 5.0 for _, f in factors]
    return Verdict(HOLDS if all(inside) else PARTLY if any(inside) else FAILS, ev)


def claim_21(t: Tables) -> Verdict:
    return _in_range(_values(t, "table_7_4", "vfray_pct"), 127, 233, True, "VF-Ray memory as % of EVF-Ray")


def claim_22(t: Tables) -> Verdict:
    return _all_above({a: _values(t, "table_7_5", f"{a}_pct") for a in ("vfray", "meray", "emeray", "bunyk")},
                      "time vs EVF-Ray", majority_is_partly=True)  # fmt: skip


def _step_shares(t: Tables, table: str) -> pd.DataFrame:
    df = t.get(table)
    if df is None:
        return pd.DataFrame()
    steps = df[~df["function"].isin(["VF", "Main", "VFincl", "VFSelf"])]
    return steps.dropna(subset=["pct_vf_dr"])


def claim_24(t: Tables) -> Verdict:
    s = _step_shares(t, "table_8_2")
    if s.empty:
        return Verdict(NOT_CHECKABLE, "no Callgrind run of EVF-Ray (thesis geometry, whole volume)")
    parts, largest, bounded = [], 0, 0
    sizes = sorted(s["size"].unique())
    for size in sizes:
        g = s[s["size"] == size].sort_values("count", ascending=False)
        top = g.iloc[0]
        cmp = g[g["function"] == "CmpNxFc"]["pct_vf_dr"]
        share = float(cmp.iloc[0]) if not cmp.empty else float("nan")
        largest += top["function"] == "CmpNxFc"
        bounded += share <= 0.82 * (1 + SLACK)
        parts.append(f"{size}: largest {top['function']} ({float(top['pct_vf_dr']):.2f}% of VF Dr), CmpNxFc {share:.2f}%")
    ev = "; ".join(parts) + "; thesis CmpNxFc 0.73-0.82%"
    if largest == len(sizes) and bounded == len(sizes):
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if largest or bounded else FAILS, ev)


def claim_25(t: Tables) -> Verdict:
    s = _step_shares(t, "table_8_2")
    if s.empty:
        return Verdict(NOT_CHECKABLE, "no Callgrind run of EVF-Ray (thesis geometry, whole volume)")
    parts, ok = [], 0
    sizes = sorted(s["size"].unique())
    for size in sizes:
        order = s[s["size"] == size].sort_values("count", ascending=False)["function"].tolist()
        ok += set(order[1:3]) == {"CmT", "FCBT"}
        parts.append(f"{size}: " + " > ".join(order[:4]))
    return Verdict(HOLDS if ok == len(sizes) else PARTLY if ok else FAILS,
                   "steps by D1mr: " + "; ".join(parts) + "; thesis: CmpNxFc > CmT > FCBT")  # fmt: skip


def claim_26(t: Tables) -> Verdict:
    s = _step_shares(t, "table_8_3")
    if s.empty:
        return Verdict(NOT_CHECKABLE, "no Callgrind run of EVF-Ray (thesis geometry, whole volume)")
    worst = s.sort_values("pct_vf_dr", ascending=False).iloc[0]
    ev = f"largest step D2mr {worst['function']} at {worst['size']}: {float(worst['pct_vf_dr']):.3f}% of VF Dr; thesis <= 0.03%"
    return Verdict(HOLDS if float(worst["pct_vf_dr"]) <= 0.03 * (1 + SLACK) + 0.005 else FAILS, ev)


def _difference(t: Tables, subset: str, quantity: str, thesis: float) -> Verdict:
    df = t.get("evf_vs_teste")
    if df is None:
        return Verdict(NOT_CHECKABLE, "no EVF-Ray/Teste comparison in this run")
    g = df[(df["subset"] == subset) & (df["quantity"] == quantity) & (df["geometry"].isin(["thesis", "-"]))]
    v = pd.to_numeric(g["difference_pct"], errors="coerce").dropna()
    if v.empty:
        why = "; ".join(sorted(set(g["missing_reason"].dropna()))) or "not measured"
        return Verdict(NOT_CHECKABLE, f"{quantity} {subset}: {why}")
    mean = float(v.mean())
    ev = f"{quantity} {subset}: EVF-Ray - Teste = {mean:.2f}% of EVF-Ray (mean of {len(v)} sizes: " + ", ".join(
        f"{x:.2f}" for x in v) + f"); thesis {thesis}%"
    if abs(mean - thesis) <= max(2.0, thesis * 0.05):
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if mean > 50 else FAILS, ev)


# --- memory at high resolution (the memory table: ledger, or the estimate of a refused frame) ------


@dataclass(frozen=True)
class Memory:
    mb: float
    estimate: bool  # a frame refused by the memory limit: tetcast's estimate, not its ledger

    def text(self) -> str:
        return f"{self.mb:.1f} MiB" + (" (estimate, frame refused)" if self.estimate else "")


def _memory(t: Tables, dataset: str, algorithm: str, size: int, subset: str = "whole") -> Memory | None:
    df = t.get("memory")
    if df is None:
        return None
    r = df[(df["dataset"] == dataset) & (df["algorithm"] == algorithm) & (df["size"] == size) & (df["subset"] == subset)]
    if r.empty or tables.is_missing(r.iloc[0]["memory_mb"]):
        return None
    return Memory(float(r.iloc[0]["memory_mb"]), str(r.iloc[0]["memory_basis"]).startswith("estimate"))


def _estimate_note(t: Tables, dataset: str, algorithm: str) -> str:
    """How far the estimate is above the ledger where both exist (the largest such frame of the
    same dataset and algorithm): the estimate is meant as an upper bound, so a claim that uses it
    says by how much it overstated the largest frame that was rendered."""
    df = t.get("memory")
    if df is None or "ledger_mb" not in df or "estimate_mb" not in df:
        return ""
    r = df[(df["dataset"] == dataset) & (df["algorithm"] == algorithm) & (df["subset"] == "whole")]
    r = r[pd.to_numeric(r["ledger_mb"], errors="coerce").gt(0) & pd.to_numeric(r["estimate_mb"], errors="coerce").gt(0)]
    if r.empty:
        return ""
    top = r.sort_values("size").iloc[-1]
    return f"; {dataset} {algorithm}'s estimate was {float(top['estimate_mb']) / float(top['ledger_mb']):.1f}x its ledger at {int(top['size'])}"


def _about(ratio: float, partly_factor: float) -> str:
    """"About equal": within SLACK holds, within ``partly_factor`` either way holds partly."""
    if abs(ratio - 1) <= SLACK:
        return HOLDS
    return PARTLY if 1 / partly_factor <= ratio <= partly_factor else FAILS


MEMORY_DATASETS = ("blunt", "post", "spx2")  # the thesis's datasets that are here (not Delta)


def claim_5(t: Tables) -> Verdict:
    """Blunt: VF-Ray at 4096 needs about Bunyk's memory at 512 (within 10%; within 1.5x: partly)."""
    vf, bk = _memory(t, "blunt", "vfray", 4096), _memory(t, "blunt", "bunyk", 512)
    if vf is None or bk is None:
        return Verdict(NOT_CHECKABLE, "needs blunt's VF-Ray at 4096 and Bunyk at 512 in the memory table")
    r = vf.mb / bk.mb
    return Verdict(_about(r, 1.5), f"blunt: VF-Ray at 4096 {vf.text()}, Bunyk at 512 {bk.text()}: ratio {r:.2f}; "
                                   "thesis 75 MB against 73.9 MB (1.01)")  # fmt: skip


def claim_6(t: Tables) -> Verdict:
    """Delta only; the same comparison on the other datasets is evidence, not the verdict."""
    parts = []
    for d in MEMORY_DATASETS:
        bk, vf = _memory(t, d, "bunyk", 512), _memory(t, d, "vfray", 8192)
        if bk and vf:
            parts.append(f"{d}: Bunyk at 512 {bk.text()} {'>' if bk.mb > vf.mb else '<='} VF-Ray at 8192 {vf.text()}")
    other = "; on the other datasets: " + "; ".join(parts) if parts else "; no other dataset has both frames in this run"
    return Verdict(NOT_CHECKABLE, DELTA_ABSENT + other)


def _zsweep_ratios(t: Tables, size: int) -> tuple[pd.Series, list[str]]:
    vals, parts = {}, []
    for d in MEMORY_DATASETS:
        z, vf = _memory(t, d, "zsweep", size), _memory(t, d, "vfray", size)
        if z and vf and vf.mb > 0:
            vals[d] = 100.0 * z.mb / vf.mb
            parts.append(f"{d} {vals[d]:.0f}% (ZSweep {z.text()}, VF-Ray {vf.text()})")
    return pd.Series(vals, dtype="float64"), parts


def claim_8(t: Tables) -> Verdict:
    """ZSweep's memory at 8192 is 800-900% of VF-Ray's (every dataset here)."""
    v, parts = _zsweep_ratios(t, 8192)
    if v.empty:
        return Verdict(NOT_CHECKABLE, "needs ZSweep and VF-Ray at 8192 in the memory table")
    r = _in_range(v, 800, 900, True, "ZSweep memory as % of VF-Ray at 8192")
    notes = "".join(_estimate_note(t, d, a) for d in v.index for a in ("zsweep", "vfray")
                    if (m := _memory(t, d, a, 8192)) is not None and m.estimate)  # fmt: skip
    return Verdict(r.verdict, r.evidence + ": " + "; ".join(parts) + "; thesis 704-917% (7.0-9.2x)" + notes)


def claim_9(t: Tables) -> Verdict:
    """ZSweep on SPX (our spx2) at 8192 needs about 2 GB (2048 MiB; within 10%, within 2x: partly)."""
    z = _memory(t, "spx2", "zsweep", 8192)
    if z is None:
        return Verdict(NOT_CHECKABLE, "needs ZSweep on spx2 at 8192 in the memory table")
    note = _estimate_note(t, "spx2", "zsweep") if z.estimate else ""
    return Verdict(_about(z.mb / 2048.0, 2.0), f"spx2 ZSweep at 8192: {z.text()} = {z.mb / 2048.0:.2f} x 2 GiB; "
                                                f"thesis 288 MB x 7.11 = 2048 MB{note}")  # fmt: skip


def claim_10(t: Tables) -> Verdict:
    """ZSweep's memory grows linearly with the pixel count: the bytes per added pixel are the same
    from each size to the next (each within 10% of the dataset's mean; within 2x of it: partly).
    Needs three sizes of a dataset (two increments)."""
    df = t.get("memory")
    if df is None:
        return Verdict(NOT_CHECKABLE, "needs ZSweep at three or more sizes in the memory table")
    parts, verdicts = [], []
    for d in MEMORY_DATASETS:
        pts = sorted((z, m) for z in df[(df["dataset"] == d) & (df["algorithm"] == "zsweep")]["size"].dropna().astype(int)
                     if (m := _memory(t, d, "zsweep", z)) is not None)  # fmt: skip
        # An estimate is an upper bound, not a point on the ledger's line: increments are taken
        # between ledgers when there are three, and estimated sizes are then only named.
        ledgers = [(z, m) for z, m in pts if not m.estimate]
        left_out = [z for z, m in pts if m.estimate] if len(ledgers) >= 3 else []
        pts = ledgers if len(ledgers) >= 3 else pts
        if len(pts) < 3:
            continue
        inc = [(m1.mb - m0.mb) * 2**20 / (z1 * z1 - z0 * z0) for (z0, m0), (z1, m1) in zip(pts[:-1], pts[1:])]
        mean = sum(inc) / len(inc)
        dev = max(abs(x / mean - 1) for x in inc) if mean > 0 else float("inf")
        verdicts.append(HOLDS if dev <= SLACK else PARTLY if mean > 0 and all(mean / 2 <= x <= 2 * mean for x in inc) else FAILS)
        est = " (some sizes estimated)" if any(m.estimate for _, m in pts) else ""
        est += f" ({', '.join(map(str, left_out))} left out: estimated, frame refused)" if left_out else ""
        parts.append(f"{d} {'/'.join(str(z) for z, _ in pts)}: " + ", ".join(f"{x:.1f}" for x in inc) + f" B per added pixel{est}")
    if not verdicts:
        return Verdict(NOT_CHECKABLE, "needs ZSweep at three or more sizes of a dataset in the memory table")
    v = HOLDS if all(x == HOLDS for x in verdicts) else FAILS if FAILS in verdicts else PARTLY
    return Verdict(v, "; ".join(parts) + "; thesis about 30-32 B per added pixel at every step")


# --- time against the others, per dataset (Table 7.3) -------------------------------------------------


def _means(t: Tables, table: str, column: str, datasets: tuple[str, ...]) -> dict[str, float]:
    df = t.get(table)
    if df is None or column not in df:
        return {}
    out = {}
    for d in datasets:
        v = pd.to_numeric(df[df["dataset"] == d][column], errors="coerce").dropna()
        if not v.empty:
            out[d] = float(v.mean())
    return out


def _fmt_means(m: Mapping[str, float]) -> str:
    return ", ".join(f"{d} {x:.0f}%" for d, x in m.items())


def claim_13(t: Tables) -> Verdict:
    """Blunt and Post (Delta is not here): mean EME-Ray and ZSweep times 250-350% of VF-Ray's
    ("about 3x"), mean ME-Ray 120-150% (VF-Ray takes 2/3 to 5/6, "about 3/4", of its time);
    partly if every mean is above 100%."""
    ds = ("blunt", "post")
    m = {a: _means(t, "table_7_3", f"{a}_pct", ds) for a in ("emeray", "zsweep", "meray")}
    if not any(m.values()):
        return Verdict(NOT_CHECKABLE, "no Table 7.3 times of blunt or post in this run")
    bounds = {"emeray": (250, 350), "zsweep": (250, 350), "meray": (120, 150)}
    vals = [(a, x) for a in m for x in m[a].values()]
    inside = all(bounds[a][0] <= x <= bounds[a][1] for a, x in vals)
    ev = "; ".join(f"{a} mean {_fmt_means(m[a])}" for a in m if m[a]) + \
        "; claimed about 300% (EME-Ray, ZSweep) and 133% (ME-Ray); thesis means EME-Ray 257-324%, ZSweep 207-413%, " \
        "ME-Ray 123-146%; Delta: " + DELTA_ABSENT  # fmt: skip
    if inside and len(vals) == 6:
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if all(x > 100 for _, x in vals) else FAILS, ev)


def claim_14(t: Tables) -> Verdict:
    """SPX (our spx2): VF-Ray's gains over EME-Ray and ZSweep are smaller than on the other datasets
    (lower mean %) but still large (every spx2 value at least 150%)."""
    others = ("blunt", "post")
    parts, smaller, large, any_slower = [], True, True, False
    df = t.get("table_7_3")
    n = 0
    for a in ("emeray", "zsweep"):
        spx = _means(t, "table_7_3", f"{a}_pct", ("spx2",))
        rest = _means(t, "table_7_3", f"{a}_pct", others)
        if not spx or not rest or df is None:
            continue
        n += 1
        v = pd.to_numeric(df[df["dataset"] == "spx2"][f"{a}_pct"], errors="coerce").dropna()
        smaller &= spx["spx2"] < min(rest.values())
        large &= bool((v >= 150).all())
        any_slower |= bool((v <= 100).any())
        parts.append(f"{a}: spx2 mean {spx['spx2']:.0f}% ({v.min():.0f}-{v.max():.0f}%) against {_fmt_means(rest)}")
    if n == 0:
        return Verdict(NOT_CHECKABLE, "needs Table 7.3 times of spx2 and of blunt or post")
    ev = "; ".join(parts) + "; thesis SPX EME-Ray 161-238%, ZSweep 202-287%"
    if smaller and large and n == 2:
        return Verdict(HOLDS, ev)
    return Verdict(FAILS if any_slower else PARTLY, ev)


def claim_15(t: Tables) -> Verdict:
    """Mean Bunyk time as % of VF-Ray's: about 90% on Blunt (VF-Ray about 10% slower), about 78%
    on SPX and Post (22% slower), each within 10% of its target; partly if Bunyk is faster on
    average on every dataset. Delta is not here."""
    target = {"blunt": 90.0, "spx2": 78.0, "post": 78.0}
    m = _means(t, "table_7_3", "bunyk_pct", tuple(target))
    if not m:
        return Verdict(NOT_CHECKABLE, "no Bunyk and VF-Ray times in Table 7.3")
    ev = f"Bunyk time as % of VF-Ray, mean: {_fmt_means(m)}; claimed blunt 90%, spx2 and post 78%; thesis blunt 93.2%, " \
        f"SPX 80.6%, Post 75.2%; Delta: {DELTA_ABSENT}"  # fmt: skip
    if len(m) == 3 and all(abs(x - target[d]) <= SLACK * target[d] for d, x in m.items()):
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if all(x < 100 for x in m.values()) else FAILS, ev)


def claim_18(t: Tables) -> Verdict:
    """Delta only; ZSweep's memory and time at 8192 on the other datasets are evidence."""
    v, parts = _zsweep_ratios(t, 8192)
    times = t.get("table_7_3")
    tparts = []
    if times is not None and "zsweep_pct" in times:
        for d in MEMORY_DATASETS:
            r = pd.to_numeric(times[(times["dataset"] == d) & (times["size"] == 8192)]["zsweep_pct"], errors="coerce").dropna()
            if not r.empty:
                tparts.append(f"{d} {float(r.iloc[0]):.0f}%")
    other = (("; ZSweep memory as % of VF-Ray at 8192 elsewhere: " + "; ".join(parts)) if parts else "") + \
        (("; ZSweep time as % of VF-Ray at 8192: " + ", ".join(tparts)) if tparts else "")  # fmt: skip
    return Verdict(NOT_CHECKABLE, DELTA_ABSENT + (other or "; no other dataset measured at 8192 in this run"))


# --- cache miss rates (the miss_rates table, Callgrind) ----------------------------------------------

NEAR_ZERO_PCT = 0.1  # "near 0%": at most 1/19 of ME-Ray's quoted 1.9%
MERAY_PCT = (1.9 * 0.75, 1.9 * 1.25)  # "about 1.9%", to the precision of a quoted rate


def _rates(t: Tables, algorithm: str, column: str) -> pd.Series:
    """The algorithm's rate per size, in the thesis's geometry if the run has it, else the host's."""
    df = t.get("miss_rates")
    if df is None:
        return pd.Series(dtype="float64")
    for g in ("thesis", "host"):
        r = df[(df["algorithm"] == algorithm) & (df["geometry"] == g)]
        v = pd.to_numeric(r[column], errors="coerce")
        v.index = r["size"]
        if not v.dropna().empty:
            return v.dropna()
    return pd.Series(dtype="float64")


def claim_19(t: Tables) -> Verdict:
    """VF-Ray's data read miss rate near 0% (at most 0.1%) and ME-Ray's about 1.9% (1.4-2.4%) at
    the same cache level, D1 or the last level (the thesis does not say which), at every size; holds
    partly if VF-Ray's rate is below ME-Ray's at every size at both levels."""
    levels = {"D1": "d1_read_miss_pct", "last level": "ll_read_miss_pct"}
    parts, found, below = [], False, True
    for name, col in levels.items():
        vf, me = _rates(t, "vfray", col), _rates(t, "meray", col)
        common = sorted(set(vf.index) & set(me.index))
        if not common:
            continue
        found = True
        vf, me = vf[common], me[common]
        ok = bool((vf <= NEAR_ZERO_PCT).all() and me.between(*MERAY_PCT).all())
        below &= bool((vf < me).all())
        parts.append((ok, f"{name}: " + ", ".join(f"{z} VF-Ray {vf[z]:.3f}% ME-Ray {me[z]:.3f}%" for z in common)))
    if not found:
        return Verdict(NOT_CHECKABLE, "needs Callgrind runs of vfray and meray (the miss_rates table)")
    ev = "; ".join(p for _, p in parts) + f"; claimed VF-Ray near 0% (<= {NEAR_ZERO_PCT}%), ME-Ray about 1.9%"
    if any(ok for ok, _ in parts):
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if below else FAILS, ev)


def claim_20(t: Tables) -> Verdict:
    """The dataset with the fewest faces (Table 7.1, ours; blunt in the thesis) has VF-Ray's best
    mean time ratio against every competitor (the highest mean % of Table 7.3); partly if against
    most of them. The reason the thesis gives, more pixels per visible face, is not measured."""
    ds = ("blunt", "post", "spx2")
    faces = {}
    t71 = t.get("table_7_1")
    if t71 is not None and "faces" in t71:
        for d in ds:
            v = pd.to_numeric(t71[t71["dataset"] == d]["faces"], errors="coerce").dropna()
            if not v.empty:
                faces[d] = int(v.iloc[0])
    best_by_faces = min(faces, key=faces.get) if faces else "blunt"
    if faces:
        how = f"fewest faces {best_by_faces} ({faces[best_by_faces]:,} faces, Table 7.1)"
    else:
        how = "blunt (fewest faces in the thesis's Table 7.1; no Table 7.1 in this run)"
    parts, best, n = [], 0, 0
    for a in ("bunyk", "meray", "emeray", "zsweep"):
        m = _means(t, "table_7_3", f"{a}_pct", ds)
        if len(m) < 2:
            continue
        n += 1
        top = max(m, key=m.get)
        best += top == best_by_faces
        parts.append(f"{a}: best {top} ({_fmt_means(m)})")
    if n == 0:
        return Verdict(NOT_CHECKABLE, "needs Table 7.3 times of two or more datasets")
    ev = f"{how}; VF-Ray best against {best} of {n}: " + "; ".join(parts)
    return Verdict(HOLDS if best == n else PARTLY if best * 2 > n else FAILS, ev)


def claim_23(t: Tables) -> Verdict:
    """The thesis's own ranges against EVF-Ray: memory of Bunyk 666-699%, ME-Ray 359-622%, EME-Ray
    173-516% (Table 7.4), VF-Ray's time 104-184% (Table 7.5); holds if all hold, fails if any fails."""
    checks = [
        _in_range(_values(t, "table_7_4", "bunyk_pct"), 666, 699, True, "Bunyk memory as % of EVF-Ray"),
        _in_range(_values(t, "table_7_4", "meray_pct"), 359, 622, True, "ME-Ray memory as % of EVF-Ray"),
        _in_range(_values(t, "table_7_4", "emeray_pct"), 173, 516, True, "EME-Ray memory as % of EVF-Ray"),
        _in_range(_values(t, "table_7_5", "vfray_pct"), 104, 184, True, "VF-Ray time as % of EVF-Ray"),
    ]
    done = [c for c in checks if c.verdict != NOT_CHECKABLE]
    if not done:
        return Verdict(NOT_CHECKABLE, "no Table 7.4 or 7.5 in this run")
    ev = "; ".join(c.evidence for c in checks)
    verdicts = {c.verdict for c in checks}
    if verdicts == {HOLDS}:
        return Verdict(HOLDS, ev)
    return Verdict(FAILS if FAILS in verdicts else PARTLY, ev)


def claim_30(t: Tables) -> Verdict:
    """"Uses the cache efficiently": the measurable reason the thesis gives is EVF-Ray's very low
    miss counts, tested as VF's inclusive D1 read misses at most about 2.11% of its data reads (the
    thesis's largest, Table 8.2) and its last-level read misses at most about 0.03% (Table 8.3), at
    every size; partly if one of the two. Its other reason, the locality of neighbouring tets and
    rays, is what claims 27-28 measure (EVF-Ray - Teste)."""
    parts, oks = [], []
    for table, limit, name in (("table_8_2", 2.11, "D1mr"), ("table_8_3", 0.03, "D2mr")):
        df = t.get(table)
        if df is None:
            continue
        r = df[df["function"] == "VFincl"]
        v = pd.to_numeric(r["pct_vf_dr"], errors="coerce")
        v.index = r["size"]
        v = v.dropna()
        if v.empty:
            continue
        oks.append(bool((v <= limit * (1 + SLACK) + (0.005 if limit < 0.1 else 0)).all()))
        parts.append(f"VFincl {name} " + ", ".join(f"{z}: {x:.3f}%" for z, x in v.items()) + f" of VF Dr (thesis at most {limit}%)")
    if not oks:
        return Verdict(NOT_CHECKABLE, "no Callgrind run of EVF-Ray (thesis geometry, whole volume)")
    ev = "; ".join(parts) + "; tested: low miss counts (the locality reason is claims 27-28)"
    if all(oks) and len(oks) == 2:
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if any(oks) else FAILS, ev)


# The thesis's 32-face subset: rays cross at most 200 faces of 32 B, 6400 B, 19.5% of a 32 KiB L1.
SUBSET_LIST_BYTES, L1_BYTES = 6400, 32768


def claim_31(t: Tables) -> Verdict:
    """EVF-Ray's computed-faces list on the 32-face subset (its peak in the memory ledger) is at
    most 6.25 KB (6400 B); partly if it exceeds that but fits the 32 KiB L1."""
    df = t.get("memory")
    if df is None:
        return Verdict(NOT_CHECKABLE, "needs the memory table with the faces32 subset (bench stage)")
    r = df[(df["subset"] == "faces32") & (df["algorithm"] == "evfray")]
    v = pd.to_numeric(r["computed_faces_bytes"], errors="coerce")
    v.index = [f"{d} {z}" for d, z in zip(r["dataset"], r["size"])]
    v = v.dropna()
    if v.empty:
        return Verdict(NOT_CHECKABLE, "no EVF-Ray frame of the 32-face subset in the memory table")
    ev = "EVF-Ray computed-faces list on 32 faces, peak: " + ", ".join(
        f"{k}: {int(x):,} B ({100 * x / L1_BYTES:.1f}% of 32 KiB)" for k, x in v.items()) + \
        "; thesis at most 200 x 32 B = 6,400 B (19.5%)"  # fmt: skip
    if (v <= SUBSET_LIST_BYTES * (1 + SLACK)).all():
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if (v <= L1_BYTES).all() else FAILS, ev)


# --- background claims of chapter 4: ME-Ray and EME-Ray against Bunyk (Tables 7.2, 7.3) -------------


def _against_bunyk(t: Tables, table: str, algorithm: str) -> pd.Series:
    """The algorithm's value over Bunyk's per row (both are % of VF-Ray in the table)."""
    df = t.get(table)
    if df is None or f"{algorithm}_pct" not in df or "bunyk_pct" not in df:
        return pd.Series(dtype="float64")
    a = pd.to_numeric(df[f"{algorithm}_pct"], errors="coerce")
    b = pd.to_numeric(df["bunyk_pct"], errors="coerce")
    return (a / b).where(b > 0).dropna()


def claim_32(t: Tables) -> Verdict:
    """ME-Ray saves about 40% of Bunyk's memory (30-50% in every row) and is slower than Bunyk
    (every row); partly if it saves memory and is slower everywhere but not by about 40%."""
    mem, tm = _against_bunyk(t, "table_7_2", "meray"), _against_bunyk(t, "table_7_3", "meray")
    if mem.empty or tm.empty:
        return Verdict(NOT_CHECKABLE, "needs ME-Ray and Bunyk in Tables 7.2 and 7.3")
    save = 100 * (1 - mem)
    ev = f"ME-Ray saves {save.min():.0f}-{save.max():.0f}% of Bunyk's memory over {len(save)} rows; its time is " \
        f"{tm.min():.2f}-{tm.max():.2f}x Bunyk's; thesis savings 1-45%, time 1.24-1.88x"  # fmt: skip
    slower, saves = bool((tm > 1).all()), bool((mem < 1).all())
    if slower and save.between(30, 50).all():
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if slower and saves else FAILS, ev)


def claim_33(t: Tables) -> Verdict:
    """EME-Ray uses about 1/4 of Bunyk's memory (0.2-0.33 in every row) and usually doubles its
    time (1.5-3x in more than half of the rows); partly if it uses less memory than Bunyk
    everywhere and is slower than Bunyk in most rows."""
    mem, tm = _against_bunyk(t, "table_7_2", "emeray"), _against_bunyk(t, "table_7_3", "emeray")
    if mem.empty or tm.empty:
        return Verdict(NOT_CHECKABLE, "needs EME-Ray and Bunyk in Tables 7.2 and 7.3")
    doubles = int(tm.between(1.5, 3.0).sum())
    ev = f"EME-Ray memory {mem.min():.2f}-{mem.max():.2f} of Bunyk's over {len(mem)} rows; time {tm.min():.2f}-" \
        f"{tm.max():.2f}x Bunyk's, 1.5-3x in {doubles} of {len(tm)} rows; thesis memory 0.24-1.06, time 2.1-3.8x"  # fmt: skip
    if mem.between(0.2, 1 / 3).all() and doubles * 2 > len(tm):
        return Verdict(HOLDS, ev)
    return Verdict(PARTLY if (mem < 1).all() and int((tm > 1).sum()) * 2 > len(tm) else FAILS, ev)


CLAIMS: dict[str, tuple[str, str, Callable[[Tables], Verdict]]] = {
    "1": ("VF-Ray uses less memory than ME-Ray, EME-Ray and Bunyk in most cases", "§7.2, Table 7.2", claim_1),
    "2": ("VF-Ray uses 1/3 to 1/6 of Bunyk's memory", "§7.2, Table 7.2", claim_2),
    "3": ("ME-Ray uses 1.5 to 6 times VF-Ray's memory", "§7.2, Table 7.2", claim_3),
    "4": ("EME-Ray uses more memory than VF-Ray above 1024 x 1024", "§7.2, Table 7.2", claim_4),
    "5": ("Blunt: VF-Ray at 4096 x 4096 needs about Bunyk's memory at 512 x 512", "§7.2, Table 7.2", claim_5),
    "6": ("Delta: Bunyk at 512 x 512 needs more memory than VF-Ray at 8192 x 8192", "§7.2, Table 7.2", claim_6),
    "7": ("VF-Ray uses much less memory than ZSweep (except SPX at 512)", "§7.2, Table 7.2", claim_7),
    "8": ("At high resolution ZSweep uses 8-9 times VF-Ray's memory", "§7.2, Table 7.2", claim_8),
    "9": ("ZSweep needs about 2 GB for SPX at 8192 x 8192", "§7.2, Table 7.2", claim_9),
    "10": ("ZSweep's memory is proportional to the image resolution", "§7.2, Table 7.2", claim_10),
    "11": ("VF-Ray's memory grows much more slowly with image size than the others'", "§7.3, Fig. 7.1", claim_11),
    "12": ("VF-Ray is faster than ME-Ray, EME-Ray and ZSweep everywhere", "§7.3, Table 7.3", claim_12),
    "13": ("Blunt, Post, Delta: VF-Ray about 3x faster than EME-Ray and ZSweep, about 3/4 of ME-Ray's time",
           "§7.3, Table 7.3", claim_13),
    "14": ("SPX: the gains over EME-Ray and ZSweep are smaller but still large", "§7.3, Table 7.3", claim_14),
    "15": ("VF-Ray about 10% slower than Bunyk on Blunt and Delta, about 22% on SPX and Post", "§7.3, Table 7.3",
           claim_15),
    "16": ("VF-Ray's time grows in proportion to the pixel count", "§7.3, Table 7.3", claim_16),
    "17": ("VF-Ray is within about 16% of Bunyk's time", "§7.4, Table 7.3", claim_17),
    "18": ("Delta: ZSweep uses about 7x the memory and runs about 3.5x slower than VF-Ray", "§7.4", claim_18),
    "19": ("VF-Ray's cache miss rate is near 0%, ME-Ray's about 1.9%", "§7.4", claim_19),
    "20": ("VF-Ray performs best on the dataset with the fewest faces (Blunt)", "§7.4, Table 7.1", claim_20),
    "21": ("VF-Ray uses 27% to 133% more memory than EVF-Ray", "ch. 6, §7.5, Table 7.4", claim_21),
    "22": ("EVF-Ray is faster than VF-Ray, ME-Ray, EME-Ray and Bunyk everywhere", "§7.5, Table 7.5", claim_22),
    "23": ("Against EVF-Ray: Bunyk 666-699%, ME-Ray 359-622%, EME-Ray 173-516% of the memory; VF-Ray 104-184% "
           "of the time", "Tables 7.4, 7.5 (derived)", claim_23),
    "24": ("CmpNxFc has the largest D1mr, at most 0.82% of VF's data reads", "§8.4, Table 8.2", claim_24),
    "25": ("CmT and FCBT have the second and third largest D1mr", "§8.4, Table 8.2", claim_25),
    "26": ("Every function's D2mr is at most about 0.03% of VF's data reads", "§8.4, Table 8.3", claim_26),
    "27a": ("Whole volume: EVF-Ray - Teste is about 99.97% of D1mr", "§8.4, Fig. 8.3",
            lambda t: _difference(t, "whole", "D1mr", 99.97)),
    "27b": ("Whole volume: EVF-Ray - Teste is about 94.83% of D2mr", "§8.4, Fig. 8.4",
            lambda t: _difference(t, "whole", "D2mr", 94.83)),
    "28a": ("32 faces: EVF-Ray - Teste averages 99.44% of D1mr", "§8.4, Fig. 8.5",
            lambda t: _difference(t, "faces32", "D1mr", 99.44)),
    "28b": ("32 faces: EVF-Ray - Teste averages 98.54% of D2mr", "§8.4, Fig. 8.7",
            lambda t: _difference(t, "faces32", "D2mr", 98.54)),
    "29": ("EVF-Ray - Teste averages 68.43% of EVF-Ray's time", "§8.4, Fig. 8.6",
           lambda t: _difference(t, "whole", "time", 68.43)),
    "30": ("EVF-Ray uses the cache efficiently (tested: its miss counts are very low)", "§8.4, ch. 9", claim_30),
    "31": ("The 32-face subset's computed-faces list is at most 6.25 KB, about 20% of the 32 KB L1", "§8.2",
           claim_31),
    "32": ("ME-Ray saves about 40% of Bunyk's memory but is slower", "§4.1.2, Tables 7.2, 7.3", claim_32),
    "33": ("EME-Ray uses about 1/4 of Bunyk's memory and usually doubles Bunyk's time", "§4.1.3, Tables 7.2, 7.3",
           claim_33),
}  # fmt: skip

# The configs whose data check each claim, the first named when a run's data do not: most need the
# default run's tables; the memory at 4096 and 8192, the miss rates of VF-Ray and ME-Ray and the
# 32-face subset's list need configs/claims.yaml; EME-Ray above 1024 needs the thesis's sweep. The
# Delta claims (6, 18) have none.
DEFAULT, CLAIMS_CONFIG, THESIS = "default", "claims", "thesis"
CHECKED_BY: dict[str, tuple[str, ...]] = {
    **{c: (DEFAULT, THESIS) for c in CLAIMS},
    **{c: (CLAIMS_CONFIG, THESIS) for c in ("5", "8", "9", "10", "19", "31")},
    "4": (THESIS,),
    "6": (),
    "18": (),
}


def not_in_run(claim: str) -> str:
    return f"{NOT_IN_RUN}: needs configs/{CHECKED_BY[claim][0]}.yaml"


def build(t: Tables, run_provenance: prov.Provenance, config: str | None = None) -> pd.DataFrame:
    """``config``: the run's config name. A claim without data in a run whose config is not one
    that checks it is "not checked in this run", naming the config that does; in a config that
    should check it, the missing data stay "not checkable here" with the reason."""
    rows = []
    p = run_provenance.as_dict()
    p["dataset_sha256"] = prov.not_applicable("claims span datasets; see the tables' rows")
    for cid, (statement, source, fn) in CLAIMS.items():
        v = fn(t)
        verdict = v.verdict
        if verdict == NOT_CHECKABLE and CHECKED_BY[cid] and config not in CHECKED_BY[cid]:
            verdict = not_in_run(cid)
        rows.append({"claim": cid, "statement": statement, "source": source, "verdict": verdict, "evidence": v.evidence, **p})
    return pd.DataFrame(rows, columns=COLUMNS)


def write(df: pd.DataFrame, stem: str | os.PathLike[str]) -> None:
    tables.write_table(df, stem, caption="The thesis's claims on our data (numbers as in ../shared/thesis/claims.md)",
                       label="tab:claims", latex_columns=["claim", "statement", "verdict"])  # fmt: skip
