#pragma once
/// @file side.h
/// The two sides of a mapping: M1 (mapped onto M2 as M1') and M2 (onto M1 as
/// M2'), and a pair of values indexed by them. In core, not in pairing or
/// pipeline, because plain per-side values (timings, counts, candidates) are
/// needed on every floor; the side's full state, MappingSide, lives in
/// lsmap/pairing/mapping_side.h, the lowest module that sees all of its parts.

#include <array>
#include <cstddef>

namespace lsmap {

/// A side of the mapping. Side::m1 maps M1 onto M2 (M1'), Side::m2 the reverse.
enum class Side { m1, m2 };

/// Both sides in order, for range-for loops.
inline constexpr std::array<Side, 2> kSides{Side::m1, Side::m2};

/// The other side.
constexpr Side other(Side s) { return s == Side::m1 ? Side::m2 : Side::m1; }

/// 0 for Side::m1, 1 for Side::m2 (the position in a std::array of both).
constexpr std::size_t side_index(Side s) { return s == Side::m1 ? 0 : 1; }

/// "m1" or "m2".
constexpr const char* to_string(Side s) { return s == Side::m1 ? "m1" : "m2"; }

/// One value per side, indexed by Side: `sides[Side::m1]`. An aggregate over a
/// std::array<T, 2> (`Sides<int> n{{1, 2}}`), so it holds move-only types too.
template <class T>
struct Sides {
  std::array<T, 2> items{};

  T& operator[](Side s) { return items[side_index(s)]; }
  const T& operator[](Side s) const { return items[side_index(s)]; }
  auto begin() { return items.begin(); }
  auto end() { return items.end(); }
  auto begin() const { return items.begin(); }
  auto end() const { return items.end(); }
};

}  // namespace lsmap
