// Issue 15: a numerical failure of a mesh's system names the mesh's file, and
// an α whose square over- or underflows is a usage error, not a failed solve.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/lsmesh/least_squares_mesh.h"

namespace lsmap {
namespace {

Mesh named_torus() {
  const Mesh t = test::torus(8, 6);
  return Mesh(t.vertices(), t.faces(), {}, {}, "named.off");
}

std::vector<MeshPoint> three_vertices() {
  return {MeshPoint::at_vertex(0), MeshPoint::at_vertex(9), MeshPoint::at_vertex(20)};
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

TEST(NumericalErrors, ANonFiniteSolveNamesTheMeshOnce) {
  const Mesh m = named_torus();
  LeastSquaresMesh sys(m);
  sys.set_constraints(three_vertices());
  Matrix targets = Matrix::Zero(3, 3);
  targets(1, 2) = std::numeric_limits<double>::infinity();
  for (int refine : {0, 1}) {
    try {
      sys.solve(targets, refine);
      FAIL() << "no error";
    } catch (const NumericalError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(starts_with(what, "named.off: CholeskySolver::")) << what;
      EXPECT_EQ(what.find("named.off", 1), std::string::npos) << what;  // named once
      EXPECT_EQ(what.find("hint"), std::string::npos) << what;
    }
  }
}

TEST(NumericalErrors, AlphaWhoseSquareLeavesTheDoubleRangeIsAUsageError) {
  const Mesh m = named_torus();
  for (double alpha : {1e155, 1e-160, std::numeric_limits<double>::infinity()}) {
    LsMeshOptions o;
    o.alpha = alpha;
    try {
      LeastSquaresMesh sys(m, o);
      FAIL() << alpha;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("is out of range; expected a positive number from "
                                           "1e-150 to 1e150"),
                std::string::npos)
          << e.what();
    }
  }
  LsMeshOptions o;
  o.alpha = 1e150;  // the bound itself works: α² = 1e300
  LeastSquaresMesh sys(m, o);
  sys.set_constraints(three_vertices());
  EXPECT_TRUE(sys.solve(Matrix::Ones(3, 3)).allFinite());
}

}  // namespace lsmap

namespace lsmap {

// Issue 15: a vertex whose only face has collinear corners gets no cotangent
// weight; the error names the file and that face, not "component (1 vertices)".
TEST(DegenerateFaces, CollinearFaceUnderTheCotangentLaplacianIsNamed) {
  const Mesh t = test::torus(8, 6);
  Points v(t.num_vertices() + 1, 3);
  v.topRows(t.num_vertices()) = t.vertices();
  v.row(t.num_vertices()) = (t.vertices().row(0) + t.vertices().row(1)) / 2;  // on edge 0-1
  Triangles f(t.num_faces() + 1, 3);
  f.topRows(t.num_faces()) = t.faces();
  f.row(t.num_faces()) << 0, t.num_vertices(), 1;
  const Mesh sliver(v, f, {}, {}, "sliver.off");
  const std::vector<MeshPoint> points = three_vertices();
  for (LaplacianType type : {LaplacianType::cotangent, LaplacianType::dec}) {
    LsMeshOptions o;
    o.laplacian = type;
    LeastSquaresMesh sys(sliver, o);
    try {
      sys.set_constraints(points);
      FAIL() << to_string(type);
    } catch (const InputError& e) {
      const std::string expected =
          "sliver.off: face " + std::to_string(t.num_faces()) + ": its corners (vertices 0, " +
          std::to_string(t.num_vertices()) + ", 1) are collinear or coincide, so the " +
          to_string(type) + " Laplacian gives it no weight, and vertex " +
          std::to_string(t.num_vertices()) + " is left connected";
      EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
    }
  }
  LeastSquaresMesh combinatorial(sliver);  // connectivity only: the vertex is connected
  combinatorial.set_constraints(points);
  EXPECT_TRUE(is_degenerate_face(sliver, t.num_faces()));
  EXPECT_FALSE(is_degenerate_face(sliver, 0));
}

}  // namespace lsmap
