// resolve_landmarks(): index checks naming file, line and mesh; snapping positions.

#include <gtest/gtest.h>

#include <sstream>

#include "landmark_test_util.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/landmarks/validate.h"

namespace lsmap {
namespace {

using test::input_error;

RawLandmarks csv(const std::string& text, Index base = 0) {
  std::istringstream in(text);
  return read_landmarks_csv(in, "pairs.csv", base);
}

TEST(ResolveLandmarks, VertexAndFaceSides) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::two_tetrahedra("m2.off");
  RawLandmarks raw(2);
  raw[0].name = "a";
  raw[0].src = RawPoint::at_vertex(3);
  raw[0].dst = RawPoint::at_vertex(7);
  raw[1].src = RawPoint::on_face(1, Vec3(0.2, 0.3, 0.5));
  raw[1].dst = RawPoint::on_face(6, Vec3(0, 0, 1));
  ResolveReport report;
  const Landmarks l = resolve_landmarks(raw, m1, m2, "x.json", {}, &report);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].name, "a");
  EXPECT_TRUE(l[0].src.is_vertex());
  EXPECT_EQ(l[0].src.vertices[0], 3);
  EXPECT_EQ(l[0].dst.vertices[0], 7);
  EXPECT_EQ(l[1].src.face, 1);
  EXPECT_EQ(l[1].src.vertices[0], m1.faces()(1, 0));
  EXPECT_EQ(l[1].src.weights, Vec3(0.2, 0.3, 0.5));
  EXPECT_EQ(l[1].dst.face, 6);
  EXPECT_TRUE(report.snaps.empty());
  ASSERT_EQ(report.elements.size(), 2u);
  EXPECT_EQ(report.elements[0], "landmark 0");  // records without an element
}

TEST(ResolveLandmarks, OutOfRangeVertexNamesFileLineAndMesh) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::two_tetrahedra("m2.off");
  std::string m =
      input_error([&] { resolve_landmarks(csv("0,0\n# c\n1, 8\n"), m1, m2, "pairs.csv"); });
  EXPECT_NE(m.find("pairs.csv: line 3: dst vertex 8 is out of range for M2 (m2.off) with 8 "
                   "vertices; expected 0..7"),
            std::string::npos)
      << m;
  m = input_error([&] { resolve_landmarks(csv("4,0\n0,1\n"), m1, m2, "pairs.csv"); });
  EXPECT_NE(m.find("pairs.csv: line 1: src vertex 4 is out of range for M1 (m1.off)"),
            std::string::npos)
      << m;
  // One-based files quote the index as written.
  m = input_error([&] { resolve_landmarks(csv("1,1\n5,1\n", 1), m1, m2, "one.csv"); });
  EXPECT_NE(m.find("one.csv: line 2: src vertex 5 (1-based) is out of range for M1 (m1.off) with 4 "
                   "vertices; expected 1..4"),
            std::string::npos)
      << m;
}

// A 1-based file read as 0-based: no index 0 on a side and one equal to the
// vertex count is refused with what to do; the same file with index base 1 reads.
TEST(ResolveLandmarks, FileThatLooksOneBased) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::two_tetrahedra("m2.off");
  std::string m =
      input_error([&] { resolve_landmarks(csv("1,1\n2,5\n3,3\n4,8\n"), m1, m2, "one.csv"); });
  EXPECT_NE(m.find("one.csv: line 4: src vertex 4 equals the vertex count of M1 (m1.off) and no "
                   "src vertex is 0: the file looks 1-based: pass --index-base 1"),
            std::string::npos)
      << m;
  // Only the M2 column reaches its count (8): the message is about dst.
  m = input_error([&] { resolve_landmarks(csv("0,1\n2,8\n3,3\n"), m1, m2, "one.csv"); });
  EXPECT_NE(m.find("line 2: dst vertex 8 equals the vertex count of M2 (m2.off) and no dst vertex "
                   "is 0: the file looks 1-based"),
            std::string::npos)
      << m;
  const Landmarks l = resolve_landmarks(csv("1,1\n2,5\n3,3\n4,8\n", 1), m1, m2, "one.csv");
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[3].src.vertices[0], 3);
  EXPECT_EQ(l[3].dst.vertices[0], 7);
  // A 0 on that side makes it an ordinary out-of-range index.
  m = input_error([&] { resolve_landmarks(csv("0,1\n4,2\n"), m1, m2, "z.csv"); });
  EXPECT_NE(m.find("z.csv: line 2: src vertex 4 is out of range"), std::string::npos) << m;
}

// The opposite mistake: --index-base 1 on a file that holds index 0.
TEST(ResolveLandmarks, OneBasedReadingOfAFileWithZero) {
  const std::string m = input_error([&] { csv("0,1\n2,3\n", 1); });
  EXPECT_NE(m.find("line 1: vertex index 0 is below the index base 1 (indices start at 1): the "
                   "file looks 0-based: drop --index-base 1"),
            std::string::npos)
      << m;
}

TEST(ResolveLandmarks, BadFaceSides) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  RawLandmarks raw(1);
  raw[0].element = "pair 0";
  raw[0].src = RawPoint::at_vertex(0);
  raw[0].dst = RawPoint::on_face(4, Vec3(1, 0, 0));
  std::string m = input_error([&] { resolve_landmarks(raw, m1, m2, "f.json"); });
  EXPECT_NE(m.find("f.json: pair 0: dst face 4 is out of range for M2 (m2.off) with 4 faces"),
            std::string::npos)
      << m;
  raw[0].dst = RawPoint::on_face(1, Vec3(0.5, 0.6, 0));
  m = input_error([&] { resolve_landmarks(raw, m1, m2, "f.json"); });
  EXPECT_NE(m.find("f.json: pair 0: dst face 1: weights (0.5, 0.6, 0) must be finite, "
                   "non-negative and sum to 1"),
            std::string::npos)
      << m;
  raw[0].dst = RawPoint::on_face(1, Vec3(1.5, -0.5, 0));
  EXPECT_THROW(resolve_landmarks(raw, m1, m2, "f.json"), InputError);
}

TEST(ResolveLandmarks, PositionOnAFaceSnapsToThatFaceWithItsWeights) {
  const Mesh m1 = test::two_tetrahedra("m1.off"), m2 = test::two_tetrahedra("m2.off");
  const Vec3 w(0.2, 0.3, 0.5);
  RawLandmarks raw;
  for (Index f = 0; f < m1.num_faces(); ++f) {
    RawLandmark r;
    r.src = RawPoint::at_position(MeshPoint::on_face(m1, f, w).position(m1.vertices()));
    r.dst = RawPoint::at_vertex(f);
    r.element = "pair " + std::to_string(f);
    raw.push_back(r);
  }
  ResolveReport report;
  const Landmarks l = resolve_landmarks(raw, m1, m2, "p.json", {}, &report);
  ASSERT_EQ(l.size(), raw.size());
  ASSERT_EQ(report.snaps.size(), raw.size());
  for (Index f = 0; f < m1.num_faces(); ++f) {
    EXPECT_EQ(l[f].src.face, f);
    EXPECT_NEAR((l[f].src.weights - w).cwiseAbs().maxCoeff(), 0, 1e-9) << "face " << f;
    EXPECT_LT(report.snaps[f].distance, 1e-12);
    EXPECT_EQ(report.snaps[f].landmark, static_cast<std::size_t>(f));
    EXPECT_EQ(report.snaps[f].side, LandmarkSide::src);
  }
  EXPECT_TRUE(report.notes.empty());
}

TEST(ResolveLandmarks, FarSnapIsANoteNotAnError) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  RawLandmarks raw(2);
  raw[0].element = "point \"near\"";
  raw[0].src = RawPoint::at_vertex(0);
  raw[0].dst = RawPoint::at_position(Vec3(0.2, 0.2, -0.001));  // 0.001 below face 0 (z = 0)
  raw[1].element = "point \"far\"";
  raw[1].src = RawPoint::at_vertex(1);
  raw[1].dst = RawPoint::at_position(Vec3(0.2, 0.2, -0.5));
  ResolveReport report;
  const Landmarks l = resolve_landmarks(raw, m1, m2, "a.pp", {}, &report);
  ASSERT_EQ(report.snaps.size(), 2u);
  EXPECT_NEAR(report.snaps[0].distance, 0.001, 1e-12);
  EXPECT_NEAR(report.snaps[1].distance, 0.5, 1e-12);
  EXPECT_NEAR(report.snaps[1].relative, 0.5 / m2.bbox_diagonal(), 1e-12);
  EXPECT_EQ(report.snaps[1].side, LandmarkSide::dst);
  EXPECT_EQ(l[1].dst.face, 0);
  EXPECT_NEAR((l[1].dst.position(m2.vertices()) - Vec3(0.2, 0.2, 0)).norm(), 0, 1e-12);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_NE(report.notes[0].find("a.pp: point \"far\": dst position"), std::string::npos)
      << report.notes[0];
  EXPECT_NE(report.notes[0].find("snapped to face 0"), std::string::npos) << report.notes[0];
  // A looser threshold silences it.
  ResolveOptions loose;
  loose.snap_warning_fraction = 0.5;
  resolve_landmarks(raw, m1, m2, "a.pp", loose, &report);
  EXPECT_TRUE(report.notes.empty());
}

TEST(ResolveLandmarks, PositionOnAMeshWithoutFaces) {
  Points v(1, 3);
  v << 0, 0, 0;
  const Mesh cloud(v, Triangles(0, 3), {}, {}, "cloud.ply");
  const Mesh tet = test::tetrahedron();
  RawLandmarks raw(1);
  raw[0].element = "pair 0";
  raw[0].src = RawPoint::at_position(Vec3(0, 0, 0));
  raw[0].dst = RawPoint::at_vertex(0);
  const std::string m = input_error([&] { resolve_landmarks(raw, cloud, tet, "x.json"); });
  EXPECT_NE(m.find("x.json: pair 0: src position cannot be snapped: M1 (cloud.ply) has no faces"),
            std::string::npos)
      << m;
}

TEST(ResolveLandmarks, PickedPointsEndToEnd) {
  const Mesh m1 = test::tetrahedron("m1.off");
  const Mesh m2 = m1.with_vertices(m1.vertices() * 2.0);
  Landmarks l(2);
  l[0].name = "tip";
  l[0].src = MeshPoint::at_vertex(3);
  l[0].dst = MeshPoint::at_vertex(3);
  l[1].name = "mid";
  l[1].src = MeshPoint::on_face(m1, 2, Vec3(0.6, 0.3, 0.1));
  l[1].dst = MeshPoint::on_face(m2, 2, Vec3(0.6, 0.3, 0.1));
  std::ostringstream out1, out2;
  write_picked_points(out1, to_picked_points(l, m1, LandmarkSide::src));
  write_picked_points(out2, to_picked_points(l, m2, LandmarkSide::dst));
  std::istringstream in1(out1.str()), in2(out2.str());
  const RawLandmarks raw =
      pair_picked_points(read_picked_points(in1, "m1.pp"), read_picked_points(in2, "m2.pp"));
  ASSERT_EQ(raw.size(), 2u);
  const Landmarks back = resolve_landmarks(raw, m1, m2, "m1.pp + m2.pp");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].name, "mid");
  EXPECT_EQ(back[1].src.face, 2);
  EXPECT_NEAR((back[1].src.weights - l[1].src.weights).norm(), 0, 1e-9);
  EXPECT_NEAR((back[1].dst.weights - l[1].dst.weights).norm(), 0, 1e-9);
  // A vertex position snaps to a face around that vertex, with weight 1 on it.
  EXPECT_EQ(back[0].src.nearest_vertex(), 3);
  EXPECT_NEAR(back[0].src.weights.maxCoeff(), 1, 1e-9);
  // to_raw + JSON keeps vertex and face sides.
  std::ostringstream json;
  write_landmarks_json(json, to_raw(l));
  std::istringstream json_in(json.str());
  const Landmarks again =
      resolve_landmarks(read_landmarks_json(json_in, "l.json"), m1, m2, "l.json");
  EXPECT_TRUE(again[0].src.is_vertex());
  EXPECT_EQ(again[1].src.face, 2);
  // on_face renormalises the weights, so compare to rounding.
  EXPECT_NEAR((again[1].src.weights - l[1].src.weights).norm(), 0, 1e-15);
}

}  // namespace
}  // namespace lsmap
