#pragma once
/// @file map_result.h
/// What the inter-surface mapping (thesis §5.3) produces: positions,
/// correspondences, statistics, timings and metrics.

#include <array>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh_point.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/map_metrics.h"  // AreaDistortion
#include "lsmap/metrics/quality.h"
#include "lsmap/pairing/symmetric_sorting.h"  // SortingStats
#include "lsmap/pipeline/map_options.h"       // RegisterStart
#include "lsmap/register/registration.h"      // RegistrationStats
#include "lsmap/register/similarity.h"

namespace lsmap {

/// Approximation, triangle quality and map-level metrics of one mapped mesh
/// (DESIGN §4, issue 12; definitions in lsmap/metrics/map_metrics.h). For M1':
/// coverage of M2, area distortion of M1 -> M1', and the round trip M1 -> M2
/// -> M1 through M2'.
struct MappedMetrics {
  ApproximationError error;
  TriangleQuality quality;
  Scalar flipped_share = 0;
  Scalar coverage = 0;             ///< share of the other mesh's area hit by the image
  AreaDistortion area_distortion;  ///< quantiles of the per-face area ratio
  Scalar round_trip = 0;           ///< mean |phi21(phi12(v)) - v| / sqrt(area)
};

/// The registration of one side and whether the pipeline kept it. A
/// registered M' replaces the least-squares one only if it still approximates
/// the other surface (mean approximation error at most
/// kMaxRegisteredApproximationError of the diagonal, or no worse than the
/// better of the two least-squares maps) and has no larger flipped share than
/// either least-squares map (landmarks-only and enriched, whichever the
/// registration started from): the stage exists to unfold the map, and on
/// pairs far from isometric (the thesis' thick and thin tori) the shape term
/// can hold M' off the surface and fold it instead. A rejected side keeps the
/// enriched M' (what fast mode without registration gives). A side rejected
/// from its start (and enriched, so the two maps differ) is registered once
/// more from the other least-squares map (`retried`; `start`, `stats` and the
/// `*_after` fields are then the second try's). With the `best` start both
/// sides are registered from the landmarks-only M' and from the aligned mesh,
/// and the pair takes the aligned start only if, with each side's kept M'
/// (registered if the rule keeps it, else enriched), it has both the smaller
/// sum of flipped shares and the smaller round-trip error; `start`, `stats`
/// and `*_after` are then the chosen try's. A side whose
/// enriched M' already lies on the other surface and is not folded (see
/// kSkipRegistrationError) is not registered at all (`skipped`).
/// One registration of a side from one start, as the keep rule judged it.
struct RegistrationTry {
  RegisterStart start = RegisterStart::landmarks;  ///< landmarks, enriched or aligned
  bool accepted = false;                           ///< it passed the keep rule
  Scalar error_after = 0, flipped_after = 0;       ///< of the registered M'
  double seconds = 0;                              ///< register_surface's wall time
  /// `best` only: the pair's round-trip error (mean of both directions, MappedMetrics::
  /// round_trip) with both sides from this try's start; 0 where not compared.
  Scalar round_trip = 0;
};

struct SideRegistration {
  RegistrationStats stats;  ///< of the try whose result `start` names
  /// The start of the registered M' that was kept, or of the last try when none was.
  RegisterStart start = RegisterStart::landmarks;
  bool retried = false;  ///< every planned start was rejected and another one was tried
  /// Every registration run, in order: one, two for `best`, one more on a retry.
  std::vector<RegistrationTry> tries;
  bool accepted = false;  ///< the registered positions were kept
  bool skipped = false;   ///< not registered: the enriched M' was already on the surface, unfolded
  /// The region untangle (RegistrationOptions::untangle_regions) ran on the kept M' and its
  /// result was kept (it flipped less and stayed within the keep rule's error bound); `stats`
  /// holds its counts either way.
  bool untangled = false;
  /// The two-sided consistency step (RegistrationOptions::consistency_pass) ran on the kept M'
  /// and its result was kept (some region re-solved, no more flips, within the error bound);
  /// `stats` holds its counts either way.
  bool consistent = false;
  /// The averaging pass (RegistrationOptions::average_pass) ran on the kept M' and its result
  /// was kept (no more flips, within the error bound); `stats` holds its figures either way.
  bool averaged = false;
  /// The surface relaxation (RegistrationOptions::relax_flips) ran on the kept M' and its result
  /// was kept (it flipped less, within the error bound); `stats` holds its counts either way.
  bool relaxed = false;
  /// The local re-embedding (RegistrationOptions::reembed_flips) ran on the kept M' and its
  /// result was kept (it flipped less, within the error bound); `stats` holds its counts.
  bool reembedded = false;
  /// The vertex polish (RegistrationOptions::polish_flips) ran on the kept M' and its result
  /// was kept (no more flipped faces, the keep rule's error bound held).
  bool polished = false;
  /// Approximation error mean (diagonals) and flipped share of the enriched
  /// least-squares M' (before), of the landmarks-only one, and of the
  /// registered M' (after).
  Scalar error_before = 0, error_landmarks_only = 0, error_after = 0;
  Scalar flipped_before = 0, flipped_landmarks_only = 0, flipped_after = 0;
};

/// The approximation bound of SideRegistration: the 1 % mean bound that the
/// thesis' maps meet (§6.2), so a kept registration is still an approximation.
inline constexpr Scalar kMaxRegisteredApproximationError = 0.01;

/// The early-out of the registration stage: a side is not registered when its
/// enriched M' has a mean approximation error at most kSkipRegistrationError
/// (of the diagonal) and a flipped share at most kSkipRegistrationFlippedShare
/// (issue 12's goal). Such a map has nothing to unfold and the stage would
/// have to beat it on both measures to be kept; on E2's thick and thin tori
/// (0.03 % / 0.1 % error and flips, far from isometric) it never does, and
/// the GT pairs (0.2-0.6 % error, 9-30 % flipped) are far from the bounds.
inline constexpr Scalar kSkipRegistrationError = 0.001;
inline constexpr Scalar kSkipRegistrationFlippedShare = 0.01;

/// The thresholds of quality_warnings().
inline constexpr Scalar kWarnFlippedShare = 0.05;
inline constexpr Scalar kWarnCoverage = 0.90;
inline constexpr Scalar kWarnCollapse = 0.01;

/// Per side (Side order: [M1, M2]), the seconds from the start to the end of
/// that side's own work in each phase that runs the two sides side by side
/// (fast mode) or in turn (paper mode): the measure of how unequal the two
/// sides are, for the task-graph question of issue 16 (item 4). In fast mode a
/// side's inner parallel loops may run partly on the other side's thread, so
/// this is the side's elapsed time, not its CPU time.
struct SideTimes {
  std::array<double, 2> setup{0, 0};         ///< make_mapping_side
  std::array<double, 2> constrain{0, 0};     ///< constraints + analyze + factorize (⊇ factorize)
  std::array<double, 2> solve{0, 0};         ///< initial and final solves of M1', M2'
  std::array<double, 2> refactorize{0, 0};   ///< fast mode: fresh factors at iteration starts
  std::array<double, 2> enrich{0, 0};        ///< Voronoi diagram + candidates
  std::array<double, 2> pair{0, 0};          ///< the rounds' updates + re-solves (SortingStats)
  std::array<double, 2> registration{0, 0};  ///< the registration stage
  std::array<double, 2> metrics{0, 0};       ///< dense map + metrics
};

/// Wall seconds per phase.
struct PhaseTimes {
  std::array<double, 2> factorize{0, 0};  ///< analyze + factorize of M1's and M2's system
  double setup = 0;                       ///< Laplacians, LᵀL, spatial indices
  double constrain = 0;     ///< landmark constraints + the factorizations, both sides (wall)
  double refactorize = 0;   ///< fast mode: fresh factors at each iteration's start
  double enrich = 0;        ///< Voronoi diagrams (field solves, classification, nodes)
  double pair = 0;          ///< symmetric sorting: queries, updates, re-solves
  double solve = 0;         ///< initial and final solves of M1', M2'
  double registration = 0;  ///< the registration stage, both sides (wall)
  double metrics = 0;       ///< metrics and dense maps
  double guard = 0;         ///< the enrichment guard's landmark distances (in the constructor)
  double total = 0;
  /// Per side: the elapsed time of each side's work inside the phases above.
  SideTimes side;
};

/// Everything a mapping produces. Per-side arrays are in Side order: [M1, M2].
struct MapResult {
  Points m1_as_m2;            ///< M1' : M1's connectivity, M2's shape
  Points m2_as_m1;            ///< M2'
  Landmarks correspondences;  ///< the final constraint pairs: the landmarks, then the added pairs
  Index initial_constraints = 0;
  std::vector<Index> constraints_per_iteration;    ///< pairs in the systems after each iteration
  std::vector<Index> pinned;                       ///< per mesh: vertices pinned in place (sizes)
  std::array<Index, 2> candidates_per_side{0, 0};  ///< candidates of the last iteration
  std::vector<SortingStats> sorting;               ///< one per iteration
  PhaseTimes timings;
  MappedMetrics m1_as_m2_metrics;  ///< M1' against M2 (if compute_metrics)
  MappedMetrics m2_as_m1_metrics;  ///< M2' against M1
  /// The similarity taking M1 into M2's frame, fitted to the landmarks
  /// (fit_similarity: M1's landmark positions -> M2's), before anything else.
  /// Identity when `aligned` is false.
  Similarity alignment;
  /// Whether `alignment` was fitted: false with fewer than 3 landmarks or
  /// collinear ones (a similarity is then not determined).
  bool aligned = false;
  /// The dense maps (if MapOptions::dense_maps or metrics): per vertex of M1,
  /// its closest point on M2 to its position in M1' (face + barycentric
  /// weights), and per vertex of M2 its point on M1 through M2'.
  std::vector<MeshPoint> m1_to_m2, m2_to_m1;
  bool registered = false;  ///< the registration stage ran
  /// Per side (M1' onto M2, M2' onto M1): what the registration did and
  /// whether its positions were kept (if registered).
  std::array<SideRegistration, 2> registration;
};

/// Warnings about a bad map, one line each, for the report and stderr: M1'
/// (M2') collapsed (its bounding-box diagonal below kWarnCollapse of M2's,
/// resp. M1's: the landmarks are too few or all close together), and, with
/// metrics, a flipped share above kWarnFlippedShare or a coverage below
/// kWarnCoverage, in either direction. `m1`, `m2` are the meshes the result
/// was mapped from. Empty when all is well.
std::vector<std::string> quality_warnings(const Mesh& m1, const Mesh& m2, const MapResult& result,
                                          bool with_metrics);

}  // namespace lsmap
