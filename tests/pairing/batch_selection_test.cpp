// One round of batched sorting: which proposals join a batch (select_batch).
#include "lsmap/pairing/batch_selection.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lsmap {
namespace {

// Vertex i of both "meshes" lies at (x_i, 0, 0): gaps are distances along x.
Points on_a_line(const std::vector<Scalar>& x) {
  Points V = Points::Zero(static_cast<Index>(x.size()), 3);
  for (size_t i = 0; i < x.size(); ++i) V(static_cast<Index>(i), 0) = x[i];
  return V;
}

struct Round {
  Points V1, V2;
  std::vector<char> c1, c2;
  explicit Round(const std::vector<Scalar>& x1, const std::vector<Scalar>& x2)
      : V1(on_a_line(x1)), V2(on_a_line(x2)), c1(x1.size(), 0), c2(x2.size(), 0) {}
  BatchSelection select(std::vector<Proposal> p, const BatchRules& rules) const {
    std::sort(p.begin(), p.end(), closer);
    return select_batch(p, {{BatchSide{&V1, &c1}, BatchSide{&V2, &c2}}}, rules);
  }
};

std::vector<Index> chosen_v1(const BatchSelection& s) {
  std::vector<Index> v;
  for (const VertexPair& c : s.chosen) v.push_back(c.v1);
  return v;
}

}  // namespace

TEST(BatchSelection, BatchOfOneTakesTheClosestFreePairAndDropsCloserTakenOnes) {
  Round r({0, 10, 20, 30}, {0, 10, 20, 30});
  r.c2[1] = 1;  // M2 vertex 1 already constrained
  BatchRules rules;
  rules.batch = 1;
  rules.distance_ratio = 2;  // unused with a batch of one
  rules.min_gap_sq = Sides<Scalar>{{1e6, 1e6}};
  const BatchSelection s =
      r.select({{0.3, Side::m1, 2, 2}, {0.1, Side::m1, 1, 1}, {0.2, Side::m2, 3, 3}}, rules);
  ASSERT_EQ(s.chosen.size(), 1u);
  EXPECT_EQ(s.chosen[0].v1, 3);  // side 2: candidate 3 on M2, partner 3 on M1
  EXPECT_EQ(s.chosen[0].v2, 3);
  EXPECT_EQ(s.dropped, 1);  // (0.1) had a taken partner; (0.3) waits
  ASSERT_EQ(s.consumed.size(), 2u);
  EXPECT_EQ(s.consumed[0], std::make_pair(Side::m1, Index{1}));
  EXPECT_EQ(s.consumed[1], std::make_pair(Side::m2, Index{3}));
}

TEST(BatchSelection, DistanceRatioKeepsOnlyPairsNearTheRoundsBest) {
  Round r({0, 10, 20, 30, 40}, {0, 10, 20, 30, 40});
  BatchRules rules;
  rules.batch = 16;
  rules.distance_ratio = 2;
  rules.floor = Sides<Scalar>{{0.1, 0.1}};
  const std::vector<Proposal> p = {{1.0, Side::m1, 0, 0},
                                   {1.9, Side::m1, 1, 1},
                                   {2.1, Side::m1, 2, 2},
                                   {2.0, Side::m1, 3, 3},
                                   {5.0, Side::m1, 4, 4}};
  EXPECT_EQ(chosen_v1(r.select(p, rules)), (std::vector<Index>{0, 1, 3}));
  // Without the ratio every far-apart free pair joins.
  rules.distance_ratio = 0;
  EXPECT_EQ(r.select(p, rules).chosen.size(), 5u);
  // The floor: when the best pair is much closer than half an edge, pairs
  // within twice the floor still join.
  rules.distance_ratio = 2;
  rules.floor[Side::m1] = 1.5;
  const std::vector<Proposal> q = {
      {0.01, Side::m1, 0, 0}, {2.9, Side::m1, 1, 1}, {3.1, Side::m1, 2, 2}};
  EXPECT_EQ(chosen_v1(r.select(q, rules)), (std::vector<Index>{0, 1}));
}

TEST(BatchSelection, EachSideHasItsOwnFloor) {
  Round r({0, 10, 20}, {0, 10, 20});
  BatchRules rules;
  rules.batch = 16;
  rules.distance_ratio = 2;
  rules.floor[Side::m1] = 0.1;  // side 1 measured on a fine M2
  rules.floor[Side::m2] = 3.0;  // side 2 measured on a coarse M1
  const BatchSelection s = r.select(
      {{0.1, Side::m1, 0, 0}, {0.5, Side::m1, 1, 1}, {5.0, Side::m2, 2, 2}, {7.0, Side::m2, 1, 1}},
      rules);
  // Side 1's limit is 2 x 0.1, side 2's 2 x 3.0: (0.5, side 1) waits, (5.0, side 2) joins;
  // (7.0) lies past both limits, and the round stops there.
  EXPECT_EQ(chosen_v1(s), (std::vector<Index>{0, 2}));
  EXPECT_EQ(s.consumed.size(), 2u);
}

TEST(BatchSelection, GapsApplyOnBothMeshesAndDeferredPairsBlockTooDeferred) {
  // M1: vertices 0 and 1 are close (M2: far apart); M2: vertices 2 and 3 are
  // close (M1: far apart).
  Round r({0, 1, 50, 100, 200}, {0, 50, 100, 101, 300});
  BatchRules rules;
  rules.batch = 16;
  rules.min_gap_sq = Sides<Scalar>{{4.0, 4.0}};  // gap 2 on each mesh
  // (0,0) joins; (1,1) is within the gap on M1; (2,2) joins; (3,3) is within
  // the gap of (2,2) on M2; (4,4) is far from all.
  const BatchSelection s = r.select({{0.1, Side::m1, 0, 0},
                                     {0.2, Side::m1, 1, 1},
                                     {0.3, Side::m1, 2, 2},
                                     {0.4, Side::m1, 3, 3},
                                     {0.5, Side::m1, 4, 4}},
                                    rules);
  EXPECT_EQ(chosen_v1(s), (std::vector<Index>{0, 2, 4}));
}

TEST(BatchSelection, AWaitingPairBlocksItsSurroundingsToo) {
  Round r({0, 10, 11}, {0, 10, 50});
  BatchRules rules;
  rules.batch = 16;
  rules.min_gap_sq = Sides<Scalar>{{4.0, 4.0}};
  // (1 -> 0) waits: M2 vertex 0 is claimed by the first pair. (2 -> 2) is far
  // from the first pair on both meshes but 1 from the waiting one on M1:
  // one-at-a-time sorting would take (1 -> ...) before it, so it waits too.
  const std::vector<Proposal> p = {
      {0.1, Side::m1, 0, 0}, {0.2, Side::m1, 1, 0}, {0.3, Side::m1, 2, 2}};
  EXPECT_EQ(chosen_v1(r.select(p, rules)), (std::vector<Index>{0}));
  rules.min_gap_sq = Sides<Scalar>{{0, 0}};
  EXPECT_EQ(chosen_v1(r.select(p, rules)), (std::vector<Index>{0, 2}));
}

TEST(BatchSelection, BatchCapAndClaimedVertices) {
  Round r({0, 10, 20, 30}, {0, 10, 20, 30});
  BatchRules rules;
  rules.batch = 2;
  // Side-2 candidate 2 wants M1 vertex 0, claimed by the first pair: it waits.
  const BatchSelection s = r.select(
      {{0.1, Side::m1, 0, 0}, {0.2, Side::m2, 2, 0}, {0.3, Side::m1, 3, 3}, {0.4, Side::m1, 1, 1}},
      rules);
  EXPECT_EQ(chosen_v1(s), (std::vector<Index>{0, 3}));  // then capped at 2
  EXPECT_EQ(s.dropped, 0);
  EXPECT_EQ(s.consumed.size(), 2u);
}

}  // namespace lsmap
