#pragma once
/// @file normal_search.h
/// A target point on the moving vertex's own sheet, searched along its normal: the data term's
/// fallback when the closest point faces the other way (the opposite sheet of a thin part).

#include "lsmap/register/correspondences.h"

namespace lsmap {

/// True if the point with barycentric weights `w` on the target's face `f` lies on one of the
/// face's boundary sides (TargetSurface::boundary_sides). Throws nothing; f must be a face.
bool on_target_boundary(const TargetSurface& target, Index f, const Vec3& w);

/// The nearest point on the target along the line q ± t·n, 0 ≤ t ≤ reach, whose interpolated
/// target normal is within the normal test of n (n·n_t ≥ min_cos·|n_t|) and that is not on the
/// target's boundary. Each way it passes through up to four hits that fail the test (the near
/// wall of a thin part, when q lies outside it). `distance` of the answer is t; not found()
/// when there is none. n must be a unit vector. Throws nothing; thread-safe.
SurfacePoint search_along_normal(const TargetSurface& target, const Vec3& q, const Vec3& n,
                                 Scalar min_cos, Scalar reach);

}  // namespace lsmap
