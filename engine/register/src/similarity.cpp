#include "lsmap/register/similarity.h"

#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

Vec3 Similarity::apply(const Vec3& x) const { return scale * (rotation * x) + translation; }

Points Similarity::apply(const Points& x) const {
  Points y = (x * rotation.transpose()) * scale;
  y.rowwise() += translation.transpose();
  return y;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.scale = 1 / scale;
  inv.rotation = rotation.transpose();
  inv.translation = -(inv.scale * (inv.rotation * translation));
  return inv;
}

Similarity fit_similarity(const Points& from, const Points& to, bool with_scale) {
  const char* where = "fit_similarity";
  if (from.rows() != to.rows())
    throw_input_error(where, "",
                      "expected as many target points as source points, got " +
                          std::to_string(to.rows()) + " for " + std::to_string(from.rows()));
  if (from.rows() < 3)
    throw_input_error(where, "",
                      "expected at least 3 point pairs, got " + std::to_string(from.rows()));
  if (!from.allFinite() || !to.allFinite())
    throw_input_error(where, "", "expected finite coordinates");

  const Scalar n = static_cast<Scalar>(from.rows());
  const Vec3 mean_from = from.colwise().mean().transpose();
  const Vec3 mean_to = to.colwise().mean().transpose();
  const Points X = from.rowwise() - mean_from.transpose();
  const Points Y = to.rowwise() - mean_to.transpose();

  // Spread of the source points: singular values of the centred rows (computed on the rows, not
  // on their covariance, so exactly collinear points give round-off of 1e-16, not 1e-8). Two
  // vanishing ones mean collinear (or coincident) points, whose rotation about the line is
  // undetermined.
  const Vec3 spread = Eigen::JacobiSVD<Matrix>(Matrix(X)).singularValues();  // descending
  if (!(spread(0) > 0))
    throw_input_error(where, "",
                      "the source points are coincident: expected 3 non-collinear points");
  if (spread(1) <= 1e-9 * spread(0))
    throw_input_error(where, "",
                      "the source points are collinear: expected 3 non-collinear points");

  // Cross-covariance Sigma = (1/n) sum (y - mean_to)(x - mean_from)^T = U D V^T.
  const Eigen::Matrix3d sigma = (Y.transpose() * X) / n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3 s = Vec3::Ones();
  // Umeyama's S: flip the weakest direction when U V^T would be a reflection.
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2) = -1;

  Similarity out;
  out.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  const Scalar var_from = X.squaredNorm() / n;
  out.scale = with_scale ? svd.singularValues().dot(s) / var_from : 1;
  out.translation = mean_to - out.scale * (out.rotation * mean_from);
  return out;
}

}  // namespace lsmap
