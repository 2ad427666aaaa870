#!/usr/bin/env bash
# scripts/check_layers.py must fail on each planted violation of the floors in
# docs/architecture.md, naming the planted file: an upward include, an include
# of a module on the same floor, and an include the module's target does not
# link. Works on a temporary copy of the sources; the checkout is not touched.
set -euo pipefail
src=${1:?usage: check_layers_test.sh SOURCE_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tar -C "$src" --exclude=node_modules --exclude=build --exclude=.git -cf - docs engine tools tests |
  tar -C "$tmp" -xf -

fail=0
# plant FILE LINE EXPECTED: append LINE to FILE in a fresh copy, expect exit 1
# and a line of output that starts with FILE and contains EXPECTED.
plant() {
  local file=$1 line=$2 expected=$3 copy="$tmp/case" out rc
  rm -rf "$copy"
  cp -a "$tmp/orig" "$copy"
  printf '%s\n' "$line" >>"$copy/$file"
  set +e
  out=$(python3 "$src/scripts/check_layers.py" --root "$copy" 2>&1)
  rc=$?
  set -e
  if [[ $rc -ne 1 ]] || ! grep -q "^$file:[0-9]*: .*$expected" <<<"$out"; then
    echo "FAIL: planting '$line' in $file: exit $rc, expected 1 and a line naming $file with '$expected'"
    echo "$out"
    fail=1
  else
    echo "ok: $file: $(grep "^$file:" <<<"$out" | head -1)"
  fi
}
mkdir "$tmp/orig"
mv "$tmp/docs" "$tmp/engine" "$tmp/tools" "$tmp/tests" "$tmp/orig/"

plant engine/mesh/src/mesh.cpp '#include "lsmap/pipeline/surface_mapper.h"' 'only lower floors may be included'
plant engine/laplacian/src/laplacian.cpp '#include "lsmap/spatial/surface_index.h"' 'only lower floors may be included'
plant engine/core/include/lsmap/core/types.h '#include "lsmap/mesh/mesh.h"' 'only lower floors may be included'
plant engine/lsmesh/src/sampling.cpp '#include "lsmap/spatial/point_index.h"' 'does not link lsmap::spatial'
plant engine/mesh/src/mesh.cpp '#include "cli_inputs.h"' 'which is not its own'

# A tree without the floors block is refused with exit 2.
rm -rf "$tmp/case" && cp -a "$tmp/orig" "$tmp/case"
sed -i 's/^```layers$/```text/' "$tmp/case/docs/architecture.md"
set +e
python3 "$src/scripts/check_layers.py" --root "$tmp/case" >/dev/null 2>&1
rc=$?
set -e
if [[ $rc -ne 2 ]]; then
  echo "FAIL: no layers block: exit $rc, expected 2"
  fail=1
fi
exit $fail
