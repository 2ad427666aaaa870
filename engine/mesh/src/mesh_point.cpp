#include "lsmap/mesh/mesh_point.h"

#include <cmath>

#include "lsmap/core/error.h"

namespace lsmap {

MeshPoint MeshPoint::at_vertex(Index v) {
  MeshPoint p;
  p.vertices = {v, v, v};
  p.weights = Vec3(1, 0, 0);
  p.face = -1;
  return p;
}

bool valid_barycentric_weights(const Vec3& w) {
  return w.allFinite() && w.minCoeff() >= -1e-9 && std::abs(w.sum() - 1) <= 1e-6;
}

bool indexes_into(const Mesh& mesh, const MeshPoint& p) {
  if (!p.is_vertex() && p.face >= mesh.num_faces()) return false;
  const int corners = p.is_vertex() ? 1 : 3;
  for (int c = 0; c < corners; ++c) {
    const Index v = p.vertices[static_cast<std::size_t>(c)];
    if (v < 0 || v >= mesh.num_vertices()) return false;
  }
  return true;
}

MeshPoint MeshPoint::on_face(const Mesh& mesh, Index f, const Vec3& w) {
  if (f < 0 || f >= mesh.num_faces()) {
    throw_input_error(mesh.source(), "face " + std::to_string(f),
                      "out of range; expected 0.." + std::to_string(mesh.num_faces() - 1));
  }
  if (!valid_barycentric_weights(w)) {
    throw_input_error(mesh.source(), "face " + std::to_string(f),
                      "barycentric weights must be finite, non-negative and sum to 1");
  }
  MeshPoint p;
  p.face = f;
  for (int c = 0; c < 3; ++c) p.vertices[c] = mesh.faces()(f, c);
  p.weights = w.cwiseMax(0.0);
  p.weights /= p.weights.sum();
  return p;
}

Vec3 MeshPoint::position(const Points& xyz) const {
  if (is_vertex()) return xyz.row(vertices[0]).transpose();
  Vec3 out = Vec3::Zero();
  for (int c = 0; c < 3; ++c) out += weights[c] * xyz.row(vertices[c]).transpose();
  return out;
}

Index MeshPoint::nearest_vertex() const {
  int best = 0;
  for (int c = 1; c < 3; ++c) {
    if (weights[c] > weights[best]) best = c;
  }
  return vertices[best];
}

}  // namespace lsmap
