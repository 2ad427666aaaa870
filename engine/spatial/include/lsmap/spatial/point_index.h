#pragma once
/// @file point_index.h
/// Nearest point among a fixed set of points (e.g. the vertices of a mesh),
/// through an Embree BVH culled in single precision, answered in double.

#include <limits>
#include <memory>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap {

/// The nearest of a set of points.
struct NearestPoint {
  Index index = -1;  ///< row of the point set; -1 if none within the radius
  Scalar distance = std::numeric_limits<Scalar>::infinity();
  bool found() const { return index >= 0; }
};

/// Nearest-neighbour queries over a fixed point set. Thread-safe queries.
class PointIndex {
 public:
  /// Indexes all rows of `points` (copied).
  /// @throws ResourceError if Embree runs out of memory or cannot use this CPU;
  ///         InputError for any other Embree failure.
  explicit PointIndex(const Points& points);
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  PointIndex& operator=(PointIndex&&) noexcept;

  /// Nearest indexed point to q within max_distance.
  NearestPoint nearest(const Vec3& q,
                       Scalar max_distance = std::numeric_limits<Scalar>::infinity()) const;
  /// nearest() for every row of `queries`, in parallel (TBB).
  std::vector<NearestPoint> nearest_all(
      const Points& queries, Scalar max_distance = std::numeric_limits<Scalar>::infinity()) const;

  /// Every indexed point within `radius` of q (distance <= radius), ascending.
  std::vector<Index> within(const Vec3& q, Scalar radius) const;

  Index size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lsmap
