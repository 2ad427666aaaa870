#include "lsmap/mesh/topology.h"

#include <algorithm>
#include <utility>

#include "lsmap/core/disjoint_sets.h"
#include "lsmap/core/error.h"

namespace lsmap {
namespace {

/// True if side c of face f runs from the lower to the higher vertex index.
bool side_is_forward(const Triangles& faces, Index f, int c) {
  return faces(f, c) < faces(f, (c + 1) % 3);
}

/// Sorts [first, last): insertion sort for the short ranges of per-vertex
/// buckets (a handful of entries), std::sort otherwise.
template <class It>
void sort_small(It first, It last) {
  if (last - first > 16) {
    std::sort(first, last);
    return;
  }
  for (It i = first + (first != last); i < last; ++i) {
    auto x = *i;
    It j = i;
    for (; j != first && x < *(j - 1); --j) *j = *(j - 1);
    *j = x;
  }
}

/// Turns per-row counts (in offsets[1..n]) into CSR offsets by a prefix sum.
void prefix_sum(std::vector<Index>& offsets) {
  for (size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
}

/// If edge e is manifold (two sides on two different faces), returns the other
/// face and its side; otherwise returns {-1, -1}.
std::pair<Index, int> across(const EdgeTopology& t, Index f, Index e) {
  if (e < 0 || t.face_count[e] != 2) return {-1, -1};
  const IndexRange r = t.edge_faces.row(e);
  const Index g = r[0] == f ? r[1] : r[0];
  if (g == f) return {-1, -1};
  return {g, side_on_edge(t, g, e)};
}

struct LoopResult {
  std::vector<std::vector<Index>> loops;
  Index closed = 0;
};

LoopResult walk_boundary(const Mesh& mesh, const EdgeTopology& t) {
  const Index n = mesh.num_vertices();
  const Index ne = t.num_edges();
  const Triangles& faces = mesh.faces();
  LoopResult out;

  // Direction of every boundary edge as its one face traverses it.
  std::vector<Index> tail(static_cast<size_t>(ne), -1);
  Adjacency inc;  // vertex -> boundary edges
  inc.offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (Index e = 0; e < ne; ++e) {
    if (!t.is_boundary(e)) continue;
    const Index f = t.edge_faces.row(e)[0];
    const int c = side_on_edge(t, f, e);
    tail[e] = faces(f, c);
    ++inc.offsets[t.endpoints(e, 0) + 1];
    ++inc.offsets[t.endpoints(e, 1) + 1];
  }
  prefix_sum(inc.offsets);
  inc.indices.resize(static_cast<size_t>(inc.offsets.back()));
  {
    std::vector<Index> fill(inc.offsets.begin(), inc.offsets.end() - 1);
    for (Index e = 0; e < ne; ++e) {
      if (tail[e] < 0) continue;
      inc.indices[fill[t.endpoints(e, 0)]++] = e;
      inc.indices[fill[t.endpoints(e, 1)]++] = e;
    }
  }

  std::vector<char> used(static_cast<size_t>(ne), 0);
  std::vector<Index> pos(static_cast<size_t>(n), -1);
  auto other = [&](Index e, Index v) {
    return t.endpoints(e, 0) == v ? t.endpoints(e, 1) : t.endpoints(e, 0);
  };
  // An unused boundary edge at u, preferring one that leaves u along its face's direction.
  auto pick = [&](Index u) {
    Index any = -1;
    for (Index e : inc.row(u)) {
      if (used[e]) continue;
      if (tail[e] == u) return e;
      if (any < 0) any = e;
    }
    return any;
  };

  std::vector<std::vector<Index>> open;
  std::vector<Index> path;
  for (Index e0 = 0; e0 < ne; ++e0) {
    if (tail[e0] < 0 || used[e0]) continue;
    path.assign(1, tail[e0]);
    pos[tail[e0]] = 0;
    Index cur = e0;
    bool reversed = false;
    while (true) {
      used[cur] = 1;
      const Index w = other(cur, path.back());
      if (pos[w] >= 0) {
        // Closed a simple cycle: path[pos[w]] .. path.back() (w stays on the path).
        const auto start = path.begin() + pos[w];
        out.loops.emplace_back(start, path.end());
        for (auto it = start + 1; it != path.end(); ++it) pos[*it] = -1;
        path.erase(start + 1, path.end());
      } else {
        pos[w] = static_cast<Index>(path.size());
        path.push_back(w);
      }
      cur = pick(path.back());
      if (cur < 0 && path.size() > 1 && !reversed) {
        // Stuck away from the start (odd boundary degree): extend the chain
        // backwards from its first vertex instead.
        reversed = true;
        std::reverse(path.begin(), path.end());
        for (size_t k = 0; k < path.size(); ++k) pos[path[k]] = static_cast<Index>(k);
        cur = pick(path.back());
      }
      if (cur < 0) {
        if (path.size() > 1) open.push_back(path);
        for (Index v : path) pos[v] = -1;
        break;
      }
    }
  }
  out.closed = static_cast<Index>(out.loops.size());
  for (auto& chain : open) out.loops.push_back(std::move(chain));
  return out;
}

}  // namespace

EdgeTopology edges(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const Triangles& faces = mesh.faces();
  EdgeTopology t;
  t.face_edges.resize(nf, 3);

  // Bucket every proper side by its lower end point (counting sort) ...
  std::vector<Index> offsets(static_cast<size_t>(n) + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index a = faces(f, c), b = faces(f, (c + 1) % 3);
      if (a != b) ++offsets[std::min(a, b) + 1];
    }
  }
  prefix_sum(offsets);
  // (higher end point, side id = 3 f + c)
  std::vector<std::pair<Index, Index>> sides(static_cast<size_t>(offsets.back()));
  {
    std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
    for (Index f = 0; f < nf; ++f) {
      for (int c = 0; c < 3; ++c) {
        const Index a = faces(f, c), b = faces(f, (c + 1) % 3);
        if (a != b) {
          sides[fill[std::min(a, b)]++] = {std::max(a, b), 3 * f + c};
        } else {
          t.face_edges(f, c) = -1;
        }
      }
    }
  }
  // ... then sort each bucket by (higher end point, side) and number the runs.
  Index ne = 0;
  for (Index v = 0; v < n; ++v) {
    const auto first = sides.begin() + offsets[v], last = sides.begin() + offsets[v + 1];
    sort_small(first, last);
    for (auto it = first; it != last; ++it) {
      if (it == first || it->first != (it - 1)->first) ++ne;
    }
  }
  t.endpoints.resize(ne, 2);
  t.face_count.resize(ne);
  t.edge_faces.offsets.assign(static_cast<size_t>(ne) + 1, 0);
  t.edge_faces.indices.resize(sides.size());
  Index e = -1;
  for (Index v = 0; v < n; ++v) {
    for (Index k = offsets[v]; k < offsets[v + 1]; ++k) {
      if (k == offsets[v] || sides[k].first != sides[k - 1].first) {
        ++e;
        t.endpoints(e, 0) = v;
        t.endpoints(e, 1) = sides[k].first;
        t.face_count[e] = 0;
        t.edge_faces.offsets[e] = k;
      }
      const Index s = sides[k].second;
      ++t.face_count[e];
      t.edge_faces.indices[k] = s / 3;
      t.face_edges(s / 3, s % 3) = e;
    }
  }
  t.edge_faces.offsets[ne] = static_cast<Index>(sides.size());
  return t;
}

Adjacency vertex_faces(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const Triangles& faces = mesh.faces();
  auto distinct = [&](Index f, int c) {
    const Index v = faces(f, c);
    for (int d = 0; d < c; ++d) {
      if (faces(f, d) == v) return false;
    }
    return true;
  };
  Adjacency adj;
  adj.offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      if (distinct(f, c)) ++adj.offsets[faces(f, c) + 1];
    }
  }
  prefix_sum(adj.offsets);
  adj.indices.resize(static_cast<size_t>(adj.offsets.back()));
  std::vector<Index> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  for (Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      if (distinct(f, c)) adj.indices[fill[faces(f, c)]++] = f;
    }
  }
  return adj;
}

Adjacency vertex_vertices(const EdgeTopology& topology, Index num_vertices) {
  Adjacency adj;
  adj.offsets.assign(static_cast<size_t>(num_vertices) + 1, 0);
  const Index ne = topology.num_edges();
  for (Index e = 0; e < ne; ++e) {
    ++adj.offsets[topology.endpoints(e, 0) + 1];
    ++adj.offsets[topology.endpoints(e, 1) + 1];
  }
  prefix_sum(adj.offsets);
  adj.indices.resize(static_cast<size_t>(adj.offsets.back()));
  std::vector<Index> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  // Edges are sorted by (a, b), a < b: vertex v first receives its lower
  // neighbours (from earlier buckets, ascending) and then its higher ones.
  for (Index e = 0; e < ne; ++e) {
    const Index a = topology.endpoints(e, 0), b = topology.endpoints(e, 1);
    adj.indices[fill[a]++] = b;
    adj.indices[fill[b]++] = a;
  }
  return adj;
}

Adjacency vertex_vertices(const Mesh& mesh) {
  return vertex_vertices(edges(mesh), mesh.num_vertices());
}

Triangles face_adjacency(const EdgeTopology& topology) {
  const Index nf = static_cast<Index>(topology.face_edges.rows());
  Triangles adj(nf, 3);
  for (Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) adj(f, c) = across(topology, f, topology.face_edges(f, c)).first;
  }
  return adj;
}

Triangles face_adjacency(const Mesh& mesh) { return face_adjacency(edges(mesh)); }

int side_on_edge(const EdgeTopology& topology, Index f, Index e) {
  for (int c = 0; c < 3; ++c) {
    if (topology.face_edges(f, c) == e) return c;
  }
  return -1;
}

EdgeTopology edges_with_distinct_corners(const Mesh& mesh, const std::string& what) {
  EdgeTopology topology = edges(mesh);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      if (topology.face_edges(f, c) < 0) {
        throw_input_error(mesh.source(), "face " + std::to_string(f),
                          what + " needs three distinct vertex indices per face");
      }
    }
  }
  return topology;
}

Components connected_components(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const Triangles& faces = mesh.faces();
  DisjointSets sets(n);
  std::vector<char> referenced(static_cast<size_t>(n), 0);
  for (Index f = 0; f < nf; ++f) {
    sets.unite(faces(f, 0), faces(f, 1));
    sets.unite(faces(f, 0), faces(f, 2));
    for (int c = 0; c < 3; ++c) referenced[faces(f, c)] = 1;
  }
  Components out;
  out.vertex_component = IndexVector::Constant(n, -1);
  out.face_component.resize(nf);
  std::vector<Index> root_id(static_cast<size_t>(n), -1);
  for (Index f = 0; f < nf; ++f) {
    Index& id = root_id[sets.find(faces(f, 0))];
    if (id < 0) id = out.count++;
    out.face_component[f] = id;
  }
  for (Index v = 0; v < n; ++v) {
    if (referenced[v]) {
      out.vertex_component[v] = root_id[sets.find(v)];
    } else {
      out.isolated_vertices.push_back(v);
    }
  }
  return out;
}

std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh, const EdgeTopology& topology) {
  return walk_boundary(mesh, topology).loops;
}

std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh) {
  return boundary_loops(mesh, edges(mesh));
}

IndexVector vertex_fan_counts(const Mesh& mesh, const Adjacency& vertex_to_faces) {
  const Index n = mesh.num_vertices();
  const Triangles& faces = mesh.faces();
  IndexVector fans = IndexVector::Zero(n);
  Index max_degree = 0;
  for (Index v = 0; v < n; ++v) max_degree = std::max(max_degree, vertex_to_faces.degree(v));
  DisjointSets sets(max_degree);
  std::vector<std::pair<Index, Index>> spokes;  // (other vertex, local face index)
  for (Index v = 0; v < n; ++v) {
    const IndexRange row = vertex_to_faces.row(v);
    const Index d = row.size();
    if (d <= 1) {
      fans[v] = d;
      continue;
    }
    spokes.clear();
    for (Index i = 0; i < d; ++i) {
      for (int c = 0; c < 3; ++c) {
        const Index w = faces(row[i], c);
        if (w != v) spokes.emplace_back(w, i);
      }
    }
    sort_small(spokes.begin(), spokes.end());
    sets.reset(d);
    Index groups = d;
    for (size_t k = 1; k < spokes.size(); ++k) {
      if (spokes[k].first != spokes[k - 1].first) continue;
      const Index a = sets.find(spokes[k].second), b = sets.find(spokes[k - 1].second);
      if (a != b) {
        sets.unite(a, b);
        --groups;
      }
    }
    fans[v] = groups;
  }
  return fans;
}

std::vector<Index> non_manifold_vertices(const Mesh& mesh) {
  const IndexVector fans = vertex_fan_counts(mesh, vertex_faces(mesh));
  std::vector<Index> out;
  for (Index v = 0; v < fans.size(); ++v) {
    if (fans[v] > 1) out.push_back(v);
  }
  return out;
}

bool has_repeated_index(const Mesh& mesh, Index f) {
  const Triangles& F = mesh.faces();
  return F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0);
}

std::vector<Index> degenerate_faces(const Mesh& mesh, Scalar relative_tolerance) {
  std::vector<Index> out;
  const Triangles& faces = mesh.faces();
  const Points& x = mesh.vertices();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    if (has_repeated_index(mesh, f)) {
      out.push_back(f);
      continue;
    }
    const Vec3 p = x.row(faces(f, 0)).transpose();
    const Vec3 q = x.row(faces(f, 1)).transpose();
    const Vec3 r = x.row(faces(f, 2)).transpose();
    const Scalar longest =
        std::max({(q - p).squaredNorm(), (r - q).squaredNorm(), (p - r).squaredNorm()});
    if ((q - p).cross(r - p).norm() <= relative_tolerance * longest) out.push_back(f);
  }
  return out;
}

std::vector<Index> duplicate_faces(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const Triangles& faces = mesh.faces();
  // Sorted corner triple of each face, bucketed by its smallest vertex.
  auto key = [&](Index f) {
    std::array<Index, 3> k{faces(f, 0), faces(f, 1), faces(f, 2)};
    std::sort(k.begin(), k.end());
    return k;
  };
  std::vector<Index> offsets(static_cast<size_t>(n) + 1, 0);
  for (Index f = 0; f < nf; ++f) ++offsets[faces.row(f).minCoeff() + 1];
  prefix_sum(offsets);
  std::vector<std::pair<std::array<Index, 2>, Index>> items(static_cast<size_t>(nf));
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (Index f = 0; f < nf; ++f) {
    const auto k = key(f);
    items[fill[k[0]]++] = {{k[1], k[2]}, f};
  }
  std::vector<Index> out;
  for (Index v = 0; v < n; ++v) {
    const auto first = items.begin() + offsets[v], last = items.begin() + offsets[v + 1];
    sort_small(first, last);
    for (auto it = first; it != last; ++it) {
      if (it != first && it->first == (it - 1)->first) out.push_back(it->second);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Index> unreferenced_vertices(const Mesh& mesh) {
  std::vector<char> referenced(static_cast<size_t>(mesh.num_vertices()), 0);
  const Triangles& faces = mesh.faces();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) referenced[faces(f, c)] = 1;
  }
  std::vector<Index> out;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (!referenced[v]) out.push_back(v);
  }
  return out;
}

std::vector<Index> inconsistent_orientation_edges(const Mesh& mesh, const EdgeTopology& topology) {
  std::vector<Index> out;
  const Triangles& faces = mesh.faces();
  for (Index e = 0; e < topology.num_edges(); ++e) {
    if (topology.face_count[e] != 2) continue;
    const IndexRange r = topology.edge_faces.row(e);
    if (r[0] == r[1]) continue;
    const int c0 = side_on_edge(topology, r[0], e);
    const int c1 = side_on_edge(topology, r[1], e);
    if (side_is_forward(faces, r[0], c0) == side_is_forward(faces, r[1], c1)) out.push_back(e);
  }
  return out;
}

bool MeshCheck::is_closed_manifold() const {
  if (!degenerate_faces.empty() || !duplicate_faces.empty() || components.empty()) return false;
  for (const ComponentCheck& c : components) {
    if (c.genus < 0 || c.boundary_edges != 0) return false;
  }
  return true;
}

bool MeshCheck::is_clean_single_surface() const {
  return components.size() == 1 && components[0].genus >= 0 && degenerate_faces.empty() &&
         duplicate_faces.empty() && unreferenced_vertices.empty();
}

MeshCheck check_mesh(const Mesh& mesh, Scalar zero_area_tolerance) {
  const Index n = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const Triangles& faces = mesh.faces();
  MeshCheck out;
  out.vertices = n;
  out.faces = nf;

  const EdgeTopology t = edges(mesh);
  const Components comps = connected_components(mesh);
  const Adjacency v2f = vertex_faces(mesh);
  const IndexVector fans = vertex_fan_counts(mesh, v2f);
  out.edges = t.num_edges();
  out.components.resize(static_cast<size_t>(comps.count));
  auto comp_of_edge = [&](Index e) { return comps.vertex_component[t.endpoints(e, 0)]; };

  for (Index v = 0; v < n; ++v) {
    const Index c = comps.vertex_component[v];
    if (c < 0) continue;
    ++out.components[c].vertices;
    if (fans[v] > 1) {
      out.non_manifold_vertices.push_back(v);
      ++out.components[c].non_manifold_vertices;
    }
  }
  out.unreferenced_vertices = comps.isolated_vertices;
  for (Index f = 0; f < nf; ++f) ++out.components[comps.face_component[f]].faces;
  std::vector<Index> repeated(static_cast<size_t>(comps.count), 0);
  for (Index f = 0; f < nf; ++f) {
    if (has_repeated_index(mesh, f)) {
      ++out.repeated_index_faces;
      ++repeated[comps.face_component[f]];
    }
  }
  for (Index e = 0; e < t.num_edges(); ++e) {
    ComponentCheck& cc = out.components[comp_of_edge(e)];
    ++cc.edges;
    if (t.is_boundary(e)) {
      ++cc.boundary_edges;
      ++out.boundary_edges;
    } else if (t.is_non_manifold(e)) {
      ++cc.non_manifold_edges;
      out.non_manifold_edges.push_back({t.endpoints(e, 0), t.endpoints(e, 1)});
    }
  }
  for (Index e : inconsistent_orientation_edges(mesh, t)) {
    ++out.components[comp_of_edge(e)].inconsistent_orientation_edges;
    out.inconsistent_orientation_edges.push_back({t.endpoints(e, 0), t.endpoints(e, 1)});
  }

  LoopResult loops = walk_boundary(mesh, t);
  for (const auto& loop : loops.loops)
    ++out.components[comps.vertex_component[loop[0]]].boundary_loops;
  out.boundary_loops = std::move(loops.loops);
  out.closed_boundary_loops = loops.closed;

  // Orientability: propagate a per-face flip bit across manifold edges.
  std::vector<signed char> flip(static_cast<size_t>(nf), -1);
  std::vector<Index> stack;
  for (Index f0 = 0; f0 < nf; ++f0) {
    if (flip[f0] >= 0) continue;
    flip[f0] = 0;
    stack.assign(1, f0);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (int c = 0; c < 3; ++c) {
        const auto [g, cg] = across(t, f, t.face_edges(f, c));
        if (g < 0) continue;
        const bool same = side_is_forward(faces, f, c) == side_is_forward(faces, g, cg);
        const signed char want = static_cast<signed char>(flip[f] ^ (same ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          stack.push_back(g);
        } else if (flip[g] != want) {
          out.components[comps.face_component[f]].orientable = false;
        }
      }
    }
  }

  Index referenced = 0;
  for (size_t c = 0; c < out.components.size(); ++c) {
    ComponentCheck& cc = out.components[c];
    referenced += cc.vertices;
    cc.euler_characteristic = cc.vertices - cc.edges + cc.faces;
    cc.consistently_oriented = cc.inconsistent_orientation_edges == 0;
    out.orientable = out.orientable && cc.orientable;
    const Index twice_genus = 2 - cc.euler_characteristic - cc.boundary_loops;
    const bool manifold = cc.non_manifold_edges == 0 && cc.non_manifold_vertices == 0 &&
                          repeated[c] == 0 && cc.orientable;
    cc.genus = manifold && twice_genus >= 0 && twice_genus % 2 == 0 ? twice_genus / 2 : -1;
  }
  out.euler_characteristic = referenced - out.edges + nf;
  out.degenerate_faces = degenerate_faces(mesh, zero_area_tolerance);
  out.duplicate_faces = duplicate_faces(mesh);
  return out;
}

}  // namespace lsmap
