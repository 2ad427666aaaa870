#include "lsmap/metrics/map_metrics.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {
namespace {

Scalar triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

Scalar face_area(const Points& V, const Triangles& F, Index f) {
  return triangle_area(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                       V.row(F(f, 2)).transpose());
}

// The cap on the subdivision of one mapped face (32 x 32 = 1024 samples): a sliver stretched across
// the target is counted by at most that many samples, not by a runaway loop.
constexpr Index kMaxSubdivision = 32;

// Calls visit(u, v) for the centroids of the n x n regular subdivision of the
// barycentric triangle (u, v >= 0, u + v <= 1): n(n+1)/2 upright sub-triangles
// and n(n-1)/2 inverted ones, n² points of equal area share.
template <class Visit>
void subdivision_centroids(Index n, Visit&& visit) {
  const Scalar h = 1.0 / static_cast<Scalar>(n);
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; i + j < n; ++j) {
      visit((i + 1.0 / 3.0) * h, (j + 1.0 / 3.0) * h);
      if (i + j + 1 < n) visit((i + 2.0 / 3.0) * h, (j + 2.0 / 3.0) * h);
    }
  }
}

// Weighted quantile: the smallest value whose cumulative weight reaches p of the total.
Scalar weighted_quantile(const std::vector<std::pair<Scalar, Scalar>>& sorted, Scalar total,
                         Scalar p) {
  Scalar cumulative = 0;
  for (const auto& [value, weight] : sorted) {
    cumulative += weight;
    if (cumulative >= p * total) return value;
  }
  return sorted.back().first;
}

}  // namespace

std::vector<MeshPoint> dense_map(const Points& mapped, const SurfaceIndex& target_index) {
  const Mesh& target = target_index.mesh();
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "dense map: the target mesh has no faces");
  }
  return dense_map(target_index.closest_points(mapped), target);
}

std::vector<MeshPoint> dense_map(const std::vector<SurfacePoint>& closest, const Mesh& target) {
  std::vector<MeshPoint> out(closest.size());
  for (std::size_t i = 0; i < closest.size(); ++i) {
    if (!closest[i].found()) {
      // Only possible when every face of the target is degenerate and skipped.
      throw_input_error(target.source(), "row " + std::to_string(i),
                        "dense map: no closest point on the target surface");
    }
    out[i] = MeshPoint::on_face(target, closest[i].face, closest[i].weights);
  }
  return out;
}

Scalar coverage(const Mesh& mapped, const Mesh& target, const SurfaceIndex& target_index,
                Scalar density) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "coverage: the target mesh has no faces");
  }
  if (target_index.mesh().num_faces() != target.num_faces() ||
      target_index.mesh().num_vertices() != target.num_vertices()) {
    throw_input_error(target.source(), "",
                      "coverage: the surface index was built over a different mesh (" +
                          std::to_string(target_index.mesh().num_faces()) + " faces, expected " +
                          std::to_string(target.num_faces()) + ")");
  }
  if (!(density > 0) || !std::isfinite(density)) {
    throw UsageError("coverage: the sample density must be positive, got " +
                     std::to_string(density));
  }
  const Scalar target_area = target.area();
  if (!(target_area > 0)) {
    throw_input_error(target.source(), "", "coverage: the target mesh has zero area");
  }
  const Points& V = mapped.vertices();
  const Triangles& F = mapped.faces();
  const Points& TV = target.vertices();
  const Triangles& TF = target.faces();
  const Index nf = mapped.num_faces();
  const Scalar floor_area = 1e-3 * target_area / static_cast<Scalar>(target.num_faces());

  std::vector<std::atomic<unsigned char>> hit(static_cast<std::size_t>(target.num_faces()));
  for (auto& h : hit) h.store(0, std::memory_order_relaxed);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nf, 256), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) {
      const Vec3 a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                 c = V.row(F(f, 2)).transpose();
      // The subdivision follows the size of the target face where f lands.
      const SurfacePoint under = target_index.closest_point((a + b + c) / 3.0);
      if (!under.found()) continue;
      const Scalar local = std::max(face_area(TV, TF, under.face), floor_area);
      const Scalar ratio = density * triangle_area(a, b, c) / local;
      const Index n =
          std::clamp<Index>(static_cast<Index>(std::ceil(std::sqrt(ratio))), 1, kMaxSubdivision);
      if (n == 1) {
        hit[static_cast<std::size_t>(under.face)].store(1, std::memory_order_relaxed);
        continue;
      }
      // Every sample s of f has |s - centroid| <= r, so its closest point is
      // within under.distance + r: an exact bound that lets the BVH cull early.
      const Vec3 centroid = (a + b + c) / 3.0;
      const Scalar r =
          std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
      const Scalar bound = (under.distance + r) * (1 + 1e-9) + 1e-12;
      subdivision_centroids(n, [&](Scalar u, Scalar v) {
        const Vec3 q = u * a + v * b + (1 - u - v) * c;
        SurfacePoint s = target_index.closest_point(q, bound);
        if (!s.found()) s = target_index.closest_point(q);
        if (s.found()) hit[static_cast<std::size_t>(s.face)].store(1, std::memory_order_relaxed);
      });
    }
  });
  Scalar covered = 0;
  for (Index g = 0; g < target.num_faces(); ++g) {
    if (hit[static_cast<std::size_t>(g)].load(std::memory_order_relaxed)) {
      covered += face_area(TV, TF, g);
    }
  }
  return std::min<Scalar>(1, covered / target_area);
}

AreaDistortion area_distortion(const Mesh& source, const Points& mapped) {
  if (mapped.rows() != source.num_vertices()) {
    throw_input_error(source.source(), "mapped positions",
                      std::to_string(mapped.rows()) + " rows, expected one per vertex (" +
                          std::to_string(source.num_vertices()) + ")");
  }
  if (!mapped.allFinite()) {
    throw_input_error(source.source(), "mapped positions", "a coordinate is not finite");
  }
  const Points& V = source.vertices();
  const Triangles& F = source.faces();
  const Index nf = source.num_faces();
  Vector before(nf), after(nf);
  for (Index f = 0; f < nf; ++f) {
    before[f] = face_area(V, F, f);
    after[f] = face_area(mapped, F, f);
  }
  const Scalar total_before = before.sum(), total_after = after.sum();
  if (!(total_before > 0) || !(total_after > 0)) {
    throw_input_error(source.source(), "",
                      std::string("area distortion: the ") +
                          (total_before > 0 ? "mapped" : "source") + " mesh has zero area");
  }
  const Scalar normaliser = total_before / total_after;
  std::vector<std::pair<Scalar, Scalar>> ratios;  // (ratio, source-area weight)
  ratios.reserve(static_cast<std::size_t>(nf));
  for (Index f = 0; f < nf; ++f) {
    if (before[f] > 0) ratios.emplace_back(after[f] / before[f] * normaliser, before[f]);
  }
  std::sort(ratios.begin(), ratios.end());
  AreaDistortion out;
  out.p1 = weighted_quantile(ratios, total_before, 0.01);
  out.p50 = weighted_quantile(ratios, total_before, 0.50);
  out.p99 = weighted_quantile(ratios, total_before, 0.99);
  return out;
}

Scalar round_trip_error(const Mesh& m1, const Mesh& m2, const std::vector<MeshPoint>& map12,
                        const Points& m2_as_m1) {
  if (static_cast<Index>(map12.size()) != m1.num_vertices()) {
    throw_input_error(m1.source(), "map M1 -> M2",
                      std::to_string(map12.size()) + " points, expected one per vertex of M1 (" +
                          std::to_string(m1.num_vertices()) + ")");
  }
  if (m2_as_m1.rows() != m2.num_vertices()) {
    throw_input_error(m2.source(), "M2' positions",
                      std::to_string(m2_as_m1.rows()) + " rows, expected one per vertex of M2 (" +
                          std::to_string(m2.num_vertices()) + ")");
  }
  const Scalar area = m1.area();
  if (!(area > 0)) {
    throw_input_error(m1.source(), "", "round-trip error: M1 has zero area");
  }
  for (std::size_t v = 0; v < map12.size(); ++v) {
    const MeshPoint& p = map12[v];
    const bool face_ok = p.is_vertex() || p.face < m2.num_faces();
    const bool corners_ok = std::all_of(p.vertices.begin(), p.vertices.end(),
                                        [&](Index c) { return c >= 0 && c < m2.num_vertices(); });
    if (!face_ok || !corners_ok) {
      throw_input_error(m1.source(), "map M1 -> M2, vertex " + std::to_string(v),
                        "its point is out of range on M2 (" + std::to_string(m2.num_faces()) +
                            " faces, " + std::to_string(m2.num_vertices()) + " vertices)");
    }
  }
  std::vector<char> referenced(static_cast<std::size_t>(m1.num_vertices()), 0);
  for (Index f = 0; f < m1.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) referenced[static_cast<std::size_t>(m1.faces()(f, c))] = 1;
  }
  Scalar sum = 0;
  Index count = 0;
  for (Index v = 0; v < m1.num_vertices(); ++v) {
    if (!referenced[static_cast<std::size_t>(v)]) continue;
    sum += (map12[static_cast<std::size_t>(v)].position(m2_as_m1) - m1.vertex(v)).norm();
    ++count;
  }
  return count > 0 ? sum / static_cast<Scalar>(count) / std::sqrt(area) : 0;
}

}  // namespace lsmap
