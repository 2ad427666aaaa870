#include "lsmap/metrics/approximation.h"

#include <algorithm>
#include <cmath>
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

ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const SurfaceIndex& index, bool per_vertex) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "approximation error: the target mesh has no faces");
  }
  const Scalar diagonal = target.bbox_diagonal();
  if (!(diagonal > 0)) {
    throw_input_error(target.source(), "",
                      "approximation error: the target mesh has a zero bounding box diagonal");
  }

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

  const std::vector<SurfacePoint> closest = index.closest_points(mapped.vertices());

  if (per_vertex) {
    result.per_vertex.resize(n);
  }
  Scalar sum = 0, sum_sq = 0, max = 0;
  Index count = 0;
  for (Index v = 0; v < n; ++v) {
    const Scalar d = closest[static_cast<std::size_t>(v)].distance / diagonal;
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

}  // namespace lsmap
