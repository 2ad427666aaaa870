#!/usr/bin/env bash
# Tests of `lsmap check`: known answers on real meshes, JSON keys, exit codes.
# Usage: check_test.sh LSMAP_BINARY CORPUS_DIR CGAL_MESHES_DIR [basic|corpus]
# `basic` (default) needs only CGAL's meshes and generated files; `corpus` the
# external corpus ($LSMAP_TEST_DATA, else CORPUS_DIR) and exits 77 (CTest's
# SKIP_RETURN_CODE) when it is absent.
set -u
lsmap=$1
data=${LSMAP_TEST_DATA:-$2}
cgal=$3
mode=${4:-basic}
if [ "$mode" = corpus ] && [ ! -d "$data" ]; then
  echo "SKIP: corpus not found at $data: set LSMAP_TEST_DATA to the corpus folder (data/MANIFEST.md, scripts/fetch_corpus.sh)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_json FILE 'key": value' ...: each pattern must occur in `check --json FILE`.
expect_json() {
  local file=$1
  shift
  local out
  if ! out=$("$lsmap" check --json "$file"); then
    fail "check --json $file exited with $?"
    return
  fi
  for pattern in "$@"; do
    grep -qF -- "\"$pattern" <<<"$out" || fail "$file: missing \"$pattern in JSON output"
  done
}

if [ "$mode" = corpus ]; then
  expect_json "$data/paper/cow.obj" 'non_manifold_vertices": 1' 'genus": -1'
  expect_json "$data/topology/genus/rocker-arm.obj" 'genus": 1'
  expect_json "$data/topology/genus/3holes.off" 'genus": 3'
  expect_json "$data/topology/genus/fertility.off" 'genus": 4'
  expect_json "$data/paper/stanford-bunny.obj" 'boundary_loops": 5' \
    'unreferenced_vertices": 1113'
  out=$("$lsmap" check --json "$data/gt-correspondence/shrec19/shapes/19.off")
  [ "$(grep -c '"genus": 0' <<<"$out")" -eq 2 ] || fail "shape 19: expected two genus-0 components"
  text=$("$lsmap" check "$data/topology/genus/fertility.off") || fail "text check exited with $?"
  grep -q "genus 4" <<<"$text" || fail "text output lacks 'genus 4'"
  if [ "$failures" -ne 0 ]; then
    echo "$failures check(s) failed" >&2
    exit 1
  fi
  echo "check_test (corpus): all passed"
  exit 0
fi

expect_json "$cgal/cow.off" 'vertices": 2904' 'genus": 0' 'boundary_loops": 0' \
  'closed_manifold": true'

# Every documented key is present.
out=$("$lsmap" check --json "$cgal/cow.off")
for key in vertices faces components euler_characteristic genus boundary_loops orientable \
  non_manifold_edges non_manifold_vertices degenerate_faces duplicate_faces \
  unreferenced_vertices inconsistent_orientation_edges welded_vertices fan_triangulated notes; do
  grep -qF "\"$key\":" <<<"$out" || fail "JSON key $key missing"
done

# Text output names the fields.
text=$("$lsmap" check "$cgal/cow.off") || fail "text check exited with $?"
grep -q "genus 0" <<<"$text" || fail "text output lacks 'genus 0'"
grep -q "^non-manifold vertices: 0" <<<"$text" || fail "text output lacks non-manifold vertices"

# A polygon file: fan triangulation is reported.
printf 'OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n' >"$tmp/quad.off"
expect_json "$tmp/quad.off" 'faces": 2' 'fan_triangulated": 1' 'boundary_loops": 1'

# Bad input exits 3, bad usage 2, --help 0 and documents the fields.
"$lsmap" check "$tmp/missing.off" 2>/dev/null
[ $? -eq 3 ] || fail "missing file: expected exit 3"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$tmp/truncated.off"
"$lsmap" check "$tmp/truncated.off" 2>/dev/null
[ $? -eq 3 ] || fail "truncated file: expected exit 3"
"$lsmap" check 2>/dev/null
[ $? -eq 2 ] || fail "no MESH: expected exit 2"
help=$("$lsmap" check --help) || fail "--help exited with $?"
grep -q "inconsistent_orientation_edges" <<<"$help" || fail "--help lacks the field list"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "check_test: all passed"
