#pragma once
/// @file geodesic.h
/// Approximate geodesic distances between surface points: shortest paths in a
/// mesh's edge graph (Dijkstra), with the two surface points joined to the
/// corners of their faces by straight segments.
///
/// The approximation: the distance between surface points p (on face f_p) and
/// q (on face f_q) is
///   min( |p − q| if f_p == f_q,
///        min over corners a of f_p, b of f_q of |p − a| + d_G(a, b) + |b − q| ),
/// where d_G is the shortest-path length along mesh edges (Euclidean edge
/// lengths). A point that is a vertex is its own single corner. Edge paths are
/// never shorter than the true geodesic, so the result overestimates it, typically by
/// several percent on irregular triangulations (up to √2 − 1 on a regular grid in
/// the worst direction), and never underestimates the Euclidean distance.
/// Points on different connected components are at distance +infinity.

#include <limits>
#include <memory>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// The edge graph of a mesh, ready for repeated early-terminating Dijkstra
/// queries. Construction is O(V + F log F); the mesh must outlive the object.
/// distance() is thread-safe when each thread passes its own Workspace.
class EdgeGraphGeodesics {
 public:
  /// Per-thread scratch of distance(): O(V) memory, reset in time proportional
  /// to what the previous query touched.
  class Workspace {
   public:
    /// An empty workspace; it sizes itself on first use.
    Workspace();
    /// Frees the scratch.
    ~Workspace();
    /// Moves the scratch.
    Workspace(Workspace&&) noexcept;
    /// Moves the scratch.
    Workspace& operator=(Workspace&&) noexcept;

   private:
    friend class EdgeGraphGeodesics;
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };

  /// Builds the graph: one undirected edge per unique mesh edge (see
  /// lsmap/mesh/topology.h), weighted by its Euclidean length.
  /// Never throws (beyond std::bad_alloc): a Mesh holds valid faces.
  explicit EdgeGraphGeodesics(const Mesh& mesh);

  /// The mesh the graph was built from.
  const Mesh& mesh() const { return *mesh_; }
  /// Number of unique undirected edges in the graph.
  Index num_edges() const { return static_cast<Index>(neighbours_.size() / 2); }

  /// Approximate geodesic distance from `from` to `to` (see the file comment).
  /// Runs one Dijkstra from the corners of `from`'s face that stops as soon as
  /// every corner of `to`'s face is settled, or earlier, as soon as the
  /// smallest tentative distance in the queue reaches the best candidate found,
  /// so its cost grows with the area of the geodesic disc of that radius.
  /// @param max_distance  give up (return +infinity) once the queue exceeds this.
  /// @throws InputError if a point's vertex or face index is out of range.
  Scalar distance(const MeshPoint& from, const MeshPoint& to, Workspace& workspace,
                  Scalar max_distance = std::numeric_limits<Scalar>::infinity()) const;
  /// distance() with a temporary Workspace.
  /// @throws InputError as the Workspace overload.
  Scalar distance(const MeshPoint& from, const MeshPoint& to) const;

  /// Edge-graph distances from vertex `source` to every vertex (full Dijkstra;
  /// +infinity where unreachable). For checks and small meshes.
  /// @throws InputError if `source` is out of range.
  Vector distances_from(Index source) const;
  /// Edge-graph distances from the surface point `source` to every vertex (full
  /// Dijkstra from its corners, each starting at its straight-line distance to
  /// the point; +infinity where unreachable): the field of one site of a
  /// Dijkstra Voronoi diagram. Leaves `workspace` ready for the next query.
  /// @throws InputError if the point's vertex or face is out of range or its
  ///         weights are not finite.
  Vector distances_from(const MeshPoint& source, Workspace& workspace) const;

 private:
  const Mesh* mesh_;
  std::vector<Index> offsets_;     // CSR row starts, V + 1 entries
  std::vector<Index> neighbours_;  // CSR columns (both directions of every edge)
  std::vector<Scalar> lengths_;    // edge length of each CSR entry
};

}  // namespace lsmap
