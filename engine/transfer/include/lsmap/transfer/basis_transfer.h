#pragma once
/// @file basis_transfer.h
/// Detail transfer by a change of basis (thesis §5.3.3).
///
/// The bases B1 (n1 x k) and B2 (n2 x k) are the hat functions of the final
/// constraint pairs: column i of B1 is the least-squares Laplace solution that is
/// 1 at M1's constraint i and 0 at the others, B1 = K1⁻¹ α² S1ᵀ (the same for M2).
/// A function f on M1 (n1 x d, one column per component) is projected onto B1 in
/// the least-squares sense, B1ᵀB1 x = B1ᵀ f (dense Cholesky of the k x k Gram
/// matrix), and carried over as g = B2 x. Since hat functions of vertex
/// constraints sum to one (partition of unity), a constant field transfers exactly.
///
/// Blocking and memory. B is n x k dense, which is too large at the thesis' E3
/// size (n ≈ 170k, k ≈ 1300: 1.8 GB per mesh). Because B = K⁻¹ α² Sᵀ with K
/// symmetric, everything needed can be formed without B:
///   - Gram:  BᵀB = α⁴ S K⁻² Sᵀ; its column block J is α² S (K⁻¹ B_J), i.e. one
///     blocked multi-RHS solve for the block B_J of hat functions and a second
///     one on B_J, then the rows of the result at the constraints;
///   - projection:  Bᵀ f = α² S (K⁻¹ f), one d-column solve;
///   - synthesis:  B x = K⁻¹ α² Sᵀ x, i.e. exactly LeastSquaresMesh::solve(x).
/// All solves are on the existing factorizations (never a refactorization).
/// Peak extra memory of the blocked path is about 2·n·block + k² doubles
/// (two n x block blocks and the Gram matrix), plus n x d for the field.
/// When n·k·8 bytes fit in `materialize_bytes`, B is kept whole instead (one
/// pass of blocked solves, then BLAS-3 products), which is faster for small meshes.
///
/// Ridge: B has full rank in exact arithmetic, but hat functions of constraints
/// that sit on one vertex (or very close) are nearly equal. If the Cholesky
/// factorization of the Gram matrix fails, a ridge ε·mean(diag)·I is added, with
/// ε = 1e-12 and then multiplied by 100 until the factorization succeeds (at most
/// ε = 1e-2).

#include <cstddef>
#include <memory>

#include "lsmap/core/side.h"
#include "lsmap/lsmesh/least_squares_mesh.h"

namespace lsmap {

/// Options of BasisTransfer.
struct BasisTransferOptions {
  /// Hat functions per blocked solve (columns of one multi-RHS block).
  Index block_columns = 64;
  /// Keep B whole when n·k·8 bytes are at most this many (0: always blocked).
  std::size_t materialize_bytes = std::size_t{256} << 20;
  /// Iterative refinement steps of each solve (see LeastSquaresMesh::solve).
  int refine_steps = 0;
  /// Memory cap in bytes for the dense blocks of one side (0: no cap). A basis
  /// that would not fit under the cap is not materialized; if the blocked path
  /// does not fit either (3 k² doubles for the Gram matrix, its factor and a
  /// ridge copy, plus 3 n x block doubles of solves), the first transfer from
  /// that side throws ResourceError (exit code 3) with the estimate, before
  /// allocating.
  std::size_t memory_limit_bytes = 0;
};

/// Stateful basis-change transfer between two meshes whose least-squares
/// systems carry corresponding constraints (constraint i of `m1` matches
/// constraint i of `m2`). Both systems must be factorized (set_constraints)
/// and must outlive this object. The Gram matrices and their factorizations
/// are computed lazily, on the first transfer in each direction, and reused.
class BasisTransfer {
 public:
  /// @throws UsageError if the constraint counts differ or are zero.
  BasisTransfer(const LeastSquaresMesh& m1, const LeastSquaresMesh& m2,
                const BasisTransferOptions& options = {});
  ~BasisTransfer();
  BasisTransfer(BasisTransfer&&) noexcept;
  BasisTransfer& operator=(BasisTransfer&&) noexcept;

  /// g = B2 (B1ᵀB1)⁻¹ B1ᵀ f for f with one row per vertex of M1 (any number of
  /// columns): returns n2 x f.cols().
  /// @throws UsageError if f.rows() != n1; InputError if f holds a non-finite value;
  ///         ResourceError if the dense blocks exceed options.memory_limit_bytes;
  ///         NumericalError if the Gram matrix cannot be factorized even with a ridge.
  Matrix transfer_1_to_2(const Matrix& f);
  /// The reverse direction: f on M2 (n2 rows) to M1 (n1 rows).
  /// @throws as transfer_1_to_2(), with n2 in place of n1.
  Matrix transfer_2_to_1(const Matrix& f);

  /// The Gram matrix BᵢᵀBᵢ (k x k) of M1's (Side::m1) or M2's basis; computes it if needed.
  /// @throws ResourceError past options.memory_limit_bytes; NumericalError or
  ///         ResourceError from the solves.
  const Matrix& gram(Side side);
  /// Number of constraints k (columns of the bases).
  Index num_constraints() const;
  /// Whether M1's / M2's basis is kept whole (materialize_bytes) rather than blocked.
  bool materialized(Side side) const;

 private:
  struct Basis;  // one mesh's system, Gram matrix and its factorization
  Basis& basis(Side s);
  Matrix project(Side s, const Matrix& f);
  Matrix synthesize(Side s, const Matrix& x);
  Sides<std::unique_ptr<Basis>> bases_;
  BasisTransferOptions options_;
};

/// The basis transfer of a finished map, set up from its final correspondences
/// (what `lsmap transfer --method basis` runs): the least-squares systems of M1
/// and M2 with `system` options, pair i constraining both (pair.src on M1,
/// pair.dst on M2), factorized, and the BasisTransfer between them, owned
/// together. The meshes must outlive the object.
class MapBasisTransfer {
 public:
  /// @throws UsageError if `correspondences` is empty or the options are invalid;
  ///         InputError for a point out of range or a component without a
  ///         constraint; ResourceError past system.solver.memory_limit_bytes;
  ///         NumericalError if a factorization fails.
  MapBasisTransfer(const Mesh& m1, const Mesh& m2, const Landmarks& correspondences,
                   const LsMeshOptions& system, const BasisTransferOptions& options = {});
  ~MapBasisTransfer();
  MapBasisTransfer(MapBasisTransfer&&) noexcept;
  MapBasisTransfer& operator=(MapBasisTransfer&&) noexcept;

  /// f on M1 (n1 rows) carried to M2; throws as BasisTransfer::transfer_1_to_2.
  Matrix transfer_1_to_2(const Matrix& f);
  /// f on M2 (n2 rows) carried to M1; throws as BasisTransfer::transfer_2_to_1.
  Matrix transfer_2_to_1(const Matrix& f);
  /// The transfer itself (Gram matrices, constraint count).
  BasisTransfer& basis() { return *basis_; }

 private:
  std::unique_ptr<LeastSquaresMesh> system1_, system2_;
  std::unique_ptr<BasisTransfer> basis_;
};

/// One-off transfer of f from `from` to `to` (both factorized, corresponding constraints).
/// @throws what the BasisTransfer constructor and transfer_1_to_2() throw.
Matrix basis_transfer(const LeastSquaresMesh& from, const LeastSquaresMesh& to, const Matrix& f,
                      const BasisTransferOptions& options = {});

}  // namespace lsmap
