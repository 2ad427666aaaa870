// Least-squares meshes (§5.1) against independent solves and known properties.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "lsmap/lsmesh/sampling.h"
#include "test_data.h"

namespace lsmap {
namespace {

using test::torus;

std::vector<MeshPoint> vertex_points(const std::vector<Index>& ids) {
  std::vector<MeshPoint> out;
  for (Index i : ids) out.push_back(MeshPoint::at_vertex(i));
  return out;
}

Points targets_of(const Mesh& m, const std::vector<MeshPoint>& pts) {
  Points t(static_cast<Index>(pts.size()), 3);
  for (size_t j = 0; j < pts.size(); ++j)
    t.row(static_cast<Index>(j)) = pts[j].position(m.vertices()).transpose();
  return t;
}

}  // namespace

TEST(LeastSquaresMesh, AgreesWithIndependentNormalEquationsSolve) {
  const Mesh m = torus(20, 12);
  const auto pts = vertex_points(farthest_point_sampling(m, 15));
  Points targets = targets_of(m, pts);
  targets.col(0) *= 1.3;  // a different shape, so the answer is not the input
  for (const LaplacianType type : {LaplacianType::combinatorial, LaplacianType::cotangent}) {
    LsMeshOptions opt;
    opt.laplacian = type;
    opt.alpha = 1e3;  // moderate weight: the independent solve stays well conditioned
    const Points x = least_squares_mesh(m, pts, targets, opt);
    // Independent: assemble A = [L; αS], solve AᵀA x = Aᵀb with Eigen's LDLᵀ.
    const SparseMatrix L = laplacian(m, type);
    std::vector<Triplet> st;
    for (size_t j = 0; j < pts.size(); ++j)
      st.emplace_back(static_cast<Index>(j), pts[j].vertices[0], opt.alpha);
    SparseMatrix S(static_cast<Index>(pts.size()), m.num_vertices());
    S.setFromTriplets(st.begin(), st.end());
    const SparseMatrix AtA = SparseMatrix(L.transpose()) * L + SparseMatrix(S.transpose()) * S;
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(AtA);
    ASSERT_EQ(ldlt.info(), Eigen::Success);
    const Matrix ref =
        ldlt.solve(Matrix(SparseMatrix(S.transpose()) * (opt.alpha * Matrix(targets))));
    EXPECT_LT((Matrix(x) - ref).norm() / ref.norm(), 1e-9) << to_string(type);
  }
}

TEST(LeastSquaresMesh, ReproducesVertexAndBarycentricConstraints) {
  const Mesh m = torus(30, 16);
  std::vector<MeshPoint> pts = vertex_points({0, 77, 200, 311, 400});
  pts.push_back(MeshPoint::on_face(m, 123, Vec3(0.2, 0.3, 0.5)));
  pts.push_back(MeshPoint::on_face(m, 700, Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3)));
  Points targets = targets_of(m, pts) * 2.0;  // scaled shape
  targets.row(2) += Eigen::RowVector3d(0.5, -0.2, 0.1);
  const Points x = least_squares_mesh(m, pts, targets);
  const double diag = m.bbox_diagonal();
  for (size_t j = 0; j < pts.size(); ++j) {
    const Vec3 got = pts[j].position(x);
    EXPECT_LT((got - targets.row(static_cast<Index>(j)).transpose()).norm(), 1e-6 * diag) << j;
  }
}

TEST(LeastSquaresMesh, HatFunctionsFormAPartitionOfUnity) {
  // K·1 = α² Sᵀ 1 for vertex constraints (L 1 = 0), so the hat functions sum to 1.
  const Mesh m = torus(24, 14);
  LeastSquaresMesh sys(m);
  sys.set_constraints(vertex_points(farthest_point_sampling(m, 12)));
  const Matrix H = sys.hat_functions(0, 12);
  ASSERT_EQ(H.cols(), 12);
  EXPECT_LT((H.rowwise().sum() - Matrix::Ones(m.num_vertices(), 1)).cwiseAbs().maxCoeff(), 1e-8);
  // Each hat is 1 at its own site and 0 at the other sites.
  for (Index j = 0; j < 12; ++j) {
    for (Index i = 0; i < 12; ++i) {
      const Index v = sys.constraints()[static_cast<size_t>(i)].vertices[0];
      EXPECT_NEAR(H(v, j), i == j ? 1.0 : 0.0, 1e-8);
    }
  }
}

TEST(LeastSquaresMesh, LowRankAdditionMatchesRefactorization) {
  const Mesh m = torus(30, 18);
  const auto all = vertex_points(farthest_point_sampling(m, 40));
  const Points targets = targets_of(m, all) * 1.5;
  LeastSquaresMesh incremental(m);
  incremental.set_constraints({all.begin(), all.begin() + 10});
  for (size_t j = 10; j < all.size(); j += 6) {
    incremental.add_constraints({all.begin() + static_cast<long>(j),
                                 all.begin() + static_cast<long>(std::min(all.size(), j + 6))});
  }
  ASSERT_EQ(incremental.num_constraints(), 40);
  LeastSquaresMesh fresh(m);
  fresh.set_constraints(all);
  const Matrix a = incremental.solve(targets, 1), b = fresh.solve(targets);
  EXPECT_LT((a - b).norm() / b.norm(), 1e-9);
}

TEST(LeastSquaresMesh, UnconstrainedComponentIsAnInputError) {
  // Two disjoint tori, constraints on the first only: K is singular.
  const Mesh a = torus(10, 6);
  Points v(2 * a.num_vertices(), 3);
  v << a.vertices(), a.vertices().rowwise() + Eigen::RowVector3d(5, 0, 0);
  Triangles f(2 * a.num_faces(), 3);
  f << a.faces(), a.faces().array() + a.num_vertices();
  const Mesh two(v, f, {}, {}, "two-tori");
  LeastSquaresMesh sys(two);
  try {
    sys.set_constraints(vertex_points({0, 5, 17}));
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two-tori: vertex 60"), std::string::npos) << e.what();
  }
  sys.set_constraints(vertex_points({0, 5, 17, 60}));  // one in each component: fine
  EXPECT_EQ(sys.num_constraints(), 4);
}

TEST(LeastSquaresMesh, BadArguments) {
  const Mesh m = torus(8, 6);
  LsMeshOptions opt;
  opt.alpha = -1;
  EXPECT_THROW(LeastSquaresMesh(m, opt), UsageError);
  LeastSquaresMesh sys(m);
  EXPECT_THROW(sys.set_constraints(vertex_points({0, 1000})), InputError);
  sys.set_constraints(vertex_points({0, 10}));
  EXPECT_THROW(sys.solve(Matrix::Zero(3, 3)), UsageError);
}

TEST(Sampling, FarthestPointIsDeterministicAndSpread) {
  const Mesh m = torus(40, 20);
  const auto a = farthest_point_sampling(m, 50), b = farthest_point_sampling(m, 50);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 50u);
  std::vector<Index> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  const auto r1 = random_sampling(m, 50, 3), r2 = random_sampling(m, 50, 3),
             r3 = random_sampling(m, 50, 4);
  EXPECT_EQ(r1, r2);
  EXPECT_NE(r1, r3);
}

// Fig. 5.1 on CGAL's armadillo (26002 vertices): more constraints, smaller
// error; at 1000 the mean vertex error is at most 0.5% of the diagonal.
TEST(LeastSquaresMesh, Figure51ArmadilloErrorFallsWithConstraints) {
  const Mesh m = read_mesh(test::cgal_mesh("armadillo.off"));
  ASSERT_EQ(m.num_vertices(), 26002);
  const double diag = m.bbox_diagonal();
  double previous = INFINITY;
  for (const Index k : {10, 100, 1000}) {
    const auto pts = vertex_points(farthest_point_sampling(m, k));
    const Points x = least_squares_mesh(m, pts, targets_of(m, pts));
    const double mean = (x - m.vertices()).rowwise().norm().mean() / diag;
    EXPECT_LT(mean, previous) << k;
    previous = mean;
    for (const auto& p : pts) {
      EXPECT_LT((x.row(p.vertices[0]) - m.vertices().row(p.vertices[0])).norm(), 1e-6 * diag);
    }
  }
  EXPECT_LE(previous, 0.005);
}

}  // namespace lsmap
