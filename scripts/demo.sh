#!/usr/bin/env bash
# The README's main job: set up a bare machine, build lsmap, and map CGAL's cow
# onto CGAL's bull (both from Debian's libcgal-demo) with the project's
# landmarks, writing the mapped meshes, correspondences, report and pictures
# into out/demo/ (override with LSMAP_DEMO_OUT).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LSMAP_BUILD_DIR:-$here/build}"
out="${LSMAP_DEMO_OUT:-$here/out/demo}"
meshes="$here/.cache/cgal-data/data/meshes"

"$here/scripts/setup.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target lsmap

lsmap="$build/tools/lsmap"
"$lsmap" check "$meshes/cow.off"
"$lsmap" map "$meshes/cow.off" "$meshes/bull.off" \
  --landmarks "$here/data/demo/cow_bull_landmarks.csv" --out "$out" --pictures "$@"
"$lsmap" morph "$meshes/cow.off" "$out/m1_as_m2.obj" --frames 4 --out "$out/morph"
# Least-squares meshes of Fig. 5.1 on CGAL's armadillo (10, 100, 1000 constraints).
"$lsmap" lsmesh "$meshes/armadillo.off" --constraints 10,100,1000 \
  --out "$out/lsmesh/armadillo.ply" --report "$out/lsmesh/report.json"
echo "demo: results in $out (report.json, m1_as_m2.obj, m2_as_m1.obj, correspondences.csv, m1_to_m2.csv, figure_6_2.png)"
