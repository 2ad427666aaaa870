#include "lsmap/lsmesh/least_squares_mesh.h"

#include <cstdio>
#include <string>
#include <utility>

#include "lsmap/core/disjoint_sets.h"
#include "lsmap/core/error.h"
#include "lsmap/core/timer.h"

namespace lsmap {
namespace {

// K is singular exactly when some connected component of L's graph holds no
// constraint; CHOLMOD cannot be relied on to notice (the last pivot of such a
// block is round-off of either sign), so check the structure up front.
// A piece left unconnected only because the geometric operators skip
// degenerate faces: name such a face of it (issue 15: "component (1 vertices)"
// said nothing about why). -1 if none.
Index degenerate_face_in(const Mesh& mesh, DisjointSets& sets, Index root) {
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      if (sets.find(mesh.faces()(f, c)) == root && is_degenerate_face(mesh, f)) return f;
    }
  }
  return -1;
}

void check_every_component_constrained(const SparseMatrix& L, const std::vector<MeshPoint>& points,
                                       const Mesh& mesh, LaplacianType type) {
  const std::string& source = mesh.source();
  const Index n = static_cast<Index>(L.rows());
  DisjointSets sets(n);
  for (Index c = 0; c < L.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(L, c); it; ++it) {
      if (it.value() != 0) sets.unite(static_cast<Index>(it.row()), c);
    }
  }
  std::vector<char> constrained(static_cast<size_t>(n), 0);
  for (const MeshPoint& p : points) {
    for (int c = 0; c < (p.is_vertex() ? 1 : 3); ++c) {
      if (p.weights[c] != 0) constrained[static_cast<size_t>(sets.find(p.vertices[c]))] = 1;
    }
  }
  for (Index v = 0; v < n; ++v) {
    if (!constrained[static_cast<size_t>(sets.find(v))]) {
      const Index size = sets.size_of(v);
      const Index f =
          type == LaplacianType::combinatorial ? -1 : degenerate_face_in(mesh, sets, sets.find(v));
      if (f >= 0) {
        const auto corner = [&](int c) { return std::to_string(mesh.faces()(f, c)); };
        throw_input_error(
            source, "face " + std::to_string(f),
            "its corners (vertices " + corner(0) + ", " + corner(1) + ", " + corner(2) +
                ") are collinear or coincide, so the " + to_string(type) +
                " Laplacian gives it no weight, and vertex " + std::to_string(v) +
                (size > 1 ? " (and " + std::to_string(size - 1) + " more with it)" : "") +
                " is left connected to no constraint; expected triangles of nonzero area, or "
                "--laplacian combinatorial (which uses the connectivity only)");
      }
      throw_input_error(source, "vertex " + std::to_string(v),
                        "its connected component (" + std::to_string(size) +
                            " vertices) has no constraint; expected at least one per component "
                            "(and one on every isolated vertex)");
    }
  }
}

}  // namespace

LeastSquaresMesh::LeastSquaresMesh(const Mesh& mesh, const LsMeshOptions& options)
    : mesh_(&mesh), options_(options), solver_(options.solver) {
  // α² enters K: it must neither overflow nor underflow (issue 15).
  if (!(options.alpha >= 1e-150 && options.alpha <= 1e150)) {
    char shown[32];
    std::snprintf(shown, sizeof shown, "%g", options.alpha);
    throw UsageError(std::string("least-squares mesh: alpha ") + shown +
                     " is out of range; expected a positive number from 1e-150 to 1e150 (its "
                     "square enters the system)");
  }
  Timer t;
  L_ = lsmap::laplacian(mesh, options.laplacian);
  // The area-normalized operators carry 1/length²: times the mean dual cell
  // area they are unitless like the combinatorial and cotangent ones, so α
  // weighs the constraints against LᵀL the same whatever the mesh units.
  if (options.laplacian == LaplacianType::normalized_cotangent ||
      options.laplacian == LaplacianType::symmetrized_cotangent ||
      options.laplacian == LaplacianType::dec) {
    L_ *= clamped_vertex_areas(mesh).mean();
  }
  LtL_ = SparseMatrix(L_.transpose()) * L_;
  LtL_.makeCompressed();
  setup_seconds_ = t.seconds();
}

SparseMatrix LeastSquaresMesh::constraint_columns(const std::vector<MeshPoint>& points) const {
  // Column j of C is α Sᵀ e_j, so C Cᵀ = α² SᵀS for these rows.
  const Index n = mesh_->num_vertices();
  std::vector<Triplet> t;
  t.reserve(points.size() * 3);
  for (size_t j = 0; j < points.size(); ++j) {
    const MeshPoint& p = points[j];
    const int corners = p.is_vertex() ? 1 : 3;
    for (int c = 0; c < corners; ++c) {
      const Index v = p.vertices[c];
      if (v < 0 || v >= n) {
        throw_input_error(
            mesh_->source(), "constraint " + std::to_string(j),
            "vertex " + std::to_string(v) + " out of range; expected 0.." + std::to_string(n - 1));
      }
      if (p.weights[c] != 0)
        t.emplace_back(v, static_cast<Index>(j), options_.alpha * p.weights[c]);
    }
  }
  SparseMatrix C(n, static_cast<Index>(points.size()));
  C.setFromTriplets(t.begin(), t.end());  // sums repeated corners of a degenerate face
  C.makeCompressed();
  return C;
}

void LeastSquaresMesh::set_constraints(std::vector<MeshPoint> points, SharedAnalysis* shared) {
  const SparseMatrix C = constraint_columns(points);
  check_every_component_constrained(L_, points, *mesh_, options_.laplacian);
  SparseMatrix K = LtL_ + SparseMatrix(C * C.transpose());
  K.makeCompressed();
  constraints_ = std::move(points);
  try {
    if (shared != nullptr) {
      solver_.compute(K, *shared);
    } else {
      solver_.compute(K);
    }
  } catch (const ResourceError& e) {
    throw ResourceError(error_message(mesh_->source(), "", e.what()));
  } catch (const NumericalError& e) {
    // The hint fits a singular system, not a non-finite entry.
    const std::string what = e.what();
    const bool singular = what.find("not positive definite") != std::string::npos ||
                          what.find("pivot") != std::string::npos;
    throw NumericalError(error_message(mesh_->source(), "",
                                       what + (singular ? " (hint: every connected component and "
                                                          "every isolated vertex needs at least "
                                                          "one constraint)"
                                                        : "")));
  }
}

void LeastSquaresMesh::refactorize() {
  if (!solver_.analyzed()) throw UsageError("LeastSquaresMesh: set_constraints() comes first");
  const SparseMatrix C = constraint_columns(constraints_);
  SparseMatrix K = LtL_ + SparseMatrix(C * C.transpose());
  K.makeCompressed();
  try {
    naming_numerical_errors(mesh_->source(), [&] {
      solver_.factorize(K);  // same pattern: vertex and face rows only touch LᵀL's pattern
    });
  } catch (const ResourceError& e) {
    throw ResourceError(error_message(mesh_->source(), "", e.what()));
  } catch (const UsageError&) {
    // A row coupling vertices LᵀL does not couple: analyze again.
    naming_numerical_errors(mesh_->source(), [&] { solver_.compute(K); });
  }
}

void LeastSquaresMesh::add_constraints(const std::vector<MeshPoint>& points) {
  if (points.empty()) return;
  if (!solver_.factorized()) throw UsageError("LeastSquaresMesh: set_constraints() comes first");
  try {
    naming_numerical_errors(mesh_->source(), [&] { solver_.update(constraint_columns(points)); });
  } catch (const ResourceError& e) {
    throw ResourceError(error_message(mesh_->source(), "", e.what()));
  }
  constraints_.insert(constraints_.end(), points.begin(), points.end());
}

Matrix LeastSquaresMesh::right_hand_side(const Matrix& targets) const {
  if (targets.rows() != num_constraints()) {
    throw UsageError("least-squares mesh: " + std::to_string(targets.rows()) + " target rows for " +
                     std::to_string(num_constraints()) + " constraints");
  }
  Matrix B = Matrix::Zero(mesh_->num_vertices(), targets.cols());
  const Scalar a2 = options_.alpha * options_.alpha;
  for (Index j = 0; j < num_constraints(); ++j) {
    const MeshPoint& p = constraints_[static_cast<size_t>(j)];
    const int corners = p.is_vertex() ? 1 : 3;
    for (int c = 0; c < corners; ++c) B.row(p.vertices[c]) += a2 * p.weights[c] * targets.row(j);
  }
  return B;
}

Matrix LeastSquaresMesh::solve(const Matrix& targets, int refine_steps) const {
  const Matrix B = right_hand_side(targets);
  return naming_numerical_errors(mesh_->source(), [&] {
    return refine_steps > 0 ? solver_.solve_refined(B, refine_steps) : solver_.solve(B);
  });
}

Matrix LeastSquaresMesh::hat_functions(Index first, Index count, int refine_steps) const {
  if (first < 0 || count < 0 || first + count > num_constraints()) {
    throw UsageError("hat_functions: constraint range out of bounds");
  }
  Matrix B = Matrix::Zero(mesh_->num_vertices(), count);
  const Scalar a2 = options_.alpha * options_.alpha;
  for (Index j = 0; j < count; ++j) {
    const MeshPoint& p = constraints_[static_cast<size_t>(first + j)];
    const int corners = p.is_vertex() ? 1 : 3;
    for (int c = 0; c < corners; ++c) B(p.vertices[c], j) += a2 * p.weights[c];
  }
  return naming_numerical_errors(mesh_->source(), [&] {
    return refine_steps > 0 ? solver_.solve_refined(B, refine_steps) : solver_.solve(B);
  });
}

Points least_squares_mesh(const Mesh& mesh, const std::vector<MeshPoint>& points,
                          const Points& targets, const LsMeshOptions& options) {
  LeastSquaresMesh system(mesh, options);
  system.set_constraints(points);
  return system.solve(targets);
}

}  // namespace lsmap
