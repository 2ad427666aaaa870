#include "lsmap/laplacian/laplacian.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "test_data.h"

#if __has_include("lsmap/io/mesh_io.h")
#include "lsmap/io/mesh_io.h"
#define LSMAP_LAPLACIAN_TEST_HAS_IO 1
#endif

namespace lsmap {
namespace {

constexpr LaplacianType kAll[] = {LaplacianType::combinatorial, LaplacianType::cotangent,
                                  LaplacianType::normalized_cotangent,
                                  LaplacianType::symmetrized_cotangent, LaplacianType::dec};

Mesh make_mesh(std::vector<double> xyz, std::vector<Index> tri, const std::string& name = "t") {
  Points P(static_cast<Index>(xyz.size() / 3), 3);
  for (Index i = 0; i < P.rows(); ++i) P.row(i) << xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2];
  Triangles T(static_cast<Index>(tri.size() / 3), 3);
  for (Index i = 0; i < T.rows(); ++i) T.row(i) << tri[3 * i], tri[3 * i + 1], tri[3 * i + 2];
  return Mesh(std::move(P), std::move(T), {}, {}, name);
}

Matrix dense(const SparseMatrix& L) { return Matrix(L); }

bool all_finite(const SparseMatrix& L) {
  for (Index k = 0; k < L.nonZeros(); ++k) {
    if (!std::isfinite(L.valuePtr()[k])) return false;
  }
  return true;
}

/// Largest |sum_j L_ij| / sum_j |L_ij| over non-empty rows.
double max_relative_row_sum(const SparseMatrix& L) {
  Vector sum = Vector::Zero(L.rows()), abs = Vector::Zero(L.rows());
  for (Index c = 0; c < L.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(L, c); it; ++it) {
      sum[it.row()] += it.value();
      abs[it.row()] += std::abs(it.value());
    }
  }
  double worst = 0;
  for (Index i = 0; i < L.rows(); ++i) {
    if (abs[i] > 0) worst = std::max(worst, std::abs(sum[i]) / abs[i]);
  }
  return worst;
}

/// Exact (bitwise) symmetry, pattern included.
bool exactly_symmetric(const SparseMatrix& L) {
  const SparseMatrix T = L.transpose();
  if (T.nonZeros() != L.nonZeros()) return false;
  for (Index c = 0; c <= L.outerSize(); ++c) {
    if (T.outerIndexPtr()[c] != L.outerIndexPtr()[c]) return false;
  }
  for (Index k = 0; k < L.nonZeros(); ++k) {
    if (T.innerIndexPtr()[k] != L.innerIndexPtr()[k] || T.valuePtr()[k] != L.valuePtr()[k]) {
      return false;
    }
  }
  return true;
}

/// Compressed, with strictly increasing row indices in every column.
bool sorted_compressed(const SparseMatrix& L) {
  if (!L.isCompressed()) return false;
  for (Index c = 0; c < L.outerSize(); ++c) {
    for (Index k = L.outerIndexPtr()[c] + 1; k < L.outerIndexPtr()[c + 1]; ++k) {
      if (L.innerIndexPtr()[k - 1] >= L.innerIndexPtr()[k]) return false;
    }
  }
  return true;
}

int count_small_eigenvalues(const SparseMatrix& L, double tol) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(dense(L), Eigen::EigenvaluesOnly);
  int count = 0;
  for (Index i = 0; i < es.eigenvalues().size(); ++i) count += std::abs(es.eigenvalues()[i]) < tol;
  return count;
}

/// Checks the Table 4.1 properties every operator must have on `mesh`.
void check_table_properties(const Mesh& mesh, double row_tol = 1e-12) {
  for (LaplacianType type : kAll) {
    SCOPED_TRACE(to_string(type) + " on " + mesh.source());
    const SparseMatrix L = laplacian(mesh, type);
    ASSERT_EQ(L.rows(), mesh.num_vertices());
    ASSERT_EQ(L.cols(), mesh.num_vertices());
    EXPECT_TRUE(all_finite(L));
    EXPECT_TRUE(sorted_compressed(L));
    EXPECT_LE(max_relative_row_sum(L), row_tol);
    if (is_symmetric(type)) {
      EXPECT_TRUE(exactly_symmetric(L));
    }
  }
}

// ---------------------------------------------------------------- names

TEST(LaplacianType, NamesRoundTrip) {
  for (LaplacianType type : kAll) EXPECT_EQ(parse_laplacian_type(to_string(type)), type);
  EXPECT_EQ(to_string(LaplacianType::normalized_cotangent), "normalized-cotangent");
  EXPECT_EQ(to_string(LaplacianType::symmetrized_cotangent), "symmetrized-cotangent");
  EXPECT_EQ(to_string(LaplacianType::dec), "dec");
}

TEST(LaplacianType, UnknownNameListsTheValidOnes) {
  try {
    parse_laplacian_type("cotan");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cotan"), std::string::npos);
    for (LaplacianType type : kAll) EXPECT_NE(what.find(to_string(type)), std::string::npos);
  }
  EXPECT_THROW(parse_laplacian_type("Cotangent"), UsageError);
  EXPECT_THROW(parse_laplacian_type(""), UsageError);
}

TEST(LaplacianType, Symmetry) {
  EXPECT_TRUE(is_symmetric(LaplacianType::combinatorial));
  EXPECT_TRUE(is_symmetric(LaplacianType::cotangent));
  EXPECT_FALSE(is_symmetric(LaplacianType::normalized_cotangent));
  EXPECT_TRUE(is_symmetric(LaplacianType::symmetrized_cotangent));
  EXPECT_TRUE(is_symmetric(LaplacianType::dec));
}

TEST(Laplacian, DispatchMatchesTheFunctions) {
  const Mesh m = test::planar_grid(4, 3, 0.2, 7, true);
  EXPECT_TRUE(dense(laplacian(m, LaplacianType::combinatorial))
                  .isApprox(dense(combinatorial_laplacian(m))));
  EXPECT_TRUE(
      dense(laplacian(m, LaplacianType::cotangent)).isApprox(dense(cotangent_laplacian(m))));
  EXPECT_TRUE(dense(laplacian(m, LaplacianType::normalized_cotangent))
                  .isApprox(dense(normalized_cotangent_laplacian(m))));
  EXPECT_TRUE(dense(laplacian(m, LaplacianType::symmetrized_cotangent))
                  .isApprox(dense(symmetrized_cotangent_laplacian(m))));
  EXPECT_TRUE(dense(laplacian(m, LaplacianType::dec)).isApprox(dense(dec_laplacian(m))));
}

// ---------------------------------------------------------------- hand-computed

// Right triangle (0,0), (1,0), (0,1): cot at the right angle is 0, the two
// 45-degree corners have cot 1. So w01 = cot(v2) = 1, w02 = cot(v1) = 1,
// w12 = cot(v0) = 0; Voronoi areas A = (1/4, 1/8, 1/8).
TEST(Laplacian, SingleRightTriangleByHand) {
  const Mesh m = make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  Matrix expected(3, 3);
  expected << 2, -1, -1, -1, 1, 0, -1, 0, 1;
  const SparseMatrix C = cotangent_laplacian(m);
  EXPECT_LT((dense(C) - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(C.nonZeros(), 9);  // the zero weight of edge (1,2) is an explicit entry

  Matrix comb(3, 3);
  comb << 2, -1, -1, -1, 2, -1, -1, -1, 2;
  EXPECT_EQ(dense(combinatorial_laplacian(m)), comb);

  const Vector A = vertex_areas(m);
  EXPECT_NEAR(A[0], 0.25, 1e-16);
  EXPECT_NEAR(A[1], 0.125, 1e-16);
  EXPECT_NEAR(A[2], 0.125, 1e-16);

  Matrix normalized(3, 3);
  normalized << 8, -4, -4, -8, 8, 0, -8, 0, 8;
  EXPECT_LT((dense(normalized_cotangent_laplacian(m)) - normalized).cwiseAbs().maxCoeff(), 1e-13);

  // w01 / (A0 + A1) = 1 / (3/8) = 8/3; w12 = 0.
  Matrix sym(3, 3);
  sym << 16.0 / 3, -8.0 / 3, -8.0 / 3, -8.0 / 3, 8.0 / 3, 0, -8.0 / 3, 0, 8.0 / 3;
  EXPECT_LT((dense(symmetrized_cotangent_laplacian(m)) - sym).cwiseAbs().maxCoeff(), 1e-13);

  // w01 / sqrt(A0 A1) = 1 / sqrt(1/32) = sqrt(32).
  const double s = std::sqrt(32.0);
  Matrix dec(3, 3);
  dec << 2 * s, -s, -s, -s, s, 0, -s, 0, s;
  EXPECT_LT((dense(dec_laplacian(m)) - dec).cwiseAbs().maxCoeff(), 1e-13);
}

// Obtuse triangle (0,0), (2,0), (1,0.5): the angle at v2 is obtuse with
// cot = (-1*1 + 0.25) / (2 * area) = -0.75; the base angles have cot 2.
// Mixed areas: area 0.5 -> A2 = 0.25 (obtuse corner), A0 = A1 = 0.125.
TEST(Laplacian, ObtuseTriangleByHand) {
  const Mesh m = make_mesh({0, 0, 0, 2, 0, 0, 1, 0.5, 0}, {0, 1, 2});
  const Matrix C = dense(cotangent_laplacian(m));
  EXPECT_NEAR(C(0, 1), 0.75, 1e-15);  // -w01 = -cot(v2): positive off-diagonal
  EXPECT_NEAR(C(1, 0), 0.75, 1e-15);
  EXPECT_NEAR(C(0, 2), -2.0, 1e-15);
  EXPECT_NEAR(C(1, 2), -2.0, 1e-15);
  EXPECT_NEAR(C(0, 0), 1.25, 1e-15);
  EXPECT_NEAR(C(1, 1), 1.25, 1e-15);
  EXPECT_NEAR(C(2, 2), 4.0, 1e-15);
  const Vector A = vertex_areas(m);
  EXPECT_NEAR(A[0], 0.125, 1e-16);
  EXPECT_NEAR(A[1], 0.125, 1e-16);
  EXPECT_NEAR(A[2], 0.25, 1e-16);
  const Matrix N = dense(normalized_cotangent_laplacian(m));
  EXPECT_NEAR(N(2, 0), -8.0, 1e-13);
  EXPECT_NEAR(N(0, 2), -16.0, 1e-13);
  EXPECT_NEAR(N(0, 1), 6.0, 1e-13);
}

// Two triangles forming a unit square, split along (0,2): the diagonal edge
// is opposite two right angles, so its weight is exactly 0.
TEST(Laplacian, SquareDiagonalHasZeroWeight) {
  const Mesh m = make_mesh({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, {0, 1, 2, 0, 2, 3});
  const Matrix C = dense(cotangent_laplacian(m));
  EXPECT_NEAR(C(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(C(0, 1), -1.0, 1e-15);
  EXPECT_NEAR(C(1, 2), -1.0, 1e-15);
  EXPECT_NEAR(C(0, 0), 2.0, 1e-15);
  const Matrix L = dense(combinatorial_laplacian(m));
  EXPECT_EQ(L(0, 2), -1.0);  // shared by two faces, counted once
  EXPECT_EQ(L(0, 0), 3.0);
  EXPECT_EQ(L(1, 1), 2.0);
  EXPECT_EQ(L(1, 3), 0.0);
}

TEST(Laplacian, NonManifoldEdgeCountsOnceCombinatoriallyAndPerFaceForCotangents) {
  // Three triangles share edge (0,1); apexes at right angles (cot 0) would hide
  // the sum, so put the apexes where the opposite angles are 60 degrees.
  const double h = std::sqrt(3.0) / 2;
  const Mesh m =
      make_mesh({0, 0, 0, 1, 0, 0, 0.5, h, 0, 0.5, -h, 0, 0.5, 0, h}, {0, 1, 2, 1, 0, 3, 0, 1, 4});
  const Matrix L = dense(combinatorial_laplacian(m));
  EXPECT_EQ(L(0, 1), -1.0);
  EXPECT_EQ(L(0, 0), 4.0);
  const Matrix C = dense(cotangent_laplacian(m));
  EXPECT_NEAR(C(0, 1), -3.0 / std::sqrt(3.0), 1e-14);  // three faces, cot 60 = 1/sqrt 3 each
  EXPECT_LE(max_relative_row_sum(cotangent_laplacian(m)), 1e-14);
}

// ---------------------------------------------------------------- degenerate input

// v0..v2: a proper right triangle. v3 on segment v0-v1 extended (collinear
// face 0,1,3); face (1,1,2) repeats an index; v4 = v5 coincident with v2
// (zero-area face 2,4,5); v6 unreferenced.
Mesh degenerate_mesh() {
  return make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 0, 1, 0, 0, 1, 0, 5, 5, 5},
                   {0, 1, 2, 0, 1, 3, 1, 1, 2, 2, 4, 5}, "degenerate");
}

TEST(Laplacian, DegenerateFacesContributeNothingGeometric) {
  const Mesh m = degenerate_mesh();
  const Mesh proper = make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  const Matrix expected = dense(cotangent_laplacian(proper));
  for (LaplacianType type : {LaplacianType::cotangent, LaplacianType::normalized_cotangent,
                             LaplacianType::symmetrized_cotangent, LaplacianType::dec}) {
    SCOPED_TRACE(to_string(type));
    const SparseMatrix L = laplacian(m, type);
    EXPECT_TRUE(all_finite(L));
    const Matrix D = dense(L);
    EXPECT_TRUE(D.topLeftCorner(3, 3).isApprox(dense(laplacian(proper, type)), 1e-14));
    // Vertices 3..6 have no non-degenerate face: empty rows and columns.
    for (Index i = 3; i < 7; ++i) {
      EXPECT_EQ(L.col(i).nonZeros(), 0) << "vertex " << i;
      EXPECT_EQ(D.row(i).cwiseAbs().sum(), 0.0) << "vertex " << i;
    }
  }
  EXPECT_TRUE(dense(cotangent_laplacian(m)).topLeftCorner(3, 3).isApprox(expected));
}

TEST(Laplacian, DegenerateFacesStillCountCombinatorially) {
  const Matrix L = dense(combinatorial_laplacian(degenerate_mesh()));
  EXPECT_EQ(L(0, 3), -1.0);  // collinear face (0,1,3)
  EXPECT_EQ(L(1, 3), -1.0);
  EXPECT_EQ(L(1, 1), 3.0);   // neighbours 0, 2, 3; the repeated index is no self-edge
  EXPECT_EQ(L(4, 5), -1.0);  // zero-area face (2,4,5)
  EXPECT_EQ(L(2, 2), 4.0);   // neighbours 0, 1, 4, 5
  EXPECT_EQ(L.row(6).cwiseAbs().sum(), 0.0);  // unreferenced vertex: empty row
  EXPECT_EQ(L.col(6).cwiseAbs().sum(), 0.0);
  EXPECT_LE(max_relative_row_sum(combinatorial_laplacian(degenerate_mesh())), 0.0);
}

TEST(Laplacian, DegenerateAreasAreZeroAndClampedPositive) {
  const Mesh m = degenerate_mesh();
  const Vector A = vertex_areas(m);
  EXPECT_NEAR(A[0], 0.25, 1e-16);
  EXPECT_NEAR(A[1], 0.125, 1e-16);
  EXPECT_NEAR(A[2], 0.125, 1e-16);
  for (Index i = 3; i < 7; ++i) EXPECT_EQ(A[i], 0.0);
  const Vector Ac = clamped_vertex_areas(m);
  const double mean = (0.25 + 0.125 + 0.125) / 3;
  for (Index i = 0; i < 3; ++i) EXPECT_EQ(Ac[i], A[i]);
  for (Index i = 3; i < 7; ++i) EXPECT_DOUBLE_EQ(Ac[i], kMinRelativeVertexArea * mean);
}

TEST(Laplacian, NearlyCollinearButValidTriangleIsFinite) {
  // Height 1e-9 relative to base 1: valid (above kDegenerateTolerance), cot ~ 1e9.
  const Mesh m = make_mesh({0, 0, 0, 1, 0, 0, 0.5, 1e-9, 0}, {0, 1, 2});
  check_table_properties(m, 1e-9);
  const Matrix C = dense(cotangent_laplacian(m));
  EXPECT_NEAR(C(0, 1), 0.25e9, 1.0);  // -cot(apex), the apex angle is almost pi
  EXPECT_NEAR(C(0, 2), -0.5e9, 1.0);  // -cot(base angle at v1)
}

TEST(Laplacian, AllFacesDegenerateGivesEmptyGeometricMatrices) {
  const Mesh m = make_mesh({0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 2});
  for (LaplacianType type : {LaplacianType::cotangent, LaplacianType::normalized_cotangent,
                             LaplacianType::symmetrized_cotangent, LaplacianType::dec}) {
    EXPECT_EQ(laplacian(m, type).nonZeros(), 0) << to_string(type);
  }
  EXPECT_EQ(combinatorial_laplacian(m).nonZeros(), 9);
  EXPECT_EQ(clamped_vertex_areas(m), Vector::Ones(3));
}

TEST(Laplacian, EmptyMesh) {
  const Mesh m;
  for (LaplacianType type : kAll) {
    const SparseMatrix L = laplacian(m, type);
    EXPECT_EQ(L.rows(), 0);
    EXPECT_EQ(L.nonZeros(), 0);
  }
  EXPECT_EQ(vertex_areas(m).size(), 0);
}

TEST(Laplacian, OverflowingGeometryThrowsNumericalError) {
  const Mesh m = make_mesh({0, 0, 0, 1e200, 0, 0, 0, 1e200, 0}, {0, 1, 2}, "huge.off");
  for (LaplacianType type : {LaplacianType::cotangent, LaplacianType::normalized_cotangent,
                             LaplacianType::symmetrized_cotangent, LaplacianType::dec}) {
    try {
      laplacian(m, type);
      ADD_FAILURE() << "expected NumericalError for " << to_string(type);
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("huge.off: face 0"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(combinatorial_laplacian(m));
}

TEST(Laplacian, IsolatedVertexGivesEmptyRowAndColumn) {
  Points P(13, 3);
  const Mesh ico = test::icosahedron();
  P.topRows(12) = ico.vertices();
  P.row(12) << 3, 3, 3;
  const Mesh m(P, ico.faces(), {}, {}, "ico+isolated");
  for (LaplacianType type : kAll) {
    const SparseMatrix L = laplacian(m, type);
    EXPECT_EQ(L.col(12).nonZeros(), 0) << to_string(type);
    EXPECT_EQ(dense(L).row(12).cwiseAbs().sum(), 0.0) << to_string(type);
    EXPECT_TRUE(all_finite(L));
  }
}

// ---------------------------------------------------------------- Table 4.1 properties

TEST(Laplacian, TablePropertiesOnGeneratedMeshes) {
  check_table_properties(test::planar_grid(12, 9, 0.24, 1, true));
  check_table_properties(test::planar_grid(6, 6, 0.0, 1, false));
  check_table_properties(test::icosphere(3));
  check_table_properties(test::torus(24, 9, 1.0, 0.3));
  check_table_properties(test::disjoint_union(test::icosphere(1), test::skew_tetrahedron(), 5.0));
  check_table_properties(degenerate_mesh());
}

TEST(Laplacian, NormalizedCotangentIsNotSymmetricOnIrregularMesh) {
  const SparseMatrix N = normalized_cotangent_laplacian(test::planar_grid(8, 8, 0.24, 3, true));
  const Matrix D = dense(N);
  EXPECT_GT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-3 * D.cwiseAbs().maxCoeff());
  // Same pattern as the symmetric cotangent matrix, though.
  EXPECT_EQ(N.nonZeros(), cotangent_laplacian(test::planar_grid(8, 8, 0.24, 3, true)).nonZeros());
}

TEST(Laplacian, SignPatternWithObtuseTriangles) {
  const Mesh m = test::planar_grid(10, 10, 0.24, 11, true);
  const SparseMatrix C = cotangent_laplacian(m);
  int positive_off_diagonal = 0;
  for (Index c = 0; c < C.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(C, c); it; ++it) {
      if (it.row() == it.col()) {
        EXPECT_GT(it.value(), 0.0);  // sum over faces of sin(p) / (sin q sin r) > 0
      } else {
        positive_off_diagonal += it.value() > 0;
      }
    }
  }
  // The mesh has obtuse triangles and some edges with a negative weight.
  EXPECT_GT(positive_off_diagonal, 0);
  EXPECT_LE(max_relative_row_sum(C), 1e-12);
  const SparseMatrix L = combinatorial_laplacian(m);
  for (Index c = 0; c < L.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(L, c); it; ++it) {
      EXPECT_EQ(it.value() > 0, it.row() == it.col());
    }
  }
}

TEST(Laplacian, CombinatorialNullSpaceCountsComponents) {
  const Mesh two = test::disjoint_union(test::icosahedron(), test::skew_tetrahedron(), 4.0);
  EXPECT_EQ(count_small_eigenvalues(combinatorial_laplacian(two), 1e-9), 2);
  const Mesh three = test::disjoint_union(two, test::icosphere(1), 8.0);
  EXPECT_EQ(count_small_eigenvalues(combinatorial_laplacian(three), 1e-9), 3);
  EXPECT_EQ(count_small_eigenvalues(combinatorial_laplacian(test::icosphere(2)), 1e-9), 1);
  // The geometric operators share it (symmetric ones checked with the same solver).
  EXPECT_EQ(count_small_eigenvalues(cotangent_laplacian(three), 1e-9), 3);
  EXPECT_EQ(count_small_eigenvalues(dec_laplacian(three), 1e-9), 3);
  EXPECT_EQ(count_small_eigenvalues(symmetrized_cotangent_laplacian(three), 1e-9), 3);
}

TEST(Laplacian, CombinatorialDiagonalIsDegree) {
  const Mesh m = test::torus(10, 8, 2.0, 0.5);  // regular: every vertex has degree 6
  const Matrix L = dense(combinatorial_laplacian(m));
  for (Index i = 0; i < m.num_vertices(); ++i) EXPECT_EQ(L(i, i), 6.0);
}

TEST(Laplacian, CotangentIsExactOnLinearFunctionsOverPlanarMesh) {
  const int nx = 14, ny = 11;
  const Mesh m = test::planar_grid(nx, ny, 0.24, 5, true);
  const SparseMatrix C = cotangent_laplacian(m);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> coef(-3, 3);
  for (int trial = 0; trial < 5; ++trial) {
    const double a = coef(rng), b = coef(rng), c = coef(rng);
    const Vector f =
        a * m.vertices().col(0) + b * m.vertices().col(1) + c * Vector::Ones(m.num_vertices());
    const Vector Lf = C * f;
    const Vector absLf = dense(C).cwiseAbs() * f.cwiseAbs();
    double boundary_max = 0;
    for (Index i = 0; i < m.num_vertices(); ++i) {
      if (test::planar_grid_is_boundary(nx, ny, i)) {
        boundary_max = std::max(boundary_max, std::abs(Lf[i]));
      } else {
        EXPECT_LE(std::abs(Lf[i]), 1e-12 * absLf[i]) << "interior vertex " << i;
      }
    }
    EXPECT_GT(boundary_max, 1e-6);  // not trivially zero: the boundary sees the gradient
  }
  // The normalized variant only rescales rows, so it keeps the property (the symmetrized and
  // DEC variants rescale each edge differently and do not).
  const Vector f = 2 * m.vertices().col(0) - m.vertices().col(1);
  const Vector Nf = normalized_cotangent_laplacian(m) * f;
  for (Index i = 0; i < m.num_vertices(); ++i) {
    if (!test::planar_grid_is_boundary(nx, ny, i)) {
      EXPECT_NEAR(Nf[i], 0.0, 1e-10);
    }
  }
}

TEST(Laplacian, CotangentIsPositiveSemiDefinite) {
  for (const Mesh& m :
       {test::icosphere(2), test::torus(16, 8, 1.0, 0.4), test::planar_grid(9, 9, 0.24, 2, true)}) {
    SCOPED_TRACE(m.source());
    for (LaplacianType type :
         {LaplacianType::combinatorial, LaplacianType::cotangent, LaplacianType::dec}) {
      Eigen::SelfAdjointEigenSolver<Matrix> es(dense(laplacian(m, type)), Eigen::EigenvaluesOnly);
      const double max = es.eigenvalues().maxCoeff();
      EXPECT_GE(es.eigenvalues().minCoeff(), -1e-12 * max) << to_string(type);
    }
  }
}

TEST(Laplacian, CotangentIsScaleInvariantNormalizedScalesInverseSquare) {
  const Mesh m = test::planar_grid(5, 4, 0.2, 4, true);
  Points P = m.vertices() * 7.0;
  const Mesh big = m.with_vertices(P);
  EXPECT_TRUE(dense(cotangent_laplacian(big)).isApprox(dense(cotangent_laplacian(m)), 1e-13));
  EXPECT_TRUE(dense(normalized_cotangent_laplacian(big))
                  .isApprox(dense(normalized_cotangent_laplacian(m)) / 49.0, 1e-13));
  EXPECT_TRUE(vertex_areas(big).isApprox(49.0 * vertex_areas(m), 1e-13));
}

// ---------------------------------------------------------------- areas

TEST(VertexAreas, SumToSurfaceArea) {
  for (const Mesh& m : {test::icosphere(3), test::torus(20, 10, 1.0, 0.35),
                        test::planar_grid(10, 7, 0.24, 8, true), degenerate_mesh()}) {
    SCOPED_TRACE(m.source());
    const Vector A = vertex_areas(m);
    EXPECT_NEAR(A.sum(), m.area(), 1e-12 * m.area());
    EXPECT_GE(A.minCoeff(), 0.0);
  }
}

TEST(VertexAreas, RegularGridInteriorCellsAreUnitSquares) {
  const int n = 6;
  const Mesh m = test::planar_grid(n, n, 0.0, 1, false);
  const Vector A = vertex_areas(m);
  for (Index i = 0; i < m.num_vertices(); ++i) {
    if (!test::planar_grid_is_boundary(n, n, i)) {
      EXPECT_NEAR(A[i], 1.0, 1e-14);
    }
  }
}

TEST(VertexAreas, EquilateralTriangleGetsThirds) {
  const Mesh m = make_mesh({0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0}, {0, 1, 2});
  const Vector A = vertex_areas(m);
  for (Index i = 0; i < 3; ++i) EXPECT_NEAR(A[i], m.area() / 3, 1e-15);
}

// ---------------------------------------------------------------- real meshes

void check_real_mesh(const std::string& name, Index expected_vertices) {
#ifdef LSMAP_LAPLACIAN_TEST_HAS_IO
  const Mesh m = read_mesh(test::cgal_mesh(name));
#else
  const Mesh m = test::read_plain_off(test::cgal_mesh(name));
#endif
  ASSERT_EQ(m.num_vertices(), expected_vertices);
  check_table_properties(m);
  const Vector A = vertex_areas(m);
  EXPECT_NEAR(A.sum(), m.area(), 1e-10 * m.area());
  const SparseMatrix L = combinatorial_laplacian(m);
  const SparseMatrix C = cotangent_laplacian(m);
  // Closed manifold meshes: same pattern for the combinatorial and cotangent operators.
  EXPECT_EQ(L.nonZeros(), C.nonZeros());
  const Vector ones = Vector::Ones(m.num_vertices());
  const double max_entry =
      Eigen::Map<const Vector>(C.valuePtr(), C.nonZeros()).cwiseAbs().maxCoeff();
  EXPECT_LE((C * ones).cwiseAbs().maxCoeff(), 1e-12 * max_entry * 20);
}

TEST(LaplacianRealMeshes, Armadillo) { check_real_mesh("armadillo.off", 26002); }
TEST(LaplacianRealMeshes, Cow) { check_real_mesh("cow.off", 2904); }

}  // namespace
}  // namespace lsmap
