// Mesh operations for the experiment generator (see mesh_ops.h).
#include "mesh_ops.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <utility>

#include "lsmap/core/error.h"
#include "lsmap/lsmesh/sampling.h"
#include "lsmap/mesh/geodesic.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/spatial/point_index.h"

namespace lsmap::experiments {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Mesh sqrt3_subdivide(const Mesh& mesh) {
  const EdgeTopology topo = edges_with_distinct_corners(mesh, "sqrt(3) subdivision");
  const Index nv = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const Triangles& F = mesh.faces();
  Triangles out(2 * topo.num_edges(), 3);
  for (Index e = 0; e < topo.num_edges(); ++e) {
    const IndexRange fs = topo.edge_faces.row(e);
    if (fs.size() != 2 || fs[0] == fs[1]) {
      throw_input_error(mesh.source(), "edge " + std::to_string(e),
                        "sqrt(3) subdivision needs a closed edge-manifold mesh");
    }
    // f traverses the edge as a -> b, g as b -> a.
    Index f = fs[0], g = fs[1];
    const int cf = side_on_edge(topo, f, e);
    const int cg = side_on_edge(topo, g, e);
    const Index a = F(f, cf), b = F(f, (cf + 1) % 3);
    if (F(g, cg) != b || F(g, (cg + 1) % 3) != a) {
      throw_input_error(mesh.source(), "edge " + std::to_string(e),
                        "sqrt(3) subdivision needs consistently oriented faces");
    }
    const Index mf = nv + f, mg = nv + g;
    out.row(2 * e + 0) << a, mg, mf;
    out.row(2 * e + 1) << mg, b, mf;
  }
  Points p(nv + nf, 3);
  const Adjacency vv = vertex_vertices(topo, nv);
  for (Index v = 0; v < nv; ++v) {
    const Index n = vv.degree(v);
    if (n == 0) {
      p.row(v) = mesh.vertices().row(v);
      continue;
    }
    const double alpha = (4.0 - 2.0 * std::cos(2.0 * kPi / n)) / 9.0;
    Vec3 sum = Vec3::Zero();
    for (Index w : vv.row(v)) sum += mesh.vertex(w);
    p.row(v) = ((1.0 - alpha) * mesh.vertex(v) + alpha / n * sum).transpose();
  }
  for (Index f = 0; f < nf; ++f) {
    p.row(nv + f) =
        ((mesh.vertex(F(f, 0)) + mesh.vertex(F(f, 1)) + mesh.vertex(F(f, 2))) / 3.0).transpose();
  }
  return Mesh(std::move(p), std::move(out), {}, {}, mesh.source());
}

Mesh matched_bisect(const Mesh& mesh) {
  const EdgeTopology topo = edges_with_distinct_corners(mesh, "matched bisection");
  const Triangles adj = face_adjacency(topo);
  const Index nf = mesh.num_faces();
  const Index nv = mesh.num_vertices();
  const Triangles& F = mesh.faces();

  // Greedy maximal matching of the dual graph in Karp–Sipser order.
  std::vector<Index> mate(static_cast<std::size_t>(nf), -1);
  std::vector<int> free_deg(static_cast<std::size_t>(nf), 0);
  for (Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) free_deg[static_cast<std::size_t>(f)] += adj(f, c) >= 0 ? 1 : 0;
  }
  std::queue<Index> ones;
  for (Index f = 0; f < nf; ++f) {
    if (free_deg[static_cast<std::size_t>(f)] == 1) ones.push(f);
  }
  auto is_free = [&](Index f) { return mate[static_cast<std::size_t>(f)] < 0; };
  auto take = [&](Index f) {  // f leaves the free set: update its neighbours
    for (int c = 0; c < 3; ++c) {
      const Index g = adj(f, c);
      if (g >= 0 && is_free(g)) {
        if (--free_deg[static_cast<std::size_t>(g)] == 1) ones.push(g);
      }
    }
  };
  auto match = [&](Index f, Index g) {
    mate[static_cast<std::size_t>(f)] = g;
    mate[static_cast<std::size_t>(g)] = f;
    take(f);
    take(g);
  };
  auto side_length = [&](Index f, int c) {
    return (mesh.vertex(F(f, c)) - mesh.vertex(F(f, (c + 1) % 3))).squaredNorm();
  };
  auto longest_side = [&](Index f) {
    int best = 0;
    for (int c = 1; c < 3; ++c) {
      if (side_length(f, c) > side_length(f, best)) best = c;
    }
    return best;
  };
  // Pass 1: pairs whose shared edge is the longest edge of both faces (longest-edge
  // bisection of both, which never makes the triangles worse than halving).
  for (Index f = 0; f < nf; ++f) {
    if (!is_free(f)) continue;
    const Index g = adj(f, longest_side(f));
    if (g < 0 || g == f || !is_free(g) || adj(g, longest_side(g)) != f) continue;
    match(f, g);
  }
  // Pass 2: Karp–Sipser order for the rest, preferring the longest free side.
  Index next = 0;
  std::vector<bool> dead(static_cast<std::size_t>(nf), false);  // free, no free neighbour
  while (true) {
    Index f = -1;
    while (!ones.empty()) {
      const Index q = ones.front();
      ones.pop();
      if (is_free(q) && free_deg[static_cast<std::size_t>(q)] == 1) {
        f = q;
        break;
      }
    }
    if (f < 0) {
      while (next < nf && (!is_free(next) || dead[static_cast<std::size_t>(next)])) ++next;
      if (next == nf) break;
      f = next;
    }
    Index best = -1;
    Scalar best_len = -1;
    for (int c = 0; c < 3; ++c) {
      const Index g = adj(f, c);
      if (g < 0 || g == f || !is_free(g)) continue;
      if (side_length(f, c) > best_len) {
        best_len = side_length(f, c);
        best = g;
      }
    }
    if (best < 0) {
      dead[static_cast<std::size_t>(f)] = true;
      continue;
    }
    match(f, best);
  }

  // New vertices: midpoints of matched edges by edge id, then centroids by face id.
  std::vector<Index> edge_vertex(static_cast<std::size_t>(topo.num_edges()), -1);
  std::vector<int> split_side(static_cast<std::size_t>(nf), -1);
  for (Index f = 0; f < nf; ++f) {
    const Index g = mate[static_cast<std::size_t>(f)];
    if (g < 0) continue;
    for (int c = 0; c < 3; ++c) {
      if (adj(f, c) == g) {
        split_side[static_cast<std::size_t>(f)] = c;
        edge_vertex[static_cast<std::size_t>(topo.face_edges(f, c))] = 0;
        break;
      }
    }
  }
  std::vector<Vec3> extra;
  Index id = nv;
  for (Index e = 0; e < topo.num_edges(); ++e) {
    if (edge_vertex[static_cast<std::size_t>(e)] < 0) continue;
    edge_vertex[static_cast<std::size_t>(e)] = id++;
    extra.push_back(0.5 * (mesh.vertex(topo.endpoints(e, 0)) + mesh.vertex(topo.endpoints(e, 1))));
  }
  std::vector<Index> centroid(static_cast<std::size_t>(nf), -1);
  for (Index f = 0; f < nf; ++f) {
    if (split_side[static_cast<std::size_t>(f)] >= 0) continue;
    centroid[static_cast<std::size_t>(f)] = id++;
    extra.push_back((mesh.vertex(F(f, 0)) + mesh.vertex(F(f, 1)) + mesh.vertex(F(f, 2))) / 3.0);
  }
  Points p(id, 3);
  p.topRows(nv) = mesh.vertices();
  for (std::size_t k = 0; k < extra.size(); ++k) {
    p.row(nv + static_cast<Index>(k)) = extra[k].transpose();
  }
  std::vector<std::array<Index, 3>> faces;
  faces.reserve(static_cast<std::size_t>(2 * nf) + 16);
  for (Index f = 0; f < nf; ++f) {
    const int c = split_side[static_cast<std::size_t>(f)];
    if (c >= 0) {
      const Index a = F(f, c), b = F(f, (c + 1) % 3), r = F(f, (c + 2) % 3);
      const Index m = edge_vertex[static_cast<std::size_t>(topo.face_edges(f, c))];
      faces.push_back({a, m, r});
      faces.push_back({m, b, r});
    } else {
      const Index a = F(f, 0), b = F(f, 1), r = F(f, 2);
      const Index m = centroid[static_cast<std::size_t>(f)];
      faces.push_back({a, b, m});
      faces.push_back({b, r, m});
      faces.push_back({r, a, m});
    }
  }
  Triangles t(static_cast<Index>(faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    t.row(static_cast<Index>(k)) << faces[k][0], faces[k][1], faces[k][2];
  }
  return Mesh(std::move(p), std::move(t), {}, {}, mesh.source());
}

Mesh keep_faces(const Mesh& mesh, const std::vector<bool>& keep, std::vector<Index>* old_index) {
  const Triangles& F = mesh.faces();
  std::vector<Index> remap(static_cast<std::size_t>(mesh.num_vertices()), -1);
  Index kept_faces = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    if (!keep[static_cast<std::size_t>(f)]) continue;
    ++kept_faces;
    for (int c = 0; c < 3; ++c) remap[static_cast<std::size_t>(F(f, c))] = 0;
  }
  Index n = 0;
  std::vector<Index> back;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (remap[static_cast<std::size_t>(v)] < 0) continue;
    remap[static_cast<std::size_t>(v)] = n++;
    back.push_back(v);
  }
  Points p(n, 3);
  for (Index v = 0; v < n; ++v) p.row(v) = mesh.vertices().row(back[static_cast<std::size_t>(v)]);
  Triangles t(kept_faces, 3);
  Index k = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    if (!keep[static_cast<std::size_t>(f)]) continue;
    for (int c = 0; c < 3; ++c) t(k, c) = remap[static_cast<std::size_t>(F(f, c))];
    ++k;
  }
  if (old_index) *old_index = std::move(back);
  return Mesh(std::move(p), std::move(t), {}, {}, mesh.source());
}

std::vector<Index> farthest_point_sample(const Mesh& mesh, Index k,
                                         const std::vector<bool>& allowed) {
  const Index n = mesh.num_vertices();
  auto ok = [&](Index v) { return allowed.empty() || allowed[static_cast<std::size_t>(v)]; };
  const Vec3 centre = 0.5 * (mesh.bbox_min() + mesh.bbox_max());
  Index first = -1;
  Scalar best = -1;
  for (Index v = 0; v < n; ++v) {
    const Scalar r = (mesh.vertex(v) - centre).norm();
    if (ok(v) && r > best) {
      best = r;
      first = v;
    }
  }
  const EdgeGraphGeodesics graph(mesh);
  return farthest_point_sampling(
      n, first, k, [&](Index v) { return graph.distances_from(v); }, allowed);
}

std::vector<Index> nearest_vertices(const Mesh& mesh, const Points& queries) {
  const PointIndex index(mesh.vertices());
  const std::vector<NearestPoint> hits = index.nearest_all(queries);
  std::vector<Index> out;
  out.reserve(hits.size());
  for (const NearestPoint& h : hits) out.push_back(h.index);
  return out;
}

Mesh warped(const Mesh& mesh, const std::function<Vec3(const Vec3&)>& warp) {
  Points p(mesh.num_vertices(), 3);
  for (Index v = 0; v < mesh.num_vertices(); ++v) p.row(v) = warp(mesh.vertex(v)).transpose();
  return Mesh(std::move(p), mesh.faces(), {}, {}, mesh.source());
}

Mesh geometry_only(const Mesh& mesh, const std::string& source) {
  return Mesh(mesh.vertices(), mesh.faces(), {}, {}, source);
}

}  // namespace lsmap::experiments
