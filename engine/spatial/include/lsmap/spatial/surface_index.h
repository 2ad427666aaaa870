#pragma once
/// @file surface_index.h
/// Closest points on a triangle surface and ray casting, through an Embree BVH.
/// Embree works in single precision: it only culls; distances, points and
/// barycentric weights are computed in double from the mesh's own positions.

#include <limits>
#include <memory>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// A point on a mesh surface.
struct SurfacePoint {
  Index face = -1;              ///< -1 when nothing was found within the search radius
  Vec3 weights = Vec3::Zero();  ///< barycentric weights of the face's corners (order of faces())
  Vec3 point = Vec3::Zero();    ///< the point itself
  Scalar distance = std::numeric_limits<Scalar>::infinity();  ///< distance to the query
  bool found() const { return face >= 0; }
};

/// A ray hit.
struct RayHit {
  Index face = -1;  ///< -1 for a miss
  Scalar t = std::numeric_limits<Scalar>::infinity();
  Vec3 weights = Vec3::Zero();  ///< barycentric weights in the face's corner order
  bool hit() const { return face >= 0; }
};

/// A BVH over a mesh's triangles for closest-point queries and ray casts.
/// Thread-safe for concurrent queries once constructed. The mesh must outlive the index.
class SurfaceIndex {
 public:
  /// Builds the BVH (Embree, single precision; answers are refined in double).
  /// @throws ResourceError if Embree runs out of memory or cannot use this CPU;
  ///         InputError for any other Embree failure, naming the mesh.
  explicit SurfaceIndex(const Mesh& mesh);
  ~SurfaceIndex();
  SurfaceIndex(SurfaceIndex&&) noexcept;
  SurfaceIndex& operator=(SurfaceIndex&&) noexcept;

  /// Closest point on the surface to q, searching within max_distance
  /// (infinite by default). Degenerate faces are skipped unless all are degenerate.
  SurfacePoint closest_point(const Vec3& q,
                             Scalar max_distance = std::numeric_limits<Scalar>::infinity()) const;

  /// closest_point() for every row of `queries`, in parallel (TBB).
  std::vector<SurfacePoint> closest_points(
      const Points& queries, Scalar max_distance = std::numeric_limits<Scalar>::infinity()) const;

  /// First intersection of the ray origin + t·direction, t in [t_near, t_far].
  RayHit intersect(const Vec3& origin, const Vec3& direction, Scalar t_near = 0,
                   Scalar t_far = std::numeric_limits<Scalar>::infinity()) const;

  const Mesh& mesh() const { return *mesh_; }

 private:
  struct Impl;
  const Mesh* mesh_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lsmap
