#!/usr/bin/env bash
# Reproduces the thesis' Table 6.3 on E1-E4: for each experiment, `lsmap map`
# in paper mode, then in fast mode without the steps beyond the thesis
# (--register none --guard-tolerance 0), then with fast mode's defaults (guard
# and registration), back to back in the same run (so the ratios compare like
# with like on a shared, noisy machine), and writes
# perf-reports/table-6.3.{md,json}: per-phase times, paper/fast ratios,
# total / (factorization of M1 + M2), quality metrics side by side (and the
# ground-truth error where the experiment has one), peak memory, threads, commit.
#
# Usage: bench/table_6_3.sh [BUILD_DIR] [EXPERIMENTS...]   (default: build, e1 e2 e3 e4)
# Env: LSMAP_THREADS (default 2, as in CI), LSMAP_SHARED_DATA (default ../shared/data),
#      LSMAP_TABLE_OUT (report folder, default perf-reports), LSMAP_GT_MAX_VERTICES
#      (vertices of M1' scored against the ground truth, default 5000; 0 = all).
# Paper mode is the slow baseline: about 45 minutes for all four on 2 cores.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
shift $(($# < 1 ? $# : 1))
experiments=("${@:-e1 e2 e3 e4}")
experiments=(${experiments[@]})
threads="${LSMAP_THREADS:-2}"
shared="${LSMAP_SHARED_DATA:-$here/../shared/data}"
report_dir="${LSMAP_TABLE_OUT:-$here/perf-reports}"
out="$here/.cache/runs/table-6.3"
lsmap="$build/tools/lsmap"
source "$here/bench/experiments.sh"

# The commit the runs are made at (with +dirty for uncommitted changes).
commit="$(git -C "$here" rev-parse --short HEAD)"
[[ -z "$(git -C "$here" status --porcelain --untracked-files=no)" ]] || commit="$commit+dirty"
rm -rf "$out"
mkdir -p "$out" "$report_dir"
for e in "${experiments[@]}"; do
  # paper: the thesis as written; fast: the same method engineered (no guard, no
  # registration: like for like with paper); default: fast mode's defaults
  # (enrichment guard and registration, beyond the thesis).
  for mode in paper fast default; do
    dir="$out/$e/$mode"
    echo "== $e $mode ($threads threads)"
    mkdir -p "$out/$e"
    case $mode in
      paper) flags=(--mode paper) ;;
      fast) flags=(--mode fast --register none --guard-tolerance 0) ;;
      default) flags=(--mode fast) ;;
    esac
    # The 1-minute load average before and after the run: on a shared machine it says
    # which times were taken under load.
    cut -d' ' -f1 /proc/loadavg > "$out/$e/$mode.load"
    /usr/bin/time -f "%M" -o "$out/$e/$mode.rss" "$lsmap" map "${m1[$e]}" "${m2[$e]}" \
      -l "${lm[$e]}" -o "$dir" "${flags[@]}" --threads "$threads" --progress none ||
      { echo "table_6_3.sh: lsmap map failed for $e ($mode)" >&2; exit 1; }
    mv "$out/$e/$mode.rss" "$dir/peak_rss_kib.txt"
    { cat "$out/$e/$mode.load"; cut -d' ' -f1 /proc/loadavg; } > "$dir/load.txt"
    rm "$out/$e/$mode.load"
    if [[ -n "${gt[$e]:-}" && -f "${gt[$e]}" ]]; then
      "$lsmap" eval "$dir/m1_as_m2.obj" "${m2[$e]}" --gt "${gt[$e]}" --gt-format dense \
        --max-vertices "${LSMAP_GT_MAX_VERTICES:-5000}" --threads "$threads" \
        --out "$dir/ground_truth.json" > /dev/null
    fi
  done
done

TABLE_COMMIT="$commit" python3 "$here/bench/table_6_3_report.py" "$here" "$out" "$report_dir" "$threads" "${experiments[@]}"
