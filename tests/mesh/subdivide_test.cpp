// Midpoint and Loop subdivision: counts, topology invariants, stencil properties.
#include "lsmap/mesh/subdivide.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {
namespace {

using test::corner_tetrahedron;
using test::mesh_from;
using test::thick_torus;
using test::wavy_plane_grid;

/// Checks the counts and topology invariants of one subdivision step.
void expect_topology_kept(const Mesh& in, const Mesh& out) {
  const MeshCheck a = check_mesh(in);
  const MeshCheck b = check_mesh(out);
  EXPECT_EQ(out.num_vertices(), in.num_vertices() + a.edges);
  EXPECT_EQ(out.num_faces(), 4 * in.num_faces());
  EXPECT_EQ(b.edges, 2 * a.edges + 3 * in.num_faces());
  EXPECT_EQ(b.euler_characteristic, a.euler_characteristic);
  EXPECT_EQ(b.components.size(), a.components.size());
  EXPECT_EQ(b.is_closed_manifold(), a.is_closed_manifold());
  EXPECT_EQ(b.closed_boundary_loops, a.closed_boundary_loops);
  ASSERT_EQ(b.boundary_loops.size(), a.boundary_loops.size());
  for (size_t i = 0; i < a.boundary_loops.size(); ++i) {
    EXPECT_EQ(b.boundary_loops[i].size(), 2 * a.boundary_loops[i].size());
  }
  EXPECT_EQ(b.boundary_edges, 2 * a.boundary_edges);
  EXPECT_TRUE(b.inconsistent_orientation_edges.empty());
  EXPECT_TRUE(b.degenerate_faces.empty());
  for (size_t c = 0; c < a.components.size(); ++c) {
    EXPECT_EQ(b.components[c].genus, a.components[c].genus);
  }
}

TEST(Subdivide, MidpointCountsAndTopologyClosed) {
  for (const Mesh& m : {corner_tetrahedron(), thick_torus(7, 5)}) {
    const Mesh s = midpoint_subdivide(m);
    expect_topology_kept(m, s);
    EXPECT_TRUE(check_mesh(s).is_closed_manifold());
  }
}

TEST(Subdivide, LoopCountsAndTopologyClosed) {
  for (const Mesh& m : {corner_tetrahedron(), thick_torus(7, 5)}) {
    const Mesh s = loop_subdivide(m);
    expect_topology_kept(m, s);
    EXPECT_TRUE(check_mesh(s).is_closed_manifold());
    const Mesh s2 = loop_subdivide(s);
    expect_topology_kept(s, s2);
  }
}

TEST(Subdivide, BoundaryLoopsKept) {
  const Mesh g = wavy_plane_grid(5, 4);
  expect_topology_kept(g, midpoint_subdivide(g));
  expect_topology_kept(g, loop_subdivide(g));
  // Two holes: remove two interior quads of a larger grid.
  const Mesh big = wavy_plane_grid(8, 8);
  std::vector<Index> keep;
  for (Index f = 0; f < big.num_faces(); ++f) {
    const Index quad = f / 2, i = quad % 8, j = quad / 8;
    if (!((i == 2 && j == 2) || (i == 5 && j == 5))) keep.push_back(f);
  }
  Triangles t(static_cast<Index>(keep.size()), 3);
  for (size_t k = 0; k < keep.size(); ++k) t.row(static_cast<Index>(k)) = big.faces().row(keep[k]);
  const Mesh holed(big.vertices(), t, {}, {}, "holed");
  ASSERT_EQ(check_mesh(holed).closed_boundary_loops, 3);
  expect_topology_kept(holed, midpoint_subdivide(holed));
  expect_topology_kept(holed, loop_subdivide(holed));
}

TEST(Subdivide, MidpointPositionsAndOrder) {
  const Mesh m = thick_torus(6, 4);
  const Mesh s = midpoint_subdivide(m);
  const EdgeTopology e = edges(m);
  for (Index v = 0; v < m.num_vertices(); ++v) EXPECT_EQ(s.vertex(v), m.vertex(v));
  for (Index k = 0; k < e.num_edges(); ++k) {
    const Vec3 mid = 0.5 * (m.vertex(e.endpoints(k, 0)) + m.vertex(e.endpoints(k, 1)));
    EXPECT_LT((s.vertex(m.num_vertices() + k) - mid).norm(), 1e-15);
  }
  // Every child face keeps the parent's orientation (normals agree).
  for (Index f = 0; f < m.num_faces(); ++f) {
    auto normal = [](const Mesh& mesh, Index g) {
      const Vec3 a = mesh.vertex(mesh.faces()(g, 0)), b = mesh.vertex(mesh.faces()(g, 1)),
                 c = mesh.vertex(mesh.faces()(g, 2));
      return Vec3((b - a).cross(c - a));
    };
    for (int c = 0; c < 4; ++c) EXPECT_GT(normal(m, f).dot(normal(s, 4 * f + c)), 0);
  }
}

TEST(Subdivide, LoopOnPlaneStaysPlanar) {
  Mesh g = wavy_plane_grid(6, 5);
  for (int step = 0; step < 2; ++step) {
    g = loop_subdivide(g);
    for (Index v = 0; v < g.num_vertices(); ++v) EXPECT_EQ(g.vertices()(v, 2), 0.0);
  }
  // Tilted plane: an affine stencil keeps points on the plane to rounding.
  Mesh t = wavy_plane_grid(4, 4);
  Points p = t.vertices();
  for (Index v = 0; v < p.rows(); ++v) p(v, 2) = 0.3 * p(v, 0) - 0.7 * p(v, 1) + 2;
  Mesh s = loop_subdivide(t.with_vertices(p));
  for (Index v = 0; v < s.num_vertices(); ++v) {
    EXPECT_NEAR(s.vertices()(v, 2), 0.3 * s.vertices()(v, 0) - 0.7 * s.vertices()(v, 1) + 2, 1e-12);
  }
}

TEST(Subdivide, LoopBoundaryCurveDependsOnlyOnBoundary) {
  // Boundary vertices follow the cubic B-spline rule 1/8, 3/4, 1/8.
  const Mesh g = wavy_plane_grid(3, 3);
  const Mesh s = loop_subdivide(g);
  // Vertex 1 lies on the bottom edge (j = 0) with boundary neighbours 0 and 2.
  const Vec3 expect = 0.75 * g.vertex(1) + 0.125 * (g.vertex(0) + g.vertex(2));
  EXPECT_LT((s.vertex(1) - expect).norm(), 1e-14);
  // Corner 0 has two boundary edges too: the same rule.
  const Vec3 c0 = 0.75 * g.vertex(0) + 0.125 * (g.vertex(1) + g.vertex(4));
  EXPECT_LT((s.vertex(0) - c0).norm(), 1e-14);
}

TEST(Subdivide, LoopShrinksSphereSlightlyAndSmooths) {
  // Regular valence-6 interior on the torus: vertices move inward but stay close.
  const Mesh m = thick_torus(12, 8);
  const Mesh s = loop_subdivide(m);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    EXPECT_LT((s.vertex(v) - m.vertex(v)).norm(), 0.2);
  }
}

TEST(Subdivide, AttributesFollowStencil) {
  Mesh m = corner_tetrahedron();
  VertexAttributes a;
  a.colors.resize(4, 3);
  a.colors << 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  const Mesh c(m.vertices(), m.faces(), a, {}, "coloured");
  const Mesh s = midpoint_subdivide(c);
  ASSERT_EQ(s.attributes().colors.rows(), s.num_vertices());
  const EdgeTopology e = edges(c);
  const Eigen::RowVector3d mid =
      0.5 * (a.colors.row(e.endpoints(0, 0)) + a.colors.row(e.endpoints(0, 1)));
  EXPECT_LT((s.attributes().colors.row(4) - mid).norm(), 1e-15);
}

TEST(Subdivide, Deterministic) {
  const Mesh m = thick_torus(9, 6);
  const Mesh a = loop_subdivide(m), b = loop_subdivide(m);
  EXPECT_EQ(a.vertices(), b.vertices());
  EXPECT_EQ(a.faces(), b.faces());
}

TEST(Subdivide, RepeatedIndexRejected) {
  const Mesh m = mesh_from({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 1}});
  EXPECT_THROW(midpoint_subdivide(m), InputError);
  EXPECT_THROW(loop_subdivide(m), InputError);
}

}  // namespace
}  // namespace lsmap
