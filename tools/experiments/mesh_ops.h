#pragma once
/// @file mesh_ops.h
/// Mesh operations the experiment generator needs beyond the engine: √3
/// subdivision, a 1-to-2 bisection that roughly doubles the vertex count, face
/// removal with vertex compaction, geodesic (edge-graph) farthest-point
/// sampling and a smooth space warp. All deterministic. Edge-graph distances
/// are lsmap::EdgeGraphGeodesics' (lsmap/mesh/geodesic.h), nearest vertices
/// lsmap::PointIndex's (lsmap/spatial/point_index.h).

#include <functional>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap::experiments {

/// One step of Kobbelt's √3 subdivision of a closed, consistently oriented
/// edge-manifold mesh: a centroid vertex per face (vertex V + f), old vertices
/// smoothed with α_n = (4 − 2 cos(2π/n)) / 9, every old edge flipped. Result:
/// V + F vertices, 3F faces; faces ordered by old edge id (two per edge).
/// Throws InputError if the mesh has boundary, non-manifold or inconsistently
/// oriented edges.
Mesh sqrt3_subdivide(const Mesh& mesh);

/// "Matched bisection": the faces are paired across edges by a greedy maximal
/// matching of the dual graph: first every pair whose shared edge is the longest
/// edge of both faces, then the rest in Karp–Sipser order (faces with one free
/// neighbour first, else the lowest free face id), each taking its free neighbour
/// across its longest such edge. The shared edge of every pair gets its midpoint and both faces
/// are split in two through it; every unmatched face gets its centroid and is
/// split in three. Positions of old vertices are unchanged (a linear refinement,
/// the surface does not move). Vertex order: old vertices, edge midpoints by
/// edge id, centroids by face id. Result: V + F/2 + U/2 vertices and 2F + U
/// faces (U = unmatched faces). Throws InputError on repeated-index faces.
Mesh matched_bisect(const Mesh& mesh);

/// The faces with keep[f] true and the vertices they reference, in their old
/// order. `old_index`, if given, receives for each new vertex its old index.
Mesh keep_faces(const Mesh& mesh, const std::vector<bool>& keep,
                std::vector<Index>* old_index = nullptr);

/// k vertices by farthest-point sampling in edge-graph (approximately geodesic)
/// distance: lsmap::farthest_point_sampling() (lsmap/lsmesh/sampling.h) with
/// EdgeGraphGeodesics::distances_from(), starting at the vertex farthest in
/// space from the bounding-box centre. Vertices with allowed[v] false are never
/// chosen (empty = all allowed). Fewer than k when no reachable allowed vertex
/// is left at a positive distance.
std::vector<Index> farthest_point_sample(const Mesh& mesh, Index k,
                                         const std::vector<bool>& allowed = {});

/// For every query point, the index of the nearest vertex of `mesh`
/// (PointIndex::nearest_all()).
std::vector<Index> nearest_vertices(const Mesh& mesh, const Points& queries);

/// The mesh with every vertex moved by `warp`.
Mesh warped(const Mesh& mesh, const std::function<Vec3(const Vec3&)>& warp);

/// The same positions and faces without any attribute (lean output files).
Mesh geometry_only(const Mesh& mesh, const std::string& source);

}  // namespace lsmap::experiments
