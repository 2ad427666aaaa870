#!/usr/bin/env bash
# cli.pick: `lsmap pick` from the outside: exit codes of bad calls, the URL line
# and --open-url-file, the API over curl, and a clean stop on SIGTERM and SIGINT.
# Usage: pick_cli_test.sh LSMAP REPO_DIR. Exit 77 (skip) without curl.
set -euo pipefail
lsmap="$1"
repo="$2"
m1="$repo/data/e2/m1.off"
m2="$repo/data/e2/m2.off"
command -v curl >/dev/null || { echo "cli.pick: SKIPPED: curl not found (run scripts/setup.sh)"; exit 77; }
tmp="$(mktemp -d)"
pid=""
cleanup() { [[ -n "$pid" ]] && kill "$pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "cli.pick: FAILED: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE ARGS...
  local want="$1"; shift
  set +e; "$lsmap" "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?; set -e
  [[ $got -eq $want ]] || fail "lsmap $* exited $got, expected $want: $(cat "$tmp/err")"
  echo "ok: lsmap $* -> $got"
}

expect_exit 2 pick "$m1"
expect_exit 2 pick "$m1" "$m2" --host 0.0.0.0
expect_exit 2 pick "$m1" "$m2" --port 70000
expect_exit 3 pick "$tmp/missing.off" "$m2"
grep -q "missing.off" "$tmp/err" || fail "the error names the missing mesh"
printf '0,0\n1,5000\n' >"$tmp/bad.csv"
expect_exit 3 pick "$m1" "$m2" --landmarks "$tmp/bad.csv"
grep -q "bad.csv" "$tmp/err" || fail "the error names the landmark file"

# start: the first stdout line is the URL, the URL file holds it too.
start() {
  "$lsmap" pick "$m1" "$m2" --landmarks "$repo/data/e2/landmarks.csv" --open-url-file "$tmp/url" \
    --save-dir "$tmp/saves" \
    --threads 2 >"$tmp/stdout" 2>"$tmp/stderr" &
  pid=$!
  # Up to 30 s for the whole first line (a loaded 2-core CI machine runs other tests beside it).
  for _ in $(seq 300); do
    [[ "$(wc -l <"$tmp/stdout")" -ge 1 ]] && break
    sleep 0.1
  done
  line="$(head -n1 "$tmp/stdout")"
  [[ "$line" =~ ^lsmap\ pick:\ serving\ (http://127\.0\.0\.1:[0-9]+/)\?token=([0-9a-f]{32})$ ]] ||
    fail "first line: '$line'"
  url="${BASH_REMATCH[1]}"
  token="${BASH_REMATCH[2]}"
  [[ "$(cat "$tmp/url")" == "${url}?token=$token" ]] || fail "--open-url-file holds $(cat "$tmp/url")"
}
stop_with() {  # stop_with SIGNAL
  kill -s "$1" "$pid"
  set +e; wait "$pid"; local rc=$?; set -e
  pid=""
  [[ $rc -eq 0 ]] || fail "exit code $rc after $1: $(cat "$tmp/stderr")"
  echo "ok: stopped by $1 with exit 0"
}

mkdir -p "$tmp/saves"
expect_exit 2 pick "$m1" "$m2" --save-dir "$tmp/no-such-folder"
expect_exit 2 pick "$m1" "$m2" --save ../up
start
code=$(curl -s -o /dev/null -w '%{http_code}' "${url}api/info")
[[ $code -eq 403 ]] || fail "GET /api/info without the token: HTTP $code, expected 403"
code=$(curl -s -o /dev/null -w '%{http_code}' "${url}api/info?token=$token")
[[ $code -eq 200 ]] || fail "GET /api/info?token=: HTTP $code"
curl() { command curl -H "X-Lsmap-Token: $token" "$@"; }
curl -sf "${url}api/info" >"$tmp/info.json" || fail "GET /api/info"
grep -q '"vertices":1000' "$tmp/info.json" || fail "info: $(head -c 300 "$tmp/info.json")"
grep -q '"vertex":' "$tmp/info.json" || fail "info holds the --landmarks pairs"
curl -sf "${url}api/mesh/2" -o "$tmp/m2.bin" || fail "GET /api/mesh/2"
[[ $(stat -c %s "$tmp/m2.bin") -eq $((16 + 12 * 1000 + 12 * 2000)) ]] || fail "mesh buffer size"
code=$(curl -s -o "$tmp/bake.json" -w '%{http_code}' -H 'Content-Type: application/json' \
  -d '{"pairs":[{"src":{"vertex":0},"dst":{"vertex":1}},{"src":{"vertex":0},"dst":{"vertex":2}}]}' "${url}api/bake")
[[ $code -eq 400 ]] || fail "conflicting landmarks: HTTP $code"
grep -q '"error"' "$tmp/bake.json" || fail "400 carries the message"
echo "ok: API over curl; conflicting landmarks -> 400: $(head -c 200 "$tmp/bake.json")"
# Saves: plain names into --save-dir only, no silent overwrite.
pairs='[{"src":{"vertex":0},"dst":{"vertex":0}}]'
for name in "$tmp/abs.json" "../up.json" "a/b.json" ".hidden.json"; do
  code=$(curl -s -o "$tmp/save.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    -d "{\"format\":\"json\",\"name\":\"$name\",\"pairs\":$pairs}" "${url}api/landmarks/save")
  [[ $code -eq 400 ]] || fail "save as '$name': HTTP $code: $(cat "$tmp/save.json")"
done
[[ ! -e $tmp/abs.json && ! -e $tmp/up.json ]] || fail "a save escaped --save-dir"
save_once() { curl -s -o "$tmp/save.json" -w '%{http_code}' -H 'Content-Type: application/json' \
  -d "{\"format\":\"csv\",\"name\":\"k\",\"pairs\":$pairs${1:-}}" "${url}api/landmarks/save"; }
[[ $(save_once) -eq 200 && -s $tmp/saves/k.csv ]] || fail "save k.csv: $(cat "$tmp/save.json")"
[[ $(save_once) -eq 409 ]] || fail "second save of k.csv: $(cat "$tmp/save.json")"
grep -q 'already exists' "$tmp/save.json" || fail "409 says why: $(cat "$tmp/save.json")"
[[ $(save_once ',"overwrite":true') -eq 200 ]] || fail "overwrite: $(cat "$tmp/save.json")"
echo "ok: token required, saves confined to --save-dir, no silent overwrite"
code=$(curl -s -o /dev/null -w '%{http_code}' -d 'x=1' "${url}api/quit")
[[ $code -eq 403 ]] || fail "form POST to /api/quit: HTTP $code, expected 403"
port="${url##*:}"; port="${port%/}"
expect_exit 2 pick "$m1" "$m2" --port "$port"
grep -q "cannot bind" "$tmp/err" || fail "a busy port is named: $(cat "$tmp/err")"
stop_with TERM

start
stop_with INT
echo "cli.pick: passed"
