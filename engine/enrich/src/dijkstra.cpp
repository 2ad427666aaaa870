#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/spin_mutex.h>

#include <algorithm>
#include <limits>

#include "lsmap/enrich/voronoi.h"
#include "lsmap/mesh/geodesic.h"

namespace lsmap {

VoronoiDiagram dijkstra_voronoi(const Mesh& mesh, const std::vector<MeshPoint>& sites,
                                const VoronoiOptions& options) {
  const EdgeGraphGeodesics graph(mesh);
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const Index m = mesh.num_faces(), k = static_cast<Index>(sites.size());
  const auto& F = mesh.faces();
  std::vector<Scalar> best(static_cast<size_t>(m), kInf);
  std::vector<Index> cell(static_cast<size_t>(m), -1);
  tbb::spin_mutex merge;
  // A chunk of sites per task, with its own distance buffer and local winners.
  auto run = [&](Index first, Index last) {
    EdgeGraphGeodesics::Workspace workspace;
    std::vector<Scalar> lb(static_cast<size_t>(m), kInf);
    std::vector<Index> lc(static_cast<size_t>(m), -1);
    for (Index s = first; s < last; ++s) {
      // Shortest edge-path distances from the site over the mesh's edge graph.
      const Vector d = graph.distances_from(sites[static_cast<size_t>(s)], workspace);
      for (Index f = 0; f < m; ++f) {
        const Scalar value = (d[F(f, 0)] + d[F(f, 1)] + d[F(f, 2)]) / 3;
        if (value < lb[static_cast<size_t>(f)]) {
          lb[static_cast<size_t>(f)] = value;
          lc[static_cast<size_t>(f)] = s;
        }
      }
    }
    tbb::spin_mutex::scoped_lock lock(merge);
    for (size_t f = 0; f < static_cast<size_t>(m); ++f) {
      if (lc[f] < 0) continue;
      if (lb[f] < best[f] || (lb[f] == best[f] && lc[f] < cell[f])) {
        best[f] = lb[f];
        cell[f] = lc[f];
      }
    }
  };
  if (options.parallel) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, k, 8),
                      [&](const tbb::blocked_range<Index>& r) { run(r.begin(), r.end()); });
  } else {
    run(0, k);
  }
  VoronoiDiagram out;
  out.face_cell = std::move(cell);
  out.nodes = voronoi_nodes(mesh, out.face_cell);
  return out;
}

}  // namespace lsmap
