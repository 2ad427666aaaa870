#!/usr/bin/env bash
# Collects the seed corpora of the fuzz harnesses into OUT/<harness>/:
#   - fuzz/seeds/<harness>/ (tiny hand-written inputs, incl. binary PLY/STL),
#   - data/ and ../shared/data files of the right extension under 200 KB,
#   - assimp-testmodels' invalid/, OBJ/, OFF/, PLY/ and STL/ model folders
#     (Debian package assimp-testmodels: /usr/share/assimp/models).
# Usage: fuzz/collect_seeds.sh OUT
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out=${1:?usage: collect_seeds.sh OUT}
shared="${LSMAP_SHARED_DATA_DIR:-$here/../shared/data}"
assimp="${LSMAP_ASSIMP_MODELS:-/usr/share/assimp/models}"
max_bytes=$((200 * 1024))

# add HARNESS FILE...: copies files under max_bytes, named after their path.
add() {
  local harness=$1 f name
  shift
  mkdir -p "$out/$harness"
  for f in "$@"; do
    [[ -f $f ]] || continue
    (($(stat -c %s "$f") < max_bytes)) || continue
    name=${f#"$here"/}
    name=${name//\//_}
    name=${name//../up}
    cp "$f" "$out/$harness/$name"
  done
}

# find_ext DIR EXT...: files under DIR whose name ends in one of EXT (case-insensitive).
find_ext() {
  local dir=$1
  shift
  [[ -d $dir ]] || return 0
  local args=() e
  for e in "$@"; do
    args+=(-o -iname "*.$e")
  done
  find -L "$dir" -type f \( -false "${args[@]}" \) -size -${max_bytes}c 2>/dev/null | sort
}

for h in obj off ply stl landmarks_csv landmarks_json picked_points dense_map; do
  mkdir -p "$out/$h"
  if [[ -d $here/fuzz/seeds/$h ]]; then
    cp "$here/fuzz/seeds/$h"/* "$out/$h/" 2>/dev/null || true
  fi
done

for ext in obj off ply stl; do
  mapfile -t files < <(find_ext "$here/data" "$ext"; find_ext "$shared" "$ext"; find_ext "$here/tests" "$ext")
  add "$ext" "${files[@]}"
done
# Files without a fitting extension that assimp ships for format detection.
add off "$assimp/OFF/formatDetection"
add stl "$assimp/STL/formatDetection"
# assimp-testmodels: each format's folder, and invalid/ for every mesh format
# (its empty and malformed files of any extension are good bad-input seeds).
if [[ -d $assimp ]]; then
  mapfile -t files < <(find_ext "$assimp/OBJ" obj); add obj "${files[@]}"
  mapfile -t files < <(find_ext "$assimp/OFF" off); add off "${files[@]}"
  mapfile -t files < <(find_ext "$assimp/PLY" ply); add ply "${files[@]}"
  mapfile -t files < <(find_ext "$assimp/STL" stl); add stl "${files[@]}"
  mapfile -t files < <(find "$assimp/invalid" -type f -size -${max_bytes}c | sort)
  for ext in obj off ply stl; do add "$ext" "${files[@]}"; done
else
  echo "collect_seeds: $assimp not found (apt-get install assimp-testmodels); skipping it" >&2
fi

mapfile -t files < <(find_ext "$here/data" csv cons; find_ext "$shared/gt-correspondence" cons;
  find "$shared/gt-correspondence" -type f \( -iname '*landmarks*.txt' -o -iname '*markers*.txt' \) 2>/dev/null)
add landmarks_csv "${files[@]}"
mapfile -t files < <(find_ext "$here/data" pp; find_ext "$shared" pp)
add picked_points "${files[@]}"
mapfile -t files < <(find_ext "$here/data" json | xargs -r grep -l landmark-pairs 2>/dev/null || true)
add landmarks_json "${files[@]}"
mapfile -t files < <(find "$shared/gt-correspondence" -type f \( -path '*/gt/*.txt' -o -name 'lion2cat' \) -size -${max_bytes}c 2>/dev/null | sort | head -3)
add dense_map "${files[@]}"

# Deep nesting (docs/robustness.md row 35): 100k levels inside "pairs" crashed the
# old reader; generated here rather than committed. fuzz.sh raises max_len for
# landmarks_json so that libFuzzer keeps inputs this long.
{
  printf '{"format": "landmark-pairs", "version": 1, "pairs": '
  head -c 100000 /dev/zero | tr '\0' '['
  printf '}'
} >"$out/landmarks_json/deep_pairs.json"
{
  printf '{"format": "landmark-pairs", "version": 1, "pairs": [{"src": {"vertex": 0}, "dst": '
  head -c 70 /dev/zero | tr '\0' '['
  head -c 70 /dev/zero | tr '\0' ']'
  printf '}]}'
} >"$out/landmarks_json/deep_at_limit.json"

for d in "$out"/*/; do
  printf 'collect_seeds: %-16s %4d seeds\n' "$(basename "$d")" "$(find "$d" -type f | wc -l)"
done
