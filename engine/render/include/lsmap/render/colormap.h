#pragma once
/// @file colormap.h
/// Colours for scalar fields and labels: a perceptual colormap and distinct colours.

#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/render/image.h"

namespace lsmap {

/// Colours in linear [0, 1] floating point (r, g, b); converted to Rgb at the end.
using Color = Vec3;

/// The viridis colormap (perceptually uniform, monotone in lightness, readable in
/// grey and by colour-blind viewers), as piecewise-linear interpolation between
/// nine control points taken from the published table. `t` is clamped to [0, 1];
/// NaN maps to grey.
Color viridis(Scalar t);

/// Colour of `value` on a colormap spanning [lo, hi] (viridis; lo == hi maps
/// everything to the middle of the map).
Color colormap_value(Scalar value, Scalar lo, Scalar hi);

/// How values are placed on the colormap: linearly or logarithmically between
/// lo and hi. Values outside [lo, hi] get the end colours (they are clipped).
struct ColorScale {
  Scalar lo = 0, hi = 1;
  bool log = false;  ///< logarithmic: needs 0 < lo < hi (see make_color_scale())
  /// Position of `value` on the map in [0, 1] (clamped; NaN stays NaN; on a
  /// log scale values <= 0 go to 0). lo == hi maps everything to 0.5.
  Scalar position(Scalar value) const;
  /// The value at position t in [0, 1] (the inverse of position()).
  Scalar value_at(Scalar t) const;
  /// viridis(position(value)).
  Color color(Scalar value) const;
};

/// The p-th percentile (0..100) of the finite entries of `values`, linearly
/// interpolated between order statistics (p = 0: minimum, 100: maximum).
/// Returns NaN when there is no finite entry.
Scalar percentile(std::vector<Scalar> values, Scalar p);

/// A scale for data `values` (non-finite entries are ignored): lo = the finite
/// minimum (0 when `from_zero`), hi = their `clip_percentile`-th percentile
/// (100: the maximum). For `log`, lo becomes the smallest positive value (or
/// hi / 1000 if that is smaller than hi / 1e6 or there is none). A degenerate
/// range (hi <= lo) is widened so that hi > lo.
ColorScale make_color_scale(const std::vector<Scalar>& values, Scalar clip_percentile, bool log,
                            bool from_zero);

/// A distinct, saturated colour for label `i` (Voronoi cells, components):
/// hues step by the golden angle, with alternating lightness, so neighbouring
/// labels differ strongly. Deterministic.
Color label_color(Index i);

/// Rounds a [0, 1] colour to 8 bits (values are clamped).
Rgb to_rgb(const Color& c);

/// Relative luminance (Rec. 709 weights) of an sRGB colour in [0, 1].
Scalar luminance(const Color& c);

}  // namespace lsmap
