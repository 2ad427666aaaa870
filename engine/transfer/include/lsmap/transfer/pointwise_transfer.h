#pragma once
/// @file pointwise_transfer.h
/// Pointwise detail transfer through a mapped mesh (beyond the thesis).
///
/// To carry f from M1 to M2, use M1' (M1's connectivity in M2's shape, the
/// least-squares approximation of M2): for every vertex v of M2, find the
/// closest point of M1' to v's position (SurfaceIndex: Embree culls, the answer
/// is refined in double precision) and interpolate f with that triangle's
/// barycentric weights. Unlike the basis projection this keeps sharp features
/// of f up to the resolution of M1. The reverse direction uses M2' and M1.
///
/// Cutoff: a vertex whose closest point is further than
/// `max_distance_fraction` × (bounding-box diagonal of the mapped source)
/// gets no source (MeshLab's "max distance" convention, a fraction of the
/// diagonal); its rows are set to `fill` (NaN by default) and it is listed in
/// PointwiseMatch::unmatched.

#include <limits>
#include <memory>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// Options of the pointwise transfer.
struct PointwiseOptions {
  /// Search radius as a fraction of the mapped source's bounding-box diagonal
  /// (infinity: every vertex finds a source).
  Scalar max_distance_fraction = std::numeric_limits<Scalar>::infinity();
  /// Value written into every row of a vertex without a source.
  Scalar fill = std::numeric_limits<Scalar>::quiet_NaN();
};

/// For each target vertex, the point of the mapped source surface it draws from.
struct PointwiseMatch {
  /// One per target vertex; face -1 where nothing lies within the cutoff.
  std::vector<SurfacePoint> points;
  /// Target vertices without a source, ascending.
  std::vector<Index> unmatched;
  /// The cutoff used, in the mapped source's units (infinity: none).
  Scalar max_distance = std::numeric_limits<Scalar>::infinity();
};

/// Stateful pointwise transfer from a source mesh (connectivity and attribute
/// owner) through its mapped copy onto a target mesh. Builds the BVH of the
/// mapped copy and the closest points once; every transfer after that is an
/// interpolation. Thread-safe for concurrent transfers once constructed.
class PointwiseTransfer {
 public:
  /// @param source_mapped  the source's connectivity with the mapped positions
  ///        (M1' for M1 -> M2); its attributes and corner UVs are the data transferred.
  /// @param target  the mesh receiving the data (M2 for M1 -> M2). Both meshes
  ///        are copied (they need not outlive this object).
  /// @throws InputError if the mapped source has no faces.
  PointwiseTransfer(const Mesh& source_mapped, const Mesh& target,
                    const PointwiseOptions& options = {});
  ~PointwiseTransfer();
  PointwiseTransfer(PointwiseTransfer&&) noexcept;
  PointwiseTransfer& operator=(PointwiseTransfer&&) noexcept;

  /// The closest points and the unmatched vertices.
  const PointwiseMatch& match() const;

  /// Interpolates f (one row per source vertex, any columns) at the matched
  /// points: target.num_vertices() x f.cols(); unmatched rows are options.fill.
  /// @throws UsageError if f.rows() is not the source's vertex count.
  Matrix transfer(const Matrix& f) const;

  /// The source's per-corner UVs (seams kept) carried to the target's corners.
  /// Corner c of target face f is interpolated at its vertex's closest point;
  /// but each target face also has a home triangle (the source face closest to
  /// its centroid), and when the interpolated UV jumps from the home triangle's
  /// UVs extrapolated to that vertex (unclamped barycentric coordinates in the
  /// home triangle's plane) by more than twice the home triangle's UV size, a
  /// seam lies between and the extrapolated value is used. So target faces on
  /// the two sides of a source seam get their own UVs at shared vertices: the
  /// seam stays a seam. Corners without any source get (fill, fill). Returns
  /// corner UVs with one UV row per distinct value.
  /// @throws UsageError if the source has no corner UVs.
  CornerUVs transfer_corner_uvs() const;

  /// The source mesh as given (mapped positions).
  const Mesh& source() const;
  const Mesh& target() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Per-vertex unit normals of a mesh (area-weighted face normals; (0, 0, 1)
/// for a vertex without faces of non-zero area).
Points vertex_normals(const Mesh& mesh);

/// Rescales each row of `normals` to unit length; rows of zero or non-finite
/// length become `fallback`'s row.
Points renormalize(const Points& normals, const Points& fallback);

}  // namespace lsmap
