#pragma once
/// @file polish.h
/// Vertex-by-vertex polish of what stays flipped or folded (engineer F, issue 12's flips goal):
/// the last step of the pipeline's registration, after the local re-embedding (reembed.h).
///
/// The relaxation (relax.h) and the re-embedding move whole parts and keep a part only if all of
/// it gains; a part that gains here and loses there goes back whole, and the parts they keep may
/// trade flipped faces for folded ones (folds.h). This step works one vertex at a time: each
/// free vertex of a flipped (flipped_faces()) or folded face tries a few positions on the target
/// (the uniform average of its neighbours, and the point halfway to it, each put back onto the
/// target on the vertex's own sheet), and takes the best one only if, counted exactly on the
/// faces the move can change (its own faces for the flipped test, those and their edge
/// neighbours for the fold test), the flipped faces do not grow and the flipped + folded faces
/// drop. So a kept move never adds a flipped face, and every kept move lowers flipped + folded.
/// Gauss-Seidel sweeps over the bad faces' vertices until a sweep keeps no move.
/// Measurements: docs/registration.md, "Flips and folds: the vertex polish (engineer F)".

#include <cstdint>
#include <vector>

#include "lsmap/mesh/topology.h"
#include "lsmap/register/correspondences.h"

namespace lsmap {

/// Options of polish_flips_and_folds().
struct PolishOptions {
  int sweeps = 8;  ///< at most this many sweeps over the bad faces' vertices
  /// A position is put back onto the target at its closest point only if the target's normal
  /// there is within this many degrees of the vertex's sheet (the normal at its own closest
  /// point); else along the sheet's normal (search_along_normal()), else the position is skipped.
  Scalar sheet_angle_degrees = 60;
  /// How far the search along the sheet's normal reaches, in mean target edges.
  Scalar reach_edges = 2;
};

/// What the polish did.
struct PolishResult {
  Index flipped_before = 0, flipped_after = 0;  ///< flipped_faces() counts
  Index folded_before = 0, folded_after = 0;    ///< folded faces (folds.h)
  Index moves_tried = 0;                        ///< vertices tried, over all sweeps
  Index moves_kept = 0;                         ///< ... that moved
  int sweeps = 0;                               ///< sweeps run
};

/// The polish (see the file comment) of `positions` (one row per vertex of `source`;
/// `topology` = edges(source)). `locked` (one entry per vertex, or empty): 1 = never moved; the
/// source's boundary vertices are held too. `centroid_faces` (optional): the target faces
/// nearest the face centroids of `positions` as given (centroid_closest_faces()), so that the
/// first flipped test is not queried again; the result is the same either way.
/// @throws InputError if positions, locked or centroid_faces do not match the source.
PolishResult polish_flips_and_folds(const Mesh& source, const EdgeTopology& topology,
                                    const TargetSurface& target, Points& positions,
                                    const std::vector<std::uint8_t>& locked,
                                    const PolishOptions& options = {},
                                    const std::vector<Index>* centroid_faces = nullptr);

}  // namespace lsmap
