#pragma once
/// @file transfer_error.h
/// Relative L2 error of transferred per-vertex functions against the
/// ground-truth transfer (DESIGN §4).

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// Result of transfer_error(): one number for all columns together and one per column.
struct TransferError {
  /// ‖G − G_true‖ / ‖G_true‖ over all columns together (weighted Frobenius norms).
  Scalar overall = 0;
  /// The same ratio for each column on its own.
  Vector per_column;
};

/// Relative L2 error of `g` (one row per vertex, one column per function)
/// against `g_true`:
///   sqrt(Σ_i w_i ‖g_i − t_i‖²) / sqrt(Σ_i w_i ‖t_i‖²),
/// with w_i = 1 (unweighted) when `weights` is empty, else w_i = weights[i].
/// A ratio whose denominator is zero is 0 when the numerator is zero too and
/// +infinity otherwise.
/// @throws InputError if the shapes of `g` and `g_true` differ, `weights` is neither
///         empty nor of one entry per row, a weight is negative or not finite, or a
///         value is not finite.
TransferError transfer_error(const Matrix& g, const Matrix& g_true, const Vector& weights = {});

/// Area-weighted transfer_error(): the weight of vertex i is its barycentric
/// area on `mesh` (the mesh the functions live on), see barycentric_vertex_areas().
/// @throws InputError as transfer_error(), or if the row count is not mesh.num_vertices().
TransferError transfer_error(const Matrix& g, const Matrix& g_true, const Mesh& mesh);

/// Barycentric (lumped) vertex areas: one third of the area of every face
/// incident to the vertex (0 for unreferenced vertices). Their sum is mesh.area().
/// This is the lumped mass used for the weighting above, not the mixed Voronoi
/// area of lsmap::laplacian; pass other weights explicitly to use those.
Vector barycentric_vertex_areas(const Mesh& mesh);

}  // namespace lsmap
