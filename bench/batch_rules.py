#!/usr/bin/env python3
"""Ensembles of fast-mode batch rules (issue 16, item 2): quality against pairing rounds.

Fast mode takes up to 256 pairs per low-rank update, but a round's batch is set by two
rules (docs/architecture.md, "Fast-mode batches"): the gap (`--separation`, in constraint
spacings) and the distance ratio (`--distance-ratio`). Single runs could not settle which
setting is best, because runs at 2 threads differ in their last bits and a near-tie can
tip a pair. This runs every setting several times on every input, alternating the
settings within each repeat so that machine load falls on all of them alike, and
summarises mean, spread and rounds per setting.

Each run is `lsmap map --mode fast --register none --guard-tolerance 0` (the thesis'
method, engineered, as Table 6.3's fast column: the guard and the registration would hide
what the batches did) with one setting, scored by its
approximation error (both sides), flipped share, pairing rounds and pairing time, and
where there is a ground truth (the GT pairs, E3, E4) by `lsmap eval`.

Usage: bench/batch_rules.py [BUILD_DIR]   (default build)
Environment: LSMAP_SHARED_DATA (../shared/data), LSMAP_THREADS (2),
  BR_SETTINGS ("1:2 2:3 1:3 0.5:2": separation:distance_ratio; the first is the default),
  BR_REPEAT (3), BR_INPUTS (default: e1 e2 e3 e4 and four GT pairs of the main set),
  BR_OUT (report path without extension; default perf-reports/issue-16-batch-rules).
Scratch: .cache/batch-rules/ (git-ignored).
"""
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "build"))
SHARED = os.environ.get("LSMAP_SHARED_DATA", os.path.join(HERE, "..", "shared", "data"))
THREADS = os.environ.get("LSMAP_THREADS", "2")
SETTINGS = os.environ.get("BR_SETTINGS", "1:2 2:3 1:3 0.5:2").split()
REPEAT = int(os.environ.get("BR_REPEAT", "3"))
OUT = os.environ.get("BR_OUT", os.path.join(HERE, "perf-reports", "issue-16-batch-rules"))
LSMAP = os.path.join(BUILD, "tools", "lsmap")
EXPERIMENTS = os.path.join(BUILD, "tools", "experiments", "lsmap-experiments")
SCRATCH = os.path.join(HERE, ".cache", "batch-rules")
CACHE = os.path.join(HERE, ".cache", "experiments")
GTD = os.path.join(SHARED, "gt-correspondence")

# name -> (M1, M2, landmarks or None (FPS from the GT), GT (identity, a dense file, None), base)
INPUTS = {
    "e1": (f"{SHARED}/paper/cow.obj", f"{SHARED}/paper/horse.ply",
           f"{HERE}/data/e1/cow_horse_landmarks.csv", None, 0),
    "e2": (f"{HERE}/data/e2/m1.off", f"{HERE}/data/e2/m2.off", f"{HERE}/data/e2/landmarks.csv",
           None, 0),
    "e3": (f"{CACHE}/e3/m1.ply", f"{CACHE}/e3/m2.ply", f"{CACHE}/e3/landmarks.csv",
           f"{CACHE}/e3/ground_truth.txt", 0),
    "e4": (f"{CACHE}/e4/m1.ply", f"{CACHE}/e4/m2.ply", f"{CACHE}/e4/landmarks.csv",
           f"{CACHE}/e4/ground_truth.txt", 0),
    "tosca-cat0-cat1": (f"{GTD}/tosca/cat0.off", f"{GTD}/tosca/cat1.off", None, "identity", 0),
    "sumner-horse_ref-horse01": (f"{GTD}/sumner-deftransfer/horse/horse_ref.obj",
                                 f"{GTD}/sumner-deftransfer/horse/horse-01.obj", None,
                                 "identity", 0),
    "shrec19-35_36": (f"{GTD}/shrec19/shapes/35.off", f"{GTD}/shrec19/shapes/36.off", None,
                      f"{GTD}/shrec19/gt/35_36.txt", 1),
    "shrec19-37_39": (f"{GTD}/shrec19/shapes/37.off", f"{GTD}/shrec19/shapes/39.off", None,
                      f"{GTD}/shrec19/gt/37_39.txt", 1),
}
NAMES = os.environ.get("BR_INPUTS", " ".join(INPUTS)).split()


def run(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def prepare():
    """Generates E3/E4 if missing and the GT pairs' FPS landmarks; returns name -> landmarks."""
    if not all(os.path.exists(f"{CACHE}/{e}/m1.ply") for e in ("e3", "e4")):
        r = run([EXPERIMENTS, "all", "--out", CACHE, "--data", SHARED, "--quiet"])
        if r.returncode:
            sys.exit(f"batch_rules.py: generating E3/E4 failed: {r.stderr.strip()}")
    landmarks = {}
    for name in NAMES:
        m1, m2, lm, gt, base = INPUTS[name]
        if lm is None:
            lm = os.path.join(SCRATCH, name, "landmarks.csv")
            os.makedirs(os.path.dirname(lm), exist_ok=True)
            r = run([EXPERIMENTS, "gt-landmarks", "--m1", m1, "--m2", m2, "--gt", gt,
                     "--gt-base", str(base), "--count", "30", "--out", lm, "--quiet"])
            if r.returncode:
                sys.exit(f"batch_rules.py: gt-landmarks failed for {name}: {r.stderr.strip()}")
        landmarks[name] = lm
    return landmarks


def one_run(name, landmarks, setting, k):
    m1, m2, _, gt, base = INPUTS[name]
    sep, ratio = setting.split(":")
    d = os.path.join(SCRATCH, name, f"{setting.replace(':', '-')}-{k}")
    shutil.rmtree(d, ignore_errors=True)
    t0 = time.time()
    r = run([LSMAP, "map", m1, m2, "-l", landmarks, "-o", d, "--mode", "fast", "--register",
             "none", "--guard-tolerance", "0", "--separation", sep, "--distance-ratio", ratio, "--threads", THREADS,
             "--progress", "none"])
    wall = time.time() - t0
    if r.returncode:
        return {"setting": setting, "repeat": k, "exit_code": r.returncode,
                "message": r.stderr.strip().splitlines()[-1:]}
    rep = json.load(open(os.path.join(d, "report.json")))
    m = rep["metrics"]
    out = {"setting": setting, "repeat": k, "exit_code": 0, "wall_s": wall,
           "total_s": rep["timings_s"]["total"], "pair_s": rep["timings_s"]["pair"],
           "rounds": sum(it["rounds"] for it in rep["iterations"]),
           "constraints": rep["constraints"]["total"],
           "error_m1": m["m1_as_m2"]["error_mean"], "error_m2": m["m2_as_m1"]["error_mean"],
           "flipped_m1": m["m1_as_m2"]["flipped_share"],
           "flipped_m2": m["m2_as_m1"]["flipped_share"], "gt": None}
    if gt:
        args = [LSMAP, "eval", os.path.join(d, "m1_as_m2.obj"), m2, "--threads", THREADS,
                "--out", os.path.join(d, "eval.json")]
        args += ["--gt", "identity"] if gt == "identity" else [
            "--gt", gt, "--gt-format", "dense", "--gt-base", str(base)]
        if name in ("e3", "e4"):
            args += ["--max-vertices", "5000"]  # as bench/table_6_3.sh
        e = run(args)
        if e.returncode == 0:
            out["gt"] = json.load(open(os.path.join(d, "eval.json")))["mean"]
    # Keep the report, drop the meshes (E3's are large).
    for f in os.listdir(d):
        if f != "report.json" and f != "eval.json":
            os.remove(os.path.join(d, f))
    return out


def summary(runs, key):
    v = [r[key] for r in runs if r.get("exit_code") == 0 and r.get(key) is not None]
    if not v:
        return None
    return {"mean": statistics.mean(v), "min": min(v), "max": max(v), "n": len(v)}


def fmt(s, digits=4, scale=1.0):
    if s is None:
        return "–"
    return f"{s['mean'] * scale:.{digits}f} ({s['min'] * scale:.{digits}f}–{s['max'] * scale:.{digits}f})"


def main():
    for exe in (LSMAP, EXPERIMENTS):
        if not os.access(exe, os.X_OK):
            sys.exit(f"batch_rules.py: missing {exe} (build targets lsmap, lsmap-experiments)")
    commit = run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"]).stdout.strip()
    if run(["git", "-C", HERE, "status", "--porcelain", "--untracked-files=no"]).stdout.strip():
        commit += "+dirty"
    landmarks = prepare()
    t_all = time.time()
    results = {n: {s: [] for s in SETTINGS} for n in NAMES}
    for k in range(REPEAT):
        for name in NAMES:
            # Alternate the order of the settings from repeat to repeat.
            order = SETTINGS if k % 2 == 0 else list(reversed(SETTINGS))
            for s in order:
                r = one_run(name, landmarks[name], s, k)
                results[name][s].append(r)
                print(f"{name} {s} #{k}: " + (
                    f"gt {r['gt']} err {r['error_m1']:.5f}/{r['error_m2']:.5f} rounds "
                    f"{r['rounds']} pair {r['pair_s']:.2f} s" if r["exit_code"] == 0 else
                    f"failed {r['exit_code']}"), flush=True)
    total = time.time() - t_all
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    doc = {"commit": commit, "date": date, "threads": int(THREADS), "repeat": REPEAT,
           "settings": SETTINGS, "wall_s": total, "runs": results}
    with open(OUT + ".json", "w") as f:
        json.dump(doc, f, indent=1)
    lines = [
        "# Fast-mode batch rules: ensembles (issue 16, item 2)", "",
        f"Generated by `bench/batch_rules.py` at commit `{commit}`, {date}, `--threads {THREADS}`, "
        f"{REPEAT} runs per setting and input (settings alternating within each repeat), "
        f"{total / 60:.1f} min in all, on a shared 2-core machine (times: compare within a row).",
        "",
        "Each run: `lsmap map --mode fast --register none --guard-tolerance 0 --separation S "
        "--distance-ratio R` (Table 6.3's fast column: the enrichment alone, no guard, no "
        "registration). Setting = S:R (gap in constraint spacings : "
        f"distance ratio); `{SETTINGS[0]}` is the default. Cells: mean (min–max) over the runs. "
        "GT = mean geodesic error / sqrt(area) (`lsmap eval`; E3/E4 on 5000 vertices as "
        "Table 6.3); error = approximation error mean of M1'→M2 / M2'→M1 (fraction of the "
        "diagonal); rounds = pairing rounds of all iterations.", "",
        "| input | setting | GT | error M1'→M2 | error M2'→M1 | flipped M1' | rounds | pair (s) | total (s) |",
        "|---|---|---|---|---|---|---|---|---|"]
    for name in NAMES:
        for s in SETTINGS:
            rs = results[name][s]
            lines.append(
                f"| {name} | {s} | {fmt(summary(rs, 'gt'))} | {fmt(summary(rs, 'error_m1'), 5)} | "
                f"{fmt(summary(rs, 'error_m2'), 5)} | {fmt(summary(rs, 'flipped_m1'), 3)} | "
                f"{fmt(summary(rs, 'rounds'), 0)} | {fmt(summary(rs, 'pair_s'), 2)} | "
                f"{fmt(summary(rs, 'total_s'), 2)} |")
    with open(OUT + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}.md")


if __name__ == "__main__":
    main()
