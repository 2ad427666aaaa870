#pragma once
/// @file map_options.h
/// Options and results of the inter-surface mapping (thesis §5.3).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "lsmap/core/progress.h"
#include "lsmap/enrich/voronoi.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/mesh/mesh_point.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/quality.h"
#include "lsmap/pairing/symmetric_sorting.h"

namespace lsmap {

/// `paper`: the thesis as written (one solve per site, one pair per re-solve,
/// everything in sequence); `fast`: the engineered path (blocked multi-RHS
/// field solves, batched low-rank updates, both meshes in parallel).
enum class MapMode { paper, fast };

/// "paper" or "fast"; UsageError otherwise.
MapMode parse_map_mode(const std::string& name);
std::string to_string(MapMode mode);

/// Options of map_surfaces() and SurfaceMapper. Zero / negative fields mean
/// "the mode's default" (see resolved()).
struct MapOptions {
  MapMode mode = MapMode::fast;
  int iterations = 3;                                      ///< enrichment iterations
  LaplacianType laplacian = LaplacianType::combinatorial;  ///< §6.2: the paper's choice
  DistanceKind distance = DistanceKind::laplace;           ///< §6.2: the paper's choice
  Scalar alpha = 1e6;                                      ///< constraint weight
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
  bool compute_metrics = true;  ///< fill MapResult::metrics
  /// Memory cap in bytes for each mesh's Cholesky factor (0: none); past it
  /// the factorization throws ResourceError (SolverOptions::memory_limit_bytes).
  std::size_t memory_limit_bytes = 0;
  ProgressCallback progress;

  /// These options with every mode default filled in.
  MapOptions resolved() const;
};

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

/// Everything a mapping produces.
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
