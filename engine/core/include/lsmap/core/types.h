#pragma once
/// @file types.h
/// Scalar, index and matrix types shared by every lsmap module.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <cstdint>

namespace lsmap {

/// Floating-point type of all geometry and numerics.
using Scalar = double;
/// Vertex / face index. 32-bit, which is what CHOLMOD's int interface takes.
using Index = std::int32_t;

using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using IndexVector = Eigen::Matrix<Index, Eigen::Dynamic, 1>;
/// Dense column-major matrix (right-hand sides and solutions: one column each).
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
/// n x 3 vertex positions, one row per vertex.
using Points = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// f x 3 triangle corner indices, one row per face, counter-clockwise.
using Triangles = Eigen::Matrix<Index, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Compressed-column sparse matrix with int indices (zero-copy to CHOLMOD).
using SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, Index>;
using Triplet = Eigen::Triplet<Scalar, Index>;

}  // namespace lsmap
