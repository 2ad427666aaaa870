#!/usr/bin/env bash
# Bad-input classes of docs/robustness.md, end to end through `lsmap map` (and
# `lsmap check` for what it reports): the exit code, a message naming the file
# and the element, nothing under --out after a failure, and finite outputs after
# a success. Every run is bounded by a timeout (a hang is a failure).
# Usage: robustness_test.sh LSMAP_BINARY REPO_DIR
# Needs python3 (binary PLY and STL inputs), as map_test.sh does.
set -u
lsmap=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
repo=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
failures=0
limit=${LSMAP_ROBUSTNESS_TIMEOUT:-120}

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# bad ROW CODE PATTERN M1 M2 LANDMARKS [OPTIONS...]: `map` exits CODE, stderr
# holds PATTERN (fixed string) and --out does not exist afterwards.
bad() {
  local row=$1 code=$2 pattern=$3 m1=$4 m2=$5 lm=$6
  shift 6
  local out="$tmp/out-$row"
  local rc=0
  timeout "$limit" "$lsmap" map "$m1" "$m2" -l "$lm" -o "$out" --threads "${map_threads:-2}" --progress none \
    "$@" >"$tmp/$row.stdout" 2>"$tmp/$row.stderr" || rc=$?
  [[ $rc -eq $code ]] || fail "$row: exit $rc, expected $code; stderr: $(tail -n 3 "$tmp/$row.stderr")"
  grep -qF -- "$pattern" "$tmp/$row.stderr" ||
    fail "$row: stderr lacks '$pattern': $(tail -n 3 "$tmp/$row.stderr")"
  [[ ! -e $out ]] || fail "$row: left $(ls -A "$out" | tr '\n' ' ') under --out"
}

# good ROW NOTE M1 M2 LANDMARKS [OPTIONS...]: `map` exits 0, writes every output,
# the output meshes hold only finite numbers, and stderr holds NOTE (if not empty).
good() {
  local row=$1 note=$2 m1=$3 m2=$4 lm=$5
  shift 5
  local out="$tmp/out-$row"
  local rc=0
  timeout "$limit" "$lsmap" map "$m1" "$m2" -l "$lm" -o "$out" --threads "${map_threads:-2}" --progress none \
    "$@" >"$tmp/$row.stdout" 2>"$tmp/$row.stderr" || rc=$?
  [[ $rc -eq 0 ]] || { fail "$row: exit $rc, expected 0; stderr: $(tail -n 3 "$tmp/$row.stderr")"; return; }
  local f
  for f in m1_as_m2.obj m2_as_m1.obj correspondences.csv correspondences.json report.json; do
    [[ -s $out/$f ]] || fail "$row: $f missing"
  done
  if grep -qiE '(^|[ :])-?(nan|inf)' "$out/m1_as_m2.obj" "$out/m2_as_m1.obj" "$out/report.json"; then
    fail "$row: non-finite numbers in the outputs"
  fi
  [[ -z $note ]] || grep -qF -- "$note" "$tmp/$row.stderr" ||
    fail "$row: stderr lacks the note '$note': $(tail -n 3 "$tmp/$row.stderr")"
}

# expect_run ROW CODE PATTERN COMMAND...: any lsmap subcommand exits CODE with PATTERN on stderr.
expect_run() {
  local row=$1 code=$2 pattern=$3 rc=0
  shift 3
  timeout "$limit" "$lsmap" "$@" >"$tmp/$row.stdout" 2>"$tmp/$row.stderr" || rc=$?
  [[ $rc -eq $code ]] || fail "$row: exit $rc, expected $code; stderr: $(tail -n 3 "$tmp/$row.stderr")"
  grep -qF -- "$pattern" "$tmp/$row.stderr" ||
    fail "$row: stderr lacks '$pattern': $(tail -n 3 "$tmp/$row.stderr")"
}

# check_json ROW FILE 'key": value'...: `check --json FILE` exits 0 and reports each pattern.
check_json() {
  local row=$1 file=$2
  shift 2
  local out rc=0
  out=$(timeout "$limit" "$lsmap" check --json "$file" 2>&1) || rc=$?
  [[ $rc -eq 0 ]] || { fail "$row: check exited $rc: $out"; return; }
  local p
  for p in "$@"; do
    grep -qF -- "\"$p" <<<"$out" || fail "$row: check --json lacks \"$p"
  done
}

# torus R r NU NV [SCALE]: a closed torus grid as OFF (vertex j*NU+i); TORUS_BUMP=b
# modulates the tube radius by up to ±2b (irregular, deterministic).
torus() {
  awk -v R="$1" -v r0="$2" -v nu="$3" -v nv="$4" -v s="${5:-1}" -v bump="${TORUS_BUMP:-0}" 'BEGIN {
    pi = atan2(0, -1); print "OFF"; print nu * nv, 2 * nu * nv, 0
    for (j = 0; j < nv; j++) for (i = 0; i < nu; i++) {
      u = 2 * pi * i / nu; v = 2 * pi * j / nv
      r = r0 * (1 + bump * (sin(3 * u + 1) * cos(2 * v + 0.5) + sin(5 * u + 2 * v)))
      printf "%.17g %.17g %.17g\n", s * (R + r * cos(v)) * cos(u), s * (R + r * cos(v)) * sin(u), s * r * sin(v)
    }
    for (j = 0; j < nv; j++) for (i = 0; i < nu; i++) {
      a = j * nu + i; b = j * nu + (i + 1) % nu; c = ((j + 1) % nv) * nu + (i + 1) % nu; d = ((j + 1) % nv) * nu + i
      print 3, a, b, c; print 3, a, c, d
    } }'
}
# two_copies OFF: the mesh and a copy shifted by 5 in x, as one OFF (two components).
two_copies() {
  awk 'FNR == 2 { nv = $1; nf = $2; next } FNR == 1 { next }
       FNR <= nv + 2 { v[++n] = $0; next } { f[++m] = $0 }
       END { print "OFF"; print 2 * nv, 2 * nf, 0
             for (i = 1; i <= nv; i++) print v[i]
             for (i = 1; i <= nv; i++) { split(v[i], p, " "); print p[1] + 5, p[2], p[3] }
             for (i = 1; i <= nf; i++) print f[i]
             for (i = 1; i <= nf; i++) { split(f[i], q, " "); print 3, q[2] + nv, q[3] + nv, q[4] + nv } }' "$1"
}

# The good pair: two tori of 160 vertices (16 x 10 grid), 8 landmarks.
torus 1 0.5 16 10 >a.off
torus 1 0.2 16 10 >b.off
printf '0,0\n4,4\n8,8\n12,12\n80,80\n84,84\n88,88\n92,92\n' >lm.csv
good baseline "" a.off b.off lm.csv

# PLY (ascii, binary) and STL (ascii, binary) copies of a.off.
python3 - <<'EOF' || fail "python3 could not write the PLY/STL inputs"
import struct
lines = open('a.off').read().split('\n')
nv, nf, _ = map(int, lines[1].split())
V = [tuple(map(float, l.split())) for l in lines[2:2 + nv]]
F = [tuple(map(int, l.split()[1:])) for l in lines[2 + nv:2 + nv + nf]]
def header(fmt):
    return ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\n"
            "end_header\n" % (fmt, nv, nf)).encode()
open('a_ascii.ply', 'wb').write(header('ascii') + ''.join('%r %r %r\n' % v for v in V).encode()
                                + ''.join('3 %d %d %d\n' % f for f in F).encode())
open('a_bin.ply', 'wb').write(header('binary_little_endian')
                              + b''.join(struct.pack('<fff', *v) for v in V)
                              + b''.join(struct.pack('<Biii', 3, *f) for f in F))
tri = lambda f: struct.pack('<3f', 0, 0, 0) + b''.join(struct.pack('<3f', *V[i]) for i in f) + b'\0\0'
stl = b'lsmap robustness'.ljust(80, b' ') + struct.pack('<I', nf) + b''.join(tri(f) for f in F)
open('a_bin.stl', 'wb').write(stl)
d = bytearray(stl); d[84 + 12:84 + 16] = struct.pack('<f', float('inf'))
open('inf_bin.stl', 'wb').write(d)
open('a_ascii.stl', 'w').write('solid t\n' + ''.join(
    ' facet normal 0 0 0\n  outer loop\n' + ''.join('   vertex %r %r %r\n' % V[i] for i in f)
    + '  endloop\n endfacet\n' for f in F) + 'endsolid t\n')
EOF
good formats_ply_stl "" a_bin.ply a_ascii.stl lm.csv

# --- missing / unreadable file
bad missing_mesh 3 "missing.off: cannot open file" missing.off b.off lm.csv
bad missing_landmarks 3 "missing.csv" a.off b.off missing.csv
mkdir dir.off
bad directory_mesh 3 "dir.off: is a directory" dir.off b.off lm.csv
if [[ $(id -u) -ne 0 ]]; then
  cp a.off noread.off && chmod 000 noread.off
  bad unreadable_mesh 3 "noread.off: cannot open file" noread.off b.off lm.csv
fi

# --- empty
for ext in obj off ply stl; do
  : >"empty.$ext"
  bad "empty_$ext" 3 "empty.$ext: file is empty" "empty.$ext" b.off lm.csv
done
: >empty.csv
bad empty_landmarks 3 "empty.csv: no landmarks" a.off b.off empty.csv

# --- truncated (ascii OFF, ascii and binary PLY and STL)
head -c 300 a.off >trunc.off
bad truncated_off 3 "trunc.off: line 11: vertex 8" trunc.off b.off lm.csv
head -c 2000 a_ascii.ply >trunc_ascii.ply
bad truncated_ascii_ply 3 "trunc_ascii.ply: line 47: vertex 37: unexpected end of file" trunc_ascii.ply b.off lm.csv
head -c 1500 a_bin.ply >trunc_bin.ply
bad truncated_binary_ply 3 "trunc_bin.ply: vertex 110: unexpected end of file" trunc_bin.ply b.off lm.csv
head -c 3000 a_ascii.stl >trunc_ascii.stl
bad truncated_ascii_stl 3 "trunc_ascii.stl: line 96: facet 13" trunc_ascii.stl b.off lm.csv
head -c 5000 a_bin.stl >trunc_bin.stl
bad truncated_binary_stl 3 "trunc_bin.stl: triangle 98: unexpected end of file" trunc_bin.stl b.off lm.csv

# --- wrong magic / header
sed '1s/OFF/OOF/' a.off >magic.off
bad magic_off 3 "magic.off: line 1: 'OOF' is not an OFF header" magic.off b.off lm.csv
sed '1s/ply/plx/' a_ascii.ply >magic.ply
bad magic_ply 3 "magic.ply: line 1: not a PLY file" magic.ply b.off lm.csv
sed '1s/solid/solix/' a_ascii.stl >magic.stl
bad magic_stl 3 "magic.stl: triangle" magic.stl b.off lm.csv
printf 'hello world\nfoo bar\n' >magic.obj
bad magic_obj 3 "magic.obj: no vertices" magic.obj b.off lm.csv
sed 's/^format ascii 1.0/format binary_middle_endian 1.0/' a_ascii.ply >format.ply
bad header_ply_format 3 "format.ply: line 2: unknown format" format.ply b.off lm.csv
sed 's/^property float y/property flaot y/' a_ascii.ply >type.ply
bad header_ply_type 3 "type.ply: line 5: expected 'property <type> <name>'" type.ply b.off lm.csv
grep -v end_header a_ascii.ply >noend.ply
bad header_ply_no_end 3 "noend.ply: line 9: unknown header keyword" noend.ply b.off lm.csv

# --- NaN / inf coordinates
sed '5s/.*/nan 0 0/' a.off >nan.off
bad nan_off 3 "nan.off: line 5: vertex 2" nan.off b.off lm.csv
sed '11s/^[^ ]*/inf/' a_ascii.ply >inf.ply
bad inf_ply 3 "inf.ply: line 11: vertex 1" inf.ply b.off lm.csv
bad inf_binary_stl 3 "inf_bin.stl: triangle 0" inf_bin.stl b.off lm.csv
{ echo "v 0 0 0"; echo "v 1 nan 0"; echo "v 0 1 0"; echo "f 1 2 3"; } >nan.obj
bad nan_obj 3 "nan.obj: line 2" nan.obj b.off lm.csv

# --- face index out of range or negative
sed '170s/.*/3 0 1 160/' a.off >oor.off
bad face_out_of_range 3 "oor.off: line 170: face 7: vertex index 160 out of range" oor.off b.off lm.csv
sed '170s/.*/3 0 1 -1/' a.off >neg.off
bad face_negative 3 "neg.off: line 170: face 7: vertex index -1 out of range" neg.off b.off lm.csv
{ echo "v 0 0 0"; echo "v 1 0 0"; echo "v 0 1 0"; echo "f 1 2 4"; } >oor.obj
bad face_out_of_range_obj 3 "oor.obj: line 4" oor.obj b.off lm.csv
{ echo "v 0 0 0"; echo "v 1 0 0"; echo "v 0 1 0"; echo "f 0 1 2"; } >zero.obj
bad face_zero_obj 3 "zero.obj: line 4" zero.obj b.off lm.csv

# --- faces with < 3 vertices (rejected) or more (fan-triangulated)
sed '170s/.*/2 0 1/' a.off >two.off
bad face_two_vertices 3 "two.off: line 170: face 7: has 2 vertices" two.off b.off lm.csv
# Quads: each pair of triangles (a b c), (a c d) of the grid becomes (a b c d).
awk 'NR == 2 { print $1, $2 / 2, 0; nv = $1; next } NR <= nv + 2 { print; next }
     (NR - nv - 3) % 2 == 0 { q = $2 " " $3 " " $4; next } { print 4, q, $4 }' a.off >quad.off
check_json quads quad.off 'fan_triangulated": 160'
good quads "" quad.off b.off lm.csv

# --- degenerate and duplicate faces (accepted, reported by check)
awk 'NR == 2 { print $1, $2 + 1, 0; next } { print } END { print 3, 0, 0, 1 }' a.off >degen.off
check_json degenerate_faces degen.off 'degenerate_faces": 1'
good degenerate_faces "" degen.off b.off lm.csv
awk 'NR == 2 { print $1, $2 + 1, 0; next } { print } END { print 3, 0, 1, 17 }' a.off >dupface.off
check_json duplicate_faces dupface.off 'duplicate_faces": 1'
good duplicate_faces "" dupface.off b.off lm.csv

# --- duplicate vertices: vertex 160 repeats vertex 0's position and takes over
# its first face (a seam); an unreferenced exact copy of vertex 1 is vertex 161.
awk 'NR == 2 { print $1 + 2, $2, 0; nv = $1; next } NR == 3 { v0 = $0 } NR == 4 { v1 = $0 }
     NR == nv + 2 { print; print v0; print v1; next }
     NR == nv + 3 { print 3, 160, $3, $4; next } { print }' a.off >dupvert.off
good duplicate_vertices "vertices are on no face" dupvert.off b.off lm.csv

# --- non-manifold edge (a third face on edge 0-1) and vertex (two tori sharing vertex 0)
awk 'NR == 2 { print $1 + 1, $2 + 1, 0; nv = $1; next } NR == nv + 2 { print; print "1.5 0 1"; next }
     { print } END { print 3, 0, 1, nv }' a.off >nm_edge.off
check_json non_manifold_edge nm_edge.off 'non_manifold_edges": 1'
good non_manifold_edge "" nm_edge.off b.off lm.csv
two_copies a.off | awk 'NR == 2 { nv = $1 / 2 } NR > 2 && NR <= 2 * nv + 2 { print; next }
  NR > 2 { for (k = 2; k <= 4; k++) if ($k == nv + 8) $k = 0 } { print }' >nm_vertex.off
check_json non_manifold_vertex nm_vertex.off 'non_manifold_vertices": 1'
printf '0,0\n4,4\n80,80\n84,84\n164,164\n244,244\n166,166\n' >lm_two.csv
two_copies b.off >b2.off
good non_manifold_vertex "" nm_vertex.off b2.off lm_two.csv

# --- inconsistent orientation (one face flipped)
awk 'NR == 170 { print 3, $2, $4, $3; next } { print }' a.off >flip.off
check_json inconsistent_orientation flip.off 'inconsistent_orientation_edges": 3'
good inconsistent_orientation "" flip.off b.off lm.csv

# --- isolated vertices (pinned, with a note)
awk 'NR == 2 { print $1 + 1, $2, 0; nv = $1; next } NR == nv + 2 { print; print "5 5 5"; next } { print }' \
  a.off >isolated.off
check_json isolated_vertex isolated.off 'unreferenced_vertices": 1'
good isolated_vertex "1 vertices are on no face" isolated.off b.off lm.csv

# --- several components with and without landmarks
two_copies a.off >a2.off
bad component_without_landmark 3 "lm.csv: M1 (a2.off): component 1" a2.off b2.off lm.csv
good component_without_landmark_pin "has no landmark; it will be pinned" a2.off b2.off lm.csv \
  --component-policy pin
awk '{ print } END { n = split("0 4 8 12 80 84 88 92", k, " "); for (i = 1; i <= n; i++) print k[i] + 160 "," k[i] + 160 }' \
  lm.csv >lm2.csv
good components_with_landmarks "" a2.off b2.off lm2.csv

# --- guard rails against silently wrong results (issue 14 item 2)
# Fewer than 3 landmarks, or collinear ones, on a component: exit 3 with the reason.
printf '0,0\n4,4\n' >lm_2.csv
bad two_landmarks 3 "lm_2.csv: M1 (a.off) holds only 2 landmarks (line 1 and line 2)" a.off b.off lm_2.csv
printf '0,0\n1,1\n2,2\n3,3\n4,4\n5,5\n6,6\n7,7\n' >lm_1row.csv  # one ring of a.off: a circle, fine
good one_ring_of_landmarks "" a.off b.off lm_1row.csv
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n1 1 0\n3 0 1 3\n3 1 2 3\n' >line3.off
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >tri.off
printf '0,0\n1,1\n2,2\n' >lm_line.csv
bad collinear_landmarks 3 "lm_line.csv: M1 (line3.off): its 3 landmarks (line 1, line 2 and line 3) lie on one line" \
  line3.off tri.off lm_line.csv
# A 1-based file read as 0-based (no index 0, one equal to the vertex count 160), and the opposite.
awk -F, '{ print $1 + 1 "," $2 + 1 }' lm.csv >lm_1based.csv
printf '160,160\n' >>lm_1based.csv
bad one_based_file 3 "the file looks 1-based: pass --index-base 1" a.off b.off lm_1based.csv
good one_based_file_with_flag "" a.off b.off lm_1based.csv --index-base 1
bad zero_based_file_as_one_based 3 "the file looks 0-based: drop --index-base 1" a.off b.off lm.csv \
  --index-base 1
# Landmarks whose M2 side is shuffled: a warning asks about swapped meshes or columns, also in
# report.json; a flipped-faces warning comes exactly when a side's flipped share is over 5 %
# (since the on-sheet pass the registered maps of these tori sit at 5.0 % and 0-4.4 %).
paste -d, <(cut -d, -f1 lm.csv) <(cut -d, -f2 lm.csv | awk '{ a[NR] = $0 } END { for (i = 1; i <= NR; i++) print a[(i * 3) % NR + 1] }') >lm_shuffled.csv
good shuffled_landmarks "are M1 and M2, or the file's two columns, swapped?" a.off b.off lm_shuffled.csv
python3 -c "
import json, sys; r = json.load(open('out-shuffled_landmarks/report.json')); w = r['warnings']
assert any('swapped?' in x for x in w), w
folded = any(r['metrics'][d]['flipped_share'] > 0.05 for d in ('m1_as_m2', 'm2_as_m1'))
assert folded == any('flipped faces' in x for x in w), (folded, w)
" || fail "shuffled_landmarks: report.json warnings lack the swap warning, or flip warning and flips disagree"
# data/e2 (the tori of the thesis' E2, 16 landmarks) maps with no warning. (The tiny
# 160-vertex tori above fold: 44 % flipped faces, which is warned about.)
good good_landmarks_no_warning "" "$repo/data/e2/m1.off" "$repo/data/e2/m2.off" "$repo/data/e2/landmarks.csv"
grep -q "warning" good_landmarks_no_warning.stderr && fail "good landmarks gave a warning: $(cat good_landmarks_no_warning.stderr)"
python3 -c "
import json; assert json.load(open('out-good_landmarks_no_warning/report.json'))['warnings'] == []
" || fail "good_landmarks_no_warning: report.json warnings not empty"
# M1' collapsed: M2 is the thin torus plus a pinned triangle 1000 units away, so
# M1' (the torus part only) has 0.3 % of M2's bounding-box diagonal.
awk 'NR == 2 { print $1 + 3, $2 + 1, 0; nv = $1; next } NR == nv + 2 { print; print "1000 0 0"; print "1001 0 0"; print "1000 1 0"; next }
     { print } END { print 3, nv, nv + 1, nv + 2 }' b.off >b_far.off
good collapsed "M1' collapsed: its bounding-box diagonal is" a.off b_far.off lm.csv --component-policy pin

# --- landmark index out of range
printf '0,0\n4,4\n8,170\n' >lm_oor.csv
bad landmark_out_of_range 3 "lm_oor.csv: line 3: dst vertex 170 is out of range for M2 (b.off)" a.off b.off lm_oor.csv
printf '0,0\n-4,4\n' >lm_neg.csv
bad landmark_negative 3 "lm_neg.csv: line 2" a.off b.off lm_neg.csv
printf '{"format": "landmark-pairs", "version": 1, "pairs": [{"src": {"vertex": 0}, "dst": {"face": 320, "w": [1, 0, 0]}}]}\n' \
  >lm_face.json
bad landmark_face_out_of_range 3 "lm_face.json: pair 0" a.off b.off lm_face.json

# --- duplicate and conflicting landmarks
printf '0,0\n4,4\n8,8\n0,0\n12,12\n' >lm_dup.csv
good duplicate_landmarks "lm_dup.csv: line 4 repeats line 1 and was dropped" a.off b.off lm_dup.csv
printf '0,0\n4,4\n8,8\n0,5\n12,12\n' >lm_conflict.csv
bad conflicting_landmarks 3 "lm_conflict.csv: M1 (a.off) vertex 0 is constrained twice" a.off b.off lm_conflict.csv

# --- no landmarks
printf '# none\n' >lm_none.csv
bad no_landmarks 3 "lm_none.csv: no landmarks" a.off b.off lm_none.csv
printf '{"format": "landmark-pairs", "version": 1, "pairs": []}\n' >lm_none.json
bad no_landmarks_json 3 "lm_none.json: no landmarks" a.off b.off lm_none.json

# --- a landmark file for another mesh (E1's cow/horse markers on the tori)
bad landmarks_for_another_mesh 3 "cow_horse_landmarks.csv: line 2: src vertex 2725 is out of range for M1 (a.off)" \
  a.off b.off "$repo/data/e1/cow_horse_landmarks.csv"

# --- meshes of 1 to 3 vertices
printf 'OFF\n1 0 0\n0 0 0\n' >v1.off
printf 'OFF\n2 0 0\n0 0 0\n1 0 0\n' >v2.off
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >v3.off
printf '0,0\n' >l1.csv
printf '0,0\n1,1\n' >l2.csv
printf '0,0\n1,1\n2,2\n' >l3.csv
bad one_vertex 3 "v1.off" v1.off v1.off l1.csv
bad two_vertices 3 "v2.off" v2.off v2.off l2.csv
bad one_vertex_to_torus 3 "v1.off" v1.off a.off l1.csv
good three_vertices "" v3.off v3.off l3.csv
good triangle_to_torus "" v3.off a.off l3.csv
bad triangle_to_torus_one_landmark 3 "l1.csv: M1 (v3.off) holds only 1 landmark (line 1)" \
  v3.off a.off l1.csv

# --- very different scales (1e-6 and 1e6 units): succeed, errors stay small
# (they are fractions of the target's bounding-box diagonal) and do not depend
# on the units: each run's error mean and max (both directions) and constraint
# count agree with the run at scale 1 within 1e-6 relative. Also for an
# area-normalized operator (DEC), whose weights carry 1/length².
# Bumpy tori: on a perfectly symmetric grid many candidate pairs tie exactly,
# and the last-bit round-off of a scaled run then decides between them.
TORUS_BUMP=0.03 torus 1 0.5 16 10 >a_bump.off
TORUS_BUMP=0.03 torus 1 0.2 16 10 >b_bump.off
TORUS_BUMP=0.03 torus 1 0.5 16 10 1e-6 >tiny.off
TORUS_BUMP=0.03 torus 1 0.2 16 10 1e6 >huge.off
TORUS_BUMP=0.03 torus 1 0.5 16 10 1e6 >a_huge.off
TORUS_BUMP=0.03 torus 1 0.2 16 10 1e-6 >b_tiny.off
# One thread: with two, parallel sums differ in the last bits from run to run
# and enrichment can turn that into a different pair (docs/architecture.md),
# which would hide or fake a unit dependence.
map_threads=1
good scale_1 "" a_bump.off b_bump.off lm.csv
good scale_1e-6 "" tiny.off b_bump.off lm.csv
good scale_1e6 "" a_bump.off huge.off lm.csv
good scale_1e-6_to_1e6 "" tiny.off huge.off lm.csv
good scale_both_1e-6 "" tiny.off b_tiny.off lm.csv
good scale_both_1e6 "" a_huge.off huge.off lm.csv
good dec_1 "" a_bump.off b_bump.off lm.csv --laplacian dec
good dec_both_1e-6 "" tiny.off b_tiny.off lm.csv --laplacian dec
good dec_both_1e6 "" a_huge.off huge.off lm.csv --laplacian dec
map_threads=2
check_scale() { # check_scale BASELINE_ROW ROW...
  python3 - "$tmp" "$@" <<'EOF' || fail "scale rows against $1 (see above)"
import json, math, os, sys
tmp, base, rows = sys.argv[1], sys.argv[2], sys.argv[3:]
def load(row):
    path = os.path.join(tmp, "out-" + row, "report.json")
    return json.load(open(path)) if os.path.exists(path) else None
b = load(base)
ok = b is not None
for row in rows:
    r = load(row)
    if r is None or b is None:
        ok = False
        continue
    if r["constraints"]["total"] != b["constraints"]["total"]:
        print(row, "constraints", r["constraints"]["total"], "at scale 1:",
              b["constraints"]["total"], file=sys.stderr)
        ok = False
    for side in ("m1_as_m2", "m2_as_m1"):
        for key in ("error_mean", "error_max"):
            e, e1 = r["metrics"][side][key], b["metrics"][side][key]
            small = e < 0.05 if key == "error_mean" else e < 0.5
            if not (math.isfinite(e) and small and abs(e - e1) <= 1e-6 * e1 + 1e-12):
                print(row, side, key, e, "at scale 1:", e1, file=sys.stderr)
                ok = False
sys.exit(0 if ok else 1)
EOF
}
check_scale scale_1 scale_1e-6 scale_1e6 scale_1e-6_to_1e6 scale_both_1e-6 scale_both_1e6
check_scale dec_1 dec_both_1e-6 dec_both_1e6

# --- extreme scales (issue 15): the pipeline and lsmesh compute in unit frames
# (a power-of-two scale to a diagonal in [0.5, 1)), so 1e150, 1e-200 and 1e307
# units map as scale 1 times the scale (relative 1e-9), with the same
# correspondences; an extent beyond double (1e308) is refused naming the file.
for s in 1e150 1e-200 1e307 1e308; do
  TORUS_BUMP=0.03 torus 1 0.5 16 10 "$s" >"a_$s.off"
  TORUS_BUMP=0.03 torus 1 0.2 16 10 "$s" >"b_$s.off"
done
map_threads=1
good scale_both_1e150 "" a_1e150.off b_1e150.off lm.csv
good scale_both_1e-200 "" a_1e-200.off b_1e-200.off lm.csv
good scale_both_1e307 "" a_1e307.off b_1e307.off lm.csv
good scale_1e-200_to_1e150 "" a_1e-200.off b_1e150.off lm.csv
map_threads=2
check_scale scale_1 scale_both_1e150 scale_both_1e-200 scale_both_1e307 scale_1e-200_to_1e150
bad scale_1e308 3 "b_1e308.off: the bounding-box diagonal exceeds the largest double" \
  a_bump.off b_1e308.off lm.csv
# An α whose square leaves the double range: exit 2 (was exit 4, "matrix entry
# (0, 0) is inf" with a hint about unconstrained components).
bad alpha_out_of_range 2 "alpha 1e+155 is out of range; expected a positive number from 1e-150 to 1e150" \
  a_bump.off b_bump.off lm.csv --alpha 1e155
# A face with collinear corners under a geometric Laplacian: a clear message
# naming the file and the face (was "vertex 160: its connected component (1
# vertices) has no constraint"). sliver.off: a.off plus the midpoint of edge
# 0-1 on a face (0, 160, 1) only; line.off: every vertex on one line.
python3 - <<'EOF' || fail "python3 could not write sliver.off"
l = open("a.off").read().split("\n")
nv, nf = map(int, l[1].split()[:2])
v = l[2:2 + nv]
p0, p1 = (list(map(float, v[i].split())) for i in (0, 1))
mid = " ".join("%.17g" % ((a + b) / 2) for a, b in zip(p0, p1))
open("sliver.off", "w").write("\n".join(["OFF", "%d %d 0" % (nv + 1, nf + 1)] + v + [mid] +
                                        l[2 + nv:2 + nv + nf] + ["3 0 %d 1" % nv]) + "\n")
EOF
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 2 3\n' >line.off
bad collinear_face_cotangent 3 \
  "sliver.off: face 320: its corners (vertices 0, 160, 1) are collinear or coincide, so the cotangent Laplacian gives it no weight, and vertex 160 is left connected to no constraint" \
  sliver.off b.off lm.csv --laplacian cotangent
good collinear_face_combinatorial "" sliver.off b.off lm.csv
expect_run collinear_mesh_cotangent_lsmesh 3 "line.off: face 0: its corners (vertices 0, 1, 2) are collinear or coincide" \
  lsmesh line.off -c 2 --laplacian cotangent -o out-line/x.obj --progress none
[[ ! -e out-line ]] || fail "collinear_mesh_cotangent_lsmesh: left out-line"
# A coordinate beyond the double range (1e400, 320 digits): says so, naming
# file, line and element (was "is not a number").
{ head -n 2 a.off; echo "1e400 0 0"; tail -n +4 a.off; } >range.off
bad coordinate_beyond_double 3 "range.off: line 3: vertex 0: '1e400' is beyond the range of double (largest magnitude about 1.8e308)" \
  range.off b.off lm.csv
{ head -n 2 a.off; echo "0 $(printf '9%.0s' {1..320}) 0"; tail -n +4 a.off; } >digits.off
bad coordinate_320_digits 3 "digits.off: line 3: vertex 0: '9999999999999999999999999999999999999999...' (320 characters) is beyond the range of double" \
  digits.off b.off lm.csv
expect_lsmesh() { # expect_lsmesh ROW MESH: lsmesh exits 0
  local rc=0
  timeout "$limit" "$lsmap" lsmesh "$2" -c 40 -o "out-$1/x.obj" --progress none >"$1.stdout" 2>"$1.stderr" || rc=$?
  [[ $rc -eq 0 ]] || fail "$1: lsmesh exit $rc: $(tail -n 2 "$1.stderr")"
}
expect_lsmesh lsmesh_scale_1 a_bump.off
expect_lsmesh lsmesh_scale_1e-200 a_1e-200.off
expect_lsmesh lsmesh_scale_1e307 a_1e307.off
python3 - "$tmp" <<'EOF' || fail "extreme scales: the maps differ from scale 1 times the scale (see above)"
import os, sys
tmp = sys.argv[1]
def obj(path):
    return [list(map(float, l.split()[1:4])) for l in open(path) if l.startswith("v ")]
def compare(base, row, files):
    ok = True
    for f, scale in files:
        a = obj(os.path.join(tmp, "out-" + base, f))
        b = obj(os.path.join(tmp, "out-" + row, f))
        size = max(abs(x) for r in a for x in r)
        worst = max(abs(y / scale - x) for ra, rb in zip(a, b) for x, y in zip(ra, rb))
        if len(a) != len(b) or not worst <= 1e-9 * size:
            print(row, f, "differs from", base, "times", scale, "by", worst / size, file=sys.stderr)
            ok = False
    return ok
ok = True
for row, s1, s2 in [("scale_both_1e150", 1e150, 1e150), ("scale_both_1e-200", 1e-200, 1e-200),
                    ("scale_both_1e307", 1e307, 1e307), ("scale_1e-200_to_1e150", 1e-200, 1e150)]:
    ok &= compare("scale_1", row, [("m1_as_m2.obj", s2), ("m2_as_m1.obj", s1)])
    corr = [open(os.path.join(tmp, "out-" + r, "correspondences.csv")).read() for r in ("scale_1", row)]
    if corr[0] != corr[1]:
        print(row, "correspondences differ from scale_1", file=sys.stderr)
        ok = False
for row, s in [("lsmesh_scale_1e-200", 1e-200), ("lsmesh_scale_1e307", 1e307)]:
    ok &= compare("lsmesh_scale_1", row, [("x.obj", s)])
sys.exit(0 if ok else 1)
EOF

# --- row 32: an output that cannot be written part-way. report.json is a folder,
# m1_as_m2.obj an older result: exit 3 naming report.json, and the folder is as
# it was (no new output, the old file untouched, no staging folder left).
mkdir -p out-partial/report.json
echo "an older result" >out-partial/m1_as_m2.obj
rc=0
timeout "$limit" "$lsmap" map a.off b.off -l lm.csv -o out-partial --threads 2 --progress none \
  >partial.stdout 2>partial.stderr || rc=$?
[[ $rc -eq 3 ]] || fail "partial_output_set: exit $rc, expected 3; stderr: $(tail -n 3 partial.stderr)"
grep -qF "out-partial/report.json: is a directory; expected a file name for the output" partial.stderr ||
  fail "partial_output_set: stderr lacks the message: $(tail -n 3 partial.stderr)"
[[ $(cat out-partial/m1_as_m2.obj) == "an older result" ]] ||
  fail "partial_output_set: the existing m1_as_m2.obj was replaced"
left=$(ls -A out-partial | tr '\n' ' ')
[[ $left == "m1_as_m2.obj report.json " ]] || fail "partial_output_set: the folder holds $left"
# The same for lsmesh (mesh and report) and transfer (field and report).
mkdir -p out-lsm/r.json
rc=0
timeout "$limit" "$lsmap" lsmesh a.off -c 8 -o out-lsm/x.obj --report out-lsm/r.json --progress none \
  >lsm.stdout 2>lsm.stderr || rc=$?
[[ $rc -eq 3 ]] || fail "partial_output_set_lsmesh: exit $rc, expected 3"
grep -qF "out-lsm/r.json: is a directory" lsm.stderr || fail "partial_output_set_lsmesh: $(tail -n 2 lsm.stderr)"
[[ $(ls -A out-lsm | tr '\n' ' ') == "r.json " ]] || fail "partial_output_set_lsmesh: left $(ls -A out-lsm)"
# A successful run moves every output into place and leaves no staging folder.
timeout "$limit" "$lsmap" lsmesh a.off -c 8,16 -o out-lsm2/x.obj --report out-lsm2/r.json --progress none \
  >lsm2.stdout 2>lsm2.stderr || fail "lsmesh_outputs: exit $?: $(tail -n 2 lsm2.stderr)"
[[ $(ls -A out-lsm2 | tr '\n' ' ') == "r.json x_k16.obj x_k8.obj " ]] ||
  fail "lsmesh_outputs: the folder holds $(ls -A out-lsm2 | tr '\n' ' ')"
if [[ -d out-baseline ]]; then
  mkdir -p out-tr/r.json
  awk 'BEGIN { for (i = 0; i < 160; i++) print i / 160 }' >field.csv
  rc=0
  timeout "$limit" "$lsmap" transfer --map out-baseline --field field.csv --out out-tr/g.csv \
    --report out-tr/r.json >tr.stdout 2>tr.stderr || rc=$?
  [[ $rc -eq 3 ]] || fail "partial_output_set_transfer: exit $rc, expected 3: $(tail -n 2 tr.stderr)"
  [[ $(ls -A out-tr | tr '\n' ' ') == "r.json " ]] || fail "partial_output_set_transfer: left $(ls -A out-tr)"
fi

# --- memory cap (issue 6 item 3): a factor estimated above --memory-cap is
# refused with exit 3 and the estimate, before factorizing; nothing written.
cow=$repo/.cache/cgal-data/data/meshes/cow.off
[[ -f $cow ]] || cow=$repo/data/e2/m1.off
printf '0,0\n100,100\n500,500\n900,900\n' >lm_cow.csv
bad memory_cap 3 "the Cholesky factor needs an estimated" "$cow" "$cow" lm_cow.csv --memory-cap 1M
grep -qF "above the memory cap of 1 MiB" "$tmp/memory_cap.stderr" ||
  fail "memory_cap: stderr lacks the cap: $(tail -n 2 "$tmp/memory_cap.stderr")"
grep -qE "needs an estimated [0-9.]+ MiB \(factor nnz [0-9.e+]+\)" "$tmp/memory_cap.stderr" ||
  fail "memory_cap: stderr lacks the estimate: $(tail -n 2 "$tmp/memory_cap.stderr")"
LSMAP_MEMORY_CAP=1M bad memory_cap_env 3 "above the memory cap of 1 MiB" "$cow" "$cow" lm_cow.csv
LSMAP_MEMORY_CAP=1M good memory_cap_option_beats_env "" a.off b.off lm.csv --memory-cap 1G
bad memory_cap_invalid 2 "--memory-cap: '12X' is not a memory size" a.off b.off lm.csv --memory-cap 12X
LSMAP_MEMORY_CAP=lots bad memory_cap_env_invalid 2 "LSMAP_MEMORY_CAP: 'lots' is not a memory size" \
  a.off b.off lm.csv
good memory_cap_none "" a.off b.off lm.csv --memory-cap 0
rc=0
timeout "$limit" "$lsmap" lsmesh "$cow" -c 20 -o out-lsm-cap/x.obj --report out-lsm-cap/r.json \
  --memory-cap 1M --progress none >lsmcap.stdout 2>lsmcap.stderr || rc=$?
[[ $rc -eq 3 ]] || fail "memory_cap_lsmesh: exit $rc, expected 3"
grep -qF "the Cholesky factor needs an estimated" lsmcap.stderr || fail "memory_cap_lsmesh: $(tail -n 2 lsmcap.stderr)"
[[ ! -e out-lsm-cap ]] || fail "memory_cap_lsmesh: left out-lsm-cap"
# The basis transfer's dense blocks: the tori's factors (under 100 KiB) fit
# under 200K, the 88 x 88 Gram matrix with 160 x 64 solve blocks (466 KiB) does not.
if [[ -d out-baseline ]]; then
  rc=0
  timeout "$limit" "$lsmap" transfer --map out-baseline --field field.csv --method basis \
    --out out-trcap/g.csv --memory-cap 200K >trcap.stdout 2>trcap.stderr || rc=$?
  [[ $rc -eq 3 ]] || fail "memory_cap_basis_transfer: exit $rc, expected 3: $(tail -n 2 trcap.stderr)"
  grep -qF "basis transfer: the dense Gram matrix" trcap.stderr ||
    fail "memory_cap_basis_transfer: $(tail -n 2 trcap.stderr)"
  grep -qF "above the memory cap of 200 KiB" trcap.stderr ||
    fail "memory_cap_basis_transfer: $(tail -n 2 trcap.stderr)"
  timeout "$limit" "$lsmap" transfer --map out-baseline --field field.csv --method basis \
    --out g_basis.csv --memory-cap 10M >trok.stdout 2>trok.stderr ||
    fail "basis_transfer_under_cap: exit $?: $(tail -n 2 trok.stderr)"
fi

# --- issue 15 (hostile input), one block per class; rows 35 and up of docs/robustness.md.
# Row 35: deeply nested JSON (100k levels crashed map with SIGSEGV).
{ printf '{"format": "landmark-pairs", "version": 1, "pairs": '; head -c 100000 /dev/zero | tr '\0' '['; } >lm_deep.json
bad deep_json 3 "lm_deep.json: arrays and objects nested deeper than 64 levels" a.off b.off lm_deep.json

# Row 37: inputs that would hang (a FIFO blocks open(), /dev/zero never ends) or
# loop: refused before they are opened, exit 3 naming the file; caps on counts.
mkfifo fifo.off lm_fifo.csv
bad fifo_mesh 3 "fifo.off: is a FIFO (named pipe), not a regular file; expected a mesh file" fifo.off b.off lm.csv
bad fifo_landmarks 3 "lm_fifo.csv: is a FIFO (named pipe), not a regular file; expected a landmark file" \
  a.off b.off lm_fifo.csv
ln -s /dev/zero zero.csv
ln -s /dev/zero zero.off
bad dev_zero_landmarks 3 "zero.csv: is a character device, not a regular file" a.off b.off zero.csv
bad dev_zero_mesh 3 "zero.off: is a character device, not a regular file" zero.off b.off lm.csv
truncate -s 65M lm_big.csv
bad landmarks_too_large 3 "lm_big.csv: the file has 65 MiB; expected a landmark file of at most 64 MiB" \
  a.off b.off lm_big.csv
bad iterations_cap 2 "--iterations" a.off b.off lm.csv --iterations 1000000
good iterations_converge "" a.off b.off lm.csv --iterations 1000
python3 - "$tmp/out-iterations_converge/report.json" <<'EOF' || fail "iterations_converge: the run did not stop at convergence"
import json, sys
r = json.load(open(sys.argv[1]))
its = r["iterations"]
assert 0 < len(its) < 1000 and its[-1]["added"] == 0, [i["added"] for i in its]
assert all(i["added"] > 0 for i in its[:-1])
EOF
for args in "--frames 1000000000" "--frames 99999999999999999999" "--frames 4294967298"; do
  rc=0
  # shellcheck disable=SC2086
  timeout "$limit" "$lsmap" morph a.off a.off $args -o out-morph >morph.stdout 2>morph.stderr || rc=$?
  [[ $rc -eq 2 ]] || fail "morph $args: exit $rc, expected 2: $(tail -n 2 morph.stderr)"
  [[ ! -e out-morph ]] || fail "morph $args: left out-morph"
done

# Row 38: SIGINT/SIGTERM during a run leave no staging folder, no temporary file
# and no half set of outputs, and exit 130/143; a killed run's leftovers (kill -9)
# are removed by the next run into the folder, a live run's are left alone.
sig_runs=0
for delay in 0.05 0.15 0.3 0.5 0.8 1.2; do
  for sig in INT TERM; do
    out="$tmp/out-signal"
    rm -rf "$out"
    "$lsmap" map "$cow" "$cow" -l lm_cow.csv -o "$out" --threads 2 --progress none --iterations 2 \
      >sig.stdout 2>sig.stderr &
    pid=$!
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    rc=0
    wait "$pid" || rc=$?
    want=143
    [[ $sig == INT ]] && want=130
    if [[ $rc -ne 0 && $rc -ne $want ]]; then fail "signal_$sig: exit $rc, expected 0 or $want"; fi
    [[ $rc -eq $want ]] && sig_runs=$((sig_runs + 1))
    if [[ -d $out ]]; then
      left=$(find "$out" \( -name '.lsmap-staging-*' -o -name '*.tmp-*' \) | head -3)
      [[ -z $left ]] || fail "signal_$sig after ${delay}s: left $left"
      n=$(find "$out" -type f | wc -l)
      # m1_as_m2, m2_as_m1, correspondences.csv/.json, m1_to_m2.csv, m2_to_m1.csv, report.json
      [[ $n -eq 0 || $n -eq 7 ]] || fail "signal_$sig after ${delay}s: $n of 7 outputs"
    fi
    [[ $rc -ne $want || ! -d $out ]] || [[ -n $(ls -A "$out") ]] || fail "signal_$sig: left an empty --out"
  done
done
((sig_runs > 0)) || fail "signals: no run was interrupted (all finished before the signal)"
stale=out-stale_staging
dead=$(sh -c 'echo $$')
mkdir -p "$stale/.lsmap-staging-$dead-abcdef" "$stale/.lsmap-staging-$$-live"
echo partial >"$stale/.lsmap-staging-$dead-abcdef/m1_as_m2.obj"
echo partial >"$stale/report.json.tmp-$dead-1-0"
good stale_staging "" a.off b.off lm.csv
left=$(ls -A "$stale" | grep -E 'staging|tmp-' | tr '\n' ' ')
[[ $left == ".lsmap-staging-$$-live " ]] || fail "stale_staging: left '$left'"


# Row 39: count arguments that overflow: exit 2 with a readable bound, no wrap-around.
expect_run count_overflow 2 "--constraints: 99999999999999999999 is too large; expected a count of at most 2147483647" \
  lsmesh a.off -c 99999999999999999999 -o out-count/x.obj
expect_run count_wrap 2 "--constraints: 4294967297 is too large" lsmesh a.off -c 4294967297 -o out-count/x.obj
[[ ! -e out-count ]] || fail "count_overflow: left out-count"
bad iterations_overflow 2 "--iterations" a.off b.off lm.csv --iterations 99999999999999999999
bad iterations_wrap 2 "--iterations" a.off b.off lm.csv --iterations 4294967297
# A positive --memory-cap below one byte would truncate to 0 = no cap.
bad memory_cap_tiny 2 "--memory-cap: '0.1' is less than one byte" a.off b.off lm.csv --memory-cap 0.1
bad memory_cap_tiny_unit 2 "is less than one byte" a.off b.off lm.csv --memory-cap 1e-300K
bad memory_cap_huge 2 "is larger than any machine's memory" a.off b.off lm.csv --memory-cap 1e300T

# Row 40: an output path that is an input (same path, another spelling, a hard or
# symbolic link) is refused in every subcommand, and the input is unchanged.
cp a.off in_a.off
ln in_a.off in_a_hard.off
ln -s in_a.off in_a_soft.off
sum_before=$(cksum <in_a.off)
expect_run out_is_input_lsmesh 2 "in_a.off: is also an input of this run" lsmesh in_a.off -c 10 -o in_a.off
expect_run out_is_input_lsmesh_hard 2 "in_a_hard.off: is also an input" lsmesh in_a.off -c 10 -o in_a_hard.off
expect_run out_is_input_render 2 "is also an input of this run" render in_a.off -o ./in_a_soft.off
mkdir -p out-selfmap
"$lsmap" lsmesh a.off -c 40 -o out-selfmap/m1_as_m2.obj --progress none >/dev/null 2>&1 ||
  fail "out_is_input_map: lsmesh could not write its input"
rc=0
timeout "$limit" "$lsmap" map out-selfmap/m1_as_m2.obj b.off -l lm.csv -o out-selfmap --threads 2 \
  --progress none >selfmap.stdout 2>selfmap.stderr || rc=$?
[[ $rc -eq 2 ]] || fail "out_is_input_map: exit $rc: $(tail -n 2 selfmap.stderr)"
grep -qF "m1_as_m2.obj: is also an input of this run" selfmap.stderr || fail "out_is_input_map: $(tail -n 2 selfmap.stderr)"
[[ $(ls -A out-selfmap) == "m1_as_m2.obj" ]] || fail "out_is_input_map: left $(ls -A out-selfmap)"
[[ $(cksum <in_a.off) == "$sum_before" ]] || fail "out_is_input: the input changed"

# Row 41: NaN/inf in any attribute, a byte order mark, a NUL in a number, records
# beyond the declared counts.
{ echo "v 0 0 0 1 nan 0"; echo "v 1 0 0 1 1 1"; echo "v 0 1 0 1 1 1"; echo "f 1 2 3"; } >nan_colour.obj
bad nan_colour_obj 3 "nan_colour.obj: line 1: vertex colour value 'nan' is not finite" nan_colour.obj b.off lm.csv
{ printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 inf\nf 1//1 2//1 3//1\n'; } >inf_normal.obj
bad inf_normal_obj 3 "inf_normal.obj: line 4: normal value 'inf' is not finite" inf_normal.obj b.off lm.csv
{ printf '\xef\xbb\xbf'; cat a.off; } >bom.off
good bom_off "" bom.off b.off lm.csv
{ head -n 2 a.off; printf '0.5 0 1\0007\n'; tail -n +4 a.off; } >nul.off
bad nul_number_off 3 "nul.off: line 3: a NUL byte (e.g. inside a number); expected OFF text" nul.off b.off lm.csv
{ cat a.off; echo "3 0 2 1"; } >extra_face.off
bad extra_face_off 3 "extra_face.off: line 483: data after the 160 vertices and 320 faces the header declares" \
  extra_face.off b.off lm.csv
{ cat a_ascii.ply; echo "3 0 2 1"; } >extra_face.ply
bad extra_face_ply 3 "extra_face.ply: line 490: data after the last element" extra_face.ply b.off lm.csv

# Row 42: a report.json holding 1e400: render --map says so (exit 3), as transfer does.
if [[ -d out-baseline ]]; then
  cp -r out-baseline out-big
  sed -i '0,/"error_mean": [0-9.e+-]*/s//"error_mean": 1e400/' out-big/report.json
  expect_run render_report_overflow 3 "out-big/report.json: is not valid JSON" render --map out-big -o big.png
  expect_run transfer_report_overflow 3 "out-big/report.json: is not valid JSON" transfer --map out-big --field field.csv --out g_big.csv
  [[ ! -e big.png && ! -e g_big.csv ]] || fail "report_overflow: an output was written"
fi

# --- issue 14: OBJ materials survive map and transfer. A textured OBJ (vt,
# mtllib, two usemtl) in its own folder: M1' keeps vt, the usemtl at the same
# faces and an mtllib that still names the input's .mtl from the output folder;
# transfer --uv writes the source's library and first material (with a note).
mkdir -p textured
python3 - <<'EOF' || fail "python3 could not write textured/tex.obj"
l = open("a.off").read().split("\n")
nv, nf = map(int, l[1].split()[:2])
out = ["mtllib tex.mtl"] + ["v " + x for x in l[2:2 + nv]]
out += ["vt %g %g" % ((i % 16) / 16, (i // 16) / 10) for i in range(nv)]
out.append("usemtl paint one")
for k, face in enumerate(l[2 + nv:2 + nv + nf]):
    if k == nf // 2:
        out.append("usemtl paint2")
    out.append("f " + " ".join("%d/%d" % (int(i) + 1, int(i) + 1) for i in face.split()[1:]))
open("textured/tex.obj", "w").write("\n".join(out) + "\n")
open("textured/tex.mtl", "w").write("newmtl paint one\nKd 1 0 0\nnewmtl paint2\nKd 0 1 0\n")
EOF
good obj_materials_map "" textured/tex.obj b.off lm.csv
m=out-obj_materials_map/m1_as_m2.obj
[[ $(grep '^mtllib' "$m") == "mtllib ../textured/tex.mtl" ]] || fail "obj_materials_map: mtllib is '$(grep '^mtllib' "$m")'"
[[ -f out-obj_materials_map/../textured/tex.mtl ]] || fail "obj_materials_map: the mtllib does not resolve"
[[ $(grep -c '^vt' "$m") -eq 160 ]] || fail "obj_materials_map: $(grep -c '^vt' "$m") vt lines, expected 160"
# usemtl before face 0 and before face 160 (the 161st f line), as in the input.
awk '/^usemtl/ { print f + 0 ":" substr($0, 8) } /^f / { f++ }' "$m" >uses.txt
[[ $(tr '\n' ' ' <uses.txt) == "0:paint one 160:paint2 " ]] || fail "obj_materials_map: usemtl at $(tr '\n' ' ' <uses.txt)"
grep -q 'mtllib' out-obj_materials_map/m2_as_m1.obj && fail "obj_materials_map: M2' (from an OFF) has an mtllib"
expect_run obj_materials_transfer 0 "textured/tex.obj uses 2 materials; the transferred UVs are written with the first, 'paint one'" \
  transfer --map out-obj_materials_map --uv --out tex_on_b.obj
[[ $(grep '^mtllib\|^usemtl' tex_on_b.obj | tr '\n' ' ') == "mtllib textured/tex.mtl usemtl paint one " ]] ||
  fail "obj_materials_transfer: $(grep '^mtllib\|^usemtl' tex_on_b.obj | tr '\n' ' ')"

if ((failures)); then
  echo "robustness_test: $failures failure(s)" >&2
  exit 1
fi
echo "robustness_test: all rows pass"
