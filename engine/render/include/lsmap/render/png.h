#pragma once
/// @file png.h
/// PNG encoding in memory (libpng). Files are written by the caller.

#include <cstdint>
#include <vector>

#include "lsmap/render/image.h"

namespace lsmap {

/// Encodes `image` as an 8-bit RGB, non-interlaced PNG, fully in memory. The
/// bytes depend only on the pixels (no time stamp or other varying chunk).
/// Throws UsageError for an empty image and NumericalError if libpng fails.
std::vector<unsigned char> encode_png(const Image& image);

}  // namespace lsmap
