#!/usr/bin/env bash
# The ~1M-vertex pair of issue 5: generates TOSCA david0/david1 Loop-subdivided
# twice (841k vertices each, identity ground truth) with lsmap-experiments,
# maps it in fast mode under /usr/bin/time -v (peak memory), scores M1' against
# the identity ground truth, and writes perf-reports/million.{md,json}.
# Usage: bench/million.sh [BUILD_DIR]   Env: LSMAP_THREADS (2), LSMAP_SHARED_DATA,
#   MILLION_REPORT_ONLY=1 (rewrite the report from the last run's outputs, no run).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
threads="${LSMAP_THREADS:-2}"
shared="${LSMAP_SHARED_DATA:-$here/../shared/data}"
data="$here/.cache/experiments/million"
out="$here/.cache/runs/million"
lsmap="$build/tools/lsmap"

if [[ -z "${MILLION_REPORT_ONLY:-}" ]]; then
  [[ -f "$data/m2.ply" ]] ||
    "$build/tools/experiments/lsmap-experiments" million --out "$data" --data "$shared" --quiet
  rm -rf "$out"
  mkdir -p "$out"
  git -C "$here" rev-parse --short HEAD > "$out/commit.txt"
  cut -d' ' -f1 /proc/loadavg > "$out/load.txt"
  /usr/bin/time -v -o "$out/time.txt" "$lsmap" map "$data/m1.ply" "$data/m2.ply" \
    -l "$data/landmarks.csv" -o "$out/map" --mode fast --threads "$threads" --format ply \
    --progress none
  cut -d' ' -f1 /proc/loadavg >> "$out/load.txt"
  "$lsmap" eval "$out/map/m1_as_m2.ply" "$data/m2.ply" --gt identity --max-vertices 5000 \
    --threads "$threads" --out "$out/gt.json" > /dev/null
fi
python3 - "$here" "$out" "$threads" <<'PY'
import json, os, re, subprocess, sys
here, out, threads = sys.argv[1:4]
commit_txt = os.path.join(out, "commit.txt")
commit = (open(commit_txt).read().strip() if os.path.exists(commit_txt) else
          subprocess.run(["git", "-C", here, "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip())
load_txt = os.path.join(out, "load.txt")
loadavg = [float(x) for x in open(load_txt).read().split()] if os.path.exists(load_txt) else None
r = json.load(open(os.path.join(out, "map", "report.json")))
gt = json.load(open(os.path.join(out, "gt.json")))
time_txt = open(os.path.join(out, "time.txt")).read()
rss_kib = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", time_txt).group(1))
t, m = r["timings_s"], r["metrics"]
data = {"commit": commit, "threads": int(threads), "vertices": [r["inputs"]["m1"]["vertices"],
        r["inputs"]["m2"]["vertices"]], "faces": [r["inputs"]["m1"]["faces"],
        r["inputs"]["m2"]["faces"]], "constraints": r["constraints"], "timings_s": t,
        "peak_rss_gib": rss_kib / 2**20, "metrics": m, "load_average_1min": loadavg,
        "registration": r.get("registration"),
        "ground_truth": {k: gt[k] for k in ("mean", "median", "evaluated")}}
json.dump(data, open(os.path.join(here, "perf-reports", "million.json"), "w"), indent=1)
reg_text = ""
reg = r.get("registration") or {}
for side, name in (("m1_as_m2", "M1'"), ("m2_as_m1", "M2'")):
    sr = reg.get(side)
    if not isinstance(sr, dict) or sr.get("skipped"):
        continue
    tries = ", ".join(f"{x['start']} {x['seconds']:.0f} s" for x in sr.get("tries", []))
    u = sr.get("untangle") or {}
    c = sr.get("consistency") or {}
    reg_text += (f"\nRegistration of {name} (start {sr.get('start')}): tries {tries}; warm-up "
                 f"{sr.get('warmup_s', 0):.0f} s, on-sheet pass {sr.get('on_sheet_s', 0):.0f} s; "
                 f"flipped {100 * sr.get('flipped_before', 0):.1f} → "
                 f"{100 * sr.get('flipped_after', 0):.1f} %")
    if u:
        reg_text += (f"; untangle {u.get('seconds', 0):.0f} s, {u.get('regions_kept', 0)} of "
                     f"{u.get('regions', 0)} regions kept")
    if c and c.get("seconds"):
        reg_text += f"; consistency {c.get('seconds', 0):.0f} s"
    reg_text += ".\n"
if loadavg:
    reg_text += ("\n1-minute load average before / after the map: "
                 + " / ".join(f"{x:.1f}" for x in loadavg) + " (2 cores).\n")
md = f"""# The ~1M-vertex pair (issue 5), fast mode

Commit `{commit}`, {threads} threads, `bench/million.sh`: TOSCA david0 ↔ david1 Loop-subdivided twice
({data['vertices'][0]} / {data['vertices'][1]} vertices, {data['faces'][0]} / {data['faces'][1]} faces),
30 landmarks → {r['constraints']['total']} constraints.

| peak RSS | total | factorize M1 / M2 | refactorize | enrich | guard | pair | solve | register | metrics |
|---|---|---|---|---|---|---|---|---|---|
| **{data['peak_rss_gib']:.2f} GiB** (limit 24 GiB) | {t['total']:.1f} s | {t['factorize']['m1']:.1f} / {t['factorize']['m2']:.1f} s | {t['refactorize']:.1f} s | {t['enrich']:.1f} s | {t.get('guard', 0):.1f} s | {t['pair']:.1f} s | {t['solve']:.1f} s | {t.get('register', 0):.1f} s | {t['metrics']:.1f} s |
{reg_text}

Error M1'→M2 mean / max {m['m1_as_m2']['error_mean']:.5f} / {m['m1_as_m2']['error_max']:.4f},
M2'→M1 {m['m2_as_m1']['error_mean']:.5f} / {m['m2_as_m1']['error_max']:.4f} (fractions of the diagonal);
ground-truth error of M1' (identity, {gt['evaluated']} vertices): mean {gt['mean']:.4f}, median {gt['median']:.4f}
(geodesic on M2 / sqrt(area)). Times are wall seconds on a shared 2-core machine.
"""
open(os.path.join(here, "perf-reports", "million.md"), "w").write(md)
print(md)
PY
