#include "lsmap/mesh/mesh.h"

#include <cmath>
#include <utility>

#include "lsmap/core/error.h"

namespace lsmap {
namespace {

void check_vertices(const Points& v, const std::string& source) {
  for (Index i = 0; i < v.rows(); ++i) {
    if (!v.row(i).allFinite()) {
      throw_input_error(source, "vertex " + std::to_string(i),
                        "coordinates are not finite (NaN or inf); expected finite numbers");
    }
  }
}

template <class M>
void check_rows(const M& m, Index n, const std::string& source, const char* what) {
  if (m.size() != 0 && m.rows() != n) {
    throw_input_error(source, what,
                      "has " + std::to_string(m.rows()) + " rows; expected one per vertex (" +
                          std::to_string(n) + ")");
  }
}

}  // namespace

Mesh::Mesh(Points vertices, Triangles faces, VertexAttributes attributes, CornerUVs corner_uvs,
           std::string source)
    : vertices_(std::move(vertices)),
      faces_(std::move(faces)),
      attributes_(std::move(attributes)),
      corner_uvs_(std::move(corner_uvs)),
      source_(std::move(source)) {
  check_vertices(vertices_, source_);
  const Index n = num_vertices();
  for (Index f = 0; f < faces_.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index i = faces_(f, c);
      if (i < 0 || i >= n) {
        throw_input_error(source_, "face " + std::to_string(f),
                          "vertex index " + std::to_string(i) + " out of range; expected 0.." +
                              std::to_string(n - 1));
      }
    }
  }
  check_rows(attributes_.colors, n, source_, "vertex colors");
  check_rows(attributes_.normals, n, source_, "vertex normals");
  check_rows(attributes_.uvs, n, source_, "vertex texture coordinates");
  if (attributes_.colors.size() != 0 && attributes_.colors.cols() != 3 &&
      attributes_.colors.cols() != 4) {
    throw_input_error(source_, "vertex colors", "expected 3 (RGB) or 4 (RGBA) channels");
  }
  if (!corner_uvs_.empty()) {
    if (corner_uvs_.faces.rows() != faces_.rows()) {
      throw_input_error(source_, "texture coordinates",
                        "per-corner UV faces do not match the face count");
    }
    const Index m = static_cast<Index>(corner_uvs_.uv.rows());
    for (Index f = 0; f < corner_uvs_.faces.rows(); ++f) {
      for (int c = 0; c < 3; ++c) {
        const Index t = corner_uvs_.faces(f, c);
        if (t < 0 || t >= m) {
          throw_input_error(source_, "face " + std::to_string(f),
                            "texture coordinate index " + std::to_string(t) +
                                " out of range; expected 0.." + std::to_string(m - 1));
        }
      }
    }
  }
}

Mesh Mesh::with_vertices(Points vertices) const {
  if (vertices.rows() != vertices_.rows()) {
    throw_input_error(source_, "",
                      "new positions have " + std::to_string(vertices.rows()) + " rows; expected " +
                          std::to_string(vertices_.rows()));
  }
  Mesh out = *this;
  check_vertices(vertices, source_);
  out.vertices_ = std::move(vertices);
  return out;
}

Vec3 Mesh::bbox_min() const {
  if (vertices_.rows() == 0) return Vec3::Zero();
  return vertices_.colwise().minCoeff().transpose();
}

Vec3 Mesh::bbox_max() const {
  if (vertices_.rows() == 0) return Vec3::Zero();
  return vertices_.colwise().maxCoeff().transpose();
}

Scalar Mesh::bbox_diagonal() const { return (bbox_max() - bbox_min()).norm(); }

Scalar Mesh::area() const {
  Scalar a = 0;
  for (Index f = 0; f < faces_.rows(); ++f) {
    const Vec3 p = vertex(faces_(f, 0)), q = vertex(faces_(f, 1)), r = vertex(faces_(f, 2));
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

}  // namespace lsmap
