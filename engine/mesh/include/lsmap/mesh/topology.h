#pragma once
/// @file topology.h
/// Combinatorial structure of a triangle mesh: unique edges, adjacency in
/// compressed (CSR) form, connected components, boundary loops, and the
/// validation report `check_mesh` that `lsmap check` prints.
///
/// Conventions used throughout:
/// - side c of face f is the directed edge from corner c to corner (c+1) mod 3,
///   i.e. from faces(f, c) to faces(f, (c+1) % 3);
/// - a side whose two ends are the same vertex (a face with a repeated index)
///   belongs to no edge;
/// - every function is linear or O(F log F) in the face count and allocates
///   only its result and O(V + F) scratch.
///
/// Nothing here throws on "bad" meshes: non-manifold, degenerate, duplicate and
/// inconsistently oriented input is described, never rejected.

#include <array>
#include <string>
#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// A read-only view of one row of a compressed adjacency (a contiguous index range).
struct IndexRange {
  const Index* first = nullptr;
  const Index* last = nullptr;
  const Index* begin() const { return first; }
  const Index* end() const { return last; }
  /// Number of entries in the row.
  Index size() const { return static_cast<Index>(last - first); }
  bool empty() const { return first == last; }
  Index operator[](Index i) const { return first[i]; }
};

/// Compressed sparse rows: row i holds indices[offsets[i] .. offsets[i+1]).
/// `offsets` has rows()+1 entries (a single 0 for zero rows).
struct Adjacency {
  std::vector<Index> offsets{0};
  std::vector<Index> indices;

  /// Number of rows.
  Index rows() const { return static_cast<Index>(offsets.size()) - 1; }
  /// Entries of row i (no bounds check).
  IndexRange row(Index i) const {
    return {indices.data() + offsets[i], indices.data() + offsets[i + 1]};
  }
  /// Number of entries in row i.
  Index degree(Index i) const { return offsets[i + 1] - offsets[i]; }
};

/// The unique undirected edges of a mesh and their incidences.
struct EdgeTopology {
  /// E x 2 edge end points (a, b) with a < b, sorted lexicographically, so the
  /// edge ids are deterministic and independent of face order.
  Eigen::Matrix<Index, Eigen::Dynamic, 2, Eigen::RowMajor> endpoints;
  /// Number of face sides on each edge: 1 boundary, 2 manifold, > 2 non-manifold.
  /// A face with a repeated index may put two of its sides on one edge.
  IndexVector face_count;
  /// Edge -> faces: row e lists the face of every side on edge e (ascending;
  /// a face appears once per side it has on e). Rows have face_count[e] entries.
  Adjacency edge_faces;
  /// F x 3: face_edges(f, c) is the edge of side c (corner c -> corner c+1), or
  /// -1 when the side joins a vertex to itself.
  Triangles face_edges;

  /// Number of unique edges.
  Index num_edges() const { return static_cast<Index>(endpoints.rows()); }
  /// True if edge e has exactly one incident face side.
  bool is_boundary(Index e) const { return face_count[e] == 1; }
  /// True if edge e has more than two incident face sides.
  bool is_non_manifold(Index e) const { return face_count[e] > 2; }
};

/// Builds the unique undirected edges of `mesh` with their incident faces.
/// O(F + V) bucket pass plus per-vertex sorts of the (small) neighbour lists.
EdgeTopology edges(const Mesh& mesh);

/// Vertex -> faces: row v lists, in ascending order and once each, the faces that
/// reference v. Unreferenced vertices have empty rows. O(V + F).
Adjacency vertex_faces(const Mesh& mesh);

/// The side c (0..2, from corner c to corner c + 1) of face f that lies on edge
/// e (the first such side), or -1 if none does. Never throws.
int side_on_edge(const EdgeTopology& topology, Index f, Index e);

/// edges(mesh), for an algorithm (`what`, e.g. "Loop subdivision") that needs
/// every face to have three distinct vertex indices (a side with a repeated
/// index lies on no edge), as subdivision schemes do.
/// @throws InputError naming the mesh and the first such face: "<what> needs
///         three distinct vertex indices per face".
EdgeTopology edges_with_distinct_corners(const Mesh& mesh, const std::string& what);

/// Vertex -> vertices joined to it by an edge: row v lists its neighbours in
/// ascending order, once each. O(V + E) given the edges.
Adjacency vertex_vertices(const EdgeTopology& topology, Index num_vertices);
/// Convenience overload that builds the edges first.
Adjacency vertex_vertices(const Mesh& mesh);

/// Face adjacency across manifold edges: F x 3 matrix whose entry (f, c) is the
/// face on the other side of side c of f (corner c -> c+1) when that edge has
/// exactly two sides on two different faces, and -1 otherwise (boundary,
/// non-manifold edge, or a side joining a vertex to itself).
Triangles face_adjacency(const EdgeTopology& topology);
/// Convenience overload that builds the edges first.
Triangles face_adjacency(const Mesh& mesh);

/// Connected components of a mesh.
struct Components {
  /// Number of components. Every component has at least one face.
  Index count = 0;
  /// Per-vertex component id in 0..count-1, or -1 for an unreferenced vertex.
  IndexVector vertex_component;
  /// Per-face component id in 0..count-1.
  IndexVector face_component;
  /// The unreferenced ("isolated") vertices, ascending. They belong to no
  /// component and are not counted in `count`.
  std::vector<Index> isolated_vertices;
};

/// Connected components: two faces are in one component when they share a
/// vertex (so a "bowtie" of two triangles meeting at one vertex is one
/// component, and every referenced vertex lies in exactly one component).
/// Components are numbered in the order of their lowest face index.
/// O(F α(V)) with a union-find over the vertices.
Components connected_components(const Mesh& mesh);

/// The boundary (edges with exactly one face side) decomposed into loops.
///
/// Each loop is a list of distinct vertices v0, v1, ..., vk-1 where every
/// consecutive pair and the pair (vk-1, v0) is a boundary edge; a loop starts
/// along the direction in which its first edge's face traverses it, so on a
/// consistently oriented mesh every loop follows its faces' orientation. Where
/// several boundary edges meet at one vertex (a boundary pinch), the walk
/// prefers the continuation that agrees with the face orientation and splits
/// the walk into simple loops, so no vertex repeats inside a loop.
///
/// On an edge-manifold mesh every vertex has an even number of boundary edges
/// and every loop closes. With non-manifold edges (> 2 faces) a vertex can have
/// an odd number; the left-over boundary edges are then returned as open chains
/// (whose last and first vertices are not joined) after all closed loops.
/// Closed loops come in the order their walks start (ascending id of the first
/// unused boundary edge). O(E) given the edges.
std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh, const EdgeTopology& topology);
/// Convenience overload that builds the edges first.
std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh);

/// Number of face fans around every vertex: the incident faces of v split into
/// groups connected through edges that contain v. A manifold vertex has 1
/// (0 if unreferenced); a "pinch" vertex where two surface sheets touch has
/// more. O(F log F).
IndexVector vertex_fan_counts(const Mesh& mesh, const Adjacency& vertex_to_faces);

/// Vertices whose incident faces form more than one fan (pinch vertices), ascending.
std::vector<Index> non_manifold_vertices(const Mesh& mesh);

/// True if face f has a repeated vertex index.
bool has_repeated_index(const Mesh& mesh, Index f);

/// Faces that are degenerate: a repeated vertex index, or zero area, meaning
/// |(q-p) x (r-p)| <= relative_tolerance * (longest edge)^2 (which includes
/// three coincident points). Ascending face ids. O(F).
std::vector<Index> degenerate_faces(const Mesh& mesh, Scalar relative_tolerance = 1e-12);

/// Faces that reference the same vertices as a face with a lower id, in any
/// corner order or orientation (the first occurrence is not listed). Ascending.
/// O(F log F).
std::vector<Index> duplicate_faces(const Mesh& mesh);

/// Vertices that no face references, ascending. O(V + F).
std::vector<Index> unreferenced_vertices(const Mesh& mesh);

/// Manifold edges (exactly two sides, on two different faces) that both faces
/// traverse in the same direction, i.e. where the orientation flips. Edge ids
/// into `topology`, ascending.
std::vector<Index> inconsistent_orientation_edges(const Mesh& mesh, const EdgeTopology& topology);

/// Topology of one connected component.
struct ComponentCheck {
  Index vertices = 0;  ///< vertices of the component
  Index faces = 0;     ///< faces of the component
  Index edges = 0;     ///< unique edges of the component
  /// χ = V − E + F over this component.
  Index euler_characteristic = 0;
  /// g = (2 − χ − b) / 2 when the component is an orientable 2-manifold (no
  /// non-manifold edge or vertex, no face with a repeated index); −1 otherwise.
  Index genus = -1;
  Index boundary_loops = 0;  ///< boundary loops (and open chains) in this component
  Index boundary_edges = 0;  ///< edges with one face side
  /// The faces can be given one consistent orientation (flipping some of them):
  /// false for a Möbius-like component. Decided across manifold edges only.
  bool orientable = true;
  /// No edge of the component is traversed in the same direction by its two faces.
  bool consistently_oriented = true;
  Index non_manifold_edges = 0;              ///< edges with more than two faces
  Index non_manifold_vertices = 0;           ///< pinch vertices
  Index inconsistent_orientation_edges = 0;  ///< see inconsistent_orientation_edges()
};

/// Everything `lsmap check` reports about a mesh.
struct MeshCheck {
  Index vertices = 0;  ///< all vertices, unreferenced ones included
  Index faces = 0;
  Index edges = 0;  ///< unique undirected edges
  /// χ = V − E + F of the whole mesh over its referenced vertices.
  Index euler_characteristic = 0;
  std::vector<ComponentCheck> components;
  /// Boundary loops as returned by boundary_loops(); the number of closed ones
  /// is `closed_boundary_loops`, the rest are open chains (non-manifold input).
  std::vector<std::vector<Index>> boundary_loops;
  Index closed_boundary_loops = 0;
  Index boundary_edges = 0;
  /// Edges with more than two face sides, as (a, b) with a < b, ascending.
  std::vector<std::array<Index, 2>> non_manifold_edges;
  /// Pinch vertices: incident faces form more than one fan.
  std::vector<Index> non_manifold_vertices;
  /// Faces with a repeated index or zero area (see degenerate_faces()).
  std::vector<Index> degenerate_faces;
  /// How many of `degenerate_faces` have a repeated index (the rest have zero area).
  Index repeated_index_faces = 0;
  /// Later copies of a face with the same vertex set (see duplicate_faces()).
  std::vector<Index> duplicate_faces;
  std::vector<Index> unreferenced_vertices;
  /// Manifold edges whose two faces traverse them in the same direction, as (a, b), a < b.
  std::vector<std::array<Index, 2>> inconsistent_orientation_edges;
  /// Every component is orientable.
  bool orientable = true;

  /// True if every component is an orientable 2-manifold without boundary and
  /// there are no degenerate or duplicate faces.
  bool is_closed_manifold() const;
  /// True if there is exactly one component with a known genus, no degenerate
  /// or duplicate faces and no unreferenced vertices.
  bool is_clean_single_surface() const;
};

/// Runs every analysis of this header on `mesh` and gathers the result.
/// @param zero_area_tolerance  relative tolerance of degenerate_faces().
/// O(F log F); about a second for a mesh with a million vertices.
MeshCheck check_mesh(const Mesh& mesh, Scalar zero_area_tolerance = 1e-12);

}  // namespace lsmap
