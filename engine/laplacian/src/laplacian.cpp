#include "lsmap/laplacian/laplacian.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "lsmap/core/error.h"

namespace lsmap {
namespace {

/// Per-face cotangents (and optionally the corners' dual-area shares),
/// computed once and shared by the matrix builders.
struct FaceGeometry {
  /// cot[3 f + c]: cotangent of the angle at corner c of face f (0 if degenerate).
  std::vector<Scalar> cot;
  /// valid[f]: 1 iff face f is not degenerate.
  std::vector<std::uint8_t> valid;
  /// Number of non-degenerate faces.
  Index num_valid = 0;
  /// Accumulated mixed Voronoi areas (empty unless requested).
  Vector areas;
};

[[noreturn]] void throw_overflow(const Mesh& mesh, Index f) {
  throw NumericalError(error_message(
      mesh.source(), "face " + std::to_string(f),
      "cotangent weights are not finite (coordinates too large for double precision); expected "
      "coordinates whose squared distances are finite"));
}

}  // namespace

bool is_degenerate_face(const Mesh& mesh, Index f) {
  const Index i0 = mesh.faces()(f, 0), i1 = mesh.faces()(f, 1), i2 = mesh.faces()(f, 2);
  if (i0 == i1 || i1 == i2 || i2 == i0) return true;
  const Vec3 p0 = mesh.vertex(i0), p1 = mesh.vertex(i1), p2 = mesh.vertex(i2);
  const Vec3 e0 = p2 - p1, e1 = p0 - p2, e2 = p1 - p0;
  const Scalar longest = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
  return e2.cross(-e1).norm() <= kDegenerateTolerance * longest;
}

namespace {

FaceGeometry face_geometry(const Mesh& mesh, bool with_areas) {
  const Points& V = mesh.vertices();
  const Triangles& F = mesh.faces();
  const Index nf = mesh.num_faces();
  FaceGeometry g;
  g.cot.assign(3 * static_cast<std::size_t>(nf), 0.0);
  g.valid.assign(static_cast<std::size_t>(nf), 0);
  if (with_areas) g.areas = Vector::Zero(mesh.num_vertices());
  for (Index f = 0; f < nf; ++f) {
    const Index i0 = F(f, 0), i1 = F(f, 1), i2 = F(f, 2);
    if (i0 == i1 || i1 == i2 || i2 == i0) continue;
    const Vec3 p0 = V.row(i0).transpose(), p1 = V.row(i1).transpose(), p2 = V.row(i2).transpose();
    const Vec3 e0 = p2 - p1;  // opposite corner 0
    const Vec3 e1 = p0 - p2;  // opposite corner 1
    const Vec3 e2 = p1 - p0;  // opposite corner 2
    const Scalar l0 = e0.squaredNorm(), l1 = e1.squaredNorm(), l2 = e2.squaredNorm();
    const Scalar dbl = e2.cross(-e1).norm();  // twice the area
    if (!std::isfinite(dbl) || !std::isfinite(l0) || !std::isfinite(l1) || !std::isfinite(l2)) {
      throw_overflow(mesh, f);
    }
    if (dbl <= kDegenerateTolerance * std::max({l0, l1, l2})) continue;
    // d_c = dot of the two edges leaving corner c.
    const Scalar d0 = -e2.dot(e1), d1 = -e0.dot(e2), d2 = -e1.dot(e0);
    const Scalar c0 = d0 / dbl, c1 = d1 / dbl, c2 = d2 / dbl;
    if (!std::isfinite(c0) || !std::isfinite(c1) || !std::isfinite(c2)) throw_overflow(mesh, f);
    Scalar* c = &g.cot[3 * static_cast<std::size_t>(f)];
    c[0] = c0;
    c[1] = c1;
    c[2] = c2;
    g.valid[static_cast<std::size_t>(f)] = 1;
    ++g.num_valid;
    if (with_areas) {
      const Scalar area = 0.5 * dbl;
      Scalar a0, a1, a2;
      if (d0 < 0) {
        a0 = 0.5 * area, a1 = 0.25 * area, a2 = 0.25 * area;
      } else if (d1 < 0) {
        a0 = 0.25 * area, a1 = 0.5 * area, a2 = 0.25 * area;
      } else if (d2 < 0) {
        a0 = 0.25 * area, a1 = 0.25 * area, a2 = 0.5 * area;
      } else {
        // Voronoi shares: corner p gets (|pr|^2 cot q + |pq|^2 cot r) / 8.
        a0 = 0.125 * (l1 * c1 + l2 * c2);
        a1 = 0.125 * (l2 * c2 + l0 * c0);
        a2 = 0.125 * (l0 * c0 + l1 * c1);
      }
      g.areas[i0] += a0;
      g.areas[i1] += a1;
      g.areas[i2] += a2;
    }
  }
  return g;
}

/// Assembles the symmetric n x n matrix whose off-diagonal entry (i, j) is
/// -sum weight(f, c) over the faces f with use(f) whose corner c is opposite
/// edge (i, j), i != j, plus a diagonal entry (value 0) for every vertex with
/// an off-diagonal entry. Builds the compressed columns directly in O(nnz):
/// count per column, scatter, then sort and merge each column's few entries.
/// A stable sort keeps the face order, so duplicates are summed in the same
/// order for (i, j) and (j, i) and the result is exactly symmetric.
template <class Use, class Weight>
SparseMatrix assemble_edges(const Mesh& mesh, const Use& use, const Weight& weight) {
  const Triangles& F = mesh.faces();
  const Index n = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const auto idx = [](Index i) { return static_cast<std::size_t>(i); };
  std::vector<Index> count(idx(n), 0);
  for (Index f = 0; f < nf; ++f) {
    if (!use(f)) continue;
    for (int c = 0; c < 3; ++c) {
      const Index i = F(f, (c + 1) % 3), j = F(f, (c + 2) % 3);
      if (i == j) continue;
      ++count[idx(i)];
      ++count[idx(j)];
    }
  }
  // Column v holds its diagonal slot first, then one entry per face edge.
  std::vector<Index> fill(idx(n) + 1, 0);
  for (Index v = 0; v < n; ++v) {
    fill[idx(v) + 1] = fill[idx(v)] + (count[idx(v)] > 0 ? count[idx(v)] + 1 : 0);
  }
  const std::size_t total = idx(fill[idx(n)]);
  std::vector<Index> rows(total);
  std::vector<Scalar> vals(total);
  const std::vector<Index> start(fill);
  for (Index v = 0; v < n; ++v) {
    if (count[idx(v)] > 0) {
      rows[idx(fill[idx(v)])] = v;
      vals[idx(fill[idx(v)]++)] = 0.0;
    }
  }
  for (Index f = 0; f < nf; ++f) {
    if (!use(f)) continue;
    for (int c = 0; c < 3; ++c) {
      const Index i = F(f, (c + 1) % 3), j = F(f, (c + 2) % 3);
      if (i == j) continue;
      const Scalar w = -weight(f, c);
      rows[idx(fill[idx(j)])] = i;
      vals[idx(fill[idx(j)]++)] = w;
      rows[idx(fill[idx(i)])] = j;
      vals[idx(fill[idx(i)]++)] = w;
    }
  }
  SparseMatrix L(n, n);
  L.resizeNonZeros(static_cast<Index>(total));
  Index* outer = L.outerIndexPtr();
  Index* inner = L.innerIndexPtr();
  Scalar* values = L.valuePtr();
  Index out = 0;
  for (Index v = 0; v < n; ++v) {
    outer[v] = out;
    const Index s = start[idx(v)], e = start[idx(v) + 1];
    for (Index k = s + 1; k < e; ++k) {  // stable insertion sort by row
      const Index r = rows[idx(k)];
      const Scalar x = vals[idx(k)];
      Index m = k;
      for (; m > s && rows[idx(m - 1)] > r; --m) {
        rows[idx(m)] = rows[idx(m - 1)];
        vals[idx(m)] = vals[idx(m - 1)];
      }
      rows[idx(m)] = r;
      vals[idx(m)] = x;
    }
    for (Index k = s; k < e; ++k) {  // merge duplicates, summing in face order
      if (out > outer[v] && inner[out - 1] == rows[idx(k)]) {
        values[out - 1] += vals[idx(k)];
      } else {
        inner[out] = rows[idx(k)];
        values[out++] = vals[idx(k)];
      }
    }
  }
  outer[n] = out;
  L.resizeNonZeros(out);
  return L;
}

/// Sets every diagonal entry to minus the sum of the off-diagonal entries of
/// its column (equal to its row for the symmetric matrices this is used on).
void set_diagonal_from_columns(SparseMatrix& L) {
  Scalar* values = L.valuePtr();
  const Index* inner = L.innerIndexPtr();
  const Index* outer = L.outerIndexPtr();
  for (Index c = 0; c < L.outerSize(); ++c) {
    Scalar sum = 0;
    Index diag = -1;
    for (Index k = outer[c]; k < outer[c + 1]; ++k) {
      if (inner[k] == c) {
        diag = k;
      } else {
        sum += values[k];
      }
    }
    if (diag >= 0) values[diag] = -sum;
  }
}

/// Cotangent Laplacian from precomputed face geometry.
SparseMatrix cotangent_from(const Mesh& mesh, const FaceGeometry& g) {
  SparseMatrix L = assemble_edges(
      mesh, [&](Index f) { return g.valid[static_cast<std::size_t>(f)] != 0; },
      [&](Index f, int c) {
        return g.cot[3 * static_cast<std::size_t>(f) + static_cast<std::size_t>(c)];
      });
  set_diagonal_from_columns(L);
  return L;
}

Vector clamp_areas(Vector areas) {
  Scalar sum = 0;
  Index count = 0;
  for (Index i = 0; i < areas.size(); ++i) {
    if (areas[i] > 0) {
      sum += areas[i];
      ++count;
    }
  }
  const Scalar floor = count > 0 ? kMinRelativeVertexArea * (sum / count) : 1.0;
  for (Index i = 0; i < areas.size(); ++i) areas[i] = std::max(areas[i], floor);
  return areas;
}

void check_finite(const SparseMatrix& L, const Mesh& mesh, const char* what) {
  const Scalar* v = L.valuePtr();
  for (Index k = 0; k < L.nonZeros(); ++k) {
    if (!std::isfinite(v[k])) {
      throw NumericalError(error_message(mesh.source(), "",
                                         std::string(what) +
                                             " has non-finite entries (geometry out of double "
                                             "precision range); expected finite coordinates"));
    }
  }
}

/// Divides off-diagonal entry (r, c) by scale(r, c) (symmetric in r, c) and
/// recomputes the diagonal.
template <class Scale>
SparseMatrix rescale_symmetric(SparseMatrix L, const Scale& scale) {
  Scalar* values = L.valuePtr();
  const Index* inner = L.innerIndexPtr();
  const Index* outer = L.outerIndexPtr();
  for (Index c = 0; c < L.outerSize(); ++c) {
    for (Index k = outer[c]; k < outer[c + 1]; ++k) {
      if (inner[k] != c) values[k] /= scale(inner[k], c);
    }
  }
  set_diagonal_from_columns(L);
  return L;
}

}  // namespace

SparseMatrix combinatorial_laplacian(const Mesh& mesh) {
  SparseMatrix L = assemble_edges(
      mesh, [](Index) { return true; }, [](Index, int) { return 1.0; });
  const Index n = mesh.num_vertices();
  // Each undirected edge once, whatever the number of faces that share it.
  Scalar* values = L.valuePtr();
  const Index* inner = L.innerIndexPtr();
  const Index* outer = L.outerIndexPtr();
  for (Index c = 0; c < n; ++c) {
    for (Index k = outer[c]; k < outer[c + 1]; ++k) values[k] = inner[k] == c ? 0.0 : -1.0;
  }
  set_diagonal_from_columns(L);
  return L;
}

SparseMatrix cotangent_laplacian(const Mesh& mesh) {
  SparseMatrix L = cotangent_from(mesh, face_geometry(mesh, false));
  check_finite(L, mesh, "cotangent Laplacian");
  return L;
}

SparseMatrix normalized_cotangent_laplacian(const Mesh& mesh) {
  FaceGeometry g = face_geometry(mesh, true);
  SparseMatrix L = cotangent_from(mesh, g);
  const Vector inv_area = clamp_areas(std::move(g.areas)).cwiseInverse();
  Scalar* values = L.valuePtr();
  const Index* inner = L.innerIndexPtr();
  for (Index k = 0; k < L.nonZeros(); ++k) values[k] *= inv_area[inner[k]];
  check_finite(L, mesh, "normalized cotangent Laplacian");
  return L;
}

SparseMatrix symmetrized_cotangent_laplacian(const Mesh& mesh) {
  FaceGeometry g = face_geometry(mesh, true);
  const Vector A = clamp_areas(std::move(g.areas));
  SparseMatrix L =
      rescale_symmetric(cotangent_from(mesh, g), [&](Index r, Index c) { return A[r] + A[c]; });
  check_finite(L, mesh, "symmetrized cotangent Laplacian");
  return L;
}

SparseMatrix dec_laplacian(const Mesh& mesh) {
  FaceGeometry g = face_geometry(mesh, true);
  const Vector sqrt_area = clamp_areas(std::move(g.areas)).cwiseSqrt();
  // sqrt(A_r) * sqrt(A_c): commutative (exactly symmetric) and free of the
  // underflow/overflow that forming A_r * A_c first could cause.
  SparseMatrix L = rescale_symmetric(cotangent_from(mesh, g),
                                     [&](Index r, Index c) { return sqrt_area[r] * sqrt_area[c]; });
  check_finite(L, mesh, "DEC Laplacian");
  return L;
}

SparseMatrix laplacian(const Mesh& mesh, LaplacianType type) {
  switch (type) {
    case LaplacianType::combinatorial:
      return combinatorial_laplacian(mesh);
    case LaplacianType::cotangent:
      return cotangent_laplacian(mesh);
    case LaplacianType::normalized_cotangent:
      return normalized_cotangent_laplacian(mesh);
    case LaplacianType::symmetrized_cotangent:
      return symmetrized_cotangent_laplacian(mesh);
    case LaplacianType::dec:
      return dec_laplacian(mesh);
  }
  throw UsageError("laplacian: invalid LaplacianType value " +
                   std::to_string(static_cast<int>(type)));
}

namespace {
constexpr LaplacianType kAllTypes[] = {LaplacianType::combinatorial, LaplacianType::cotangent,
                                       LaplacianType::normalized_cotangent,
                                       LaplacianType::symmetrized_cotangent, LaplacianType::dec};
}  // namespace

LaplacianType parse_laplacian_type(const std::string& name) {
  std::string valid;
  for (LaplacianType t : kAllTypes) {
    if (to_string(t) == name) return t;
    valid += (valid.empty() ? "" : ", ") + to_string(t);
  }
  throw UsageError("unknown Laplacian '" + name + "'; expected one of: " + valid);
}

std::string to_string(LaplacianType type) {
  switch (type) {
    case LaplacianType::combinatorial:
      return "combinatorial";
    case LaplacianType::cotangent:
      return "cotangent";
    case LaplacianType::normalized_cotangent:
      return "normalized-cotangent";
    case LaplacianType::symmetrized_cotangent:
      return "symmetrized-cotangent";
    case LaplacianType::dec:
      return "dec";
  }
  return "unknown";
}

bool is_symmetric(LaplacianType type) { return type != LaplacianType::normalized_cotangent; }

Vector vertex_areas(const Mesh& mesh) { return face_geometry(mesh, true).areas; }

Vector clamped_vertex_areas(const Mesh& mesh) { return clamp_areas(vertex_areas(mesh)); }

}  // namespace lsmap
