#include "lsmap/mesh/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lsmap/core/error.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {
namespace {

Mesh unit_square() {
  Points v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  return Mesh(v, f, {}, {}, "square");
}

}  // namespace

TEST(Mesh, BasicMeasures) {
  const Mesh m = unit_square();
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_DOUBLE_EQ(m.area(), 1.0);
  EXPECT_DOUBLE_EQ(m.bbox_diagonal(), std::sqrt(2.0));
}

TEST(Mesh, RejectsOutOfRangeFaceNamingTheFace) {
  Points v(3, 3);
  v.setZero();
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 1, 3;
  try {
    Mesh(v, f, {}, {}, "bad.off");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.off: face 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("index 3"), std::string::npos) << e.what();
  }
}

TEST(Mesh, RejectsNonFiniteCoordinates) {
  Points v(3, 3);
  v.setZero();
  v(2, 1) = std::numeric_limits<double>::quiet_NaN();
  Triangles f(1, 3);
  f << 0, 1, 2;
  EXPECT_THROW(Mesh(v, f, {}, {}, "nan.off"), InputError);
}

TEST(Mesh, WithVerticesKeepsConnectivity) {
  const Mesh m = unit_square();
  Points v = m.vertices() * 2.0;
  const Mesh m2 = m.with_vertices(v);
  EXPECT_EQ(m2.faces(), m.faces());
  EXPECT_DOUBLE_EQ(m2.area(), 4.0);
  EXPECT_THROW(m.with_vertices(Points(3, 3)), InputError);
}

}  // namespace lsmap

namespace lsmap {
namespace {

TEST(MeshPoint, IndexesIntoChecksVertexFaceAndCorners) {
  const Mesh m = unit_square();
  EXPECT_TRUE(indexes_into(m, MeshPoint::at_vertex(3)));
  EXPECT_FALSE(indexes_into(m, MeshPoint::at_vertex(4)));
  EXPECT_FALSE(indexes_into(m, MeshPoint::at_vertex(-1)));
  MeshPoint p = MeshPoint::on_face(m, 1, Vec3(0.2, 0.3, 0.5));
  EXPECT_TRUE(indexes_into(m, p));
  p.face = 2;
  EXPECT_FALSE(indexes_into(m, p));
  p.face = 1;
  p.vertices[2] = 7;
  EXPECT_FALSE(indexes_into(m, p));
}

}  // namespace
}  // namespace lsmap
