// Reading the shared real meshes gives the counts of shared/data/MANIFEST.md.
#include <gtest/gtest.h>

#include <algorithm>

#include "lsmap/io/mesh_io.h"
#include "test_data.h"

namespace lsmap {
namespace {

TEST(RealData, HorseBinaryLittleEndianPly) {
  LSMAP_REQUIRE_CORPUS();
  MeshReadInfo info;
  const Mesh m = read_mesh(test::shared_data("paper/horse.ply"), &info);
  EXPECT_EQ(info.format, "ply-binary-le");
  EXPECT_EQ(m.num_vertices(), 48485);
  EXPECT_EQ(m.num_faces(), 96966);
  EXPECT_EQ(m.attributes().normals.rows(), 48485);  // x y z nx ny nz float
  EXPECT_EQ(info.unreferenced_vertices, 0);
  EXPECT_EQ(info.fan_triangulated_polygons, 0);
}

TEST(RealData, CowObj) {
  LSMAP_REQUIRE_CORPUS();
  MeshReadInfo info;
  const Mesh m = read_mesh(test::shared_data("paper/cow.obj"), &info);
  EXPECT_EQ(info.format, "obj");
  EXPECT_EQ(m.num_vertices(), 2903);
  EXPECT_EQ(m.num_faces(), 5804);
}

TEST(RealData, BunnyKeepsUnreferencedVertices) {
  LSMAP_REQUIRE_CORPUS();
  MeshReadInfo info;
  const Mesh m = read_mesh(test::shared_data("paper/stanford-bunny.obj"), &info);
  EXPECT_EQ(m.num_vertices(), 35947);
  EXPECT_EQ(m.num_faces(), 69451);
  EXPECT_EQ(info.unreferenced_vertices, 1113);
}

TEST(RealData, CamelheadOffWithCrlf) {
  LSMAP_REQUIRE_CORPUS();
  MeshReadInfo info;
  const Mesh m = read_mesh(test::shared_data("topology/disk/camelhead.off"), &info);
  EXPECT_EQ(info.format, "off");
  EXPECT_EQ(m.num_vertices(), 11381);
  EXPECT_EQ(m.num_faces(), 22704);
  EXPECT_TRUE(m.vertices().allFinite());
}

TEST(RealData, SumnerObjWithPerVertexNormals) {
  LSMAP_REQUIRE_CORPUS();
  // f v//vn with vn index == v index: normals are consistent per vertex.
  MeshReadInfo info;
  const Mesh m = read_mesh(
      test::shared_data("gt-correspondence/sumner-deftransfer/horse/horse_ref.obj"), &info);
  EXPECT_EQ(m.num_vertices(), 8431);
  EXPECT_EQ(m.num_faces(), 16843);
  ASSERT_EQ(m.attributes().normals.rows(), 8431);
  EXPECT_GT(m.attributes().normals.rowwise().norm().minCoeff(), 0.0);
}

TEST(RealData, CubeObjWithCornerUvsAndFaceNormals) {
  LSMAP_REQUIRE_CORPUS();
  // f v/vt/vn with one normal per face: UVs kept per corner, normals dropped with a note.
  MeshReadInfo info;
  const Mesh m = read_mesh(test::shared_data("topology/pairs/cube/cube.obj"), &info);
  EXPECT_EQ(m.num_vertices(), 26);
  EXPECT_EQ(m.num_faces(), 48);
  ASSERT_FALSE(m.corner_uvs().empty());
  EXPECT_EQ(m.corner_uvs().uv.rows(), 39);
  EXPECT_EQ(m.corner_uvs().faces.rows(), 48);
  EXPECT_EQ(m.attributes().normals.size(), 0);
  EXPECT_TRUE(std::any_of(info.notes.begin(), info.notes.end(), [](const std::string& n) {
    return n.find("normals ignored") != std::string::npos;
  }));
}

TEST(RealData, CgalCowOff) {
  const Mesh m = read_mesh(test::cgal_mesh("cow.off"));
  EXPECT_EQ(m.num_vertices(), 2904);
  EXPECT_EQ(m.num_faces(), 5804);
}

TEST(RealData, CgalColoredPlyWithExtraPropertiesAndElements) {
  // uchar colours, an int 'id', per-face colours and an 'edge' element, all ascii.
  MeshReadInfo info;
  const Mesh m = read_mesh(test::cgal_mesh("colored_tetra.ply"), &info);
  EXPECT_EQ(info.format, "ply-ascii");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 4);
  ASSERT_EQ(m.attributes().colors.rows(), 4);
  EXPECT_EQ(m.attributes().colors.row(0), (Eigen::RowVector3d(1.0, 1.0, 0.0)));
  EXPECT_DOUBLE_EQ(m.attributes().colors(2, 0), 128.0 / 255.0);
  EXPECT_EQ(m.attributes().normals.row(1), (Eigen::RowVector3d(-0.5, -0.5, 0.0)));
  EXPECT_EQ(m.faces().row(1), (Eigen::Matrix<Index, 1, 3>(0, 3, 1)));
  EXPECT_TRUE(std::any_of(info.notes.begin(), info.notes.end(), [](const std::string& n) {
    return n.find("element 'edge'") != std::string::npos;
  }));
}

TEST(RealData, CgalCoffWithCommentsPolygonsAndFaceColors) {
  MeshReadInfo info;
  const Mesh m = read_mesh(test::cgal_mesh("mesh_with_colors.off"), &info);
  EXPECT_EQ(m.num_vertices(), 8);
  ASSERT_EQ(m.attributes().colors.cols(), 3);
  EXPECT_EQ(m.attributes().colors.row(1), (Eigen::RowVector3d(0.0, 0.0, 0.9)));  // 0-1 floats
  EXPECT_GT(info.fan_triangulated_polygons, 0);
  EXPECT_EQ(info.file_faces, 4);
}

}  // namespace
}  // namespace lsmap
