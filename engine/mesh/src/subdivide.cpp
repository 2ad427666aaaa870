// Midpoint and Loop subdivision as one sparse linear stencil applied to the
// positions and every per-vertex attribute.
#include "lsmap/mesh/subdivide.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {
namespace {

using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowSparse = Eigen::SparseMatrix<Scalar, Eigen::RowMajor, Index>;

/// The 4F faces of the split (see subdivide.h for the order).
Triangles split_faces(const Mesh& mesh, const EdgeTopology& topo) {
  const Index nv = mesh.num_vertices();
  const Triangles& F = mesh.faces();
  Triangles out(4 * F.rows(), 3);
  for (Index f = 0; f < F.rows(); ++f) {
    const Index a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const Index mab = nv + topo.face_edges(f, 0);
    const Index mbc = nv + topo.face_edges(f, 1);
    const Index mca = nv + topo.face_edges(f, 2);
    out.row(4 * f + 0) << a, mab, mca;
    out.row(4 * f + 1) << mab, b, mbc;
    out.row(4 * f + 2) << mca, mbc, c;
    out.row(4 * f + 3) << mab, mbc, mca;
  }
  return out;
}

/// Applies the (V+E) x V stencil to positions and attributes and builds the mesh.
Mesh apply_stencil(const Mesh& mesh, const RowSparse& S, Triangles faces) {
  Points p = S * mesh.vertices();
  VertexAttributes attrs;
  const VertexAttributes& in = mesh.attributes();
  if (in.colors.rows() > 0) attrs.colors = S * in.colors;
  if (in.normals.rows() > 0) attrs.normals = S * in.normals;
  if (in.uvs.rows() > 0) attrs.uvs = S * in.uvs;
  return Mesh(std::move(p), std::move(faces), std::move(attrs), CornerUVs{}, mesh.source());
}

/// The vertex opposite edge e in face f (the corner not on side c where face_edges(f, c) == e).
Index opposite_vertex(const Mesh& mesh, const EdgeTopology& topo, Index f, Index e) {
  const int c = side_on_edge(topo, f, e);
  return c < 0 ? -1 : mesh.faces()(f, (c + 2) % 3);
}

}  // namespace

Mesh midpoint_subdivide(const Mesh& mesh) {
  const EdgeTopology topo = edges_with_distinct_corners(mesh, "midpoint subdivision");
  const Index nv = mesh.num_vertices();
  const Index ne = topo.num_edges();
  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(nv) + 2 * static_cast<std::size_t>(ne));
  for (Index v = 0; v < nv; ++v) t.emplace_back(v, v, 1.0);
  for (Index e = 0; e < ne; ++e) {
    t.emplace_back(nv + e, topo.endpoints(e, 0), 0.5);
    t.emplace_back(nv + e, topo.endpoints(e, 1), 0.5);
  }
  RowSparse S(nv + ne, nv);
  S.setFromTriplets(t.begin(), t.end());
  return apply_stencil(mesh, S, split_faces(mesh, topo));
}

Mesh loop_subdivide(const Mesh& mesh) {
  const EdgeTopology topo = edges_with_distinct_corners(mesh, "Loop subdivision");
  const Index nv = mesh.num_vertices();
  const Index ne = topo.num_edges();
  const double pi = 3.14159265358979323846;

  // A crease edge is any edge that is not shared by exactly two different faces.
  auto is_crease = [&](Index e) {
    if (topo.face_count[e] != 2) return true;
    IndexRange fs = topo.edge_faces.row(e);
    return fs[0] == fs[1];
  };
  std::vector<Index> crease_count(static_cast<std::size_t>(nv), 0);
  std::vector<std::array<Index, 2>> crease_nbr(static_cast<std::size_t>(nv), {-1, -1});
  for (Index e = 0; e < ne; ++e) {
    if (!is_crease(e)) continue;
    const Index a = topo.endpoints(e, 0), b = topo.endpoints(e, 1);
    for (auto [v, w] : {std::pair<Index, Index>{a, b}, std::pair<Index, Index>{b, a}}) {
      Index& k = crease_count[static_cast<std::size_t>(v)];
      if (k < 2) crease_nbr[static_cast<std::size_t>(v)][static_cast<std::size_t>(k)] = w;
      ++k;
    }
  }
  const Adjacency vv = vertex_vertices(topo, nv);
  const IndexVector fans = vertex_fan_counts(mesh, vertex_faces(mesh));

  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(nv) * 7 + static_cast<std::size_t>(ne) * 4);
  for (Index v = 0; v < nv; ++v) {
    const Index n = vv.degree(v);
    const Index k = crease_count[static_cast<std::size_t>(v)];
    if (n == 0 || fans[v] != 1 || (k != 0 && k != 2)) {
      t.emplace_back(v, v, 1.0);  // corner, pinch or unreferenced: fixed
    } else if (k == 2) {
      t.emplace_back(v, v, 0.75);
      t.emplace_back(v, crease_nbr[static_cast<std::size_t>(v)][0], 0.125);
      t.emplace_back(v, crease_nbr[static_cast<std::size_t>(v)][1], 0.125);
    } else {
      const double c = 0.375 + 0.25 * std::cos(2.0 * pi / n);
      const double beta = (0.625 - c * c) / n;
      t.emplace_back(v, v, 1.0 - n * beta);
      for (Index w : vv.row(v)) t.emplace_back(v, w, beta);
    }
  }
  for (Index e = 0; e < ne; ++e) {
    const Index a = topo.endpoints(e, 0), b = topo.endpoints(e, 1);
    if (is_crease(e)) {
      t.emplace_back(nv + e, a, 0.5);
      t.emplace_back(nv + e, b, 0.5);
      continue;
    }
    IndexRange fs = topo.edge_faces.row(e);
    t.emplace_back(nv + e, a, 0.375);
    t.emplace_back(nv + e, b, 0.375);
    t.emplace_back(nv + e, opposite_vertex(mesh, topo, fs[0], e), 0.125);
    t.emplace_back(nv + e, opposite_vertex(mesh, topo, fs[1], e), 0.125);
  }
  RowSparse S(nv + ne, nv);
  S.setFromTriplets(t.begin(), t.end());  // duplicates (c == d) are summed
  return apply_stencil(mesh, S, split_faces(mesh, topo));
}

}  // namespace lsmap
