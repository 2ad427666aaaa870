// Pointwise transfer: closest point on the mapped source, barycentric interpolation.
#include "lsmap/transfer/pointwise_transfer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "lsmap/core/error.h"

namespace lsmap {

struct PointwiseTransfer::Impl {
  Mesh source;
  Mesh target;
  PointwiseOptions options;
  SurfaceIndex index;
  PointwiseMatch match;
  Impl(const Mesh& s, const Mesh& t, const PointwiseOptions& o)
      : source(s), target(t), options(o), index(source) {}
};

namespace {

/// Unclamped barycentric coordinates of q projected onto the plane of (a, b, c).
Vec3 plane_barycentric(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e0 = b - a, e1 = c - a, d = q - a;
  const Scalar d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
  const Scalar d20 = d.dot(e0), d21 = d.dot(e1);
  const Scalar den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const Scalar v = (d11 * d20 - d01 * d21) / den;
  const Scalar w = (d00 * d21 - d01 * d20) / den;
  return Vec3(1 - v - w, v, w);
}

}  // namespace

PointwiseTransfer::PointwiseTransfer(const Mesh& source_mapped, const Mesh& target,
                                     const PointwiseOptions& options) {
  if (source_mapped.num_faces() == 0) {
    throw_input_error(source_mapped.source(), "", "the mapped source has no faces");
  }
  impl_ = std::make_unique<Impl>(source_mapped, target, options);
  PointwiseMatch& m = impl_->match;
  const Scalar frac = options.max_distance_fraction;
  m.max_distance = std::isfinite(frac) ? frac * impl_->source.bbox_diagonal()
                                       : std::numeric_limits<Scalar>::infinity();
  m.points = impl_->index.closest_points(impl_->target.vertices(), m.max_distance);
  for (Index v = 0; v < impl_->target.num_vertices(); ++v)
    if (!m.points[static_cast<size_t>(v)].found()) m.unmatched.push_back(v);
}

PointwiseTransfer::~PointwiseTransfer() = default;
PointwiseTransfer::PointwiseTransfer(PointwiseTransfer&&) noexcept = default;
PointwiseTransfer& PointwiseTransfer::operator=(PointwiseTransfer&&) noexcept = default;

const PointwiseMatch& PointwiseTransfer::match() const { return impl_->match; }
const Mesh& PointwiseTransfer::source() const { return impl_->source; }
const Mesh& PointwiseTransfer::target() const { return impl_->target; }

Matrix PointwiseTransfer::transfer(const Matrix& f) const {
  const Mesh& src = impl_->source;
  if (f.rows() != src.num_vertices()) {
    throw UsageError("pointwise transfer: the field has " + std::to_string(f.rows()) +
                     " rows, expected one per source vertex (" +
                     std::to_string(src.num_vertices()) + ")");
  }
  const Index n = impl_->target.num_vertices();
  Matrix g(n, f.cols());
  const Triangles& F = src.faces();
  tbb::parallel_for(Index{0}, n, [&](Index v) {
    const SurfacePoint& p = impl_->match.points[static_cast<size_t>(v)];
    if (!p.found()) {
      g.row(v).setConstant(impl_->options.fill);
      return;
    }
    g.row(v) = p.weights[0] * f.row(F(p.face, 0)) + p.weights[1] * f.row(F(p.face, 1)) +
               p.weights[2] * f.row(F(p.face, 2));
  });
  return g;
}

CornerUVs PointwiseTransfer::transfer_corner_uvs() const {
  const Mesh& src = impl_->source;
  const Mesh& tgt = impl_->target;
  const CornerUVs& cu = src.corner_uvs();
  if (cu.empty()) throw UsageError("pointwise transfer: the source has no corner UVs");
  const Triangles& SF = src.faces();
  const Triangles& TF = tgt.faces();
  const Index nf = tgt.num_faces();
  // Chart face of each target face: the source face closest to its centroid.
  Points centroids(nf, 3);
  for (Index f = 0; f < nf; ++f)
    centroids.row(f) = (tgt.vertices().row(TF(f, 0)) + tgt.vertices().row(TF(f, 1)) +
                        tgt.vertices().row(TF(f, 2))) /
                       3.0;
  const std::vector<SurfacePoint> home =
      impl_->index.closest_points(centroids, impl_->match.max_distance);
  auto uv_on = [&](Index s, const Vec3& w) -> Vec2 {
    Vec2 uv = Vec2::Zero();
    for (int c = 0; c < 3; ++c) uv += w[c] * cu.uv.row(cu.faces(s, c)).transpose();
    return uv;
  };
  const Scalar fill = impl_->options.fill;
  std::vector<Vec2> corner(static_cast<size_t>(3 * nf), Vec2(fill, fill));
  tbb::parallel_for(Index{0}, nf, [&](Index f) {
    const SurfacePoint& h = home[static_cast<size_t>(f)];
    for (int c = 0; c < 3; ++c) {
      const Index v = TF(f, c);
      const SurfacePoint& p = impl_->match.points[static_cast<size_t>(v)];
      Vec2 uv(fill, fill);
      if (p.found()) uv = uv_on(p.face, p.weights);
      if (h.found() && p.face != h.face) {
        // Extrapolate in the chart of the face's home triangle; keep the
        // interpolated value unless a seam lies between (a jump of more than
        // twice the home triangle's UV size).
        const Vec3 w = plane_barycentric(tgt.vertex(v), src.vertex(SF(h.face, 0)),
                                         src.vertex(SF(h.face, 1)), src.vertex(SF(h.face, 2)));
        const Vec2 uv_h = uv_on(h.face, w);
        Scalar size = 0;
        for (int k = 0; k < 3; ++k)
          size = std::max(
              size,
              (cu.uv.row(cu.faces(h.face, k)) - cu.uv.row(cu.faces(h.face, (k + 1) % 3))).norm());
        if (!p.found() || (size > 0 && (uv - uv_h).norm() > 2 * size)) uv = uv_h;
      }
      corner[static_cast<size_t>(3 * f + c)] = uv;
    }
  });
  // One UV row per distinct value (NaN fills stay distinct per corner).
  CornerUVs out;
  out.faces.resize(nf, 3);
  std::map<std::pair<Scalar, Scalar>, Index> ids;
  std::vector<Vec2> rows;
  for (Index i = 0; i < 3 * nf; ++i) {
    const Vec2& uv = corner[static_cast<size_t>(i)];
    Index id;
    if (!uv.allFinite()) {
      id = static_cast<Index>(rows.size());
      rows.push_back(uv);
    } else {
      auto [it, inserted] = ids.try_emplace({uv[0], uv[1]}, static_cast<Index>(rows.size()));
      if (inserted) rows.push_back(uv);
      id = it->second;
    }
    out.faces(i / 3, i % 3) = id;
  }
  out.uv.resize(static_cast<Index>(rows.size()), 2);
  for (size_t i = 0; i < rows.size(); ++i) out.uv.row(static_cast<Index>(i)) = rows[i].transpose();
  return out;
}

Points vertex_normals(const Mesh& mesh) {
  Points n = Points::Zero(mesh.num_vertices(), 3);
  const Triangles& F = mesh.faces();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 a = mesh.vertex(F(f, 0)), b = mesh.vertex(F(f, 1)), c = mesh.vertex(F(f, 2));
    const Vec3 fn = (b - a).cross(c - a);  // twice the area times the unit normal
    for (int k = 0; k < 3; ++k) n.row(F(f, k)) += fn.transpose();
  }
  for (Index v = 0; v < n.rows(); ++v) {
    const Scalar len = n.row(v).norm();
    if (len > 0 && std::isfinite(len))
      n.row(v) /= len;
    else
      n.row(v) = Vec3(0, 0, 1).transpose();
  }
  return n;
}

Points renormalize(const Points& normals, const Points& fallback) {
  Points out = normals;
  for (Index v = 0; v < out.rows(); ++v) {
    const Scalar len = out.row(v).norm();
    if (len > 0 && std::isfinite(len))
      out.row(v) /= len;
    else
      out.row(v) = fallback.row(v);
  }
  return out;
}

}  // namespace lsmap
