// Topology analysis on meshes built in the test: known Euler characteristics,
// genera, boundary loops and defects.
#include "lsmap/mesh/topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "generated_meshes.h"

namespace lsmap {
namespace {

using test::corner_tetrahedron;
using test::golden_icosahedron;
using test::kTetraFaces;
using test::mesh_from;
using test::moebius;
using test::quad_grid;
using test::tetra_points;

/// True if (a -> b) is a side of some face.
bool is_side(const Mesh& m, Index a, Index b) {
  for (Index f = 0; f < m.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      if (m.faces()(f, c) == a && m.faces()(f, (c + 1) % 3) == b) return true;
    }
  }
  return false;
}

}  // namespace

TEST(Topology, TetrahedronEdges) {
  const Mesh m = corner_tetrahedron();
  const EdgeTopology t = edges(m);
  ASSERT_EQ(t.num_edges(), 6);
  for (Index e = 0; e < 6; ++e) {
    EXPECT_LT(t.endpoints(e, 0), t.endpoints(e, 1));
    EXPECT_EQ(t.face_count[e], 2);
    EXPECT_EQ(t.edge_faces.degree(e), 2);
    if (e > 0) {
      EXPECT_TRUE(std::make_pair(t.endpoints(e - 1, 0), t.endpoints(e - 1, 1)) <
                  std::make_pair(t.endpoints(e, 0), t.endpoints(e, 1)));
    }
  }
  for (Index f = 0; f < 4; ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index e = t.face_edges(f, c);
      ASSERT_GE(e, 0);
      const Index a = m.faces()(f, c), b = m.faces()(f, (c + 1) % 3);
      EXPECT_EQ(t.endpoints(e, 0), std::min(a, b));
      EXPECT_EQ(t.endpoints(e, 1), std::max(a, b));
      const IndexRange r = t.edge_faces.row(e);
      EXPECT_TRUE(std::find(r.begin(), r.end(), f) != r.end());
    }
  }
}

TEST(Topology, AdjacencyIsSortedAndSymmetric) {
  const Mesh m = golden_icosahedron();
  const Adjacency vv = vertex_vertices(m);
  ASSERT_EQ(vv.rows(), 12);
  for (Index v = 0; v < 12; ++v) {
    EXPECT_EQ(vv.degree(v), 5);
    EXPECT_TRUE(std::is_sorted(vv.row(v).begin(), vv.row(v).end()));
    for (Index w : vv.row(v)) {
      const IndexRange back = vv.row(w);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), v));
    }
  }
  const Adjacency vf = vertex_faces(m);
  ASSERT_EQ(vf.rows(), 12);
  EXPECT_EQ(vf.indices.size(), 60u);
  for (Index v = 0; v < 12; ++v) {
    EXPECT_EQ(vf.degree(v), 5);
    EXPECT_TRUE(std::is_sorted(vf.row(v).begin(), vf.row(v).end()));
    for (Index f : vf.row(v)) EXPECT_TRUE((m.faces().row(f).array() == v).any());
  }
  const Triangles fa = face_adjacency(m);
  for (Index f = 0; f < 20; ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index g = fa(f, c);
      ASSERT_GE(g, 0);
      EXPECT_NE(g, f);
      // g is adjacent back to f, and they share the side's two vertices.
      EXPECT_TRUE((fa.row(g).array() == f).any());
      EXPECT_TRUE((m.faces().row(g).array() == m.faces()(f, c)).any());
      EXPECT_TRUE((m.faces().row(g).array() == m.faces()(f, (c + 1) % 3)).any());
    }
  }
}

TEST(Topology, ClosedTetrahedronAndIcosahedron) {
  for (const Mesh& m : {corner_tetrahedron(), golden_icosahedron()}) {
    const MeshCheck c = check_mesh(m);
    ASSERT_EQ(c.components.size(), 1u);
    EXPECT_EQ(c.components[0].euler_characteristic, 2);
    EXPECT_EQ(c.components[0].genus, 0);
    EXPECT_EQ(c.components[0].boundary_loops, 0);
    EXPECT_TRUE(c.components[0].orientable);
    EXPECT_TRUE(c.components[0].consistently_oriented);
    EXPECT_EQ(c.euler_characteristic, 2);
    EXPECT_TRUE(c.boundary_loops.empty());
    EXPECT_EQ(c.boundary_edges, 0);
    EXPECT_TRUE(c.non_manifold_edges.empty());
    EXPECT_TRUE(c.non_manifold_vertices.empty());
    EXPECT_TRUE(c.degenerate_faces.empty());
    EXPECT_TRUE(c.duplicate_faces.empty());
    EXPECT_TRUE(c.unreferenced_vertices.empty());
    EXPECT_TRUE(c.inconsistent_orientation_edges.empty());
    EXPECT_TRUE(c.is_closed_manifold());
    EXPECT_TRUE(c.is_clean_single_surface());
  }
  EXPECT_EQ(check_mesh(golden_icosahedron()).edges, 30);
}

TEST(Topology, TorusHasGenusOne) {
  const MeshCheck c = check_mesh(quad_grid(12, 7, true));
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].euler_characteristic, 0);
  EXPECT_EQ(c.components[0].genus, 1);
  EXPECT_EQ(c.components[0].boundary_loops, 0);
  EXPECT_TRUE(c.inconsistent_orientation_edges.empty());
  EXPECT_TRUE(c.is_closed_manifold());
}

TEST(Topology, GridHasOneBoundaryLoop) {
  const Index m = 5, n = 3;
  const Mesh g = quad_grid(m, n, false);
  const MeshCheck c = check_mesh(g);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].euler_characteristic, 1);
  EXPECT_EQ(c.components[0].genus, 0);
  EXPECT_EQ(c.components[0].boundary_loops, 1);
  EXPECT_EQ(c.closed_boundary_loops, 1);
  EXPECT_EQ(c.boundary_edges, 2 * (m + n));
  EXPECT_FALSE(c.is_closed_manifold());
  EXPECT_TRUE(c.is_clean_single_surface());

  const auto loops = boundary_loops(g);
  ASSERT_EQ(loops.size(), 1u);
  const auto& loop = loops[0];
  ASSERT_EQ(static_cast<Index>(loop.size()), 2 * (m + n));
  EXPECT_EQ(std::set<Index>(loop.begin(), loop.end()).size(), loop.size());
  // The loop follows the faces' orientation: every step is a side of a face.
  for (size_t k = 0; k < loop.size(); ++k) {
    EXPECT_TRUE(is_side(g, loop[k], loop[(k + 1) % loop.size()])) << k;
  }
  // Boundary edges have no neighbour across them.
  const Triangles fa = face_adjacency(g);
  EXPECT_EQ((fa.array() < 0).count(), 2 * (m + n));
}

TEST(Topology, TwoDisjointTetrahedraAreTwoComponents) {
  std::vector<Vec3> v = tetra_points();
  for (const Vec3& p : tetra_points(5)) v.push_back(p);
  std::vector<std::array<Index, 3>> f = kTetraFaces;
  for (auto t : kTetraFaces) f.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  const Mesh m = mesh_from(v, f);

  const Components comps = connected_components(m);
  EXPECT_EQ(comps.count, 2);
  EXPECT_TRUE(comps.isolated_vertices.empty());
  for (Index i = 0; i < 4; ++i) {
    EXPECT_EQ(comps.vertex_component[i], 0);
    EXPECT_EQ(comps.vertex_component[i + 4], 1);
    EXPECT_EQ(comps.face_component[i], 0);
    EXPECT_EQ(comps.face_component[i + 4], 1);
  }
  const MeshCheck c = check_mesh(m);
  ASSERT_EQ(c.components.size(), 2u);
  for (const ComponentCheck& cc : c.components) {
    EXPECT_EQ(cc.vertices, 4);
    EXPECT_EQ(cc.faces, 4);
    EXPECT_EQ(cc.edges, 6);
    EXPECT_EQ(cc.euler_characteristic, 2);
    EXPECT_EQ(cc.genus, 0);
  }
  EXPECT_EQ(c.euler_characteristic, 4);
  EXPECT_TRUE(c.is_closed_manifold());
  EXPECT_FALSE(c.is_clean_single_surface());
}

TEST(Topology, BowtieHasOneNonManifoldVertex) {
  const Mesh m =
      mesh_from({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)},
                {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(non_manifold_vertices(m), std::vector<Index>{0});
  const IndexVector fans = vertex_fan_counts(m, vertex_faces(m));
  EXPECT_EQ(fans[0], 2);
  EXPECT_EQ(fans[1], 1);
  const MeshCheck c = check_mesh(m);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.non_manifold_vertices, std::vector<Index>{0});
  EXPECT_EQ(c.components[0].non_manifold_vertices, 1);
  EXPECT_TRUE(c.non_manifold_edges.empty());
  EXPECT_EQ(c.components[0].genus, -1);
  // The boundary is split into two simple triangles at the pinch.
  EXPECT_EQ(c.closed_boundary_loops, 2);
  for (const auto& loop : c.boundary_loops) EXPECT_EQ(loop.size(), 3u);
}

TEST(Topology, ThreeFacesOnOneEdgeIsNonManifold) {
  const Mesh m =
      mesh_from({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)},
                {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const EdgeTopology t = edges(m);
  Index non_manifold = 0;
  for (Index e = 0; e < t.num_edges(); ++e) {
    if (t.is_non_manifold(e)) {
      ++non_manifold;
      EXPECT_EQ(t.endpoints(e, 0), 0);
      EXPECT_EQ(t.endpoints(e, 1), 1);
      EXPECT_EQ(t.face_count[e], 3);
    }
  }
  EXPECT_EQ(non_manifold, 1);
  // No face neighbours across a non-manifold edge.
  const Triangles fa = face_adjacency(t);
  EXPECT_TRUE((fa.array() < 0).all());

  const MeshCheck c = check_mesh(m);
  ASSERT_EQ(c.non_manifold_edges.size(), 1u);
  EXPECT_EQ(c.non_manifold_edges[0][0], 0);
  EXPECT_EQ(c.non_manifold_edges[0][1], 1);
  EXPECT_TRUE(c.non_manifold_vertices.empty());  // one fan through the shared edge
  EXPECT_EQ(c.components[0].genus, -1);
  EXPECT_EQ(c.boundary_edges, 6);
  // Vertices 0 and 1 have three boundary edges each: two closed loops can't use
  // all six, so one open chain is left.
  EXPECT_EQ(c.closed_boundary_loops, 1);
  EXPECT_EQ(c.boundary_loops.size(), 2u);
  size_t total = 0;
  for (size_t i = 0; i < c.boundary_loops.size(); ++i) {
    total +=
        c.boundary_loops[i].size() - (i < 1 ? 0 : 1);  // an open chain of k vertices has k-1 edges
  }
  EXPECT_EQ(total, 6u);
}

TEST(Topology, FlippedFaceIsInconsistentButOrientable) {
  std::vector<std::array<Index, 3>> f = kTetraFaces;
  std::swap(f[3][1], f[3][2]);
  const Mesh m = mesh_from(tetra_points(), f);
  const EdgeTopology t = edges(m);
  EXPECT_EQ(inconsistent_orientation_edges(m, t).size(), 3u);
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.inconsistent_orientation_edges.size(), 3u);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].inconsistent_orientation_edges, 3);
  EXPECT_FALSE(c.components[0].consistently_oriented);
  EXPECT_TRUE(c.components[0].orientable);
  EXPECT_TRUE(c.orientable);
  EXPECT_EQ(c.components[0].genus, 0);
}

TEST(Topology, MoebiusStripIsNotOrientable) {
  const MeshCheck c = check_mesh(moebius(6));
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_FALSE(c.components[0].orientable);
  EXPECT_FALSE(c.orientable);
  EXPECT_EQ(c.components[0].euler_characteristic, 0);
  EXPECT_EQ(c.components[0].boundary_loops, 1);
  EXPECT_EQ(c.boundary_loops[0].size(), 12u);  // the single boundary runs around twice
  EXPECT_EQ(c.components[0].genus, -1);
  EXPECT_GE(c.inconsistent_orientation_edges.size(), 1u);
}

TEST(Topology, DuplicateFaces) {
  std::vector<std::array<Index, 3>> f = kTetraFaces;
  f.push_back({2, 1, 0});  // face 0 again, rotated
  f.push_back({0, 1, 2});  // face 0 reversed
  const Mesh m = mesh_from(tetra_points(), f);
  EXPECT_EQ(duplicate_faces(m), (std::vector<Index>{4, 5}));
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.duplicate_faces, (std::vector<Index>{4, 5}));
  EXPECT_EQ(c.non_manifold_edges.size(), 3u);
  EXPECT_FALSE(c.is_closed_manifold());
}

TEST(Topology, DegenerateFaces) {
  // A tetrahedron plus a face with a repeated index and a zero-area (collinear) face.
  std::vector<Vec3> v = tetra_points();
  v.emplace_back(0.5, 0, 0);  // 4: on the segment 0-1
  v.emplace_back(2, 2, 2);    // 5
  std::vector<std::array<Index, 3>> f = kTetraFaces;
  f.push_back({5, 5, 2});  // repeated index
  f.push_back({0, 4, 1});  // collinear
  const Mesh m = mesh_from(v, f);
  EXPECT_TRUE(has_repeated_index(m, 4));
  EXPECT_FALSE(has_repeated_index(m, 5));
  EXPECT_EQ(degenerate_faces(m), (std::vector<Index>{4, 5}));
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.degenerate_faces, (std::vector<Index>{4, 5}));
  EXPECT_EQ(c.repeated_index_faces, 1);
  EXPECT_FALSE(c.is_closed_manifold());
  // The side 5 -> 5 belongs to no edge.
  const EdgeTopology t = edges(m);
  EXPECT_EQ(t.face_edges(4, 0), -1);
  EXPECT_GE(t.face_edges(4, 1), 0);
  // A tolerance of zero keeps a needle that is only nearly flat.
  v[4] = Vec3(0.5, 1e-9, 0);
  const Mesh needle = mesh_from(v, f);
  EXPECT_EQ(degenerate_faces(needle, 0.0), std::vector<Index>{4});
  EXPECT_EQ(degenerate_faces(needle, 1e-6), (std::vector<Index>{4, 5}));
}

TEST(Topology, UnreferencedVertex) {
  std::vector<Vec3> v = tetra_points();
  v.emplace_back(7, 7, 7);
  const Mesh m = mesh_from(v, kTetraFaces);
  EXPECT_EQ(unreferenced_vertices(m), std::vector<Index>{4});
  const Components comps = connected_components(m);
  EXPECT_EQ(comps.count, 1);
  EXPECT_EQ(comps.vertex_component[4], -1);
  EXPECT_EQ(comps.isolated_vertices, std::vector<Index>{4});
  EXPECT_EQ(vertex_faces(m).degree(4), 0);
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.vertices, 5);
  EXPECT_EQ(c.unreferenced_vertices, std::vector<Index>{4});
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].vertices, 4);
  EXPECT_EQ(c.components[0].genus, 0);
  EXPECT_EQ(c.euler_characteristic, 2);  // over referenced vertices
  EXPECT_TRUE(c.is_closed_manifold());
  EXPECT_FALSE(c.is_clean_single_surface());
}

TEST(Topology, EmptyMesh) {
  const Mesh m;
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.vertices, 0);
  EXPECT_EQ(c.faces, 0);
  EXPECT_TRUE(c.components.empty());
  EXPECT_EQ(edges(m).num_edges(), 0);
  EXPECT_EQ(vertex_faces(m).rows(), 0);
  EXPECT_TRUE(boundary_loops(m).empty());
  EXPECT_FALSE(c.is_closed_manifold());
}

TEST(Topology, LargeTorusIsFast) {
  // 300k vertices, 600k faces: well under a second in a release build.
  const Mesh m = quad_grid(600, 500, true);
  const MeshCheck c = check_mesh(m);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].genus, 1);
  EXPECT_EQ(c.edges, 3 * 600 * 500);
}

}  // namespace lsmap
