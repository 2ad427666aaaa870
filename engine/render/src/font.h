#pragma once
// The built-in 5x7 bitmap font of compose.h (internal to lsmap::render).

#include <cstdint>

namespace lsmap::detail {

/// The seven rows of glyph `c` (top first); bit 4 of each row is the leftmost
/// column. Characters outside printable ASCII give the glyph of '?'.
const std::uint8_t* glyph(char c);

}  // namespace lsmap::detail
