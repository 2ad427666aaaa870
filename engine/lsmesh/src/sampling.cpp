#include "lsmap/lsmesh/sampling.h"

#include <algorithm>
#include <cmath>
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

std::vector<Index> farthest_point_sampling(Index num_vertices, Index first, Index k,
                                           const std::function<Vector(Index)>& distances_from,
                                           const std::vector<bool>& allowed) {
  const auto ok = [&](Index v) { return allowed.empty() || allowed[static_cast<size_t>(v)]; };
  std::vector<Index> chosen;
  if (first < 0 || k <= 0) return chosen;
  chosen.push_back(first);
  // d[v]: distance from v to the nearest chosen vertex.
  Vector d = distances_from(first);
  while (static_cast<Index>(chosen.size()) < k) {
    Index far = -1;
    Scalar fd = -1;
    for (Index v = 0; v < num_vertices; ++v) {
      if (ok(v) && std::isfinite(d[v]) && d[v] > fd) {
        fd = d[v];
        far = v;
      }
    }
    if (far < 0 || fd <= 0) break;
    chosen.push_back(far);
    d = d.cwiseMin(distances_from(far));
  }
  return chosen;
}

std::vector<Index> farthest_point_sampling(const Mesh& mesh, Index k) {
  const std::vector<Index> pool = referenced_vertices(mesh);
  if (pool.empty()) return {};
  std::vector<bool> referenced(static_cast<size_t>(mesh.num_vertices()), false);
  for (const Index v : pool) referenced[static_cast<size_t>(v)] = true;
  const auto squared_distances = [&](Index from) {
    const Vec3 p = mesh.vertex(from);
    Vector d(mesh.num_vertices());
    for (Index v = 0; v < mesh.num_vertices(); ++v) d[v] = (mesh.vertex(v) - p).squaredNorm();
    return d;
  };
  return farthest_point_sampling(mesh.num_vertices(), pool.front(), k, squared_distances,
                                 referenced);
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
