#!/usr/bin/env bash
# Builds the libFuzzer targets (cpp/fuzz/*.cpp) with clang, ASan and UBSan in build-fuzz/, then
# runs each for FUZZ_SECONDS seconds, one after the other, starting from the committed seeds.
#
#   scripts/fuzz.sh                 # every target, 20 s each (about 2 minutes plus the build)
#   FUZZ_SECONDS=120 scripts/fuzz.sh fuzz_vtk_legacy
#   FUZZ_SUMMARY=out.tsv scripts/fuzz.sh   # also one line per target: target, inputs executed,
#                                          # seconds, findings, coverage (libFuzzer's last cov:)
#
# Exits non-zero if any target finds a crash, leak, timeout or sanitizer report; the input is
# kept in build-fuzz/findings/<target>-crash-*. Reproduce one with
#   build-fuzz/bin/<target> build-fuzz/findings/<file>
# New interesting inputs go to build-fuzz/corpus/<target>/ (not the committed seeds), so that
# later runs start from what earlier ones found.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
seconds="${FUZZ_SECONDS:-20}"
# Inputs up to 8 KiB: enough for every format's seeds and their mutations, small enough that each
# run is fast. 2 GiB per process leaves room on a 2-core / 24 GiB machine.
max_len="${FUZZ_MAX_LEN:-8192}"
rss_mb="${FUZZ_RSS_MB:-2048}"

echo "fuzz: configuring $build (clang, -DTETCAST_FUZZ=ON)"
# -g1 (line tables): enough for the sanitizers' stack traces, and a shorter build than -g.
CC=clang CXX=clang++ cmake -S "$root/cpp" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" \
  -DTETCAST_FUZZ=ON -DTETCAST_TESTS=OFF -DTETCAST_APPS=OFF >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
mv "$build.configure.log" "$build/configure.log"
echo "fuzz: building"
cmake --build "$build" -- -j2

if [ "$#" -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for src in "$root"/cpp/fuzz/*.cpp; do targets+=("$(basename "$src" .cpp)"); done
fi

mkdir -p "$build/findings"
summary="${FUZZ_SUMMARY:-}"
if [ -n "$summary" ]; then
  printf 'target\texecuted\tseconds\tfindings\tcoverage\tfeatures\n' >"$summary.partial"
fi
failed=()
for t in "${targets[@]}"; do
  bin="$build/bin/$t"
  [ -x "$bin" ] || { echo "fuzz: no such target: $t" >&2; exit 2; }
  seeds="$root/cpp/fuzz/corpus/$t"
  work="$build/corpus/$t"
  mkdir -p "$work"
  dict=()
  [ -f "$root/cpp/fuzz/$t.dict" ] && dict=(-dict="$root/cpp/fuzz/$t.dict")
  echo "fuzz: $t for ${seconds}s (max_len $max_len, rss limit ${rss_mb} MB; log $build/$t.log)"
  # libFuzzer's periodic status lines (exec/s, coverage) go to the log; a summary is shown below.
  before=$(find "$build/findings" -name "$t-*" | wc -l)
  start=$(date +%s%N)
  status=0
  "$bin" "$work" "$seeds" "${dict[@]}" -max_total_time="$seconds" -max_len="$max_len" \
      -rss_limit_mb="$rss_mb" -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$build/findings/$t-" >"$build/$t.log" 2>&1 || status=$?
  if [ -n "$summary" ]; then
    elapsed=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
    executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/$t.log" | tail -1)
    # The last status line's coverage (edges) and features; a run that crashed at once has none.
    cov=$(grep -oE ' cov: [0-9]+' "$build/$t.log" | tail -1 | grep -oE '[0-9]+' || true)
    ft=$(grep -oE ' ft: [0-9]+' "$build/$t.log" | tail -1 | grep -oE '[0-9]+' || true)
    found=$(( $(find "$build/findings" -name "$t-*" | wc -l) - before ))
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "${executed:-}" "$elapsed" "$found" "${cov:-}" "${ft:-}" >>"$summary.partial"
  fi
  if [ "$status" -eq 0 ]; then
    grep -E "^stat::(number_of_executed_units|peak_rss_mb|new_units_added)" "$build/$t.log" | sed 's/^/  /' || true
    echo "  ok: $(find "$work" -type f | wc -l) inputs in $work"
  else
    failed+=("$t")
    echo "  FINDING in $t:"
    grep -E "ERROR: |runtime error|SUMMARY|fuzz: |FINDING|Test unit written" "$build/$t.log" | head -8 | sed 's/^/  /'
  fi
done

[ -n "$summary" ] && mv "$summary.partial" "$summary"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz: findings in: ${failed[*]} (inputs in $build/findings/)"
  exit 1
fi
echo "fuzz: no findings in ${#targets[@]} targets"
