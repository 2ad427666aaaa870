// ARAP energy pieces: robust weights, exact rotations of rigid motions, zero energy and the
// global step's fixed point at the rest shape.
#include "lsmap/register/arap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "lsmap/core/error.h"
#include "procedural.h"

namespace lsmap {
namespace {

TEST(Arap, WeightsOfARightIsoscelesGridAreTheCotangentFormula) {
  // Unit square split by one diagonal: the two right angles face the diagonal (cot 90 = 0, so the
  // diagonal gets only the floor), each side has one 45 degree corner opposite (cot 45 / 2).
  const Mesh m = test::grid(2, 2, 1, 1);
  const ArapModel model = make_arap_model(m);
  // grid(2, 2): faces (0, 1, 3) and (0, 3, 2); sides are 0-1, 1-3, 3-2, 2-0 and the diagonal 0-3.
  EXPECT_NEAR(-model.W.coeff(0, 1), 0.5, 1e-15);
  EXPECT_NEAR(-model.W.coeff(1, 3), 0.5, 1e-15);
  EXPECT_NEAR(model.mean_weight, 0.5, 1e-15);  // the diagonal's 0 is not counted in the mean
  EXPECT_NEAR(-model.W.coeff(0, 3), 1e-2 * 0.5, 1e-15);
  // Rows sum to zero.
  const Vector ones = Vector::Ones(4);
  EXPECT_LT((model.W * ones).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Arap, ObtuseCornersAreClampedAndWIsPositiveSemiDefinite) {
  // A flat triangle with a 170 degree corner: its cotangent is negative, clamped to 0.
  Points V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, 0.02, 0;
  Triangles F(1, 3);
  F << 0, 1, 2;
  const ArapModel model = make_arap_model(Mesh(V, F));
  for (Index i = 0; i < 3; ++i)
    for (Index j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LE(model.W.coeff(i, j), 0) << i << "," << j;
      }
  EXPECT_THROW(make_arap_model(Mesh(V, F), 0), InputError);
}

TEST(Arap, RigidMotionGivesItsRotationAndZeroEnergy) {
  const Mesh m = test::grid(7, 5, 3, 2);
  // Bend a little so the rest shape is not planar (rotations then fully determined).
  const Mesh curved = m.with_vertices(test::bend(m.vertices(), 2.5));
  const ArapModel model = make_arap_model(curved, 1.5);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  Points P = (model.rest * Q.transpose()).rowwise() + Vec3(3, -1, 2).transpose();
  const auto R = fit_rotations(model, P);
  for (const auto& Ri : R) EXPECT_LT((Ri - Q).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(arap_energy(model, P, R), 1e-20);
  // Serial and parallel agree exactly.
  const auto Rs = fit_rotations(model, P, false);
  for (std::size_t i = 0; i < R.size(); ++i) EXPECT_EQ(R[i], Rs[i]);
}

TEST(Arap, ClosedFormRotationsAreTheSvdsOnDeformedAndMirroredRings) {
  // Random deformations of a curved grid, some rings mirrored (det S < 0): the closed-form
  // polar factor is the SVD's rotation (det +1, the weakest direction flipped alike).
  const Mesh m = test::grid(9, 7, 3, 2);
  const Mesh curved = m.with_vertices(test::bend(m.vertices(), 2.5));
  const ArapModel model = make_arap_model(curved);
  std::srand(7);
  Points P = model.rest + 0.05 * Points::Random(model.rest.rows(), 3);
  for (Index i = 0; i < P.rows(); i += 5) P(i, 2) = -P(i, 2);  // mirror a few vertices
  const auto svd = fit_rotations(model, P);
  const auto closed = closed_form_rotations(model, P);
  const auto serial = closed_form_rotations(model, P, false);
  ASSERT_EQ(closed.size(), svd.size());
  Scalar worst = 0;
  for (std::size_t i = 0; i < svd.size(); ++i) {
    worst = std::max(worst, (closed[i] - svd[i]).cwiseAbs().maxCoeff());
    EXPECT_NEAR(closed[i].determinant(), 1.0, 1e-12);
    EXPECT_EQ(closed[i], serial[i]);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_THROW(closed_form_rotations(model, Points::Zero(3, 3)), InputError);
}

TEST(Arap, RestShapeIsTheGlobalStepsSolutionForIdentityRotations) {
  const Mesh m = test::grid(6, 6, 1, 1);
  const ArapModel model = make_arap_model(m.with_vertices(test::bend(m.vertices(), 0.8)));
  const std::vector<Eigen::Matrix3d> I(static_cast<std::size_t>(m.num_vertices()),
                                       Eigen::Matrix3d::Identity());
  const Points b = arap_rhs(model, I);
  const Points Wx = model.W * model.rest;
  EXPECT_LT((b - Wx).cwiseAbs().maxCoeff(), 1e-13);
  // The energy of a stretched copy is positive, and its gradient direction is W p - b.
  const Points stretched = model.rest * 1.1;
  EXPECT_GT(arap_energy(model, stretched, I), 0);
  // E(p) = p^T W p - 2 p^T b + const for fixed rotations: check the difference of two energies.
  const Scalar e0 = arap_energy(model, model.rest, I), e1 = arap_energy(model, stretched, I);
  const Points dp = stretched - model.rest;
  const Scalar quad = (dp.transpose() * (model.W * dp)).trace();
  EXPECT_NEAR(e1 - e0, quad, 1e-12);  // the linear term vanishes at the minimiser
  EXPECT_THROW(fit_rotations(model, Points::Zero(3, 3)), InputError);
}

}  // namespace
}  // namespace lsmap
