#include "test_meshes.h"

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace lsmap::test {
namespace {

Mesh from_vectors(const std::vector<Vec3>& v, const std::vector<std::array<Index, 3>>& f,
                  const std::string& name) {
  Points P(static_cast<Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) P.row(static_cast<Index>(i)) = v[i].transpose();
  Triangles T(static_cast<Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) {
    T.row(static_cast<Index>(i)) << f[i][0], f[i][1], f[i][2];
  }
  return Mesh(std::move(P), std::move(T), {}, {}, name);
}

}  // namespace

Mesh planar_grid(int nx, int ny, double jitter, unsigned seed, bool random_diagonals) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-jitter, jitter);
  std::bernoulli_distribution coin(0.5);
  std::vector<Vec3> v;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) v.emplace_back(i + off(rng), j + off(rng), 0.0);
  }
  std::vector<std::array<Index, 3>> f;
  auto id = [nx](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (random_diagonals && coin(rng)) {
        f.push_back({a, b, d});
        f.push_back({b, c, d});
      } else {
        f.push_back({a, b, c});
        f.push_back({a, c, d});
      }
    }
  }
  return from_vectors(v, f, "planar_grid");
}

bool planar_grid_is_boundary(int nx, int ny, int k) {
  const int i = k % (nx + 1), j = k / (nx + 1);
  return i == 0 || j == 0 || i == nx || j == ny;
}

Mesh icosahedron() { return icosphere(0); }

Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p.normalize();
  std::vector<std::array<Index, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      const Index m = static_cast<Index>(v.size() - 1);
      mid.emplace(key, m);
      return m;
    };
    std::vector<std::array<Index, 3>> g;
    g.reserve(4 * f.size());
    for (const auto& tri : f) {
      const Index a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                  c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  return from_vectors(v, f, "icosphere");
}

Mesh torus(int nu, int nv, double R, double r) {
  const double pi = std::acos(-1.0);
  std::vector<Vec3> v;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double w = 2 * pi * j / nv;
      v.emplace_back((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u),
                     r * std::sin(w));
    }
  }
  std::vector<std::array<Index, 3>> f;
  auto id = [nu, nv](int i, int j) { return static_cast<Index>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return from_vectors(v, f, "torus");
}

Mesh tetrahedron() {
  std::vector<Vec3> v = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1.3}};
  std::vector<std::array<Index, 3>> f = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return from_vectors(v, f, "tetrahedron");
}

Mesh disjoint_union(const Mesh& a, const Mesh& b, double offset) {
  Points P(a.num_vertices() + b.num_vertices(), 3);
  P.topRows(a.num_vertices()) = a.vertices();
  P.bottomRows(b.num_vertices()) = b.vertices();
  P.bottomRows(b.num_vertices()).col(0).array() += offset;
  Triangles T(a.num_faces() + b.num_faces(), 3);
  T.topRows(a.num_faces()) = a.faces();
  T.bottomRows(b.num_faces()) = b.faces().array() + a.num_vertices();
  return Mesh(std::move(P), std::move(T), {}, {}, "union");
}

Mesh read_off(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  // Strip comments, then read whitespace-separated tokens.
  std::stringstream text;
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    text << line << '\n';
  }
  std::string magic;
  text >> magic;
  if (magic != "OFF") throw std::runtime_error(path + ": not a plain OFF file");
  long nv = 0, nf = 0, ne = 0;
  text >> nv >> nf >> ne;
  std::vector<Vec3> v(static_cast<std::size_t>(nv));
  for (Vec3& p : v) text >> p.x() >> p.y() >> p.z();
  std::vector<std::array<Index, 3>> f;
  for (long k = 0; k < nf; ++k) {
    int n = 0;
    text >> n;
    std::vector<Index> poly(static_cast<std::size_t>(n));
    for (Index& i : poly) text >> i;
    std::getline(text, line);  // ignore per-face colours
    for (int c = 1; c + 1 < n; ++c) {
      f.push_back(
          {poly[0], poly[static_cast<std::size_t>(c)], poly[static_cast<std::size_t>(c + 1)]});
    }
  }
  if (!text) throw std::runtime_error(path + ": truncated OFF file");
  return from_vectors(v, f, path);
}

}  // namespace lsmap::test
