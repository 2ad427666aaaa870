#!/usr/bin/env python3
"""Summarises bench/task_graph.sh's runs of bench_stages (issue 16, item 4).

Usage: bench/task_graph.py RUN_FOLDER   (markdown on stdout)

Per variant and pair, medians over the repeats at 1 and 2 threads of:
- the wall time;
- the barrier schedule (the slower side summed over the phases, plus the
  serial parts): what for_both_sides' parallel_invoke can reach at these
  stage durations;
- the stage graph's bound: the serial parts, the pairing rounds (they couple
  the two sides), and the longer of the two sides' chains of other stages,
  with the guard (which needs only the meshes) placed on the shorter chain at
  its 1-thread duration: no scheduler over these stages ends earlier;
- work / threads, the work being the same repeat's 1-thread wall time;
- ideal = max(work / threads, graph bound), and wall / ideal per repeat.
Then the phases (where the second core idles), and, with several variants,
their wall times against the first one's, repeat by repeat.
"""
import glob
import json
import os
import re
import statistics
import sys

PHASES = ["setup", "constrain", "solve", "refactorize", "enrich", "pairsolve", "register",
          "metrics"]
CHAIN = [p for p in PHASES if p != "pairsolve"]


def load(folder):
    runs = {}
    for f in sorted(glob.glob(os.path.join(folder, "run-*.json"))):
        m = re.match(r"run-(.+)-(\d+)-(\d+)-(\d+)\.json", os.path.basename(f))
        if not m:
            continue
        d = json.load(open(f))
        b = [x for x in d["benchmarks"] if x.get("run_type", "iteration") == "iteration"]
        if not b or b[0].get("error_occurred"):
            continue
        b = dict(b[0])
        b["load"] = d["load_before"][0]
        b.setdefault("w_guardalone", b["w_guard"])  # builds before the guard's overlap
        variant, pair, threads, repeat = m.group(1), int(m.group(2)), int(m.group(3)), int(
            m.group(4))
        runs[(variant, pair, threads, repeat)] = b
    return runs


def chain(r, side):
    return sum(r[f"m{side}_{p}"] for p in CHAIN)


def graph_bound(r, guard1):
    a, b = chain(r, 1), chain(r, 2)
    serial = r["w_pairquery"] + r["w_rest"]
    return serial + r["w_pairsolve"] + max(min(a, b) + guard1, max(a, b))


def med(xs):
    xs = list(xs)
    return statistics.median(xs) if xs else float("nan")


def main():
    runs = load(sys.argv[1])
    variants = []
    for v, *_ in sorted(runs, key=lambda k: k[3]):
        if v not in variants:
            variants.append(v)
    pairs = sorted({k[1] for k in runs})
    for v in variants:
        for p in pairs:
            reps = sorted({k[3] for k in runs if k[0] == v and k[1] == p})
            one = {r: runs[(v, p, 1, r)] for r in reps if (v, p, 1, r) in runs}
            two = {r: runs[(v, p, 2, r)] for r in reps if (v, p, 2, r) in runs}
            both = [r for r in reps if r in one and r in two]
            if not both:
                continue
            r0 = two[both[0]]
            print(f"### {v}: {r0.get('label', '')}: {int(r0['v1'])} / {int(r0['v2'])} vertices, "
                  f"{len(both)} repeats, {int(r0['map_iterations'])} iterations, "
                  f"{int(med(two[r]['rounds'] for r in both))} rounds, "
                  f"{int(med(two[r]['pairs'] for r in both))} pairs\n")
            print("| threads | load (1 min) | wall | barrier schedule | graph bound | "
                  "work / threads | ideal | wall / ideal (median of repeats) |")
            print("|---|---|---|---|---|---|---|---|")
            for t, rs in ((1, one), (2, two)):
                ratios, ideals, bounds, works = [], [], [], []
                for r in both:
                    work = one[r]["wall_s"]
                    g1 = one[r]["w_guard"]
                    bound = graph_bound(rs[r], g1) if t == 2 else work
                    ideal = max(work / t, bound)
                    ratios.append(rs[r]["wall_s"] / ideal)
                    ideals.append(ideal)
                    bounds.append(bound)
                    works.append(work / t)
                loads = sorted(rs[r]["load"] for r in both)
                barrier = f"{med(rs[r]['barrier_s'] for r in both):.2f}" if t == 2 else "–"
                print(f"| {t} | {loads[0]:.1f}–{loads[-1]:.1f} | "
                      f"{med(rs[r]['wall_s'] for r in both):.2f} | {barrier} | "
                      f"{med(bounds):.2f} | {med(works):.2f} | {med(ideals):.2f} | "
                      f"{med(ratios):.3f} |")
            print()
            print("Per phase (seconds, medians of the repeats): the phase's wall time and each "
                  "side's elapsed time in it, at 1 and 2 threads, and the core-seconds the "
                  "2-thread run leaves idle in it (2 × wall₂ − wall₁).\n")
            print("| phase | wall 1 t | M1 1 t | M2 1 t | wall 2 t | M1 2 t | M2 2 t | "
                  "idle core-s 2 t |")
            print("|---|---|---|---|---|---|---|---|")
            sums = [0.0] * 3
            for ph in PHASES + ["guardalone", "pairquery", "rest"]:
                w1 = med(one[r]["w_" + ph] for r in both)
                w2 = med(two[r]["w_" + ph] for r in both)
                idle = med(2 * two[r]["w_" + ph] - one[r]["w_" + ph] for r in both)
                sums[0] += w1
                sums[1] += w2
                sums[2] += idle
                if ph in PHASES:
                    s = [med(x[r][f"m{k}_{ph}"] for r in both) for x in (one, two) for k in (1, 2)]
                    print(f"| {ph} | {w1:.3f} | {s[0]:.3f} | {s[1]:.3f} | {w2:.3f} | {s[2]:.3f} | "
                          f"{s[3]:.3f} | {idle:.3f} |")
                else:
                    name = {"guardalone": "guard (alone, serial)", "pairquery": "pair queries "
                            "(serial)", "rest": "rest (serial)"}[ph]
                    print(f"| {name} | {w1:.3f} | | | {w2:.3f} | | | {idle:.3f} |")
            g = [med(x[r]["w_guard"] for r in both) for x in (one, two)]
            print(f"| (guard's own time) | {g[0]:.3f} | | | {g[1]:.3f} | | | |")
            print(f"| **sum** | {sums[0]:.2f} | | | {sums[1]:.2f} | | | {sums[2]:.2f} |")
            print()
            # The same question on a dedicated 2-core machine, modelled from the
            # 1-thread stage times (the work: one thread does everything, so they
            # hold up under load better than 2-thread walls), with every stage on
            # one core (no help from the other core's inner loops, for either schedule).
            model = {"pi": [], "graph": [], "half": [], "ratio": [], "ratio_noguard": []}
            for r in both:
                x = one[r]
                serial = x["w_pairquery"] + x["w_rest"]
                pi = serial + x["w_guardalone"] + sum(max(x[f"m1_{ph}"], x[f"m2_{ph}"])
                                                      for ph in PHASES)
                a, b = chain(x, 1), chain(x, 2)
                pair = max(x["m1_pairsolve"], x["m2_pairsolve"])
                graph = serial + pair + max(max(a, b), min(a, b) + x["w_guard"])
                ideal = max(x["wall_s"] / 2, graph)
                model["pi"].append(pi)
                model["graph"].append(graph)
                model["half"].append(x["wall_s"] / 2)
                model["ratio"].append(pi / ideal)
                model["ratio_noguard"].append((pi - x["w_guardalone"]) / ideal)
            print("Modelled for 2 dedicated cores from the 1-thread stage times (medians): "
                  f"barrier schedule {med(model['pi']):.2f} s, graph bound "
                  f"{med(model['graph']):.2f} s, work / 2 {med(model['half']):.2f} s; "
                  f"barrier / ideal {med(model['ratio']):.3f} "
                  f"({med(model['ratio_noguard']):.3f} without the serial guard).\n")
            print("Per repeat, 2 threads (wall / barrier schedule / graph bound @ load): " +
                  "; ".join(f"{two[r]['wall_s']:.2f}/{two[r]['barrier_s']:.2f}/"
                            f"{graph_bound(two[r], one[r]['w_guard']):.2f}@{two[r]['load']:.1f}"
                            for r in both))
            print("Per repeat, 1 thread (wall @ load): " +
                  "; ".join(f"{one[r]['wall_s']:.2f}@{one[r]['load']:.1f}" for r in both))
            print()
    if len(variants) > 1:
        base = variants[0]
        print(f"### Variants against {base}, repeat by repeat (alternated within each repeat)\n")
        print("| variant | pair | threads | wall, median | wall of " + base +
              ", median | ratio, median of repeats | ratios | errors M1' / M2' equal |")
        print("|---|---|---|---|---|---|---|---|")
        for v in variants[1:]:
            for p in pairs:
                for t in (1, 2):
                    reps = [k[3] for k in runs if k[:3] == (v, p, t) and (base, p, t, k[3]) in runs]
                    if not reps:
                        continue
                    a = [runs[(v, p, t, r)] for r in sorted(reps)]
                    b = [runs[(base, p, t, r)] for r in sorted(reps)]
                    rat = [x["wall_s"] / y["wall_s"] for x, y in zip(a, b)]
                    same = all(x["err_m1"] == y["err_m1"] and x["err_m2"] == y["err_m2"] and
                               x["pairs"] == y["pairs"] for x, y in zip(a, b))
                    print(f"| {v} | {a[0].get('label', p)} | {t} | {med(x['wall_s'] for x in a):.2f} | "
                          f"{med(y['wall_s'] for y in b):.2f} | {med(rat):.3f} | "
                          f"{', '.join(f'{x:.2f}' for x in rat)} | {'yes' if same else 'NO'} |")
        print()


if __name__ == "__main__":
    main()
