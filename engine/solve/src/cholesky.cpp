// The only translation unit of lsmap that includes cholmod.h.

#include "lsmap/solve/cholesky.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"

namespace lsmap {
namespace {

// ---------------------------------------------------------------------------
// Zero-copy views of Eigen storage as CHOLMOD objects (CHOLMOD only reads the
// inputs of analyze/factorize/updown/solve, so the const_casts are safe).

cholmod_sparse sparse_view(const SparseMatrix& A, int stype) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<Index*>(A.outerIndexPtr());
  s.i = const_cast<Index*>(A.innerIndexPtr());
  s.x = const_cast<Scalar*>(A.valuePtr());
  s.nz = A.isCompressed() ? nullptr : const_cast<Index*>(A.innerNonZeroPtr());
  s.z = nullptr;
  s.stype = stype;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;  // Eigen keeps the inner indices of every column sorted
  s.packed = A.isCompressed() ? 1 : 0;
  return s;
}

cholmod_dense dense_view(const Scalar* data, Eigen::Index rows, Eigen::Index cols,
                         Eigen::Index ld) {
  cholmod_dense d{};
  d.nrow = static_cast<size_t>(rows);
  d.ncol = static_cast<size_t>(cols);
  d.d = static_cast<size_t>(std::max(ld, rows));
  d.nzmax = d.d * d.ncol;
  d.x = const_cast<Scalar*>(data);
  d.z = nullptr;
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

// Gives a CHOLMOD-allocated dense workspace the shape cholmod_solve2 is about to
// ask for, if its buffer is large enough, so that cholmod_ensure_dense (which
// compares nrow, ncol and d exactly) reuses it instead of reallocating.
void fit_workspace(cholmod_dense* W, size_t nrow, size_t ncol, size_t d) {
  if (W == nullptr || W->xtype != CHOLMOD_REAL || d < nrow || W->nzmax < d * ncol) return;
  W->nrow = nrow;
  W->ncol = ncol;
  W->d = d;
}

// ---------------------------------------------------------------------------
// Messages and checks.

std::string format_double(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

std::string status_text(int status) {
  switch (status) {
    case CHOLMOD_OK:
      return "ok";
    case CHOLMOD_NOT_INSTALLED:
      return "method not installed in this CHOLMOD build";
    case CHOLMOD_OUT_OF_MEMORY:
      return "out of memory";
    case CHOLMOD_TOO_LARGE:
      return "problem too large (integer overflow)";
    case CHOLMOD_INVALID:
      return "invalid input";
    case CHOLMOD_GPU_PROBLEM:
      return "GPU failure";
    case CHOLMOD_NOT_POSDEF:
      return "matrix not positive definite";
    case CHOLMOD_DSMALL:
      return "tiny pivot";
    default:
      return "status " + std::to_string(status);
  }
}

std::string where_prefix(const char* where) { return std::string("CholeskySolver::") + where; }

[[noreturn]] void throw_usage(const char* where, const std::string& message) {
  throw UsageError(where_prefix(where) + ": " + message);
}

[[noreturn]] void throw_input(const char* where, const std::string& message) {
  throw InputError(where_prefix(where) + ": " + message);
}

[[noreturn]] void throw_numerical(const char* where, const std::string& message) {
  throw NumericalError(where_prefix(where) + ": " + message);
}

void check_finite_sparse(const SparseMatrix& A, const char* where, const char* name) {
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      if (!std::isfinite(it.value())) {
        throw_numerical(where, std::string(name) + " entry (" + std::to_string(it.row()) + ", " +
                                   std::to_string(it.col()) + ") is " + format_double(it.value()) +
                                   ", expected a finite value");
      }
    }
  }
}

void check_finite_dense(const Eigen::Ref<const Matrix>& B, const char* where, const char* name) {
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const Scalar* col = B.data() + j * B.outerStride();
    for (Eigen::Index i = 0; i < B.rows(); ++i) {
      if (!std::isfinite(col[i])) {
        throw_numerical(where, std::string(name) + " entry (" + std::to_string(i) + ", " +
                                   std::to_string(j) + ") is " + format_double(col[i]) +
                                   ", expected a finite value");
      }
    }
  }
}

void check_square(const SparseMatrix& A, const char* where) {
  if (A.rows() != A.cols()) {
    throw_input(where, "the matrix is " + std::to_string(A.rows()) + " x " +
                           std::to_string(A.cols()) + ", expected a square matrix");
  }
}

std::string ordering_name(int ordering) {
  switch (ordering) {
    case CHOLMOD_NATURAL:
      return "natural";
    case CHOLMOD_GIVEN:
      return "given";
    case CHOLMOD_AMD:
      return "amd";
    case CHOLMOD_METIS:
      return "metis";
    case CHOLMOD_NESDIS:
      return "nesdis";
    case CHOLMOD_COLAMD:
      return "colamd";
    case CHOLMOD_POSTORDERED:
      return "postordered";
    default:
      return "unknown";
  }
}

// Entries stored for L (see CholeskySolver::factor_nnz()).
std::int64_t stored_entries(const cholmod_factor* L) {
  if (L == nullptr) return 0;
  std::int64_t total = 0;
  if (L->is_super) {
    const Index* super = static_cast<const Index*>(L->super);
    const Index* pi = static_cast<const Index*>(L->pi);
    for (size_t s = 0; s < L->nsuper; ++s) {
      const std::int64_t ncols = super[s + 1] - super[s];
      const std::int64_t nrows = pi[s + 1] - pi[s];
      total += ncols * (ncols + 1) / 2 + (nrows - ncols) * ncols;
    }
  } else if (L->xtype != CHOLMOD_PATTERN) {
    const Index* nz = static_cast<const Index*>(L->nz);
    for (size_t j = 0; j < L->n; ++j) total += nz[j];
  } else {
    const Index* count = static_cast<const Index*>(L->ColCount);
    for (size_t j = 0; j < L->n; ++j) total += count[j];
  }
  return total;
}

// Bytes of the simplicial LDL^T factor with column counts summing to `lnz`: a
// value and a row index per entry, with the slack CHOLMOD leaves for growth
// (grow0 = 1.2 of lnz in cholmod_change_factor), and 6 arrays of n entries.
double simplicial_bytes(double lnz, double n) {
  return 1.2 * lnz * static_cast<double>(sizeof(double) + sizeof(Index)) +
         6.0 * n * static_cast<double>(sizeof(Index)) + n * sizeof(double);
}

// Estimated bytes of the numeric factor of the symbolic or numeric factor L
// (see CholeskySolver::estimated_factor_bytes()).
double factor_bytes(const cholmod_factor* L) {
  if (L == nullptr) return 0;
  const double n = static_cast<double>(L->n);
  if (L->is_super) {
    return std::ceil(static_cast<double>(L->xsize) * sizeof(double) +
                     static_cast<double>(L->ssize) * sizeof(Index) +
                     static_cast<double>(L->maxcsize) * sizeof(double) +
                     static_cast<double>(3 * L->nsuper + 3) * sizeof(Index) +
                     4.0 * n * sizeof(Index));
  }
  return std::ceil(simplicial_bytes(static_cast<double>(stored_entries(L)), n));
}

// Throws ResourceError when `bytes` is above the cap (cap 0: no cap).
void check_memory(const char* where, const std::string& what, double bytes, double nnz,
                  std::size_t cap) {
  if (cap == 0 || bytes <= static_cast<double>(cap)) return;
  throw ResourceError(where_prefix(where) + ": " + what + " needs an estimated " +
                      format_bytes(bytes) + " (factor nnz " + format_double(nnz) +
                      "), above the memory cap of " + format_bytes(static_cast<double>(cap)) +
                      "; raise the cap (lsmap --memory-cap or LSMAP_MEMORY_CAP) or use a smaller "
                      "mesh");
}

// A dense workspace for cholmod_solve2 with its own cholmod_common.
struct Workspace {
  cholmod_common common{};
  cholmod_dense* X = nullptr;  // solution, when the caller's storage cannot take it directly
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  // Sparse-right-hand-side solves (solve_rows): their own X and Y (other
  // shapes than the dense solves'), the computed set, the pattern of Bset and
  // a zero right-hand side of n rows that each solve fills and clears.
  cholmod_dense* Xb = nullptr;
  cholmod_dense* Yb = nullptr;
  cholmod_sparse* Xset = nullptr;
  std::vector<Index> bset_p;
  std::vector<Index> bset_i;
  std::vector<Scalar> b;

  Workspace() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Workspace() {
    cholmod_free_dense(&X, &common);
    cholmod_free_dense(&Y, &common);
    cholmod_free_dense(&E, &common);
    cholmod_free_dense(&Xb, &common);
    cholmod_free_dense(&Yb, &common);
    cholmod_free_sparse(&Xset, &common);
    cholmod_finish(&common);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
};

// Entry (r, c) of a compressed matrix with sorted columns (0 if not stored).
Scalar entry(const SparseMatrix& A, Index r, Index c) {
  if (A.outerSize() == 0) return 0;
  const Index* inner = A.innerIndexPtr();
  const Index* begin = inner + A.outerIndexPtr()[c];
  const Index* end = inner + A.outerIndexPtr()[c + 1];
  const Index* hit = std::lower_bound(begin, end, r);
  return hit != end && *hit == r ? A.valuePtr()[hit - inner] : Scalar(0);
}

// Adds sign * lower(C C^T) to the lower triangle `lower` (compressed, sorted):
// in place where the entry exists, by one sparse sum for the new ones.
void add_outer_product(SparseMatrix& lower, const SparseMatrix& C, Scalar sign) {
  std::vector<Triplet> missing;
  std::vector<std::pair<Index, Scalar>> column;
  Index* outer = lower.outerIndexPtr();
  Index* inner = lower.innerIndexPtr();
  Scalar* values = lower.valuePtr();
  for (Eigen::Index j = 0; j < C.outerSize(); ++j) {
    column.clear();
    for (SparseMatrix::InnerIterator it(C, j); it; ++it) {
      if (it.value() != 0) column.emplace_back(static_cast<Index>(it.row()), it.value());
    }
    for (const auto& [ra, va] : column) {
      for (const auto& [rb, vb] : column) {
        if (rb > ra) continue;  // entry (ra, rb) with ra >= rb lies in the lower triangle
        const Scalar v = sign * va * vb;
        Index* begin = inner + outer[rb];
        Index* end = inner + outer[rb + 1];
        Index* hit = std::lower_bound(begin, end, ra);
        if (hit != end && *hit == ra) {
          values[hit - inner] += v;
        } else {
          missing.emplace_back(ra, rb, v);
        }
      }
    }
  }
  if (!missing.empty()) {
    SparseMatrix extra(lower.rows(), lower.cols());
    extra.setFromTriplets(missing.begin(), missing.end());
    SparseMatrix sum = lower + extra;
    lower = std::move(sum);
    lower.makeCompressed();
  }
}

}  // namespace

// ---------------------------------------------------------------------------

struct CholeskySolver::Impl {
  explicit Impl(const SolverOptions& opts) : options(opts) {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
    common.nmethods = 1;
    common.postorder = 1;
    switch (options.ordering) {
      case Ordering::metis:
        common.method[0].ordering = CHOLMOD_METIS;
        break;
      case Ordering::amd:
        common.method[0].ordering = CHOLMOD_AMD;
        break;
      case Ordering::natural:
        common.method[0].ordering = CHOLMOD_NATURAL;
        common.postorder = 0;
        break;
    }
    common.supernodal =
        options.kind == FactorKind::supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    common.final_asis = 1;  // supernodal stays LL^T, simplicial stays LDL^T
    common.quick_return_if_not_posdef = 1;
  }

  ~Impl() {
    free_factors();
    cholmod_finish(&common);
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void free_factors() {
    cholmod_free_factor(&L, &common);
    cholmod_free_factor(&symbolic, &common);
    factorized = false;
    modified = false;
  }

  // Throws NumericalError for a failed CHOLMOD call (status < 0).
  [[noreturn]] void fail(const char* where, const char* call) const {
    std::string message = std::string(call) + " failed: " + status_text(common.status);
    if (common.status == CHOLMOD_OUT_OF_MEMORY) {
      double entries = static_cast<double>(stored_entries(L));
      if (entries == 0) entries = common.lnz;
      const double mib = 1.0 / (1024.0 * 1024.0);
      message += " (the factor needs about " + format_double(entries * 12.0 * mib) + " MiB for " +
                 format_double(entries) + " nonzeros; CHOLMOD's peak use so far was " +
                 format_double(static_cast<double>(common.memory_usage) * mib) + " MiB)";
    }
    throw_numerical(where, message);
  }

  // Original (unpermuted) index of factor column k.
  Index original(Index k) const { return perm.empty() ? k : perm[static_cast<size_t>(k)]; }

  [[noreturn]] void fail_not_posdef(const char* where, Index k, double pivot, bool known) const {
    std::string message =
        "the matrix is not positive definite: the factorization failed at column " +
        std::to_string(original(k)) + " (step " + std::to_string(k) + " of " + std::to_string(n) +
        " in the " + ordering_name(L ? L->ordering : 0) + " order)";
    if (known) message += ", pivot " + format_double(pivot);
    message +=
        "; the system is singular or indefinite (e.g. a mesh component without any "
        "constraint, or a negative weight)";
    throw_numerical(where, message);
  }

  // Diagonal entry A_cc of the current matrix (0 if not stored).
  Scalar diagonal(Index c) const { return entry(base, c, c) + entry(delta, c, c); }

  // Checks every pivot d_k of the numeric factor against tolerance * A_kk;
  // throws NumericalError naming the first column that fails.
  void check_pivots(const char* where) const {
    const double tol = options.pivot_tolerance;
    auto check = [&](Index k, double pivot) {
      if (!(pivot > 0) || (tol > 0 && pivot <= tol * diagonal(original(k)))) {
        fail_not_posdef(where, k, pivot, true);
      }
    };
    const Scalar* x = static_cast<const Scalar*>(L->x);
    if (L->is_super) {
      const Index* super = static_cast<const Index*>(L->super);
      const Index* pi = static_cast<const Index*>(L->pi);
      const Index* px = static_cast<const Index*>(L->px);
      for (size_t s = 0; s < L->nsuper; ++s) {
        const Index nsrow = pi[s + 1] - pi[s];
        for (Index k = super[s]; k < super[s + 1]; ++k) {
          const Index local = k - super[s];
          const Scalar ljj = x[px[s] + local * nsrow + local];
          check(k, ljj * ljj);
        }
      }
    } else {
      const Index* p = static_cast<const Index*>(L->p);
      for (Index k = 0; k < n; ++k) {
        const Scalar d = x[p[k]];
        check(k, L->is_ll ? d * d : d);
      }
    }
  }

  void modify(const SparseMatrix& C, bool up, const char* where) {
    if (!factorized) throw_usage(where, "no factor: call factorize() or compute() first");
    if (C.rows() != n) {
      throw_input(where, "C has " + std::to_string(C.rows()) + " rows, expected " +
                             std::to_string(n) + " (one per row of the factorized matrix)");
    }
    if (options.check_finite) check_finite_sparse(C, where, "C");
    if (C.cols() == 0 || C.nonZeros() == 0) return;

    Timer timer;
    if (L->is_super || L->is_ll) {
      // cholmod_updown works on a simplicial LDL^T factor: convert once. The
      // conversion holds both factors for a moment.
      const double entries = static_cast<double>(stored_entries(L));
      check_memory(where, "converting the Cholesky factor for updates",
                   factor_bytes(L) + simplicial_bytes(entries, static_cast<double>(n)), entries,
                   options.memory_limit_bytes);
      Timer convert;
      if (!cholmod_change_factor(CHOLMOD_REAL, 0, 0, 0, 1, L, &common) ||
          common.status < CHOLMOD_OK) {
        fail(where, "cholmod_change_factor");
      }
      convert_seconds += convert.seconds();
    }
    modified = true;  // factorize() must start again from the symbolic analysis

    // The update must be given in the factor's order (rows permuted), sorted.
    std::vector<Triplet> triplets;
    triplets.reserve(static_cast<size_t>(C.nonZeros()));
    for (Eigen::Index j = 0; j < C.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(C, j); it; ++it) {
        const Index row =
            iperm.empty() ? static_cast<Index>(it.row()) : iperm[static_cast<size_t>(it.row())];
        triplets.emplace_back(row, static_cast<Index>(it.col()), it.value());
      }
    }
    SparseMatrix permuted(C.rows(), C.cols());
    permuted.setFromTriplets(triplets.begin(), triplets.end());
    permuted.makeCompressed();
    cholmod_sparse c = sparse_view(permuted, 0);

    const int ok = cholmod_updown(up ? 1 : 0, &c, L, &common);
    if (!ok || common.status < CHOLMOD_OK) {
      factorized = false;
      fail(where, "cholmod_updown");
    }
    add_outer_product(delta, C, up ? Scalar(1) : Scalar(-1));
    update_rank += C.cols();
    if (!up) {
      if (common.status == CHOLMOD_NOT_POSDEF) {
        factorized = false;
        fail_not_posdef(where, static_cast<Index>(std::min<size_t>(L->minor, L->n - 1)), 0.0,
                        false);
      }
      try {
        check_pivots(where);
      } catch (...) {
        factorized = false;
        throw;
      }
    }
    update_seconds += timer.seconds();
  }

  // Solves into X (n x k, leading dimension ldx), or into the workspace.
  void solve_with(Workspace& ws, const Eigen::Ref<const Matrix>& B, Scalar* x_data,
                  Eigen::Index ldx) const {
    const size_t nn = static_cast<size_t>(n);
    const size_t k = static_cast<size_t>(B.cols());
    cholmod_dense b = dense_view(B.data(), B.rows(), B.cols(), B.outerStride());

    // Can CHOLMOD write the solution straight into the caller's storage?
    const Scalar* b_begin = B.data();
    const Scalar* b_end = B.data() + (B.cols() - 1) * B.outerStride() + B.rows();
    const Scalar* x_begin = x_data;
    const Scalar* x_end = x_data + (B.cols() - 1) * ldx + B.rows();
    const bool overlap = x_begin < b_end && b_begin < x_end;
    const bool direct = !overlap && (ldx == n || k == 1);

    cholmod_dense x_view = dense_view(x_data, n, B.cols(), n);
    cholmod_dense* X = direct ? &x_view : ws.X;
    if (!direct) fit_workspace(ws.X, nn, k, nn);
    if (L->is_super) {
      fit_workspace(ws.Y, nn, k, nn);
      fit_workspace(ws.E, k, L->maxesize, k);
    } else {
      const size_t nr = std::max<size_t>(4, k);
      fit_workspace(ws.Y, nr, nn, nr);
    }

    const int ok = cholmod_solve2(CHOLMOD_A, L, &b, nullptr, &X, nullptr, &ws.Y, &ws.E, &ws.common);
    if (direct && X != &x_view) {
      // Cannot happen with matching dimensions; never let CHOLMOD own Eigen memory.
      throw_numerical("solve", "internal error: CHOLMOD replaced the output view");
    }
    if (!ok || ws.common.status < CHOLMOD_OK) {
      if (!direct) ws.X = X;
      throw_numerical("solve",
                      std::string("cholmod_solve2 failed: ") + status_text(ws.common.status));
    }
    if (!direct) {
      ws.X = X;
      const Scalar* src = static_cast<const Scalar*>(X->x);
      for (size_t j = 0; j < k; ++j) {
        std::copy(src + j * X->d, src + j * X->d + nn, x_data + j * static_cast<size_t>(ldx));
      }
    }
  }

  void solve_into(const Eigen::Ref<const Matrix>& B, Eigen::Ref<Matrix> X) const {
    if (!factorized) throw_usage("solve", "no factor: call factorize() or compute() first");
    if (B.rows() != n) {
      throw_input("solve", "the right-hand side has " + std::to_string(B.rows()) +
                               " rows, expected " + std::to_string(n));
    }
    if (X.rows() != n || X.cols() != B.cols()) {
      throw_input("solve", "the output is " + std::to_string(X.rows()) + " x " +
                               std::to_string(X.cols()) + ", expected " + std::to_string(n) +
                               " x " + std::to_string(B.cols()));
    }
    if (B.cols() == 0 || n == 0) return;
    if (options.check_finite) check_finite_dense(B, "solve", "right-hand side");

    std::unique_lock<std::mutex> lock(ws_mutex, std::try_to_lock);
    if (lock.owns_lock()) {
      solve_with(ws, B, X.data(), X.outerStride());
    } else {
      Workspace local;  // another thread is using the cached workspace
      solve_with(local, B, X.data(), X.outerStride());
    }
    if (options.check_finite) {
      check_finite_dense(X, "solve", "solution");
    }
  }

  // solve_rows on a simplicial factor: one Bset solve per column.
  void solve_rows_with(Workspace& ws, const std::vector<Index>& b_rows,
                       const Eigen::Ref<const Matrix>& b_values, const std::vector<Index>& rows,
                       Matrix& out) const {
    const size_t nn = static_cast<size_t>(n);
    ws.bset_i.assign(b_rows.begin(), b_rows.end());
    ws.bset_i.insert(ws.bset_i.end(), rows.begin(), rows.end());
    std::sort(ws.bset_i.begin(), ws.bset_i.end());
    ws.bset_i.erase(std::unique(ws.bset_i.begin(), ws.bset_i.end()), ws.bset_i.end());
    ws.bset_p = {0, static_cast<Index>(ws.bset_i.size())};
    cholmod_sparse bset{};
    bset.nrow = nn;
    bset.ncol = 1;
    bset.nzmax = ws.bset_i.size();
    bset.p = ws.bset_p.data();
    bset.i = ws.bset_i.data();
    bset.stype = 0;
    bset.itype = CHOLMOD_INT;
    bset.xtype = CHOLMOD_PATTERN;
    bset.dtype = CHOLMOD_DOUBLE;
    bset.sorted = 1;
    bset.packed = 1;
    ws.b.assign(nn, 0.0);
    cholmod_dense b = dense_view(ws.b.data(), n, 1, n);
    for (Eigen::Index j = 0; j < b_values.cols(); ++j) {
      for (size_t i = 0; i < b_rows.size(); ++i)
        ws.b[static_cast<size_t>(b_rows[i])] += b_values(static_cast<Eigen::Index>(i), j);
      const int ok =
          cholmod_solve2(CHOLMOD_A, L, &b, &bset, &ws.Xb, &ws.Xset, &ws.Yb, &ws.E, &ws.common);
      for (Index r : b_rows) ws.b[static_cast<size_t>(r)] = 0;
      if (!ok || ws.common.status < CHOLMOD_OK) {
        throw_numerical("solve_rows",
                        std::string("cholmod_solve2 failed: ") + status_text(ws.common.status));
      }
      const Scalar* x = static_cast<const Scalar*>(ws.Xb->x);
      for (size_t i = 0; i < rows.size(); ++i)
        out(static_cast<Eigen::Index>(i), j) = x[static_cast<size_t>(rows[i])];
    }
  }

  Matrix solve_rows(const std::vector<Index>& b_rows, const Eigen::Ref<const Matrix>& b_values,
                    const std::vector<Index>& rows) const {
    const char* where = "solve_rows";
    if (!factorized) throw_usage(where, "no factor: call factorize() or compute() first");
    if (static_cast<Eigen::Index>(b_rows.size()) != b_values.rows()) {
      throw_input(where, "b_values has " + std::to_string(b_values.rows()) + " rows, expected " +
                             std::to_string(b_rows.size()) + " (one per entry of b_rows)");
    }
    for (const std::vector<Index>* list : {&b_rows, &rows}) {
      for (Index r : *list) {
        if (r < 0 || r >= n) {
          throw_input(where, "row " + std::to_string(r) + " out of range; expected 0.." +
                                 std::to_string(n - 1));
        }
      }
    }
    if (options.check_finite) check_finite_dense(b_values, where, "right-hand side");
    Matrix out(static_cast<Eigen::Index>(rows.size()), b_values.cols());
    if (rows.empty() || b_values.cols() == 0) return out;
    if (L->is_super) {
      Matrix B = Matrix::Zero(n, b_values.cols());
      for (size_t i = 0; i < b_rows.size(); ++i)
        B.row(b_rows[i]) += b_values.row(static_cast<Eigen::Index>(i));
      Matrix X(n, B.cols());
      solve_into(B, X);
      for (size_t i = 0; i < rows.size(); ++i)
        out.row(static_cast<Eigen::Index>(i)) = X.row(rows[i]);
      return out;
    }
    std::unique_lock<std::mutex> lock(ws_mutex, std::try_to_lock);
    if (lock.owns_lock()) {
      solve_rows_with(ws, b_rows, b_values, rows, out);
    } else {
      Workspace local;  // another thread is using the cached workspace
      solve_rows_with(local, b_rows, b_values, rows, out);
    }
    if (options.check_finite) check_finite_dense(out, where, "solution");
    return out;
  }

  SolverOptions options;
  cholmod_common common{};
  cholmod_factor* L = nullptr;         // symbolic after analyze, numeric after factorize
  cholmod_factor* symbolic = nullptr;  // pristine copy of the analysis
  bool analyzed = false;
  bool factorized = false;
  bool modified = false;  // L's structure differs from `symbolic` (converted, updated, failed)
  Index n = 0;
  std::vector<Index> pattern_outer;  // lower-triangle pattern given to analyze()
  std::vector<Index> pattern_inner;
  std::vector<Index> perm;   // factor row k is row perm[k] of A (empty: identity)
  std::vector<Index> iperm;  // inverse of perm
  // The current matrix is base + delta (lower triangles): base is the last
  // factorized matrix, delta the sum of the updates and downdates, kept apart
  // so that downdating an update cancels exactly instead of rounding base.
  SparseMatrix base;
  SparseMatrix delta;
  double flops = 0;
  double analyze_seconds = 0;
  double factorize_seconds = 0;
  double convert_seconds = 0;
  double update_seconds = 0;
  std::int64_t update_rank = 0;

  mutable std::mutex ws_mutex;
  mutable Workspace ws;
};

// ---------------------------------------------------------------------------

CholeskySolver::CholeskySolver(const SolverOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(options)) {}

CholeskySolver::~CholeskySolver() = default;
CholeskySolver::CholeskySolver(CholeskySolver&& other) noexcept = default;
CholeskySolver& CholeskySolver::operator=(CholeskySolver&& other) noexcept = default;

CholeskySolver::Impl& CholeskySolver::impl(const char* where) {
  if (!impl_) throw_usage(where, "the solver was moved from");
  return *impl_;
}

const CholeskySolver::Impl& CholeskySolver::impl(const char* where) const {
  if (!impl_) throw_usage(where, "the solver was moved from");
  return *impl_;
}

// ---------------------------------------------------------------------------

struct SharedAnalysis::Impl {
  Impl() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Impl() {
    cholmod_free_factor(&symbolic, &common);
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::mutex mutex;  // one analyze(A, shared) at a time
  cholmod_common common{};
  cholmod_factor* symbolic = nullptr;  // the kept analysis (null: none yet)
  Ordering ordering = Ordering::metis;
  FactorKind kind = FactorKind::supernodal;
  std::vector<Index> pattern_outer;
  std::vector<Index> pattern_inner;
  double flops = 0;
  int reuses = 0;
  int analyses = 0;
};

SharedAnalysis::SharedAnalysis() : impl_(std::make_unique<Impl>()) {}
SharedAnalysis::~SharedAnalysis() = default;
SharedAnalysis::SharedAnalysis(SharedAnalysis&&) noexcept = default;
SharedAnalysis& SharedAnalysis::operator=(SharedAnalysis&&) noexcept = default;

int SharedAnalysis::reuses() const {
  if (!impl_) return 0;
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->reuses;
}

int SharedAnalysis::analyses() const {
  if (!impl_) return 0;
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->analyses;
}

void CholeskySolver::analyze(const SparseMatrix& A) { analyze_with(A, nullptr); }

void CholeskySolver::analyze(const SparseMatrix& A, SharedAnalysis& shared) {
  if (!shared.impl_) throw_usage("analyze", "the shared analysis was moved from");
  analyze_with(A, &shared);
}

void CholeskySolver::analyze_with(const SparseMatrix& A, SharedAnalysis* shared) {
  Impl& s = impl("analyze");
  check_square(A, "analyze");
  s.free_factors();
  s.analyzed = false;
  s.update_rank = 0;
  s.update_seconds = 0;
  s.convert_seconds = 0;
  s.factorize_seconds = 0;

  SparseMatrix lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  s.n = static_cast<Index>(A.rows());
  s.perm.clear();
  s.iperm.clear();
  s.pattern_outer.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + lower.outerSize() + 1);
  s.pattern_inner.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  s.base = std::move(lower);
  s.delta = SparseMatrix(s.n, s.n);
  s.delta.makeCompressed();
  if (s.n == 0) {  // nothing to order; CHOLMOD rejects empty matrices
    s.analyze_seconds = 0;
    s.flops = 0;
    s.analyzed = true;
    return;
  }

  cholmod_sparse a = sparse_view(A, -1);
  Timer timer;
  std::unique_lock<std::mutex> shared_lock;
  SharedAnalysis::Impl* keep = shared != nullptr ? shared->impl_.get() : nullptr;
  if (keep != nullptr) shared_lock = std::unique_lock<std::mutex>(keep->mutex);
  // Reuse only an analysis of this very pattern, ordering and factor kind.
  const bool reuse = keep != nullptr && keep->symbolic != nullptr &&
                     static_cast<Index>(keep->symbolic->n) == s.n &&
                     keep->ordering == s.options.ordering && keep->kind == s.options.kind &&
                     keep->pattern_outer == s.pattern_outer &&
                     keep->pattern_inner == s.pattern_inner;
  if (reuse) {
    s.L = cholmod_copy_factor(keep->symbolic, &s.common);
    if (s.L == nullptr || s.common.status < CHOLMOD_OK) {
      cholmod_free_factor(&s.L, &s.common);
      s.fail("analyze", "cholmod_copy_factor");
    }
    s.flops = keep->flops;
    ++keep->reuses;
  } else {
    {
      // METIS (through GKlib) draws from one process-wide random generator: two
      // orderings at once interleave its draws, so each side's permutation (and
      // with it the factor's round-off) changed from run to run at two threads.
      // One ordering at a time keeps every ordering what it is on one thread.
      static std::mutex ordering_mutex;
      const std::lock_guard<std::mutex> lock(ordering_mutex);
      s.L = cholmod_analyze(&a, &s.common);
    }
    if (s.L == nullptr || s.common.status < CHOLMOD_OK) {
      cholmod_free_factor(&s.L, &s.common);
      s.fail("analyze", "cholmod_analyze");
    }
    s.flops = s.common.fl;
  }
  s.symbolic = cholmod_copy_factor(s.L, &s.common);
  if (s.symbolic == nullptr || s.common.status < CHOLMOD_OK) {
    s.free_factors();
    s.fail("analyze", "cholmod_copy_factor");
  }
  if (keep != nullptr && !reuse) {
    // Keep this analysis for the next solver with the same pattern.
    cholmod_factor* copy = cholmod_copy_factor(s.L, &keep->common);
    if (copy != nullptr && keep->common.status >= CHOLMOD_OK) {
      cholmod_free_factor(&keep->symbolic, &keep->common);
      keep->symbolic = copy;
      keep->ordering = s.options.ordering;
      keep->kind = s.options.kind;
      keep->pattern_outer = s.pattern_outer;
      keep->pattern_inner = s.pattern_inner;
      keep->flops = s.flops;
    } else {
      cholmod_free_factor(&copy, &keep->common);  // not kept: the next solver orders anew
    }
    ++keep->analyses;
  }
  s.analyze_seconds = timer.seconds();

  if (s.L->ordering != CHOLMOD_NATURAL && s.L->Perm != nullptr) {
    const Index* p = static_cast<const Index*>(s.L->Perm);
    s.perm.assign(p, p + s.n);
    s.iperm.resize(s.perm.size());
    for (size_t k = 0; k < s.perm.size(); ++k)
      s.iperm[static_cast<size_t>(s.perm[k])] = static_cast<Index>(k);
  }
  s.analyzed = true;
}

void CholeskySolver::factorize(const SparseMatrix& A) {
  Impl& s = impl("factorize");
  if (!s.analyzed) throw_usage("factorize", "not analyzed: call analyze() or compute() first");
  check_square(A, "factorize");
  if (A.rows() != s.n) {
    throw_input("factorize", "the matrix is " + std::to_string(A.rows()) + " x " +
                                 std::to_string(A.cols()) + ", the analyzed one " +
                                 std::to_string(s.n) + " x " + std::to_string(s.n));
  }
  if (s.options.check_finite) check_finite_sparse(A, "factorize", "matrix");

  SparseMatrix lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  // The pattern must be a subset of the analyzed one (CHOLMOD does not check).
  for (Index j = 0; j < s.n; ++j) {
    Index q = s.pattern_outer[static_cast<size_t>(j)];
    const Index q_end = s.pattern_outer[static_cast<size_t>(j) + 1];
    for (Index p = lower.outerIndexPtr()[j]; p < lower.outerIndexPtr()[j + 1]; ++p) {
      const Index row = lower.innerIndexPtr()[p];
      while (q < q_end && s.pattern_inner[static_cast<size_t>(q)] < row) ++q;
      if (q == q_end || s.pattern_inner[static_cast<size_t>(q)] != row) {
        throw_usage("factorize", "entry (" + std::to_string(row) + ", " + std::to_string(j) +
                                     ") is not in the analyzed pattern: call analyze() again");
      }
    }
  }

  check_memory("factorize", "the Cholesky factor", factor_bytes(s.symbolic),
               static_cast<double>(stored_entries(s.symbolic)), s.options.memory_limit_bytes);
  s.factorized = false;
  s.update_rank = 0;
  s.update_seconds = 0;
  s.convert_seconds = 0;
  if (s.n == 0) {
    s.factorized = true;
    return;
  }
  if (s.modified || s.L == nullptr) {
    cholmod_free_factor(&s.L, &s.common);
    s.L = cholmod_copy_factor(s.symbolic, &s.common);
    if (s.L == nullptr || s.common.status < CHOLMOD_OK) s.fail("factorize", "cholmod_copy_factor");
    s.modified = false;
  }
  s.base = std::move(lower);
  s.delta = SparseMatrix(s.n, s.n);
  s.delta.makeCompressed();

  cholmod_sparse a = sparse_view(A, -1);
  Timer timer;
  const int ok = cholmod_factorize(&a, s.L, &s.common);
  s.factorize_seconds = timer.seconds();
  if (!ok || s.common.status < CHOLMOD_OK) {
    s.modified = true;
    s.fail("factorize", "cholmod_factorize");
  }
  if (s.common.status == CHOLMOD_NOT_POSDEF || s.L->minor < s.L->n) {
    s.modified = true;
    s.fail_not_posdef("factorize", static_cast<Index>(std::min(s.L->minor, s.L->n - 1)), 0.0,
                      false);
  }
  try {
    s.check_pivots("factorize");
  } catch (...) {
    s.modified = true;
    throw;
  }
  s.factorized = true;
}

void CholeskySolver::compute(const SparseMatrix& A) {
  analyze(A);
  factorize(A);
}

void CholeskySolver::compute(const SparseMatrix& A, SharedAnalysis& shared) {
  analyze(A, shared);
  factorize(A);
}

Matrix CholeskySolver::solve(const Eigen::Ref<const Matrix>& B) const {
  const Impl& s = impl("solve");
  Matrix X(s.n, B.cols());
  s.solve_into(B, X);
  return X;
}

void CholeskySolver::solve(const Eigen::Ref<const Matrix>& B, Eigen::Ref<Matrix> X) const {
  impl("solve").solve_into(B, X);
}

Matrix CholeskySolver::solve_rows(const std::vector<Index>& b_rows,
                                  const Eigen::Ref<const Matrix>& b_values,
                                  const std::vector<Index>& rows) const {
  return impl("solve_rows").solve_rows(b_rows, b_values, rows);
}

void CholeskySolver::update(const SparseMatrix& C) { impl("update").modify(C, true, "update"); }

void CholeskySolver::downdate(const SparseMatrix& C) {
  impl("downdate").modify(C, false, "downdate");
}

void CholeskySolver::refine(const Eigen::Ref<const Matrix>& B, Eigen::Ref<Matrix> X,
                            int steps) const {
  const Impl& s = impl("refine");
  if (!s.factorized) throw_usage("refine", "no factor: call factorize() or compute() first");
  if (B.rows() != s.n || X.rows() != s.n || X.cols() != B.cols()) {
    throw_input("refine", "B is " + std::to_string(B.rows()) + " x " + std::to_string(B.cols()) +
                              " and X " + std::to_string(X.rows()) + " x " +
                              std::to_string(X.cols()) + ", expected both " + std::to_string(s.n) +
                              " x k");
  }
  if (steps <= 0 || B.cols() == 0) return;
  Matrix residual(s.n, B.cols());
  Matrix correction(s.n, B.cols());
  for (int step = 0; step < steps; ++step) {
    residual = B;
    residual.noalias() -= s.base.selfadjointView<Eigen::Lower>() * X;
    if (s.delta.nonZeros() > 0) residual.noalias() -= s.delta.selfadjointView<Eigen::Lower>() * X;
    s.solve_into(residual, correction);
    X += correction;
  }
}

Matrix CholeskySolver::solve_refined(const Eigen::Ref<const Matrix>& B, int steps) const {
  Matrix X = solve(B);
  refine(B, X, steps);
  return X;
}

SparseMatrix CholeskySolver::matrix() const {
  const Impl& s = impl("matrix");
  if (s.delta.nonZeros() == 0) return s.base;
  SparseMatrix sum = s.base + s.delta;
  sum.makeCompressed();
  return sum;
}

Index CholeskySolver::rows() const { return impl("rows").n; }

bool CholeskySolver::analyzed() const { return impl("analyzed").analyzed; }

bool CholeskySolver::factorized() const { return impl("factorized").factorized; }

std::int64_t CholeskySolver::factor_nnz() const { return stored_entries(impl("factor_nnz").L); }

std::size_t CholeskySolver::estimated_factor_bytes() const {
  return static_cast<std::size_t>(factor_bytes(impl("estimated_factor_bytes").symbolic));
}

bool CholeskySolver::is_supernodal() const {
  const Impl& s = impl("is_supernodal");
  return s.L != nullptr && s.L->is_super;
}

double CholeskySolver::analyze_seconds() const { return impl("analyze_seconds").analyze_seconds; }

double CholeskySolver::factorize_seconds() const {
  return impl("factorize_seconds").factorize_seconds;
}

int CholeskySolver::threads() const { return blas_threads(); }

SolverInfo CholeskySolver::info() const {
  SolverInfo info;
  info.threads = threads();
  if (!impl_) return info;
  const Impl& s = *impl_;
  info.rows = s.n;
  info.analyzed = s.analyzed;
  info.factorized = s.factorized;
  info.supernodal = s.L != nullptr && s.L->is_super;
  info.factor_nnz = stored_entries(s.L);
  info.factor_flops = s.flops;
  info.ordering = s.L != nullptr ? ordering_name(s.L->ordering) : std::string();
  info.analyze_seconds = s.analyze_seconds;
  info.factorize_seconds = s.factorize_seconds;
  info.convert_seconds = s.convert_seconds;
  info.update_seconds = s.update_seconds;
  info.update_rank = s.update_rank;
  return info;
}

const SolverOptions& CholeskySolver::options() const { return options_; }

Matrix solve_spd(const SparseMatrix& A, const Eigen::Ref<const Matrix>& B,
                 const SolverOptions& options) {
  CholeskySolver solver(options);
  solver.compute(A);
  return solver.solve(B);
}

std::string to_string(Ordering ordering) {
  switch (ordering) {
    case Ordering::metis:
      return "metis";
    case Ordering::amd:
      return "amd";
    case Ordering::natural:
      return "natural";
  }
  return "unknown";
}

std::string to_string(FactorKind kind) {
  return kind == FactorKind::supernodal ? "supernodal" : "simplicial";
}

}  // namespace lsmap
