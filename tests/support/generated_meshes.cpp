#include "generated_meshes.h"

#include <cmath>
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

}  // namespace lsmap::test
