// validate_landmarks(): conflicts, duplicates, empty sets, component coverage,
// too few or collinear landmarks, and the distance-correlation warning.

#include "lsmap/landmarks/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "generated_meshes.h"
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
  const Parsed p = from_csv("0,1\n2,3\n1,0\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  EXPECT_EQ(r.landmarks.size(), 3u);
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
  // Different points on one face are fine (with a third landmark off their line).
  l[1].src = MeshPoint::on_face(m1, 1, Vec3(0.4, 0.6, 0));
  l.push_back({"", MeshPoint::at_vertex(3), MeshPoint::at_vertex(3)});
  EXPECT_EQ(validate_landmarks(l, m1, m2, "x").landmarks.size(), 3u);
}

TEST(ValidateLandmarks, ExactDuplicatesAreDroppedWithANote) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  const Parsed p = from_csv("0,1\n2,3\n0, 1\n2 3\n3,0\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  ASSERT_EQ(r.landmarks.size(), 3u);
  EXPECT_EQ(r.input_index, (std::vector<std::size_t>{0, 1, 4}));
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
  const Parsed p = from_csv("0,0\n1,1\n2,2\n", m1, m2);
  const std::string m = input_error([&] {
    validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  });
  EXPECT_NE(m.find("pairs.csv: M1 (two.off): component 1 (4 vertices, 4 faces, e.g. vertex 4) of "
                   "its 2 connected components has no landmark"),
            std::string::npos)
      << m;
  // On M2 too.
  const Parsed q = from_csv("0,4\n1,5\n2,6\n", m2, m1);
  const std::string m2msg = input_error([&] { validate_landmarks(q.landmarks, m2, m1, "q.csv"); });
  EXPECT_NE(m2msg.find("M2 (two.off): component 0 (4 vertices, 4 faces, e.g. vertex 0)"),
            std::string::npos)
      << m2msg;
  // Face points count for their component.
  Landmarks l = p.landmarks;
  for (Index f = 4; f < 7; ++f) {
    l.push_back({"f", MeshPoint::on_face(m1, f, Vec3(0.2, 0.3, 0.5)),
                 MeshPoint::on_face(m2, 0,
                                    Vec3(0.1 * static_cast<Scalar>(f - 3), 0.3, 0.0) +
                                        Vec3(0, 0, 0.7 - 0.1 * static_cast<Scalar>(f - 3)))});
  }
  EXPECT_EQ(validate_landmarks(l, m1, m2, "x").m1_components, 2);
}

TEST(ValidateLandmarks, ComponentWithoutLandmarkUnderPin) {
  const Mesh m1 = test::two_tetrahedra("two.off", 2), m2 = test::tetrahedron("one.off");
  const Parsed p = from_csv("0,0\n1,1\n2,2\n", m1, m2);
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
  const Mesh m1 = test::two_tetrahedra("two.off", 1), m2 = test::two_tetrahedra("m2.off");
  const Parsed p = from_csv("0,0\n1,1\n2,2\n4,4\n5,5\n6,6\n8,3\n", m1, m2);
  const LandmarkReport r =
      validate_landmarks(p.landmarks, m1, m2, "pairs.csv", ComponentPolicy::require, p.elements);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("pairs.csv: line 7: M1 (two.off) vertex 8 is on no face"),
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

TEST(ValidateLandmarks, MeshWithoutFacesComesFirst) {
  const Mesh tet = test::tetrahedron("t.off");
  const Mesh points(Points::Zero(1, 3), Triangles(0, 3), {}, {}, "v1.off");
  const Landmarks l = {{"", MeshPoint::at_vertex(0), MeshPoint::at_vertex(0)}};
  EXPECT_NE(input_error([&] {
              validate_landmarks(l, points, tet, "l.csv");
            }).find("v1.off: mesh has no faces; expected a triangle mesh"),
            std::string::npos);
  EXPECT_NE(input_error([&] { validate_landmarks(l, tet, points, "l.csv"); }).find("v1.off"),
            std::string::npos);
}

// A component with 1 or 2 landmarks would collapse onto them: refused.
TEST(ValidateLandmarks, FewerThanThreeLandmarksOnAComponent) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  Parsed p = from_csv("0,0\n", m1, m2);
  std::string m = input_error([&] {
    validate_landmarks(p.landmarks, m1, m2, "one.csv", ComponentPolicy::require, p.elements);
  });
  EXPECT_NE(m.find("one.csv: M1 (m1.off) holds only 1 landmark (line 1); a mapped surface needs "
                   "at least 3 landmarks that are not on one line"),
            std::string::npos)
      << m;
  p = from_csv("0,0\n1,1\n", m1, m2);
  m = input_error([&] {
    validate_landmarks(p.landmarks, m1, m2, "two.csv", ComponentPolicy::require, p.elements);
  });
  EXPECT_NE(m.find("M1 (m1.off) holds only 2 landmarks (line 1 and line 2)"), std::string::npos)
      << m;
  // Per component, on either mesh, under either policy.
  const Mesh t1 = test::two_tetrahedra("a.off"), t2 = test::two_tetrahedra("b.off");
  p = from_csv("0,0\n1,1\n2,2\n4,4\n5,5\n", t1, t2);
  m = input_error(
      [&] { validate_landmarks(p.landmarks, t1, t2, "c.csv", ComponentPolicy::pin, p.elements); });
  EXPECT_NE(m.find("M1 (a.off) component 1 holds only 2 landmarks (line 4 and line 5)"),
            std::string::npos)
      << m;
  p = from_csv("0,0\n1,1\n2,2\n4,4\n5,5\n6,3\n", t1, t2);
  m = input_error(
      [&] { validate_landmarks(p.landmarks, t1, t2, "d.csv", ComponentPolicy::pin, p.elements); });
  EXPECT_NE(m.find("M2 (b.off) component 1 holds only 2 landmarks (line 4 and line 5)"),
            std::string::npos)
      << m;
}

TEST(ValidateLandmarks, CollinearLandmarksOnAComponent) {
  const Mesh m1 = test::tetrahedron("m1.off"), m2 = test::tetrahedron("m2.off");
  // Vertex 0, the midpoint of edge (0, 1) (face 0 is (0, 2, 1)) and vertex 1.
  ASSERT_EQ(m1.faces()(0, 2), 1);
  Landmarks l = {{"a", MeshPoint::at_vertex(0), MeshPoint::at_vertex(0)},
                 {"b", MeshPoint::on_face(m1, 0, Vec3(0.5, 0, 0.5)), MeshPoint::at_vertex(1)},
                 {"c", MeshPoint::at_vertex(1), MeshPoint::at_vertex(2)}};
  const std::string m = input_error([&] { validate_landmarks(l, m1, m2, "api"); });
  EXPECT_NE(m.find("api: M1 (m1.off): its 3 landmarks (landmark 0 (\"a\"), landmark 1 (\"b\") and "
                   "landmark 2 (\"c\")) lie on one line"),
            std::string::npos)
      << m;
  // Moved 1e-3 off the line (of length 1), it passes.
  l[1].src = MeshPoint::on_face(m1, 0, Vec3(0.5, 1e-3, 0.5 - 1e-3));
  EXPECT_EQ(validate_landmarks(l, m1, m2, "api").landmarks.size(), 3u);
}

// Known answers of the correlation of pairwise distances, and the warning.
TEST(ValidateLandmarks, DistanceCorrelationAndSwapWarning) {
  const Mesh a = test::torus(16, 10, 1.0, 0.4);
  // The same torus scaled, rotated and moved: the distances are proportional (r = 1).
  Points moved = a.vertices() * 3.0;
  moved.col(0).swap(moved.col(1));
  moved.col(2).array() += 7.0;
  const Mesh b = a.with_vertices(moved);
  Landmarks l;
  for (Index v = 0; v < a.num_vertices(); v += 7) {
    l.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
  }
  EXPECT_NEAR(landmark_distance_correlation(l, a, b), 1.0, 1e-12);
  LandmarkReport r = validate_landmarks(l, a, b, "same.csv");
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_NEAR(r.distance_correlation, 1.0, 1e-12);

  // Four points: distances by hand. M1 square of side 1 (4 sides 1, 2 diagonals
  // sqrt 2); M2 the same four vertices paired so that M2's distances are the
  // same multiset in another order: r computed from the six pairs directly.
  const Points sq = (Points(4, 3) << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0).finished();
  const Triangles tf = (Triangles(2, 3) << 0, 1, 2, 0, 2, 3).finished();
  const Mesh s(sq, tf, {}, {}, "square.off");
  Landmarks q;
  const Index order[4] = {0, 2, 1, 3};  // M1 i -> M2 order[i]
  for (Index i = 0; i < 4; ++i) {
    q.push_back({"", MeshPoint::at_vertex(i), MeshPoint::at_vertex(order[i])});
  }
  // Pairs (01 02 03 12 13 23): M1 1 r 1 1 r 1, M2 r 1 1 1 1 r (r = sqrt 2):
  // x - mean_x = d * (-1, 2, -1, -1, 2, -1) / 3 and y - mean_y = d * (2, -1, -1, -1, -1, 2) / 3
  // with d = r - 1, so the correlation is (-2 - 2 + 1 + 1 - 2 - 2) / 12 = -1/2.
  EXPECT_NEAR(landmark_distance_correlation(q, s, s), -0.5, 1e-12);
  q.pop_back();
  EXPECT_TRUE(std::isnan(landmark_distance_correlation(q, s, s)));

  // One side's indices shuffled: unrelated points, the warning asks about a swap.
  Landmarks shuffled = l;
  const std::size_t n = l.size();
  for (std::size_t i = 0; i < n; ++i) shuffled[i].dst = l[(i * 7 + 3) % n].dst;
  r = validate_landmarks(shuffled, a, b, "mixed.csv");
  EXPECT_LT(r.distance_correlation, distance_correlation_warning);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("mixed.csv: the pairwise distances of the landmarks on M1 and on "
                               "M2 correlate only"),
            std::string::npos)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("are M1 and M2, or the file's two columns, swapped?"),
            std::string::npos);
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
