#include "lsmap/spatial/closest_point_triangle.h"

#include <algorithm>

namespace lsmap {
namespace {

// Closest point on segment [a, b] to p as the weight t of b (point = (1-t) a + t b).
Scalar segment_parameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const Scalar len2 = ab.squaredNorm();
  if (len2 <= 0) return 0;
  return std::clamp((p - a).dot(ab) / len2, Scalar(0), Scalar(1));
}

// The closest point to p on the edges of (a, b, c) that `edges` selects: bit e
// for the edge from corner e to corner e + 1 (ab, bc, ca). Ties keep the
// earlier candidate, corner a (on ab and ca) first.
TrianglePoint on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                       unsigned edges = 7) {
  TrianglePoint best{a, Vec3(1, 0, 0), (p - a).squaredNorm()};
  bool have = (edges & 5u) != 0;  // a is a candidate only as a point of ab or ca
  const Vec3* corner[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    if (((edges >> e) & 1u) == 0) continue;
    const int i = e, j = (e + 1) % 3;
    const Scalar t = segment_parameter(p, *corner[i], *corner[j]);
    const Vec3 q = (1 - t) * *corner[i] + t * *corner[j];
    const Scalar d2 = (p - q).squaredNorm();
    if (!have || d2 < best.squared_distance) {
      have = true;
      Vec3 w = Vec3::Zero();
      w[i] = 1 - t;
      w[j] = t;
      best = {q, w, d2};
    }
  }
  return best;
}

}  // namespace

TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                        const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = ab.cross(ac);
  const Scalar n2 = n.squaredNorm();
  // Degenerate triangle: relative area test, then fall back to the edges.
  if (n2 <= 1e-30 * ab.squaredNorm() * ac.squaredNorm() || n2 == 0) return on_edges(p, a, b, c);
  // Project p onto the plane and express it in barycentric coordinates.
  const Vec3 ap = p - a;
  const Scalar v = ap.cross(ac).dot(n) / n2;  // weight of b
  const Scalar w = ab.cross(ap).dot(n) / n2;  // weight of c
  const Scalar u = 1 - v - w;
  if (u >= 0 && v >= 0 && w >= 0) {
    const Vec3 q = u * a + v * b + w * c;
    return {q, Vec3(u, v, w), (p - q).squaredNorm()};
  }
  // Outside: the closest point is on the boundary, on an edge whose opposite
  // corner's weight is negative. (If it were inside edge bc, or at corner b or
  // c with p beyond bc, p would lie beyond bc: u < 0; likewise for the others.
  // A corner is closest only from outside an edge through it.) So only those
  // edges are measured: one or two instead of three.
  const unsigned edges = (w < 0 ? 1u : 0u) | (u < 0 ? 2u : 0u) | (v < 0 ? 4u : 0u);
  return on_edges(p, a, b, c, edges);
}

}  // namespace lsmap
