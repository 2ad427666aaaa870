#include "lsmap/mesh/volume.h"

namespace lsmap {

Scalar signed_volume6(const Points& V, const Triangles& F) {
  const Vec3 c = V.colwise().mean().transpose();  // origin shift: less cancellation
  Scalar s = 0;
  for (Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)).transpose() - c, b = V.row(F(f, 1)).transpose() - c,
               d = V.row(F(f, 2)).transpose() - c;
    s += a.dot(b.cross(d));
  }
  return s;
}

}  // namespace lsmap
