// Topology analysis on real meshes with known answers (shared/data MANIFEST.md,
// CGAL's data set). Needs lsmap::io: until test_mesh links it, this file
// compiles to one skipped test.
#include <gtest/gtest.h>

#if __has_include("lsmap/io/mesh_io.h")

#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/topology.h"
#include "test_data.h"

namespace lsmap {
namespace {

MeshCheck check_file(const std::string& path) { return check_mesh(read_mesh(path)); }

void expect_closed_genus(const std::string& path, Index genus) {
  SCOPED_TRACE(path);
  const MeshCheck c = check_file(path);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].genus, genus);
  EXPECT_EQ(c.components[0].euler_characteristic, 2 - 2 * genus);
  EXPECT_TRUE(c.boundary_loops.empty());
  EXPECT_TRUE(c.is_closed_manifold());
}

}  // namespace

TEST(TopologyReal, CgalCowIsClosedGenusZero) {
  const MeshCheck c = check_file(test::cgal_mesh("cow.off"));
  EXPECT_EQ(c.vertices, 2904);
  EXPECT_EQ(c.faces, 5804);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].genus, 0);
  EXPECT_TRUE(c.is_closed_manifold());
  EXPECT_TRUE(c.inconsistent_orientation_edges.empty());
}

TEST(TopologyReal, GenusMeshes) {
  LSMAP_REQUIRE_CORPUS();
  expect_closed_genus(test::shared_data("topology/genus/rocker-arm.obj"), 1);
  expect_closed_genus(test::shared_data("topology/genus/3holes.off"), 3);
  expect_closed_genus(test::shared_data("topology/genus/fertility.off"), 4);
  expect_closed_genus(test::shared_data("paper-substitutes/torus-576/torus.off"), 1);
  expect_closed_genus(test::shared_data("paper/horse.ply"), 0);  // binary PLY
}

TEST(TopologyReal, BunnyHasFiveHolesAndUnreferencedVertices) {
  LSMAP_REQUIRE_CORPUS();
  const MeshCheck c = check_file(test::shared_data("paper/stanford-bunny.obj"));
  EXPECT_EQ(c.vertices, 35947);
  EXPECT_EQ(c.faces, 69451);
  EXPECT_EQ(c.unreferenced_vertices.size(), 1113u);
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].vertices, 34834);
  EXPECT_EQ(c.components[0].boundary_loops, 5);
  EXPECT_EQ(c.closed_boundary_loops, 5);
  EXPECT_EQ(c.components[0].genus, 0);
  EXPECT_TRUE(c.non_manifold_edges.empty());
  EXPECT_TRUE(c.non_manifold_vertices.empty());
}

TEST(TopologyReal, PaperCowHasOnePinchVertex) {
  LSMAP_REQUIRE_CORPUS();
  const MeshCheck c = check_file(test::shared_data("paper/cow.obj"));
  EXPECT_EQ(c.vertices, 2903);
  EXPECT_EQ(c.non_manifold_vertices.size(), 1u);
  EXPECT_TRUE(c.non_manifold_edges.empty());
  EXPECT_TRUE(c.boundary_loops.empty());
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].euler_characteristic, 1);
  EXPECT_EQ(c.components[0].genus, -1);
}

TEST(TopologyReal, ShrecShape19HasTwoComponents) {
  LSMAP_REQUIRE_CORPUS();
  const MeshCheck c = check_file(test::shared_data("gt-correspondence/shrec19/shapes/19.off"));
  ASSERT_EQ(c.components.size(), 2u);
  EXPECT_EQ(c.euler_characteristic, 4);
  for (const ComponentCheck& cc : c.components) EXPECT_EQ(cc.genus, 0);
}

TEST(TopologyReal, HoledMeshes) {
  LSMAP_REQUIRE_CORPUS();
  {
    const MeshCheck c = check_file(test::shared_data("topology/pairs/plane/plane_holes.obj"));
    ASSERT_EQ(c.components.size(), 1u);
    EXPECT_EQ(c.components[0].boundary_loops, 27);
    EXPECT_EQ(c.components[0].genus, 0);
  }
  {
    const MeshCheck c = check_file(test::shared_data("topology/disk/camelhead.off"));  // CRLF
    ASSERT_EQ(c.components.size(), 1u);
    EXPECT_EQ(c.components[0].euler_characteristic, 1);
    EXPECT_EQ(c.components[0].boundary_loops, 1);
  }
  {
    // The manifest counts one boundary loop here; the mesh's boundary pinch
    // vertex joins the hole's 95 edges to a lone triangle that hangs on that
    // vertex, and check_mesh splits that figure-eight into two simple loops.
    const MeshCheck c =
        check_file(test::shared_data("topology/pairs/falconstatue/falconstatue_boundary.obj"));
    EXPECT_EQ(c.non_manifold_vertices.size(), 1u);
    EXPECT_EQ(c.boundary_edges, 98);
    ASSERT_EQ(c.boundary_loops.size(), 2u);
    EXPECT_EQ(c.boundary_loops[0].size() + c.boundary_loops[1].size(), 98u);
  }
}

TEST(TopologyReal, DefectiveMeshes) {
  LSMAP_REQUIRE_CORPUS();
  {
    const MeshCheck c =
        check_file(test::shared_data("gt-correspondence/sumner-deftransfer/camel/camel_ref.obj"));
    EXPECT_EQ(c.non_manifold_edges.size(), 26u);
    EXPECT_EQ(c.non_manifold_vertices.size(), 3u);
    EXPECT_EQ(c.euler_characteristic, 3);
  }
  {
    const MeshCheck c = check_file(test::shared_data("gt-correspondence/tosca/david0.off"));
    EXPECT_EQ(c.inconsistent_orientation_edges.size(), 170u);
    ASSERT_EQ(c.components.size(), 1u);
    EXPECT_TRUE(c.components[0].orientable);
    EXPECT_EQ(c.components[0].boundary_loops, 3);
    EXPECT_EQ(c.components[0].genus, 0);
  }
  {
    const MeshCheck c = check_file(test::shared_data("gt-correspondence/tosca/horse5.off"));
    EXPECT_EQ(c.inconsistent_orientation_edges.size(), 36u);
  }
}

}  // namespace lsmap

#else

TEST(TopologyReal, NeedsLsmapIo) { GTEST_SKIP() << "test_mesh does not link lsmap::io"; }

#endif
