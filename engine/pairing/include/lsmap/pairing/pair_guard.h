#pragma once
/// @file pair_guard.h
/// The enrichment guard (issue 12 item 4): a proposed enrichment pair (v1 on
/// M1, v2 on M2) is rejected when it contradicts the landmarks, i.e. when the
/// geodesic distances from v1 to the landmarks on M1 and from v2 to the same
/// landmarks on M2 disagree. On a near-isometric pair those distances agree
/// for the right partner; a vertex of the left front leg paired with one of
/// the right hind leg is far from the left front leg's landmarks on one mesh
/// and near them on the other.
///
/// The rule: let d1_i(v1) and d2_i(v2) be the edge-graph distances (see
/// lsmap/mesh/geodesic.h) from v1 to landmark i on M1 and from v2 to its
/// partner on M2, each divided by sqrt(area) of its own mesh. The compared
/// landmarks S are the `nearest` landmarks closest to v1 on M1 together with
/// the `nearest` closest to v2 on M2 (the near ones locate a point best: their
/// distances are short, so the metric's distortion is small, and a point in
/// the wrong region is far from at least one of them). Then
///     discrepancy(v1, v2) = max over i in S of ( |d1_i − d2_i| − relative · min(d1_i, d2_i) )
/// (in units of sqrt(area); negative when every disagreement is within the
/// relative allowance), and the pair is accepted iff discrepancy ≤ tolerance,
/// i.e. |d1_i − d2_i| ≤ tolerance + relative · min(d1_i, d2_i) for every i in
/// S: an absolute allowance plus one that grows with the distance (the metric
/// distortion of a near-isometry, and the edge graph's overestimate, grow with
/// it). A landmark reachable on one mesh and not on the other (another
/// connected component) is a contradiction
/// (infinite discrepancy); unreachable on both, it agrees.

#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// Options of PairGuard.
struct PairGuardOptions {
  /// Absolute allowance on |d1_i − d2_i|, in units of sqrt(area) of each mesh (> 0).
  /// 0.1 accepts 99.5 % of the ground-truth pairs of TOSCA cat0/cat1, the
  /// Sumner horse poses and SHREC'19 37/39, 99 % of SHREC'19 18/37 (FARM ground
  /// truth, different connectivity), with 30 landmarks (docs/map-metrics.md).
  Scalar tolerance = 0.1;
  /// Allowance per unit of distance: |d1_i − d2_i| may also grow by this
  /// fraction of min(d1_i, d2_i) (>= 0).
  Scalar relative = 0.3;
  /// Landmarks compared: this many nearest to v1 on M1 and to v2 on M2 (>= 1;
  /// capped at the number of landmarks).
  Index nearest = 2;
  /// Run the per-landmark Dijkstras in parallel (TBB).
  bool parallel = true;
};

/// Rejects proposed enrichment pairs (v1 on M1, v2 on M2) that contradict the landmarks:
/// their geodesic distances to the landmarks disagree between M1 and M2 beyond a tolerance.
///
/// Construction runs one full edge-graph Dijkstra per landmark on each mesh
/// (from the landmark's nearest vertex: a landmark inside a face is at most one
/// edge from it) and keeps the normalised distances, k floats per vertex of each
/// mesh. Queries are O(k) and thread-safe. The meshes need not outlive the guard.
class PairGuard {
 public:
  /// @throws InputError if there are no landmarks, a landmark's vertex or face
  ///         is out of range on its mesh, or a mesh has zero area.
  /// @throws UsageError if an option is out of range (tolerance ≤ 0 or not
  ///         finite, relative < 0, nearest < 1).
  PairGuard(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
            const PairGuardOptions& options = {});

  /// True iff discrepancy(v1, v2) ≤ options.tolerance.
  /// @throws InputError if v1 or v2 is out of range.
  bool accepts(Index v1, Index v2) const;
  /// The pair's discrepancy (see the file comment): ≤ 0 for a pair whose
  /// distances agree within the relative allowance (0 when relative = 0 and they
  /// agree exactly), +infinity for one reachable from a landmark on one mesh only.
  /// @throws InputError if v1 or v2 is out of range.
  Scalar discrepancy(Index v1, Index v2) const;

  /// Number of landmarks compared against (k).
  Index num_landmarks() const { return k_; }
  const PairGuardOptions& options() const { return options_; }
  /// Normalised distance from vertex v of M1 (side 0) or M2 (side 1) to landmark i.
  Scalar distance(int side, Index v, Index i) const;

 private:
  PairGuardOptions options_;
  Index k_ = 0;
  Index n1_ = 0, n2_ = 0;
  // Row-major n x k: the distances of one vertex to all landmarks are contiguous.
  std::vector<float> d1_, d2_;
};

}  // namespace lsmap
