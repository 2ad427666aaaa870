// CholeskySolver::solve_rows (sparse right-hand side, a few rows of the
// solution) against the full solve, and the pairing-round correction built on
// it (x_new = x_old + K_new^-1 r, r nonzero only at the new constraints).

#include <gtest/gtest.h>

#include <random>

#include "lsmap/solve/cholesky.h"
#include "systems.h"

namespace lsmap {
namespace {

using test::make_mesh_system;
using test::make_torus;
using test::random_spd;

std::vector<Index> random_rows(Index n, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Index> pick(0, n - 1);
  std::vector<Index> rows;
  for (int i = 0; i < count; ++i) rows.push_back(pick(rng));
  return rows;
}

// The dense right-hand side that solve_rows reads from (b_rows, b_values).
Matrix scatter(Index n, const std::vector<Index>& b_rows, const Matrix& b_values) {
  Matrix B = Matrix::Zero(n, b_values.cols());
  for (size_t i = 0; i < b_rows.size(); ++i) B.row(b_rows[i]) += b_values.row(Index(i));
  return B;
}

// max |solve_rows - full solve's rows| / max |full solve's rows|.
double row_error(const CholeskySolver& s, const std::vector<Index>& b_rows, const Matrix& b_values,
                 const std::vector<Index>& rows) {
  const Matrix full = s.solve(scatter(s.rows(), b_rows, b_values));
  const Matrix got = s.solve_rows(b_rows, b_values, rows);
  EXPECT_EQ(got.rows(), Index(rows.size()));
  EXPECT_EQ(got.cols(), b_values.cols());
  double diff = 0, scale = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    diff = std::max(diff, (got.row(Index(i)) - full.row(rows[i])).cwiseAbs().maxCoeff());
    scale = std::max(scale, full.row(rows[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 0);
  return diff / scale;
}

TEST(SolveRows, SimplicialAndSupernodalAgreeWithTheFullSolve) {
  const test::MeshSystem sys = make_mesh_system(make_torus(60, 40), test::spread_vertices(2400, 9));
  const SparseMatrix spd = random_spd(1500, 90);
  for (const SparseMatrix* A : {&sys.K, &spd}) {
    for (FactorKind kind : {FactorKind::simplicial, FactorKind::supernodal}) {
      SolverOptions o;
      o.kind = kind;
      CholeskySolver s(o);
      s.compute(*A);
      const Index n = A->rows();
      const std::vector<Index> b_rows = {3, n / 2, n / 2, n - 1};  // a repeated row adds up
      const Matrix b_values = test::random_dense(4, 3, 91);
      EXPECT_LT(row_error(s, b_rows, b_values, random_rows(n, 40, 92)), 1e-10)
          << "n " << n << ", " << to_string(kind);
      EXPECT_LT(row_error(s, b_rows, b_values, b_rows), 1e-10);
      EXPECT_EQ(s.is_supernodal(), kind == FactorKind::supernodal);  // never converted
    }
  }
}

TEST(SolveRows, AfterUpdatesAgreesWithTheFullSolve) {
  const test::MeshSystem sys = make_mesh_system(make_torus(60, 40), test::spread_vertices(2400, 9));
  CholeskySolver s;
  s.compute(sys.K);
  std::vector<Triplet> t = {{100, 0, 1e6}, {1300, 1, 1e6}};
  SparseMatrix C(2400, 2);
  C.setFromTriplets(t.begin(), t.end());
  s.update(C);  // simplicial from here on
  ASSERT_FALSE(s.is_supernodal());
  EXPECT_LT(row_error(s, {100, 1300}, test::random_dense(2, 3, 93), random_rows(2400, 200, 94)),
            1e-10);
}

// One pairing round on a least-squares-mesh system: k vertex constraints are
// added as an update, and the solution at the candidates' rows is the old one
// plus the sparse correction; returns its largest difference from a fresh
// factorization's solve of the updated system, relative to the solution's
// size. The old solution is the refined one (the scheme assumes
// K_old x_old = b_old; its residual is what the correction leaves out).
double round_correction_error(double alpha) {
  const test::GridMesh mesh = make_torus(60, 40);
  const std::vector<Index> constrained = test::spread_vertices(2400, 12);
  const test::MeshSystem sys = make_mesh_system(mesh, constrained, alpha);
  CholeskySolver s;
  s.compute(sys.K);
  const Matrix x_old = s.solve_refined(sys.rhs);

  // New constraints at 3 vertices, aimed a little off their old positions.
  const std::vector<Index> added = {77, 901, 1777};
  const double a2 = sys.alpha * sys.alpha;
  Matrix targets(3, 3);
  std::vector<Triplet> t;
  for (int i = 0; i < 3; ++i) {
    targets.row(i) = x_old.row(added[i]) + Eigen::RowVector3d(0.05, -0.02, 0.03);
    t.emplace_back(added[i], i, sys.alpha);
  }
  SparseMatrix C(2400, 3);
  C.setFromTriplets(t.begin(), t.end());
  s.update(C);
  // r = b_new - K_new x_old = alpha^2 (t - x_old) at the new rows (plus the old residual).
  Matrix r(3, 3);
  for (int i = 0; i < 3; ++i) r.row(i) = a2 * (targets.row(i) - x_old.row(added[i]));
  const std::vector<Index> candidates = random_rows(2400, 300, 95);
  const Matrix correction = s.solve_rows(added, r, candidates);

  Matrix rhs_new = sys.rhs;
  for (int i = 0; i < 3; ++i) rhs_new.row(added[i]) += a2 * targets.row(i);
  const SparseMatrix K_new = sys.K + SparseMatrix(C * C.transpose());
  CholeskySolver fresh;
  fresh.compute(K_new);
  const Matrix x_new = fresh.solve_refined(rhs_new, 2);
  double diff = 0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Eigen::RowVector3d got = x_old.row(candidates[i]) + correction.row(Index(i));
    diff = std::max(diff, (got - x_new.row(candidates[i])).cwiseAbs().maxCoeff());
  }
  // The correction is not negligible: the new constraints moved the candidates.
  EXPECT_GT(correction.cwiseAbs().maxCoeff(), 1e-3);
  return diff / x_new.cwiseAbs().maxCoeff();
}

TEST(SolveRows, PairingRoundCorrectionMatchesTheFullSolve) {
  // A well-conditioned system: the correction is exact to round-off.
  EXPECT_LT(round_correction_error(10), 1e-10);
  // alpha = 1e6 makes K's condition number ~1e16: two exact solvers agree to
  // ~1e-5 relative there (cholesky.h, update()), and so does the correction.
  EXPECT_LT(round_correction_error(1e6), 1e-4);
}

TEST(SolveRows, BadArguments) {
  const SparseMatrix A = random_spd(50, 96);
  CholeskySolver s;
  EXPECT_THROW(s.solve_rows({1}, Matrix::Ones(1, 1), {2}), UsageError);
  s.compute(A);
  EXPECT_THROW(s.solve_rows({1, 2}, Matrix::Ones(1, 1), {2}), InputError);
  EXPECT_THROW(s.solve_rows({50}, Matrix::Ones(1, 1), {2}), InputError);
  EXPECT_THROW(s.solve_rows({1}, Matrix::Ones(1, 1), {-1}), InputError);
  Matrix nan = Matrix::Ones(1, 1);
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(s.solve_rows({1}, nan, {2}), NumericalError);
  EXPECT_EQ(s.solve_rows({1}, Matrix::Ones(1, 2), {}).rows(), 0);
}

}  // namespace
}  // namespace lsmap
