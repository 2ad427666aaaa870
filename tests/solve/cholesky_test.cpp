// CholeskySolver: solves against an independent solver (Eigen's SimplicialLDLT).

#include "lsmap/solve/cholesky.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <thread>
#include <tuple>

#include "systems.h"

namespace lsmap {
namespace {

using test::make_mesh_system;
using test::make_torus;
using test::random_dense;
using test::random_spd;
using test::relative_difference;
using test::relative_residual;

Matrix eigen_ldlt_solve(const SparseMatrix& A, const Matrix& B) {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  return ldlt.solve(B);
}

// ---------------------------------------------------------------------------
// Random sparse SPD systems, several sizes and seeds, 1, 3 and 32 right-hand sides.

class RandomSpd : public ::testing::TestWithParam<std::tuple<Index, unsigned>> {};

TEST_P(RandomSpd, ResidualAndAgreementWithEigen) {
  const auto [n, seed] = GetParam();
  const SparseMatrix A = random_spd(n, seed);
  CholeskySolver solver;
  solver.compute(A);
  ASSERT_TRUE(solver.factorized());
  EXPECT_EQ(solver.rows(), n);
  for (Index k : {1, 3, 32}) {
    const Matrix B = random_dense(n, k, seed + 100 * static_cast<unsigned>(k));
    const Matrix X = solver.solve(B);
    ASSERT_EQ(X.rows(), n);
    ASSERT_EQ(X.cols(), k);
    EXPECT_LT(relative_residual(A, X, B), 1e-10) << "n=" << n << " k=" << k;
    EXPECT_LT(relative_difference(X, eigen_ldlt_solve(A, B)), 1e-10) << "n=" << n << " k=" << k;
  }
}

INSTANTIATE_TEST_SUITE_P(SizesAndSeeds, RandomSpd,
                         ::testing::Combine(::testing::Values<Index>(1, 7, 200, 1000),
                                            ::testing::Values(1u, 2u, 3u)));

TEST(CholeskySolver, LowerTriangleAndUncompressedInputGiveTheSameSolution) {
  const SparseMatrix A = random_spd(500, 11);
  const Matrix B = random_dense(500, 3, 12);
  const Matrix X_full = solve_spd(A, B);

  SparseMatrix lower = A.triangularView<Eigen::Lower>();
  EXPECT_LT(relative_difference(solve_spd(lower, B), X_full), 1e-13);

  SparseMatrix uncompressed = A;
  uncompressed.uncompress();
  ASSERT_FALSE(uncompressed.isCompressed());
  EXPECT_LT(relative_difference(solve_spd(uncompressed, B), X_full), 1e-13);

  // The strict upper triangle is ignored: garbage there changes nothing.
  SparseMatrix skewed = A;
  for (Index j = 0; j < skewed.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(skewed, j); it; ++it)
      if (it.row() < it.col()) it.valueRef() = 1e3;
  EXPECT_LT(relative_difference(solve_spd(skewed, B), X_full), 1e-13);
}

TEST(CholeskySolver, FactorizeReusesAnalysisForNewValues) {
  const SparseMatrix A = random_spd(400, 5);
  SparseMatrix A2 = A;
  A2.diagonal() *= 3.0;
  const Matrix B = random_dense(400, 4, 6);
  CholeskySolver solver;
  solver.compute(A);
  const double analyze = solver.analyze_seconds();
  solver.factorize(A2);
  EXPECT_EQ(solver.analyze_seconds(), analyze);
  EXPECT_LT(relative_residual(A2, solver.solve(B), B), 1e-12);

  // A subset of the analyzed pattern is accepted too.
  SparseMatrix diagonal_only(400, 400);
  diagonal_only.setIdentity();
  solver.factorize(diagonal_only);
  EXPECT_LT(relative_difference(solver.solve(B), B), 1e-15);
}

TEST(CholeskySolver, SolveIntoCallerStorage) {
  const Index n = 300;
  const SparseMatrix A = random_spd(n, 21);
  const Matrix B = random_dense(n, 6, 22);
  CholeskySolver solver;
  solver.compute(A);
  const Matrix expected = solver.solve(B);

  Matrix X(n, 6);
  solver.solve(B, X);  // direct: contiguous output
  EXPECT_LT(relative_difference(X, expected), 1e-15);

  Matrix wide = Matrix::Zero(n, 10);  // a block of whole columns is contiguous too
  solver.solve(B, wide.middleCols(2, 6));
  EXPECT_LT(relative_difference(wide.middleCols(2, 6), expected), 1e-15);
  EXPECT_EQ(wide.leftCols(2).norm(), 0.0);
  EXPECT_EQ(wide.rightCols(2).norm(), 0.0);

  Matrix tall = Matrix::Zero(n + 5, 6);  // strided output goes through the workspace
  solver.solve(B, tall.topRows(n));
  EXPECT_LT(relative_difference(tall.topRows(n), expected), 1e-15);
  EXPECT_EQ(tall.bottomRows(5).norm(), 0.0);

  Matrix inplace = B;  // X may be B
  solver.solve(inplace, inplace);
  EXPECT_LT(relative_difference(inplace, expected), 1e-15);

  const Matrix tallB = Matrix::Random(n + 3, 6);  // a strided right-hand side
  const Matrix sub = tallB.topRows(n);
  EXPECT_LT(relative_difference(solver.solve(tallB.topRows(n)), solver.solve(sub)), 1e-15);

  // Changing column counts reuse / regrow the workspace correctly.
  for (Index k : {1, 32, 3, 32, 1, 0}) {
    const Matrix Bk = random_dense(n, k, 30 + static_cast<unsigned>(k));
    const Matrix Xk = solver.solve(Bk);
    ASSERT_EQ(Xk.cols(), k);
    if (k > 0) {
      EXPECT_LT(relative_residual(A, Xk, Bk), 1e-12);
    }
  }
}

TEST(CholeskySolver, ConcurrentSolvesOnOneFactor) {
  const auto sys = make_mesh_system(make_torus(50, 40), test::spread_vertices(2000, 5));
  const SparseMatrix& A = sys.K;
  const Index n = 2000;
  CholeskySolver solver;
  solver.compute(A);
  std::vector<Matrix> B, X(4);
  for (unsigned t = 0; t < 4; ++t) B.push_back(random_dense(n, 3 + t, 50 + t));
  std::vector<std::thread> threads;
  for (size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep) X[t] = solver.solve(B[t]);
    });
  }
  for (auto& th : threads) th.join();
  for (size_t t = 0; t < 4; ++t) {
    EXPECT_LT(relative_difference(X[t], solver.solve(B[t])), 1e-12);
  }
}

// Solvers are independent across threads: two analyses at once (METIS draws
// from one process-wide random generator) must order, and so solve, exactly as
// each does alone. Before the analyses were serialized, runs at two threads
// gave other permutations and solutions differing in the last bits.
TEST(CholeskySolver, ConcurrentAnalysesGiveTheSameFactorsAsAlone) {
  const std::vector<test::MeshSystem> systems = {
      make_mesh_system(make_torus(60, 40), test::spread_vertices(2400, 7)),
      make_mesh_system(make_torus(45, 50), test::spread_vertices(2250, 9, 3))};
  std::vector<Matrix> B, alone;
  std::vector<std::int64_t> nnz;
  for (unsigned i = 0; i < systems.size(); ++i) {
    B.push_back(random_dense(systems[i].K.rows(), 3, 70 + i));
    CholeskySolver solver;
    solver.compute(systems[i].K);
    alone.push_back(solver.solve(B[i]));
    nnz.push_back(solver.factor_nnz());
  }
  for (int rep = 0; rep < 6; ++rep) {
    std::vector<Matrix> X(systems.size());
    std::vector<std::int64_t> got(systems.size());
    std::vector<std::thread> threads;
    for (size_t i = 0; i < systems.size(); ++i) {
      threads.emplace_back([&, i] {
        CholeskySolver solver;
        solver.compute(systems[i].K);
        X[i] = solver.solve(B[i]);
        got[i] = solver.factor_nnz();
      });
    }
    for (auto& th : threads) th.join();
    for (size_t i = 0; i < systems.size(); ++i) {
      EXPECT_EQ(got[i], nnz[i]) << "system " << i << ", repetition " << rep;
      EXPECT_TRUE(X[i] == alone[i])
          << "system " << i << ", repetition " << rep << ": max difference "
          << (X[i] - alone[i]).cwiseAbs().maxCoeff();
    }
  }
}

TEST(CholeskySolver, MoveKeepsTheFactor) {
  const SparseMatrix A = random_spd(100, 61);
  const Matrix B = random_dense(100, 2, 62);
  CholeskySolver a;
  a.compute(A);
  CholeskySolver b(std::move(a));
  EXPECT_LT(relative_residual(A, b.solve(B), B), 1e-12);
  CholeskySolver c;
  c = std::move(b);
  EXPECT_LT(relative_residual(A, c.solve(B), B), 1e-12);
  EXPECT_THROW(b.solve(B), UsageError);  // NOLINT(bugprone-use-after-move)
  EXPECT_FALSE(b.info().analyzed);       // NOLINT(bugprone-use-after-move)
}

TEST(CholeskySolver, InfoReportsTheFactor) {
  const auto sys = make_mesh_system(make_torus(30, 30), test::spread_vertices(900, 4));
  CholeskySolver solver;
  EXPECT_FALSE(solver.analyzed());
  EXPECT_EQ(solver.factor_nnz(), 0);
  solver.analyze(sys.K);
  EXPECT_TRUE(solver.analyzed());
  EXPECT_FALSE(solver.factorized());
  EXPECT_GT(solver.factor_nnz(), sys.K.nonZeros() / 2);
  solver.factorize(sys.K);
  const SolverInfo info = solver.info();
  EXPECT_EQ(info.rows, 900);
  EXPECT_TRUE(info.factorized);
  EXPECT_TRUE(info.supernodal);
  EXPECT_TRUE(solver.is_supernodal());
  EXPECT_EQ(info.ordering, "metis");
  EXPECT_EQ(info.factor_nnz, solver.factor_nnz());
  EXPECT_GT(info.factor_flops, 0);
  EXPECT_GE(info.analyze_seconds, 0);
  EXPECT_GE(info.factorize_seconds, 0);
  EXPECT_GE(info.threads, 1);
  EXPECT_EQ(solver.threads(), info.threads);
  EXPECT_EQ(solver.options().ordering, Ordering::metis);
  EXPECT_EQ(to_string(Ordering::amd), "amd");
  EXPECT_EQ(to_string(FactorKind::simplicial), "simplicial");
}

// ---------------------------------------------------------------------------
// Mesh systems L^T L + alpha^2 S^T S, every ordering and factor kind.

class MeshSystems : public ::testing::TestWithParam<std::tuple<Ordering, FactorKind>> {};

TEST_P(MeshSystems, TorusAndGridAgreeWithEigenAndHitTheTargets) {
  const auto [ordering, kind] = GetParam();
  SolverOptions options;
  options.ordering = ordering;
  options.kind = kind;
  for (const bool torus : {true, false}) {
    const auto mesh = torus ? make_torus(40, 30) : test::make_grid(35, 25);
    const Index n = static_cast<Index>(mesh.vertices.rows());
    const auto sys = make_mesh_system(mesh, test::spread_vertices(n, 7, 3));
    CholeskySolver solver(options);
    solver.compute(sys.K);
    EXPECT_EQ(solver.is_supernodal(), kind == FactorKind::supernodal);
    EXPECT_EQ(solver.info().ordering,
              ordering == Ordering::natural ? "natural" : to_string(ordering));
    const Matrix X = solver.solve(sys.rhs);
    const Matrix expected = eigen_ldlt_solve(sys.K, sys.rhs);
    EXPECT_LT(relative_difference(X, expected), 1e-8) << (torus ? "torus" : "grid");
    for (size_t k = 0; k < sys.constrained.size(); ++k) {
      const Eigen::RowVector3d got = X.row(sys.constrained[k]);
      EXPECT_LT((got - sys.targets.row(static_cast<Index>(k))).norm(), 1e-9)
          << "constraint " << k << (torus ? " torus" : " grid");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    OrderingsAndKinds, MeshSystems,
    ::testing::Combine(::testing::Values(Ordering::metis, Ordering::amd, Ordering::natural),
                       ::testing::Values(FactorKind::supernodal, FactorKind::simplicial)),
    [](const auto& info) {
      return to_string(std::get<0>(info.param)) + "_" + to_string(std::get<1>(info.param));
    });

TEST(CholeskySolver, OrderingsAndKindsGiveTheSameAnswer) {
  const auto sys = make_mesh_system(make_torus(50, 40), test::spread_vertices(2000, 5));
  const Matrix reference = solve_spd(sys.K, sys.rhs);
  std::int64_t metis_nnz = 0, natural_nnz = 0;
  for (Ordering ordering : {Ordering::metis, Ordering::amd, Ordering::natural}) {
    for (FactorKind kind : {FactorKind::supernodal, FactorKind::simplicial}) {
      CholeskySolver solver({ordering, kind});
      solver.compute(sys.K);
      EXPECT_LT(relative_difference(solver.solve(sys.rhs), reference), 1e-9)
          << to_string(ordering) << " " << to_string(kind);
      if (kind == FactorKind::simplicial && ordering == Ordering::metis)
        metis_nnz = solver.factor_nnz();
      if (kind == FactorKind::simplicial && ordering == Ordering::natural)
        natural_nnz = solver.factor_nnz();
    }
  }
  EXPECT_LT(metis_nnz, natural_nnz);  // a fill-reducing ordering reduces fill
}

TEST(CholeskySolver, MultiRhsBlockEqualsColumnByColumn) {
  const auto sys = make_mesh_system(make_torus(30, 20), test::spread_vertices(600, 6));
  CholeskySolver solver;
  solver.compute(sys.K);
  const Matrix B = random_dense(600, 32, 77);
  const Matrix X = solver.solve(B);
  for (Index j = 0; j < 32; ++j) {
    const Matrix xj = solver.solve(B.col(j));
    EXPECT_LT((X.col(j) - xj).norm(), 1e-10 * xj.norm());
  }
}

}  // namespace
}  // namespace lsmap
