#pragma once
/// @file laplacian.h
/// The discrete Laplacians of the thesis' Table 4.1 as n x n sparse matrices.
///
/// **Sign convention (all operators).** (L f)_i = sum_j w_ij (f_i - f_j), so
/// L_ii = sum_j w_ij and L_ij = -w_ij for every edge (i, j): every row sums to
/// zero (L_ii = -sum_{j != i} L_ij, the thesis' convention) and L is positive
/// semi-definite when all weights are positive. The operators differ only in
/// w_ij:
///
/// | operator               | w_ij                                  | symmetric |
/// |------------------------|---------------------------------------|-----------|
/// | combinatorial          | 1                                     | yes       |
/// | cotangent              | c_ij = cot(alpha_ij) + cot(beta_ij)   | yes       |
/// | normalized cotangent   | c_ij / A_i                            | no        |
/// | symmetrized cotangent  | c_ij / (A_i + A_j)                    | yes       |
/// | DEC                    | c_ij / sqrt(A_i A_j)                  | yes       |
///
/// alpha_ij and beta_ij are the angles opposite edge (i, j) in its two faces;
/// a boundary edge has one term, a non-manifold edge one term per incident
/// face. A_i is the dual cell area of vertex i (see vertex_areas()).
///
/// **Degenerate input.** A triangle is degenerate when two of its corner
/// indices are equal or when twice its area |(p1-p0) x (p2-p0)| is at most
/// kDegenerateTolerance times its longest squared edge length (zero area,
/// collinear or coincident points). A degenerate triangle contributes no
/// cotangent weight (its cotangents would be infinite or meaningless) and no
/// area to A_i; the combinatorial Laplacian still counts its edges between
/// distinct vertices. Obtuse triangles give negative cotangents, so some
/// L_ij may be positive: that is correct (the cotangent Laplacian is still
/// positive semi-definite, being the linear finite-element stiffness matrix).
///
/// **Sparsity pattern.** Entry (i, j), i != j, is stored iff some
/// (non-degenerate, for the geometric operators) face has an edge (i, j); the
/// value may be an explicit zero (e.g. an edge opposite two right angles). The
/// diagonal entry is stored iff the row has an off-diagonal entry. A vertex
/// that no (non-degenerate) face references therefore has an empty row and
/// column: the matrix is singular there and callers must constrain such
/// vertices (or remove them) before solving. Output is compressed, with sorted
/// row indices in every column, and never contains NaN or infinity
/// (NumericalError is thrown if the input geometry overflows double).
///
/// All builders run in O(nnz): cotangents and areas are computed once per face
/// and the compressed columns are filled directly (count, scatter, sort and
/// merge each column), about 1.7x faster than Eigen's setFromTriplets here.

#include <string>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// The five discrete Laplacians of Table 4.1.
enum class LaplacianType {
  combinatorial,          ///< graph Laplacian, w_ij = 1 (the thesis' default)
  cotangent,              ///< w_ij = cot(alpha_ij) + cot(beta_ij)
  normalized_cotangent,   ///< cotangent row i divided by A_i (not symmetric)
  symmetrized_cotangent,  ///< cotangent weights divided by A_i + A_j (Levy)
  dec                     ///< cotangent weights divided by sqrt(A_i A_j) (Vallet and Levy)
};

/// Relative area below which a triangle counts as degenerate: a face is
/// degenerate iff |(p1-p0) x (p2-p0)| <= kDegenerateTolerance * (longest edge)^2,
/// i.e. the sine of its smallest angle is below about this value.
inline constexpr Scalar kDegenerateTolerance = 1e-12;

/// Whether face f is degenerate in the sense above (two equal corner indices,
/// or twice its area at most kDegenerateTolerance times its longest squared
/// edge: collinear or coincident corners).
bool is_degenerate_face(const Mesh& mesh, Index f);

/// Floor of the dual cell areas used by the area-normalized operators, relative
/// to the mean positive vertex area (see clamped_vertex_areas()).
inline constexpr Scalar kMinRelativeVertexArea = 1e-10;

/// Combinatorial (graph) Laplacian: L_ij = -1 for every edge (i, j) of the
/// mesh, L_ii = the number of distinct neighbours of i.
///
/// Each undirected edge counts once however many faces share it (interior and
/// non-manifold edges alike). Edges of degenerate faces count; self-edges of
/// faces with a repeated corner index do not. Its null space has one dimension
/// per connected component (plus one per unreferenced vertex).
/// @param mesh  any triangle mesh.
/// @return n x n symmetric matrix, n = mesh.num_vertices().
SparseMatrix combinatorial_laplacian(const Mesh& mesh);

/// Cotangent Laplacian: L_ij = -(cot(alpha_ij) + cot(beta_ij)), L_ii = -sum_j L_ij.
///
/// Not area-normalized (no 1/2 factor, no 1/A_i): this is twice the linear
/// finite-element stiffness matrix, symmetric and positive semi-definite. It
/// is exact on linear functions: (L f)_i = 0 at interior vertices of a planar
/// mesh for f = a x + b y + c. Degenerate faces contribute nothing.
/// @param mesh  any triangle mesh.
/// @return n x n symmetric matrix.
/// @throws NumericalError if the geometry overflows (non-finite cotangents).
SparseMatrix cotangent_laplacian(const Mesh& mesh);

/// Normalized cotangent Laplacian: row i of cotangent_laplacian() divided by A_i,
/// with A_i from clamped_vertex_areas().
///
/// Not symmetric on irregular meshes (L_ij = -c_ij / A_i, L_ji = -c_ij / A_j);
/// rows still sum to zero. This is the operator that approximates the
/// Laplace-Beltrami operator pointwise (up to a factor 2).
/// @param mesh  any triangle mesh.
/// @return n x n matrix.
/// @throws NumericalError if the geometry overflows.
SparseMatrix normalized_cotangent_laplacian(const Mesh& mesh);

/// Symmetrized cotangent Laplacian (Levy): L_ij = -c_ij / (A_i + A_j),
/// L_ii = -sum_j L_ij, with A_i from clamped_vertex_areas().
/// @param mesh  any triangle mesh.
/// @return n x n symmetric matrix.
/// @throws NumericalError if the geometry overflows.
SparseMatrix symmetrized_cotangent_laplacian(const Mesh& mesh);

/// DEC cotangent Laplacian (Vallet and Levy): L_ij = -c_ij / sqrt(A_i A_j),
/// L_ii = -sum_j L_ij, with A_i from clamped_vertex_areas().
///
/// Note that the diagonal is the row sum of the rescaled weights (Table 4.1),
/// not c_ii / A_i, so this is not exactly the congruence A^-1/2 C A^-1/2.
/// @param mesh  any triangle mesh.
/// @return n x n symmetric matrix.
/// @throws NumericalError if the geometry overflows.
/// @throws NumericalError if the geometry overflows (non-finite cotangents).
SparseMatrix dec_laplacian(const Mesh& mesh);

/// The operator of the given type (dispatches to the functions above).
/// @throws NumericalError as the operator does.
SparseMatrix laplacian(const Mesh& mesh, LaplacianType type);

/// Parses a command-line name: "combinatorial", "cotangent",
/// "normalized-cotangent", "symmetrized-cotangent" or "dec" (exact, lower case).
/// @throws UsageError listing the valid names for anything else.
LaplacianType parse_laplacian_type(const std::string& name);

/// The name parse_laplacian_type() accepts for `type`.
std::string to_string(LaplacianType type);

/// Whether the operator of this type is a symmetric matrix (all but
/// normalized_cotangent).
bool is_symmetric(LaplacianType type);

/// Dual cell area A_i of every vertex: the mixed Voronoi area of Meyer et al.
/// ("Discrete differential-geometry operators for triangulated 2-manifolds", 2003).
///
/// Each non-degenerate face T = (p, q, r) gives each corner a share of its area:
/// if T is not obtuse (right triangles included), the Voronoi share of corner p,
/// (|pr|^2 cot(q) + |pq|^2 cot(r)) / 8; if T is obtuse, area(T)/2 to the obtuse
/// corner and area(T)/4 to each other corner (Meyer's fallback, since the
/// circumcentre lies outside T). The shares of a face sum to its area, so
/// sum_i A_i is the total area of the non-degenerate faces. Degenerate faces
/// give nothing; unreferenced vertices and vertices whose faces are all
/// degenerate get A_i = 0 (exactly: these values are not clamped).
/// @param mesh  any triangle mesh.
/// @return n-vector of non-negative areas.
Vector vertex_areas(const Mesh& mesh);

/// vertex_areas() with every value raised to at least
/// kMinRelativeVertexArea * (mean of the positive values), or to 1 if no value
/// is positive, so that dividing by it is always finite. These are the A_i the
/// normalized, symmetrized and DEC operators use. Only vertices with no
/// non-degenerate face can have A_i = 0, and their rows are empty anyway.
/// @param mesh  any triangle mesh.
/// @return n-vector of positive areas.
Vector clamped_vertex_areas(const Mesh& mesh);

}  // namespace lsmap
