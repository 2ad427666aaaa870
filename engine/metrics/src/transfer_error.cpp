#include "lsmap/metrics/transfer_error.h"

#include <cmath>
#include <limits>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

namespace {

Scalar ratio(Scalar numerator_sq, Scalar denominator_sq) {
  if (denominator_sq > 0) {
    return std::sqrt(numerator_sq / denominator_sq);
  }
  return numerator_sq > 0 ? std::numeric_limits<Scalar>::infinity() : Scalar(0);
}

}  // namespace

TransferError transfer_error(const Matrix& g, const Matrix& g_true, const Vector& weights) {
  const std::string who = "transfer error";
  if (g.rows() != g_true.rows() || g.cols() != g_true.cols()) {
    throw_input_error(who, "",
                      "the transferred functions are " + std::to_string(g.rows()) + " x " +
                          std::to_string(g.cols()) + " but the ground truth is " +
                          std::to_string(g_true.rows()) + " x " + std::to_string(g_true.cols()));
  }
  if (weights.size() != 0 && weights.size() != g.rows()) {
    throw_input_error(
        who, "",
        "expected " + std::to_string(g.rows()) + " weights, got " + std::to_string(weights.size()));
  }
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0) {
      throw_input_error(who, "weight " + std::to_string(i),
                        "expected a finite non-negative weight");
    }
  }
  for (Eigen::Index r = 0; r < g.rows(); ++r) {
    if (!g.row(r).allFinite() || !g_true.row(r).allFinite()) {
      throw_input_error(who, "row " + std::to_string(r), "expected finite values");
    }
  }

  const Eigen::Index columns = g.cols();
  Vector numerator = Vector::Zero(columns), denominator = Vector::Zero(columns);
  for (Eigen::Index r = 0; r < g.rows(); ++r) {
    const Scalar w = weights.size() != 0 ? weights[r] : Scalar(1);
    numerator += w * (g.row(r) - g_true.row(r)).cwiseAbs2().transpose();
    denominator += w * g_true.row(r).cwiseAbs2().transpose();
  }
  TransferError result;
  result.per_column.resize(columns);
  for (Eigen::Index c = 0; c < columns; ++c) {
    result.per_column[c] = ratio(numerator[c], denominator[c]);
  }
  result.overall = ratio(numerator.sum(), denominator.sum());
  return result;
}

TransferError transfer_error(const Matrix& g, const Matrix& g_true, const Mesh& mesh) {
  if (g.rows() != mesh.num_vertices()) {
    throw_input_error(mesh.source(), "",
                      "transfer error: expected one row per vertex (" +
                          std::to_string(mesh.num_vertices()) + "), got " +
                          std::to_string(g.rows()));
  }
  return transfer_error(g, g_true, barycentric_vertex_areas(mesh));
}

Vector barycentric_vertex_areas(const Mesh& mesh) {
  Vector areas = Vector::Zero(mesh.num_vertices());
  const Points& v = mesh.vertices();
  const Triangles& f = mesh.faces();
  for (Index i = 0; i < f.rows(); ++i) {
    const Vec3 a = v.row(f(i, 0)).transpose();
    const Vec3 b = v.row(f(i, 1)).transpose();
    const Vec3 c = v.row(f(i, 2)).transpose();
    const Scalar third = (b - a).cross(c - a).norm() / 6;
    for (int k = 0; k < 3; ++k) {
      areas[f(i, k)] += third;
    }
  }
  return areas;
}

}  // namespace lsmap
