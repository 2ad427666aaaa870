#!/usr/bin/env bash
# Ground-truth evaluation of the mapping (DESIGN §4) on the shared GT pairs:
# for each pair, ~30 landmarks by farthest-point sampling on M1 paired with
# their ground-truth images (`lsmap-experiments gt-landmarks`), then
# `lsmap map` landmarks-only (--iterations 0) and enriched (default 3
# iterations), in fast and paper mode, each scored by `lsmap eval`.
# Collects perf-reports/ground-truth.{json,md}.
#
# Usage: bench/ground_truth.sh [BUILD_DIR]   (from anywhere; default BUILD_DIR = build)
# Environment: LSMAP_SHARED_DATA (default ../shared/data), LSMAP_THREADS (2),
#   GT_LANDMARKS (30), GT_PAPER_MAX_VERTICES (30000: pairs above it run fast
#   mode only), GT_EVAL_MAX_VERTICES (0 = evaluate every GT pair; else the
#   deterministic subsample of `lsmap eval --max-vertices`), GT_PAIRS (space-
#   separated pair names to run a subset), GT_REPEAT_PAIR (tosca-dog0-dog1:
#   its fast enriched run is repeated to show run-to-run reproducibility; empty = none).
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
eval_max="${GT_EVAL_MAX_VERTICES:-0}"
lsmap="$build/tools/lsmap"
experiments="$build/tools/experiments/lsmap-experiments"
scratch="$here/.cache/ground-truth"
gtd="$shared/gt-correspondence"

for exe in "$lsmap" "$experiments"; do
  [[ -x "$exe" ]] || { echo "ground_truth.sh: missing $exe (build targets lsmap, lsmap-experiments)" >&2; exit 2; }
done
[[ -d "$gtd" ]] || { echo "ground_truth.sh: no $gtd (set LSMAP_SHARED_DATA)" >&2; exit 2; }

# name | M1 | M2 | gt (identity or file) | gt base | kind (table label)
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
# Pairs with the same triangulation also get an exact identity evaluation.
declare -A also_identity=([shrec19-37_39]=1 [shrec19-35_36]=1)
selected=" ${GT_PAIRS:-} "
repeat_pair="${GT_REPEAT_PAIR-tosca-dog0-dog1}"

mkdir -p "$scratch" "$here/perf-reports"
runs="$scratch/runs.tsv"
: >"$runs"
start_all=$(date +%s.%N)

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

for spec in "${pairs[@]}"; do
  IFS='|' read -r name r1 r2 rgt base kind <<<"$spec"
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
  modes=(fast paper)
  if [[ "$nv" -gt "$paper_max" ]]; then
    modes=(fast)
    printf 'paper_skipped\t%s\tM1 has %s vertices > GT_PAPER_MAX_VERTICES=%s\n' "$name" "$nv" "$paper_max" >>"$runs"
  fi
  for mode in "${modes[@]}"; do
    for it in 0 3; do
      dir="$pdir/$mode-it$it"
      t0=$(date +%s.%N)
      "$lsmap" map "$m1" "$m2" --landmarks "$pdir/landmarks.csv" --out "$dir" --mode "$mode" \
        --iterations "$it" --threads "$threads" --progress none >"$dir.stdout" 2>"$dir.stderr"
      rc=$?
      t1=$(date +%s.%N)
      wall=$(echo "$t1 - $t0" | bc)
      printf 'map\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$dir" "$mode" "$it" "$rc" "$wall" >>"$runs"
      printf '   %-5s it=%s exit %s, %.1f s\n' "$mode" "$it" "$rc" "$wall"
      if [[ $rc -ne 0 ]]; then
        echo "   map failed: $(tail -n 1 "$dir.stderr")" >&2
        continue
      fi
      run_eval "$name" "$dir" "$m2" "$gt" "$base" gt
      [[ -n "${also_identity[$name]:-}" ]] && run_eval "$name" "$dir" "$m2" identity 0 identity
    done
  done
  if [[ "$name" == "$repeat_pair" ]]; then
    # The same command as fast-it3 once more, into another folder.
    dir="$pdir/fast-it3-repeat"
    "$lsmap" map "$m1" "$m2" --landmarks "$pdir/landmarks.csv" --out "$dir" --mode fast \
      --iterations 3 --threads "$threads" --progress none >"$dir.stdout" 2>"$dir.stderr"
    rc=$?
    printf 'repeat\t%s\t%s\t%s\n' "$name" "$dir" "$rc" >>"$runs"
    echo "   fast  it=3 repeated: exit $rc"
    [[ $rc -eq 0 ]] && run_eval "$name" "$dir" "$m2" "$gt" "$base" gt
  fi
done
end_all=$(date +%s.%N)

python3 - "$here" "$runs" "$threads" "$count" "$eval_max" "$paper_max" \
  "$(echo "$end_all - $start_all" | bc)" "$shared" <<'PY'
import datetime, json, os, subprocess, sys

here, runs_path, threads, count, eval_max, paper_max, total_wall, shared = sys.argv[1:9]
git = lambda *a: subprocess.run(["git", "-C", here, *a], capture_output=True, text=True).stdout.strip()
commit = git("rev-parse", "--short", "HEAD")
dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def last_line(path):
    try:
        lines = [l for l in open(path, errors="replace").read().splitlines() if l.strip()]
        return lines[-1] if lines else ""
    except OSError:
        return ""


def curve_at(curve, t):
    # curve = [[threshold, fraction], ...] with thresholds k / 200.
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
            "unreachable": e["unreachable"], "normalizer_sqrt_area": e["normalizer_sqrt_area"],
            "curve": e["curve"]}


pairs, order = {}, []
for line in open(runs_path):
    f = line.rstrip("\n").split("\t")
    kind, name = f[0], f[1]
    if kind == "pair":
        pairs[name] = {"name": name, "m1": os.path.relpath(f[2], shared), "m2": os.path.relpath(f[3], shared),
                       "ground_truth": f[4] if f[4] == "identity" else os.path.relpath(f[4], shared),
                       "gt_index_base": int(f[5]), "kind": f[6], "runs": [], "paper_skipped": None,
                       "landmarks_error": None}
        order.append(name)
    elif kind == "paper_skipped":
        pairs[name]["paper_skipped"] = f[2]
    elif kind == "landmarks_failed":
        pairs[name]["landmarks_error"] = f[2]
    elif kind == "map":
        d, mode, it, rc, wall = f[2], f[3], int(f[4]), int(f[5]), float(f[6])
        run = {"mode": mode, "iterations": it, "exit_code": rc, "wall_s": wall,
               "message": None if rc == 0 else last_line(d + ".stderr"), "dir": os.path.relpath(d, here),
               "eval": {}, "eval_exit_codes": {}}
        if rc == 0:
            r = json.load(open(os.path.join(d, "report.json")))
            m = r["metrics"]["m1_as_m2"]
            run.update({"landmarks": r["inputs"]["landmarks"],
                        "vertices": [r["inputs"]["m1"]["vertices"], r["inputs"]["m2"]["vertices"]],
                        "constraints_total": r["constraints"]["total"],
                        "constraints_per_iteration": r["constraints"]["per_iteration"],
                        "approximation_m1_as_m2": {k: m[k] for k in ("error_mean", "error_rms", "error_max")},
                        "approximation_m2_as_m1": {k: r["metrics"]["m2_as_m1"][k]
                                                   for k in ("error_mean", "error_rms", "error_max")},
                        "flipped_share_m1_as_m2": m["flipped_share"],
                        "quality_mean_m1_as_m2": m["quality_mean"],
                        "time_total_s": r["timings_s"]["total"], "notes": r.get("notes", [])})
        pairs[name]["runs"].append(run)
    elif kind == "repeat":
        d, rc = f[2], int(f[3])
        run = {"mode": "fast", "iterations": 3, "exit_code": rc, "dir": os.path.relpath(d, here),
               "message": None if rc == 0 else last_line(d + ".stderr"), "eval": {}, "eval_exit_codes": {}}
        if rc == 0:
            r = json.load(open(os.path.join(d, "report.json")))
            run["constraints_total"] = r["constraints"]["total"]
            run["approximation_m1_as_m2"] = {k: r["metrics"]["m1_as_m2"][k] for k in ("error_mean", "error_max")}
        pairs[name]["repeat"] = run
    elif kind == "eval":
        d, tag, rc, wall = f[2], f[3], int(f[4]), float(f[5])
        rel = os.path.relpath(d, here)
        run = next((x for x in pairs[name]["runs"] if x["dir"] == rel), None) or pairs[name]["repeat"]
        run["eval_exit_codes"][tag] = rc
        run["eval"][tag] = read_eval(os.path.join(d, f"eval-{tag}.json")) if rc == 0 else \
            {"error": last_line(os.path.join(d, f"eval-{tag}.stderr"))}
        if run["eval"][tag] is not None:
            run["eval"][tag]["wall_s"] = wall

report = {"generated_by": "bench/ground_truth.sh", "commit": commit, "worktree_dirty": dirty, "date": date,
          "threads": int(threads), "landmarks_requested": int(count),
          "eval_max_vertices": int(eval_max), "paper_max_vertices": int(paper_max),
          "total_wall_s": float(total_wall),
          "metric": "geodesic (edge-graph Dijkstra) distance on M2 between phi(v) and the GT image, "
                    "divided by sqrt(area(M2)); phi(v) = closest point on M2 to v's position in M1'",
          "pairs": [pairs[n] for n in order]}
with open(os.path.join(here, "perf-reports", "ground-truth.json"), "w") as out:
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


def tail(run):
    # Share of evaluated vertices with error > 0.25, the end of the curve.
    c = get(run, "eval", "gt", "curve")
    return None if not c else 1 - c[-1][1]


def find(p, mode, it):
    return next((r for r in p["runs"] if r["mode"] == mode and r["iterations"] == it), None)


md = ["# Ground-truth map error on the shared GT pairs", "",
      f"Generated by `bench/ground_truth.sh` — commit `{commit}`{' (+ uncommitted changes)' if dirty else ''}, "
      f"{threads} threads, {date}, total wall time {float(total_wall):.0f} s (1-minute load average at the end: "
      f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; times are only comparable within one run).", "",
      "**Metric** (DESIGN §4): for each vertex v of M1 with a ground-truth image g(v), φ(v) = the closest point "
      "on M2 to v's position in M1′ (`m1_as_m2.obj`); error = edge-graph geodesic distance on M2 from φ(v) to "
      "g(v), divided by sqrt(area(M2)). Mean, median and the share of vertices with error ≤ 0.05 / ≤ 0.1 "
      f"(`lsmap eval`; {'every GT vertex' if int(eval_max) <= 0 else f'deterministic subsample of {eval_max}'} "
      "evaluated).", "",
      f"**Landmarks**: {count} pairs per pair of meshes, farthest-point sampling (edge-graph distance) on M1, each "
      "paired with its ground-truth image on M2 (`lsmap-experiments gt-landmarks`). So the landmarks are exactly "
      "right for identity GT and as right as the FARM GT for SHREC'19. "
      "**LO** = landmarks only (`--iterations 0`), **EN** = enriched (default 3 iterations).", "",
      "SHREC'19 GT is the FARM ground truth (through the SMPL template, many-to-one, ~1–2 % of the bbox diagonal "
      "off on the SCAPE pairs, see MANIFEST.md); all its rows are evaluated (not only the `smpl_matches` rows of "
      "the official protocol), and the error is normalised by sqrt(area), not by the geodesic diameter.", ""]

head = ("| pair | kind | V₁ → V₂ | mode | landm. | constr. (EN) | GT mean LO → EN | GT median LO → EN | "
        "≤ 0.05 LO → EN | ≤ 0.1 LO → EN | approx. mean / max LO | approx. mean / max EN | flipped LO → EN | "
        "time LO / EN |")
md += ["## Results", "", head, "|" + "---|" * (head.count("|") - 1)]
worse, failures, better = [], [], []
for n in order:
    p = pairs[n]
    if p["landmarks_error"]:
        md.append(f"| {n} | {p['kind']} | — | — | — | — | gt-landmarks failed: {p['landmarks_error']} |"
                  + " |" * 8)
        failures.append(f"{n}: gt-landmarks failed: {p['landmarks_error']}")
        continue
    modes = ["fast", "paper"]
    for mode in modes:
        lo, en = find(p, mode, 0), find(p, mode, 3)
        if lo is None and en is None:
            if mode == "paper" and p["paper_skipped"]:
                md.append(f"| {n} | {p['kind']} | | paper | skipped: {p['paper_skipped']} |" + " |" * 9)
            continue
        for r in (lo, en):
            if r is not None and r["exit_code"] != 0:
                failures.append(f"{n} {mode} it={r['iterations']}: exit {r['exit_code']}: {r['message']}")
            for tag, rc in (r or {}).get("eval_exit_codes", {}).items():
                if rc != 0:
                    failures.append(f"{n} {mode} it={r['iterations']} eval {tag}: exit {rc}: {r['eval'][tag]['error']}")
        ref = lo if lo and lo["exit_code"] == 0 else en
        verts = f"{ref['vertices'][0]} → {ref['vertices'][1]}" if ref and ref.get("vertices") else "—"
        g = lambda r, k: get(r, "eval", "gt", k)
        cell = lambda k, f: f"{f(g(lo, k))} → {f(g(en, k))}"
        am = lambda r: (f"{fmt(get(r, 'approximation_m1_as_m2', 'error_mean'))} / "
                        f"{fmt(get(r, 'approximation_m1_as_m2', 'error_max'))}")
        tm = lambda r: "fail" if r and r["exit_code"] else fmt(get(r, "time_total_s"), 1)
        md.append(f"| {n} | {p['kind']} | {verts} | {mode} | {get(ref, 'landmarks') or '—'} | "
                  f"{get(en, 'constraints_total') or '—'} | {cell('mean', fmt)} | {cell('median', fmt)} | "
                  f"{cell('le_0_05', pct)} | {cell('le_0_10', pct)} | {am(lo)} | {am(en)} | "
                  f"{pct(get(lo, 'flipped_share_m1_as_m2'))} → {pct(get(en, 'flipped_share_m1_as_m2'))} | "
                  f"{tm(lo)} / {tm(en)} s |")
        a, b = g(lo, "mean"), g(en, "mean")
        if a is not None and b is not None:
            entry = (f"{n} ({mode}): mean {a:.4f} → {b:.4f} ({100 * (b - a) / a:+.1f} %), median "
                     f"{g(lo, 'median'):.4f} → {g(en, 'median'):.4f}, ≤ 0.05 {pct(g(lo, 'le_0_05'))} → "
                     f"{pct(g(en, 'le_0_05'))}, > 0.25 (the tail) {pct(tail(lo))} → {pct(tail(en))}")
            (worse if b > a else better).append(entry)

ident = [n for n in order if any("identity" in r.get("eval", {}) for r in pairs[n]["runs"])]
if ident:
    md += ["", "### Same-triangulation SHREC'19 pairs scored against the exact identity", "",
           "The landmarks come from the FARM GT; here the same maps are also scored against the exact answer "
           "(vertex i ↔ vertex i).", "",
           "| pair | mode | GT mean LO → EN (FARM) | identity mean LO → EN | identity median LO → EN | "
           "identity ≤ 0.05 LO → EN |", "|---|---|---|---|---|---|"]
    for n in ident:
        for mode in ("fast", "paper"):
            lo, en = find(pairs[n], mode, 0), find(pairs[n], mode, 3)
            if lo is None or en is None:
                continue
            gi = lambda r, k: get(r, "eval", "identity", k)
            gf = lambda r, k: get(r, "eval", "gt", k)
            md.append(f"| {n} | {mode} | {fmt(gf(lo, 'mean'))} → {fmt(gf(en, 'mean'))} | "
                      f"{fmt(gi(lo, 'mean'))} → {fmt(gi(en, 'mean'))} | {fmt(gi(lo, 'median'))} → "
                      f"{fmt(gi(en, 'median'))} | {pct(gi(lo, 'le_0_05'))} → {pct(gi(en, 'le_0_05'))} |")

md += ["", "## Enriched vs landmarks-only", ""]
if worse:
    md += [f"**Enrichment made the GT error larger on {len(worse)} of {len(worse) + len(better)} "
           "pair × mode runs** (mean GT error, LO → EN):", ""] + [f"- {w}" for w in worse] + [""]
else:
    md += ["Enrichment lowered the mean GT error on every pair × mode run.", ""]
if better:
    md += [f"Enrichment lowered the mean GT error on {len(better)} runs:", ""] + [f"- {b}" for b in better] + [""]
md += ["## Run-to-run reproducibility", ""]
reps = [n for n in order if pairs[n].get("repeat")]
for n in reps:
    a, b = find(pairs[n], "fast", 3), pairs[n]["repeat"]
    if b["exit_code"] != 0:
        failures.append(f"{n} fast it=3 (repeat): exit {b['exit_code']}: {b['message']}")
    if a is None or a["exit_code"] != 0 or b["exit_code"] != 0:
        continue
    ma, mb = get(a, "eval", "gt", "mean"), get(b, "eval", "gt", "mean")
    rel = abs(ma - mb) / ma if ma and mb is not None else float("nan")
    same = a["constraints_total"] == b["constraints_total"] and rel < 1e-6
    md += [f"`{n}`, fast, 3 iterations, {threads} threads, the same command twice: constraints "
           f"{a['constraints_total']} vs {b['constraints_total']}, GT mean {fmt(get(a, 'eval', 'gt', 'mean'), 5)} vs "
           f"{fmt(get(b, 'eval', 'gt', 'mean'), 5)}, approx. mean {fmt(get(a, 'approximation_m1_as_m2', 'error_mean'), 6)} "
           f"vs {fmt(get(b, 'approximation_m1_as_m2', 'error_mean'), 6)} — "
           + (f"the same (relative GT-mean difference {rel:.1e})." if same else
              f"**not bit-reproducible** (relative GT-mean difference {rel:.1e}): with {threads} threads the "
              "solves differ at rounding level from run to run and enrichment's discrete choices can amplify "
              "that, so treat small differences in the table as noise."), ""]
if not reps:
    md += ["Not measured (GT_REPEAT_PAIR empty or not run).", ""]
md += ["## Failures", ""] + ([f"- {f}" for f in failures] if failures else
                            ["None: every `gt-landmarks`, `lsmap map` and `lsmap eval` run exited with 0."])
md += ["", "Columns: *approx.* = approximation error of M1′ to M2 (distance to M2's surface / M2's bbox diagonal); "
       "*flipped* = share of M1′ faces whose normal is > 90° from M2's at the closest point; *time* = "
       "`lsmap map`'s own total (load to write, metrics included). Per-run details, curves and the "
       "M2′ → M1 metrics are in `ground-truth.json`; scratch outputs in `.cache/ground-truth/`.", ""]
with open(os.path.join(here, "perf-reports", "ground-truth.md"), "w") as out:
    out.write("\n".join(md))
print("\n".join(md))
PY
