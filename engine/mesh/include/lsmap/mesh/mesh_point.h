#pragma once
/// @file mesh_point.h
/// A point on a mesh surface (a vertex, or a point inside a triangle), and a
/// landmark pair linking a point of M1 to a point of M2.

#include <array>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// A point on a mesh: vertex `vertices[0]` (weights (1, 0, 0), face -1) or the
/// point Σ weights[c] · vertex(vertices[c]) on face `face`. A constraint on a
/// MeshPoint is one least-squares row with these three weights (thesis §6.3.3).
struct MeshPoint {
  std::array<Index, 3> vertices{-1, -1, -1};
  Vec3 weights = Vec3(1, 0, 0);
  Index face = -1;

  /// The vertex v itself.
  static MeshPoint at_vertex(Index v);
  /// The point with barycentric weights w (corner order of mesh.faces().row(f)) on face f.
  /// w is renormalised to sum exactly 1.
  /// @throws InputError naming the mesh and the face if f is out of range or w fails
  ///         valid_barycentric_weights().
  static MeshPoint on_face(const Mesh& mesh, Index f, const Vec3& w);

  bool is_vertex() const { return face < 0; }
  /// Position of the point on a mesh with these vertex positions.
  Vec3 position(const Points& vertices_xyz) const;
  /// The corner with the largest weight (the vertex itself for a vertex point).
  Index nearest_vertex() const;
};

/// True if w can be the barycentric weights of a point on a face: finite,
/// non-negative to 1e-9 and summing to 1 to 1e-6 (the tolerances of
/// MeshPoint::on_face and of landmark files). Never throws.
bool valid_barycentric_weights(const Vec3& w);

/// True if p indexes into `mesh`: a vertex point's vertex, or a face point's
/// face and its three corners, are in range. Never throws.
bool indexes_into(const Mesh& mesh, const MeshPoint& p);

/// One landmark pair: a point of M1 and the point of M2 it corresponds to.
struct LandmarkPair {
  std::string name;  ///< optional (from JSON / .pp files)
  MeshPoint src;     ///< on M1
  MeshPoint dst;     ///< on M2
};

using Landmarks = std::vector<LandmarkPair>;

}  // namespace lsmap
