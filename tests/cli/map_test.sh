#!/usr/bin/env bash
# End-to-end tests of `lsmap map`, `lsmesh`, `morph` and `eval` on the committed
# E2 tori: outputs, report keys, exit codes, messages, no partial output.
# Usage: map_test.sh LSMAP_BINARY REPO_DIR
set -u
lsmap=$1
repo=$2
e2="$repo/data/e2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
# expect_exit CODE PATTERN CMD...: exit code and a stderr pattern.
expect_exit() {
  local code=$1 pattern=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [[ $got -eq $code ]] || fail "$* exited $got, expected $code: $(cat "$tmp/err")"
  [[ -z $pattern ]] || grep -qF -- "$pattern" "$tmp/err" || fail "$*: stderr lacks '$pattern': $(cat "$tmp/err")"
}
json_get() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval('d'+sys.argv[2]))" "$@"; }
# register_e2 DIR ARGS...: the E2 tori mapped into $tmp/DIR from the landmarks only, registered
# from the enriched start (no early-out: 1-2 % off the surface), with ARGS: the registration's
# option tests.
register_e2() {
  local dir=$1
  shift
  expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/$dir" \
    --threads 1 --progress none --iterations 0 --register-start enriched "$@"
}
# usage_error ARGS...: an E2 map with ARGS exits 2 (a bad option value).
usage_error() {
  expect_exit 2 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/none" "$@"
}

# A successful map writes every output, with the DESIGN report keys.
out="$tmp/map"
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$out" --threads 2 --progress none
for f in m1_as_m2.obj m2_as_m1.obj correspondences.csv correspondences.json m1_to_m2.csv m2_to_m1.csv report.json; do
  [[ -s "$out/$f" ]] || fail "map did not write $f"
done
for key in '["mode"]' '["threads"]' '["inputs"]["m1"]["vertices"]' '["inputs"]["landmarks"]' \
  '["constraints"]["initial"]' '["constraints"]["total"]' '["constraints"]["per_iteration"]' \
  '["timings_s"]["total"]' '["timings_s"]["factorize"]' '["timings_s"]["enrich"]' '["timings_s"]["pair"]' \
  '["timings_s"]["solve"]' '["timings_s"]["load"]' \
  '["metrics"]["m1_as_m2"]["error_mean"]' '["metrics"]["m2_as_m1"]["flipped_share"]' \
  '["metrics"]["m1_as_m2"]["quality_min"]' '["timings_s"]["register"]' '["options"]["register"]' \
  '["alignment"]["scale"]' '["alignment"]["rotation"]' '["alignment"]["translation"]' \
  '["registration"]["m1_as_m2"]["iteration_s"]' '["metrics"]["m1_as_m2"]["coverage"]' \
  '["metrics"]["m2_as_m1"]["area_distortion"]["p99"]' '["metrics"]["m1_as_m2"]["round_trip"]' \
  '["warnings"]'; do
  json_get "$out/report.json" "$key" >/dev/null 2>&1 || fail "report.json lacks $key"
done
[[ $(json_get "$out/report.json" '["inputs"]["m1"]["vertices"]') == 1000 ]] || fail "report: wrong vertex count"
[[ $(json_get "$out/report.json" '["constraints"]["initial"]') == 16 ]] || fail "report: wrong initial constraints"
python3 - "$out/report.json" <<'PY' || fail "report: errors above the thesis bounds or constraints not growing"
import json, sys
r = json.load(open(sys.argv[1]))
m = r["metrics"]
assert m["m1_as_m2"]["error_max"] < 0.1 and m["m2_as_m1"]["error_max"] < 0.1
assert m["m1_as_m2"]["error_mean"] < 0.01 and m["m2_as_m1"]["error_mean"] < 0.01
pi = r["constraints"]["per_iteration"]
assert pi == sorted(pi) and pi[-1] > pi[0] and pi[-1] == r["constraints"]["total"]
PY
# The report describes itself (docs/formats.md): schema, version, command, units,
# per-mesh values as {"m1", "m2"}, warnings.
python3 - "$out/report.json" "$lsmap" <<'PY' || fail "report: not self-describing (docs/formats.md)"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["schema_version"] == 2, r["schema_version"]
assert isinstance(r["lsmap_version"], str) and r["lsmap_version"], r["lsmap_version"]
assert r["command"][0] == sys.argv[2] and r["command"][1] == "map" and "--threads" in r["command"], r["command"]
assert set(r["units"]) == {"lengths", "errors", "shares", "times"}, r["units"]
for v in (r["timings_s"]["factorize"], r["constraints"]["pinned"]):
    assert set(v) == {"m1", "m2"}, v
assert r["constraints"]["pinned"] == {"m1": 0, "m2": 0}
assert r["warnings"] == [], r["warnings"]
PY
# The dense maps: one line per vertex, a face of the other mesh, weights summing to 1,
# and the vertex lands (within the map's error) where M1' puts it.
python3 - "$out" "$e2" <<'PY' || fail "m1_to_m2.csv / m2_to_m1.csv: wrong content (docs/formats.md)"
import sys
out, e2 = sys.argv[1], sys.argv[2]
def off(p):
    t = open(p).read().split()
    nv, nf = int(t[1]), int(t[2])
    v = [tuple(map(float, t[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    f = [tuple(map(int, t[5 + 3 * nv + 4 * k:8 + 3 * nv + 4 * k])) for k in range(nf)]
    return v, f
m2v, m2f = off(e2 + "/m2.off")
prime = [tuple(map(float, l.split()[1:4])) for l in open(out + "/m1_as_m2.obj") if l.startswith("v ")]
for name in ("m1_to_m2.csv", "m2_to_m1.csv"):
    lines = open(out + "/" + name).read().splitlines()
    assert lines[0] == "vertex,face,w0,w1,w2", lines[0]
    rows = [l.split(",") for l in lines[1:]]
    assert len(rows) == 1000 and [int(r[0]) for r in rows] == list(range(1000))
    for r in rows:
        assert 0 <= int(r[1]) < 2000 and abs(sum(map(float, r[2:])) - 1) < 1e-9, r
rows = [l.split(",") for l in open(out + "/m1_to_m2.csv").read().splitlines()[1:]]
worst = 0
for v, r in enumerate(rows):
    f, w = m2f[int(r[1])], list(map(float, r[2:]))
    p = [sum(w[c] * m2v[f[c]][k] for c in range(3)) for k in range(3)]
    worst = max(worst, sum((p[k] - prime[v][k]) ** 2 for k in range(3)) ** 0.5)
# Each point is M1' vertex's closest point on M2: no farther than the report's largest
# approximation error (a fraction of M2's bounding-box diagonal).
import json
rep = json.load(open(out + "/report.json"))
xs = [[p[k] for p in m2v] for k in range(3)]
diag = sum((max(x) - min(x)) ** 2 for x in xs) ** 0.5
limit = rep["metrics"]["m1_as_m2"]["error_max"] * diag
assert worst <= limit * (1 + 1e-6) + 1e-9, (worst, limit)
PY
# Fast mode registers by default, from the best of two starts; E2's enriched maps already lie on
# the other torus, unfolded, so both sides take the early-out (skipped, no iteration). The tori
# share their grid, so the landmarks' similarity is close to the identity; the warnings are a
# list of strings.
python3 - "$out/report.json" <<'PY' || fail "report: registration, alignment or warnings wrong"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["options"]["register"] == "arap", r["options"]["register"]
assert r["options"]["register_start"] == "best", r["options"]["register_start"]
for d in ("m1_as_m2", "m2_as_m1"):
    st = r["registration"][d]
    assert st["skipped"] and not st["accepted"] and st["iterations"] == 0, st
    assert st["iteration_s"] == [] and st["start"] == "best" and st["tries"] == [], st
a = r["alignment"]
assert a["fitted"] and len(a["rotation"]) == 3 and all(len(row) == 3 for row in a["rotation"])
assert isinstance(r["warnings"], list) and all(isinstance(w, str) for w in r["warnings"])
for d in ("m1_as_m2", "m2_as_m1"):
    m = r["metrics"][d]
    assert 0.9 < m["coverage"] <= 1.0, m["coverage"]
    q = m["area_distortion"]; assert 0 < q["p1"] <= q["p50"] <= q["p99"], q
PY
# Landmarks only (no early-out: 1-2 % off the surface), from the enriched start: it registers,
# and a start that is not landmarks or enriched is a usage error.
register_e2 start
python3 - "$tmp/start/report.json" <<'PY' || fail "report: --register-start enriched --iterations 0 wrong"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["options"]["register_start"] == "enriched", r["options"]["register_start"]
st = r["registration"]["m1_as_m2"]
assert not st["skipped"] and st["start"] == "enriched" and not st["retried"], st
assert st["iterations"] > 0 and len(st["iteration_s"]) == st["iterations"], st
assert st["error_mean_landmarks_only"] == st["error_mean_before"], st  # no iteration: one map
# The region untangle is on by default and reports what it did on each kept side.
assert r["options"]["register_untangle"] is True, r["options"]
u = st["untangle"]
assert u["regions_kept"] <= u["regions"] and u["seconds"] >= 0, u
assert u["flipped_faces_after"] <= u["flipped_faces_before"], u
assert isinstance(u["kept"], bool), u
# The retry with the other pairing is off by default.
assert r["options"]["register_untangle_retry"] == "off", r["options"]
assert u["retries"] == 0 and u["retries_kept"] == 0, u
PY
# The two-sided consistency step is on by default and reports what it did on each side; off, it
# reports nothing, and a side where it kept nothing has the same M' as without it (byte for byte).
register_e2 consistency --register-consistency off
python3 - "$tmp/consistency" "$tmp/start" <<'PY' || fail "report: --register-consistency wrong"
import json, sys
off = json.load(open(sys.argv[1] + "/report.json"))
on = json.load(open(sys.argv[2] + "/report.json"))
assert off["options"]["register_consistency"] is False, off["options"]
assert on["options"]["register_consistency"] is True, on["options"]
for d, f in (("m1_as_m2", "m1_as_m2.obj"), ("m2_as_m1", "m2_as_m1.obj")):
    c0 = off["registration"][d]["consistency"]
    assert not c0["kept"] and c0["regions"] == 0 and c0["seconds"] == 0, c0
    c = on["registration"][d]["consistency"]
    assert c["regions_trusted"] <= c["regions"] and c["parts_kept"] <= c["parts"], c
    assert c["disagreement_after"] <= c["disagreement_before"] and c["seconds"] >= 0, c
    if not c["kept"]:
        assert open(sys.argv[1] + "/" + f, "rb").read() == open(sys.argv[2] + "/" + f, "rb").read(), d
    else:
        assert on["registration"][d]["flipped_after"] <= off["registration"][d]["flipped_after"], d
PY
# --register-untangle-retry both: every region the untangle tries is tried with both pairings.
register_e2 retry --register-untangle-retry both
python3 - "$tmp/retry/report.json" <<'PY' || fail "report: --register-untangle-retry both wrong"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["options"]["register_untangle_retry"] == "both", r["options"]
for d in ("m1_as_m2", "m2_as_m1"):
    u = r["registration"][d]["untangle"]
    assert u["retries"] == u["regions"] and u["retries_kept"] <= u["retries"], u
    assert u["regions_kept"] <= u["regions"], u
PY
usage_error --register-untangle-retry sometimes
# --register-relax: on by default, it reports what it did on each side and never leaves a side
# flipping more; off, it reports nothing.
register_e2 relax --register-relax off
python3 - "$tmp/start" "$tmp/relax" <<'PY' || fail "report: --register-relax wrong"
import json, sys
on = json.load(open(sys.argv[1] + "/report.json"))
off = json.load(open(sys.argv[2] + "/report.json"))
assert on["options"]["register_relax"] is True, on["options"]
assert off["options"]["register_relax"] is False, off["options"]
for d in ("m1_as_m2", "m2_as_m1"):
    x0 = off["registration"][d]["relax"]
    assert not x0["kept"] and x0["parts"] == 0 and x0["seconds"] == 0, x0
    x = on["registration"][d]["relax"]
    assert x["parts_kept"] <= x["parts"] and x["seconds"] >= 0, x
    assert sum(x["flipped_by_region_size"].values()) == x["flipped_faces_before"], x
    assert on["registration"][d]["flipped_after"] <= off["registration"][d]["flipped_after"], d
PY
usage_error --register-relax sometimes
# --register-reembed: on by default, it reports what it did on each side and never leaves a side
# flipping more than with it off (which reports nothing).
register_e2 noreembed --register-reembed off
python3 - "$tmp/noreembed" "$tmp/start" <<'PY' || fail "report: --register-reembed wrong"
import json, sys
off = json.load(open(sys.argv[1] + "/report.json"))
on = json.load(open(sys.argv[2] + "/report.json"))
assert off["options"]["register_reembed"] is False, off["options"]
assert on["options"]["register_reembed"] is True, on["options"]
for d in ("m1_as_m2", "m2_as_m1"):
    x0 = off["registration"][d]["reembed"]
    assert not x0["kept"] and x0["parts"] == 0 and x0["seconds"] == 0, x0
    x = on["registration"][d]["reembed"]
    assert x["parts_kept"] <= x["parts"] and x["parts_curved"] <= x["parts"], x
    assert x["parts_injective"] + x["parts_curved"] <= x["parts"] and x["seconds"] >= 0, x
    assert x["flipped_faces_before"] == on["registration"][d]["relax"]["flipped_faces_after"] or not on["registration"][d]["relax"]["kept"], x
    assert on["registration"][d]["flipped_after"] <= off["registration"][d]["flipped_after"], d
PY
usage_error --register-reembed sometimes
# --register-polish: on by default, it reports what it did on each side, never leaves a side
# flipping more than with it off (which reports nothing) and never adds flipped faces.
register_e2 nopolish --register-polish off
python3 - "$tmp/nopolish" "$tmp/start" <<'PY' || fail "report: --register-polish wrong"
import json, sys
off = json.load(open(sys.argv[1] + "/report.json"))
on = json.load(open(sys.argv[2] + "/report.json"))
assert off["options"]["register_polish"] is False, off["options"]
assert on["options"]["register_polish"] is True, on["options"]
for d in ("m1_as_m2", "m2_as_m1"):
    x0 = off["registration"][d]["polish"]
    assert not x0["kept"] and x0["vertices_tried"] == 0 and x0["seconds"] == 0, x0
    x = on["registration"][d]["polish"]
    assert x["vertices_moved"] <= x["vertices_tried"] and x["seconds"] >= 0, x
    assert x["flipped_faces_after"] <= x["flipped_faces_before"], x
    if x["vertices_moved"] > 0:
        assert (x["flipped_faces_after"] + x["folded_faces_after"]
                < x["flipped_faces_before"] + x["folded_faces_before"]), x
    assert on["registration"][d]["flipped_after"] <= off["registration"][d]["flipped_after"], d
PY
usage_error --register-polish sometimes
register_e2 nountangle --register-untangle off
python3 - "$tmp/nountangle/report.json" <<'PY' || fail "report: --register-untangle off wrong"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["options"]["register_untangle"] is False, r["options"]
u = r["registration"]["m1_as_m2"]["untangle"]
assert not u["kept"] and u["regions"] == 0 and u["seconds"] == 0, u
PY
usage_error --register-start middle
# --register none: no registration in the report; paper mode's default is none.
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/noreg" --threads 1 --progress none --register none --iterations 1
[[ $(json_get "$tmp/noreg/report.json" '["options"]["register"]') == none ]] || fail "--register none not honoured"
json_get "$tmp/noreg/report.json" '["registration"]' >/dev/null 2>&1 && fail "--register none ran a registration"
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/paper" --threads 1 --progress none --mode paper --iterations 1
[[ $(json_get "$tmp/paper/report.json" '["options"]["register"]') == none ]] || fail "paper mode registered"
usage_error --register icp

# correspondences.csv: the landmarks first, then one line per added pair.
pairs=$(grep -vc '^#' "$out/correspondences.csv")
[[ $pairs == $(json_get "$out/report.json" '["constraints"]["total"]') ]] || fail "correspondences.csv has $pairs pairs"
head -20 "$out/correspondences.csv" | grep -v '^#' | head -16 | diff -q - <(grep -v '^#' "$e2/landmarks.csv" | sed 's/ *#.*//' | tr -d ' ' | head -16) >/dev/null ||
  fail "correspondences.csv does not start with the landmarks"

# Bad input: exit 3, the message names file and line, and nothing is written.
printf '0,0\n5,7000\n' >"$tmp/bad.csv"
expect_exit 3 "bad.csv: line 2" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$tmp/bad.csv" -o "$tmp/none" --progress none
[[ ! -e "$tmp/none" ]] || fail "failed map left $tmp/none behind"
printf '0,0\n0,1\n' >"$tmp/conflict.csv"
expect_exit 3 "line 1" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$tmp/conflict.csv" -o "$tmp/none" --progress none
expect_exit 3 "missing.off" "$lsmap" map "$tmp/missing.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/none"
[[ ! -e "$tmp/none" ]] || fail "failed map left $tmp/none behind"
# Bad usage: exit 2.
usage_error --mode slow
expect_exit 2 "" "$lsmap" map "$e2/m1.off"
expect_exit 2 "Laplacian" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/none" --laplacian nope
[[ ! -e "$tmp/none" ]] || fail "failed map left $tmp/none behind"

# morph: N frames, the first is M1 and the last M1'.
expect_exit 0 "" "$lsmap" morph "$e2/m1.off" "$out/m1_as_m2.obj" --frames 3 --out "$tmp/morph"
[[ $(ls "$tmp/morph" | wc -l) == 3 ]] || fail "morph wrote $(ls "$tmp/morph" | wc -l) frames, expected 3"
cmp -s "$tmp/morph/frame_002.obj" "$out/m1_as_m2.obj" || fail "last morph frame differs from M1'"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$tmp/tet.off"
expect_exit 3 "connectivity" "$lsmap" morph "$e2/m1.off" "$tmp/tet.off" --frames 3 --out "$tmp/morph2"

# eval: the tori share their grid, so identity is the true map; the error is small.
expect_exit 0 "" "$lsmap" eval "$out/m1_as_m2.obj" "$e2/m2.off" --gt identity --out "$tmp/eval.json"
python3 -c "
import json; r=json.load(open('$tmp/eval.json'))
assert r['evaluated'] == 1000 and 0 <= r['mean'] < 0.1, r['mean']
c = [f for t, f in r['curve']]; assert c == sorted(c) and c[-1] == 1.0
" || fail "eval: unexpected result"

# lsmesh: three counts, error falls, constraints reproduced.
expect_exit 0 "" "$lsmap" lsmesh "$e2/m1.off" -c 10,50,200 -o "$tmp/ls/m.obj" --report "$tmp/ls/r.json" --progress none
python3 -c "
import json; r=json.load(open('$tmp/ls/r.json'))
e=[x['vertex_error']['mean'] for x in r['runs']]; assert e[0] > e[1] > e[2], e
assert all(x['constrained_max_error'] < 1e-6 for x in r['runs'])
" || fail "lsmesh: errors do not fall or constraints not reproduced"
echo 5000 >"$tmp/ids_oor.txt"  # a regular file: FIFOs such as <(...) are refused (robustness row 37)
expect_exit 3 "line 1" "$lsmap" lsmesh "$e2/m1.off" -c "$tmp/ids_oor.txt" -o "$tmp/ls2.obj"

# Command-line habits (issue 14): --version, a suggestion for a mistyped command,
# examples in every --help, -q/-v, one progress bar that ends its line.
expect_exit 0 "" "$lsmap" --version
grep -q "^lsmap ." "$tmp/out" || fail "--version printed: $(cat "$tmp/out")"
expect_exit 2 "unknown command 'mpa' (did you mean 'map'?)" "$lsmap" mpa a.off b.off
for cmd in map transfer morph eval lsmesh render check pick; do
  "$lsmap" "$cmd" --help >"$tmp/help" 2>&1 || fail "$cmd --help exited $?"
  grep -q "^Examples:" "$tmp/help" && grep -q "^  lsmap $cmd " "$tmp/help" ||
    fail "$cmd --help has no example"
done
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/q" -q
[[ ! -s "$tmp/out" && ! -s "$tmp/err" ]] || fail "map -q printed: $(cat "$tmp/out" "$tmp/err")"
expect_exit 0 "" "$lsmap" -v map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/v" --progress none
grep -q "constraints per iteration: 16 " "$tmp/err" || fail "map -v: no per-iteration line: $(cat "$tmp/err")"
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/bar" --progress bar
# One line, redrawn in place (\r), ended by one newline before the summary on stdout.
[[ $(tr -cd '\n' <"$tmp/err" | wc -c) -eq 1 ]] || fail "progress bar: $(tr -cd '\n' <"$tmp/err" | wc -c) lines, expected 1"
[[ $(tr -cd '\r' <"$tmp/err" | wc -c) -gt 3 ]] || fail "progress bar was not redrawn in place"
tr '\r' '\n' <"$tmp/err" | grep -q "iteration 3/3 pair .*elapsed" || fail "progress bar lacks iteration 3/3"
tr '\r' '\n' <"$tmp/err" | grep -q "ETA" || fail "progress bar lacks an ETA"
grep -q "^lsmap map (fast" "$tmp/out" || fail "summary not on its own line: $(cat "$tmp/out")"

# Determinism (issue 14): byte-identical outputs at any --threads, run after run
# (twice at 1 thread, twice at 2, once at 4), with the default fast mode:
# guard, registration and all. Before the METIS orderings were serialized,
# every 2-thread run gave other last bits and, through the guard, other pairs.
for run in t1a t1b t2a t2b t4; do
  threads=${run:1:1}
  expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/det-$run" \
    --threads "$threads" --progress none
done
for f in m1_as_m2.obj m2_as_m1.obj correspondences.csv correspondences.json m1_to_m2.csv m2_to_m1.csv; do
  for run in t1b t2a t2b t4; do
    cmp -s "$tmp/det-t1a/$f" "$tmp/det-$run/$f" || fail "determinism: $f of $run differs from t1a"
  done
done
# --deterministic is kept for older scripts; it changes nothing in the outputs.
expect_exit 0 "" "$lsmap" map "$e2/m1.off" "$e2/m2.off" -l "$e2/landmarks.csv" -o "$tmp/det-flag" \
  --threads 2 --deterministic --progress none
cmp -s "$tmp/det-t1a/m1_as_m2.obj" "$tmp/det-flag/m1_as_m2.obj" || fail "--deterministic: M1' differs"

if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "map_test: all passed"
