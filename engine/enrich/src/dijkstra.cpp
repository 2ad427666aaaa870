#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/spin_mutex.h>

#include <algorithm>
#include <limits>
#include <queue>

#include "lsmap/enrich/voronoi.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {
namespace {

constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

// Shortest edge-path distances from one site over the mesh's edge graph.
void dijkstra(const Mesh& mesh, const Adjacency& vv, const MeshPoint& site,
              std::vector<Scalar>& d) {
  std::fill(d.begin(), d.end(), kInf);
  using Item = std::pair<Scalar, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  const Vec3 origin = site.position(mesh.vertices());
  for (int c = 0; c < (site.is_vertex() ? 1 : 3); ++c) {
    const Index v = site.vertices[c];
    const Scalar start = site.is_vertex() ? 0 : (mesh.vertex(v) - origin).norm();
    if (start < d[static_cast<size_t>(v)]) {
      d[static_cast<size_t>(v)] = start;
      heap.emplace(start, v);
    }
  }
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[static_cast<size_t>(v)]) continue;
    const Vec3 pv = mesh.vertex(v);
    for (Index u : vv.row(v)) {
      const Scalar du = dv + (mesh.vertex(u) - pv).norm();
      if (du < d[static_cast<size_t>(u)]) {
        d[static_cast<size_t>(u)] = du;
        heap.emplace(du, u);
      }
    }
  }
}

}  // namespace

VoronoiDiagram dijkstra_voronoi(const Mesh& mesh, const std::vector<MeshPoint>& sites,
                                const VoronoiOptions& options) {
  const Adjacency vv = vertex_vertices(mesh);
  const Index m = mesh.num_faces(), k = static_cast<Index>(sites.size());
  const auto& F = mesh.faces();
  std::vector<Scalar> best(static_cast<size_t>(m), kInf);
  std::vector<Index> cell(static_cast<size_t>(m), -1);
  tbb::spin_mutex merge;
  // A chunk of sites per task, with its own distance buffer and local winners.
  auto run = [&](Index first, Index last) {
    std::vector<Scalar> d(static_cast<size_t>(mesh.num_vertices()));
    std::vector<Scalar> lb(static_cast<size_t>(m), kInf);
    std::vector<Index> lc(static_cast<size_t>(m), -1);
    for (Index s = first; s < last; ++s) {
      dijkstra(mesh, vv, sites[static_cast<size_t>(s)], d);
      for (Index f = 0; f < m; ++f) {
        const Scalar value = (d[static_cast<size_t>(F(f, 0))] + d[static_cast<size_t>(F(f, 1))] +
                              d[static_cast<size_t>(F(f, 2))]) /
                             3;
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
