#pragma once
// Procedural meshes and deformations for the registration tests (no files needed).
#include <cmath>
#include <cstdint>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap::test {

/// A flat nx x ny vertex grid over [0, lx] x [0, ly] in the plane z = 0, cells split along
/// alternating diagonals (so no direction is favoured), counter-clockwise seen from +z.
inline Mesh grid(int nx, int ny, Scalar lx, Scalar ly) {
  Points V(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) V.row(j * nx + i) << lx * i / (nx - 1), ly * j / (ny - 1), 0;
  Triangles F(2 * (nx - 1) * (ny - 1), 3);
  Index f = 0;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const Index a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      if ((i + j) % 2 == 0) {
        F.row(f++) << a, b, d;
        F.row(f++) << a, d, c;
      } else {
        F.row(f++) << a, b, c;
        F.row(f++) << b, d, c;
      }
    }
  return Mesh(V, F, {}, {}, "grid");
}

/// The isometric bend of a flat mesh in z = 0 about an axis parallel to y: (x, y, 0) ->
/// (rho sin(x / rho), y, rho (1 - cos(x / rho))). Lengths along the surface are kept exactly.
inline Points bend(const Points& flat, Scalar rho) {
  Points B(flat.rows(), 3);
  for (Index i = 0; i < flat.rows(); ++i) {
    const Scalar x = flat(i, 0);
    B.row(i) << rho * std::sin(x / rho), flat(i, 1), rho * (1 - std::cos(x / rho));
  }
  return B;
}

/// Two parallel sheets `gap` apart, like the two sides of a thin part: a 11 x 11 grid over
/// [0, 1]^2 at z = +gap / 2 facing +z and at z = -gap / 2 facing -z (its winding reversed), the
/// upper sheet's vertices first. Spacing 0.1, so the default gap is a fifth of an edge.
inline Mesh thin_slab(Scalar gap = 0.02) {
  const Mesh top = grid(11, 11, 1, 1);
  const Index n = top.num_vertices(), m = top.num_faces();
  Points V(2 * n, 3);
  Triangles F(2 * m, 3);
  V.topRows(n) = top.vertices();
  V.bottomRows(n) = top.vertices();
  V.topRows(n).col(2).array() = gap / 2;
  V.bottomRows(n).col(2).array() = -gap / 2;
  for (Index f = 0; f < m; ++f) {
    F.row(f) = top.faces().row(f);
    F.row(m + f) << top.faces()(f, 0) + n, top.faces()(f, 2) + n, top.faces()(f, 1) + n;
  }
  return Mesh(V, F, {}, {}, "thin slab");
}

// A flat 31 x 7 strip over [0, 3] x [0, 0.6] (spacing 0.1), and a copy of it whose end
// (x > 2) is folded back over the strip like paper: (x, y, 0) -> (4 - x, y, h (x - 2)), so
// its 120 faces lie just above x in [1, 2] facing down, against the strip's up-facing faces.
// The untangle's and the consistency step's planted turned-over region.
struct FoldedStrip {
  Mesh strip = grid(31, 7, 3, 0.6);
  Points folded;
  explicit FoldedStrip(Scalar h = 0.05) : folded(strip.vertices()) {
    for (Index i = 0; i < folded.rows(); ++i)
      if (folded(i, 0) > 2 + 1e-9) {
        const Scalar x = folded(i, 0);
        folded(i, 0) = 4 - x;
        folded(i, 2) = h * (x - 2);
      }
  }
};

// A flat 21 x 21 grid over [0, 2]^2 (spacing 0.1), and a copy of it in which the vertices
// within `radius` of the centre are mirrored about the line x = 1: the patch lies on the plane
// in the wrong order (its faces face down against the up-facing grid), an inversion on the
// surface with the identity around it. The surface relaxation's planted flipped region.
struct MirroredPatch {
  Mesh grid = test::grid(21, 21, 2, 2);
  Points mirrored;
  Scalar radius;
  explicit MirroredPatch(Scalar r = 0.35) : mirrored(grid.vertices()), radius(r) {
    for (Index i = 0; i < mirrored.rows(); ++i) {
      const Scalar dx = mirrored(i, 0) - 1, dy = mirrored(i, 1) - 1;
      if (dx * dx + dy * dy < r * r) mirrored(i, 0) = 1 - dx;
    }
  }
};

// A flat 21 x 21 grid over [0, 2]^2 (spacing 0.1), and a copy of it in which a few interior
// vertices, far apart, are each pushed (0.15, 0.03) across their right neighbour, so that some
// of their faces lie on the plane facing down (single flipped faces and their folds, each region
// a vertex wide: below the untangle's min_faces). The vertex polish's planted faults.
struct PoppedVertices {
  Mesh grid = test::grid(21, 21, 2, 2);
  Points popped;
  std::vector<Index> moved;  // the pushed vertices
  PoppedVertices() : popped(grid.vertices()) {
    for (const int j : {4, 10, 16})
      for (const int i : {4, 10, 15}) {
        const Index v = j * 21 + i;
        popped(v, 0) += 0.15;
        popped(v, 1) += 0.03;
        moved.push_back(v);
      }
  }
};

// The number of set flags (flipped_faces(), folded faces, ...).
inline Index count(const std::vector<std::uint8_t>& flags) {
  Index c = 0;
  for (std::uint8_t x : flags) c += x != 0;
  return c;
}

// For each face of `mesh` at positions P, the face of `index`'s mesh closest to its centroid (-1:
// none), as flipped_share()'s queries (centroid_closest_faces(), lsmap/metrics/quality.h) find it.
inline std::vector<Index> centroid_faces(const Mesh& mesh, const Points& P,
                                         const SurfaceIndex& index) {
  const Triangles& F = mesh.faces();
  Points c(F.rows(), 3);
  for (Index f = 0; f < F.rows(); ++f)
    c.row(f) = (P.row(F(f, 0)) + P.row(F(f, 1)) + P.row(F(f, 2))) / 3;
  std::vector<Index> out;
  for (const SurfacePoint& h : index.closest_points(c)) out.push_back(h.face);
  return out;
}

// What the passes over a mapped source (relaxation, re-embedding, untangle, consistency) take
// besides the positions: the target's index and surface, the source's edges and ARAP model.
// Bind it whole: const auto& [index, target, topo, model] = PassSetup(source, target_mesh);
struct PassSetup {
  SurfaceIndex index;
  TargetSurface target;
  EdgeTopology topo;
  ArapModel model;
  PassSetup(const Mesh& source, const Mesh& target_mesh)
      : index(target_mesh),
        target(target_mesh, index, false),
        topo(edges(source)),
        model(make_arap_model(source)) {}
  PassSetup(const PassSetup&) = delete;  // target refers to index
};

}  // namespace lsmap::test
