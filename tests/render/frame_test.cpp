// The figures' common camera frame: PCA of a known point cloud, the up axis
// and a camera fitted to several point sets.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "lsmap/core/error.h"
#include "lsmap/render/camera.h"

namespace lsmap {
namespace {

// The 8 corners and 6 face centres of a box with half-sizes h, rotated by R
// about the origin and moved to c.
Points box_cloud(const Vec3& h, const Eigen::Matrix3d& R, const Vec3& c) {
  Points p(14, 3);
  int r = 0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 q((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
    p.row(r++) = (R * q + c).transpose();
  }
  for (int a = 0; a < 3; ++a) {
    for (const Scalar s : {-1.0, 1.0}) {
      Vec3 q = Vec3::Zero();
      q[a] = s * h[a];
      p.row(r++) = (R * q + c).transpose();
    }
  }
  return p;
}

TEST(Frame, PcaOfAKnownCloud) {
  // A "quadruped" box: long along x (4), tall along y (2), thin along z (1).
  const Vec3 c(3, -1, 2);
  const Points p = box_cloud(Vec3(4, 2, 1), Eigen::Matrix3d::Identity(), c);
  const Frame f = pca_frame(p);
  EXPECT_LT((f.origin - c).norm(), 1e-12);
  // y-up (thinnest along z), front looks along -z at the broad side.
  EXPECT_LT((f.axes.col(1) - Vec3::UnitY()).norm(), 1e-9);
  EXPECT_LT((f.axes.col(2) - Vec3::UnitZ()).norm(), 1e-9);
  EXPECT_LT((f.axes.col(0) - Vec3::UnitX()).norm(), 1e-9);
  EXPECT_NEAR(f.axes.determinant(), 1, 1e-12);

  // The same box tilted 20 degrees about y: Z follows the thin axis, Y stays up.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(20 * M_PI / 180, Vec3::UnitY()).toRotationMatrix();
  const Frame g = pca_frame(box_cloud(Vec3(4, 2, 1), R, c));
  EXPECT_LT((g.axes.col(1) - Vec3::UnitY()).norm(), 1e-9);
  EXPECT_LT((g.axes.col(2) - R.col(2)).norm(), 1e-9);
  EXPECT_NEAR(g.axes.determinant(), 1, 1e-12);
}

TEST(Frame, AutomaticUpForZUpShapes) {
  // A z-up horse: thin along x, long along y, tall (less) along z -> up = z, front
  // faces the flank (looks along x).
  const Frame horse =
      pca_frame(box_cloud(Vec3(0.4, 2, 1.5), Eigen::Matrix3d::Identity(), Vec3::Zero()));
  EXPECT_LT((horse.axes.col(1) - Vec3::UnitZ()).norm(), 1e-9);
  EXPECT_NEAR(std::abs(horse.axes.col(2).x()), 1, 1e-9);
  // A z-up standing figure facing y (thin along y): up = z.
  const Frame david =
      pca_frame(box_cloud(Vec3(1.6, 0.3, 1.8), Eigen::Matrix3d::Identity(), Vec3::Zero()));
  EXPECT_LT((david.axes.col(1) - Vec3::UnitZ()).norm(), 1e-9);
  EXPECT_NEAR(std::abs(david.axes.col(2).y()), 1, 1e-9);
  // An explicit up wins; Z is then the thinnest direction orthogonal to it.
  const Frame forced = pca_frame(
      box_cloud(Vec3(0.4, 2, 1.5), Eigen::Matrix3d::Identity(), Vec3::Zero()), UpAxis::minus_y);
  EXPECT_LT((forced.axes.col(1) + Vec3::UnitY()).norm(), 1e-9);
  EXPECT_NEAR(std::abs(forced.axes.col(2).x()), 1, 1e-9);
  EXPECT_EQ(parse_up_axis("-z"), UpAxis::minus_z);
  EXPECT_EQ(parse_up_axis("auto"), UpAxis::automatic);
  EXPECT_THROW(parse_up_axis("w"), UsageError);
  // Too few points: the world axes with the chosen up.
  const Frame two = pca_frame(Points::Zero(2, 3), UpAxis::z);
  EXPECT_LT((two.axes.col(1) - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(two.axes.determinant(), 1, 1e-12);
}

TEST(Frame, OneCameraSeesEveryPointSetInsideTheImage) {
  const Points a = box_cloud(Vec3(4, 2, 1), Eigen::Matrix3d::Identity(), Vec3::Zero());
  const Points b = box_cloud(Vec3(1, 1, 1), Eigen::Matrix3d::Identity(), Vec3(6, 0, 0));
  const Frame f = pca_frame(a);
  for (const View v : {View::front, View::side, View::top, View::three_quarter}) {
    const Camera cam = fit_camera({&a, &b}, v, f, 300, 200);
    bool touches = false;
    for (const Points* p : {&a, &b}) {
      for (Index i = 0; i < p->rows(); ++i) {
        const Vec3 q = cam.project(p->row(i).transpose());
        EXPECT_GE(q.x(), 0);
        EXPECT_LE(q.x(), 300);
        EXPECT_GE(q.y(), 0);
        EXPECT_LE(q.y(), 200);
        EXPECT_GT(q.z(), 0) << "a point behind the rays' origins";
        touches |= q.x() < 0.1 * 300 || q.x() > 0.9 * 300 || q.y() < 0.1 * 200 || q.y() > 0.9 * 200;
      }
    }
    EXPECT_TRUE(touches) << to_string(v) << ": fitted, not just inside";
  }
  // Front in this frame looks along -Z with Y up: the box's x runs to the right.
  const Camera front = fit_camera({&a}, View::front, f, 300, 200);
  EXPECT_LT((front.forward + Vec3::UnitZ()).norm(), 1e-9);
  EXPECT_LT((front.up - Vec3::UnitY()).norm(), 1e-9);
  EXPECT_LT((front.right - Vec3::UnitX()).norm(), 1e-9);
  EXPECT_THROW(fit_camera({&a}, View::front, f, 0, 10), UsageError);
}

}  // namespace
}  // namespace lsmap
