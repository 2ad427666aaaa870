#pragma once
/// @file on_sheet.h
/// The on-sheet pass of register_surface(): after the continuation and the fold repair, each
/// free vertex that has an accepted pair on its own sheet of the target (the data term's pairs,
/// correspondences.h: the closest point that passes the normal test, or the point the search
/// along the normal finds) is put on it. The ARAP term leaves vertices a little off the surface
/// (about 0.005 of sqrt(area) on the GT pairs), and on a thin part (ears, head, paws) that is
/// enough for a face to lie nearer the opposite sheet than its own: such a face is counted as
/// flipped by flipped_share() and is misplaced (docs/registration.md, "Flips: where they are").
///
/// Two moves, each guarded: first a short stiff ARAP stage (the data term at a high weight, the
/// locked vertices fixed), so the vertices go towards their sheets as a shape; then a direct
/// projection onto the pairs. After each, a moved vertex goes (half-way, a few times, then all
/// the way) back to where it was when one of its faces would turn over against its pre-pass
/// normal (or collapse) or one of its edges would become a fold edge (folds.h) that was not one
/// before. So the pass never inverts a face and never adds a fold; the landmarks (the `locked`
/// vertices) are never moved. Measurements: docs/registration.md, "Flips: the on-sheet pass".

#include <cstdint>
#include <memory>
#include <vector>

#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"

namespace lsmap {

/// Options of the on-sheet pass.
struct OnSheetOptions {
  /// Rounds of (pairs at the current positions, projection, undo): a vertex undone in one round
  /// may fit in the next, once its neighbours are on the sheet.
  int rounds = 2;
  /// Before the projection, this many ARAP iterations with the data term at `data_weight`
  /// (register_surface's lambda; its last stage has 3000) and the locked vertices fixed: the
  /// vertices go towards their sheets together, as a shape, so fewer projections need undoing
  /// (the result is guarded like a projection). 0, or no model given: none.
  int solve_iterations = 3;
  Scalar data_weight = 1e4;  ///< lambda of the stiff stage (docs/registration.md: 1e4 chosen)
  /// A vertex moves only if its pair is at most this many mean target edges away (0: any
  /// accepted pair; the data term's distance test bounds it anyway).
  Scalar max_move_edges = 0;
  /// A moved vertex of a bad face first goes back half of its way this many times (a quarter,
  /// ... of the move is kept) before it is undone; 0: undone at once.
  int backtrack_steps = 4;
  /// A face counts as turned over (and its moved vertices are taken back) when its normal
  /// turns by this many degrees or more against its pre-pass normal (at most 90).
  Scalar max_turn_degrees = 90;
  /// A face counts as collapsed (and its moved vertices are undone) when its area falls below
  /// this share of its pre-pass area.
  Scalar min_area_ratio = 0.01;
};

/// What the pass did.
struct OnSheetResult {
  Index candidates = 0;  ///< free vertices with an accepted pair (first round)
  Index moved = 0;       ///< vertices that moved (over all rounds, each counted once)
  Index undone = 0;      ///< moves taken back entirely (stiff stage and rounds)
  Scalar mean_move = 0;  ///< mean distance of the moved vertices from their pre-pass positions
  Scalar max_move = 0;   ///< largest such distance
  int rounds = 0;        ///< rounds run (a round that moves nothing ends the pass)
};

class CholeskySolver;
class SharedAnalysis;

/// The factorization of the pass's stiff stage (the free vertices' ARAP matrix plus the data
/// term at `data_weight`), which depends on the source, the model, the locked vertices and
/// options.data_weight but not on the positions: passes over several starts of one
/// registration (RegistrationSystem) share it. Empty until the first pass given it; only for
/// passes with the same source, model, locks and options (a different count of free vertices
/// throws UsageError, anything else is the caller's to keep the same).
struct OnSheetCache {
  OnSheetCache();
  ~OnSheetCache();
  OnSheetCache(OnSheetCache&&) noexcept;
  OnSheetCache& operator=(OnSheetCache&&) noexcept;
  std::unique_ptr<CholeskySolver> solver;
  int factorizations = 0;  ///< stiff-stage factorizations made into this cache
};

/// The on-sheet pass (see the file comment) on `positions` (one row per vertex of `source`,
/// `topology` = edges(source)). Pairs are found with `correspondences` (exact queries, the
/// normals of the current positions); `locked` (one entry per vertex, or empty) marks the
/// vertices that never move. Source boundary vertices may land on the target's rim. `model`
/// (optional: the registration's ARAP model of source) is needed for solve_iterations.
/// `cache` (optional): the stiff stage's factorization, reused when it holds one, else filled
/// (OnSheetCache); the result is the same bit for bit either way. `analysis` (optional): the
/// stiff stage's matrix is analyzed through it (CholeskySolver::compute(A, shared)), so a caller
/// that factorizes other matrices of the same free vertices (the region untangle's solves) orders
/// that pattern once; the same factor, and the same result, as without it.
/// @throws InputError if positions or locked do not have one row per source vertex.
OnSheetResult move_onto_own_sheet(const Mesh& source, const EdgeTopology& topology,
                                  const TargetSurface& target, Points& positions,
                                  const ArapModel* model, const std::vector<std::uint8_t>& locked,
                                  const CorrespondenceOptions& correspondences,
                                  const OnSheetOptions& options = {}, bool parallel = true,
                                  OnSheetCache* cache = nullptr,
                                  SharedAnalysis* analysis = nullptr);

}  // namespace lsmap
