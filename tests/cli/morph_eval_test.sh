#!/usr/bin/env bash
# End-to-end test of the picture and morph outputs (issue 14 items 7 and 8):
# `map --pictures`, `render --map` (--up/--view/--log), `morph --format gltf`
# read back with three.js' GLTFLoader (positions, morph target deltas, index
# counts, the weight animation), `morph --picture`, the --frames bounds and
# `eval --plot`. Inputs: CGAL's cow and bull (setup.sh) and the committed E2
# tori; no ../shared corpus.
# Usage: morph_eval_test.sh LSMAP SOURCE_DIR CGAL_MESHES
set -u
lsmap=$1
src=$2
cgal=$3
web="$src/tools/pick/web/node_modules"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
# png_size FILE: "WIDTHxHEIGHT" from the IHDR chunk, or nothing if not a PNG.
png_size() {
  local sig
  sig=$(od -An -tx1 -N8 "$1" 2>/dev/null | tr -d ' \n')
  [[ "$sig" == 89504e470d0a1a0a ]] || return 0
  local b
  read -r -a b <<<"$(od -An -tu1 -j16 -N8 "$1")"
  echo "$(((b[0] << 24) + (b[1] << 16) + (b[2] << 8) + b[3]))x$(((b[4] << 24) + (b[5] << 16) + (b[6] << 8) + b[7]))"
}
# expect_png FILE MIN_W MIN_H: a PNG at least that large.
expect_png() {
  local s
  s=$(png_size "$1")
  [[ -n "$s" ]] || { fail "$1 is not a PNG"; return; }
  local w=${s%x*} h=${s#*x}
  ((w >= $2 && h >= $3)) || fail "$1 is ${s}, expected at least $2x$3"
  echo "ok: $1 ($s)"
}
# expect_exit CODE DESCRIPTION COMMAND...: the command exits with CODE.
expect_exit() {
  local code=$1 what=$2
  shift 2
  "$@" >"$tmp/out.log" 2>&1
  local rc=$?
  [[ $rc == "$code" ]] || fail "$what: exit $rc, expected $code ($(tail -n 1 "$tmp/out.log"))"
}

m1="$cgal/cow.off"
m2="$cgal/bull.off"
[[ -f "$m1" && -f "$m2" ]] || { echo "FAIL: missing $m1 or $m2 (run scripts/setup.sh)" >&2; exit 1; }
out="$tmp/map"
"$lsmap" map "$m1" "$m2" --landmarks "$src/data/demo/cow_bull_landmarks.csv" --out "$out" \
  --iterations 1 --threads 2 --progress none --pictures >"$tmp/map.log" 2>&1 ||
  { echo "FAIL: map exited with $?: $(tail -n 3 "$tmp/map.log")" >&2; exit 1; }
# Four 400-px panels side by side.
expect_png "$out/figure_6_2.png" 1600 250
# render --map redraws the very figure of map --pictures from the folder: the
# same landmarks (the first constraints.initial rows of correspondences.csv, in
# order) and the same pre-alignment (report.json's alignment).
"$lsmap" render --map "$out" --out "$tmp/fig_again.png" >/dev/null 2>"$tmp/render.log" ||
  fail "render --map: $(tail -n 1 "$tmp/render.log")"
cmp -s "$out/figure_6_2.png" "$tmp/fig_again.png" ||
  fail "render --map drew another figure than map --pictures"
"$lsmap" render --map "$out" --out "$tmp/fig_side.png" --up z --view side --log --size 200x200 \
  >/dev/null 2>"$tmp/render.log" || fail "render --map --up z --view side --log: $(tail -n 1 "$tmp/render.log")"
expect_png "$tmp/fig_side.png" 800 100
"$lsmap" render "$m2" --out "$tmp/bull.png" --view three-quarter --size 300x200 >/dev/null ||
  fail "render MESH exited with $?"
[[ "$(png_size "$tmp/bull.png")" == 300x200 ]] || fail "render --size 300x200 gave $(png_size "$tmp/bull.png")"
expect_exit 2 "render --up w" "$lsmap" render "$m2" --out "$tmp/x.png" --up w
# Without its font a figure is refused before any work, naming the file.
LSMAP_FONT="$tmp/no-such-font.ttf" "$lsmap" render "$m2" --out "$tmp/x.png" --scalar /dev/null \
  >/dev/null 2>"$tmp/font.log"
rc=$?
[[ $rc == 3 ]] || fail "a missing LSMAP_FONT: exit $rc, expected 3"
grep -q "no-such-font.ttf" "$tmp/font.log" || fail "the missing-font message does not name the file"

# glTF: M1 with M1' as its morph target, M2 with M2' beside it.
"$lsmap" morph "$m1" "$out/m1_as_m2.obj" --format gltf --out "$tmp/morph.glb" \
  --m2 "$m2" "$out/m2_as_m1.obj" >/dev/null 2>"$tmp/morph.log" ||
  fail "morph --format gltf exited with $?: $(tail -n 1 "$tmp/morph.log")"
"$lsmap" morph "$m1" "$out/m1_as_m2.obj" --format gltf --out "$tmp/plain.glb" --no-align \
  >/dev/null || fail "morph --format gltf --no-align exited with $?"
skipped=0
if [[ -f "$web/three/examples/jsm/loaders/GLTFLoader.js" ]] && command -v node >/dev/null; then
  before=$failures
  node "$src/tests/cli/read_glb.mjs" "$web" "$tmp/morph.glb" >"$tmp/morph.json" ||
    fail "three.js could not load morph.glb"
  node "$src/tests/cli/read_glb.mjs" "$web" "$tmp/plain.glb" >"$tmp/plain.json" ||
    fail "three.js could not load plain.glb"
  # The checks, in node: counts from the input files, M1' exactly at weight 1,
  # the aligned start a similarity of M1 (all distance ratios equal), the
  # unaligned start M1 itself.
  node - "$tmp/morph.json" "$tmp/plain.json" "$m1" "$out/m1_as_m2.obj" "$m2" "$out/m2_as_m1.obj" <<'JS' || fail "glTF read-back checks"
const fs = require('fs');
const [morph, plain, m1, m1p, m2, m2p] = process.argv.slice(2);
const readMesh = (p) => {
  const t = fs.readFileSync(p, 'utf8');
  if (p.endsWith('.obj')) {
    const v = [], f = [];
    for (const l of t.split('\n')) {
      const s = l.trim().split(/\s+/);
      if (s[0] === 'v') v.push(+s[1], +s[2], +s[3]);
      if (s[0] === 'f') f.push(s.length - 3);  // triangles after fan split
    }
    return { v, faces: f.reduce((a, b) => a + b, 0) };
  }
  const s = t.split('\n').map((l) => l.replace(/#.*/, '').trim()).filter((l) => l).join(' ').split(/\s+/);
  const i = s[0] === 'OFF' ? 1 : 0, n = +s[i], nf = +s[i + 1];
  return { v: s.slice(i + 3, i + 3 + 3 * n).map(Number), faces: nf };
};
let bad = 0;
const check = (ok, what) => { if (!ok) { console.error('glTF: ' + what); bad++; } };
const d = JSON.parse(fs.readFileSync(morph)), p = JSON.parse(fs.readFileSync(plain));
check(d.meshes.length === 2, `${d.meshes.length} meshes, expected 2`);
const pairs = [[m1, m1p, "M1'"], [m2, m2p, "M2'"]];
d.meshes.forEach((g, k) => {
  const a = readMesh(pairs[k][0]), b = readMesh(pairs[k][1]);
  check(g.vertices * 3 === a.v.length, `${g.name}: ${g.vertices} vertices, expected ${a.v.length / 3}`);
  check(g.indices === 3 * a.faces, `${g.name}: ${g.indices} indices, expected ${3 * a.faces}`);
  check(JSON.stringify(g.targets) === JSON.stringify([pairs[k][2]]), `${g.name}: targets ${g.targets}`);
  check(g.relative === true && g.influences[0] === 0, `${g.name}: relative deltas, weight 0 at rest`);
  let e = 0;
  b.v.forEach((x, i) => { e = Math.max(e, Math.abs(g.end[i] - x)); });
  check(e < 1e-5, `${g.name}: base + delta is ${e} from ${pairs[k][2]}`);
  // A similarity scales every distance by one factor.
  const dist = (v, i, j) => Math.hypot(v[3 * i] - v[3 * j], v[3 * i + 1] - v[3 * j + 1], v[3 * i + 2] - v[3 * j + 2]);
  const n = g.vertices, ratios = [];
  for (let s = 0; s < 20; ++s) { const i = (s * 7919) % n, j = (s * 104729 + 13) % n; if (i !== j) ratios.push(dist(g.base, i, j) / dist(a.v, i, j)); }
  const spread = Math.max(...ratios) / Math.min(...ratios) - 1;
  check(spread < 1e-4, `${g.name}: the aligned start is not a similarity of the input (ratio spread ${spread})`);
});
check(d.meshes[1].translation[0] > 0, 'M2 is not set beside M1');
check(d.tracks.length === 2 && JSON.stringify(d.tracks[0].values) === '[0,1,0]', 'weight animation 0 -> 1 -> 0');
const a = readMesh(m1);
let e0 = 0;
a.v.forEach((x, i) => { e0 = Math.max(e0, Math.abs(p.meshes[0].base[i] - x)); });
check(e0 < 1e-5, `--no-align: the start is ${e0} from M1`);
let moved = 0;
a.v.forEach((x, i) => { moved = Math.max(moved, Math.abs(d.meshes[0].base[i] - x)); });
check(moved > 1e-3, 'aligned: the start equals M1 (no alignment happened)');
process.exit(bad ? 1 : 0);
JS
  ((failures == before)) && echo "ok: glTF read back with three.js"
else
  echo "SKIP: three.js' GLTFLoader or node missing (scripts/setup.sh): glTF not read back"
  skipped=1
fi
expect_exit 2 "morph --frames 10001" "$lsmap" morph "$m1" "$out/m1_as_m2.obj" --out "$tmp/f" --frames 10001
expect_exit 2 "morph --frames 1" "$lsmap" morph "$m1" "$out/m1_as_m2.obj" --out "$tmp/f" --frames 1
expect_exit 2 "morph --format gltf --out x.obj" "$lsmap" morph "$m1" "$out/m1_as_m2.obj" --format gltf --out "$tmp/x.obj"
expect_exit 2 "morph without --out or --picture" "$lsmap" morph "$m1" "$out/m1_as_m2.obj"
[[ ! -e "$tmp/f" ]] || fail "a refused morph left $tmp/f behind"
"$lsmap" morph "$m1" "$out/m1_as_m2.obj" --out "$tmp/frames" --frames 3 --picture "$tmp/strip.png" \
  >/dev/null || fail "morph --picture exited with $?"
[[ -f "$tmp/frames/frame_002.obj" && ! -e "$tmp/frames/frame_003.obj" ]] || fail "morph --frames 3: not frame_000..002"
expect_png "$tmp/strip.png" 700 100

# eval --plot on the E2 tori (same parameterisation: identity ground truth).
"$lsmap" map "$src/data/e2/m1.off" "$src/data/e2/m2.off" --landmarks "$src/data/e2/landmarks.csv" \
  --out "$tmp/tori" --iterations 1 --threads 2 --progress none >/dev/null 2>&1 ||
  fail "map of the E2 tori exited with $?"
"$lsmap" eval "$tmp/tori/m1_as_m2.obj" "$src/data/e2/m2.off" --gt identity --plot "$tmp/curve.png" \
  --label "E2 tori" --threads 2 >/dev/null 2>"$tmp/eval.log" || fail "eval --plot exited with $?: $(tail -n 1 "$tmp/eval.log")"
[[ "$(png_size "$tmp/curve.png")" == 640x480 ]] || fail "eval --plot gave $(png_size "$tmp/curve.png"), expected 640x480"
# eval --map reads the folder's dense map m1_to_m2.csv: the same error as
# projecting M1' again (the dense map is those closest points).
"$lsmap" eval "$tmp/tori/m1_as_m2.obj" "$src/data/e2/m2.off" --gt identity --out "$tmp/e_proj.json" \
  --threads 2 >/dev/null || fail "eval MAPPED TARGET exited with $?"
"$lsmap" eval --map "$tmp/tori" --gt identity --out "$tmp/e_map.json" --threads 2 >/dev/null ||
  fail "eval --map exited with $?"
python3 - "$tmp/e_proj.json" "$tmp/e_map.json" <<'PY' || fail "eval --map disagrees with eval MAPPED TARGET"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["evaluated"] == b["evaluated"] == 1000, (a["evaluated"], b["evaluated"])
assert abs(a["mean"] - b["mean"]) <= 1e-9 * max(1e-12, a["mean"]), (a["mean"], b["mean"])
assert b["mapped"].endswith("m1_to_m2.csv"), b["mapped"]
PY
expect_exit 2 "eval --map with MAPPED" "$lsmap" eval --map "$tmp/tori" "$tmp/tori/m1_as_m2.obj"
expect_exit 2 "eval with neither" "$lsmap" eval --gt identity
cp -r "$tmp/tori" "$tmp/tori_nodense" && rm "$tmp/tori_nodense/m1_to_m2.csv"
expect_exit 3 "eval --map without m1_to_m2.csv" "$lsmap" eval --map "$tmp/tori_nodense"
expect_exit 2 "eval --plot-max 0" "$lsmap" eval "$tmp/tori/m1_as_m2.obj" "$src/data/e2/m2.off" --plot "$tmp/c.png" --plot-max 0

if ((failures)); then
  echo "$failures failure(s)" >&2
  exit 1
fi
((skipped)) && exit 77
echo "all picture and morph checks passed"
