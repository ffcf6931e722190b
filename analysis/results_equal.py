"""Whether two results directories of the same config hold the same results, apart from what is
measured anew each run (times, resident memory, hardware counters) and what records the run itself
(dates, the commit, absolute paths). `make test-slurm` uses it to check that a workflow run through
SLURM jobs produced what a local run produced.

What "equal" means, file by file (paths relative to each results directory):

* the two directories hold the same set of files (temporary ``.NAME.partial-*`` files would be a
  failure too: a finished run leaves none);
* ``logs/**``: only present in both (a log records the run's own paths and times);
* ``*.json``: equal as data after dropping the volatile keys (`VOLATILE_KEY`: ``time_s``,
  ``peak_rss_bytes``, ``papi``, ``date``, ``git_commit``, ``git_dirty``, ``host`` and any key that
  names a time, e.g. ``frame_s``, ``median_ms``) and writing each directory's own absolute path as
  ``<results>``;
* ``*.csv``: the same header, and the same cells in every column whose name is not volatile (same
  rule as the JSON keys); in tables of measured time (`TIME_TABLES`, where every number derives
  from a time, e.g. a percentage of the base algorithm's time) numeric cells are not compared;
* the claims table: as above, with the numbers its evidence quotes masked (they derive from
  measurements) and the verdicts left out, statements compared: a verdict is a threshold on measured
  values (a time ordering, a simulated miss share), so two honest runs may land on either side of it;
* ``*.md``, ``*.tex``, ``*.txt``: the same text once volatile columns of Markdown tables are left
  out and absolute paths, ISO dates and commit hashes are masked; if the table's CSV beside it has volatile columns, or the table is a time table,
  numbers are masked too (the CSV carries the values);
* ``figures/**``: present in both, and PNGs of the same pixel size (a figure may plot times, so its
  numbers are checked through the tables instead);
* Callgrind's results (`LAYOUT_DEPENDENT`: ``valgrind/**``, the cache tables 8.1 to 8.3, EVF-Ray
  against Teste, the miss-rate table, and the scaling stage's Callgrind runs and table): numbers equal within 5% or 256 (whichever is larger), text equal, raw
  ``.callgrind.gz`` files only present. The simulated caches see the program's addresses, and the
  stack and heap of a process start elsewhere when its environment differs (a SLURM job has other
  variables than a local job), so miss counts move by a few percent between runs while the
  instruction and data-read counts stay within a few hundred;
* everything else (meshes ``.tcm``, images ``.png``, ``.npy`` arrays, ...): byte for byte equal.

Usage: ``python -m analysis.results_equal A B`` prints each difference and exits 1 if there is one.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import re
import struct
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

# Keys and column names whose values are measured anew each run or record the run itself. A name is
# split at "_", "." and "/" into tokens; it is volatile if one token is in VOLATILE_TOKENS, or the
# whole name is in VOLATILE_NAMES.
VOLATILE_TOKENS = frozenset(
    {"time", "times", "s", "ms", "us", "ns", "sec", "secs", "seconds", "rss", "papi", "date", "wall", "elapsed"}
)
VOLATILE_NAMES = frozenset(
    {"time_s", "peak_rss_bytes", "git_commit", "git_dirty", "host", "host_name", "frame_cpu", "load_avg", "mhz_per_cpu",
     # ratios of measured times (the peers' and the performance table's frame-time ratios)
     "ratio_median", "ratio_min", "ratio_max"}
)
# Tables whose numbers all derive from measured times.
TIME_TABLES = frozenset({"table_7_3", "table_7_5", "evf_vs_teste_time", "time",
                         # the scaling stage's exponents, fitted to frame times
                         "scaling_fits",
                         # the cluster stage: speedups over measured frame times; the model's
                         # predictions from measured item costs, and the largest mesh from peak RSS
                         "cluster", "cluster_model", "cluster_capacity"})
# Tables whose text cells quote measured numbers (the claims' evidence): their numbers are masked,
# the rest (statements, verdicts) compared.
QUOTING_TABLES = frozenset({"claims"})
# The verdict words of the claims table, masked there (see the module's docstring).
_VERDICT = re.compile(r"\b(holds partly|holds|fails)\b")
# The evidence's account of the rows beside its verdict ("N rows outside the range, direction holds
# everywhere" for a claim that holds partly, "N rows on the other side of 100%" for one that fails):
# it follows the verdict, and is masked with it.
# A claim that holds has no such account, so the clause is removed with the "; " before it (a
# verdict that changes between two runs adds or drops it).
_VERDICT_ROWS = re.compile(
    r"(?:;\s*)?[#\d,]+ rows (outside the range, direction \S+ everywhere|on the other side of [#\d.]+%)")


def _mask_verdicts(text: str) -> str:
    return _VERDICT.sub("<verdict>", _VERDICT_ROWS.sub("", text))

# Files whose numbers come from Callgrind's cache simulation (see the module's docstring).
LAYOUT_DEPENDENT = (
    re.compile(r"^valgrind/"),
    re.compile(r"^tables/(table_8_[0-9]+|evf_vs_teste|miss_rates)\.[a-z]+$"),
    # the scaling stage's Callgrind runs and its table, which carries their misses a step
    re.compile(r"^scaling/callgrind/"),
    re.compile(r"^tables/scaling\.[a-z]+$"),
)
LAYOUT_RELATIVE = 0.05
LAYOUT_ABSOLUTE = 256

_PARTIAL = re.compile(r"\.partial-[0-9a-f]+")
_ISO_DATE = re.compile(r"\d{4}-\d{2}-\d{2}[T ]\d{2}:\d{2}(:\d{2}(\.\d+)?)?Z?")
_COMMIT = re.compile(r"\b[0-9a-f]{40}\b")
# A number, with "," or LaTeX's "{,}" as thousands separator (a count near 1,000 may be written
# with one in one run and without in the other).
_NUMBER = re.compile(r"[-+]?\d(?:[\d,.]|\{,\}(?=\d))*(?:[eE][-+]?\d+)?")


def volatile(name: str) -> bool:
    if name in VOLATILE_NAMES:
        return True
    return any(t in VOLATILE_TOKENS for t in re.split(r"[_./\s-]+", name.lower()) if t)


def _files(root: Path) -> set[str]:
    return {p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file()}


def _normalise_json(value: Any, root: str) -> Any:
    if isinstance(value, dict):
        return {k: _normalise_json(v, root) for k, v in value.items() if not volatile(k)}
    if isinstance(value, list):
        return [_normalise_json(v, root) for v in value]
    if isinstance(value, str):
        return _PARTIAL.sub(".partial-*", value.replace(root, "<results>"))
    return value


def _mask_text(text: str, root: str, numbers: bool) -> str:
    text = text.replace(root, "<results>")
    text = _ISO_DATE.sub("<date>", text)
    text = _COMMIT.sub("<commit>", text)
    return _NUMBER.sub("#", text) if numbers else text


def layout_dependent(rel: str) -> bool:
    return any(p.search(rel) for p in LAYOUT_DEPENDENT)


def close(x: float, y: float) -> bool:
    return abs(x - y) <= max(LAYOUT_RELATIVE * max(abs(x), abs(y)), LAYOUT_ABSOLUTE)


def _tolerant_equal(a: Any, b: Any) -> bool:
    """Equal data, numbers within the layout tolerance."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_tolerant_equal(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_tolerant_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return close(float(a), float(b))
    return a == b


def _is_number(cell: str) -> bool:
    try:
        float(cell.replace(",", ""))
    except ValueError:
        return False
    return True


def _table_name(rel: str) -> str:
    return Path(rel).stem


def _csv_rows(path: Path) -> list[list[str]]:
    return list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))


def _compare_csv(rel: str, a: Path, b: Path, roots: tuple[str, str]) -> Iterator[str]:
    ra, rb = _csv_rows(a), _csv_rows(b)
    if not ra or not rb:
        if ra != rb:
            yield f"{rel}: one of the two is empty"
        return
    if ra[0] != rb[0]:
        yield f"{rel}: headers differ: {ra[0]} != {rb[0]}"
        return
    if len(ra) != len(rb):
        yield f"{rel}: {len(ra) - 1} rows != {len(rb) - 1} rows"
        return
    header = ra[0]
    time_table = _table_name(rel) in TIME_TABLES
    tolerant = layout_dependent(rel)
    for i, (row_a, row_b) in enumerate(zip(ra[1:], rb[1:]), start=2):
        if len(row_a) != len(row_b):
            yield f"{rel}:{i}: rows of different lengths"
            continue
        for col, x, y in zip(header, row_a, row_b):
            if volatile(col):
                continue
            x, y = x.replace(roots[0], "<results>"), y.replace(roots[1], "<results>")
            if _table_name(rel) in QUOTING_TABLES:
                if col == "verdict":
                    continue
                x, y = _VERDICT_ROWS.sub("", _NUMBER.sub("#", x)), _VERDICT_ROWS.sub("", _NUMBER.sub("#", y))
            if time_table and _is_number(x) and _is_number(y):
                continue
            if tolerant and _is_number(x) and _is_number(y) and close(float(x.replace(",", "")), float(y.replace(",", ""))):
                continue
            # A percentage of the difference between two layout-dependent counts (EVF-Ray against
            # Teste): the counts are compared within the tolerance; their small difference, and so
            # its percentage, can change sign between two honest runs.
            if tolerant and col.endswith("_pct") and _is_number(x) and _is_number(y):
                continue
            if x != y:
                yield f"{rel}:{i}: column {col!r}: {x!r} != {y!r}"


def _png_size(path: Path) -> tuple[int, int] | None:
    head = path.read_bytes()[:24]
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


def _drop_volatile_columns(text: str, names: list[str] | None = None) -> str:
    """A Markdown table without its volatile columns (named by its first ``|`` row, or by ``names``,
    the CSV's machine names, where the Markdown header is in words and has as many columns); other
    text as is."""
    keep: list[bool] | None = None
    out = []
    for line in text.splitlines():
        if not line.startswith("|"):
            keep = None
            out.append(line)
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if keep is None:
            keep = [not volatile(c) for c in (names if names and len(names) == len(cells) else cells)]
        out.append(" | ".join(c for c, k in zip(cells, keep) if k) if len(cells) == len(keep) else line)
    return "\n".join(out)


def _compare_text(rel: str, a: Path, b: Path, roots: tuple[str, str]) -> Iterator[str]:
    sibling = a.with_suffix(".csv")
    numbers = _table_name(rel) in TIME_TABLES | QUOTING_TABLES or layout_dependent(rel)
    names = None
    if sibling.is_file():
        rows = _csv_rows(sibling)
        numbers = numbers or bool(rows and any(volatile(c) for c in rows[0]))
        names = rows[0] if rows else None
    ta = _mask_text(_drop_volatile_columns(a.read_text(encoding="utf-8"), names), roots[0], numbers)
    tb = _mask_text(_drop_volatile_columns(b.read_text(encoding="utf-8"), names), roots[1], numbers)
    if _table_name(rel) in QUOTING_TABLES:
        ta, tb = _mask_verdicts(ta), _mask_verdicts(tb)
    ta, tb = ta.splitlines(), tb.splitlines()
    if ta != tb:
        for n, (x, y) in enumerate(zip(ta, tb), start=1):
            if x != y:
                yield f"{rel}:{n}: {x!r} != {y!r}"
                return
        yield f"{rel}: {len(ta)} lines != {len(tb)} lines"


def compare_file(rel: str, a: Path, b: Path, roots: tuple[str, str]) -> list[str]:
    """The differences between one file of each directory (empty if they are equal)."""
    top = rel.split("/", 1)[0]
    suffix = Path(rel).suffix.lower()
    if top == "logs":
        return []
    if top == "figures":
        if suffix == ".png" and _png_size(a) != _png_size(b):
            return [f"{rel}: PNG sizes differ: {_png_size(a)} != {_png_size(b)}"]
        if a.stat().st_size == 0 or b.stat().st_size == 0:
            return [f"{rel}: empty"]
        return []
    if layout_dependent(rel) and rel.endswith(".callgrind.gz"):
        return [] if a.stat().st_size and b.stat().st_size else [f"{rel}: empty"]
    if suffix == ".json":
        try:
            ja, jb = json.loads(a.read_text(encoding="utf-8")), json.loads(b.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            return [f"{rel}: not JSON: {e}"]
        na, nb = _normalise_json(ja, roots[0]), _normalise_json(jb, roots[1])
        same = _tolerant_equal(na, nb) if layout_dependent(rel) else na == nb
        return [] if same else [f"{rel}: JSON differs (apart from volatile keys): {_first_difference(na, nb)}"]
    if suffix == ".csv":
        return list(_compare_csv(rel, a, b, roots))
    if suffix in (".md", ".tex", ".txt"):
        return list(_compare_text(rel, a, b, roots))
    return [] if a.read_bytes() == b.read_bytes() else [f"{rel}: bytes differ"]


def _first_difference(x: Any, y: Any, where: str = "") -> str:
    if isinstance(x, dict) and isinstance(y, dict):
        for k in sorted(set(x) | set(y)):
            if k not in x or k not in y:
                return f"{where}/{k}: only in {'the second' if k not in x else 'the first'}"
            if x[k] != y[k]:
                return _first_difference(x[k], y[k], f"{where}/{k}")
    if isinstance(x, list) and isinstance(y, list) and len(x) == len(y):
        for i, (u, v) in enumerate(zip(x, y)):
            if u != v:
                return _first_difference(u, v, f"{where}[{i}]")
    return f"{where or '/'}: {x!r} != {y!r}"


def compare_dirs(a: Path, b: Path) -> list[str]:
    """Every difference between results directories ``a`` and ``b`` (empty if they are equal)."""
    a, b = Path(a).resolve(), Path(b).resolve()
    for d in (a, b):
        if not d.is_dir():
            return [f"{d}: not a directory"]
    fa, fb = _files(a), _files(b)
    diffs = [f"{rel}: only in {a}" for rel in sorted(fa - fb)]
    diffs += [f"{rel}: only in {b}" for rel in sorted(fb - fa)]
    diffs += [f"{rel}: a temporary file was left behind" for rel in sorted(fa | fb) if ".partial-" in rel]
    roots = (str(a), str(b))
    for rel in sorted(fa & fb):
        diffs += compare_file(rel, a / rel, b / rel, roots)
    return diffs


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("first", type=Path)
    p.add_argument("second", type=Path)
    args = p.parse_args(argv)
    diffs = compare_dirs(args.first, args.second)
    n = len(_files(args.first)) if args.first.is_dir() else 0
    for d in diffs:
        print(f"results_equal: {d}", file=sys.stderr)
    if diffs:
        print(f"results_equal: {len(diffs)} differences between {args.first} and {args.second}", file=sys.stderr)
        return 1
    print(f"results_equal: {args.first} and {args.second} hold the same results ({n} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
