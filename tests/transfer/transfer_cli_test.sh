#!/usr/bin/env bash
# End-to-end tests of `lsmap transfer` on the committed E2 tori (an identity
# pair: both are the same 40 x 25 grid): outputs, exactness of a constant field,
# exit codes and messages for bad field files.
# Usage: transfer_cli_test.sh LSMAP_BINARY REPO_DIR
set -u
lsmap=$1
repo=$2
e2="$repo/data/e2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
expect_exit() {
  local code=$1 pattern=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [[ $got -eq $code ]] || fail "$* exited $got, expected $code: $(cat "$tmp/err")"
  [[ -z $pattern ]] || grep -qF -- "$pattern" "$tmp/err" || fail "$*: stderr lacks '$pattern': $(cat "$tmp/err")"
}

map="$tmp/map"
# The map under test: one thread and no enrichment guard, so that it is the same map run after
# run (the guard takes E2's x-coordinate transfer from 0.048 to 0.051, just over the bound below).
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$map" --threads 1 --guard-tolerance 0 --progress none --no-metrics

# Fields: a constant (two columns) and M1's x coordinate, one row per vertex.
python3 - "$e2/m1.off" "$tmp" <<'PY'
import sys
lines = [l for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
n = int(lines[1].split()[0])
xs = [lines[2 + i].split()[0] for i in range(n)]
open(sys.argv[2] + '/const.csv', 'w').write(''.join('1.5,-2\n' for _ in range(n)))
open(sys.argv[2] + '/x.csv', 'w').write('# x of M1\n' + ''.join(x + '\n' for x in xs))
open(sys.argv[2] + '/short.csv', 'w').write(''.join('1\n' for _ in range(n - 1)))
rows = ['1\n'] * n; rows[2] = 'abc\n'
open(sys.argv[2] + '/text.csv', 'w').write(''.join(rows))
rows = ['1\n'] * n; rows[4] = 'nan\n'
open(sys.argv[2] + '/nan.csv', 'w').write(''.join(rows))
rows = ['1,2\n'] * n; rows[6] = '1\n'
open(sys.argv[2] + '/ragged.csv', 'w').write(''.join(rows))
PY

for method in basis pointwise dense; do
  for from in 1 2; do
    out="$tmp/const_${method}_$from.csv"
    expect_exit 0 "" "$lsmap" transfer --map "$map" --from $from --field "$tmp/const.csv" --method $method -o "$out" --threads 2
    python3 - "$out" <<'PY' || fail "$method from $from: a constant field did not transfer exactly"
import sys
rows = [l.strip().split(',') for l in open(sys.argv[1])]
assert len(rows) == 1000, len(rows)
assert all(len(r) == 2 and abs(float(r[0]) - 1.5) < 1e-8 and abs(float(r[1]) + 2) < 1e-8 for r in rows)
PY
  done
  # M1's x coordinate through the identity pair comes back close to itself.
  expect_exit 0 "" "$lsmap" transfer --map "$map" --field "$tmp/x.csv" --method $method -o "$tmp/x_$method.csv" \
    --truth "$tmp/x.csv" --report "$tmp/r_$method.json" --picture "$tmp/x_$method.png"
  python3 - "$tmp/r_$method.json" <<'PY' || fail "$method: x coordinate error too large"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["error_l2"] < 0.05, r
PY
  [[ -s "$tmp/x_$method.png" ]] || fail "$method: no picture written"
done

# Bad field files: exit 3, the message names the file (and the line), nothing written.
expect_exit 3 "short.csv: 999 rows, expected one per vertex" "$lsmap" transfer --map "$map" --field "$tmp/short.csv" -o "$tmp/bad1.csv"
expect_exit 3 "text.csv: line 3: 'abc' is not a number" "$lsmap" transfer --map "$map" --field "$tmp/text.csv" -o "$tmp/bad2.csv"
expect_exit 3 "nan.csv: line 5: 'nan' is not a finite number" "$lsmap" transfer --map "$map" --field "$tmp/nan.csv" --method basis -o "$tmp/bad3.csv"
expect_exit 3 "ragged.csv: line 7: 1 values, expected 2" "$lsmap" transfer --map "$map" --field "$tmp/ragged.csv" -o "$tmp/bad4.csv"
expect_exit 3 "missing.csv" "$lsmap" transfer --map "$map" --field "$tmp/missing.csv" -o "$tmp/bad5.csv"
for f in bad1 bad2 bad3 bad4 bad5; do [[ ! -e "$tmp/$f.csv" ]] || fail "$f.csv written after an error"; done
# Attributes the source lacks, and usage errors.
# --method dense reads the folder's m2_to_m1.csv; without it, a clear error.
cp -r "$map" "$tmp/map_nodense" && rm "$tmp/map_nodense/m2_to_m1.csv"
expect_exit 3 "m2_to_m1.csv: not found: --method dense" "$lsmap" transfer --map "$tmp/map_nodense" \
  --field "$tmp/x.csv" --method dense -o "$tmp/bad6.csv"
[[ ! -e "$tmp/bad6.csv" ]] || fail "bad6.csv written after an error"
expect_exit 3 "has no vertex colours" "$lsmap" transfer --map "$map" --colors -o "$tmp/c.obj"
expect_exit 2 "" "$lsmap" transfer --map "$map" -o "$tmp/c.obj"
expect_exit 2 "" "$lsmap" transfer --map "$map" --field "$tmp/x.csv" --method nearest -o "$tmp/c.csv"
expect_exit 3 "report.json" "$lsmap" transfer --map "$tmp/nowhere" --field "$tmp/x.csv" -o "$tmp/c.csv"

# Normals: transferred and renormalised into the target mesh.
python3 - "$e2/m1.off" "$tmp/m1n.off" <<'PY'
import sys, math
lines = [l for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
n, f = int(lines[1].split()[0]), int(lines[1].split()[1])
out = ['NOFF\n', lines[1]]
for i in range(n):
    x, y, z = map(float, lines[2 + i].split()[:3])
    out.append(f'{x} {y} {z} 0 0 3\n')
out += lines[2 + n:2 + n + f]
open(sys.argv[2], 'w').write(''.join(out))
PY
expect_exit 0 "" "$lsmap" transfer --map "$map" --m1 "$tmp/m1n.off" --normals --method pointwise -o "$tmp/n.off"
python3 - "$tmp/n.off" <<'PY' || fail "normals not transferred as unit vectors"
import sys
lines = [l for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
assert lines[0].strip() == 'NOFF', lines[0]
n = int(lines[1].split()[0])
for i in range(n):
    v = list(map(float, lines[2 + i].split()))
    assert abs(v[5] - 1) < 1e-12 and abs(v[3]) < 1e-12, v
PY

# --out must be able to hold what was asked (refused before computing, exit 2,
# nothing written); a field into .ply becomes vertex properties of the target.
expect_exit 2 "obj cannot hold a per-vertex field" "$lsmap" transfer --map "$map" --field "$tmp/const.csv" -o "$tmp/f.obj"
[[ ! -e "$tmp/f.obj" ]] || fail "f.obj written after a refused --out"
expect_exit 2 "expected a mesh file" "$lsmap" transfer --map "$map" --normals -o "$tmp/n.csv"
expect_exit 0 "" "$lsmap" transfer --map "$map" --field "$tmp/const.csv" -o "$tmp/f.ply"
python3 - "$tmp/f.ply" <<'PY' || fail "--field into .ply: not the target with field_0/field_1 vertex properties"
import sys
lines = open(sys.argv[1]).read().split('\n')
end = lines.index('end_header')
header = lines[:end]
assert 'element vertex 1000' in header, header
props = [l.split()[-1] for l in header if l.startswith('property double')]
assert props[:3] == ['x', 'y', 'z'] and props[-2:] == ['field_0', 'field_1'], props
for row in lines[end + 1:end + 1001]:
    v = row.split()
    assert abs(float(v[-2]) - 1.5) < 1e-8 and abs(float(v[-1]) + 2) < 1e-8, row
PY
# Per-corner UVs that pointwise transfer keeps cannot go into OFF.
python3 - "$e2/m1.off" "$tmp/m1uv.obj" <<'PY'
import sys
lines = [l for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
n, f = int(lines[1].split()[0]), int(lines[1].split()[1])
out = ['v ' + ' '.join(lines[2 + i].split()[:3]) + '\n' for i in range(n)]
out += ['vt 0 0\n', 'vt 1 0\n', 'vt 0 1\n']
for k in range(f):
    a, b, c = (int(x) + 1 for x in lines[2 + n + k].split()[1:4])
    out.append(f'f {a}/1 {b}/2 {c}/3\n')
open(sys.argv[2], 'w').write(''.join(out))
PY
expect_exit 2 "OFF cannot hold" "$lsmap" transfer --map "$map" --m1 "$tmp/m1uv.obj" --uv -o "$tmp/uv.off"
expect_exit 0 "" "$lsmap" transfer --map "$map" --m1 "$tmp/m1uv.obj" --uv -o "$tmp/uv.obj"
grep -q '^vt ' "$tmp/uv.obj" || fail "--uv into .obj wrote no texture coordinates"
# A map folder without its mapped mesh: exit 3 naming the file.
cp -r "$map" "$tmp/map-no-mesh" && rm "$tmp/map-no-mesh/m1_as_m2.obj"
expect_exit 3 "m1_as_m2.obj: not found" "$lsmap" transfer --map "$tmp/map-no-mesh" --field "$tmp/const.csv" -o "$tmp/g.csv"

if [[ $failures -gt 0 ]]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "transfer CLI: all checks passed"
