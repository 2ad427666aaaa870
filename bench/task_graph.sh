#!/usr/bin/env bash
# Issue 16 item 4: runs bench_stages (fast mode's map with per-side stage
# times) at 1 and 2 threads, alternating, REPEATS times per pair, recording the
# load average before each run, then bench/task_graph.py summarises the runs
# (medians) as markdown on stdout.
#
# Usage: bench/task_graph.sh [BUILD_DIR] [PAIRS...]   (pairs: 0 = cow->bull, 1 = E1; default both)
# Env: REPEATS (default 5), TASK_GRAPH_OUT (run folder, default .cache/runs/task-graph),
#      VARIANTS ("name=binary ...", default "new=BUILD_DIR/bench/bench_stages"): binaries
#      alternated within each repeat, e.g. a copy of an older build against this one;
#      THREADS (default "1 2"; the summary's bounds need both).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
shift $(($# < 1 ? $# : 1))
pairs=("${@:-0 1}")
pairs=(${pairs[@]})
repeats="${REPEATS:-5}"
read -r -a variants <<< "${VARIANTS:-new=$build/bench/bench_stages}"
out="${TASK_GRAPH_OUT:-$here/.cache/runs/task-graph}"
mkdir -p "$out"
rm -f "$out"/run-*.json
for ((r = 0; r < repeats; ++r)); do
  for p in "${pairs[@]}"; do
    # Alternate the order of the thread counts and of the variants between repeats.
    read -r -a order <<< "${THREADS:-1 2}"
    if ((r % 2 == 1)); then order=($(printf '%s\n' "${order[@]}" | tac)); fi
    for t in "${order[@]}"; do
      for ((k = 0; k < ${#variants[@]}; ++k)); do
        v="${variants[$(((k + r) % ${#variants[@]}))]}"
        name="${v%%=*}" bin="${v#*=}"
        f="$out/run-$name-$p-$t-$r.json"
        load="$(cut -d' ' -f1-3 /proc/loadavg)"
        "$bin" --benchmark_filter="BM_FastMapStages/$p/$t/" \
          --benchmark_format=json --benchmark_out="$f" --benchmark_out_format=json > /dev/null
        python3 -c 'import json, sys
f, load = sys.argv[1], sys.argv[2]
d = json.load(open(f))
d["load_before"] = [float(x) for x in load.split()]
json.dump(d, open(f, "w"))' "$f" "$load"
        echo "$name pair $p threads $t repeat $r: load $load" >&2
      done
    done
  done
done
python3 "$here/bench/task_graph.py" "$out"
