#pragma once
/// @file folds.h
/// Folds of a deformed copy of a mesh (M', the source's connectivity), and their repair.
///
/// **Fold** (the definition RegistrationStats counts): a *fold edge* is an edge with exactly two
/// faces whose normals in the deformed positions point more than 90 degrees apart (negative dot
/// product) while on the source they point less than 90 degrees apart, so the source's own sharp
/// creases never count. A *folded face* is a face with at least one fold edge. This is local
/// folding: a region mapped to the wrong side of a thin part, or twisted, keeps its own normals
/// consistent and is no fold here (it shows in flipped_share(), lsmap/metrics/quality.h).

#include <cstdint>
#include <vector>

#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"

namespace lsmap {

/// Where the folds of a deformed copy are.
struct FoldReport {
  std::vector<Index> fold_edges;    ///< edge ids (of the EdgeTopology given), ascending
  std::vector<Index> folded_faces;  ///< faces with a fold edge, ascending
};

/// Whether the edge shared by faces f and g is a fold: their normals more than 90 degrees apart
/// at `positions`, less on `rest` (both one row per vertex of `faces`). find_folds()' test, edge
/// by edge, for passes that retest the faces around one moved vertex. No bounds check.
bool is_fold(const Triangles& faces, const Points& rest, const Points& positions, Index f, Index g);

/// The folds of `positions` (one row per vertex of `source`), as defined in this header.
/// `topology` must be edges(source). O(F).
/// @throws InputError if positions does not have one row per vertex.
FoldReport find_folds(const Mesh& source, const EdgeTopology& topology, const Points& positions);

/// find_folds()' folded faces as one flag per face (1: the face has a fold edge), for guards
/// that compare counts face by face (the region untangle, the consistency step).
std::vector<std::uint8_t> folded_face_flags(const Mesh& source, const EdgeTopology& topology,
                                            const Points& positions);

/// Budget and shape of the fold repair.
struct FoldRepairOptions {
  int max_rounds = 6;              ///< rounds of (find folds, re-solve their regions); the budget
  int rings = 2;                   ///< first round: folded faces' vertices plus this many rings
  int ring_growth = 2;             ///< each further round adds this many rings
  int iterations = 10;             ///< ARAP local/global iterations per round
  Scalar max_region_share = 0.25;  ///< stop when a region would hold more of the vertices
  bool parallel = true;            ///< TBB for the rotations of large regions
};

/// What the repair did.
struct FoldRepairResult {
  Index folds_before = 0;    ///< folded faces before
  Index folds_after = 0;     ///< folded faces after
  int rounds = 0;            ///< rounds run
  Index vertices_moved = 0;  ///< distinct vertices re-solved, over all rounds
};

/// Untangles the folds of `positions` by local re-solves: each round takes the vertices of the
/// folded faces grown by some rings, keeps every other vertex (and every `locked` one: the hard
/// constraints) in place, and minimises the ARAP energy of `model` over the region alone (no
/// data term: the closest points are what folded it). The first round starts from the current
/// positions; later ones from the rest shape of each region rigidly fitted (fit_similarity,
/// without scale) to the vertices around it, which is fold-free by construction. Stops when no
/// fold is left, after max_rounds, or when a region would exceed max_region_share. A round that
/// leaves more folded faces than it started with is undone (the next one tries a larger
/// region), so the repair never adds folds.
/// One small CHOLMOD factorization per round (CholeskySolver).
/// @param locked  one entry per vertex (or empty): 1 = never moved.
/// @throws InputError for row counts that do not match the source.
/// @throws NumericalError if a region's system cannot be factorized.
FoldRepairResult repair_folds(const Mesh& source, const EdgeTopology& topology,
                              const ArapModel& model, Points& positions,
                              const std::vector<std::uint8_t>& locked,
                              const FoldRepairOptions& options = {});

/// Grows a vertex set ring by ring through the edges (the nonzeros of W): returns `front`
/// followed by every vertex within `rings` steps of it, each once, in breadth-first order, and
/// marks the new ones with 1 in `in` (the front's vertices must be marked already). The fold
/// repair's and the region untangle's regions. No bounds check.
std::vector<Index> grow_by_rings(const SparseMatrix& W, std::vector<Index> front, int rings,
                                 std::vector<std::uint8_t>& in);

/// The connected parts, through the nonzeros of W, of the vertices marked in `in` that are not
/// locked (`locked` empty: none is), each found from the first of `seeds` it holds and listed
/// in breadth-first order; a part with more than `max_size` vertices is left out. The region
/// untangle's and the consistency step's parts. No bounds check.
std::vector<std::vector<Index>> connected_parts(const SparseMatrix& W,
                                                const std::vector<Index>& seeds,
                                                const std::vector<std::uint8_t>& in,
                                                const std::vector<std::uint8_t>& locked,
                                                Scalar max_size);

/// Restarts one connected part of a re-solved region from its rest shape: the vertices
/// free[members[k]] are set to model.rest moved by the rigid motion (fit_similarity without
/// scale) that best takes the rest positions of `fit_to` onto their current positions. Returns
/// false, leaving `positions` as they are, when `fit_to` has fewer than 3 or only collinear
/// vertices. The fold repair's later rounds and the region untangle (untangle.h) use it.
bool restart_part_from_rest(const ArapModel& model, const std::vector<Index>& fit_to,
                            const std::vector<Index>& free, const std::vector<Index>& members,
                            Points& positions);

}  // namespace lsmap
