#include "lsmap/core/disjoint_sets.h"

#include <gtest/gtest.h>

namespace lsmap {
namespace {

TEST(DisjointSets, UniteJoinsSetsAndCountsTheirSizes) {
  DisjointSets sets(6);
  for (Index i = 0; i < 6; ++i) EXPECT_EQ(sets.find(i), i);
  sets.unite(0, 1);
  sets.unite(2, 3);
  sets.unite(1, 3);
  sets.unite(3, 0);  // already one set
  EXPECT_EQ(sets.find(0), sets.find(2));
  EXPECT_NE(sets.find(0), sets.find(4));
  EXPECT_NE(sets.find(4), sets.find(5));
  EXPECT_EQ(sets.size_of(2), 4);
  EXPECT_EQ(sets.size_of(5), 1);
  sets.reset(4);
  EXPECT_EQ(sets.find(3), 3);
  EXPECT_EQ(sets.size_of(0), 1);
}

}  // namespace
}  // namespace lsmap
