#pragma once
/// @file sampling.h
/// Choosing constrained vertices for least-squares meshes (Fig. 5.1).

#include <cstdint>
#include <functional>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// k vertices by Euclidean farthest-point sampling among the vertices that
/// some face references, starting at the lowest such index: the generic
/// farthest_point_sampling() below with squared Euclidean distances.
/// Deterministic. Returns fewer than k if the mesh has fewer referenced
/// vertices at distinct positions. Never throws (beyond std::bad_alloc).
std::vector<Index> farthest_point_sampling(const Mesh& mesh, Index k);

/// Greedy farthest-point sampling under any distance, over vertices
/// 0..num_vertices-1: `first`, then each next one the allowed vertex whose
/// distance to the nearest chosen vertex is largest (lowest index on ties),
/// where `distances_from(v)` returns every vertex's distance from v (+infinity:
/// unreachable, never chosen). Stops before k when every allowed vertex left is
/// at distance 0 or unreachable. `allowed` empty means all; k <= 0 or first < 0
/// gives none. Throws what `distances_from` throws.
std::vector<Index> farthest_point_sampling(Index num_vertices, Index first, Index k,
                                           const std::function<Vector(Index)>& distances_from,
                                           const std::vector<bool>& allowed = {});

/// k distinct referenced vertices drawn uniformly with a seeded 64-bit
/// Mersenne Twister (portable: no std:: distributions), in ascending order.
std::vector<Index> random_sampling(const Mesh& mesh, Index k, std::uint64_t seed);

}  // namespace lsmap
