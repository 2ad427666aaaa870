#pragma once
/// @file similarity.h
/// Similarity transforms (scale, rotation, translation) and their least-squares
/// fit to paired points (Umeyama 1991): the rigid pre-alignment of M1 onto M2
/// from the landmarks.

#include "lsmap/core/types.h"

namespace lsmap {

/// x -> scale * rotation * x + translation.
struct Similarity {
  Scalar scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();

  /// The image of one point.
  Vec3 apply(const Vec3& x) const;
  /// The image of every row of `x` (row-wise).
  Points apply(const Points& x) const;
  /// The inverse transform: x -> (1/scale) R^T (x - translation). Undefined for scale 0.
  Similarity inverse() const;
};

/// Least-squares similarity (Umeyama 1991) minimising sum_i |s R from_i + t - to_i|^2 over paired
/// rows; with_scale = false gives the rigid fit (s = 1). R is a proper rotation (det +1) even
/// when the best orthogonal fit would be a reflection (mirrored point sets): the reflection-safe
/// variant of the closed form.
///
/// @throws InputError if the row counts differ, a coordinate is not finite, there are fewer
///         than 3 rows, or the `from` points are coincident or collinear (their spread across
///         the best-fit line is below 1e-9 of their spread along it), with a message saying so.
Similarity fit_similarity(const Points& from, const Points& to, bool with_scale = true);

}  // namespace lsmap
