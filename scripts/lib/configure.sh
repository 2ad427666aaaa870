# shellcheck shell=bash
# Sourced by scripts/profile_build.sh and scripts/sanitize.sh: the CMake
# configure step they share (not a script of its own).
#
# lsmap_configure_relwithdebinfo BUILD_DIR OPT [CMAKE_ARG...]
#   Configures the lsmap source tree (the folder above scripts/) into
#   BUILD_DIR as RelWithDebInfo with C and C++ flags "OPT -g -DNDEBUG" (NDEBUG
#   like Release, so the code paths are the ones users run), then the extra
#   CMake arguments, in order.
lsmap_configure_relwithdebinfo() {
  local build=$1 opt=$2
  shift 2
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
  cmake -S "$root" -B "$build" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="$opt -g -DNDEBUG" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt -g -DNDEBUG" \
    "$@"
}
