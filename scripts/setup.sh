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
  libcgal-demo
  # scripts/fuzz.sh: clang with libFuzzer and its sanitizer runtimes, and
  # assimp's test models (malformed and format-edge-case meshes) as seeds.
  clang libclang-rt-14-dev assimp-testmodels
)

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
echo "setup: done (CGAL meshes in $cgal_dir/data/meshes)"
