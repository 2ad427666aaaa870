#!/usr/bin/env bash
# Performance-regression gate: counts the instructions (valgrind's callgrind,
# event Ir) that a few small fixed lsmap workloads execute and compares them
# with the committed baseline perf-reports/perf-gate-baseline.json.
#
# Instruction counts, unlike seconds, do not depend on what else the machine is
# doing, so the gate is repeatable on a noisy shared CI machine (measured spread
# between runs: at most 0.0002 %, with both cores loaded or not; docs/profiling.md).
#
# Usage:
#   scripts/perf_gate.sh [BUILD_DIR]            compare with the baseline (CI step)
#   scripts/perf_gate.sh --update [BUILD_DIR]   rewrite the baseline on purpose
#   scripts/perf_gate.sh --repeat N [BUILD_DIR] run every workload N times, report the spread
#   scripts/perf_gate.sh --only REGEX ...       only the workloads whose name matches
# BUILD_DIR defaults to $LSMAP_BUILD_DIR or build/ (the Release tree that
# scripts/test.sh builds). The gate uses BUILD_DIR/tools/lsmap as it is;
# --update first brings that target up to date (cmake --build --target lsmap).
#
# Verdicts: a workload fails when it executes more than tolerance_pct (5 %)
# instructions over its baseline; one that got more than 5 % cheaper passes
# with a note suggesting a re-baseline (so that the gain is kept). Exit 1 on a
# failure, 2 on bad usage or a missing baseline or tool.
#
# When to re-baseline (--update): after a change that is meant to change the
# cost (an optimisation, a deliberate algorithmic change, a new default), or
# after the toolchain changed (compiler, valgrind, CHOLMOD, OpenBLAS, Embree,
# TBB or glibc packages: the gate warns when the recorded versions differ).
# Record it from the Release build of exactly the tree you are about to commit
# (one command: scripts/perf_gate.sh --update), commit the new baseline with
# the change, and say in the commit message why the cost moved (which change,
# by how much). Never re-baseline to silence a regression you did not mean.
#
# Fixed environment (so that another machine of the same kind counts the same):
#   --threads 1, OMP_NUM_THREADS=1, OMP_THREAD_LIMIT=1 (CHOLMOD's supernodal
#   code asks libgomp for 4 threads whatever OMP_NUM_THREADS says; the limit
#   keeps all work on the main thread), OPENBLAS_NUM_THREADS=1,
#   OPENBLAS_CORETYPE=Haswell (Debian's OpenBLAS is DYNAMIC_ARCH and picks its
#   kernels from CPUID; valgrind hides AVX-512, so the AVX2 "Haswell" kernels are
#   what valgrind can run on any x86-64-v3 machine), LC_ALL=C, an empty HOME,
#   and nothing else from the caller's environment (env -i).
# Only instructions executed inside main() are counted (--toggle-collect=main):
# the dynamic loader and static initialisers (~14M Ir, set by the library
# versions) are left out.
#
# Environment:
#   LSMAP_PERF_GATE_OUT       where callgrind.out.* files are kept (default
#                             BUILD_DIR/perf-gate); inspect them with
#                             callgrind_annotate --inclusive=yes FILE | head -40
#   LSMAP_PERF_GATE_BASELINE  baseline file (default perf-reports/perf-gate-baseline.json)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
baseline="${LSMAP_PERF_GATE_BASELINE:-$here/perf-reports/perf-gate-baseline.json}"

update=0
repeat=1
only=""
build=""
while (($#)); do
  case "$1" in
    --update) update=1 ;;
    --repeat) repeat="${2:?--repeat needs a count}"; shift ;;
    --only) only="${2:?--only needs a regex}"; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "perf_gate: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) [[ -z "$build" ]] || { echo "perf_gate: one BUILD_DIR only" >&2; exit 2; }; build="$1" ;;
  esac
  shift
done
build="${build:-${LSMAP_BUILD_DIR:-$here/build}}"
[[ -d "$build" ]] || { echo "perf_gate: build folder $build does not exist (run scripts/test.sh or cmake --build build --target lsmap first)" >&2; exit 2; }
build="$(cd "$build" && pwd)"
if ((update)); then
  # A baseline must come from the tree being committed: bring lsmap up to date first.
  cmake --build "$build" -j "${LSMAP_JOBS:-$(nproc)}" --target lsmap
fi
lsmap="$build/tools/lsmap"
[[ -x "$lsmap" ]] || { echo "perf_gate: $lsmap not found (cmake --build $build --target lsmap)" >&2; exit 2; }
btype="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null || true)"
if [[ "$btype" != "Release" ]]; then
  echo "perf_gate: $build is a '${btype:-unknown}' build; the baseline is for Release" >&2
  exit 2
fi
if [[ "$(uname -m)" != "x86_64" ]] || ! grep -qw avx2 /proc/cpuinfo || ! grep -qw fma /proc/cpuinfo; then
  echo "perf_gate: needs an x86-64 CPU with AVX2 and FMA (OPENBLAS_CORETYPE=Haswell); this is $(uname -m)" >&2
  exit 2
fi
if ! command -v valgrind >/dev/null; then
  echo "perf_gate: installing valgrind"
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends valgrind
fi
valgrind="$(command -v valgrind)"
command -v python3 >/dev/null || { echo "perf_gate: python3 is needed" >&2; exit 2; }
meshes=".cache/cgal-data/data/meshes"
[[ -f "$here/$meshes/cow.off" ]] || "$here/scripts/setup.sh"

out="${LSMAP_PERF_GATE_OUT:-$build/perf-gate}"
rm -rf "$out"
mkdir -p "$out/home"

# name|arguments of lsmap (paths relative to the repository root; @OUT@ is a
# scratch folder). Keep them small: under callgrind they run ~100x slower.
workloads=(
  "map-e2-fast|map data/e2/m1.off data/e2/m2.off -l data/e2/landmarks.csv -o @OUT@ --mode fast --iterations 3 --no-metrics --threads 1 --progress none"
  "map-e2-paper|map data/e2/m1.off data/e2/m2.off -l data/e2/landmarks.csv -o @OUT@ --mode paper --iterations 2 --no-metrics --threads 1 --progress none"
  "map-cow-bull-fast|map $meshes/cow.off $meshes/bull.off -l data/demo/cow_bull_landmarks.csv -o @OUT@ --mode fast --iterations 1 --no-metrics --threads 1 --progress none"
  "lsmesh-cow-100|lsmesh $meshes/cow.off --constraints 100 -o @OUT@/cow.ply --threads 1 --progress none"
)

run_env=(env -i "PATH=/usr/bin:/bin" "HOME=$out/home" "LC_ALL=C"
         OMP_NUM_THREADS=1 OMP_THREAD_LIMIT=1 OMP_WAIT_POLICY=passive
         OPENBLAS_NUM_THREADS=1 OPENBLAS_CORETYPE=Haswell)

cd "$here"
results="$out/results.tsv"
: > "$results"
gate_start=$(date +%s)
for w in "${workloads[@]}"; do
  name="${w%%|*}"
  args="${w#*|}"
  [[ -z "$only" || "$name" =~ $only ]] || continue
  for ((r = 1; r <= repeat; r++)); do
    scratch="$out/scratch-$name"
    rm -rf "$scratch"; mkdir -p "$scratch"
    # shellcheck disable=SC2086  # the argument list is split on purpose
    set -- ${args//@OUT@/$scratch/out}
    t0=$(date +%s.%N)
    if ! "${run_env[@]}" "$valgrind" --tool=callgrind --toggle-collect=main \
           --callgrind-out-file="$out/callgrind.out.$name.$r" \
           --log-file="$out/valgrind.$name.$r.log" \
           "$lsmap" "$@" > "$out/lsmap.$name.$r.log" 2>&1; then
      echo "perf_gate: $name failed; see $out/lsmap.$name.$r.log and $out/valgrind.$name.$r.log" >&2
      tail -5 "$out/lsmap.$name.$r.log" >&2
      exit 1
    fi
    t1=$(date +%s.%N)
    ir="$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$out/callgrind.out.$name.$r")"
    [[ -n "$ir" ]] || ir="$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$out/callgrind.out.$name.$r")"
    [[ -n "$ir" ]] || { echo "perf_gate: no totals in $out/callgrind.out.$name.$r" >&2; exit 1; }
    secs="$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')"
    printf '%s\t%s\t%s\t%s\n' "$name" "$ir" "$secs" "$args" >> "$results"
    printf 'perf_gate: %-20s run %d: %15s Ir  (%s s under callgrind)\n' "$name" "$r" "$ir" "$secs"
    rm -rf "$scratch"
  done
done
gate_end=$(date +%s)
[[ -s "$results" ]] || { echo "perf_gate: no workload matches --only '$only'" >&2; exit 2; }
echo "perf_gate: workloads took $((gate_end - gate_start)) s"

# Toolchain facts recorded with the baseline (a difference explains a shift).
pkgver() { dpkg-query -W -f='${Version}' "$1" 2>/dev/null || echo "?"; }
cxx="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")"
PG_VALGRIND="$(valgrind --version)"
PG_CXX="$("$cxx" --version 2>/dev/null | head -1)"
PG_LIBS=""
for p in libc6 libcholmod3 libopenblas0-pthread libembree3-3 libtbb12 libgomp1 libmetis5; do
  PG_LIBS+="${PG_LIBS:+ }$p=$(pkgver "$p")"
done
PG_COMMIT="$(git -C "$here" rev-parse HEAD 2>/dev/null || echo unknown)"
PG_DIRTY=false
if git -C "$here" status --porcelain --untracked-files=no 2>/dev/null | grep -q .; then PG_DIRTY=true; fi
PG_CPU="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
export PG_VALGRIND PG_CXX PG_LIBS PG_COMMIT PG_DIRTY PG_CPU

python3 - "$baseline" "$results" "$update" "$repeat" "$only" <<'PY'
import datetime, json, os, statistics, sys

baseline_path, results_path, update, repeat, only = sys.argv[1], sys.argv[2], sys.argv[3] == "1", int(sys.argv[4]), sys.argv[5]
runs = {}
order = []
args = {}
for line in open(results_path):
    name, ir, secs, a = line.rstrip("\n").split("\t")
    if name not in runs:
        runs[name] = []
        order.append(name)
    runs[name].append(int(ir))
    args[name] = a
measured = {n: int(statistics.median_low(v)) for n, v in runs.items()}
env = {
    "valgrind": os.environ["PG_VALGRIND"],
    "compiler": os.environ["PG_CXX"],
    "libraries": os.environ["PG_LIBS"],
    "openblas_coretype": "Haswell",
}

if repeat > 1:
    print("\nrepeatability (%d runs each):" % repeat)
    for n in order:
        v = runs[n]
        spread = (max(v) - min(v)) / min(v) * 100
        print("  %-20s min %15d  max %15d  spread %.4f %%" % (n, min(v), max(v), spread))

if update:
    old = {}
    if os.path.exists(baseline_path):
        old = json.load(open(baseline_path))
    if os.environ["PG_DIRTY"] == "true":
        print("perf_gate: note: the work tree has uncommitted changes; the baseline is for commit %s plus them"
              % os.environ["PG_COMMIT"][:12])
    # A full run replaces the list (workloads dropped from the script go); --only updates those it ran.
    workloads = dict(old.get("workloads", {})) if only else {}
    for n in order:
        entry = {"ir": measured[n], "lsmap_args": args[n]}
        if "tolerance_pct" in workloads.get(n, {}):
            entry["tolerance_pct"] = workloads[n]["tolerance_pct"]
        workloads[n] = entry
    doc = {
        "description": "Instruction counts (callgrind Ir inside main()) of the workloads of scripts/perf_gate.sh; "
                       "rewrite with scripts/perf_gate.sh --update and say why in the commit message.",
        "commit": os.environ["PG_COMMIT"],
        "work_tree_dirty": os.environ["PG_DIRTY"] == "true",
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "cpu": os.environ["PG_CPU"],
        **env,
        "tolerance_pct": old.get("tolerance_pct", 5.0),
        "workloads": workloads,
    }
    tmp = baseline_path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    os.replace(tmp, baseline_path)
    print("perf_gate: wrote %s (%d workloads, commit %s)" % (baseline_path, len(order), doc["commit"][:12]))
    for n in order:
        print("  %-20s %15d Ir" % (n, measured[n]))
    print("Commit it with the change and say in the commit message why the counts moved.")
    sys.exit(0)

if not os.path.exists(baseline_path):
    print("perf_gate: no baseline %s; record one with scripts/perf_gate.sh --update" % baseline_path)
    sys.exit(2)
base = json.load(open(baseline_path))
for key, value in list(env.items()) + [("cpu", os.environ["PG_CPU"])]:
    if base.get(key) != value:
        print("perf_gate: warning: %s differs from the baseline's\n    baseline: %s\n    here:     %s\n"
              "  counts may shift for that reason alone" % (key, base.get(key), value))
tol_default = float(base.get("tolerance_pct", 5.0))
failed, improved = [], []
print("\nperf gate: callgrind Ir inside main(), baseline commit %s (%s)" % (str(base.get("commit", "?"))[:12], base.get("date", "?")))
print("%-20s %16s %16s %9s  %s" % ("workload", "baseline Ir", "measured Ir", "change", "verdict"))
for n in order:
    b = base.get("workloads", {}).get(n)
    m = measured[n]
    if b is None:
        print("%-20s %16s %16d %9s  %s" % (n, "-", m, "-", "no baseline (record one with --update)"))
        continue
    if b.get("lsmap_args") != args[n]:
        print("%-20s %16d %16d %9s  %s" % (n, b["ir"], m, "-", "FAIL: the baseline was recorded with other arguments "
                                            "(the workload changed: re-baseline with --update)"))
        failed.append(n)
        continue
    tol = float(b.get("tolerance_pct", tol_default))
    change = (m - b["ir"]) / b["ir"] * 100
    if change > tol:
        verdict = "FAIL (> +%g %%)" % tol
        failed.append(n)
    elif change < -tol:
        verdict = "ok, improved (< -%g %%): re-baseline" % tol
        improved.append(n)
    else:
        verdict = "ok"
    print("%-20s %16d %16d %+8.2f%%  %s" % (n, b["ir"], m, change, verdict))
if improved:
    print("\nperf_gate: %s got cheaper by more than the tolerance; record the gain with\n"
          "  scripts/perf_gate.sh --update   (and say why in the commit message)" % ", ".join(improved))
if failed:
    print("\nperf_gate: FAILED: %s executes more instructions than the baseline allows.\n"
          "  Inspect: callgrind_annotate --inclusive=yes <BUILD_DIR>/perf-gate/callgrind.out.<workload>.1 | head -40\n"
          "  (compare with the same run on the baseline commit). If the extra cost is intended, re-baseline with\n"
          "  scripts/perf_gate.sh --update and say why in the commit message." % ", ".join(failed))
    sys.exit(1)
print("\nperf_gate: passed")
PY
