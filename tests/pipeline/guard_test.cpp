// The enrichment guard inside the pipeline (MapOptions::guard_tolerance).
#include <gtest/gtest.h>

#include "generated_meshes.h"
#include "lsmap/core/threads.h"
#include "lsmap/pairing/pair_guard.h"
#include "lsmap/pipeline/surface_mapper.h"

namespace lsmap {
namespace {

// 16 landmarks at the same grid positions on two tori of 40 x 25 vertices.
Landmarks torus_landmarks() {
  Landmarks l;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const Index v = (a * 10) * 25 + (b * 25 / 4 + a) % 25;
      l.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
    }
  }
  return l;
}

}  // namespace

TEST(MapGuard, ModeDefaults) {
  MapOptions o;
  o.mode = MapMode::paper;
  EXPECT_EQ(o.resolved().guard_tolerance, 0);  // the thesis as written
  o.mode = MapMode::fast;
  EXPECT_EQ(o.resolved().guard_tolerance, 0.1);
  o.guard_tolerance = 0;
  EXPECT_EQ(o.resolved().guard_tolerance, 0);
}

TEST(MapGuard, EveryAddedPairPassesTheGuardAndRejectionsAreCounted) {
  // A tolerance far below the tori's metric distortion (different tube radii
  // and a bump) makes the guard reject many proposals; what is added passes it.
  const Mesh a = test::torus(40, 25, 1.0, 0.5), b = test::torus(40, 25, 1.0, 0.2, 0.15);
  const Landmarks lm = torus_landmarks();
  for (const MapMode mode : {MapMode::paper, MapMode::fast}) {
    MapOptions off, tight;
    off.mode = tight.mode = mode;
    off.guard_tolerance = 0;
    tight.guard_tolerance = 0.01;
    const MapResult r0 = map_surfaces(a, b, lm, off);
    const MapResult r1 = map_surfaces(a, b, lm, tight);
    Index rejected0 = 0, rejected1 = 0;
    for (const SortingStats& s : r0.sorting) rejected0 += s.rejected;
    for (const SortingStats& s : r1.sorting) rejected1 += s.rejected;
    EXPECT_EQ(rejected0, 0);
    EXPECT_GT(rejected1, 0);
    EXPECT_LT(r1.correspondences.size(), r0.correspondences.size());
    PairGuardOptions go;
    go.tolerance = 0.01;
    const PairGuard guard(a, b, lm, go);
    for (size_t j = lm.size(); j < r1.correspondences.size(); ++j) {
      const LandmarkPair& p = r1.correspondences[j];
      EXPECT_TRUE(guard.accepts(p.src.vertices[0], p.dst.vertices[0])) << j;
    }
    EXPECT_GT(r1.timings.guard, 0);
    EXPECT_EQ(r0.timings.guard, 0);
  }
}

// Fast mode on up to 3 threads builds the guard beside the two factorizations (issue 16 item 4):
// it lies inside the constrain phase's wall time, and the map is the same at 1
// and 2 threads (whichever thread takes the guard, and when). Paper mode builds
// it in sequence.
TEST(MapGuard, FastModeBuildsTheGuardBesideTheFactorizations) {
  const Mesh a = test::torus(40, 25, 1.0, 0.5), b = test::torus(40, 25, 1.0, 0.2, 0.15);
  const Landmarks lm = torus_landmarks();
  MapOptions o;
  o.mode = MapMode::fast;
  o.guard_tolerance = 0.01;
  o.register_mode = RegisterMode::none;
  MapResult one, two;
  {
    const ThreadLimit limit(1);
    one = map_surfaces(a, b, lm, o);
  }
  {
    const ThreadLimit limit(2);
    two = map_surfaces(a, b, lm, o);
  }
  for (const MapResult* r : {&one, &two}) {
    EXPECT_TRUE(r->timings.guard_overlapped);
    EXPECT_GT(r->timings.guard, 0);
    EXPECT_LE(r->timings.guard, r->timings.constrain + 1e-3);
  }
  Index rejected = 0;
  for (const SortingStats& s : two.sorting) rejected += s.rejected;
  EXPECT_GT(rejected, 0);  // the guard was there when the pairing ran
  ASSERT_EQ(one.correspondences.size(), two.correspondences.size());
  for (size_t j = 0; j < one.correspondences.size(); ++j) {
    EXPECT_EQ(one.correspondences[j].src.vertices[0], two.correspondences[j].src.vertices[0]);
    EXPECT_EQ(one.correspondences[j].dst.vertices[0], two.correspondences[j].dst.vertices[0]);
  }
  EXPECT_EQ(one.m1_as_m2, two.m1_as_m2);
  EXPECT_EQ(one.m2_as_m1, two.m2_as_m1);
  o.mode = MapMode::paper;
  const MapResult paper = map_surfaces(a, b, lm, o);
  EXPECT_FALSE(paper.timings.guard_overlapped);
  EXPECT_GT(paper.timings.guard, 0);
}

}  // namespace lsmap
