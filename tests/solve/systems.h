#pragma once
/// @file systems.h
/// Test systems for the solve module, generated in the test itself: random
/// sparse SPD matrices and least-squares-mesh systems L^T L + alpha^2 S^T S on
/// generated tori and grids (uniform combinatorial Laplacian L = I - D^-1 W).

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap::test {

/// A generated triangle mesh: positions and faces.
struct GridMesh {
  Points vertices;
  Triangles faces;
};

/// A torus with nu x nv vertices (radii 1 and 0.4), two triangles per quad.
inline GridMesh make_torus(Index nu, Index nv) {
  GridMesh m;
  m.vertices.resize(nu * nv, 3);
  m.faces.resize(2 * nu * nv, 3);
  const double pi = 3.14159265358979323846;
  for (Index i = 0; i < nu; ++i) {
    for (Index j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      m.vertices.row(i * nv + j) << (1 + 0.4 * std::cos(v)) * std::cos(u),
          (1 + 0.4 * std::cos(v)) * std::sin(u), 0.4 * std::sin(v);
    }
  }
  Index f = 0;
  for (Index i = 0; i < nu; ++i) {
    for (Index j = 0; j < nv; ++j) {
      const Index a = i * nv + j, b = ((i + 1) % nu) * nv + j,
                  c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      m.faces.row(f++) << a, b, c;
      m.faces.row(f++) << a, c, d;
    }
  }
  return m;
}

/// A flat nu x nv grid in the unit square (with boundary), two triangles per quad.
inline GridMesh make_grid(Index nu, Index nv) {
  GridMesh m;
  m.vertices.resize(nu * nv, 3);
  m.faces.resize(2 * (nu - 1) * (nv - 1), 3);
  for (Index i = 0; i < nu; ++i) {
    for (Index j = 0; j < nv; ++j) {
      const double x = double(i) / (nu - 1), y = double(j) / (nv - 1);
      m.vertices.row(i * nv + j) << x, y, 0.1 * std::sin(3 * x) * std::cos(2 * y);
    }
  }
  Index f = 0;
  for (Index i = 0; i + 1 < nu; ++i) {
    for (Index j = 0; j + 1 < nv; ++j) {
      const Index a = i * nv + j, b = (i + 1) * nv + j, c = (i + 1) * nv + j + 1,
                  d = i * nv + j + 1;
      m.faces.row(f++) << a, b, c;
      m.faces.row(f++) << a, c, d;
    }
  }
  return m;
}

/// Uniform combinatorial Laplacian L = I - D^-1 W of a mesh (non-symmetric).
inline SparseMatrix uniform_laplacian(const GridMesh& m) {
  const Index n = static_cast<Index>(m.vertices.rows());
  std::set<std::pair<Index, Index>> edges;
  for (Index f = 0; f < m.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index a = m.faces(f, c), b = m.faces(f, (c + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  std::vector<int> degree(static_cast<size_t>(n), 0);
  for (const auto& [a, b] : edges) {
    ++degree[static_cast<size_t>(a)];
    ++degree[static_cast<size_t>(b)];
  }
  std::vector<Triplet> t;
  for (Index i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
  for (const auto& [a, b] : edges) {
    t.emplace_back(a, b, -1.0 / degree[static_cast<size_t>(a)]);
    t.emplace_back(b, a, -1.0 / degree[static_cast<size_t>(b)]);
  }
  SparseMatrix L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

/// The least-squares-mesh system K x = rhs for one mesh: K = L^T L + alpha^2 S^T S,
/// rhs = L^T L p (the differential coordinates of the mesh itself, delta = L p)
/// + alpha^2 S^T c, with S the indicator rows of the constrained vertices and
/// c their target positions (the mesh positions moved by `shift`).
struct MeshSystem {
  SparseMatrix LtL;  ///< L^T L
  SparseMatrix K;    ///< L^T L + alpha^2 S^T S (full symmetric)
  Matrix rhs;        ///< n x 3
  std::vector<Index> constrained;
  Matrix targets;  ///< |constrained| x 3
  double alpha = 1e6;
};

inline MeshSystem make_mesh_system(const GridMesh& m, const std::vector<Index>& constrained,
                                   double alpha = 1e6, double shift = 0.25) {
  MeshSystem s;
  s.alpha = alpha;
  const Index n = static_cast<Index>(m.vertices.rows());
  const SparseMatrix L = uniform_laplacian(m);
  s.LtL = SparseMatrix(L.transpose()) * L;
  s.constrained = constrained;
  const Matrix p = m.vertices;
  s.targets.resize(static_cast<Index>(constrained.size()), 3);
  std::vector<Triplet> t;
  for (size_t k = 0; k < constrained.size(); ++k) {
    const Index v = constrained[k];
    t.emplace_back(v, v, alpha * alpha);
    s.targets.row(static_cast<Index>(k)) = p.row(v) + Eigen::RowVector3d(shift, -shift, 2 * shift);
  }
  SparseMatrix StS(n, n);
  StS.setFromTriplets(t.begin(), t.end());
  s.K = s.LtL + StS;
  s.rhs = s.LtL * p;
  for (size_t k = 0; k < constrained.size(); ++k) {
    s.rhs.row(constrained[k]) += alpha * alpha * s.targets.row(static_cast<Index>(k));
  }
  return s;
}

/// Random symmetric positive definite sparse matrix: about `per_row` random
/// off-diagonal entries per row, diagonal = sum of |off-diagonals| + a margin in [0.01, 1].
inline SparseMatrix random_spd(Index n, unsigned seed, int per_row = 4) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Index> pick(0, std::max<Index>(0, n - 1));
  std::uniform_real_distribution<double> value(-1.0, 1.0), margin(0.01, 1.0);
  std::vector<Triplet> t;
  std::vector<double> diag(static_cast<size_t>(n), 0.0);
  for (Index i = 0; i < n; ++i) {
    for (int k = 0; k < per_row; ++k) {
      const Index j = pick(rng);
      if (j == i) continue;
      const double v = value(rng);
      t.emplace_back(i, j, v);
      t.emplace_back(j, i, v);
      diag[static_cast<size_t>(i)] += std::abs(v);
      diag[static_cast<size_t>(j)] += std::abs(v);
    }
  }
  for (Index i = 0; i < n; ++i) t.emplace_back(i, i, diag[static_cast<size_t>(i)] + margin(rng));
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// Random dense matrix with entries in [-1, 1].
inline Matrix random_dense(Index rows, Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Matrix B(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) B(i, j) = value(rng);
  return B;
}

/// Evenly spread vertex indices 0, n/k, 2n/k, ... (k of them).
inline std::vector<Index> spread_vertices(Index n, Index k, Index offset = 0) {
  std::vector<Index> v;
  for (Index i = 0; i < k; ++i) v.push_back((offset + i * (n / k)) % n);
  return v;
}

/// ||A X - B||_F / ||B||_F, with A given in full.
inline double relative_residual(const SparseMatrix& A, const Matrix& X, const Matrix& B) {
  return (A * X - B).norm() / B.norm();
}

/// ||X - Y||_F / ||Y||_F.
inline double relative_difference(const Matrix& X, const Matrix& Y) {
  return (X - Y).norm() / Y.norm();
}

}  // namespace lsmap::test
