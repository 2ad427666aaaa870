#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer in a
# separate tree and runs it with CTest. Any sanitizer report aborts the test
# process, so it shows up as a failed test; the script exits non-zero then.
#
# Usage: scripts/sanitize.sh [extra ctest arguments]
# Environment:
#   LSMAP_ASAN_BUILD_DIR  build tree (default: build-asan)
#   LSMAP_JOBS            parallel jobs (default: nproc)
#   CC, CXX               compiler (default: the system's cc/c++, i.e. gcc on Debian)
#   LSMAP_ASAN_EXCLUDE    ctest -E regex of tests to skip under ASan (default:
#                         none; every test runs, install.consumer included)
#
# The tree is built -O1 -g (with NDEBUG, like Release, so the code paths are the
# ones users run), without benchmarks.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LSMAP_ASAN_BUILD_DIR:-$here/build-asan}"
jobs="${LSMAP_JOBS:-$(nproc)}"

# shellcheck source=SCRIPTDIR/lib/configure.sh
source "$here/scripts/lib/configure.sh"

"$here/scripts/setup.sh"

start=$(date +%s)
lsmap_configure_relwithdebinfo "$build" -O1 \
  -DLSMAP_SANITIZE=ON \
  -DLSMAP_BUILD_BENCH=OFF \
  -DLSMAP_BUILD_TESTS=ON \
  -DLSMAP_BUILD_TOOLS=ON
cmake --build "$build" -j "$jobs"
built=$(date +%s)
echo "sanitize: build took $((built - start)) s"

# detect_leaks: leaks fail the run too. abort_on_error: a report kills the test
# (gtest cannot swallow it). UBSan: every report is fatal (-fno-sanitize-recover
# as well), with a stack trace.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/scripts/lsan.supp}"

# install.consumer builds its consumer with the tree's compiler and sanitizer
# flags (tests/install/CMakeLists.txt), so it runs here too: a consumer built
# without them would allocate through Eigen differently from the libraries.
exclude="${LSMAP_ASAN_EXCLUDE-}"
ctest_args=(--test-dir "$build" --output-on-failure -j "$jobs" --timeout 1500)
if [[ -n "$exclude" ]]; then
  ctest_args+=(-E "$exclude")
fi
status=0
ctest "${ctest_args[@]}" "$@" || status=$?
end=$(date +%s)
echo "sanitize: tests took $((end - built)) s (total $((end - start)) s), status $status"
exit "$status"
