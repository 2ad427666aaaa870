// CholeskySolver on least-squares-mesh systems of a real mesh (the thesis' cow)
// with the project's own Laplacians (lsmap::laplacian) and reader (lsmap::io).

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "lsmap/io/mesh_io.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/solve/cholesky.h"
#include "systems.h"
#include "test_data.h"

namespace lsmap {
namespace {

// K = L^T L + alpha^2 S^T S and rhs = L^T L p + alpha^2 S^T c for k spread vertices.
struct System {
  SparseMatrix K;
  Matrix rhs;
  std::vector<Index> constrained;
  Matrix targets;
};

System lsmesh_system(const Mesh& mesh, const SparseMatrix& L, Index k) {
  const double alpha = 1e6;
  const Index n = mesh.num_vertices();
  System s;
  const SparseMatrix LtL = SparseMatrix(L.transpose()) * L;
  s.constrained = test::spread_vertices(n, k, 1);
  const Matrix p = mesh.vertices();
  s.targets = Matrix(k, 3);
  SparseMatrix StS(n, n);
  std::vector<Triplet> t;
  for (Index i = 0; i < k; ++i) {
    t.emplace_back(s.constrained[static_cast<size_t>(i)], s.constrained[static_cast<size_t>(i)],
                   alpha * alpha);
    s.targets.row(i) = 0.9 * p.row(s.constrained[static_cast<size_t>(i)]);
  }
  StS.setFromTriplets(t.begin(), t.end());
  s.K = LtL + StS;
  s.rhs = LtL * p;
  for (Index i = 0; i < k; ++i) {
    s.rhs.row(s.constrained[static_cast<size_t>(i)]) += alpha * alpha * s.targets.row(i);
  }
  return s;
}

TEST(RealMesh, CowLeastSquaresMeshAgreesWithEigen) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh cow = read_mesh(test::shared_data("paper/cow.obj"));
  ASSERT_GT(cow.num_vertices(), 1000);
  for (const LaplacianType type : {LaplacianType::combinatorial, LaplacianType::cotangent}) {
    const System s = lsmesh_system(cow, laplacian(cow, type), 12);
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(s.K);
    ASSERT_EQ(ldlt.info(), Eigen::Success);
    const Matrix expected = ldlt.solve(s.rhs);
    for (const FactorKind kind : {FactorKind::supernodal, FactorKind::simplicial}) {
      SolverOptions options;
      options.kind = kind;
      const Matrix X = solve_spd(s.K, s.rhs, options);
      EXPECT_LT(test::relative_difference(X, expected), 1e-8)
          << to_string(type) << " " << to_string(kind);
      for (size_t i = 0; i < s.constrained.size(); ++i) {
        EXPECT_LT((X.row(s.constrained[i]) - s.targets.row(static_cast<Index>(i))).norm(), 1e-9)
            << to_string(type) << " " << to_string(kind) << " constraint " << i;
      }
    }
  }
}

TEST(RealMesh, CowUpdatesMatchAFreshFactorization) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh cow = read_mesh(test::shared_data("paper/cow.obj"));
  const System s = lsmesh_system(cow, combinatorial_laplacian(cow), 6);
  CholeskySolver solver;
  solver.compute(s.K);
  const Index n = cow.num_vertices();
  std::vector<Triplet> t;
  const std::vector<Index> added = test::spread_vertices(n, 16, 7);
  for (size_t j = 0; j < added.size(); ++j) t.emplace_back(added[j], static_cast<Index>(j), 1e6);
  SparseMatrix C(n, static_cast<Index>(added.size()));
  C.setFromTriplets(t.begin(), t.end());
  solver.update(C);
  const SparseMatrix K1 = s.K + SparseMatrix(C * SparseMatrix(C.transpose()));
  const Matrix expected = solve_spd(K1, s.rhs);
  EXPECT_LT(test::relative_difference(solver.solve(s.rhs), expected), 1e-8);
  EXPECT_LT(test::relative_difference(solver.solve_refined(s.rhs), expected), 1e-11);
}

}  // namespace
}  // namespace lsmap
