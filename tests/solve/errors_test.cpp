// CholeskySolver errors: typed exceptions with useful messages, never a garbage result.

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "lsmap/solve/cholesky.h"
#include "systems.h"

namespace lsmap {
namespace {

using test::make_mesh_system;
using test::make_torus;

// Runs `f`, expects an exception of type E and returns its message.
template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Tridiagonal path-graph Laplacian: singular with an exactly zero last pivot
// in the natural order.
SparseMatrix path_laplacian(Index n) {
  std::vector<Triplet> t;
  for (Index i = 0; i + 1 < n; ++i) {
    t.emplace_back(i, i + 1, -1.0);
    t.emplace_back(i + 1, i, -1.0);
    t.emplace_back(i, i, 1.0);
    t.emplace_back(i + 1, i + 1, 1.0);
  }
  SparseMatrix L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

class Kinds : public ::testing::TestWithParam<FactorKind> {};

TEST_P(Kinds, NegativeDiagonalIsNotPositiveDefiniteAndNamesTheColumn) {
  SparseMatrix A = test::random_spd(300, 3);
  A.coeffRef(123, 123) = -5.0;
  SolverOptions options;
  options.kind = GetParam();
  CholeskySolver solver(options);
  const std::string what = message_of<NumericalError>([&] { solver.compute(A); });
  EXPECT_TRUE(contains(what, "not positive definite")) << what;
  EXPECT_TRUE(contains(what, "column")) << what;
  EXPECT_FALSE(solver.factorized());
  EXPECT_THROW(solver.solve(Matrix::Ones(300, 1)), UsageError);

  // A diagonal matrix fails exactly at the negative entry, whatever the order.
  SparseMatrix D(50, 50);
  D.setIdentity();
  D.coeffRef(31, 31) = -1.0;
  const std::string what_d = message_of<NumericalError>([&] { solver.compute(D); });
  EXPECT_TRUE(contains(what_d, "column 31 ")) << what_d;

  // The solver recovers with a good matrix.
  solver.compute(test::random_spd(300, 3));
  EXPECT_TRUE(solver.factorized());
}

TEST_P(Kinds, SingularLaplacianWithoutConstraintsIsRejected) {
  SolverOptions options;
  options.kind = GetParam();
  // Exactly singular: the path Laplacian in the natural order has a zero pivot.
  options.ordering = Ordering::natural;
  {
    CholeskySolver solver(options);
    const std::string what =
        message_of<NumericalError>([&] { solver.compute(path_laplacian(40)); });
    EXPECT_TRUE(contains(what, "column 39 ")) << what;
  }
  // L^T L of a closed mesh with no constraint: a round-off pivot; a tolerance
  // catches it whatever its sign, and the same tolerance accepts the constrained system.
  options.ordering = Ordering::metis;
  options.pivot_tolerance = 1e-9;
  const auto mesh = make_torus(30, 30);
  const auto free = make_mesh_system(mesh, {});
  const auto constrained = make_mesh_system(mesh, {0});
  CholeskySolver solver(options);
  const std::string what = message_of<NumericalError>([&] { solver.compute(free.LtL); });
  EXPECT_TRUE(contains(what, "not positive definite")) << what;
  EXPECT_TRUE(contains(what, "column")) << what;
  EXPECT_NO_THROW(solver.compute(constrained.K));
}

INSTANTIATE_TEST_SUITE_P(SupernodalAndSimplicial, Kinds,
                         ::testing::Values(FactorKind::supernodal, FactorKind::simplicial),
                         [](const auto& info) { return to_string(info.param); });

TEST(Errors, NonFiniteValuesAreRejectedBeforeCholmod) {
  SparseMatrix A = test::random_spd(100, 8);
  A.coeffRef(40, 17) = std::numeric_limits<double>::quiet_NaN();
  CholeskySolver solver;
  const std::string what = message_of<NumericalError>([&] { solver.compute(A); });
  EXPECT_TRUE(contains(what, "(40, 17)")) << what;
  EXPECT_FALSE(solver.factorized());

  // The strict upper triangle is not read by CHOLMOD, but a NaN/Inf there is still a bug.
  SparseMatrix B = test::random_spd(100, 8);
  B.coeffRef(17, 40) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solver.compute(B), NumericalError);

  solver.compute(test::random_spd(100, 8));
  Matrix rhs = Matrix::Ones(100, 2);
  rhs(5, 1) = std::numeric_limits<double>::infinity();
  const std::string what_rhs = message_of<NumericalError>([&] { solver.solve(rhs); });
  EXPECT_TRUE(contains(what_rhs, "(5, 1)")) << what_rhs;

  SparseMatrix C(100, 1);
  C.insert(3, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solver.update(C), NumericalError);
  EXPECT_TRUE(solver.factorized());
}

TEST(Errors, ShapesThatDoNotFit) {
  CholeskySolver solver;
  SparseMatrix rect(10, 12);
  const std::string what = message_of<InputError>([&] { solver.analyze(rect); });
  EXPECT_TRUE(contains(what, "10 x 12")) << what;

  const SparseMatrix A = test::random_spd(50, 9);
  solver.compute(A);
  const std::string what_rhs = message_of<InputError>([&] { solver.solve(Matrix::Ones(49, 3)); });
  EXPECT_TRUE(contains(what_rhs, "49 rows, expected 50")) << what_rhs;

  Matrix X(50, 2);
  EXPECT_THROW(solver.solve(Matrix::Ones(50, 3), X), InputError);
  EXPECT_THROW(solver.update(SparseMatrix(49, 1)), InputError);
  EXPECT_THROW(solver.factorize(test::random_spd(51, 9)), InputError);
  EXPECT_THROW(solver.refine(Matrix::Ones(50, 3), X), InputError);
}

TEST(Errors, CallsOutOfOrder) {
  CholeskySolver solver;
  const SparseMatrix A = test::random_spd(60, 10);
  EXPECT_THROW(solver.factorize(A), UsageError);
  EXPECT_THROW(solver.solve(Matrix::Ones(60, 1)), UsageError);
  EXPECT_THROW(solver.update(SparseMatrix(60, 1)), UsageError);
  solver.analyze(A);
  EXPECT_THROW(solver.solve(Matrix::Ones(60, 1)), UsageError);

  // A pattern that was not analyzed.
  SparseMatrix other = A;
  other.coeffRef(59, 0) += 0.01;
  other.coeffRef(0, 59) += 0.01;
  if (A.coeff(59, 0) == 0) {
    const std::string what = message_of<UsageError>([&] { solver.factorize(other); });
    EXPECT_TRUE(contains(what, "(59, 0)")) << what;
  }
}

TEST(Errors, DowndateThatBreaksDefinitenessLeavesNoFactor) {
  const auto sys = make_mesh_system(make_torus(20, 20), test::spread_vertices(400, 3));
  CholeskySolver solver;
  solver.compute(sys.K);
  SparseMatrix C(400, 1);
  C.insert(10, 0) = 1e3;  // removes 1e6 from a diagonal of about 1.2
  EXPECT_THROW(solver.downdate(C), NumericalError);
  EXPECT_FALSE(solver.factorized());
  EXPECT_THROW(solver.solve(sys.rhs), UsageError);
  solver.factorize(sys.K);
  EXPECT_TRUE(solver.factorized());
}

TEST(Errors, EmptyMatrix) {
  CholeskySolver solver;
  solver.compute(SparseMatrix(0, 0));
  EXPECT_EQ(solver.solve(Matrix(0, 3)).rows(), 0);
}

}  // namespace
}  // namespace lsmap
