#include "lsmap/register/arap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {

namespace {

template <typename Body>
void for_each_vertex(Index n, bool parallel, const Body& body) {
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, n, 1024),
                      [&](const tbb::blocked_range<Index>& r) {
                        for (Index i = r.begin(); i < r.end(); ++i) body(i);
                      });
  } else {
    for (Index i = 0; i < n; ++i) body(i);
  }
}

void check_rows(const ArapModel& model, Index rows, const char* what) {
  if (rows != model.rest.rows())
    throw_input_error("ARAP", "",
                      std::string("expected one ") + what + " per vertex (" +
                          std::to_string(model.rest.rows()) + "), got " + std::to_string(rows));
}

}  // namespace

ArapModel make_arap_model(const Mesh& mesh, Scalar scale, const ArapWeightOptions& options) {
  if (!(std::isfinite(scale) && scale > 0))
    throw_input_error(mesh.source(), "", "ARAP rest scale: expected a finite positive number");
  ArapModel model;
  model.rest = mesh.vertices() * scale;
  const Index n = mesh.num_vertices();
  const EdgeTopology topo = edges(mesh);
  const Index ne = topo.num_edges();
  Vector w = Vector::Zero(ne);
  const Triangles& F = mesh.faces();
  const Points& X = model.rest;
  for (Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      // The corner c is opposite side (c + 1) % 3 (corner c+1 -> corner c+2).
      const Index e = topo.face_edges(f, (c + 1) % 3);
      if (e < 0) continue;
      const Vec3 a = X.row(F(f, (c + 1) % 3)) - X.row(F(f, c));
      const Vec3 b = X.row(F(f, (c + 2) % 3)) - X.row(F(f, c));
      const Scalar cross = a.cross(b).norm();
      const Scalar longest = std::max({a.squaredNorm(), b.squaredNorm(), (a - b).squaredNorm()});
      if (!(cross > 1e-12 * longest)) continue;  // degenerate: no cotangent
      const Scalar cot = std::clamp(a.dot(b) / cross, Scalar(0), options.max_cotangent);
      w[e] += cot / 2;
    }
  }
  Scalar sum = 0;
  Index used = 0;
  for (Index e = 0; e < ne; ++e)
    if (w[e] > 0) sum += w[e], ++used;
  model.mean_weight = used > 0 ? sum / used : 1;
  const Scalar floor = options.min_relative_weight * model.mean_weight;
  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(4 * ne));
  for (Index e = 0; e < ne; ++e) {
    const Scalar we = std::max(w[e], floor);
    const Index i = topo.endpoints(e, 0), j = topo.endpoints(e, 1);
    t.emplace_back(i, j, -we);
    t.emplace_back(j, i, -we);
    t.emplace_back(i, i, we);
    t.emplace_back(j, j, we);
  }
  model.W.resize(n, n);
  model.W.setFromTriplets(t.begin(), t.end());
  model.W.makeCompressed();
  return model;
}

Eigen::Matrix3d fit_rotation(const ArapModel& model, const Points& P, Index i) {
  const SparseMatrix& W = model.W;
  const Points& X = model.rest;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  bool any = false;
  for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
    const Index j = it.row();
    if (j == i) continue;
    S.noalias() += (-it.value()) * (P.row(i) - P.row(j)).transpose() * (X.row(i) - X.row(j));
    any = true;
  }
  if (!any) return Eigen::Matrix3d::Identity();
  // R = U V^T for S = U D V^T maximises trace(R^T S); a reflection is turned into the nearest
  // rotation by flipping the weakest singular direction.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0) U.col(2) *= -1;
  return U * V.transpose();
}

Vec3 arap_rhs_at(const ArapModel& model, const std::vector<Eigen::Matrix3d>& R, Index i) {
  const SparseMatrix& W = model.W;
  const Points& X = model.rest;
  Vec3 bi = Vec3::Zero();
  const Eigen::Matrix3d& Ri = R[static_cast<std::size_t>(i)];
  for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
    const Index j = it.row();
    if (j == i) continue;
    const Vec3 e = (X.row(i) - X.row(j)).transpose();
    bi.noalias() += (-it.value() / 2) * ((Ri + R[static_cast<std::size_t>(j)]) * e);
  }
  return bi;
}

std::vector<Eigen::Matrix3d> fit_rotations(const ArapModel& model, const Points& P, bool parallel) {
  check_rows(model, static_cast<Index>(P.rows()), "position");
  const Index n = static_cast<Index>(P.rows());
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n));
  for_each_vertex(n, parallel,
                  [&](Index i) { R[static_cast<std::size_t>(i)] = fit_rotation(model, P, i); });
  return R;
}

// S = sum_j w_ij (p_i - p_j)(x_i - x_j)^T as in fit_rotation(), the two leading right singular
// vectors from the direct 3x3 eigensolver of S^T S, u_k = S v_k / |S v_k| (orthogonalised), and
// the third pair as the cross products, so det R = +1 and R = U V^T is fit_rotation()'s answer
// (including its flip of the weakest direction for det S < 0). Falls back to fit_rotation()
// where the second singular value is below 1e-3 of the first (the eigenvectors of S^T S would
// lose digits there).
Eigen::Matrix3d closed_form_rotation(const ArapModel& model, const Points& P, Index i) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  bool any = false;
  for (SparseMatrix::InnerIterator it(model.W, i); it; ++it) {
    const Index j = it.row();
    if (j == i) continue;
    S.noalias() +=
        (-it.value()) * (P.row(i) - P.row(j)).transpose() * (model.rest.row(i) - model.rest.row(j));
    any = true;
  }
  if (!any) return Eigen::Matrix3d::Identity();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(S.transpose() * S);  // eigenvalues in increasing order
  const Vec3 ev = es.eigenvalues();
  if (!(ev[2] > 0) || !(ev[1] >= 1e-6 * ev[2]) || !es.eigenvectors().allFinite())
    return fit_rotation(model, P, i);
  const Vec3 v1 = es.eigenvectors().col(2).normalized();
  const Vec3 v2 = (es.eigenvectors().col(1) - v1.dot(es.eigenvectors().col(1)) * v1).normalized();
  const Vec3 u1 = (S * v1).normalized();
  Vec3 u2 = S * v2;
  u2 = (u2 - u1.dot(u2) * u1).normalized();
  return u1 * v1.transpose() + u2 * v2.transpose() + u1.cross(u2) * v1.cross(v2).transpose();
}

std::vector<Eigen::Matrix3d> closed_form_rotations(const ArapModel& model, const Points& P,
                                                   bool parallel) {
  check_rows(model, static_cast<Index>(P.rows()), "position");
  const Index n = static_cast<Index>(P.rows());
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n));
  for_each_vertex(n, parallel, [&](Index i) {
    R[static_cast<std::size_t>(i)] = closed_form_rotation(model, P, i);
  });
  return R;
}

SparseMatrix arap_free_matrix(const ArapModel& model, const std::vector<Index>& free,
                              const std::vector<Index>& local, const Vector& extra_diagonal) {
  const Index m = static_cast<Index>(free.size());
  std::vector<Triplet> t;
  for (Index k = 0; k < m; ++k) {
    const Index i = free[static_cast<std::size_t>(k)];
    for (SparseMatrix::InnerIterator it(model.W, i); it; ++it) {
      const Index j = local[static_cast<std::size_t>(it.row())];
      if (j >= 0) t.emplace_back(j, k, it.value());
    }
    t.emplace_back(k, k, extra_diagonal[k]);
  }
  SparseMatrix A(m, m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

Vec3 minus_held_neighbours(const ArapModel& model, const Points& P, const std::vector<Index>& local,
                           Index i, Vec3 b) {
  for (SparseMatrix::InnerIterator e(model.W, i); e; ++e)
    if (local[static_cast<std::size_t>(e.row())] < 0) b -= e.value() * P.row(e.row()).transpose();
  return b;
}

Points arap_rhs(const ArapModel& model, const std::vector<Eigen::Matrix3d>& R, bool parallel) {
  check_rows(model, static_cast<Index>(R.size()), "rotation");
  const Index n = static_cast<Index>(model.rest.rows());
  Points b(n, 3);
  for_each_vertex(n, parallel, [&](Index i) { b.row(i) = arap_rhs_at(model, R, i).transpose(); });
  return b;
}

Scalar arap_energy(const ArapModel& model, const Points& P, const std::vector<Eigen::Matrix3d>& R) {
  check_rows(model, static_cast<Index>(P.rows()), "position");
  check_rows(model, static_cast<Index>(R.size()), "rotation");
  const SparseMatrix& W = model.W;
  const Points& X = model.rest;
  Scalar e = 0;
  for (Index i = 0; i < W.outerSize(); ++i) {
    for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
      const Index j = it.row();
      if (j == i) continue;
      const Vec3 d = (P.row(i) - P.row(j)).transpose() -
                     R[static_cast<std::size_t>(i)] * (X.row(i) - X.row(j)).transpose();
      e += -it.value() * d.squaredNorm();
    }
  }
  return e / 2;
}

void fit_rotations_at(const ArapModel& model, const Points& positions,
                      const std::vector<Index>& vertices, bool closed_form, bool parallel,
                      std::vector<Eigen::Matrix3d>& rotations) {
  const Index na = static_cast<Index>(vertices.size());
  auto fit = [&](Index a) {
    const Index i = vertices[static_cast<std::size_t>(a)];
    rotations[static_cast<std::size_t>(i)] =
        closed_form ? closed_form_rotation(model, positions, i) : fit_rotation(model, positions, i);
  };
  if (parallel && na > 512) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, na, 256),
                      [&](const tbb::blocked_range<Index>& r) {
                        for (Index a = r.begin(); a < r.end(); ++a) fit(a);
                      });
  } else {
    for (Index a = 0; a < na; ++a) fit(a);
  }
}

void for_each_row(Index m, bool parallel, const std::function<void(Index)>& body) {
  if (parallel && m > 512) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, m, 256),
                      [&](const tbb::blocked_range<Index>& r) {
                        for (Index k = r.begin(); k < r.end(); ++k) body(k);
                      });
  } else {
    for (Index k = 0; k < m; ++k) body(k);
  }
}

}  // namespace lsmap
