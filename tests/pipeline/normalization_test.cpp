// Issue 15: the pipeline computes in unit frames, so a pair at any finite
// scale maps as at scale 1 (times the scale), and extents beyond double are
// refused naming the file.
#include "lsmap/pipeline/normalization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/pipeline/surface_mapper.h"

namespace lsmap {
namespace {

constexpr int kNu = 16, kNv = 10;

Mesh scaled(const Mesh& m, Scalar s, const std::string& source) {
  return Mesh(m.vertices() * s, m.faces(), {}, {}, source);
}

Landmarks ring_landmarks() {
  Landmarks l;
  for (Index v : {0, 4, 8, 12, 80, 84, 88, 92}) {
    l.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
  }
  return l;
}

// Largest |a - b s| over all coordinates, relative to the largest |b s|.
Scalar relative_difference(const Points& a, const Points& b, Scalar s) {
  Scalar worst = 0, size = 0;
  for (Index i = 0; i < a.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(a(i, k) / s - b(i, k)));
      size = std::max(size, std::abs(b(i, k)));
    }
  }
  return worst / size;
}

void expect_same_correspondences(const MapResult& a, const MapResult& b) {
  ASSERT_EQ(a.correspondences.size(), b.correspondences.size());
  for (std::size_t i = 0; i < a.correspondences.size(); ++i) {
    EXPECT_EQ(a.correspondences[i].src.face, b.correspondences[i].src.face) << i;
    EXPECT_EQ(a.correspondences[i].src.vertices, b.correspondences[i].src.vertices) << i;
    EXPECT_EQ(a.correspondences[i].dst.vertices, b.correspondences[i].dst.vertices) << i;
  }
}

}  // namespace

// Without the registration every step is a linear solve or a comparison of
// relative quantities, so the scaled pair's map is the scale-1 map times the
// scale to round-off (the scaled inputs differ from the exact products by
// round-off, 1e-16 relative: 1e150 is no power of two).
TEST(Normalization, ExtremeScalesGiveTheScaleOneMapTimesTheScale) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5, 0.03), b = test::torus(kNu, kNv, 1.0, 0.2, 0.03);
  MapOptions o;  // fast mode: enrichment and the guard
  o.iterations = 3;
  o.register_mode = RegisterMode::none;
  const MapResult base = map_surfaces(a, b, ring_landmarks(), o);
  ASSERT_GT(base.correspondences.size(), ring_landmarks().size());  // enrichment added pairs
  for (Scalar s : {1e150, 1e-200, 1e307, 3.0, 1e-5}) {
    SCOPED_TRACE(s);
    const MapResult r =
        map_surfaces(scaled(a, s, "a.off"), scaled(b, s, "b.off"), ring_landmarks(), o);
    EXPECT_LT(relative_difference(r.m1_as_m2, base.m1_as_m2, s), 1e-9);
    EXPECT_LT(relative_difference(r.m2_as_m1, base.m2_as_m1, s), 1e-9);
    ASSERT_TRUE(r.m1_as_m2.allFinite() && r.m2_as_m1.allFinite());
    expect_same_correspondences(r, base);
    // Relative metrics are the same numbers, and finite.
    EXPECT_NEAR(r.m1_as_m2_metrics.error.mean, base.m1_as_m2_metrics.error.mean,
                1e-9 * base.m1_as_m2_metrics.error.mean);
    EXPECT_NEAR(r.m2_as_m1_metrics.error.max, base.m2_as_m1_metrics.error.max,
                1e-9 * base.m2_as_m1_metrics.error.max);
    EXPECT_NEAR(r.m1_as_m2_metrics.round_trip, base.m1_as_m2_metrics.round_trip,
                1e-9 * base.m1_as_m2_metrics.round_trip);
    // The alignment is a similarity between the scaled meshes: same scale and rotation.
    EXPECT_NEAR(r.alignment.scale, base.alignment.scale, 1e-9 * base.alignment.scale);
    EXPECT_LT((r.alignment.rotation - base.alignment.rotation).norm(), 1e-9);
  }
}

// With the registration (the fast default) the maps at every scale are as good
// as at scale 1 and finite, but not equal to round-off: its search along the
// normal casts Embree's single-precision rays, and on these regular tori rays
// pass through edges, so a 1e-16 change of the input can turn a hit into a miss
// (a vertex then keeps its rejected pair). Measured at 3fdc426: M1' differs from
// the scale-1 map by up to 2 % of its size at one vertex, the mean
// approximation error by 5e-4 relative, the flipped share by one face of 320. Since the
// averaging pass (each side re-solved towards the midpoint of itself and the other side's
// inverse) a side's difference also reaches the other side: M2' differs by up to 6.7 % of its
// size at one vertex, with both sides averaged at every scale and the error checks below met.
TEST(Normalization, ExtremeScalesRegisterAsWellAsScaleOne) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5, 0.03), b = test::torus(kNu, kNv, 1.0, 0.2, 0.03);
  MapOptions o;
  o.iterations = 3;
  const MapResult base = map_surfaces(a, b, ring_landmarks(), o);
  ASSERT_TRUE(base.registered);
  for (Scalar s : {1e150, 1e-200, 1e307}) {
    SCOPED_TRACE(s);
    const MapResult r =
        map_surfaces(scaled(a, s, "a.off"), scaled(b, s, "b.off"), ring_landmarks(), o);
    ASSERT_TRUE(r.m1_as_m2.allFinite() && r.m2_as_m1.allFinite());
    expect_same_correspondences(r, base);  // the enrichment is before the registration
    EXPECT_LT(relative_difference(r.m1_as_m2, base.m1_as_m2, s), 0.1);
    EXPECT_LT(relative_difference(r.m2_as_m1, base.m2_as_m1, s), 0.1);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(r.registration[k].averaged, base.registration[k].averaged) << k;
    }
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(r.registration[k].accepted, base.registration[k].accepted) << k;
    }
    // Within 1 % of scale 1's error, or of round-off: with the on-sheet pass every free vertex
    // lies on the other surface, and the mean error is ~1e-17 of the diagonal at every scale.
    EXPECT_NEAR(r.m1_as_m2_metrics.error.mean, base.m1_as_m2_metrics.error.mean,
                std::max(0.01 * base.m1_as_m2_metrics.error.mean, 1e-12));
    EXPECT_NEAR(r.m2_as_m1_metrics.error.mean, base.m2_as_m1_metrics.error.mean,
                std::max(0.01 * base.m2_as_m1_metrics.error.mean, 1e-12));
    EXPECT_NEAR(r.m1_as_m2_metrics.flipped_share, base.m1_as_m2_metrics.flipped_share, 0.01);
  }
}

TEST(Normalization, MeshesOfDifferentScalesMapAsAtOneScale) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5, 0.03), b = test::torus(kNu, kNv, 1.0, 0.2, 0.03);
  MapOptions o;
  o.register_mode = RegisterMode::none;
  const MapResult base = map_surfaces(a, b, ring_landmarks(), o);
  const MapResult r =
      map_surfaces(scaled(a, 1e-100, "a.off"), scaled(b, 1e150, "b.off"), ring_landmarks(), o);
  EXPECT_LT(relative_difference(r.m1_as_m2, base.m1_as_m2, 1e150), 1e-9);   // M2's units
  EXPECT_LT(relative_difference(r.m2_as_m1, base.m2_as_m1, 1e-100), 1e-9);  // M1's units
  expect_same_correspondences(r, base);
  // x2 = S R x1 + t maps M1's landmarks near M2's: S carries the 1e250 ratio.
  ASSERT_TRUE(r.aligned);
  EXPECT_NEAR(r.alignment.scale / 1e250, base.alignment.scale, 1e-9);
}

TEST(Normalization, ExtentBeyondDoubleIsAnInputErrorNamingTheFile) {
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5, 0.03), b = test::torus(kNu, kNv, 1.0, 0.2, 0.03);
  try {
    map_surfaces(a, scaled(b, 1e308, "huge.off"), ring_landmarks());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.off: the bounding-box diagonal exceeds the "
                                         "largest double"),
              std::string::npos)
        << e.what();
  }
}

TEST(Normalization, ResultsBackInTheInputUnitsTranslateToo) {
  // A mesh far from the origin (center offset 1e4 diagonals) is translated
  // into its unit frame; the results come back at the offset.
  const Mesh a = test::torus(kNu, kNv, 1.0, 0.5, 0.03), b = test::torus(kNu, kNv, 1.0, 0.2, 0.03);
  Points far = b.vertices();
  far.col(0).array() += 3e4;
  const Mesh b_far(far, b.faces(), {}, {}, "far.off");
  const UnitMeshes unit(a, b_far);
  EXPECT_EQ(unit.frame(Side::m1).center, Vec3::Zero());  // near the origin: scale only
  EXPECT_NEAR(unit.frame(Side::m2).center.x(), 3e4, 1e-9);
  EXPECT_LT(unit.mesh(Side::m2).vertices().cwiseAbs().maxCoeff(), 1.0);
  MapOptions o;
  o.register_mode = RegisterMode::none;
  o.iterations = 0;  // landmarks only: a linear solve, no discrete choices
  const MapResult base = map_surfaces(a, b, ring_landmarks(), o);
  const MapResult r = map_surfaces(a, b_far, ring_landmarks(), o);
  Points expected = base.m1_as_m2;
  expected.col(0).array() += 3e4;
  EXPECT_LT((r.m1_as_m2 - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.m2_as_m1 - base.m2_as_m1).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace lsmap
