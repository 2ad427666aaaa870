#include "lsmap/enrich/voronoi.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/spin_mutex.h>

#include <algorithm>
#include <limits>

#include "for_each_block.h"
#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {

DistanceKind parse_distance_kind(const std::string& name) {
  if (name == "laplace") return DistanceKind::laplace;
  if (name == "dijkstra") return DistanceKind::dijkstra;
  throw UsageError("unknown distance '" + name + "'; expected laplace or dijkstra");
}

std::string to_string(DistanceKind kind) {
  return kind == DistanceKind::laplace ? "laplace" : "dijkstra";
}

std::vector<Index> voronoi_nodes(const Mesh& mesh, const std::vector<Index>& face_cell) {
  const Adjacency vf = vertex_faces(mesh);
  std::vector<Index> nodes;
  Index cells[3];
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    int distinct = 0;
    for (Index f : vf.row(v)) {
      const Index c = face_cell[static_cast<size_t>(f)];
      if (c < 0) continue;
      bool seen = false;
      for (int k = 0; k < distinct; ++k) seen = seen || cells[k] == c;
      if (!seen) {
        cells[distinct++] = c;
        if (distinct == 3) break;
      }
    }
    if (distinct >= 3) nodes.push_back(v);
  }
  return nodes;
}

std::vector<Index> enrichment_candidates(const VoronoiDiagram& diagram,
                                         const std::vector<MeshPoint>& constraints,
                                         Index num_vertices) {
  std::vector<char> constrained(static_cast<size_t>(num_vertices), 0);
  for (const MeshPoint& p : constraints) {
    for (int c = 0; c < (p.is_vertex() ? 1 : 3); ++c) {
      if (p.weights[c] != 0) constrained[static_cast<size_t>(p.vertices[c])] = 1;
    }
  }
  std::vector<Index> out;
  for (Index v : diagram.nodes) {
    if (!constrained[static_cast<size_t>(v)]) out.push_back(v);
  }
  return out;
}

VoronoiDiagram laplace_voronoi(const LeastSquaresMesh& system, const VoronoiOptions& options) {
  if (options.group_separation > 0) return grouped_laplace_voronoi(system, options);
  const Mesh& mesh = system.mesh();
  const Index k = system.num_constraints();
  const Index m = mesh.num_faces();
  const Index block = std::max<Index>(1, options.block_columns);
  const Index blocks = (k + block - 1) / block;
  const auto& F = mesh.faces();

  // Per face: the largest barycentric hat value seen so far and its site.
  // Ties go to the lower site index, so the result does not depend on the
  // order in which blocks finish.
  std::vector<Scalar> best(static_cast<size_t>(m), -std::numeric_limits<Scalar>::infinity());
  std::vector<Index> cell(static_cast<size_t>(m), -1);
  tbb::spin_mutex merge;

  auto run_block = [&](Index b) {
    const Index first = b * block, count = std::min(block, k - first);
    const Matrix H = system.hat_functions(first, count);
    std::vector<Scalar> local_best(static_cast<size_t>(m),
                                   -std::numeric_limits<Scalar>::infinity());
    std::vector<Index> local_cell(static_cast<size_t>(m), -1);
    for (Index j = 0; j < count; ++j) {
      const auto h = H.col(j);
      for (Index f = 0; f < m; ++f) {
        const Scalar value = (h[F(f, 0)] + h[F(f, 1)] + h[F(f, 2)]) / 3;
        if (value > local_best[static_cast<size_t>(f)]) {
          local_best[static_cast<size_t>(f)] = value;
          local_cell[static_cast<size_t>(f)] = first + j;
        }
      }
    }
    tbb::spin_mutex::scoped_lock lock(merge);
    for (Index f = 0; f < m; ++f) {
      const size_t i = static_cast<size_t>(f);
      const Index c = local_cell[i];
      if (c < 0) continue;
      if (local_best[i] > best[i] || (local_best[i] == best[i] && c < cell[i])) {
        best[i] = local_best[i];
        cell[i] = c;
      }
    }
  };
  detail::for_each_block(blocks, options.parallel, run_block);
  VoronoiDiagram out;
  out.face_cell = std::move(cell);
  out.nodes = voronoi_nodes(mesh, out.face_cell);
  out.field_columns = k;
  return out;
}

VoronoiDiagram voronoi_diagram(const LeastSquaresMesh& system, const VoronoiOptions& options) {
  if (options.distance == DistanceKind::laplace) return laplace_voronoi(system, options);
  return dijkstra_voronoi(system.mesh(), system.constraints(), options);
}

}  // namespace lsmap
