#pragma once
/// @file batch_selection.h
/// One round of batched symmetric sorting: which of the round's proposals,
/// sorted closest first, are added together before the next re-solve. With a
/// batch of 1 this is the thesis' choice (the closest proposal whose partner
/// is free); larger batches keep only proposals that one-at-a-time sorting
/// would plausibly take in the same state (see BatchRules).

#include <utility>
#include <vector>

#include "lsmap/core/side.h"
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
  Side side;         ///< Side::m1: candidate on M1, partner on M2; Side::m2: the reverse
  Index vertex;      ///< the candidate
  Index partner;     ///< nearest vertex on the other mesh (< 0: none)

  Index v1() const { return side == Side::m1 ? vertex : partner; }
  Index v2() const { return side == Side::m1 ? partner : vertex; }
};

/// Sorting order: closeness, then side, then vertex (ties go the same way
/// whatever the round-off).
bool closer(const Proposal& a, const Proposal& b);

/// The rules of a round. With `batch` = 1 only the first applies.
struct BatchRules {
  Index batch = 1;  ///< at most this many pairs
  /// Squared minimum gaps on M1 (min_gap_sq[Side::m1]) and on M2 (0: none)
  /// between a pair and every closer proposal of the round, taken or deferred:
  /// one-at-a-time sorting would add the closer one first and re-solve, which
  /// moves this one.
  Sides<Scalar> min_gap_sq{{0, 0}};
  /// A pair waits if its closeness exceeds `distance_ratio` x max(closeness
  /// of the round's first pair, floor of its side) (0: no such limit);
  /// floor[Side::m1] for proposals of M1's candidates (measured on M2), and
  /// floor[Side::m2] for those of M2's.
  Scalar distance_ratio = 0;
  Sides<Scalar> floor{{0, 0}};
};

/// What a round takes and consumes.
struct BatchSelection {
  std::vector<VertexPair> chosen;  ///< pairs to add, in proposal order
  /// (side, candidate) of proposals done with: chosen ones and dropped ones
  /// (partner already constrained). Every other proposal waits for the next round.
  std::vector<std::pair<Side, Index>> consumed;
  Index dropped = 0;  ///< proposals dropped this round
};

/// What select_batch() reads of one side: its mesh's vertex positions (for
/// the gaps) and, per vertex, whether it is already constrained.
struct BatchSide {
  const Points* positions = nullptr;
  const std::vector<char>* constrained = nullptr;
};

/// Selects a round's batch from `sorted` (sorted by closer()). A proposal
/// whose partner is constrained is dropped; one whose vertex or partner is
/// claimed by a chosen pair, that lies within a gap of a closer proposal, or
/// that is too far by the ratio, waits. Both sides' pointers must be set.
BatchSelection select_batch(const std::vector<Proposal>& sorted, const Sides<BatchSide>& sides,
                            const BatchRules& rules);

}  // namespace lsmap
