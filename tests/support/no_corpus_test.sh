#!/usr/bin/env bash
# A clone without the external corpus: a few corpus tests, run with
# LSMAP_TEST_DATA naming a folder that does not exist, must report skips that
# name LSMAP_TEST_DATA (exit 0 for GoogleTest, 77 for the shell tests), never
# failures; a non-corpus test of the same executable still runs and passes.
# Usage: no_corpus_test.sh TEST_IO TEST_SOLVE CHECK_TEST_SH LSMAP CGAL_MESHES_DIR
set -u
test_io=$1
test_solve=$2
check_test=$3
lsmap=$4
cgal=$5
export LSMAP_TEST_DATA=/nonexistent/lsmap-no-corpus
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_gtest_skips BINARY FILTER SKIPS PASSES
expect_gtest_skips() {
  local out rc
  out=$("$1" --gtest_filter="$2" 2>&1)
  rc=$?
  [ "$rc" -eq 0 ] || fail "$1 $2: exit $rc without the corpus (expected 0)"$'\n'"$out"
  grep -q "\[  SKIPPED \] $3 test" <<<"$out" || fail "$1 $2: expected $3 skipped"$'\n'"$out"
  grep -q "\[  PASSED  \] $4 test" <<<"$out" || fail "$1 $2: expected $4 passed"$'\n'"$out"
  grep -q "FAILED" <<<"$out" && fail "$1 $2: a failure without the corpus"$'\n'"$out"
  [ "$3" -eq 0 ] || grep -q "set LSMAP_TEST_DATA" <<<"$out" || fail "$1: skip line does not name LSMAP_TEST_DATA"
}

expect_gtest_skips "$test_io" 'RealData.CowObj:RealData.HorseBinaryLittleEndianPly:RealData.CgalCowOff' 2 1
expect_gtest_skips "$test_solve" 'RealMesh.*' 2 0

out=$("$check_test" "$lsmap" /nonexistent/lsmap-no-corpus "$cgal" corpus 2>&1)
rc=$?
[ "$rc" -eq 77 ] || fail "check_test.sh corpus: exit $rc without the corpus (expected 77)"$'\n'"$out"
grep -q "set LSMAP_TEST_DATA" <<<"$out" || fail "check_test.sh corpus: skip line does not name LSMAP_TEST_DATA"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "no_corpus_test: corpus tests skip cleanly without the corpus"
