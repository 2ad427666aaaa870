#include "lsmap/lsmesh/sampling.h"

#include <algorithm>
#include <limits>
#include <random>

namespace lsmap {
namespace {

std::vector<Index> referenced_vertices(const Mesh& mesh) {
  std::vector<char> used(static_cast<size_t>(mesh.num_vertices()), 0);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) used[static_cast<size_t>(mesh.faces()(f, c))] = 1;
  }
  std::vector<Index> out;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (used[static_cast<size_t>(v)]) out.push_back(v);
  }
  return out;
}

}  // namespace

std::vector<Index> farthest_point_sampling(const Mesh& mesh, Index k) {
  const std::vector<Index> pool = referenced_vertices(mesh);
  std::vector<Index> out;
  if (pool.empty() || k <= 0) return out;
  std::vector<Scalar> dist(pool.size(), std::numeric_limits<Scalar>::infinity());
  size_t next = 0;
  while (static_cast<Index>(out.size()) < std::min<Index>(k, static_cast<Index>(pool.size()))) {
    const Index v = pool[next];
    out.push_back(v);
    const Vec3 p = mesh.vertex(v);
    Scalar best = -1;
    for (size_t i = 0; i < pool.size(); ++i) {
      dist[i] = std::min(dist[i], (mesh.vertex(pool[i]) - p).squaredNorm());
      if (dist[i] > best) best = dist[i], next = i;
    }
  }
  return out;
}

std::vector<Index> random_sampling(const Mesh& mesh, Index k, std::uint64_t seed) {
  std::vector<Index> pool = referenced_vertices(mesh);
  std::mt19937_64 rng(seed);
  const size_t m = std::min(pool.size(), static_cast<size_t>(std::max<Index>(k, 0)));
  // Partial Fisher-Yates with raw engine output (modulo bias is negligible at 64 bits).
  for (size_t i = 0; i < m; ++i) {
    const size_t j = i + static_cast<size_t>(rng() % (pool.size() - i));
    std::swap(pool[i], pool[j]);
  }
  pool.resize(m);
  std::sort(pool.begin(), pool.end());
  return pool;
}

}  // namespace lsmap
