#pragma once
/// @file least_squares_mesh.h
/// Least-squares meshes (thesis §5.1, Sorkine & Cohen-Or): the mesh whose
/// positions x minimise |L x|² + α² |S x − c|², i.e. solve
///
///     (LᵀL + α² SᵀS) x = α² Sᵀ c
///
/// for x, y, z together, where S has one row per constrained point (an
/// indicator row for a vertex, three barycentric weights for a point on a
/// triangle) and c holds the target positions. The factorization of
/// K = LᵀL + α² SᵀS is computed once and reused for every right-hand side
/// (positions, harmonic fields, hat functions); constraints added later are
/// low-rank updates of the factor, never a refactorization.
///
/// Scale: with the combinatorial and cotangent operators L is unitless, so α
/// weighs constraints against smoothness the same way whatever the mesh units
/// (positions scale, the solution scales with them). The area-normalized
/// operators (normalized and symmetrized cotangent, DEC) carry 1/length²; the
/// system multiplies them by the mean dual cell area (clamped_vertex_areas()),
/// which makes them unitless too, so laplacian() returns that scaled operator.

#include <vector>

#include "lsmap/laplacian/laplacian.h"
#include "lsmap/mesh/mesh_point.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

/// The default constraint weight α (thesis §5.1): every option and flag that
/// sets α starts from this one value.
inline constexpr Scalar kDefaultAlpha = 1e6;

/// Options of a least-squares mesh system.
struct LsMeshOptions {
  LaplacianType laplacian = LaplacianType::combinatorial;  ///< the paper's default
  Scalar alpha = kDefaultAlpha;                            ///< constraint weight α
  SolverOptions solver;                                    ///< CHOLMOD options
};

/// The stateful least-squares mesh system of one mesh: precompute L and LᵀL
/// once, then set or add constraints and solve for any number of right-hand
/// sides (min_quad_with_fixed-style precompute/solve split).
class LeastSquaresMesh {
 public:
  /// Builds L (the chosen Table 4.1 operator) and LᵀL for `mesh`. The mesh must
  /// outlive this object.
  /// @throws UsageError if options.alpha is not positive and finite; NumericalError
  ///         if the Laplacian overflows.
  explicit LeastSquaresMesh(const Mesh& mesh, const LsMeshOptions& options = {});

  /// Replaces all constraints and factorizes K = LᵀL + α² SᵀS (analyze + factorize).
  /// Throws InputError naming a vertex if some connected component of L's graph
  /// (or an isolated vertex) holds no constraint, since K would be singular;
  /// NumericalError if CHOLMOD still finds K not positive definite.
  /// With `shared`, the symbolic analysis comes from (or goes to) that
  /// SharedAnalysis: a mesh with the same connectivity as one analyzed before
  /// skips the ordering (K's pattern is LᵀL's for vertex and face constraints).
  void set_constraints(std::vector<MeshPoint> points, SharedAnalysis* shared = nullptr);

  /// Appends constraint points as one rank-(points.size()) update of the factor.
  /// Requires set_constraints() first.
  /// @throws UsageError before set_constraints(); InputError naming a point out of
  ///         range; ResourceError past the memory cap; NumericalError if the update fails.
  void add_constraints(const std::vector<MeshPoint>& points);

  /// Refactorizes K with all current constraints (numeric factorization on the
  /// existing symbolic analysis): a fresh supernodal factor after updates,
  /// which makes multi-column solves BLAS-3 again and clears update drift.
  /// @throws UsageError before set_constraints(); ResourceError past the memory cap;
  ///         NumericalError if K is not positive definite.
  void refactorize();

  /// Solves for positions (or any per-vertex field) given one target row per
  /// constraint, in constraint order: returns n x targets.cols().
  /// `refine_steps` steps of iterative refinement against the true K (useful
  /// after many updates, since α = 1e6 updates drift).
  /// @throws UsageError without a factor or if targets.rows() is not the constraint
  ///         count; NumericalError if the solution is not finite.
  Matrix solve(const Matrix& targets, int refine_steps = 0) const;

  /// Hat functions of constraints [first, first + count): column j is
  /// K⁻¹ α² Sᵀ e_(first+j), the field that is 1 at that constraint and 0 at all
  /// others (in the least-squares sense). One multi-RHS solve; n x count.
  /// @throws UsageError without a factor or for a range outside the constraints;
  ///         NumericalError if a solution is not finite.
  Matrix hat_functions(Index first, Index count, int refine_steps = 0) const;

  /// The right-hand side α² Sᵀ T for per-constraint values T (k x d): n x d.
  /// @throws UsageError if targets.rows() is not the constraint count.
  Matrix right_hand_side(const Matrix& targets) const;

  const Mesh& mesh() const { return *mesh_; }
  const std::vector<MeshPoint>& constraints() const { return constraints_; }
  Index num_constraints() const { return static_cast<Index>(constraints_.size()); }
  const SparseMatrix& laplacian() const { return L_; }
  const CholeskySolver& solver() const { return solver_; }
  const LsMeshOptions& options() const { return options_; }
  /// Wall seconds spent building L and LᵀL.
  double setup_seconds() const { return setup_seconds_; }

 private:
  SparseMatrix constraint_columns(const std::vector<MeshPoint>& points) const;

  const Mesh* mesh_;
  LsMeshOptions options_;
  SparseMatrix L_;
  SparseMatrix LtL_;
  std::vector<MeshPoint> constraints_;
  CholeskySolver solver_;
  double setup_seconds_ = 0;
};

/// One-off least-squares mesh: the positions of `mesh` reshaped to meet
/// `targets` (one row per point of `points`).
/// @throws what the LeastSquaresMesh constructor, set_constraints() and solve() throw.
Points least_squares_mesh(const Mesh& mesh, const std::vector<MeshPoint>& points,
                          const Points& targets, const LsMeshOptions& options = {});

}  // namespace lsmap
