#include "lsmap/register/correspondences.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/register/normal_search.h"
#include "lsmap/spatial/closest_point_triangle.h"

namespace lsmap {

Points vertex_normals(const Points& V, const Triangles& F) {
  Points N = Points::Zero(V.rows(), 3);
  for (Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Vec3 n = (b - a).cross(c - a);  // twice the area, times the unit normal
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  for (Index i = 0; i < N.rows(); ++i) {
    const Scalar len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

TargetSurface::TargetSurface(const Mesh& m, const SurfaceIndex& i, bool flip_normals)
    : mesh(&m), index(&i) {
  normals = vertex_normals(m.vertices(), m.faces());
  if (flip_normals) normals *= -1;
  const EdgeTopology topo = edges(m);
  Scalar total = 0;
  for (Index e = 0; e < topo.num_edges(); ++e)
    total += (m.vertex(topo.endpoints(e, 0)) - m.vertex(topo.endpoints(e, 1))).norm();
  mean_edge_length = topo.num_edges() > 0 ? total / topo.num_edges() : 0;
  faces_of_vertex = vertex_faces(m);
  face_centers.resize(m.num_faces(), 3);
  face_radii.resize(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Vec3 c =
        (m.vertex(m.faces()(f, 0)) + m.vertex(m.faces()(f, 1)) + m.vertex(m.faces()(f, 2))) / 3;
    Scalar r = 0;
    for (int k = 0; k < 3; ++k) r = std::max(r, (m.vertex(m.faces()(f, k)) - c).norm());
    face_centers.row(f) = c.transpose();
    face_radii[f] = r;
  }
  boundary_sides.assign(static_cast<std::size_t>(m.num_faces()), 0);
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index e = topo.face_edges(f, c);
      if (e >= 0 && topo.face_count[e] != 2)
        boundary_sides[static_cast<std::size_t>(f)] |= static_cast<std::uint8_t>(1u << c);
    }
}

Correspondences find_correspondences(const TargetSurface& target, const Points& P,
                                     const Points& normals, const CorrespondenceOptions& options,
                                     const std::vector<std::uint8_t>& flags, bool parallel,
                                     const Correspondences* previous) {
  const Index n = static_cast<Index>(P.rows());
  if (normals.rows() != n || (!flags.empty() && static_cast<Index>(flags.size()) != n))
    throw_input_error("find_correspondences", "",
                      "expected one normal (and flag) per position (" + std::to_string(n) + ")");
  Correspondences out;
  std::vector<SurfacePoint>& hits = out.hits;
  hits.resize(static_cast<std::size_t>(n));
  const bool bounded = previous != nullptr && static_cast<Index>(previous->hits.size()) == n;
  out.queried_at = bounded && previous->queried_at.rows() == n
                       ? previous->queried_at
                       : Points::Constant(n, 3, std::numeric_limits<Scalar>::quiet_NaN());
  const Scalar local_limit = options.local_search_edges * target.mean_edge_length;
  const Triangles& TF = target.mesh->faces();
  std::vector<std::uint8_t> exact(static_cast<std::size_t>(n), 0);
  auto query = [&](Index i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (!flags.empty() && (flags[s] & kSkipVertex)) return;  // no query: left out anyway
    const Vec3 q = P.row(i).transpose();
    const bool known = bounded && previous->hits[s].found();
    if (known && local_limit > 0 && (q - out.queried_at.row(i).transpose()).norm() < local_limit) {
      // Local re-projection onto the faces around the previous closest face.
      // The result is the smallest (distance, face) over the faces around f0's corners, so the
      // order of the visits does not matter: f0 first (most often the answer), each face once,
      // and a face whose bounding sphere lies beyond the best distance so far is skipped (it
      // cannot be closer; the margin covers the bound's round-off).
      SurfacePoint best;
      const Index f0 = previous->hits[s].face;
      std::array<Index, 48> seen;
      std::size_t seen_count = 0;
      auto visit = [&](Index f) {
        for (std::size_t k = 0; k < seen_count; ++k)
          if (seen[k] == f) return;
        if (seen_count < seen.size()) seen[seen_count++] = f;
        const Scalar bound =
            (q - target.face_centers.row(f).transpose()).norm() - target.face_radii[f];
        if (bound > best.distance * (1 + 1e-9) + 1e-12 * target.mean_edge_length) return;
        const TrianglePoint tp =
            closest_point_on_triangle(q, target.mesh->vertex(TF(f, 0)),
                                      target.mesh->vertex(TF(f, 1)), target.mesh->vertex(TF(f, 2)));
        const Scalar d = std::sqrt(tp.squared_distance);
        if (d < best.distance || (d == best.distance && f < best.face))
          best = {f, tp.weights, tp.point, d};
      };
      visit(f0);
      for (int c = 0; c < 3; ++c)
        for (Index f : target.faces_of_vertex.row(TF(f0, c))) visit(f);
      hits[s] = best;
      return;
    }
    Scalar radius = std::numeric_limits<Scalar>::infinity();
    if (known)
      radius = (q - previous->hits[s].point).norm() * (1 + 1e-9) + 1e-12 * target.mean_edge_length;
    hits[s] = target.index->closest_point(q, radius);
    // Round-off at the bound itself: fall back to the unbounded search.
    if (!hits[s].found() && std::isfinite(radius)) hits[s] = target.index->closest_point(q);
    out.queried_at.row(i) = q.transpose();
    exact[s] = 1;
  };
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, n, 256),
                      [&](const tbb::blocked_range<Index>& r) {
                        for (Index i = r.begin(); i < r.end(); ++i) query(i);
                      });
  } else {
    for (Index i = 0; i < n; ++i) query(i);
  }
  for (std::uint8_t e : exact) out.exact_queries += e;
  out.targets = P;
  out.accepted.assign(static_cast<std::size_t>(n), 0);
  const Scalar min_cos = std::cos(options.max_normal_angle_degrees * M_PI / 180);
  // 0 skipped / not found, 1 passed the normal test, 2 rejected by it, 3 on the boundary,
  // 4 rejected by it but replaced by a point along the normal (search_along_normal).
  std::vector<std::uint8_t> state(static_cast<std::size_t>(n), 0);
  auto classify = [&](Index i) {
    const std::size_t s = static_cast<std::size_t>(i);
    const SurfacePoint& h = hits[s];
    const std::uint8_t flag = flags.empty() ? 0 : flags[s];
    if (!h.found() || (flag & kSkipVertex)) return;
    if (options.reject_boundary && !(flag & kMayHitBoundary) &&
        on_target_boundary(target, h.face, h.weights)) {
      state[s] = 3;
      return;
    }
    const Vec3 ni = normals.row(i).transpose();
    if (ni.squaredNorm() > 0) {
      Vec3 nt = Vec3::Zero();
      for (int c = 0; c < 3; ++c)
        nt += h.weights[c] * target.normals.row(TF(h.face, c)).transpose();
      const Scalar len = nt.norm();
      if (len > 0 && ni.dot(nt) < min_cos * len) {
        // Rather than leave it to the shape term, look for its own sheet along its normal.
        if (options.normal_ray_search_edges > 0) {
          const SurfacePoint alt =
              search_along_normal(target, P.row(i).transpose(), ni, min_cos,
                                  options.normal_ray_search_edges * target.mean_edge_length);
          if (alt.found()) {
            hits[s] = alt;
            state[s] = 4;
            return;
          }
        }
        state[s] = 2;
        return;
      }
    }
    state[s] = 1;
  };
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, n, 2048),
                      [&](const tbb::blocked_range<Index>& r) {
                        for (Index i = r.begin(); i < r.end(); ++i) classify(i);
                      });
  } else {
    for (Index i = 0; i < n; ++i) classify(i);
  }
  std::vector<Scalar> d;
  d.reserve(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i)
    if (state[static_cast<std::size_t>(i)] == 1)
      d.push_back(hits[static_cast<std::size_t>(i)].distance);
  if (!d.empty()) {
    auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    out.median_distance = *mid;
  }
  Scalar limit = std::numeric_limits<Scalar>::infinity();
  if (options.outlier_factor > 0) {
    limit = std::max(options.outlier_factor * out.median_distance,
                     options.min_outlier_distance_edges * target.mean_edge_length);
  }
  Scalar sum = 0;
  Index used = 0;
  for (Index i = 0; i < n; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (state[s] == 2) ++out.rejected_normal;
    if (state[s] == 3) ++out.rejected_boundary;
    if (state[s] != 1 && state[s] != 4) continue;
    // A point found along the normal is on the vertex's own sheet, across a thin part from its
    // closest point: farther than the pairs around it by construction, so it gets a looser
    // distance test (measured: none at all let two pairs' GT error rise, see registration.md).
    if (hits[s].distance > (state[s] == 4 ? 3 * limit : limit)) {
      ++out.rejected_distance;
      continue;
    }
    out.accepted[s] = 1;
    out.targets.row(i) = hits[s].point.transpose();
    sum += hits[s].distance;
    ++used;
  }
  out.mean_accepted_distance = used > 0 ? sum / used : 0;
  return out;
}

CoveragePulls coverage_pulls(const TargetSurface& target, const std::vector<Index>& samples,
                             const SurfaceIndex& moving_index, const Points& moving_normals,
                             const CorrespondenceOptions& options, bool parallel) {
  const Mesh& moving = moving_index.mesh();
  const Index m = static_cast<Index>(samples.size());
  std::vector<SurfacePoint> hits(static_cast<std::size_t>(m));
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(m), 0);
  const Scalar min_cos = std::cos(options.max_normal_angle_degrees * M_PI / 180);
  const Triangles& MF = moving.faces();
  auto query = [&](Index k) {
    const std::size_t s = static_cast<std::size_t>(k);
    const Index t = samples[s];
    hits[s] = moving_index.closest_point(target.mesh->vertex(t));
    const SurfacePoint& h = hits[s];
    if (!h.found()) return;
    Vec3 nm = Vec3::Zero();
    for (int c = 0; c < 3; ++c) nm += h.weights[c] * moving_normals.row(MF(h.face, c)).transpose();
    const Vec3 nt = target.normals.row(t).transpose();
    const Scalar len = nm.norm();
    if (len > 0 && nt.squaredNorm() > 0 && nt.dot(nm) < min_cos * len) return;
    ok[s] = 1;
  };
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, m, 256),
                      [&](const tbb::blocked_range<Index>& r) {
                        for (Index k = r.begin(); k < r.end(); ++k) query(k);
                      });
  } else {
    for (Index k = 0; k < m; ++k) query(k);
  }
  std::vector<Scalar> d;
  for (Index k = 0; k < m; ++k)
    if (ok[static_cast<std::size_t>(k)]) d.push_back(hits[static_cast<std::size_t>(k)].distance);
  Scalar limit = std::numeric_limits<Scalar>::infinity();
  if (!d.empty() && options.outlier_factor > 0) {
    auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    limit = std::max(options.outlier_factor * *mid,
                     options.min_outlier_distance_edges * target.mean_edge_length);
  }
  CoveragePulls out;
  out.displacement = Points::Zero(moving.num_vertices(), 3);
  out.count.assign(static_cast<std::size_t>(moving.num_vertices()), 0);
  for (Index k = 0; k < m; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    if (!ok[s] || hits[s].distance > limit) continue;
    const SurfacePoint& h = hits[s];
    int best = 0;
    for (int c = 1; c < 3; ++c)
      if (h.weights[c] > h.weights[best]) best = c;
    const Index v = MF(h.face, best);
    out.displacement.row(v) += (target.mesh->vertex(samples[s]) - h.point).transpose();
    ++out.count[static_cast<std::size_t>(v)];
    ++out.accepted;
  }
  for (Index v = 0; v < moving.num_vertices(); ++v)
    if (out.count[static_cast<std::size_t>(v)] > 1)
      out.displacement.row(v) /= static_cast<Scalar>(out.count[static_cast<std::size_t>(v)]);
  return out;
}

}  // namespace lsmap
