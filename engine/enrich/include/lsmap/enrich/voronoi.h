#pragma once
/// @file voronoi.h
/// Intrinsic point enrichment (thesis §5.3.1): an approximate Voronoi diagram
/// on a mesh whose sites are its constrained points; its nodes (vertices whose
/// incident faces touch at least 3 cells) become new constraint candidates.
///
/// Each site i has a distance field d_i; every triangle goes to the cell of the
/// site whose field is smallest at its barycentre (the mean of its corners'
/// values: linear interpolation). Two fields (Fig. 5.3, 5.4):
/// - laplace: d_i = 1 − h_i, h_i the hat function of constraint i (1 at it, 0 at
///   the other sites, harmonic elsewhere) from the mesh's own least-squares
///   system: smallest d_i = largest h_i. One solve per site (`block_columns` = 1,
///   the thesis) or blocks of columns on the one factorization (BLAS-3);
/// - dijkstra: d_i = shortest edge-path length from site i (Euclidean edge
///   lengths), one Dijkstra run per site; a site on a triangle starts from its
///   three corners at their straight-line distances.

#include <string>
#include <vector>

#include "lsmap/lsmesh/least_squares_mesh.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// Which approximate distance the Voronoi diagram uses.
enum class DistanceKind { laplace, dijkstra };

/// "laplace" or "dijkstra"; UsageError otherwise.
/// @throws UsageError naming the valid names for anything else.
DistanceKind parse_distance_kind(const std::string& name);
std::string to_string(DistanceKind kind);

/// How the per-site fields are computed.
struct VoronoiOptions {
  DistanceKind distance = DistanceKind::laplace;
  /// Right-hand sides per solve (laplace): 1 = the thesis' one solve per site.
  Index block_columns = 32;
  /// Run blocks (laplace) or sites (dijkstra) in parallel with TBB.
  bool parallel = true;
  /// Laplace fields only. 0: one hat function per site (the thesis). > 0: sites
  /// at least this many constraint spacings (sqrt(area / sites)) apart share one
  /// solve, the sum of their hat functions; a face goes to the group whose summed
  /// field is largest there, then to that group's nearest site. A hat function is
  /// 0 at every other site and tiny a few sites away, so near its own site the
  /// sum is the site's own field: the diagram is the same up to faces on cell
  /// borders, for ~πs² solves instead of one per site (see grouped_voronoi.cpp).
  Scalar group_separation = 0;
};

/// An approximate Voronoi diagram on one mesh.
struct VoronoiDiagram {
  /// Site (constraint index) of each face's cell; -1 for a face no site reaches.
  std::vector<Index> face_cell;
  /// Vertices whose incident faces belong to 3 or more distinct cells, ascending.
  std::vector<Index> nodes;
  /// Right-hand sides solved for the fields (laplace): one per site, or one
  /// per group with group_separation > 0; 0 for dijkstra.
  Index field_columns = 0;
};

/// Voronoi diagram with Laplace fields: the sites are all constraints of
/// `system` (already factorized), in their order.
/// @throws UsageError if `system` is not factorized; ResourceError or NumericalError
///         from the solves (LeastSquaresMesh::hat_functions).
VoronoiDiagram laplace_voronoi(const LeastSquaresMesh& system, const VoronoiOptions& options = {});

/// laplace_voronoi() with options.group_separation > 0: sites in separated
/// groups, one multi-site solve per group.
/// @throws what laplace_voronoi() throws.
VoronoiDiagram grouped_laplace_voronoi(const LeastSquaresMesh& system,
                                       const VoronoiOptions& options);

/// Voronoi diagram with Dijkstra fields from the given sites.
/// @throws InputError if a site's vertex or face is out of range or its weights
///         are not finite (EdgeGraphGeodesics::distances_from).
VoronoiDiagram dijkstra_voronoi(const Mesh& mesh, const std::vector<MeshPoint>& sites,
                                const VoronoiOptions& options = {});

/// The diagram of `options.distance` for the constraints of `system`.
/// @throws what laplace_voronoi() or dijkstra_voronoi() throws.
VoronoiDiagram voronoi_diagram(const LeastSquaresMesh& system, const VoronoiOptions& options = {});

/// Vertices whose incident faces touch at least 3 distinct cells (-1 cells ignored).
std::vector<Index> voronoi_nodes(const Mesh& mesh, const std::vector<Index>& face_cell);

/// Nodes of `diagram` that are not already constrained (any corner with a
/// non-zero weight of a constraint counts as constrained): the candidate set NC.
std::vector<Index> enrichment_candidates(const VoronoiDiagram& diagram,
                                         const std::vector<MeshPoint>& constraints,
                                         Index num_vertices);

}  // namespace lsmap
