#include "lsmap/mesh/unit_frame.h"

#include <cmath>

#include "lsmap/core/error.h"

namespace lsmap {

Scalar UnitFrame::scale() const { return std::ldexp(1.0, exponent); }

Vec3 UnitFrame::to_unit(const Vec3& x) const {
  Vec3 y;
  for (int k = 0; k < 3; ++k) y[k] = std::ldexp(x[k] - center[k], -exponent);
  return y;
}

Points UnitFrame::to_unit(const Points& x) const {
  Points y(x.rows(), 3);
  for (Index i = 0; i < x.rows(); ++i) {
    for (int k = 0; k < 3; ++k) y(i, k) = std::ldexp(x(i, k) - center[k], -exponent);
  }
  return y;
}

Points UnitFrame::from_unit(const Points& x) const {
  Points y(x.rows(), 3);
  for (Index i = 0; i < x.rows(); ++i) {
    for (int k = 0; k < 3; ++k) y(i, k) = std::ldexp(x(i, k), exponent) + center[k];
  }
  return y;
}

Scalar stable_bbox_diagonal(const Points& v) {
  if (v.rows() == 0) return 0;
  // Halved first: max - min itself can overflow (-1e308 .. 1e308).
  const Vec3 half_extent = (v.colwise().maxCoeff() / 2 - v.colwise().minCoeff() / 2).transpose();
  return 2 * half_extent.stableNorm();
}

UnitFrame unit_frame_of(const Points& v, bool& ok) {
  UnitFrame f;
  const Scalar diagonal = stable_bbox_diagonal(v);
  ok = diagonal > 0 && std::isfinite(diagonal);
  if (!ok) return f;
  std::frexp(diagonal, &f.exponent);  // diagonal = m 2^exponent, m in [0.5, 1)
  const Vec3 mid = (v.colwise().maxCoeff() / 2 + v.colwise().minCoeff() / 2).transpose();
  Vec3 mid_unit;
  for (int k = 0; k < 3; ++k) mid_unit[k] = std::ldexp(mid[k], -f.exponent);
  if (mid_unit.stableNorm() > 1) f.center = mid;
  return f;
}

UnitFrame unit_frame(const Mesh& mesh) {
  bool ok = false;
  const UnitFrame f = unit_frame_of(mesh.vertices(), ok);
  if (ok) return f;
  if (std::isinf(stable_bbox_diagonal(mesh.vertices()))) {
    throw_input_error(mesh.source(), "",
                      "the bounding-box diagonal exceeds the largest double (about 1.8e308); "
                      "expected coordinates whose extent fits in double precision (scale the "
                      "mesh down)");
  }
  throw_input_error(mesh.source(), "",
                    "all vertices coincide (zero bounding box); expected a surface");
}

}  // namespace lsmap
