#pragma once
/// @file consistency.h
/// Two-sided consistency of a pair of registered maps (engineer K, issue 12): the pipeline maps
/// both ways, M1' (M1's connectivity on M2) and M2' (M2's connectivity on M1). M2' also says
/// where each vertex v of M1 goes: locate v on the surface of M2' (closest point: a face of M2's
/// connectivity and barycentric weights) and evaluate those weights on M2's own positions. Where
/// this inverse estimate and M1'(v) disagree, at least one of the two maps is wrong there.
/// Measurements: docs/registration.md, "Two-sided consistency (engineer K)".

#include <cstdint>
#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/on_sheet.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// The inverse estimate of where each vertex of `source` (M1) lies on `target` (M2), from the
/// reverse map `reverse` (M2': target's faces, positions near source; `reverse_index` indexes
/// it): vertex v is located at its closest point on `reverse` (face f, weights w), and its
/// estimate is w evaluated on target's corners of f (`point`; `face` and `weights` are the
/// location on target's connectivity, `distance` the distance from v to reverse). One entry
/// per source vertex, in parallel (TBB); an entry is not found() only if `reverse` has no face.
/// @throws InputError if reverse and target do not have the same faces and vertex count.
std::vector<SurfacePoint> inverse_estimate(const Mesh& source, const Mesh& target,
                                           const Mesh& reverse, const SurfaceIndex& reverse_index);

/// Per vertex of the source, the distance between `forward` (M1', one row per source vertex)
/// and the inverse estimate `inverse` (inverse_estimate()), over sqrt(area(target)): the
/// disagreement of the two maps at that vertex (0 where the estimate was not found).
/// @throws InputError if the sizes differ or the target's area is not positive.
Vector disagreement(const Points& forward, const std::vector<SurfacePoint>& inverse,
                    const Mesh& target);

/// What the averaging form of make_consistent() (ConsistencyOptions::average > 0) may reuse
/// from the registration of the same source, model and locked vertices: its free vertices are
/// all the unlocked ones, the same free set as the registration's on-sheet pass. `analysis`
/// orders that set's pattern once for every solve of the pass (and keeps the ordering for the
/// next); `on_sheet` holds the on-sheet pass's stiff-stage factorization (OnSheetCache), which
/// the pass's own on-sheet pass then reuses. Either may be null. The result is the same bit
/// for bit as without them.
struct ConsistencyReuse {
  SharedAnalysis* analysis = nullptr;
  OnSheetCache* on_sheet = nullptr;
};

/// Options of make_consistent().
struct ConsistencyOptions {
  /// A vertex disagrees when disagreement() exceeds this (over sqrt(area(target))).
  Scalar tolerance = 0.02;
  /// Edge-connected regions of disagreeing vertices with fewer vertices are left alone.
  Index min_vertices = 10;
  int rings = 2;  ///< the free vertices: a trusted region plus this many rings
  /// The soft-target solve: local/global ARAP iterations with the region's vertices pulled
  /// towards their inverse estimates with weight target_weight (register_surface's lambda: the
  /// whole mesh's area shares), the rest of the mesh held.
  int target_iterations = 10;
  Scalar target_weight = 30000;
  /// Then a short non-rigid ICP on the free vertices (lambda geometric from data_weight_start
  /// to data_weight_end over `stages` stages).
  int iterations = 12;
  int stages = 3;
  Scalar data_weight_start = 100;
  Scalar data_weight_end = 10000;
  /// The first this many ICP stages take the inverse estimates, not the closest points, as the
  /// data targets of the trusted regions' vertices (0: closest points in every stage).
  int inverse_stages = 2;
  bool repair_folds = true;  ///< the fold repair within the free vertices after the ICP
  FoldRepairOptions fold_repair;
  /// Then the on-sheet pass (on_sheet.h) on the free vertices alone, before the guard: the
  /// registration's own pass put the rest of the map on the target, which the guard compares.
  bool on_sheet_pass = true;
  OnSheetOptions on_sheet;
  /// A connected part of the free vertices with more than this share of the vertices is left.
  Scalar max_region_share = 0.25;
  /// The guard's distance slack: a part's summed vertex distance to the target may grow by
  /// this many mean target edges per vertex.
  Scalar distance_floor_edges = 0.01;
  bool parallel = true;  ///< TBB in the closest points
  /// The averaging form (0: the trust rule above): every unlocked vertex is pulled towards the
  /// point this fraction of the way from M'(v) to its inverse estimate (0.5: the midpoint of the
  /// two maps), projected onto the target, and the whole mesh is re-solved as one part (no
  /// regions, no trust rule, no size budget; the same solve, fold repair, on-sheet pass and
  /// guard). Nothing is done when no vertex disagrees by more than `tolerance`.
  Scalar average = 0;
};

/// What make_consistent() did.
struct ConsistencyResult {
  Index disagreeing = 0;      ///< vertices above the tolerance, before
  Index regions = 0;          ///< regions of at least min_vertices
  Index regions_trusted = 0;  ///< ... where the inverse estimate flips fewer faces
  Index parts = 0;            ///< connected parts re-solved
  Index parts_kept = 0;       ///< ... that the guard kept
  Index vertices_moved = 0;   ///< vertices of kept parts
  Scalar disagreement_before = 0, disagreement_after = 0;  ///< mean over all vertices
  Index flipped_before = 0, flipped_after = 0;  ///< flipped faces (flipped_faces(), untangle.h)
};

/// The two-sided consistency step on `positions` (M1', one row per vertex of `source`,
/// `topology` = edges(source), `model` the registration's ARAP model of source), given the
/// inverse estimate `inverse` of every vertex (inverse_estimate(), points on target):
/// 1. *Regions*: the edge-connected sets of vertices that disagree (disagreement() above
///    options.tolerance, locked ones excluded) of at least min_vertices vertices.
/// 2. *Which side is right* (no ground truth): a region is *trusted* to the inverse estimate when
///    the faces around it, placed at the inverse estimates, flip fewer faces against the target
///    (flipped_faces()) than they do in `positions`.
/// 3. *Re-solve*: each trusted region grown by `rings` rings is re-solved alone (the rest of the
///    mesh and the locked vertices held): ARAP with soft targets at the inverse estimates, then
///    a short ICP (its first inverse_stages stages still to the inverse estimates, then to the
///    closest points found with `correspondences`), the fold repair and the on-sheet pass.
/// 4. *Guard, per connected part*: kept only if its faces flip no more, flip and fold no more
///    together, its mean disagreement drops and its distance to the target does not grow beyond
///    the slack; else its vertices go back exactly.
/// A map that agrees with the inverse everywhere (no region) is left bit-identical.
/// `centroid_faces` (optional): the target faces nearest the face centroids of `positions` as
/// given (centroid_closest_faces(), lsmap/metrics/quality.h), so that its flipped faces are not
/// queried again; the result is the same. `reuse` (optional, the averaging form only; ignored
/// by the trust rule): see ConsistencyReuse.
/// @throws InputError if positions, locked or inverse do not have one entry per source vertex.
/// @throws NumericalError if a region's system cannot be factorized.
/// @throws UsageError if reuse->on_sheet holds a factorization of another free set.
ConsistencyResult make_consistent(const Mesh& source, const EdgeTopology& topology,
                                  const TargetSurface& target, const ArapModel& model,
                                  Points& positions, const std::vector<std::uint8_t>& locked,
                                  const std::vector<SurfacePoint>& inverse,
                                  const CorrespondenceOptions& correspondences,
                                  const ConsistencyOptions& options = {},
                                  const std::vector<Index>* centroid_faces = nullptr,
                                  const ConsistencyReuse* reuse = nullptr);

}  // namespace lsmap
