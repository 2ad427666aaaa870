#include "lsmap/register/normal_search.h"

#include <algorithm>

namespace lsmap {

bool on_target_boundary(const TargetSurface& t, Index f, const Vec3& w) {
  const std::uint8_t sides = t.boundary_sides[static_cast<std::size_t>(f)];
  if (sides == 0) return false;
  constexpr Scalar eps = 1e-9;
  // Side c joins corners c and c+1: the point is on it when the third corner's weight is 0.
  for (int c = 0; c < 3; ++c)
    if ((sides >> c & 1u) && w[(c + 2) % 3] <= eps) return true;
  return false;
}

SurfacePoint search_along_normal(const TargetSurface& target, const Vec3& q, const Vec3& n,
                                 Scalar min_cos, Scalar reach) {
  SurfacePoint best;
  const Triangles& TF = target.mesh->faces();
  constexpr int kMaxHitsEachWay = 4;
  for (const Scalar sign : {Scalar(1), Scalar(-1)}) {
    const Vec3 dir = sign * n;
    Scalar t0 = 0;
    for (int k = 0; k < kMaxHitsEachWay; ++k) {
      const RayHit h = target.index->intersect(q, dir, t0, std::min(reach, best.distance));
      if (!h.hit()) break;
      Vec3 nt = Vec3::Zero();
      for (int c = 0; c < 3; ++c)
        nt += h.weights[c] * target.normals.row(TF(h.face, c)).transpose();
      const Scalar len = nt.norm();
      if (len > 0 && n.dot(nt) >= min_cos * len && !on_target_boundary(target, h.face, h.weights)) {
        best = {h.face, h.weights, q + h.t * dir, h.t};
        break;
      }
      // Past this hit (a relative step, so a hit at t = 0 is not found again).
      t0 = h.t + 1e-9 * (1 + reach);
    }
  }
  return best;
}

}  // namespace lsmap
