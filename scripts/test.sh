#!/usr/bin/env bash
# The README's test command: set up a bare machine, build (Release, warnings on)
# and run the whole test suite with CTest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LSMAP_BUILD_DIR:-$here/build}"
jobs="${LSMAP_JOBS:-$(nproc)}"

"$here/scripts/setup.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"
corpus="${LSMAP_TEST_DATA:-$here/../shared/data}"
if [ ! -d "$corpus" ]; then
  echo "test.sh: no corpus at $corpus: the tests labelled 'corpus' will be skipped" \
    "(set LSMAP_TEST_DATA; data/MANIFEST.md, scripts/fetch_corpus.sh)"
fi
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
