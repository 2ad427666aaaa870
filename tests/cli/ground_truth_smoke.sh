#!/usr/bin/env bash
# Smoke test of the ground-truth evaluation (bench/ground_truth.sh in small):
# TOSCA wolf0 -> wolf1 (4344 v each, identity ground truth), 20 landmarks from
# `lsmap-experiments gt-landmarks`, `lsmap map --mode fast` landmarks-only and
# with 1 enrichment iteration (both without the registration stage), and the
# fast default (1 iteration, then the registration), scored by
# `lsmap eval --gt identity`.
# Usage: ground_truth_smoke.sh LSMAP EXPERIMENTS SHARED_DATA
#
# Measured (commit 7d14596, 2 threads): mean GT error 0.0437 landmarks-only,
# 0.0404 after 1 iteration. Asserted: exit codes 0, the DESIGN report keys,
# 1 iteration < UPPER (about 2x the measured value) and < landmarks-only; the
# registered map < landmarks-only (measured 0.0186 at 1 iteration, commit b11e791).
set -u
lsmap=$1
experiments=$2
data=$3
upper=0.08
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

m1="$data/gt-correspondence/tosca/wolf0.off"
m2="$data/gt-correspondence/tosca/wolf1.off"
[[ -f "$m1" && -f "$m2" ]] || { echo "FAIL: missing $m1 or $m2" >&2; exit 1; }

"$experiments" gt-landmarks --m1 "$m1" --m2 "$m2" --gt identity --count 20 \
  --out "$tmp/landmarks.csv" --quiet || fail "gt-landmarks exited with $?"
pairs=$(grep -cv '^#' "$tmp/landmarks.csv" 2>/dev/null)
[[ "$pairs" == 20 ]] || fail "gt-landmarks wrote $pairs pairs, expected 20"
# Identity ground truth: every pair is i,i.
awk -F, '!/^#/ && $1 != $2 { bad = 1 } END { exit bad }' "$tmp/landmarks.csv" ||
  fail "gt-landmarks: a pair is not i,i under the identity"

# mean_of EVAL_JSON: the top-level "mean" of `lsmap eval`'s JSON.
mean_of() { sed -n 's/^  "mean": \([-0-9.eE+]*\),\{0,1\}$/\1/p' "$1"; }

declare -A mean
for it in 0 1 reg; do
  out="$tmp/it$it"
  reg=(--register none)
  iterations=$it
  [[ $it == reg ]] && { reg=(); iterations=1; }
  "$lsmap" map "$m1" "$m2" --landmarks "$tmp/landmarks.csv" --out "$out" --mode fast \
    --iterations "$iterations" "${reg[@]}" --threads 2 --progress none >"$tmp/map$it.log" 2>&1 ||
    { fail "map --iterations $it exited with $?: $(tail -n 1 "$tmp/map$it.log")"; continue; }
  for key in mode threads inputs constraints timings_s metrics; do
    grep -q "^  \"$key\":" "$out/report.json" || fail "report.json (it=$it) lacks key \"$key\""
  done
  grep -q '^  "mode": "fast"' "$out/report.json" || fail "report.json (it=$it): mode is not fast"
  "$lsmap" eval "$out/m1_as_m2.obj" "$m2" --gt identity --threads 2 --out "$tmp/eval$it.json" \
    >/dev/null 2>"$tmp/eval$it.log" ||
    { fail "eval (it=$it) exited with $?: $(tail -n 1 "$tmp/eval$it.log")"; continue; }
  mean[$it]=$(mean_of "$tmp/eval$it.json")
  [[ -n "${mean[$it]}" ]] || fail "eval (it=$it): no numeric mean in $tmp/eval$it.json"
done

if [[ -n "${mean[0]:-}" && -n "${mean[1]:-}" ]]; then
  echo "mean GT error: landmarks-only ${mean[0]}, 1 iteration ${mean[1]} (bound $upper)"
  awk -v a="${mean[1]}" -v u="$upper" 'BEGIN { exit !(a < u) }' ||
    fail "mean GT error after 1 iteration ${mean[1]} is not below $upper"
  awk -v a="${mean[1]}" -v b="${mean[0]}" 'BEGIN { exit !(a < b) }' ||
    fail "mean GT error after 1 iteration ${mean[1]} is not below landmarks-only ${mean[0]}"
fi
if [[ -n "${mean[0]:-}" && -n "${mean[reg]:-}" ]]; then
  echo "mean GT error with the registration stage: ${mean[reg]}"
  awk -v a="${mean[reg]}" -v b="${mean[0]}" 'BEGIN { exit !(a < b) }' ||
    fail "mean GT error of the registered map ${mean[reg]} is not below landmarks-only ${mean[0]}"
fi

if [[ $failures -gt 0 ]]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "ground_truth_smoke: ok"
