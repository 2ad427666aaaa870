// Similarity fit (Umeyama): exact recovery from noise-free pairs, the rigid variant, mirrored
// inputs, and the errors for too few or degenerate points.
#include "lsmap/register/similarity.h"

#include <gtest/gtest.h>

#include <random>

#include "lsmap/core/error.h"

namespace lsmap {
namespace {

Points random_points(Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Scalar> u(-1, 1);
  Points P(n, 3);
  for (Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) P(i, c) = u(rng);
  return P;
}

Similarity known_similarity() {
  Similarity s;
  s.scale = 2.75;
  s.rotation = Eigen::AngleAxisd(2.1, Vec3(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  s.translation = Vec3(10.5, -3.25, 7);
  return s;
}

TEST(Similarity, ApplyAndInverseRoundTrip) {
  const Similarity s = known_similarity();
  const Points P = random_points(20, 1);
  const Points back = s.inverse().apply(s.apply(P));
  EXPECT_LT((back - P).cwiseAbs().maxCoeff(), 1e-13);
  const Vec3 x(0.1, 0.2, 0.3);
  // One point by hand: s R x + t.
  EXPECT_LT((s.apply(x) - (2.75 * (s.rotation * x) + s.translation)).norm(), 1e-15);
  EXPECT_LT((s.apply(P).row(3).transpose() - s.apply(Vec3(P.row(3).transpose()))).norm(), 1e-14);
}

TEST(Similarity, RecoversAKnownSimilarityExactly) {
  const Similarity truth = known_similarity();
  for (Index n : {3, 4, 30}) {
    const Points from = random_points(n, 7 + static_cast<unsigned>(n));
    const Similarity fit = fit_similarity(from, truth.apply(from));
    EXPECT_NEAR(fit.scale, truth.scale, 1e-12) << n;
    EXPECT_LT((fit.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12) << n;
    EXPECT_LT((fit.translation - truth.translation).cwiseAbs().maxCoeff(), 1e-11) << n;
    EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(Similarity, RigidFitRecoversARigidMotionAndKeepsScaleOne) {
  Similarity truth = known_similarity();
  truth.scale = 1;
  const Points from = random_points(10, 3);
  const Similarity fit = fit_similarity(from, truth.apply(from), /*with_scale=*/false);
  EXPECT_EQ(fit.scale, 1.0);
  EXPECT_LT((fit.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((fit.translation - truth.translation).cwiseAbs().maxCoeff(), 1e-12);

  // On scaled targets the rigid fit keeps scale 1 and still finds the rotation; its translation
  // is the one of the centroids: t = mean(to) - R mean(from).
  truth.scale = 3;
  const Points to = truth.apply(from);
  const Similarity rigid = fit_similarity(from, to, false);
  EXPECT_EQ(rigid.scale, 1.0);
  EXPECT_LT((rigid.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12);
  const Vec3 expected_t =
      to.colwise().mean().transpose() - truth.rotation * from.colwise().mean().transpose();
  EXPECT_LT((rigid.translation - expected_t).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Similarity, PlanarPointsGiveTheExactFitToo) {
  // Three points (always coplanar) and a flat grid: the cross-covariance has rank 2.
  Points from(4, 3);
  from << 0, 0, 0, 1, 0, 0, 0, 2, 0, 1, 2, 0;
  const Similarity truth = known_similarity();
  const Similarity fit = fit_similarity(from, truth.apply(from));
  EXPECT_NEAR(fit.scale, truth.scale, 1e-12);
  EXPECT_LT((fit.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12);
  const Similarity fit3 = fit_similarity(from.topRows(3), truth.apply(Points(from.topRows(3))));
  EXPECT_LT((fit3.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Similarity, MirroredTargetsStillGiveAProperRotation) {
  // The best orthogonal map would be the mirror diag(1, 1, -1); a rotation is returned instead.
  const Points from = random_points(12, 5);
  Points to = from;
  to.col(2) *= -1;
  const Similarity fit = fit_similarity(from, to);
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((fit.rotation * fit.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_GT(fit.scale, 0);
}

TEST(Similarity, ThrowsOnTooFewOrDegeneratePoints) {
  const Points two = random_points(2, 2);
  EXPECT_THROW(fit_similarity(two, two), InputError);
  Points line(5, 3);
  for (Index i = 0; i < 5; ++i)
    line.row(i) = Vec3(1, 2, 3).transpose() * (0.3 * i) + Vec3(4, 5, 6).transpose();
  EXPECT_THROW(fit_similarity(line, line), InputError);
  EXPECT_THROW(fit_similarity(line, line, false), InputError);
  const Points same = Points::Constant(4, 3, 1.5);
  EXPECT_THROW(fit_similarity(same, same), InputError);
  const Points three = random_points(3, 4);
  EXPECT_THROW(fit_similarity(three, random_points(4, 4)), InputError);
  Points bad = three;
  bad(1, 1) = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_THROW(fit_similarity(bad, three), InputError);
  try {
    fit_similarity(line, line);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lsmap
