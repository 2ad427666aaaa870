#pragma once
/// @file mesh.h
/// The immutable triangle mesh every other module reads.

#include <string>

#include "lsmap/core/types.h"

namespace lsmap {

/// Optional per-vertex data carried through I/O and transfer. An empty matrix
/// means "absent"; a present one has exactly one row per vertex.
struct VertexAttributes {
  /// RGB or RGBA in [0, 1], n x 3 or n x 4.
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> colors;
  /// n x 3 normals (as read; not necessarily unit length).
  Points normals;
  /// n x 2 texture coordinates stored per vertex (PLY, OFF).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2, Eigen::RowMajor> uvs;
};

/// Texture coordinates stored per face corner (OBJ `vt`), which keeps UV seams:
/// corner c of face f has coordinates uv.row(faces(f, c)).
struct CornerUVs {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2, Eigen::RowMajor> uv;
  Triangles faces;
  bool empty() const { return faces.rows() == 0; }
};

/// An immutable triangle mesh: positions, triangles and optional attributes.
///
/// Construction checks that every face index is in range, that coordinates are
/// finite and that attribute row counts match; it throws InputError naming
/// `source` and the offending element otherwise. It does not reorder, weld or
/// drop anything: unreferenced vertices, degenerate and duplicate faces are
/// kept (see topology.h to find them).
class Mesh {
 public:
  Mesh() = default;
  /// @param source  a name for error messages (usually the file path).
  Mesh(Points vertices, Triangles faces, VertexAttributes attributes = {},
       CornerUVs corner_uvs = {}, std::string source = {});

  const Points& vertices() const { return vertices_; }
  const Triangles& faces() const { return faces_; }
  const VertexAttributes& attributes() const { return attributes_; }
  const CornerUVs& corner_uvs() const { return corner_uvs_; }
  /// The name given at construction (file path), for messages.
  const std::string& source() const { return source_; }

  Index num_vertices() const { return static_cast<Index>(vertices_.rows()); }
  Index num_faces() const { return static_cast<Index>(faces_.rows()); }
  Vec3 vertex(Index i) const { return vertices_.row(i).transpose(); }

  /// The same connectivity and attributes with other positions (for M1', morph frames).
  /// Throws InputError if the row count differs or a coordinate is not finite.
  Mesh with_vertices(Points vertices) const;

  /// Diagonal of the axis-aligned bounding box (0 for an empty mesh).
  Scalar bbox_diagonal() const;
  /// Minimum and maximum corners of the bounding box.
  Vec3 bbox_min() const;
  Vec3 bbox_max() const;
  /// Total surface area.
  Scalar area() const;

 private:
  Points vertices_;
  Triangles faces_;
  VertexAttributes attributes_;
  CornerUVs corner_uvs_;
  std::string source_;
};

}  // namespace lsmap
