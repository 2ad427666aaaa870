#!/usr/bin/env bash
# Installs everything lsmap needs on a bare Debian 12 machine (run as root, or
# with sudo available), and unpacks CGAL's demo meshes into .cache/cgal-data.
# Idempotent: does nothing that is already done.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake pkg-config
  libsuitesparse-dev libmetis-dev libopenblas-dev
  libeigen3-dev libtbb-dev libembree-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libpng-dev
  # figures: text through FreeType with DejaVu Sans (engine/render, tools/figure_support.h)
  libfreetype-dev fonts-dejavu-core
  libcgal-demo
  # scripts/fuzz.sh: clang with libFuzzer and its sanitizer runtimes, and
  # assimp's test models (malformed and format-edge-case meshes) as seeds.
  clang libclang-rt-14-dev assimp-testmodels
  # lsmap pick (docs/picker.md): cpp-httplib for the server; Debian's Chromium
  # and curl for its tests (three.js and playwright-core come from npm below).
  libcpp-httplib-dev chromium curl
)
# Node.js and npm: Debian's, unless a node with npm is already there (some
# machines carry a newer Node.js whose package provides npm and conflicts with
# Debian's npm package).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# CGAL's data set (cow.off is the thesis' cow, armadillo.off, hand.off, ...).
cgal_archive=/usr/share/doc/libcgal-dev/data.tar.gz
cgal_dir="$here/.cache/cgal-data"
if [[ ! -f "$cgal_dir/data/meshes/cow.off" ]]; then
  mkdir -p "$cgal_dir"
  tar xzf "$cgal_archive" -C "$cgal_dir"
fi
# three.js (bundled into lsmap at build time) and playwright-core (the browser
# test) from the npm registry, at the versions of tools/pick/web/package-lock.json.
web="$here/tools/pick/web"
if [[ ! -f "$web/node_modules/three/package.json" || ! -f "$web/node_modules/playwright-core/package.json" ]]; then
  echo "setup: npm ci in tools/pick/web"
  # Fatal, so that CI never passes with the browser test skipped. With
  # LSMAP_SKIP_NPM=1 (no registry) lsmap still builds, its picker page says
  # three.js is missing and ctest reports cli.pick_browser as skipped.
  if [[ "${LSMAP_SKIP_NPM:-0}" == 1 ]]; then
    echo "setup: LSMAP_SKIP_NPM=1: lsmap pick will not bundle three.js" >&2
  else
    (cd "$web" && npm ci --no-audit --no-fund) ||
      { echo "setup: npm ci failed in tools/pick/web (set LSMAP_SKIP_NPM=1 to build without three.js)" >&2; exit 1; }
  fi
fi
echo "setup: done (CGAL meshes in $cgal_dir/data/meshes)"
