#include "generated_meshes.h"

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lsmap::test {
namespace {

Points torus_points(int nu, int nv, double R, double r, double bump) {
  Points v(nu * nv, 3);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, w = 2 * M_PI * j / nv;
      const double rr = r * (1 + bump * std::sin(3 * u) * std::cos(2 * w));
      v.row(i * nv + j) << (R + rr * std::cos(w)) * std::cos(u),
          (R + rr * std::cos(w)) * std::sin(u), rr * std::sin(w);
    }
  }
  return v;
}

Triangles torus_faces(int nu, int nv, int i0, int i1, int j0, int j1) {
  std::vector<Index> f;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      if (i >= i0 && i < i1 && j >= j0 && j < j1) continue;
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                d = i * nv + (j + 1) % nv;
      f.insert(f.end(), {a, b, c, a, c, d});
    }
  }
  Triangles t(static_cast<Index>(f.size() / 3), 3);
  for (Index k = 0; k < t.rows(); ++k) t.row(k) << f[3 * k], f[3 * k + 1], f[3 * k + 2];
  return t;
}

}  // namespace

Mesh torus(int nu, int nv, double R, double r, double bump) {
  return Mesh(torus_points(nu, nv, R, r, bump), torus_faces(nu, nv, 0, 0, 0, 0), {}, {}, "torus");
}

Mesh torus_with_hole(int nu, int nv, int i0, int i1, int j0, int j1, double R, double r) {
  return Mesh(torus_points(nu, nv, R, r, 0), torus_faces(nu, nv, i0, i1, j0, j1), {}, {},
              "torus-with-hole");
}

Mesh mesh_from(const std::vector<Vec3>& v, const std::vector<std::array<Index, 3>>& f,
               const std::string& name) {
  Points P(static_cast<Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) P.row(static_cast<Index>(i)) = v[i].transpose();
  Triangles T(static_cast<Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) {
    T.row(static_cast<Index>(i)) << f[i][0], f[i][1], f[i][2];
  }
  return Mesh(std::move(P), std::move(T), {}, {}, name);
}

std::vector<Vec3> tetra_points(Scalar shift) {
  return {Vec3(shift, 0, 0), Vec3(shift + 1, 0, 0), Vec3(shift, 1, 0), Vec3(shift, 0, 1)};
}

const std::vector<std::array<Index, 3>> kTetraFaces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

Mesh corner_tetrahedron() { return mesh_from(tetra_points(), kTetraFaces); }

Mesh skew_tetrahedron() {
  std::vector<Vec3> v = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1.3}};
  std::vector<std::array<Index, 3>> f = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return mesh_from(v, f, "tetrahedron");
}

void add_tetrahedron(Points& v, Triangles& f, Index first_vertex, Index first_face,
                     const Vec3& offset) {
  v.row(first_vertex + 0) = (offset + Vec3(0, 0, 0)).transpose();
  v.row(first_vertex + 1) = (offset + Vec3(1, 0, 0)).transpose();
  v.row(first_vertex + 2) = (offset + Vec3(0, 1, 0)).transpose();
  v.row(first_vertex + 3) = (offset + Vec3(0, 0, 1)).transpose();
  const Index a = first_vertex;
  f.row(first_face + 0) << a + 0, a + 2, a + 1;
  f.row(first_face + 1) << a + 0, a + 1, a + 3;
  f.row(first_face + 2) << a + 1, a + 2, a + 3;
  f.row(first_face + 3) << a + 0, a + 3, a + 2;
}

Mesh tetrahedron(const std::string& source) {
  Points v(4, 3);
  Triangles f(4, 3);
  add_tetrahedron(v, f, 0, 0, Vec3::Zero());
  return Mesh(v, f, {}, {}, source);
}

Mesh two_tetrahedra(const std::string& source, Index unreferenced) {
  Points v(8 + unreferenced, 3);
  Triangles f(8, 3);
  add_tetrahedron(v, f, 0, 0, Vec3::Zero());
  add_tetrahedron(v, f, 4, 4, Vec3(5, 0, 0));
  for (Index i = 0; i < unreferenced; ++i) v.row(8 + i) << 10, 10, 10 + i;
  return Mesh(v, f, {}, {}, source);
}

Mesh golden_icosahedron() {
  const Scalar t = (1 + std::sqrt(5.0)) / 2;
  const std::vector<Vec3> v = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                               Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                               Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  const std::vector<std::array<Index, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return mesh_from(v, f);
}

Mesh icosphere(int levels, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<Index, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : v) {
    p.normalize();
  }
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<Index, Index>, Index> midpoint;
    auto mid = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) {
        return it->second;
      }
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      const Index id = static_cast<Index>(v.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<Index, 3>> next;
    for (const auto& tri : f) {
      const Index ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]), ca = mid(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  Points points(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    points.row(static_cast<Eigen::Index>(i)) = radius * v[i].transpose();
  }
  Triangles faces(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) {
    faces.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  }
  return Mesh(points, faces, {}, {}, "icosphere");
}

Mesh icosahedron() { return icosphere(0); }

Mesh uv_sphere(int rings, int segments, Scalar r, Vec3 c) {
  const Scalar pi = std::acos(Scalar(-1));
  std::vector<Vec3> v;
  v.push_back(c + Vec3(0, r, 0));
  for (int i = 1; i < rings; ++i) {
    const Scalar th = pi * i / rings;
    for (int k = 0; k < segments; ++k) {
      const Scalar ph = 2 * pi * k / segments;
      v.push_back(c +
                  r * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  }
  v.push_back(c + Vec3(0, -r, 0));
  const Index south = static_cast<Index>(v.size()) - 1;
  auto ring = [&](int i, int k) {
    return static_cast<Index>(1 + (i - 1) * segments + (k % segments));
  };
  std::vector<std::array<Index, 3>> f;
  for (int k = 0; k < segments; ++k) f.push_back({0, ring(1, k + 1), ring(1, k)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int k = 0; k < segments; ++k) {
      f.push_back({ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)});
      f.push_back({ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)});
    }
  }
  for (int k = 0; k < segments; ++k)
    f.push_back({south, ring(rings - 1, k), ring(rings - 1, k + 1)});
  Points P(v.size(), 3);
  for (size_t i = 0; i < v.size(); ++i) P.row(i) = v[i].transpose();
  Triangles T(f.size(), 3);
  for (size_t i = 0; i < f.size(); ++i) T.row(i) << f[i][0], f[i][1], f[i][2];
  return Mesh(P, T, {}, {}, "sphere");
}

Mesh bumpy_torus(int nu, int nv) {
  Points v(nu * nv, 3);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, w = 2 * M_PI * j / nv;
      const double r = 0.3 + 0.05 * std::sin(5 * u) * std::cos(3 * w);
      v.row(i * nv + j) << (1 + r * std::cos(w)) * std::cos(u), (1 + r * std::cos(w)) * std::sin(u),
          r * std::sin(w);
    }
  }
  Triangles f(2 * nu * nv, 3);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                d = i * nv + (j + 1) % nv;
      f.row(2 * (i * nv + j)) << a, b, c;
      f.row(2 * (i * nv + j) + 1) << a, c, d;
    }
  }
  return Mesh(v, f);
}

Mesh thick_torus(int n, int m) {
  std::vector<Vec3> v;
  std::vector<std::array<Index, 3>> f;
  const double pi = 3.14159265358979323846;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * pi * i / n, w = 2 * pi * j / m;
      v.emplace_back((1 + 0.4 * std::cos(w)) * std::cos(u), (1 + 0.4 * std::cos(w)) * std::sin(u),
                     0.4 * std::sin(w));
    }
  auto id = [n, m](int i, int j) { return static_cast<Index>(((j + m) % m) * n + (i + n) % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh_from(v, f);
}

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
  return mesh_from(v, f, "planar_grid");
}

bool planar_grid_is_boundary(int nx, int ny, int k) {
  const int i = k % (nx + 1), j = k / (nx + 1);
  return i == 0 || j == 0 || i == nx || j == ny;
}

Mesh flat_grid(int nx, int ny) {
  Points v((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      v.row(j * (nx + 1) + i) << i, j, 0;
    }
  }
  Triangles f(2 * nx * ny, 3);
  int k = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      f.row(k++) << a, b, c;
      f.row(k++) << a, c, d;
    }
  }
  return Mesh(v, f);
}

Mesh wavy_plane_grid(int n, int m) {
  std::vector<Vec3> v;
  std::vector<std::array<Index, 3>> f;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) v.emplace_back(i + 0.3 * std::sin(j), j + 0.2 * std::cos(i), 0);
  auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh_from(v, f);
}

Mesh quad_grid(Index m, Index n, bool wrap) {
  const Index rows = wrap ? m : m + 1, cols = wrap ? n : n + 1;
  std::vector<Vec3> v;
  v.reserve(static_cast<size_t>(rows * cols));
  for (Index i = 0; i < rows; ++i) {
    for (Index j = 0; j < cols; ++j) {
      if (wrap) {
        const Scalar u = 2 * M_PI * i / m, w = 2 * M_PI * j / n;
        v.emplace_back((2 + std::cos(w)) * std::cos(u), (2 + std::cos(w)) * std::sin(u),
                       std::sin(w));
      } else {
        v.emplace_back(i, j, 0);
      }
    }
  }
  auto id = [&](Index i, Index j) { return (i % rows) * cols + (j % cols); };
  std::vector<std::array<Index, 3>> f;
  for (Index i = 0; i < m; ++i) {
    for (Index j = 0; j < n; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh_from(v, f);
}

Mesh moebius(Index n) {
  std::vector<Vec3> v;
  for (Index i = 0; i < n; ++i) {
    const Scalar a = M_PI * i / n;  // half a turn of the strip's direction over the loop
    const Scalar u = 2 * M_PI * i / n;
    for (int s : {-1, 1}) {
      const Scalar r = 2 + 0.5 * s * std::cos(a);
      v.emplace_back(r * std::cos(u), r * std::sin(u), 0.5 * s * std::sin(a));
    }
  }
  std::vector<std::array<Index, 3>> f;
  for (Index i = 0; i < n; ++i) {
    const Index t0 = 2 * i, b0 = 2 * i + 1;
    Index t1 = 2 * (i + 1), b1 = 2 * (i + 1) + 1;
    if (i == n - 1) {
      t1 = 1;  // the twist: top meets bottom
      b1 = 0;
    }
    f.push_back({t0, b0, b1});
    f.push_back({t0, b1, t1});
  }
  return mesh_from(v, f);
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

Mesh flipped(const Mesh& mesh) {
  Triangles f = mesh.faces();
  f.col(1).swap(f.col(2));
  return Mesh(mesh.vertices(), f);
}

Mesh read_plain_off(const std::string& path) {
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
  return mesh_from(v, f, path);
}

}  // namespace lsmap::test
