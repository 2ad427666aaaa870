#include "lsmap/metrics/approximation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

ApproximationError approximation_error(const Mesh& mapped, const Mesh& target, bool per_vertex) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "approximation error: the target mesh has no faces");
  }
  return approximation_error(mapped, target, SurfaceIndex(target), per_vertex);
}

namespace {

void check_target(const Mesh& target) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "approximation error: the target mesh has no faces");
  }
  if (!(target.bbox_diagonal() > 0)) {
    throw_input_error(target.source(), "",
                      "approximation error: the target mesh has a zero bounding box diagonal");
  }
}

// The summary over the referenced vertices of `mapped`, distance(v) being the
// absolute distance of vertex v to the target.
template <class Distance>
ApproximationError summarize(const Mesh& mapped, const Mesh& target, bool per_vertex,
                             Distance&& distance) {
  const Scalar diagonal = target.bbox_diagonal();
  ApproximationError result;
  result.normalizer = diagonal;
  const Index n = mapped.num_vertices();
  if (n == 0) {
    return result;
  }
  std::vector<char> referenced(static_cast<std::size_t>(n), 0);
  const Triangles& faces = mapped.faces();
  for (Index f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      referenced[static_cast<std::size_t>(faces(f, c))] = 1;
    }
  }
  if (per_vertex) {
    result.per_vertex.resize(n);
  }
  Scalar sum = 0, sum_sq = 0, max = 0;
  Index count = 0;
  for (Index v = 0; v < n; ++v) {
    const Scalar d = distance(v) / diagonal;
    if (per_vertex) {
      result.per_vertex[v] = d;
    }
    if (!referenced[static_cast<std::size_t>(v)]) {
      continue;
    }
    sum += d;
    sum_sq += d * d;
    max = std::max(max, d);
    ++count;
  }
  result.evaluated = count;
  if (count > 0) {
    result.mean = sum / count;
    result.rms = std::sqrt(sum_sq / count);
    result.max = max;
  }
  return result;
}

}  // namespace

ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const SurfaceIndex& index, bool per_vertex) {
  check_target(target);
  if (mapped.num_vertices() == 0)
    return summarize(mapped, target, per_vertex, [](Index) { return Scalar(0); });
  return approximation_error(mapped, target, index.closest_points(mapped.vertices()), per_vertex);
}

ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const std::vector<SurfacePoint>& closest, bool per_vertex) {
  check_target(target);
  if (static_cast<Index>(closest.size()) != mapped.num_vertices()) {
    throw_input_error(target.source(), "closest points",
                      std::to_string(closest.size()) + " hits, expected one per vertex of " +
                          mapped.source() + " (" + std::to_string(mapped.num_vertices()) + ")");
  }
  return summarize(mapped, target, per_vertex,
                   [&](Index v) { return closest[static_cast<std::size_t>(v)].distance; });
}

ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const std::vector<MeshPoint>& closest, bool per_vertex) {
  check_target(target);
  if (static_cast<Index>(closest.size()) != mapped.num_vertices()) {
    throw_input_error(target.source(), "closest points",
                      std::to_string(closest.size()) + " points, expected one per vertex of " +
                          mapped.source() + " (" + std::to_string(mapped.num_vertices()) + ")");
  }
  for (std::size_t v = 0; v < closest.size(); ++v) {
    const MeshPoint& p = closest[v];
    const auto end = p.vertices.begin() + (p.is_vertex() ? 1 : 3);
    const bool ok = std::all_of(p.vertices.begin(), end,
                                [&](Index c) { return c >= 0 && c < target.num_vertices(); });
    if (!ok) {
      throw_input_error(
          target.source(), "closest point " + std::to_string(v),
          "a corner is out of range (" + std::to_string(target.num_vertices()) + " vertices)");
    }
  }
  const Points& V = mapped.vertices();
  const Points& T = target.vertices();
  return summarize(mapped, target, per_vertex, [&](Index v) {
    return (closest[static_cast<std::size_t>(v)].position(T) - V.row(v).transpose()).norm();
  });
}

}  // namespace lsmap
