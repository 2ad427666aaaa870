#pragma once
/// @file symmetric_sorting.h
/// Symmetric constraint sorting (thesis §5.3.2). Given new candidate vertices
/// NC1 on M1 and NC2 on M2, each candidate v of NC1 is paired with the vertex
/// of M2 nearest to v's position in M1' (and each u of NC2 with the vertex of
/// M1 nearest to u's position in M2'); the globally closest pair is added to
/// both least-squares systems, M1' and M2' are re-solved, the remaining pairs
/// are recomputed, and so on until both candidate sets are empty.
///
/// Units: a pair's closeness is its distance divided by the bounding-box
/// diagonal of the mesh it is measured on (M2 for candidates of M1, M1 for
/// candidates of M2), so the order does not depend on the meshes' units, even
/// when M1 and M2 are given at different scales. It is rounded to 1e-7
/// diagonals: pairs equally close in exact arithmetic (symmetric meshes) tie
/// exactly and go by side, then vertex, not by the solve's round-off.
///
/// `batch` pairs are taken per round (the `batch` closest, non-conflicting):
/// batch = 1 is the thesis exactly (one pair, then a re-solve); larger batches
/// add their pairs as one low-rank update of each factor and re-solve once.
///
/// With batches, pairs of one batch are kept `separation` constraint spacings
/// apart on each mesh and within `distance_ratio` of the round's closest pair (see
/// SortingOptions).
///
/// A candidate whose partner vertex is already constrained on the other mesh
/// (or claimed by a closer pair of the same batch) is re-paired in the next
/// round; a candidate that is itself constrained by then (as the partner of an
/// earlier pair) is dropped. So a vertex is never constrained twice.

#include <array>
#include <vector>

#include "lsmap/core/progress.h"
#include "lsmap/pairing/batch_selection.h"
#include "lsmap/pairing/mapping_side.h"
#include "lsmap/pairing/pair_guard.h"

namespace lsmap {

/// Options of the sorting loop.
struct SortingOptions {
  Index batch = 1;       ///< pairs per round; 1 = the thesis
  int refine_steps = 0;  ///< iterative refinement steps of every re-solve
  bool parallel = true;  ///< update and re-solve the two meshes in parallel
  /// Batches only: a pair closer than `separation` x h to a closer proposal
  /// of the round (taken or deferred) waits for the next round, on M1 and on
  /// M2, h = sqrt(area / constraints) being that mesh's current constraint
  /// spacing. Far-apart pairs barely influence each other, so a batch of them
  /// behaves like the same pairs added one at a time. 0 disables the rule.
  Scalar separation = 1.0;
  /// Batches only: a pair joins the batch only if its closeness is at most
  /// `distance_ratio` x max(closeness of the round's first pair, f), f being
  /// half the mean edge length of the mesh the pair is measured on (over its
  /// diagonal: where a well-mapped point lies from its nearest vertex). A
  /// pair much farther than the round's best is a point of M' still off the
  /// other surface: one-at-a-time sorting would re-solve first, which usually
  /// brings it closer and changes its partner, so it waits. 0 disables it.
  Scalar distance_ratio = 0;
  /// Enrichment guard (null: accept all): a pair about to be taken that the
  /// guard rejects (its landmark distances disagree, see pair_guard.h) is not
  /// added; its candidate is dropped (counted in SortingStats::rejected). The
  /// guard must be built over the same two meshes as side1 and side2.
  const PairGuard* guard = nullptr;
  ProgressCallback progress;
};

/// Statistics of one sorting run.
struct SortingStats {
  Index added = 0;           ///< pairs added to both systems
  Index dropped = 0;         ///< candidates dropped (already constrained)
  Index rejected = 0;        ///< candidates dropped by SortingOptions::guard
  Index rounds = 0;          ///< update + re-solve rounds
  double solve_seconds = 0;  ///< time in updates and re-solves
  double query_seconds = 0;  ///< time in nearest-vertex queries and selection
  /// Per side (Side order): elapsed seconds of that side's own updates and
  /// re-solves, summed over the rounds (each round's wall is their max in fast mode).
  std::array<double, 2> side_solve_seconds{0, 0};
};

/// Sorts `candidates` (per side: vertices of that side's mesh) into both
/// sides' systems. Each added pair becomes a constraint of both systems (its
/// target row appended to each side's `targets`, its vertices marked in
/// `constrained`) and is appended to `pairs`; each side's `mapped` is re-solved
/// after every round. Uses each side's `mesh`, `system`, `vertices` (nearest-
/// vertex index), `targets`, `mapped` and `constrained`, which must be set
/// (see MappingSide's invariant).
/// @throws NumericalError from the factor updates or solves (CholeskySolver).
SortingStats symmetric_sorting(MappingSides& sides, const Sides<std::vector<Index>>& candidates,
                               std::vector<VertexPair>& pairs, const SortingOptions& options = {});

}  // namespace lsmap
