// Basis-change detail transfer (thesis §5.3.3), blocked so that the n x k bases
// never have to exist at once (see basis_transfer.h for the algebra).
#include "lsmap/transfer/basis_transfer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

struct BasisTransfer::Basis {
  const LeastSquaresMesh* system = nullptr;
  bool materialize = false;
  bool ready = false;
  Matrix basis;  ///< n x k, only when materialized
  Matrix gram;   ///< k x k
  Eigen::LLT<Matrix> llt;
  Scalar ridge = 0;
};

namespace {

/// α² S Y: the rows of Y at the constraint points (barycentric for points on faces), k x cols.
Matrix sample_at_constraints(const LeastSquaresMesh& sys, const Matrix& Y) {
  const auto& points = sys.constraints();
  const Scalar a2 = sys.options().alpha * sys.options().alpha;
  Matrix out = Matrix::Zero(static_cast<Index>(points.size()), Y.cols());
  for (size_t j = 0; j < points.size(); ++j) {
    const MeshPoint& p = points[j];
    const int corners = p.is_vertex() ? 1 : 3;
    for (int c = 0; c < corners; ++c)
      out.row(static_cast<Index>(j)) += a2 * p.weights[c] * Y.row(p.vertices[c]);
  }
  return out;
}

Matrix solve_with(const LeastSquaresMesh& sys, const Matrix& B, int refine) {
  return refine > 0 ? sys.solver().solve_refined(B, refine) : sys.solver().solve(B);
}

void check_field(const LeastSquaresMesh& sys, const Matrix& f, const char* what) {
  if (f.rows() != sys.mesh().num_vertices()) {
    throw UsageError(std::string("basis transfer: ") + what + " has " + std::to_string(f.rows()) +
                     " rows, expected one per vertex (" +
                     std::to_string(sys.mesh().num_vertices()) + ")");
  }
  if (!f.allFinite()) {
    throw InputError(std::string("basis transfer: ") + what + " holds a value that is not finite");
  }
}

/// Estimated bytes of the dense blocks side() allocates: the Gram matrix, its
/// LLT factor and a ridge copy (k x k each), plus the basis (n x k) when
/// materialized or two n x block solve blocks and a k x block sample otherwise
/// (and CHOLMOD's n x block solve workspace).
double dense_bytes(double n, double k, double block, bool materialize) {
  const double gram = 3.0 * k * k;
  const double blocks = materialize ? n * k + n * block : 3.0 * n * block + k * block;
  return 8.0 * (gram + blocks);
}

}  // namespace

BasisTransfer::BasisTransfer(const LeastSquaresMesh& m1, const LeastSquaresMesh& m2,
                             const BasisTransferOptions& options)
    : options_(options) {
  if (m1.num_constraints() != m2.num_constraints() || m1.num_constraints() == 0) {
    throw UsageError("basis transfer: the systems have " + std::to_string(m1.num_constraints()) +
                     " and " + std::to_string(m2.num_constraints()) +
                     " constraints; expected the same non-zero count of corresponding pairs");
  }
  if (options_.block_columns < 1) options_.block_columns = 64;
  const Sides<const LeastSquaresMesh*> systems{{&m1, &m2}};
  for (Side s : kSides) {
    bases_[s] = std::make_unique<Basis>();
    bases_[s]->system = systems[s];
    const double n = static_cast<double>(systems[s]->mesh().num_vertices());
    const double k = static_cast<double>(systems[s]->num_constraints());
    const double block = static_cast<double>(options_.block_columns);
    bases_[s]->materialize =
        8.0 * n * k <= static_cast<double>(options_.materialize_bytes) &&
        (options_.memory_limit_bytes == 0 ||
         dense_bytes(n, k, block, true) <= static_cast<double>(options_.memory_limit_bytes));
  }
}

BasisTransfer::~BasisTransfer() = default;
BasisTransfer::BasisTransfer(BasisTransfer&&) noexcept = default;
BasisTransfer& BasisTransfer::operator=(BasisTransfer&&) noexcept = default;

Index BasisTransfer::num_constraints() const { return bases_[Side::m1]->system->num_constraints(); }
bool BasisTransfer::materialized(Side s) const { return bases_[s]->materialize; }

BasisTransfer::Basis& BasisTransfer::basis(Side s) {
  Basis& sd = *bases_[s];
  if (sd.ready) return sd;
  const LeastSquaresMesh& sys = *sd.system;
  const Index k = sys.num_constraints();
  const Index n = sys.mesh().num_vertices();
  const Index block = options_.block_columns;
  const double bytes = dense_bytes(static_cast<double>(n), static_cast<double>(k),
                                   static_cast<double>(std::min(block, k)), sd.materialize);
  if (options_.memory_limit_bytes != 0 &&
      bytes > static_cast<double>(options_.memory_limit_bytes)) {
    throw ResourceError(error_message(
        sys.mesh().source(), "",
        "basis transfer: the dense Gram matrix (" + std::to_string(k) + " x " + std::to_string(k) +
            ") and solve blocks (" + std::to_string(n) + " x " +
            std::to_string(std::min(block, k)) + ") need an estimated " + format_bytes(bytes) +
            ", above the memory cap of " +
            format_bytes(static_cast<double>(options_.memory_limit_bytes)) +
            "; raise the cap (lsmap --memory-cap or LSMAP_MEMORY_CAP), use --method pointwise or "
            "fewer constraints"));
  }
  if (sd.materialize) {
    sd.basis.resize(n, k);
    for (Index first = 0; first < k; first += block) {
      const Index count = std::min(block, k - first);
      sd.basis.middleCols(first, count) = sys.hat_functions(first, count, options_.refine_steps);
    }
    sd.gram = Matrix::Zero(k, k);
    sd.gram.selfadjointView<Eigen::Lower>().rankUpdate(sd.basis.transpose());
    sd.gram.triangularView<Eigen::StrictlyUpper>() = sd.gram.transpose();
  } else {
    // Column block J of BᵀB = α² S K⁻¹ B_J: two blocked solves per block.
    sd.gram.resize(k, k);
    for (Index first = 0; first < k; first += block) {
      const Index count = std::min(block, k - first);
      const Matrix hats = sys.hat_functions(first, count, options_.refine_steps);
      const Matrix y = solve_with(sys, hats, options_.refine_steps);
      sd.gram.middleCols(first, count) = sample_at_constraints(sys, y);
    }
    const Matrix sym = 0.5 * (sd.gram + sd.gram.transpose());
    sd.gram = sym;
  }
  if (!sd.gram.allFinite()) {
    throw NumericalError("basis transfer: the Gram matrix of " + sys.mesh().source() +
                         " is not finite");
  }
  const Scalar mean_diag = sd.gram.diagonal().mean();
  sd.llt.compute(sd.gram);
  for (Scalar eps = 1e-12; sd.llt.info() != Eigen::Success; eps *= 100) {
    if (eps > 1e-2 || !(mean_diag > 0)) {
      throw NumericalError("basis transfer: the Gram matrix of " + sys.mesh().source() +
                           " is not positive definite, even with a ridge");
    }
    sd.ridge = eps * mean_diag;
    Matrix g = sd.gram;
    g.diagonal().array() += sd.ridge;
    sd.llt.compute(g);
  }
  sd.ready = true;
  return sd;
}

const Matrix& BasisTransfer::gram(Side s) { return basis(s).gram; }

Matrix BasisTransfer::project(Side s, const Matrix& f) {
  Basis& sd = basis(s);
  check_field(*sd.system, f, s == Side::m1 ? "the field on M1" : "the field on M2");
  const Matrix rhs =
      sd.materialize
          ? Matrix(sd.basis.transpose() * f)
          : sample_at_constraints(*sd.system, solve_with(*sd.system, f, options_.refine_steps));
  return sd.llt.solve(rhs);
}

Matrix BasisTransfer::synthesize(Side s, const Matrix& x) {
  Basis& sd = *bases_[s];
  if (sd.materialize && sd.ready) return sd.basis * x;
  return sd.system->solve(x, options_.refine_steps);
}

Matrix BasisTransfer::transfer_1_to_2(const Matrix& f) {
  return synthesize(Side::m2, project(Side::m1, f));
}
Matrix BasisTransfer::transfer_2_to_1(const Matrix& f) {
  return synthesize(Side::m1, project(Side::m2, f));
}

Matrix basis_transfer(const LeastSquaresMesh& from, const LeastSquaresMesh& to, const Matrix& f,
                      const BasisTransferOptions& options) {
  BasisTransfer t(from, to, options);
  return t.transfer_1_to_2(f);
}

MapBasisTransfer::MapBasisTransfer(const Mesh& m1, const Mesh& m2, const Landmarks& correspondences,
                                   const LsMeshOptions& system,
                                   const BasisTransferOptions& options) {
  if (correspondences.empty()) {
    throw UsageError("basis transfer: the map has no correspondences; expected at least one");
  }
  std::vector<MeshPoint> c1, c2;
  c1.reserve(correspondences.size());
  c2.reserve(correspondences.size());
  for (const LandmarkPair& p : correspondences) {
    c1.push_back(p.src);
    c2.push_back(p.dst);
  }
  system1_ = std::make_unique<LeastSquaresMesh>(m1, system);
  system2_ = std::make_unique<LeastSquaresMesh>(m2, system);
  system1_->set_constraints(c1);
  system2_->set_constraints(c2);
  basis_ = std::make_unique<BasisTransfer>(*system1_, *system2_, options);
}

MapBasisTransfer::~MapBasisTransfer() = default;
MapBasisTransfer::MapBasisTransfer(MapBasisTransfer&&) noexcept = default;
MapBasisTransfer& MapBasisTransfer::operator=(MapBasisTransfer&&) noexcept = default;

Matrix MapBasisTransfer::transfer_1_to_2(const Matrix& f) { return basis_->transfer_1_to_2(f); }
Matrix MapBasisTransfer::transfer_2_to_1(const Matrix& f) { return basis_->transfer_2_to_1(f); }

}  // namespace lsmap
