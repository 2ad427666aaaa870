#pragma once
/// @file reembed.h
/// Local re-embedding of what stays flipped (engineer A, issue 12's flips goal): a step after the
/// surface relaxation (relax.h) at the end of the pipeline's registration.
///
/// The relaxation moves a flipped region's vertices a few dozen Jacobi sweeps toward their
/// neighbours, each in its own tangent plane and back onto the target after every sweep: on a
/// region more than a few rings across that neither converges nor keeps a vertex on its sheet.
/// This step solves the same problem in closed form, once per region: the vertices of the
/// flipped (flipped_faces()) and folded (folds.h) faces plus some rings are freed (the landmark
/// corners and the source's boundary held), and each connected part is
/// 1. *flattened*: its rim (the fixed vertices next to it) is projected into the plane through
///    the rim's mean position, normal to the mean target normal at the rim's closest points; a
///    part whose rim's target normals spread more than max_rim_angle_degrees from that mean (its
///    target patch is no height field over the plane) is solved in space instead, with its rim
///    fixed where it is, and lifted along that membrane's normals (curved_membrane), or left as
///    it is;
/// 2. *embedded*: the free vertices solve the Tutte system with symmetrized mean-value weights of
///    the source (positive, so injective when the projected rim is convex; CHOLMOD), and the
///    embedding's orientation is checked face by face;
/// 3. *lifted*: each vertex goes from its plane point onto the target along the plane's normal
///    (search_along_normal(), the nearest point whose normal is within sheet_angle_degrees of the
///    plane's), else to the closest point if its normal agrees, else it stays in the plane;
/// 4. *guarded*: kept only if the flipped faces touching it do not grow, its flipped + folded
///    faces drop, and its vertices' mean distance to the target does not grow by more than a
///    tolerance; else its vertices go back exactly.
/// Measurements: docs/registration.md, "Flips: local re-embedding (engineer A)".

#include <cstdint>
#include <vector>

#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"

namespace lsmap {

/// Options of reembed_flipped_regions().
struct ReembedOptions {
  int rounds = 3;       ///< rounds of (find flipped/folded faces, re-embed their parts, guard)
  int rings = 0;        ///< first round: the bad faces' vertices plus this many rings
  int ring_growth = 1;  ///< each further round adds this many rings
  /// A part is flattened only if every rim vertex's target normal is within this many degrees
  /// of the rim's mean normal.
  Scalar max_rim_angle_degrees = 75;
  /// A part whose rim is too curved for a plane is solved in space instead (the Tutte system
  /// with its rim fixed where it is: a membrane across it), each vertex then lifted onto the
  /// target along the membrane's normal (the nearest point within sheet_angle_degrees, reach
  /// the rim's radius plus reach_edges); false: such a part is left as it is.
  bool curved_membrane = true;
  /// The lift accepts a target point whose normal is within this many degrees of the plane's.
  Scalar sheet_angle_degrees = 60;
  /// How far the lift searches along the plane's normal, in mean target edges, on top of twice
  /// the rim's largest distance from its plane.
  Scalar reach_edges = 5;
  /// The guard: a part's vertices' mean distance to the target may grow by at most this
  /// fraction plus distance_floor_edges mean target edges.
  Scalar distance_tolerance = 0;
  Scalar distance_floor_edges = 0.01;
  /// A connected part with more than this share of the vertices is left as it is.
  Scalar max_region_share = 0.25;
  bool parallel = true;  ///< TBB for the lifts of large parts (for_each_row())
};

/// What the re-embedding did.
struct ReembedResult {
  Index flipped_before = 0, flipped_after = 0;  ///< flipped_faces() counts
  Index folded_before = 0, folded_after = 0;    ///< folded faces (folds.h)
  Index parts = 0;                              ///< parts found, over all rounds
  Index parts_curved = 0;     ///< ... left as they were: the rim's normals spread too far
  Index parts_injective = 0;  ///< ... whose planar embedding has every face positive
  Index parts_kept = 0;       ///< ... that the guard kept
  Index vertices_moved = 0;   ///< vertices of kept parts, over all rounds
  int rounds = 0;
};

/// The re-embedding (see the file comment) of `positions` (one row per vertex of `source`;
/// `topology` = edges(source), `model` the registration's ARAP model of source: its W gives the
/// rings and the parts). `locked` (one entry per vertex, or empty): 1 = never moved.
/// `centroid_faces` (optional): the target faces nearest the face centroids of `positions` as
/// given (centroid_closest_faces(), lsmap/metrics/quality.h), so that its first flipped faces are
/// not queried again; after a round only the faces around its free vertices are tested again.
/// The result is the same either way.
/// @throws InputError if positions, locked or the model do not have one row per source vertex.
/// @throws NumericalError if a part's system cannot be factorized.
ReembedResult reembed_flipped_regions(const Mesh& source, const EdgeTopology& topology,
                                      const TargetSurface& target, const ArapModel& model,
                                      Points& positions, const std::vector<std::uint8_t>& locked,
                                      const ReembedOptions& options = {},
                                      const std::vector<Index>* centroid_faces = nullptr);

}  // namespace lsmap
