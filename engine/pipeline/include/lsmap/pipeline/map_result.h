#pragma once
/// @file map_result.h
/// What the inter-surface mapping (thesis §5.3) produces: positions,
/// correspondences, statistics, timings and metrics.

#include <array>
#include <vector>

#include "lsmap/mesh/mesh_point.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/quality.h"
#include "lsmap/pairing/symmetric_sorting.h"  // SortingStats

namespace lsmap {

/// Approximation and triangle quality of one mapped mesh (DESIGN §4).
struct MappedMetrics {
  ApproximationError error;
  TriangleQuality quality;
  Scalar flipped_share = 0;
};

/// Wall seconds per phase.
struct PhaseTimes {
  std::array<double, 2> factorize{0, 0};  ///< analyze + factorize of M1's and M2's system
  double setup = 0;                       ///< Laplacians, LᵀL, spatial indices
  double refactorize = 0;                 ///< fast mode: fresh factors at each iteration's start
  double enrich = 0;  ///< Voronoi diagrams (field solves, classification, nodes)
  double pair = 0;    ///< symmetric sorting: queries, updates, re-solves
  double solve = 0;   ///< initial and final solves of M1', M2'
  double metrics = 0;
  double total = 0;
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
};

}  // namespace lsmap
