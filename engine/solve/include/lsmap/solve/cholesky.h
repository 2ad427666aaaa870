#pragma once
/// @file cholesky.h
/// Sparse Cholesky factorization of symmetric positive definite systems (CHOLMOD),
/// with many right-hand sides per solve and low-rank updates of the factor.
///
/// The phases follow CHOLMOD (and libigl's min_quad_with_fixed precompute/solve
/// split): analyze() orders the matrix and computes the symbolic factor once per
/// sparsity pattern; factorize() computes the numeric factor for new values with
/// the same pattern; solve() then answers any number of right-hand sides, all
/// columns of a block at once (BLAS-3 in the supernodal case). update() and
/// downdate() modify the factor by +-C*C^T (adding or removing constraint rows)
/// without refactorizing.
///
/// Matrices are passed as lsmap::SparseMatrix (compressed or not). Only the lower
/// triangle (row >= column) is read, CHOLMOD's stype = -1: pass either the full
/// symmetric matrix or just its lower triangle; the strict upper part is ignored
/// (never checked for symmetry, only for NaN/Inf).
///
/// Errors: values that are not finite and matrices that are not positive
/// definite throw NumericalError (the message names the entry or column); shapes
/// that do not fit (non-square matrix, right-hand side with the wrong row count)
/// throw InputError; calls out of order (solve before factorize, a factorize
/// whose pattern was not analyzed) throw UsageError.
///
/// Threads: this module starts no threads. CHOLMOD's supernodal factorization and
/// solves call the BLAS (OpenBLAS), which uses as many threads as it is allowed:
/// the caller sets that limit with lsmap::ThreadLimit (core/threads.h). Debian's
/// CHOLMOD 5.12 also runs a few memory-bound loops of the supernodal
/// factorization in OpenMP regions with a compile-time thread count (3 extra
/// threads seen), which neither ThreadLimit nor OMP_NUM_THREADS set at run
/// time changes.
///
/// This header does not include cholmod.h; only solve/src does.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/core/types.h"

namespace lsmap {

/// Fill-reducing ordering computed by analyze().
enum class Ordering {
  metis,   ///< METIS nested dissection (fewest factor nonzeros on mesh matrices).
  amd,     ///< Approximate minimum degree (faster to compute, more fill).
  natural  ///< No permutation (for tests and already ordered matrices).
};

/// Storage of the numeric factor.
enum class FactorKind {
  supernodal,  ///< Supernodal LL^T: dense BLAS-3 blocks, fastest factorize and solve.
  simplicial   ///< Simplicial LDL^T, column by column: slower on large meshes.
};

/// Options fixed at construction of a CholeskySolver.
struct SolverOptions {
  /// Fill-reducing ordering (CHOLMOD nmethods = 1 with this method only).
  Ordering ordering = Ordering::metis;
  /// Supernodal or simplicial factor. A supernodal factor is converted to
  /// simplicial LDL^T by the first update()/downdate().
  FactorKind kind = FactorKind::supernodal;
  /// A pivot d_j (the j-th diagonal entry of D in A = L D L^T, i.e. L_jj^2 for
  /// LL^T) is rejected as not positive when d_j <= pivot_tolerance * A_jj
  /// (NumericalError naming the column). 0 rejects zero and negative pivots
  /// only: CHOLMOD reports them for LL^T, this class checks D for LDL^T.
  /// A singular system (say, a mesh component without any constraint) ends in
  /// a pivot of round-off size and either sign, seen at -1e-13 to -1e-11 times
  /// A_jj on generated tori of 400 to 22k vertices; a positive one is caught
  /// only by a tolerance above it. Well-posed but badly conditioned mesh
  /// systems have small true pivots too (4e-4 * A_jj on a 22k-vertex torus
  /// with one constraint, less on long thin meshes), so the default never
  /// rejects a valid system; check for unconstrained components upstream.
  double pivot_tolerance = 0.0;
  /// Check matrices, right-hand sides and solutions for NaN/Inf (O(nnz) and
  /// O(n * columns), cheap next to the factorization and the solve).
  bool check_finite = true;
  /// Memory cap in bytes for the numeric factor (0: no cap). factorize()
  /// compares estimated_factor_bytes() with it before CHOLMOD allocates the
  /// factor, and the first update() compares the extra simplicial factor of
  /// the conversion (see update()) with what is left; past the cap they throw
  /// ResourceError (exit code 3) with the estimate, and the solver keeps its
  /// analysis (a later factorize() with a larger cap is not possible: the cap
  /// is fixed at construction, build a new solver).
  std::size_t memory_limit_bytes = 0;
};

/// State and statistics of a CholeskySolver (see CholeskySolver::info()).
struct SolverInfo {
  Index rows = 0;                ///< n, the order of the analyzed matrix (0 before analyze).
  bool analyzed = false;         ///< analyze() succeeded.
  bool factorized = false;       ///< A numeric factor is available for solve().
  bool supernodal = false;       ///< The current factor is supernodal.
  std::int64_t factor_nnz = 0;   ///< Entries stored for L (see CholeskySolver::factor_nnz()).
  double factor_flops = 0;       ///< Flop count of one factorization (CHOLMOD's estimate).
  std::string ordering;          ///< The ordering used: "metis", "amd", "natural", ...
  double analyze_seconds = 0;    ///< Wall time of the last analyze().
  double factorize_seconds = 0;  ///< Wall time of the last factorize().
  double convert_seconds = 0;    ///< Supernodal -> simplicial conversion by the first update.
  double update_seconds = 0;     ///< Total time in update()/downdate() since the last factorize().
  std::int64_t update_rank = 0;  ///< Columns of C applied since the last factorize().
  int threads = 1;               ///< Threads the BLAS under CHOLMOD may use now.
};

class CholeskySolver;

/// One symbolic analysis (fill-reducing ordering and factor structure) shared
/// by the solvers of matrices with one lower-triangle pattern: the two sides
/// of a map whose meshes have the same connectivity. The first
/// CholeskySolver::analyze(A, shared) computes the analysis and keeps a copy;
/// a later one whose pattern (and ordering and factor kind) is the same copies
/// it instead of ordering again (METIS is most of analyze()'s time). Any other
/// pattern is analyzed anew and replaces the kept copy. Reusing gives the same
/// permutation and factor structure as a separate analysis of that pattern
/// (METIS reseeds its generator at every call), so the solutions are the same.
///
/// Thread-safe: concurrent analyze(A, shared) calls run one at a time (the
/// second waits for the first and copies its result). Move-only; it may
/// outlive or die before the solvers that used it (they own their copies).
class SharedAnalysis {
 public:
  SharedAnalysis();
  ~SharedAnalysis();
  SharedAnalysis(SharedAnalysis&&) noexcept;
  SharedAnalysis& operator=(SharedAnalysis&&) noexcept;
  SharedAnalysis(const SharedAnalysis&) = delete;
  SharedAnalysis& operator=(const SharedAnalysis&) = delete;

  /// analyze(A, *this) calls that copied the kept analysis instead of ordering.
  int reuses() const;
  /// analyze(A, *this) calls that ordered (and kept their analysis).
  int analyses() const;

 private:
  friend class CholeskySolver;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A stateful sparse Cholesky solver for symmetric positive definite matrices.
///
/// Typical use (least-squares meshes, K = L^T L + alpha^2 S^T S):
/// @code
///   CholeskySolver solver;          // METIS, supernodal
///   solver.compute(K);              // analyze + factorize
///   Matrix X = solver.solve(B);     // B: n x 3 (or n x k) right-hand sides
///   solver.update(C);               // K += C C^T (new constraint rows, columns of C)
///   X = solver.solve_refined(B2);   // solve with the updated factor, one refinement step
/// @endcode
///
/// Each object owns its CHOLMOD workspace (cholmod_common); objects are
/// independent and may be used from different threads. One object is not safe
/// for concurrent modification; concurrent const calls (solve, refine) are safe:
/// one of them uses the object's cached workspace, the others a temporary one.
/// Move-only; everything CHOLMOD allocated is freed by the destructor. A
/// moved-from object throws UsageError from every member except assignment,
/// destruction, options() and info().
class CholeskySolver {
 public:
  /// A solver with the given options; analyze() or compute() comes next.
  explicit CholeskySolver(const SolverOptions& options = {});
  ~CholeskySolver();
  /// Takes over the factor and workspace of `other`, which is left empty.
  CholeskySolver(CholeskySolver&& other) noexcept;
  /// Frees this solver's factor and takes over those of `other`.
  CholeskySolver& operator=(CholeskySolver&& other) noexcept;
  CholeskySolver(const CholeskySolver&) = delete;
  CholeskySolver& operator=(const CholeskySolver&) = delete;

  /// Symbolic analysis: fill-reducing ordering and the factor's structure.
  /// Reads only the pattern of the lower triangle of `A` (values are ignored);
  /// discards any previous factor. Throws InputError if A is not square,
  /// NumericalError if CHOLMOD runs out of memory.
  void analyze(const SparseMatrix& A);

  /// analyze(A), or a copy of the analysis `shared` keeps when it was made for
  /// the same lower-triangle pattern with the same ordering and factor kind
  /// (see SharedAnalysis); otherwise analyzes A and keeps the result in `shared`.
  /// @throws what analyze(A) throws.
  void analyze(const SparseMatrix& A, SharedAnalysis& shared);

  /// Numeric factorization with the analysis of the last analyze().
  /// The lower triangle of `A` must have the analyzed pattern or a subset of it
  /// (UsageError otherwise: call analyze() again). Discards all update()s and
  /// downdate()s and restores the factor kind of the options.
  /// Throws NumericalError naming the entry if a value is not finite (checked
  /// first: the previous factor stays usable), or naming the column if A is not
  /// positive definite (the solver then has no factor until the next factorize()).
  void factorize(const SparseMatrix& A);

  /// analyze(A) followed by factorize(A).
  /// @throws what analyze() and factorize() throw.
  void compute(const SparseMatrix& A);

  /// analyze(A, shared) followed by factorize(A).
  /// @throws what analyze() and factorize() throw.
  void compute(const SparseMatrix& A, SharedAnalysis& shared);

  /// Solves A X = B for all columns of B at once (B: n x k, any k >= 0).
  /// Throws UsageError without a factor, InputError if B does not have n rows,
  /// NumericalError if B or the solution is not finite.
  Matrix solve(const Eigen::Ref<const Matrix>& B) const;

  /// Solves A X = B into caller-provided storage: `X` must already be
  /// n x B.cols() (InputError otherwise). When X is contiguous (a Matrix, or a
  /// block of whole columns of one) CHOLMOD writes into it directly; X may be B.
  /// @throws UsageError without a factor; InputError for mismatched sizes;
  ///         NumericalError if B or the solution is not finite.
  void solve(const Eigen::Ref<const Matrix>& B, Eigen::Ref<Matrix> X) const;

  /// Rows `rows` of the solution X of A X = B for a B that is zero outside
  /// the rows `b_rows`: row i of `b_values` (|b_rows| x k) is row b_rows[i]
  /// of B (repeated rows add up). Returns |rows| x k, row i being X(rows[i], :).
  ///
  /// On a simplicial factor (after update()) this is CHOLMOD's sparse solve
  /// (cholmod_solve2 with Bset = b_rows and rows, one column at a time): the
  /// forward and backward solves visit only the elimination-tree paths from
  /// those rows to the root, which the solution on them depends on, instead of
  /// the whole factor. On a supernodal factor it is a full solve (a Bset solve
  /// would convert the factor to simplicial, slowing every later solve).
  /// Cost: the size of the union of those paths, which on a nested-dissection
  /// ordering includes the top separators whatever the rows.
  /// @throws UsageError without a factor; InputError if a row is out of range
  ///         or b_values does not have |b_rows| rows; NumericalError if a value
  ///         or a result is not finite.
  Matrix solve_rows(const std::vector<Index>& b_rows, const Eigen::Ref<const Matrix>& b_values,
                    const std::vector<Index>& rows) const;

  /// Rank-k update of the factor: the matrix becomes A + C C^T, with C n x k
  /// sparse (cholmod_updown, with C permuted into the factor's order here). To
  /// add constraint rows s_i (alpha * e_v for a vertex, or alpha times three
  /// barycentric weights for a point on a triangle) pass them as the columns of
  /// C; the right-hand side (+= alpha^2 s_i^T c_i) is the caller's business.
  ///
  /// Cost: the first update converts a supernodal factor to simplicial LDL^T
  /// once (cholmod_change_factor: 0.2 s at 50k vertices, where a factorization
  /// took 0.4 to 1.2 s on a loaded 2-core machine). Later solves use the
  /// simplicial factor: about as fast for 1 to 3 right-hand sides, several times
  /// slower per column for wide blocks (no BLAS-3). Each rank-1 update then
  /// costs about 1.3 ms at 50k vertices; factorize() restores the supernodal factor.
  ///
  /// Accuracy: alpha = 1e6 point-on-triangle rows make the matrix itself badly
  /// conditioned (~1e16): any two exact solvers agree only to ~1e-5 relative,
  /// and the updated factor is as good as a fresh one. Hundreds of alpha
  /// updates let the solution drift (~1e-4); solve_refined() removes it.
  /// Throws UsageError without a factor, InputError if C does not have n rows,
  /// NumericalError if a value of C is not finite (the factor is unchanged).
  void update(const SparseMatrix& C);

  /// Rank-k downdate: the matrix becomes A - C C^T (undoing an update(C)).
  /// Throws NumericalError if the result is not positive definite; the solver
  /// then has no factor until the next factorize(). Downdating an alpha = 1e6
  /// constraint cancels ~12 digits of the factor: after it, solve_refined(B, 2)
  /// was measured 1e-6 to 1e-5 (relative) away from the exact solution on a
  /// 1000-vertex torus. For full accuracy factorize(matrix()) again (the kept
  /// matrix() is exact: a downdate of an earlier update cancels exactly).
  void downdate(const SparseMatrix& C);

  /// Iterative refinement with the true matrix (the last factorized A plus all
  /// updates minus all downdates, see matrix()): `steps` times
  /// X += solve(B - A X). X must be n x B.cols() (InputError otherwise). After
  /// hundreds of alpha = 1e6 updates one step restores the accuracy of a fresh
  /// factorization. Allocates two n x k temporaries.
  /// @throws UsageError without a factor; InputError for mismatched sizes;
  ///         NumericalError if a residual or correction is not finite.
  void refine(const Eigen::Ref<const Matrix>& B, Eigen::Ref<Matrix> X, int steps = 1) const;

  /// solve(B) followed by refine(B, X, steps).
  /// @throws what solve() and refine() throw.
  Matrix solve_refined(const Eigen::Ref<const Matrix>& B, int steps = 1) const;

  /// The lower triangle of the current matrix, as used by refine(): the last
  /// factorized A plus the sum of all updates and downdates (kept apart from A
  /// so that an update followed by its downdate cancels exactly). A copy, O(nnz).
  /// @throws UsageError before analyze() or on a moved-from solver.
  SparseMatrix matrix() const;

  /// Order n of the analyzed matrix (0 before analyze()).
  Index rows() const;
  /// True once analyze() has succeeded.
  bool analyzed() const;
  /// True while a numeric factor is available for solve().
  bool factorized() const;
  /// Entries stored for L: for a supernodal factor the lower trapezoids of all
  /// supernodes (including the zeros of relaxed amalgamation), for a simplicial
  /// one the column counts; the symbolic estimate before factorize().
  std::int64_t factor_nnz() const;
  /// Estimated bytes of the numeric factor that factorize() builds, from the
  /// symbolic analysis (valid after analyze(); 0 before): for a supernodal
  /// factor its values (CHOLMOD's xsize doubles), row indices (ssize) and the
  /// largest update block of the factorization (maxcsize doubles); for a
  /// simplicial one the column counts' entries (value + row index each) with
  /// CHOLMOD's growth slack; plus the O(n) bookkeeping arrays in both cases.
  /// The memory_limit_bytes check uses this figure.
  std::size_t estimated_factor_bytes() const;
  /// True if the current factor is supernodal (false after the first update()).
  bool is_supernodal() const;
  /// Wall time of the last analyze(), in seconds.
  double analyze_seconds() const;
  /// Wall time of the last factorize(), in seconds.
  double factorize_seconds() const;
  /// Threads the BLAS under CHOLMOD may use now (OpenBLAS' setting, which
  /// lsmap::ThreadLimit controls; 1 if the BLAS cannot tell).
  int threads() const;
  /// All statistics at once.
  SolverInfo info() const;
  /// The options given at construction.
  const SolverOptions& options() const;

 private:
  struct Impl;
  void analyze_with(const SparseMatrix& A, SharedAnalysis* shared);
  Impl& impl(const char* where);
  const Impl& impl(const char* where) const;
  SolverOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// One-off solve of A X = B (analyze, factorize, solve, free) with a symmetric
/// positive definite A (lower triangle read). Same errors as CholeskySolver.
Matrix solve_spd(const SparseMatrix& A, const Eigen::Ref<const Matrix>& B,
                 const SolverOptions& options = {});

/// Name of an ordering ("metis", "amd", "natural").
std::string to_string(Ordering ordering);
/// Name of a factor kind ("supernodal", "simplicial").
std::string to_string(FactorKind kind);

}  // namespace lsmap
