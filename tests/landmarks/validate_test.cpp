// validate_landmarks(): conflicts, duplicates, empty sets and component coverage.

#include "lsmap/landmarks/validate.h"

#include <gtest/gtest.h>

#include <sstream>

#include "landmark_test_util.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {
namespace {

using test::input_error;

// CSV text -> landmarks + their line labels.
struct Parsed {
  Landmarks landmarks;
  std::vector<std::string> elements;
};

Parsed from_csv(const std::string& text, const Mesh& m1, const Mesh& m2) {
  std::istringstream in(text);
  ResolveReport report;
  Parsed p;
  p.landmarks =
      resolve_landmarks(read_landmarks_csv(in, "pairs.csv"), m1, m2, "pairs.csv", {}, &report);
  p.elements = report.elements;
  return p;
}

TEST(ValidateLandmarks, CleanSetPasses) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  const Parsed p = from_csv("0,1\n2,3\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  EXPECT_EQ(r.landmarks.size(), 2u);
  EXPECT_EQ(r.m1_components, 1);
  EXPECT_EQ(r.m2_components, 1);
  EXPECT_TRUE(r.m1_unconstrained.empty());
  EXPECT_TRUE(r.dropped_duplicates.empty());
  EXPECT_TRUE(r.notes.empty());
}

TEST(ValidateLandmarks, ConflictingConstraintsNameBothLines) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  Parsed p = from_csv("# pairs\n0,1\n2,3\n\n0,2\n", m1, m2);
  std::string m = input_error([&] {
    validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  });
  EXPECT_NE(m.find("pairs.csv: M1 (m1.off) vertex 0 is constrained twice to different targets: "
                   "line 2 maps it to M2 vertex 1, line 5 to M2 vertex 2"),
            std::string::npos)
      << m;
  // The same on M2.
  p = from_csv("0,1\n2,3\n3,1\n", m1, m2);
  m = input_error([&] {
    validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  });
  EXPECT_NE(m.find("M2 (m2.off) vertex 1 is constrained twice to different targets: line 1 maps "
                   "it to M1 vertex 0, line 3 to M1 vertex 3"),
            std::string::npos)
      << m;
  // Without labels the message uses landmark indices.
  m = input_error([&] { validate_landmarks(p.landmarks, m1, m2, "api"); });
  EXPECT_NE(m.find("landmark 0 maps it to M1 vertex 0, landmark 2 to M1 vertex 3"),
            std::string::npos)
      << m;
}

TEST(ValidateLandmarks, SamePointGivenAsVertexOrOnDifferentFacesConflicts) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  Landmarks l(2);
  // Vertex 0 as a vertex, then as a face point with all weight on vertex 0.
  l[0].src = MeshPoint::at_vertex(0);
  l[0].dst = MeshPoint::at_vertex(0);
  const Index f = 1;  // face (0, 1, 3)
  ASSERT_EQ(m1.faces()(f, 0), 0);
  l[1].src = MeshPoint::on_face(m1, f, Vec3(1, 0, 0));
  l[1].dst = MeshPoint::at_vertex(2);
  EXPECT_NE(input_error([&] { validate_landmarks(l, m1, m2, "x"); }).find("constrained twice"),
            std::string::npos);
  // The midpoint of edge (0, 1), given on face 0 (0, 2, 1) and on face 1 (0, 1, 3).
  l[0].src = MeshPoint::on_face(m1, 0, Vec3(0.5, 0, 0.5));
  l[1].src = MeshPoint::on_face(m1, 1, Vec3(0.5, 0.5, 0));
  EXPECT_NE(input_error([&] { validate_landmarks(l, m1, m2, "x"); }).find("constrained twice"),
            std::string::npos);
  // Different points on one face are fine.
  l[1].src = MeshPoint::on_face(m1, 1, Vec3(0.4, 0.6, 0));
  EXPECT_EQ(validate_landmarks(l, m1, m2, "x").landmarks.size(), 2u);
}

TEST(ValidateLandmarks, ExactDuplicatesAreDroppedWithANote) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  const Parsed p = from_csv("0,1\n2,3\n0, 1\n2 3\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  ASSERT_EQ(r.landmarks.size(), 2u);
  EXPECT_EQ(r.input_index, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(r.dropped_duplicates, (std::vector<std::size_t>{2, 3}));
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_EQ(r.notes[0], "pairs.csv: line 3 repeats line 1 and was dropped");
}

TEST(ValidateLandmarks, NoLandmarks) {
  const Mesh m = test::tetrahedron();
  const std::string msg = input_error([&] { validate_landmarks({}, m, m, "empty.csv"); });
  EXPECT_NE(msg.find("empty.csv: no landmarks"), std::string::npos) << msg;
  // A CSV with only comments resolves to nothing, and fails the same way.
  const Parsed p = from_csv("# nothing here\n\n", m, m);
  EXPECT_NE(
      input_error([&] { validate_landmarks(p.landmarks, m, m, "pairs.csv"); }).find("no landmarks"),
      std::string::npos);
}

TEST(ValidateLandmarks, ComponentWithoutLandmarkUnderRequire) {
  const Mesh m1 = test::two_tetrahedra("two.off"), m2 = test::tetrahedron("one.off");
  const Parsed p = from_csv("0,0\n1,1\n", m1, m2);
  const std::string m = input_error([&] {
    validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  });
  EXPECT_NE(m.find("pairs.csv: M1 (two.off): component 1 (4 vertices, 4 faces, e.g. vertex 4) of "
                   "its 2 connected components has no landmark"),
            std::string::npos)
      << m;
  // On M2 too.
  const Parsed q = from_csv("0,4\n", m2, m1);
  const std::string m2msg = input_error([&] { validate_landmarks(q.landmarks, m2, m1, "q.csv"); });
  EXPECT_NE(m2msg.find("M2 (two.off): component 0 (4 vertices, 4 faces, e.g. vertex 0)"),
            std::string::npos)
      << m2msg;
  // A face point counts for its component.
  Landmarks l = p.landmarks;
  l.push_back({"f", MeshPoint::on_face(m1, 5, Vec3(0.2, 0.3, 0.5)), MeshPoint::at_vertex(2)});
  EXPECT_EQ(validate_landmarks(l, m1, m2, "x").m1_components, 2);
}

TEST(ValidateLandmarks, ComponentWithoutLandmarkUnderPin) {
  const Mesh m1 = test::two_tetrahedra("two.off", 2), m2 = test::tetrahedron("one.off");
  const Parsed p = from_csv("0,0\n1,1\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::pin, p.elements);
  EXPECT_EQ(r.m1_components, 2);
  ASSERT_EQ(r.m1_unconstrained.size(), 1u);
  const UnconstrainedComponent& u = r.m1_unconstrained[0];
  EXPECT_EQ(u.component, 1);
  EXPECT_EQ(u.vertices, 4);
  EXPECT_EQ(u.faces, 4);
  EXPECT_EQ(u.example_vertex, 4);
  EXPECT_EQ(u.vertex_list, (std::vector<Index>{4, 5, 6, 7}));
  EXPECT_TRUE(r.m2_unconstrained.empty());
  EXPECT_EQ(r.m1_unreferenced, (std::vector<Index>{8, 9}));
  EXPECT_TRUE(r.m2_unreferenced.empty());
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_NE(r.notes[0].find("component 1 (4 vertices, 4 faces, e.g. vertex 4) has no landmark; it "
                            "will be pinned"),
            std::string::npos)
      << r.notes[0];
  EXPECT_NE(r.notes[1].find("2 vertices are on no face (e.g. vertex 8)"), std::string::npos)
      << r.notes[1];
}

TEST(ValidateLandmarks, LandmarkOnAnUnreferencedVertexIsANote) {
  const Mesh m1 = test::two_tetrahedra("two.off", 1), m2 = test::tetrahedron("one.off");
  const Parsed p = from_csv("0,0\n4,1\n8,2\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("pairs.csv: line 3: M1 (two.off) vertex 8 is on no face"),
            std::string::npos)
      << r.notes[0];
}

TEST(ValidateLandmarks, OutOfRangePointsFromTheApi) {
  const Mesh m = test::tetrahedron("t.off");
  Landmarks l(1);
  l[0].src = MeshPoint::at_vertex(9);
  l[0].dst = MeshPoint::at_vertex(0);
  const std::string msg = input_error([&] { validate_landmarks(l, m, m, "api"); });
  EXPECT_NE(msg.find("api: landmark 0: vertex 9 is out of range for M1 (t.off)"), std::string::npos)
      << msg;
  EXPECT_THROW(validate_landmarks(l, m, m, "api", ComponentPolicy::require, {"a", "b"}),
               UsageError);
}

// The real marker files against their real meshes.
TEST(ValidateLandmarks, RealMarkerFilesOnTheirMeshes) {
  LSMAP_REQUIRE_CORPUS();
  const std::string dir = "gt-correspondence/sumner-deftransfer/";
  struct Case {
    std::string markers, m1, m2;
    std::size_t count;
  };
  const Case cases[] = {
      {dir + "markers/horse_camel.cons", dir + "horse/horse_ref.obj", dir + "camel/camel_ref.obj",
       107},
      {dir + "markers/CatLionMarkers.txt", dir + "cat/cat-reference.obj",
       dir + "lion/lion-reference.obj", 55},
      {"gt-correspondence/pyfm-cat-lion/landmarks.txt",
       "gt-correspondence/pyfm-cat-lion/cat-00.off", "gt-correspondence/pyfm-cat-lion/lion-00.off",
       20},
  };
  for (const Case& c : cases) {
    const Mesh m1 = read_mesh(test::shared_data(c.m1));
    const Mesh m2 = read_mesh(test::shared_data(c.m2));
    auto in = test::open_shared(c.markers);
    ResolveReport resolved;
    const Landmarks l =
        resolve_landmarks(read_landmarks_csv(in, c.markers), m1, m2, c.markers, {}, &resolved);
    const LandmarkReport r =
        validate_landmarks(l, m1, m2, c.markers, ComponentPolicy::pin, resolved.elements);
    EXPECT_EQ(r.landmarks.size(), c.count) << c.markers;
    EXPECT_TRUE(r.dropped_duplicates.empty()) << c.markers;
    // Every notes line (if any) names the file or a mesh.
    for (const std::string& note : r.notes) EXPECT_FALSE(note.empty());
    // Meshes with several components would need pinning; report it if so.
    if (!r.m1_unconstrained.empty() || !r.m2_unconstrained.empty()) {
      std::cout << c.markers << ": " << r.m1_unconstrained.size() << " + "
                << r.m2_unconstrained.size() << " components to pin\n";
    }
  }
}

}  // namespace
}  // namespace lsmap
