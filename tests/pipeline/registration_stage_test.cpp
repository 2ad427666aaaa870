// The pipeline's quality stages (issue 12): the similarity pre-alignment, the
// registration stage after the enrichment iterations, the dense maps and the
// map-level metrics, end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../register/procedural.h"
#include "generated_meshes.h"
#include "lsmap/core/threads.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/lsmesh/sampling.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/ground_truth.h"
#include "lsmap/metrics/map_metrics.h"
#include "lsmap/metrics/quality.h"
#include "lsmap/pipeline/surface_mapper.h"
#include "lsmap/register/registration.h"
#include "lsmap/spatial/surface_index.h"
#include "test_data.h"

namespace lsmap {
namespace {

// Identity landmarks (vertex v on both meshes) at k farthest points of `m`.
Landmarks identity_landmarks(const Mesh& m, Index k) {
  Landmarks l;
  for (Index v : farthest_point_sampling(m, k)) {
    l.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
  }
  return l;
}

MapOptions options(MapMode mode, int iterations, RegisterMode reg,
                   RegisterStart start = RegisterStart::by_mode) {
  MapOptions o;
  o.mode = mode;
  o.iterations = iterations;
  o.register_mode = reg;
  o.register_start = start;
  return o;
}

// E2's thick and thin tori (radii 0.5 and 0.2, 40 x 25), 16 grid landmarks.
struct Tori {
  static constexpr int nu = 40, nv = 25;
  Mesh a = test::torus(nu, nv, 1.0, 0.5), b = test::torus(nu, nv, 1.0, 0.2);
  Landmarks lm;
  Tori() {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        const Index v = (i * nu / 4) * nv + (j * nv / 4 + i) % nv;
        lm.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
      }
    }
  }
};

// A flat strip and its isometric 180-degree bend (identity ground truth): the
// least-squares maps from a few landmarks cut across the bend and fold; the
// enrichment changes them, so the two registration starts differ.
struct Strip {
  Mesh flat = test::grid(31, 11, 3.0, 1.0);
  Mesh bent = flat.with_vertices(test::bend(flat.vertices(), 3.0 / M_PI));
};

Scalar gt_mean(const Mesh& m1, const Mesh& m2, const MapResult& r) {
  return ground_truth_map_error(m1.with_vertices(r.m1_as_m2), m2, GroundTruth::identity()).mean;
}

// Every row is a point on a face of `target` with barycentric weights that sum to 1.
void expect_valid_dense_map(const std::vector<MeshPoint>& map, Index rows, const Mesh& target) {
  ASSERT_EQ(static_cast<Index>(map.size()), rows);
  for (const MeshPoint& p : map) {
    ASSERT_GE(p.face, 0);
    ASSERT_LT(p.face, target.num_faces());
    EXPECT_NEAR(p.weights.sum(), 1.0, 1e-12);
    EXPECT_GE(p.weights.minCoeff(), -1e-12);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(p.vertices[c], target.faces()(p.face, c));
  }
}

}  // namespace

TEST(RegistrationStage, ModesResolveItsDefaults) {
  EXPECT_EQ(options(MapMode::fast, 3, RegisterMode::by_mode).resolved().register_mode,
            RegisterMode::arap);
  EXPECT_EQ(options(MapMode::paper, 3, RegisterMode::by_mode).resolved().register_mode,
            RegisterMode::none);
  EXPECT_EQ(options(MapMode::paper, 3, RegisterMode::arap).resolved().register_mode,
            RegisterMode::arap);
  EXPECT_EQ(parse_register_mode("none"), RegisterMode::none);
  EXPECT_EQ(parse_register_mode("arap"), RegisterMode::arap);
  EXPECT_THROW(parse_register_mode("icp"), UsageError);
  EXPECT_EQ(MapOptions{}.resolved().guard_tolerance, kDefaultGuardTolerance);
  EXPECT_EQ(options(MapMode::paper, 3, RegisterMode::by_mode).resolved().guard_tolerance, 0);
}

TEST(RegistrationStage, PreAlignmentRecoversARotatedScaledCopy) {
  const Mesh m1 = test::torus(30, 12, 1.0, 0.3, 0.1);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(2.5, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
  const Scalar scale = 3.7;
  const Vec3 t(10, -4, 0.25);
  Points moved = (scale * (m1.vertices() * R.transpose())).rowwise() + t.transpose();
  const Mesh m2 = m1.with_vertices(moved);
  const MapResult r = map_surfaces(m1, m2, identity_landmarks(m1, 12),
                                   options(MapMode::fast, 0, RegisterMode::none));
  ASSERT_TRUE(r.aligned);
  EXPECT_NEAR(r.alignment.scale, scale, 1e-10);
  EXPECT_LT((r.alignment.rotation - R).norm(), 1e-10);
  EXPECT_LT((r.alignment.translation - t).norm(), 1e-9);
  EXPECT_LT((r.alignment.apply(m1.vertices()) - m2.vertices()).norm(), 1e-8 * m2.bbox_diagonal());

  // Two landmarks do not determine a similarity: the mapping still runs.
  Landmarks two = identity_landmarks(m1, 2);
  const MapResult r2 = map_surfaces(m1, m2, two, options(MapMode::fast, 0, RegisterMode::none));
  EXPECT_FALSE(r2.aligned);
  EXPECT_EQ(r2.alignment.scale, 1);
}

TEST(RegistrationStage, DenseMapsHoldOnePointOnTheOtherMeshPerVertex) {
  const Mesh a = test::torus(40, 25, 1.0, 0.5), b = test::torus(36, 20, 1.0, 0.3);
  Landmarks lm;  // corresponding grid positions on both tori
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      lm.push_back({"", MeshPoint::at_vertex((i * 10) * 25 + j * 6),
                    MeshPoint::at_vertex((i * 9) * 20 + j * 5)});
    }
  }
  const MapResult r = map_surfaces(a, b, lm, options(MapMode::fast, 1, RegisterMode::arap));
  expect_valid_dense_map(r.m1_to_m2, a.num_vertices(), b);
  expect_valid_dense_map(r.m2_to_m1, b.num_vertices(), a);
  // The map's point is the closest point to M1': within the approximation error.
  Scalar worst = 0;
  for (Index v = 0; v < a.num_vertices(); ++v) {
    const Vec3 on_b = r.m1_to_m2[static_cast<size_t>(v)].position(b.vertices());
    worst = std::max(worst, (on_b - r.m1_as_m2.row(v).transpose()).norm() / b.bbox_diagonal());
  }
  EXPECT_NEAR(worst, r.m1_as_m2_metrics.error.max, 1e-9);
  // Map-level metrics are filled in and plausible for a torus onto a torus.
  for (const MappedMetrics* m : {&r.m1_as_m2_metrics, &r.m2_as_m1_metrics}) {
    EXPECT_GT(m->coverage, 0.9);
    EXPECT_LE(m->coverage, 1.0);
    EXPECT_GT(m->area_distortion.p50, 0);
    EXPECT_LE(m->area_distortion.p1, m->area_distortion.p50);
    EXPECT_LE(m->area_distortion.p50, m->area_distortion.p99);
    EXPECT_GT(m->round_trip, 0);
    EXPECT_LT(m->round_trip, 0.05);
  }
  EXPECT_TRUE(r.registered);
  MapOptions no_dense = options(MapMode::fast, 1, RegisterMode::none);
  no_dense.dense_maps = false;
  no_dense.compute_metrics = false;
  EXPECT_TRUE(map_surfaces(a, b, lm, no_dense).m1_to_m2.empty());
}

TEST(RegistrationStage, PaperModeHasNoRegistrationPhase) {
  const Mesh a = test::torus(30, 12), b = test::torus(30, 12, 1.1, 0.3);
  const Landmarks lm = identity_landmarks(a, 16);
  const MapResult paper = map_surfaces(a, b, lm, options(MapMode::paper, 1, RegisterMode::by_mode));
  const MapResult none = map_surfaces(a, b, lm, options(MapMode::paper, 1, RegisterMode::none));
  EXPECT_FALSE(paper.registered);
  EXPECT_EQ(paper.timings.registration, 0);
  EXPECT_EQ(paper.registration[0].stats.iterations, 0);
  EXPECT_EQ(paper.m1_as_m2, none.m1_as_m2);  // bit for bit: the thesis as written
  EXPECT_EQ(paper.m2_as_m1, none.m2_as_m1);
}

TEST(RegistrationStage, KeepsARegisteredSideOnlyIfItStaysOnTheSurfaceAndFoldsNoMore) {
  // The thesis' thick and thin tori (E2): far from isometric, so the shape
  // term may hold M' off the surface. Landmarks only (the enriched maps would
  // be skipped: RegistrationStage.SkipsASideAlreadyOnTheSurfaceAndUnfolded).
  // Whatever the registration does, the map kept is no worse on either measure.
  // One thread: the two runs below then enrich identically, bit for bit.
  const ThreadLimit one(1);
  const Tori t;
  const MapResult none =
      map_surfaces(t.a, t.b, t.lm, options(MapMode::fast, 0, RegisterMode::none));
  const MapResult reg = map_surfaces(t.a, t.b, t.lm, options(MapMode::fast, 0, RegisterMode::arap));
  ASSERT_TRUE(reg.registered);
  const MappedMetrics* before[] = {&none.m1_as_m2_metrics, &none.m2_as_m1_metrics};
  const MappedMetrics* after[] = {&reg.m1_as_m2_metrics, &reg.m2_as_m1_metrics};
  const Points* lsq[] = {&none.m1_as_m2, &none.m2_as_m1};
  const Points* kept[] = {&reg.m1_as_m2, &reg.m2_as_m1};
  for (int s = 0; s < 2; ++s) {
    const SideRegistration& side = reg.registration[static_cast<size_t>(s)];
    EXPECT_FALSE(side.skipped);
    EXPECT_GT(side.stats.iterations, 0);
    EXPECT_EQ(side.flipped_before, before[s]->flipped_share);
    EXPECT_NEAR(side.error_before, before[s]->error.mean, 1e-15);
    EXPECT_LE(after[s]->flipped_share, before[s]->flipped_share);
    EXPECT_LE(after[s]->error.mean,
              std::max(before[s]->error.mean, kMaxRegisteredApproximationError) + 1e-15);
    if (side.accepted) {
      EXPECT_LE(side.flipped_after, side.flipped_before);
    } else {
      EXPECT_EQ(*kept[s], *lsq[s]);  // the least-squares map, bit for bit
    }
    std::printf("side %d: accepted %d, error %.5f -> %.5f, flipped %.4f -> %.4f\n", s + 1,
                side.accepted, side.error_before, side.error_after, side.flipped_before,
                side.flipped_after);
  }
}

TEST(RegistrationStage, ARejectedAlignedStartIsRetriedFromTheLandmarksMap) {
  // The tori again, landmarks only: the thick torus bent as rigidly as possible onto the thin
  // one's landmarks cannot lie on it, so the aligned try is rejected and the side is registered
  // once more from the landmarks-only map (a retry that needs no enrichment: the two starts
  // differ anyway), under the same keep rule.
  const ThreadLimit one(1);
  const Tori t;
  const MapResult none =
      map_surfaces(t.a, t.b, t.lm, options(MapMode::fast, 0, RegisterMode::none));
  const MapResult lo = map_surfaces(
      t.a, t.b, t.lm, options(MapMode::fast, 0, RegisterMode::arap, RegisterStart::landmarks));
  const MapResult al = map_surfaces(
      t.a, t.b, t.lm, options(MapMode::fast, 0, RegisterMode::arap, RegisterStart::aligned));
  int retried = 0;
  const Points* lsq[] = {&none.m1_as_m2, &none.m2_as_m1};
  const Points* kept[] = {&al.m1_as_m2, &al.m2_as_m1};
  const Points* lo_kept[] = {&lo.m1_as_m2, &lo.m2_as_m1};
  for (int s = 0; s < 2; ++s) {
    const SideRegistration& side = al.registration[static_cast<size_t>(s)];
    ASSERT_FALSE(side.tries.empty());
    EXPECT_EQ(side.tries[0].start, RegisterStart::aligned);
    std::printf("side %d: aligned accepted %d (error %.5f, flipped %.4f), tries %zu, kept %s\n",
                s + 1, side.tries[0].accepted, side.tries[0].error_after,
                side.tries[0].flipped_after, side.tries.size(), to_string(side.start).c_str());
    if (side.tries[0].accepted) {
      EXPECT_FALSE(side.retried);
      EXPECT_EQ(side.tries.size(), 1u);
      continue;
    }
    ++retried;
    EXPECT_TRUE(side.retried);
    ASSERT_EQ(side.tries.size(), 2u);
    EXPECT_EQ(side.tries[1].start, RegisterStart::landmarks);
    // The retry is the landmarks start's registration: the same verdict and the same map.
    const SideRegistration& ref = lo.registration[static_cast<size_t>(s)];
    EXPECT_EQ(side.tries[1].accepted, ref.accepted);
    EXPECT_EQ(side.tries[1].flipped_after, ref.flipped_after);
    EXPECT_EQ(side.accepted, ref.accepted);
    EXPECT_EQ(*kept[s], side.accepted ? *lo_kept[s] : *lsq[s]);
  }
  EXPECT_GT(retried, 0);
}

TEST(RegistrationStage, SkipsASideAlreadyOnTheSurfaceAndUnfolded) {
  // E2 after 3 iterations: M1', M2' lie on the other torus to 0.03-0.05 % of
  // the diagonal with 0.05-0.1 % of their faces flipped, within the
  // early-out's bounds, so neither side is registered and the maps are the
  // least-squares ones.
  const ThreadLimit one(1);
  const Tori t;
  const MapResult none =
      map_surfaces(t.a, t.b, t.lm, options(MapMode::fast, 3, RegisterMode::none));
  const MapResult reg = map_surfaces(t.a, t.b, t.lm, options(MapMode::fast, 3, RegisterMode::arap));
  ASSERT_TRUE(reg.registered);
  const MappedMetrics* before[] = {&none.m1_as_m2_metrics, &none.m2_as_m1_metrics};
  for (int s = 0; s < 2; ++s) {
    const SideRegistration& side = reg.registration[static_cast<size_t>(s)];
    EXPECT_LE(before[s]->error.mean, kSkipRegistrationError);
    EXPECT_LE(before[s]->flipped_share, kSkipRegistrationFlippedShare);
    EXPECT_TRUE(side.skipped);
    EXPECT_FALSE(side.accepted);
    EXPECT_EQ(side.stats.iterations, 0);
    EXPECT_NEAR(side.error_before, before[s]->error.mean, 1e-15);
  }
  EXPECT_EQ(reg.m1_as_m2, none.m1_as_m2);
  EXPECT_EQ(reg.m2_as_m1, none.m2_as_m1);
}

TEST(RegistrationStage, RegisterStartChoosesTheLeastSquaresMapItRegisters) {
  // One thread: every run below enriches identically, bit for bit.
  const ThreadLimit one(1);
  const Strip strip;
  const Mesh &a = strip.flat, &b = strip.bent;
  const Landmarks lm = identity_landmarks(a, 8);
  const MapResult lo = map_surfaces(a, b, lm, options(MapMode::fast, 0, RegisterMode::none));
  const MapResult en = map_surfaces(a, b, lm, options(MapMode::fast, 2, RegisterMode::none));
  ASSERT_GT(en.correspondences.size(), lm.size());  // the enrichment changed the systems
  EXPECT_EQ(options(MapMode::fast, 2, RegisterMode::arap).resolved().register_start,
            kDefaultRegisterStart);
  EXPECT_EQ(parse_register_start("landmarks"), RegisterStart::landmarks);
  EXPECT_EQ(parse_register_start("enriched"), RegisterStart::enriched);
  EXPECT_THROW(parse_register_start("paper"), UsageError);

  // What register_surface() makes of a given start, as the pipeline calls it (M1' onto M2).
  const SurfaceIndex b_index(b);
  std::vector<MeshPoint> fixed;
  Points fixed_targets(static_cast<Index>(lm.size()), 3);
  for (size_t k = 0; k < lm.size(); ++k) {
    fixed.push_back(lm[k].src);
    fixed_targets.row(static_cast<Index>(k)) = lm[k].dst.position(b.vertices()).transpose();
  }
  auto register_from = [&](const Points& start) {
    Points p = start;
    RegistrationOptions ro;
    ro.parallel = true;
    register_surface(a, b, b_index, fixed, fixed_targets, p, ro);
    return p;
  };

  Points registered[2];
  const RegisterStart starts[] = {RegisterStart::landmarks, RegisterStart::enriched};
  for (int k = 0; k < 2; ++k) {
    const MapResult reg =
        map_surfaces(a, b, lm, options(MapMode::fast, 2, RegisterMode::arap, starts[k]));
    ASSERT_TRUE(reg.registered);
    const SideRegistration& m1 = reg.registration[0];
    EXPECT_EQ(m1.start, starts[k]);
    EXPECT_FALSE(m1.skipped);
    // The keep rule's inputs are the two least-squares maps.
    EXPECT_NEAR(m1.error_before, en.m1_as_m2_metrics.error.mean, 1e-15);
    EXPECT_NEAR(m1.error_landmarks_only, lo.m1_as_m2_metrics.error.mean, 1e-15);
    EXPECT_EQ(m1.flipped_before, en.m1_as_m2_metrics.flipped_share);
    EXPECT_EQ(m1.flipped_landmarks_only, lo.m1_as_m2_metrics.flipped_share);
    // The registration ran from the chosen start.
    const Points expected = register_from(k == 0 ? lo.m1_as_m2 : en.m1_as_m2);
    const Scalar expected_error = approximation_error(a.with_vertices(expected), b, b_index).mean;
    EXPECT_NEAR(m1.error_after, expected_error, 1e-12);
    // Keep rule: no more flips than either least-squares map, no farther off
    // the surface than the better of them (or the 1 % bound); else the enriched map.
    const MappedMetrics* kept[] = {&reg.m1_as_m2_metrics, &reg.m2_as_m1_metrics};
    const MappedMetrics* lsq_lo[] = {&lo.m1_as_m2_metrics, &lo.m2_as_m1_metrics};
    const MappedMetrics* lsq_en[] = {&en.m1_as_m2_metrics, &en.m2_as_m1_metrics};
    const Points* en_maps[] = {&en.m1_as_m2, &en.m2_as_m1};
    const Points* maps[] = {&reg.m1_as_m2, &reg.m2_as_m1};
    for (int s = 0; s < 2; ++s) {
      const SideRegistration& side = reg.registration[static_cast<size_t>(s)];
      EXPECT_LE(kept[s]->flipped_share, lsq_en[s]->flipped_share);
      if (side.accepted) {
        EXPECT_LE(kept[s]->flipped_share,
                  std::min(lsq_en[s]->flipped_share, lsq_lo[s]->flipped_share));
        EXPECT_LE(kept[s]->error.mean,
                  std::max(std::min(lsq_en[s]->error.mean, lsq_lo[s]->error.mean),
                           kMaxRegisteredApproximationError) +
                      1e-15);
      } else {
        EXPECT_EQ(*maps[s], *en_maps[s]);  // fast mode's map without registration, bit for bit
      }
      std::printf(
          "start %s side %d: accepted %d, error LO %.5f EN %.5f -> %.5f, flipped LO %.4f "
          "EN %.4f -> %.4f, GT %.4f\n",
          to_string(starts[k]).c_str(), s + 1, side.accepted, side.error_landmarks_only,
          side.error_before, side.error_after, side.flipped_landmarks_only, side.flipped_before,
          side.flipped_after, s == 0 ? gt_mean(a, b, reg) : 0.0);
    }
    // The strip unbends from either start, and the kept M1' is that registration.
    EXPECT_TRUE(m1.accepted);
    EXPECT_LT((reg.m1_as_m2 - expected).cwiseAbs().maxCoeff(), 1e-9 * b.bbox_diagonal());
    registered[k] = reg.m1_as_m2;
  }
  // The two starts give two registrations.
  EXPECT_GT((registered[0] - registered[1]).cwiseAbs().maxCoeff(), 1e-6 * b.bbox_diagonal());
}

TEST(RegistrationStage, BestStartTakesTheAlignedStartOnlyWhereThePairFoldsLessAndRoundTripsBetter) {
  const ThreadLimit one(1);  // identical enrichment in every run below
  const Strip strip;
  const Mesh &a = strip.flat, &b = strip.bent;
  const Landmarks lm = identity_landmarks(a, 8);
  EXPECT_EQ(parse_register_start("aligned"), RegisterStart::aligned);
  EXPECT_EQ(parse_register_start("best"), RegisterStart::best);
  EXPECT_EQ(to_string(RegisterStart::best), "best");
  const MapResult lo = map_surfaces(
      a, b, lm, options(MapMode::fast, 2, RegisterMode::arap, RegisterStart::landmarks));
  const MapResult al =
      map_surfaces(a, b, lm, options(MapMode::fast, 2, RegisterMode::arap, RegisterStart::aligned));
  // The full rule: both starts finished (the default decides before the finish, and the other
  // start's figures are then its own before the fold repair and pass: the next test).
  MapOptions full = options(MapMode::fast, 2, RegisterMode::arap, RegisterStart::best);
  full.register_decide_before_finish = false;
  const MapResult best = map_surfaces(a, b, lm, full);
  // The pair's figures of each start: the sum of both sides' flipped shares of the M' each
  // keeps (registered if accepted, else enriched), and the round trip both tries record.
  Scalar folds[2] = {0, 0}, round_trip[2] = {-1, -1};
  for (int s = 0; s < 2; ++s) {
    const SideRegistration& x = best.registration[static_cast<size_t>(s)];
    if (x.skipped) {  // M2' of the strip is already on the surface, unfolded: nothing tried
      EXPECT_TRUE(x.tries.empty());
      EXPECT_TRUE(al.registration[static_cast<size_t>(s)].skipped);
      EXPECT_TRUE(lo.registration[static_cast<size_t>(s)].skipped);
      continue;
    }
    ASSERT_GE(x.tries.size(), 2u);
    EXPECT_EQ(x.tries[0].start, RegisterStart::landmarks);
    EXPECT_EQ(x.tries[1].start, RegisterStart::aligned);
    // Each try is the registration its own start gives.
    const SideRegistration &l = lo.registration[static_cast<size_t>(s)],
                           &g = al.registration[static_cast<size_t>(s)];
    EXPECT_EQ(x.tries[0].flipped_after, l.tries[0].flipped_after);
    EXPECT_EQ(x.tries[1].flipped_after, g.tries[0].flipped_after);
    EXPECT_NEAR(x.tries[1].error_after, g.tries[0].error_after, 1e-15);
    for (int k = 0; k < 2; ++k) {
      const RegistrationTry& t = x.tries[static_cast<size_t>(k)];
      folds[k] += t.accepted ? t.flipped_after : x.flipped_before;
      EXPECT_GT(t.round_trip, 0);
      if (round_trip[k] >= 0) {
        EXPECT_EQ(t.round_trip, round_trip[k]);  // one figure per pair
      }
      round_trip[k] = t.round_trip;
    }
  }
  const bool aligned_wins = round_trip[1] < round_trip[0] && folds[1] < folds[0];
  std::printf("best: round trip landmarks %.6f aligned %.6f, flipped %.4f / %.4f -> %s\n",
              round_trip[0], round_trip[1], folds[0], folds[1],
              aligned_wins ? "aligned" : "landmarks");
  const MapResult& expected = aligned_wins ? al : lo;
  EXPECT_EQ(best.m1_as_m2, expected.m1_as_m2);
  EXPECT_EQ(best.m2_as_m1, expected.m2_as_m1);
  // The default (decided before the finish) keeps the same maps here.
  const MapResult by_default =
      map_surfaces(a, b, lm, options(MapMode::fast, 2, RegisterMode::arap, RegisterStart::best));
  EXPECT_EQ(by_default.m1_as_m2, expected.m1_as_m2);
  EXPECT_EQ(by_default.m2_as_m1, expected.m2_as_m1);
  if (!best.registration[0].retried) {
    EXPECT_EQ(best.registration[0].start,
              aligned_wins ? RegisterStart::aligned : RegisterStart::landmarks);
  }
  // On this isometric bend the aligned start is kept on M1' and no worse than the other.
  EXPECT_TRUE(al.registration[0].accepted);
  EXPECT_LT(gt_mean(a, b, al), gt_mean(a, b, lo) + 1e-3);
}

TEST(RegistrationStage, DecidingBeforeTheFinishFinishesOnlyTheChosenStartAndKeepsItsMap) {
  // register_decide_before_finish: the pair rule sees both starts' maps after their stages and
  // only the chosen start is fold-repaired and passed on-sheet. Where that rule picks what the
  // full one picks (here, and on every GT pair, E1 and E3: docs/registration.md), the kept
  // maps and the chosen try's figures are the full rule's to the last bit.
  const ThreadLimit one(1);
  const Strip strip;
  const Mesh &a = strip.flat, &b = strip.bent;
  const Landmarks lm = identity_landmarks(a, 8);
  MapOptions o = options(MapMode::fast, 2, RegisterMode::arap, RegisterStart::best);
  o.register_decide_before_finish = false;
  const MapResult full = map_surfaces(a, b, lm, o);
  o.register_decide_before_finish = true;
  const MapResult early = map_surfaces(a, b, lm, o);
  EXPECT_EQ(early.m1_as_m2, full.m1_as_m2);
  EXPECT_EQ(early.m2_as_m1, full.m2_as_m1);
  int compared = 0;
  for (int s = 0; s < 2; ++s) {
    const SideRegistration &f = full.registration[static_cast<size_t>(s)],
                           &e = early.registration[static_cast<size_t>(s)];
    EXPECT_EQ(e.start, f.start);
    EXPECT_EQ(e.accepted, f.accepted);
    EXPECT_EQ(e.flipped_after, f.flipped_after);
    EXPECT_EQ(e.error_after, f.error_after);
    EXPECT_EQ(e.stats.folds_after, f.stats.folds_after);
    ASSERT_EQ(e.tries.size(), f.tries.size());
    if (e.skipped) continue;
    ++compared;
    const size_t k = e.start == RegisterStart::aligned ? 1 : 0;
    EXPECT_EQ(e.tries[k].flipped_after, f.tries[k].flipped_after);
    EXPECT_EQ(e.tries[k].accepted, f.tries[k].accepted);
    // The other start stopped after its stages: its fold repair and on-sheet pass did not run,
    // so its landmarks are not snapped exactly and its figures are its own, not the full one's.
    EXPECT_NE(e.tries[1 - k].error_after, f.tries[1 - k].error_after);
  }
  EXPECT_GT(compared, 0);
  EXPECT_TRUE(kDefaultRegisterDecideBeforeFinish);
}

TEST(RegistrationStage, MetricsReuseTheRegistrationsQueriesOnlyUntilTheNextIteration) {
  // result() takes the dense map and the flipped share of a registered M' from the
  // registration's own measure of it; an iteration after the registration changes M', and
  // the metrics must then be of the new M' (queried again), not the registration's.
  const ThreadLimit one(1);
  const Strip strip;
  const Mesh &a = strip.flat, &b = strip.bent;
  const Landmarks lm = identity_landmarks(a, 8);
  const MapOptions o = options(MapMode::fast, 1, RegisterMode::arap, RegisterStart::best);
  const SurfaceIndex on_b(b);
  SurfaceMapper mapper(a, b, lm, o);
  mapper.iterate();
  mapper.register_sides();
  for (bool after_iteration : {false, true}) {
    if (after_iteration) mapper.iterate();
    const MapResult r = mapper.result(true);
    const Mesh m1p = a.with_vertices(r.m1_as_m2);
    // The dense map and the flipped share a fresh query of this M' gives.
    const std::vector<MeshPoint> fresh = dense_map(r.m1_as_m2, on_b);
    ASSERT_EQ(r.m1_to_m2.size(), fresh.size());
    Index same_face = 0;
    for (size_t v = 0; v < fresh.size(); ++v) same_face += r.m1_to_m2[v].face == fresh[v].face;
    EXPECT_GE(same_face, static_cast<Index>(0.99 * static_cast<double>(fresh.size())))
        << (after_iteration ? "after an iteration" : "after the registration");
    EXPECT_NEAR(r.m1_as_m2_metrics.flipped_share, flipped_share(m1p, b, on_b), 1e-3);
    if (!after_iteration) {
      EXPECT_EQ(r.m1_as_m2_metrics.flipped_share, r.registration[0].flipped_after);
    }
  }
}

// End to end on a shared ground-truth pair: Sumner's horse reference and its
// first pose (8431 vertices, identity ground truth), 30 landmarks at
// farthest points with their exact images.
TEST(RegistrationStage, RegistrationBeatsLandmarksOnlyAndUnfoldsOnAGroundTruthPair) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh m1 =
      read_mesh(test::shared_data("gt-correspondence/sumner-deftransfer/horse/horse_ref.obj"));
  const Mesh m2 =
      read_mesh(test::shared_data("gt-correspondence/sumner-deftransfer/horse/horse-01.obj"));
  const Landmarks lm = identity_landmarks(m1, 30);
  const MapResult lo = map_surfaces(m1, m2, lm, options(MapMode::fast, 0, RegisterMode::none));
  const MapResult en = map_surfaces(m1, m2, lm, options(MapMode::fast, 3, RegisterMode::none));
  const MapResult reg = map_surfaces(m1, m2, lm, options(MapMode::fast, 3, RegisterMode::by_mode));
  ASSERT_TRUE(reg.registered);
  const Scalar e_lo = gt_mean(m1, m2, lo), e_en = gt_mean(m1, m2, en), e_reg = gt_mean(m1, m2, reg);
  std::printf(
      "GT mean LO %.4f, EN %.4f, EN+register %.4f; flipped EN %.4f, reg %.4f; "
      "coverage EN %.3f, reg %.3f; register %.2f s\n",
      e_lo, e_en, e_reg, en.m1_as_m2_metrics.flipped_share, reg.m1_as_m2_metrics.flipped_share,
      en.m1_as_m2_metrics.coverage, reg.m1_as_m2_metrics.coverage, reg.timings.registration);
  EXPECT_LT(e_reg, e_lo);
  EXPECT_LT(reg.m1_as_m2_metrics.flipped_share, en.m1_as_m2_metrics.flipped_share);
  EXPECT_LT(reg.m2_as_m1_metrics.flipped_share, en.m2_as_m1_metrics.flipped_share);
  // The landmarks stay hard.
  for (const LandmarkPair& p : lm) {
    const Index v = p.src.vertices[0];
    EXPECT_LT((reg.m1_as_m2.row(v) - m2.vertices().row(p.dst.vertices[0])).norm(),
              1e-6 * m2.bbox_diagonal());
  }
  // Identity pose pair: the pre-alignment is close to a rigid motion.
  ASSERT_TRUE(reg.aligned);
  EXPECT_NEAR(reg.alignment.scale, 1.0, 0.1);
  for (const SideRegistration& side : reg.registration) {
    EXPECT_TRUE(side.accepted);
    EXPECT_EQ(side.stats.iteration_seconds.size(), static_cast<size_t>(side.stats.iterations));
  }
  // The region untangle (on by default) kept some re-solved regions here, and the metrics
  // are of the untangled M': result() reuses the registration's last measure of each side,
  // which must be that of the map it returns (a stale one would give the flips before it).
  Index kept = 0, averaged = 0;
  for (const SideRegistration& side : reg.registration) {
    kept += side.stats.untangle.regions_kept;
    averaged += side.averaged;
    // The averaging pass halves the maps' disagreement where it is kept.
    if (side.averaged) {
      EXPECT_LT(side.stats.average.disagreement_after,
                0.8 * side.stats.average.disagreement_before);
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GE(averaged, 1);  // one side here (with these landmarks GT 0.0097)
  const SurfaceIndex on_m2(m2), on_m1(m1);
  EXPECT_NEAR(reg.m1_as_m2_metrics.flipped_share,
              flipped_share(m1.with_vertices(reg.m1_as_m2), m2, on_m2), 1e-3);
  EXPECT_NEAR(reg.m2_as_m1_metrics.flipped_share,
              flipped_share(m2.with_vertices(reg.m2_as_m1), m1, on_m1), 1e-3);
  EXPECT_EQ(reg.m1_as_m2_metrics.flipped_share, reg.registration[0].flipped_after);
  EXPECT_EQ(reg.m2_as_m1_metrics.flipped_share, reg.registration[1].flipped_after);
}

// The demo pair (CGAL cow -> bull, data/demo's 36 landmarks, 1 iteration as
// the perf gate's map-cow-bull-fast): both sides are registered from the
// landmarks-only map and kept, each folding less than either least-squares map.
TEST(RegistrationStage, CowBullKeepsBothSidesFromTheLandmarksStart) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh cow = read_mesh(test::cgal_mesh("cow.off"));
  const Mesh bull = read_mesh(test::cgal_mesh("bull.off"));
  std::ifstream in(test::source_file("data/demo/cow_bull_landmarks.csv"));
  ASSERT_TRUE(in) << "data/demo/cow_bull_landmarks.csv";
  Landmarks lm;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    Index i = 0, j = 0;
    char comma = 0;
    ASSERT_TRUE(row >> i >> comma >> j) << line;
    lm.push_back({"", MeshPoint::at_vertex(i), MeshPoint::at_vertex(j)});
  }
  ASSERT_EQ(lm.size(), 36u);
  const MapResult r = map_surfaces(
      cow, bull, lm, options(MapMode::fast, 1, RegisterMode::arap, RegisterStart::landmarks));
  const SideRegistration& m1 = r.registration[0];
  const SideRegistration& m2 = r.registration[1];
  std::printf("M1': retried %d, start %s, accepted %d, error %.5f / LO %.5f -> %.5f\n", m1.retried,
              to_string(m1.start).c_str(), m1.accepted, m1.error_before, m1.error_landmarks_only,
              m1.error_after);
  // Since the search along the normal (3fdc426) M1' is kept from the first
  // start; before it, it was rejected there (1.35 % off the bull) and kept only
  // from the retry's enriched start. The retry path has no case in the shared
  // data now (every GT pair keeps both sides: perf-reports/ground-truth.md).
  EXPECT_FALSE(m1.retried);
  EXPECT_EQ(m1.start, RegisterStart::landmarks);
  EXPECT_TRUE(m1.accepted);
  EXPECT_LE(r.m1_as_m2_metrics.flipped_share,
            std::min(m1.flipped_before, m1.flipped_landmarks_only));
  EXPECT_FALSE(m2.retried);
  EXPECT_EQ(m2.start, RegisterStart::landmarks);
  EXPECT_TRUE(m2.accepted);
}

}  // namespace lsmap
