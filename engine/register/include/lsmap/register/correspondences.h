#pragma once
/// @file correspondences.h
/// The data term of register_surface(): for every vertex of the moving mesh, its closest point
/// on the target's triangles (Embree, through SurfaceIndex), kept only where it is plausible.

#include <cstdint>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/mesh/volume.h"  // signed_volume6, for the callers of this header
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// Unit area-weighted vertex normals of the mesh (faces, positions); zero for a vertex whose
/// faces are all degenerate or that no face references.
Points vertex_normals(const Points& positions, const Triangles& faces);

/// What a registration needs to know about its target, computed once.
struct TargetSurface {
  /// @param flip_normals  reverse the target's normals (the source is wound the other way).
  TargetSurface(const Mesh& mesh, const SurfaceIndex& index, bool flip_normals);
  const Mesh* mesh;
  const SurfaceIndex* index;
  Points normals;  ///< unit vertex normals, oriented like the source
  /// Per face, bit c set when side c (corner c -> c+1) lies on a boundary (or non-manifold) edge.
  std::vector<std::uint8_t> boundary_sides;
  Scalar mean_edge_length = 0;  ///< over the target's unique edges
  Adjacency faces_of_vertex;    ///< the target's vertex -> faces
  /// Per face, a bounding sphere (centroid, largest corner distance): the local re-projection
  /// skips a face whose sphere is farther than the best point found so far.
  Points face_centers;
  Vector face_radii;
};

/// When a closest-point pair is rejected.
struct CorrespondenceOptions {
  /// Rejected when the moving vertex's normal and the target's interpolated normal at the
  /// closest point are more than this many degrees apart (a vertex facing the wrong way is on
  /// the wrong side of a thin part, or its region is twisted; pulling it in locks that in).
  Scalar max_normal_angle_degrees = 60;
  /// Rejected when the distance exceeds this multiple of the median distance of the pairs that
  /// passed the normal test (0: no distance test).
  Scalar outlier_factor = 3;
  /// ... but never below this many mean edge lengths of the target, so a
  /// nearly converged map (median ~ 0) does not reject everything.
  Scalar min_outlier_distance_edges = 1;
  /// Rejected when the closest point lies on the target's boundary (a hole's rim: the true
  /// partner is missing, not there).
  bool reject_boundary = true;
  /// A vertex that moved less than this many mean target edges since its last exact (Embree)
  /// query is re-projected onto the target faces around its previous closest face only (the
  /// faces of that face's corners): exact there, ~5x cheaper than a BVH query, and it only
  /// differs from the global answer when the surface comes back within one ring. 0: always
  /// the exact query.
  Scalar local_search_edges = 0.5;
  /// A pair the normal test rejects is replaced by the nearest point along the vertex's normal
  /// (both ways, within this many mean target edges) that passes it: a vertex lying against the
  /// opposite sheet of a thin part is pulled back to its own. Such a pair's distance test is
  /// 3 times looser than the closest points' (outlier_factor). 0: reject only.
  Scalar normal_ray_search_edges = 20;
};

/// The pairs of one iteration.
struct Correspondences {
  std::vector<SurfacePoint> hits;  ///< per vertex: its closest point on the target (raw)
  Points queried_at;        ///< per vertex: its position at its last exact query (NaN: never)
  Index exact_queries = 0;  ///< BVH queries of this call (the others were local)
  Points targets;           ///< per vertex: its closest point (accepted) or its own position
  std::vector<std::uint8_t> accepted;  ///< per vertex: 1 if the pair is used
  Index rejected_normal = 0;           ///< pairs rejected by the normal test
  Index rejected_distance = 0;         ///< ... by the distance test
  Index rejected_boundary = 0;         ///< ... on the target's boundary
  Scalar median_distance = 0;          ///< median distance of the pairs that passed the normal test
  Scalar mean_accepted_distance = 0;   ///< mean distance of the accepted pairs
};

/// Per-vertex flags of find_correspondences().
enum CorrespondenceFlag : std::uint8_t {
  kSkipVertex = 1,      ///< leave the vertex out (not accepted, its own position as target)
  kMayHitBoundary = 2,  ///< the vertex lies on the source's boundary: a hit on the target's
                        ///< boundary is its partner's rim, not a hole (no boundary rejection)
};

/// Closest points of every row of `positions` on the target (in parallel when `parallel`),
/// then the tests of `options`. `normals` are the moving mesh's unit vertex normals; a vertex
/// with a zero normal is not tested for its angle. `flags` (optional: empty or one entry per
/// vertex) holds CorrespondenceFlag bits. `previous` (optional) is the result of the last call
/// for the same mesh: the distance from each vertex to its previous closest point bounds the
/// search (that point is still on the target), which makes a query several times cheaper than
/// an unbounded one once the mesh moves little between iterations. The result does not depend
/// on whether `previous` is given (ties between equally close faces aside).
/// @throws InputError if normals / flags do not have one row per position.
Correspondences find_correspondences(const TargetSurface& target, const Points& positions,
                                     const Points& normals, const CorrespondenceOptions& options,
                                     const std::vector<std::uint8_t>& flags = {},
                                     bool parallel = true,
                                     const Correspondences* previous = nullptr);

/// The backward pairs of the coverage term: for every sample vertex t of the target, its closest
/// point q on the moving mesh (`moving_index` indexes the moving mesh at its current positions);
/// a pair that passes the normal and distance tests of `options` asks the corner of q's face
/// with the largest weight to move by t - q. Holes of the map (target regions that no part of
/// M' lies on) pull the nearest part of M' over them, which the forward pairs never do.
struct CoveragePulls {
  Points displacement;       ///< per moving vertex: mean requested displacement (0 if none)
  std::vector<Index> count;  ///< per moving vertex: pairs pulling it
  Index accepted = 0;        ///< accepted backward pairs
};

/// See CoveragePulls. `target_samples` are target vertex ids; `moving_normals` the moving
/// mesh's unit vertex normals (interpolated at q for the normal test).
CoveragePulls coverage_pulls(const TargetSurface& target, const std::vector<Index>& target_samples,
                             const SurfaceIndex& moving_index, const Points& moving_normals,
                             const CorrespondenceOptions& options, bool parallel = true);

}  // namespace lsmap
