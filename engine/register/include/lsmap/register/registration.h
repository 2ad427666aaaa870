#pragma once
/// @file registration.h
/// Non-rigid registration of M' (the least-squares map: the source's connectivity, positions
/// near the target) onto the target surface, keeping the source's local shape: non-rigid ICP
/// with an as-rigid-as-possible shape term (arap.h), a closest-point data term on the target's
/// triangles (correspondences.h), hard landmark constraints, a stiffness continuation, and a
/// fold repair at the end (folds.h). docs/registration.md gives the method, the defaults and
/// the measurements behind them.
///
/// Energy minimised at each iteration, for fixed closest points c_i and rotations R_i:
///   E(p) = E_ARAP(p; R) + lambda * sum_i (A_i / A) |p_i - c_i|^2 + alpha^2 |S p - f|^2,
/// A_i the source's vertex areas (A their sum), S the landmark rows (barycentric weights), f their
/// targets. lambda is dimensionless: at n vertices of equal area a vertex's data weight is
/// lambda / n against cotangent edge weights of about 0.6, and the balance is the same at every
/// resolution. Rejected pairs keep their weight with c_i = p_i (their current position), so the
/// matrix W + lambda diag(A_i / A) + alpha^2 S^T S stays fixed within a stage.

#include <cstddef>
#include <vector>

#include "lsmap/core/progress.h"
#include "lsmap/mesh/mesh_point.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/register/folds.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// Options of register_surface(). Zero / negative fields mean "the tuned default".
struct RegistrationOptions {
  int iterations = 0;  ///< 0: the tuned default (kDefaultRegistrationIterations)
  bool repair_folds = true;
  bool parallel = true;                ///< TBB inside (closest points, rotations)
  std::size_t memory_limit_bytes = 0;  ///< cap on the Cholesky factor (0: none)
  ProgressCallback progress;

  /// Continuation stages: lambda goes geometrically from data_weight_start to data_weight_end
  /// over this many stages, iterations / stages each; one numeric refactorization per stage.
  int stages = 0;                ///< 0: default 4
  Scalar data_weight_start = 0;  ///< lambda of the first stage (0: default)
  Scalar data_weight_end = 0;    ///< lambda of the last stage (0: default)
  /// Rest shape: the source scaled by this factor (0: sqrt(area(target) / area(source)), so a
  /// pair of different sizes is registered at the target's size).
  Scalar rest_scale = 0;
  /// Landmark weight alpha^2, relative to the mean diagonal of W (as the least-squares meshes'
  /// alpha = 1e6 against unitless Laplacians).
  Scalar constraint_weight = 1e12;
  CorrespondenceOptions correspondences;
  ArapWeightOptions weights;
  FoldRepairOptions fold_repair;

  /// These options with every default filled in.
  RegistrationOptions resolved() const;
};

/// The tuned defaults (docs/registration.md).
inline constexpr int kDefaultRegistrationIterations = 40;
inline constexpr int kDefaultRegistrationStages = 4;
inline constexpr Scalar kDefaultDataWeightStart = 20;
inline constexpr Scalar kDefaultDataWeightEnd = 1000;

/// What a registration did and how long it took.
struct RegistrationStats {
  int iterations = 0;
  std::vector<double> iteration_seconds;  ///< wall seconds of each iteration
  double setup_seconds = 0;               ///< operators + factorizations
  double fold_repair_seconds = 0;
  /// Folded faces (folds.h: faces with an edge whose two normals turned more than 90 degrees
  /// against each other, relative to the source) before and after the fold repair.
  Index folds_before = 0, folds_after = 0;
  double seconds = 0;  ///< total
  // Added by engineer B:
  int stages = 0;
  int fold_repair_rounds = 0;
  Index fold_repair_vertices = 0;  ///< vertices the fold repair moved
  Scalar mean_distance = 0;        ///< mean accepted closest-point distance, last iteration
  Scalar accepted_share = 0;       ///< share of vertices with an accepted pair, last iteration
  Index rejected_normal = 0, rejected_distance = 0, rejected_boundary = 0;  ///< last iteration
  double factorize_seconds = 0;  ///< numeric factorizations (part of setup_seconds)
};

/// Moves `positions` (one row per vertex of `source`: the current M', source's connectivity) onto
/// the surface of `target` while keeping source's local shape; the points `fixed` (on source)
/// stay at `fixed_targets` (one row each; hard constraints: the user's landmarks).
///
/// Vertices that no face references stay where they are. `target_index` must index `target`.
/// @throws InputError if positions does not have one row per source vertex or is not finite,
///         fixed and fixed_targets differ in length, a fixed point is out of range, or the
///         source or target has no faces.
/// @throws ResourceError if the factor would exceed memory_limit_bytes.
/// @throws NumericalError if the system cannot be factorized or a solve is not finite.
RegistrationStats register_surface(const Mesh& source, const Mesh& target,
                                   const SurfaceIndex& target_index,
                                   const std::vector<MeshPoint>& fixed, const Points& fixed_targets,
                                   Points& positions, const RegistrationOptions& options = {});

}  // namespace lsmap
