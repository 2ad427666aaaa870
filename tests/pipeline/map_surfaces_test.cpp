// The mapping pipeline (§5.3) end to end on generated tori (the thesis' E2 setup).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/pipeline/surface_mapper.h"

namespace lsmap {
namespace {

constexpr int kNu = 40, kNv = 25;  // 1000 vertices, as the thesis' tori

// 16 landmarks at the same grid positions on both tori (4 around the ring x 4 around the tube).
Landmarks grid_landmarks() {
  Landmarks l;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const Index v = (a * kNu / 4) * kNv + (b * kNv / 4 + a) % kNv;
      l.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
    }
  }
  return l;
}

// The thesis' pipeline (enrichment iterations, least-squares maps): the
// registration stage after it has its own tests (registration_stage_test.cpp).
MapOptions options(MapMode mode) {
  MapOptions o;
  o.mode = mode;
  o.register_mode = RegisterMode::none;
  return o;
}

}  // namespace

TEST(MapSurfaces, TorusPairMeetsTheThesisErrorBoundsInBothModes) {
  const Mesh large = test::torus(kNu, kNv, 1.0, 0.5), small = test::torus(kNu, kNv, 1.0, 0.2);
  const Landmarks lm = grid_landmarks();
  const MapResult paper = map_surfaces(large, small, lm, options(MapMode::paper));
  const MapResult fast = map_surfaces(large, small, lm, options(MapMode::fast));
  for (const MapResult* r : {&paper, &fast}) {
    ASSERT_EQ(r->constraints_per_iteration.size(), 4u);
    EXPECT_EQ(r->constraints_per_iteration.front(), 16);
    EXPECT_GT(r->constraints_per_iteration.back(), 16);
    EXPECT_EQ(static_cast<size_t>(r->constraints_per_iteration.back()), r->correspondences.size());
    // Thesis §6.2: under 10% max and (here) 1% mean of the diagonal, both directions.
    EXPECT_LT(r->m1_as_m2_metrics.error.max, 0.10);
    EXPECT_LT(r->m2_as_m1_metrics.error.max, 0.10);
    EXPECT_LT(r->m1_as_m2_metrics.error.mean, 0.01);
    EXPECT_LT(r->m2_as_m1_metrics.error.mean, 0.01);
    EXPECT_GT(r->m1_as_m2_metrics.quality.mean, 0.3);
    // The landmarks come first in the correspondences, unchanged.
    for (size_t j = 0; j < lm.size(); ++j) {
      EXPECT_EQ(r->correspondences[j].src.vertices[0], lm[j].src.vertices[0]);
    }
  }
  // Quality guard of the design: fast within 10% of paper (plus round-off slack).
  EXPECT_LE(fast.m1_as_m2_metrics.error.mean, 1.1 * paper.m1_as_m2_metrics.error.mean + 1e-4);
  EXPECT_LE(fast.m2_as_m1_metrics.error.mean, 1.1 * paper.m2_as_m1_metrics.error.mean + 1e-4);
}

// PhaseTimes::side: each side's elapsed time in a phase lies within that
// phase's wall time; in paper mode the sides run in turn, so the two add up to
// at most the wall time; in fast mode they overlap, so each is at most it.
TEST(MapSurfaces, PerSideTimesLieWithinTheirPhases) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5), b = test::torus(kNu, kNv, 1.0, 0.2, 0.15);
  for (MapMode mode : {MapMode::paper, MapMode::fast}) {
    MapOptions o = options(mode);
    o.register_mode = RegisterMode::arap;
    const MapResult r = map_surfaces(a, b, grid_landmarks(), o);
    const PhaseTimes& t = r.timings;
    const SideTimes& s = t.side;
    const double slack = 1e-3;  // the phase timers start before and stop after the sides'
    double pair_solve = 0;
    for (const SortingStats& st : r.sorting) pair_solve += st.solve_seconds;
    const std::vector<std::pair<const std::array<double, 2>*, double>> phases{
        {&s.setup, t.setup},    {&s.solve, t.solve},   {&s.refactorize, t.refactorize},
        {&s.enrich, t.enrich},  {&s.pair, pair_solve}, {&s.registration, t.registration},
        {&s.metrics, t.metrics}};
    for (const auto& [side, wall] : phases) {
      for (double x : *side) EXPECT_GE(x, 0);
      if (mode == MapMode::paper) {
        EXPECT_LE((*side)[0] + (*side)[1], wall + slack) << to_string(mode);
      } else {
        EXPECT_LE(std::max((*side)[0], (*side)[1]), wall + slack) << to_string(mode);
      }
    }
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_GE(s.constrain[k], t.factorize[k]);  // the factorization is part of it
      EXPECT_GT(s.setup[k], 0);
      EXPECT_GT(s.solve[k], 0);
      EXPECT_GT(s.enrich[k], 0);
      EXPECT_GT(s.pair[k], 0);
      EXPECT_GT(s.registration[k], 0);
      EXPECT_GT(s.metrics[k], 0);
      double rounds = 0;
      for (const SortingStats& st : r.sorting) rounds += st.side_solve_seconds[k];
      EXPECT_EQ(s.pair[k], rounds);
    }
    EXPECT_EQ(s.refactorize[0] > 0, mode == MapMode::fast);  // fast mode only, from iteration 2
  }
}

TEST(MapSurfaces, EnrichmentReducesTheApproximationError) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5), b = test::torus(kNu, kNv, 1.0, 0.2, 0.15);
  MapOptions o0 = options(MapMode::fast);
  o0.iterations = 0;
  const MapResult before = map_surfaces(a, b, grid_landmarks(), o0);
  const MapResult after = map_surfaces(a, b, grid_landmarks(), options(MapMode::fast));
  EXPECT_LT(after.m1_as_m2_metrics.error.mean, 0.5 * before.m1_as_m2_metrics.error.mean);
  EXPECT_LT(after.m2_as_m1_metrics.error.mean, 0.5 * before.m2_as_m1_metrics.error.mean);
}

TEST(MapSurfaces, DifferentTopologyHoleVersusClosed) {
  // A hole in one torus, not in the other (the E4 situation): it maps without error.
  const Mesh closed = test::torus(kNu, kNv, 1.0, 0.4);
  const Mesh holed = test::torus_with_hole(kNu, kNv, 10, 13, 5, 8, 1.0, 0.4);
  const MapResult r = map_surfaces(holed, closed, grid_landmarks(), options(MapMode::fast));
  EXPECT_GT(r.pinned[0], 0);  // the hole's interior vertices are unreferenced: pinned
  EXPECT_LT(r.m1_as_m2_metrics.error.mean, 0.01);
  EXPECT_LT(r.m2_as_m1_metrics.error.mean, 0.01);
}

TEST(SurfaceMapper, StepwiseIterationsMatchTheOneCall) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5), b = test::torus(kNu, kNv, 1.0, 0.25);
  MapOptions o = options(MapMode::paper);
  o.iterations = 2;
  SurfaceMapper mapper(a, b, grid_landmarks(), o);
  mapper.iterate();
  mapper.iterate();
  const MapResult stepwise = mapper.result(false);
  const MapResult once = map_surfaces(a, b, grid_landmarks(), o);
  EXPECT_EQ(stepwise.correspondences.size(), once.correspondences.size());
  EXPECT_LT((stepwise.m1_as_m2 - once.m1_as_m2).norm(), 1e-9);
}

TEST(MapSurfaces, RejectsMissingLandmarksAndBadModes) {
  const Mesh a = test::torus(10, 8);
  EXPECT_THROW(map_surfaces(a, a, {}, {}), InputError);
  EXPECT_THROW(parse_map_mode("slow"), UsageError);
  EXPECT_EQ(to_string(parse_map_mode("paper")), "paper");
  const Points mid = morph_frame(Points::Zero(2, 3), Points::Ones(2, 3), 0.25);
  EXPECT_DOUBLE_EQ(mid(1, 2), 0.25);
}

}  // namespace lsmap

namespace lsmap {
namespace {

// quality_warnings(): a collapsed side is named with its diagonal share; folds
// and coverage only with metrics; a good map gives none.
TEST(QualityWarnings, CollapseFoldsAndCoverage) {
  const Mesh a = test::icosphere(2), b = test::icosphere(2, 2.0);
  MapResult r;
  r.m1_as_m2 = b.vertices();
  r.m2_as_m1 = a.vertices();
  r.m1_as_m2_metrics.coverage = r.m2_as_m1_metrics.coverage = 1;
  EXPECT_TRUE(quality_warnings(a, b, r, true).empty());

  r.m1_as_m2 = Points::Constant(a.num_vertices(), 3, 0.5);  // all in one point
  r.m1_as_m2.row(0) += Vec3(0.001, 0, 0).transpose();
  std::vector<std::string> w = quality_warnings(a, b, r, false);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("M1' collapsed: its bounding-box diagonal is 0.0 % of M2's"),
            std::string::npos)
      << w[0];

  r.m1_as_m2 = b.vertices();
  r.m2_as_m1_metrics.flipped_share = 0.2;
  r.m1_as_m2_metrics.coverage = 0.5;
  EXPECT_TRUE(quality_warnings(a, b, r, false).empty());  // no metrics: nothing to judge
  w = quality_warnings(a, b, r, true);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("M1' (M1 on M2) covers 50.0 %"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("M2' (M2 on M1) has 20.0 % flipped faces"), std::string::npos) << w[1];
}

}  // namespace
}  // namespace lsmap
