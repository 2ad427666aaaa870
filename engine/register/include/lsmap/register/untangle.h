#pragma once
/// @file untangle.h
/// Region-level untangle of a registered M' (engineer F, issue 12's flips goal): what the fold
/// repair (folds.h) cannot see. A whole region of M' turned over against the target (a leg or a
/// paw mapped inside out) keeps its own normals consistent, so it has no fold edge inside it;
/// flipped_share() (lsmap/metrics/quality.h) counts its faces because their normals point
/// against the target's face at the closest point of their centroids.
///
/// The untangle finds the edge-connected regions of such *flipped faces* (flipped_share()'s test:
/// the face's normal against the normal of the target's face nearest its centroid), grows each by
/// some rings, restarts it from its rest shape rigidly fitted (fit_similarity without scale) to
/// the ring of held vertices around it, bends it onto that ring by pure ARAP iterations, and then
/// runs a short non-rigid ICP on the region alone (ARAP + the closest-point data term of
/// correspondences.h; the rest of the mesh and the `locked` vertices held). A region's result is
/// kept only if it leaves fewer flipped faces, no more folded faces (folds.h) and no larger mean
/// distance to the target than before (each region judged on its own; the others are
/// independent in the solve, being separated by held vertices); else its vertices go back.
/// Options: the ICP's pairs searched along the normal instead, and a second try of each rejected
/// (or every) region with the other pairing (UntangleOptions::retry_rejected, best_of_both).
/// Measurements: docs/registration.md, "Flips: region untangle (engineer F)" and "... a second
/// pairing (engineer G)".

#include <cstdint>
#include <vector>

#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/on_sheet.h"

namespace lsmap {

/// Options of untangle_flipped_regions().
struct UntangleOptions {
  int rounds = 3;       ///< rounds of (find regions, re-solve them, guard)
  int rings = 3;        ///< first round: the region's vertices plus this many rings
  int ring_growth = 3;  ///< each further round adds this many rings
  /// Regions of fewer flipped faces are left alone (single faces across a thin rim are the
  /// on-sheet pass's, on_sheet.h).
  Index min_faces = 3;
  int warmup_iterations = 5;  ///< pure ARAP iterations after the rigid restart (rim held)
  /// ICP iterations on the regions, in `stages` stages with the data weight going geometrically
  /// from data_weight_start to data_weight_end (register_surface's lambda: area shares of the
  /// whole mesh); one small factorization per stage.
  int iterations = 12;
  int stages = 3;
  Scalar data_weight_start = 10;
  Scalar data_weight_end = 3000;
  /// The guard's fold test: false, a region may not gain folded faces; true, its flipped and
  /// folded faces together must drop (a region may trade a few folded faces for more flipped
  /// ones undone).
  bool folds_with_flips = true;
  /// A region's mean vertex distance to the target may grow by at most this fraction, plus
  /// distance_floor_edges mean target edges.
  Scalar distance_tolerance = 0;
  Scalar distance_floor_edges = 0.01;
  /// After the ICP, the on-sheet pass (on_sheet.h) on the regions' vertices alone, before the
  /// guard: the untangle runs after the registration's own pass, whose result it is judged
  /// against.
  bool on_sheet_pass = true;
  OnSheetOptions on_sheet;
  /// After the ICP, before that pass: the fold repair (folds.h) within the regions' vertices.
  bool repair_folds = true;
  FoldRepairOptions fold_repair;
  /// A connected part of the grown regions with more than this share of the vertices is left
  /// as it is.
  Scalar max_region_share = 0.25;
  /// The ICP's pairs: false, the closest points with the registration's tests
  /// (find_correspondences); true, only the nearest point along each free vertex's normal that
  /// passes the normal test (search_along_normal, normal_pairs_reach_edges mean target edges
  /// either way), a vertex without one paired with itself.
  bool pairs_along_normal = false;
  /// Retry: the parts the guard rejects are solved once more in the same round, from the same
  /// restart, with the other pairing (along the normal, or closest points when
  /// pairs_along_normal), and judged by the same guard.
  bool retry_rejected = false;
  /// With retry_rejected: the parts kept at the first try are tried with the other pairing too,
  /// and each part keeps the result with fewer flipped + folded faces of the two that pass.
  bool best_of_both = false;
  /// How far the pairs along the normal are searched, in mean target edges, either way.
  Scalar normal_pairs_reach_edges = 20;
  bool parallel = true;  ///< TBB in the closest points
};

/// What the untangle did.
struct UntangleResult {
  Index flipped_before = 0;  ///< flipped faces (flipped_share()'s test) before
  Index flipped_after = 0;   ///< ... and after
  Index regions = 0;         ///< regions re-solved, over all rounds
  Index regions_kept = 0;    ///< ... whose result the guard kept (first try or retry)
  /// Regions tried again with the other pairing (UntangleOptions::retry_rejected), and of them
  /// those whose second result was kept (over a rejected or, best_of_both, a worse first one).
  Index retries = 0, retries_kept = 0;
  Index vertices_moved = 0;  ///< distinct vertices of kept regions
  int rounds = 0;            ///< rounds run
};

/// The faces of `positions` (source's connectivity) flipped against the target: face f is
/// flipped when its normal points against (negative dot product) the normal of the target's
/// face nearest its centroid, the target's normals reversed when the two meshes are wound in
/// opposite directions (signed volumes of opposite sign), exactly as flipped_share(). One flag
/// per face.
std::vector<std::uint8_t> flipped_faces(const Triangles& faces, const Points& positions,
                                        const TargetSurface& target);

/// flipped_faces() from the target faces nearest the centroids, already found (one per face, -1
/// for none: centroid_closest_faces() of lsmap/metrics/quality.h through target.index): the same
/// flags, without the queries.
/// @throws InputError if centroid_faces does not have one entry per face.
std::vector<std::uint8_t> flipped_faces(const Triangles& faces, const Points& positions,
                                        const TargetSurface& target,
                                        const std::vector<Index>& centroid_faces);

/// flipped_faces()' test (with the orientation of `positions` as they are) on the listed faces
/// only, into their entries of `flags` (one per face); the other entries are left as they are.
void retest_flipped_faces(const Triangles& faces, const Points& positions,
                          const TargetSurface& target, const std::vector<Index>& listed,
                          std::vector<std::uint8_t>& flags);

/// retest_flipped_faces() on the faces around `vertices` (each once; `faces_of` =
/// vertex_faces() of the source): after a step that moved only those vertices, the only faces
/// whose flags can have changed, so `flags` is then the full test's answer.
void retest_flipped_faces_around(const Triangles& faces, const Points& positions,
                                 const TargetSurface& target, const Adjacency& faces_of,
                                 const std::vector<Index>& vertices,
                                 std::vector<std::uint8_t>& flags);

/// The measure of the positions that a caller holds (the pipeline's keep rule): each vertex's
/// closest point on the target (target.index->closest_points()) and the target face nearest each
/// face centroid (centroid_closest_faces() through target.index). Given to
/// untangle_flipped_regions(), it is read instead of querying the first flipped faces and the
/// distances before a round, and the guard's queries of each part it keeps are written into it,
/// so that on return it is the measure of the positions the untangle leaves, entry for entry the
/// values that querying them anew would give (each query depends on its point alone).
struct UntangleMeasure {
  std::vector<SurfacePoint> hits;     ///< one per vertex
  std::vector<Index> centroid_faces;  ///< one per face, -1 for none
};

/// The region untangle (see the file comment) on `positions` (one row per vertex of `source`,
/// `topology` = edges(source), `model` the registration's ARAP model of source). `locked`
/// (one entry per vertex, or empty): 1 = never moved. Pairs with `correspondences` (the
/// registration's), the normals of the current positions. `centroid_faces` (optional): the
/// target faces nearest the face centroids of `positions` as given (centroid_closest_faces()),
/// so that the flipped faces are not queried again; the result is the same. `measure`
/// (optional, in place of centroid_faces): the measure of `positions` as given, read and kept up
/// to date (UntangleMeasure); the result is the same.
/// @throws InputError if positions, locked or the model do not have one row per source vertex,
/// or a measure does not have one entry per vertex and per face.
/// @throws NumericalError if a region's system cannot be factorized.
UntangleResult untangle_flipped_regions(const Mesh& source, const EdgeTopology& topology,
                                        const TargetSurface& target, const ArapModel& model,
                                        Points& positions, const std::vector<std::uint8_t>& locked,
                                        const CorrespondenceOptions& correspondences,
                                        const UntangleOptions& options = {},
                                        const std::vector<Index>* centroid_faces = nullptr,
                                        UntangleMeasure* measure = nullptr);

}  // namespace lsmap
