#pragma once
/// @file volume.h
/// The signed volume a triangle mesh encloses, which tells its winding.

#include "lsmap/core/types.h"

namespace lsmap {

/// Six times the signed volume enclosed by the faces over these positions:
/// Σ p0 · (p1 × p2), with the positions shifted to their centroid first (less
/// cancellation). Positive for an outward-facing closed mesh, negative for an
/// inward-facing one; for an open mesh it still has the sign of the winding
/// seen from the centroid. Face indices are not checked (pass a Mesh's faces).
/// Never throws.
Scalar signed_volume6(const Points& positions, const Triangles& faces);

}  // namespace lsmap
