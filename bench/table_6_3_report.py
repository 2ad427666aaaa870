#!/usr/bin/env python3
"""Summarises bench/table_6_3.sh runs into perf-reports/table-6.3.{md,json}.

Usage: table_6_3_report.py REPO RUNS_DIR REPORT_DIR THREADS EXPERIMENT...
RUNS_DIR/<exp>/<mode>/report.json comes from `lsmap map`, peak_rss_kib.txt from
/usr/bin/time, ground_truth.json (optional) from `lsmap eval`.
"""
import json
import os
import platform
import subprocess
import sys

THESIS = {  # Table 6.3: initial, total constraints, Cholesky M1 / M2 (s), total (s)
    "e1": (52, 807, 0.03, 1.01, 181.81),
    "e2": (16, 245, 0.01, 0.01, 1.92),
    "e3": (41, 909, 1.20, 2.93, 520.01),
    "e4": (53, 1297, 5.67, 4.37, 1769.34),
}
TARGET_FAST_S = {"e1": 2.0, "e2": 0.05, "e3": 15.0, "e4": 10.0}
LABEL = {"m1_as_m2": "M1'→M2", "m2_as_m1": "M2'→M1"}
PHASES = ["setup", "guard", "refactorize", "enrich", "pair", "solve", "register", "metrics"]


def load(run_dir):
    r = json.load(open(os.path.join(run_dir, "report.json")))
    rss = int(open(os.path.join(run_dir, "peak_rss_kib.txt")).read().split()[-1])
    gt_path = os.path.join(run_dir, "ground_truth.json")
    gt = json.load(open(gt_path)) if os.path.exists(gt_path) else None
    load_path = os.path.join(run_dir, "load.txt")
    loadavg = ([float(x) for x in open(load_path).read().split()]
               if os.path.exists(load_path) else None)
    return r, rss, gt, loadavg


def ratio(a, b):
    return a / b if b > 0 else float("inf")


def main():
    repo, runs, report_dir, threads = sys.argv[1:5]
    exps = sys.argv[5:]
    # The commit the runs were made at (table_6_3.sh passes it from its start).
    commit = os.environ.get("TABLE_COMMIT") or subprocess.run(
        ["git", "-C", repo, "rev-parse", "--short", "HEAD"], capture_output=True,
        text=True).stdout.strip()
    dirty = "" if os.environ.get("TABLE_COMMIT") else subprocess.run(
        ["git", "-C", repo, "status", "--porcelain", "--untracked-files=no"],
        capture_output=True, text=True).stdout.strip()
    cpu = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    data = {"commit": commit + ("+dirty" if dirty else ""), "threads": int(threads),
            "machine": {"cpu": cpu, "cores": os.cpu_count(), "host": platform.node()},
            "experiments": {}}
    rows, phase_rows, quality_rows, guard_rows, default_rows = [], [], [], [], []
    load_rows = []
    for e in exps:
        entry = {}
        modes = [m for m in ("paper", "fast", "default") if os.path.isdir(os.path.join(runs, e, m))]
        for mode in modes:
            r, rss, gt, loadavg = load(os.path.join(runs, e, mode))
            t = r["timings_s"]
            entry[mode] = {
                "vertices": [r["inputs"]["m1"]["vertices"], r["inputs"]["m2"]["vertices"]],
                "constraints": r["constraints"], "timings_s": t, "peak_rss_mib": rss / 1024,
                "metrics": r["metrics"], "ground_truth": None if gt is None else
                {k: gt[k] for k in ("mean", "median", "evaluated", "ground_truth")},
                "options": r["options"], "threads": r["threads"],
                "load_average_1min": loadavg,
            }
        p, f = entry["paper"], entry["fast"]
        pt, ft = p["timings_s"], f["timings_s"]
        fact_p = pt["factorize"]["m1"] + pt["factorize"]["m2"]
        fact_f = ft["factorize"]["m1"] + ft["factorize"]["m2"]
        entry["ratios"] = {
            "paper_over_fast_total": ratio(pt["total"], ft["total"]),
            "paper_over_fast": {ph: ratio(pt.get(ph, 0), ft.get(ph, 0)) for ph in PHASES},
            "fast_total_over_factorization": ratio(ft["total"], fact_f),
            "paper_total_over_factorization": ratio(pt["total"], fact_p),
        }
        th = THESIS[e]
        entry["thesis"] = {"initial": th[0], "total": th[1], "cholesky_s": [th[2], th[3]],
                           "total_s": th[4], "total_over_factorization": th[4] / (th[2] + th[3])}
        data["experiments"][e] = entry
        if all(entry[m]["load_average_1min"] for m in modes):
            load_rows.append(f"| {e.upper()} | " + " | ".join(
                "{:.1f} → {:.1f}".format(*entry[m]["load_average_1min"]) for m in modes) + " |")
        v = f["vertices"]
        rows.append(
            f"| {e.upper()} | {v[0]} / {v[1]} | {p['constraints']['initial']} → "
            f"{p['constraints']['total']} / {f['constraints']['total']} | "
            f"{pt['factorize']['m1']:.2f} / {pt['factorize']['m2']:.2f} | "
            f"{ft['factorize']['m1']:.2f} / {ft['factorize']['m2']:.2f} | {pt['total']:.1f} s | "
            f"{ft['total']:.2f} s (target {TARGET_FAST_S[e]:g}) | "
            f"**{entry['ratios']['paper_over_fast_total']:.1f}×** | "
            f"{entry['ratios']['paper_total_over_factorization']:.0f}× / "
            f"{entry['ratios']['fast_total_over_factorization']:.1f}× | "
            f"{p['peak_rss_mib']:.0f} / {f['peak_rss_mib']:.0f} MiB | "
            f"{th[0]} → {th[1]}, {th[2]:g} / {th[3]:g} s, {th[4]:g} s "
            f"({entry['thesis']['total_over_factorization']:.0f}×) |")
        phase_rows.append(
            f"| {e.upper()} | " + " | ".join(
                f"{pt.get(ph, 0):.2f} / {ft.get(ph, 0):.2f}" for ph in PHASES) + " |")
        for side in ("m1_as_m2", "m2_as_m1"):
            pm, fm = p["metrics"][side], f["metrics"][side]
            quality_rows.append(
                f"| {e.upper()} | {LABEL[side]} | "
                f"{pm['error_mean']:.5f} / {fm['error_mean']:.5f} "
                f"({100 * (ratio(fm['error_mean'], pm['error_mean']) - 1):+.0f} %) | "
                f"{pm['error_max']:.4f} / {fm['error_max']:.4f} | "
                f"{pm['quality_mean']:.3f} / {fm['quality_mean']:.3f} | "
                f"{pm['flipped_share']:.3f} / {fm['flipped_share']:.3f} |")
        guard = {"error_mean": max(ratio(f["metrics"][s]["error_mean"], p["metrics"][s]["error_mean"])
                                   for s in ("m1_as_m2", "m2_as_m1"))}
        if p["ground_truth"] and f["ground_truth"]:
            guard["ground_truth_mean"] = ratio(f["ground_truth"]["mean"], p["ground_truth"]["mean"])
        entry["quality_guard"] = {k: {"fast_over_paper": g, "within_10_percent": g <= 1.10}
                                  for k, g in guard.items()}
        gt_text = (f"{p['ground_truth']['mean']:.4f} / {f['ground_truth']['mean']:.4f} "
                   f"({100 * (guard['ground_truth_mean'] - 1):+.0f} %)"
                   if "ground_truth_mean" in guard else "no ground truth")
        ok = all(g <= 1.10 for g in guard.values())
        guard_rows.append(f"| {e.upper()} | {100 * (guard['error_mean'] - 1):+.1f} % | {gt_text} | "
                          f"{'ok' if ok else '**over 10 %**'} |")
        if "default" in entry:
            d = entry["default"]
            dt = d["timings_s"]
            gt_d = (f"{d['ground_truth']['mean']:.4f}" if d["ground_truth"] else "no ground truth")
            default_rows.append(
                f"| {e.upper()} | {dt['total']:.2f} s ({ratio(dt['total'], ft['total']):.2f}× fast) | "
                f"{dt.get('guard', 0):.2f} / {dt.get('register', 0):.2f} s | "
                f"{d['constraints']['total']} | "
                + " / ".join(f"{d['metrics'][s]['error_mean']:.5f}" for s in ("m1_as_m2", "m2_as_m1"))
                + " | "
                + " / ".join(f"{d['metrics'][s]['flipped_share']:.3f}" for s in ("m1_as_m2", "m2_as_m1"))
                + f" | {gt_d} |")

    md = ["# Table 6.3, reproduced: paper and fast mode in the same run", "",
          f"Commit `{data['commit']}`, {threads} threads, {cpu} ({os.cpu_count()} cores), "
          "generated by `bench/table_6_3.sh`. Each experiment runs `lsmap map --mode paper`, "
          "then `--mode fast --register none --guard-tolerance 0` (the thesis' method, engineered: "
          "the \"fast\" columns), then fast mode's defaults, back to back; times are wall seconds on a shared machine, so only "
          "the ratios within one run are comparable. The thesis' column is its Table 6.3 (2010 "
          "hardware, one core).", "",
          "| exp | vertices M1 / M2 | constraints initial → paper / fast | factorize paper M1 / M2 "
          "(s) | factorize fast M1 / M2 (s) | paper total | fast total | paper / fast | total / "
          "factorization, paper / fast | peak RSS paper / fast | thesis: constraints, Cholesky, "
          "total (total / Cholesky) |",
          "|---|---|---|---|---|---|---|---|---|---|---|", *rows, "",
          "Per phase, paper / fast (seconds; fast runs the two meshes side by side, so a phase is "
          "its wall time for both):", "",
          "| exp | " + " | ".join(PHASES) + " |", "|---|" + "---|" * len(PHASES), *phase_rows, "",
          "Quality, paper / fast (errors are fractions of the target's bounding-box diagonal):", "",
          "| exp | mesh | error mean (fast vs paper) | error max | triangle quality | flipped |",
          "|---|---|---|---|---|---|", *quality_rows, "",
          "Quality guard (fast within 10 % of paper; ground truth: mean geodesic error on M2 / "
          "sqrt(area) of M1' against the experiment's ground-truth map, `lsmap eval`):", "",
          "| exp | approximation error mean, fast vs paper (worse side) | ground truth paper / fast "
          "| guard |", "|---|---|---|---|", *guard_rows, ""]
    if default_rows:
        md += ["Beyond the thesis: fast mode's defaults (the enrichment guard and the registration "
               "stage, issue 12) in the same run. Their maps are judged by ground truth and folds, "
               "not by the approximation error the thesis minimises (registration trades some of it "
               "for M1's shape; docs/registration.md):", "",
               "| exp | total (vs fast above) | guard / registration | constraints | error mean "
               "M1'→M2 / M2'→M1 | flipped M1' / M2' | ground truth |",
               "|---|---|---|---|---|---|---|", *default_rows, ""]
    if load_rows:
        md += ["Machine load (1-minute load average before → after each run; above the thread "
               "count, the run shared its cores with other work and its times are inflated):", "",
               "| exp | paper | fast | default |", "|---|---|---|---|", *load_rows, ""]
    os.makedirs(report_dir, exist_ok=True)
    with open(os.path.join(report_dir, "table-6.3.md"), "w") as fh:
        fh.write("\n".join(md))
    with open(os.path.join(report_dir, "table-6.3.json"), "w") as fh:
        json.dump(data, fh, indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
