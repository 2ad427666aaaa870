#include "lsmap/transfer/point_map_transfer.h"

#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

Matrix transfer_through_points(const Mesh& source, const std::vector<MeshPoint>& points,
                               const Matrix& f) {
  const Index n = source.num_vertices();
  if (f.rows() != n) {
    throw UsageError("transfer through a point map: the field has " + std::to_string(f.rows()) +
                     " rows, expected one per source vertex (" + std::to_string(n) + ")");
  }
  Matrix g(static_cast<Index>(points.size()), f.cols());
  for (size_t k = 0; k < points.size(); ++k) {
    const MeshPoint& p = points[k];
    if (!indexes_into(source, p)) {
      throw_input_error(source.source(), "point " + std::to_string(k),
                        "its vertex or face is out of range (the mesh has " + std::to_string(n) +
                            " vertices, " + std::to_string(source.num_faces()) + " faces)");
    }
    g.row(static_cast<Index>(k)) = p.weights[0] * f.row(p.vertices[0]);
    for (int c = 1; c < (p.is_vertex() ? 1 : 3); ++c) {
      g.row(static_cast<Index>(k)) += p.weights[c] * f.row(p.vertices[static_cast<size_t>(c)]);
    }
  }
  return g;
}

}  // namespace lsmap
