#pragma once
/// @file approximation.h
/// Approximation error of a mapped mesh to a target surface (DESIGN §4): for
/// every vertex of the mapped mesh (e.g. M1'), the distance to the closest
/// point on the target's surface (e.g. M2), divided by the target's bounding
/// box diagonal. The symmetric number (M2' to M1) is the same call with the
/// other pair of meshes.

#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// Summary of approximation_error(). All distances are relative to
/// `normalizer` (the target's bounding box diagonal).
struct ApproximationError {
  Scalar mean = 0;  ///< mean relative distance over the evaluated vertices
  Scalar rms = 0;   ///< root mean square relative distance
  Scalar max = 0;   ///< largest relative distance
  /// Number of evaluated vertices: the vertices of `mapped` that some face
  /// references (unreferenced vertices carry no surface and are left out).
  Index evaluated = 0;
  /// The target's bounding box diagonal that every distance was divided by.
  Scalar normalizer = 0;
  /// Relative distance of every vertex of `mapped` (all of them, unreferenced
  /// ones included, although those do not enter the summary); empty unless
  /// requested.
  Vector per_vertex;
};

/// Distances from the vertices of `mapped` to the surface of `target`,
/// relative to target.bbox_diagonal(). Closest points come from the Embree
/// index of lsmap::spatial, queried in parallel (TBB).
///
/// @param mapped      the mesh whose vertices are measured (any connectivity).
/// @param target      the surface they should lie on.
/// @param per_vertex  also fill ApproximationError::per_vertex.
/// @throws InputError if `target` has no faces or a zero bounding box diagonal.
ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       bool per_vertex = false);

/// approximation_error() through a prebuilt index of the target (a mapper
/// keeps one per side), instead of building its BVH for this one call.
/// `target_index` must index `target`.
/// @throws InputError as approximation_error().
ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const SurfaceIndex& target_index, bool per_vertex = false);

/// approximation_error() from the index's answers already in hand: `closest` is
/// SurfaceIndex::closest_points() of mapped's vertices on `target` (the same numbers as the
/// overload above, which calls this one; the mapper's registration keeps the hits for its
/// dense maps). Distances are the hits' own.
/// @throws InputError as approximation_error(), or if `closest` does not have one hit per
///         vertex of `mapped`.
ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const std::vector<SurfacePoint>& closest,
                                       bool per_vertex = false);

/// approximation_error() from closest points already found: `closest[v]` is the
/// closest point on `target` to vertex v of `mapped` (the dense map that
/// dense_map() returns), so the mapper's metrics do not query the BVH a second
/// time for the same vertices. Distances are |vertex - closest point|.
/// @throws InputError as approximation_error(), or if `closest` does not have
///         one point per vertex of `mapped` or a point lies outside `target`.
ApproximationError approximation_error(const Mesh& mapped, const Mesh& target,
                                       const std::vector<MeshPoint>& closest,
                                       bool per_vertex = false);

}  // namespace lsmap
