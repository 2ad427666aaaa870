#pragma once
/// @file map_options.h
/// Options of the inter-surface mapping (thesis §5.3). The results are in
/// map_result.h.

#include <cstddef>
#include <string>

#include "lsmap/core/progress.h"
#include "lsmap/enrich/voronoi.h"             // DistanceKind
#include "lsmap/laplacian/laplacian.h"        // LaplacianType
#include "lsmap/lsmesh/least_squares_mesh.h"  // kDefaultAlpha
#include "lsmap/register/registration.h"      // RegistrationOptions

namespace lsmap {

/// `paper`: the thesis as written (one solve per site, one pair per re-solve,
/// everything in sequence); `fast`: the engineered path (blocked multi-RHS
/// field solves, batched low-rank updates, both meshes in parallel).
enum class MapMode { paper, fast };

/// "paper" or "fast"; UsageError otherwise.
MapMode parse_map_mode(const std::string& name);
std::string to_string(MapMode mode);

/// The registration stage after the enrichment iterations (issue 12):
/// `none` keeps the least-squares M1', M2' (the thesis as written); `arap`
/// moves each onto the other mesh with register_surface() (ARAP shape term,
/// closest points on the triangles, the user's landmarks hard, fold repair).
/// `by_mode`: arap in fast mode, none in paper mode.
enum class RegisterMode { by_mode, none, arap };

/// "none" or "arap"; UsageError otherwise.
RegisterMode parse_register_mode(const std::string& name);
/// "none", "arap" (or "by_mode").
std::string to_string(RegisterMode mode);

/// Where the registration starts (issue 12): `landmarks` = the landmarks-only
/// least-squares M' (the mapper's first solve, before any enrichment),
/// `enriched` = M' after the enrichment iterations, `aligned` = the mesh itself,
/// similarity-fitted to the other mesh's landmark positions and bent onto them
/// as rigidly as possible (kAlignedStartWarmup ARAP iterations, no data term),
/// `best` = both sides registered from `landmarks` and from `aligned`; the pair
/// takes `aligned` only where it folds less and round-trips better
/// (SideRegistration). `by_mode`: the measured default
/// kDefaultRegisterStart (docs/registration.md, "Start").
enum class RegisterStart { by_mode, landmarks, enriched, aligned, best };

/// The start by_mode resolves to (measured on training GT pairs, checked on
/// held-out ones: docs/registration.md).
inline constexpr RegisterStart kDefaultRegisterStart = RegisterStart::best;

/// ARAP warm-up iterations of the `aligned` start
/// (RegistrationOptions::warmup_iterations; docs/registration.md, "Start").
inline constexpr int kAlignedStartWarmup = 30;

/// MapOptions::register_decide_before_finish's default.
inline constexpr bool kDefaultRegisterDecideBeforeFinish = true;

/// "landmarks", "enriched", "aligned" or "best"; UsageError otherwise.
RegisterStart parse_register_start(const std::string& name);
/// "landmarks", "enriched", "aligned", "best" (or "by_mode").
std::string to_string(RegisterStart start);

/// The enrichment guard's tolerance in fast mode (PairGuardOptions::tolerance).
inline constexpr Scalar kDefaultGuardTolerance = 0.1;

/// Options of map_surfaces() and SurfaceMapper. Zero / negative fields mean
/// "the mode's default" (see resolved()).
struct MapOptions {
  MapMode mode = MapMode::fast;
  int iterations = 3;                                      ///< enrichment iterations
  LaplacianType laplacian = LaplacianType::combinatorial;  ///< §6.2: the paper's choice
  DistanceKind distance = DistanceKind::laplace;           ///< §6.2: the paper's choice
  Scalar alpha = kDefaultAlpha;                            ///< constraint weight
  Index batch = 0;          ///< pairs per re-solve (at most): paper 1, fast 256
  Index block_columns = 0;  ///< field RHS per solve: paper 1, fast 32
  int refine_steps = -1;    ///< refinement per re-solve: paper 0, fast 1 for the final solve
  Scalar separation =
      1.0;  ///< batches: min gap between pairs, in constraint spacings (SortingOptions)
  /// Batches: max closeness of a pair over the round's first (SortingOptions::
  /// distance_ratio): paper 0 (unused: one pair per round), fast 2.
  Scalar distance_ratio = -1;
  /// Laplace Voronoi: sites this many constraint spacings apart share one solve
  /// (VoronoiOptions::group_separation): paper 0 (one solve per site), fast 4.
  Scalar group_separation = -1;
  /// Registration after the iterations: by_mode = arap in fast mode, none in paper mode.
  RegisterMode register_mode = RegisterMode::by_mode;
  /// The registration's start: by_mode = kDefaultRegisterStart.
  RegisterStart register_start = RegisterStart::by_mode;
  /// `best` only: the pair rule compares the two starts' maps after their stages, before the
  /// fold repair and the on-sheet pass, and only the chosen start's tries are finished (the
  /// other start's report.json tries then show its figures before the finish). The kept maps
  /// are those of the full rule wherever both pick the same start
  /// (kDefaultRegisterDecideBeforeFinish; docs/registration.md, "Cost: cheaper best").
  bool register_decide_before_finish = kDefaultRegisterDecideBeforeFinish;
  /// register_surface()'s knobs (iterations, stages, weights...); the mapper
  /// sets its `parallel`, `memory_limit_bytes` and `progress` from these options.
  RegistrationOptions registration;
  /// Enrichment guard (PairGuard): a proposed pair whose geodesic distances
  /// to the landmarks disagree between M1 and M2 by more than this (in
  /// sqrt(area) units) is not added. 0 = off; negative: the mode's default
  /// (fast kDefaultGuardTolerance, paper 0: the thesis as written;
  /// docs/map-metrics.md).
  Scalar guard_tolerance = -1;
  bool compute_metrics = true;  ///< fill MapResult::metrics
  /// Fill MapResult::m1_to_m2 / m2_to_m1 (one closest-point query per vertex);
  /// the map-level metrics need them and compute them anyway.
  bool dense_maps = true;
  /// Memory cap in bytes for each mesh's Cholesky factor (0: none); past it
  /// the factorization throws ResourceError (SolverOptions::memory_limit_bytes).
  std::size_t memory_limit_bytes = 0;
  ProgressCallback progress;

  /// These options with every mode default filled in.
  /// @throws UsageError if iterations < 0.
  /// After it, register_mode is none or arap, register_start is landmarks or
  /// enriched and guard_tolerance >= 0.
  MapOptions resolved() const;
};

}  // namespace lsmap
