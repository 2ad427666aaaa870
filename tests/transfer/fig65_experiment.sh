#!/usr/bin/env bash
# Thesis Fig. 6.5 reproduced on a ground-truth identity pair (TOSCA cat0 -> cat1:
# vertex i of cat0 is vertex i of cat1, so the true transfer of f is f itself).
# Maps with K farthest-point landmarks i,i, then transfers a smooth field (the x
# coordinate) and a sharp one (1 in a Euclidean ball around a vertex, 0 outside)
# with both methods; prints the relative L2 errors and writes pictures.
# Not a ctest test (minutes of run time). Usage:
#   fig65_experiment.sh LSMAP_BINARY OUT_DIR [K=30] [M1] [M2]
set -eu
lsmap=$1
out=$2
k=${3:-30}
here=$(cd "$(dirname "$0")" && pwd)
m1=${4:-$here/../../../shared/data/gt-correspondence/tosca/cat0.off}
m2=${5:-$here/../../../shared/data/gt-correspondence/tosca/cat1.off}
mkdir -p "$out"
python3 - "$m1" "$out" "$k" <<'PY'
import math, sys, random
lines = [l for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
n = int(lines[1].split()[0])
P = [tuple(map(float, lines[2 + i].split()[:3])) for i in range(n)]
out, k = sys.argv[2], int(sys.argv[3])
lo = [min(p[c] for p in P) for c in range(3)]
hi = [max(p[c] for p in P) for c in range(3)]
diag = math.dist(lo, hi)
# Farthest-point landmarks (Euclidean), from vertex 0.
d = [math.inf] * n
sel = [0]
for _ in range(k - 1):
    s = P[sel[-1]]
    for i in range(n):
        d[i] = min(d[i], math.dist(P[i], s))
    sel.append(max(range(n), key=d.__getitem__))
open(out + '/landmarks.csv', 'w').write('# farthest-point identity landmarks i,i\n' +
                                        ''.join(f'{i},{i}\n' for i in sel))
# Smooth field: x normalised to [0, 1]; sharp field: a ball of radius 0.12 diag
# around the vertex closest to the top of the back (max y).
open(out + '/smooth.csv', 'w').write(''.join(f'{(p[0] - lo[0]) / (hi[0] - lo[0])!r}\n' for p in P))
c = max(range(n), key=lambda i: P[i][1])
r = 0.12 * diag
open(out + '/sharp.csv', 'w').write(''.join(('1\n' if math.dist(p, P[c]) < r else '0\n') for p in P))
print(f'{n} vertices, {k} landmarks, ball centre {c}, radius {r:.4g}')
PY
/usr/bin/time -v "$lsmap" map "$m1" "$m2" -l "$out/landmarks.csv" -o "$out/map" --threads 2 --progress none 2>"$out/map.time"
grep -E "Maximum resident|Elapsed" "$out/map.time"
for field in smooth sharp; do
  for method in basis pointwise; do
    /usr/bin/time -v "$lsmap" transfer --map "$out/map" --field "$out/$field.csv" --method $method \
      -o "$out/${field}_$method.csv" --truth "$out/$field.csv" --report "$out/${field}_$method.json" \
      $([[ $method == pointwise ]] && echo --picture "$out/fig6_5_$field.png" --panel "$out/${field}_basis.csv") --threads 2 2>"$out/${field}_$method.time"
    echo "$field $method: $(grep -E 'Maximum resident' "$out/${field}_$method.time")"
  done
done
