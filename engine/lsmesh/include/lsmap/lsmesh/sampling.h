#pragma once
/// @file sampling.h
/// Choosing constrained vertices for least-squares meshes (Fig. 5.1).

#include <cstdint>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// k vertices by Euclidean farthest-point sampling among the vertices that
/// some face references, starting at the lowest such index. Deterministic.
/// Returns fewer than k if the mesh has fewer referenced vertices.
std::vector<Index> farthest_point_sampling(const Mesh& mesh, Index k);

/// k distinct referenced vertices drawn uniformly with a seeded 64-bit
/// Mersenne Twister (portable: no std:: distributions), in ascending order.
std::vector<Index> random_sampling(const Mesh& mesh, Index k, std::uint64_t seed);

}  // namespace lsmap
