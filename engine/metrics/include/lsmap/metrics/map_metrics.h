#pragma once
/// @file map_metrics.h
/// Map-level metrics (DESIGN §4): the dense map M1 → M2, how much of M2 it
/// covers, how much it distorts area, and how consistent it is with the
/// reverse map M2 → M1. The definitions are in docs/map-metrics.md; each
/// function below states its own.

#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// The dense map: for every row of `mapped` (M1' positions), its closest point
/// on the indexed surface (M2) as a MeshPoint on a face (face + barycentric
/// weights in the face's corner order), in the order of the rows. Queries run
/// in parallel (TBB) through lsmap::spatial.
/// @throws InputError if the indexed mesh has no faces (no closest point exists).
std::vector<MeshPoint> dense_map(const Points& mapped, const SurfaceIndex& target_index);

/// dense_map() from the index's answers already in hand: `closest` is
/// SurfaceIndex::closest_points() of the rows on `target` (the overload above calls this one).
/// @throws InputError if a row has no closest point (every face of `target` degenerate).
std::vector<MeshPoint> dense_map(const std::vector<SurfacePoint>& closest, const Mesh& target);

/// Share of target's area hit by the image of `mapped` (M1' with M1's faces) on target.
///
/// Definition: every face f of `mapped` is sampled at the centroids of a
/// regular n_f x n_f barycentric subdivision (n_f² points spread evenly over
/// its area), each sample is projected to its closest point on `target`, and
/// every target face that receives a sample counts as hit. coverage = area of
/// the hit target faces / target.area(). The density follows the target's
/// resolution where f lands: n_f = ceil(sqrt(density · area(f) / a)), a being
/// the area of the target face closest to f's centroid (at least 1/1000 of
/// the mean target face area), capped at 32, so about `density` samples fall
/// on each target face that f covers. An identity map (same mesh) gives
/// exactly 1; a map whose image is half of the target gives 0.5. The estimate
/// grows slowly with the density (a face grazed by no sample is missed): on
/// the E3 map (173k → 175k vertices) 0.924 at density 2, 0.927 at 4, 0.928 at 16.
///
/// Cost: one closest-point query per face of `mapped` and about `density` per
/// target face covered (the samples' queries bounded by the centroid's
/// distance plus the face's radius), in parallel (TBB); at E3 about five times
/// the cost of dense_map().
/// @param target_index  lsmap::spatial index over `target` (closest points).
/// @param density       samples per covered target face (> 0).
/// @throws InputError if `target` has no faces or zero area, or if
///         `target_index` does not index a mesh of target's size.
/// @throws UsageError if density is not positive and finite.
Scalar coverage(const Mesh& mapped, const Mesh& target, const SurfaceIndex& target_index,
                Scalar density = 2);

/// Quantiles of area_distortion().
struct AreaDistortion {
  Scalar p1 = 0, p50 = 0, p99 = 0;
};

/// Per-face area(mapped) / area(source), normalised by total(mapped)/total(source)
/// (i.e. after a similarity), quantiles weighted as documented here.
///
/// Face f's ratio is r_f = (A'_f / A_f) / (A' / A), with A_f, A'_f its area in
/// `source` and with positions `mapped`, and A, A' the totals; a similarity
/// (rotation, translation, uniform scale) gives r_f = 1 everywhere. Each face is
/// weighted by its source area A_f (faces of zero source area carry no weight),
/// so q_p is the ratio below which the fraction p of M1's area lies: the
/// smallest r_f with Σ_{r_g ≤ r_f} A_g ≥ p · A. A fold does not change areas;
/// flipped_share() measures folds.
/// @param mapped  one row per vertex of `source` (e.g. M1' positions).
/// @throws InputError if `mapped` has not one row per vertex of `source`, a
///         coordinate is not finite, or either total area is zero.
AreaDistortion area_distortion(const Mesh& source, const Points& mapped);

/// mean over M1's vertices of |phi21(phi12(v)) - v| / sqrt(area(M1)), phi12 = map12 (one MeshPoint
/// on M2 per M1 vertex), phi21 evaluated through M2' (m2_as_m1 positions interpolated on the face).
///
/// phi21(p) for a point p = Σ w_c · corner_c on a face of M2 is Σ w_c ·
/// m2_as_m1.row(corner_c): M2' (M2's connectivity placed on M1) interpolated
/// at p, a point near M1's surface. v is M1's own position. Unreferenced M1
/// vertices (no face) are left out of the mean; 0 if none is left.
/// @param map12     one point on M2 per vertex of m1 (dense_map() of M1').
/// @param m2_as_m1  one row per vertex of m2 (M2' positions).
/// @throws InputError if the sizes do not match, a MeshPoint's face or vertex
///         is out of range on m2, or m1 has zero area.
Scalar round_trip_error(const Mesh& m1, const Mesh& m2, const std::vector<MeshPoint>& map12,
                        const Points& m2_as_m1);

}  // namespace lsmap
