#!/usr/bin/env bash
# Builds lsmap for profiling (docs/profiling.md): RelWithDebInfo at Release's
# optimisation level (-O3 -g -DNDEBUG, so the profile is of the code users run)
# with frame pointers kept in every lsmap target (LSMAP_FRAME_POINTERS:
# -fno-omit-frame-pointer -mno-omit-leaf-frame-pointer), so that `perf record -g`
# unwinds through the engine and callgrind/heaptrack show file:line.
#
# Usage: scripts/profile_build.sh [TARGET...]      (default target: lsmap)
#   e.g. scripts/profile_build.sh lsmap bench_kernels
# Environment:
#   LSMAP_PROF_BUILD_DIR  build tree (default: build-prof)
#   LSMAP_JOBS            parallel jobs (default: nproc)
# The binary is BUILD_DIR/tools/lsmap. Tests are not built; benchmarks only when
# bench_kernels is asked for.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LSMAP_PROF_BUILD_DIR:-$here/build-prof}"
jobs="${LSMAP_JOBS:-$(nproc)}"
targets=("$@")
((${#targets[@]})) || targets=(lsmap)
bench=OFF
for t in "${targets[@]}"; do [[ "$t" == bench_kernels ]] && bench=ON; done

# shellcheck source=SCRIPTDIR/lib/configure.sh
source "$here/scripts/lib/configure.sh"

"$here/scripts/setup.sh"
lsmap_configure_relwithdebinfo "$build" -O3 \
  -DLSMAP_FRAME_POINTERS=ON \
  -DLSMAP_BUILD_TESTS=OFF \
  -DLSMAP_BUILD_BENCH="$bench"
for t in "${targets[@]}"; do
  cmake --build "$build" -j "$jobs" --target "$t"
done
echo "profile_build: $build/tools/lsmap (RelWithDebInfo -O3 -g, frame pointers); see docs/profiling.md"
