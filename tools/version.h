#pragma once
/// @file version.h
/// The version of this lsmap build: `git describe --always --dirty --tags` of
/// the source tree at build time, or the CMake project version where the source
/// is not a git checkout (tools/version.cmake writes version.cpp).

namespace lsmap::cli {

/// E.g. "55e855b-dirty", "v0.1.0-3-g55e855b" or "0.1.0".
const char* lsmap_version();

}  // namespace lsmap::cli
