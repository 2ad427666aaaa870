// SharedAnalysis: a second solver of the same pattern copies the first one's
// symbolic analysis, and solves exactly as a solver with its own analysis.

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <thread>

#include "lsmap/solve/cholesky.h"
#include "systems.h"

namespace lsmap {
namespace {

using test::make_mesh_system;
using test::make_torus;
using test::random_dense;
using test::random_spd;
using test::relative_residual;

// Two least-squares-mesh systems on one torus connectivity, with other
// positions (the second torus is stretched) and other constrained vertices:
// other values, the same pattern (vertex constraints only touch the diagonal).
struct SamePatternPair {
  test::MeshSystem first, second;
};

SamePatternPair same_pattern_pair() {
  test::GridMesh a = make_torus(60, 40);
  test::GridMesh b = a;
  b.vertices.col(0) *= 1.7;
  b.vertices.col(2) *= 0.6;
  return {make_mesh_system(a, test::spread_vertices(2400, 7)),
          make_mesh_system(b, test::spread_vertices(2400, 11, 5), 1e6, -0.4)};
}

double max_difference(const Matrix& a, const Matrix& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(SharedAnalysis, SecondSolverOfThePatternReusesItAndSolvesAsAlone) {
  const SamePatternPair p = same_pattern_pair();
  const Matrix B = random_dense(p.second.K.rows(), 3, 80);

  CholeskySolver alone;
  alone.compute(p.second.K);
  const Matrix expected = alone.solve(B);

  SharedAnalysis shared;
  CholeskySolver first, second;
  first.compute(p.first.K, shared);
  second.compute(p.second.K, shared);
  EXPECT_EQ(shared.analyses(), 1);
  EXPECT_EQ(shared.reuses(), 1);
  EXPECT_EQ(second.factor_nnz(), alone.factor_nnz());
  EXPECT_EQ(second.info().ordering, "metis");

  const Matrix X = second.solve(B);
  EXPECT_TRUE(X == expected) << "max difference " << max_difference(X, expected);
  EXPECT_LT(relative_residual(p.second.K, X, B), 1e-9);
  // The first solver is unaffected by sharing too.
  CholeskySolver first_alone;
  first_alone.compute(p.first.K);
  EXPECT_TRUE(first.solve(B) == first_alone.solve(B));
}

TEST(SharedAnalysis, UpdatesAndRefactorizationsWorkOnAReusedAnalysis) {
  const SamePatternPair p = same_pattern_pair();
  const Matrix B = random_dense(p.second.K.rows(), 2, 81);
  SharedAnalysis shared;
  CholeskySolver first, second;
  first.compute(p.first.K, shared);
  second.compute(p.second.K, shared);
  ASSERT_EQ(shared.reuses(), 1);

  // One vertex constraint added as an update; compare with a fresh factorization.
  const Index n = p.second.K.rows();
  std::vector<Triplet> t = {{17, 0, 1e3}};
  SparseMatrix C(n, 1);
  C.setFromTriplets(t.begin(), t.end());
  second.update(C);
  SparseMatrix K2 = p.second.K + SparseMatrix(C * C.transpose());
  const Matrix X = second.solve_refined(B);
  EXPECT_LT(relative_residual(K2, X, B), 1e-9);
  second.factorize(K2);
  EXPECT_LT(relative_residual(K2, second.solve(B), B), 1e-9);
}

TEST(SharedAnalysis, AnotherPatternIsAnalyzedAnew) {
  const test::MeshSystem torus =
      make_mesh_system(make_torus(60, 40), test::spread_vertices(2400, 7));
  const SparseMatrix other_pattern = random_spd(2400, 82);  // same n, other pattern
  const test::MeshSystem smaller =
      make_mesh_system(make_torus(30, 40), test::spread_vertices(1200, 5));
  SharedAnalysis shared;
  CholeskySolver a, b, c;
  a.compute(torus.K, shared);
  b.compute(other_pattern, shared);
  c.compute(smaller.K, shared);
  EXPECT_EQ(shared.analyses(), 3);
  EXPECT_EQ(shared.reuses(), 0);
  const Matrix B = random_dense(2400, 3, 83);
  EXPECT_LT(relative_residual(other_pattern, b.solve(B), B), 1e-10);
  CholeskySolver alone;
  alone.compute(other_pattern);
  EXPECT_TRUE(b.solve(B) == alone.solve(B));
}

TEST(SharedAnalysis, OtherOrderingOrKindIsNotReused) {
  const SamePatternPair p = same_pattern_pair();
  SharedAnalysis shared;
  CholeskySolver metis;
  SolverOptions amd_options;
  amd_options.ordering = Ordering::amd;
  CholeskySolver amd(amd_options);
  SolverOptions simplicial_options;
  simplicial_options.kind = FactorKind::simplicial;
  CholeskySolver simplicial(simplicial_options);
  metis.compute(p.first.K, shared);
  amd.compute(p.second.K, shared);
  simplicial.compute(p.second.K, shared);
  EXPECT_EQ(shared.reuses(), 0);
  EXPECT_EQ(shared.analyses(), 3);
  EXPECT_EQ(amd.info().ordering, "amd");
  EXPECT_FALSE(simplicial.is_supernodal());
}

// Both sides of a map analyze at once (two threads): the second waits for the
// first, copies its analysis, and both solve exactly as alone.
TEST(SharedAnalysis, ConcurrentAnalysesShareOneOrdering) {
  const SamePatternPair p = same_pattern_pair();
  const std::vector<const SparseMatrix*> K = {&p.first.K, &p.second.K};
  const Matrix B = random_dense(p.first.K.rows(), 3, 84);
  std::vector<Matrix> alone;
  for (const SparseMatrix* k : K) {
    CholeskySolver s;
    s.compute(*k);
    alone.push_back(s.solve(B));
  }
  for (int rep = 0; rep < 4; ++rep) {
    SharedAnalysis shared;
    std::vector<Matrix> X(2);
    std::vector<std::thread> threads;
    for (size_t i = 0; i < 2; ++i) {
      threads.emplace_back([&, i] {
        CholeskySolver s;
        s.compute(*K[i], shared);
        X[i] = s.solve(B);
      });
    }
    for (auto& th : threads) th.join();
    EXPECT_EQ(shared.analyses(), 1) << "repetition " << rep;
    EXPECT_EQ(shared.reuses(), 1) << "repetition " << rep;
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_TRUE(X[i] == alone[i]) << "side " << i << ", repetition " << rep << ": max difference "
                                    << max_difference(X[i], alone[i]);
    }
  }
}

TEST(SharedAnalysis, MovedFromSharedAnalysisIsAUsageError) {
  SharedAnalysis shared;
  SharedAnalysis taken = std::move(shared);
  CholeskySolver s;
  EXPECT_THROW(s.analyze(random_spd(10, 85), shared), UsageError);
  EXPECT_EQ(shared.reuses(), 0);
  s.analyze(random_spd(10, 85), taken);
  EXPECT_EQ(taken.analyses(), 1);
}

}  // namespace
}  // namespace lsmap
