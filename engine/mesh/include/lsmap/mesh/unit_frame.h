#pragma once
/// @file unit_frame.h
/// The frame in which the pipeline computes (issue 15): a mesh's coordinates
/// scaled to a bounding-box diagonal in [0.5, 1), so that coordinates of any
/// finite size (1e-200, 1e150, 1e307) neither overflow nor underflow in
/// squared lengths, areas and cotangents.

#include <string>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// x -> (x - center) / 2^exponent, and back. The scale is a power of two, so
/// scaling is exact (no rounding, barring subnormal results): a mesh near the
/// origin computes bit for bit as it did unscaled. `center` is zero unless
/// the bounding box lies farther from the origin than its diagonal, where the
/// translation keeps the digits that the offset would otherwise eat.
struct UnitFrame {
  Vec3 center = Vec3::Zero();
  int exponent = 0;  ///< the scale is 2^exponent

  /// The scale 2^exponent (may overflow to inf only for exponent > 1023).
  Scalar scale() const;
  /// One point, or every row, into the unit frame.
  Vec3 to_unit(const Vec3& x) const;
  Points to_unit(const Points& x) const;
  /// Rows from the unit frame back into the mesh's units (may overflow to
  /// inf; check with allFinite()).
  Points from_unit(const Points& x) const;
};

/// The bounding-box diagonal computed without overflow or underflow of the
/// squares (Eigen's stableNorm of the halved extent); inf only when the
/// diagonal itself exceeds the largest double. 0 for an empty mesh.
Scalar stable_bbox_diagonal(const Points& vertices);

/// The unit frame of a set of points; `ok` is false (and the frame the
/// identity) when the diagonal is 0 or not finite.
UnitFrame unit_frame_of(const Points& vertices, bool& ok);

/// The unit frame of `mesh`.
/// @throws InputError naming mesh.source() when all vertices coincide (zero
///   bounding box) or the bounding-box diagonal exceeds the largest double.
UnitFrame unit_frame(const Mesh& mesh);

}  // namespace lsmap
