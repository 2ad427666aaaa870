#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan + coverage),
# collects their seeds and runs each one for a bounded time.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_HARNESS] [HARNESS...]
#   SECONDS_PER_HARNESS  default 60
#   HARNESS              any of: obj off ply stl landmarks_csv landmarks_json
#                        picked_points dense_map (default: all)
# Environment:
#   LSMAP_FUZZ_BUILD_DIR  build tree (default: build-fuzz)
#   LSMAP_FUZZ_WORK       corpora and crashes (default: <build tree>/work); the
#                         corpora grow across runs, crashes land in crashes/<harness>/
#   LSMAP_JOBS            build jobs (default: nproc)
#   LSMAP_FUZZ_MAX_LEN    longest input in bytes (default 8192, and 131072 for
#                         landmarks_json, whose deep-nesting seed has 100k levels;
#                         longer seeds are cut)
#
# Prints executions per harness; exits 1 if any harness found a crash, a leak,
# a timeout (> 10 s for one input), an out-of-memory (> 2 GB) or a sanitizer
# report, leaving the input under crashes/<harness>/ (reproduce with
# `build-fuzz/fuzz/fuzz_<harness> FILE`).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=${1:-60}
shift || true
all=(obj off ply stl landmarks_csv landmarks_json picked_points dense_map)
harnesses=("$@")
((${#harnesses[@]})) || harnesses=("${all[@]}")
build="${LSMAP_FUZZ_BUILD_DIR:-$here/build-fuzz}"
work="${LSMAP_FUZZ_WORK:-$build/work}"
jobs="${LSMAP_JOBS:-$(nproc)}"
max_len_of() {
  if [[ -n ${LSMAP_FUZZ_MAX_LEN:-} ]]; then echo "$LSMAP_FUZZ_MAX_LEN"
  elif [[ $1 == landmarks_json ]]; then echo 131072
  else echo 8192; fi
}

"$here/scripts/setup.sh"

start=$(date +%s)
CC=clang CXX=clang++ cmake -S "$here" -B "$build" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DLSMAP_FUZZ=ON -DLSMAP_SANITIZE=ON \
  -DLSMAP_BUILD_TESTS=OFF -DLSMAP_BUILD_TOOLS=OFF -DLSMAP_BUILD_BENCH=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=(--target "fuzz_$h"); done
cmake --build "$build" -j "$jobs" "${targets[@]}"
echo "fuzz: build took $(($(date +%s) - start)) s"

seeds="$work/seeds"
rm -rf "$seeds"
"$here/fuzz/collect_seeds.sh" "$seeds"

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
summary=()
for h in "${harnesses[@]}"; do
  corpus="$work/corpus/$h"
  crashes="$work/crashes/$h"
  log="$work/logs/$h.log"
  mkdir -p "$corpus" "$crashes" "$(dirname "$log")"
  args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$(max_len_of "$h")"
        -print_final_stats=1 -artifact_prefix="$crashes/")
  [[ -f $here/fuzz/dicts/$h.dict ]] && args+=(-dict="$here/fuzz/dicts/$h.dict")
  echo "fuzz: running fuzz_$h for $seconds s"
  status=0
  "$build/fuzz/fuzz_$h" "${args[@]}" "$corpus" "$seeds/$h" >"$log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2 || true)
  units=$(find "$corpus" -type f | wc -l)
  line=$(printf '%-16s %10s execs  cov %6s  corpus %5d  status %d' "$h" "${execs:-?}" "${cov:-?}" "$units" "$status")
  summary+=("$line")
  echo "fuzz: $line"
  if ((status != 0)); then
    failed+=("$h")
    echo "fuzz: fuzz_$h FAILED; log $log, inputs in $crashes:" >&2
    ls -l "$crashes" >&2 || true
    grep -E 'ERROR|SUMMARY|INVARIANT|terminate|what\(\)|#[0-9]+ 0x' "$log" | head -40 >&2 || true
  fi
done

echo "fuzz: summary (${seconds} s per harness, total $(($(date +%s) - start)) s)"
printf '  %s\n' "${summary[@]}"
if ((${#failed[@]})); then
  echo "fuzz: findings in: ${failed[*]}" >&2
  exit 1
fi
