#pragma once
/// @file arap.h
/// The as-rigid-as-possible (ARAP, Sorkine and Alexa 2007) shape energy of a deformed copy of a
/// mesh: E(p) = 1/2 sum_i sum_{j in N(i)} w_ij |(p_i - p_j) - R_i (x_i - x_j)|^2, with x the rest
/// positions, p the deformed ones, R_i one rotation per vertex, and robust cotangent weights w_ij.
/// The global step's matrix is the weighted graph Laplacian W (W_ii = sum_j w_ij, W_ij = -w_ij);
/// its right-hand side is arap_rhs(). Used by register_surface() and the fold repair.

#include <functional>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// How the cotangent weights are made safe for obtuse and degenerate triangles.
struct ArapWeightOptions {
  /// Each corner's cotangent is clamped to [0, max_cotangent] before the edge weight
  /// w_ij = (cot a + cot b) / 2 is formed: a negative cotangent (an obtuse corner) would make W
  /// indefinite, a huge one (an angle near 0) would let one sliver dominate. 57.3 = cot(1 deg).
  Scalar max_cotangent = 57.3;
  /// Every edge gets at least this fraction of the mean edge weight, so an edge whose corners
  /// are both obtuse (or whose faces are degenerate) still holds its vertices together.
  Scalar min_relative_weight = 1e-2;
};

/// The rest shape, its edge weights and the global step's matrix.
struct ArapModel {
  Points rest;             ///< x: rest positions (the source's, times the rest scale)
  SparseMatrix W;          ///< n x n weighted graph Laplacian (full symmetric, compressed)
  Scalar mean_weight = 0;  ///< mean edge weight (before the floor)
};

/// The ARAP model of `mesh` with rest positions scale * mesh.vertices().
/// Vertices that no face references have empty rows. O(F).
/// @throws InputError if scale is not finite and positive.
ArapModel make_arap_model(const Mesh& mesh, Scalar scale = 1,
                          const ArapWeightOptions& options = {});

/// The local step at one vertex i (see fit_rotations()); no bounds check.
Eigen::Matrix3d fit_rotation(const ArapModel& model, const Points& positions, Index i);

/// Row i of arap_rhs(); no bounds check.
Vec3 arap_rhs_at(const ArapModel& model, const std::vector<Eigen::Matrix3d>& rotations, Index i);

/// Local step: for every vertex the rotation R_i minimising its term of E for fixed p (the
/// polar factor of S_i = sum_j w_ij (p_i - p_j)(x_i - x_j)^T by SVD, with det R_i = +1).
/// Vertices without edges get the identity. In parallel (TBB) when `parallel`.
/// @throws InputError if positions does not have one row per vertex.
std::vector<Eigen::Matrix3d> fit_rotations(const ArapModel& model, const Points& positions,
                                           bool parallel = true);

/// The local step at one vertex i through a closed-form polar factor (the direct 3x3
/// eigensolver of S_i^T S_i instead of the SVD): fit_rotation()'s rotation up to round-off,
/// 3-4x cheaper; vertices whose second singular value is below 1e-3 of the first take
/// fit_rotation(). No bounds check.
Eigen::Matrix3d closed_form_rotation(const ArapModel& model, const Points& positions, Index i);

/// fit_rotations() through closed_form_rotation() (RegistrationOptions::closed_form_rotations).
/// @throws InputError if positions does not have one row per vertex.
std::vector<Eigen::Matrix3d> closed_form_rotations(const ArapModel& model, const Points& positions,
                                                   bool parallel = true);

/// The local step at the listed vertices only: rotations[i] for every i in `vertices`
/// (closed_form_rotation() when `closed_form`, else fit_rotation()); the other entries are left
/// as they are. In parallel (TBB) when `parallel` and the list is long. The local re-solves'
/// step (fold repair, region untangle, consistency step). No bounds check.
void fit_rotations_at(const ArapModel& model, const Points& positions,
                      const std::vector<Index>& vertices, bool closed_form, bool parallel,
                      std::vector<Eigen::Matrix3d>& rotations);

/// Calls body(k) for every k in [0, m): in parallel (TBB) when `parallel` and m is long enough to
/// pay for it (more than 512), else in order. For per-row work whose rows do not depend on each
/// other (the local re-solves' right-hand sides), so the result is the same either way.
void for_each_row(Index m, bool parallel, const std::function<void(Index)>& body);

/// Global step's right-hand side: b_i = sum_j w_ij / 2 (R_i + R_j)(x_i - x_j), so that
/// W p = b minimises E for fixed rotations (with whatever other terms the caller adds).
/// @throws InputError if there is not one rotation per vertex.
Points arap_rhs(const ArapModel& model, const std::vector<Eigen::Matrix3d>& rotations,
                bool parallel = true);

/// The global step with some vertices held in place (the fold repair's regions, the on-sheet
/// pass's stiff stage): W restricted to the `free` vertices, `local[i]` being vertex i's row
/// among them (-1 for a held vertex), plus `extra_diagonal[k]` on row k (a data weight, a tie
/// that keeps a free part touching no held vertex definite). No bounds check.
SparseMatrix arap_free_matrix(const ArapModel& model, const std::vector<Index>& free,
                              const std::vector<Index>& local, const Vector& extra_diagonal);

/// Row i (a free vertex) of that step's right-hand side: `b` (arap_rhs_at() plus the caller's
/// terms) with the held neighbours moved over, b - sum over held j of w_ij p_j. No bounds check.
Vec3 minus_held_neighbours(const ArapModel& model, const Points& positions,
                           const std::vector<Index>& local, Index i, Vec3 b);

/// E(p) for the given rotations (the energy documented above).
Scalar arap_energy(const ArapModel& model, const Points& positions,
                   const std::vector<Eigen::Matrix3d>& rotations);

}  // namespace lsmap
