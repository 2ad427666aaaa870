#!/usr/bin/env bash
# Ground-truth evaluation of the mapping (DESIGN §4, issue 12) on the shared GT
# pairs: for each pair, ~30 landmarks by farthest-point sampling on M1 paired
# with their ground-truth images (`lsmap-experiments gt-landmarks`), then
# `lsmap map` in each configuration of GT_CONFIGS, each scored by `lsmap eval`:
#   lo      landmarks only: fast mode, --iterations 0 --register none
#   paper   the thesis as written: paper mode, 3 iterations (no registration)
#   fastnr  fast mode without registration: 3 iterations, --register none
#   fast    the fast default: 3 iterations, registration from the default start
#   fast-landmarks / fast-enriched / fast-aligned / fast-best
#           fast with --register-start landmarks / enriched / aligned / best
#   fast-untangle / fast-no-untangle
#           fast with --register-untangle on (the default) / off
#   fast-consistency
#           fast with --register-consistency on (the two-sided consistency step; the default)
#   fast-no-average
#           fast with --register-average off (the averaging pass, on by default since it landed)
#   x0-x9   fast with the options in GT_ARGS_x0 ... GT_ARGS_x9 (experiments)
#   fast-untangle-retry
#           fast with --register-untangle-retry both (each region also solved
#           with pairs along the normal, the better kept; docs/registration.md)
#   fast-relax
#           fast with --register-relax on (surface relaxation of what stays flipped; the default)
#   fast-no-reembed
#           fast with --register-reembed off (no local re-embedding of what the relaxation leaves)
#   fast-polish / fast-no-polish
#           fast with --register-polish on (the default) / off (vertex polish of what the
#           re-embedding leaves)
# Collects perf-reports/ground-truth.{json,md}.
#
# Usage: bench/ground_truth.sh [BUILD_DIR]   (from anywhere; default BUILD_DIR = build)
# Environment: LSMAP_SHARED_DATA (default ../shared/data), LSMAP_THREADS (2),
#   GT_LANDMARKS (30), GT_CONFIGS ("lo paper fastnr fast"), GT_PAPER_MAX_VERTICES
#   (30000: pairs above it skip paper mode), GT_EVAL_MAX_VERTICES (0 = evaluate
#   every GT pair; else the deterministic subsample of `lsmap eval --max-vertices`),
#   GT_PAIRS (space-separated pair names to run a subset), GT_REPEAT_PAIR
#   (sumner-horse_ref-horse01: its fast run is repeated to show that the map is
#   reproducible run to run; empty = none), GT_REPORT (path without extension of
#   the report pair; default perf-reports/ground-truth, with GT_SET=fresh
#   perf-reports/ground-truth-fresh), GT_SET (main: the ten pairs of the report,
#   default; fresh: seven more pairs kept out of all tuning, run once per choice
#   of a default to check that it generalises, see docs/registration.md; all).
# Scratch outputs: .cache/ground-truth/ (git-ignored). A failing run is
# recorded (exit code, last stderr line) and the script goes on.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
[[ "$build" = /* ]] || build="$PWD/$build"
threads="${LSMAP_THREADS:-2}"
shared="${LSMAP_SHARED_DATA:-$here/../shared/data}"
count="${GT_LANDMARKS:-30}"
paper_max="${GT_PAPER_MAX_VERTICES:-30000}"
configs=(${GT_CONFIGS:-lo paper fastnr fast})
eval_max="${GT_EVAL_MAX_VERTICES:-0}"
lsmap="$build/tools/lsmap"
experiments="$build/tools/experiments/lsmap-experiments"
scratch="$here/.cache/ground-truth"
gtd="$shared/gt-correspondence"

for exe in "$lsmap" "$experiments"; do
  [[ -x "$exe" ]] || { echo "ground_truth.sh: missing $exe (build targets lsmap, lsmap-experiments)" >&2; exit 2; }
done
[[ -d "$gtd" ]] || { echo "ground_truth.sh: no $gtd (set LSMAP_SHARED_DATA)" >&2; exit 2; }

# name | M1 | M2 | gt (identity or file) | gt base | kind (table label) [| extra `lsmap map` options]
pairs=(
  "tosca-cat0-cat1|tosca/cat0.off|tosca/cat1.off|identity|0|TOSCA identity"
  "tosca-dog0-dog1|tosca/dog0.off|tosca/dog1.off|identity|0|TOSCA identity"
  "tosca-horse0-horse5|tosca/horse0.off|tosca/horse5.off|identity|0|TOSCA identity"
  "sumner-horse_ref-horse01|sumner-deftransfer/horse/horse_ref.obj|sumner-deftransfer/horse/horse-01.obj|identity|0|Sumner pose, identity"
  "sumner-cat_ref-cat01|sumner-deftransfer/cat/cat-reference.obj|sumner-deftransfer/cat/cat-01.obj|identity|0|Sumner pose, identity"
  "shrec19-37_39|shrec19/shapes/37.off|shrec19/shapes/39.off|shrec19/gt/37_39.txt|1|SHREC'19 FARM, same triangulation"
  "shrec19-35_36|shrec19/shapes/35.off|shrec19/shapes/36.off|shrec19/gt/35_36.txt|1|SHREC'19 FARM, same triangulation"
  "shrec19-26_33|shrec19/shapes/26.off|shrec19/shapes/33.off|shrec19/gt/26_33.txt|1|SHREC'19 FARM, different connectivity"
  "shrec19-18_37|shrec19/shapes/18.off|shrec19/shapes/37.off|shrec19/gt/18_37.txt|1|SHREC'19 FARM, different connectivity"
  "shrec19-9_26|shrec19/shapes/9.off|shrec19/shapes/26.off|shrec19/gt/9_26.txt|1|SHREC'19 FARM, genus 1 → genus 0"
)
# The fresh set: never used to tune a rule or a default (issue 12: the maps are also
# judged on pairs we do not have). Run it once after a choice, and report it as is.
fresh=(
  "tosca-wolf0-wolf2|tosca/wolf0.off|tosca/wolf2.off|identity|0|TOSCA identity"
  "tosca-centaur0-centaur1|tosca/centaur0.off|tosca/centaur1.off|identity|0|TOSCA identity"
  "sumner-horse_ref-horse03|sumner-deftransfer/horse/horse_ref.obj|sumner-deftransfer/horse/horse-03.obj|identity|0|Sumner pose, identity"
  "sumner-cat_ref-cat03|sumner-deftransfer/cat/cat-reference.obj|sumner-deftransfer/cat/cat-03.obj|identity|0|Sumner pose, identity"
  "shrec19-14_2|shrec19/shapes/14.off|shrec19/shapes/2.off|shrec19/gt/14_2.txt|1|SHREC'19 FARM, different connectivity"
  "shrec19-9_2|shrec19/shapes/9.off|shrec19/shapes/2.off|shrec19/gt/9_2.txt|1|SHREC'19 FARM, genus 1 → genus 0"
  "shrec19-19_1|shrec19/shapes/19.off|shrec19/shapes/1.off|shrec19/gt/19_1.txt|1|SHREC'19 FARM, two components → one|--component-policy pin"
)
case "${GT_SET:-main}" in
  main) ;;
  fresh) pairs=("${fresh[@]}") ;;
  all) pairs+=("${fresh[@]}") ;;
  *) echo "ground_truth.sh: GT_SET is main, fresh or all (got '${GT_SET}')" >&2; exit 2 ;;
esac
# Pairs with the same triangulation also get an exact identity evaluation.
declare -A also_identity=([shrec19-37_39]=1 [shrec19-35_36]=1)
selected=" ${GT_PAIRS:-} "
repeat_pair="${GT_REPEAT_PAIR-sumner-horse_ref-horse01}"

mkdir -p "$scratch" "$here/perf-reports"
runs="$scratch/runs.tsv"
: >"$runs"
start_all=$(date +%s.%N)
# The commit the run starts from (HEAD may move while it runs).
commit_at_start="$(git -C "$here" rev-parse --short HEAD)"
dirty_at_start="$(git -C "$here" status --porcelain --untracked-files=no | head -c 1)"

# run_eval NAME DIR M2 GT BASE TAG: lsmap eval of DIR/m1_as_m2.obj into DIR/eval-TAG.json.
run_eval() {
  local name=$1 dir=$2 m2=$3 gt=$4 base=$5 tag=$6
  local args=(--threads "$threads" --out "$dir/eval-$tag.json")
  [[ "$eval_max" -gt 0 ]] && args+=(--max-vertices "$eval_max")
  if [[ "$gt" == identity ]]; then args+=(--gt identity); else args+=(--gt "$gt" --gt-format dense --gt-base "$base"); fi
  local t0 t1 rc
  t0=$(date +%s.%N)
  "$lsmap" eval "$dir/m1_as_m2.obj" "$m2" "${args[@]}" >"$dir/eval-$tag.stdout" 2>"$dir/eval-$tag.stderr"
  rc=$?
  t1=$(date +%s.%N)
  printf 'eval\t%s\t%s\t%s\t%s\t%s\n' "$name" "$dir" "$tag" "$rc" "$(echo "$t1 - $t0" | bc)" >>"$runs"
  [[ $rc -eq 0 ]] || echo "   eval $tag failed (exit $rc): $(tail -n 1 "$dir/eval-$tag.stderr")" >&2
}

# config_args CONFIG: the `lsmap map` options of a configuration.
config_args() {
  case "$1" in
    lo) echo "--mode fast --iterations 0 --register none" ;;
    paper) echo "--mode paper --iterations 3" ;;
    fastnr) echo "--mode fast --iterations 3 --register none" ;;
    fast) echo "--mode fast --iterations 3" ;;
    fast-landmarks) echo "--mode fast --iterations 3 --register-start landmarks" ;;
    fast-enriched) echo "--mode fast --iterations 3 --register-start enriched" ;;
    fast-aligned) echo "--mode fast --iterations 3 --register-start aligned" ;;
    fast-best) echo "--mode fast --iterations 3 --register-start best" ;;
    fast-untangle) echo "--mode fast --iterations 3 --register-untangle on" ;;
    fast-no-untangle) echo "--mode fast --iterations 3 --register-untangle off" ;;
    fast-consistency) echo "--mode fast --iterations 3 --register-consistency on" ;;
    fast-untangle-retry) echo "--mode fast --iterations 3 --register-untangle-retry both" ;;
    fast-no-average) echo "--mode fast --iterations 3 --register-average off" ;;
    x[0-9]) v="GT_ARGS_$1"; echo "--mode fast --iterations 3 ${!v:?set $v to the options of configuration $1}" ;;
    fast-relax) echo "--mode fast --iterations 3 --register-relax on" ;;
    fast-no-reembed) echo "--mode fast --iterations 3 --register-reembed off" ;;
    fast-polish) echo "--mode fast --iterations 3 --register-polish on" ;;
    fast-no-polish) echo "--mode fast --iterations 3 --register-polish off" ;;
    *) echo "ground_truth.sh: unknown configuration '$1'" >&2; exit 2 ;;
  esac
}
for c in "${configs[@]}"; do config_args "$c" >/dev/null || exit 2; done

for spec in "${pairs[@]}"; do
  IFS='|' read -r name r1 r2 rgt base kind extra <<<"$spec"
  read -r -a extra <<<"${extra:-}"
  [[ "$selected" == "  " || "$selected" == *" $name "* ]] || continue
  m1="$gtd/$r1"
  m2="$gtd/$r2"
  gt=identity
  [[ "$rgt" == identity ]] || gt="$gtd/$rgt"
  pdir="$scratch/$name"
  rm -rf "$pdir"
  mkdir -p "$pdir"
  printf 'pair\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$m1" "$m2" "$gt" "$base" "$kind" >>"$runs"
  echo "== $name"
  if ! "$experiments" gt-landmarks --m1 "$m1" --m2 "$m2" --gt "$gt" --gt-base "$base" \
      --count "$count" --out "$pdir/landmarks.csv" --quiet 2>"$pdir/landmarks.stderr"; then
    echo "   gt-landmarks failed: $(tail -n 1 "$pdir/landmarks.stderr")" >&2
    printf 'landmarks_failed\t%s\t%s\n' "$name" "$(tail -n 1 "$pdir/landmarks.stderr")" >>"$runs"
    continue
  fi
  nv=$(grep -m1 -o '([0-9]* v)' "$pdir/landmarks.csv" | tr -dc 0-9)
  for config in "${configs[@]}"; do
    if [[ "$config" == paper && "$nv" -gt "$paper_max" ]]; then
      printf 'paper_skipped\t%s\tM1 has %s vertices > GT_PAPER_MAX_VERTICES=%s\n' "$name" "$nv" "$paper_max" >>"$runs"
      continue
    fi
    dir="$pdir/$config"
    read -r -a args <<<"$(config_args "$config")"
    t0=$(date +%s.%N)
    "$lsmap" map "$m1" "$m2" --landmarks "$pdir/landmarks.csv" --out "$dir" "${args[@]}" ${extra[@]+"${extra[@]}"} \
      --threads "$threads" --progress none >"$dir.stdout" 2>"$dir.stderr"
    rc=$?
    t1=$(date +%s.%N)
    wall=$(echo "$t1 - $t0" | bc)
    printf 'map\t%s\t%s\t%s\t%s\t%s\n' "$name" "$dir" "$config" "$rc" "$wall" >>"$runs"
    printf '   %-15s exit %s, %.1f s\n' "$config" "$rc" "$wall"
    if [[ $rc -ne 0 ]]; then
      echo "   map failed: $(tail -n 1 "$dir.stderr")" >&2
      continue
    fi
    run_eval "$name" "$dir" "$m2" "$gt" "$base" gt
    [[ -n "${also_identity[$name]:-}" ]] && run_eval "$name" "$dir" "$m2" identity 0 identity
  done
  if [[ "$name" == "$repeat_pair" && " ${configs[*]} " == *" fast "* ]]; then
    # The same command as `fast` once more, into another folder: the outputs must be equal.
    dir="$pdir/fast-repeat"
    read -r -a args <<<"$(config_args fast)"
    "$lsmap" map "$m1" "$m2" --landmarks "$pdir/landmarks.csv" --out "$dir" "${args[@]}" ${extra[@]+"${extra[@]}"} \
      --threads "$threads" --progress none >"$dir.stdout" 2>"$dir.stderr"
    rc=$?
    same=0
    [[ $rc -eq 0 ]] && cmp -s "$pdir/fast/m1_as_m2.obj" "$dir/m1_as_m2.obj" &&
      cmp -s "$pdir/fast/m2_as_m1.obj" "$dir/m2_as_m1.obj" && same=1
    printf 'repeat\t%s\t%s\t%s\t%s\n' "$name" "$dir" "$rc" "$same" >>"$runs"
    echo "   fast repeated: exit $rc, byte-identical M1', M2': $same"
  fi
done
end_all=$(date +%s.%N)

python3 - "$here" "$runs" "$threads" "$count" "$eval_max" "$paper_max" \
  "$(echo "$end_all - $start_all" | bc)" "$shared" "${configs[*]}" "$commit_at_start" "$dirty_at_start" <<'PY'
import datetime, json, os, statistics, sys

here, runs_path, threads, count, eval_max, paper_max, total_wall, shared, configs, commit, dirty = sys.argv[1:12]
configs = configs.split()
dirty = bool(dirty)
date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
labels = {"lo": "landmarks only", "paper": "paper", "fastnr": "fast, no registration",
          "fast": "fast default", "fast-landmarks": "fast, start landmarks",
          "fast-enriched": "fast, start enriched", "fast-aligned": "fast, start aligned",
          "fast-best": "fast, start best",
          "fast-untangle": "fast, region untangle",
          "fast-no-untangle": "fast, no region untangle",
          "fast-consistency": "fast, two-sided consistency",
          "fast-untangle-retry": "fast, untangle retry (both pairings)",
          "fast-no-average": "fast without the averaging pass",
          "fast-relax": "fast, surface relaxation",
          "fast-no-reembed": "fast, no local re-embedding",
          "fast-polish": "fast, vertex polish", "fast-no-polish": "fast, no vertex polish"}


def last_line(path):
    try:
        lines = [l for l in open(path, errors="replace").read().splitlines() if l.strip()]
        return lines[-1] if lines else ""
    except OSError:
        return ""


def curve_at(curve, t):
    for thr, frac in curve:
        if abs(thr - t) < 1e-12:
            return frac
    return None


def read_eval(path):
    try:
        e = json.load(open(path))
    except (OSError, ValueError):
        return None
    return {"mean": e["mean"], "median": e["median"], "le_0_05": curve_at(e["curve"], 0.05),
            "le_0_10": curve_at(e["curve"], 0.1), "evaluated": e["evaluated"],
            "unreachable": e["unreachable"], "normalizer_sqrt_area": e["normalizer_sqrt_area"]}


pairs, order = {}, []
for line in open(runs_path):
    f = line.rstrip("\n").split("\t")
    kind, name = f[0], f[1]
    if kind == "pair":
        pairs[name] = {"name": name, "m1": os.path.relpath(f[2], shared), "m2": os.path.relpath(f[3], shared),
                       "ground_truth": f[4] if f[4] == "identity" else os.path.relpath(f[4], shared),
                       "gt_index_base": int(f[5]), "kind": f[6], "runs": {}, "paper_skipped": None,
                       "landmarks_error": None}
        order.append(name)
    elif kind == "paper_skipped":
        pairs[name]["paper_skipped"] = f[2]
    elif kind == "landmarks_failed":
        pairs[name]["landmarks_error"] = f[2]
    elif kind == "map":
        d, config, rc, wall = f[2], f[3], int(f[4]), float(f[5])
        run = {"config": config, "exit_code": rc, "wall_s": wall,
               "message": None if rc == 0 else last_line(d + ".stderr"), "dir": os.path.relpath(d, here),
               "eval": {}, "eval_exit_codes": {}}
        if rc == 0:
            r = json.load(open(os.path.join(d, "report.json")))
            m = r["metrics"]["m1_as_m2"]
            run.update({"landmarks": r["inputs"]["landmarks"],
                        "vertices": [r["inputs"]["m1"]["vertices"], r["inputs"]["m2"]["vertices"]],
                        "constraints_total": r["constraints"]["total"],
                        "approximation_m1_as_m2": {k: m[k] for k in ("error_mean", "error_rms", "error_max")},
                        "flipped_share_m1_as_m2": m["flipped_share"],
                        "flipped_share_m2_as_m1": r["metrics"]["m2_as_m1"]["flipped_share"],
                        "coverage_m1_as_m2": m["coverage"],
                        "time_total_s": r["timings_s"]["total"],
                        "time_register_s": r["timings_s"].get("register", 0.0),
                        "options": r["options"],
                        "registration": {s: {k: v for k, v in x.items() if k != "iteration_s"}
                                         for s, x in r.get("registration", {}).items()}})
        pairs[name]["runs"][config] = run
    elif kind == "repeat":
        pairs[name]["repeat"] = {"exit_code": int(f[3]), "byte_identical": f[4] == "1"}
    elif kind == "eval":
        d, tag, rc, wall = f[2], f[3], int(f[4]), float(f[5])
        config = os.path.basename(d)
        run = pairs[name]["runs"][config]
        run["eval_exit_codes"][tag] = rc
        run["eval"][tag] = read_eval(os.path.join(d, f"eval-{tag}.json")) if rc == 0 else \
            {"error": last_line(os.path.join(d, f"eval-{tag}.stderr"))}

report = {"generated_by": "bench/ground_truth.sh", "commit": commit, "worktree_dirty": dirty, "date": date,
          "threads": int(threads), "landmarks_requested": int(count), "configs": configs,
          "eval_max_vertices": int(eval_max), "paper_max_vertices": int(paper_max),
          "total_wall_s": float(total_wall),
          "metric": "geodesic (edge-graph Dijkstra) distance on M2 between phi(v) and the GT image, "
                    "divided by sqrt(area(M2)); phi(v) = closest point on M2 to v's position in M1'",
          "pairs": [pairs[n] for n in order]}
report_path = os.environ.get("GT_REPORT") or os.path.join(
    here, "perf-reports", "ground-truth-fresh" if os.environ.get("GT_SET") == "fresh" else "ground-truth")
with open(report_path + ".json", "w") as out:
    json.dump(report, out, indent=1)
    out.write("\n")


def fmt(x, nd=4):
    return "—" if x is None else f"{x:.{nd}f}"


def pct(x):
    return "—" if x is None else f"{100 * x:.1f} %"


def get(run, *path):
    x = run
    for p in path:
        if not isinstance(x, dict) or x.get(p) is None:
            return None
        x = x[p]
    return x


md = ["# Ground-truth map error on the shared GT pairs", "",
      f"Generated by `bench/ground_truth.sh` — commit `{commit}`{' (+ uncommitted changes)' if dirty else ''}, "
      f"`--threads {threads}`, {date}, total wall time {float(total_wall):.0f} s (1-minute load average at the end: "
      f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; times are only comparable within one run).", "",
      "**Metric** (DESIGN §4): for each vertex v of M1 with a ground-truth image g(v), φ(v) = the closest point "
      "on M2 to v's position in M1′ (`m1_as_m2.obj`); error = edge-graph geodesic distance on M2 from φ(v) to "
      "g(v), divided by sqrt(area(M2)) (`lsmap eval`; "
      f"{'every GT vertex' if int(eval_max) <= 0 else f'deterministic subsample of {eval_max}'} evaluated).", "",
      f"**Landmarks**: {count} pairs per pair of meshes, farthest-point sampling (edge-graph distance) on M1, each "
      "paired with its ground-truth image on M2 (`lsmap-experiments gt-landmarks`): exactly right for identity "
      "GT, as right as the FARM GT for SHREC'19.", "",
      "**Configurations**: " + "; ".join(f"**{labels.get(c, c)}** (`{c}`)" for c in configs) +
      ". landmarks only = `--mode fast --iterations 0 --register none`; paper = `--mode paper` (3 iterations, "
      "no registration); fast, no registration = `--mode fast --register none`; fast default = `--mode fast` "
      "(3 iterations, guard, registration from the default `--register-start`).", "",
      "SHREC'19 GT is the FARM ground truth (through the SMPL template, many-to-one, ~1–2 % of the bbox diagonal "
      "off on the SCAPE pairs, see MANIFEST.md); all its rows are evaluated, normalised by sqrt(area).", "",
      "## GT mean / median per configuration", ""]
md += ["| pair | V₁ → V₂ | " + " | ".join(labels.get(c, c) for c in configs) + " |",
       "|---|---|" + "---|" * len(configs)]
failures = []
for n in order:
    p = pairs[n]
    if p["landmarks_error"]:
        failures.append(f"{n}: gt-landmarks: {p['landmarks_error']}")
        continue
    ref = next((r for r in p["runs"].values() if r.get("vertices")), None)
    verts = f"{ref['vertices'][0]} → {ref['vertices'][1]}" if ref else "—"
    cells = []
    for c in configs:
        r = p["runs"].get(c)
        if r is None:
            cells.append("skipped" if c == "paper" and p["paper_skipped"] else "—")
            continue
        if r["exit_code"] != 0:
            failures.append(f"{n} {c}: exit {r['exit_code']}: {r['message']}")
            cells.append("fail")
            continue
        for tag, rc in r["eval_exit_codes"].items():
            if rc != 0:
                failures.append(f"{n} {c} eval {tag}: exit {rc}: {r['eval'][tag]['error']}")
        cells.append(f"{fmt(get(r, 'eval', 'gt', 'mean'))} / {fmt(get(r, 'eval', 'gt', 'median'))}")
    md.append(f"| {n} | {verts} | " + " | ".join(cells) + " |")

for title, key, f in (("Flipped share of M1′ / M2′", None, None),
                      ("Coverage of M2 by M1′", "coverage_m1_as_m2", pct),
                      ("Time (`lsmap map`'s total, s; registration part in brackets)", "time", None)):
    md += ["", f"## {title}", "", "| pair | " + " | ".join(labels.get(c, c) for c in configs) + " |",
           "|---|" + "---|" * len(configs)]
    for n in order:
        cells = []
        for c in configs:
            r = pairs[n]["runs"].get(c)
            if r is None or r["exit_code"] != 0:
                cells.append("—")
            elif key is None:
                cells.append(f"{pct(r['flipped_share_m1_as_m2'])} / {pct(r['flipped_share_m2_as_m1'])}")
            elif key == "time":
                reg = r["time_register_s"]
                cells.append(f"{r['time_total_s']:.1f}" + (f" ({reg:.1f})" if reg else ""))
            else:
                cells.append(f(r[key]))
        md.append(f"| {n} | " + " | ".join(cells) + " |")

# Registration: which side was kept.
regs = [(n, c) for n in order for c in configs if get(pairs[n]["runs"].get(c), "registration")]
if regs:
    md += ["", "## Registration: kept or rejected (SideRegistration)", "",
           "| pair | config | start | M1′ kept | M2′ kept | M1′ flipped LS (enriched / landmarks-only) → registered |",
           "|---|---|---|---|---|---|"]
    for n, c in regs:
        g = pairs[n]["runs"][c]["registration"]
        a, b = g.get("m1_as_m2", {}), g.get("m2_as_m1", {})
        kept = lambda s: "skipped" if s.get("skipped") else ("yes" if s.get("accepted") else "no")
        md.append(f"| {n} | {c} | {a.get('start', '—')} | {kept(a)} | {kept(b)} | "
                  f"{pct(a.get('flipped_before'))} / {pct(a.get('flipped_landmarks_only'))} → "
                  f"{pct(a.get('flipped_after'))} |")

ident = [n for n in order if any("identity" in r.get("eval", {}) for r in pairs[n]["runs"].values())]
if ident:
    md += ["", "## Same-triangulation SHREC'19 pairs scored against the exact identity", "",
           "| pair | " + " | ".join(labels.get(c, c) for c in configs) + " |", "|---|" + "---|" * len(configs)]
    for n in ident:
        md.append(f"| {n} | " + " | ".join(
            fmt(get(pairs[n]["runs"].get(c), "eval", "identity", "mean")) for c in configs) + " |")

md += ["", "## Summary over the pairs", "", "| configuration | pairs | mean of GT means | median of GT means |",
       "|---|---|---|---|"]
for c in configs:
    v = [get(pairs[n]["runs"].get(c), "eval", "gt", "mean") for n in order]
    v = [x for x in v if x is not None]
    if v:
        md.append(f"| {labels.get(c, c)} | {len(v)} | {statistics.mean(v):.4f} | {statistics.median(v):.4f} |")
if "fast" in configs:
    for other in ("lo", "fastnr"):
        if other not in configs:
            continue
        worse = [n for n in order
                 if get(pairs[n]["runs"].get("fast"), "eval", "gt", "mean") is not None
                 and get(pairs[n]["runs"].get(other), "eval", "gt", "mean") is not None
                 and pairs[n]["runs"]["fast"]["eval"]["gt"]["mean"] > pairs[n]["runs"][other]["eval"]["gt"]["mean"]]
        md += ["", f"fast default worse than {labels[other]} on: " + (", ".join(worse) if worse else "no pair") + "."]

md += ["", "## Run-to-run reproducibility", ""]
reps = [n for n in order if pairs[n].get("repeat")]
for n in reps:
    rp = pairs[n]["repeat"]
    md.append(f"`{n}`, fast default, `--threads {threads}`, the same command twice: exit {rp['exit_code']}, "
              f"M1′ and M2′ {'byte-identical' if rp['byte_identical'] else '**differ**'}.")
if not reps:
    md.append("Not measured (GT_REPEAT_PAIR empty or not run).")
md += ["", "## Failures", ""] + ([f"- {f}" for f in failures] if failures else
                                ["None: every `gt-landmarks`, `lsmap map` and `lsmap eval` run exited with 0."])
md += ["", "*flipped* = share of faces whose normal is > 90° from the target's at the closest point; *coverage* = "
       "share of M2's area hit by the image of M1 (docs/map-metrics.md); *time* = `lsmap map`'s own total (load to "
       "write, metrics included). Per-run details are in `ground-truth.json`; scratch outputs in "
       "`.cache/ground-truth/`.", ""]
with open(report_path + ".md", "w") as out:
    out.write("\n".join(md))
print("\n".join(md))
PY
