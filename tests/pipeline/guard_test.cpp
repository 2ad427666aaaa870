// The enrichment guard inside the pipeline (MapOptions::guard_tolerance).
#include <gtest/gtest.h>

#include "generated_meshes.h"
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

}  // namespace lsmap
