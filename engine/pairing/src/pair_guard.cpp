#include "lsmap/pairing/pair_guard.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/mesh/geodesic.h"

namespace lsmap {
namespace {

constexpr Scalar kInfinity = std::numeric_limits<Scalar>::infinity();

// The vertex a landmark's distances are measured from, checked against its mesh.
Index source_vertex(const Mesh& mesh, const MeshPoint& p, std::size_t landmark) {
  const bool face_ok = p.is_vertex() || (p.face >= 0 && p.face < mesh.num_faces());
  const Index v = p.nearest_vertex();
  if (!face_ok || v < 0 || v >= mesh.num_vertices()) {
    throw_input_error(mesh.source(), "landmark " + std::to_string(landmark),
                      "its point is out of range (the mesh has " +
                          std::to_string(mesh.num_vertices()) + " vertices, " +
                          std::to_string(mesh.num_faces()) + " faces)");
  }
  return v;
}

// Indices of the `m` smallest of row[0..k), appended to `out`.
void nearest_of(const float* row, Index k, Index m, std::array<Index, 64>& scratch, Index& count) {
  // k is small (tens): a partial selection sort is cheaper than anything clever.
  std::array<Index, 64> order{};
  Index taken = 0;
  for (Index j = 0; j < m; ++j) {
    Index best = -1;
    for (Index i = 0; i < k; ++i) {
      if (std::find(order.begin(), order.begin() + taken, i) != order.begin() + taken) continue;
      if (best < 0 || row[i] < row[best]) best = i;
    }
    order[static_cast<std::size_t>(taken++)] = best;
    if (std::find(scratch.begin(), scratch.begin() + count, best) == scratch.begin() + count) {
      scratch[static_cast<std::size_t>(count++)] = best;
    }
  }
}

}  // namespace

PairGuard::PairGuard(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                     const PairGuardOptions& options)
    : options_(options) {
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance)) {
    throw UsageError("pair guard: the tolerance must be positive and finite, got " +
                     std::to_string(options.tolerance));
  }
  if (!(options.relative >= 0) || !std::isfinite(options.relative)) {
    throw UsageError("pair guard: the relative allowance must be >= 0, got " +
                     std::to_string(options.relative));
  }
  if (options.nearest < 1) {
    throw UsageError("pair guard: nearest must be >= 1, got " + std::to_string(options.nearest));
  }
  if (landmarks.empty()) {
    throw_input_error(m1.source(), "landmarks", "the pair guard needs at least one landmark");
  }
  const Scalar area1 = m1.area(), area2 = m2.area();
  if (!(area1 > 0)) throw_input_error(m1.source(), "", "pair guard: the mesh has zero area");
  if (!(area2 > 0)) throw_input_error(m2.source(), "", "pair guard: the mesh has zero area");

  k_ = static_cast<Index>(landmarks.size());
  n1_ = m1.num_vertices();
  n2_ = m2.num_vertices();
  std::vector<Index> sources1(landmarks.size()), sources2(landmarks.size());
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    sources1[i] = source_vertex(m1, landmarks[i].src, i);
    sources2[i] = source_vertex(m2, landmarks[i].dst, i);
  }
  d1_.assign(static_cast<std::size_t>(n1_ * k_), 0.0f);
  d2_.assign(static_cast<std::size_t>(n2_ * k_), 0.0f);
  const EdgeGraphGeodesics g1(m1), g2(m2);
  const Scalar scale1 = 1 / std::sqrt(area1), scale2 = 1 / std::sqrt(area2);
  // One full Dijkstra per landmark and mesh: 2k independent tasks.
  auto run = [&](Index task) {
    const bool first = task < k_;
    const Index i = first ? task : task - k_;
    const Vector d = first ? g1.distances_from(sources1[static_cast<std::size_t>(i)])
                           : g2.distances_from(sources2[static_cast<std::size_t>(i)]);
    std::vector<float>& out = first ? d1_ : d2_;
    const Scalar scale = first ? scale1 : scale2;
    for (Index v = 0; v < d.size(); ++v) {
      out[static_cast<std::size_t>(v * k_ + i)] = static_cast<float>(d[v] * scale);
    }
  };
  if (options.parallel) {
    tbb::parallel_for(Index(0), 2 * k_, run);
  } else {
    for (Index t = 0; t < 2 * k_; ++t) run(t);
  }
}

Scalar PairGuard::distance(int side, Index v, Index i) const {
  const Index n = side == 0 ? n1_ : n2_;
  if (v < 0 || v >= n || i < 0 || i >= k_) {
    throw_input_error(
        "", "pair guard",
        "vertex " + std::to_string(v) + " or landmark " + std::to_string(i) + " out of range");
  }
  return (side == 0 ? d1_ : d2_)[static_cast<std::size_t>(v * k_ + i)];
}

Scalar PairGuard::discrepancy(Index v1, Index v2) const {
  if (v1 < 0 || v1 >= n1_ || v2 < 0 || v2 >= n2_) {
    throw_input_error("", "pair guard",
                      "pair (" + std::to_string(v1) + ", " + std::to_string(v2) +
                          ") out of range (" + std::to_string(n1_) + " and " + std::to_string(n2_) +
                          " vertices)");
  }
  const float* row1 = d1_.data() + v1 * k_;
  const float* row2 = d2_.data() + v2 * k_;
  const Index m = std::min<Index>({options_.nearest, k_, 32});
  std::array<Index, 64> compared{};
  Index count = 0;
  nearest_of(row1, k_, m, compared, count);
  nearest_of(row2, k_, m, compared, count);
  Scalar worst = -kInfinity;
  for (Index j = 0; j < count; ++j) {
    const Index i = compared[static_cast<std::size_t>(j)];
    const Scalar a = row1[i], b = row2[i];
    if (std::isinf(a) && std::isinf(b)) {
      worst = std::max<Scalar>(worst, 0);  // both on other components: they agree
      continue;
    }
    if (std::isinf(a) || std::isinf(b)) return kInfinity;
    worst = std::max(worst, std::abs(a - b) - options_.relative * std::min(a, b));
  }
  return worst;
}

bool PairGuard::accepts(Index v1, Index v2) const {
  return discrepancy(v1, v2) <= options_.tolerance;
}

}  // namespace lsmap
