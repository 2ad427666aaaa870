#pragma once
/// @file colormap.h
/// Colours for scalar fields and labels: a perceptual colormap and distinct colours.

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

/// A distinct, saturated colour for label `i` (Voronoi cells, components):
/// hues step by the golden angle, with alternating lightness, so neighbouring
/// labels differ strongly. Deterministic.
Color label_color(Index i);

/// Rounds a [0, 1] colour to 8 bits (values are clamped).
Rgb to_rgb(const Color& c);

/// Relative luminance (Rec. 709 weights) of an sRGB colour in [0, 1].
Scalar luminance(const Color& c);

}  // namespace lsmap
