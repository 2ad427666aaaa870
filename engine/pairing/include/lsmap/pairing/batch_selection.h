#pragma once
/// @file batch_selection.h
/// One round of batched symmetric sorting: which of the round's proposals,
/// sorted closest first, are added together before the next re-solve. With a
/// batch of 1 this is the thesis' choice (the closest proposal whose partner
/// is free); larger batches keep only proposals that one-at-a-time sorting
/// would plausibly take in the same state (see BatchRules).

#include <utility>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap {

/// A vertex pair (vertex of M1, vertex of M2) added as a correspondence.
struct VertexPair {
  Index v1;
  Index v2;
};

/// A candidate of one side with its nearest vertex on the other mesh.
struct Proposal {
  Scalar closeness;  ///< distance over the partner mesh's bounding-box diagonal
  int side;          ///< 1: candidate on M1, partner on M2; 2: the reverse
  Index vertex;      ///< the candidate
  Index partner;     ///< nearest vertex on the other mesh (< 0: none)

  Index v1() const { return side == 1 ? vertex : partner; }
  Index v2() const { return side == 1 ? partner : vertex; }
};

/// Sorting order: closeness, then side, then vertex (ties go the same way
/// whatever the round-off).
bool closer(const Proposal& a, const Proposal& b);

/// The rules of a round. With `batch` = 1 only the first applies.
struct BatchRules {
  Index batch = 1;  ///< at most this many pairs
  /// Squared minimum gaps on M1 and on M2 (0: none) between a pair and every
  /// closer proposal of the round, taken or deferred: one-at-a-time sorting
  /// would add the closer one first and re-solve, which moves this one.
  Scalar min_gap1_sq = 0, min_gap2_sq = 0;
  /// A pair waits if its closeness exceeds `distance_ratio` x max(closeness
  /// of the round's first pair, floor of its side) (0: no such limit);
  /// floor1 for side-1 proposals (measured on M2), floor2 for side 2.
  Scalar distance_ratio = 0;
  Scalar floor1 = 0, floor2 = 0;
};

/// What a round takes and consumes.
struct BatchSelection {
  std::vector<VertexPair> chosen;  ///< pairs to add, in proposal order
  /// (side, candidate) of proposals done with: chosen ones and dropped ones
  /// (partner already constrained). Every other proposal waits for the next round.
  std::vector<std::pair<int, Index>> consumed;
  Index dropped = 0;  ///< proposals dropped this round
};

/// Selects a round's batch from `sorted` (sorted by closer()). `V1`, `V2`:
/// vertex positions of M1 and M2 (for the gaps); `constrained1/2`: per vertex,
/// already constrained. A proposal whose partner is constrained is dropped; one
/// whose vertex or partner is claimed by a chosen pair, that lies within a gap
/// of a closer proposal, or that is too far by the ratio, waits.
BatchSelection select_batch(const std::vector<Proposal>& sorted, const Points& V1, const Points& V2,
                            const std::vector<char>& constrained1,
                            const std::vector<char>& constrained2, const BatchRules& rules);

}  // namespace lsmap
