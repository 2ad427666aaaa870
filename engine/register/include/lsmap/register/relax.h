#pragma once
/// @file relax.h
/// Surface-constrained relaxation of what stays flipped (engineer A, issue 12's flips goal):
/// the last step of the pipeline's registration, after the region untangle (untangle.h) and the
/// two-sided consistency step (consistency.h).
///
/// A face that is flipped (flipped_faces(): its normal against the target's face nearest its
/// centroid) or folded (folds.h) is, where the region is small, mostly an *inversion on the
/// surface*: its vertices lie on the target, but in the wrong order. A Tutte-like relaxation
/// untangles that without any closest-point pairing: the vertices of those faces plus some rings
/// are freed (the ring beyond, the landmarks and the source's boundary held), and each free
/// vertex moves toward a positive-weight average of its neighbours (mean-value weights of the
/// source, which in the plane cannot fold a region with a convex held rim) taken in the tangent
/// plane of the target sheet it lies on, then goes back onto the target on that same sheet (the
/// closest point if its normal agrees with the sheet's, else the nearest point along the sheet's
/// normal, normal_search.h). A few such sweeps per round; each connected part of the free vertices
/// is kept only if the flipped faces touching it do not grow, its flipped + folded faces drop and
/// its vertices' mean distance to the target does not grow beyond a tolerance; else it goes back
/// exactly. Measurements: docs/registration.md, "Flips: surface relaxation (engineer A)".

#include <cstdint>
#include <vector>

#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"

namespace lsmap {

/// Options of relax_flipped_faces().
struct RelaxOptions {
  int rounds = 2;       ///< rounds of (find flipped/folded faces, relax their parts, guard)
  int rings = 2;        ///< first round: the bad faces' vertices plus this many rings
  int ring_growth = 2;  ///< each further round adds this many rings
  int sweeps = 60;      ///< relaxation sweeps (average, tangent step, re-projection) per round
  /// Mean-value weights of the source (tan(a/2) + tan(b/2)) / |e|; false: uniform weights.
  bool mean_value_weights = true;
  /// Sweeps in Gauss-Seidel order (each vertex sees its neighbours' moves of the same sweep, one
  /// projection per vertex) instead of Jacobi (all averages first, one batch of projections).
  bool gauss_seidel = false;
  /// The guard's fold test: true, the flipped + folded faces of a part must drop; false, also
  /// its folded faces alone may not grow.
  bool folds_may_grow = true;
  /// The guard: a part's vertices' mean distance to the target may grow by at most this
  /// fraction plus distance_floor_edges mean target edges.
  Scalar distance_tolerance = 0;
  Scalar distance_floor_edges = 0.01;
  /// A sheet agrees with a vertex's sheet when their normals are within this many degrees.
  Scalar sheet_angle_degrees = 60;
  /// How far the re-projection searches along the sheet's normal, in mean target edges.
  Scalar reach_edges = 5;
  /// A connected part with more than this share of the vertices is left as it is.
  Scalar max_region_share = 0.25;
};

/// What the relaxation did (and, for the diagnosis, where the bad faces were when it started).
struct RelaxResult {
  Index flipped_before = 0, flipped_after = 0;  ///< flipped_faces() counts
  Index folded_before = 0, folded_after = 0;    ///< folded faces (folds.h)
  /// The flipped faces at the start by the size of their edge-connected region: single faces,
  /// regions of 2 faces (below the untangle's min_faces, 3), 3-20, 21-200, over 200 faces.
  Index flipped_single = 0, flipped_pair = 0, flipped_small = 0, flipped_medium = 0,
        flipped_large = 0;
  Index parts = 0, parts_kept = 0;  ///< parts relaxed, over all rounds / kept by the guard
  Index vertices_moved = 0;         ///< vertices of kept parts, over all rounds
  int rounds = 0;
};

/// The relaxation (see the file comment) of `positions` (one row per vertex of `source`;
/// `topology` = edges(source), `model` the registration's ARAP model of source: its W gives the
/// rings). `locked` (one entry per vertex, or empty): 1 = never moved. `centroid_faces`
/// (optional): the target faces nearest the face centroids of `positions` as given
/// (centroid_closest_faces(), lsmap/metrics/quality.h), so that its first flipped faces are not
/// queried again; after a round only the faces around its free vertices are tested again. The
/// result is the same either way.
/// @throws InputError if positions, locked or the model do not have one row per source vertex.
RelaxResult relax_flipped_faces(const Mesh& source, const EdgeTopology& topology,
                                const TargetSurface& target, const ArapModel& model,
                                Points& positions, const std::vector<std::uint8_t>& locked,
                                const RelaxOptions& options = {},
                                const std::vector<Index>* centroid_faces = nullptr);

}  // namespace lsmap
