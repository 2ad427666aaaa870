#pragma once
/// @file closest_point_triangle.h
/// Exact (double precision) closest point on one triangle.

#include "lsmap/core/types.h"

namespace lsmap {

/// Closest point on triangle (a, b, c) to p, with barycentric weights w such
/// that point = w[0] a + w[1] b + w[2] c, w >= 0, sum 1. Degenerate triangles
/// (collinear or coincident corners) are handled: the closest point on their
/// edges is returned.
struct TrianglePoint {
  Vec3 point;
  Vec3 weights;
  Scalar squared_distance;
};

/// Computes the closest point on triangle (a, b, c) to p in double precision.
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace lsmap
