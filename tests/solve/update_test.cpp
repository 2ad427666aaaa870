// Low-rank updates and downdates of the factor, and iterative refinement.

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>
#include <sstream>

#include "lsmap/solve/cholesky.h"
#include "systems.h"

namespace lsmap {
namespace {

using test::make_mesh_system;
using test::make_torus;
using test::relative_difference;

// C with `rank` columns. Vertex columns are alpha * e_v (a new vertex
// constraint); with `points`, every odd column is alpha * (w0 e_a + w1 e_b + w2 e_c)
// for a random triangle (a constraint on a point of it).
SparseMatrix constraint_columns(const test::GridMesh& mesh, Index rank, double alpha, unsigned seed,
                                bool points) {
  std::mt19937 rng(seed);
  const Index n = static_cast<Index>(mesh.vertices.rows());
  std::uniform_int_distribution<Index> vertex(0, n - 1);
  std::uniform_int_distribution<Index> face(0, static_cast<Index>(mesh.faces.rows()) - 1);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::vector<Triplet> t;
  for (Index j = 0; j < rank; ++j) {
    if (!points || j % 2 == 0) {
      t.emplace_back(vertex(rng), j, alpha);
    } else {
      const Index f = face(rng);
      double w[3] = {u(rng), u(rng), u(rng)};
      const double sum = w[0] + w[1] + w[2];
      for (int c = 0; c < 3; ++c) t.emplace_back(mesh.faces(f, c), j, alpha * w[c] / sum);
    }
  }
  SparseMatrix C(n, rank);
  C.setFromTriplets(t.begin(), t.end());
  return C;
}

SparseMatrix plus_outer(const SparseMatrix& A, const SparseMatrix& C, double sign = 1.0) {
  return A + sign * SparseMatrix(C * SparseMatrix(C.transpose()));
}

std::string scientific(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Normwise backward error ||A X - B|| / (||A|| ||X||).
double backward_error(const SparseMatrix& A, const Matrix& X, const Matrix& B) {
  return (A * X - B).norm() / (A.norm() * X.norm());
}

class Update : public ::testing::TestWithParam<std::tuple<FactorKind, Index>> {};

TEST_P(Update, VertexConstraintsMatchAFreshFactorization) {
  const auto [kind, rank] = GetParam();
  const auto mesh = make_torus(40, 25);
  const auto sys = make_mesh_system(mesh, test::spread_vertices(1000, 5));
  SolverOptions options;
  options.kind = kind;
  CholeskySolver solver(options);
  solver.compute(sys.K);
  const Matrix X0 = solver.solve(sys.rhs);

  const SparseMatrix C =
      constraint_columns(mesh, rank, sys.alpha, 7 + static_cast<unsigned>(rank), false);
  const SparseMatrix K1 = plus_outer(sys.K, C);
  const Matrix B1 = sys.rhs + test::random_dense(1000, 3, 5);
  solver.update(C);
  EXPECT_FALSE(solver.is_supernodal());
  EXPECT_TRUE(solver.factorized());
  EXPECT_EQ(solver.info().update_rank, rank);

  CholeskySolver fresh(options);
  fresh.compute(K1);
  const Matrix expected = fresh.solve(B1);
  EXPECT_LT(relative_difference(solver.solve(B1), expected), 1e-8) << "rank " << rank;
  EXPECT_LT(relative_difference(solver.solve_refined(B1), expected), 1e-10) << "rank " << rank;
  // The kept matrix is exactly K + C C^T.
  EXPECT_LT(
      (SparseMatrix(solver.matrix()) - SparseMatrix(K1.triangularView<Eigen::Lower>())).norm(),
      1e-12 * K1.norm());

  // factorize() discards the updates and restores the requested kind.
  solver.factorize(sys.K);
  EXPECT_EQ(solver.is_supernodal(), kind == FactorKind::supernodal);
  EXPECT_EQ(solver.info().update_rank, 0);
  EXPECT_LT(relative_difference(solver.solve(sys.rhs), X0), 1e-12);
}

TEST_P(Update, PointConstraintsAreAsAccurateAsAFreshFactorization) {
  // alpha = 1e6 rows with three barycentric weights make K + C C^T very badly
  // conditioned (about 1e16): two exact solvers on the fresh matrix (CHOLMOD and
  // Eigen) already differ by ~1e-5. The updated factor must be as good: small
  // backward error, and no farther from a fresh solve than the two fresh ones
  // are from each other.
  const auto [kind, rank] = GetParam();
  const auto mesh = make_torus(40, 25);
  const auto sys = make_mesh_system(mesh, test::spread_vertices(1000, 5));
  SolverOptions options;
  options.kind = kind;
  CholeskySolver solver(options);
  solver.compute(sys.K);
  const SparseMatrix C =
      constraint_columns(mesh, rank, sys.alpha, 17 + static_cast<unsigned>(rank), true);
  const SparseMatrix K1 = plus_outer(sys.K, C);
  const Matrix B1 = sys.rhs + test::random_dense(1000, 3, 6);
  solver.update(C);

  const Matrix fresh = solve_spd(K1, B1, options);
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(K1);
  const Matrix independent = ldlt.solve(B1);
  const double spread = relative_difference(independent, fresh);
  const Matrix X = solver.solve(B1);
  const Matrix Xr = solver.solve_refined(B1);
  EXPECT_LT(backward_error(K1, X, B1), 1e-15);
  EXPECT_LT(backward_error(K1, Xr, B1), 1e-15);
  EXPECT_LT(relative_difference(X, fresh), 10 * spread + 1e-10) << "rank " << rank;
  EXPECT_LT(relative_difference(Xr, fresh), 10 * spread + 1e-10) << "rank " << rank;
}

TEST_P(Update, UnitScaleUpdateDowndatesBackExactly) {
  const auto [kind, rank] = GetParam();
  const auto mesh = make_torus(30, 30);
  const auto sys = make_mesh_system(mesh, test::spread_vertices(900, 4));
  SolverOptions options;
  options.kind = kind;
  CholeskySolver solver(options);
  solver.compute(sys.K);
  const Matrix X0 = solver.solve(sys.rhs);
  const SparseMatrix C =
      constraint_columns(mesh, rank, 1.0, 99 + static_cast<unsigned>(rank), true);
  solver.update(C);
  CholeskySolver fresh(options);
  fresh.compute(plus_outer(sys.K, C));
  EXPECT_LT(relative_difference(solver.solve(sys.rhs), fresh.solve(sys.rhs)), 1e-10);
  solver.downdate(C);
  EXPECT_EQ(solver.info().update_rank, 2 * rank);
  EXPECT_LT(relative_difference(solver.solve(sys.rhs), X0), 1e-10);
  EXPECT_LT(relative_difference(solver.solve_refined(sys.rhs), X0), 1e-12);
  EXPECT_LT(
      (SparseMatrix(solver.matrix()) - SparseMatrix(sys.K.triangularView<Eigen::Lower>())).norm(),
      1e-12 * sys.K.norm());
}

TEST_P(Update, AlphaDowndateIsInaccurateUntilFactorize) {
  // Documented limitation (NOTES: never downdate an alpha constraint): removing
  // alpha^2 = 1e12 from a diagonal of about 1 cancels ~12 digits of the factor.
  const auto [kind, rank] = GetParam();
  const auto mesh = make_torus(40, 25);
  const auto sys = make_mesh_system(mesh, test::spread_vertices(1000, 5));
  SolverOptions options;
  options.kind = kind;
  CholeskySolver solver(options);
  solver.compute(sys.K);
  const Matrix X0 = solver.solve(sys.rhs);
  const SparseMatrix C =
      constraint_columns(mesh, rank, sys.alpha, 7 + static_cast<unsigned>(rank), false);
  solver.update(C);
  solver.downdate(C);
  EXPECT_TRUE(solver.factorized());
  const double error = relative_difference(solver.solve_refined(sys.rhs, 2), X0);
  RecordProperty("alpha_downdate_error", scientific(error));
  EXPECT_LT(error, 1e-1);                           // usable as a starting guess, not as a solution
  solver.factorize(SparseMatrix(solver.matrix()));  // the kept matrix is exact again
  EXPECT_LT(relative_difference(solver.solve(sys.rhs), X0), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(KindsAndRanks, Update,
                         ::testing::Combine(::testing::Values(FactorKind::supernodal,
                                                              FactorKind::simplicial),
                                            ::testing::Values<Index>(1, 8, 32)),
                         [](const auto& info) {
                           return to_string(std::get<0>(info.param)) + "_rank" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(Update, ConstraintRowsMoveTheSolutionToNewTargets) {
  // Adding constraints the least-squares-mesh way: K += alpha^2 e_v e_v^T and
  // rhs += alpha^2 c_v; the solution then reproduces the new targets.
  const auto mesh = make_torus(30, 20);
  auto sys = make_mesh_system(mesh, test::spread_vertices(600, 3));
  CholeskySolver solver;
  solver.compute(sys.K);
  const std::vector<Index> added = {17, 230, 411};
  std::vector<Triplet> t;
  Matrix rhs = sys.rhs;
  for (size_t k = 0; k < added.size(); ++k) {
    t.emplace_back(added[k], static_cast<Index>(k), sys.alpha);
    rhs.row(added[k]) += sys.alpha * sys.alpha * Eigen::RowVector3d(1, 2, 3);
  }
  SparseMatrix C(600, 3);
  C.setFromTriplets(t.begin(), t.end());
  solver.update(C);
  const Matrix X = solver.solve_refined(rhs);
  for (Index v : added) EXPECT_LT((X.row(v) - Eigen::RowVector3d(1, 2, 3)).norm(), 1e-9);
}

TEST(Update, RefinementRemovesTheDriftOfManyAlphaUpdates) {
  const auto mesh = make_torus(60, 40);
  const Index n = 2400;
  const auto sys = make_mesh_system(mesh, test::spread_vertices(n, 4));
  CholeskySolver solver;
  solver.compute(sys.K);
  std::mt19937 rng(2024);
  std::uniform_int_distribution<Index> vertex(0, n - 1);
  std::vector<Triplet> all;
  Matrix rhs = sys.rhs;
  for (Index j = 0; j < 300; ++j) {
    const Index v = vertex(rng);
    SparseMatrix c(n, 1);
    c.insert(v, 0) = sys.alpha;
    solver.update(c);
    all.emplace_back(v, j, sys.alpha);
    rhs.row(v) += sys.alpha * sys.alpha * mesh.vertices.row(v) * 1.1;
  }
  SparseMatrix C(n, 300);
  C.setFromTriplets(all.begin(), all.end());
  CholeskySolver fresh;
  fresh.compute(plus_outer(sys.K, C));
  const Matrix expected = fresh.solve(rhs);
  const double unrefined = relative_difference(solver.solve(rhs), expected);
  const double refined = relative_difference(solver.solve_refined(rhs), expected);
  RecordProperty("unrefined", scientific(unrefined));
  RecordProperty("refined", scientific(refined));
  EXPECT_LT(refined, 1e-11);
  EXPECT_LT(refined, unrefined);
  EXPECT_LT(unrefined, 1e-4);  // drifted, but not broken
}

TEST(Update, EmptyUpdateIsANoOp) {
  const auto sys = make_mesh_system(make_torus(20, 20), test::spread_vertices(400, 3));
  CholeskySolver solver;
  solver.compute(sys.K);
  solver.update(SparseMatrix(400, 0));
  solver.update(SparseMatrix(400, 2));
  EXPECT_TRUE(solver.is_supernodal());
  EXPECT_EQ(solver.info().update_rank, 0);
}

}  // namespace
}  // namespace lsmap
