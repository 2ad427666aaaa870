#pragma once
/// @file mapping_side.h
/// The state of one side of the mapping (thesis §5.3): a mesh, its
/// least-squares system, its spatial indices and its current approximation of
/// the other mesh (M1' for Side::m1). The pipeline's SurfaceMapper owns both
/// sides (MappingSides); symmetric sorting, the metrics and the registration
/// take them by reference.
///
/// Why here: the type joins lsmesh (the system) and spatial (the indices), and
/// pairing is the lowest module that links both and that the pipeline builds
/// on; Side and Sides<T> themselves are in lsmap/core/side.h.

#include <memory>
#include <vector>

#include "lsmap/core/side.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "lsmap/spatial/point_index.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// One side of the mapping. Invariant once constraints are set: `targets` has
/// one row per constraint of `system`, in constraint order, and `constrained`
/// marks every vertex that carries a constraint weight.
struct MappingSide {
  const Mesh* mesh = nullptr;                ///< this side's own mesh (M1 for Side::m1)
  std::unique_ptr<LeastSquaresMesh> system;  ///< its least-squares system
  std::unique_ptr<PointIndex> vertices;      ///< nearest vertex of `mesh`
  std::unique_ptr<SurfaceIndex> surface;     ///< closest point on `mesh`'s triangles
  Points targets;                            ///< per constraint: its position on the other mesh
  Points mapped;                             ///< the current M' (n x 3), updated in place
  std::vector<char> constrained;             ///< per vertex: already constrained
  Index pinned = 0;                          ///< vertices pinned to their own positions

  /// Marks the vertices with a non-zero weight in `p` as constrained.
  void mark_constrained(const MeshPoint& p);
};

/// Both sides, indexed by Side.
using MappingSides = Sides<MappingSide>;

/// A side for `mesh` (which must outlive it): its system with no constraints
/// yet (LeastSquaresMesh's constructor: L and LᵀL), the nearest-vertex and
/// closest-point indices over `mesh`, and no vertex constrained. `targets` and
/// `mapped` are left empty.
MappingSide make_mapping_side(const Mesh& mesh, const LsMeshOptions& options);

}  // namespace lsmap
